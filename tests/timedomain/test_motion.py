"""Simulation of any GroundModel (groundres.timedomain.motion) and its CLI route.

Oracles: an independent scipy integration of the x-y individual-blade equations
written out here by hand (the GroundModel's equations of motion, derived with
sympy in tests/model); the multiblade (Coleman) equations integrated in time
(another assembly of the same motion); the equivalent linearisation (a
frequency-domain method) for the steady amplitudes; the linear eigenvalue for the
growth rate of a diverging motion.
"""

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from groundres import ModelError
from groundres.cli import main
from groundres.linear.modes import growth_rate
from groundres.model.examples import get_example
from groundres.model.units import rpm_to_rad_s
from groundres.nonlinear.equivalent import equivalent_cycles
from groundres.timedomain.equations import ground_multiblade_params, ground_params
from groundres.timedomain.kernel import integrate
from groundres.timedomain.motion import ground_initial_state, multiblade_applies, simulate_ground

W260 = float(rpm_to_rad_s(260.0))


@pytest.fixture(scope="module")
def hydraulic():
    return get_example("hammond1974_hydraulic")


def _scipy_rhs(heli, w):
    """x-y hub, n blades, linear kinematics, quadratic gear and lag dampers: by hand."""
    n = heli.n_blades
    mx = heli.fuselage_mass + n * heli.blade_mass
    my = heli.fuselage_mass_y + n * heli.blade_mass
    s1, inertia, es = heli.first_moment, heli.lag_inertia, heli.hinge_offset * heli.first_moment
    cz = np.array(heli.lag_dampers if heli.lag_dampers else [heli.lag_damper] * n)
    cx, cy = heli.gear_damping, heli.gear_damping_y
    kx, ky = heli.gear_stiffness, heli.gear_stiffness_y
    gx, gy = heli.hydraulic_coefficient, heli.hydraulic_coefficient_y
    cq = np.array(heli.lag_dampers_quadratic if heli.lag_dampers_quadratic
                  else [heli.lag_damper_quadratic] * n)

    def rhs(t, y):
        x, yy, z = y[0], y[1], y[2:2 + n]
        vx, vy, vz = y[2 + n], y[3 + n], y[4 + n:]
        psi = w * t + 2 * np.pi * np.arange(n) / n
        s, c = np.sin(psi), np.cos(psi)
        a = np.zeros((2 + n, 2 + n))
        b = np.zeros(2 + n)
        a[0, 0], a[1, 1] = mx, my
        a[0, 2:] = -s1 * s
        a[1, 2:] = s1 * c
        b[0] = -cx * vx - kx * x - gx * vx * abs(vx) + np.sum(
            s1 * (-w * w * z * s + 2 * w * vz * c))
        b[1] = -cy * vy - ky * yy - gy * vy * abs(vy) + np.sum(
            s1 * (w * w * z * c + 2 * w * vz * s))
        for k in range(n):
            a[2 + k, 2 + k] = inertia
            a[2 + k, 0], a[2 + k, 1] = -s1 * s[k], s1 * c[k]
            b[2 + k] = -cz[k] * vz[k] - cq[k] * vz[k] * abs(vz[k]) - es * w * w * z[k]
        acc = np.linalg.solve(a, b)
        return np.concatenate([y[2 + n:], acc])

    return rhs


@pytest.mark.parametrize("name", ["hammond1974_hydraulic", "hammond1974_failed",
                                  "hammond1974_lagdampers"])
def test_kernel_against_hand_written_scipy_equations(name):
    ex = get_example(name)
    g = ex.ground
    y0, _ = ground_initial_state(g, "x=0.02,y=-0.01,lag2=1.5,x_dot=0.1")
    t_end = 4.0
    res = integrate(ground_params(g, W260), y0, (0.0, t_end), rtol=1e-11, atol=1e-13,
                    t_eval=np.array([t_end]))
    ref = solve_ivp(_scipy_rhs(ex.helicopter, W260), (0.0, t_end), y0, method="DOP853",
                    rtol=1e-11, atol=1e-13)
    assert res.success and ref.success
    scale = np.max(np.abs(ref.y), axis=1) + 1e-12
    assert np.max(np.abs(res.y[:, -1] - ref.y[:, -1]) / scale) < 1e-6


def test_multiblade_and_individual_blade_simulations_agree(hydraulic):
    g = hydraulic.ground
    n, m = g.n_blades, g.n_body
    y0, _ = ground_initial_state(g, "x=0.03,y=0.01")
    t = np.linspace(0.5, 6.0, 12)
    blades = integrate(ground_params(g, W260), y0, (0.0, 6.0), rtol=1e-11, atol=1e-13,
                       t_eval=t)
    mb = integrate(ground_multiblade_params(g, W260), y0, (0.0, 6.0), rtol=1e-11,
                   atol=1e-13, t_eval=t)    # blades at rest: multiblade coordinates zero too
    assert blades.success and mb.success
    assert mb.y.shape[0] == blades.y.shape[0] == 2 * (m + n)
    np.testing.assert_allclose(mb.y[:m], blades.y[:m], atol=1e-8 * np.max(np.abs(blades.y[:m])))
    # the cyclic lag coordinates from the blade angles: zeta_1c = (2/n) sum zeta_k cos psi_k
    psi = W260 * t[None, :] + 2 * np.pi * np.arange(n)[:, None] / n
    z1c = 2.0 / n * np.sum(blades.y[m:m + n] * np.cos(psi), axis=0)
    names = g.coordinate_names
    np.testing.assert_allclose(mb.y[names.index("lag 1c")], z1c, atol=1e-8 * np.max(np.abs(z1c)))


