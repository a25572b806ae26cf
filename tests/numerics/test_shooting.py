"""Single shooting (groundres.numerics.shooting.solve_orbit) on a Hopf normal form.

Oracle (closed form): in polar coordinates the system below is
``r' = r (mu - r^2)``, ``theta' = w + b r^2``, ``z' = -lam z``, so its limit cycle
has radius ``sqrt(mu)``, period ``T = 2 pi / (w + b mu)`` and Floquet multipliers
``1`` (the phase shift), ``exp(-2 mu T)`` (``d r'/d r = -2 mu`` on the cycle) and
``exp(-lam T)``. Tolerance: 1e-8 (the flow is integrated to rtol 1e-11; Newton
stops at a residual below 1e-10 (1 + |y0|)).
"""

import math

import numpy as np

from groundres import Status
from groundres.numerics.shooting import floquet_split, solve_orbit, variational_flow

W, B, LAM = 2.0, 0.5, 0.7


def _fun(v, mu):
    x, y, z = v
    r2 = x * x + y * y
    turn = W + B * r2
    return np.array([(mu - r2) * x - turn * y, turn * x + (mu - r2) * y, -LAM * z])


def _jac(v, mu):
    x, y, _ = v
    r2 = x * x + y * y
    turn = W + B * r2
    return np.array([
        [mu - r2 - 2 * x * x - 2 * B * x * y, -2 * x * y - turn - 2 * B * y * y, 0.0],
        [turn + 2 * B * x * x - 2 * x * y, 2 * B * x * y + mu - r2 - 2 * y * y, 0.0],
        [0.0, 0.0, -LAM]])


def _dfdp(v, mu):
    return np.array([v[0], v[1], 0.0])


FLOW = variational_flow(_fun, _jac, _dfdp)


def test_limit_cycle_period_and_multipliers_in_closed_form():
    mu = 0.3
    period = 2 * math.pi / (W + B * mu)
    res = solve_orbit(FLOW, [0.8 * math.sqrt(mu), 0.0, 0.1], 1.1 * period, mu,
                      phase_index=1)
    assert res.status is Status.CONVERGED and res.success, res.message
    assert abs(math.hypot(res.y0[0], res.y0[1]) - math.sqrt(mu)) < 1e-8
    assert abs(res.y0[2]) < 1e-8 and abs(res.y0[1]) < 1e-12
    assert abs(res.period - period) < 1e-8 and res.p == mu
    trivial, others = floquet_split(res.monodromy, _fun(res.y0, mu))
    assert abs(trivial - 1.0) < 1e-8
    want = sorted([math.exp(-2 * mu * period), math.exp(-LAM * period)], reverse=True)
    np.testing.assert_allclose(np.abs(others), want, atol=1e-8)
    assert np.max(np.abs(others.imag)) < 1e-8


def test_an_iteration_limit_is_a_status_not_an_exception():
    mu = 0.3
    res = solve_orbit(FLOW, [0.5 * math.sqrt(mu), 0.0, 0.3], 1.3 * 2 * math.pi / W, mu,
                      phase_index=1, max_iter=1)
    assert res.status is Status.MAX_ITERATIONS and not res.success
    assert res.message == "no convergence in 1 iterations"
