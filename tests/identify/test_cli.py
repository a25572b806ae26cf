"""``groundres identify`` and ``groundres simulate --save`` at the command line.

Oracles: the JSON Schema of the output (docs/schemas/identify.json, validated with
jsonschema, or a structural check of the keys issue 18 names when jsonschema is
absent); the eigenvalues of the model the record was made from (the whole loop
simulate --save -> identify); the exit status and the one-line message naming the file
and the column for bad data (exit 2).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from groundres.cli import main
from groundres.identify.records import write_record

from .conftest import SPEED, linear_example, linear_record, nearest, true_poles

SCHEMA = Path(__file__).resolve().parents[2] / "docs" / "schemas" / "identify.json"
RL = -0.32953 + 18.53924j


def _validate(out: dict) -> None:
    try:
        import jsonschema
    except ImportError:                                 # pragma: no cover
        jsonschema = None
    if jsonschema is not None:
        jsonschema.validate(out, json.loads(SCHEMA.read_text()))
    for m in out["modes"]:
        for key in ("frequency_rad_s", "frequency_hz", "damping_ratio", "decay_rate_per_s"):
            assert isinstance(m[key], float) and len(m[f"{key}_ci95"]) == 2
        assert m["method"]


def _run(capsys, *argv):
    code = main(list(argv))
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def test_identify_json_follows_the_schema_and_finds_the_mode(tmp_path, capsys):
    rec = linear_record(linear_example(), SPEED, seed=21)
    path = write_record(rec, tmp_path / "r.csv")
    code, out, err = _run(capsys, "identify", "--data", path, "--bootstrap", "30", "--json")
    assert code == 0, err
    data = json.loads(out)
    _validate(data)
    m = min(data["modes"], key=lambda m: abs(m["frequency_rad_s"] - RL.imag))
    zeta = -RL.real / abs(RL)
    assert abs(m["damping_ratio"] - zeta) / zeta < 0.05
    assert m["damping_ratio_ci95"][0] < m["damping_ratio"] < m["damping_ratio_ci95"][1]
    assert abs(m["frequency_hz"] * 2 * np.pi - m["frequency_rad_s"]) < 1e-9
    assert data["records"][0]["frame"] == "fixed+multiblade"
    # its units block says what its numbers are in (SI: the README's units block of every
    # command; the record's rotor speed is in rad/s whatever option is typed)
    assert data["units"]["frequency"] == "rad/s" and data["units"]["model"] == "SI"
    assert data["elapsed_s"] > 0


def test_simulate_save_then_identify_with_model_and_fit(tmp_path, capsys):
    """The whole loop: a record written by simulate --save (time integration, noise),
    identified and fitted against the model file it came from."""
    from groundres import load_model, save_model

    model = save_model(linear_example(), tmp_path / "h.toml")
    rec = tmp_path / "sim.nc"
    code, _, err = _run(capsys, "simulate", "--model", str(model), "--rpm", "250", "--time",
                        "12", "--init", "x=0.05,y=0.03,lag1=2", "--save", str(rec),
                        "--noise", "20", "--json")
    assert code == 0, err
    out_model = tmp_path / "fitted.toml"
    code, out, err = _run(capsys, "identify", "--data", str(rec), "--model", str(model),
                          "--fit", "lag_damper_N_m_s_per_rad", "--out", str(out_model),
                          "--bootstrap", "0", "--json")
    assert code == 0, err
    data = json.loads(out)
    _validate(data)
    fitted = data["fitted"]["lag_damper_N_m_s_per_rad"]
    assert abs(fitted["value"] - 4067.5) / 4067.5 < 0.05
    assert load_model(out_model).parameters.lag_damper == pytest.approx(fitted["value"])
    truth = nearest(true_poles(linear_example(), SPEED), RL)
    m = min(data["modes"], key=lambda m: abs(m["frequency_rad_s"] - truth.imag))
    assert m["label"] == "regressive lag"
    assert abs(m["frequency_rad_s"] - truth.imag) / truth.imag < 0.005


def test_simulate_save_writes_one_sample_rate(tmp_path, capsys):
    """A rig samples at one rate, and so does ``simulate --save``: a run that hits its time
    cap ends its last integration off the output grid (before, the record's last step was
    0.69 of the others and identify warned that it resampled the record by spline).
    Oracle: the steps of the CSV (printed to 10 digits) and identify's reading of it."""
    import csv

    rec = tmp_path / "cap.csv"
    code, _, err = _run(capsys, "simulate", "--example", "hammond1974_hydraulic", "--rpm",
                        "200", "--time", "7.3", "--time-max", "7.3", "--save", str(rec))
    assert code in (0, 3), err
    rows = [r for r in csv.reader(line for line in rec.read_text().splitlines()
                                  if not line.startswith("#"))]
    t = np.array([float(r[0]) for r in rows[1:]])
    steps = np.diff(t)
    assert np.max(np.abs(steps - np.median(steps))) < 1e-6 * np.median(steps)
    assert t[-1] <= 7.3 + 1e-9
    from groundres.identify.records import read_record

    assert not any("uneven" in w for w in read_record(rec).warnings)


