"""Spin-up and run-down through the unstable band (groundres.timedomain.ramp, passage).

Oracles and tolerance policy
----------------------------
* Linear growth along the ramp (independent method: the linear eigenvalues,
  ``groundres.linear.eigen.max_real_part``): with a linear gear damper the log
  of the envelope ratio over the ramp equals the integral of the largest
  Re(lambda(W(t))) dt (the adiabatic, WKB limit). The remainder is O(1) (the mode
  shape's change) while the integral grows like 1/rate, so the relative error
  must fall like the rate: below 1% at rate 1e-3 (measured 0.21%) and halving
  within 0.4-0.6 when the rate is halved (measured 0.52).
* Slow passage through a saddle-node of cycles (theory: the jump lags the fold by
  c rate^(2/3)): the exponent from three rates is 2/3 within 0.08 (measured
  0.61-0.66), and the Richardson extrapolation of the jump speed to rate 0 lands
  on the exact folds of the periodic orbits (docs/periodic_orbits.md, continued
  by ``periodic_branch``: 1.8463 and 3.2263) within 0.3% (measured 0.08% and
  0.3%). The describing-function folds (``nonlinear.jumps.hysteresis``: 1.8744,
  3.0545) differ from the exact ones by 1.5% and 5.6%; the slow jumps must lie
  within that error plus the measured lag.
* A slow ramp started on the describing-function cycle follows the DF stable
  branch within the DF's own amplitude error there (3-5% at omega~ 1.3-1.6,
  docs/periodic_orbits.md) plus the lag of the ramp: 6%.
* Fast-ramp limit: at rate 1e4 the speed step is instantaneous, so the run equals
  a constant-speed integration at the final speed from the same start (another
  kernel path, the constant-matrix one) to 1e-6, and the peak is at most the start.
* Two methods: the paper's multiblade Eqs. (21)-(23) with the W' terms (the fast path)
  vs the individual-blade equations of the same model (the scaled tongue1984 and the SI
  ``hammond1974_x``): peaks to 1e-5 relative (the integrator tolerance is 1e-8 on
  different state vectors); the blades also carry the drive torque's collective lag.
* Equivalent linearisation of the paper's model is its describing function: the cycle a
  slow ramp ends on is the same for both (1e-8).
"""

import json
import math

import numpy as np
import pytest
from scipy.integrate import quad

from groundres.cli import main
from groundres.errors import ModelError
from groundres.io.reader import example
from groundres.linear.eigen import max_real_part
from groundres.model.dampers import Linear
from groundres.model.units import rad_s_to_rpm, rpm_to_rad_s
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.numerics.spectra import cycles
from groundres.timedomain.end_cycle import final_cycle
from groundres.timedomain.envelope import envelope_jumps
from groundres.timedomain.equations import mbc_params
from groundres.timedomain.final_state import FinalState
from groundres.timedomain.kernel import integrate
from groundres.timedomain.passage import jump_comparison, passage_study, rate_for_peak
from groundres.timedomain.ramp import spinup
from groundres.timedomain.speed_profile import speed_history

TONGUE = example("tongue1984")
EXACT_FOLD_A, EXACT_FOLD_RIGHT = 1.8463, 3.2263     # docs/periodic_orbits.md
DF_FOLD_A, DF_FOLD_RIGHT = 1.8744, 3.0545


def _log_growth(model, rate, r=None):
    """(log of the envelope ratio, integral of max Re(lambda) dt) between 10% and 90% of
    the ramp of ``r`` (default a ramp over 1.05-1.55 at ``rate``)."""
    if r is None:
        r = spinup(model, 1.05, 1.55, rate, init="x0=1e-8", ceiling=1e300, hold=50.0,
                   hold_max=50.0)
    i1, i2 = np.searchsorted(r.env_t, [0.1 * r.t_ramp, 0.9 * r.t_ramp])
    t1, t2 = r.env_t[i1], r.env_t[i2]
    w = lambda t: speed_history(np.array([t]), r.speed)[0][0]  # noqa: E731
    integral = quad(lambda t: max_real_part(model.paper, w(t)), t1, t2, limit=200)[0]
    return math.log(r.env_amplitude[i2] / r.env_amplitude[i1]), integral


