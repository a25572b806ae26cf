"""Command line: ``groundres <command> ...``.

Each command lives in its own module ``groundres.cli.<command>`` with two
functions, ``register(subparsers)`` and ``run(args) -> int``. Bad input
(:class:`~groundres.errors.ModelError`, or an option argparse cannot parse)
ends with exit status 2 and one line on stderr, before anything is printed on
stdout. A solver that cannot answer exits 3 (its result, when there is one,
still printed); Ctrl-C exits 130 and SIGTERM 143, each with one line. A reader
that closes stdout early (``groundres ... | head``) ends the command quietly with 141.
"""

from __future__ import annotations

import argparse
import atexit
import importlib
import re
import signal
import sys
import threading
import warnings

from ..errors import ConvergenceError, ModelError
from ..numerics.threads import single_blas_thread

__all__ = ["main", "COMMANDS"]

COMMANDS = ("linear", "lco", "critical", "simulate", "orbit", "figures", "sweep", "report",
            "reliability", "spinup", "design", "identify")

#: examples shown at the end of each command's --help (tests/cli check that they parse)
EXAMPLES = {
    "linear": ("groundres linear --example tongue1984 --json",
               "groundres linear --example hammond1974 --rpm 50:400:351 --plot coleman.png",
               "groundres linear --epsilon 0.04 --nu0 0.25 --n0 0.025 --nb 0.04 --omega 0.2:6"),
    "lco": ("groundres lco --example tongue1984 --omega 0.5:8 --json",
            "groundres lco --example hammond1974_hydraulic --rpm 260 --json"),
    "critical": ("groundres critical --example tongue1984 --json",
                 "groundres critical --epsilon 0.04 --nu0 0.25 --n0 0.025",
                 "groundres critical --epsilon 0.04 --nu0 0.25 --n0 0.05 --exact --json"),
    "simulate": ("groundres simulate --example tongue1984 --omega 1.5 --init lco:upper --json",
                 "groundres simulate --example hammond1974_lagdampers --rpm 260 --json",
                 "groundres simulate --example hammond1974_hydraulic --rpm 260 --init "
                 "x=0.01,lag2=3 --equations blades --plot sim.png"),
    "orbit": ("groundres orbit --example tongue1984 --omega 1.5:3.5:5",
              "groundres orbit --example hammond1974_hydraulic --rpm 260 --json"),
    "figures": ("groundres figures --out figs", "groundres figures --out figs --only fig12"),
    "sweep": ("groundres sweep --example tongue1984 --analysis lco --grid nb=0.02:0.2:10 "
              "--out r.nc",
              "groundres sweep --example tongue1984 --analysis linear --grid n0=0.01,0.05 "
              "--out r.nc --dask   (rerun the same command to resume)"),
    "report": ("groundres report --example tongue1984 --out report.html",
               "groundres report --example hammond1974_hydraulic --rpm 150:330 --out h.html "
               "--quick"),
    "reliability": ("groundres reliability --model heli.toml --samples 4096 --out rel.nc",
                    "groundres reliability --model heli.toml --samples 10000 --dask --json",
                    "groundres reliability --model heli.toml --samples 256 --rpm 180:260:5 "
                    "--disturbance 0.02 --bound 0.03 --out risk.nc"),
    "design": ("groundres design --example hammond1974",
               "groundres design --model heli.toml --rpm 150:350 --json",
               "groundres design --example hammond1974 --only lag,margin --json"),
    "identify": ("groundres identify --data run250.csv --json",
                 "groundres identify --data lags.csv --rpm 250 --plot modes.png",
                 "groundres identify --data r200.csv r250.csv --model heli.toml --fit "
                 "lag_damper_N_m_s_per_rad --out heli_fitted.toml --json"),
    "spinup": ("groundres spinup --example tongue1984 --omega-from 0.8 --omega-to 2 --rate 1e-3 "
               "--json",
               "groundres spinup --example hammond1974_hydraulic --rpm-from 150 --rpm-to 330 "
               "--rate 5 --plot spin.png"),
}


EXIT_STATUSES = """exit status:
  0    ok
  2    bad input (one line on stderr naming the option or file key, its value and range),
       or a file that could not be read or written
  3    a solver could not answer (the result, when there is one, is still printed)
  130  interrupted (Ctrl-C)
  141  the reader of the output left (groundres ... | head)
  143  terminated (SIGTERM)"""


