"""Benchmark of the reliability study against the per-sample loop a user would write.

Run: ``python benchmarks/bench_reliability.py [--samples 10000] [--speeds 36]``.

Hammond's helicopter (``hammond1974``) with four uncertain parameters (gear
damping normal, lag damper lognormal, fuselage mass uniform, gear stiffness
truncated normal; no damper failures), 10,000 scrambled Sobol' samples, its
speed range 50-400 rpm at 36 speeds:

* ours: :func:`groundres.studies.reliability.reliability` (sampling, validation,
  matrices by exact interpolation, stacked ``numpy.linalg.eigvals`` in threads,
  probabilities and convergence; Sobol' indices off, they are timed apart);
* baseline: the same stability numbers per sample with a Python loop: the
  model by ``model.with_parameters`` (linearised), then for each
  speed ``scipy.linalg.eigvals`` of the multiblade state matrix. Measured on
  the first 200 samples and extrapolated linearly (it has no per-run set-up).

Prints both times, the ratio and the largest difference of the growth rates on
the measured subset (they must agree to round-off).
"""

import argparse
import os
import time
import warnings

import numpy as np
import scipy.linalg

from groundres.io.reader import load_model, shipped_model_path
from groundres.linear.modes import state_matrix_of
from groundres.model.ground import as_model
from groundres.model.units import rad_s_to_rpm
from groundres.numerics.distributions import LogNormal, Normal, TruncatedNormal, Uniform
from groundres.studies.reliability import reliability
from groundres.studies.uncertainty import Uncertainty

PARAMS = {"gear_damping_N_s_per_m": (Normal(51078.7, 5000.0), "gear_damping"),
          "lag_damper_N_m_s_per_rad": (LogNormal(4067.5, 0.4), "lag_damper"),
          "fuselage_mass_kg": (Uniform(7500.0, 8500.0), "fuselage_mass"),
          "gear_stiffness_N_per_m": (TruncatedNormal(1.24e6, 1e5, 1.0e6, 1.5e6),
                                     "gear_stiffness")}


def baseline(model, fields, values, speeds, rows):
    out = np.empty((len(rows), speeds.size))
    for r, i in enumerate(rows):
        changes = {fields[k]: float(v[i]) for k, v in values.items()}
        ground = as_model(model.with_parameters(**changes), linear=True)
        for j, w in enumerate(speeds):
            a = state_matrix_of(*ground.multiblade_mck(w))
            out[r, j] = scipy.linalg.eigvals(a).real.max()
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, default=10_000)
    parser.add_argument("--speeds", type=int, default=36)
    parser.add_argument("--subset", type=int, default=200)
    args = parser.parse_args()
    warnings.simplefilter("ignore", UserWarning)           # 10,000 is not a power of two
    model = load_model(shipped_model_path("hammond1974"))
    u = Uncertainty(parameters={k: d for k, (d, _) in PARAMS.items()},
                    fields={k: f for k, (_, f) in PARAMS.items()})
    speeds = np.linspace(*model.speed_range, args.speeds)
    rpm = rad_s_to_rpm(np.asarray(model.speed_range))
    reliability(model, u, speeds, samples=64, seed=0, sobol_samples=0)   # imports, caches
    t0 = time.perf_counter()
    res = reliability(model, u, speeds, samples=args.samples, seed=1, sobol_samples=0)
    t_ours = time.perf_counter() - t0
    t0 = time.perf_counter()
    reliability(model, u, speeds, samples=64, seed=1, sobol_samples=256)
    t_sobol = time.perf_counter() - t0
    rows = np.arange(min(args.subset, args.samples))
    values = {k: res.inputs[k] for k in PARAMS}
    t0 = time.perf_counter()
    base = baseline(model, u.fields, values, speeds, rows)
    t_base = (time.perf_counter() - t0) * args.samples / rows.size
    diff = np.abs(base - res.growth[rows]).max()
    print(f"reliability of {model.name}: {args.samples} samples x {args.speeds} speeds "
          f"({rpm[0]:g}-{rpm[1]:g} rpm), {os.cpu_count()} CPUs")
    print(f"ours {t_ours:.2f} s (P unstable somewhere {res.anywhere.estimate:.4f}); "
          f"baseline loop of scipy.linalg.eigvals {t_base:.1f} s (from {rows.size} samples); "
          f"ratio {t_base / t_ours:.1f}x; max growth-rate difference {diff:.1e} 1/s")
    print(f"Sobol' indices (N = 256, 1536 evaluations) with 64 samples: {t_sobol:.2f} s")


if __name__ == "__main__":
    main()
