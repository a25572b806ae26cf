"""Review s39: robustness of the edges (records, model files, netCDF, written files).

Oracle: the project's input contract (README.md, docs/index.md): bad input is a
``groundres.ModelError`` naming the parameter (the file and its key or column), its value
and the allowed range, refused where it enters, never another exception nor a wrong
answer given as success; a written file replaces what the path names (through a
symbolic link, the file it points at) or is refused when that is no regular file.
"""

from __future__ import annotations

import numpy as np
import pytest

import groundres as g
from groundres.identify.checks import check_record
from groundres.identify.records import Record, read_record, write_record


def _decay(dt=0.01, n=400, rpm=260.0):
    k = np.arange(n)
    t = k * dt
    x = 0.01 * np.exp(-0.003 * k) * np.cos(0.12 * k)        # the same samples at any dt
    return Record(time=t, channels={"x": x}, source="rec.csv", columns={"time": "time_s"},
                  rpm=np.full(n, rpm))


# -- records: times and rotor speeds out of any range ---------------------------------------

@pytest.mark.parametrize("dt", [1e298, 1e-300, 20.0, 1e-9])
def test_a_record_whose_sample_interval_is_absurd_is_refused(dt):
    # times scaled by 1e300 gave eight modes at 1e-299 rad/s, exit status 0
    with pytest.raises(g.ModelError, match=r"rec\.csv: column 'time_s': a sample interval "
                       r"of .* s .*must be in \[1e-07, 10\] s"):
        check_record(_decay(dt=dt))


def test_a_record_at_the_edges_of_the_sample_intervals_is_taken():
    for dt in (1e-7, 10.0):
        assert check_record(_decay(dt=dt)).n_samples == 400


def test_a_record_written_then_its_times_scaled_by_1e300_is_refused_when_read(
        tmp_path, scale_record_times):
    path = write_record(_decay(), tmp_path / "r.csv")
    scale_record_times(path, 1e300)
    with pytest.raises(g.ModelError, match=r"r\.csv: column 'time_s': a sample interval of "
                       r"1e\+298 s"):
        check_record(read_record(path))


@pytest.mark.parametrize("rpm", [2.6e302, 1e6])
def test_a_record_whose_rpm_column_is_beyond_any_rotor_speed_is_refused(rpm):
    # 2.6e302 rpm was analysed and echoed ("at 2.6e+302 rpm"), exit status 0
    with pytest.raises(g.ModelError, match=r"rec\.csv: column 'rpm': rotor speed .* "
                       r"must be in \(0, 954929\]"):
        check_record(_decay(rpm=rpm))


# -- written files through symbolic links -------------------------------------------------

def _writers():
    """Each writer of the package, as ``(suffix, write(path))``: every one goes through
    ``io.files.replacing``."""
    from groundres.studies.store import atomic_write

    rec = _decay()
    return [(".toml", lambda p: g.save_model(g.example("hammond1974_x"), p)),
            (".csv", lambda p: write_record(rec, p)),
            (".nc", lambda p: write_record(rec, p)),
            (".json", lambda p: atomic_write(str(p), b"{}\n"))]


@pytest.mark.parametrize("suffix,write", _writers(), ids=lambda v: v if isinstance(v, str)
                         else "")
