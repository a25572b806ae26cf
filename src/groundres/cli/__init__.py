"""Command line: ``groundres <command> ...``.

Each command lives in its own module ``groundres.cli.<command>`` with two
functions, ``register(subparsers)`` and ``run(args) -> int``. Bad input
(:class:`~groundres.errors.ModelError`, or an option argparse cannot parse)
ends with exit status 2 and one line on stderr, before anything is printed on
stdout.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import ConvergenceError, ModelError

__all__ = ["main", "COMMANDS"]

COMMANDS = ("linear", "lco", "critical", "simulate", "orbit", "figures", "sweep", "report", "reliability", "spinup")


class _UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line and exit status 2."""

    def error(self, message):  # noqa: D401 - argparse API
        raise _UsageError(f"{self.prog}: error: {message}")


def build_parser() -> argparse.ArgumentParser:
    from .. import __version__

    parser = _Parser(prog="groundres", description=(
        "Helicopter ground resonance with nonlinear dampers (Tongue 1984 and beyond)."))
    parser.add_argument("--version", action="version", version=f"groundres {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``groundres`` console script; returns the exit status."""
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        return int(args.run(args) or 0)
    except (_UsageError, ModelError) as exc:
        text = str(exc) if isinstance(exc, _UsageError) else f"groundres: error: {exc}"
        print(text.replace("\n", " "), file=sys.stderr)
        return 2
    except ConvergenceError as exc:
        print(f"groundres: solver failed: {exc}".replace("\n", " "), file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("groundres: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
