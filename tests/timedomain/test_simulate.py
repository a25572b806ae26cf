"""Simulation of any model to its steady state (groundres.timedomain.simulate).

Oracles and tolerance policy:
- the three forms of the equations of motion (timedomain.forms) are independent assemblies of
  one motion: the paper's Eqs. (21)-(23) in (x~, eta~, phi~), the model's multiblade
  (Coleman) equations and its individual-blade equations agree from one start (kernel, rtol
  1e-11: 1e-8 of the motion; through simulate at rtol 1e-9: amplitudes 1e-5, frequency 1e-7);
- the individual-blade equations (A1) and (A2) vs the multiblade Eqs. (21)-(23) at small
  amplitude: started on the linearly unstable eigenvector (x~ ~ 1e-7), the fuselage histories
  agree to 1e-3 relative, the growth rates with Re(s) of the linear eigenvalue to 2e-3;
- an independent scipy integration of the x-y individual-blade equations written out here by
  hand (derived with sympy in tests/model), to 1e-6;
- the describing function (paper's model, two speeds): fundamental within 5 %, frequency
  within 0.5 % (single-harmonic balance neglects the 3rd harmonic, ~4 % here); equivalent
  linearisation (gear and lag dampers of hammond1974): amplitudes 2 %, frequency 0.5 %;
- the linear growth rate for a motion that grows without bound (3 %, 5 % for the
  failed-damper machine of issue 17 whose x damper is nonlinear);
- spectra on synthetic signals built from known harmonics: exact to 1e-10; envelope fit of a
  known exponential: rate to 1e-6;
- the property of Eq. (A1) that relabelling dissimilar blades cyclically is a time shift;
- periodic against quasi-periodic: the modulation of a periodic motion is below
  steady.modulation_noise (measured 3e-8 at rtol 1e-9), that of a torus above it.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from groundres.errors import ModelError
from groundres.io.reader import example
from groundres.linear.bands import growth_rate
from groundres.model.ground import GroundModel
from groundres.model.multiblade import state_matrix
from groundres.model.paper_form import PaperForm
from groundres.model.units import rpm_to_rad_s
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.numerics.spectra import (cycles, envelope, harmonic_content,
                                        significant_trend, spectrum)
from groundres.status import Status
from groundres.timedomain.equations import (ground_multiblade_params, ground_params,
                                            mbc_params)
from groundres.timedomain.forms import Form, form_for, multiblade_applies, paper_coordinates
from groundres.timedomain.kernel import integrate
from groundres.timedomain.simulate import simulate
from groundres.timedomain.starts import initial_state
from groundres.timedomain.steady import modulation_noise

PAPER = PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04, kappa=0.4, n_blades=4)
MODEL = GroundModel.from_paper(PAPER)
W260 = float(rpm_to_rad_s(260.0))


def _paper_start(model, omega, u):
    """Individual-blade state of the paper's state u = (x~, eta~, phi~, rates) at t = 0."""
    form = Form("paper", model, np.zeros(0), basis=paper_coordinates(model))
    return form.blades(np.asarray(u)[None, :], [0.0], [omega])[0]


# -- the forms of the equations -------------------------------------------------------------
def test_three_forms_integrate_one_motion():
    g = example("tongue1984")
    y0, _ = initial_state(g, 1.5, "lco:upper")
    t = np.linspace(1.0, 40.0, 40)
    runs = {}
    for method in ("multiblade", "blades"):
        form = form_for(g, 1.5, method=method, start=y0)
        res = integrate(form.params, form.start(y0, 1.5), (0.0, 40.0), rtol=1e-11,
                        atol=1e-13, t_eval=t)
        runs[form.name] = form.blades(res.y.T, 1.5 * t, np.full(t.size, 1.5))
    mb = ground_multiblade_params(g, 1.5)
    form = Form("multiblade", g, mb, basis=np.eye(5))
    res = integrate(mb, form.start(y0, 1.5), (0.0, 40.0), rtol=1e-11, atol=1e-13, t_eval=t)
    runs["multiblade"] = form.blades(res.y.T, 1.5 * t, np.full(t.size, 1.5))
    assert set(runs) == {"paper", "multiblade", "blades"}
    scale = np.max(np.abs(runs["blades"]), axis=0) + 1e-12
    for name in ("paper", "multiblade"):
        assert np.max(np.abs(runs[name] - runs["blades"]) / scale) < 1e-8, name


