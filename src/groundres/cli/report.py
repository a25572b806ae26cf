"""``groundres report --example NAME|--model FILE --out report.html``: one HTML page."""

from __future__ import annotations

from ..errors import ModelError
from ._common import check_out_path, emit_json
from .sweep import add_source_options, example_from_args

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("report", help="write a self-contained HTML report of one model")
    add_source_options(p)
    p.add_argument("--out", required=True, metavar="FILE.html", help="the page to write (its folder must exist; checked "
                                                         "before computing)")
    p.add_argument("--rpm", metavar="LO:HI",
                   help="rotor-speed range of the report in rpm (a dimensional model; default "
                        "the file's [speeds] rpm)")
    p.add_argument("--rad-s", dest="rad_s", metavar="LO:HI",
                   help="the same in rad/s (> 0, LO < HI)")
    p.add_argument("--omega", metavar="LO:HI",
                   help="the range as omega~ (a nondimensional model, or a helicopter of the "
                        "paper's form)")
    p.add_argument("--speeds", default="600", metavar="N",
                   help="speeds of the linear / limit-cycle grids, an integer in "
                        "[50, 20000] (default 600)")
    p.add_argument("--quick", action="store_true",
                   help="fewer check simulations (3 speeds, 800 time units)")
    p.add_argument("--no-figures", action="store_true", help="tables only (faster)")
    p.add_argument("--json", action="store_true", help="print the section status as JSON")
    p.set_defaults(run=run)


def run(args) -> int:
    from ..report.page import write_report

    try:
        n_speeds = int(args.speeds)
    except ValueError:
        raise ModelError(f"--speeds must be an integer in [50, 20000], got {args.speeds!r}") \
            from None
    if not 50 <= n_speeds <= 20000:
        raise ModelError(f"--speeds must be an integer in [50, 20000], got {n_speeds}")
    check_out_path("--out", args.out, (".html", ".htm"))
    example = _with_range(example_from_args(args), args)
    options = dict(n_speeds=n_speeds, figures=not args.no_figures,
                   model_file=getattr(args, "model", None))
    if args.quick:
        options.update(df_speeds=3, tau=800.0)
    report = write_report(example, args.out, **options)
    if args.json:
        emit_json(report.to_dict() | {"out": args.out})
    else:
        states = ", ".join(f"{k}: {v}" for k, v in report.labels().items())
        print(f"{args.out}: {states}")
    return 0


def _with_range(example, args):
    """The example with the speed range of ``--rpm``, ``--rad-s`` or ``--omega``."""
    from dataclasses import replace

    from ..model.units import rad_s_to_rpm, rpm_to_rad_s
    from ._common import parse_omega

    given = [o for o in ("rpm", "rad_s", "omega") if getattr(args, o, None) is not None]
    if not given:
        return example
    if len(given) > 1:
        raise ModelError("give one of --rpm, --rad-s, --omega")
    name = given[0]
    values = parse_omega(getattr(args, name), default_count=2, name=name.replace("_", "-"))
    if values.size != 2:
        raise ModelError(f"--{name.replace('_', '-')} must be a range LO:HI for the report, "
                         f"got {getattr(args, name)!r}")
    lo, hi = float(values[0]), float(values[-1])
    heli = example.helicopter
    if name == "omega":
        if heli is None:
            return replace(example, omega_range=(lo, hi))
        if example.model is None:
            raise ModelError("--omega needs the paper's form; give --rpm or --rad-s for "
                             "this helicopter")
        rpm = tuple(float(rad_s_to_rpm(heli.omega_rad_s(w))) for w in (lo, hi))
    else:
        if heli is None:
            raise ModelError(f"--{name.replace('_', '-')} needs a dimensional model (a "
                             f"helicopter in SI units); this one is nondimensional: use --omega")
        rpm = (lo, hi) if name == "rpm" else tuple(float(rad_s_to_rpm(w)) for w in (lo, hi))
    omega = tuple(float(heli.omega_tilde(rpm_to_rad_s(r))) for r in rpm)
    return replace(example, rpm_range=rpm, omega_range=omega, general=example.general)
