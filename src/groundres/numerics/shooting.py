"""Single shooting for periodic orbits of autonomous ODEs, and their Floquet multipliers.

Generic machinery (house style, habit 4): nothing here knows about rotors. An
autonomous system ``y' = f(y, p)`` with Jacobian ``J = df/dy`` and parameter
derivative ``df/dp`` is integrated together with its variational equations

    Phi' = J(y, p) Phi,          Phi(0) = I,
    s'   = J(y, p) s + df/dp,    s(0) = 0,

(Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., Sec. 7.3), so the
flow returns ``y(T)``, the monodromy ``Phi(T)`` and ``dy(T)/dp``. A periodic orbit
solves the shooting equations

    r(y0, T) = y(T; y0) - y0 = 0,     y0[k] = value   (phase condition),

``n + 1`` equations in ``n + 1`` unknowns at fixed p, or ``n + 1`` in ``n + 2`` for
continuation in p. Their Jacobian is ``[[Phi - I, f(y(T)), dy/dp], [e_k, 0, 0]]``.
The eigenvalues of ``Phi(T)`` are the Floquet multipliers; one of them is exactly 1
(eigenvector ``f(y0)``, the phase shift along the orbit) and is excluded from the
stability verdict.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from scipy.integrate import solve_ivp

from ..status import Status
from .newton import newton

__all__ = ["FlowResult", "variational_flow", "shooting_residual", "solve_orbit",
           "ShootingResult", "floquet_split", "FloquetSplit"]


@dataclass(frozen=True)
class FlowResult:
    """The flow over one period guess: state, monodromy and parameter sensitivity.

    ``status``: ``END_REACHED``, or ``FAILED`` when scipy's integrator stopped
    (its message in ``message``).
    """

    y_end: np.ndarray
    monodromy: np.ndarray
    dy_dp: np.ndarray
    f_end: np.ndarray
    status: Status
    message: str

    @property
    def success(self) -> bool:
        return self.status.success


def variational_flow(fun, jac, dfdp, *, rtol=1e-11, atol=1e-12):
    """A flow ``flow(y0, T, p) -> FlowResult`` of ``y' = fun(y, p)`` with variations.

    Parameters
    ----------
    fun, jac, dfdp : callable
        ``fun(y, p) -> (n,)``, ``jac(y, p) -> (n, n)``, ``dfdp(y, p) -> (n,)``.
    rtol, atol : float
        Tolerances of scipy's DOP853 on the augmented ``n + n^2 + n`` system.
    """
    def rhs(_t, z, n, p):
        y = z[:n]
        jm = jac(y, p)
        phi = z[n:n + n * n].reshape(n, n)
        s = z[n + n * n:]
        return np.concatenate([fun(y, p), (jm @ phi).ravel(), jm @ s + dfdp(y, p)])

    def flow(y0, period, p) -> FlowResult:
        y0 = np.asarray(y0, dtype=float)
        n = y0.size
        z0 = np.concatenate([y0, np.eye(n).ravel(), np.zeros(n)])
        sol = solve_ivp(rhs, (0.0, float(period)), z0, method="DOP853", rtol=rtol,
                        atol=atol, args=(n, p))
        z = sol.y[:, -1]
        y = z[:n]
        return FlowResult(y_end=y, monodromy=z[n:n + n * n].reshape(n, n),
                          dy_dp=z[n + n * n:], f_end=np.asarray(fun(y, p), dtype=float),
                          status=Status.END_REACHED if sol.success else Status.FAILED,
                          message=str(sol.message))

    return flow


def shooting_residual(flow, u, phase_index: int, phase_value: float = 0.0):
    """Residual (n + 1,) and Jacobian (n + 1, n + 2) of the shooting equations.

    ``u = (y0 (n), T, p)``; the phase condition is ``y0[phase_index] = phase_value``.
    """
    u = np.asarray(u, dtype=float)
    n = u.size - 2
    y0, period, p = u[:n], u[n], u[n + 1]
    res = flow(y0, period, p)
    r = np.concatenate([res.y_end - y0, [y0[phase_index] - phase_value]])
    jm = np.zeros((n + 1, n + 2))
    jm[:n, :n] = res.monodromy - np.eye(n)
    jm[:n, n] = res.f_end
    jm[:n, n + 1] = res.dy_dp
    jm[n, phase_index] = 1.0
    return r, jm, res


@dataclass(frozen=True)
class ShootingResult:
    """Outcome of Newton's method on the shooting equations at fixed p."""

    y0: np.ndarray
    period: float
    p: float
    monodromy: np.ndarray = field(repr=False)
    residual_norm: float
    iterations: int
    success: bool
    status: Status
    message: str