@pytest.mark.parametrize("name", ["hammond1974_hydraulic", "hammond1974_lagdampers"])
def test_steady_state_against_equivalent_linearisation(name):
    g = get_example(name).ground
    sim = simulate_ground(g, W260)
    assert sim.status.code in ("periodic", "quasi_periodic")
    (cycle,) = [c for c in equivalent_cycles(g, W260).cycles if c.stable]
    for coord in ("x", "y"):
        assert sim.amplitudes[coord] == pytest.approx(cycle.body_amplitudes[coord], rel=0.02)
    assert sim.lag_amplitude == pytest.approx(cycle.lag_amplitude, rel=0.02)
    assert sim.frequency == pytest.approx(cycle.frequency, rel=0.005)


def test_diverged_motion_reports_the_linear_growth_rate():
    ex = get_example("hammond1974_hydraulic")
    g = ex.ground.with_elements(())                 # the weak linear gear dampers alone
    sim = simulate_ground(g, W260, init="x=1e-4,y=1e-4")
    assert sim.status.code == "diverged" and sim.success
    rate = growth_rate(g, W260)
    assert sim.growth_rate == pytest.approx(rate, rel=0.03)


def test_nominal_hammond_decays():
    sim = simulate_ground(get_example("hammond1974").ground, W260)
    assert sim.status.code == "decayed"
    assert sim.to_dict()["amplitude_x_m"] == 0.0


def test_cli_simulate_and_lco_general_route(capsys):
    assert main(["simulate", "--example", "hammond1974_hydraulic", "--rpm", "260",
                 "--json"]) == 0
    sim = json.loads(capsys.readouterr().out)
    for key in ("amplitude_x_m", "amplitude_y_m", "lag_amplitude_deg", "frequency_rad_s",
                "status"):
        assert key in sim
    assert main(["lco", "--example", "hammond1974_hydraulic", "--rpm", "260", "--json"]) == 0
    lco = json.loads(capsys.readouterr().out)
    (row,) = lco["solutions"]
    assert row["stable"] is True
    assert row["amplitude_x_m"] == pytest.approx(sim["amplitude_x_m"], rel=0.02)
    assert row["frequency_rad_s"] == pytest.approx(sim["frequency_rad_s"], rel=0.005)
    assert math.isclose(row["rpm"], 260.0)


@pytest.mark.parametrize("argv, needle", [
    (["simulate", "--example", "hammond1974_hydraulic", "--rpm", "260", "--init", "z=1"],
     "unknown coordinate 'z'"),
    (["simulate", "--example", "hammond1974_hydraulic", "--rpm", "260", "--init", "x=1e300"],
     "init x"),
    (["simulate", "--example", "hammond1974_hydraulic", "--rpm", "100:200"], "one rotor speed"),
    (["simulate", "--example", "tongue1984", "--rpm", "260"], "needs a dimensional model"),
    (["lco", "--example", "hammond1974_hydraulic", "--rpm", "100:300:1000"], "at most"),
])
def test_cli_general_route_bad_input(argv, needle, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1


def test_multiblade_route_equals_the_blade_route():
    # gear dampers on identical blades run on the multiblade equations (constant
    # coefficients); the inverse Coleman transform gives the blade angles back. Oracle:
    # the individual-blade equations from the same start (lag angles and rates too)
    g = get_example("hammond1974_hydraulic").ground
    lag_dampers = get_example("hammond1974_lagdampers").ground
    assert multiblade_applies(g) and not multiblade_applies(lag_dampers)
    with pytest.raises(ModelError, match="multiblade=True"):
        simulate_ground(lag_dampers, W260, multiblade=True)
    init = "x=0.01,lag2=3,lag1_dot=2"
    a = simulate_ground(g, W260, init=init, t_end=30.0, t_max=30.0)
    b = simulate_ground(g, W260, init=init, t_end=30.0, t_max=30.0, multiblade=False)
    n = min(a.t.size, b.t.size)
    np.testing.assert_array_equal(a.t[:n], b.t[:n])
    scale = np.max(np.abs(b.states[:n]), axis=0) + 1e-12
    assert np.max(np.abs(a.states[:n] - b.states[:n]) / scale) < 1e-5
    assert a.amplitudes["y"] == pytest.approx(b.amplitudes["y"], rel=1e-6)


def test_slow_decay_under_modulation_is_not_called_steady():
    """A modulated motion decaying at 0.4 %/s (envelope known in closed form) has a
    significant trend; the same modulation without decay has none."""
    from groundres.numerics.spectra import significant_trend

    t = np.arange(200) * 0.33                      # cycle start times, ~3 Hz
    beat = 1.0 + 0.1 * np.sin(2 * np.pi * t / 7.3)  # sidebands: 10 % modulation
    assert significant_trend(t, beat * np.exp(-0.004 * t), 1e-4)
    assert not significant_trend(t, beat, 1e-4)


def test_failed_damper_just_below_the_band_decays_slowly():
    """hammond1974_failed at 210 rpm, 0.37 rpm below its linear band: the motion decays
    (negative envelope exponent, equivalent linearisation finds no cycle) too slowly to
    reach rest in the time cap; it was once called quasi-periodic at 1.5 mm."""
    g = get_example("hammond1974_failed").ground
    w = 210.0 * np.pi / 30.0
    sim = simulate_ground(g, w)
    assert sim.status.code in ("not_settled", "decayed")
    assert sim.growth_rate < 0
    assert len(equivalent_cycles(g, w).cycles) == 0
