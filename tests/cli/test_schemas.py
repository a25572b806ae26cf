"""One JSON schema per command, whatever unit the user types.

Oracles: the schema files under docs/schemas (JSON Schema 2020-12, written from the
documentation of each command, not from its output), validated against real output;
and the output itself at ``--omega`` and at ``--rpm`` for the same SI model, whose key
paths must be identical (the unit typed changes numbers and the ``units`` block, never
the keys or the method).
"""

import json
import pathlib

import jsonschema
import pytest
from referencing import Registry, Resource

from groundres.cli import main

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


#: command -> (arguments, the same speeds as omega~ and as rpm) on hammond1974_x, whose
#: p0 = 12.1477 rad/s (omega~ 1.5 = 174.00 rpm)
CASES = {
    "linear": (["linear", "--example", "hammond1974_x"], "1.0:2.0:5", "116.0:232.0:5"),
    "lco": (["lco", "--example", "hammond1974_x", "--nb", "0.02", "--n0", "0.01"],
            "2.5:4:3", "290:464:3"),
    "design": (["design", "--example", "hammond1974_x", "--only", "lag,margin"],
               "1.0:2.0:5", "116.0:232.0:5"),
}


@pytest.mark.parametrize("command", sorted(CASES))
def test_same_keys_at_omega_and_rpm_and_both_valid(capsys, command):
    argv, omega, rpm = CASES[command]
    a = _run(capsys, argv + ["--omega", omega])
    b = _run(capsys, argv + ["--rpm", rpm])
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
])
def test_scaled_and_general_models_are_valid(capsys, argv):
    _validate(argv[0], _run(capsys, argv))