def solve_orbit(flow, y0, period, p, *, phase_index: int, tol: float = 1e-10,
                max_iter: int = 25) -> ShootingResult:
    """Newton's method (:func:`groundres.numerics.newton`) for a periodic orbit at fixed ``p``.

    Unknowns ``(y0, T)``; the step is halved (up to 8 times) when it does not
    reduce the residual, and a step that would make the period non-positive is
    refused. Convergence: the residual below ``tol (1 + |y0|)`` (max norm).
    """
    u = np.concatenate([np.asarray(y0, dtype=float), [float(period), float(p)]])
    n = u.size - 2
    phase = float(u[phase_index])
    last = {}

    def fun(v):
        r, jm, res = shooting_residual(flow, np.concatenate([v, [u[n + 1]]]), phase_index,
                                       phase)
        last["flow"] = res
        if not res.success:
            return np.full(n + 1, np.nan), jm[:, :n + 1]
        return r, jm[:, :n + 1]

    scale = 1.0 + float(np.max(np.abs(u[:n])))
    sol = newton(fun, u[:n + 1], True, xtol=0.0, ftol=tol * scale, maxiter=max_iter,
                 admissible=lambda v: v[n] > 0, line_search=True)
    flow_res = last["flow"]
    message = sol.message
    if sol.status is Status.NONFINITE and not flow_res.success:
        message = f"integration failed: {flow_res.message}"
    elif sol.status is Status.MAX_ITERATIONS:
        message = f"no convergence in {max_iter} iterations"
    v = np.concatenate([sol.x, [u[n + 1]]])
    if sol.success:                          # the monodromy of the converged orbit
        fun(sol.x)
        flow_res = last["flow"]
    return ShootingResult(y0=v[:n].copy(), period=float(v[n]), p=float(v[n + 1]),
                          monodromy=flow_res.monodromy, residual_norm=float(sol.residual),
                          iterations=sol.iterations, success=sol.success,
                          status=sol.status, message=message)


class FloquetSplit(NamedTuple):
    """The Floquet multipliers split; unpacks as ``(trivial, others)``.

    ``trivial``: the phase-shift multiplier (complex, ideally 1); ``others``:
    the remaining ones by decreasing modulus, complex, shape (n - 1,).
    """

    trivial: complex
    others: np.ndarray


def floquet_split(monodromy, f0) -> FloquetSplit:
    """Split the Floquet multipliers into the trivial one and the others.

    The trivial multiplier belongs to the eigenvector most nearly parallel to
    the vector field ``f0 = f(y0)`` (``Phi f0 = f0`` exactly on a periodic orbit).

    Returns
    -------
    FloquetSplit
        ``trivial`` (complex): the multiplier identified as the phase-shift
        multiplier (ideally 1); ``others`` (complex, shape (n - 1,)): the
        remaining multipliers, by decreasing modulus.
    """
    mu, vec = np.linalg.eig(np.asarray(monodromy))
    f0 = np.asarray(f0, dtype=float)
    norm = np.linalg.norm(vec, axis=0) * max(np.linalg.norm(f0), 1e-300)
    align = np.abs(vec.conj().T @ f0) / norm
    # Among near-parallel candidates prefer the multiplier closest to 1.
    score = align - 1e-3 * np.abs(mu - 1.0)
    k = int(np.argmax(score))
    others = np.delete(mu, k)
    return FloquetSplit(complex(mu[k]), others[np.argsort(-np.abs(others))])
