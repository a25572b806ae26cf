"""The generic Newton of groundres.numerics.newton, on problems with known answers.

Oracles and tolerances
----------------------
* closed-form roots: Rosenbrock's gradient system ``F = (10 (y - x^2), 1 - x)``
  has the single root (1, 1); ``atan(x) = 0`` has the root 0 (to 1e-12);
* a property of plain Newton: from x0 = 1.5 on ``atan(x)`` the full step
  overshoots (|x1| = 1.69 > |x0|, then diverges); the line search halves it so that
  ``|F|`` decreases and converges;
* singular Jacobians (``F = x^2 + 1`` at 0, a zero Jacobian) end with
  ``Status.SINGULAR``; a domain that Newton's step leaves (``admissible``) with
  the iterate kept inside, or ``OUT_OF_DOMAIN``; a residual the step cannot reduce
  with ``STALLED``: failures returned as data, never raised.
"""

import math

import numpy as np

from groundres import Status
from groundres.numerics.newton import fd_jacobian, newton


def _atan(x):
    return np.arctan(x), np.array([[1.0 / (1.0 + x[0] ** 2)]])


def test_rosenbrock_root_with_analytic_and_numeric_jacobians():
    def fun(v):
        x, y = v
        return np.array([10.0 * (y - x * x), 1.0 - x])

    def jac(v):
        return np.array([[-20.0 * v[0], 10.0], [-1.0, 0.0]])

    for j in (jac, None):
        res = newton(fun, [-1.2, 1.0], j, xtol=1e-14, ftol=1e-13)
        assert res.status is Status.CONVERGED and res.success, res.message
        np.testing.assert_allclose(res.x, [1.0, 1.0], atol=1e-12)
        assert res.residual <= 1e-13 and res.iterations <= 5


def test_line_search_rescues_an_overshooting_step():
    x1 = 1.5 - math.atan(1.5) * (1 + 1.5 ** 2)      # the plain Newton step from 1.5
    assert abs(x1) > 1.5                             # it overshoots
    plain = newton(_atan, [1.5], True, xtol=0.0, ftol=1e-12, maxiter=8)
    assert not plain.success and plain.status in (Status.MAX_ITERATIONS, Status.NONFINITE)
    safe = newton(_atan, [1.5], True, xtol=0.0, ftol=1e-12, line_search=True)
    assert safe.status is Status.CONVERGED and abs(safe.x[0]) < 1e-12


def test_singular_jacobian_is_a_failing_status_with_its_message():
    res = newton(lambda x: np.array([x[0] ** 2 + 1.0]), [0.0],
                 lambda x: np.array([[2.0 * x[0]]]))
    assert res.status is Status.SINGULAR and not res.success
    assert res.message == Status.SINGULAR.message and "singular" in res.message
    assert res.x[0] == 0.0 and res.residual == 1.0


def test_domain_is_kept_or_refused():
    # sqrt(x) - 0.5 = 0 from x = 4: the full step lands at x < 0, outside the domain
    def fun(x):
        return np.array([math.sqrt(x[0]) - 0.5]) if x[0] >= 0 else np.array([np.nan])

    res = newton(fun, [4.0], lambda x: np.array([[0.5 / math.sqrt(x[0])]]), ftol=1e-13,
                 admissible=lambda x: x[0] > 0)
    assert res.status is Status.CONVERGED and abs(res.x[0] - 0.25) < 1e-12
    never = newton(fun, [4.0], None, admissible=lambda x: False)
    assert never.status is Status.OUT_OF_DOMAIN and not never.success


def test_a_residual_the_step_cannot_reduce_stalls():
    # |F| = x^2 + 1 has its minimum 1 at 0 and no root: the iterates approach 0,
    # where the Newton step -(x^2 + 1) / (2x) grows without bound and 8 halvings
    # no longer bring it below the last |F|
    def fun(x):
        return np.array([x[0] ** 2 + 1.0])

    res = newton(fun, [0.3], lambda x: np.array([[2.0 * x[0]]]), line_search=True)
    assert res.status is Status.STALLED and not res.success
    assert "did not reduce" in res.message