def test_paper_fast_path_and_blades_agree_through_simulate():
    g = example("tongue1984")
    fast = simulate(g, 1.5, init="lco:upper", t_end=600.0)
    blades = simulate(g, 1.5, init="lco:upper", t_end=600.0, method="blades")
    assert fast.method == "multiblade" and blades.method == "blades"
    assert fast.status is blades.status is Status.PERIODIC
    assert fast.amplitude == pytest.approx(blades.amplitude, rel=1e-5)
    assert fast.lag_amplitude == pytest.approx(blades.lag_amplitude, rel=1e-5)
    assert fast.frequency == pytest.approx(blades.frequency, rel=1e-7)
    np.testing.assert_allclose(fast.harmonics[:3], blades.harmonics[:3], rtol=1e-4,
                               atol=1e-6 * fast.amplitude)


def test_paper_form_of_an_si_model_maps_back_to_metres():
    # hammond1974_x has the paper's form: its multiblade equations run as Eqs. (21)-(23) in
    # tau and x~ = gamma x; the individual blades in SI are the oracle
    g = example("hammond1974_x")
    w = float(rpm_to_rad_s(200.0))
    y0, _ = initial_state(g, w, "x=0.01,x_dot=0.02")
    fast, slow = (simulate(g, w, init="x=0.01,x_dot=0.02", t_end=8.0, t_max=8.0, method=m)
                  for m in ("multiblade", "blades"))
    assert form_for(g, w, start=y0).name == "paper"
    n = min(fast.t.size, slow.t.size, fast.window[0] if fast.window else fast.t.size)
    np.testing.assert_allclose(fast.t[:n], slow.t[:n], rtol=1e-12)
    scale = np.max(np.abs(slow.states[:n]), axis=0) + 1e-12
    assert np.max(np.abs(fast.states[:n] - slow.states[:n]) / scale) < 1e-5


def test_blades_reproduce_multiblade_at_small_amplitude():
    omega = 2.0
    lam, vec = np.linalg.eig(state_matrix(PAPER, omega))
    i = int(np.argmax(lam.real))
    assert lam[i].real > 0.01
    y0 = _paper_start(MODEL, omega, 1e-7 * (vec[:, i] / vec[0, i]).real)
    runs = {k: simulate(MODEL, omega, init=y0, t_end=80.0, t_max=80.0, kinematics=k)
            for k in ("linear", "exact", "second_order")}
    ref = runs["linear"]
    assert ref.method == "multiblade" and runs["exact"].method == "blades"
    k = ref.t.size if not ref.window else ref.window[0]
    x_ref = ref.states[:k, 0]
    for name in ("exact", "second_order"):
        r = runs[name]
        np.testing.assert_allclose(r.t[:k], ref.t[:k])
        assert np.max(np.abs(r.states[:k, 0] - x_ref)) < 1e-3 * np.max(np.abs(x_ref))
        lag, lag_ref = r.states[:k, 1:5], ref.states[:k, 1:5]
        np.testing.assert_allclose(lag, lag_ref, atol=2e-3 * np.max(np.abs(lag_ref)))
    for r in runs.values():
        assert r.growth_rate == pytest.approx(lam[i].real, abs=2e-3)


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
    g = example(name)
    y0, _ = initial_state(g, W260, "x=0.02,y=-0.01,lag2=1.5,x_dot=0.1")
    t_end = 4.0
    res = integrate(ground_params(g, W260), y0, (0.0, t_end), rtol=1e-11, atol=1e-13,
                    t_eval=np.array([t_end]))
    ref = solve_ivp(_scipy_rhs(g.parameters, W260), (0.0, t_end), y0, method="DOP853",
                    rtol=1e-11, atol=1e-13)
    assert res.success and ref.success
    scale = np.max(np.abs(ref.y), axis=1) + 1e-12
    assert np.max(np.abs(res.y[:, -1] - ref.y[:, -1]) / scale) < 1e-6


