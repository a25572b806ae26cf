"""``groundres lco``: JSON output, dimensional units, plot, bad input.

Oracles: every printed solution zeroes f1, f2 (the characteristic equation
after Eq. 27) to 1e-10 relative; the dimensional fields against the
nomenclature of Tongue (1984) evaluated by hand from Hammond's (1974) data
(``x = x~ / gamma``, ``gamma = c_h / M``, ``Omega = omega~ sqrt(K0 / M)``);
bad input gives exit status 2, one line on stderr and nothing on stdout.
"""

import json
import math

import pytest

from groundres import PaperForm
from groundres.cli import main
from groundres import example
from groundres.nonlinear.residual import lco_residual, residual_scale
from .conftest import overriding

ARGS = ["lco", "--epsilon", "0.2", "--nu0", "0.3", "--n0", "0.02", "--nb", "0.04"]


def _run(capsys, argv):
    status = main(argv)
    out, err = capsys.readouterr()
    return status, out, err


def test_notes_state_the_speed_in_the_unit_typed(capsys):
    """The library's notes give the speed in the model's unit (rad/s); the text printed
    them under a table in rpm ("note: at 18.8496 rad/s: ..." after --rpm 180). Oracle:
    180 rpm = 18.8496 rad/s: the same run at --rad-s gives the same messages at that speed
    in rad/s; the JSON's messages are in the unit typed too, as its speeds."""
    argv = ["lco", "--example", "hammond1974_x", "--rpm", "180", "--nb", "0.001"]
    assert main(argv + ["--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert main(["lco", "--example", "hammond1974_x", "--rad-s", repr(6 * math.pi),
                 "--nb", "0.001", "--json"]) == 0
    own = json.loads(capsys.readouterr().out)["messages"]
    assert own and all(m.startswith("at 18.8496 rad/s: ") for m in own), own
    assert [m.replace("at 180 rpm: ", "at 18.8496 rad/s: ", 1) for m in data["messages"]] \
        == own
    assert main(argv) == 0
    notes = [t for t in capsys.readouterr().out.splitlines() if t.startswith("note:")]
    assert notes and all(t.startswith("note: at 180 rpm: ") for t in notes), notes


def test_single_speed_json(capsys):
    status, out, err = _run(capsys, ARGS + ["--omega", "3.0", "--json"])
    assert status == 0 and err == ""
    data = json.loads(out)
    model = PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04)
    sols = data["solutions"]
    assert len(sols) >= 1 and data["counts"] == [len(sols)]
    assert data["model"]["paper"]["epsilon"] == 0.2
    for s in sols:
        assert set(s) >= {"omega", "frequency", "amplitude", "stable"}
        assert isinstance(s["stable"], bool) and s["omega"] == 3.0
        f = math.hypot(*lco_residual(model, 3.0, s["amplitude"], s["frequency"]))
        assert f <= 1e-10 * residual_scale(model, 3.0, s["amplitude"], s["frequency"])
    assert [s["amplitude"] for s in sols] == sorted(s["amplitude"] for s in sols)


def test_range_and_counts(capsys):
    status, out, _ = _run(capsys, ARGS + ["--omega", "0.5:6:23", "--json"])
    data = json.loads(out)
    assert status == 0 and len(data["speeds"]) == 23
    assert sum(data["counts"]) == len(data["solutions"]) > 10


def test_dimensional_units_for_a_helicopter_example(capsys):
    status, out, _ = _run(capsys, ["lco", "--example", "hammond1974_x", "--nb", "0.02",
                                   "--omega", "5.0", "--json"])
    data = json.loads(out)
    assert status == 0 and data["solutions"]
    total_mass = 8026.6 + 4 * 94.9
    gamma = example("hammond1974_x").parameters.hydraulic_coefficient / total_mass
    p0 = math.sqrt(1_240_481.8 / total_mass)
    for s in data["solutions"]:
        assert s["amplitude_x_m"] == pytest.approx(s["amplitude_scaled"] / gamma, rel=1e-12)
        assert s["amplitude"] == s["amplitude_x_m"]
        assert s["rpm"] == pytest.approx(5.0 * p0 * 60 / (2 * math.pi), rel=1e-12)
        assert s["frequency_hz"] == pytest.approx(s["frequency"] * p0 / (2 * math.pi), rel=1e-12)


def test_plot_and_text_output(capsys, tmp_path):
    path = tmp_path / "lco.png"
    status, out, _ = _run(capsys, ARGS + ["--omega", "0.5:5:40", "--plot", str(path)])
    assert status == 0 and "limit cycle(s)" in out and "stable" in out
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # every speed has a row, one without a cycle too (the JSON's counts say which)
    status, out, _ = _run(capsys, ARGS + ["--omega", "0.2:8:9", "--json"])
    counts = json.loads(out)["counts"]
    status, out, _ = _run(capsys, ARGS + ["--omega", "0.2:8:9"])
    rows = out.splitlines()[2:]
    assert len(rows) == sum(max(c, 1) for c in counts)
    assert sum("no limit cycle" in r for r in rows) == counts.count(0) > 0


def _drawn(monkeypatch, capsys, argv):
    """The figure ``lco --plot`` would save: its shaded spans and legend labels."""
    import groundres.cli.lco as lco_cli

    saved = []
    monkeypatch.setattr(lco_cli, "save_figure", lambda fig, path: saved.append(fig))
    status, _, _ = _run(capsys, argv + ["--plot", "unused.png"])
    assert status == 0 and len(saved) == 1
    fig = saved[0]
    spans = {(round(p.get_x(), 9), round(p.get_x() + p.get_width(), 9))
             for ax in fig.axes for p in ax.patches}
    labels = [t.get_text() for leg in fig.legends for t in leg.get_texts()]
    return spans, labels