def test_fd_jacobian_is_second_order():
    """Central differences: the error falls by ~100 when h falls by 10."""
    def fun(x):
        return np.array([np.sin(x[0]) * x[1], np.exp(x[1])])

    exact = np.array([[np.cos(0.7) * 1.3, np.sin(0.7)], [0.0, np.exp(1.3)]])
    errs = [np.max(np.abs(fd_jacobian(fun, h)([0.7, 1.3]) - exact)) for h in (1e-2, 1e-3)]
    assert 50 < errs[0] / errs[1] < 200


def test_fd_jacobian_forward_is_first_order_with_n_plus_one_calls():
    """Forward differences against the analytic Jacobian: the error falls by ~10 when h
    falls by 10, and one Jacobian costs n + 1 evaluations (central: 2 n)."""
    calls = []

    def fun(x):
        calls.append(1)
        return np.array([np.sin(x[0]) * x[1], np.exp(x[1]), x[0] * x[2] ** 2])

    x0 = [0.7, 1.3, -0.4]
    exact = np.array([[np.cos(0.7) * 1.3, np.sin(0.7), 0.0], [0.0, np.exp(1.3), 0.0],
                      [0.16, 0.0, 2 * 0.7 * -0.4]])
    errs = [np.max(np.abs(fd_jacobian(fun, h, central=False)(x0) - exact))
            for h in (1e-3, 1e-4)]
    assert 5 < errs[0] / errs[1] < 20
    calls.clear()
    fd_jacobian(fun, central=False)(x0)
    assert len(calls) == 4
    calls.clear()
    fd_jacobian(fun)(x0)
    assert len(calls) == 6
    # given F(x0), forward differences take n evaluations and give the same matrix
    f0 = fun(x0)
    calls.clear()
    given = fd_jacobian(fun, 1e-4, central=False)(x0, f0)
    assert len(calls) == 3
    assert np.array_equal(given, fd_jacobian(fun, 1e-4, central=False)(x0))


def test_newton_passes_its_residual_to_forward_differences():
    """Newton holds F(x) when it needs J(x): with forward differences a step costs n + 1
    evaluations (the Jacobian's n, the new point's one), not n + 2. The root of
    x^3 = 2, x e^y = 1 is checked against its closed form (2^(1/3), -log 2^(1/3))."""
    calls = []

    def fun(x):
        calls.append(1)
        return np.array([x[0] ** 3 - 2.0, x[0] * np.exp(x[1]) - 1.0])

    res = newton(fun, [1.0, 0.0], fd_jacobian(fun, 1e-8, central=False), xtol=1e-12)
    assert res.success
    assert np.allclose(res.x, [2 ** (1 / 3), -np.log(2 ** (1 / 3))], atol=1e-10)
    assert len(calls) == 1 + res.iterations * 3


def test_broyden_updates_reach_the_same_root_with_fewer_evaluations():
    """Broyden's rank-one updates after one forward-difference Jacobian: the root of the
    closed-form system above to 1e-10, in fewer evaluations than a new Jacobian at every
    step (superlinear against quadratic convergence, one evaluation a step against n + 1)."""
    counts = {}
    for mode in (False, True):
        calls = []

        def fun(x):
            calls.append(1)
            return np.array([x[0] ** 3 - 2.0, x[0] * np.exp(x[1]) - 1.0,
                             x[2] + 0.1 * x[0] ** 2])

        res = newton(fun, [1.1, -0.1, 0.0], fd_jacobian(fun, 1e-8, central=False),
                     xtol=1e-13, ftol=1e-12, broyden=mode)
        assert res.success
        c = 2 ** (1 / 3)
        assert np.allclose(res.x, [c, -np.log(c), -0.1 * c * c], atol=1e-10)
        counts[mode] = len(calls)
    assert counts[True] < counts[False]
