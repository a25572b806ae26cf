"""Benchmark: compiled DOP853 (groundres.timedomain.kernel.integrate) vs scipy solve_ivp(DOP853, Python rhs).

Same problem, same tolerances, same process: the multiblade Eqs. (21)-(23) with the
exact x'|x'| damper (epsilon 0.2, nu0 0.3, n0 0.02, nb 0.04, omega 2, start x~ = 0.1,
which grows into the limit cycle), 3,000 time units, rtol 1e-9, atol 1e-12.

Prints the times, the ratio, the first-call time (compile, or load from numba's
on-disk cache) separately, and a batch of 1,000 runs over all cores.

Then the cost of one right-hand-side call (ns) of the general individual-blade kernel,
on ``hammond1974_failed`` (260 rpm: 2 fuselage coordinates, 4 blades, blade 1's damper
failed, two quadratic gear dampers) and on the paper model above (with tongue1984's
kappa 0.46) through the individual-blade route (Eq. A1, 4 blades), against the paper
model's constant-matrix kernel (Eqs. 21-23), each compiled for its model's shape: "alone" is a
compiled loop of calls at one state, "in a run" the run's time over its calls (the step
loop's own work included).

    python benchmarks/bench_integrate.py            # ratio, batch, cost per call
    python benchmarks/bench_integrate.py --compile  # also cold compile / cache load
                                                    # times in fresh processes
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

RTOL, ATOL, TAU = 1e-9, 1e-12, 3000.0
Y0 = [0.1, 0.0, 0.0, 0.0, 0.0, 0.0]


def problem():
    from groundres import PaperForm

    return PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04), 2.0


def scipy_rhs_numpy(model, omega):
    from groundres.model.multiblade import mck

    m, c, k = mck(model, omega)
    minv = np.linalg.inv(m)

    def rhs(t, y):
        r = -c @ y[3:] - k @ y[:3]
        r[0] -= y[3] * abs(y[3])
        return np.concatenate([y[3:], minv @ r])
    return rhs


def scipy_rhs_scalar(model, omega):
    """Hand-written scalar Python rhs (no small-array numpy overhead)."""
    eps, nb, w = model.epsilon, model.nb, omega
    ws2, c0 = float(model.omega_s2(w)), 2.0 * model.n0
    det = 1.0 - eps

    def rhs(t, y):
        x, e, f, xd, ed, fd = y
        r0 = -c0 * xd - x - xd * abs(xd)
        r1 = -2 * nb * ed + 2 * w * fd - ws2 * e + 2 * w * nb * f
        r2 = -2 * nb * fd - 2 * w * ed - ws2 * f - 2 * w * nb * e
        return [xd, ed, fd, (r0 + r1) / det, (eps * r0 + r1) / det, r2]
    return rhs


def best_of(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def bench_single():
    from scipy.integrate import solve_ivp

    from groundres.timedomain.equations import mbc_params
    from groundres.timedomain.kernel import integrate as solve

    model, omega = problem()
    p = mbc_params(model, omega)
    t0 = time.perf_counter()
    solve(p, Y0, (0.0, 1.0), rtol=RTOL, atol=ATOL)
    first = time.perf_counter() - t0
    ours, r = best_of(lambda: solve(p, Y0, (0.0, TAU), rtol=RTOL, atol=ATOL), 5)
    print(f"first call (compile or cache load): {first:.3f} s")
    print(f"groundres DOP853 : {ours * 1e3:8.2f} ms  nfev {r.nfev}  steps {r.nsteps}")
    ratios = []
    for name, rhs in (("numpy rhs", scipy_rhs_numpy(model, omega)),
                      ("scalar rhs", scipy_rhs_scalar(model, omega))):
        ts, ref = best_of(lambda f=rhs: solve_ivp(f, (0.0, TAU), Y0, method="DOP853",
                                                  rtol=RTOL, atol=ATOL), 1)
        diff = np.max(np.abs(ref.y[:, -1] - r.y_final)) / np.max(np.abs(ref.y[:, -1]))
        print(f"scipy DOP853 ({name}): {ts:8.3f} s   nfev {ref.nfev}   ratio {ts / ours:6.1f}x"
              f"   final-state rel. diff {diff:.1e}")
        ratios.append(ts / ours)
    print(f"speed-up (conservative, vs the faster scipy variant): {min(ratios):.1f}x")


def bench_batch(m=1000):
    import numba

    from groundres.timedomain.equations import mbc_params
    from groundres.timedomain.kernel import integrate_batch

    model, _ = problem()
    omegas = np.linspace(0.5, 6.0, m)
    ps = np.array([mbc_params(model, w) for w in omegas])
    integrate_batch(ps[:2], Y0, (0.0, 1.0), rtol=RTOL, atol=ATOL)
    t0 = time.perf_counter()
    res = integrate_batch(ps, Y0, (0.0, TAU), rtol=RTOL, atol=ATOL, t_eval=[TAU])
    dt = time.perf_counter() - t0
    print(f"batch: {m} runs x {TAU:g} time units (omega~ 0.5..6) on "
          f"{numba.get_num_threads()} threads: {dt:.2f} s; {int(res.row_success.sum())} succeeded; "
          f"mean nfev {res.nfev.mean():.0f}; {dt / m * 1e3:.2f} ms per run")


def _call_loop(kernel):
    """A compiled loop of ``n`` calls of ``kernel``'s right-hand side (compiled in, as in
    the integrator's stage loop), the time nudged so that no call is hoisted."""
    from numba import njit

    rhs, aux = kernel.function, kernel.aux

    def loop(t, y, p, out, n):
        acc = 0.0
        for i in range(n):
            rhs(aux, t + 1e-12 * i, y, p, out)
            acc += out[-1]
        return acc
    return njit(nogil=True, error_model="numpy")(loop)


