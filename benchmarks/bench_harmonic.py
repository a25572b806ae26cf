"""Benchmark: one harmonic-balance steady state against the simulation that reaches it, and a
200-point branch.

In one process, warm (the compiled kernel loaded first, the equivalent-linearisation
seeds computed first and timed apart), best of ``--repeat`` runs each:

* the simulation a user runs today, :func:`groundres.simulate` at
  its defaults (the CLI's ``simulate``; the multiblade kernel where it applies), and the
  long accurate one of ``benchmarks/hb_vs_simulation.py`` (600 s, individual blades,
  rtol 1e-10);
* harmonic balance (:func:`groundres.nonlinear.harmonic.harmonic_cycle`) from the
  equivalent-linearisation seed: one solve at the first harmonic count with its stability
  (Hill / invariant curve), the same without stability, the default call (count raised
  until the amplitudes settle to 1e-3, then stability), and one step of a sweep (a
  neighbouring speed seeded by the last steady state, one count, with stability);
* the whole question, :func:`groundres.limit_cycles` at the speed (what ``groundres lco``
  computes: the equivalent-linearisation seed search, then the default harmonic balance of
  every seed with its stability);

for the periodic ``hammond1974_hydraulic`` and the quasi-periodic ``hammond1974_failed`` at
260 rpm, with the ratios simulation / HB; then a branch of ``hammond1974_failed`` over
200-330 rpm (:func:`groundres.nonlinear.harmonic_branch.harmonic_branch`, about 200 points,
every point with its amplitudes and stability).

Targets: HB 20x faster than the simulation; the branch within 15 s.

Run: ``python benchmarks/bench_harmonic.py [--repeat 3] [--no-branch]``. BLAS is pinned
to one thread (2 shared cores).
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402

from groundres.io.reader import example  # noqa: E402
from groundres.model.units import rad_s_to_rpm, rpm_to_rad_s  # noqa: E402
from groundres.nonlinear.equivalent import equivalent_cycles  # noqa: E402
from groundres.nonlinear.harmonic import START, HarmonicSolver, harmonic_cycle  # noqa: E402
from groundres.nonlinear.harmonic_branch import harmonic_branch  # noqa: E402
from groundres.nonlinear.limit_cycles import limit_cycles  # noqa: E402
from groundres.timedomain.simulate import simulate  # noqa: E402


def best(fun, repeat):
    out, t_best = None, math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fun()
        t_best = min(t_best, time.perf_counter() - t0)
    return t_best, out


def case(name, rpm, repeat):
    g = example(name)
    w = float(rpm_to_rad_s(rpm))
    t_el, el = best(lambda: equivalent_cycles(g, w), 1)
    seed = el[0]
    solver = HarmonicSolver(g)
    route = solver.route
    harmonic_cycle(g, w, seed, tol=None, solver=solver)           # build the equations once
    rows = {}
    rows["simulate, defaults"] = best(lambda: simulate(g, w), repeat)
    rows["simulate, 600 s individual blades"] = best(
        lambda: simulate(g, w, method="blades", t_end=600.0, rtol=1e-10, atol=1e-13),
        1)
    rows[f"HB one solve {START[route]} + stability"] = best(
        lambda: harmonic_cycle(g, w, seed, tol=None, solver=solver), repeat)
    rows[f"HB one solve {START[route]}, no stability"] = best(
        lambda: harmonic_cycle(g, w, seed, tol=None, stability=False, solver=solver), repeat)
    rows["HB default (raised to 1e-3) + stability"] = best(
        lambda: harmonic_cycle(g, w, seed, solver=solver), repeat)
    first = harmonic_cycle(g, w, seed, tol=None, solver=solver)
    w2 = float(rpm_to_rad_s(rpm + 1.0))
    rows["HB sweep step (+1 rpm, seeded) + stability"] = best(
        lambda: harmonic_cycle(g, w2, first, tol=None, solver=solver), repeat)
    t_end, res = best(lambda: limit_cycles(g, w), repeat)
    rows["limit_cycles, end to end (seeds, HB default, stability)"] = (t_end, res.cycles[0])
    ref = rows["simulate, defaults"][0]
    print(f"\n{name} at {rpm:g} rpm ({route}); equivalent-linearisation seeds {t_el:.2f} s "
          f"(not in the HB times)")
    print("| run | time (s) | simulate defaults / this | x (m) | y (m) | lag (deg) |")
    print("|---|---|---|---|---|---|")
    for label, (t, res) in rows.items():
        amp = res.amplitudes if hasattr(res, "amplitudes") else res.body_amplitudes
        lag = float(max(res.lag_amplitudes))
        print(f"| {label} | {t:.4f} | {ref / t:.1f} | {amp['x']:.6g} | {amp['y']:.6g} | "
              f"{math.degrees(lag):.5g} |")
    return first


def branch(repeat):
    g = example("hammond1974_failed")
    w = float(rpm_to_rad_s(260.0))
    start = harmonic_cycle(g, w, equivalent_cycles(g, w)[0], tol=None)
    lo, hi = (float(rpm_to_rad_s(r)) for r in (200.0, 330.0))
    t, br = best(lambda: harmonic_branch(g, start, lo, hi, ds_max=3.0 / 200.0), repeat)
    folds = ", ".join(f"{rad_s_to_rpm(v):.2f}" for v, _ in br.folds)
    flips = ", ".join(f"{rad_s_to_rpm(br.values[i]):.2f}" for i in br.stability_changes)
    print(f"\nbranch of hammond1974_failed over 200-330 rpm at {start.harmonics} harmonics: "
          f"{len(br)} points in {t:.2f} s ({1e3 * t / len(br):.1f} ms a point, with "
          f"amplitudes and stability); status {br.status.code}: {br.message}")
    print(f"folds at {folds} rpm; stability changes at {flips} rpm; speeds "
          f"{rad_s_to_rpm(br.values.min()):.2f}-{rad_s_to_rpm(br.values.max()):.2f} rpm")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-branch", action="store_true")
    args = ap.parse_args(argv)
    simulate(example("hammond1974_failed"), 27.0, t_end=1.0,
             method="blades")                                     # compile both kernels
    simulate(example("hammond1974_hydraulic"), 27.0, t_end=1.0)
    case("hammond1974_hydraulic", 260.0, args.repeat)
    case("hammond1974_failed", 260.0, args.repeat)
    if not args.no_branch:
        branch(1)


if __name__ == "__main__":
    main()