def test_a_write_through_a_symlink_replaces_its_target_and_keeps_the_link(tmp_path, suffix,
                                                                           write):
    # the rename replaced the link itself by a regular file; the target kept its content
    (tmp_path / "data").mkdir()
    target = tmp_path / "data" / f"real{suffix}"
    target.write_bytes(b"old")
    link = tmp_path / f"link{suffix}"
    link.symlink_to(target)
    write(link)
    assert link.is_symlink() and link.resolve() == target.resolve()
    assert target.read_bytes() != b"old"
    assert sorted(p.name for p in (tmp_path / "data").iterdir()) == [f"real{suffix}"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data", f"link{suffix}"]


def test_a_write_through_a_chain_of_links_and_a_dangling_link_writes_the_last_target(
        tmp_path):
    target = tmp_path / "real.toml"
    link2 = tmp_path / "b.toml"
    link2.symlink_to(target)                    # dangling: real.toml does not exist yet
    link1 = tmp_path / "a.toml"
    link1.symlink_to(link2)
    g.save_model(g.example("hammond1974_x"), link1)
    assert link1.is_symlink() and link2.is_symlink()
    assert g.load_model(target).n_blades == 4
    g.save_model(g.example("tongue1984"), link1)      # and again, now that it exists
    assert link1.is_symlink() and g.load_model(target).name == "tongue1984"


def test_a_write_through_a_symlink_to_a_fifo_or_a_folder_is_refused(tmp_path):
    import os

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    (tmp_path / "folder.csv").mkdir()
    for target, kind in ((fifo, "a FIFO"), (tmp_path / "folder.csv", "a folder")):
        link = tmp_path / f"to_{target.name}.csv"
        link.symlink_to(target)
        with pytest.raises(g.ModelError,
                           match=rf"to_.*\.csv. \(a link to .*{target.name}.\) is {kind}"):
            write_record(_decay(), link)
        assert link.is_symlink()
    assert fifo.is_fifo() and (tmp_path / "folder.csv").is_dir()


def test_a_dangling_link_into_a_missing_folder_and_a_link_loop_are_model_errors(tmp_path):
    link = tmp_path / "r.csv"
    link.symlink_to(tmp_path / "no" / "such" / "r.csv")
    with pytest.raises(g.ModelError, match=r"its folder .*such' does not exist"):
        write_record(_decay(), link)
    loop = tmp_path / "loop.csv"
    loop.symlink_to(tmp_path / "loop2.csv")
    (tmp_path / "loop2.csv").symlink_to(loop)
    with pytest.raises(g.ModelError, match=r"loop.*cannot use it: Too many levels"):
        write_record(_decay(), loop)
    assert loop.is_symlink() and link.is_symlink()


def test_check_output_judges_the_folder_of_a_links_target(tmp_path):
    from groundres.io.files import check_output

    link = tmp_path / "out.html"
    link.symlink_to(tmp_path / "missing" / "out.html")
    with pytest.raises(g.ModelError, match=r"--out folder must exist, got .*missing'"):
        check_output("--out", link, (".html",))


# -- a record's blade count stored as a float ------------------------------------------------

def _lag_record(tmp_path, n_blades_attr):
    """A netCDF record of four blades' lag angles and x, its ``n_blades`` attribute as
    given (a float, as a netCDF writer other than groundres's may store it)."""
    import xarray as xr

    k = np.arange(400)
    t = k * 0.01
    data = {"x_m": ("time", 0.01 * np.exp(-0.003 * k) * np.cos(0.12 * k))}
    for b in range(4):
        data[f"lag{b + 1}_deg"] = ("time", np.cos(0.2 * k + b * np.pi / 2))
    data["azimuth_deg"] = ("time", (1500.0 * t) % 360.0)
    path = tmp_path / "r.nc"
    xr.Dataset(data, coords={"time": ("time", t, {"units": "s"})},
               attrs={"n_blades": n_blades_attr}).to_netcdf(path)
    return path


@pytest.mark.parametrize("value", [4.0, np.float32(4.0), "4.0", 4])
def test_an_integral_float_n_blades_attribute_is_that_integer(tmp_path, value):
    # 4.0 was refused: "header line 'n_blades = 4.0': not an integer"
    rec = check_record(read_record(_lag_record(tmp_path, value)))
    assert rec.lag_names == ("lag1", "lag2", "lag3", "lag4")
    assert not any("lag" in w for w in rec.warnings), rec.warnings


@pytest.mark.parametrize("value,why", [(4.5, "must be an integer in \\[2, 100\\]"),
                                       (np.nan, "must be an integer"),
                                       ("four", "must be an integer"),
                                       (1e300, "a rotor has 2 to 100 blades")])
def test_a_non_integral_n_blades_attribute_is_refused_naming_the_attribute(tmp_path, value,
                                                                           why):
    with pytest.raises(g.ModelError, match=r"r\.nc: attribute n_blades = .*: .*" + why):
        check_record(read_record(_lag_record(tmp_path, value)))


def test_a_csv_header_line_of_4_0_blades_is_4_and_of_4_5_refused(tmp_path):
    k = np.arange(400)
    lags = {f"lag{b + 1}": 0.01 * np.cos(0.2 * k + b * np.pi / 2) for b in range(4)}
    rec = Record(time=k * 0.01, channels={"x": _decay().channels["x"]} | lags,
                 rpm=np.full(k.size, 260.0))
    path = write_record(rec, tmp_path / "r.csv")
    text = open(path).read()
    for value, ok in (("4.0", True), ("4.5", False)):
        open(path, "w").write(f"# n_blades = {value}\n" + text)
        rec = read_record(path)
        if ok:
            assert check_record(rec).lag_names == ("lag1", "lag2", "lag3", "lag4")
        else:
            with pytest.raises(g.ModelError, match=r"r\.csv: header line 'n_blades = 4\.5': "
                               r"the number of blades must be an integer in \[2, 100\]"):
                check_record(rec)


# -- seeds: one range everywhere ----------------------------------------------------------

def test_every_seed_takes_the_one_range_and_names_the_value_exactly(tmp_path):
    from groundres.identify.analysis import identify_modes
    from groundres.validation import MAX_SEED, check_seed

    assert MAX_SEED == 2 ** 63 - 1 and check_seed("seed", MAX_SEED) == MAX_SEED
    # 9223372036854775808 read "9.22e+18", which is no more than the limit it broke
    with pytest.raises(g.ModelError, match=r"seed must be an integer in "
                       r"\[0, 9223372036854775807\], got 9223372036854775808$"):
        check_seed("seed", 2 ** 63)
    rec = check_record(_decay())
    with pytest.raises(g.ModelError, match=r"seed must be an integer in \[0, 922337"):
        identify_modes(rec, seed=-1)
    with pytest.raises(g.ModelError, match=r"got 99999999999999999999999$"):
        identify_modes(rec, seed=99999999999999999999999)


def test_an_integer_beyond_a_float_is_a_model_error_not_an_overflow():
    # 10**400 raised OverflowError ("int too large to convert to float") in the message's
    # '.3g' format: `linear --n-blades 1000...0` ended "solver failed", exit 3
    from groundres.validation import check_count, check_int

    for call in (lambda: check_int("n_blades", 10 ** 400, 2, 100),
                 lambda: check_count("n_grid", 10 ** 400, 2, 100),
                 lambda: check_int("n", -10 ** 400, 0)):
        with pytest.raises(g.ModelError, match=r"integer of about 401 digits"):
            call()
    with pytest.raises(g.ModelError, match=r"n_blades must be an integer in \[2, 100\], "
                       r"got 1000000000000000000000"):
        check_int("n_blades", 10 ** 21, 2, 100)


@pytest.mark.parametrize("value,shown", [(2 ** 64, "18446744073709551616"), (-1, "-1"),
                                         (2.5, "2.5"), ('"7"', "'7'")])
def test_an_uncertainty_tables_seed_outside_the_range_is_refused(tmp_path, value, shown):
    # seed = 2**64 in the file was taken (the --seed option stopped at 2**63 - 1)
    from groundres.io.reader import shipped_model_path
    from groundres.studies.uncertainty import read_uncertainty

    path = tmp_path / "m.toml"
    path.write_text(open(shipped_model_path("hammond1974")).read() + f"""
[uncertainty]
samples = 8
seed = {value}

[uncertainty.parameters]
lag_damper_N_m_s_per_rad = {{distribution = "uniform", low = 3000.0, high = 5000.0}}
""")
    with pytest.raises(g.ModelError, match=rf"m\.toml: \[uncertainty\]: seed must be an "
                       rf"integer in \[0, 9223372036854775807\], got {shown}$"):
        read_uncertainty(path)


# -- a [report] spin-up rate far below any use ---------------------------------------------

def _report_file(tmp_path, spinup, model="hammond1974_hydraulic"):
    from groundres.io.reader import shipped_model_path

    path = tmp_path / "m.toml"
    path.write_text(open(shipped_model_path(model)).read() + f"\n[report]\nspinup = {spinup}\n")
    return path


@pytest.mark.parametrize("model,spinup,key,unit", [
    ("hammond1974_hydraulic", "{rpm_from = 150.0, rpm_to = 350.0, rate_rpm_s = 1e-300}",
     "rate_rpm_s", "rpm/s"),
    ("tongue1984", "{omega_from = 0.8, omega_to = 2.2, rate = 1e-300}", "rate",
     "omega~ per unit tau")])
def test_a_report_spinup_rate_of_1e_300_is_refused_when_the_file_is_read(tmp_path, model,
                                                                         spinup, key, unit):
    # the report computed its model, linear, lco and check sections, then its spin-up
    # section failed: "a ramp of 2e+302 time units ... would store 5.61e+304 output samples"
    from groundres.report.options import read_report_options

    path = _report_file(tmp_path, spinup, model)
    with pytest.raises(g.ModelError, match=rf"m\.toml: \[report\] spinup {key} must be in "
                       rf"\[[0-9.e-]+, 1e\+06\] {unit} for this model from .* got 1e-300$"):
        read_report_options(path, g.load_model(path))


def test_the_least_rate_a_message_names_is_taken():
    import re

    from groundres.timedomain.ramp import check_rates, least_rate

    model = g.example("hammond1974_x")
    w0, w1 = 15.0, 35.0
    with pytest.raises(g.ModelError) as info:
        check_rates("rate", [1e-300], model, w0, w1)
    shown = float(re.search(r"\[([0-9.e+-]+),", str(info.value)).group(1))
    assert least_rate(model, w0, w1) <= shown <= 1.01 * least_rate(model, w0, w1)
    check_rates("rate", [shown], model, w0, w1)             # no error at the edge shown
    # below it, spinup itself refuses before integrating, naming the least rate
    with pytest.raises(g.ModelError, match=r"would store .* at least [0-9.e-]+ in the model"):
        g.spinup(model, w0, w1, 0.5 * least_rate(model, w0, w1))


# -- design answers by the Floquet analysis of many-bladed rotors --------------------------

class _Computed(Exception):
    """Raised by the patched engines: the answer was being computed, not refused."""


@pytest.fixture
def no_design_engines(monkeypatch):
    import groundres.linear.bands as bands
    import groundres.linear.design as design
    import groundres.linear.modes as modes

    def computed(*a, **k):
        raise _Computed
    monkeypatch.setattr(design, "peak_growth", computed)
    monkeypatch.setattr(design, "_floquet_margin", computed)
    monkeypatch.setattr(bands, "unstable_bands", computed)
    monkeypatch.setattr(modes, "modal_response", computed)


def _tongue(n, dissimilar=False):
    model = g.example("tongue1984").with_parameters(n_blades=n)
    if dissimilar:
        nb = model.paper.nb
        model = model.with_parameters(blade_damping=(0.5 * nb,) + (nb,) * (n - 1))
    return model


def test_design_refuses_the_failed_damper_study_of_32_blades_before_computing(
        no_design_engines):
    # 32 blades took 43 s (the study's Floquet analysis, as n^3), 100 more than 900 s;
    # the study came third, after the lag and gear answers
    with pytest.raises(g.ModelError, match=r"^n_blades must be in \[2, 16\] for the "
                       r"failed-damper study, got 32: .*n\^3.*\(--only lag,gear,margin\)$"):
        g.design(_tongue(32))
    with pytest.raises(g.ModelError, match=r"for the failed-damper study, got 17"):
        g.design(_tongue(17), parts="failed")
    from groundres.linear.design import failed_damper_study

    with pytest.raises(g.ModelError, match=r"for the failed-damper study, got 100"):
        failed_damper_study(_tongue(100), 0.5, 8.0)


def test_design_computes_what_the_multiblade_equations_answer_for_100_blades(
        no_design_engines):
    # the identical blades' lag, gear and margin answers are multiblade: any rotor
    for parts in ("lag", "gear", "margin"):
        with pytest.raises(_Computed):
            g.design(_tongue(100), parts=parts)
    with pytest.raises(_Computed):              # 16 blades: the study is computed
        g.design(_tongue(16), parts="failed")


def test_design_of_a_dissimilar_rotor_of_17_blades_is_refused_for_every_part(
        no_design_engines):
    from groundres.linear.design import stabilising_damping, stability_margin

    for parts in ("lag", "gear", "margin", ("lag", "failed")):
        with pytest.raises(g.ModelError, match=r"^n_blades must be in \[2, 16\] for the "
                           r".*, got 17: [^;]*$"):
            g.design(_tongue(17, dissimilar=True), parts=parts)
    with pytest.raises(g.ModelError, match=r"least lag damping by the Floquet"):
        stabilising_damping(_tongue(17, dissimilar=True), "lag", 0.5, 8.0)
    with pytest.raises(g.ModelError, match=r"stability margin by the Floquet"):
        stability_margin(_tongue(17, dissimilar=True), [1.0, 2.0])
    with pytest.raises(_Computed):
        g.design(_tongue(16, dissimilar=True), parts="margin")


def test_the_report_notes_the_failed_damper_study_it_does_not_compute(no_design_engines):
    from types import SimpleNamespace

    from groundres.report.linear import _damping_needed, _failed_dampers

    text, summary = _failed_dampers(SimpleNamespace(model=_tongue(32)), 0.5, 8.0, [])
    assert summary is None and "Not computed: n_blades must be in [2, 16]" in text
    text, summary = _damping_needed(SimpleNamespace(model=_tongue(17, dissimilar=True)),
                                    0.5, 8.0)
    assert summary["lag_needed"] is None and "least lag and gear damping" in text


@pytest.mark.parametrize("name,n", [("tongue1984", 3), ("tongue1984", 8), ("tongue1984", 33),
                                    ("hammond1974", 4), ("hammond1974", 7),
                                    ("hammond1974_x", 6)])
def test_the_multiblade_growth_rate_is_the_whole_matrixs_from_its_coupled_block(name, n):
    # oracle: the largest real part of the eigenvalues of the whole multiblade matrix
    from groundres.linear.modes import growth_rate, state_matrix_of
    from groundres.model.components import Rotor

    base = g.example(name)
    model = base.with_rotor(Rotor.identical(n, base.rotor.blades[0]))
    for w in np.linspace(*model.speed_range, 23):
        whole = np.linalg.eigvals(state_matrix_of(*model.multiblade_mck(w))).real.max()
        assert growth_rate(model, w) == pytest.approx(whole, rel=1e-9, abs=1e-12)


def test_the_multiblade_growth_rate_solves_no_eigenproblem_growing_with_the_blades(
        monkeypatch):
    # design's least lag damping of 100 blades took 54 s: every trial speed solved the
    # whole 2 (m + n) = 202-state eigenproblem; the coupled block has 2 (m + 2) = 6
    from groundres.linear.modes import growth_rate

    sizes, eigvals = [], np.linalg.eigvals
    monkeypatch.setattr(np.linalg, "eigvals", lambda a: sizes.append(a.shape[-1]) or
                        eigvals(a))
    growth_rate(_tongue(100), 1.3)
    assert sizes and max(sizes) <= 6, sizes


def test_report_reliability_samples_beyond_the_sections_reach_are_refused_when_read(
        tmp_path):
    # 1e8 samples passed the table's check and failed when the report reached the section
    # ("samples x speeds must be at most 100000000"), after computing the others
    from groundres.io.reader import shipped_model_path
    from groundres.report.options import read_report_options

    text = open(shipped_model_path("hammond1974_hydraulic")).read() + """
[uncertainty]
samples = 100000000
[uncertainty.parameters]
lag_damper_N_m_s_per_rad = {distribution = "normal", mean = 4067.5, std = 80.0}
"""
    path = tmp_path / "m.toml"
    for table, match in (("reliability = {samples = 100000000}",
                          r"\[report\] reliability samples must be at most 2777777, got 1e\+08"),
                         ("reliability = {seed = 1}",
                          r"\[uncertainty\] samples must be at most 2777777 .*got 1e\+08")):
        path.write_text(text + f"\n[report]\n{table}\n")
        with pytest.raises(g.ModelError, match=match):
            read_report_options(path, g.load_model(path))
    path.write_text(text + "\n[report]\nreliability = {samples = 64}\n")
    assert read_report_options(path, g.load_model(path))["reliability"]["samples"] == 64
