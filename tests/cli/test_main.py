"""The command-line frame: every command registered; bad input is one line, exit 2.

Oracle: the issue texts (issues 2-5) fix the command names and the contract for
bad input (exit status 2, one line on stderr naming the parameter, nothing on
stdout, no traceback).
"""

import importlib
import subprocess
import sys

import pytest

from groundres.cli import COMMANDS, main


@pytest.mark.parametrize("name", COMMANDS)
def test_every_command_module_exists(name):
    module = importlib.import_module(f"groundres.cli.{name}")
    assert callable(module.register) and callable(module.run)


@pytest.mark.parametrize("argv,fragment", [
    (["linear", "--epsilon", "1.5", "--nu0", "0.3", "--n0", "0.02", "--nb", "0.04",
      "--omega", "1"], "epsilon must be in (0, 1), got 1.5"),
    (["lco", "--epsilon", "0.04", "--nu0", "0.3", "--n0", "-1", "--nb", "0.04",
      "--omega", "1"], "n0 must be in [0, inf), got -1"),
    (["critical", "--epsilon", "nan", "--nu0", "0.3"], "epsilon must be a finite number"),
    (["linear", "--example", "tongue1984", "--omega", "3:1"], "lo < hi"),
    (["linear", "--example", "nope", "--omega", "1"], "example must be one of"),
    (["lco", "--example", "tongue1984", "--omega", "1", "--damper", "spring"],
     "damper law must be one of"),
    (["simulate", "--example", "tongue1984", "--omega", "1", "--bogus"], "unrecognized"),
    # a negative number in exponent form reaches the range check of any command (argparse
    # alone reads "-1e-3" as an option and says "expected one argument")
    (["lco", "--epsilon", "0.04", "--nu0", "0.3", "--n0", "-1e-3", "--nb", "0.04",
      "--omega", "1"], "n0 must be in [0, inf), got -0.001"),
    # and so does a list or a range that starts with one ("expected one argument")
    (["linear", "--example", "hammond1974", "--rpm", "260", "--lag-dampers", "-1,2,3,4"],
     "--lag-dampers[1] (N m s/rad) must be in [0, inf), got -1"),
    (["linear", "--example", "hammond1974", "--rpm", "-200:300"],
     "--rpm lower end must be in (0, inf), got -200"),
    # a speed beyond the engines' range is named by the option typed, in its unit (it was
    # "speed must be in (0, 100000], got 1.0472e+06", in rad/s, from inside the solver)
    (["lco", "--example", "hammond1974_failed", "--rpm", "1e7"],
     "--rpm must be at most 954929 (100000 rad/s"),
    (["simulate", "--example", "tongue1984", "--omega", "1e9"], "--omega must be at most"),
    # an empty or repeated list item was taken silently (a start from rest, the last of
    # two values, a part or grid point computed twice, no fit at all)
    (["simulate", "--example", "tongue1984", "--omega", "1.5", "--init", ""],
     "init must name at least one NAME=VALUE"),
    (["simulate", "--example", "hammond1974", "--rpm", "260", "--init", ","],
     "init must name at least one NAME=VALUE"),
    (["lco", "--example", "tongue1984", "--omega", "1.5", "--damper", "quadratic:g=1,g=3"],
     "--damper g: given twice"),
    (["design", "--example", "hammond1974", "--only", "lag,lag"], "--only names a part twice"),
    (["sweep", "--example", "tongue1984", "--analysis", "linear", "--grid", "nb=0.02,0.02",
      "--out", "unused.nc"], "--grid nb gives a value twice"),
    # figures has no test file of its own: a figure named twice was written twice
    (["figures", "--out", "unused_figs", "--only", "fig4,fig4"],
     "--only names a figure twice: 'fig4,fig4'"),
    (["identify", "--data", "unused.csv", "--example", "hammond1974", "--fit",
      "gear_damping_N_s_per_m,gear_damping_N_s_per_m"], "--fit names a key twice"),
    (["identify", "--data", "unused.csv", "--example", "hammond1974", "--fit", ""],
     "--fit must name at least one model-file key"),
    # the option typed, not the model's field (it said blade_damping)
    (["lco", "--example", "tongue1984", "--n-blades", "3", "--blade-damping",
      "0.04,0.04,0.04,0.04", "--omega", "1.5"],
     "--blade-damping must have 3 values (one per blade, --n-blades), got 4"),
    (["simulate", "--example", "hammond1974", "--rpm", "260", "--save", "x.txt"],
     "--save must name a .csv or .nc file"),
    # an empty item of a list was dropped: five lag dampers read as four, a grid point lost
    (["lco", "--example", "hammond1974", "--rpm", "260", "--lag-dampers",
      "4000,,4000,4000,4000"], "--lag-dampers has an empty item"),
    (["sweep", "--example", "tongue1984", "--analysis", "linear", "--grid", "nb=0.02,",
      "--out", "unused.nc"], "--grid nb has an empty item"),
    (["spinup", "--example", "tongue1984", "--omega-from", "1", "--omega-to", "2",
      "--rates", "1e-2,,1e-1"], "--rates has an empty item"),
    # Python's float('1_0') and int('1_0') are 10: an underscore was read as a digit
    # separator, so --omega 1_0 analysed omega~ 10 (oracle: no groundres number has one)
    (["linear", "--example", "tongue1984", "--omega", "1_0"],
     "--omega must be a real number, got '1_0'"),
    (["linear", "--example", "tongue1984", "--n-blades", "1_0", "--omega", "1"],
     "--n-blades must be an integer in [2, 100], got '1_0'"),
    # the range of an unbounded end is LARGE (1e12), and says so as a range: it read
    # "(0, inf) and at most 1e+12 in magnitude"
    (["linear", "--example", "tongue1984", "--omega", "1e300"],
     "--omega must be in (0, 1e+12], got 1e+300"),
    # a NaN damper names its blade as a negative one does (it said --lag-dampers alone)
    (["linear", "--example", "hammond1974", "--rpm", "260", "--lag-dampers", "0,nan,1,1"],
     "--lag-dampers[2] must be a finite number, got 'nan'"),
    # the rest state at a constant speed never moves: it was reported "decayed" (exit 0)
    # inside the unstable band
    (["simulate", "--example", "tongue1984", "--omega", "1.5", "--init", "x=0"],
     "is the rest state, an equilibrium"),
])
def test_bad_input_is_one_line_and_status_2(argv, fragment, capsys):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.count("\n") == 1 and fragment in err
    assert "Traceback" not in err