def test_bad_data_exits_2_with_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,x\n0,1\n0.01,2\n")
    code, out, err = _run(capsys, "identify", "--data", str(bad))
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "bad.csv" in err and "'x'" in err and "no unit" in err


def test_records_joined_by_a_comma_are_told_apart_by_spaces(tmp_path, capsys):
    for name in ("a.csv", "b.csv"):
        (tmp_path / name).write_text("time_s,x_m\n0,1\n0.01,2\n")
    joined = f"{tmp_path / 'a.csv'},{tmp_path / 'b.csv'}"
    code, out, err = _run(capsys, "identify", "--data", joined)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "record file not found" in err and "separated by spaces, not commas" in err
    code, _, err = _run(capsys, "identify", "--data", f"{tmp_path / 'a.csv'},nope.csv")
    assert code == 2 and "not found" in err and "commas" not in err


def test_a_record_given_twice_is_refused(tmp_path, capsys, monkeypatch):
    """The same file twice (or by two paths) was identified twice, its modes listed twice
    and, with --fit, weighed twice, after a minute of computing; the command line refuses a
    repeated item of a list (groundres.validation.check_distinct) before computing."""
    rec = tmp_path / "r.csv"
    rec.write_text("time_s,x_m\n0,1\n0.01,2\n")
    monkeypatch.chdir(tmp_path)
    for data in (["r.csv", "r.csv"], ["r.csv", str(rec)]):
        code, out, err = _run(capsys, "identify", "--data", *data)
        assert code == 2 and out == "" and err.count("\n") == 1, err
        assert "--data names a record twice" in err and "r.csv" in err, err


def test_lag_angles_without_azimuth_need_the_speed(tmp_path, capsys):
    rec = linear_record(linear_example(), SPEED, seed=3,
                        channels=("lag1", "lag2", "lag3", "lag4"))
    from dataclasses import replace

    path = write_record(replace(rec, azimuth=None, rpm=None), tmp_path / "lags.csv")
    code, _, err = _run(capsys, "identify", "--data", path, "--bootstrap", "0")
    assert code == 2 and "lags.csv" in err and "--rpm" in err
    code, out, err = _run(capsys, "identify", "--data", path, "--rpm", "250", "--bootstrap",
                          "0", "--json")
    assert code == 0, err
    m = min(json.loads(out)["modes"], key=lambda m: abs(m["frequency_rad_s"] - RL.imag))
    assert abs(m["frequency_rad_s"] - RL.imag) / RL.imag < 0.005
    # the text gives the record's speed in the unit typed (it said 248.28 rpm for --rad-s
    # 26): 26 rad/s is the typed number itself, 250 rpm in rpm
    for option, value, shown in (("--rad-s", "26", "at 26 rad/s:"),
                                 ("--rpm", "250", "at 250 rpm:")):
        code, out, err = _run(capsys, "identify", "--data", path, option, value,
                              "--bootstrap", "0", "--max-order", "12")
        assert code == 0 and shown in out.splitlines()[0], (out, err)


@pytest.mark.parametrize("speed, words", [
    (["--rpm", "990000"], "--rpm must be in (0, 954929], got 990000"),
    (["--rad-s", "2e5"], "--rad-s must be in (0, 100000], got 200000"),
    (["--omega", "1e5", "--example", "hammond1974"], "--omega must be in (0, 8231.99]"),
])
def test_a_speed_beyond_the_limit_names_the_option_in_its_unit(capsys, speed, words):
    """The package's speed limit (validation.MAX_SPEED = 1e5 rad/s, MAX_RPM 954929 rpm)
    refused at the option, in the unit typed: --rpm 990000 passed the option's own
    (0, 1e6] and failed later as "speed must be in (0, 100000], got 103673" (no option,
    rad/s). Oracle: MAX_SPEED converted (hammond1974's p0 12.148 rad/s for omega~), and
    the limit shown is itself taken (the run goes on to the missing file)."""
    code, out, err = _run(capsys, "identify", "--data", "nope.csv", *speed)
    assert code == 2 and out == "" and err.count("\n") == 1 and words in err, err
    for limit in (["--rpm", "954929"], ["--rad-s", "1e5"]):
        code, _, err = _run(capsys, "identify", "--data", "nope.csv", *limit)
        assert code == 2 and "record file not found" in err, err