def test_multiblade_route_equals_the_blade_route():
    # oracle: the individual-blade equations from the same start (lag angles and rates too)
    g = example("hammond1974_hydraulic")
    lag_dampers = example("hammond1974_lagdampers")
    assert multiblade_applies(g) and not multiblade_applies(lag_dampers)
    with pytest.raises(ModelError, match="method 'multiblade'"):
        simulate(lag_dampers, W260, method="multiblade")
    init = "x=0.01,lag2=3,lag1_dot=2"
    a = simulate(g, W260, init=init, t_end=30.0, t_max=30.0)
    b = simulate(g, W260, init=init, t_end=30.0, t_max=30.0, method="blades")
    assert (a.method, b.method) == ("multiblade", "blades")
    n = min(r.window[0] if r.window else r.t.size for r in (a, b))     # the same grid
    np.testing.assert_array_equal(a.t[:n], b.t[:n])
    scale = np.max(np.abs(b.states[:n]), axis=0) + 1e-12
    assert np.max(np.abs(a.states[:n] - b.states[:n]) / scale) < 1e-5
    assert a.amplitudes["y"] == pytest.approx(b.amplitudes["y"], rel=1e-6)


# -- steady states against the approximations ---------------------------------------------
@pytest.mark.parametrize("omega", [1.5, 4.5])
def test_describing_function_vs_simulation_tongue1984(omega):
    g = example("tongue1984")
    df = [c for c in limit_cycles(g, omega).cycles if c.stable]
    assert df, f"no stable describing-function cycle at omega = {omega}"
    r = simulate(g, omega, init="lco:upper", t_end=1000.0)
    assert r.status is Status.PERIODIC, r.message
    assert r.harmonics[0] == pytest.approx(df[-1].amplitude, rel=0.05)
    assert r.frequency == pytest.approx(df[-1].frequency, rel=0.005)
    # odd nonlinearity: the even harmonics vanish, the third does not
    assert r.harmonics[1] < 1e-4 * r.harmonics[0] < r.harmonics[2]
    assert r.modulation < modulation_noise(1e-9)


@pytest.mark.parametrize("name", ["hammond1974_hydraulic", "hammond1974_lagdampers"])
def test_steady_state_against_equivalent_linearisation(name):
    g = example(name)
    sim = simulate(g, W260)
    assert sim.status in (Status.PERIODIC, Status.QUASI_PERIODIC)
    (cycle,) = [c for c in limit_cycles(g, W260, method="el").cycles if c.stable]
    for coord in ("x", "y"):
        assert sim.amplitudes[coord] == pytest.approx(cycle.amplitudes[coord], rel=0.02)
    assert sim.lag_amplitude == pytest.approx(cycle.lag_amplitude, rel=0.02)
    assert sim.frequency == pytest.approx(cycle.frequency, rel=0.005)


def test_blade_nonlinearities_leave_fundamental_add_sidebands():
    """Paper, Appendix / Fig. A1: with blade inertial nonlinearities the fundamental's
    amplitude and frequency are nearly unchanged (here within 2 % and 0.5 %) and the
    off-peak content below the fundamental grows (here > 100x the multiblade level): the
    motion is a torus, quasi-periodic."""
    g = GroundModel.from_paper(PAPER.with_(nb=0.1, kappa=5.0))   # lag angles up to ~12 deg
    runs = {k: simulate(g, 2.0, init="lco:upper", t_end=1000.0, kinematics=k)
            for k in ("linear", "exact", "second_order")}
    ref = runs["linear"]
    assert ref.status is Status.PERIODIC

    def window(r):          # whole periods of the fundamental: no window function needed
        w = slice(r.window[0], r.window[1] - 1)
        return spectrum(r.t[w], r.states[w, 0], window="none")

    def below(r):
        freqs, amp = window(r)
        band = (freqs > 0.5 * r.frequency) & (freqs < 0.95 * r.frequency)
        return amp[band].max()

    def fundamental(r):
        freqs, amp = window(r)
        k = int(np.argmax(amp))
        return freqs[k], amp[k]

    f_ref, a_ref = fundamental(ref)
    for k in ("exact", "second_order"):
        r = runs[k]
        assert r.status is Status.QUASI_PERIODIC, r.message
        assert r.modulation > modulation_noise(1e-9)
        f, a = fundamental(r)
        assert a == pytest.approx(a_ref, rel=0.02)
        assert r.frequency == pytest.approx(ref.frequency, rel=0.005)
        assert f == pytest.approx(f_ref, rel=0.005)
    assert below(runs["exact"]) > 100 * below(ref)


