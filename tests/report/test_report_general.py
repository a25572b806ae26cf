"""The report's nonlinear sections for a general model and the ``[report]`` table.

Oracles: (i) an independent method, time simulation of the individual-blade equations
(timedomain.motion.simulate_ground): the largest stable limit cycle the report lists
(equivalent linearisation) is the simulated steady state at its speed to 3 % in x, y and
lag; (ii) the linear bands: every cycle of the supercritical hydraulic model lies in a
band where rest is unstable, and its spin-up held inside the band ends on the EL cycle
(final amplitude to 5 %) and held beyond the band ends at rest; the reliability section
with a lag damper known to +-2 % (a band far wider than its spread) gives probability 1 at
the band centre and 0 far outside; (iii) the basin threshold on a constructed bistable
model (relief-valve lag dampers, tests/timedomain/test_ground_threshold.py) lies between
the unstable and the stable cycle's lag amplitude; (iv) a bad [report] table or an
unwritable --out fails before any computation and leaves no file.
"""

import math
import os

import numpy as np
import pytest

from groundres.cli import main
from groundres.errors import ModelError
from groundres.io import load_model, shipped_model_path
from groundres.model.examples import Example, example
from groundres.model.units import rpm_to_rad_s
from groundres.report import build_report, write_report
from groundres.report import nonlinear_general
from groundres.timedomain.motion import simulate_ground

FAST = dict(n_speeds=100, df_speeds=2, tau=600.0)


@pytest.fixture(scope="module")
def hydraulic():
    return build_report(example("hammond1974_hydraulic"), sections=["lco", "junction"],
                        **FAST)


def test_general_lco_section_and_its_cycles_against_simulation(hydraulic):
    rep = hydraulic
    assert rep.labels() == {"lco": "ok", "junction": "not applicable"}, rep.messages
    lco = rep.summary["lco"]
    assert lco["n_stable"] >= 5 and lco["failed_speeds"] == []
    assert rep.html.count("<img ") == 1 and "Limit-cycle amplitudes against rotor speed" in \
        rep.html
    for c in lco["cycles"]:                 # supercritical: cycles only where rest is unstable
        assert any(lo <= c["speed"] <= hi for lo, hi in lco["bands"]), c["rpm"]
    top = lco["largest_stable"]
    sim = simulate_ground(example("hammond1974_hydraulic"), top["speed"])
    assert sim.status.code == "periodic"
    for k in ("x", "y"):
        assert sim.amplitudes[k] == pytest.approx(top["body_amplitudes"][k], rel=0.03)
    assert sim.lag_amplitude == pytest.approx(top["lag_amplitude_rad"], rel=0.03)
    assert "no disturbance size separates rest from a cycle" in rep.html
    assert "Branch junction" not in rep.messages["junction"] and \
        "x only" in rep.messages["junction"]


def bistable_example():
    from dataclasses import replace

    from groundres.model.dampers import ReliefValve
    from groundres.model.elements import Element
    from groundres.model.examples import hammond1974_helicopter

    heli = replace(hammond1974_helicopter(y=True), lag_damper=0.0,
                   hydraulic_coefficient=2e5, hydraulic_coefficient_y=1e5,
                   elements=(Element(ReliefValve(c1=4067.5, v_relief=0.02, c2=1500.0),
                                     "lag"),))
    rpm = (225.0, 265.0)
    omega = tuple(float(heli.omega_tilde(rpm_to_rad_s(r))) for r in rpm)
    return Example(name="bistable", model=None, omega_range=omega, source="test",
                   helicopter=heli, rpm_range=rpm)


def test_basin_threshold_in_the_report_of_a_bistable_model(monkeypatch):
    monkeypatch.setattr(nonlinear_general, "_N_LCO", 3)
    rep = build_report(bistable_example(), figures=False, sections=["lco"], **FAST)
    assert rep.labels() == {"lco": "ok"}, rep.messages
    lco = rep.summary["lco"]
    assert lco["bands"] == []                        # rest stable at every speed
    thresholds = lco["thresholds"]
    assert thresholds and all(t["status"] == "converged" for t in thresholds)
    for t in thresholds:
        cycles = [c for c in lco["cycles"] if c["speed"] == t["speed"]]
        (unstable,), (stable,) = ([c for c in cycles if c["stable"] is s] for s in (False, True))
        assert unstable["lag_amplitude_deg"] < t["threshold"] < stable["lag_amplitude_deg"]
    assert "Basin threshold" in rep.html and "threshold A, deg" in rep.html


