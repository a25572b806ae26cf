"""``groundres simulate`` command.

Oracles: the JSON printed equals the library result for the same inputs
(``groundres.timedomain.simulate.simulate``, compared exactly); equivalent linearisation
(``groundres lco``, a frequency-domain method) for the steady amplitudes of
hammond1974_hydraulic (2 %, frequency 0.5 %); one schema whatever unit is typed (the keys of
``--omega`` and ``--rpm`` on an SI model are identical, and so are the numbers but the
speed's); bad input gives exit status 2, one line on stderr and nothing on stdout (the CLI
contract); ``--plot`` writes a PNG file (checked by its signature bytes).
"""

import json
import math

import pytest

from groundres.cli import main
from groundres.model.ground import GroundModel
from groundres.model.paper_form import PaperForm
from groundres.timedomain.simulate import simulate

BASE = ["simulate", "--epsilon", "0.2", "--nu0", "0.3", "--n0", "0.02", "--nb", "0.04"]


def _run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_json_matches_library(capsys):
    code, out, err = _run(capsys, BASE + ["--omega", "2", "--tau", "400", "--init",
                                          "lco:upper", "--json"])
    assert code == 0, err
    data = json.loads(out)
    assert list(data)[:4] == ["command", "model", "method", "units"]
    assert {"amplitude", "frequency", "harmonics", "status", "tau", "omega"} <= set(data)
    model = GroundModel.from_paper(PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04))
    ref = simulate(model, 2.0, init="lco:upper", t_end=400.0, rtol=1e-9, atol=1e-9 * 1e-3)
    assert data["status"] == ref.status.code == "periodic"
    assert data["method"] == ref.method == "multiblade"
    assert data["amplitude"] == ref.amplitude
    assert data["harmonics"] == ref.harmonics.tolist()
    assert data["tau"] == data["time"] == ref.t[-1]


def test_blades_plot_and_si_keys(capsys, tmp_path):
    png = tmp_path / "sim.png"
    code, out, err = _run(capsys, ["simulate", "--example", "hammond1974_x", "--omega", "1.0",
                                   "--tau", "60", "--equations", "blades2", "--init", "x0=0.05",
                                   "--plot", str(png), "--json"])
    assert code in (0, 3), err
    data = json.loads(out)
    assert data["kinematics"] == "second_order" and data["method"] == "blades"
    assert "amplitude_x_m" in data and data["init"] == {"x": 0.05}
    # --tau is p0 t for any model: 60 tau of this helicopter in seconds
    p0 = data["omega"] and data["rad_s"] / data["omega"]
    assert data["time_s"] >= 60.0 / p0 - 1e-9
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_general_model_and_equivalent_linearisation(capsys):
    assert main(["simulate", "--example", "hammond1974_hydraulic", "--rpm", "260",
                 "--json"]) == 0
    sim = json.loads(capsys.readouterr().out)
    for key in ("amplitude_x_m", "amplitude_y_m", "hub_amplitude_x_m", "hub_amplitude_y_m",
                "lag_amplitude_deg", "lag_amplitudes_deg", "frequency_rad_s", "frequency_hz",
                "growth_rate_per_s", "time_s", "rpm", "rad_s", "modulation", "harmonics",
                "method", "elapsed_s", "status"):
        assert key in sim, key
    assert sim["method"] == "multiblade" and sim["status"] == "periodic"
    assert main(["lco", "--example", "hammond1974_hydraulic", "--rpm", "260", "--json"]) == 0
    lco = json.loads(capsys.readouterr().out)
    (row,) = lco["solutions"]
    assert row["stable"] is True
    assert row["amplitude_x_m"] == pytest.approx(sim["amplitude_x_m"], rel=0.02)
    assert row["frequency_rad_s"] == pytest.approx(sim["frequency_rad_s"], rel=0.005)
    assert math.isclose(sim["rpm"], 260.0)


