"""Harmonic balance on a d-torus: Newton's method on the projected equations, with one phase
condition per free frequency, and the solution.

The equations are :mod:`groundres.numerics.harmonic_equations` (Eq. 1 there: linear
coefficients exact in the frequency domain, the nonlinear law through the alternating
frequency-time scheme, condensed onto the nonlinear signals; Krack & Gross, *Harmonic
Balance for Nonlinear Vibration Problems*, 2019, Ch. 2-3). The ``free`` base frequencies
are unknown (self-excited: autonomous directions); the solution family is then
``u(theta + c e_i)``, and one **phase condition** per free angle i fixes c: the sine
coefficient of the harmonic ``e_i`` of one nonlinear signal vanishes (the start is shifted
to satisfy it, :func:`align_phase`). Newton's method is
:func:`groundres.numerics.newton.newton` on the unknowns scaled to O(1) (coefficients by the
start's largest, frequencies by their start values), with its line search.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..status import Outcome, Status
from .fourier import TorusBasis
from .harmonic_equations import HarmonicEquations
from .harmonic_system import HarmonicSystem
from .newton import newton

__all__ = ["HarmonicSolution", "harmonic_balance", "align_phase"]


@dataclass(frozen=True)
class HarmonicSolution(Outcome):
    """A harmonic-balance solution of a :class:`HarmonicSystem`.

    Attributes
    ----------
    system : HarmonicSystem
    coefficients : ndarray, shape (n, n_coefficients)
        Every signal's Fourier coefficients (basis layout).
    frequencies : ndarray, shape (d,)
        The base frequencies (the free ones solved for).
    parameter : float
    free : tuple of int
        The angles whose frequency was unknown.
    status : Status
        Newton's outcome (``FAILED`` when it converged onto ``u = 0``).
    iterations : int
    residual : float
        ``max |R|`` over the projected equations, relative to the largest linear force.
    message : str
        What happened: the status's message, or for a failure what failed (Newton's
        outcome with its residual, or the trivial solution).
    """

    system: HarmonicSystem = field(repr=False)
    coefficients: np.ndarray = field(repr=False)
    frequencies: np.ndarray
    parameter: float
    free: tuple
    status: Status
    iterations: int
    residual: float
    message: str = ""

    def __post_init__(self):
        if not self.message:
            object.__setattr__(self, "message", self.status.message)

    @property
    def basis(self) -> TorusBasis:
        return self.system.basis


def align_phase(basis, x, angle: int, pos_b: int, nc: int) -> np.ndarray:
    """Shift the series ``x`` (kept signals, (k, nc)) along ``angle`` so that the sine
    coefficient at flat position ``pos_b`` of ``x`` (:meth:`HarmonicEquations.full_position`
    of the :meth:`~HarmonicEquations.phase_position`)
    vanishes and its cosine partner is positive."""
    h = (pos_b % nc) - int(basis.mean) - basis.n_harmonics
    row = pos_b // nc
    m, kk = int(basis.mean), basis.n_harmonics
    a, b = x[row, m + h], x[row, m + kk + h]
    c = np.arctan2(b, a)                    # a cos + b sin = r cos(theta - c)
    k = basis.harmonics[:, angle]
    ca, sa = np.cos(k * c), np.sin(k * c)
    xa, xb = x[:, m:m + kk].copy(), x[:, m + kk:].copy()
    out = x.copy()
    out[:, m:m + kk] = xa * ca + xb * sa
    out[:, m + kk:] = -xa * sa + xb * ca
    return out


def harmonic_balance(system: HarmonicSystem, coefficients, frequencies, *, free=(),
                     parameter: float = 0.0, phase=None, tol: float = 1e-10,
                     maxiter: int = 40, equations: HarmonicEquations | None = None
                     ) -> HarmonicSolution:
    """Solve the harmonic-balance equations of ``system`` by Newton's method.

    Parameters
    ----------
    system : HarmonicSystem
    coefficients : array_like, shape (n, nc)
        Start (every signal; only the kept ones are used).
    frequencies : array_like, shape (d,)
        Base frequencies; the ``free`` ones are initial guesses, those of the parameter
        angles are replaced by ``parameter``.
    free : tuple of int
        Angles with an unknown frequency (one phase condition each).
    phase : tuple of int, optional
        Per free angle, the kept signal whose ``e_i`` sine coefficient is fixed to zero.
    tol : float
        Newton step tolerance on the scaled unknowns (max norm).

    Returns
    -------
    HarmonicSolution
    """
    eq = HarmonicEquations(system) if equations is None else equations
    free = tuple(int(i) for i in free)
    omega = np.array(frequencies, dtype=float)
    for i in system.parameter_angles:
        omega[i] = parameter
    x, positions = _aligned_start(eq, coefficients, free, phase)
    xs = max(float(np.max(np.abs(x))), 1e-300)
    ws = np.array([max(abs(omega[i]), 1e-300) for i in free])

    def fun(z):
        omega[list(free)] = z[eq.size:] * ws
        r, jx, dw, _ = eq.evaluate(z[:eq.size] * xs, omega, parameter, angles=free,
                                   parameter=False)
        jac = np.zeros((z.size, z.size))
        np.multiply(jx, xs, out=jac[:eq.size, :eq.size])
        for c, (i, w) in enumerate(zip(free, ws)):
            jac[:eq.size, eq.size + c] = dw[i] * w
        jac[eq.size + np.arange(len(free)), positions] = 1.0      # the phase conditions
        return np.concatenate([r, z[positions]]), jac

    z0 = np.concatenate([eq.pack(x) / xs, omega[list(free)] / ws])
    res = newton(fun, z0, True, xtol=tol, maxiter=maxiter, line_search=True)
    omega[list(free)] = res.x[eq.size:] * ws
    return _solution(eq, res, res.x[:eq.size] * xs, omega, parameter, free, xs)


def _aligned_start(eq, coefficients, free, phase):
    """The kept signals' start, shifted to satisfy the phase conditions, and the phase
    coefficients' positions."""
    b = eq.system.basis
    x = np.asarray(coefficients, dtype=float)[list(eq.system.kept)]
    positions = []
    for j, i in enumerate(free):
        pos = eq.phase_position(eq.pack(x), i, None if phase is None else phase[j])
        x = align_phase(b, x, i, eq.full_position(pos), b.n_coefficients)
        positions.append(pos)
    return x, positions


