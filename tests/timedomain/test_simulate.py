"""Simulation front end, steady state, spectra, dimensional output.

Oracles and tolerance policy:
- individual-blade equations (A1) and (A2) vs the multiblade Eqs. (21)-(23) at small
  amplitude (an independent set of equations): started on the linearly unstable
  eigenvector with x~ ~ 1e-7 (1e-4 after 80 time units), the fuselage histories agree to 1e-3 relative and
  the fitted growth rates agree with each other and with Re(s) of the linear
  eigenvalue (``model.multiblade.state_matrix``) to 2e-3 absolute;
- describing function (``nonlinear.polynomial.polynomial_cycles``) vs simulation for tongue1984 at two
  speeds: fundamental amplitude within 5 %, frequency within 0.5 % (single-harmonic
  balance neglects the 3rd harmonic, about 4 % of the fundamental here);
- spectra on synthetic signals built from known harmonics: exact to 1e-10;
- envelope fit of a known exponential: rate to 1e-6;
- dimensional output: metres = x~ / gamma (model.py definition), exact.
"""

import numpy as np
import pytest

from groundres.errors import ModelError
from groundres.model import get_example, hammond1974_helicopter
from groundres.nonlinear import polynomial_cycles
from groundres.model import PaperForm
from groundres.model import state_matrix
from groundres import simulate
from groundres.timedomain import integrate
from groundres.timedomain import blade_state, initial_state
from groundres.numerics import cycles, envelope, harmonic_content, spectrum

MODEL = PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04, kappa=0.4, n_blades=4)


def _unstable_start(model, omega, size):
    lam, vec = np.linalg.eig(state_matrix(model, omega))
    i = np.argmax(lam.real)
    v = vec[:, i] / vec[0, i]
    return lam[i], size * v.real


def test_blades_reproduce_multiblade_at_small_amplitude():
    omega = 2.0
    lam, q0 = _unstable_start(MODEL, omega, 1e-7)
    assert lam.real > 0.01
    runs = {eq: simulate(MODEL, omega, 80.0, q0 if eq == "mbc" else blade_state(MODEL, omega, q0),
                         eq, tau_max=80.0) for eq in ("mbc", "blades", "blades2")}
    ref = runs["mbc"]
    k = ref.window[0]                                  # before the final analysis window
    x_ref = ref.x[:k]
    for eq in ("blades", "blades2"):
        r = runs[eq]
        np.testing.assert_allclose(r.t[:k], ref.t[:k])
        assert np.max(np.abs(r.x[:k] - x_ref)) < 1e-3 * np.max(np.abs(x_ref))
        mb = r.multiblade()[:k]
        np.testing.assert_allclose(mb, ref.multiblade()[:k], atol=2e-3 * np.max(np.abs(mb)))
    for r in runs.values():
        assert r.growth_rate == pytest.approx(lam.real, abs=2e-3)


@pytest.mark.parametrize("omega", [1.5, 4.5])
def test_describing_function_vs_simulation_tongue1984(omega):
    model = get_example("tongue1984").model
    df = [c for c in polynomial_cycles(model, omega) if c.stable]
    assert df, f"no stable describing-function cycle at omega = {omega}"
    r = simulate(model, omega, 1000.0, "lco:upper")
    assert r.status.code == "periodic", r.message
    assert r.harmonics[0] == pytest.approx(df[-1].amplitude, rel=0.05)
    assert r.frequency == pytest.approx(df[-1].frequency, rel=0.005)
    # odd nonlinearity: the even harmonics vanish, the third does not
    assert r.harmonics[1] < 1e-4 * r.harmonics[0] < r.harmonics[2]


def test_decay_outside_band_and_cap_status():
    model = get_example("tongue1984").model
    assert len(polynomial_cycles(model, 2.4)) == 0
    r = simulate(model, 2.4, 500.0, "x0=0.5")
    assert r.status.code == "decayed" and r.success and r.amplitude == 0.0
    assert r.growth_rate < 0
    capped = simulate(MODEL, 2.0, 60.0, "x0=1e-3", tau_max=60.0)
    assert capped.status.code == "not_settled" and not capped.success