REPORT_TABLE = """
[report]
spinup = {rpm_from = 150.0, rpm_to = %s, rate_rpm_s = 4.0}
reliability = {samples = 256, seed = 3}

[uncertainty]
[uncertainty.parameters]
lag_damper_N_m_s_per_rad = {distribution = "normal", mean = 4067.5, std = 80.0}
"""


def _file(tmp_path, rpm_to=250.0, table=REPORT_TABLE):
    text = open(shipped_model_path("hammond1974_hydraulic")).read() + (
        table % rpm_to if "%s" in table else table)
    path = tmp_path / f"h{rpm_to:g}.toml"
    path.write_text(text)
    return path


def rep_bands(ex):
    from groundres.linear import unstable_bands

    return [b.as_list() for b in unstable_bands(ex.ground, *ex.speed_range)]


def test_spinup_and_reliability_when_the_file_asks(tmp_path):
    from groundres.nonlinear.equivalent import equivalent_cycles

    path = _file(tmp_path)
    ex = load_model(path)
    rep = build_report(ex, model_file=path, sections=["spinup", "reliability"], **FAST)
    assert rep.labels() == {"spinup": "ok", "reliability": "ok"}, rep.messages
    spin = rep.summary["spinup"]
    assert spin["final_state"] == "limit_cycle"
    (cycle,) = [c for c in equivalent_cycles(ex.ground, float(rpm_to_rad_s(250.0)))
                if c.stable]
    assert spin["final_amplitude"] == pytest.approx(
        cycle.body_amplitudes[spin["coordinate"]], rel=0.05)
    assert "Spin-up through the band" in rep.html and rep.html.count("<img ") == 1
    rel = rep.summary["reliability"]
    assert rel["samples"] == 256 and rel["anywhere"] == 1.0
    rpm, prob = np.array(rel["speeds"]), np.array(rel["probability"])
    lo, hi = (x * 30 / math.pi for x in max(rep_bands(ex), key=lambda b: b[1] - b[0]))
    assert prob[np.argmin(abs(rpm - 0.5 * (lo + hi)))] == 1.0
    assert np.all(prob[rpm > hi + 20.0] == 0.0) and np.any(rpm > hi + 20.0)
    beyond = build_report(load_model(_file(tmp_path, 350.0)), model_file=_file(tmp_path, 350.0),
                          figures=False, sections=["spinup"], **FAST)
    assert beyond.summary["spinup"]["final_state"] == "rest", beyond.messages


def test_a_linear_general_model_has_no_nonlinear_sections():
    from dataclasses import replace

    ex = example("hammond1974")
    ex = replace(ex, helicopter=replace(ex.helicopter, hydraulic_coefficient=0.0),
                 general=None)
    assert ex.ground.elements == ()
    rep = build_report(ex, figures=False, sections=["lco", "df", "spinup"], **FAST)
    assert rep.labels() == {"lco": "not applicable", "df": "not applicable"}
    assert "no nonlinear element" in rep.messages["lco"]


def test_bad_report_table_and_out_fail_before_computing(tmp_path, monkeypatch):
    def boom(*a, **k):
        raise AssertionError("computed before the inputs were checked")
    monkeypatch.setattr(nonlinear_general, "_response", boom)
    bad = _file(tmp_path, table="\n[report]\nspinup = {rpm_from = 1.0}\n")
    with pytest.raises(ModelError, match=r"\[report\] spinup"):
        build_report(load_model(bad), model_file=bad, sections=["lco"])
    bad2 = _file(tmp_path, table="\n[report]\nnope = {a = 1}\n")
    with pytest.raises(ModelError, match="unknown key"):
        build_report(load_model(bad2), model_file=bad2)
    out = tmp_path / "missing" / "r.html"
    with pytest.raises(ModelError, match="does not exist"):
        write_report(example("hammond1974_hydraulic"), out, sections=["lco"])
    assert not out.parent.exists()
    assert main(["report", "--example", "hammond1974_hydraulic", "--out", str(out)]) == 2
    assert not [p for p in os.listdir(tmp_path) if ".tmp-" in p]
