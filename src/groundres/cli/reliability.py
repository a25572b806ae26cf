"""``groundres reliability``: the probability of ground resonance with uncertain parameters.

    groundres reliability --model heli.toml --samples 4096 [--method qmc|mc] [--seed S] \\
        [--rpm|--rad-s|--omega LO:HI[:N]] [--confidence 0.95] [--interval wilson] [--sobol N] \\
        [--disturbance D --bound B [--coordinate x]] \\
        [--dask [--workers N]] [--out FILE.nc [--overwrite]] [--json]

The model file's ``[uncertainty]`` table names the uncertain parameters and the
lag-damper failure probability (:mod:`groundres.studies.uncertainty`,
docs/reliability.md). Speeds default to the file's range, 36 speeds (9 with
``--disturbance``), in the unit typed (``--rpm``, ``--rad-s`` for a model in SI
units, ``--omega`` for any); the samples, method and seed default to the table's
(else 1024 samples, qmc, seed 0). ``--disturbance D --bound B`` also estimates the
probability that a disturbance of amplitude D of the fuselage coordinate ends on a
limit cycle above B (or grows without one), from each sample's limit cycles (the
paper's polynomial where the model has the paper's form, milliseconds; else
equivalent linearisation, about 0.4 s per sample and speed): metres (degrees for
roll and pitch) for a helicopter, the paper's scaled x~ for a nondimensional file.
With ``--out`` the run is resumable: the same command after an interruption
computes only the missing chunks; the chunks stay in ``FILE.nc.parts`` after the
run (the same command again computes nothing). ``--json`` prints one object:
``command``, ``model``, ``method`` (the sampling), ``units``, ``speeds`` (the unit
typed) with ``speeds_omega`` (and ``speeds_rpm``, ``speeds_rad_s`` for an SI model),
``probability_unstable``, ``confidence_interval`` (``lower``, ``upper``),
``convergence`` (``n``, ``estimate``, ``low``, ``high``) and
``convergence_per_speed``, ``samples``, ``sobol`` (per parameter ``first`` and
``total`` order), ``limit_cycle`` (``probability``, ``confidence_interval``,
``disturbance``, ``bound``, ``unit``, ``method``), ``status`` and more.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from ..errors import ModelError
from ..io.units import Units, model_summary
from ..studies.cluster import MAX_WORKERS
from ..validation import MAX_SEED
from ._model import int_option, parse_float
from ._output import check_store_path, emit_json, exit_status
from ._speeds import add_speed_options, speeds_from_args, typed_unit

__all__ = ["register", "run"]

_DEFAULT_SPEEDS, _DEFAULT_SPEEDS_LC = 36, 9


def register(sub) -> None:
    p = sub.add_parser("reliability", help="probability of instability with uncertain "
                                           "parameters (the file's [uncertainty] table)")
    p.add_argument("--model", required=True, metavar="FILE", help="TOML model file with an "
                                                                 "[uncertainty] table "
                                                                 "(docs/reliability.md)")
    p.add_argument("--samples", metavar="N", help="number of samples, an integer >= 1 "
                                                  "(default: the file's, else 1024; a power of "
                                                  "two for qmc)")
    p.add_argument("--method", choices=("qmc", "mc"), help="scrambled Sobol' (qmc) or Monte "
                                                           "Carlo (mc) (default: the file's, "
                                                           "else qmc)")
    p.add_argument("--seed", metavar="S",
                   help=f"integer seed in [0, {MAX_SEED}] (default: the file's, else 0)")
    add_speed_options(p, help_extra="; default: the file's [speeds], 36 speeds, 9 with "
                                    "--disturbance")
    p.add_argument("--confidence", metavar="C", default="0.95",
                   help="confidence level of the intervals, in (0, 1) (default 0.95)")
    p.add_argument("--interval", choices=("wilson", "clopper-pearson"), default="wilson",
                   help="binomial confidence interval of the probabilities (default wilson)")
    p.add_argument("--sobol", metavar="N", default="256",
                   help="base sample count of the Sobol' indices: 0 (none) or an integer >= 16, "
                        "a power of two preferred (default 256)")
    g = p.add_argument_group("limit cycles above a bound (a model with nonlinear elements)")
    g.add_argument("--disturbance", metavar="D", help="amplitude of the initial disturbance "
                   "of the fuselage coordinate, > 0: m (deg for roll, pitch) for a helicopter, "
                   "x~ for a nondimensional file; needs --bound")
    g.add_argument("--bound", metavar="B", help="limit-cycle amplitude counted as too large, "
                   "> 0, in the unit of --disturbance")
    g.add_argument("--coordinate", metavar="NAME", help="fuselage coordinate of --disturbance "
                   "and --bound (default x)")
    g.add_argument("--cycle-method", choices=("auto", "polynomial", "hb", "el"),
                   help="how each sample's limit cycles are found: auto (default: the "
                        "paper's polynomial where the model has the paper's form, else "
                        "harmonic balance), polynomial, hb (harmonic balance), el "
                        "(equivalent linearisation)")
    p.add_argument("--chunk-size", metavar="N", help="samples per chunk, an integer >= 1 "
                                                     "(default 1024; with --disturbance, "
                                                     "32 / speeds)")
    p.add_argument("--dask", action="store_true", help="run the chunks on a local Dask cluster")
    p.add_argument("--workers", metavar="N", help="workers of the local cluster, an integer "
                                                  f"in [1, {MAX_WORKERS}] (default: CPUs)")
    p.add_argument("--out", metavar="FILE.nc",
                   help="netCDF output; each finished chunk is stored in FILE.nc.parts, so the "
                        "same command resumes an interrupted run; the folder is kept after "
                        "the run (the same command again computes nothing; delete it to free "
                        "the space)")
    p.add_argument("--overwrite", action="store_true", help="discard stored chunks of another run")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _sobol(text) -> int:
    from ..studies.reliability import MAX_VALUES, check_sobol_samples

    try:
        value = int(text)
    except ValueError:
        value = text
    value = check_sobol_samples(value, "--sobol")
    # the study's own bound, checked here: it named "sobol_samples", after a --dask
    # cluster had started
    if value > MAX_VALUES // 64:
        raise ModelError(f"--sobol must be at most {MAX_VALUES // 64}, got {value}")
    return value


def _limit_cycle(args, model):
    """The :class:`LimitCycleBound` of ``--disturbance``/``--bound`` (None without them)."""
    from ..studies.cycle_risk import LimitCycleBound

    given = [o for o in ("disturbance", "bound") if getattr(args, o) is not None]
    if not given:
        for option, value in (("coordinate", args.coordinate),
                              ("cycle-method", args.cycle_method)):
            if value is not None:
                raise ModelError(f"--{option} needs --disturbance and --bound, got "
                                 f"--{option} {value!r} alone")
        return None
    if len(given) == 1:
        other = "bound" if given[0] == "disturbance" else "disturbance"
        raise ModelError(f"--{given[0]} needs --{other} (both amplitudes of the limit-cycle "
                         f"question)")
    coordinate = args.coordinate or "x"
    names = list(model.fuselage.names)
    if coordinate not in names:
        raise ModelError(f"--coordinate must be one of {names}, got {coordinate!r}")
    unit = _unit(model, coordinate)
    values = []
    for option in ("disturbance", "bound"):
        value = parse_float(f"--{option}", getattr(args, option))
        if not value > 0.0:
            raise ModelError(f"--{option} must be > 0 ({unit}), got {value:g}")
        values.append(math.radians(value) if unit == "deg" else value)
    return LimitCycleBound(*values, coordinate=coordinate,
                           method=args.cycle_method or "auto")


def _unit(model, coordinate) -> str:
    if model.units != "SI":
        return "x~"
    return "deg" if coordinate in ("roll", "pitch") else "m"


def run(args) -> int:
    import warnings

    from ..io.reader import load_model
    from ..studies.reliability import reliability
    from ..studies.uncertainty import read_uncertainty

    check_store_path(args.out, args.overwrite)
    if args.overwrite and args.out is None:
        raise ModelError("--overwrite discards the chunks stored for --out FILE.nc: it needs "
                         "--out (without it nothing is stored)")
    model = load_model(args.model)
    uncertainty = read_uncertainty(args.model, model)
    limit_cycle = _limit_cycle(args, model)
    units = Units(model, typed_unit(args, model))
    speeds = speeds_from_args(args, model, default_count=_DEFAULT_SPEEDS if limit_cycle is None
                              else _DEFAULT_SPEEDS_LC)
    samples = int_option("samples", args.samples, 1)
    seed = int_option("seed", args.seed, 0, MAX_SEED)
    seed = seed if seed is not None else (uncertainty.seed if uncertainty.seed is not None
                                          else 0)
    confidence = parse_float("--confidence", args.confidence)
    if not 0.0 < confidence < 1.0:
        raise ModelError(f"--confidence must be in (0, 1), got {confidence:g}")
    options = dict(samples=samples, method=args.method, seed=seed, confidence=confidence,
                   interval=args.interval, sobol_samples=_sobol(args.sobol),
                   chunk_size=int_option("chunk-size", args.chunk_size, 1), out=args.out,
                   overwrite=args.overwrite, limit_cycle=limit_cycle)
    workers = int_option("workers", args.workers, 1, MAX_WORKERS)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)       # power of two: said in --help
        if args.dask or workers is not None:
            from ..studies.cluster import dask_client
            from .sweep import quiet_on_signals

            with quiet_on_signals(), dask_client(None, workers) as client:
                result = reliability(model, uncertainty, speeds, client=client, **options)
        else:
            result = reliability(model, uncertainty, speeds, **options)
    if result.store_message:
        print(f"groundres reliability: warning: {result.store_message}", file=sys.stderr)
    if args.json:
        emit_json(_json(result, model, units))
    else:
        _summary(result, model, units)
    return exit_status(result.success, result.message, "reliability")


def _json(result, model, units) -> dict:
    out = {"command": "reliability", "model": model_summary(model), "method": result.method,
           "units": units.block()} | units.speed_keys(result.speeds, key="speeds")
    out |= {k: v for k, v in result.to_dict().items() if k not in ("speeds", "units", "name")}
    out["elapsed_s"] = result.elapsed
    lc = out["limit_cycle"]
    if lc is not None:
        lc.pop("speed")
        if _unit(model, lc["coordinate"]) == "deg":
            lc |= {"disturbance_deg": math.degrees(lc["disturbance"]),
                   "bound_deg": math.degrees(lc["bound"])}
    return out


def _summary(result, model, units) -> None:
    unit, show = units.speed_unit, units.speed(result.speeds)
    any_ = result.anywhere
    level = f"{100 * result.confidence:g}% {result.interval}"
    print(f"groundres reliability: {result.n} samples ({result.method}), {show.size} speeds, "
          f"{unit} {show[0]:.6g}..{show[-1]:.6g}; status {result.status.code}")
    print(f"P(unstable somewhere) = {any_.estimate:.4g}  [{any_.low:.4g}, {any_.high:.4g}] "
          f"({level})")
    k = int(np.argmax(result.probability))
    print(f"largest P(unstable) = {result.probability[k]:.4g}  [{result.lower[k]:.4g}, "
          f"{result.upper[k]:.4g}] at {unit} {show[k]:.6g}")
    lc = result.limit_cycle
    columns = [("unstable somewhere", result.convergence),
               (f"unstable at {unit} {show[k]:.4g}", result.convergence_per_speed.column(k))]
    if lc is not None:
        j = int(np.nanargmax(np.nan_to_num(lc.probability, nan=-1.0)))
        u = _unit(model, lc.coordinate)
        scale = math.degrees if u == "deg" else float
        print(f"P(disturbance {scale(lc.disturbance):.4g} {u} in {lc.coordinate} ends on a "
              f"limit cycle above {scale(lc.bound):.4g} {u}), largest = "
              f"{lc.probability[j]:.4g}  [{lc.lower[j]:.4g}, {lc.upper[j]:.4g}] at {unit} "
              f"{show[j]:.6g} (limit cycles by {lc.method})")
        columns.append((f"limit cycle at {unit} {show[j]:.4g}", lc.convergence.column(j)))
    if result.sobol is not None and result.sobol.success:
        print("Sobol' indices of the peak growth rate (first, total):")
        for row in sorted(result.sobol.rows(), key=lambda r: -r["ST"]):
            print(f"  {row['name']}: {row['S1']:.3f}, {row['ST']:.3f}")
    _convergence_table(columns, level)
    if not result.success:
        print(result.message)
    if result.out:
        print(f"written: {result.out}")


def _convergence_table(columns, level) -> None:
    """``N`` and, per probability, the estimate +- the half-width of its interval."""
    print(f"convergence with the sample count (estimate +- half-width of the {level} "
          f"interval):")
    width = [max(len(title), 19) for title, _ in columns]
    print(("  " + f"{'N':>7}  " + "  ".join(f"{t:<{w}}" for (t, _), w in zip(columns, width)))
          .rstrip())
    for i, n in enumerate(columns[0][1].sizes):
        cells = [f"{c.estimates[i]:.4g} +- {c.half_width[i]:.2g}" if np.isfinite(
            c.estimates[i]) else "-" for _, c in columns]
        print(("  " + f"{n:>7}  " + "  ".join(f"{t:<{w}}" for t, w in zip(cells, width)))
              .rstrip())
