"""Generic pseudo-arclength continuation on curves with closed-form answers.

Oracles (all exact, analytic): the unit circle (every point on it, folds of y
at (0, +-1), the curve closes); the cubic ``x^3 - 3x = lambda`` (folds at
x = +-1, lambda = -+2; the landing point on the bound solves the cubic); a
curve in R^3 with an analytic Jacobian; a hypothesis property on cubics
``a x^3 + b x = lambda`` (folds at x = +-sqrt(-b / 3a)). Tolerance policy:
curve points to 1e-9 (the Newton tolerance is 1e-10 on the residual); folds
to 1e-8 (located by Newton on the augmented system, whose Jacobian is a
finite-difference one).
"""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from groundres.numerics.continuation import ContinuationResult, pseudo_arclength


def circle(u):
    return np.array([u[0] ** 2 + u[1] ** 2 - 1.0])


def cubic(u):
    return np.array([u[0] ** 3 - 3.0 * u[0] - u[1]])


def test_circle_points_folds_and_closure():
    res = pseudo_arclength(circle, [1.2, 0.1], ds=0.1, max_steps=500)
    assert isinstance(res, ContinuationResult)
    assert res.success and res.status.code == "closed"
    assert np.abs(np.hypot(*res.points.T) - 1.0).max() < 1e-9
    assert np.allclose(np.linalg.norm(res.tangents, axis=1), 1.0)
    assert len(res.folds) == 2
    # by y: both folds have x = 0 to round-off, whose sign must not pick the order
    got = sorted(((f.point[0], f.point[1]) for f in res.folds), key=lambda p: p[1])
    assert got[0] == pytest.approx((0.0, -1.0), abs=1e-8)
    assert got[1] == pytest.approx((0.0, 1.0), abs=1e-8)
    # tangent orthogonal to the gradient (2x, 2y) everywhere
    assert np.abs(np.sum(res.points * res.tangents, axis=1)).max() < 1e-8


def test_cubic_two_folds_and_bound_landing():
    res = pseudo_arclength(cubic, [-3.0, -18.0], ds=0.1, bounds=(-20.0, 20.0))
    assert res.success and res.status.code == "bounds"
    folds = [f.point for f in res.folds]
    assert len(folds) == 2 and all(f.success for f in res.folds)
    assert folds[0] == pytest.approx([-1.0, 2.0], abs=1e-8)
    assert folds[1] == pytest.approx([1.0, -2.0], abs=1e-8)
    assert [f.parameter for f in res.folds] == pytest.approx([2.0, -2.0], abs=1e-8)
    last = res.points[-1]
    assert last[1] == pytest.approx(20.0, abs=1e-12)
    real = [r.real for r in np.roots([1, 0, -3, -20]) if abs(r.imag) < 1e-9]
    assert last[0] == pytest.approx(real[0], abs=1e-9)
    # each fold lies between the two points its index names (in x)
    for f in res.folds:
        xa, xb = res.points[f.index, 0], res.points[f.index + 1, 0]
        assert min(xa, xb) <= f.point[0] <= max(xa, xb)


def test_direction_hint_sets_the_initial_orientation():
    up = pseudo_arclength(cubic, [3.0, 18.0], ds=0.1, direction=+1.0, max_steps=3)
    down = pseudo_arclength(cubic, [3.0, 18.0], ds=0.1, direction=-1.0, max_steps=3)
    assert up.points[-1, 1] > 18.0 > down.points[-1, 1]
    vec = pseudo_arclength(cubic, [3.0, 18.0], ds=0.1, direction=[-1.0, 0.0], max_steps=3)
    assert vec.points[-1, 0] < 3.0


