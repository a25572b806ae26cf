"""Exact periodic orbits of a model's multiblade equations (shooting, Floquet), any model.

Oracles and tolerance policy:

* an independent method: a long simulation of the *individual-blade* equations
  (compiled kernel, :func:`simulate` with ``method="blades"``: other equations form,
  other integrator, amplitudes from the sampled final window) of
  ``hammond1974_hydraulic`` at 260 rpm settles on the stable orbit; amplitudes
  to 1e-5 relative (measured 2e-7: peak sampling of the window), frequency 1e-6
  (measured 1e-9), largest lag amplitude 5e-4 (measured 4e-5: the window meets
  the torus at finitely many azimuths);
* the equivalent linearisation (an approximation of these equations): the
  orbit's amplitude and frequency within a few per cent of it, but not equal
  (measured 0.3 % and 0.05 %);
* the two coordinate systems of one vector field on the paper's model: the model's
  multiblade coordinates against the paper's (x~, eta~, phi~) of Eqs. (21)-(23) (the fast
  path): frequency and amplitude to 1e-7, multipliers to 1e-6, same stability;
* the Floquet verdict: the stable orbit attracts (the simulation above starts
  far from it); the unstable orbit of the paper's model at omega~ = 5 repels
  (individual-blade simulations started 3 % inside decay, 3 % outside reach the
  large stable orbit).
"""

import json
import math

import numpy as np
import pytest

from groundres.cli import main
from groundres.errors import ModelError
from groundres.io.reader import example
from groundres.model.elements import Element
from groundres.model.units import rpm_to_rad_s
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.status import Status
from groundres.timedomain.forms import Form
from groundres.timedomain.field import OrbitField
from groundres.timedomain.orbits import orbit_from_seed, periodic_orbits
from groundres.timedomain.simulate import simulate

W260 = float(rpm_to_rad_s(260.0))


@pytest.fixture(scope="module")
def hammond():
    return example("hammond1974_hydraulic")


@pytest.fixture(scope="module")
def hammond_orbits(hammond):
    """Shot from the equivalent-linearisation cycle (the default seeds are harmonic
    balance's, the model's own method: tests/nonlinear/test_harmonic.py)."""
    return periodic_orbits(hammond, W260, cycles=limit_cycles(hammond, W260, method="el"))


def test_the_default_seeds_are_the_harmonic_balance_cycles(hammond, hammond_orbits):
    (orbit,) = periodic_orbits(hammond, W260).orbits
    assert orbit.seed.method == "hb" and orbit.success and orbit.iterations <= 3
    (ref,) = hammond_orbits.orbits
    assert orbit.amplitudes["y"] == pytest.approx(ref.amplitudes["y"], rel=1e-8)
    assert abs(orbit.approximation_error) < 1e-3


@pytest.fixture(scope="module")
def paper():
    return example("tongue1984")


def _blade_state(g, y, speed):
    """Individual-blade state of the multiblade state ``y`` at t = 0."""
    size = g.n_body + g.n_blades
    return Form("multiblade", g, np.zeros(0), basis=np.eye(size)).blades(y, [0.0], [speed])[0]


def test_stable_orbit_is_where_the_individual_blade_simulation_settles(hammond,
                                                                       hammond_orbits):
    (orbit,) = hammond_orbits.orbits
    assert hammond_orbits.method == "multiblade"
    assert orbit.success and orbit.stable and orbit.max_multiplier < 1
    assert abs(orbit.trivial_multiplier - 1) < 1e-6
    sim = simulate(hammond, W260, method="blades")            # from 0.05 m: far outside
    assert sim.status is Status.PERIODIC
    for name in ("x", "y"):
        assert orbit.amplitudes[name] == pytest.approx(sim.amplitudes[name], rel=1e-5)
    assert orbit.hub_amplitudes == pytest.approx(sim.hub_amplitudes, rel=1e-5)
    assert orbit.frequency == pytest.approx(sim.frequency, rel=1e-6)
    assert orbit.lag_amplitude == pytest.approx(sim.lag_amplitude, rel=5e-4)