def test_initial_states():
    y = initial_state(MODEL, 2.0, "x0=0.25")
    assert y[0] == 0.25 and np.all(y[1:] == 0)
    cyc = polynomial_cycles(MODEL, 2.0).cycles[-1]
    y = initial_state(MODEL, 2.0, "lco:upper:1.1")
    np.testing.assert_allclose(y[:3], 1.1 * cyc.mode.real)
    np.testing.assert_allclose(y[3:], 1.1 * (1j * cyc.frequency * cyc.mode).real)
    yb = initial_state(MODEL, 2.0, "lco:upper", "blades")
    assert yb.size == 10
    for bad in ("x0=abc", "lco:middle", "lco:upper:-1", "hello", "lco:upper:x"):
        with pytest.raises(ModelError, match="init"):
            initial_state(MODEL, 2.0, bad)
    with pytest.raises(ModelError, match="no describing-function"):
        initial_state(get_example("tongue1984").model, 2.4, "lco:upper")
    with pytest.raises(ModelError, match="equations"):
        simulate(MODEL, 2.0, 10.0, equations="coleman")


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


def test_dimensional_output_hammond():
    heli = hammond1974_helicopter(y=False)
    model = heli.to_rotorcraft()
    omega = float(heli.omega_tilde(2 * np.pi * 200 / 60))
    r = simulate(model, omega, 200.0, "x0=0.01", tau_max=200.0)
    d = r.dimensional(heli)
    np.testing.assert_allclose(d.x_m, r.x / heli.gamma)
    np.testing.assert_allclose(d.t_s, r.t / heli.p0)
    assert d.lag_deg.shape == (r.t.size, 4)
    rb = simulate(model, omega, 200.0, "x0=0.01", "blades", tau_max=200.0)
    db = rb.dimensional(heli)
    # small motion: lag angles from the multiblade and blade runs agree
    assert np.max(np.abs(db.lag_deg - d.lag_deg)) < 1e-2 * np.max(np.abs(d.lag_deg)) + 1e-9


def test_blade_nonlinearities_leave_fundamental_add_sidebands():
    """Paper, Appendix / Fig. A1: with blade inertial nonlinearities the fundamental's
    amplitude and frequency are nearly unchanged (here within 2 % and 0.5 %) and the
    off-peak content below the fundamental grows (here > 100x the multiblade level).
    """
    model = MODEL.with_(nb=0.1, kappa=5.0)     # lag angles up to about 12 degrees
    runs = {eq: simulate(model, 2.0, 1000.0, "lco:upper", eq) for eq in ("mbc", "blades",
                                                                         "blades2")}
    ref = runs["mbc"]
    assert ref.status.code == "periodic"

    def below(r):
        freqs, amp = r.spectrum
        band = (freqs > 0.5 * r.frequency) & (freqs < 0.95 * r.frequency)
        return amp[band].max()

    for eq in ("blades", "blades2"):
        r = runs[eq]
        assert r.success, r.message
        assert r.harmonics[0] == pytest.approx(ref.harmonics[0], rel=0.02)
        assert r.frequency == pytest.approx(ref.frequency, rel=0.005)
    assert below(runs["blades"]) > 100 * below(ref)


def test_dissimilar_rotor_cyclic_relabelling_is_a_time_shift():
    """Property of Eq. (A1) with per-blade dampings: giving blade k the damper of
    blade k-1 is the same rotor seen 2 pi / (n w) later (psi_k(tau) = psi_{k-1}(tau +
    2 pi / (n w))). From a start symmetric in the blades (x0 only) the fuselage
    histories must coincide after the shift (to 1e-7 of the motion)."""
    from groundres.timedomain import blades_params

    nbs = (0.02, 0.2, 0.05, 0.1)
    omega = 2.0
    a = MODEL.with_(blade_damping=nbs)
    b = MODEL.with_(blade_damping=nbs[-1:] + nbs[:-1])
    shift = 2 * np.pi / (4 * omega)
    y0 = np.zeros(10)
    y0[0] = 0.05
    t = np.linspace(0, 60, 241)
    rb = integrate(blades_params(b, omega), y0, (0, 60), t_eval=t)
    ra = integrate(blades_params(a, omega), y0, (shift, 60 + shift), t_eval=t + shift)
    np.testing.assert_allclose(rb.y[0], ra.y[0], atol=1e-7 * np.max(np.abs(ra.y[0])))
    # and the dissimilarity matters: the isotropic rotor gives a different history
    iso = integrate(blades_params(MODEL.with_(nb=0.0925), omega), y0, (0, 60), t_eval=t)
    assert np.max(np.abs(iso.y[0] - rb.y[0])) > 1e-3 * np.max(np.abs(rb.y[0]))
    with pytest.raises(ModelError, match="identical blades"):
        simulate(a, omega, 10.0, "x0=0.05", "mbc")