def test_modulation_tells_a_torus_from_a_cycle():
    """A periodic motion's modulation is integration noise; one blade's lag damper 1 % off
    the others (a non-autonomous model) makes the cycle a torus: quasi-periodic with a
    modulation above the noise level, the amplitudes hardly changed."""
    g = example("hammond1974_hydraulic")
    cycle = simulate(g, W260)
    assert cycle.status is Status.PERIODIC and cycle.modulation < 1e-6
    b = g.rotor.blades[0]
    torus = simulate(g.with_rotor(g.rotor.with_blade(0, lag_damper=1.01 * b.lag_damper)), W260)
    assert torus.status is Status.QUASI_PERIODIC and torus.harmonics.size == 0
    assert torus.modulation > modulation_noise(1e-9) > 30 * cycle.modulation
    assert torus.amplitudes["y"] == pytest.approx(cycle.amplitudes["y"], rel=0.01)


# -- rest, growth, the time cap --------------------------------------------------------------
def test_decay_outside_band_and_cap_status():
    g = example("tongue1984")
    assert len(limit_cycles(g, 2.4).cycles) == 0
    r = simulate(g, 2.4, init="x0=0.5", t_end=500.0)
    assert r.status is Status.DECAYED and r.success and r.amplitude == 0.0
    assert r.growth_rate < 0
    capped = simulate(MODEL, 2.0, init="x0=1e-3", t_end=60.0, t_max=60.0)
    assert capped.status is Status.NOT_SETTLED and not capped.success


def test_nominal_hammond_decays_to_a_measured_zero():
    sim = simulate(example("hammond1974"), W260)
    assert sim.status is Status.DECAYED
    assert sim.amplitudes == {"x": 0.0, "y": 0.0} and sim.to_dict()["amplitudes"]["x"] == 0.0


def test_diverged_motion_reports_the_linear_growth_rate():
    g = example("hammond1974_hydraulic").with_elements(())    # the weak linear dampers alone
    sim = simulate(g, W260, init="x=1e-4,y=1e-4")
    assert sim.status is Status.DIVERGED and sim.success
    assert sim.growth_rate == pytest.approx(growth_rate(g, W260), rel=0.03)


@pytest.mark.parametrize("n_blades", [3, 4])
def test_failed_damper_with_a_gear_damper_in_x_only_diverges_fast(n_blades):
    """Issue 17: Hammond's x-y machine, blade 1's lag damper failed, the quadratic gear
    damper in x only, 260 rpm: y is bounded by nothing and grows at the linear rate (0.32
    and 0.24 1/s). It once ran 126 million right-hand sides into 'failed' with every
    amplitude 0.0; it is diverged within a few seconds of simulated time, with the linear
    growth rate (the model without the x damper, whose slope vanishes at rest; 5 %), and
    amplitudes that were not measured are NaN (null in JSON)."""
    lags = (0.0,) + (4067.5,) * (n_blades - 1)
    g = example("hammond1974_failed").with_parameters(
        hydraulic_coefficient_y=0.0, n_blades=n_blades, lag_dampers=lags)
    assert len(g.elements) == 1 and g.elements[0].at == "x"
    sim = simulate(g, W260, t_end=60.0)
    assert sim.status is Status.DIVERGED and sim.success
    assert sim.t[-1] < 20.0 and sim.nfev < 200_000
    assert sim.growth_rate == pytest.approx(growth_rate(g.with_elements(()), W260), rel=0.05)
    assert all(math.isnan(v) for v in sim.amplitudes.values())
    assert sim.to_dict()["amplitudes"] == {"x": None, "y": None}


def test_failed_damper_just_below_the_band_decays_slowly():
    """hammond1974_failed at 210 rpm, 0.37 rpm below its linear band: the motion decays
    (negative envelope exponent, equivalent linearisation finds no cycle) too slowly to
    reach rest in the time cap; it was once called quasi-periodic at 1.5 mm."""
    g = example("hammond1974_failed")
    w = 210.0 * np.pi / 30.0
    sim = simulate(g, w)
    assert sim.status in (Status.NOT_SETTLED, Status.DECAYED)
    assert sim.growth_rate < 0
    assert len(limit_cycles(g, w, method="el").cycles) == 0