def test_orbit_is_close_to_but_not_the_equivalent_linearisation(hammond, hammond_orbits):
    (orbit,) = hammond_orbits.orbits
    cycle = orbit.seed
    (el,) = limit_cycles(hammond, W260, method="el").cycles
    assert cycle.method == "el" and cycle.amplitudes == el.amplitudes   # the EL cycle
    for name in ("x", "y"):
        err = abs(cycle.amplitudes[name] / orbit.amplitudes[name] - 1)
        assert 1e-4 < err < 0.03
    assert 1e-5 < abs(cycle.frequency / orbit.frequency - 1) < 0.01
    assert 1e-4 < abs(cycle.lag_amplitude / orbit.lag_amplitude - 1) < 0.03
    assert orbit.stable == cycle.stable
    assert orbit.approximation_error == pytest.approx(
        (cycle.amplitudes["y"] - orbit.amplitudes["y"]) / orbit.amplitudes["y"])
    row = orbit.to_dict()
    assert row["amplitudes"]["y"] == orbit.amplitudes["y"]
    assert row["period"] == pytest.approx(2 * math.pi / row["frequency"], rel=1e-14)


@pytest.mark.parametrize("omega", [1.5, 5.0])
def test_paper_coordinates_and_multiblade_coordinates_agree(paper, omega):
    ref = periodic_orbits(paper, omega, method="paper")
    got = periodic_orbits(paper, omega, method="multiblade")
    assert ref.method == "paper" and got.method == "multiblade"
    assert len(got) == len(ref) > 0 and ref.success and got.success
    for a, b in zip(got, ref):
        assert a.frequency == pytest.approx(b.frequency, rel=1e-7)
        assert a.amplitudes["x"] == pytest.approx(b.amplitudes["x"], rel=1e-7)
        assert a.harmonics[0] == pytest.approx(b.harmonics[0], rel=1e-7)
        assert a.lag_amplitude == pytest.approx(b.lag_amplitude, rel=1e-7)
        assert a.stable == b.stable
        assert a.max_multiplier == pytest.approx(b.max_multiplier, abs=1e-6)
    assert got.to_dict()["orbits"][0]["speed"] == omega


def test_unstable_orbit_repels(paper):
    small, big = periodic_orbits(paper, 5.0).orbits
    assert not small.stable and big.stable
    for factor, settles_at in ((0.97, 0.0), (1.03, big.amplitudes["x"])):
        sim = simulate(paper, 5.0, init=_blade_state(paper, factor * small.y0, 5.0),
                       method="blades")
        if settles_at == 0.0:
            assert sim.status is Status.DECAYED
        else:
            assert sim.status is Status.PERIODIC
            assert sim.amplitudes["x"] == pytest.approx(settles_at, rel=1e-4)


def test_given_seeds_converge_and_duplicates_are_merged(hammond, hammond_orbits):
    (orbit,) = hammond_orbits.orbits
    seeds = [(orbit.y0 * 1.02, orbit.period * 1.003), (orbit.y0 * 0.98, orbit.period)]
    res = periodic_orbits(hammond, W260, seeds=seeds)
    assert len(res) == 1 and res.success
    assert res[0].amplitudes["y"] == pytest.approx(orbit.amplitudes["y"], rel=1e-8)
    one = orbit_from_seed(hammond, W260, orbit.y0, orbit.period)
    assert one.iterations <= 1 and one.success


def test_the_jacobian_is_that_of_the_vector_field(hammond, hammond_orbits):
    fld = OrbitField(hammond, "multiblade")
    fun, jac, dfdp = fld.fun, fld.jac, fld.dfdp
    y = hammond_orbits[0].y0 + 1e-3 * np.linspace(-1, 1, hammond_orbits[0].y0.size)
    h = 1e-7
    fd = np.column_stack([(fun(y + h * e, W260) - fun(y - h * e, W260)) / (2 * h)
                          for e in np.eye(y.size)])
    assert np.allclose(jac(y, W260), fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max())
    dw = (fun(y, W260 + 1e-4) - fun(y, W260 - 1e-4)) / 2e-4
    assert np.allclose(dfdp(y, W260), dw, rtol=1e-6, atol=1e-9 * np.abs(dw).max())


def test_models_without_a_periodic_steady_state_are_refused(hammond):
    dissimilar = hammond.with_rotor(hammond.rotor.with_blade(0, lag_damper=0.0))
    with pytest.raises(ModelError, match="simulate"):
        periodic_orbits(dissimilar, W260)
    lag = hammond.with_elements(hammond.elements + (Element(law=hammond.elements[0].law,
                                                            at="lag"),))
    with pytest.raises(ModelError, match="acts on a blade.*simulate"):
        periodic_orbits(lag, W260)
    with pytest.raises(ModelError, match="no nonlinear element"):
        periodic_orbits(hammond.with_elements(()), W260)
    with pytest.raises(ModelError, match="12 entries"):
        orbit_from_seed(hammond, W260, np.zeros(5), 0.3)