def test_linear_damper_grows_by_the_integrated_growth_rate():
    model = TONGUE.with_parameters(damper=Linear(c=0.0))
    errs = []
    for rate in (1e-3, 5e-4):
        measured, integral = _log_growth(model, rate)
        assert integral > 20
        errs.append(abs(measured - integral) / integral)
    assert errs[0] < 1e-2
    assert 0.4 < errs[1] / errs[0] < 0.6


def test_linear_run_out_of_the_band_ends_at_rest():
    """Oracle: the integrated linear growth; the run leaves the band growing by ~e^30,
    above the default ceiling, yet the final speed is stable: the verdict is ``rest``
    (a linear problem is scale-free), not ``growing``. A linear problem has no folds:
    its envelope's level changes are at the linear rate, no jumps."""
    model = TONGUE.with_parameters(damper=Linear(c=0.0))
    r = spinup(model, 0.8, 2.0, 1e-3, init="x0=0.1")
    assert r.peak_amplitude > 1e3 and max_real_part(model.paper, 2.0) < 0
    assert r.final_state is FinalState.REST and r.status.success, (r.final_state, r.status)
    assert r.jumps == () and len(r.linear_changes) >= 1
    measured, integral = _log_growth(model, None, r)
    assert abs(measured - integral) < 0.02 * abs(integral)


def _jump_speed(lo, hi, rate):
    r = spinup(TONGUE, lo, hi, rate, init="lco:upper")
    downs = [j for j in r.jumps if j.kind == "down"]
    assert len(downs) == 1, r.jumps
    assert r.final_state is FinalState.REST
    return downs[0].speed


@pytest.mark.parametrize("lo, hi, rates, exact, df", [
    (1.75, 2.1, (1e-4, 3e-5, 1e-5), EXACT_FOLD_A, DF_FOLD_A),
    (3.4, 2.95, (1e-4, 5e-5, 2.5e-5), EXACT_FOLD_RIGHT, DF_FOLD_RIGHT),
])
def test_slow_ramp_jumps_at_the_fold_with_the_saddle_node_lag(lo, hi, rates, exact, df):
    w = np.array([_jump_speed(lo, hi, r) for r in rates])
    lag = np.abs(w - exact)
    assert np.all(np.sign(w - exact) == np.sign(hi - lo))     # the ramp overshoots the fold
    order = np.log(lag[:-1] / lag[1:]) / np.log(np.array(rates[:-1]) / np.array(rates[1:]))
    assert np.all(np.abs(order - 2.0 / 3.0) < 0.08), order
    q = (rates[-2] / rates[-1]) ** (2.0 / 3.0)
    extrapolated = (q * w[-1] - w[-2]) / (q - 1.0)
    assert abs(extrapolated - exact) < 3e-3 * exact
    assert abs(w[-1] - df) <= abs(exact - df) + lag[-1] + 1e-3


def test_slow_ramp_follows_the_describing_function_branch():
    r = spinup(TONGUE, 1.25, 1.65, 1e-4, init="lco:upper", identify=True)
    assert r.method == "multiblade"
    for w in (1.3, 1.4, 1.5, 1.6):
        k = int(np.argmin(np.abs(r.env_speed - w)))
        df = max(c.amplitude for c in limit_cycles(TONGUE, r.env_speed[k]).cycles if c.stable)
        assert abs(r.env_amplitude[k] - df) < 0.06 * df
    assert r.final_state is FinalState.LIMIT_CYCLE
    assert r.jumps == ()
    # which cycle: the stable (upper, #1 of 2) DF cycle at 1.65, held within its 6%
    fc = r.final_cycle
    df = limit_cycles(TONGUE, 1.65).cycles
    assert fc.method == "polynomial" and (fc.index, fc.n_cycles) == (1, len(df))
    assert fc.amplitude == df[1].amplitude and df[1].stable
    assert abs(fc.to_dict()["relative_difference"]) < 0.06


def test_final_cycle_by_equivalent_linearisation_is_the_df_cycle():
    """Oracle: the equivalent linearisation of the paper's model is its describing
    function (same cycle to 1e-8), and the held cycle is on it within the DF's own error
    (6%, as above)."""
    r = spinup(TONGUE, 1.6, 1.65, 1e-3, init="x=0.8", method="blades", identify=True)
    assert r.final_state is FinalState.LIMIT_CYCLE and r.method == "blades"
    fc = final_cycle(TONGUE, 1.65, r.coordinate, r.final_amplitude, method="el")
    df = max(c.amplitude for c in limit_cycles(TONGUE, 1.65).cycles if c.stable)
    assert fc.method == "el" and fc.branch == "only"
    assert fc.amplitude == pytest.approx(df, rel=1e-8)
    assert abs(fc.held_amplitude / fc.amplitude - 1.0) < 0.06
    assert r.to_dict()["final_cycle"]["amplitude"] == pytest.approx(fc.amplitude, rel=1e-8)


