"""One question, several methods: every limit cycle of any model, with the same fields.

Oracles:
* independent methods on the paper's model: the fast path (the polynomial enumeration,
  ``method="polynomial"``) against equivalent linearisation of the general model
  (``method="el"``, a scan of neutral modes: a different algorithm, sharing only the
  describing function of the quadratic damper, Eq. 24); same count, amplitude and
  frequency to 1e-9 relative, same stability, and the lag amplitude to 1e-4 (the EL
  takes its peak over a grid of azimuths);
* the physics: the paper's cycle as the model's multiblade mode (:func:`polynomial_mode`)
  is a null vector of the general model's quasi-linear dynamic matrix
  ``-a^2 M + i a (C + c_eq e_x e_x^T) + K`` (residual 1e-10 relative);
* units: the same helicopter in SI units and in its paper form by hand give the same
  cycles (speed and frequency times p0, amplitude divided by gamma);
* the questions that do not apply raise ModelError with one sentence.
"""

import numpy as np
import pytest

from groundres import GroundModel, ModelError, example, limit_cycles, unstable_bands
from groundres.model.dampers import Linear
from groundres.nonlinear.limit_cycles import methods_for, polynomial_mode

TONGUE = example("tongue1984")


@pytest.mark.parametrize("speed", [1.3, 1.8, 5.0])
def test_fast_path_equals_equivalent_linearisation_on_the_papers_model(speed):
    fast = limit_cycles(TONGUE, speed)
    slow = limit_cycles(TONGUE, speed, method="el")
    assert fast.method == "polynomial" and slow.method == "el"
    assert len(fast) == len(slow) > 0
    for a, b in zip(sorted(fast, key=lambda c: c.amplitude),
                    sorted(slow, key=lambda c: c.amplitude)):
        assert a.amplitude == pytest.approx(b.amplitude, rel=1e-9)
        assert a.frequency == pytest.approx(b.frequency, rel=1e-9)
        assert a.stable == b.stable
        assert a.lag_amplitude == pytest.approx(b.lag_amplitude, rel=1e-4)
        assert not a.quasi_periodic and not b.quasi_periodic


def test_the_papers_mode_is_a_null_vector_of_the_general_model():
    model = TONGUE
    law = model.elements[0].law
    for c in limit_cycles(model, np.linspace(1.2, 7.5, 7)).cycles:
        a = c.frequency
        v = a * abs(c.mode[0])                       # the fuselage velocity amplitude
        mass, damp, stiff = model.multiblade_mck(c.speed)
        damp = damp.copy()
        damp[0, 0] += law.equivalent_damping(v)      # Eq. (27)
        residual = (-a * a * mass + 1j * a * damp + stiff) @ c.mode
        scale = np.abs(-a * a * mass + stiff).max() * np.abs(c.mode).max()
        assert np.abs(residual).max() < 1e-10 * scale
        assert c.mode[0] == pytest.approx(c.amplitude, rel=1e-12)     # x real, = X~
    paper_mode = np.array([2.0, 1j, 0.5])
    mode = polynomial_mode(model, paper_mode)
    assert mode[0] == 2.0 and mode[3] == pytest.approx(2j / (4 * model.paper.kappa))


def test_si_helicopter_equals_its_paper_form_by_hand():
    heli_model = example("hammond1974_x")
    heli = heli_model.parameters
    weak = heli_model.with_parameters(lag_damper=heli.lag_damper_for(0.01),
                                      gear_damping=2 * 0.02 * heli.total_mass * heli.p0)
    omega = np.linspace(1.2, 3.0, 7)
    paper = limit_cycles(GroundModel.from_paper(weak.paper), omega)
    si = limit_cycles(weak, rpm=omega * heli.p0 * 30 / np.pi)
    assert len(si) == len(paper) > 0 and si.method == paper.method == "polynomial"
    for a, b in zip(si, paper):
        assert a.speed == pytest.approx(b.speed * heli.p0, rel=1e-12)
        assert a.frequency == pytest.approx(b.frequency * heli.p0, rel=1e-12)
        assert a.amplitudes["x"] == pytest.approx(b.amplitudes["x"] / heli.gamma, rel=1e-12)
        assert a.lag_amplitude == pytest.approx(b.lag_amplitude, rel=1e-9)


def test_the_method_comes_from_the_model():
    assert methods_for(TONGUE) == ("polynomial", "hb", "el")
    assert methods_for(example("hammond1974_failed")) == ("hb", "el")
    with pytest.raises(ModelError, match="no nonlinear element"):
        limit_cycles(TONGUE.with_elements(()), 2.0)
    with pytest.raises(ModelError, match="does not apply"):
        limit_cycles(example("hammond1974_failed"), rpm=260, method="polynomial")
    with pytest.raises(ModelError, match="rpm needs a model in SI units"):
        limit_cycles(TONGUE, rpm=100)
    with pytest.raises(ModelError, match="not both"):
        limit_cycles(example("hammond1974_x"), 20.0, rpm=100)