def test_space_curve_with_analytic_jacobian():
    """F = (y - x^2, x^3 - 3x - lam) in (x, y, lam): folds of lam at x = +-1, y = 1."""
    def f(u):
        x, y, lam = u
        return np.array([y - x * x, x ** 3 - 3 * x - lam])

    def jac(u):
        x = u[0]
        return np.array([[-2 * x, 1.0, 0.0], [3 * x * x - 3.0, 0.0, -1.0]])

    res = pseudo_arclength(f, [-2.5, 6.0, -8.0], jacobian=jac, ds=0.05, ds_max=0.2,
                           bounds=(-10.0, 10.0))
    assert res.status.code == "bounds"
    assert np.abs([f(p) for p in res.points]).max() < 1e-9
    pts = sorted(tuple(fd.point) for fd in res.folds)
    assert pts[0] == pytest.approx((-1.0, 1.0, 2.0), abs=1e-8)
    assert pts[1] == pytest.approx((1.0, 1.0, -2.0), abs=1e-8)
    # pseudo-arclength: the step projected on the previous tangent is ds <= ds_max
    proj = np.sum(np.diff(res.points, axis=0)[:-1] * res.tangents[:-2], axis=1)
    assert proj.max() <= 0.2 * (1 + 1e-9) and proj.min() > 0


def test_failures_are_reported_not_raised():
    res = pseudo_arclength(lambda u: np.array([u[0] ** 2 + u[1] ** 2 + 1.0]), [0.3, 0.2])
    assert not res.success and res.status.code == "start_failed"
    assert "start point" in res.message
    d = res.to_dict()
    assert d["status"] == "start_failed" and d["folds"] == []


@settings(max_examples=25, deadline=None)
@given(a=st.floats(0.2, 5.0), b=st.floats(-5.0, -0.2))
def test_cubic_folds_property(a, b):
    """a x^3 + b x = lam has folds at x = +-sqrt(-b/(3a)) (hypothesis)."""
    xf = np.sqrt(-b / (3 * a))
    span = 3.0 * xf
    lam_end = a * span ** 3 + b * span
    res = pseudo_arclength(lambda u: np.array([a * u[0] ** 3 + b * u[0] - u[1]]),
                           [-span, -lam_end], ds=0.05 * xf, ds_max=0.2 * xf,
                           bounds=(-lam_end, lam_end))
    assert res.success
    xs = sorted(f.point[0] for f in res.folds)
    assert xs == pytest.approx([-xf, xf], abs=1e-8 * (1 + xf))


def test_singular_start_and_folds_inside_bounds():
    """Start on the crossing of x^2 - y^2 = 0 (rank-deficient Jacobian): status singular.
    Folds beyond the bounds are not reported (the cubic folds at lambda = +-2)."""
    res = pseudo_arclength(lambda u: np.array([u[0] ** 2 - u[1] ** 2]), [0.0, 0.0])
    assert res.status.code == "singular" and not res.success
    narrow = pseudo_arclength(cubic, [-3.0, -18.0], ds=0.5, ds_max=2.0, bounds=(-20.0, 1.9))
    assert narrow.status.code == "bounds" and narrow.points[-1, 1] == pytest.approx(1.9)
    assert narrow.folds == ()          # the fold at lambda = 2 lies beyond the bound


def test_a_start_on_the_bound_is_not_doubled():
    """A trace started on a bound that steps out at once lands where it started: that point
    appeared twice (tongue1984's branch from omega~ 1.2 began [1.2, 1.2, 1.221, ...]).
    Oracle: the cubic's points are distinct and on the curve, the start kept once."""
    for direction in (+1.0, -1.0):
        res = pseudo_arclength(cubic, [-3.0, -18.0], ds=0.1, bounds=(-18.0, 20.0),
                               direction=direction)
        pts = res.points
        assert np.all(np.any(np.diff(pts, axis=0) != 0.0, axis=1))
        assert np.abs(pts[:, 0] ** 3 - 3 * pts[:, 0] - pts[:, 1]).max() < 1e-9
        assert np.sum(np.all(pts == [-3.0, -18.0], axis=1)) == 1