def test_fast_ramp_is_a_speed_step():
    r = spinup(TONGUE, 0.8, 2.0, 1e4, init="x0=0.01", hold=400.0, hold_max=400.0)
    y0 = np.zeros(6)
    y0[0] = 0.01
    p = mbc_params(TONGUE.paper, 2.0)
    t = r.t[r.t > r.t_ramp]
    res = integrate(p, y0, (0.0, float(t[-1])), rtol=1e-10, atol=1e-13, t_eval=t)
    ref = cycles(res.t, res.y[0], level=0.0).amplitude.max()
    held = cycles(t, r.states[r.t > r.t_ramp, 0], level=0.0).amplitude.max()
    assert held == pytest.approx(ref, rel=1e-6)
    # the fast limit of the peak is the start's disturbance, seen before the first cycle
    assert r.peak_amplitude == pytest.approx(0.01, rel=1e-12) and ref < 0.01
    assert r.final_state is FinalState.REST


def test_fast_ramp_peak_is_the_initial_disturbance_dimensional():
    """Oracle: the fast-ramp limit (issue 12): the peak is the start, 0.05 m, although
    the hydraulic damper kills it within the first half cycle (the cycles saw 0.0089 m)."""
    g = example("hammond1974_hydraulic")
    w0, w1, rate = (float(rpm_to_rad_s(v)) for v in (100.0, 350.0, 1e4))
    r = spinup(g, w0, w1, rate, init="x=0.05,y=0.05")
    assert r.peak_amplitude == pytest.approx(0.05, rel=0.03)
    assert r.peak_time < r.t_ramp + 0.1 and r.final_state is FinalState.REST


def test_rpm_form_is_the_same_ramp():
    """rpm = (first, last) with the rate in rpm/s is the ramp in rad/s (pi/30 each);
    a scaled model, speeds given twice and a bad pair are refused by name."""
    g = example("hammond1974_hydraulic")
    w0, w1, rate = (float(rpm_to_rad_s(v)) for v in (100.0, 350.0, 1e4))
    a = spinup(g, w0, w1, rate, init="x=0.05,y=0.05")
    b = spinup(g, rpm=(100.0, 350.0), rate=1e4, init="x=0.05,y=0.05")
    assert b.peak_amplitude == a.peak_amplitude and b.peak_speed == a.peak_speed
    with pytest.raises(ModelError, match="not both"):
        spinup(g, w0, rpm=(100.0, 350.0), rate=1e4)
    with pytest.raises(ModelError, match="pair"):
        spinup(g, rpm=100.0, rate=1e4)
    with pytest.raises(ModelError, match="rpm"):
        spinup(g, rpm=(100.0, -5.0), rate=1e4)
    with pytest.raises(ModelError, match="scaled"):
        spinup(TONGUE, rpm=(100.0, 200.0), rate=1.0)


def test_paper_equations_equal_the_individual_blades():
    a = spinup(TONGUE, 0.8, 2.0, 2e-3, init="x0=0.1")
    b = spinup(TONGUE, 0.8, 2.0, 2e-3, init="x=0.1", method="blades")
    assert (a.method, b.method) == ("multiblade", "blades")
    assert b.peak_amplitude == pytest.approx(a.peak_amplitude, rel=1e-5)
    assert b.peak_speed == pytest.approx(a.peak_speed, abs=1e-4)
    assert a.final_state is b.final_state is FinalState.REST


def test_paper_equations_of_an_si_model_agree_in_si():
    g = example("hammond1974_x")
    w0, w1, rate = (float(rpm_to_rad_s(v)) for v in (100.0, 300.0, 20.0))
    si = spinup(g, w0, w1, rate, init="x=0.05")
    paper = spinup(g, w0, w1, rate, init="x=0.05", method="multiblade")
    assert (si.method, paper.method) == ("blades", "multiblade")
    assert si.peak_amplitude == pytest.approx(paper.peak_amplitude, rel=1e-5)
    assert si.peak_time == pytest.approx(paper.peak_time, rel=1e-4)
    # the blades' cyclic lag; the individual blades also carry the collective lag of
    # the drive torque, I W' (the multiblade Eqs. 21-23 have no collective mode)
    m, n = g.n_body, g.n_blades
    zeta = si.states[:, m:m + n]
    cyclic = np.max(np.abs(zeta - zeta.mean(axis=1, keepdims=True)))
    assert cyclic == pytest.approx(paper.peak_lag, rel=2e-3)
    assert paper.peak_lag_dynamic == pytest.approx(paper.peak_lag, rel=1e-9)
    assert si.peak_lag_dynamic == cyclic and si.peak_lag > cyclic
    assert si.to_dict()["speed_from"] == pytest.approx(w0)


