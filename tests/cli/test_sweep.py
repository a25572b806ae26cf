"""``groundres sweep`` on the command line: the output file, the summary, bad input.

Oracles: the netCDF written by the command against the in-process sweep of the
same inputs (identical); the unit typed changes numbers, never the JSON's keys or the
file (``--rpm``, ``--rad-s`` and ``--omega`` of the same speeds: the same file, the
same keys); bad input must exit with status 2 and print exactly one line on stderr
naming the option or parameter, and nothing on stdout.
"""

import io
import json
import sys

import numpy as np
import pytest
import xarray as xr

from groundres import Status
from groundres.cli import main
from groundres.io.reader import example, shipped_model_path
from groundres.studies.run import load_sweep, sweep


def test_sweep_command_writes_the_labelled_file(tmp_path, capsys):
    out = tmp_path / "r.nc"
    argv = ["sweep", "--example", "tongue1984", "--analysis", "linear", "--omega", "0.5:8:30",
            "--grid", "nb=0.02:0.2:4", "--grid", "n0=0.01,0.05", "--out", str(out), "--json"]
    assert main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["dims"] == ["nb", "n0", "speed"] and summary["shape"] == [4, 2, 30]
    assert summary["command"] == "sweep" and summary["model"]["name"] == "tongue1984"
    assert summary["counts"] == {"success": 240} and summary["method"] == "multiblade"
    ds = load_sweep(out)
    ref = sweep(example("tongue1984"), "linear", np.linspace(0.5, 8, 30),
                {"nb": np.linspace(0.02, 0.2, 4), "n0": [0.01, 0.05]}).dataset
    xr.testing.assert_identical(ds.drop_attrs(), ref.drop_attrs())
    assert main(argv) == 0                          # rerun: nothing left to do
    again = json.loads(capsys.readouterr().out)
    assert again["computed_chunks"] == 0 and again["skipped_chunks"] == summary["n_chunks"]


def test_junction_sweep_command(tmp_path, capsys):
    out = tmp_path / "j.nc"
    assert main(["sweep", "--example", "tongue1984", "--analysis", "junction", "--grid",
                 "epsilon=0.02,0.04", "--out", str(out), "--quiet", "--json"]) == 0
    ds = xr.load_dataset(out)
    assert ds["nb_critical"].dims == ("epsilon",) and (ds["status"] == "converged").all()
    assert float(ds["nb_critical"][0]) < float(ds["nb_critical"][1])   # Fig. 13 rises


def test_model_file_and_rpm(tmp_path, capsys):
    out = tmp_path / "h.nc"
    assert main(["sweep", "--model", shipped_model_path("hammond1974_x"), "--analysis", "linear",
                 "--rpm", "100:300:5", "--out", str(out), "--quiet"]) == 0
    ds = xr.load_dataset(out)
    np.testing.assert_allclose(ds["rpm"].values, np.linspace(100, 300, 5), rtol=1e-12)
    assert "5 points" in capsys.readouterr().out


def test_the_unit_typed_changes_neither_the_file_nor_the_keys(tmp_path, capsys):
    """--rad-s R, --rpm R 30/pi and --omega R/p0 are the same speeds (the oracle: the unit
    conversions by hand): the same file (speeds in rad/s), the same JSON keys."""
    path = shipped_model_path("hammond1974_x")
    p0 = example("hammond1974_x").reference_frequency
    rpm = ":".join(repr(w * 30 / np.pi) for w in (20.0, 30.0))
    omega = ":".join(repr(w / p0) for w in (20.0, 30.0))
    files, keys = {}, {}
    for unit, text in (("--rad-s", "20:30"), ("--rpm", rpm), ("--omega", omega)):
        files[unit] = tmp_path / f"{unit[2:]}.nc"
        assert main(["sweep", "--model", path, "--analysis", "linear", unit, text + ":3",
                     "--out", str(files[unit]), "--quiet", "--json"]) == 0
        data = json.loads(capsys.readouterr().out)
        keys[unit] = sorted(data)
        np.testing.assert_allclose(data["speeds_rad_s"], np.linspace(20, 30, 3), rtol=1e-12)
    assert keys["--rad-s"] == keys["--rpm"] == keys["--omega"]
    da, db, dc = (xr.load_dataset(files[u]) for u in ("--rad-s", "--rpm", "--omega"))
    np.testing.assert_allclose(da["rpm"].values, np.linspace(20, 30, 3) * 30 / np.pi,
                               rtol=1e-12)
    for other in (db, dc):
        np.testing.assert_allclose(other["speed"].values, da["speed"].values, rtol=1e-12)
        np.testing.assert_allclose(other["growth_rate"].values, da["growth_rate"].values,
                                   rtol=1e-9)