def test_a_linear_law_gives_no_isolated_cycle():
    model = GroundModel.from_paper(TONGUE.paper.with_(damper=Linear(c=0.1)))
    res = limit_cycles(model, 2.0)
    assert res.status.code == "not_isolated" and not res.success and len(res) == 0
    assert "constant c_eq" in res.message


def test_a_linear_law_is_not_isolated_by_every_method():
    """A linear law makes the model linear whatever the method (the LimitCycles docstring):
    harmonic balance and equivalent linearisation said 'success, the motion grows' where the
    polynomial said not_isolated, branches said success with no branch, and compare said
    'the approximation has rest' at a linearly unstable speed."""
    from groundres import branches, compare

    model = GroundModel.from_paper(TONGUE.paper.with_(damper=Linear(c=0.1)))
    first = limit_cycles(model, 1.3, method="polynomial")
    for method in ("hb", "el"):
        res = limit_cycles(model, 1.3, method=method)
        assert res.status.code == "not_isolated" and len(res) == 0
        assert res.messages == first.messages
    b = branches(model, 1.0, 2.0)
    assert b.status.code == "not_isolated" and not b.branches and "constant c_eq" in b.message
    with pytest.raises(ModelError, match="constant c_eq"):
        compare(model, 1.3)


def test_an_equivalent_cycle_at_the_round_off_floor_is_converged():
    """At 250 rpm the hydraulic rotor's equivalent-linearisation cycle stopped on the step
    tolerance with its equations met to 1e-10: 'stalled', and limit_cycles FAILED with no
    message. Oracle: harmonic balance's cycle (exact to truncation), within 1 % (the
    approximation is 0.1-0.8 % off on this rotor, docs/nonlinear_elements.md)."""
    model = example("hammond1974_hydraulic")
    el = limit_cycles(model, rpm=[250, 310], method="el")
    hb = limit_cycles(model, rpm=[250, 310], method="hb")
    assert el.success and el.status.code == "success", el.message
    assert len(el) == len(hb) == 2
    for a, b in zip(el.cycles, hb.cycles):
        assert a.details["status"] == "converged"
        for name in ("x", "y"):
            assert a.amplitudes[name] == pytest.approx(b.amplitudes[name], rel=1e-2)


def test_harmonic_balance_over_speeds_equals_one_call_a_speed():
    """Oracle (independent calls): the harmonic balance of two speeds in one call, whose
    solver keeps its equations from one speed to the next, gives the cycles of one call a
    speed (fresh equations, fresh equivalent model) to 1e-12."""
    g = example("hammond1974_hydraulic")
    both = limit_cycles(g, rpm=[250.0, 280.0], method="hb")
    apart = [c for r in (250.0, 280.0) for c in limit_cycles(g, rpm=r, method="hb").cycles]
    assert len(both.cycles) == len(apart) == 2
    for a, b in zip(both.cycles, apart):
        assert a.speed == b.speed and a.stable == b.stable
        assert a.frequency == pytest.approx(b.frequency, rel=1e-12)
        for k in ("x", "y"):
            assert a.amplitudes[k] == pytest.approx(b.amplitudes[k], rel=1e-12)


def test_every_method_notes_a_lag_beyond_the_small_angles():
    """tongue1984 at omega~ 1.5: the stable cycle swings the blades by about 42 deg
    (describing function) or 41 deg (harmonic balance's exact orbit of the same
    equations, an independent method), beyond the 30 deg of linear kinematics; both
    routes say so (the polynomial one said nothing), and the note names an option that
    simulate has."""
    import math

    model = example("tongue1984")
    notes = {}
    for method in ("polynomial", "hb"):
        res = limit_cycles(model, 1.5, method=method)
        lag = max(c.lag_amplitude for c in res.cycles)
        assert math.degrees(lag) > 35.0
        notes[method] = [m for m in res.messages if "swing a blade" in m]
    assert len(notes["polynomial"]) == len(notes["hb"]) == 1
    assert "--equations blades" in notes["polynomial"][0]
    assert limit_cycles(model, 3.0, method="polynomial").messages == ()


