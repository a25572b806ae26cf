"""The branch junction ("bifurcation" of Tongue 1984, Figs. 9, 12, 13), solved directly.

The left and right solution branches lie on the curve ``H(a~, omega~) = 0`` of
:mod:`groundres.nonlinear.polynomial_branches`. They touch when the curve has a singular point
(a crossing):

    H = dH/da = dH/domega = 0          in the unknowns (a~, omega~, nb~).

``H`` does not contain ``n0~`` (eliminating c removes it), which is why the paper
finds the junction blade damping independent of the fuselage damping (Fig. 13);
``n0~`` only fixes the amplitude ``X~`` at the junction. The three equations are
solved by Newton; the first derivatives of ``H`` are complex-step derivatives
(exact to rounding), the Jacobian's second derivatives central differences of
them. ``H`` is even in nb, so ``|nb|`` is reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..validation import check_int, check_options, check_real
from .curve import amplitude_on_curve, curve_damping, curve_scale, curve_value
from ..errors import ModelError
from ..numerics.newton import newton
from ..status import Status, json_number
from ..model.paper_form import PaperForm

__all__ = ["BranchJunction", "JunctionCurve", "junction", "branch_junction", "junction_curve",
           "junction_system", "junction_problem"]

_CS = 1e-30

#: the loosest Newton step tolerance taken (relative): a last step of 1e-4 leaves nb~
#: within 3e-6 of the converged junction (tongue1984: 0.03650008 against 0.03649999);
#: tol = 0.1 or more stopped on the first, damped, step (nb~ 0.0507, 39 % off) and
#: called it converged
MAX_TOL = 1e-4


@dataclass(frozen=True)
class BranchJunction:
    """The singular point of the limit-cycle curve where the branches join.

    Attributes
    ----------
    nb : float
        Critical blade damping nb~ (independent of n0~).
    omega, frequency : float
        Rotor speed omega~ and oscillation frequency a~ at the junction.
    amplitude : float
        X~ there for the model's n0~ (NaN if ``c <= 2 n0~``: the curves cross
        where no limit cycle exists, so the branches do not visibly touch).
    residual : float
        ``max |(H, H_a, H_w)| / scale`` at the solution.
    method : str
        ``"polynomial"``: the singular point of the describing function's curve, the
        paper's polynomial route (the exact orbits' junction is
        :func:`groundres.timedomain.orbit_junction.exact_junction`).
    """

    nb: float
    omega: float
    frequency: float
    amplitude: float
    c_total: float
    epsilon: float
    nu0: float
    n0: float
    success: bool
    status: Status
    message: str
    iterations: int
    residual: float
    method: str = "polynomial"

    def to_dict(self) -> dict:
        """Strict JSON: a number that is not finite (no junction, no amplitude) is None."""
        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        out["status"] = self.status.code
        return {k: json_number(v) if isinstance(v, float) else v for k, v in out.items()}


def junction_system(eps, nu0, pb0):
    """``F(z) = (H, H_a, H_w) / scale`` at ``z = (a, w, nb)``, first derivatives exact."""
    def hn(a, w, nb):
        return curve_value(a, w, nb, eps, nu0, pb0) / curve_scale(a, w)

    def fun(z):
        a, w, nb = z
        return np.array([hn(a, w, nb), hn(a + 1j * _CS, w, nb).imag / _CS,
                         hn(a, w + 1j * _CS, nb).imag / _CS])

    def jac(z):
        row0 = [hn(z[0] + 1j * _CS, z[1], z[2]).imag / _CS,
                hn(z[0], z[1] + 1j * _CS, z[2]).imag / _CS,
                hn(z[0], z[1], z[2] + 1j * _CS).imag / _CS]
        cols = []
        for j in range(3):
            h = 1e-6 * (1.0 + abs(z[j]))
            zp, zm = np.array(z, float), np.array(z, float)
            zp[j] += h
            zm[j] -= h
            cols.append((fun(zp)[1:] - fun(zm)[1:]) / (2 * h))
        return np.vstack([row0, np.column_stack(cols)])
    return fun, jac


def _seeds(model: PaperForm):
    """Starts near the crossing of the regressive lag line ``a = w - w_b(w)`` with a ~ 1.7.

    Observed over eps in [0.02, 0.4], nu0 in [0.2, 0.5]: the junction frequency
    is 1.55-1.75 and nb~_crit ~ 0.2-1 eps; a fallback sweep covers the rest.
    """
    out = []
    for a in (1.7, 1.5, 2.0, 1.2, 2.5):
        w = _regressive_speed(a, model.nu0, model.pb0)
        for f in (0.7, 0.35, 1.4):
            out.append((a, w, f * model.epsilon * 0.3 / max(model.nu0, 0.05)))
    return out


def _regressive_speed(a, nu0, pb0):
    """omega with ``omega - sqrt(pb0^2 + nu0^2 omega^2) = a`` (regressive lag mode)."""
    if nu0 >= 1.0:
        return a
    # (w - a)^2 = pb0^2 + nu0^2 w^2, larger root
    qa, qb, qc = 1.0 - nu0 ** 2, -2.0 * a, a * a - pb0 ** 2
    disc = max(qb * qb - 4 * qa * qc, 0.0)
    return (-qb + np.sqrt(disc)) / (2 * qa)


def junction_problem(model: PaperForm) -> str | None:
    """Why the branch junction is no question of ``model`` (an isotropic paper form), or
    None: the one statement :func:`branch_junction`, the report's section and a junction
    sweep each refuse with."""
    if model.n_blades < 3:
        return (f"the branch junction is a question of the paper's multiblade equations "
                f"(n >= 3 identical blades); a rotor of {model.n_blades} blades has "
                f"periodic coefficients, and no such curve")
    if not model.damper.velocity_only:
        return (f"the branch junction is a question of the paper's describing function of "
                f"a velocity damper law; the {type(model.damper).__name__.lower()}'s force "
                f"depends on the displacement too (its limit cycles are limit_cycles(model, "
                f"speed, method='hb'))")
    return None


def branch_junction(model: PaperForm, *, seed=None, tol: float = 1e-13,
                    max_iter: int = 60) -> BranchJunction:
    """The blade damping nb~ at which the left and right branches join.

    Parameters
    ----------
    model : PaperForm
        Supplies epsilon, nu0, pb0 (and n0~ for the amplitude); its nb is ignored.
    seed : (a, omega, nb), optional
        Newton start; by default a short list of starts (see ``_seeds``).
    tol : float
        Relative Newton step tolerance, in (0, :data:`MAX_TOL`].
    max_iter : int
        Newton steps per start, >= 1.

    Returns
    -------
    BranchJunction
        ``success`` False (with a message) if no start converged to a saddle
        point of H with a~, omega~ > 0.
    """
    model.require_isotropic("the branch junction")
    tol = check_real("tol", tol, 0.0, MAX_TOL, low_open=True)
    max_iter = check_int("max_iter", max_iter, 1, 10000)
    starts = [_checked_seed(seed)] if seed is not None else None
    why = junction_problem(model)
    if why is not None:
        raise ModelError(why)
    if model.damper.constant_damping is not None:
        return BranchJunction(
            nb=np.nan, omega=np.nan, frequency=np.nan, amplitude=np.nan, c_total=np.nan,
            epsilon=model.epsilon, nu0=model.nu0, n0=model.n0, success=False,
            status=Status.NOT_ISOLATED, iterations=0, residual=np.nan,
            message=f"{Status.NOT_ISOLATED.message}: a {type(model.damper).__name__.lower()} "
                    f"damper has no limit-cycle branches to join")
    fun, jac = junction_system(model.epsilon, model.nu0, model.pb0)
    starts = starts or _seeds(model)
    total = 0
    for start in starts:
        # damped: no component moves by more than 50 % of max(|z|, 1e-3) in one step
        res = newton(fun, start, jac, xtol=tol, maxiter=max_iter, max_relative_step=0.5)
        z, ok, it = res.x, res.success, res.iterations
        total += it
        if (ok and z[0] > 0 and z[1] > 0 and abs(z[2]) > 0 and _is_saddle(jac(z))
                and np.isfinite(_damping_at(model, z))):
            return _junction(model, z, fun, total)
    hint = ("; nu0 >= 1 (stiff in-plane rotor: the regressive lag mode never meets the "
            "fuselage mode) has no such junction" if model.nu0 >= 1 else "")
    return BranchJunction(nb=np.nan, omega=np.nan, frequency=np.nan, amplitude=np.nan,
                    c_total=np.nan, epsilon=model.epsilon, nu0=model.nu0, n0=model.n0,
                    success=False, status=Status.NOT_FOUND, iterations=total, residual=np.nan,
                    message=f"Newton on H = H_a = H_w = 0 did not converge to a saddle "
                            f"from {len(starts)} start(s){hint}")


def _checked_seed(seed) -> tuple:
    """``seed`` as a Newton start ``(a~, omega~, nb~)``: three finite numbers, a~ and
    omega~ > 0 (the junction's); ModelError naming what it is otherwise."""
    what = "seed must be a Newton start (a~, omega~, nb~), three numbers"
    try:
        values = tuple(seed) if not isinstance(seed, (str, bytes, dict)) else None
    except TypeError:
        values = None
    if values is None or len(values) != 3:
        raise ModelError(f"{what}, got {seed!r}"[:200])
    return (check_real("seed a~", values[0], 0.0, low_open=True),
            check_real("seed omega~", values[1], 0.0, low_open=True),
            check_real("seed nb~", values[2]))


def _damping_at(model, z) -> float:
    """c on the curve at z; NaN where it is undefined (a spurious root on a pole of c)."""
    try:
        return float(curve_damping(float(z[0]), float(z[1]), abs(float(z[2])), model.epsilon,
                                   model.nu0, model.pb0))
    except ZeroDivisionError:
        return math.nan


def _is_saddle(j):
    """Crossing of two curve arcs: the Hessian of H in (a, w) is indefinite."""
    hess = j[1:, :2]
    return float(np.linalg.det(0.5 * (hess + hess.T))) < 0


def _junction(model, z, fun, iterations):
    a, w, nb = float(z[0]), float(z[1]), abs(float(z[2]))
    m = model.with_(nb=nb)
    x = float(amplitude_on_curve(m, a, w))
    c = float(curve_damping(a, w, nb, model.epsilon, model.nu0, model.pb0))
    msg = "junction found" if np.isfinite(x) else (
        f"junction found (nb~ does not depend on n0~), but no limit cycle reaches it for "
        f"this n0~: c = {c:.4g} <= 2 n0~ = {2 * model.n0:.4g} there")
    return BranchJunction(nb=nb, omega=w, frequency=a, amplitude=x, c_total=c,
                    epsilon=model.epsilon, nu0=model.nu0, n0=model.n0, success=True,
                    status=Status.CONVERGED, message=msg, iterations=iterations,
                    residual=float(np.max(np.abs(fun(z)))))


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class JunctionCurve:
    """nb~_crit against epsilon (Fig. 13), for several n0~, with a straight-line fit.

    Attributes
    ----------
    epsilon : ndarray, shape (k,)
    nb : ndarray, shape (len(n0), k)
        BranchJunction nb~ for each n0~ (rows) and epsilon (columns).
    omega, frequency : ndarray, shape (k,)
        BranchJunction speed and frequency (first n0 row).
    slope, intercept : float
        Least-squares line ``nb = slope * eps + intercept`` through the first row.
    max_residual : float
        Largest ``|nb - line|`` over the points.
    status : Status
        ``SUCCESS``, or ``NOT_FOUND`` when the junction was not found at some
        epsilon (those entries of ``nb`` are NaN).
    success, message
        Derived from ``status`` (``message`` empty on success).
    """

    epsilon: np.ndarray = field(repr=False)
    n0: np.ndarray = field(repr=False)
    nb: np.ndarray = field(repr=False)
    omega: np.ndarray = field(repr=False)
    frequency: np.ndarray = field(repr=False)
    slope: float
    intercept: float
    max_residual: float
    status: Status
    message: str

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        return {"epsilon": self.epsilon.tolist(), "n0": self.n0.tolist(),
                "nb": self.nb.tolist(), "omega": self.omega.tolist(),
                "frequency": self.frequency.tolist(), "slope": self.slope,
                "intercept": self.intercept, "max_residual": self.max_residual,
                "success": self.success, "message": self.message,
                "status": self.status.code}


def junction_curve(model: PaperForm, epsilons, n0_values=None) -> JunctionCurve:
    """Fig. 13: the junction nb~ over ``epsilons`` for each fuselage damping in ``n0_values``.

    Each point is continued from the previous one's solution (a natural
    parameter continuation in epsilon), falling back to the default starts.
    """
    eps = np.atleast_1d(np.asarray(epsilons, dtype=float))
    if eps.size < 2:
        raise ModelError(f"epsilons must hold at least 2 values, got {eps.size}")
    for k, e in enumerate(eps):
        check_real(f"epsilons[{k}]", e, 0.0, 1.0, low_open=True, high_open=True)
    n0s = np.atleast_1d(np.asarray([model.n0] if n0_values is None else n0_values, float))
    nb = np.full((n0s.size, eps.size), np.nan)
    w, a = np.full(eps.size, np.nan), np.full(eps.size, np.nan)
    for i, n0 in enumerate(n0s):
        seed = None
        for k, e in enumerate(eps):
            jn = branch_junction(model.with_(epsilon=float(e), n0=float(n0)), seed=seed)
            if not jn.success and seed is not None:
                jn = branch_junction(model.with_(epsilon=float(e), n0=float(n0)))
            if jn.success:
                nb[i, k], seed = jn.nb, (jn.frequency, jn.omega, jn.nb)
                if i == 0:
                    w[k], a[k] = jn.omega, jn.frequency
    good = np.isfinite(nb[0])
    slope, intercept = np.polyfit(eps[good], nb[0, good], 1) if good.sum() >= 2 else (
        np.nan, np.nan)
    resid = float(np.max(np.abs(nb[0, good] - (slope * eps[good] + intercept)))) \
        if good.sum() >= 2 else np.nan
    ok = bool(np.all(np.isfinite(nb)))
    return JunctionCurve(epsilon=eps, n0=n0s, nb=nb, omega=w, frequency=a,
                         slope=float(slope), intercept=float(intercept),
                         max_residual=resid,
                         status=Status.SUCCESS if ok else Status.NOT_FOUND,
                         message="" if ok else "junction not found at some epsilon")


def junction(model, **options) -> BranchJunction:
    """The blade damping at which the limit-cycle branches of ``model`` join (Figs. 9, 12, 13).

    A question of the paper's form (:attr:`GroundModel.paper
    <groundres.model.ground.GroundModel.paper>`: a fuselage in x only, identical blades,
    one gear damper): ModelError for a model without it. The answer is in the paper's
    groups (nb~, omega~, a~, X~); ``options`` go to :func:`branch_junction`.
    """
    from ..model.ground import as_model

    g = as_model(model)
    check_options(options, branch_junction, "junction", skip=("model",))
    paper = g.paper
    if paper is None:
        raise ModelError(f"the branch junction is a question of the paper's form (a fuselage "
                         f"in x only, identical blades, one gear damper); {g.name!r} has none")
    return branch_junction(paper, **options)
