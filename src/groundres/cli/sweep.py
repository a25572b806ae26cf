"""``groundres sweep``: a parameter sweep to netCDF, serial or on Dask, resumable.

    groundres sweep --example tongue1984 --analysis lco --omega 0.5:8:200 \\
        --grid nb=0.02:0.2:10 --grid n0=0.01,0.05 --out results.nc [--dask] \\
        [--scheduler tcp://HOST:PORT] [--workers N]

``--grid`` names are the model's parameters (a helicopter's numeric fields without
units, the paper's groups, ``damper.<parameter>``); the speeds (``--omega``, ``--rpm``,
``--rad-s``) reach the sweep in the model's unit, and the file holds the model's units
whatever unit was typed. With ``--json`` one object: ``command``, ``model``,
``analysis``, ``method``, ``units``, ``speeds`` (the unit typed) with ``speeds_omega``
(and ``speeds_rpm``, ``speeds_rad_s`` for an SI model), ``dims``, ``shape``, ``counts``
(points per status name) and the run's numbers. Rerunning the same command after an
interruption computes only what is missing; stored chunks that are missing, damaged or
without a checksum are computed again (one line on stderr says how many).
``--overwrite`` recomputes everything, also a sweep whose ``OUT.parts`` folder was
deleted. Exit status 3 (one line on stderr) when points failed or their solver did not
succeed; the output is complete and holds each point's status and message.
"""

from __future__ import annotations

import contextlib
import logging
import signal
import sys
import threading

import numpy as np

from ..errors import ModelError
from ..io.units import Units, model_summary
from ..status import Status
from ..studies.cluster import MAX_WORKERS
from ..validation import check_distinct, check_int, split_items
from ._model import add_source_options, int_option, parse_float, source_model
from ._output import check_store_path, emit_json
from ._speeds import add_speed_options, speeds_from_args, typed_unit

__all__ = ["register", "run", "parse_grid", "quiet_on_signals"]

#: speeds by default for an analysis costing at least _SLOW_COST s a point (as groundres lco)
_SLOW_DEFAULT, _SLOW_COST = 12, 0.1


def parse_grid(items) -> list:
    """``["nb=0.02:0.2:10", "n0=0.01,0.05"]`` -> ``[("nb", array), ("n0", array)]``."""
    grid = []
    for item in items or ():
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name or not text.strip():
            raise ModelError(f"--grid must be NAME=lo:hi:count or NAME=v1,v2,..., got {item!r}")
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ModelError(f"--grid {name} range must be lo:hi:count, got {text!r}")
            lo, hi = (parse_float(f"--grid {name}", p) for p in parts[:2])
            if not hi > lo:
                raise ModelError(f"--grid {name} range must have lo < hi, got {text!r}")
            try:
                count = int(parts[2])
            except ValueError:
                raise ModelError(f"--grid {name} count must be an integer >= 2, "
                                 f"got {parts[2]!r}") from None
            values = np.linspace(lo, hi, check_int(f"--grid {name} count", count, 2, 100_000))
        else:
            values = np.array([parse_float(f"--grid {name}", v)
                               for v in split_items(f"--grid {name}", text)])
            check_distinct(f"--grid {name}", values.tolist(), text)
        grid.append((name, values))
    return grid


def register(sub) -> None:
    p = sub.add_parser("sweep", help="sweep model parameters and rotor speed to netCDF")
    add_source_options(p)
    p.add_argument("--analysis", required=True, metavar="NAME",
                   help="linear (the critical root), lco (every limit cycle), simulation "
                        "(the simulated steady state), junction (the branch junction: the "
                        "paper's form only)")
    add_speed_options(p, help_extra="; default: the model's range, 200 speeds (12 for an "
                                    "analysis of about a second a point: lco by equivalent "
                                    "linearisation, simulation)")
    p.add_argument("--grid", action="append", metavar="NAME=VALUES",
                   help="a swept model parameter as lo:hi:count (count in [2, 100000]) or "
                        "v1,v2,...; repeatable (the points are the product of the grids). "
                        "NAME: a model parameter: the paper's epsilon, nu0, n0, nb, pb0, "
                        "kappa, n_blades, damper.<parameter>; a helicopter's numeric fields "
                        "without units (gear_stiffness, lag_damper, ...); a wrong name lists "
                        "them")
    p.add_argument("--out", required=True, metavar="FILE.nc",
                   help="netCDF output; its chunks are stored in FILE.nc.parts as they finish "
                        "(kept afterwards), so the same command resumes an interrupted sweep "
                        "and a rerun of a finished one computes nothing")
    p.add_argument("--chunk-size", metavar="N", help="points per chunk, an integer >= 1 "
                                                     "(default: automatic)")
    p.add_argument("--dask", action="store_true", help="run on a local Dask cluster")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="run on this running Dask scheduler instead of a local cluster")
    p.add_argument("--workers", metavar="N", help="workers of the local cluster, an integer "
                                                  f"in [1, {MAX_WORKERS}] (default: CPUs)")
    p.add_argument("--overwrite", action="store_true", help="discard an existing output and "
                   "recompute (also when its OUT.parts folder is gone)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print a JSON summary")
    p.set_defaults(run=run)


