"""Exact periodic orbits of a GroundModel's multiblade equations (shooting, Floquet).

Oracles and tolerance policy:

* an independent method: a long simulation of the *individual-blade* equations
  (compiled kernel, :func:`simulate_ground`: other equations form, other
  integrator, amplitudes from the sampled final window) of
  ``hammond1974_hydraulic`` at 260 rpm settles on the stable orbit; amplitudes
  to 1e-5 relative (measured 2e-7: peak sampling of the window), frequency 1e-6
  (measured 1e-9), largest lag amplitude 5e-4 (measured 4e-5: the window meets
  the torus at finitely many azimuths);
* the equivalent linearisation (an approximation of these equations): the
  orbit's amplitude and frequency within a few per cent of it, but not equal
  (measured 0.3 % and 0.05 %);
* the paper's model through this general path reproduces
  :func:`groundres.timedomain.orbits.periodic_orbit` (same equations in another
  assembly, Eqs. 21-23): frequency and amplitude to 1e-7, multipliers to 1e-6,
  same stability;
* the Floquet verdict: the stable orbit attracts (the simulation above starts
  far from it); the unstable orbit of the paper's model at omega~ = 5 repels
  (individual-blade simulations started 3 % inside decay, 3 % outside reach the
  large stable orbit).
"""

import math

import numpy as np
import pytest

import groundres.io as gio
from groundres.errors import ModelError
from groundres.model.elements import Element
from groundres.model.examples import get_example
from groundres.model.ground import from_rotorcraft
from groundres.model.units import rpm_to_rad_s
from groundres.nonlinear.equivalent import equivalent_cycles
from groundres.timedomain.ground_orbits import (ground_orbit_from_seed, ground_periodic_orbits,
                                                multiblade_vector_field)
from groundres.timedomain.motion import simulate_ground
from groundres.timedomain.orbits import periodic_orbit

W260 = float(rpm_to_rad_s(260.0))


@pytest.fixture(scope="module")
def hammond():
    return get_example("hammond1974_hydraulic").ground


@pytest.fixture(scope="module")
def hammond_orbits(hammond):
    return ground_periodic_orbits(hammond, W260)


@pytest.fixture(scope="module")
def paper():
    rc = gio.load_model(gio.shipped_model_path("tongue1984")).model
    return rc, GroundModel.from_paper(rc)


def _blade_init(g, y, speed) -> dict:
    """Individual-blade start (simulate_ground's names, lag angles in degrees) of the
    multiblade state ``y``: ``zeta_k = z0 + z1c cos psi_k + z1s sin psi_k + (-1)^k zd``
    at ``psi_k = 2 pi k / n`` (t = 0), written out here for n = 4."""
    assert g.n_blades == 4
    m, size = g.n_body, g.n_body + 4
    z, dz = y[m:size], y[size + m:]
    init = {}
    for j, name in enumerate(g.fuselage.names):
        init[name], init[f"{name}_dot"] = y[j], y[size + j]
    for k in range(4):
        psi = 2 * math.pi * k / 4
        f = np.array([1.0, math.cos(psi), math.sin(psi), (-1.0) ** k])
        df = np.array([0.0, -math.sin(psi), math.cos(psi), 0.0])
        init[f"lag{k + 1}"] = math.degrees(f @ z)
        init[f"lag{k + 1}_dot"] = math.degrees(f @ dz + speed * (df @ z))
    return init


def test_stable_orbit_is_where_the_individual_blade_simulation_settles(hammond,
                                                                       hammond_orbits):
    (orbit,) = hammond_orbits.orbits
    assert orbit.success and orbit.stable and orbit.max_multiplier < 1
    assert abs(orbit.trivial_multiplier - 1) < 1e-6
    sim = simulate_ground(hammond, W260)                      # from 0.05 m: far outside
    assert sim.status.code == "periodic"
    for name in ("x", "y"):
        assert orbit.amplitudes[name] == pytest.approx(sim.amplitudes[name], rel=1e-5)
    assert orbit.hub_amplitudes == pytest.approx(sim.hub_amplitudes, rel=1e-5)
    assert orbit.frequency == pytest.approx(sim.frequency, rel=1e-6)
    assert orbit.lag_amplitude == pytest.approx(sim.lag_amplitude, rel=5e-4)


def test_orbit_is_close_to_but_not_the_equivalent_linearisation(hammond, hammond_orbits):
    (orbit,) = hammond_orbits.orbits
    cycle = orbit.seed
    (el,) = equivalent_cycles(hammond, W260).cycles
    assert cycle.scale == el.scale                             # seeded from the EL cycle
    for name in ("x", "y"):
        err = abs(cycle.body_amplitudes[name] / orbit.amplitudes[name] - 1)
        assert 1e-4 < err < 0.03
    assert 1e-5 < abs(cycle.frequency / orbit.frequency - 1) < 0.01
    assert 1e-4 < abs(cycle.lag_amplitude / orbit.lag_amplitude - 1) < 0.03
    assert orbit.stable == cycle.stable
    row = orbit.to_dict()
    assert row["amplitude_y_m"] == orbit.amplitudes["y"]
    assert row["period_s"] == pytest.approx(2 * math.pi / row["frequency_rad_s"], rel=1e-14)
    assert row["lag_amplitude_deg"] == pytest.approx(math.degrees(orbit.lag_amplitude))