@pytest.mark.parametrize("above", [5e-4, 3e-3])
def test_the_small_cycle_just_inside_a_supercritical_band_edge_is_found(above):
    """Just above hammond1974_hydraulic's Hopf point (13.054 rad/s) the stable cycle is
    sub-micrometre. The scan took the coefficients at rest's while their change was below
    its tolerance, Re lambda stayed at the rest growth over the whole scan, and the cycle
    was missed with 'the motion grows (a simulation diverges ...)'. Oracle: the gear
    dampers' v|v| adds damping in proportion to the amplitude (c_eq = c + 8 g V / (3 pi)),
    and the growth rate grows in proportion to the distance from the edge, so the
    amplitude is linear in the speed there: the line through the cycles found 4e-3 and
    6e-3 above the edge (found before too), which passes through zero at the edge."""
    model = example("hammond1974_hydraulic")
    edge = unstable_bands(model).bands[0].low
    ref = [limit_cycles(model, edge + d, method="hb").cycles for d in (4e-3, 6e-3)]
    assert all(len(r) == 1 for r in ref)
    a, b = ref[0][0].amplitudes["y"], ref[1][0].amplitudes["y"]
    slope = (b - a) / 2e-3
    assert a - slope * 4e-3 == pytest.approx(0.0, abs=0.02 * a)      # the line's zero
    for method in ("hb", "el"):
        res = limit_cycles(model, edge + above, method=method)
        assert res.success and len(res.cycles) == 1 and res.cycles[0].stable, res.message
        y = res.cycles[0].amplitudes["y"]
        assert y == pytest.approx(a + slope * (above - 4e-3), rel=0.05)


@pytest.mark.parametrize("index", [27.2, 2, -1, True, "0"])
def test_at_takes_the_index_of_a_speed(index):
    """LimitCycles.at(27.2) (a speed, as the class docstring read "those at one speed")
    was numpy's IndexError, and at(-1) the last speed's cycles with no speed (speeds[-1:0]
    is empty). Oracle: at's meaning, speeds[i] for an index 0..N-1."""
    res = limit_cycles(TONGUE, [1.3, 1.5])
    assert res.at(1).speeds.tolist() == [1.5] and res.at(np.int64(0)).speed == 1.3
    with pytest.raises(ModelError, match=r"at takes the index of a speed in \.speeds, 0\.\.1, "
                                         r"got " + repr(index)[:3]):
        res.at(index)


@pytest.mark.parametrize("name, method", [("tongue1984", "polynomial"),
                                          ("hammond1974_failed", "hb"),
                                          ("hammond1974_failed", "el")])
def test_a_misspelt_speed_is_named_as_an_unknown_option(name, method):
    """limit_cycles(t, spead=1.3) said "give speed ... or rpm, one of them", not that spead
    is no option (a review): the options are checked before the speed. Oracle: the
    method's own keyword parameters."""
    with pytest.raises(ModelError, match=f"spead: not an option of limit_cycles \\({method}\\)"):
        limit_cycles(example(name), spead=1.3, method=method)


def test_a_fold_pair_that_harmonic_balance_cannot_reach_is_explained():
    """tongue1984 at omega~ 3.1 by harmonic balance: the describing function's fold pair
    seeds two solves, both stall (the exact fold is past this speed) and the answer was
    only 'the steps stalled with a large residual', twice. Oracle: the exact branch's fold
    (branches by harmonic balance over 2-8) lies above 3.1, so no exact cycle is there; the
    status stays FAILED (nothing proves it) and the message says why."""
    from groundres import branches

    res = limit_cycles(TONGUE, 3.1, method="hb")
    assert res.status.code == "failed" and not res.cycles
    assert "fold pair" in res.message and "exact fold may lie past this speed" in res.message
    folds = branches(TONGUE, 2.0, 8.0, method="hb", jumps=False).folds
    assert folds and min(f.speed for f in folds) > 3.1


def test_a_speed_given_twice_is_refused():
    """limit_cycles(tongue1984, [3.3, 3.3]) counted [0, 4] and listed four cycles at each
    index (a review): the answers are listed by speed value. Oracle: the same function at
    [3.3, 3.4], two cycles at each, as its docstring's listing per speed means; a repeat is
    now a ModelError naming it, for periodic_orbits and compare too."""
    import groundres

    t = groundres.example("tongue1984")
    assert list(groundres.limit_cycles(t, [3.3, 3.4]).counts) == [2, 2]
    for fun in (groundres.limit_cycles, groundres.periodic_orbits, groundres.compare):
        with pytest.raises(ModelError, match="speed gives 3.3 twice"):
            fun(t, [3.3, 3.3])
    with pytest.raises(ModelError, match="rpm gives 250 twice"):
        groundres.limit_cycles(groundres.example("hammond1974_hydraulic"), rpm=[250, 260, 250])


def test_round_off_growth_is_no_unstable_rest_state():
    """At 1e-10 rpm lco noted "the rest state is unstable (growth rate 7.68e-22 1/s)"
    beside linear's "stable" (a review). Oracle: the linear bands' verdict at that speed
    (unstable_bands's neutral threshold), which the note now shares."""
    import groundres

    g = groundres.example("hammond1974_hydraulic")
    assert not groundres.unstable_bands(g, rpm=(1e-10, 2e-10)).bands
    res = groundres.limit_cycles(g, rpm=1e-10)
    assert not res.cycles and not any("unstable" in str(m) for m in res.messages), \
        res.messages
