"""Ctrl-C and SIGTERM during a long simulation: one line, status 130 / 143.

Oracle: the command-line contract (``groundres --help``, exit statuses): an
interrupted run ends with exit status 130 (SIGINT) or 143 (SIGTERM), one line
on stderr, no traceback, nothing half-computed on stdout, and is not killed by
the signal itself (no core dump: the return code is not negative).
"""

import signal
import subprocess
import sys
import time

import pytest

LONG = [sys.executable, "-m", "groundres", "simulate", "--example", "tongue1984",
        "--omega", "2", "--tau", "1e6"]


SIGNALS = [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")]


def _signal_after(delay, sig, status, word, timeout, env=None):
    """Start the long simulation, send ``sig`` after ``delay`` s; check the one-line exit."""
    proc = subprocess.Popen(LONG, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env)
    time.sleep(delay)
    assert proc.poll() is None, "the simulation ended before the signal"
    proc.send_signal(sig)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail(f"{sig.name} did not stop the simulation within {timeout} s")
    assert proc.returncode == status, (proc.returncode, err)
    assert out == ""
    assert err.count("\n") == 1 and word in err, err
    assert "Traceback" not in err and "Exception" not in err, err


@pytest.fixture(scope="module")
def warm_cache():
    """The same command, short, run first: on a clean clone the kernels are not compiled
    yet, and a signal during a compile takes effect only after it (the next test), which on
    two busy cores took more than this test's 20 s (CI, stop 25)."""
    subprocess.run(LONG[:-1] + ["5"], capture_output=True, timeout=300)


@pytest.mark.parametrize("sig,status,word", SIGNALS)
def test_signal_during_a_long_simulation(sig, status, word, warm_cache):
    _signal_after(3.0, sig, status, word, timeout=20)


@pytest.mark.parametrize("sig,status,word", SIGNALS)
def test_signal_while_the_kernels_compile(sig, status, word, tmp_path):
    """A fresh cache: the signal lands while numba compiles (about 3 s from 1 s on). An
    exception raised in numba's C callbacks was lost ("Exception ignored ...", exit 1);
    the compile is shielded and the signal takes effect right after it."""
    import os

    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    _signal_after(1.8, sig, status, word, timeout=30, env=env)



#: ``python -m`` of this module runs ``groundres linear`` with a ``run`` that raises
#: KeyboardInterrupt inside code run by ``exec`` of a string, where a Ctrl-C during an
#: import lands (dataclasses build their methods so)
_IN_EXEC = """
import sys
from groundres.cli import linear, main
def run(args):
    exec("raise KeyboardInterrupt")
_register = linear.register
def register(sub):
    _register(sub)
    sub.choices["linear"].set_defaults(run=run)
linear.register = register
sys.exit(main(["linear", "--example", "tongue1984"]))
"""


def test_an_interrupt_inside_exec_still_ends_with_130(tmp_path):
    """A SIGINT 0.3 s into ``python -m groundres lco --example hammond1974 --rpm 200`` (while
    the harmonic-balance modules were imported) printed "groundres: interrupted", and then
    the process died of SIGINT (status -2): CPython marks a KeyboardInterrupt that leaves
    exec'd code as unhandled, and a ``python -m`` run then kills itself with SIGINT at exit,
    whatever ``sys.exit`` was given (a script's ``sys.exit`` is kept). Run as ``python -m``
    here for that reason."""
    (tmp_path / "interrupt_in_exec.py").write_text(_IN_EXEC)
    proc = subprocess.run([sys.executable, "-m", "interrupt_in_exec"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 130, (proc.returncode, proc.stderr)
    assert proc.stderr == "groundres: interrupted\n", proc.stderr


def test_a_signal_in_the_interpreter_teardown_is_ignored():
    """As the process's entry point (argv None) the command's last exit handler ignores
    Ctrl-C and SIGTERM: Python restores a handled signal's default action while it frees its
    modules, and a Ctrl-C there killed a finished ``sweep --dask`` (status -2, its output
    already complete) instead of leaving it the command's own status. Property: after the
    exit handlers, registered after the command's start (as Dask's and matplotlib's are),
    both signals are ignored; with argv given (a caller's process) nothing is registered."""
    code = (
        "import atexit, signal, sys\n"
        "from groundres.cli import main\n"
        "sys.argv = ['groundres', '--version']\n"
        "try:\n"
        "    main()\n"
        "except SystemExit:\n"
        "    pass\n"
        "atexit.register(lambda: print('later handler', signal.getsignal(signal.SIGINT) "
        "is signal.SIG_IGN))\n"
        "atexit._run_exitfuncs()\n"
        "print('after', signal.getsignal(signal.SIGINT) is signal.SIG_IGN, "
        "signal.getsignal(signal.SIGTERM) is signal.SIG_IGN)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[-2:] == ["later handler False", "after True True"]
    caller = (
        "import atexit, signal\n"
        "from groundres.cli import main\n"
        "try:\n"
        "    main(['--version'])\n"
        "except SystemExit:\n"
        "    pass\n"
        "atexit._run_exitfuncs()\n"
        "print('after', signal.getsignal(signal.SIGINT) is signal.SIG_IGN)\n")
    out = subprocess.run([sys.executable, "-c", caller], capture_output=True, text=True,
                         timeout=60)
    assert out.stdout.splitlines()[-1] == "after False", out.stderr
