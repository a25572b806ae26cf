"""Equivalent linearisation against the exact response (groundres.timedomain.elcheck).

Oracle: time simulation of the individual-blade equations (an independent
method: no harmonic assumption, no equivalent coefficients) for the
equivalent-linearisation (EL) limit cycles of hammond1974_hydraulic. Its gear
dampers see one frequency each, where EL is the describing function of each
damper; the remaining error is the neglected higher harmonics. Tolerance
policy: 2 % on the amplitudes and the frequency (measured below 1 % over
150-290 rpm: docs/nonlinear_elements.md, benchmarks/el_vs_exact_table.py).
At 340 rpm the machine is stable at rest: EL finds no cycle and the
simulation decays.
"""

import json
import math

import pytest

from groundres.model.examples import get_example
from groundres.model.units import rpm_to_rad_s
from groundres.status import Status
from groundres.timedomain.elcheck import ELComparison, ELRow, el_vs_exact

RPM = (210.0, 260.0, 340.0)


@pytest.fixture(scope="module")
def comparison() -> ELComparison:
    g = get_example("hammond1974_hydraulic").ground
    return el_vs_exact(g, rpm_to_rad_s(list(RPM)))


def test_rows_carry_the_inputs(comparison):
    assert isinstance(comparison, ELComparison)
    assert len(comparison.rows) == len(RPM)
    assert comparison.kinematics == "linear" and comparison.init is None
    for rpm, row in zip(RPM, comparison.rows):
        assert isinstance(row, ELRow)
        assert row.speed == pytest.approx(float(rpm_to_rad_s(rpm)))
        assert row.simulation.speed == pytest.approx(row.speed)
        assert set(row.errors) == {"x", "y", "lag", "frequency"}
    assert comparison.success and comparison.rows[0].status is Status.SUCCESS


@pytest.mark.parametrize("k", [0, 1])
def test_el_matches_simulation_in_the_band(comparison, k):
    row = comparison.rows[k]
    assert row.el is not None and row.el.stable
    assert row.simulation.status is Status.PERIODIC
    assert row.verdict == "EL cycle, simulation periodic"
    for key in ("x", "y", "lag", "frequency"):
        assert row.errors[key] is not None
        assert abs(row.errors[key]) < 2.0, (key, row.errors[key])
    # the error is what it says: (EL - exact) / exact
    sim = row.simulation
    expected = 100.0 * (row.el.body_amplitudes["y"] - sim.amplitudes["y"]) / sim.amplitudes["y"]
    assert row.errors["y"] == pytest.approx(expected)
    # a cycle of some millimetres, not the trivial agreement of two zeros
    assert sim.amplitudes["y"] > 1e-3


def test_both_at_rest_where_stable(comparison):
    row = comparison.rows[2]
    assert row.el is None and row.el_cycles == ()
    assert row.el_state == "rest"
    assert row.simulation.status is Status.DECAYED
    assert all(v is None for v in row.errors.values())
    assert row.verdict.startswith("both at rest")
    assert row.success


def test_table_rows_structure(comparison):
    rows = comparison.table_rows()
    assert len(rows) == len(RPM)
    keys = ["rpm", "x_el_m", "x_sim_m", "y_el_m", "y_sim_m", "lag_el_deg", "lag_sim_deg",
            "frequency_el_rad_s", "frequency_sim_rad_s", "error_x_pct", "error_y_pct",
            "error_lag_pct", "error_frequency_pct", "el_state", "sim_status", "verdict"]
    for r in rows:
        assert list(r) == keys
    band, rest = rows[1], rows[2]
    assert band["rpm"] == pytest.approx(260.0)
    assert band["lag_el_deg"] == pytest.approx(math.degrees(comparison.rows[1].el.lag_amplitude))
    assert band["error_x_pct"] == comparison.rows[1].errors["x"]
    assert band["sim_status"] == "periodic" and band["el_state"] == "cycle"
    assert rest["x_el_m"] is None and rest["x_sim_m"] is None and rest["error_y_pct"] is None
    assert rest["sim_status"] == "decayed" and rest["el_state"] == "rest"
    json.dumps(rows)
    json.dumps(comparison.to_dict())


def test_init_is_used():
    g = get_example("hammond1974_hydraulic").ground
    res = el_vs_exact(g, float(rpm_to_rad_s(340.0)), init="x=0.01")
    assert res.init == "x=0.01"
    assert res.rows[0].simulation.init == {"x": 0.01}
    assert res.rows[0].simulation.status is Status.DECAYED