# -- groundres orbit ------------------------------------------------------------------------
def _cli(capsys, *argv):
    status = main(["orbit", *argv])
    out, err = capsys.readouterr()
    return status, (json.loads(out) if "--json" in argv and status in (0, 3) else out), err


def test_cli_reports_the_library_orbit(capsys, hammond):
    status, out, _ = _cli(capsys, "--example", "hammond1974_hydraulic", "--rpm", "260",
                          "--json")
    assert status == 0 and out["model"]["name"] == "hammond1974_hydraulic"
    assert list(out)[:4] == ["command", "model", "method", "units"]
    assert out["speeds_rpm"] == [pytest.approx(260.0)] and out["counts"] == [1]
    (row,) = out["solutions"]
    orbit = periodic_orbits(hammond, W260)[0]
    assert row["success"] and row["stable"] and row["max_multiplier"] < 1
    assert row["amplitude_x_m"] == pytest.approx(orbit.amplitudes["x"], rel=1e-9)
    assert row["hub_amplitude_y_m"] == pytest.approx(orbit.hub_amplitudes[1], rel=1e-9)
    assert row["frequency_hz"] == pytest.approx(row["frequency_rad_s"] / (2 * math.pi))
    assert row["period_s"] == pytest.approx(orbit.period, rel=1e-9)
    assert row["lag_amplitude_deg"] == pytest.approx(math.degrees(orbit.lag_amplitude),
                                                     rel=1e-9)
    seed = row["seed"]
    assert seed["stable"] and seed["method"] == "hb"
    assert seed["amplitude_y_m"] == pytest.approx(orbit.seed.amplitudes["y"], rel=1e-6)
    assert row["approximation_error"] == pytest.approx(
        (seed["amplitude_y_m"] - row["amplitude_y_m"]) / row["amplitude_y_m"], rel=1e-6)
    status, text, _ = _cli(capsys, "--example", "hammond1974_hydraulic", "--rpm", "260")
    assert status == 0 and "stable" in text and "%" in text


def test_cli_answers_a_torus_model_by_harmonic_balance(capsys):
    """Nonlinear lag dampers: no periodic orbit, the steady state is a torus. Oracle: a
    simulation of the individual-blade equations (another method: no truncation) settles
    on it, amplitudes to 0.5 %."""
    status, out, err = _cli(capsys, "--example", "hammond1974_lagdampers", "--rpm", "260",
                            "--json")
    assert status == 0 and out["method"] == "hb" and out["counts"] == [1], err
    (row,) = out["solutions"]
    assert row["quasi_periodic"] and row["stable"] and row["period"] is None
    sim = simulate(example("hammond1974_lagdampers"), W260, method="blades")
    assert sim.status in (Status.PERIODIC, Status.QUASI_PERIODIC)
    for name in ("x", "y"):
        assert sim.amplitudes[name] == pytest.approx(row[f"amplitude_{name}_m"], rel=5e-3)
    assert math.degrees(sim.lag_amplitude) == pytest.approx(row["lag_amplitude_deg"],
                                                            rel=5e-3)


def test_cli_refuses_a_model_without_a_nonlinear_element(capsys, tmp_path):
    from groundres.io.reader import shipped_model_path

    text = open(shipped_model_path("hammond1974_x")).read()
    path = tmp_path / "linear.toml"
    path.write_text(text.replace("hydraulic_coefficient_N_s2_per_m2 = 1.0e5", ""))
    status, out, err = _cli(capsys, "--model", str(path), "--rpm", "260", "--json")
    assert status == 2 and out == "" and err.count("\n") == 1
    assert "nonlinear element" in err, err


def test_cli_exits_3_when_no_predicted_orbit_converges(capsys, monkeypatch):
    from groundres.timedomain import orbits

    real = orbits.solve_orbit

    def one_iteration(flow, y0, *args, **kwargs):   # Newton stopped early, far away
        res = real(flow, 1.3 * y0, *args, **(kwargs | {"max_iter": 1}))
        assert not res.success
        return res

    monkeypatch.setattr(orbits, "solve_orbit", one_iteration)
    status, out, _ = _cli(capsys, "--example", "hammond1974_hydraulic", "--rpm", "260",
                          "--json")
    assert status == 3
    (row,) = out["solutions"]
    assert row["success"] is False and row["status"] == Status.MAX_ITERATIONS.code
    assert row["amplitude_x_m"] is None and row["stable"] is None and row["message"]
    assert row["seed"]["stable"] and row["approximation_error"] is None
