"""``groundres linear`` on the command line.

Oracles: the library functions themselves (the JSON bands must be those of
``unstable_bands`` (multiblade or Floquet) to 1e-12), the rpm conversion of the
example's helicopter (Omega = omega~ p0), and the bad-input contract (exit 2,
one line on stderr naming the parameter, nothing on stdout).
"""

import json
import subprocess
import sys

import numpy as np
import pytest

from groundres import PaperForm, example
from groundres.cli import main
from groundres.linear.bands import unstable_bands
from groundres.model.units import rad_s_to_rpm
from .conftest import overriding

ARGS = ["linear", "--epsilon", "0.2", "--nu0", "0.3", "--n0", "0.02", "--nb", "0.04"]
MODEL = PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04)


def _json(capsys, argv):
    assert main(argv) == 0
    out, err = capsys.readouterr()
    assert err == "" and out.count("\n") == 1
    return json.loads(out)


def test_console_script_prints_one_json_object():
    proc = subprocess.run([sys.executable, "-m", "groundres", *ARGS, "--omega", "0.2:6",
                           "--json"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    ref = unstable_bands(MODEL, 0.2, 6.0)
    assert len(data["unstable_bands"]) == len(ref) == 1
    assert np.allclose(data["unstable_bands"][0], ref[0].as_list(), rtol=0, atol=1e-12)
    assert data["method"] == "multiblade"
    assert len(data["eigen"]["speeds"]) == 200 and len(data["growth_rate"]) == 200


def test_single_speed(capsys):
    data = _json(capsys, ARGS + ["--omega", "1.5", "--json"])
    assert data["unstable_bands"] == [[1.5, 1.5]] and data["unstable"] == [True]
    # its band's details agree with it (they were empty): the speed, its own growth
    (band,) = data["bands"]
    assert (band["low"], band["high"], band["peak_speed"]) == (1.5, 1.5, 1.5)
    assert band["peak_growth"] == data["growth_rate"][0] > 0
    data = _json(capsys, ARGS + ["--omega", "4", "--json"])
    assert data["unstable_bands"] == [] and data["unstable"] == [False]


def test_single_speed_neutral_root_is_not_unstable(capsys):
    """At omega~ -> 0 the collective lag mode loses its centrifugal stiffness: a root at
    s = 0 exactly (physics), which the eigensolver returns as +-1e-17. The single-speed
    verdict uses the bands' neutral threshold, so round-off is not an instability (it was
    reported as the band [1e-9, 1e-9])."""
    data = _json(capsys, ["linear", "--example", "tongue1984", "--omega", "1e-9", "--json"])
    assert abs(data["growth_rate"][0]) < 1e-15
    assert data["unstable_bands"] == [] and data["unstable"] == [False]


def test_too_stiff_model_names_the_rate_not_the_speed(capsys, tmp_path):
    """A nearly massless blade under its damper decays at ~4e9 1/s: the Floquet analysis
    cannot step through a revolution at any practical speed, and the message says so
    (before: "speed too low ... analyse speeds above about 1.7e+06")."""
    from pathlib import Path

    from groundres.io.reader import shipped_model_path

    text = Path(shipped_model_path("hammond1974_failed")).read_text()
    for key in ("blade_mass_kg", "first_moment_kg_m", "lag_inertia_kg_m2"):
        text = "\n".join(f"{key} = 1e-6" if line.startswith(key + " ") else line
                         for line in text.splitlines())
    path = tmp_path / "light.toml"
    path.write_text(text)
    assert main(["linear", "--model", str(path), "--rpm", "260"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1
    assert "too stiff" in err and "fastest rate 4" in err and "above about" not in err


def test_a_speed_below_the_floquet_range_is_called_so_in_the_unit_typed(capsys):
    """hammond1974_failed (dissimilar: Floquet) at 1e-9 rpm was called "too stiff ... at any
    practical speed" though it is analysed at 1 rpm; the speed is below the lowest the
    Floquet steps reach, and the message says so in the unit typed (it gave rad/s after
    --rpm). Oracle: the model runs at 1 rpm; the lowest speed is one number, 0.00787 rad/s
    = 0.0752 rpm, in either unit."""
    assert main(["linear", "--example", "hammond1974_failed", "--rpm", "1"]) == 0
    capsys.readouterr()
    for typed, words in ((["--rpm", "1e-9"], "rotor speed 1e-09 rpm is below the lowest the "
                                               "Floquet analysis takes for this model, about "
                                               "0.0752 rpm: "),
                         (["--rad-s", "1e-3"], "rotor speed 0.001 rad/s is below the lowest "
                                               "the Floquet analysis takes for this model, "
                                               "about 0.00787 rad/s: ")):
        assert main(["linear", "--example", "hammond1974_failed", *typed]) == 2
        out, err = capsys.readouterr()
        assert out == "" and err.count("\n") == 1 and words in err, err
        assert "too stiff" not in err


def test_a_band_cut_by_the_range_says_it_goes_on(capsys):
    """hammond1974_failed is unstable from 210.4 to 307.1 rpm (docs; the band of
    150:350): over 200:300 the text said "unstable: rpm 210.37 to 300" as if 300 were
    the edge. Oracle: the JSON's open_high/open_low of the same run, and the whole band
    printed without a mark."""
    for rpm, mark in (("200:300:3", "to 300 and beyond (the range ends inside the band)"),
                      ("250:350:3", "rpm 250 or below to 307.07"),
                      ("250:260:3", "(the whole range is inside the band)")):
        data = _json(capsys, ["linear", "--example", "hammond1974_failed", "--rpm", rpm,
                              "--json"])
        band = data["bands"][0]
        assert main(["linear", "--example", "hammond1974_failed", "--rpm", rpm]) == 0
        out = capsys.readouterr().out
        assert mark in out, out
        assert ("or below" in out) == band["open_low"]
        assert ("and beyond" in out) == band["open_high"]
    assert main(["linear", "--example", "hammond1974_failed", "--rpm", "150:350:30"]) == 0
    line = next(t for t in capsys.readouterr().out.splitlines() if t.startswith("unstable"))
    assert line.startswith("unstable: rpm 210.37") and line.endswith("to 307.0754537"), line


def test_dissimilar_and_two_bladed_use_floquet(capsys):
    data = _json(capsys, ARGS + ["--omega", "0.5:3:30", "--blade-damping", "0,0.04,0.04,0.04",
                                 "--json"])
    assert data["method"] == "floquet"
    model = MODEL.with_(blade_damping=(0.0, 0.04, 0.04, 0.04))
    ref = unstable_bands(model, 0.5, 3.0, method="floquet", n_grid=30)
    assert np.allclose(np.array(data["unstable_bands"]),
                       np.array([b.as_list() for b in ref]), atol=1e-12)
    data = _json(capsys, ARGS + ["--omega", "0.5:3:20", "--n-blades", "2", "--json"])
    assert data["method"] == "floquet" and data["model"]["n_blades"] == 2


def test_floquet_summary_names_the_least_damped_mode(capsys):
    """A failed damper's text summary names the least damped Floquet mode at the speed of
    the largest growth: the regressive lag (the ground-resonance mode; the oracle is the
    multiblade name the same root has on the nearly identical rotor, test_design), with the
    exponent the JSON's band gives there (its refined peak, 254.58 rpm, between the grid's
    250 and 275)."""
    assert main(["linear", "--example", "hammond1974_failed", "--rpm", "200:300:5",
                 "--json"]) == 0
    (band,) = json.loads(capsys.readouterr().out)["bands"]
    assert main(["linear", "--example", "hammond1974_failed", "--rpm", "200:300:5"]) == 0
    out = capsys.readouterr().out
    line = [x for x in out.splitlines()
            if x.startswith(f"least damped at rpm {band['peak_speed']:.6g}:")]
    assert len(line) == 1 and "regressive lag (Floquet exponent " \
        f"{band['peak_growth']:.6g} 1/s" in line[0], out


def test_example_with_helicopter_reports_rpm(capsys):
    data = _json(capsys, ["linear", "--example", "hammond1974_x", "--omega", "1:2:20",
                          "--blade-damping", "0,0.1543450077,0.1543450077,0.1543450077",
                          "--json"])
    heli = example("hammond1974_x").parameters
    assert len(data["unstable_bands"]) == 1
    low, high = data["unstable_bands"][0]
    rpm = data["unstable_bands_rpm"][0]
    assert rpm[0] == pytest.approx(float(rad_s_to_rpm(low * heli.p0)), rel=1e-12)
    assert rpm[1] == pytest.approx(float(rad_s_to_rpm(high * heli.p0)), rel=1e-12)


def test_human_summary_and_plot(capsys, tmp_path):
    png = tmp_path / "coleman.png"
    assert main(ARGS + ["--omega", "0.2:6:60", "--plot", str(png)]) == 0
    out, _ = capsys.readouterr()
    assert "unstable: omega~" in out and "plot:" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["linear", "--epsilon", "0.02", "--nu0", "0.3", "--n0", "0.05", "--nb", "0.3",
                 "--omega", "0.2:6:30"]) == 0
    assert "no unstable speed" in capsys.readouterr().out


@pytest.mark.parametrize("extra,fragment", [
    (["--epsilon", "1.5"], "epsilon must be in (0, 1), got 1.5"),
    (["--nb", "-0.1"], "nb must be in [0, inf), got -0.1"),
    (["--n0", "-1"], "n0 must be in [0, inf), got -1"),
    (["--n-blades", "1"], "--n-blades must be an integer in [2, 100], got 1"),
    (["--epsilon", "nan"], "epsilon must be a finite number"),
    (["--omega", "6:0.2"], "omega range must have lo < hi"),
    (["--omega", "2:2"], "omega range must have lo < hi"),
    (["--omega", "abc"], "omega must be a real number"),
    (["--omega", "-1"], "omega must be in (0, inf)"),
    (["--omega", "1:2:x"], "omega count must be an integer"),
    (["--blade-damping", "0.1,abc,0.1,0.1"], "--blade-damping[2] must be a real number"),
    (["--blade-damping", "0.1,0.1,0.1", "--n-blades", "4"],
     "--blade-damping must have 4 values (one per blade"),
    (["--blade-damping", "0.1,-0.2,0.1,0.1"], "--blade-damping of blade 2 must be in [0, inf)"),
    (["--n-blades", "2", "--epsilon", "0.6"], "epsilon must be in (0, 0.5) for a two-bladed"),
    (["--plot", "/nonexistent/dir/x.png"], "--plot folder must exist"),
    (["--bogus"], "unrecognized arguments"),
])
def test_bad_input_exit_2_one_line(capsys, extra, fragment):
    argv = overriding(ARGS + ["--omega", "0.5:3:10", "--json"], extra)
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.count("\n") == 1 and fragment in err
    assert "Traceback" not in err


def test_missing_parameter(capsys):
    assert main(["linear", "--epsilon", "0.2", "--n0", "0.02", "--nb", "0.04",
                 "--omega", "1"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and "--nu0 is required" in err


def test_lag_dampers_in_si_on_a_general_and_an_x_only_model(capsys):
    """Oracles: the shipped hammond1974_failed file (its own lag_dampers list, read by
    io), and for the x-only variant --blade-damping with nb~ = Cb / (2 I p0) computed
    here from the published values (M = 8026.6 + 4 * 94.9 kg)."""
    fail = "0,4067.5,4067.5,4067.5"
    rng = ["--rpm", "200:230:5", "--json"]
    got = _json(capsys, ["linear", "--example", "hammond1974", "--lag-dampers", fail] + rng)
    ref = _json(capsys, ["linear", "--example", "hammond1974_failed"] + rng)
    assert got["unstable_bands_rpm"] == ref["unstable_bands_rpm"] and got["bands"]
    nb = 4067.5 / (2 * 1084.7 * float(np.sqrt(1240481.8 / (8026.6 + 4 * 94.9))))
    rng = ["--rpm", "150:170:5", "--json"]
    got = _json(capsys, ["linear", "--example", "hammond1974_x", "--lag-dampers", fail] + rng)
    ref = _json(capsys, ["linear", "--example", "hammond1974_x", "--blade-damping",
                         f"0,{nb!r},{nb!r},{nb!r}"] + rng)
    np.testing.assert_allclose(got["unstable_bands_rpm"], ref["unstable_bands_rpm"],
                               rtol=1e-12)
    assert got["unstable_bands_rpm"][0][0] == pytest.approx(160.11, abs=0.01)


@pytest.mark.parametrize("extra, fragment", [
    (["--example", "hammond1974", "--lag-dampers", "0,1,1"], "--lag-dampers must have 4 values"),
    (["--example", "hammond1974", "--lag-dampers", "0,1,-1,1"],
     "--lag-dampers[3] (N m s/rad) must be in [0, inf), got -1"),
    (["--example", "tongue1984", "--lag-dampers", "0,1,1,1"], "needs a dimensional model"),
    (["--example", "hammond1974_x", "--lag-dampers", "0,1,1,1", "--nb", "0.1"],
     "cannot be combined with the nondimensional --nb"),
])
def test_lag_dampers_bad_input(capsys, extra, fragment):
    assert main(["linear", "--rpm", "100"] + extra) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and fragment in err, err


def test_floquet_plot_speed_axis_is_rpm_like_the_text():
    """The --plot of the Floquet route: x in rpm for a dimensional model (the oracle:
    rpm = rad/s * 30 / pi by hand), omega~ for a scaled one."""
    import matplotlib
    matplotlib.use("Agg")
    from groundres.linear.floquet_modes import floquet_response
    from groundres.plots.linear import floquet_plot
    failed = example("hammond1974_failed")
    resp = floquet_response(failed, [25.0, 30.0])
    ax = floquet_plot(resp)
    np.testing.assert_allclose(ax.lines[0].get_xdata(), [25 * 30 / np.pi, 30 * 30 / np.pi],
                               rtol=1e-12)
    assert "rpm" in ax.get_xlabel()
    scaled = floquet_plot(floquet_response(PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04,
                                                      n_blades=2), [1.0]))
    assert "omega" in scaled.get_xlabel() and "rpm" not in scaled.get_xlabel()


def test_critical_branch_and_shapes_of_hammond1974(capsys):
    """Oracles: the multiblade eigenvalues computed here at each speed (numpy eigvals of
    the state matrix) for the critical root; the physics of the branches: at 50 rpm
    the branch named "body x" oscillates near 1/rev (5.24 rad/s), far from the x
    gear frequency sqrt(K_x / (M_x + 4 m_b)) = 12.15 rad/s, so its shape there is a
    lag motion; at 400 rpm it is within 5 % of that gear frequency and a body shape."""
    from groundres.linear.modes import state_matrix_of
    d = _json(capsys, ["linear", "--example", "hammond1974", "--rpm", "50:400:60", "--json"])
    e = d["eigen"]
    ground = example("hammond1974")
    branch, modes = e["critical_branch"], e["modes"]
    for k, w in enumerate(d["speeds_rad_s"]):
        s = np.linalg.eigvals(state_matrix_of(*ground.multiblade_mck(w)))
        assert e["critical_real"][k] == pytest.approx(s.real.max(), abs=1e-10)
        assert modes[branch[k]] == e["critical_mode"][k]
        assert e["real"][k][branch[k]] == pytest.approx(s.real.max(), abs=1e-10)
    assert len(set(branch)) > 1                    # a different branch becomes least damped
    j = modes.index("body x")
    gear = np.sqrt(1240481.8 / (8026.6 + 4 * 94.9))
    assert e["frequency"][0][j] == pytest.approx(50 * np.pi / 30, rel=0.05)
    assert "lag" in e["shape"][0][j]
    assert e["frequency"][-1][j] == pytest.approx(gear, rel=0.05)
    assert e["shape"][-1][j] == "body x"
    assert main(["linear", "--example", "hammond1974", "--rpm", "50:400:60"]) == 0
    assert "least-damped branch changes along speed" in capsys.readouterr().out


def test_unit_typed_changes_the_numbers_of_bands_and_roots_alike(capsys):
    # oracle: omega~ = Omega / p0 with p0 from the model (sqrt(K0 / M) of Hammond's data),
    # applied by hand to the --rpm answer; the roots' rad/s twins do not move
    model = example("hammond1974_failed")
    p0 = model.reference_frequency
    rpm = _json(capsys, ["linear", "--example", "hammond1974_failed", "--rpm", "200:300:6",
                         "--json"])
    lo, hi = (w / 60 * 2 * np.pi / p0 for w in (200.0, 300.0))
    om = _json(capsys, ["linear", "--example", "hammond1974_failed", "--omega",
                        f"{lo!r}:{hi!r}:6", "--json"])
    assert om["units"]["frequency"].startswith("a~") and rpm["units"]["frequency"] == "rad/s"
    (b_rpm,), (b_om,) = rpm["bands"], om["bands"]
    for key, rel in (("low", 1e-9), ("high", 1e-9), ("peak_speed", 1e-6)):  # the peak: to
        assert b_om[key] == pytest.approx(b_rpm[key] / 60 * 2 * np.pi / p0, rel=rel)  # 1e-7
    assert b_om["peak_growth"] == pytest.approx(b_rpm["peak_growth"], rel=1e-9)
    assert np.allclose(om["eigen"]["speeds"], np.asarray(rpm["eigen"]["speeds"]) / 60
                       * 2 * np.pi / p0, rtol=1e-12)
    multi = [_json(capsys, ["linear", "--example", "hammond1974", u, w, "--json"])["eigen"]
             for u, w in (("--rpm", "250"), ("--omega", repr(250 / 60 * 2 * np.pi / p0)))]
    assert np.allclose(multi[1]["frequency"], np.asarray(multi[0]["frequency_rad_s"]) / p0,
                       rtol=1e-9)
    assert np.allclose(multi[1]["frequency_rad_s"], multi[0]["frequency_rad_s"], rtol=1e-9)


@pytest.mark.parametrize("extra", [["--n-blades", "3"], ["--epsilon", "0.5"],
                                   ["--damper", "linear:c=1"], ["--nu0", "0.3"]])
def test_a_paper_group_on_an_si_model_is_refused_not_turned_scaled(capsys, extra):
    """On hammond1974_x (SI, with a paper form) these turned the model into the paper's
    scaled one: --rpm was then refused as if the shipped example were scaled, and a
    '3-bladed' Hammond kept the 4-blade epsilon = n S^2 / (2 I M) (wrong physics). The
    dampings (--nb) stay allowed and keep SI units."""
    argv = ["linear", "--example", "hammond1974_x", "--rpm", "150:250:3"]
    assert main(argv + extra) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "a model in SI units" in err and extra[0] in err
    assert main(argv + ["--nb", "0.1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["model"]["units"] == "SI"


def test_text_states_the_bands_refined_peak(capsys):
    """The text's "largest growth rate" is the JSON bands' highest refined peak, not the
    grid's largest (hammond1974_hydraulic over its range: the text said 0.987008 at
    249.497 rpm beside the JSON's 0.987039 at 249.155). Oracle: unstable_bands' own
    refined peak (a maximum of the growth rate over speed), which no grid point exceeds."""
    g = example("hammond1974_hydraulic")
    assert main(["linear", "--example", "hammond1974_hydraulic", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert main(["linear", "--example", "hammond1974_hydraulic"]) == 0
    line = next(s for s in capsys.readouterr().out.splitlines() if s.startswith("largest"))
    rate, rpm = float(line.split()[3]), float(line.split()[-1])
    w = data["speeds_rad_s"]
    lo, hi = w[0], w[-1]
    peak = max(unstable_bands(g, lo, hi, method="multiblade", n_grid=400),
               key=lambda b: b.peak_growth)
    assert rate == pytest.approx(peak.peak_growth, rel=1e-5)
    assert rpm == pytest.approx(float(rad_s_to_rpm(peak.peak_speed)), rel=1e-5)
    assert peak.peak_growth >= max(data["growth_rate"])