# -- starts ----------------------------------------------------------------------------------
def test_initial_states():
    y, d = initial_state(MODEL, 2.0, "x0=0.25")
    assert y[0] == 0.25 and np.all(y[1:] == 0) and d == {"x": 0.25}
    cyc = max(limit_cycles(MODEL, 2.0).cycles, key=lambda c: c.amplitude)
    y, d = initial_state(MODEL, 2.0, "lco:upper:1.1")
    mode = 1.1 * cyc.mode
    mb = np.concatenate([mode.real, (1j * cyc.frequency * mode).real])
    ref = Form("multiblade", MODEL, np.zeros(0), basis=np.eye(5)).blades(mb, [0.0], [2.0])[0]
    np.testing.assert_allclose(y, ref)
    assert y[0] == pytest.approx(1.1 * cyc.amplitude)
    again, _ = initial_state(MODEL, 2.0, d)                    # the dict repeats the start
    np.testing.assert_allclose(again, y, rtol=1e-12, atol=1e-15)
    for bad in ("x0=abc", "lco:middle", "lco:upper:-1", "hello", "lco:upper:x", "z=1",
                "x=1e300"):
        with pytest.raises(ModelError, match="init"):
            initial_state(MODEL, 2.0, bad)
    with pytest.raises(ModelError, match="no limit cycle"):
        initial_state(example("tongue1984"), 2.4, "lco:upper")
    with pytest.raises(ModelError, match="method"):
        simulate(MODEL, 2.0, t_end=10.0, method="coleman")
    with pytest.raises(ModelError, match="one rotor speed"):
        simulate(MODEL, [1.0, 2.0])


def test_dissimilar_rotor_cyclic_relabelling_is_a_time_shift():
    """Property of Eq. (A1) with per-blade dampings: giving blade k the damper of
    blade k-1 is the same rotor seen 2 pi / (n w) later (psi_k(tau) = psi_{k-1}(tau +
    2 pi / (n w))). From a start symmetric in the blades (x0 only) the fuselage
    histories must coincide after the shift (to 1e-7 of the motion)."""
    nbs = (0.02, 0.2, 0.05, 0.1)
    omega = 2.0
    a = GroundModel.from_paper(PAPER.with_(blade_damping=nbs))
    b = GroundModel.from_paper(PAPER.with_(blade_damping=nbs[-1:] + nbs[:-1]))
    shift = 2 * np.pi / (4 * omega)
    y0 = np.zeros(10)
    y0[0] = 0.05
    t = np.linspace(0, 60, 241)
    rb = integrate(ground_params(b, omega, "exact"), y0, (0, 60), t_eval=t)
    ra = integrate(ground_params(a, omega, "exact"), y0, (shift, 60 + shift), t_eval=t + shift)
    np.testing.assert_allclose(rb.y[0], ra.y[0], atol=1e-7 * np.max(np.abs(ra.y[0])))
    # and the dissimilarity matters: the isotropic rotor gives a different history
    iso = GroundModel.from_paper(PAPER.with_(nb=0.0925))
    ri = integrate(ground_params(iso, omega, "exact"), y0, (0, 60), t_eval=t)
    assert np.max(np.abs(ri.y[0] - rb.y[0])) > 1e-3 * np.max(np.abs(rb.y[0]))
    with pytest.raises(ModelError, match="identical blades"):
        simulate(a, omega, init="x0=0.05", t_end=10.0, method="multiblade")
    # the paper's Eqs. (21)-(23) need identical blades too
    with pytest.raises(ModelError, match="identical blades"):
        mbc_params(a.paper, omega)


# -- the signal kernels the verdict stands on ----------------------------------------------
def test_harmonic_content_exact_on_synthetic_signal():
    period, k = 2.7, 6
    t = period * k * np.arange(6 * 64) / (6 * 64)
    w = 2 * np.pi / period
    x = 0.3 + 2.0 * np.cos(w * t + 0.4) + 0.25 * np.cos(3 * w * t - 1.0) + 0.01 * np.cos(5 * w * t)
    hc = harmonic_content(x, period, k, 5)
    np.testing.assert_allclose(hc.amplitudes, [2.0, 0, 0.25, 0, 0.01], atol=1e-10)
    np.testing.assert_allclose(hc.phases[[0, 2]], [0.4, -1.0], atol=1e-10)
    assert hc.mean == pytest.approx(0.3, abs=1e-12)
    om, amp = spectrum(t, x, window="none")
    assert om[np.argmax(amp)] == pytest.approx(w, rel=1e-12)


