"""The basin threshold of a GroundModel (timedomain.ground_threshold).

The model: Hammond's (1974) x-y helicopter with a relief-valve lag damper on every blade
(4067.5 N m s/rad up to 0.02 rad/s, 1500 beyond: small motions damped, large ones not) and
quadratic gear dampers (2e5, 1e5 N s^2/m^2) that bound the large motion. At 230 and 260 rpm
its rest state is linearly stable and the equivalent linearisation (an independent method,
nonlinear.equivalent) finds an unstable cycle below a stable one.

Oracles: (i) the EL cycles: the threshold of a cyclic lag start lies between the unstable
and the stable cycle's lag amplitude, and the ratio of the thresholds at the two speeds
equals the ratio of the unstable cycles' lag amplitudes to 10 % (the start is not exactly
on the cycle's shape, but the same pattern at both speeds); the cycle the upper start
reaches is the EL stable one to 5 % in x, y and lag; (ii) the bisection's own invariant:
the final lower start came to rest and the upper one reached a cycle, with the bracket
narrower than rel_tol; (iii) a linear model (no cycle) gives NOT_FOUND, not a number.
"""

import math
from dataclasses import replace

import pytest

from groundres.errors import ModelError
from groundres.model.dampers import ReliefValve
from groundres.model.elements import Element
from groundres.model.examples import hammond1974_helicopter
from groundres.model.units import rpm_to_rad_s
from groundres.nonlinear.equivalent import equivalent_cycles
from groundres.linear import growth_rate
from groundres.status import Status
from groundres.timedomain.ground_threshold import (cyclic_lag_direction, ground_threshold,
                                                   start_outcome)

SPEEDS_RPM = (230.0, 260.0)


def bistable_model():
    heli = replace(hammond1974_helicopter(y=True), lag_damper=0.0,
                   hydraulic_coefficient=2e5, hydraulic_coefficient_y=1e5,
                   elements=(Element(ReliefValve(c1=4067.5, v_relief=0.02, c2=1500.0),
                                     "lag"),))
    return heli.to_ground("bistable")


@pytest.fixture(scope="module")
def cases():
    g = bistable_model()
    out = []
    for rpm in SPEEDS_RPM:
        w = float(rpm_to_rad_s(rpm))
        cycles = list(equivalent_cycles(g, w))
        res = ground_threshold(g, w, low=0.1, high=7.0, direction=cyclic_lag_direction(4))
        out.append((w, cycles, res))
    return g, out


def test_the_constructed_model_is_bistable(cases):
    g, out = cases
    for w, cycles, _ in out:
        assert growth_rate(g, w) < 0
        assert [c.stable for c in cycles] == [False, True]


def test_threshold_between_the_el_cycles_and_scaling_like_the_unstable_one(cases):
    _, out = cases
    ratios = []
    for w, (unstable, stable), res in out:
        assert res.status is Status.CONVERGED and res.success, res.message
        assert res.upper / res.lower - 1 < 0.02
        lag_u, lag_s = (math.degrees(c.lag_amplitude) for c in (unstable, stable))
        assert lag_u < res.threshold < lag_s
        ratios.append((res.threshold, lag_u))
    (t1, u1), (t2, u2) = ratios
    assert t1 / t2 == pytest.approx(u1 / u2, rel=0.10)


def test_the_bracket_and_the_cycle_reached(cases):
    _, out = cases
    for w, (_, stable), res in out:
        by_size = {s["size"]: s for s in res.starts}
        assert by_size[res.lower]["outcome"] == "rest"
        assert by_size[res.upper]["outcome"] == "cycle"
        for coord in ("x", "y"):
            assert res.cycle_amplitudes[coord] == pytest.approx(
                stable.body_amplitudes[coord], rel=0.05)
        assert res.cycle_lag_amplitude == pytest.approx(stable.lag_amplitude, rel=0.05)
        d = res.to_dict()
        assert d["status"] == "converged" and d["rpm"] == pytest.approx(w * 30 / math.pi)
        assert len(d["starts"]) == len(res.starts) >= 3


def test_no_threshold_on_a_linear_stable_model():
    from groundres.model.examples import get_example

    g = get_example("hammond1974").ground           # linear gear: every start decays
    res = ground_threshold(g, float(rpm_to_rad_s(150.0)), low=0.01, high=0.05)
    assert res.status is Status.NOT_FOUND and not res.success
    assert "comes to rest" in res.message and math.isnan(res.threshold)
    assert [s["outcome"] for s in res.starts] == ["rest", "rest"]


def test_bad_inputs():
    g = bistable_model()
    with pytest.raises(ModelError, match="high"):
        ground_threshold(g, 27.0, low=1.0, high=0.5)
    with pytest.raises(ModelError, match="direction"):
        ground_threshold(g, 27.0, low=0.1, high=1.0, direction={"x": 0.0})
    assert cyclic_lag_direction(4) == {"lag1": 1.0, "lag2": 0.0, "lag3": -1.0, "lag4": 0.0}


def test_outcome_of_each_status():
    class Sim:
        def __init__(self, status):
            self.status = status
    assert start_outcome(Sim(Status.DECAYED)) == "rest"
    for s in (Status.PERIODIC, Status.QUASI_PERIODIC, Status.DIVERGED):
        assert start_outcome(Sim(s)) == "cycle"
    assert start_outcome(Sim(Status.FAILED)) == "undecided"


def test_threshold_near_a_band_edge_where_rest_is_barely_stable():
    """hammond1974_failed at 308.3 rpm (1.2 rpm above its band): small starts decay at about
    1 %/s, never reaching the rest floor within the time cap; they are called by their
    decaying envelope, so the bisection finishes (it failed: 'did not settle'). Oracle:
    equivalent linearisation (independent of the simulations) has an unstable cycle
    below a stable one there; the threshold lies near the unstable cycle's lag amplitude
    (measured 0.324 deg against 0.373 deg) and far below the stable one's (9.8 deg)."""
    from groundres import get_example

    g = get_example("hammond1974_failed").ground
    w = rpm_to_rad_s(308.3)
    cyc = equivalent_cycles(g, w).cycles
    unstable = [c for c in cyc if not c.stable]
    stable = [c for c in cyc if c.stable]
    assert unstable and stable
    lag_u, lag_s = (math.degrees(c[0].lag_amplitude) for c in (unstable, stable))
    res = ground_threshold(g, w, low=0.25 * lag_u, high=max(lag_s, 2 * lag_u),
                           direction=cyclic_lag_direction(g.n_blades))
    assert res.success, res.message
    assert 0.6 * lag_u < res.threshold < 1.2 * lag_u < 0.1 * lag_s
    assert any(st["outcome"] == "rest" and st["status"] == "not_settled" for st in res.starts)
