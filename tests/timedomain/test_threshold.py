"""The basin threshold: the unstable limit cycle as the boundary of the basin of rest.

Oracles and tolerance policy
----------------------------
The paper's model (tongue1984; speeds relative to the example's range):

* the paper's statement (Tongue 1984, discussion of Fig. 12): the unstable locus separates
  the zero solution's basin from the large stable cycle's. Started from the unstable cycle's
  shape scaled by 0.9 the exact motion (Eqs. 21-23) decays; scaled by 1.1 it grows to the
  large cycle. Checked where an unstable and a stable cycle coexist.
* independent method: the bisected threshold along the cycle's shape, ``s* X~_u``, lands on
  the exact unstable periodic orbit found by shooting (the basin boundary is that orbit's
  stable manifold, which contains it); tolerance 5 % (measured 0.2-3 %, the residual being
  the DF shape's error);
* the paper's "progressively smaller perturbation ... as omega grows": the critical
  amplitude decreases with omega~ on the right branch like ``1 / omega~`` (``omega~ X_crit``
  varies by less than 25 % over the range, measured 16 % from 3.5 to 8);
* the two methods on one problem: the batch of the paper's Eqs. (21)-(23) and one
  simulation a start bisect the same boundary: thresholds within 1e-3 (measured 4e-5).

Hammond's (1974) x-y helicopter with a relief-valve lag damper on every blade (4067.5 N m
s/rad up to 0.02 rad/s, 1500 beyond: small motions damped, large ones not) and quadratic
gear dampers (2e5, 1e5 N s^2/m^2) that bound the large motion: at 230 and 260 rpm its rest
state is linearly stable and the equivalent linearisation (nonlinear.equivalent, an
independent method) finds an unstable cycle below a stable one. (i) the threshold of a
cyclic lag start lies between the unstable and the stable cycle's lag amplitude, and the
ratio of the thresholds at the two speeds equals the ratio of the unstable cycles' lag
amplitudes to 10 %; the cycle the upper start reaches is the EL stable one to 5 % in x, y
and lag; (ii) the bisection's own invariant: the final lower start came to rest and the
upper one reached a cycle, with the bracket narrower than rel_tol; (iii) a linear model (no
cycle) gives NOT_FOUND, not a number.
"""

import math

import numpy as np
import pytest

from groundres.errors import ModelError
from groundres.io.reader import example
from groundres.linear.bands import growth_rate
from groundres.model.dampers import ReliefValve
from groundres.model.elements import Element
from groundres.model.units import rpm_to_rad_s
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.status import Status
from groundres.timedomain.orbits import periodic_orbits
from groundres.timedomain.simulate import simulate
from groundres.timedomain.starts import cycle_state
from groundres.timedomain.threshold import (Outcome, basin_threshold, coexisting_pair,
                                            cyclic_lag_direction, start_outcome)

TONGUE = example("tongue1984")
HI = TONGUE.speed_range[1]
SPEEDS = [0.5 * HI, 0.75 * HI, HI]


# -- the paper's model --------------------------------------------------------------------------
def test_unstable_cycle_separates_the_basins():
    for w in SPEEDS[1:]:
        pair = coexisting_pair(limit_cycles(TONGUE, w).cycles)
        assert pair is not None
        outcomes = []
        for scale in (0.9, 1.1):
            sim = simulate(TONGUE, w, init=cycle_state(TONGUE, pair[0], scale), t_end=1500.0)
            outcomes.append(start_outcome(sim))
        assert outcomes == [Outcome.REST, Outcome.CYCLE]


@pytest.fixture(scope="module")
def threshold():
    return basin_threshold(TONGUE, SPEEDS, rel_tol=1e-3)


def test_threshold_lands_on_the_exact_unstable_orbit(threshold):
    assert threshold.method == "batch"
    assert threshold.success and threshold.row_success.all(), threshold.message
    for w, amp in zip(threshold.speeds, threshold.critical_amplitude):
        orbit = periodic_orbits(TONGUE, w).orbits[0]                   # the lower one
        assert orbit.success and not orbit.stable
        assert abs(amp - orbit.harmonics[0]) < 0.05 * orbit.harmonics[0]


