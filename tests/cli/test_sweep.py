"""``groundres sweep`` on the command line: the output file, the summary, bad input.

Oracles: the netCDF written by the command against the in-process sweep of the
same inputs (identical); bad input must exit with status 2 and print exactly
one line on stderr naming the option or parameter, and nothing on stdout.
"""

import json

import numpy as np
import pytest
import xarray as xr

from groundres import get_example
from groundres.cli import main
from groundres.studies import sweep


def test_sweep_command_writes_the_labelled_file(tmp_path, capsys):
    out = tmp_path / "r.nc"
    argv = ["sweep", "--example", "tongue1984", "--analysis", "linear", "--omega", "0.5:8:30",
            "--grid", "nb=0.02:0.2:4", "--grid", "n0=0.01,0.05", "--out", str(out), "--json"]
    assert main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["dims"] == ["nb", "n0", "omega"] and summary["shape"] == [4, 2, 30]
    ds = xr.load_dataset(out)
    ref = sweep(get_example("tongue1984"), "linear", np.linspace(0.5, 8, 30),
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
    assert ds["nb_critical"].dims == ("epsilon",) and (ds["status"] == 0).all()
    assert float(ds["nb_critical"][0]) < float(ds["nb_critical"][1])   # Fig. 13 rises


def test_model_file_and_rpm(tmp_path, capsys):
    from groundres.io import shipped_model_path
    out = tmp_path / "h.nc"
    assert main(["sweep", "--model", shipped_model_path("hammond1974_x"), "--analysis", "linear",
                 "--rpm", "100:300:5", "--out", str(out), "--quiet"]) == 0
    ds = xr.load_dataset(out)
    np.testing.assert_allclose(ds["rpm"].values, np.linspace(100, 300, 5), rtol=1e-12)
    assert "5 points" in capsys.readouterr().out


def test_rad_s_is_the_same_axis_as_rpm(tmp_path, capsys):
    """--rad-s R equals --rpm R 30/pi (the oracle: the unit conversion by hand)."""
    from groundres.io import shipped_model_path
    path = shipped_model_path("hammond1974_x")
    a, b = tmp_path / "a.nc", tmp_path / "b.nc"
    assert main(["sweep", "--model", path, "--analysis", "linear", "--rad-s", "20:30:3",
                 "--out", str(a), "--quiet"]) == 0
    rpm = ":".join(repr(w * 30 / np.pi) for w in (20.0, 30.0))
    assert main(["sweep", "--model", path, "--analysis", "linear", "--rpm", rpm + ":3",
                 "--out", str(b), "--quiet"]) == 0
    da, db = xr.load_dataset(a), xr.load_dataset(b)
    np.testing.assert_allclose(da["rpm"].values, np.linspace(20, 30, 3) * 30 / np.pi,
                               rtol=1e-12)
    np.testing.assert_allclose(da["omega"].values, db["omega"].values, rtol=1e-12)


@pytest.mark.parametrize("extra,fragment", [
    (["--analysis", "eigen"], "analysis must be one of"),
    (["--analysis", "lco", "--grid", "nb"], "--grid must be NAME=lo:hi:count"),
    (["--analysis", "lco", "--grid", "nb=0.1:0.05:3"], "--grid nb range must have lo < hi"),
    (["--analysis", "lco", "--grid", "nb=a,b"], "--grid nb must be a real number"),
    (["--analysis", "lco", "--grid", "zeta=1"], "grid parameter must be one of"),
    (["--analysis", "lco", "--grid", "nb=-1"], "nb must be in [0, inf), got -1"),
    (["--analysis", "lco", "--omega", "8:0.5"], "omega range must have lo < hi"),
    (["--analysis", "lco", "--rpm", "100:200"], "--rpm needs a dimensional model"),
    (["--analysis", "lco", "--rad-s", "10:20"], "--rad-s needs a dimensional model"),
    (["--analysis", "lco", "--rpm", "100", "--omega", "1"], "give one of --omega, --rpm"),
    (["--analysis", "lco", "--chunk-size", "0"], "--chunk-size must be an integer >= 1"),
    (["--analysis", "lco", "--workers", "x"], "--workers must be an integer >= 1"),
    (["--analysis", "lco", "--scheduler", "nohost"], "scheduler must be an address like"),
    (["--analysis", "junction", "--omega", "1:2:3"], "does not depend on the rotor speed"),
])
def test_bad_input_exit_2_one_line(tmp_path, capsys, extra, fragment):
    argv = ["sweep", "--example", "tongue1984", "--out", str(tmp_path / "x.nc"), "--quiet"]
    assert main(argv + extra) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0], captured.err


def test_missing_model_source_is_a_usage_error(capsys):
    assert main(["sweep", "--analysis", "lco", "--out", "x.nc"]) == 2
    assert "one of the arguments --example --model is required" in capsys.readouterr().err


def test_progress_bar_goes_to_stderr_only(tmp_path, capsys):
    out = tmp_path / "p.nc"
    assert main(["sweep", "--example", "tongue1984", "--analysis", "linear", "--omega",
                 "0.5:8:20", "--out", str(out), "--json"]) == 0
    captured = capsys.readouterr()
    json.loads(captured.out)                       # stdout: the JSON summary only
    assert "linear sweep" in captured.err and "20/20" in captured.err


def test_points_that_did_not_succeed_exit_3_and_are_stored(tmp_path, capsys):
    # nu0 = 1.2: a stiff in-plane rotor has no branch junction (branch_junction says so)
    out = tmp_path / "j.nc"
    code = main(["sweep", "--example", "tongue1984", "--analysis", "junction", "--grid",
                 "nu0=0.25,1.2", "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3 and len(err) == 1 and "1 did not succeed" in err[0]
    ds = xr.load_dataset(out)
    assert ds["status"].values.tolist() == [0, 2]


def test_paper_only_analysis_of_a_general_model_is_refused_before_it_starts(tmp_path, capsys):
    out = tmp_path / "g.nc"
    code = main(["sweep", "--example", "hammond1974_hydraulic", "--analysis", "lco", "--rpm",
                 "200:300:3", "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "paper's form" in err[0]
    assert not out.exists() and not (tmp_path / "g.nc.parts").exists()
    # the linear analysis takes it (its header once failed on the missing paper form)
    assert main(["sweep", "--example", "hammond1974_hydraulic", "--analysis", "linear",
                 "--rpm", "200:300:3", "--out", str(out), "--quiet"]) == 0
    assert xr.load_dataset(out)["growth_rate"].shape == (3,)
