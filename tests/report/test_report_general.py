"""The report's nonlinear sections for a model without the paper's form, and ``[report]``.

Oracles: (i) an independent method, time simulation of the individual-blade equations
(:func:`groundres.timedomain.simulate.simulate`): the largest stable limit cycle the
report lists for the x-y helicopter with hydraulic gear dampers (harmonic balance of the
exact equations) is the simulated steady state at its speed to 1 % in x and lag (the
harmonic-balance and simulation tolerances, measured 0.01 %); (ii) the linear bands: that
model's dampers are supercritical (the limit cycles grow from the band edges), so the
report finds no jump, and a spin-up held inside the band ends on the limit cycle there
(final amplitude to 5 %) and held beyond the band ends at rest; the reliability section
with a lag damper known to +-2 % (a band far wider than its spread) gives probability 1
at the band centre and 0 far outside; (iii) the basin threshold on a constructed bistable
model (relief-valve lag dampers, ``tests/timedomain/test_threshold.py``) lies between the
unstable and the stable cycle's lag amplitude (equivalent linearisation, independent of
the simulations that bisect the threshold); (iv) a bad ``[report]`` table or an
unwritable ``--out`` fails before any computation and leaves no file; (v) a refusal to
replace a file that is not a report names the caller's own words: ``out`` and
``overwrite=True`` for the function, ``--out`` and ``--overwrite`` for the command.
"""

import math
import os

import numpy as np
import pytest

from groundres import example, limit_cycles, simulate, unstable_bands
from groundres.cli import main
from groundres.errors import ModelError
from groundres.io.reader import load_model, shipped_model_path
from groundres.model.dampers import ReliefValve
from groundres.model.elements import Element
from groundres.model.units import rpm_to_rad_s
from groundres.report import page
from groundres.report.page import build_report, write_report

FAST = dict(n_speeds=100, check_speeds=2)


@pytest.fixture(scope="module")
def hydraulic():
    return build_report(example("hammond1974_hydraulic"), sections=["lco", "junction"],
                        **FAST)


def test_lco_section_of_the_hydraulic_model_against_simulation(hydraulic):
    rep = hydraulic
    assert rep.labels() == {"lco": "ok", "junction": "not applicable"}, rep.messages
    lco = rep.summary["lco"]
    assert lco["method"] == "hb" and lco["n_branches"] >= 1 and lco["n_cycles"] >= 5
    assert lco["jumps"] == []                     # supercritical: no jump
    assert rep.html.count("<img ") == 1
    top = lco["largest_stable"]
    g = example("hammond1974_hydraulic")
    bands = unstable_bands(g)
    assert any(b.low <= top["speed"] <= b.high for b in bands)
    sim = simulate(g, top["speed"])
    assert sim.status.code == "periodic", sim.message
    assert sim.amplitudes[top["coordinate"]] == pytest.approx(top["amplitude"], rel=0.01)
    assert math.degrees(sim.lag_amplitude) == pytest.approx(top["lag_deg"], rel=0.01)
    assert "x only" in rep.messages["junction"]


def bistable_model():
    rpm = (225.0, 265.0)
    return example("hammond1974").with_parameters(
        lag_damper=0.0, hydraulic_coefficient=2e5, hydraulic_coefficient_y=1e5,
        elements=(Element(ReliefValve(c1=4067.5, v_relief=0.02, c2=1500.0), "lag"),),
    ).with_speed_range(tuple(float(rpm_to_rad_s(r)) for r in rpm))


def test_basin_threshold_in_the_report_of_a_bistable_model():
    g = bistable_model()
    rep = build_report(g, figures=False, sections=["check"], **FAST)
    assert rep.labels() == {"check": "ok"}, rep.messages
    assert unstable_bands(g).bands == ()               # rest stable at every speed
    thresholds = rep.summary["check"]["thresholds"]
    assert thresholds and all(t["status"] == "converged" for t in thresholds)
    for t in thresholds:
        unstable, stable = limit_cycles(g, t["speed"], method="el").cycles
        assert not unstable.stable and stable.stable
        lag = [math.degrees(c.lag_amplitude) for c in (unstable, stable)]
        assert lag[0] < t["threshold"] < lag[1]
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


