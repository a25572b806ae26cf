"""Singular points of a two-parameter problem ``G(x, lam) = 0``, solved directly.

Generic machinery (house style, habit 4): nothing here knows about rotors. For
``G: R^m x R -> R^k`` (typically ``m = k + 1``: at fixed ``lam`` the solutions
form curves in x), a *singular point* is a solution where ``G_x`` (k x m) loses
rank. Where two solution curves cross (a simple bifurcation point) or touch,
and as ``lam`` passes the critical value they reconnect, is such a point; it
has codimension one in ``lam``, and is the regular solution of the extended
system

    G(x, lam) = 0,   G_x(x, lam)^T psi = 0,   (psi . psi - 1) / 2 = 0,

``k + m + 1`` equations in the ``m + 1 + k`` unknowns ``(x, lam, psi)``, with
``psi`` the unit left null vector of ``G_x`` (Seydel, *Practical Bifurcation
and Stability Analysis*, 3rd ed., Sec. 5.5, the "branching system" of Eq. 5.21;
Keller 1977). It is solved by :func:`groundres.numerics.newton`. The caller
supplies ``G`` and ``G_x``; ``G_lam`` and the second derivatives in the
Jacobian of the extended system, ``(d G_x / d z_j)^T psi``, are central
differences of ``G`` and ``G_x`` (2 (m + 1) evaluations per iteration).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..status import Status
from .newton import newton

__all__ = ["SingularPointResult", "extended_system", "left_null_vector", "singular_point"]


@dataclass(frozen=True)
class SingularPointResult:
    """The outcome of :func:`singular_point`.

    Attributes
    ----------
    x : ndarray, shape (m,)
        The singular point (last iterate when not ``success``).
    lam : float
        The second parameter there.
    psi : ndarray, shape (k,)
        Unit left null vector of ``G_x``.
    singular_values : ndarray, shape (k,)
        Singular values of ``G_x`` at ``(x, lam)``, descending: the last one ~0.
    success : bool
    status : Status
    message : str
    iterations : int
        Newton iterations.
    residual : float
        ``max |extended system|`` at the returned point.
    """

    x: np.ndarray = field(repr=False)
    lam: float
    psi: np.ndarray = field(repr=False)
    singular_values: np.ndarray = field(repr=False)
    success: bool
    status: Status
    message: str
    iterations: int
    residual: float

    def to_dict(self) -> dict:
        return {"x": self.x.tolist(), "lam": self.lam, "psi": self.psi.tolist(),
                "singular_values": self.singular_values.tolist(), "success": self.success,
                "status": self.status.code, "message": self.message,
                "iterations": self.iterations, "residual": self.residual}


def left_null_vector(jac_x) -> tuple[np.ndarray, np.ndarray]:
    """Left singular vector of the smallest singular value of ``jac_x`` (k, m), and all of them."""
    u, s, _ = np.linalg.svd(np.atleast_2d(np.asarray(jac_x, dtype=float)))
    return u[:, -1], s


def extended_system(fun, m: int, *, h: float = 1e-6):
    """``F(z) -> (H, dH/dz)`` of the extended system in ``z = (x (m), lam, psi (k))``.

    ``fun(x, lam) -> (G (k,), G_x (k, m))``. Finite-difference steps are
    ``h (1 + |z_j|)``.
    """
    def split(z):
        return z[:m], float(z[m]), z[m + 1:]

    def full(z):
        z = np.asarray(z, dtype=float)
        x, lam, psi = split(z)
        g, gx = (np.asarray(a, dtype=float) for a in fun(x, lam))
        k = g.size
        if not (np.all(np.isfinite(g)) and np.all(np.isfinite(gx))):
            return np.full(k + m + 1, np.nan), np.full((k + m + 1, m + 1 + k), np.nan)
        res = np.concatenate([g, gx.T @ psi, [0.5 * (psi @ psi - 1.0)]])
        jm = np.zeros((k + m + 1, m + 1 + k))
        jm[:k, :m] = gx
        jm[k:k + m, m + 1:] = gx.T
        jm[k + m, m + 1:] = psi
        for j in range(m + 1):          # columns x_j and lam: differences of G and G_x
            step = h * (1.0 + abs(z[j]))
            up, dn = z[:m + 1].copy(), z[:m + 1].copy()
            up[j] += step
            dn[j] -= step
            gp, gxp = fun(up[:m], float(up[m]))
            gm, gxm = fun(dn[:m], float(dn[m]))
            dgx = (np.asarray(gxp, dtype=float) - np.asarray(gxm, dtype=float)) / (2 * step)
            if j == m:
                jm[:k, m] = (np.asarray(gp, dtype=float) - np.asarray(gm, dtype=float)) \
                    / (2 * step)
            jm[k:k + m, j] = dgx.T @ psi
        return res, jm

    return full


def singular_point(fun, x0, lam0, psi0=None, *, h: float = 1e-6, xtol: float = 1e-10,
                   ftol: float = 1e-11, maxiter: int = 30,
                   max_relative_step: float | None = None) -> SingularPointResult:
    """Newton's method for a singular point of ``G(x, lam) = 0`` (module docstring).

    Parameters
    ----------
    fun : callable
        ``fun(x, lam) -> (G, G_x)``, shapes ``(k,)`` and ``(k, m)``; non-finite
        values mark a point outside the domain.
    x0 : array_like, shape (m,)
        Start, near a solution curve of ``G(., lam0)`` close to its singular point.
    lam0 : float
        Start of the second parameter.
    psi0 : array_like, shape (k,), optional
        Start of the left null vector; by default the left singular vector of
        the smallest singular value of ``G_x(x0, lam0)`` (:func:`left_null_vector`).
    h : float
        Relative finite-difference step for ``G_lam`` and the derivatives of ``G_x``.
    xtol, ftol, maxiter, max_relative_step
        Passed to :func:`groundres.numerics.newton` (relative step, max-norm
        residual of the extended system, iterations, damping).

    Returns
    -------
    SingularPointResult
    """
    x0 = np.asarray(x0, dtype=float)
    m = x0.size
    if psi0 is None:
        psi0, _ = left_null_vector(fun(x0, float(lam0))[1])
    psi0 = np.asarray(psi0, dtype=float)
    psi0 = psi0 / np.linalg.norm(psi0)
    z0 = np.concatenate([x0, [float(lam0)], psi0])
    full = extended_system(fun, m, h=h)
    with np.errstate(over="ignore", invalid="ignore"):
        sol = newton(full, z0, True, xtol=xtol, ftol=ftol, maxiter=maxiter,
                     max_relative_step=max_relative_step)
    x, lam, psi = sol.x[:m], float(sol.x[m]), sol.x[m + 1:]
    gx = fun(x, lam)[1]
    _, s = left_null_vector(gx) if np.all(np.isfinite(gx)) else (None, np.full(psi.size,
                                                                               np.nan))
    message = sol.message if sol.success else f"Newton on the extended system: {sol.message}"
    return SingularPointResult(x=x.copy(), lam=lam, psi=psi / np.linalg.norm(psi),
                               singular_values=np.asarray(s), success=sol.success,
                               status=sol.status, message=message,
                               iterations=sol.iterations, residual=sol.residual)
