"""``groundres report --example NAME|--model FILE --out report.html``: one HTML page."""

from __future__ import annotations

import time

import numpy as np

from ..errors import ModelError
from ..io.units import model_summary
from ..validation import check_int
from ._model import add_source_options, source_model
from ._output import emit_json
from ._speeds import parse_range

__all__ = ["register", "run"]

_SPEEDS = (50, 20000)          # the grids' speed count: fewer misses bands, more is slow
_DEFAULT_SPEEDS = 600


def register(sub) -> None:
    p = sub.add_parser("report", help="write a self-contained HTML report of one model")
    add_source_options(p)
    p.add_argument("--out", required=True, metavar="FILE.html", help="the page to write (its folder must exist; checked "
                                                         "before computing)")
    p.add_argument("--rpm", metavar="LO:HI[:N]",
                   help="rotor-speed range of the report in rpm, > 0, LO < HI (a dimensional "
                        "model; default the file's [speeds] rpm); N: the speeds of the grids, "
                        "as --speeds. The report needs a range: one speed R is refused")
    p.add_argument("--rad-s", dest="rad_s", metavar="LO:HI[:N]",
                   help="the same in rad/s")
    p.add_argument("--omega", metavar="LO:HI[:N]",
                   help="the range as omega~ (a nondimensional model, or a helicopter of the "
                        "paper's form)")
    p.add_argument("--speeds", metavar="N",
                   help=f"speeds of the linear / limit-cycle grids, an integer in "
                        f"[{_SPEEDS[0]}, {_SPEEDS[1]}] (default {_DEFAULT_SPEEDS})")
    p.add_argument("--quick", action="store_true",
                   help="fewer checks against the exact answer (3 speeds)")
    p.add_argument("--no-figures", action="store_true", help="tables only (faster)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace an existing file that is not a groundres report")
    p.add_argument("--json", action="store_true", help="print the section status as JSON")
    p.set_defaults(run=run)


def run(args) -> int:
    from ..report.page import write_report

    given = _speed_option(args)
    n_speeds = _n_speeds(args.speeds, given)
    from ..io.files import check_output
    from ..report.page import is_report

    check_output("--out", args.out, (".html", ".htm"), own=is_report,
                 overwrite=args.overwrite)
    model = source_model(args)
    options = dict(n_speeds=n_speeds, figures=not args.no_figures,
                   model_file=getattr(args, "model", None),
                   speed_range=_speed_range(model, given))
    if args.quick:
        options.update(check_speeds=3)
    from ..report.page import SECTIONS
    from ._output import Progress, exit_status

    start = time.perf_counter()
    with Progress("report", len(SECTIONS)) as bar:
        report = write_report(model, args.out, overwrite=args.overwrite,
                              names=("--out", "--overwrite"),
                              progress=lambda key: bar.step(key), **options)
    if args.json:
        emit_json({"command": "report", "model": model_summary(model), "out": args.out}
                  | report.to_dict() | {"elapsed_s": time.perf_counter() - start})
    else:
        states = ", ".join(f"{k}: {v}" for k, v in report.labels().items())
        print(f"{args.out}: {states}")
    return exit_status(report.success, report.message, "report")


def _speed_option(args):
    """``(option name, speeds)`` of ``--rpm``, ``--rad-s`` or ``--omega``, or None.

    The forms of the other commands (``R``, ``LO:HI[:N]``, :func:`parse_omega`); a
    report covers a range, so one speed ``R`` is refused here.
    """
    given = [o for o in ("rpm", "rad_s", "omega") if getattr(args, o, None) is not None]
    if not given:
        return None
    if len(given) > 1:
        raise ModelError("give one of --rpm, --rad-s, --omega")
    name = "--" + given[0].replace("_", "-")
    text = getattr(args, given[0])
    parts = str(text).split(":")
    if len(parts) == 3:         # the report's count range, not the other commands' [2, ...]
        try:
            count = int(parts[2])
        except ValueError:
            raise ModelError(f"{name} count N must be an integer in [{_SPEEDS[0]}, "
                             f"{_SPEEDS[1]}], got {parts[2]!r}") from None
        check_int(f"{name} count N", count, *_SPEEDS)
    values = parse_range(text, default_count=2, name=name)
    if values.size == 1:
        raise ModelError(f"{name} must be a range LO:HI[:N] for the report (it covers a "
                         f"range of speeds), got the one speed {text!r}")
    count = values.size if text.count(":") == 2 else None
    return name, float(values[0]), float(values[-1]), count


def _n_speeds(text, given) -> int:
    """The grids' speed count: ``--speeds``, or the ``N`` of ``LO:HI:N`` (not both)."""
    count = None if given is None else given[3]
    if text is not None and count is not None:
        raise ModelError(f"give the number of speeds once: --speeds {text} or the N of "
                         f"{given[0]} LO:HI:N, not both")
    if count is not None:
        return check_int(f"{given[0]} count N", count, *_SPEEDS)
    if text is None:
        return _DEFAULT_SPEEDS
    try:
        n_speeds = int(text)
    except ValueError:
        raise ModelError(f"--speeds must be an integer in [{_SPEEDS[0]}, {_SPEEDS[1]}], got "
                         f"{text!r}") from None
    return check_int("--speeds", n_speeds, *_SPEEDS)


def _speed_range(model, given):
    """The report's speed range in the model's unit, from ``--rpm``, ``--rad-s`` or
    ``--omega`` (default the model's own)."""
    from ..model.units import rpm_to_rad_s

    if given is None:
        return None
    name, lo, hi, _ = given
    if name != "--omega" and model.units != "SI":
        raise ModelError(f"{name} needs a model in SI units; {model.name!r} is in the paper's "
                         f"scaled units: use --omega")
    if name == "--omega":
        return tuple(float(w) for w in model.from_omega([lo, hi]))
    if name == "--rpm":
        return tuple(float(w) for w in rpm_to_rad_s(np.array([lo, hi])))
    return lo, hi