def test_cycles_and_envelope_on_known_signals():
    t = np.linspace(0, 200, 40001)
    x = 1e-3 * np.exp(0.013 * t) * np.sin(1.7 * t)
    env = envelope(t, x)
    assert env.success and env.rate == pytest.approx(0.013, abs=1e-6)
    cyc = cycles(t, np.sin(1.7 * t), level=0.0)
    np.testing.assert_allclose(cyc.period, 2 * np.pi / 1.7, rtol=1e-6)
    np.testing.assert_allclose(cyc.amplitude, 1.0, rtol=1e-4)


def test_slow_decay_under_modulation_is_not_called_steady():
    """A modulated motion decaying at 0.4 %/s (envelope known in closed form) has a
    significant trend; the same modulation without decay has none."""
    t = np.arange(200) * 0.33                      # cycle start times, ~3 Hz
    beat = 1.0 + 0.1 * np.sin(2 * np.pi * t / 7.3)  # sidebands: 10 % modulation
    assert significant_trend(t, beat * np.exp(-0.004 * t), 1e-4)
    assert not significant_trend(t, beat, 1e-4)


@pytest.mark.parametrize("name, rpm, tol", [("hammond1974_hydraulic", 260.0, 1e-3),
                                            ("hammond1974_lagdampers", 260.0, 1e-3),
                                            ("hammond1974_failed", 310.0, 1e-2)])
def test_lco_upper_starts_on_a_harmonic_balance_cycle(name, rpm, tol):
    """``init="lco:upper"`` on a model without the paper's form starts on harmonic balance's
    largest cycle, periodic or a torus (it was refused: those cycles carry a state, not a
    mode). Oracle: the simulation, another computation, stays on it. At 310 rpm the failed
    rotor's stable torus is one the default start at 0.05 m does not reach (that motion
    decays); a torus's largest |y| in a finite window is within 1 % of the whole torus's."""
    from groundres import limit_cycles

    g = example(name)
    w = rpm * np.pi / 30.0
    top = max(limit_cycles(g, w).cycles, key=lambda c: max(c.amplitudes.values()))
    assert top.stable
    sim = simulate(g, w, init="lco:upper")
    assert sim.status.name.lower() == ("periodic" if name.endswith("hydraulic") else
                                       "quasi_periodic")
    for k in ("x", "y"):
        assert abs(sim.amplitudes[k] - top.amplitudes[k]) < tol * top.amplitudes[k]
    assert abs(sim.lag_amplitude - top.lag_amplitude) < tol * top.lag_amplitude


def test_a_start_beyond_one_radian_is_no_divergence():
    """The divergence ceiling is 1 model unit (1 m, 1 rad): a start with blade 1 at 120 deg
    (2.09 rad) was "diverged: a displacement beyond 1" at the first probe, although the
    motion shrinks onto the failed-damper torus (a new-user review met it with a start on a
    cycle of 200 deg). The ceiling is now at least ten times the start. Oracle: harmonic
    balance's torus at that speed, which the motion settles on (its largest lag, 1 %)."""
    from groundres import example, limit_cycles

    g = example("hammond1974_failed")
    sim = simulate(g, rpm=260.0, init="x=0.01,lag1=120")
    assert sim.status == "quasi_periodic", sim.message
    torus = max(limit_cycles(g, rpm=260.0).cycles, key=lambda c: c.amplitudes["y"])
    assert sim.lag_amplitude == pytest.approx(torus.lag_amplitude, rel=1e-2)


def test_a_slowly_drifting_torus_is_measured_over_the_whole_torus():
    """hammond1974_failed at 260 rpm: the self-excited frequency is 0.70599 of the rotor's,
    12/17 + 1.1e-4, so the once-per-revolution samples fill the torus only over ~500
    revolutions (120 s). The final window of a quarter of the run (48 s) read x 0.72 % low.
    Oracles: harmonic balance's torus (the maximum over the whole torus; within 0.07 % of
    a 1200 s DOP853 run of separately derived equations, an independent review) and that
    the window now spans at least the 500 revolutions."""
    model = example("hammond1974_failed")
    sim = simulate(model, rpm=260)
    hb = limit_cycles(model, rpm=260, method="hb").cycles[0]
    assert sim.status is Status.QUASI_PERIODIC
    for name in ("x", "y"):
        assert sim.amplitudes[name] == pytest.approx(hb.amplitudes[name], rel=1e-3)
    span = sim.t[sim.window[1] - 1] - sim.t[sim.window[0]]
    assert span * rpm_to_rad_s(260) / (2 * math.pi) > 500