def test_progressively_smaller_perturbation(threshold):
    amp = threshold.critical_amplitude
    assert np.all(np.diff(amp) < 0)
    product = threshold.speeds * amp
    assert product.max() / product.min() < 1.25


def test_batch_and_simulations_find_one_threshold(threshold):
    w = SPEEDS[1]
    sim = basin_threshold(TONGUE, w, method="simulate", rel_tol=1e-3)
    assert sim.method == "simulate" and sim.success, sim.message
    assert sim.threshold[0] == pytest.approx(threshold.threshold[1], rel=1e-3)
    outcomes = {s["outcome"] for s in sim.rows[0].starts}
    assert outcomes == {"rest", "cycle"}


def test_failures_recorded_and_bad_direction_named():
    res = basin_threshold(TONGUE, [TONGUE.speed_range[0]], direction={"x": 1.0})
    assert not res.success and not res.row_success[0]
    assert res.statuses[0] is Status.NOT_APPLICABLE and "no unstable cycle" in res.messages[0]
    assert res.status is Status.NOT_APPLICABLE      # no run it applies to: not a failure
    assert np.isnan(res.threshold[0])
    with pytest.raises(ModelError, match="direction must be"):
        basin_threshold(TONGUE, [HI], direction="phi9")
    with pytest.raises(ModelError, match="method"):
        basin_threshold(example("hammond1974_hydraulic"), 27.0, method="batch")


def test_bisection_cut_short_is_not_a_threshold():
    """Two halvings of the bracket (0.5, 2) leave it 0.375 wide, far above rel_tol: the
    speed is MAX_ITERATIONS with no critical scale, not a number of that precision."""
    res = basin_threshold(TONGUE, [HI], max_iter=2)
    assert res.statuses == (Status.MAX_ITERATIONS,) and not res.success
    assert np.isnan(res.threshold[0]) and "after 2 bisection steps" in res.messages[0]


# -- any model -----------------------------------------------------------------------------------
SPEEDS_RPM = (230.0, 260.0)


def bistable_model():
    return example("hammond1974").with_parameters(
        lag_damper=0.0, hydraulic_coefficient=2e5, hydraulic_coefficient_y=1e5,
        elements=(Element(ReliefValve(c1=4067.5, v_relief=0.02, c2=1500.0), "lag"),))


@pytest.fixture(scope="module")
def cases():
    g = bistable_model()
    out = []
    for rpm in SPEEDS_RPM:
        w = float(rpm_to_rad_s(rpm))
        cycles = list(limit_cycles(g, w).cycles)
        res = basin_threshold(g, w, low=0.1, high=7.0, direction=cyclic_lag_direction(4))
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
        assert res.method == "simulate" and res.success, res.message
        (row,) = res.rows
        assert row.status is Status.CONVERGED
        assert row.upper / row.lower - 1 < 0.02
        lag_u, lag_s = (math.degrees(c.lag_amplitude) for c in (unstable, stable))
        assert lag_u < row.threshold < lag_s
        ratios.append((row.threshold, lag_u))
    (t1, u1), (t2, u2) = ratios
    assert t1 / t2 == pytest.approx(u1 / u2, rel=0.10)


def test_the_bracket_and_the_cycle_reached(cases):
    _, out = cases
    for w, (_, stable), res in out:
        (row,) = res.rows
        by_size = {s["size"]: s for s in row.starts}
        assert by_size[row.lower]["outcome"] == "rest"
        assert by_size[row.upper]["outcome"] == "cycle"
        for coord in ("x", "y"):
            assert row.cycle_amplitudes[coord] == pytest.approx(stable.amplitudes[coord],
                                                                rel=0.05)
        assert row.cycle_lag_amplitude == pytest.approx(stable.lag_amplitude, rel=0.05)
        d = res.to_dict()["rows"][0]
        assert d["status"] == "converged" and d["rpm"] == pytest.approx(w * 30 / math.pi)
        assert len(d["starts"]) == len(row.starts) >= 3


