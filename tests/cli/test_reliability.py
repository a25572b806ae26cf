"""``groundres reliability`` end to end: the limit-cycle risk, the convergence table, the
netCDF variables and their units, the kept chunk folder, bad options.

Oracles (none computed by the code under test):

* **the limit-cycle risk against the describing function**: the paper's model
  (tongue1984) at omega~ 4 has a threshold and a stable describing-function cycle for nb
  below a fold nb_f and none above (rest is linearly stable throughout). A disturbance
  above every cycle (x~ 10) with a bound below them (x~ 0.1) therefore ends on a cycle
  above the bound exactly when nb < nb_f. ``nb_f`` is found here by bisection on the
  existence of :func:`groundres.nonlinear.polynomial.polynomial_cycles` (the closed-form
  polynomial route, independent of the equivalent linearisation the command uses with
  ``--cycle-method el``). The default (the polynomial, the fast path on this model)
  gives the same outcome at every sample. With nb ~ U(lo, hi): P = (nb_f - lo) / (hi -
  lo); each sample's outcome must be the describing function's at its nb, and, the first
  coordinate of 4 scrambled Sobol' points holding one point per quarter, the count of
  events is floor or ceil of 4 P (an error bound, not a tolerance).
* **resumption**: interrupted after 2 of 4 chunks (Ctrl-C, exit 130, no .nc), the
  same command computes only the 2 others.
* **units**: every numeric variable of the .nc carries ``units`` and ``long_name``
  (the text variables a ``long_name``), and the speed is in rad/s (rpm * pi / 30).
"""

import dataclasses
import json
import math

import numpy as np
import pytest
import xarray as xr

from groundres.cli import main
from groundres.io.reader import load_model, shipped_model_path
from groundres.nonlinear import equivalent
from groundres.nonlinear.polynomial import polynomial_cycles

NB_LO, NB_HI, OMEGA = 0.043, 0.053, 4.0


def _tongue_file(tmp_path, extra=""):
    text = open(shipped_model_path("tongue1984")).read()
    path = tmp_path / "t.toml"
    path.write_text(text + "\n[uncertainty]\nseed = 0\n[uncertainty.parameters]\n"
                           f'nb = {{distribution = "uniform", low = {NB_LO}, high = {NB_HI}}}\n'
                    + extra)
    return str(path)


def _df_fold(model):
    """nb where the describing-function cycles at OMEGA disappear (bisection)."""
    lo, hi = 0.040, 0.050
    assert polynomial_cycles(dataclasses.replace(model, nb=lo), OMEGA).cycles
    assert not polynomial_cycles(dataclasses.replace(model, nb=hi), OMEGA).cycles
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if polynomial_cycles(dataclasses.replace(model, nb=mid), OMEGA).cycles \
            else (lo, mid)
    return 0.5 * (lo + hi)


