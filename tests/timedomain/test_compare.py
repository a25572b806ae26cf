"""The approximation against the exact answers (groundres.timedomain.compare).

Oracles and tolerance policy
----------------------------
The paper's model (tongue1984, its describing function; the grid spread over its range):

* independent method (the paper's own check, "the amplitudes and frequencies found from
  numerical integrations agreed with the results of the harmonic balance procedure"): long
  simulations of the exact equations from the DF shape settle on the cycle that shooting
  finds: first harmonic to 1e-4 and frequency to 1e-5 relative (measured <= 2e-5 and
  <= 1e-7; the margin covers slow settling where the largest multiplier is near 1);
* the describing function against the exact orbit, measured on tongue1984
  (docs/periodic_orbits.md): the DF amplitude error (first harmonics) is largest near the
  folds (20-25 % at omega~ 3.1-3.25, where the DF even predicts cycles the exact equations do
  not have), 10 % at 3.5, 1-3 % at omega~ >= 5; frequencies within 0.4 %. Tolerances on the
  grid: 15 % amplitude overall (measured 10.2 %), 3 % at the top speed (0.9 %), 1 %
  frequency; the half peak-to-peak errors the comparison reports stay within 15 % too;
* stability labels: the DF label equals the Floquet verdict on every cycle on the grid;
* individual-blade equations (A1) at small blade angles (kappa large) reproduce the
  multiblade cycle, the error shrinking like the angle squared (kappa 100 -> 1000 must
  reduce it by at least 30x; measured ~100x);
* a documented failure of the DF (the set fitted on 2026-12-12): at omega~ = 3.1 it predicts
  an unstable and a stable cycle; shooting from either finds no orbit and the exact motion
  from 1.5 times the DF stable shape decays below 1e-6; at 3.3 both exact orbits exist;
* the two approximations of the paper's model (its polynomial DF and equivalent
  linearisation) give the same comparison: errors to 1e-4.

Equivalent linearisation (EL) of hammond1974_hydraulic, whose gear dampers see one frequency
each (EL is then the describing function of each damper; the remaining error is the
neglected higher harmonics): 2 % on the amplitudes and the frequency against the exact orbit
(measured below 1 % over 150-290 rpm: docs/nonlinear_elements.md); the simulation started
on the cycle settles on that orbit (1e-5). At 340 rpm the machine is stable at rest: EL
finds no cycle and the simulation decays.
"""

import json
import math

import numpy as np
import pytest

from groundres.io.reader import example
from groundres.model.ground import GroundModel
from groundres.model.paper_form import PaperForm
from groundres.model.units import rpm_to_rad_s
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.status import Status
from groundres.timedomain.compare import Comparison, ComparisonRow, compare
from groundres.timedomain.equations import mbc_params
from groundres.timedomain.forms import form_for
from groundres.timedomain.kernel import integrate
from groundres.timedomain.orbits import periodic_orbits
from groundres.timedomain.simulate import simulate
from groundres.timedomain.starts import cycle_state

TONGUE = example("tongue1984")


@pytest.fixture(scope="module")
def table():
    lo, hi = TONGUE.speed_range
    return compare(TONGUE, np.linspace(lo, hi, 6)[1:], t_end=2500.0)


def _first(rows):
    """First-harmonic errors (DF's X~ against the orbit's) of the rows with an orbit."""
    return np.array([(r.cycle.amplitude - r.orbit.harmonics[0]) / r.orbit.harmonics[0]
                     for r in rows if r.orbit is not None])


def test_grid_has_stable_and_unstable_cycles(table):
    rows = [r for r in table.rows if r.cycle is not None]
    assert len({r.speed for r in rows}) >= 4 and table.method == "polynomial"
    assert all(r.orbit is not None and r.orbit.success for r in rows)
    stable = [r.orbit.stable for r in rows]
    assert any(stable) and not all(stable)


def test_simulation_settles_on_the_shot_orbit(table):
    rows = [r for r in table.rows if r.orbit is not None and r.orbit.stable]
    assert rows and all(r.simulation is not None for r in rows)
    for r in rows:
        sim, orb = r.simulation, r.orbit
        assert sim.status is Status.PERIODIC
        assert abs(sim.harmonics[0] / orb.harmonics[0] - 1) < 1e-4
        assert abs(sim.frequency / orb.frequency - 1) < 1e-5
    assert all(r.simulation is None for r in table.rows if r.orbit and not r.orbit.stable)


