"""Newton's method for ``F(x) = 0``, generic, with the safeguards its callers need.

One iteration solves ``J dx = -F`` (least squares, i.e. the minimum-norm step,
when J is not square: a point onto a curve ``F: R^(n+1) -> R^n``), then

* ``max_relative_step``: scales the step down so that no component moves by
  more than that fraction of ``max(|x_i|, step_floor)`` (a damped Newton);
* ``admissible``: halves the step until ``admissible(x + dx)`` holds (a domain
  such as ``X > 0``), up to 60 times, else ``Status.OUT_OF_DOMAIN``;
* ``line_search``: halves the step (up to 8 times) until ``max |F|`` decreases,
  else ``Status.STALLED``.

Convergence: the step is below ``xtol (1 + max |x|)`` (max norm) or the residual
below ``ftol`` (max norm). The result is a :class:`NewtonResult` with a
:class:`~groundres.status.Status`; nothing is raised for a failure. The module
knows nothing of rotors.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..status import Status

__all__ = ["NewtonResult", "newton", "fd_jacobian"]


@dataclass(frozen=True)
class NewtonResult:
    """The outcome of :func:`newton`.

    Attributes
    ----------
    x : ndarray
        The last iterate (the solution when ``success``).
    success : bool
    status : Status
        ``CONVERGED``, ``MAX_ITERATIONS``, ``SINGULAR``, ``OUT_OF_DOMAIN``,
        ``STALLED`` or ``NONFINITE``.
    message : str
    iterations : int
        Newton steps taken.
    residual : float
        ``max |F(x)|`` at the last iterate (NaN if it was not evaluated there).
    """

    x: np.ndarray = field(repr=False)
    success: bool
    status: Status
    message: str
    iterations: int
    residual: float

    def to_dict(self) -> dict:
        return {"x": np.asarray(self.x).tolist(), "success": self.success,
                "status": self.status.code, "message": self.message,
                "iterations": self.iterations, "residual": self.residual}


def fd_jacobian(fun, h: float = 1e-6, central: bool = True):
    """Finite-difference Jacobian of ``fun``, steps ``h (1 + |x_j|)``: central (error
    O(h^2), 2 n evaluations) or forward (error O(h), n evaluations given ``F(x)``, n + 1
    without). The callable is ``jac(x, f0=None)``; :func:`newton` passes the residual it
    holds."""
    def jac(x, f0=None):
        x = np.asarray(x, dtype=float)
        if not central and f0 is None:
            f0 = np.asarray(fun(x), dtype=float)
        cols = []
        for j in range(x.size):
            step = h * (1.0 + abs(x[j]))
            up, dn = x.copy(), x.copy()
            up[j] += step
            dn[j] -= step
            if central:
                cols.append((np.asarray(fun(up), dtype=float) -
                             np.asarray(fun(dn), dtype=float)) / (2.0 * step))
            else:
                cols.append((np.asarray(fun(up), dtype=float) - f0) / step)
        return np.column_stack(cols)
    jac.takes_residual = True
    return jac


def _result(x, status, iterations, residual, message=None) -> NewtonResult:
    return NewtonResult(x=np.asarray(x, dtype=float), success=status.success, status=status,
                        message=status.message if message is None else message,
                        iterations=int(iterations), residual=float(residual))


def _norm(f) -> float:
    return float(np.max(np.abs(f))) if np.size(f) else 0.0


def _evaluate(fun, jac, x):
    """``(F, J)``; ``jac=True`` means ``fun`` returns both (one evaluation)."""
    if jac is True:
        f, j = fun(x)
        return np.asarray(f, dtype=float), j
    return np.asarray(fun(x), dtype=float), None


def newton(fun, x0, jac=None, *, xtol: float = 1e-12, ftol: float = 0.0, maxiter: int = 50,
           admissible=None, max_relative_step: float | None = None, step_floor: float = 1e-3,
           line_search: bool = False, broyden: bool = False) -> NewtonResult:
    """Solve ``fun(x) = 0`` by Newton's method (module docstring).

    Parameters
    ----------
    fun : callable
        ``fun(x) -> (m,)``, or ``(F, J)`` when ``jac is True``.
    x0 : array_like, shape (n,)
    jac : callable, True or None
        ``jac(x) -> (m, n)``; ``True``: ``fun`` returns it; None: central differences.
    xtol, ftol : float
        Step tolerance (relative, max norm) and residual tolerance (max norm).
    maxiter : int
    admissible : callable, optional
        ``admissible(x) -> bool``; steps are halved to stay inside.
    max_relative_step : float, optional
        Largest move per component relative to ``max(|x_i|, step_floor)``.
    line_search : bool
        Halve the step until the residual decreases.
    broyden : bool
        After the first Jacobian, Broyden's rank-one updates from each step's change of the
        residual instead of a new Jacobian (one evaluation a step; a step that does not
        reduce the residual gets a new Jacobian).
    """
    x = np.array(x0, dtype=float)
    jac_fn = fd_jacobian(fun) if jac is None else jac
    given = getattr(jac_fn, "takes_residual", False)        # F(x) is known: pass it on
    f, j = _evaluate(fun, jac, x)
    jm = None
    for it in range(1, maxiter + 1):
        if not np.all(np.isfinite(f)):
            return _result(x, Status.NONFINITE, it - 1, np.nan)
        if ftol > 0 and _norm(f) <= ftol:
            return _result(x, Status.CONVERGED, it - 1, _norm(f))
        if not (broyden and jm is not None):
            jm = j if jac is True else (jac_fn(x, f) if given else jac_fn(x))
        step = _solve(jm, f)
        if step is None:
            return _result(x, Status.SINGULAR, it, _norm(f))
        if max_relative_step is not None:
            worst = np.max(np.abs(step) / np.maximum(np.abs(x), step_floor))
            if worst > max_relative_step:
                step *= max_relative_step / worst
        if admissible is not None:
            for _ in range(60):
                if admissible(x + step):
                    break
                step = 0.5 * step
            else:
                return _result(x, Status.OUT_OF_DOMAIN, it, _norm(f))
        x_new = x + step
        f_new, j_new = _evaluate(fun, jac, x_new)
        if line_search:
            for _ in range(8):
                if np.all(np.isfinite(f_new)) and _norm(f_new) < max(_norm(f), 1e-300):
                    break
                step = 0.5 * step
                x_new = x + step
                f_new, j_new = _evaluate(fun, jac, x_new)
            else:
                return _result(x, Status.STALLED, it, _norm(f),
                               "the Newton step did not reduce the residual")
        if broyden:
            if np.all(np.isfinite(f_new)) and _norm(f_new) < _norm(f):
                jm = jm + np.outer(f_new - f - jm @ step, step) / float(step @ step)
            else:
                jm = None               # no progress: a fresh Jacobian at the next step
        x, f, j = x_new, f_new, j_new
        small = np.max(np.abs(step)) <= xtol * (1.0 + np.max(np.abs(x)))
        if np.all(np.isfinite(f)) and (small or (ftol > 0 and _norm(f) <= ftol)):
            return _result(x, Status.CONVERGED, it, _norm(f))
        if not np.all(np.isfinite(x)):
            return _result(x, Status.NONFINITE, it, np.nan)
    return _result(x, Status.MAX_ITERATIONS, maxiter, _norm(f) if np.all(np.isfinite(f))
                   else np.nan)


def _solve(jm, f):
    """``-J^-1 F`` (square) or the minimum-norm ``-J^+ F``; None if singular/non-finite."""
    jm = np.atleast_2d(np.asarray(jm, dtype=float))
    try:
        if jm.shape[0] == jm.shape[1]:
            step = -np.linalg.solve(jm, f)
        else:
            step = -np.linalg.lstsq(jm, f, rcond=None)[0]
    except np.linalg.LinAlgError:
        return None
    return step if np.all(np.isfinite(step)) else None
