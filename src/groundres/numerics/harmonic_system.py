"""What a harmonic-balance problem is: Eq. (1), a linear part with constant or periodic
coefficients, a pointwise law on a few signals and a forcing, all polynomial in a parameter.

    r = sum_{j=0}^{J} P_j(theta; p) u^(j) + f(u_N, u_N') - g(theta; p) = 0          (1)

for n real signals ``u(theta)`` on a d-torus, ``theta = omega t``; ``P_j = sum_m p^m P_jm``
constant or sampled on the basis grid, ``f`` acting on and depending on the signals ``N``
only, ``g = sum_m p^m g_m``; the base frequencies of ``parameter_angles`` equal ``p``. How it
is projected and condensed: :mod:`groundres.numerics.harmonic_equations`; solved:
:mod:`groundres.numerics.harmonic_balance`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from .fourier import TorusBasis

__all__ = ["HarmonicSystem"]


@dataclass(frozen=True, eq=False)
class HarmonicSystem:
    """Equation (1) of the module docstring.

    Parameters
    ----------
    basis : TorusBasis
    linear : tuple
        ``linear[j]`` is a tuple of the powers ``P_jm`` (m = 0, 1, ..), each an (n, n)
        constant matrix or its samples on the basis grid, shape ``(*grid, n, n)``; a bare
        array is ``P_j0`` alone; j = 0 .. J (J = 2 for a mechanical system).
    nonlinear : callable, optional
        ``nonlinear(u, v) -> (f, df_du, df_dv)`` for values ``u``, ``v = u'`` of the
        signals ``nonlinear_signals`` at P points, shape (P, len(N)); returns the force
        (P, len(N)) and its derivatives (P, len(N), len(N)) (None for zero).
    nonlinear_signals : tuple of int
    forcing : tuple
        ``g_m``: an (n,) constant vector or samples ``(*grid, n)``.
    parameter_angles : tuple of int
        Angles whose base frequency is the parameter ``p``.
    """

    basis: TorusBasis
    linear: tuple
    nonlinear: object = None
    nonlinear_signals: tuple = ()
    forcing: tuple = ()
    parameter_angles: tuple = ()

    def __post_init__(self):
        if not isinstance(self.basis, TorusBasis):
            raise ModelError(f"basis must be a TorusBasis, got {self.basis!r}")
        lin = tuple(tuple(np.asarray(p, dtype=float) for p in (
            row if isinstance(row, tuple) else (row,))) for row in self.linear)
        if len(lin) < 1:
            raise ModelError("linear must hold at least P_0")
        n = lin[0][0].shape[-1]
        grid = self.basis.grid
        for j, row in enumerate(lin):
            for m, p in enumerate(row):
                if p.shape not in ((n, n), grid + (n, n)):
                    raise ModelError(f"linear[{j}][{m}] must have shape ({n}, {n}) or "
                                     f"{grid + (n, n)}, got {p.shape}")
        object.__setattr__(self, "linear", lin)
        sig = tuple(sorted(int(s) for s in self.nonlinear_signals))
        if any(not 0 <= s < n for s in sig) or len(set(sig)) != len(sig):
            raise ModelError(f"nonlinear_signals must be distinct signals in 0..{n - 1}, "
                             f"got {self.nonlinear_signals!r}")
        object.__setattr__(self, "nonlinear_signals", sig)
        forcing = tuple(np.asarray(g, dtype=float) for g in self.forcing)
        for m, g in enumerate(forcing):
            if g.shape not in ((n,), grid + (n,)):
                raise ModelError(f"forcing[{m}] must have shape ({n},) or {grid + (n,)}, got "
                                 f"{g.shape}")
        object.__setattr__(self, "forcing", forcing)
        object.__setattr__(self, "parameter_angles", tuple(int(i) for i in
                                                           self.parameter_angles))

    @property
    def n_signals(self) -> int:
        return self.linear[0][0].shape[-1]

    @property
    def order(self) -> int:
        return len(self.linear) - 1

    @property
    def kept(self) -> tuple:
        """The signals Newton solves for (the nonlinear ones; all without a law)."""
        if self.nonlinear is None or not self.nonlinear_signals:
            return tuple(range(self.n_signals))
        return self.nonlinear_signals

    def coupled_angles(self, rtol: float = 1e-13) -> tuple:
        """Angles along which some ``P_jm`` varies (they couple harmonics)."""
        d = self.basis.dimension
        out = set()
        for row in self.linear:
            for p in row:
                if p.ndim == 2:
                    continue
                scale = max(float(np.max(np.abs(p))), 1e-300)
                out |= {j for j in range(d) if np.max(np.ptp(p, axis=j)) > rtol * scale}
        return tuple(sorted(out))

    def linear_at(self, p: float) -> tuple:
        """``P_j(p)`` (each (n, n) or on the grid)."""
        return tuple(sum(p ** m * a for m, a in enumerate(row)) for row in self.linear)
