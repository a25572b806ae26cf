"""One JSON schema per command, whatever unit the user types.

Oracles: the schema files under docs/schemas (JSON Schema 2020-12, written from the
documentation of each command, not from its output), validated against real output;
and the output itself at ``--omega`` and at ``--rpm`` for the same SI model, whose key
paths must be identical (the unit typed changes numbers and the ``units`` block, never
the keys or the method). Commands that write files (sweep, reliability, report, figures)
write them under pytest's tmp_path. Where the output contradicts the documentation the
schema follows the documentation.
"""

import json
import pathlib

import jsonschema
import pytest
from referencing import Registry, Resource

from groundres.cli import main
from groundres.io.reader import shipped_model_path

SCHEMAS = pathlib.Path(__file__).parents[2] / "docs" / "schemas"


def _registry():
    resources = []
    for path in SCHEMAS.glob("*.json"):
        data = json.loads(path.read_text())
        resources.append((data["$id"], Resource.from_contents(data)))
    return Registry().with_resources(resources)


def _run(capsys, argv):
    assert main(argv + ["--json"]) in (0, 3), argv
    return json.loads(capsys.readouterr().out)


def _validate(command, data):
    schema = json.loads((SCHEMAS / f"{command}.json").read_text())
    jsonschema.Draft202012Validator(schema, registry=_registry()).validate(data)


def _paths(obj, prefix=""):
    """Every key path of a JSON value (lists by their first element)."""
    if isinstance(obj, dict):
        out = set()
        for k, v in obj.items():
            out |= {f"{prefix}{k}"} | _paths(v, f"{prefix}{k}.")
        return out
    if isinstance(obj, list) and obj:
        return _paths(obj[0], f"{prefix}[].")
    return set()


#: [uncertainty] tables for the reliability cases: two parameters and a failure
#: probability on Hammond's x-only helicopter (some samples unstable, some with a failed
#: damper: Floquet), the blade damping around the fold on the paper's model
UNCERTAIN = {
    "heli": ("hammond1974_x", """
[uncertainty]
seed = 0
[uncertainty.parameters]
lag_damper_N_m_s_per_rad = {distribution = "uniform", low = 3000.0, high = 5000.0}
gear_stiffness_N_per_m = {distribution = "uniform", low = 1.1e6, high = 1.3e6}
[uncertainty.lag_damper_failure]
probability = 0.1
"""),
    "paper": ("tongue1984", """
[uncertainty]
seed = 0
[uncertainty.parameters]
nb = {distribution = "uniform", low = 0.043, high = 0.053}
"""),
}


def _files(folder) -> dict:
    """The names an argv may use: {tmp} (an output folder), {heli} and {paper} (model
    files with an [uncertainty] table), {profile} (a speed profile tau,omega)."""
    folder.mkdir(parents=True, exist_ok=True)
    names = {"tmp": str(folder)}
    for key, (example, table) in UNCERTAIN.items():
        path = folder / f"{key}.toml"
        path.write_text(pathlib.Path(shipped_model_path(example)).read_text() + table)
        names[key] = str(path)
    profile = folder / "profile.csv"
    profile.write_text("tau,omega\n0,1.75\n5,1.8\n")
    names["profile"] = str(profile)
    return names


def _argv(argv, folder):
    names = _files(folder)
    return [a.format(**names) for a in argv]


#: command -> (arguments, the same speeds as omega~ and as rpm) on hammond1974_x, whose
#: p0 = 12.1477 rad/s (omega~ 1.5 = 174.00 rpm; hammond1974_hydraulic has the same p0);
#: a speed given as a list is the options themselves (spinup's ramp)
CASES = {
    "linear": (["linear", "--example", "hammond1974_x"], "1.0:2.0:5", "116.0:232.0:5"),
    "lco": (["lco", "--example", "hammond1974_x", "--nb", "0.02", "--n0", "0.01"],
            "2.5:4:3", "290:464:3"),
    "design": (["design", "--example", "hammond1974_x", "--only", "lag,margin"],
               "1.0:2.0:5", "116.0:232.0:5"),
    "simulate": (["simulate", "--example", "hammond1974_hydraulic"], "2.0", "232.0"),
    "orbit": (["orbit", "--example", "hammond1974_x", "--nb", "0.02", "--n0", "0.01"],
              "1.5", "174.0"),
    "spinup": (["spinup", "--example", "hammond1974_x", "--nb", "0.02", "--n0", "0.02"],
               ["--omega-from", "1.7241", "--omega-to", "1.8103", "--rate", "0.0071"],
               ["--rpm-from", "200", "--rpm-to", "210", "--rate", "10"]),
    "sweep": (["sweep", "--example", "hammond1974_x", "--analysis", "linear", "--grid",
               "lag_damper=3000,4000", "--quiet", "--out", "{tmp}/sweep.nc"],
              "1.0:2.0:5", "116.0:232.0:5"),
    "reliability": (["reliability", "--model", "{heli}", "--samples", "16", "--sobol", "16",
                     "--out", "{tmp}/reliability.nc"], "1.0:3.0:5", "116.0:348.0:5"),
}


