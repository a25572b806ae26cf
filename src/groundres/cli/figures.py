"""``groundres figures --out DIR``: the paper's figures as PNG files."""

from __future__ import annotations

import importlib
import os

from ..errors import ModelError
from ..validation import check_distinct, split_items
from ._output import check_out_folder, emit_json, save_figure

__all__ = ["register", "run", "paper_figures"]


#: the plot modules that hold paper figures (``PAPER_FIGURES``)
AREAS = ("linear", "lco", "sim")


def paper_figures() -> dict:
    """Every figure builder of ``groundres.plots.<area>.PAPER_FIGURES``, by name."""
    figures = {}
    for area in AREAS:
        try:
            module = importlib.import_module(f"groundres.plots.{area}")
        except ModuleNotFoundError as exc:
            if exc.name != f"groundres.plots.{area}":
                raise
            continue
        figures.update(getattr(module, "PAPER_FIGURES", {}))
    return figures


def register(sub) -> None:
    p = sub.add_parser("figures", help="write the paper's figures as PNG files")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="output folder (created if missing; existing figures are replaced)")
    p.add_argument("--only", metavar="NAMES", help="comma-separated subset of the paper's "
                                                   "figures, e.g. fig4,fig9 (default: all)")
    p.add_argument("--dpi", default="120", metavar="DPI",
                   help="resolution, an integer in [30, 600] (default 120)")
    p.add_argument("--json", action="store_true", help="print the written files as JSON")
    p.set_defaults(run=run)


def run(args) -> int:
    import matplotlib

    matplotlib.use("Agg")

    builders = paper_figures()
    names = list(builders)
    if args.only is not None:          # "--only ''" names nothing: refused, not "all"
        names = split_items("--only", args.only) if args.only.strip() else []
        if not names:
            raise ModelError(f"--only must name figures among {sorted(builders)}, "
                             f"got {args.only!r}")
        unknown = [n for n in names if n not in builders]
        if unknown:
            raise ModelError(f"--only must name figures among {sorted(builders)}, "
                             f"got {unknown[0]!r}")
        check_distinct("--only", names, args.only, "names a figure")
    try:
        dpi = int(args.dpi)
    except ValueError:
        raise ModelError(f"--dpi must be an integer in [30, 600], got {args.dpi!r}") from None
    if not 30 <= dpi <= 600:
        raise ModelError(f"--dpi must be an integer in [30, 600], got {dpi}")
    check_out_folder("--out", args.out)
    created = _missing_folders(args.out)
    os.makedirs(args.out, exist_ok=True)
    written = {}
    try:
        for name in names:
            fig = builders[name]()
            path = os.path.join(args.out, f"{name}.png")
            save_figure(fig, path, dpi=dpi)
            written[name] = path
            if not args.json:
                print(path)
    except BaseException:       # Ctrl-C before a figure was written left an empty folder
        _remove_empty(created)
        raise
    if args.json:
        emit_json({"command": "figures", "out": args.out, "dpi": dpi, "figures": written,
                   "status": "success", "success": True})
    return 0


def _missing_folders(path) -> list:
    """The folders ``os.makedirs(path)`` creates, deepest first."""
    missing, probe = [], os.path.abspath(path)
    while not os.path.exists(probe):
        missing.append(probe)
        probe = os.path.dirname(probe)
    return missing


def _remove_empty(folders) -> None:
    """Remove ``folders`` (deepest first) while they are empty: the ones this run created."""
    for folder in folders:
        try:
            os.rmdir(folder)
        except OSError:         # not empty (a figure was written), or gone
            return