def _solution(eq, res, xn, omega, parameter, free, xs) -> HarmonicSolution:
    """The result of Newton's ``res``: its status checked against the residual's round-off
    floor (a stalled line search at 1e-11 is converged) and against ``u = 0``."""
    r, *_ = eq.evaluate(xn, omega, parameter, jacobian=False, angles=(), parameter=False)
    s = eq.condensed(omega, parameter, (), False)[0]
    scale = max(float(np.max(np.abs(s @ xn))), 1e-300)
    status, residual = res.status, float(np.max(np.abs(r)) / scale)
    message = ""
    if status in (Status.STALLED, Status.MAX_ITERATIONS) and np.all(np.isfinite(r)) and \
            float(np.max(np.abs(r))) <= 1e-11 * scale:
        status = Status.CONVERGED
    if status.success and float(np.max(np.abs(xn))) < 1e-8 * xs:
        status = Status.FAILED               # the trivial solution u = 0
        message = ("Newton converged onto the trivial solution (every coefficient below "
                   "1e-8 of the start's): no steady state from this start")
    elif not status.success:
        message = (f"Newton did not converge ({status.code}: {res.message}); relative "
                   f"residual {residual:.3g} after {res.iterations} iterations")
    return HarmonicSolution(system=eq.system, coefficients=eq.recover(xn, omega, parameter),
                            frequencies=omega.copy(), parameter=float(parameter), free=free,
                            status=status, iterations=res.iterations, residual=residual,
                            message=message)