@pytest.mark.parametrize("floor", [0.0, 1.0, 2.0, -1.0, math.nan])
def test_floor_outside_zero_one_is_refused(floor):
    """floor is the fraction of the run's peak below which the motion has decayed: at 2
    every motion ends below it, and simulate(tongue1984, 1.3) said "decayed" inside the
    unstable band (a review). Oracle: the docstring's meaning, a fraction in (0, 1)."""
    with pytest.raises(ModelError, match=r"floor must be .*\(0, 1\)"):
        simulate(MODEL, 1.3, floor=floor)


def test_no_cycle_to_start_on_names_the_speed_with_its_unit():
    """simulate(hammond1974_failed, rpm=313.5, init="lco:upper") said "no limit cycle at
    speed 32.8296", a number in no unit the user typed (a review). Oracle: the model's
    speed unit, and for an SI model the rpm (313.5 rpm = 32.8296 rad/s, pi/30)."""
    with pytest.raises(ModelError, match=r"no limit cycle at speed 32\.8296 rad/s "
                                         r"\(313\.5 rpm\)"):
        simulate(example("hammond1974_failed"), rpm=313.5, init="lco:upper")
    with pytest.raises(ModelError, match="no limit cycle at speed 2.4 omega~;"):
        simulate(example("tongue1984"), 2.4, init="lco:upper")


def test_a_run_without_values_does_not_say_they_are_from_the_last_window():
    """At 1e5 rad/s over the default time cap no window of whole cycles is found: every
    amplitude is NaN, and the message said "values are from the last window" (a review).
    Oracle: the result's own amplitudes, which the message must describe."""
    res = simulate(example("hammond1974_hydraulic"), 1e5, t_end=0.1)
    assert res.status.code == "not_settled"
    assert not any(np.isfinite(list(res.amplitudes.values())))
    assert "no values" in res.message and "from the last window" not in res.message


def test_a_slow_decay_under_a_strong_modulation_is_a_trend():
    """A decay ten times slower than the cycle-by-cycle fit resolves under a 30 %
    modulation of period 7 cycles is found on the means over whole modulation periods.
    Oracle: the constructed sequence (decay -8e-4 per unit time, as hammond1974_failed's
    approach at 210.8 rpm); the same modulation without decay has no trend."""
    rng = np.random.default_rng(3)
    t = np.arange(400) * 0.4
    beat = 1.0 + 0.3 * np.sin(2 * np.pi * np.arange(400) / 7.0) + 0.01 * rng.standard_normal(400)
    assert significant_trend(t, beat * np.exp(-8e-4 * t), 1e-4)
    assert not significant_trend(t, beat, 1e-4)


@pytest.mark.parametrize("speed, t_end, oracle", [
    (float(rpm_to_rad_s(210.8)), None, {"x": 1.2756e-3}),
    (22.06, 60.0, {"y": 2.242e-3})])
def test_a_slow_approach_to_a_torus_is_not_called_steady(speed, t_end, oracle):
    """hammond1974_failed just inside its band edge approaches its torus at -8.6e-4 1/s
    under a modulation of 6 % of its cycle amplitude: simulate called it quasi_periodic
    (success) at 210.8 rpm with x 1.385 mm, 8.6 % above the torus, and at 22.06 rad/s
    (t_end 60) with y 3.111 mm (two reviews). Oracles: an independent DOP853 simulation of
    separately derived equations over 8000 s (x 1.2756 mm at 210.8 rpm) and harmonic
    balance (y 2.242 mm at 22.06 rad/s). A verdict of steady is within 2 % of them; a run
    still approaching says not_settled."""
    options = {} if t_end is None else {"t_end": t_end}
    sim = simulate(example("hammond1974_failed"), speed, **options)
    if sim.status.code == "quasi_periodic":
        for name, value in oracle.items():
            assert sim.amplitudes[name] == pytest.approx(value, rel=2e-2)
    else:
        assert sim.status.code == "not_settled"
