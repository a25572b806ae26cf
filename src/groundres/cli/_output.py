"""Where a command's output goes and in what form: output paths checked early, JSON, figures."""

from __future__ import annotations

import json
import math
import os
import sys

import numpy as np

from ..errors import ModelError

__all__ = [
    "exit_status",
    "Progress",
    "check_plot_path",
    "check_store_path",
    "check_out_folder",
    "save_figure",
    "jsonable",
    "emit_json",
]


def check_out_folder(option: str, path) -> None:
    """ModelError unless ``path`` is a folder, or can be created as one."""
    if not str(path).strip():
        raise ModelError(f"{option} must name a folder, got {path!r}")
    probe = os.path.abspath(path)
    while not os.path.exists(probe):
        probe = os.path.dirname(probe)
    if not os.path.isdir(probe):
        raise ModelError(f"{option} must be a folder or a new path, got {path!r} "
                         f"({probe!r} is a file)")
    from ..io.files import probe_folder

    probe_folder(option, probe)


def _is_png(path) -> bool:
    with open(path, "rb") as fh:
        return fh.read(8) == b"\x89PNG\r\n\x1a\n"


def check_plot_path(path) -> None:
    """ModelError unless ``path`` is None or may be written as a ``.png`` figure
    (:func:`groundres.io.files.check_output`: a PNG is replaced, nothing else is; no
    command has an ``--overwrite`` for it)."""
    from ..io.files import check_output

    check_output("--plot", path, (".png",), own=_is_png, overwrite_option=None)


def check_store_path(path, overwrite: bool = False) -> None:
    """ModelError unless ``path`` is None or may hold a netCDF store: never a device, a FIFO
    or a folder; an existing netCDF file is judged by the store itself (resumed when it is
    this run's, refused otherwise unless ``--overwrite``), any other file is refused
    unless ``--overwrite`` (the store's own message was xarray's, which told the user to
    install IO backends for a file that is no netCDF at all)."""
    from ..io.files import check_output, is_netcdf

    check_output("--out", path, (".nc",), own=is_netcdf, overwrite=overwrite)


def save_figure(fig, path: str, dpi: int = 120) -> None:
    """Write a matplotlib figure (non-interactive backend) and close it; through a temporary
    file, so that an interrupted write leaves no partial PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..io.files import replacing

    try:
        with replacing(path) as tmp:
            fig.savefig(tmp, dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)


def jsonable(obj):
    """Convert numpy scalars/arrays and non-finite floats (-> None) for JSON."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, complex):
        return {"re": jsonable(obj.real), "im": jsonable(obj.imag)}
    return obj


def emit_json(obj, stream=None) -> None:
    """Print one JSON object on stdout (non-finite numbers become null)."""
    stream = sys.stdout if stream is None else stream
    stream.write(json.dumps(jsonable(obj), allow_nan=False) + "\n")


def exit_status(success: bool, message: str, command: str = "") -> int:
    """0, or 3 with one line on stderr naming what failed (the result is printed on stdout
    all the same)."""
    if success:
        return 0
    where = f"{command}: " if command else ""
    print(f"groundres: {where}{message}".replace("\n", " "), file=sys.stderr)
    return 3


class Progress:
    """One line of progress on stderr while a long command runs, only when stderr is a
    terminal; cleared (not left as a second line) when done or interrupted."""

    def __init__(self, command: str, total: int):
        self.command, self.total, self.done = command, int(total), 0
        self.on = self.total > 1 and hasattr(sys.stderr, "isatty") and sys.stderr.isatty()

    def step(self, what: str = "") -> None:
        self.done += 1
        if self.on:
            sys.stderr.write(f"\r\033[Kgroundres {self.command}: {self.done}/{self.total}"
                             f"{' ' + what if what else ''}")
            sys.stderr.flush()

    def clear(self) -> None:
        if self.on:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.clear()
        return False