@pytest.mark.parametrize("omega", [1.5, 5.0])
def test_paper_model_reproduces_the_paper_orbits(paper, omega):
    rc, g = paper
    ref = periodic_orbit(rc, omega, "all")
    got = ground_periodic_orbits(g, omega)
    assert len(got) == len(ref) and all(o.success for o in ref)
    ref = sorted(ref, key=lambda o: o.max_abs_x)
    for a, b in zip(got, ref):
        assert a.success
        assert a.frequency == pytest.approx(b.frequency, rel=1e-7)
        assert a.amplitudes["x"] == pytest.approx(b.max_abs_x, rel=1e-7)   # odd orbit
        assert a.stable == b.stable
        assert a.max_multiplier == pytest.approx(b.max_multiplier, abs=1e-6)
    assert got.to_dict()["orbits"][0]["omega"] == omega


def test_unstable_orbit_repels(paper):
    _, g = paper
    small, big = ground_periodic_orbits(g, 5.0).orbits
    assert not small.stable and big.stable
    for factor, settles_at in ((0.97, 0.0), (1.03, big.amplitudes["x"])):
        init = _blade_init(g, factor * small.y0, 5.0)
        sim = simulate_ground(g, 5.0, init=init)
        if settles_at == 0.0:
            assert sim.status.code == "decayed"
        else:
            assert sim.status.code == "periodic"
            assert sim.amplitudes["x"] == pytest.approx(settles_at, rel=1e-4)


def test_given_seeds_converge_and_duplicates_are_merged(hammond, hammond_orbits):
    (orbit,) = hammond_orbits.orbits
    seeds = [(orbit.y0 * 1.02, orbit.period * 1.003), (orbit.y0 * 0.98, orbit.period)]
    res = ground_periodic_orbits(hammond, W260, seeds=seeds)
    assert len(res) == 1 and res.success
    assert res[0].amplitudes["y"] == pytest.approx(orbit.amplitudes["y"], rel=1e-8)
    one = ground_orbit_from_seed(hammond, W260, orbit.y0, orbit.period)
    assert one.iterations <= 1 and one.success


def test_the_jacobian_is_that_of_the_vector_field(hammond, hammond_orbits):
    fun, jac, dfdp = multiblade_vector_field(hammond)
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
        ground_periodic_orbits(dissimilar, W260)
    lag = hammond.with_elements(hammond.elements + (Element(law=hammond.elements[0].law,
                                                            at="lag"),))
    with pytest.raises(ModelError, match="acts on a blade.*simulate"):
        ground_periodic_orbits(lag, W260)
    with pytest.raises(ModelError, match="no nonlinear element"):
        ground_periodic_orbits(hammond.with_elements(()), W260)
    with pytest.raises(ModelError, match="12 entries"):
        ground_orbit_from_seed(hammond, W260, np.zeros(5), 0.3)


# -- groundres orbit, the general route -----------------------------------------------------
def _cli(capsys, *argv):
    import json

    from groundres.cli import main

    status = main(["orbit", *argv])
    out, err = capsys.readouterr()
    return status, (json.loads(out) if "--json" in argv and status in (0, 3) else out), err


def test_cli_general_route_reports_the_library_orbit(capsys, hammond_orbits):
    status, out, _ = _cli(capsys, "--example", "hammond1974_hydraulic", "--rpm", "260",
                          "--json")
    assert status == 0 and out["model"] == "hammond1974_hydraulic"
    assert out["speeds_rpm"] == [pytest.approx(260.0)]
    (row,) = out["solutions"]
    orbit = hammond_orbits[0]
    assert row["success"] and row["stable"] and row["max_multiplier"] < 1
    assert row["amplitude_x_m"] == pytest.approx(orbit.amplitudes["x"], rel=1e-9)
    assert row["hub_amplitude_y_m"] == pytest.approx(orbit.hub_amplitudes[1], rel=1e-9)
    assert row["frequency_hz"] == pytest.approx(row["frequency_rad_s"] / (2 * math.pi))
    assert row["period_s"] == pytest.approx(orbit.period, rel=1e-9)
    assert row["lag_amplitude_deg"] == pytest.approx(math.degrees(orbit.lag_amplitude), rel=1e-9)
    el = row["el"]
    assert el["stable"] and el["amplitude_y_m"] == pytest.approx(
        orbit.seed.body_amplitudes["y"], rel=1e-6)           # y moves most: the error's axis
    assert row["amplitude_error_percent"] == pytest.approx(
        100 * (el["amplitude_y_m"] - row["amplitude_y_m"]) / row["amplitude_y_m"], rel=1e-6)
    status, text, _ = _cli(capsys, "--example", "hammond1974_hydraulic", "--rpm", "260")
    assert status == 0 and "stable" in text and "EL error" in text


@pytest.mark.parametrize("example, match", [("hammond1974_failed", "dissimilar"),
                                            ("hammond1974_lagdampers", "acts on a blade")])
def test_cli_models_without_periodic_orbits_exit_2(capsys, example, match):
    status, out, err = _cli(capsys, "--example", example, "--rpm", "260", "--json")
    assert status == 2 and out == "" and err.count("\n") == 1
    assert match in err and "simulate" in err


def test_cli_exits_3_when_no_predicted_orbit_converges(capsys, monkeypatch):
    from groundres.status import Status
    from groundres.timedomain import ground_orbits

    real = ground_orbits.solve_orbit

    def one_iteration(*args, **kwargs):          # Newton stopped early: a failed shooting
        res = real(*args, **(kwargs | {"max_iter": 1}))
        assert not res.success
        return res

    monkeypatch.setattr(ground_orbits, "solve_orbit", one_iteration)
    status, out, _ = _cli(capsys, "--example", "hammond1974_hydraulic", "--rpm", "260",
                          "--json")
    assert status == 3
    (row,) = out["solutions"]
    assert row["success"] is False and row["status"] == Status.MAX_ITERATIONS.code
    assert row["amplitude_x_m"] is None and row["stable"] is None and row["message"]
    assert row["el"]["stable"] and row["amplitude_error_percent"] is None
