"""Benchmark: the limit-cycle risk per sample, harmonic balance against equivalent
linearisation, in one process.

``hammond1974_hydraulic`` (hydraulic gear dampers in x and y) with four uncertain
parameters (lag damper lognormal, gear damping truncated normal, fuselage mass uniform,
gear stiffness normal) and 1 % lag-damper failures per blade, one speed (260 rpm), the
question "does a 2 cm disturbance in x end on a cycle above 3 cm":

* ours: :func:`groundres.studies.reliability.limit_cycle_risk` with harmonic balance
  (the default on this model): the full search for the model at the medians and for
  each failure pattern (one per pattern up to rotation), then one solve per sample
  seeded by the nearest sample solved;
* baseline: the same with ``cycle_method="el"``, equivalent linearisation's full
  search at every sample (what the risk cost before harmonic balance), on fewer samples.

Prints the time per sample of each, the ratio, and both probabilities (they estimate the
same event; the baseline's from fewer samples).

Run: ``python benchmarks/bench_cycle_risk.py [--samples 1024] [--baseline 32]``.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time  # noqa: E402

import numpy as np  # noqa: E402

from groundres import Status  # noqa: E402
from groundres.io.reader import example  # noqa: E402
from groundres.numerics.distributions import LogNormal, Normal, TruncatedNormal, Uniform  # noqa: E402
from groundres.studies.reliability import limit_cycle_risk  # noqa: E402
from groundres.studies.uncertainty import Uncertainty  # noqa: E402

PARAMS = {"lag_damper_N_m_s_per_rad": (LogNormal(4067.5, 1200.0 / 4067.5), "lag_damper"),
          "gear_damping_N_s_per_m": (TruncatedNormal(5107.87, 800.0, 2000.0, 1e5),
                                     "gear_damping"),
          "fuselage_mass_kg": (Uniform(7500.0, 8500.0), "fuselage_mass"),
          "gear_stiffness_N_per_m": (Normal(1.24e6, 5.0e4), "gear_stiffness")}


def run(model, u, samples, method):
    t0 = time.perf_counter()
    res = limit_cycle_risk(model, u, rpm=[260.0], disturbance=0.02, bound=0.03,
                           cycle_method=method, samples=samples, seed=1)
    return time.perf_counter() - t0, res


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, default=1024)
    parser.add_argument("--baseline", type=int, default=32)
    args = parser.parse_args()
    model = example("hammond1974_hydraulic")
    u = Uncertainty(parameters={k: d for k, (d, _) in PARAMS.items()},
                    fields={k: f for k, (_, f) in PARAMS.items()},
                    failure_probability=0.01, n_blades=model.n_blades)
    run(model, u, 2, "hb")                                   # imports, compiled code
    t_hb, hb = run(model, u, args.samples, "hb")
    t_el, el = run(model, u, args.baseline, "el")
    per_hb, per_el = t_hb / args.samples, t_el / args.baseline
    print(f"harmonic balance: {args.samples} samples in {t_hb:.1f} s, "
          f"{1e3 * per_hb:.1f} ms a sample; P = {hb.probability[0]:.4f} "
          f"[{hb.lower[0]:.4f}, {hb.upper[0]:.4f}], {int(np.sum(hb.sample_status != Status.SUCCESS))}"
          f" not evaluated; method {hb.method}")
    print(f"equivalent linearisation: {args.baseline} samples in {t_el:.1f} s, "
          f"{1e3 * per_el:.1f} ms a sample; P = {el.probability[0]:.4f} "
          f"[{el.lower[0]:.4f}, {el.upper[0]:.4f}]; method {el.method}")
    print(f"ratio (per sample): {per_el / per_hb:.1f}x  (target 20x)")


if __name__ == "__main__":
    main()
