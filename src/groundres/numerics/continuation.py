"""Generic pseudo-arclength continuation of a curve ``F(u) = 0``, ``F: R^(n+1) -> R^n``.

The module knows nothing of rotors (house style, habit 4): it takes a residual,
optionally its Jacobian, and traces the one-dimensional solution set through
folds. The method is Keller's pseudo-arclength continuation (H. B. Keller,
"Numerical solution of bifurcation and nonlinear eigenvalue problems", 1977;
E. L. Allgower and K. Georg, *Introduction to Numerical Continuation Methods*,
ch. 2 and 9):

* tangent ``t`` = unit null vector of ``J(u)`` (shape ``(n, n+1)``), oriented
  to keep ``t_old . t_new > 0``;
* predictor ``u_p = u + ds t``; corrector: Newton on the bordered system
  ``F(u) = 0, t . (u - u_p) = 0``;
* step-size control from the number of Newton iterations (and a turning-angle
  limit so the corrector never jumps to a neighbouring branch);
* a fold of the parameter ``lambda = u[param_index]`` shows as a sign change of
  ``t[param_index]``; it is then located by Newton on the minimally augmented
  system ``F(u) = 0, g(u) = 0`` where ``g`` is the bordered-matrix singularity
  function of ``J_x`` (Govaerts, *Numerical Methods for Bifurcations of Dynamical
  Equilibria*, SIAM 2000, sec. 3.4): ``[[J_x, b], [c^T, 0]] [v; g] = [0; 1]``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..status import Outcome, Status
from .newton import fd_jacobian, newton

__all__ = ["pseudo_arclength", "ContinuationResult", "Fold", "newton_corrector"]



@dataclass(frozen=True)
class Fold(Outcome):
    """A fold (turning point) of the parameter ``u[param_index]`` along the curve.

    Attributes
    ----------
    point : ndarray, shape (n+1,)
        The fold, solved by Newton on the minimally augmented system.
    index : int
        The fold lies between ``points[index]`` and ``points[index + 1]``.
    parameter : float
        ``point[param_index]``.
    status : Status
        ``CONVERGED`` when the augmented Newton iteration converged, else ``FAILED``.
    success, message : bool, str
        Derived from ``status``.
    residual : float
        ``max |F(point)|`` at the returned point.
    """

    point: np.ndarray = field(repr=False)
    index: int
    parameter: float
    status: Status
    residual: float

    def to_dict(self) -> dict:
        return {"point": self.point.tolist(), "index": self.index,
                "parameter": self.parameter, "success": self.success,
                "residual": self.residual}


@dataclass(frozen=True)
class ContinuationResult:
    """The traced curve.

    Attributes
    ----------
    points, tangents : ndarray, shape (m, n+1)
        Points on the curve in arclength order and their unit tangents.
    folds : tuple of Fold
        Folds of ``u[param_index]`` met on the way, in order.
    success : bool
        True when the curve was traced without a solver failure (status
        ``BOUNDS``, ``CLOSED`` or ``STEP_BUDGET``).
    status : Status
        ``BOUNDS``, ``CLOSED``, ``STEP_BUDGET``, ``STEP_TOO_SMALL``, ``START_FAILED``
        or ``SINGULAR``.
    message : str
        Human-readable reason for stopping.
    """

    points: np.ndarray = field(repr=False)
    tangents: np.ndarray = field(repr=False)
    folds: tuple
    success: bool
    status: Status
    message: str

    def to_dict(self) -> dict:
        return {"points": self.points.tolist(), "tangents": self.tangents.tolist(),
                "folds": [f.to_dict() for f in self.folds], "success": self.success,
                "status": self.status.code, "message": self.message}


def _tangent(jac_u: np.ndarray) -> tuple[np.ndarray, float]:
    """Unit null vector of ``J`` (n, n+1) and ``sigma_min / sigma_max`` (0: rank < n)."""
    _, s, vt = np.linalg.svd(jac_u)
    ratio = s[-1] / s[0] if s.size and s[0] > 0 else 0.0
    return vt[-1], ratio


def _next_tangent(jac_u: np.ndarray, previous: np.ndarray) -> np.ndarray:
    """Unit null vector of ``J`` (n, n+1) near ``previous``: the bordered system
    ``[J; previous] t = [0; 1]`` (one LU, an order cheaper than the SVD of
    :func:`_tangent`, which it falls back to where the bordered matrix is singular)."""
    n = jac_u.shape[0]
    rhs = np.zeros(n + 1)
    rhs[-1] = 1.0
    try:
        with np.errstate(all="ignore"):
            t = np.linalg.solve(np.vstack([jac_u, previous]), rhs)
    except np.linalg.LinAlgError:
        t = None
    if t is None or not np.all(np.isfinite(t)):
        return _tangent(jac_u)[0]
    return t / np.linalg.norm(t)


def newton_corrector(residual, jacobian, u, *, tangent=None, anchor=None, tol=1e-10,
                     max_iter=12):
    """Newton onto the curve; returns ``(u, converged, iterations)``.

    Without ``tangent`` the correction is the minimum-norm (Moore-Penrose)
    step; with it the bordering row ``tangent . (u - anchor) = 0`` closes the
    system (Keller's pseudo-arclength equation). :func:`groundres.numerics.newton`
    does the iteration (converged: step or residual below ``tol``).
    """
    if tangent is None:
        fun, jac = residual, jacobian
    else:
        def fun(v):
            return np.concatenate([np.asarray(residual(v), dtype=float),
                                   [tangent @ (v - anchor)]])

        def jac(v):
            return np.vstack([jacobian(v), tangent])
    with np.errstate(over="ignore", invalid="ignore"):   # a diverging step is a failure
        res = newton(fun, u, jac, xtol=tol, ftol=tol, maxiter=max_iter)
    return res.x, res.success, res.iterations


def _orient(t, reference=None, direction=None, param_index=-1):
    if reference is not None:
        return t if t @ reference >= 0 else -t
    if direction is None:
        return t
    d = np.asarray(direction, dtype=float)
    sign = t[param_index] * float(d) if d.ndim == 0 else t @ d
    return t if sign >= 0 else -t


# -- fold location (minimally augmented system) ---------------------------------------
def _augmented_jacobian(jacobian, z, p, b, c):
    """``(J, g, grad g)``: the Jacobian, the singularity function and its gradient
    ``g_z = -w^T (J_x)_z v`` (Govaerts 2000, Sec. 3.4; ``w`` from the transposed bordered
    system), the second derivative by one central difference of J along ``v`` (J's
    derivative along v is ``(J_x)_z v`` by the symmetry of second derivatives): two
    Jacobians instead of a finite-difference Jacobian of the whole augmented system."""
    jz = np.asarray(jacobian(z), dtype=float)
    jx = np.delete(jz, p, axis=1)
    n = jx.shape[0]
    border = np.zeros((n + 1, n + 1))
    border[:n, :n], border[:n, n], border[n, :n] = jx, b, c
    rhs = np.zeros(n + 1)
    rhs[n] = 1.0
    vg, wh = np.linalg.solve(border, rhs), np.linalg.solve(border.T, rhs)
    v = np.insert(vg[:n], p, 0.0)
    eps = 1e-7 * (1.0 + float(np.max(np.abs(z)))) / max(float(np.max(np.abs(v))), 1e-300)
    grad = -(wh[:n] @ (np.asarray(jacobian(z + eps * v), dtype=float)
                       - np.asarray(jacobian(z - eps * v), dtype=float))) / (2.0 * eps)
    return jz, float(vg[n]), grad


def _locate_fold(residual, jacobian, ua, ub, ta, tb, p, tol):
    """Newton on ``F(u) = 0, g(u) = 0`` from the interpolated sign change of ``t[p]``."""
    w = ta[p] / (ta[p] - tb[p])
    u = (1.0 - w) * ua + w * ub
    u_svd, _, vt = np.linalg.svd(np.delete(jacobian(u), p, axis=1))
    b, c = u_svd[:, -1], vt[-1]

    def augmented(z):
        jz, g, grad = _augmented_jacobian(jacobian, z, p, b, c)
        return (np.concatenate([np.asarray(residual(z), dtype=float), [g]]),
                np.vstack([jz, grad]))

    res = newton(augmented, u, True, xtol=max(tol, 1e-13), maxiter=30)
    u = res.x
    ok = bool(res.success and np.all(np.isfinite(u)))
    if not ok and np.all(np.isfinite(u)):
        # the steps stopped short of xtol at the round-off floor of the singularity
        # function's differenced second derivative, the equations holding to 1e-16 and
        # 5e-14 (hammond1974_failed's equivalent fold at 32.754 rad/s: 'failed' there, and
        # 'converged' to the same speed to 1e-13 from another seed): converged
        ok = float(np.max(np.abs(augmented(u)[0]))) <= 10.0 * max(tol, 1e-13)
    return u, ok, float(np.max(np.abs(residual(u))))


def _land_on_bound(residual, jacobian, ua, ub, p, value, tol):
    """The curve point with ``u[p] = value`` between ``ua`` (inside) and ``ub`` (outside)."""
    w = (value - ua[p]) / (ub[p] - ua[p])
    guess = (1.0 - w) * ua + w * ub
    e = np.zeros(ua.size)
    e[p] = 1.0
    u, ok, _ = newton_corrector(residual, jacobian, guess, tangent=e,
                                anchor=np.where(e > 0, value, 0.0), tol=tol)
    return u if ok else None


# -- the continuation loop -------------------------------------------------------------
def pseudo_arclength(residual, u0, *, jacobian=None, direction=None, ds=0.05, ds_min=1e-7,
                     ds_max=0.5, max_steps=1000, param_index=-1, bounds=None,
                     tol=1e-10) -> ContinuationResult:
    """Trace the curve ``residual(u) = 0`` from near ``u0`` by pseudo-arclength steps.

    Parameters
    ----------
    residual : callable
        ``residual(u) -> (n,)`` for ``u`` of shape ``(n+1,)``.
    u0 : array_like, shape (n+1,)
        A point near the curve; it is corrected first (minimum-norm Newton).
    jacobian : callable, optional
        ``jacobian(u) -> (n, n+1)``; central finite differences if None.
    direction : float or array_like, optional
        Initial orientation: a number whose sign is that of ``d u[param_index]``,
        or a vector the initial tangent must have a positive projection on.
    ds, ds_min, ds_max : float
        Initial, smallest and largest arclength step.
    max_steps : int
        Maximum number of accepted steps.
    param_index : int
        The component treated as the parameter (folds and bounds refer to it).
    bounds : (float, float), optional
        Stop when ``u[param_index]`` leaves ``[lo, hi]``; the last point is put
        exactly on the bound.
    tol : float
        Newton tolerance on ``max |F|`` (or on the relative step).

    Returns
    -------
    ContinuationResult
    """
    jac = fd_jacobian(residual, 6e-6) if jacobian is None else jacobian
    u0 = np.asarray(u0, dtype=float)
    p = param_index % u0.size
    u, ok, _ = newton_corrector(residual, jac, u0, tol=tol)
    if not ok:
        return _result([u], [np.zeros_like(u)], [], Status.START_FAILED)
    t, ratio = _tangent(jac(u))
    if ratio <= 1e-13:                  # rank < n: a singular point, no unique tangent
        return _result([u], [t], [], Status.SINGULAR)
    t = _orient(t, direction=direction, param_index=p)
    state = _Trace(residual, jac, p, bounds, tol, ds, ds_min, ds_max)
    return state.run(u, t, max_steps)


def _result(points, tangents, folds, status):
    return ContinuationResult(points=np.array(points), tangents=np.array(tangents),
                              folds=tuple(folds), success=status.success, status=status,
                              message=status.message)


def _passes_start(u0, t0, u_prev, u_new, t_new, length):
    """True when the last step crossed the start point going the same way (a loop)."""
    before, after = t0 @ (u_prev - u0), t0 @ (u_new - u0)
    return (before < 0 <= after and t_new @ t0 > 0.9
            and np.linalg.norm(u_new - u0) < length)


class _Trace:
    """Mutable state of one continuation run (private; the result is frozen)."""

    _MIN_COS = 0.95     # largest accepted turn of the tangent per step, ~18 degrees

    def __init__(self, residual, jac, p, bounds, tol, ds, ds_min, ds_max):
        self.residual, self.jac, self.p, self.tol = residual, jac, p, tol
        self.bounds = None if bounds is None else (float(bounds[0]), float(bounds[1]))
        self.ds, self.ds_min, self.ds_max = float(ds), float(ds_min), float(ds_max)

    def run(self, u, t, max_steps):
        points, tangents, folds = [u], [t], []
        arclength, status = 0.0, Status.STEP_BUDGET
        for _ in range(max_steps):
            step = self._step(points[-1], tangents[-1])
            if step is None:
                status = Status.STEP_TOO_SMALL
                break
            u_new, t_new, length = step
            t_old = tangents[-1]
            if t_old[self.p] * t_new[self.p] < 0:
                folds.append(self._fold(points[-1], u_new, t_old, t_new, len(points) - 1))
            if self._outside(u_new):
                landed = self._land(points[-1], u_new)
                # a start on the bound itself lands where it is: no second copy of it
                if landed is not None and not np.array_equal(landed, points[-1]):
                    points.append(landed)
                    tangents.append(t_new)
                status = Status.BOUNDS
                break
            u_prev = points[-1]
            points.append(u_new)
            tangents.append(t_new)
            arclength += length
            if arclength > 4 * length and _passes_start(points[0], tangents[0], u_prev,
                                                        u_new, t_new, length):
                status = Status.CLOSED
                break
        folds = [f for f in folds if f.index < len(points) - 1 and not self._outside(f.point)]
        return _result(points, tangents, folds, status)

    def _step(self, u, t):
        ds = self.ds
        while ds >= self.ds_min:
            u_p = u + ds * t
            u_c, ok, iters = newton_corrector(self.residual, self.jac, u_p, tangent=t,
                                              anchor=u_p, tol=self.tol)
            if ok and np.linalg.norm(u_c - u_p) <= ds:
                t_new = _orient(_next_tangent(self.jac(u_c), t), reference=t)
                if t_new @ t >= self._MIN_COS:
                    factor = 1.5 if iters <= 2 else (1.0 if iters <= 4 else 0.6)
                    self.ds = min(ds * factor, self.ds_max)
                    return u_c, t_new, float(np.linalg.norm(u_c - u))
            ds *= 0.5
        return None

    def _outside(self, u):
        return self.bounds is not None and not (
            self.bounds[0] <= u[self.p] <= self.bounds[1])

    def _land(self, inside, outside):
        lo, hi = self.bounds
        value = lo if outside[self.p] < lo else hi
        return _land_on_bound(self.residual, self.jac, inside, outside, self.p, value, self.tol)

    def _fold(self, ua, ub, ta, tb, index):
        u, ok, res = _locate_fold(self.residual, self.jac, ua, ub, ta, tb, self.p, self.tol)
        return Fold(point=u, index=index, parameter=float(u[self.p]),
                    status=Status.CONVERGED if ok else Status.FAILED, residual=res)