def test_spinup_and_reliability_when_the_file_asks(tmp_path):
    path = _file(tmp_path)
    g = load_model(path)
    rep = build_report(g, model_file=path, sections=["spinup", "reliability"], **FAST)
    assert rep.labels() == {"spinup": "ok", "reliability": "ok"}, rep.messages
    spin = rep.summary["spinup"]
    assert spin["final_state"] == "limit_cycle"
    (cycle,) = [c for c in limit_cycles(g, float(rpm_to_rad_s(250.0))).cycles if c.stable]
    assert spin["final_amplitude"] == pytest.approx(cycle.amplitudes[spin["coordinate"]],
                                                    rel=0.05)
    assert "Spin-up through the band" in rep.html and rep.html.count("<img ") == 1
    rel = rep.summary["reliability"]
    assert rel["samples"] == 256 and rel["anywhere"] == 1.0
    rpm, prob = np.array(rel["speeds"]), np.array(rel["probability"])
    widest = max(unstable_bands(g), key=lambda b: b.high - b.low)
    lo, hi = (x * 30 / math.pi for x in widest)
    assert prob[np.argmin(abs(rpm - 0.5 * (lo + hi)))] == 1.0
    assert np.all(prob[rpm > hi + 20.0] == 0.0) and np.any(rpm > hi + 20.0)
    beyond = _file(tmp_path, 350.0)
    rep = build_report(load_model(beyond), model_file=beyond, figures=False,
                       sections=["spinup"], **FAST)
    assert rep.summary["spinup"]["final_state"] == "rest", rep.messages


def test_a_linear_model_has_no_nonlinear_sections():
    g = example("hammond1974").with_parameters(hydraulic_coefficient=0.0,
                                               hydraulic_coefficient_y=0.0)
    assert g.elements == ()
    rep = build_report(g, figures=False, sections=["lco", "check", "spinup"], **FAST)
    assert rep.labels() == {"lco": "not applicable", "check": "not applicable"}
    assert "no nonlinear element" in rep.messages["lco"]


def test_bad_report_table_and_out_fail_before_computing(tmp_path, monkeypatch):
    def boom(*a, **k):
        raise AssertionError("computed before the inputs were checked")
    monkeypatch.setattr(page, "_run_section", boom)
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


def test_a_foreign_file_is_refused_in_the_callers_words(tmp_path, monkeypatch, capsys):
    """write_report on an existing file that is not a report said "--out ... give
    --overwrite": the command line's options, which a Python caller has not got. Checked
    before computing and again before replacing (a file that appeared meanwhile: here
    written by a stand-in for the computation)."""
    foreign = tmp_path / "mine.html"
    foreign.write_text("mine")
    model = example("tongue1984")
    with pytest.raises(ModelError) as err:
        write_report(model, foreign, sections=["model"])
    assert str(err.value) == (f"out {str(foreign)!r} exists and is not an output of this "
                              f"function; give overwrite=True to replace it")
    assert foreign.read_text() == "mine"
    assert main(["report", "--example", "tongue1984", "--out", str(foreign)]) == 2
    assert (f"--out {str(foreign)!r} exists and is not an output of this command; give "
            f"--overwrite to replace it") in capsys.readouterr().err
    late = tmp_path / "late.html"

    def appears(*a, **k):                   # the computation (of one section: the command
        late.write_text("mine")             # line has no --sections); a file appears
        return build(*a, **dict(k, sections=["model"]))
    build = page.build_report
    monkeypatch.setattr(page, "build_report", appears)
    with pytest.raises(ModelError, match=r"^out .* give overwrite=True to replace it$"):
        write_report(model, late, sections=["model"])
    late.unlink()
    assert main(["report", "--example", "tongue1984", "--out", str(late), "--no-figures"]) \
        == 2
    err = capsys.readouterr().err
    assert f"--out {str(late)!r} exists" in err and "give --overwrite to replace it" in err
    assert late.read_text() == "mine"
