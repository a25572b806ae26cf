"""``groundres design`` on the command line.

Oracles
-------
* the audit of issue 10 (its own sympy derivation of the individual-blade
  equations, /tmp/audit10): for hammond1974 over 50-400 rpm the least lag damping
  is 2982.59738 N m s/rad and the least gear-damping scale 0.689776959; the least
  damping ratio 0.0177308 at 26.379 rad/s (tolerance: the audit's printed digits);
* independent routes through ``groundres linear``: 0.1 % less than the least lag
  damping (``--lag-dampers``) gives an unstable band, 0.1 % more none; the same for
  the gear scale through a model file whose gear dampers are scaled (``io``);
* the failed-damper bands against ``linear`` on the shipped hammond1974_failed file
  (blade 1 failed) and on ``--lag-dampers`` at half of every damper (1e-9 rpm);
* a search that covers its range and finds no damping enough is an answer, not a failure:
  on the paper's model no lag damping up to 1000 times the model's stabilises every speed,
  which ``groundres linear --nb`` at 1000 times nb~ confirms (an unstable band holding the
  reported peak speed): exit 0, status ``none_suffices``, no least value;
* the bad-input contract (exit 2, one line naming the option).
"""

import json

import numpy as np
import pytest

from groundres.cli import main
from groundres.io.reader import shipped_model_path


def _json(capsys, argv):
    assert main(argv) == 0
    out, err = capsys.readouterr()
    assert err == "" and out.count("\n") == 1
    return json.loads(out)


def _bands(capsys, argv):
    return _json(capsys, ["linear", "--json"] + argv)["unstable_bands_rpm"]


def test_least_damping_and_margin_for_hammond1974(capsys, tmp_path):
    d = _json(capsys, ["design", "--example", "hammond1974", "--only", "lag,gear,margin",
                       "--json"])
    assert d["speed_range_rpm"] == [50.0, 400.0]
    lag = d["lag_damping"]["least_N_m_s_per_rad"]
    scale = d["gear_damping"]["least_scale"]
    assert lag == pytest.approx(2982.59738, abs=1e-5)
    assert scale == pytest.approx(0.689776959, abs=1e-9)
    margin = d["stability_margin"]
    assert margin["damping_ratio"] == pytest.approx(0.0177308, abs=1e-7)
    assert margin["rad_s"] == pytest.approx(26.379, abs=1e-3)
    assert margin["mode"] == "regressive lag"
    for factor, unstable in ((0.999, True), (1.001, False)):
        c = ",".join([repr(lag * factor)] * 4)
        assert bool(_bands(capsys, ["--example", "hammond1974", "--lag-dampers", c,
                                    "--rpm", "200:300:50"])) is unstable, factor
    text = open(shipped_model_path("hammond1974")).read()
    for factor, unstable in ((0.999, True), (1.001, False)):
        path = tmp_path / f"gear{factor}.toml"
        path.write_text(text.replace("51078.7", repr(51078.7 * scale * factor))
                        .replace("25539.3", repr(25539.3 * scale * factor)))
        assert bool(_bands(capsys, ["--model", str(path), "--rpm", "200:300:50"])) \
            is unstable, factor


def test_no_lag_damping_enough_is_an_answer(capsys):
    d = _json(capsys, ["design", "--example", "tongue1984", "--only", "lag", "--json"])
    lag = d["lag_damping"]
    assert d["status"] == "success" and d["success"]
    assert lag["status"] == "none_suffices" and lag["success"] and not lag["found"]
    assert lag["least_scaled"] is None and lag["margin"] is None and lag["nb"] is None
    bands = _json(capsys, ["linear", "--json", "--example", "tongue1984", "--nb",
                           repr(0.04 * 1000)])["unstable_bands"]
    assert any(lo <= lag["peak_speed"] <= hi for lo, hi in bands), bands
    assert main(["design", "--example", "tongue1984", "--only", "lag"]) == 0
    out, err = capsys.readouterr()
    assert err == "" and "least lag damping: none suffices (no lag damping up to 851.897 " \
        "(scaled) (1000 times the model's) stabilises" in out