@pytest.mark.parametrize("extra,fragment", [
    (["--analysis", "eigen"], "analysis must be one of"),
    (["--analysis", "lco", "--grid", "nb"], "--grid must be NAME=lo:hi:count"),
    (["--analysis", "lco", "--grid", "nb=0.1:0.05:3"], "--grid nb range must have lo < hi"),
    (["--analysis", "lco", "--grid", "nb=a,b"], "--grid nb must be a real number"),
    (["--analysis", "lco", "--grid", "zeta=1"], "grid parameter must be one of"),
    (["--analysis", "lco", "--grid", "nb=-1"], "nb must be in [0, inf), got -1"),
    (["--analysis", "lco", "--omega", "8:0.5"], "omega range must have lo < hi"),
    (["--analysis", "lco", "--rpm", "100:200"], "--rpm needs a model in SI units"),
    (["--analysis", "lco", "--rad-s", "10:20"], "--rad-s needs a model in SI units"),
    (["--analysis", "lco", "--grid", "n_blades=3.5"], "grid n_blades must be integers"),
    (["--analysis", "lco", "--grid", "lag_damper=1"], "grid parameter must be one of"),
    (["--analysis", "lco", "--rpm", "100", "--omega", "1"], "give one of --omega, --rpm"),
    (["--analysis", "lco", "--chunk-size", "0"], "--chunk-size must be an integer >= 1"),
    (["--analysis", "lco", "--workers", "x"], "--workers must be an integer in [1, 256]"),
    (["--analysis", "lco", "--scheduler", "nohost"], "scheduler must be an address like"),
    (["--analysis", "junction", "--omega", "1:2:3"], "does not depend on the rotor speed"),
    # the junction solves for nb: a grid over it stored the same nb_critical twice
    (["--analysis", "junction", "--grid", "nb=0.02,0.04"],
     "--analysis junction solves for nb (the blade damping at the junction)"),
])
def test_bad_input_exit_2_one_line(tmp_path, capsys, extra, fragment):
    argv = ["sweep", "--example", "tongue1984", "--out", str(tmp_path / "x.nc"), "--quiet"]
    assert main(argv + extra) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0], captured.err


def test_another_sweep_on_the_same_out_names_the_option(tmp_path, capsys):
    """A different sweep on an existing --out is refused naming --overwrite, the option
    that overrides it (it said "or overwrite", the Python API's word). Oracle: the
    message."""
    argv = ["sweep", "--example", "tongue1984", "--analysis", "linear", "--omega",
            "1:2:3", "--out", str(tmp_path / "s.nc"), "--quiet"]
    assert main(argv) == 0
    capsys.readouterr()
    assert main(argv + ["--grid", "nb=0.02,0.04"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "holds a different sweep" in err, err
    assert "(--overwrite, overwrite=True)" in err, err


def test_missing_model_source_is_a_usage_error(capsys):
    assert main(["sweep", "--analysis", "lco", "--out", "x.nc"]) == 2
    assert "one of the arguments --example --model is required" in capsys.readouterr().err


def test_progress_bar_on_a_terminal_only_and_cleared(tmp_path, capsys, monkeypatch):
    argv = ["sweep", "--example", "tongue1984", "--analysis", "linear", "--omega",
            "0.5:8:20", "--json"]
    assert main(argv + ["--out", str(tmp_path / "p.nc")]) == 0
    captured = capsys.readouterr()
    json.loads(captured.out)                       # stdout: the JSON summary only
    assert captured.err == ""                      # not a terminal: no bar

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    term = Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    assert main(argv + ["--out", str(tmp_path / "q.nc")]) == 0
    json.loads(capsys.readouterr().out)
    text = term.getvalue()
    assert "linear sweep" in text and "/20" in text
    assert "\n" not in text.strip("\n")           # one line, redrawn in place ...
    assert text.rstrip("\n").endswith("\r")        # ... and cleared at the end


def test_points_that_did_not_succeed_exit_3_and_are_stored(tmp_path, capsys):
    # nu0 = 1.2: a stiff in-plane rotor has no branch junction (branch_junction says so)
    out = tmp_path / "j.nc"
    code = main(["sweep", "--example", "tongue1984", "--analysis", "junction", "--grid",
                 "nu0=0.25,1.2", "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3 and len(err) == 1 and "1 points without success (1 not_found" in err[0]
    ds = xr.load_dataset(out)
    assert ds["status"].values.tolist() == ["converged", "not_found"]
    assert load_sweep(out)["status"].values.tolist() == [Status.CONVERGED, Status.NOT_FOUND]


def test_paper_only_analysis_of_a_general_model_is_refused_before_it_starts(tmp_path, capsys):
    out = tmp_path / "g.nc"
    code = main(["sweep", "--example", "hammond1974_hydraulic", "--analysis", "junction",
                 "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "paper's form" in err[0]
    assert not out.exists() and not (tmp_path / "g.nc.parts").exists()
    # the linear analysis takes it (its header once failed on the missing paper form)
    assert main(["sweep", "--example", "hammond1974_hydraulic", "--analysis", "linear",
                 "--rpm", "200:300:3", "--out", str(out), "--quiet"]) == 0
    assert xr.load_dataset(out)["growth_rate"].shape == (3,)