def test_table_profile_equals_the_ramp():
    a = spinup(TONGUE, 0.8, 2.0, 2e-3)
    b = spinup(TONGUE, profile=([0.0, 600.0], [0.8, 2.0]))
    assert b.peak_amplitude == pytest.approx(a.peak_amplitude, rel=1e-7)
    t = np.linspace(-1.0, 700.0, 2001)
    for spd in (a.speed, b.speed):
        w, psi = speed_history(t, spd)
        num = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
        assert np.allclose(psi - psi[0], num, atol=1e-3)


def test_delayed_onset_on_a_single_valued_branch_is_no_jump():
    """hammond1974_hydraulic has one smooth cycle branch over its band (no folds, `groundres
    lco`): the rise from rest into it grows at the linear rate (oracle: the integrated
    multiblade growth rate, ``linear.modes.growth_rate``) and is a linear change, no jump."""
    g = example("hammond1974_hydraulic")
    w0, w1, rate = (float(rpm_to_rad_s(v)) for v in (100.0, 350.0, 5.0))
    r = spinup(g, w0, w1, rate, init="x=0.05,y=0.05")
    assert r.jumps == ()
    (c,) = r.linear_changes
    d = r.to_dict()
    assert c.kind == "up" and 240.0 < float(rad_s_to_rpm(c.speed)) < 290.0
    assert d["linear_changes"][0]["speed"] == c.speed and d["linear_changes"][0]["linear"]
    # the same envelope without the growth rates: the old, spurious jump
    (j,) = envelope_jumps(r.env_t, r.env_speed, r.env_amplitude)
    assert not j.linear and j.speed == pytest.approx(c.speed)


def test_envelope_jumps_on_synthetic_envelopes():
    w = np.linspace(1.0, 2.0, 400)
    step = np.where(w < 1.5, 0.8, 0.01)
    (j,) = envelope_jumps(w, w, step)
    assert j.kind == "down" and j.direction == "increasing" and abs(j.speed - 1.5) < 3e-3
    assert envelope_jumps(w, w, 0.8 * np.sqrt(w - 1.0)) == []        # a Hopf branch
    assert envelope_jumps(w, w, 0.5 + 0.1 * w) == []


def test_passage_study_and_rate_for_a_bound():
    rates = [3e-3, 1e-2, 3e-2, 1e-1]
    s = passage_study(TONGUE, 0.8, 2.0, rates, init="x0=0.01")
    assert s.success and np.all(np.diff(s.peak_amplitude) < 0)
    b = rate_for_peak(TONGUE, 0.8, 2.0, 0.1, init="x0=0.01", rate_range=(3e-3, 0.1))
    assert b.success and b.safe == "faster" and 1e-2 < b.rate < 3e-2
    assert b.peak_amplitude <= 0.1
    assert spinup(TONGUE, 0.8, 2.0, b.bracket[0], init="x0=0.01").peak_amplitude > 0.1
    none = rate_for_peak(TONGUE, 0.8, 2.0, 5.0, init="x0=0.01", rate_range=(3e-3, 0.1))
    assert not none.success


def test_jump_comparison_pairs_the_fold_jump():
    c = jump_comparison(TONGUE, 1.7, 2.1, 3e-5)
    assert c.method == "polynomial"
    (pair,) = [p for p in c.pairs if p.direction == "increasing"]
    assert pair.kind == "down" and abs(pair.difference) < 0.03
    assert pair.predicted == pytest.approx(DF_FOLD_A, abs=1e-3)


def test_bad_input():
    with pytest.raises(ModelError, match="speed_to"):
        spinup(TONGUE, 1.0, 1.0, 1e-3)
    with pytest.raises(ModelError, match="rate"):
        spinup(TONGUE, 1.0, 2.0, -1.0)
    with pytest.raises(ModelError, match="profile"):
        spinup(TONGUE, profile=([0.0, 0.0], [1.0, 2.0]))


