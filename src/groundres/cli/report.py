"""``groundres report --example NAME|--model FILE --out report.html``: one HTML page."""

from __future__ import annotations

from ..errors import ModelError
from ._common import check_out_path, emit_json
from .sweep import add_source_options, example_from_args

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("report", help="write a self-contained HTML report of one model")
    add_source_options(p)
    p.add_argument("--out", required=True, metavar="FILE.html", help="the page to write")
    p.add_argument("--speeds", default="600", metavar="N",
                   help="speeds of the linear / limit-cycle grids (default 600)")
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
    example = example_from_args(args)
    options = dict(n_speeds=n_speeds, figures=not args.no_figures,
                   model_file=getattr(args, "model", None))
    if args.quick:
        options.update(df_speeds=3, tau=800.0)
    report = write_report(example, args.out, **options)
    if args.json:
        emit_json(report.to_dict() | {"out": args.out})
    else:
        states = ", ".join(f"{k}: {v}" for k, v in report.status.items())
        print(f"{args.out}: {states}")
    return 0
