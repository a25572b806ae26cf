"""``groundres orbit``: exact periodic orbits next to the limit cycles that seed them.

Oracles: an independent long time simulation (compiled DOP853, groundres simulate's
engine) must land on the stable exact orbit the command reports (relative 1e-3: first
harmonic, frequency and half peak-to-peak); at omega~ = 3.1 the describing function
predicts two cycles that the exact equations do not have (the simulation from the DF's
stable shape decays, tests/timedomain/test_compare.py), so the command must report the
shooting failures instead of orbits (exit 3: nothing converged). Bad input: exit 2 and one
line.
"""

import json

import pytest

from groundres.cli import main
from groundres.io.reader import example
from groundres.timedomain.simulate import simulate


def _orbit(capsys, *argv):
    status = main(["orbit", "--example", "tongue1984", *argv, "--json"])
    out, err = capsys.readouterr()
    return status, out, err


def test_stable_orbit_is_where_the_simulation_settles(capsys):
    status, out, _ = _orbit(capsys, "--omega", "1.5")
    assert status == 0
    data = json.loads(out)
    assert data["method"] == "paper"
    (row,) = data["solutions"]
    assert row["success"] and row["stable"] and row["seed"]["stable"]
    assert row["max_multiplier"] < 1
    assert row["approximation_error"] == pytest.approx(
        (row["seed"]["amplitude"] - row["amplitude"]) / row["amplitude"], rel=1e-12)
    sim = simulate(example("tongue1984"), 1.5, t_end=3000.0, init="lco:upper")
    assert sim.status.code == "periodic"
    assert sim.harmonics[0] == pytest.approx(row["harmonics"][0], rel=1e-3)
    assert sim.frequency == pytest.approx(row["frequency"], rel=1e-3)
    # both measures, named for what they are, agree between the two commands' engines
    assert sim.amplitude == pytest.approx(row["amplitude"], rel=1e-3)
    assert row["amplitude"] != pytest.approx(row["harmonics"][0], rel=1e-3)


def test_cycles_the_exact_equations_lack_are_reported_as_failures(capsys):
    status, out, _ = _orbit(capsys, "--omega", "3.1")
    assert status == 3
    rows = json.loads(out)["solutions"]
    assert len(rows) == 2                                    # the DF's stable/unstable pair
    assert all(not r["success"] and r["message"] for r in rows)
    assert all(r["approximation_error"] is None for r in rows)


def test_too_many_speeds_is_bad_input(capsys):
    status, out, err = _orbit(capsys, "--omega", "1:3:60")
    assert status == 2 and out == "" and err.count("\n") == 1
    assert "1 to 50 speeds" in err


def test_a_linear_damper_is_refused_as_lco_refuses_it(capsys):
    """A linear damper has no isolated limit cycle: lco says so with exit 3 and status
    not_isolated; orbit, which shoots from those cycles, said exit 0 and success. Oracle:
    lco's own verdict on the same model."""
    import json

    from groundres.cli import main

    argv = ["--example", "tongue1984", "--omega", "1.5", "--damper", "linear:c=0.1", "--json"]
    codes, data = [], []
    for cmd in ("lco", "orbit"):
        codes.append(main([cmd] + argv))
        data.append(json.loads(capsys.readouterr().out))
    assert codes == [3, 3]
    assert data[0]["status"] == data[1]["status"] == "not_isolated"
    assert data[1]["success"] is False