def test_describing_function_accuracy(table):
    first = _first(table.rows)
    assert np.abs(first).max() < 0.15
    assert table.max_abs_error("x") < 0.15 and table.max_abs_error("frequency") < 0.01
    top = [r for r in table.rows if r.speed == table.speeds.max() and r.orbit is not None]
    assert np.abs(_first(top)).max() < 0.03
    assert all(r.reference == "orbit" for r in table.rows if r.cycle is not None)


def test_df_labels_agree_with_floquet(table):
    assert all(r.labels_agree for r in table.rows if r.cycle is not None)


def test_two_approximations_of_the_paper_model_compare_alike():
    a, b = (compare(TONGUE, 4.5, method=m) for m in ("polynomial", "el"))
    assert (a.method, b.method) == ("polynomial", "el") and a.success and b.success
    assert len(a.rows) == len(b.rows) == 2
    for ra, rb in zip(a.rows, b.rows):
        for key in ("x", "lag", "frequency"):
            assert ra.errors[key] == pytest.approx(rb.errors[key], abs=1e-4)
        assert ra.verdict == rb.verdict and ra.labels_agree and rb.labels_agree


def _first_harmonic(sim):
    """Least squares of the final window on harmonics 0..3 of the simulation's frequency."""
    w = slice(*sim.window)
    t, x = sim.t[w], sim.states[w, 0]
    cols = [np.ones_like(t)]
    for k in (1, 2, 3):
        cols += [np.cos(k * sim.frequency * t), np.sin(k * sim.frequency * t)]
    coef = np.linalg.lstsq(np.column_stack(cols), x, rcond=None)[0]
    return float(np.hypot(coef[1], coef[2]))


def test_individual_blade_equations_reproduce_multiblade_cycle():
    lo, hi = TONGUE.speed_range
    omega = 0.75 * hi                  # on the right branch, above its fold
    errors = {}
    for kappa in (100.0, 1000.0):
        model = TONGUE.with_parameters(kappa=kappa)
        orb = max(periodic_orbits(model, omega).orbits, key=lambda o: o.amplitude)
        sim = simulate(model, omega, init=cycle_state(model, orb.seed), t_end=1500.0,
                       kinematics="exact")
        assert sim.method == "blades" and sim.success, sim.message
        errors[kappa] = abs(_first_harmonic(sim) - orb.harmonics[0]) / orb.harmonics[0]
        assert abs(sim.frequency - orb.frequency) < 1e-2 * orb.frequency
    assert errors[1000.0] < 1e-3
    assert errors[1000.0] < errors[100.0] / 30.0


def test_df_predicts_cycles_the_exact_equations_do_not_have():
    # Explicit model (the tongue1984 set as fitted on 2026-12-12): between the DF
    # fold of the right branch (3.05) and the exact fold (3.23) the DF predicts a
    # stable and an unstable cycle; the exact equations have neither.
    paper = PaperForm(epsilon=0.03974191, nu0=0.24673004, n0=0.02477575, nb=0.04)
    model = GroundModel.from_paper(paper)
    cycles = limit_cycles(model, 3.1).cycles
    assert [c.stable for c in cycles] == [False, True]
    assert not any(o.success for o in periodic_orbits(model, 3.1))
    y0 = cycle_state(model, cycles[1], 1.5)
    form = form_for(model, 3.1, start=y0)
    assert form.name == "paper"
    res = integrate(mbc_params(paper, 3.1), form.start(y0, 3.1), (0.0, 4000.0), rtol=1e-10,
                    t_eval=np.linspace(3900.0, 4000.0, 500))
    assert res.success and np.abs(res.y[0]).max() < 1e-6
    assert all(o.success for o in periodic_orbits(model, 3.3))
    # the comparison says so: no orbit from either cycle, the stable one's simulation decays
    cmp = compare(model, 3.1)
    assert [r.orbit.success for r in cmp.rows] == [False, False] and not cmp.success
    assert cmp.rows[1].simulation.status is Status.DECAYED and cmp.rows[1].reference is None
    assert "no exact orbit" in cmp.rows[1].verdict


