"""Limit-cycle branches over rotor speed: continuation through folds, jumps (Fig. 10).

The describing-function limit cycles (Eqs. 22, 23, 27) lie on the real
algebraic curve ``H(a~, omega~) = 0`` of :mod:`groundres.nonlinear.curve` (the
closed form of :func:`groundres.nonlinear.polynomial.frequency_polynomial`, independent of n0~;
``X~ = 3 pi (c - 2 n0~) / (8 a~)``). The curve is continued in
``u = (a~, omega~)`` with :func:`groundres.numerics.continuation.pseudo_arclength`; each
maximal run with ``X~ > 0`` is a :class:`Branch`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial import polynomial as P

from ..validation import check_int, check_real
from .curve import _params, amplitude_on_curve, curve_damping, curve_residual
from ..numerics.continuation import pseudo_arclength
from ..numerics.newton import newton
from ..status import Status
from .polynomial import polynomial_cycles, polynomial_response
from ..linear.eigen import paper_bands
from ..model.paper_form import PaperForm
from ..model.multiblade import characteristic_poly

__all__ = ["Branch", "BranchFold", "BranchDiagram", "branch_diagram"]


@dataclass(frozen=True)
class BranchFold:
    """A fold (turning point in omega~) of a branch, located by the augmented Newton."""

    omega: float
    frequency: float
    amplitude: float
    index: int

    def to_dict(self) -> dict:
        return {"omega": self.omega, "frequency": self.frequency,
                "amplitude": self.amplitude, "index": self.index}


@dataclass(frozen=True)
class Branch:
    """A connected run of limit cycles (``X~ > 0``) on the curve, in arclength order.

    Attributes
    ----------
    omega, frequency, amplitude : ndarray, shape (m,)
        Rotor speed, frequency a~ and amplitude X~ along the branch.
    stable : ndarray of bool, shape (m,)
        Quasi-linear stability (as in :func:`groundres.nonlinear.polynomial.polynomial_cycles`).
    folds : tuple of BranchFold
        Folds in omega~ inside the branch.
    """

    omega: np.ndarray = field(repr=False)
    frequency: np.ndarray = field(repr=False)
    amplitude: np.ndarray = field(repr=False)
    stable: np.ndarray = field(repr=False)
    folds: tuple

    @property
    def omega_span(self) -> tuple[float, float]:
        return float(self.omega.min()), float(self.omega.max())

    def to_dict(self) -> dict:
        return {"omega": self.omega.tolist(), "frequency": self.frequency.tolist(),
                "amplitude": self.amplitude.tolist(), "stable": self.stable.tolist(),
                "folds": [f.to_dict() for f in self.folds]}


@dataclass(frozen=True)
class BranchDiagram:
    """Every branch over ``omega_range`` (the result of :func:`branch_diagram`).

    ``status`` is ``FAILED`` when a continuation stopped early (``message`` names
    the seeds), else ``SUCCESS`` (``message`` empty).
    """

    model: PaperForm
    omega_range: tuple[float, float]
    branches: tuple
    curves: tuple = field(repr=False)
    status: Status = Status.SUCCESS
    message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def folds(self) -> list:
        return [f for b in self.branches for f in b.folds]

    def to_dict(self) -> dict:
        return {"model": self.model.to_dict(), "omega_range": list(self.omega_range),
                "branches": [b.to_dict() for b in self.branches],
                "success": self.success, "message": self.message,
                "status": self.status.code}


# -- tracing ---------------------------------------------------------------------------
@dataclass(frozen=True)
class _Curve:
    points: np.ndarray          # (m, 2): (a, omega)
    folds: tuple                # (index, point) pairs, merged indexing


def branch_diagram(model: PaperForm, omega_range, *, n_seeds: int = 24,
                   ds_max: float | None = None) -> BranchDiagram:
    """Trace every limit-cycle branch over ``omega_range`` through its folds.

    Seeds are the enumerated cycles (:func:`groundres.nonlinear.polynomial.polynomial_cycles`) at
    ``n_seeds`` speeds and the zero-amplitude points at the linear stability
    boundaries; each seed not already on a traced curve starts a
    continuation of ``H(a, omega) = 0`` both ways to the ends of the range.

    Parameters
    ----------
    model : PaperForm
        Identical blades.
    omega_range : (float, float)
        Rotor-speed interval, ``0 < lo < hi`` (nondimensional).
    n_seeds : int
        Number of seeding speeds (>= 2).
    ds_max : float, optional
        Largest arclength step in the (a~, omega~) plane; default
        ``min(0.05, max(2 min(nb~, eps), 0.002))``: near the lag-mode lines the
        curve's features are O(nb~, eps) wide, and a longer step could hop
        between arcs.
    """
    lo = check_real("omega_range[0]", omega_range[0], 0.0, low_open=True)
    hi = check_real("omega_range[1]", omega_range[1], lo, low_open=True)
    n_seeds = check_int("n_seeds", n_seeds, 2)
    if ds_max is None:
        ds_max = min(0.05, max(2.0 * min(model.nb, model.epsilon), 0.002))
    residual, jac = curve_residual(model)
    curves, failed = [], []
    seeds = [np.array([cyc.frequency, w]) for w in np.linspace(lo, hi, n_seeds)
             for cyc in polynomial_cycles(model, w)]
    for seed in seeds + _neutral_seeds(model, lo, hi):
        if any(_on_curve(residual, jac, c, seed) for c in curves):
            continue
        curve, ok = _trace_component(residual, jac, seed, (lo, hi), ds_max)
        curves.append(curve)
        if not ok:
            failed.append(float(seed[1]))
    branches = tuple(b for c in curves for b in _split(model, residual, jac, c))
    msg = "" if not failed else f"continuation stopped early from seeds at omega {failed}"
    return BranchDiagram(model=model, omega_range=(lo, hi), branches=branches,
                         curves=tuple(curves),
                         status=Status.FAILED if failed else Status.SUCCESS, message=msg)


def _neutral_seeds(model, lo, hi, count=400):
    """Curve points with X~ = 0: where the zero solution changes stability (Eqs. 7-9).

    Every branch ending on X~ = 0 ends at one of them (an interior edge of
    :func:`groundres.linear.unstable_bands`), so a branch narrower than the
    seeding speeds' spacing is still found (unless it is an isola or the linear
    band is narrower than (hi - lo) / count).
    """
    out = []
    for band in paper_bands(model, lo, hi, n_grid=count, xtol=1e-13):
        for w, is_open in ((band.low, band.open_low), (band.high, band.open_high)):
            if not is_open:
                roots = P.polyroots(characteristic_poly(model, w))
                out.append(np.array([abs(roots[np.argmax(roots.real)].imag), w]))
    return out


def _trace_component(residual, jac, seed, bounds, ds_max):
    kw = dict(jacobian=jac, bounds=bounds, ds=ds_max / 2, ds_max=ds_max, param_index=1,
              max_steps=20000, tol=1e-13)
    fwd = pseudo_arclength(residual, seed, direction=+1.0, **kw)
    if fwd.status is Status.CLOSED:
        return _with_folds(fwd.points, [(f.index, f.point) for f in fwd.folds]), fwd.success
    bwd = pseudo_arclength(residual, seed, direction=-1.0, **kw)
    nb_ = len(bwd.points)
    points = np.vstack([bwd.points[::-1], fwd.points[1:]])
    folds = [(nb_ - 2 - f.index, f.point) for f in reversed(bwd.folds)]
    folds += [(nb_ - 1 + f.index, f.point) for f in fwd.folds]
    return _with_folds(points, folds), fwd.success and bwd.success


def _with_folds(points, folds):
    """Insert each fold (lying between points k and k+1) as a point; index = its row."""
    rows, out, last = [], [], 0
    for shift, (k, p) in enumerate(sorted(folds, key=lambda t: t[0])):
        rows.append(points[last:k + 1])
        rows.append(np.atleast_2d(p))
        out.append((k + 1 + shift, np.asarray(p)))
        last = k + 1
    rows.append(points[last:])
    return _Curve(np.vstack(rows), tuple(out))


def _on_curve(residual, jac, curve, seed, rtol=1e-7):
    """Does ``seed`` = (a, w) lie on ``curve``? Newton in a at fixed w from each crossing."""
    a_s, w_s = seed
    pts = curve.points
    dw = pts[:, 1] - w_s
    # a curve ends on the range's bound to round-off (7.999999999999999 for 8): a seed
    # there lies on its end point, which the strict sign test would miss (the same curve
    # was then traced twice, from both ends)
    dw[np.abs(dw) <= 1e-12 * (1.0 + abs(w_s))] = 0.0
    for k in np.nonzero(dw[:-1] * dw[1:] <= 0)[0]:
        t = 0.0 if dw[k] == dw[k + 1] else dw[k] / (dw[k] - dw[k + 1])
        a0 = pts[k, 0] + t * (pts[k + 1, 0] - pts[k, 0])
        if abs(a0 - a_s) > 0.1:
            continue
        a = _correct_at_speed(residual, jac, a0, w_s)
        if abs(a - a_s) <= rtol * (1.0 + a_s):
            return True
    return False


def _correct_at_speed(residual, jac, a, w, iters=30):
    """The curve point at speed ``w`` near frequency ``a`` (Newton in a alone)."""
    res = newton(lambda v: np.asarray(residual([v[0], w]), dtype=float)[:1], [a],
                 lambda v: np.asarray(jac([v[0], w]))[:1, :1], xtol=1e-15, maxiter=iters)
    return float(res.x[0])


def _split(model, residual, jac, curve):
    """Maximal runs of the curve with ``X~ > 0``, ends put exactly on ``X~ = 0``."""
    pts = curve.points
    x = amplitude_on_curve(model, pts[:, 0], pts[:, 1])
    inside = np.isfinite(x) & (x > 0)
    edges = np.diff(np.concatenate([[0], inside.astype(int), [0]]))
    starts, stops = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
    out = []
    for i0, i1 in zip(starts, stops):          # points i0 .. i1-1 are inside
        head = (_zero_amplitude_point(model, residual, jac, pts[i0 - 1], pts[i0])
                if i0 > 0 else None)
        tail = (_zero_amplitude_point(model, residual, jac, pts[i1], pts[i1 - 1])
                if i1 < len(pts) else None)
        seg = np.vstack([np.atleast_2d(s) for s in (head, pts[i0:i1], tail) if s is not None])
        offset = i0 - (1 if head is not None else 0)
        folds = tuple(_branch_fold(model, k - offset, p) for k, p in curve.folds
                      if i0 < k < i1 - 1)
        out.append(_make_branch(model, seg, folds))
    return out


def _zero_amplitude_point(model, residual, jac, outside, inside):
    """The curve point with ``c = 2 n0~`` (X~ = 0, a neutral-stability point) between two."""
    nb, eps, nu0, pb0 = _params(model)
    lo, hi = outside.copy(), inside.copy()
    for _ in range(60):                        # bisection along the chord + projection
        mid = 0.5 * (lo + hi)
        mid[0] = _correct_at_speed(residual, jac, mid[0], mid[1])
        if curve_damping(mid[0], mid[1], nb, eps, nu0, pb0) > 2.0 * model.n0:
            hi = mid
        else:
            lo = mid
        if np.max(np.abs(hi - lo)) < 1e-13:
            break
    return hi if np.all(np.isfinite(hi)) else None


def _branch_fold(model, index, point):
    x = float(amplitude_on_curve(model, point[0], point[1]))
    return BranchFold(omega=float(point[1]), frequency=float(point[0]), amplitude=x,
                      index=int(index))


def _make_branch(model, seg, folds):
    a, w = seg[:, 0], seg[:, 1]
    x = np.nan_to_num(amplitude_on_curve(model, a, w), nan=0.0)
    return Branch(omega=w.copy(), frequency=a.copy(), amplitude=x,
                  stable=_stability(model, a, w, x), folds=folds)


def _stability(model, a, w, x):
    """Labels from the enumeration (independent of the continuation) at each point."""
    labels = np.full(a.size, -1, dtype=int)
    pts = np.nonzero(x > 0)[0]
    if pts.size:
        resp = polynomial_response(model, w[pts])
        bounds = np.searchsorted(resp.speed_index, np.arange(pts.size + 1))
        for j, k in enumerate(pts):
            lo, hi = bounds[j], bounds[j + 1]
            if hi > lo:
                best = lo + int(np.argmin(np.abs(resp.frequency[lo:hi] - a[k])))
                if abs(resp.frequency[best] - a[k]) < 1e-4 * (1 + a[k]):
                    labels[k] = int(resp.stable[best])
    known = np.nonzero(labels >= 0)[0]
    if known.size == 0:
        return np.zeros(a.size, dtype=bool)
    pos = np.clip(np.searchsorted(known, np.arange(a.size)), 1, max(known.size - 1, 1))
    left, right = known[np.maximum(pos - 1, 0)], known[np.minimum(pos, known.size - 1)]
    idx = np.arange(a.size)
    nearest = np.where(np.abs(idx - left) <= np.abs(right - idx), left, right)
    return labels[nearest].astype(bool)


#: The former name of :func:`branch_diagram`.