def test_console_entry_point_runs_as_module():
    proc = subprocess.run([sys.executable, "-m", "groundres", "--help"], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 0
    for name in COMMANDS:
        assert name in proc.stdout


def test_model_file_gives_the_same_answer_as_the_example(capsys):
    """--model FILE.toml and --example NAME name the same helicopter (shipped file)."""
    import json

    from groundres.io.reader import shipped_model_path

    path = str(shipped_model_path("hammond1974_x"))
    results = []
    for source in (["--model", path], ["--example", "hammond1974_x"]):
        assert main(["linear", *source, "--blade-damping", "0,0.154,0.154,0.154",
                     "--omega", "1.2:1.9:30", "--json"]) == 0
        results.append(json.loads(capsys.readouterr().out))
    assert results[0]["unstable_bands"] == results[1]["unstable_bands"]
    assert results[0]["unstable_bands"]          # one damper failed: a band exists
    lo, hi = results[0]["unstable_bands_rpm"][0]
    assert 150 < lo < hi < 210                   # Hammond, one damper failed: ~160-201 rpm


def test_example_and_model_together_are_refused(capsys):
    assert main(["lco", "--example", "tongue1984", "--model", "x.toml", "--omega", "1"]) == 2
    assert "not both" in capsys.readouterr().err


def test_every_help_example_parses():
    import shlex

    from groundres.cli import COMMANDS, EXAMPLES, build_parser

    parser = build_parser()
    assert set(EXAMPLES) == set(COMMANDS)
    for name in COMMANDS:
        assert EXAMPLES[name], name
        for text in EXAMPLES[name]:
            argv = shlex.split(text.split("   (")[0])[1:]
            args = parser.parse_args(argv)
            assert args.command == name


def test_every_option_has_help_naming_its_default():
    """Issue 9, part 6: every option has help text; an option with a default states it."""
    import argparse

    from groundres.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, parser in sub.choices.items():
        for action in parser._actions:
            if "-h" in action.option_strings:
                continue
            where = f"{name} {action.option_strings}"
            assert action.help and action.help != argparse.SUPPRESS, where
            if action.default not in (None, False):
                assert "default" in action.help and str(action.default) in action.help, where


def _one_value(action) -> list:
    if action.nargs == 0:
        return []
    return [str(next(iter(action.choices)))] if action.choices else ["1"]


def test_every_option_given_twice_is_refused_unless_it_accumulates(capsys):
    """argparse kept the last of a repeated option silently (``--damper cubic:...
    --damper linear:...`` ran the linear law). Oracle: the bad-input contract of this
    module (exit 2, one line naming the option, nothing on stdout), for every option of
    every command walked from the parser itself; and ``action="append"`` (sweep's --grid)
    still collecting each occurrence."""
    import argparse

    from groundres.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    checked = 0
    for name, command in sub.choices.items():
        for action in command._actions:
            if not action.option_strings or action.nargs == argparse.SUPPRESS or isinstance(
                    action, (argparse._HelpAction, argparse._AppendAction)):
                continue
            opt = action.option_strings[-1]
            once = [opt] + _one_value(action)
            assert main([name] + once + once) == 2, (name, opt)
            out, err = capsys.readouterr()
            assert out == "" and err.count("\n") == 1, (name, opt, err)
            assert f"{opt}: given more than once" in err, (name, opt, err)
            checked += 1
    assert checked > 100
    assert main(["lco", "--example", "tongue1984", "--omega", "1.5", "--damper",
                 "quadratic:g=1", "--damper", "linear:c=0.1"]) == 2
    assert ("argument --damper: given more than once (--damper 'quadratic:g=1', then "
            "--damper 'linear:c=0.1'); give it once") in capsys.readouterr().err
    args = parser.parse_args(["sweep", "--example", "tongue1984", "--analysis", "linear",
                              "--grid", "nb=0.02,0.04", "--grid", "n0=0.01,0.02",
                              "--out", "r.nc"])
    assert args.grid == ["nb=0.02,0.04", "n0=0.01,0.02"]


def test_example_help_lists_every_shipped_example(capsys):
    from groundres.io.reader import EXAMPLES

    for command in ("linear", "sweep"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        text = " ".join(capsys.readouterr().out.split())
        assert all(name in text for name in EXAMPLES), command


def test_unwritable_folder_is_refused_before_computing(tmp_path, monkeypatch, capsys):
    """A read-only folder (os.access says no: as root, only a read-only mount does, so the
    check is exercised by making os.access say so)."""
    import os

    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, **kw: False if os.path.samefile(
        p, tmp_path) and mode == os.W_OK else real(p, mode, **kw))
    out = tmp_path / "r.html"
    assert main(["report", "--example", "tongue1984", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "writable" in err[0] and not out.exists()


def test_write_failure_after_the_checks_is_one_line(tmp_path, monkeypatch, capsys):
    """Disk full (or the folder gone) while writing: exit 2, one line, no traceback."""
    import errno

    import matplotlib.figure

    def full(*_a, **_k):
        raise OSError(errno.ENOSPC, "No space left on device", str(tmp_path / "x.png"))

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", full)
    code = main(["linear", "--example", "tongue1984", "--omega", "0.5:3:20", "--plot",
                 str(tmp_path / "x.png")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "No space left" in err[0]


def test_a_closed_output_pipe_ends_quietly():
    """Oracle: the shell's convention for ``cmd | head`` (128 + SIGPIPE = 141, nothing on
    stderr): the reader closes the pipe before the command writes its 110 kB of JSON."""
    proc = subprocess.Popen([sys.executable, "-m", "groundres", "linear", "--example",
                             "tongue1984", "--json"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 141 and err == ""