# -- equivalent linearisation of a helicopter ---------------------------------------------------
RPM = (210.0, 260.0, 340.0)


@pytest.fixture(scope="module")
def comparison() -> Comparison:
    return compare(example("hammond1974_hydraulic"), rpm=list(RPM))


def test_rows_carry_the_inputs(comparison):
    assert isinstance(comparison, Comparison) and comparison.method == "el"
    assert len(comparison.rows) == len(RPM)
    for rpm, row in zip(RPM, comparison.rows):
        assert isinstance(row, ComparisonRow)
        assert row.speed == pytest.approx(float(rpm_to_rad_s(rpm)))
        assert row.simulation.speed == pytest.approx(row.speed)
        assert set(row.errors) == {"x", "y", "lag", "frequency"}
    assert comparison.success and comparison.rows[0].status is Status.SUCCESS


@pytest.mark.parametrize("k", [0, 1])
def test_el_matches_the_exact_orbit_in_the_band(comparison, k):
    row = comparison.rows[k]
    assert row.cycle is not None and row.cycle.stable and row.reference == "orbit"
    assert row.simulation.status is Status.PERIODIC and row.orbit.stable
    assert row.verdict == "stable cycle, exact orbit stable, the simulation is periodic"
    for key in ("x", "y", "lag", "frequency"):
        assert row.errors[key] is not None
        assert abs(row.errors[key]) < 0.02, (key, row.errors[key])
    # the error is what it says: (EL - exact) / exact
    orb, sim = row.orbit, row.simulation
    expected = (row.cycle.amplitudes["y"] - orb.amplitudes["y"]) / orb.amplitudes["y"]
    assert row.errors["y"] == pytest.approx(expected)
    assert sim.amplitudes["y"] == pytest.approx(orb.amplitudes["y"], rel=1e-5)
    # a cycle of some millimetres, not the trivial agreement of two zeros
    assert orb.amplitudes["y"] > 1e-3


def test_both_at_rest_where_stable(comparison):
    row = comparison.rows[2]
    assert row.cycle is None and row.orbit is None
    assert row.simulation.status is Status.DECAYED
    assert all(v is None for v in row.errors.values())
    assert row.verdict.startswith("both at rest")
    assert row.success


def test_table_rows_structure(comparison):
    rows = comparison.table_rows()
    assert len(rows) == len(RPM)
    keys = ["rpm", "x_approx_m", "x_exact_m", "y_approx_m", "y_exact_m", "lag_approx_deg",
            "lag_exact_deg", "frequency_approx_rad_s", "frequency_exact_rad_s", "error_x_pct",
            "error_y_pct", "error_lag_pct", "error_frequency_pct", "reference", "sim_status",
            "verdict"]
    for r in rows:
        assert list(r) == keys
    band, rest = rows[1], rows[2]
    assert band["rpm"] == pytest.approx(260.0)
    assert band["lag_approx_deg"] == pytest.approx(
        math.degrees(comparison.rows[1].cycle.lag_amplitude))
    assert band["error_x_pct"] == pytest.approx(100 * comparison.rows[1].errors["x"])
    assert band["sim_status"] == "periodic" and band["reference"] == "orbit"
    assert rest["x_approx_m"] is None and rest["x_exact_m"] is None and rest["error_y_pct"] is None
    assert rest["sim_status"] == "decayed" and rest["reference"] is None
    json.dumps(rows)
    json.dumps(comparison.to_dict())


def test_init_is_used():
    res = compare(example("hammond1974_hydraulic"), rpm=340.0, init="x=0.01")
    assert res.rows[0].simulation.init == {"x": 0.01}
    assert res.rows[0].simulation.status is Status.DECAYED


