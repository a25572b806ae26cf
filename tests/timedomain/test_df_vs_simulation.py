"""Describing function vs the true nonlinear equations, on the built-in example.

Oracles and tolerance policy
----------------------------
* Independent method (the paper's own check, "the amplitudes and frequencies
  found from numerical integrations agreed with the results of the harmonic
  balance procedure"): long simulations of Eqs. (21)-(23) with the exact
  ``x~'|x~'|`` (compiled DOP853, rtol 1e-10) from the DF shape settle on the
  cycle that shooting finds: amplitude to 1e-4 and frequency to 1e-5 relative
  (measured <= 2e-5 and <= 1e-7; the margin covers slow settling where the
  largest multiplier is near 1).
* The describing function against the exact orbit (first-harmonic amplitude,
  frequency), measured on ``tongue1984`` (docs/periodic_orbits.md): the DF
  amplitude error is largest near the folds, where the amplitude is most
  sensitive (20-25% at omega~ 3.1-3.25 next to the right branch's fold, where
  the DF even predicts cycles the exact equations do not have), 10% at 3.5,
  and falls to 1-3% at omega~ >= 5; frequencies are within 0.4%. Tolerances on
  this grid (2.0, 3.5, 5.0, 6.5, 8.0 for the shipped set): 15% amplitude
  overall (measured 10.2%), 3% at the top speed far from the folds (measured
  0.9%), 1% frequency. A sign error in the DF or a wrong damper term would
  break these by far more.
* Stability labels: the quasi-linear DF label equals the Floquet verdict on
  every cycle on the grid (checked; the grid avoids folds, where the two
  methods put the fold at slightly different speeds).
* Individual-blade equations (A1), (A2) at small blade angles (kappa large)
  reproduce the multiblade cycle, the error shrinking like the angle squared
  (a convergence order: kappa 100 -> 1000 must reduce it by at least 30x;
  measured ~100x).
* Fig. 6 data: Eq. (26) settles exactly on the circle of its self-consistent
  radius A (1e-6); Eq. (25) in the worst case stays within 15% of it but is
  visibly not a circle (the paper: "still quite good").
* Fig. A1 data: with the blade inertial nonlinearities (A2, kappa giving 0.3 rad of blade lag) the
  fundamental's frequency is the DF's to one FFT bin and its amplitude within
  5%, while the content below the fundamental exceeds that of the multiblade
  equations (which generate only odd harmonics) at least tenfold (the paper's
  Appendix statements).
* A documented failure of the DF (explicit model, the set fitted on 2026-12-12):
  at omega~ = 3.1 it predicts an unstable and a stable cycle, but shooting
  from either finds no orbit and the simulation from 1.5 times the DF stable
  shape decays to below 1e-6; at 3.3 both exact orbits exist.
The example's numbers are not hard-coded: the grid is spread over its range.
"""

import numpy as np
import pytest

from groundres import get_example
from groundres.timedomain import integrate
from groundres.timedomain import blade_state, compare_df, settled_first_harmonic
from groundres.timedomain import periodic_orbit


@pytest.fixture(scope="module")
def table():
    ex = get_example("tongue1984")
    lo, hi = ex.omega_range
    return compare_df(ex.model, np.linspace(lo, hi, 6)[1:], tau=2500.0)


def test_grid_has_stable_and_unstable_cycles(table):
    assert table.omega.size >= 4
    assert table.orbit_success.all()
    assert table.floquet_stable.any() and not table.floquet_stable.all()


def test_simulation_settles_on_the_shot_orbit(table):
    sim = table.floquet_stable
    assert np.all(np.isfinite(table.sim_amplitude[sim]))
    assert np.abs(table.sim_amplitude_error[sim]).max() < 1e-4
    rel_f = (table.sim_frequency[sim] - table.orbit_frequency[sim]) / table.orbit_frequency[sim]
    assert np.abs(rel_f).max() < 1e-5


def test_describing_function_accuracy(table):
    assert np.abs(table.df_amplitude_error).max() < 0.15
    assert np.abs(table.df_frequency_error).max() < 0.01
    top = table.omega == table.omega.max()
    assert np.abs(table.df_amplitude_error[top]).max() < 0.03


