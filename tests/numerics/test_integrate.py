"""The compiled DOP853 integrator (generic: the right-hand sides here are the tests' own).

Oracles and tolerance policy:
- closed-form solutions: the harmonic oscillator ``x = cos(wn t)`` and the damped
  exponential; the global error normalised by the tolerance must stay below 50
  (errors accumulate over ~30 periods) at rtol 1e-6 ... 1e-10;
- tolerance proportionality: error vs rtol has log-log slope ~1 (0.7 ... 1.3);
- convergence order: with the step fixed (error control disabled) the error
  falls as h^8 (observed order in (7, 9.5));
- an independent implementation: scipy ``solve_ivp(method="DOP853")`` on the same
  nonlinear system agrees to 1e-6 relative at rtol 1e-10, with a similar number of
  right-hand-side calls (same method, same step control);
- the tableau copied as data equals scipy's, and the unrolled stage sums are what
  the generator writes now (golden file);
- batch runs reproduce single runs bit for bit (the same compiled function in
  threads); a failed run is recorded; an interrupted run raises.
"""

import numpy as np
import pytest
from numba import njit
from scipy.integrate import solve_ivp

from groundres import ModelError, Status
from groundres.numerics.integrate.dop853 import RHS_SIGNATURE
from groundres.numerics.integrate import solve, solve_batch

WN = 1.3


@njit(RHS_SIGNATURE, cache=True)
def oscillator(t, y, p, dydt):
    """``x'' + c x' + wn^2 x + g x'|x'| = f sin(w t)``; p = (wn, c, g, f, w)."""
    dydt[0] = y[1]
    dydt[1] = (p[3] * np.sin(p[4] * t) - p[1] * y[1] - p[0] ** 2 * y[0]
               - p[2] * y[1] * abs(y[1]))


HARMONIC = np.array([WN, 0.0, 0.0, 0.0, 0.0])


@pytest.mark.parametrize("rtol", [1e-6, 1e-8, 1e-10])
def test_harmonic_oscillator_error_normalised_by_tolerance(rtol):
    t = np.linspace(0, 150, 301)
    r = solve(oscillator, [1.0, 0.0], (0, 150), HARMONIC, rtol=rtol, atol=rtol * 1e-3,
              t_eval=t)
    assert r.success, r.message
    err = np.max(np.abs(r.y[0] - np.cos(WN * t)))
    assert err / rtol < 50


def test_exponential_decay():
    c = 0.4
    t = np.linspace(0, 20, 41)
    r = solve(oscillator, [0.0, 2.0], (0, 20), [0.0, c, 0.0, 0.0, 0.0], rtol=1e-10,
              atol=1e-14, t_eval=t)
    np.testing.assert_allclose(r.y[1], 2.0 * np.exp(-c * t), rtol=50e-10)
    np.testing.assert_allclose(r.y[0], 2.0 / c * (1 - np.exp(-c * t)), rtol=50e-10,
                               atol=1e-13)


def test_error_proportional_to_tolerance():
    rtols = np.array([1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11])
    errs = []
    for rtol in rtols:
        r = solve(oscillator, [1.0, 0.0], (0, 100), HARMONIC, rtol=rtol, atol=rtol * 1e-3)
        errs.append(abs(r.y_final[0] - np.cos(WN * 100))
                    + abs(r.y_final[1] + WN * np.sin(WN * 100)))
    slope = np.polyfit(np.log(rtols), np.log(errs), 1)[0]
    assert 0.7 < slope < 1.3, (slope, errs)


def test_fixed_step_order_eight():
    errs = []
    steps = (16, 32, 64)                  # h = 0.5, 0.25, 0.125: exact in binary
    for n in steps:
        h = 8.0 / n
        r = solve(oscillator, [1.0, 0.0], (0, 8), HARMONIC, rtol=0.5, atol=1e30,
                  first_step=h, max_step=h)
        assert r.nsteps == n
        errs.append(abs(r.y_final[0] - np.cos(WN * 8)))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 7) & (orders < 9.5)), orders


def test_continuous_extension_between_steps():
    """Output times far denser than the steps come from the 7th-degree extension."""
    tq = np.linspace(0, 40, 1237)
    r = solve(oscillator, [1.0, 0.0], (0, 40), HARMONIC, rtol=1e-9, atol=1e-12, t_eval=tq)
    assert r.nsteps < tq.size / 4
    assert np.max(np.abs(r.y[0] - np.cos(WN * tq))) / 1e-9 < 50
    assert np.max(np.abs(r.y[1] + WN * np.sin(WN * tq))) / 1e-9 < 50