def test_a_model_mode_above_nyquist_is_warned(tmp_path, capsys):
    rec = linear_record(linear_example(), SPEED, seed=4, rate=10.0, duration=20.0,
                        channels=("x", "y"))
    path = write_record(rec, tmp_path / "slow.csv")
    code, out, err = _run(capsys, "identify", "--data", path, "--example", "hammond1974",
                          "--bootstrap", "0", "--json")
    data = json.loads(out)
    assert any("above the Nyquist frequency" in w and "slow.csv" in w
               for w in data["warnings"]), data["warnings"]


def test_a_model_path_that_is_not_a_model_file_is_named_as_such(tmp_path):
    """``identify --model`` reads its model as every other command does: a device or a
    non-TOML file is refused as a model file (it was looked up as an example name, and
    the message listed the examples)."""
    import subprocess
    import sys

    rec = tmp_path / "r.csv"
    rec.write_text("time_s,x_m\n" + "".join(f"{0.01 * i},{0.001 * (i % 5)}\n"
                                            for i in range(200)))
    for model, words in (("/dev/zero", "not a model file"), (str(rec), "not valid TOML")):
        r = subprocess.run([sys.executable, "-m", "groundres", "identify", "--data", str(rec),
                            "--model", model, "--json"], capture_output=True, text=True)
        assert r.returncode == 2 and words in r.stderr and "Traceback" not in r.stderr


def test_identify_with_a_nonlinear_model_sets_damping_against_amplitude(tmp_path, capsys):
    """A record of Hammond's helicopter with its quadratic gear damper (and a weak linear
    one, 5000 N s/m) at 150 rpm, released from x = 0.1 m, identified with that model: the
    JSON carries the moving-block damping along the record against the amplitude of x, and
    a warning that the motion is nonlinear. Oracle: the describing function of the
    quadratic law (Tongue 1984, Eq. 24) put into the linear model at each amplitude, which
    the time simulation behind the record knows nothing of; within 0.02 in damping ratio
    above 5 mm, as in tests/identify/test_amplitude.py. The model with the linear gear
    alone (no nonlinear element) adds neither."""
    from groundres import save_model
    from groundres.identify.model_link import model_with
    from groundres.identify.records import simulated_record

    nonlinear = model_with("hammond1974", {"gear_damping_N_s_per_m": 5000.0})
    rec = simulated_record(nonlinear, 150.0 * np.pi / 30.0, init="x=0.1", duration=20.0,
                           sample_rate=100.0, noise_snr_db=30.0, seed=2)
    data_path = write_record(rec, tmp_path / "nl.csv")
    model = save_model(nonlinear, tmp_path / "nl.toml")
    plot = tmp_path / "nl.png"
    code, out, err = _run(capsys, "identify", "--data", data_path, "--model", str(model),
                          "--bootstrap", "0", "--plot", str(plot), "--json")
    assert code == 0, err
    data = json.loads(out)
    _validate(data)
    assert data["method"] == "era+least_squares" and plot.stat().st_size > 0
    (amp,) = data["records"][0]["amplitude_damping"]
    assert amp["coordinate"] == "x"
    a = np.array(amp["amplitude"])
    measured = np.array(amp["damping_ratio"])
    predicted = np.array(amp["predicted_damping_ratio"])
    big = a > 5e-3
    assert big.sum() >= 3
    assert np.all(np.abs(measured[big] - predicted[big]) < 0.02)
    assert predicted.max() > 5 * max(predicted.min(), 1e-4)   # the damping falls with amplitude
    assert any("depend on its amplitude" in w and "x mode" in w for w in data["warnings"])
    linear = save_model(model_with("hammond1974", {"hydraulic_coefficient_N_s2_per_m2": 0.0}),
                        tmp_path / "lin.toml")
    code, out, err = _run(capsys, "identify", "--data", data_path, "--model", str(linear),
                          "--bootstrap", "0", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert "amplitude_damping" not in data["records"][0]
    assert not any("depend on its amplitude" in w for w in data["warnings"])