def test_limit_cycle_risk_resumes_and_matches_the_describing_function(tmp_path, capsys,
                                                                       monkeypatch):
    path, out = _tongue_file(tmp_path), tmp_path / "lc.nc"
    argv = ["reliability", "--model", path, "--samples", "4", "--omega", str(OMEGA),
            "--disturbance", "10", "--bound", "0.1", "--sobol", "0", "--chunk-size", "1",
            "--cycle-method", "el", "--out", str(out), "--json"]
    real, calls = equivalent.equivalent_cycles, []

    def interrupted(*args, **kwargs):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(equivalent, "equivalent_cycles", interrupted)
    assert main(argv) == 130
    assert capsys.readouterr().err.strip() == "groundres: interrupted"
    assert not out.exists() and len(list((tmp_path / "lc.nc.parts").glob("chunk_*"))) == 2
    monkeypatch.setattr(equivalent, "equivalent_cycles", real)
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["computed_chunks"], data["skipped_chunks"]) == (2, 2)

    fold = _df_fold(load_model(path).paper)
    exact = (fold - NB_LO) / (NB_HI - NB_LO)
    assert 0.3 < exact < 0.7                       # the oracle is not trivially 0 or 1
    with xr.open_dataset(out) as ds:
        nb = ds["input_nb"].values
        assert np.abs(nb - fold).min() > 2e-4      # no sample is where DF and EL may differ
        np.testing.assert_array_equal(ds["limit_cycle_exceeds"].values[:, 0], nb < fold)
        p = float(ds["probability_limit_cycle"].values[0])
        assert ds["limit_cycle_disturbance"].attrs["units"] == "1"
        assert ds["convergence_limit_cycle"].shape == (3, 1)      # sizes 1, 2, 4
    lc = data["limit_cycle"]
    assert lc["probability"] == [p] and lc["method"] == "el"
    assert lc["convergence"]["sizes"] == [1, 2, 4] and lc["convergence"]["estimates"][-1] == [p]
    assert math.floor(4 * exact) <= 4 * p <= math.ceil(4 * exact)
    assert lc["confidence_interval"]["lower"][0] <= exact <= lc["confidence_interval"]["upper"][0]
    fast = argv[:argv.index("--cycle-method")] + ["--json"]
    assert main(fast) == 0
    quick = json.loads(capsys.readouterr().out)["limit_cycle"]
    assert quick["method"] == "polynomial" and quick["probability"] == [p]


UNCERTAIN = """
[uncertainty]
seed = 2
[uncertainty.parameters]
lag_damper_N_m_s_per_rad = {distribution = "lognormal", mean = 3000.0, std = 1200.0}
[uncertainty.lag_damper_failure]
probability = 0.01
"""


def _hammond_file(tmp_path, linear=False):
    """Hammond's helicopter with an uncertain lag damper; ``linear``: no hydraulic gear
    damper (then the model has no nonlinear element)."""
    text = open(shipped_model_path("hammond1974")).read()
    old = "hydraulic_coefficient_N_s2_per_m2 = 1.0e5"
    assert old in text
    path = tmp_path / "h.toml"
    path.write_text(text.replace(old, old.replace("1.0e5", "0.0") if linear else old)
                    + UNCERTAIN)
    return str(path)