class _UsageError(Exception):
    pass


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised where Ctrl-C would be: the same clean unwinding, status 143."""


#: the signals (SIGINT, SIGTERM) received during this command: C code may turn the
#: exception a handler raises into another (numpy's import, interrupted while its
#: extension imports ``datetime``, raises ImportError), which is still the signal's exit
_received: list = []


def _on_sigterm(signum, frame):
    _received.append(signum)
    raise _Terminated


def _on_sigint(signum, frame):
    _received.append(signum)
    raise KeyboardInterrupt


#: Numerical failures a kernel may raise on input that passed validation (an
#: overflow, a singular matrix): the solver could not answer, status 3. numpy's error
#: only where numpy is loaded: importing it here, where its import may just have failed
#: (interrupted), raised again inside the except clause.
def _numerical_errors() -> tuple:
    linalg = getattr(sys.modules.get("numpy"), "linalg", None)
    return (ArithmeticError,) + ((linalg.LinAlgError,) if hasattr(linalg, "LinAlgError")
                                 else ())


#: argparse takes only ``-5`` and ``-.5`` for negative numbers, so ``--rate -1e-3`` or
#: ``--n0 -1e-3`` died as "expected one argument"; with the exponent forms, and lists and
#: ranges that start with one (``--lag-dampers -1,2,3,4``, ``--rpm -200:300``), the value
#: reaches the range check, which names the parameter and the allowed range.
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?"
                              r"([,:][-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)*$")


class _Once:
    """An option's action that refuses a second occurrence: argparse keeps the last one
    silently (``--damper cubic:... --damper linear:...`` ran the linear law). Options meant
    to accumulate (``action="append"``, ``"count"``) do not take it."""

    def __call__(self, parser, namespace, values, option_string=None):
        given = getattr(parser, "_given", None)
        if option_string is not None and given is not None:
            shown = _shown(option_string, values)
            if self in given:
                both = f" ({given[self]}, then {shown})" if values not in (None, []) else ""
                raise argparse.ArgumentError(self, f"given more than once{both}; give it once")
            given[self] = shown
        super().__call__(parser, namespace, values, option_string)


def _shown(option_string, values) -> str:
    if values is None or values == []:
        return option_string
    items = values if isinstance(values, list) else [values]
    return " ".join([option_string] + [repr(v) for v in items])


#: the actions that store one value (or flag): every option of every command takes them
#: unless it names another action
_ONCE_ACTIONS = {name: type(f"_{cls.__name__.lstrip('_')}Once", (_Once, cls), {})
                 for name, cls in (("store", argparse._StoreAction),
                                   ("store_const", argparse._StoreConstAction),
                                   ("store_true", argparse._StoreTrueAction),
                                   ("store_false", argparse._StoreFalseAction))}


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line and exit status 2, which reads
    ``-1e-3`` as a (negative) number, not as an option, and which refuses an option given
    twice unless it accumulates (:class:`_Once`)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER
        for name, cls in _ONCE_ACTIONS.items():
            self.register("action", name, cls)
        self.register("action", None, _ONCE_ACTIONS["store"])

    def parse_known_args(self, args=None, namespace=None):
        self._given = {}            # action -> how it was first given, for this parse
        return super().parse_known_args(args, namespace)

    def error(self, message):  # noqa: D401 - argparse API
        raise _UsageError(f"{self.prog}: error: {message}")


def build_parser() -> argparse.ArgumentParser:
    from .. import __version__

    parser = _Parser(prog="groundres", description=(
        "Helicopter ground resonance with nonlinear dampers (Tongue 1984 and beyond)."),
        epilog="examples:\n  groundres linear --example hammond1974 --json\n"
               "  groundres simulate --help\n\n" + EXIT_STATUSES,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"groundres {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
        command = sub.choices[name]
        command.formatter_class = argparse.RawDescriptionHelpFormatter
        command.epilog = ("examples:\n" + "\n".join(f"  {e}" for e in EXAMPLES[name]) +
                          "\n\nexit status: 0 done, 2 bad input, 3 the solver could not "
                          "answer, 130 interrupted, 141 output pipe closed, 143 terminated")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``groundres`` console script; returns the exit status.

    With ``argv`` None (the process's entry point: the console script, ``python -m
    groundres``) a Ctrl-C or SIGTERM after the command, while the interpreter shuts down,
    ends the process at once with its one line and status (130, 143); with ``argv``
    given, the caller's signal handlers are restored as they were."""
    previous = {}
    del _received[:], _swallowed[:]
    hook = sys.unraisablehook
    if threading.current_thread() is threading.main_thread():
        if argv is None:
            # the exit handlers run last-registered first: this one, registered before
            # the command imports Dask or matplotlib, runs after theirs
            atexit.register(_ignore_signals_in_teardown)
        previous[signal.SIGTERM] = signal.signal(signal.SIGTERM, _on_sigterm)
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:   # not ignored
            previous[signal.SIGINT] = signal.signal(signal.SIGINT, _on_sigint)
        sys.unraisablehook = _unraisable(hook)
    try:
        status = _main(argv)
        if _swallowed and status not in (130, 143):     # its exception lost on the way
            return _signalled(_swallowed[0])
        return status
    finally:
        sys.unraisablehook = hook
        for timer in _redeliveries:
            timer.cancel()
        del _redeliveries[:]
        for sig, handler in previous.items():
            # as the process's entry point (argv None: the console script, python -m), the
            # command is done but the interpreter still has to shut down (matplotlib's,
            # Dask's exit handlers): a Ctrl-C there died of the signal (status -2, no line)
            signal.signal(sig, handler if argv is not None else _after_the_command)


