"""``groundres reliability``: the probability of ground resonance with uncertain parameters.

    groundres reliability --model heli.toml --samples 4096 [--method qmc|mc] [--seed S] \\
        [--rpm LO:HI[:N]] [--confidence 0.95] [--interval wilson] [--sobol N] \\
        [--dask [--workers N]] [--out FILE.nc [--overwrite]] [--json]

The model file's ``[uncertainty]`` table names the uncertain parameters and the
lag-damper failure probability (:mod:`groundres.studies.uncertainty`,
docs/index.md). Speeds default to the file's range, 36 speeds (``--rpm`` for a
helicopter, ``--omega`` for a nondimensional file); the samples, method and seed
default to the table's (else 1024 samples, qmc, seed 0). With ``--out`` the run
is resumable: the same command after an interruption computes only the missing
chunks. ``--json`` prints one object: ``rpm``, ``probability_unstable``,
``confidence_interval`` (``lower``, ``upper``), ``samples``, ``method``,
``sobol`` (per parameter ``first`` and ``total`` order), ``status`` and more.
"""

from __future__ import annotations

import sys

import numpy as np

from ..errors import ModelError
from ._common import check_out_path, emit_json, int_option, parse_float, parse_omega

__all__ = ["register", "run"]

_DEFAULT_SPEEDS = 36


def register(sub) -> None:
    p = sub.add_parser("reliability", help="probability of instability with uncertain "
                                           "parameters (the file's [uncertainty] table)")
    p.add_argument("--model", required=True, metavar="FILE", help="TOML model file with an "
                                                                 "[uncertainty] table "
                                                                 "(docs/index.md)")
    p.add_argument("--samples", metavar="N", help="number of samples, an integer >= 1 "
                                                  "(default: the file's, else 1024; a power of "
                                                  "two for qmc)")
    p.add_argument("--method", choices=("qmc", "mc"), help="scrambled Sobol' (qmc) or Monte "
                                                           "Carlo (mc) (default: the file's, "
                                                           "else qmc)")
    p.add_argument("--seed", metavar="S", help="integer seed >= 0 (default: the file's, else 0)")
    p.add_argument("--rpm", metavar="LO:HI[:N]", help="rotor speeds, rpm > 0 (a helicopter; "
                                                      "default: the file's [speeds])")
    p.add_argument("--omega", metavar="LO:HI[:N]", help="speeds omega~ > 0 (a nondimensional "
                                                        "file; default: the file's [speeds])")
    p.add_argument("--confidence", metavar="C", default="0.95",
                   help="confidence level of the intervals, in (0, 1) (default 0.95)")
    p.add_argument("--interval", choices=("wilson", "clopper-pearson"), default="wilson",
                   help="binomial confidence interval of the probabilities (default wilson)")
    p.add_argument("--sobol", metavar="N", default="256",
                   help="base sample count of the Sobol' indices (0: none; default 256)")
    p.add_argument("--chunk-size", metavar="N", default="1024", help="samples per chunk, an "
                                                                             "integer >= 1 "
                                                                             "(default 1024)")
    p.add_argument("--dask", action="store_true", help="run the chunks on a local Dask cluster")
    p.add_argument("--workers", metavar="N", help="workers of the local cluster, an integer "
                                                  ">= 1 (default: CPUs)")
    p.add_argument("--out", metavar="FILE.nc",
                   help="netCDF output; chunks are kept in FILE.nc.parts until done, so the "
                        "same command resumes an interrupted run")
    p.add_argument("--overwrite", action="store_true", help="discard stored chunks of another run")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _speeds(args, example):
    from ..model.units import rpm_to_rad_s

    if example.helicopter is not None:
        if args.omega is not None:
            raise ModelError("--omega is for a nondimensional file; give --rpm for a "
                             "helicopter")
        text = args.rpm or "{!r}:{!r}".format(*example.rpm_range)
        return np.asarray(rpm_to_rad_s(parse_omega(text, default_count=_DEFAULT_SPEEDS,
                                                   name="rpm")))
    if args.rpm is not None:
        raise ModelError("--rpm needs a helicopter file; this one is nondimensional: "
                         "give --omega")
    text = args.omega or "{!r}:{!r}".format(*example.omega_range)
    return parse_omega(text, default_count=_DEFAULT_SPEEDS, name="omega")


def run(args) -> int:
    import warnings

    from ..io import load_model
    from ..studies.reliability import reliability
    from ..studies.uncertainty import read_uncertainty

    check_out_path("--out", args.out, (".nc",))
    example = load_model(args.model)
    uncertainty = read_uncertainty(args.model, example)
    speeds = _speeds(args, example)
    samples = int_option("samples", args.samples, 1)
    seed = int_option("seed", args.seed, 0)
    seed = seed if seed is not None else (uncertainty.seed if uncertainty.seed is not None
                                          else 0)
    confidence = parse_float("--confidence", args.confidence)
    if not 0.0 < confidence < 1.0:
        raise ModelError(f"--confidence must be in (0, 1), got {confidence:g}")
    options = dict(samples=samples, method=args.method, seed=seed, confidence=confidence,
                   interval=args.interval, sobol_samples=int_option("sobol", args.sobol, 0),
                   chunk_size=int_option("chunk-size", args.chunk_size, 1), out=args.out,
                   overwrite=args.overwrite)
    workers = int_option("workers", args.workers, 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)       # power of two: said in --help
        if args.dask or workers is not None:
            from ..studies.cluster import dask_client

            with dask_client(None, workers) as client:
                result = reliability(example, uncertainty, speeds, client=client, **options)
        else:
            result = reliability(example, uncertainty, speeds, **options)
    if result.store_message:
        print(f"groundres reliability: warning: {result.store_message}", file=sys.stderr)
    if args.json:
        emit_json(result.to_dict())
    else:
        _summary(result)
    return 0 if result.success else 3


def _summary(result) -> None:
    unit, show = ("rpm", result.rpm) if result.rpm is not None else ("omega~", result.speeds)
    any_ = result.anywhere
    print(f"groundres reliability: {result.n} samples ({result.method}), {show.size} speeds, "
          f"{unit} {show[0]:.6g}..{show[-1]:.6g}; status {result.status.code}")
    print(f"P(unstable somewhere) = {any_.estimate:.4g}  [{any_.low:.4g}, {any_.high:.4g}] "
          f"({100 * result.confidence:g}% {result.interval})")
    k = int(np.argmax(result.probability))
    print(f"largest P(unstable) = {result.probability[k]:.4g}  [{result.lower[k]:.4g}, "
          f"{result.upper[k]:.4g}] at {unit} {show[k]:.6g}")
    if result.sobol is not None and result.sobol.success:
        print("Sobol' indices of the peak growth rate (first, total):")
        for row in sorted(result.sobol.rows(), key=lambda r: -r["ST"]):
            print(f"  {row['name']}: {row['S1']:.3f}, {row['ST']:.3f}")
    if not result.success:
        print(result.message)
    if result.out:
        print(f"written: {result.out}")
