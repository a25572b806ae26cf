"""Command-line review (s37): defects found by a new user's runs, one test each.

Oracles: the command-line contract of README.md and ``groundres --help`` ("exit
status"): bad input exits 2 with ONE line naming the option typed (or the file and
key), its value and the allowed range, before anything is computed; and, for the model
file that ``identify --fit --out`` writes (through :func:`groundres.save_model`), the
reader itself: the file must be valid TOML (``tomllib``) that ``load_model`` reads back
to the same model.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from groundres.cli import main
from groundres.io.reader import shipped_model_path

from .conftest import one_line_error, uncertainty_table


#: a helicopter file of the paper's form with an [[element]] whose law is a 'sum' (its
#: parts a list of tables), and a multi-line source and a name holding a tab and a control
#: character (TOML escapes)
_SUM_ELEMENT = """
[[element]]
at = "x"
law = {law = "sum", parts = [{law = "quadratic", g = 1.0}, {law = "linear", c = 2.0}]}
"""


@pytest.mark.parametrize("case", ["sum_law", "control_characters"])
def test_a_written_model_file_reads_back(case, tmp_path):
    """``identify --model M --fit KEY --out fitted.toml`` (``save_model``) on a model with
    a 'sum' law element died with a TypeError traceback after the whole fit ("float()
    argument must be ... not 'dict'": a law's parts were written as numbers); on one
    whose source was a multi-line string (or whose name held a control character) it
    wrote, with exit 0, a file that load_model refused ("not valid TOML: Illegal
    character"). Oracle: tomllib parses the file, load_model gives the same model."""
    import groundres as gr

    text = Path(shipped_model_path("hammond1974_x")).read_text()
    if case == "sum_law":
        text += _SUM_ELEMENT
    else:
        text = text.replace('name = "hammond1974_x"', 'name = "tab\\there\\u0001"')
        text = "\n".join('source = """two\nlines"""' if line.startswith("source = ")
                         else line for line in text.splitlines())
    source = tmp_path / "m.toml"
    source.write_text(text)
    model = gr.load_model(source)
    written = Path(gr.save_model(model, tmp_path / "out.toml"))
    tomllib.loads(written.read_text())
    again = gr.load_model(written)
    assert (again.name, again.source, again.parameters) == \
        (model.name, model.source, model.parameters)


def test_the_speed_cap_of_a_slow_lco_method_names_the_option(capsys):
    """``lco --example hammond1974 --rpm 150:350:20000`` said "at most 400 speeds here, got
    20000": neither the option nor why (harmonic balance costs seconds a speed)."""
    err = one_line_error(capsys, ["lco", "--example", "hammond1974", "--rpm",
                                   "150:350:401"])
    assert err.startswith("groundres: error: --rpm must give at most 400 speeds for lco by "
                          "hb"), err
    assert "got 401 speeds" in err, err


@pytest.mark.parametrize("argv, start", [
    (["--damper", "powerlaw:c=1,p=-1"], "--damper 'powerlaw:c=1,p=-1': p must be in (0, 10]"),
    (["--damper", "linear:c=-1"], "--damper 'linear:c=-1': c must be in [0, inf)"),
    (["--damper", "quadratik:g=1"], "--damper 'quadratik:g=1': damper law must be one of"),
    (["--epsilon", "1"], "--epsilon must be in (0, 1), got 1"),
    (["--kappa", "-1"], "--kappa must be in (0, inf), got -1"),
    (["--pb0", "-1"], "--pb0 must be in [0, inf), got -1"),
    (["--blade-damping", "0.1,-0.1,0.1,0.1"], "--blade-damping of blade 2 must be in [0, inf)"),
])
def test_a_model_option_out_of_range_is_named_as_typed(capsys, argv, start):
    """``linear --example tongue1984 --damper powerlaw:c=1,p=-1`` said "p must be in (0,
    10], got -1" and ``--epsilon 1`` "epsilon must be in (0, 1), got 1": the model's own
    check, naming a parameter (p) the user never typed, not the option."""
    err = one_line_error(capsys, ["linear", "--example", "tongue1984", *argv])
    assert err.startswith(f"groundres: error: {start}"), err


def test_an_si_model_damping_out_of_range_is_named_as_typed(capsys):
    """The same on a helicopter of the paper's form, whose --nb changes its SI damper."""
    err = one_line_error(capsys, ["linear", "--example", "hammond1974_x", "--nb", "-1"])
    assert err == "groundres: error: --nb must be in [0, inf), got -1\n", err


_UNCERTAINTY = uncertainty_table(4)


def test_the_sobol_bound_names_the_option(tmp_path, capsys):
    """``reliability --model M --sobol 1000000000`` said "sobol_samples must be at most
    1562500" (the Python parameter), and only inside the study (after a --dask cluster had
    started)."""
    model = tmp_path / "m.toml"
    model.write_text(Path(shipped_model_path("hammond1974_x")).read_text() + _UNCERTAINTY)
    err = one_line_error(capsys, ["reliability", "--model", model, "--sobol", "1000000000",
                                   "--rpm", "200:300:2"])
    assert err == "groundres: error: --sobol must be at most 1562500, got 1000000000\n", err


@pytest.mark.parametrize("command", ["sweep", "reliability"])
def test_an_existing_out_that_is_no_netcdf_file_needs_overwrite(command, tmp_path, capsys):
    """``sweep ... --out junk.nc`` (or ``reliability``) over an existing file that is not
    netCDF said "exists and is not a readable netCDF file (did not find a match in any of
    xarray's currently installed IO backends ... installing additional IO dependencies,
    see: https://docs.xarray.dev/...)": a library's advice to install software, for a
    file that is simply not the command's output. It is refused as any other file is:
    give --overwrite to replace it; with --overwrite the command runs (and replaces it)."""
    out = tmp_path / "junk.nc"
    out.write_text("not a netCDF file\n")
    model = tmp_path / "m.toml"
    model.write_text(Path(shipped_model_path("hammond1974_x")).read_text() + _UNCERTAINTY)
    argv = ["sweep", "--example", "tongue1984", "--analysis", "linear", "--grid",
            "nb=0.02,0.04", "--omega", "1:2:2", "--quiet", "--out", out] \
        if command == "sweep" else \
        ["reliability", "--model", model, "--sobol", "0", "--rpm", "200:300:2", "--out", out]
    err = one_line_error(capsys, argv)
    assert err == (f"groundres: error: --out '{out}' exists and is not an output of this "
                   f"command; give --overwrite to replace it\n"), err
    assert out.read_text() == "not a netCDF file\n"
    assert main([str(a) for a in argv] + ["--overwrite"]) == 0, capsys.readouterr().err
    assert out.read_bytes()[:3] in (b"CDF", b"\x89HD")


def test_a_ramp_rate_in_rpm_comes_back_as_typed(capsys):
    """``spinup --rpm-from 200 --rpm-to 201 --rate 10 --json`` printed ``"rate":
    9.999999999999998`` (and ``--rates 10,20`` [9.999999999999998, 19.999999999999996])
    beside speeds that come back as typed (``rad_s_to_rpm``'s snap, s36): the rate went
    to rad/s^2 and back by 30/pi."""
    import json

    argv = ["spinup", "--example", "hammond1974_x", "--nb", "0.02", "--n0", "0.02",
            "--rpm-from", "200", "--rpm-to", "201", "--rate", "10", "--rtol", "1e-3", "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["rate"], out["speed_from"], out["speed_to"]) == (10.0, 200.0, 201.0)


def test_the_main_help_lists_every_exit_status():
    """``groundres --help`` listed 0, 2, 3, 130 and 143, not 141 (the output pipe closed:
    ``groundres ... | head``), which every command's help and the module's docstring
    list, and which ``main`` returns."""
    from groundres.cli import build_parser

    epilog = build_parser().epilog
    for status in ("0 ", "2 ", "3 ", "130 ", "141 ", "143 "):
        assert f"\n  {status}" in epilog, (status, epilog)


@pytest.mark.parametrize("command, cap", [("orbit", "at most 50 speeds"),
                                          ("lco", "at most 400 speeds by hb or el")])
def test_a_speed_cap_is_in_the_help_of_every_unit(command, cap):
    """``orbit --help`` gave "at most 50 speeds" under --omega only; under --rpm and
    --rad-s it said "count in [2, 20000]", and ``orbit --rpm 150:350:51`` was refused."""
    from groundres.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command").choices[command]
    helps = {a.dest: a.help for a in sub._actions}
    for dest in ("omega", "rpm", "rad_s"):
        assert cap in helps[dest], (dest, helps[dest])


def _interrupted_in_a_gc_callback(args):
    """A command whose Ctrl-C lands while a garbage-collector callback runs (as
    distributed's GCDiagnosis does under ``sweep --dask``), then works on for 5 s."""
    import gc
    import signal
    import time

    fired = []

    def callback(phase, info):
        if phase == "start" and not fired:
            fired.append(phase)
            signal.raise_signal(signal.SIGINT)      # its KeyboardInterrupt: "ignored"

    gc.callbacks.append(callback)
    try:
        gc.collect()
    finally:
        gc.callbacks.remove(callback)
    for _ in range(500):
        time.sleep(0.01)
    print("finished")
    return 0


def test_a_ctrl_c_that_a_callback_swallowed_still_interrupts(monkeypatch, capsys):
    """``sweep --dask`` Ctrl-C'd 4-5 s in (near the end of the tongue1984 nb grid) ran on to
    its end, wrote its output, printed "Exception ignored in: <bound method
    GCDiagnosis._gc_callback ...> ... KeyboardInterrupt" and exited 0, in about one run in
    four: the signal's exception was raised inside a gc callback, whose exceptions Python
    only prints. Oracle: the Ctrl-C contract (one line, exit 130, the command stopped:
    nothing more printed)."""
    import groundres.cli.critical as critical

    monkeypatch.setattr(critical, "run", _interrupted_in_a_gc_callback)
    code = main(["critical", "--example", "tongue1984"])
    out, err = capsys.readouterr()
    assert (code, out, err) == (130, "", "groundres: interrupted\n")


def test_a_record_too_short_for_the_model_order_names_the_option(tmp_path, capsys):
    """``identify --data short.csv --max-order 200`` on a record of 100 samples said "...
    too short for model order 200: lower max_order", the Python parameter's name."""
    import math

    record = tmp_path / "short.csv"
    record.write_text("time_s,x_m\n" + "".join(
        f"{0.01 * i!r},{math.exp(-0.01 * i) * math.sin(0.12 * i)!r}\n" for i in range(100)))
    err = one_line_error(capsys, ["identify", "--data", record, "--rpm", "250",
                                   "--max-order", "200", "--bootstrap", "0"])
    assert err.endswith("too short for model order 200: lower --max-order (given 200)\n"), err


_REPORT = """
[report]
spinup = {rpm_from = 150.0, rpm_to = 350.0, rate_rpm_s = 2.0}
reliability = {samples = 2000}
"""


def test_a_fitted_model_file_keeps_its_uncertainty_and_report_tables(tmp_path):
    """``identify --model heli.toml --fit KEY --out fitted.toml`` wrote the model alone:
    the file's ``[uncertainty]`` and ``[report]`` tables were lost, and ``reliability
    --model fitted.toml`` said "[uncertainty]: table is missing". Oracle: the reader, on
    the file written the way identify writes it (``save_model`` with the tables identify
    keeps): the same parsed tables, the same Uncertainty."""
    import groundres as gr
    from groundres.cli.identify import _kept_tables

    source = tmp_path / "heli.toml"
    source.write_text(Path(shipped_model_path("hammond1974_x")).read_text() + _UNCERTAINTY
                      + _REPORT)
    model = gr.load_model(source)
    written = gr.save_model(model, tmp_path / "fitted.toml", tables=_kept_tables(source))
    before, after = (tomllib.loads(Path(p).read_text()) for p in (source, written))
    assert {k: after.get(k) for k in ("uncertainty", "report")} == \
        {k: before[k] for k in ("uncertainty", "report")}
    assert repr(gr.read_uncertainty(written, gr.load_model(written))) == \
        repr(gr.read_uncertainty(source, model)).replace(str(source), str(written))


def test_figures_interrupted_before_a_figure_leaves_no_folder(monkeypatch, tmp_path, capsys):
    """``figures --out new/figs`` Ctrl-C'd while the first figure was computed left the
    empty folder it had created (harness: SIGINT at 3 s and 8 s of ``--only fig12``).
    Oracle: the Ctrl-C contract (no output left behind: the folder was the output)."""
    import groundres.cli.figures as figures

    def interrupted():
        raise KeyboardInterrupt

    monkeypatch.setattr(figures, "paper_figures", lambda: {"fig12": interrupted})
    out = tmp_path / "new" / "figs"
    assert main(["figures", "--out", str(out)]) == 130
    assert capsys.readouterr().err == "groundres: interrupted\n"
    assert list(tmp_path.iterdir()) == []


#: ``python -m groundres ...`` as __main__ runs it (``sys.exit(main())``), with a SIGINT
#: delivered after ``main`` returned, while the interpreter still shuts down
_SIGINT_AFTER_MAIN = """
import signal, sys
from groundres.cli import main
sys.argv = ["groundres", "linear", "--example", "tongue1984", "--omega", "1.5"]
status = main()
signal.raise_signal(signal.SIGINT)
sys.exit(status)
"""


def test_a_ctrl_c_after_the_command_while_python_shuts_down_is_one_line_and_130():
    """``figures --out new/figs --only fig12`` Ctrl-C'd 3 s in, as its figure had just been
    written, died of the signal (status -2, no line): main had restored Python's own
    handler, and the interpreter was still shutting down (matplotlib's, Dask's exit
    handlers). Oracle: the Ctrl-C contract (one line, status 130)."""
    import os
    import subprocess
    import sys

    import groundres

    env = dict(os.environ, PYTHONPATH=str(Path(groundres.__file__).resolve().parents[1]))
    proc = subprocess.run([sys.executable, "-c", _SIGINT_AFTER_MAIN], capture_output=True,
                          text=True, timeout=120, env=env)
    assert (proc.returncode, proc.stderr) == (130, "groundres: interrupted\n"), \
        proc.stderr[-2000:]
    assert proc.stdout.startswith("groundres linear"), proc.stdout