def test_one_schema_for_omega_and_rpm(capsys):
    _, a, _ = _run(capsys, ["simulate", "--example", "hammond1974_x", "--rpm", "180",
                            "--json"])
    a = json.loads(a)
    _, b, _ = _run(capsys, ["simulate", "--example", "hammond1974_x", "--omega",
                            repr(a["omega"]), "--json"])
    b = json.loads(b)
    assert list(a) == list(b)
    assert a["status"] == b["status"] == "decayed" and a["amplitude_x_m"] == 0.0
    assert b["rpm"] == pytest.approx(180.0, rel=1e-12)
    assert a["units"]["speed"] == "rpm" and b["units"]["speed"] == "omega~"
    # a rate is per the units block's time (s for an SI model, whatever speed unit is
    # typed; linear's growth rates likewise): it was per tau under --omega
    assert a["units"]["time"] == b["units"]["time"] == "s"
    assert b["frequency"] is None and b["growth_rate"] == pytest.approx(
        a["growth_rate"], rel=1e-6) and b["growth_rate"] == b["growth_rate_per_s"]


@pytest.mark.parametrize("extra, word", [
    (["--omega", "2", "--init", "lco:sideways"], "init"),
    (["--omega", "1:3"], "omega"),
    (["--omega", "2", "--tau", "-5"], "tau"),
    (["--omega", "2", "--equations", "blades"], "kappa"),
    (["--omega", "2", "--equations", "coleman"], "equations"),
    (["--omega", "abc"], "omega"),
    (["--omega", "2", "--harmonics", "x"], "harmonics"),
    (["--omega", "2", "--time", "100", "--tau", "100"], "not both"),
    (["--rpm", "260"], "SI units"),
])
def test_bad_input_exit_2_one_line(capsys, extra, word):
    code, out, err = _run(capsys, BASE + extra)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and word in err


@pytest.mark.parametrize("argv, needle", [
    (["--init", "z=1"], "unknown coordinate 'z'"),
    (["--init", "x=1e300"], "init x"),
    (["--rpm", "100:200"], "one value"),
])
def test_bad_input_general_model(argv, needle, capsys):
    code, out, err = _run(capsys, ["simulate", "--example", "hammond1974_hydraulic", "--rpm",
                                   "260", *argv] if argv[0] != "--rpm" else
                          ["simulate", "--example", "hammond1974_hydraulic", *argv])
    assert code == 2 and out == ""
    assert needle in err and err.count("\n") == 1


def test_time_cap_alone_shortens_the_run(capsys):
    """``--time-max T`` alone caps the run at T (the least time defaults to 300 periods of
    the slowest fuselage mode, 155 s on hammond1974; before, a cap below that was refused
    with the internal name ``t_max``). Oracle: the library call with ``t_end = t_max = T``
    gives the same answer, and the run ends within the final measuring window (a quarter
    of the time run, at least ``n_window`` periods) after the cap, far below 155 s."""
    code, out, err = _run(capsys, ["simulate", "--example", "hammond1974_hydraulic", "--rpm",
                                   "260", "--time-max", "20", "--json"])
    assert code in (0, 3), err
    data = json.loads(out)
    assert 20.0 <= data["time"] <= 1.25 * 20.0 + 10 * 2 * math.pi / 18.0
    from groundres import example

    from groundres.model.units import rpm_to_rad_s

    ref = simulate(example("hammond1974_hydraulic"), float(rpm_to_rad_s(260.0)), t_end=20.0,
                   t_max=20.0, rtol=1e-9, atol=1e-9 * 1e-3)
    assert data["amplitude"] == ref.amplitude and data["status"] == ref.status.code


def test_the_text_states_the_frequency_in_its_unit(capsys):
    """The text said "frequency 19.2246 (19.2246 rad/s)" under --rpm and gave no unit at
    all under --omega; it states the unit of the JSON's frequency (its units block), and
    rad/s beside a~ for an SI model. Oracle: the JSON of the same run."""
    import json

    for unit, value, label in (("--rpm", "260", "rad/s"), ("--omega", "2.2", "a~")):
        argv = ["simulate", "--example", "hammond1974_hydraulic", unit, value]
        assert main(argv + ["--json"]) == 0
        data = json.loads(capsys.readouterr().out)
        assert main(argv) == 0
        line = next(t for t in capsys.readouterr().out.splitlines()
                    if t.startswith("frequency"))
        assert data["units"]["frequency"].startswith(label)
        assert line.split()[1:3] == [f"{data['frequency']:.6g}", label]
        assert ("rad/s)" in line) == (label == "a~")
