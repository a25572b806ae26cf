"""``groundres orbit``: exact periodic orbits next to the describing function.

Oracles: an independent long time simulation of Eqs. (21)-(23) (compiled
DOP853 + FFT first harmonic, groundres.simulate) must land on the stable exact
orbit the command reports (relative 1e-3); at omega~ = 3.1 the describing
function predicts two cycles that the exact equations do not have (the
simulation from the DF's stable shape decays, see tests/test_periodic.py), so
the command must report the shooting failure instead of an orbit. Bad input:
exit 2 and one line.
"""

import json

import pytest

from groundres.cli import main
from groundres import simulate


def _orbit(capsys, *argv):
    status = main(["orbit", "--example", "tongue1984", *argv, "--json"])
    out, err = capsys.readouterr()
    return status, out, err


def test_stable_orbit_is_where_the_simulation_settles(capsys):
    status, out, _ = _orbit(capsys, "--omega", "1.5")
    assert status == 0
    (row,) = json.loads(out)["cycles"]
    exact = row["exact"]
    assert exact["success"] and exact["stable"] and row["df"]["stable"] and row["labels_agree"]
    assert exact["max_multiplier"] < 1
    assert row["amplitude_error"] == pytest.approx(
        (row["df"]["amplitude"] - exact["amplitude"]) / exact["amplitude"], rel=1e-12)
    from groundres import get_example

    sim = simulate(get_example("tongue1984").model, 1.5, tau=3000.0, init="lco:upper")
    assert sim.status.code == "periodic"
    assert sim.harmonics[0] == pytest.approx(exact["amplitude"], rel=1e-3)
    assert sim.frequency == pytest.approx(exact["frequency"], rel=1e-3)
    # both measures, named for what they are, agree between the two commands' engines
    assert sim.amplitude == pytest.approx(exact["half_peak_to_peak"], rel=1e-3)
    assert exact["first_harmonic_amplitude"] == exact["amplitude"]
    assert exact["half_peak_to_peak"] != pytest.approx(exact["amplitude"], rel=1e-3)


def test_cycles_the_exact_equations_lack_are_reported_as_failures(capsys):
    status, out, _ = _orbit(capsys, "--omega", "3.1")
    assert status == 0
    rows = json.loads(out)["cycles"]
    assert len(rows) == 2                                    # the DF's stable/unstable pair
    assert all(not r["exact"]["success"] and r["exact"]["message"] for r in rows)
    assert all(r["amplitude_error"] is None for r in rows)


def test_too_many_speeds_is_bad_input(capsys):
    status, out, err = _orbit(capsys, "--omega", "1:3:60")
    assert status == 2 and out == "" and err.count("\n") == 1
    assert "1 to 50 speeds" in err
