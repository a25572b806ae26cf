"""The ``[report]`` table's values are refused before anything is computed.

Oracles: the documented ranges (docs/index.md, ``[report]``; the ranges of ``groundres
spinup``: speeds in (0, 1e5] rpm or (0, 1e3] omega~, rate in (0, 1e6], the two speeds
different; ``samples`` an integer >= 1, ``seed`` >= 0, as ``groundres reliability`` takes
them) and the property that a refused file computes nothing: the engines are replaced by
functions that fail the test if called, and the command exits 2 with one line and no
traceback. The power-of-two note: a reliability section of 20 quasi-Monte Carlo samples
(not a power of two) emits no ``UserWarning`` and says it on the page.
"""

import warnings

import pytest

from groundres.cli import main
from groundres.errors import ModelError
from groundres.io.reader import load_model, shipped_model_path
from groundres.report.page import build_report
from groundres.report.common import Context
from groundres.report.options import read_report_options
from groundres.report.requested import reliability_section

UNCERTAINTY = """
[uncertainty]
[uncertainty.parameters]
lag_damper_N_m_s_per_rad = {distribution = "normal", mean = 4067.5, std = 80.0}
"""


def _file(tmp_path, table, uncertainty=UNCERTAINTY, model="hammond1974_hydraulic"):
    path = tmp_path / "m.toml"
    path.write_text(open(shipped_model_path(model)).read() + "\n[report]\n" + table + "\n"
                    + uncertainty)
    return path


@pytest.fixture
def no_engines(monkeypatch):
    import groundres.studies.reliability as rel
    import groundres.timedomain.ramp as spin

    def boom(*a, **k):
        raise AssertionError("computed before the [report] table was checked")
    monkeypatch.setattr(spin, "spinup", boom)
    monkeypatch.setattr(rel, "reliability", boom)


BAD = [
    ("spinup = {rpm_from = 150.0, rpm_to = 350.0, rate_rpm_s = -2.0}", UNCERTAINTY,
     r"\[report\] spinup rate_rpm_s must be in \(0, 1e\+06\], got -2"),
    ("spinup = {rpm_from = 150.0, rpm_to = 350.0, rate_rpm_s = 0.0}", UNCERTAINTY,
     r"\[report\] spinup rate_rpm_s must be in \(0, 1e\+06\], got 0"),
    ("spinup = {rpm_from = 250.0, rpm_to = 250.0, rate_rpm_s = 2.0}", UNCERTAINTY,
     r"\[report\] spinup: rpm_to must differ from rpm_from, got 250 for both"),
    ("spinup = {rpm_from = -1.0, rpm_to = 250.0, rate_rpm_s = 2.0}", UNCERTAINTY,
     r"\[report\] spinup rpm_from must be in \(0, 100000\], got -1"),
    ("spinup = {omega_from = 1.0, omega_to = 2.0, rate = 0.01}", UNCERTAINTY,
     r"\[report\] spinup: .*give rpm_from, rpm_to, rate_rpm_s \(a helicopter file\)"),
    ("reliability = {samples = 0}", UNCERTAINTY,
     r"\[report\] reliability samples must be an integer >= 1, got 0"),
    ("reliability = {samples = 2.5}", UNCERTAINTY,
     r"\[report\] reliability samples must be an integer >= 1, got 2.5"),
    ("reliability = {seed = -3}", UNCERTAINTY,
     r"\[report\] reliability seed must be an integer in \[0, 9223372036854775807\], "
     r"got -3"),
    ("reliability = {samples = 64}", "",
     r"\[report\] reliability needs a valid \[uncertainty\] table: \[uncertainty\]: table "
     r"is missing"),
]


@pytest.mark.parametrize("table, uncertainty, message", BAD)
def test_bad_values_are_refused_before_computing(tmp_path, no_engines, table, uncertainty,
                                                 message):
    path = _file(tmp_path, table, uncertainty)
    with pytest.raises(ModelError, match=message) as info:
        build_report(load_model(path), model_file=path, sections=["spinup", "reliability"])
    text = str(info.value)
    assert text.startswith(f"{path}: [report] ") and "\n" not in text


def test_nondimensional_file_takes_omega_keys(tmp_path, no_engines):
    path = _file(tmp_path, "spinup = {rpm_from = 1.0, rpm_to = 2.0, rate_rpm_s = 1.0}",
                 "", model="tongue1984")
    with pytest.raises(ModelError, match=r"give omega_from, omega_to, rate \(a "
                                         r"nondimensional file\)"):
        read_report_options(path, load_model(path))
    ok = _file(tmp_path, "spinup = {omega_from = 1.5, omega_to = 2.5, rate = 0.001}", "",
               model="tongue1984")
    assert read_report_options(ok, load_model(ok)) == {
        "spinup": {"omega_from": 1.5, "omega_to": 2.5, "rate": 0.001}}


def test_the_command_exits_2_with_one_line(tmp_path, no_engines, capsys):
    path = _file(tmp_path, "spinup = {rpm_from = 150.0, rpm_to = 350.0, rate_rpm_s = -2.0}")
    out = tmp_path / "r.html"
    assert main(["report", "--model", str(path), "--out", str(out), "--quick"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and "rate_rpm_s" in err, err
    assert "-2" in err and "(0, 1e+06]" in err and str(path) in err
    assert not out.exists()


def test_power_of_two_warning_is_a_note_on_the_page(tmp_path):
    path = _file(tmp_path, "reliability = {samples = 20, seed = 1}")
    g = load_model(path)
    ctx = Context(model=g, speed_range=g.speed_range, figures=False, model_file=str(path),
                  options=read_report_options(path, g))
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)     # a leaked warning fails the test
        body, summary = reliability_section(ctx)
    assert summary["samples"] == 20
    assert 'class="note">Note: n = 20 is not a power of two' in body and "32.." not in body
