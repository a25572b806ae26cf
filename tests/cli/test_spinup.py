"""``groundres spinup`` command: input checking and the passage-study options.

Oracles: bad input gives exit status 2, one line on stderr naming the parameter (or
the file and its line) and the allowed form, nothing on stdout, no traceback (the
CLI contract of every command); the passage-study JSON equals the library's
``passage_study`` / ``rate_for_peak`` for the same inputs.
"""

import math

import pytest

from groundres import example
from groundres.cli import main

TONGUE = ["spinup", "--example", "tongue1984", "--omega-from", "0.8", "--omega-to", "2.0"]


def _run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def _refused(capsys, argv, *words):
    code, out, err = _run(capsys, argv)
    assert code == 2 and out == "", (code, out, err)
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, (w, err)
    return err


@pytest.mark.parametrize("rate", ["-1e-3", "-5", "-1E+2", "-.5e1"])
def test_negative_rate_is_a_range_error_not_a_parse_error(capsys, rate):
    # argparse took "-1e-3" for an option: "argument --rate: expected one argument"
    err = _refused(capsys, TONGUE + ["--rate", rate], "--rate", "(0, 1e+06]")
    assert "expected one argument" not in err


@pytest.mark.parametrize("text, line, words", [
    ("time_s,rpm\n0,100,5\n10,300,7\n", 2, ("two columns", "got 3")),
    ("time_s,rpm\n0,100\n10\n", 3, ("two columns", "got 1")),
    ("time_s,rpm\n\n# c\n0,100\n10,abc\n", 5, ("two numbers",)),
    ("time_s,rpm\n0,100\n10,300\n5,200\n", 4, ("time_s",)),
])
def test_bad_profile_names_file_line_and_form(capsys, tmp_path, text, line, words):
    csv = tmp_path / "p.csv"
    csv.write_text(text)
    err = _refused(capsys, ["spinup", "--example", "hammond1974_x", "--profile", str(csv)],
                   str(csv), f"line {line}", *words)
    if "columns" in words[0]:
        assert "time_s,rpm" in err


def test_a_byte_order_mark_does_not_cost_the_first_row(tmp_path):
    """A profile saved by a spreadsheet starts with a UTF-8 byte-order mark: its first row
    is a row, not a header to skip (it was dropped: "needs at least 2 rows, got 1")."""
    from groundres.cli.spinup import read_profile

    csv = tmp_path / "p.csv"
    csv.write_bytes("\ufeff0,200\n10,300\n".encode("utf-8"))
    times, speeds = read_profile(str(csv), example("tongue1984"))
    assert list(times) == [0.0, 10.0] and list(speeds) == [200.0, 300.0]


def test_rates_and_peak_bound_equal_the_library(capsys):
    import json

    from groundres.io.reader import example
    from groundres.timedomain.passage import passage_study, rate_for_peak

    code, out, err = _run(capsys, TONGUE + ["--init", "x0=0.01", "--rates", "1e-2,3e-2,0.1",
                                            "--peak-bound", "0.1", "--json"])
    assert code == 0, err
    d = json.loads(out)
    model = example("tongue1984")
    opts = dict(init="x0=0.01", rtol=1e-8, atol=1e-8 * 1e-3)       # as the CLI
    ref = passage_study(model, 0.8, 2.0, [1e-2, 3e-2, 0.1], **opts)
    assert d["passage"]["peak_amplitude"] == ref.peak_amplitude.tolist()
    assert d["passage"]["final_state"] == list(ref.final_state)
    rb = rate_for_peak(model, 0.8, 2.0, 0.1, rate_range=(1e-2, 0.1), **opts)
    assert d["rate_bound"]["rate"] == rb.rate and rb.safe == d["rate_bound"]["safe"]


def test_rates_of_a_dimensional_model_are_rpm_per_s(capsys):
    import json

    code, out, err = _run(capsys, ["spinup", "--example", "hammond1974_hydraulic",
                                   "--rpm-from", "200", "--rpm-to", "300", "--init",
                                   "x=0.001,y=0.001", "--rates", "50,500", "--json"])
    assert code == 0, err
    ps = json.loads(out)["passage"]
    assert ps["rates"] == pytest.approx([50.0, 500.0])
    assert ps["rates_rad_s2"] == pytest.approx([50.0 * math.pi / 30, 500.0 * math.pi / 30])
    assert all(200.0 <= w <= 300.0 for w in ps["peak_at"])