@contextlib.contextmanager
def quiet_on_signals():
    """Ctrl-C or SIGTERM first silences logging, then interrupts as it would have: an
    interrupted Dask client and a LocalCluster closed with tasks in flight log
    tracebacks (tornado callbacks, closed comms) above the cluster's ``silence_logs``,
    and the interrupted run's stderr must stay one line (the process ends right after).
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}

    def quietly(signum, frame):
        handler = previous[signum]
        if handler != signal.SIG_IGN:
            logging.disable(logging.CRITICAL)
            if callable(handler):
                handler(signum, frame)      # raises KeyboardInterrupt (or the CLI's SIGTERM one)
            raise KeyboardInterrupt

    for sig in previous:
        signal.signal(sig, quietly)
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def run(args) -> int:
    from ..studies.analyses import get_analysis
    from ..studies.run import run_sweep
    from ..studies.spec import make_spec

    check_store_path(args.out, args.overwrite)
    model = source_model(args)
    analysis = get_analysis(args.analysis)
    units = Units(model, typed_unit(args, model))
    speeds = None
    if analysis.uses_speed:
        slow = analysis.cost_for(model) >= _SLOW_COST
        speeds = speeds_from_args(args, model, default_count=_SLOW_DEFAULT if slow else 200)
    elif args.omega or args.rpm or args.rad_s:
        raise ModelError(f"--analysis {args.analysis} does not depend on the rotor speed; "
                         f"drop --omega/--rpm/--rad-s (sweep it with --grid)")
    grid = parse_grid(args.grid)
    solved = [name for name, _ in grid if name in analysis.solves_for]
    if solved:
        raise ModelError(f"--analysis {args.analysis} solves for {solved[0]} (the blade "
                         f"damping at the junction): a grid over it gives the same answer "
                         f"at every value; drop --grid {solved[0]}")
    spec = make_spec(model, args.analysis, speeds, grid)
    chunk_size = int_option("chunk-size", args.chunk_size, 1)
    workers = int_option("workers", args.workers, 1, MAX_WORKERS)
    if args.scheduler and workers is not None:
        raise ModelError("--workers applies to a local cluster, not to --scheduler")
    if args.scheduler is not None:
        from ..studies.cluster import check_scheduler
        check_scheduler(args.scheduler, "--scheduler")
    options = dict(chunk_size=chunk_size, progress=not args.quiet, overwrite=args.overwrite)
    if args.dask or args.scheduler or workers is not None:
        from ..studies.cluster import dask_client
        with quiet_on_signals(), dask_client(args.scheduler, workers) as client:
            result = run_sweep(spec, args.out, client=client, **options)
    else:
        result = run_sweep(spec, args.out, **options)
    if result.message:
        print(f"groundres sweep: warning: {result.message}", file=sys.stderr)
    if args.json:
        out = {"command": "sweep", "model": model_summary(model), "analysis": spec.analysis,
               "method": analysis.method(model), "units": units.block()}
        if speeds is not None:
            out |= units.speed_keys(speeds, key="speeds")
        emit_json(out | {"dims": list(result.dataset["status"].dims),
                         "shape": list(spec.shape)} | result.to_dict()
                  | {"elapsed_s": result.elapsed})
    else:
        missing = result.counts.get("interrupted", 0)
        print(f"{args.out}: {spec.n_points} points, {result.computed_chunks} chunks "
              f"computed, {result.skipped_chunks} already done, {result.failed_points} without "
              f"success" + (f", {missing} not computed (rerun the command to complete)"
                            if missing else ""))
    return _failures(result)


def _failures(result) -> int:
    """Exit status 3 (one line on stderr) when points failed or their solver did not succeed.

    The sweep is complete and stored either way: each point's status and message are
    in the output.
    """
    if not result.failed_points:
        return 0
    ds = result.dataset
    first = next((f"{s.code}: {m}" for s, m in zip(ds["status"].values.ravel(),
                                                   ds["message"].values.ravel())
                  if not s.success and s.code != "interrupted"), "")
    counts = ", ".join(f"{n} {code}" for code, n in result.counts.items()
                       if code not in ("success", "interrupted")
                       and not Status.from_code(code).success)
    print(f"groundres sweep: {result.failed_points} points without success ({counts}; status "
          f"and message stored per point); first: {first[:160]}", file=sys.stderr)
    return 3