def test_text_output_nc_units_and_the_kept_chunk_folder(tmp_path, capsys):
    path, out = _hammond_file(tmp_path), tmp_path / "h.nc"
    argv = ["reliability", "--model", path, "--samples", "64", "--rpm", "200:300:3",
            "--sobol", "16", "--out", str(out)]
    assert main(argv) == 0
    text = capsys.readouterr().out.splitlines()
    head = text.index(next(t for t in text if t.startswith("convergence with the sample")))
    rows = [t.split() for t in text[head + 2:head + 5]]
    assert [r[0] for r in rows] == ["16", "32", "64"]
    with xr.open_dataset(out) as ds:
        for name, var in ds.variables.items():
            assert "long_name" in var.attrs, name
            assert var.dtype.kind in "OUS" or "units" in var.attrs, name
        assert ds["speed"].attrs["units"] == "rad/s" and ds["rpm"].attrs["units"] == "rpm"
        np.testing.assert_allclose(ds["speed"].values, ds["rpm"].values * math.pi / 30)
        assert ds["growth_rate"].attrs["units"] == "1/s"
        assert ds["input_lag_damper_N_m_s_per_rad"].attrs["units"] == "N m s rad-1"
        assert ds["input_lag_damper_failed_1"].attrs["units"] == "1"
        conv = ds["convergence_unstable"]
        assert conv.dims == ("size", "speed") and conv.attrs["units"] == "1"
        k = int(np.argmax(ds["probability_unstable"].values))
        # the table's last row is the whole run's estimate at that speed
        assert float(rows[-1][4]) == pytest.approx(float(ds["probability_unstable"][k]),
                                                   rel=1e-3)
        np.testing.assert_array_equal(conv.values[-1], ds["probability_unstable"].values)
    # the help says the folder stays and a rerun computes nothing: both hold
    assert (tmp_path / "h.nc.parts").is_dir()
    assert main(argv + ["--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["computed_chunks"], data["skipped_chunks"]) == (0, 1)


@pytest.mark.parametrize("extra, words", [
    (["--sobol", "1"], ["--sobol", "0", ">= 16", "got 1"]),
    # a base count of 2 or 3 gave first-order indices of 1.95-2.25 with narrow intervals
    (["--sobol", "3"], ["--sobol", ">= 16", "mean nothing", "got 3"]),
    (["--sobol", "-4"], ["--sobol", "got -4"]),
    (["--sobol", "x"], ["--sobol", "got 'x'"]),
    (["--disturbance", "0.01"], ["--disturbance", "--bound"]),
    (["--coordinate", "y"], ["--coordinate", "--disturbance"]),
    # the limit-cycle method applies to the --disturbance question only: it was ignored
    (["--cycle-method", "hb"], ["--cycle-method needs --disturbance and --bound",
                                "'hb' alone"]),
    (["--disturbance", "0.01", "--bound", "0.05", "--coordinate", "roll"],
     ["--coordinate", "['x', 'y']", "'roll'"]),
    (["--disturbance", "-1", "--bound", "0.05"], ["--disturbance", "> 0", "m", "-1"]),
    (["--disturbance", "0.01", "--bound", "0.05"], ["nonlinear elements", "linear"]),
])
def test_bad_options_exit_2_with_one_line(tmp_path, capsys, extra, words):
    path = _hammond_file(tmp_path, linear=True)
    assert main(["reliability", "--model", path, "--samples", "4", *extra]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "Traceback" not in err
    for word in words:
        assert word in err


def test_another_run_on_the_same_out_names_the_study_and_the_option(tmp_path, capsys):
    """A different run on a reliability --out is refused as "a different reliability
    study" (it said "sweep") with the option that overrides it, --overwrite (it said
    "or overwrite", the Python API's word). Oracle: the message."""
    path, out = _hammond_file(tmp_path, linear=True), tmp_path / "r.nc"
    argv = ["reliability", "--model", path, "--samples", "4", "--rpm", "200:300:3",
            "--sobol", "0", "--out", str(out)]
    assert main(argv) == 0
    capsys.readouterr()
    assert main(argv + ["--seed", "7"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "holds a different reliability study" in err, err
    assert "(--overwrite, overwrite=True)" in err, err
    assert main(argv + ["--seed", "7", "--overwrite"]) == 0


def test_roll_amplitudes_are_given_in_degrees_and_stored_in_radians(tmp_path, capsys):
    """Oracle: pi / 180 (math.radians) and the unit attribute of the stored amplitudes."""
    text = open(shipped_model_path("hammond1974")).read().replace("[speeds]", (
        "hub_height_m = 1.8\n\n[helicopter.roll]\ninertia_kg_m2 = 9000.0\n"
        "stiffness_N_m_per_rad = 3.0e6\ndamping_N_m_s_per_rad = 2.0e4\n\n[speeds]"))
    path, out = tmp_path / "roll.toml", tmp_path / "roll.nc"
    path.write_text(text + UNCERTAIN)
    assert main(["reliability", "--model", str(path), "--samples", "1", "--rpm", "200",
                 "--disturbance", "0.5", "--bound", "1", "--coordinate", "roll",
                 "--sobol", "0", "--out", str(out), "--json"]) == 0
    lc = json.loads(capsys.readouterr().out)["limit_cycle"]
    assert (lc["unit"], lc["disturbance_deg"], lc["bound_deg"]) == ("rad", 0.5, 1.0)
    assert lc["disturbance"] == pytest.approx(0.5 * math.pi / 180, rel=1e-15)
    with xr.open_dataset(out) as ds:
        assert ds["limit_cycle_bound"].attrs["units"] == "rad"
        assert float(ds["limit_cycle_bound"]) == pytest.approx(math.pi / 180, rel=1e-15)
