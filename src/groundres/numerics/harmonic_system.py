"""What a harmonic-balance problem is: Eq. (1), a linear part with constant or periodic
coefficients, a pointwise law on a few signals and a forcing, all polynomial in a parameter.

    r = sum_{j=0}^{J} P_j(theta; p) u^(j) + f(u_N, u_N') - g(theta; p) = 0          (1)

for n real signals ``u(theta)`` on a d-torus, ``theta = omega t``; ``P_j = sum_m p^m P_jm``
constant or sampled on the basis grid, ``f`` acting on and depending on the signals ``N``
only, ``g = sum_m p^m g_m``; the base frequencies of ``parameter_angles`` equal ``p``. How it
is projected and condensed: :mod:`groundres.numerics.harmonic_equations`; solved:
:mod:`groundres.numerics.harmonic_balance`.

**A half-turn symmetry** (:class:`HalfTurn`): when (1) is equivariant under
``u_i(theta) -> s_i u_i(theta + pi e_a)`` (signs ``s_i = +-1``, one angle ``a``), i.e.

    P_j(theta + pi e_a) = S P_j(theta) S,   g(theta + pi e_a) = S g(theta),
    f(S u, S v) = S f(u, v),                S = diag(s),

the solutions with ``u_i(theta + pi e_a) = s_i u_i(theta)`` form an invariant subspace:
harmonic ``k`` of signal i is zero unless ``s_i (-1)^(k_a) = 1``. A system that declares one
is solved on that subspace alone (half the unknowns); the linear part and the forcing are
checked here (their spectra along ``a``), the law's equivariance is the declarer's to
know. Newton from a start in the subspace stays in it on the full equations too, so the
restriction changes the cost, not the solution.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from .fourier import TorusBasis

__all__ = ["HarmonicSystem", "HalfTurn"]


@dataclass(frozen=True)
class HalfTurn:
    """The symmetry ``u_i(theta + pi e_angle) = signs_i u_i(theta)`` (module docstring)."""

    angle: int
    signs: tuple

    def __post_init__(self):
        signs = tuple(int(s) for s in self.signs)
        if any(s not in (-1, 1) for s in signs):
            raise ModelError(f"HalfTurn signs must be +1 or -1, got {self.signs!r}")
        object.__setattr__(self, "signs", signs)
        object.__setattr__(self, "angle", int(self.angle))

    def mask(self, basis: TorusBasis) -> np.ndarray:
        """Which coefficients (n, nc) the invariant subspace holds."""
        k = basis.harmonics[:, self.angle]
        parity = np.where(k % 2 == 0, 1, -1)
        layout = np.concatenate([[1] if basis.mean else [], parity, parity])
        return np.asarray(self.signs)[:, None] * layout[None, :] == 1

    def contains(self, basis: TorusBasis, coefficients, rtol: float = 1e-9) -> bool:
        """``coefficients`` (n, nc) lie in the invariant subspace (to ``rtol`` of their
        largest)."""
        x = np.asarray(coefficients, dtype=float)
        out = ~self.mask(basis)
        scale = float(np.max(np.abs(x), initial=0.0))
        return scale > 0.0 and float(np.max(np.abs(x[out]), initial=0.0)) <= rtol * scale

    def holds(self, linear, forcing, grid, rtol: float = 1e-12) -> bool:
        """``P_j`` and ``g`` (as :class:`HarmonicSystem` holds them) are equivariant: every
        entry's harmonics along the angle have the parity its signs allow."""
        s = np.asarray(self.signs)
        pair = s[:, None] * s[None, :]
        for p in (q for row in linear for q in row):
            if not self._parity_ok(p, pair, grid, rtol):
                return False
        return all(self._parity_ok(g, s, grid, rtol) for g in forcing)

    def _parity_ok(self, p, signs, grid, rtol) -> bool:
        scale = max(float(np.max(np.abs(p), initial=0.0)), 1e-300)
        if p.ndim == signs.ndim:                                # constant
            return float(np.max(np.abs(p[signs < 0]), initial=0.0)) <= rtol * scale
        n = grid[self.angle]
        if n % 2 == 0:
            # the half-turn is a shift by n / 2 points, which multiplies the discrete mode
            # q by (-1)^q: the samples themselves, no transform
            turned = np.roll(p, n // 2, axis=self.angle)
            return float(np.max(np.abs(turned - signs * p), initial=0.0)) <= rtol * scale
        spec = np.fft.fft(p, axis=self.angle)
        spec = np.moveaxis(np.abs(spec), self.angle, 0) / n     # (n, ..., entry)
        q = np.arange(n)
        k = np.where(q <= n // 2, q, q - n)
        even = (k % 2 == 0).reshape((n,) + (1,) * (spec.ndim - 1))
        wrong = np.where(even, signs < 0, signs > 0)            # the parity not allowed
        return float(np.max(spec * wrong, initial=0.0)) <= rtol * scale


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
    symmetry : HalfTurn, optional
        A half-turn symmetry of the equations: solved on its invariant subspace.
    """

    basis: TorusBasis
    linear: tuple
    nonlinear: object = None
    nonlinear_signals: tuple = ()
    forcing: tuple = ()
    parameter_angles: tuple = ()
    symmetry: HalfTurn | None = None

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
        sym = self.symmetry
        if sym is not None:
            if not isinstance(sym, HalfTurn) or len(sym.signs) != n or \
                    not 0 <= sym.angle < len(grid):
                raise ModelError(f"symmetry must be a HalfTurn of {n} signs on one of the "
                                 f"{len(grid)} angles, got {sym!r}")
            if not sym.holds(lin, forcing, grid):
                raise ModelError(f"the linear part or the forcing is not equivariant under "
                                 f"{sym!r}")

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
        kept = self.__dict__.setdefault("_coupled", {})    # frozen: computed once per rtol
        if rtol not in kept:
            kept[rtol] = self._coupled_angles(rtol)
        return kept[rtol]

    def _coupled_angles(self, rtol):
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