def test_a_failed_damper_torus_is_simulated_from_its_floquet_mode():
    """hammond1974_failed at 32.5 rad/s (310 rpm), near the fold of the stable torus: the
    equivalent-linearisation cycle's simulation starts from its Floquet mode (fuselage and
    blades), not from its fuselage amplitudes alone, from which the motion decayed and the
    row said "the simulation decayed to rest" beside a stable torus. Oracle: harmonic
    balance's torus at that speed (an independent method); the simulation's amplitudes,
    half peak-to-peak over its last window of a modulated motion, within 1 % of it
    (measured 0.03-0.1 %)."""
    g = example("hammond1974_failed")
    res = compare(g, 32.5)
    assert res.method == "el"
    row = next(r for r in res.rows if r.cycle is not None and r.cycle.stable)
    assert row.simulation.status is Status.QUASI_PERIODIC, row.verdict
    assert row.reference == "simulation"
    exact = max(limit_cycles(g, 32.5, method="hb").cycles,
                key=lambda c: c.amplitudes["y"])
    assert exact.stable
    for c in ("x", "y"):
        assert row.simulation.amplitudes[c] == pytest.approx(exact.amplitudes[c], rel=1e-2)


def test_results_state_status_and_method_in_their_dicts(table):
    """Every result's dict carries status, success and message, and the method (issue 16,
    one status model): Comparison.to_dict had no status, Design.to_dict no method, and
    Branches.message was '' on success by two methods and 'success' by the third."""
    from groundres import branches, design

    d = table.to_dict()
    assert d["status"] == table.status.code and d["success"] == table.success
    des = design(TONGUE, 0.5, 8.0, parts=("margin",)).to_dict()
    assert des["method"] == "multiblade"
    messages = {m: branches(TONGUE, 1.0, 2.0, method=m, jumps=False).message
                for m in ("polynomial", "hb", "el")}
    assert len(set(messages.values())) == 1, messages


def test_cycles_of_another_speed_or_model_are_refused():
    """compare(tongue1984, 1.3, cycles=limit_cycles(tongue1984, 1.5)) compared the 1.5
    cycle with the orbit at 1.3, and hammond1974_hydraulic's cycles were "compared" on
    tongue1984 with success (a review). Oracle: the cycles' own model and speeds (1e-9
    relative, as periodic_orbits)."""
    from groundres.errors import ModelError

    with pytest.raises(ModelError, match=r"cycles are at 1.5 omega~, not at the speeds asked "
                                         r"\(1.3 omega~\)"):
        compare(TONGUE, 1.3, cycles=limit_cycles(TONGUE, 1.5))
    hydraulic = example("hammond1974_hydraulic")
    with pytest.raises(ModelError, match="cycles are of another model, "
                                         "'hammond1974_hydraulic' \\(not 'tongue1984'"):
        compare(TONGUE, 1.3, cycles=limit_cycles(hydraulic, 27.0))
    with pytest.raises(ModelError, match="cycles must be a LimitCycles"):
        compare(TONGUE, 1.3, cycles=[])


def test_bad_kinematics_is_refused_before_anything_runs():
    """kinematics="bogus" gave a Comparison with status failed, the message buried in a row
    (a review). Oracle: the house rule, bad input is a ModelError naming it, up front."""
    from groundres.errors import ModelError

    for bad in ("bogus", ["linear"]):
        with pytest.raises(ModelError, match="kinematics must be one of linear, exact, "
                                             "second_order, got "):
            compare(TONGUE, 1.3, kinematics=bad)


def test_a_misspelt_speed_is_named_as_an_unknown_option():
    """compare(t, spead=1.3) said "give speed ... or rpm, one of them" (a review): the
    options are checked before the speed. Oracle: simulate's keyword parameters."""
    from groundres.errors import ModelError

    with pytest.raises(ModelError, match="spead: not an option of compare"):
        compare(TONGUE, spead=1.3)


@pytest.mark.parametrize("init", ["q=1", {"x": "a"}, [1.0, 2.0]])
def test_a_bad_start_is_refused_before_anything_runs(init):
    """compare(t, 2.0, init="q=1") returned a Comparison with status failed, the
    ModelError of simulate buried in its row's message (a new user's review). Oracle:
    simulate(t, 2.0, init=...) itself, which refuses the same start with a ModelError (the
    house rule, bad input is a ModelError naming it, up front)."""
    from groundres.errors import ModelError
    from groundres.timedomain.simulate import simulate

    with pytest.raises(ModelError) as direct:
        simulate(TONGUE, 2.0, init=init)
    with pytest.raises(ModelError) as compared:
        compare(TONGUE, 2.0, init=init)
    assert str(compared.value) == str(direct.value)