def test_df_labels_agree_with_floquet(table):
    assert table.labels_agree.all()


def test_individual_blade_equations_reproduce_multiblade_cycle():
    base = get_example("tongue1984").model
    lo, hi = get_example("tongue1984").omega_range
    omega = 0.75 * hi                  # on the right branch, above its fold
    errors = {}
    for kappa in (100.0, 1000.0):
        model = base.with_(kappa=kappa)
        orb = periodic_orbit(model, omega, "upper")
        amp, freq, status = settled_first_harmonic(
            model, omega, blade_state(model, omega, orb.y0), tau=1500.0,
            period_guess=orb.period, equations="blades")
        assert status.code == "periodic"
        errors[kappa] = abs(amp - orb.amplitude) / orb.amplitude
        assert abs(freq - orb.frequency) < 1e-2 * orb.frequency
    assert errors[1000.0] < 1e-3
    assert errors[1000.0] < errors[100.0] / 30.0


def test_fig6_quasilinear_circle_and_nonlinear_close_to_it():
    from groundres.timedomain import forced_comparison

    fc = forced_comparison(b=1.0, wn=1.0, force=10.0, w=1.0)
    r_ql = np.hypot(fc.x_ql, fc.v_ql / fc.w) / fc.quasilinear_amplitude
    assert np.abs(r_ql - 1.0).max() < 1e-6          # Eq. (26) settles on radius A
    lo, hi = fc.radius_range
    assert 0.85 < lo < 0.97 and 1.03 < hi < 1.15     # "still quite good", but not a circle


def test_figA1_fundamental_unchanged_by_blade_nonlinearities():
    from groundres.timedomain import harmonic_content

    ex = get_example("tongue1984")
    omega = 0.75 * ex.omega_range[1]
    from groundres.nonlinear import polynomial_cycles

    cyc = polynomial_cycles(ex.model, omega).cycles[-1]
    # kappa such that the blade lag amplitude (2/n)|eta~|/kappa is 0.3 rad
    model = ex.model.with_(kappa=2.0 / ex.model.n_blades * abs(cyc.mode[1]) / 0.3)
    a2 = harmonic_content(model, omega, equations="blades2", settle=1500.0)
    mbc = harmonic_content(model, omega, equations="mbc", settle=1500.0)
    assert a2.status.code == "periodic" and mbc.status.code == "periodic"
    bin_width = a2.frequency[1]
    for h in (a2, mbc):
        f, amp = h.peak
        assert abs(f - h.df_frequency) <= bin_width
        assert abs(amp - h.df_amplitude) < 0.05 * h.df_amplitude
    below = (a2.frequency > 0.1 * a2.df_frequency) & (a2.frequency < 0.8 * a2.df_frequency)
    assert a2.amplitude[below].max() > 10 * mbc.amplitude[below].max()


def test_df_predicts_cycles_the_exact_equations_do_not_have():
    # Explicit model (the tongue1984 set as fitted on 2026-12-12): between the DF
    # fold of the right branch (3.05) and the exact fold (3.23) the DF predicts a
    # stable and an unstable cycle; the exact equations have neither.
    from groundres import PaperForm
    from groundres.nonlinear import polynomial_cycles
    from groundres.timedomain import df_seed
    from groundres.timedomain import mbc_params

    model = PaperForm(epsilon=0.03974191, nu0=0.24673004, n0=0.02477575, nb=0.04)
    cycles = polynomial_cycles(model, 3.1).cycles
    assert [c.stable for c in cycles] == [False, True]
    assert not any(o.success for o in periodic_orbit(model, 3.1))
    y0, _ = df_seed(cycles[1])
    res = integrate(mbc_params(model, 3.1), 1.5 * y0, (0.0, 4000.0), rtol=1e-10,
                t_eval=np.linspace(3900.0, 4000.0, 500))
    assert res.success and np.abs(res.y[0]).max() < 1e-6
    assert all(o.success for o in periodic_orbit(model, 3.3))
