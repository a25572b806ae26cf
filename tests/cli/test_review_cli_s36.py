"""Command-line review (s36): defects found by a new user's runs, one test each.

Oracle: the command-line contract of README.md and ``groundres --help`` ("exit
status"): Ctrl-C ends any command with exit status 130 and the one line
"groundres: interrupted" on stderr, never a traceback; bad input exits 2 with one line
naming the option (or file and key), its value and the allowed range.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import groundres

from .conftest import one_line_error, uncertainty_table

#: the source tree of the groundres under test (the one imported here)
SRC = str(Path(groundres.__file__).resolve().parents[1])

#: ``python -m groundres linear --example tongue1984`` (as runpy runs it: the package is
#: imported first, then its ``__main__``), with a SIGINT delivered the moment numpy is
#: first imported, deterministically in place of a Ctrl-C 0.1-0.35 s after the start.
#: "converted": the KeyboardInterrupt becomes an ImportError, as numpy's C extension
#: turns it when the signal lands while it imports ``datetime`` (PyCapsule_Import).
_SIGINT_IN_NUMPY_IMPORT = """
import runpy, signal, sys
MODE = sys.argv[1]
fired = []
class Interrupt:
    def find_spec(self, name, path=None, target=None):
        if name == "numpy" and not fired:
            fired.append(name)
            if MODE == "plain":
                signal.raise_signal(signal.SIGINT)
            try:
                signal.raise_signal(signal.SIGINT)
            except KeyboardInterrupt:
                raise ImportError('PyCapsule_Import could not import module "datetime"')
        return None
sys.meta_path.insert(0, Interrupt())
sys.argv = ["groundres", "linear", "--example", "tongue1984"]
runpy.run_module("groundres", run_name="__main__", alter_sys=True)
"""


@pytest.mark.parametrize("mode", ["plain", "converted"])
def test_a_ctrl_c_while_numpy_imports_is_one_line_and_130(mode):
    """``python -m groundres ...`` Ctrl-C'd 0.1-0.35 s after the start printed a traceback
    from numpy's import (status -2 or 1): ``import groundres`` loaded numpy (the model
    classes were imported eagerly) before the command line could catch anything; and
    a SIGINT that numpy's import turned into an ImportError was no interrupt to it (the
    except clause that named numpy's LinAlgError imported numpy again, a second
    traceback)."""
    env = dict(os.environ, PYTHONPATH=SRC)
    proc = subprocess.run([sys.executable, "-c", _SIGINT_IN_NUMPY_IMPORT, mode],
                          capture_output=True, text=True, timeout=60, env=env)
    assert (proc.returncode, proc.stderr, proc.stdout) == \
        (130, "groundres: interrupted\n", ""), proc.stderr[-2000:]


_UNCERTAINTY = uncertainty_table(16)


def test_reliability_overwrite_without_out_is_refused(tmp_path, capsys):
    """``reliability --model M --overwrite`` without ``--out`` ran the study and ignored
    ``--overwrite`` (it discards the chunks stored for ``--out``; nothing is stored
    without it): an option that does not apply, accepted silently."""
    from groundres.io.reader import shipped_model_path

    model = tmp_path / "m.toml"
    model.write_text(Path(shipped_model_path("hammond1974")).read_text() + _UNCERTAINTY)
    err = one_line_error(capsys, ["reliability", "--model", str(model), "--overwrite",
                                   "--sobol", "0", "--rpm", "200:300:2"])
    assert "--overwrite" in err and "--out" in err, err


#: ``python -m groundres linear --example tongue1984`` with a SIGINT delivered as the
#: command line's package (groundres.cli) is first imported, after the package itself
_SIGINT_IN_CLI_IMPORT = """
import runpy, signal, sys
fired = []
class Interrupt:
    def find_spec(self, name, path=None, target=None):
        if name == "groundres.cli" and not fired:
            fired.append(name)
            signal.raise_signal(signal.SIGINT)
        return None
sys.meta_path.insert(0, Interrupt())
sys.argv = ["groundres", "linear", "--example", "tongue1984"]
runpy.run_module("groundres", run_name="__main__", alter_sys=True)
"""


def test_a_ctrl_c_while_the_command_line_loads_is_one_line_and_130():
    """A SIGINT while ``groundres/__main__.py`` imported ``groundres.cli`` (before
    ``main`` could catch it) printed a KeyboardInterrupt traceback and died of the signal
    (status -2): about one Ctrl-C in twenty at 0.1-0.2 s on a loaded machine."""
    env = dict(os.environ, PYTHONPATH=SRC)
    proc = subprocess.run([sys.executable, "-c", _SIGINT_IN_CLI_IMPORT], capture_output=True,
                          text=True, timeout=60, env=env)
    assert (proc.returncode, proc.stderr, proc.stdout) == \
        (130, "groundres: interrupted\n", ""), proc.stderr[-2000:]


def test_an_empty_model_path_is_shown_in_its_message(capsys):
    """``linear --model ""`` said "groundres: error: : model file not found": the value
    typed, empty, vanished from the one line; it is quoted now."""
    err = one_line_error(capsys, ["linear", "--model", ""])
    assert err == "groundres: error: '': model file not found\n", err
    err = one_line_error(capsys, ["identify", "--data", ""])        # a record's path too
    assert err == "groundres: error: '': a record must be a .csv or .nc file\n", err


@pytest.mark.parametrize("command", ["simulate", "identify"])
def test_an_existing_output_is_replaced_with_overwrite(command, tmp_path, capsys):
    """``simulate --save rec.csv`` over an existing file (its own record of an earlier run
    too) and ``identify --fit .. --out m.toml`` over an existing one said "exists and is
    not an output of this command; give --overwrite to replace it", and neither command
    had ``--overwrite`` ("unrecognized arguments"): the file could not be replaced. With
    it the output check passes (identify then stops at its missing record, exit 2)."""
    from groundres.cli import main

    target = tmp_path / ("rec.csv" if command == "simulate" else "m.toml")
    target.write_text("keep me\n")
    option = "--save" if command == "simulate" else "--out"
    argv = ["simulate", "--example", "hammond1974", "--rpm", "260", "--tau", "30",
            "--save", str(target)] if command == "simulate" else \
        ["identify", "--data", str(tmp_path / "missing.csv"), "--rpm", "260", "--example",
         "hammond1974", "--fit", "lag_damper_N_m_s_per_rad", "--out", str(target)]
    assert main(argv) == 2
    assert "give --overwrite" in capsys.readouterr().err
    code = main(argv + ["--overwrite"])
    err = capsys.readouterr().err
    assert option not in err and "unrecognized" not in err, err
    if command == "simulate":
        assert code in (0, 3) and target.read_text().startswith("# groundres record"), err
    else:
        assert code == 2 and "missing.csv" in err and target.read_text() == "keep me\n", err


def test_a_plot_path_over_a_file_that_is_not_a_png_names_no_missing_option(tmp_path,
                                                                          capsys):
    """``linear --plot x.png`` over an existing file that is not a PNG said "give
    --overwrite to replace it"; no command has ``--overwrite`` for ``--plot``."""
    target = tmp_path / "x.png"
    target.write_text("not a picture\n")
    err = one_line_error(capsys, ["linear", "--example", "hammond1974", "--rpm", "260",
                                   "--plot", str(target)])
    assert "--plot" in err and "x.png" in err and "--overwrite" not in err, err
    assert "remove it or name another file" in err, err