@pytest.mark.parametrize("extra, words", [
    (["--rates", "1e-2", "--rate", "1e-2"], ("--rate",)),
    (["--rates", "1e-2,abc"], ("--rates", "'abc'")),
    (["--rates", "1e-2,-1"], ("--rates", "(0, 1e+06]")),
    (["--peak-bound", "-1"], ("--peak-bound",)),
    (["--peak-bound", "0.1", "--rates", "1e-2"], ("--peak-bound", "LOW,HIGH")),
    # a rate given twice (also as another spelling of the number) computed the same ramp
    # twice, where sweep --grid, design --only and identify --fit refuse a repeat
    (["--rates", "1e-3,0.001"], ("--rates gives a rate twice: '1e-3,0.001'",)),
])
def test_bad_study_input(capsys, extra, words):
    _refused(capsys, TONGUE + extra, *words)


def test_a_profile_is_read_in_the_units_its_header_names(tmp_path, capsys):
    """A header's units are read, never assumed: rpm on a scaled model was taken for
    omega~ (a spin-up at omega~ 150), and tau,omega on an SI model for seconds and rpm.
    Oracle: W = p0 omega~ and t = tau / p0 (the nomenclature), rpm = 60 W / 2 pi."""
    from groundres.cli.spinup import read_profile

    model = example("hammond1974_hydraulic")
    p0 = model.reference_frequency
    files = {"tau,omega\n0,1.5\n200,2.2\n": ([0.0, 200.0 / p0], [1.5 * p0, 2.2 * p0]),
             "time_s,rad_s\n0,20\n15,30\n": ([0.0, 15.0], [20.0, 30.0]),
             "time_s,rpm\n0,150\n20,330\n": ([0.0, 20.0], [5 * math.pi, 11 * math.pi]),
             "0,150\n20,330\n": ([0.0, 20.0], [5 * math.pi, 11 * math.pi])}
    for k, (text, (t, w)) in enumerate(files.items()):
        csv = tmp_path / f"p{k}.csv"
        csv.write_text(text)
        times, speeds = read_profile(str(csv), model)
        assert times == pytest.approx(t, rel=1e-12) and speeds == pytest.approx(w, rel=1e-12)
    csv = tmp_path / "si.csv"
    csv.write_text("time_s,rpm\n0,150\n10,330\n")
    code, out, err = _run(capsys, ["spinup", "--example", "tongue1984", "--profile", str(csv)])
    assert code == 2 and out == "" and "the header must name the time (tau)" in err
    csv.write_text("time,speed\n0,150\n10,330\n")
    code, out, err = _run(capsys, ["spinup", "--example", "hammond1974", "--profile",
                                   str(csv)])
    assert code == 2 and "time_s or tau" in err and "rpm or rad_s or omega" in err


def test_the_units_block_names_the_rate_unit(capsys):
    """The JSON's rate is in rpm/s with --rpm-from and in omega~ per tau with --omega-from
    (a review: nothing said which). Oracle: the same ramp typed both ways, 5 rpm/s on
    hammond1974_hydraulic, is 5 (pi/30) / p0^2 omega~ per tau."""
    import json

    heli = ["spinup", "--example", "hammond1974_hydraulic", "--json"]
    code, out, _ = _run(capsys, heli + ["--rpm-from", "150", "--rpm-to", "330", "--rate", "5"])
    a = json.loads(out)
    p0 = example("hammond1974_hydraulic").reference_frequency
    per_tau = 5.0 * math.pi / 30.0 / p0 ** 2
    lo, hi = (r * math.pi / 30.0 / p0 for r in (150.0, 330.0))
    code, out, _ = _run(capsys, heli + ["--omega-from", repr(lo), "--omega-to", repr(hi),
                                        "--rate", repr(per_tau)])
    b = json.loads(out)
    assert a["units"]["rate"] == "rpm/s" and b["units"]["rate"] == "omega~ per tau"
    assert a["rate"] == pytest.approx(5.0) and b["rate"] == pytest.approx(per_tau)
    assert b["peak_amplitude_m"] == pytest.approx(a["peak_amplitude_m"], rel=1e-6)