def test_agrees_with_scipy_dop853_on_a_nonlinear_forced_system():
    p = np.array([1.1, 0.05, 0.8, 0.7, 0.9])

    def rhs(t, y):
        return [y[1], p[3] * np.sin(p[4] * t) - p[1] * y[1] - p[0] ** 2 * y[0]
                - p[2] * y[1] * abs(y[1])]

    t = np.linspace(0, 60, 121)
    ref = solve_ivp(rhs, (0, 60), [0.5, 0.0], method="DOP853", rtol=1e-10, atol=1e-13,
                    t_eval=t)
    got = solve(oscillator, [0.5, 0.0], (0, 60), p, rtol=1e-10, atol=1e-13, t_eval=t)
    scale = np.max(np.abs(ref.y), axis=1, keepdims=True)
    assert np.max(np.abs(got.y - ref.y) / scale) < 1e-6
    assert abs(got.nfev - ref.nfev) < 0.05 * ref.nfev


def test_tableau_is_scipys_and_stage_sums_are_current():
    """Golden files: the copied tableau equals scipy's; ``stages.py`` is what the
    generator writes now (regenerate: ``python -m groundres.numerics.integrate.generate``)."""
    import pathlib

    from scipy.integrate._ivp import dop853_coefficients as ref

    from groundres.numerics import tableau
    from groundres.numerics.integrate import generate

    for name in ("A", "B", "C", "E3", "E5", "D"):
        np.testing.assert_array_equal(getattr(tableau, name), getattr(ref, name))
    assert tableau.N_STAGES == ref.N_STAGES
    path = pathlib.Path(generate.__file__).with_name("stages.py")
    assert path.read_text() == generate.kernel_source()


def test_batch_matches_single_runs_and_records_failures():
    ps = np.array([[wn, 0.0, 0.5, 1.0, 0.9] for wn in (0.5, 1.0, 2.0)])
    ps = np.vstack([ps, [0.0, 0.0, -1.0, 0.0, 0.0]])    # x'' = x'|x'|: blows up at t = 1
    y0 = np.array([[0.0, 1.0]] * 4)
    t = np.linspace(0, 5, 11)
    batch = solve_batch(oscillator, y0, (0, 5), ps, rtol=1e-9, atol=1e-12, t_eval=t)
    for i in range(3):
        single = solve(oscillator, y0[i], (0, 5), ps[i], rtol=1e-9, atol=1e-12, t_eval=t)
        np.testing.assert_array_equal(batch.y[i], single.y.T)
    assert list(batch.row_success) == [True, True, True, False]
    assert not batch.success and batch.statuses[3] is not Status.END_REACHED
    assert batch.message.startswith("run 3: ")
    bad = solve(oscillator, y0[3], (0, 5), ps[3])
    assert not bad.success and abs(bad.t_final - 1.0) < 1e-3
    assert bad.status.code in ("step_underflow", "nonfinite")


def test_stop_flag_interrupts_and_is_not_a_result():
    stop = np.ones(1, dtype=np.int64)
    with pytest.raises(KeyboardInterrupt):
        solve(oscillator, [1.0, 0.0], (0, 10), HARMONIC, stop=stop)
    with pytest.raises(KeyboardInterrupt):
        solve_batch(oscillator, [[1.0, 0.0]] * 2, (0, 10), HARMONIC, stop=stop)


def test_bad_input():
    def plain(t, y, p, d):
        pass

    with pytest.raises(ModelError, match="RHS_SIGNATURE"):
        solve(plain, [0, 0], (0, 1), HARMONIC)
    with pytest.raises(ModelError, match="rtol"):
        solve(oscillator, [0, 0], (0, 1), HARMONIC, rtol=2.0)
    with pytest.raises(ModelError, match="t_eval"):
        solve(oscillator, [0, 0], (0, 1), HARMONIC, t_eval=[0.5, 0.2])
    with pytest.raises(ModelError, match="t0 <= t1"):
        solve(oscillator, [0, 0], (1, 0), HARMONIC)
    with pytest.raises(ModelError, match="finite"):
        solve(oscillator, [np.nan, 0], (0, 1), HARMONIC)