def test_plot_shades_the_linear_bands(monkeypatch, capsys):
    # oracle: the shaded spans are the bands `groundres linear` prints for the same model
    # and range; the legend's "linearly unstable" key appears only with a shaded span
    status, out, _ = _run(capsys, ["linear"] + ARGS[1:] + ["--omega", "0.5:5", "--json"])
    bands = {(round(b["low"], 9), round(b["high"], 9)) for b in json.loads(out)["bands"]}
    assert status == 0 and len(bands) == 1
    spans, labels = _drawn(monkeypatch, capsys, ARGS + ["--omega", "0.5:5:12"])
    assert spans == bands and "rest linearly unstable" in labels
    spans, labels = _drawn(monkeypatch, capsys, ARGS + ["--omega", "3.0"])
    assert spans == set() and "rest linearly unstable" not in labels


@pytest.mark.parametrize("extra,fragment", [
    (["--epsilon", "1.2", "--omega", "2"], "epsilon must be in (0, 1), got 1.2"),
    (["--nb", "-1", "--omega", "2"], "nb must be in [0, inf), got -1"),
    (["--omega", "2:1"], "lo < hi"),
    (["--omega", "abc"], "omega must be a real number"),
    (["--omega", "0"], "omega must be in (0, inf)"),
    (["--omega", "2", "--plot", "/no/such/folder/x.png"], "--plot folder must exist"),
    (["--omega", "2", "--damper", "coulomb:f=-1"], "f must be in (0, inf)"),
])
def test_bad_input_exit_2_one_line(capsys, extra, fragment):
    status, out, err = _run(capsys, overriding(ARGS, extra))
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and fragment in err


def test_missing_model_option(capsys):
    status, out, err = _run(capsys, ["lco", "--nu0", "0.3", "--omega", "2"])
    assert status == 2 and out == "" and "--epsilon is required" in err


def test_other_damper_law_and_lag_angle(capsys):
    """--damper reaches the general inversion; --kappa adds the blade lag angle."""
    status, out, _ = _run(capsys, ARGS + ["--damper", "reliefvalve:c1=3,v_relief=0.3,c2=0.4",
                                          "--kappa", "0.5", "--omega", "1.2:3:7", "--json"])
    data = json.loads(out)
    assert status == 0 and data["model"]["paper"]["damper"]["law"] == "reliefvalve"
    from groundres.model.dampers import ReliefValve

    model = PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04, kappa=0.5,
                       damper=ReliefValve(3.0, 0.3, 0.4))
    assert data["solutions"]
    for s in data["solutions"]:
        w, x, a = s["omega"], s["amplitude"], s["frequency"]
        assert math.hypot(*lco_residual(model, w, x, a)) <= 1e-10 * residual_scale(model, w, x, a)
        assert s["lag_amplitude_deg"] > 0


def test_relief_valve_with_equal_slopes_is_the_linear_law(capsys):
    """c1 = c2: F = c1 v at every velocity, a linear damper, whose cycles are not isolated.
    It exited 0 with "no limit cycle". Oracle: the linear law's own verdict on the same
    model and speed (exit 3, not_isolated, the same messages), and a relief valve whose
    slopes differ still answering (exit 0)."""
    base = ["lco", "--example", "tongue1984", "--omega", "1.5", "--json", "--damper"]
    runs = {}
    for law in ("linear:c=0.1", "reliefvalve:c1=0.1,v_relief=1,c2=0.1",
                "reliefvalve:c1=0.1,v_relief=1,c2=0.05"):
        status, out, _ = _run(capsys, base + [law])
        runs[law] = status, json.loads(out)
    lin, equal, unequal = runs.values()
    assert lin[0] == equal[0] == 3 and unequal[0] == 0
    assert lin[1]["status"] == equal[1]["status"] == "not_isolated"
    assert equal[1]["messages"] == lin[1]["messages"] and unequal[1]["status"] != "not_isolated"


def test_a_roll_amplitude_is_printed_in_degrees_as_its_json_key(tmp_path, capsys):
    """A fuselage with roll: the text printed "x 0.032, y 0.15, roll 0.127" under the
    heading "amplitude (m)", the roll in radians (its JSON key is amplitude_roll_deg; a
    new-user review with a model file of their own). Each amplitude now carries its unit.
    Oracle: the JSON of the same run."""
    import json

    from groundres.cli import main

    path = tmp_path / "roll.toml"
    path.write_text("""[groundres]
kind = "helicopter"
name = "roll5"
[helicopter]
n_blades = 5
blade_mass_kg = 110.0
first_moment_kg_m = 400.0
lag_inertia_kg_m2 = 2000.0
hinge_offset_m = 0.4
fuselage_mass_kg = 9000.0
gear_stiffness_N_per_m = 1.5e6
gear_damping_N_s_per_m = 40000.0
fuselage_mass_y_kg = 4000.0
gear_stiffness_y_N_per_m = 1.2e6
gear_damping_y_N_s_per_m = 20000.0
hub_height_m = 1.8
lag_damper_N_m_s_per_rad = 1500.0
lag_damper_quadratic_N_m_s2_per_rad2 = 2.0e4
[helicopter.roll]
inertia_kg_m2 = 9000.0
stiffness_N_m_per_rad = 3.0e6
damping_N_m_s_per_rad = 2.0e4
[speeds]
rpm = [100.0, 350.0]
""")
    argv = ["lco", "--model", str(path), "--rpm", "220"]
    assert main(argv + ["--json"]) == 0
    cycle = json.loads(capsys.readouterr().out)["solutions"][0]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert f"roll {cycle['amplitude_roll_deg']:.6g} deg" in text
    assert f"x {cycle['amplitude_x_m']:.6g} m" in text and "amplitude (m)" not in text