def per_call_cost(p, y0, t_run, calls=1_000_000, repeat=5):
    """``(ns per call alone, ns per call in a run, calls in the run)`` of the kernel of ``p``."""
    from groundres.timedomain.kernel import integrate, kernel_for

    kernel = kernel_for(p)
    run = integrate(p, y0, (0.0, t_run), rtol=RTOL, atol=ATOL)      # compiles, warms
    y = np.ascontiguousarray(run.y_final)                            # a state on the motion
    loop = _call_loop(kernel)
    out = np.empty(y.size)
    loop(0.0, y, p.copy(), out, 10)
    alone, _ = best_of(lambda: loop(1.0, y, p.copy(), out, calls), repeat)
    in_run, r = best_of(lambda: integrate(p, y0, (0.0, t_run), rtol=RTOL, atol=ATOL), repeat)
    return alone / calls * 1e9, in_run / r.nfev * 1e9, r.nfev


def bench_per_call():
    from groundres import example
    from groundres.model.units import rpm_to_rad_s
    from groundres.timedomain.equations import blades_params, ground_params, mbc_params

    model, omega = problem()
    paper = model.with_(kappa=example("tongue1984").paper.kappa)    # blades need kappa
    failed = example("hammond1974_failed")
    yb = np.zeros(2 * (1 + paper.n_blades))
    yb[0] = 0.1
    yg = np.zeros(2 * (failed.n_body + failed.rotor.n_blades))
    yg[0] = yg[1] = 0.01
    cases = [("paper, constant-matrix kernel (Eqs. 21-23)", mbc_params(model, omega),
              np.array(Y0), 300.0),
             ("paper, individual blades (Eq. A1, 4 blades)",
              blades_params(paper, omega, "exact"), yb, 300.0),
             ("hammond1974_failed, individual blades (260 rpm)",
              ground_params(failed, float(rpm_to_rad_s(260.0))), yg, 30.0)]
    base = None
    print("cost per right-hand-side call (each kernel compiled for its model's shape):")
    for label, p, y0, t_run in cases:
        alone, in_run, nfev = per_call_cost(p, y0, t_run)
        base = base or (alone, in_run)
        print(f"  {label:50s} alone {alone:7.1f} ns ({alone / base[0]:5.1f}x)   in a run "
              f"{in_run:7.1f} ns ({in_run / base[1]:5.1f}x, {nfev} calls)")


def bench_compile():
    """Cold and warm CLI start: benchmarks/bench_cold_start.py."""
    here = os.path.dirname(os.path.abspath(__file__))
    subprocess.run([sys.executable, os.path.join(here, "bench_cold_start.py"), "--no-single"],
                   check=True)


def single_run_ratio():
    """The single-run comparison (used by bench_cold_start.py)."""
    bench_single()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--compile", action="store_true", help="measure compile / cache load")
    ap.add_argument("--batch", type=int, default=1000)
    args = ap.parse_args()
    if args.compile:
        bench_compile()
    bench_single()
    bench_batch(args.batch)
    bench_per_call()


if __name__ == "__main__":
    main()