def _speed(unit, value):
    return list(value) if isinstance(value, list) else [f"--{unit}", value]


@pytest.mark.parametrize("command", sorted(CASES))
def test_same_keys_at_omega_and_rpm_and_both_valid(capsys, tmp_path, command):
    argv, omega, rpm = CASES[command]
    a = _run(capsys, _argv(argv, tmp_path / "omega") + _speed("omega", omega))
    b = _run(capsys, _argv(argv, tmp_path / "rpm") + _speed("rpm", rpm))
    _validate(command, a)
    _validate(command, b)
    assert a["units"]["speed"] == "omega~" and b["units"]["speed"] == "rpm"
    assert a.get("method") == b.get("method")
    assert _paths(a) == _paths(b)


@pytest.mark.parametrize("argv", [
    ["linear", "--example", "tongue1984", "--omega", "0.5:3:20"],
    ["lco", "--example", "tongue1984", "--omega", "1.5:5:4"],
    ["lco", "--example", "hammond1974_hydraulic", "--rpm", "260"],
    ["critical", "--example", "tongue1984"],
    ["design", "--example", "tongue1984", "--only", "lag,margin"],
    # not settled (exit 3, the JSON all the same), started on a limit cycle
    ["simulate", "--example", "tongue1984", "--omega", "1.8", "--init", "lco:upper",
     "--tau", "10"],
    # a failed damper: the individual-blade equations
    ["simulate", "--example", "hammond1974_failed", "--rpm", "260", "--time", "2"],
    ["orbit", "--example", "tongue1984", "--omega", "1.5:3.5:3"],
    # no periodic orbit: harmonic balance's torus (method hb, null period and seed)
    ["orbit", "--example", "hammond1974_failed", "--rpm", "260"],
    # ends on a limit cycle: final_cycle
    ["spinup", "--example", "tongue1984", "--omega-from", "1.75", "--omega-to", "1.8",
     "--rate", "0.01", "--init", "lco:upper"],
    ["spinup", "--example", "tongue1984", "--init", "lco:upper", "--profile", "{profile}"],
    # a passage study: passage and rate_bound (no rate meets the bound: exit 3)
    ["spinup", "--example", "tongue1984", "--omega-from", "1.75", "--omega-to", "1.8",
     "--init", "x0=0.01", "--rates", "0.01,0.1", "--peak-bound", "0.1"],
    ["spinup", "--example", "hammond1974_x", "--nb", "0.02", "--n0", "0.02", "--rpm-from",
     "200", "--rpm-to", "210", "--rates", "10,20"],
    ["sweep", "--example", "tongue1984", "--analysis", "lco", "--omega", "1:4:4", "--grid",
     "nb=0.02,0.04", "--quiet", "--out", "{tmp}/lco.nc"],
    # no speed dimension: no speeds keys; the method recorded (docs/studies.md)
    ["sweep", "--example", "tongue1984", "--analysis", "junction", "--grid",
     "nu0=0.3,0.35", "--quiet", "--out", "{tmp}/junction.nc"],
    # the limit-cycle question: limit_cycle; no Sobol' indices: sobol null
    ["reliability", "--model", "{paper}", "--samples", "4", "--sobol", "0", "--omega", "3:4:2",
     "--disturbance", "10", "--bound", "0.1"],
    ["report", "--example", "hammond1974_x", "--rpm", "150:350:50", "--quick",
     "--no-figures", "--out", "{tmp}/report.html"],
    ["figures", "--only", "coleman,fig5", "--dpi", "30", "--out", "{tmp}/figures"],
])
def test_scaled_and_general_models_are_valid(capsys, tmp_path, argv):
    _validate(argv[0], _run(capsys, _argv(argv, tmp_path)))


@pytest.mark.parametrize("argv", [
    ["linear", "--example", "hammond1974", "--rpm", "200:300:5"],
    ["simulate", "--example", "hammond1974_x", "--rpm", "180"],
    ["critical", "--example", "hammond1974_x"],
])
def test_a_key_no_schema_describes_is_refused(capsys, argv):
    """Every command's top level is closed (unevaluatedProperties false): a key the
    documentation does not describe, such as a misspelled or a renamed one, fails the
    schema, so that the real-output tests catch drift (they validated any extra key)."""
    data = _run(capsys, argv)
    _validate(argv[0], data)
    data["amplitude_x_mm"] = 1.0
    with pytest.raises(jsonschema.ValidationError, match="amplitude_x_mm"):
        _validate(argv[0], data)