def _cli(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_cli_json_nondimensional(capsys, tmp_path):
    png = tmp_path / "s.png"
    rc, out, _ = _cli(capsys, "spinup", "--example", "tongue1984", "--omega-from", "0.8",
                      "--omega-to", "2.0", "--rate", "2e-3", "--json", "--plot", str(png))
    d = json.loads(out)
    assert rc == 0 and png.stat().st_size > 0
    for key in ("peak_amplitude", "peak_at", "final_state", "final_amplitude", "jumps",
                "status"):
        assert key in d
    assert 1.0 < d["peak_at"] < 2.0 and d["final_state"] == "rest"


def test_cli_json_dimensional_and_profile(capsys, tmp_path):
    csv = tmp_path / "p.csv"
    csv.write_text("time_s,rpm\n0,100\n10,300\n")
    for ramp in (["--rpm-from", "100", "--rpm-to", "300", "--rate", "20"],
                 ["--profile", str(csv)]):
        rc, out, _ = _cli(capsys, "spinup", "--example", "hammond1974_x", *ramp, "--json")
        d = json.loads(out)
        assert rc == 0
        assert {"peak_amplitude_m", "peak_lag_deg", "peak_at", "jumps"} <= set(d)
        assert 100.0 <= d["peak_at"] <= 300.0
        # the total includes the collective lag the drive torque I W' bends the blades to
        assert d["peak_lag_dynamic_deg"] < d["peak_lag_deg"]


@pytest.mark.parametrize("argv, name", [
    (["--example", "tongue1984", "--omega-from", "1", "--omega-to", "2", "--rate", "0"],
     "--rate"),
    (["--example", "tongue1984", "--rpm-from", "1", "--rpm-to", "2", "--rate", "1"],
     "--omega-from"),
    (["--example", "hammond1974_x", "--rpm-from", "100", "--rate", "1"], "--rpm-to"),
    (["--example", "hammond1974_x", "--rpm-from", "abc", "--rpm-to", "2", "--rate", "1"],
     "--rpm-from"),
    (["--example", "hammond1974_x", "--profile", "/nonexistent.csv"], "--profile"),
])
def test_cli_bad_input_exits_2(capsys, argv, name):
    rc, out, err = _cli(capsys, "spinup", *argv)
    assert rc == 2 and out == "" and name in err and len(err.strip().splitlines()) == 1


def test_plot_draws_the_branches_of_a_ground_model_in_rpm():
    """The branches under the envelope of an SI run (oracle: the rpm of the given speeds;
    the stable and unstable parts split where ``stable`` changes)."""
    from types import SimpleNamespace

    import matplotlib
    matplotlib.use("Agg")
    from groundres.plots.spinup import spinup_plot

    g = example("hammond1974_x")
    w0, w1 = (float(rpm_to_rad_s(v)) for v in (100.0, 300.0))
    r = spinup(g, w0, w1, float(rpm_to_rad_s(200.0)), init="x=0.05")
    speed = rpm_to_rad_s(np.array([150.0, 200.0, 250.0]))
    branch = SimpleNamespace(speed=speed, amplitudes={"x": np.array([0.1, 0.2, 0.1])},
                             stable=np.array([True, True, False]))
    ax = spinup_plot(r, diagram=SimpleNamespace(branches=(branch,)))
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    assert np.allclose(lines["limit cycles stable"].get_xdata(), [150.0, 200.0, 250.0])
    assert np.allclose(lines["limit cycles unstable"].get_xdata(), [250.0])
    assert "envelope jumps" not in lines


def test_plot_diagram_of_a_failed_damper_rotor_is_its_harmonic_balance_branch():
    """The envelope's diagram on a model without the paper's form is its limit-cycle branch
    (harmonic balance), not left out. Oracle: the single-speed harmonic-balance cycle at
    260 rpm, with its own harmonic raising (the branch keeps its start's truncation: within
    1 %), and the branch is stable there as the single-speed solve says."""
    from types import SimpleNamespace

    from groundres.nonlinear.limit_cycles import limit_cycles
    from groundres.plots.spinup import _diagram

    g = example("hammond1974_failed")
    d = _diagram(SimpleNamespace(model=g, speeds=rpm_to_rad_s(np.array([250.0, 270.0]))),
                 False)
    assert d is not None and d.method == "hb"
    (b,) = d.branches
    w = float(rpm_to_rad_s(260.0))
    (c,) = limit_cycles(g, w).cycles
    for coord in ("x", "y"):
        got = float(np.interp(w, b.speed, b.amplitudes[coord]))
        assert abs(got / c.amplitudes[coord] - 1.0) < 0.01, (coord, got, c.amplitudes)
    assert bool(b.stable[int(np.argmin(np.abs(b.speed - w)))]) == c.stable


def test_a_ramp_without_its_rate_names_what_is_missing():
    """A new user's ``spinup(model, lo, hi)`` (no rate, no profile) is told what a ramp
    needs, not that ``rate`` must be in (0, 1e6] and is None."""
    with pytest.raises(ModelError, match="rate is missing"):
        spinup(TONGUE, 1.2, 1.6)


def test_a_spin_up_that_swings_the_blades_far_says_so():
    """A ramp of 1e6 rpm/s on the hydraulic rotor makes the drive torque lag the blades by
    about 91 deg (the collective lag of the start) with exit 0 and no word of it; beyond 30
    deg the linear kinematics are off by over 4.5 %, and the result's message says so. The
    peak lag itself is the oracle: the largest |zeta| of the returned states."""
    import math

    from groundres import example, spinup
    from groundres.model.units import rpm_to_rad_s

    model = example("hammond1974_hydraulic")
    res = spinup(model, rpm=(150.0, 330.0), rate=float(rpm_to_rad_s(1e6)))
    lags = res.states[:, model.n_body:model.n_body + model.n_blades]
    assert res.peak_lag == pytest.approx(float(np.max(np.abs(lags))), rel=1e-12)
    assert math.degrees(res.peak_lag) > 30.0
    assert "beyond the small lag angles" in res.message and "--equations blades" in res.message


@pytest.mark.parametrize("floor", [0.0, 1.0, -1.0, math.nan])
def test_floor_outside_zero_one_is_refused(floor):
    """floor is the fraction of the peak below which the run ends at rest (as simulate's):
    floor=-1 was accepted (no run could end at rest). Oracle: the docstring, (0, 1)."""
    with pytest.raises(ModelError, match=r"floor must be .*\(0, 1\)"):
        spinup(TONGUE, 0.8, 2.0, 1e-2, floor=floor)


def test_a_ramp_and_a_profile_are_not_both_taken():
    """A ramp (speed_from, speed_to, rate) and a profile both given: the profile was used
    and the ramp silently dropped (a review). Oracle: the docstring, "a profile instead"."""
    for ramp in ((0.8, 2.0, 1e-2), (0.8, None, None), (None, None, 1e-2)):
        with pytest.raises(ModelError, match="a ramp .* or a profile, not both"):
            spinup(TONGUE, *ramp, profile=([0, 10], [1.0, 1.2]))


@pytest.mark.parametrize("profile", ["abc", 3.0, ([0.0, 1.0], ["a", "b"]), ([0, 1], [1, 2], [3, 4])])
def test_a_profile_that_is_not_a_pair_of_number_tables_is_a_model_error(profile):
    """spinup(t, profile="abc") ended in numpy's "could not convert string to float: 'a'"
    (ValueError from inside speed_profile; a new user's review). Oracle: the docstring,
    ``profile : (times, speeds)``, and the house rule that bad input is a ModelError
    naming the parameter, raised before anything runs."""
    with pytest.raises(ModelError, match=r"profile must be a pair \(times, speeds\)"):
        spinup(TONGUE, profile=profile)


@pytest.mark.parametrize("options, name", [
    (dict(jump_window=-0.1), "jump_window"), (dict(jump_window=0.0), "jump_window"),
    (dict(settle_tol=-1.0), "settle_tol"), (dict(settle_tol=0.0), "settle_tol"),
    (dict(identify="yes"), "identify")])
def test_jump_window_settle_tol_and_identify_are_checked(options, name):
    """jump_window=-0.1 and identify="yes" were taken silently and settle_tol=-1 ran the
    whole hold to not_settled (a new user's review). Oracle: the docstring (jump_window a
    speed interval, settle_tol a tolerance both > 0, identify a bool) and simulate's rule
    for its settle_tol, (0, inf)."""
    with pytest.raises(ModelError, match=f"{name} must be"):
        spinup(TONGUE, 1.2, 1.3, 1e-2, **options)
