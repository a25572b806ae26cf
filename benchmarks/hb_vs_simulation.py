"""Accuracy table: harmonic balance against long simulations of the individual-blade equations.

For each example and speed: the harmonic-balance steady state
(:func:`groundres.nonlinear.harmonic_cycles.harmonic_cycles`, harmonic count raised until the
amplitudes settle to 1e-3), the equivalent linearisation it is seeded from
(:func:`groundres.nonlinear.equivalent.equivalent_cycles`), and a long simulation of the
individual-blade equations (:func:`groundres.simulate` with
``method="blades"``, ``rtol=1e-10``, started from the default 0.05 m: independent of both),
whose amplitudes are the half peak-to-peak over its final window (a quarter of the run).
Printed: the amplitude of every fuselage coordinate and the largest blade lag amplitude,
the errors ``(HB - sim) / sim`` and ``(EL - sim) / sim`` in per cent, the harmonic count and
whether it converged, the stability verdict and multiplier, and the convergence of the
amplitudes with the harmonic count (the raising's history) against the simulation.

Targets: 0.3 % for the periodic ``hammond1974_hydraulic`` cycles, 2 % for the tori of
``hammond1974_failed`` and ``hammond1974_lagdampers``.

Run: ``python benchmarks/hb_vs_simulation.py [--t-end 600] [--examples a,b]`` (a few
minutes). BLAS is pinned to one thread (2 shared cores).
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from groundres.io.reader import example  # noqa: E402
from groundres.model.units import rpm_to_rad_s  # noqa: E402
from groundres.nonlinear.equivalent import equivalent_cycles  # noqa: E402
from groundres.nonlinear.harmonic_cycles import harmonic_cycles  # noqa: E402
from groundres.timedomain.simulate import simulate  # noqa: E402

SPEEDS = {"hammond1974_hydraulic": (220.0, 240.0, 260.0, 280.0, 300.0),
          "hammond1974_failed": (240.0, 260.0, 280.0),
          "hammond1974_lagdampers": (240.0, 260.0, 280.0)}


def _values(names, body, lag):
    return [body[c] for c in names] + [float(np.max(lag))]


def _row(name, rpm, t_end):
    g = example(name)
    w = float(rpm_to_rad_s(rpm))
    t0 = time.perf_counter()
    el = equivalent_cycles(g, w)
    t_el = time.perf_counter() - t0
    t0 = time.perf_counter()
    hb = harmonic_cycles(g, w, cycles=el)
    t_hb = time.perf_counter() - t0
    t0 = time.perf_counter()
    sim = simulate(g, w, method="blades", t_end=t_end, rtol=1e-10, atol=1e-13)
    t_sim = time.perf_counter() - t0
    names = list(g.fuselage.names)
    ref = np.array(_values(names, sim.amplitudes, sim.lag_amplitudes))
    stable = [c for c in hb.cycles if c.stable]
    if not stable or not el.cycles:
        return None
    c = min(stable, key=lambda c: abs(c.body_amplitudes[names[0]] - ref[0]))
    e = min(el.cycles, key=lambda c: abs(c.body_amplitudes[names[0]] - ref[0]))
    got = np.array(_values(names, c.body_amplitudes, c.lag_amplitudes))
    eq = np.array(_values(names, e.body_amplitudes, e.lag_amplitudes))
    return dict(name=name, rpm=rpm, names=names + ["lag"], sim=ref, hb=got, el=eq,
                err_hb=100 * (got - ref) / ref, err_el=100 * (eq - ref) / ref, cycle=c,
                sim_status=sim.status.code, times=(t_el, t_hb, t_sim))


def _print(rows):
    print("| example | rpm | coordinate | simulation | HB | HB err % | EL err % | harmonics "
          "(converged) | stable (multiplier) | sim status |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        c = r["cycle"]
        for i, coord in enumerate(r["names"]):
            unit = 1.0 if coord != "lag" else 180.0 / math.pi
            label = f"{coord} ({'deg' if coord == 'lag' else 'm'})"
            extra = (f"{c.harmonics} ({'yes' if c.harmonics_converged else 'no'}) | "
                     f"{c.stable} ({c.max_multiplier:.4f}) | {r['sim_status']}") if i == 0 \
                else "| |"
            print(f"| {r['name'] if i == 0 else ''} | {r['rpm'] if i == 0 else ''} | {label} | "
                  f"{r['sim'][i] * unit:.6g} | {r['hb'][i] * unit:.6g} | {r['err_hb'][i]:+.3f} | "
                  f"{r['err_el'][i]:+.2f} | {extra} |")
    print()
    for r in rows:
        print(f"{r['name']} {r['rpm']:g} rpm: worst |HB err| {np.max(np.abs(r['err_hb'])):.3f} %, "
              f"worst |EL err| {np.max(np.abs(r['err_el'])):.2f} %; times EL "
              f"{r['times'][0]:.2f} s, HB {r['times'][1]:.2f} s, simulation {r['times'][2]:.2f} s")


def _history(rows):
    print()
    print("Convergence in the harmonic count (largest fuselage amplitude and largest lag "
          "amplitude, error against the simulation in per cent):")
    print()
    print("| example | rpm | harmonics | fuselage (m) | err % | lag (deg) | err % |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        ref_body = float(np.max(r["sim"][:-1]))
        ref_lag = float(r["sim"][-1])
        for h, body, lag in r["cycle"].history:
            print(f"| {r['name']} | {r['rpm']:g} | {h} | {body:.6g} | "
                  f"{100 * (body - ref_body) / ref_body:+.3f} | {math.degrees(lag):.5g} | "
                  f"{100 * (lag - ref_lag) / ref_lag:+.3f} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=600.0,
                    help="simulated time before the final window, s (default 600)")
    ap.add_argument("--examples", default=",".join(SPEEDS))
    args = ap.parse_args(argv)
    simulate(example("hammond1974_failed"), 27.0, t_end=1.0,
             method="blades")                                  # compile the kernel
    rows = []
    for name in args.examples.split(","):
        for rpm in SPEEDS[name]:
            row = _row(name, rpm, args.t_end)
            if row is None:
                print(f"{name} {rpm:g} rpm: no stable cycle to compare")
                continue
            rows.append(row)
    _print(rows)
    _history(rows)


if __name__ == "__main__":
    main()