def test_failed_dampers_match_linear(capsys):
    rng = ["--rpm", "300:310:5"]
    d = _json(capsys, ["design", "--example", "hammond1974", "--only", "failed", "--json"]
              + rng)["failed_dampers"]
    assert d["symmetric"] and d["fractions"] == [0.5, 0.25, 0.1, 0.0]
    one = {c["fraction"]: c["bands_rpm"] for c in d["one_blade"]}
    every = {c["fraction"]: c["bands_rpm"] for c in d["all_blades"]}
    ref = _bands(capsys, ["--example", "hammond1974_failed"] + rng)
    np.testing.assert_allclose(one[0.0], ref, rtol=0, atol=1e-9)
    assert ref[0][1] == pytest.approx(307.0755, abs=1e-4)
    half = _bands(capsys, ["--example", "hammond1974", "--lag-dampers",
                           ",".join(["2033.75"] * 4)] + rng)
    np.testing.assert_allclose(every[0.5], half, rtol=0, atol=1e-9)
    assert one[0.5] == [] and d["worst"]["blade"] == "all" and d["worst"]["fraction"] == 0.0
    assert d["worst_one_blade"]["blade"] == 1 and d["worst_one_blade"]["fraction"] == 0.0


def test_method_is_the_route_of_the_model(capsys):
    """The top-level method names the route the lag, gear and margin parts took: the
    multiblade equations for identical blades, Floquet theory for a failed damper (the
    margin's own method says the same)."""
    for example, method in (("hammond1974", "multiblade"), ("hammond1974_failed", "floquet")):
        d = _json(capsys, ["design", "--example", example, "--only", "margin", "--rpm",
                           "240:260:5", "--json"])
        assert list(d)[:4] == ["command", "model", "method", "units"]
        assert d["method"] == d["stability_margin"]["method"] == method


@pytest.mark.parametrize("extra, fragment", [
    (["--only", "lag,foo"], "--only must list parts from lag, gear, failed, margin"),
    (["--rpm", "100"], "design needs a speed range"),
    (["--rpm", "100:50"], "rpm range must have lo < hi"),
])
def test_bad_input(capsys, extra, fragment):
    assert main(["design", "--example", "hammond1974"] + extra) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and fragment in err, err


def test_none_suffices_states_the_peak_speed_in_the_unit_typed(capsys):
    """With --rpm the text said "peak growth ... at 34.5575 rad/s" (the model's unit).
    Oracle: the JSON's own peak_speed_rpm and peak_speed_rad_s of the same run (io.units'
    conversion), one line per unit typed."""
    argv = ["design", "--example", "hammond1974", "--only", "gear", "--lag-dampers",
            "0,0,0,0"]
    gear = _json(capsys, argv + ["--rpm", "200:330", "--json"])["gear_damping"]
    assert gear["status"] == "none_suffices"
    for unit, typed, key in (("rpm", "200:330", "peak_speed_rpm"),
                             ("rad/s", "20.944:34.5575", "peak_speed_rad_s")):
        assert main(argv + [f"--{unit.replace('/', '-')}", typed]) == 0
        line = next(t for t in capsys.readouterr().out.splitlines() if "none suffices" in t)
        assert line.endswith(f"at {gear[key]:.6g} {unit}))"), line
        assert ("rad/s" in line) is (unit == "rad/s"), line


def test_a_zero_lag_damper_has_no_degraded_rows(capsys):
    """Blades whose damper is zero had rows "at 50 %/25 %/10 %" (every fraction of zero is
    the model itself). Oracle: the shipped hammond1974_failed file (blade 1 failed) through
    ``groundres linear``: the rotor as it is, which any row of the zero blade would repeat;
    the other blades' rows are still there."""
    argv = ["design", "--only", "failed", "--rpm", "200:330", "--json"]
    none = _json(capsys, argv + ["--example", "hammond1974", "--lag-dampers", "0,0,0,0"])
    failed = none["failed_dampers"]
    assert failed["undamped_blades"] == [1, 2, 3, 4]
    assert failed["one_blade"] == failed["all_blades"] == [] and failed["worst"] is None
    one = _json(capsys, argv + ["--example", "hammond1974_failed"])["failed_dampers"]
    assert one["undamped_blades"] == [1] and {c["blade"] for c in one["one_blade"]} == {2, 3, 4}
    assert _bands(capsys, ["--example", "hammond1974_failed", "--rpm", "200:330"])
    assert main(argv[:-1] + ["--example", "hammond1974", "--lag-dampers", "0,0,0,0"]) == 0
    out = capsys.readouterr().out
    assert "%" not in out and "no lag damper to degrade on blade(s) 1, 2, 3, 4" in out