def _ignore_signals_in_teardown() -> None:
    """The last exit handler: Ctrl-C and SIGTERM ignored while the interpreter frees its
    modules. Python restores the default action of a signal it handled there, so a Ctrl-C
    in that last part of the shutdown (the command's output complete, its status set) killed
    the process: status -2 instead of the command's own (``sweep --dask``, 2 of 2 tries
    at the end of a 6 s sweep)."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_IGN)


def _after_the_command(signum, frame):
    """A signal after the command ended, while the interpreter shuts down: its one line and
    status at once (the command's output is complete and flushed)."""
    import os

    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    _signalled(signum)
    try:
        sys.stderr.flush()
    except (OSError, ValueError):
        pass
    os._exit(143 if signum == signal.SIGTERM else 130)


#: signals whose exception a callback swallowed (below), and the timers delivering them
#: again
_swallowed: list = []
_redeliveries: list = []


def _unraisable(previous):
    """A ``sys.unraisablehook`` for the command's run. A signal handled while Python runs a
    callback whose exceptions it only prints (a garbage-collector callback: distributed's
    GCDiagnosis, busy while a ``sweep --dask`` cluster works) lost its KeyboardInterrupt:
    the command ran on to its end, exit 0, a traceback on stderr. Such an exception is not
    printed; its signal is delivered again from a timer thread, to land in the command's
    own code (and the exit status is the signal's even when the command ends first)."""
    def hook(unraisable):
        exc_type = unraisable.exc_type
        if exc_type is None or not issubclass(exc_type, KeyboardInterrupt):
            return previous(unraisable)
        import os

        signum = signal.SIGTERM if issubclass(exc_type, _Terminated) else signal.SIGINT
        _swallowed.append(signum)
        timer = threading.Timer(0.05, os.kill, (os.getpid(), signum))
        timer.daemon = True
        _redeliveries.append(timer)
        timer.start()
    return hook


def _main(argv) -> int:
    parser = args = None
    try:
        parser = build_parser()
        argv = sys.argv[1:] if argv is None else list(argv)
        if not argv:
            parser.print_usage(sys.stderr)
            print(f"groundres: error: give a command: {', '.join(COMMANDS)} "
                  f"(groundres COMMAND --help)", file=sys.stderr)
            return 2
        args = parser.parse_args(argv)
        with warnings.catch_warnings():
            # numpy's overflow/invalid-value warnings are several lines each; the
            # result (or the status-3 line) already says what went wrong
            warnings.simplefilter("ignore", RuntimeWarning)
            # small dense problems solved many times: one BLAS thread is the fast setting
            # (groundres.numerics.threads)
            return int(single_blas_thread(args.run)(args) or 0)
    except (_UsageError, ModelError) as exc:
        if isinstance(exc, _UsageError):
            text = str(exc)
        else:
            from ._speeds import restated       # the speeds of the message in the unit typed
            text = f"groundres: error: {restated(exc, args)}"
        print(text.replace("\n", " "), file=sys.stderr)
        return 2
    except ConvergenceError as exc:
        print(f"groundres: solver failed: {exc}".replace("\n", " "), file=sys.stderr)
        return 3
    except _Terminated:
        return _signalled(signal.SIGTERM)
    except KeyboardInterrupt:
        return _signalled(signal.SIGINT)
    except _numerical_errors() as exc:
        print(f"groundres: solver failed: {type(exc).__name__}: {exc}".replace("\n", " "),
              file=sys.stderr)
        return 3
    except BrokenPipeError:     # the reader of stdout left (``groundres ... | head``): quietly
        _stdout_to_devnull()
        return 141              # 128 + SIGPIPE, what a shell reports for a broken pipe
    except OSError as exc:      # a file that could not be read or written after the checks
        where = f" {exc.filename!r}" if exc.filename else ""
        print(f"groundres: error: could not access{where}: {exc.strerror or exc}"
              .replace("\n", " "), file=sys.stderr)
        return 2
    except Exception:
        if not _received:
            raise
        return _signalled(_received[-1])     # a signal's exception that became another


def _signalled(signum) -> int:
    """One line and the exit status of a command ended by ``signum``: 143 for SIGTERM,
    130 for SIGINT (Ctrl-C)."""
    if signum == signal.SIGTERM:
        print("groundres: terminated", file=sys.stderr)
        return 143
    _caught_keyboard_interrupt()
    print("groundres: interrupted", file=sys.stderr)
    return 130


def _caught_keyboard_interrupt() -> None:
    """Tell CPython the KeyboardInterrupt was handled. One that leaves code run by ``exec``
    of a string, as dataclasses build their methods on import (a Ctrl-C in the first second
    of a command lands there), is marked unhandled, and at the exit of ``python -m
    groundres`` the interpreter then kills itself with SIGINT (status -2, not 130) though it
    was caught here; an ``exec`` of a string that runs to its end clears the mark
    (CPython's ``run_eval_code_obj``)."""
    exec("pass")


def _stdout_to_devnull() -> None:
    """Point stdout at /dev/null, so that flushing it at exit raises nothing more."""
    import os

    try:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