def test_no_threshold_on_a_linear_stable_model():
    g = example("hammond1974")                     # linear gear: every start decays
    res = basin_threshold(g, float(rpm_to_rad_s(150.0)), direction={"x": 1.0}, low=0.01,
                          high=0.05)
    (row,) = res.rows
    assert row.status is Status.NOT_FOUND and not res.success
    assert "comes to rest" in row.message and math.isnan(row.threshold)
    assert [s["outcome"] for s in row.starts] == ["rest"]


def test_bad_inputs():
    g = bistable_model()
    with pytest.raises(ModelError, match="high"):
        basin_threshold(g, 27.0, low=1.0, high=0.5, direction={"x": 1.0})
    with pytest.raises(ModelError, match="direction"):
        basin_threshold(g, 27.0, low=0.1, high=1.0, direction={"x": 0.0})
    assert cyclic_lag_direction(4) == {"lag1": 1.0, "lag2": 0.0, "lag3": -1.0, "lag4": 0.0}


def test_outcome_of_each_status():
    class Sim:
        def __init__(self, status):
            self.status = status
    assert start_outcome(Sim(Status.DECAYED)) is Outcome.REST
    for s in (Status.PERIODIC, Status.QUASI_PERIODIC, Status.DIVERGED):
        assert start_outcome(Sim(s)) is Outcome.CYCLE
    assert start_outcome(Sim(Status.FAILED)) is Outcome.UNDECIDED
    assert [o.value for o in Outcome] == ["rest", "cycle", "undecided", "failed"]


def test_threshold_near_a_band_edge_where_rest_is_barely_stable():
    """hammond1974_failed at 308.3 rpm (1.2 rpm above its band): small starts decay at about
    1 %/s, never reaching the rest floor within the time cap; they are called by their
    decaying envelope, so the bisection finishes (it failed: 'did not settle'). Oracle:
    equivalent linearisation (independent of the simulations) has an unstable cycle
    below a stable one there; the threshold lies near the unstable cycle's lag amplitude
    (measured 0.324 deg against 0.373 deg) and far below the stable one's (9.8 deg)."""
    g = example("hammond1974_failed")
    w = float(rpm_to_rad_s(308.3))
    cyc = limit_cycles(g, w).cycles
    unstable = [c for c in cyc if not c.stable]
    stable = [c for c in cyc if c.stable]
    assert unstable and stable
    lag_u, lag_s = (math.degrees(c[0].lag_amplitude) for c in (unstable, stable))
    res = basin_threshold(g, w, low=0.25 * lag_u, high=max(lag_s, 2 * lag_u),
                          direction=cyclic_lag_direction(g.n_blades))
    assert res.success, res.message
    (row,) = res.rows
    assert 0.6 * lag_u < row.threshold < 1.2 * lag_u < 0.1 * lag_s
    assert any(st["outcome"] == "rest" and st["status"] == "not_settled" for st in row.starts)


def test_a_bracket_and_t_end_are_checked_by_name():
    """A review: low=-1.0 alone was accepted and ignored (the bracket is used only with
    both ends), and t_end=-1 was refused as the internal "t_span". Oracle: the docstring
    (sizes > 0 bracketing the threshold; a simulated time > 0), in the caller's names."""
    tongue = example("tongue1984")
    with pytest.raises(ModelError, match=r"low must be in \(0, inf\), got -1"):
        basin_threshold(tongue, 1.75, low=-1.0)
    with pytest.raises(ModelError, match="give low and high together"):
        basin_threshold(tongue, 1.75, low=0.5)
    with pytest.raises(ModelError, match="give low and high together"):
        basin_threshold(tongue, 1.75, high=2.0)
    with pytest.raises(ModelError, match=r"t_end must be in \(0, 1e\+07\], got -1"):
        basin_threshold(tongue, 1.75, t_end=-1)


def test_a_misspelt_speed_is_named_as_an_unknown_option():
    """basin_threshold(t, spead=1.75) said "give speed ... or rpm, one of them" (a review):
    the options are checked before the speed. Oracle: simulate's keyword parameters."""
    with pytest.raises(ModelError, match="spead: not an option of basin_threshold"):
        basin_threshold(example("tongue1984"), spead=1.75)
