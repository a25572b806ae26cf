"""Benchmark: a spin-up through the band of tongue1984, compiled kernel vs scipy.

Same problem, same tolerances, same process: the multiblade Eqs. (21)-(23) with
the exact x~'|x~'| damper and the W' terms (``speed_matrices``), omega~ ramped
from 0.8 to 2.0 at 1e-3 per unit tau (1200 time units through the band
0.98-1.64), start x~ = 0.1, rtol 1e-8, atol 1e-11. Prints

* the ramp's integration by the compiled DOP853 (``kernel.integrate``),
* the whole :func:`groundres.timedomain.ramp.spinup` (ramp, envelope, jumps,
  the hold at 2.0 that decides the final state),
* scipy ``solve_ivp(DOP853)`` with a Python right-hand side of the same equations,

best of several runs each, and the ratio.

    python benchmarks/bench_spinup.py
"""

from __future__ import annotations

import time

import numpy as np

W0, W1, RATE, RTOL, ATOL = 0.8, 2.0, 1e-3, 1e-8, 1e-11


def best_of(fn, repeat=5):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def scipy_rhs(model):
    from groundres.model.multiblade import speed_matrices

    m, c0, c1, k0, k1, k2, k3 = speed_matrices(model)
    minv = np.linalg.inv(m)
    t_b = (W1 - W0) / RATE

    def rhs(t, y):
        if t < t_b:
            w, wd = W0 + RATE * t, RATE
        else:
            w, wd = W1, 0.0
        q, v = y[:3], y[3:]
        r = -(c0 + w * c1) @ v - (k0 + w * k1 + w * w * k2 + wd * k3) @ q
        r[0] -= v[0] * abs(v[0])
        return np.concatenate([v, minv @ r])
    return rhs, t_b


def main():
    from scipy.integrate import solve_ivp

    from groundres.io.reader import example
    from groundres.timedomain.equations import mbc_params
    from groundres.timedomain.kernel import integrate
    from groundres.timedomain.ramp import spinup

    ground = example("tongue1984")
    model = ground.paper
    t_b = (W1 - W0) / RATE
    p = mbc_params(model, W0, speed=(1, (W0, RATE, 0.0, t_b)))
    y0 = np.zeros(6)
    y0[0] = 0.1
    grid = np.linspace(0.0, t_b, 12001)
    t0 = time.perf_counter()
    integrate(p, y0, (0.0, t_b), rtol=RTOL, atol=ATOL, t_eval=grid)
    first = time.perf_counter() - t0
    t_ours, res = best_of(lambda: integrate(p, y0, (0.0, t_b), rtol=RTOL, atol=ATOL,
                                            t_eval=grid))
    t_full, full = best_of(lambda: spinup(ground, W0, W1, RATE, rtol=RTOL, atol=ATOL))
    rhs, _ = scipy_rhs(model)
    t_scipy, ref = best_of(lambda: solve_ivp(rhs, (0.0, t_b), y0, method="DOP853",
                                             rtol=RTOL, atol=ATOL, t_eval=grid), repeat=2)
    diff = np.max(np.abs(res.y[0] - ref.y[0]))
    print(f"spin-up tongue1984, omega~ {W0} -> {W1} at {RATE}/tau ({t_b:g} tau), "
          f"rtol {RTOL:g}")
    print(f"  first call (compile or cache load)  {first * 1e3:8.1f} ms")
    print(f"  compiled ramp integration           {t_ours * 1e3:8.1f} ms  "
          f"(nfev {res.nfev})")
    print(f"  spinup() with envelope and hold     {t_full * 1e3:8.1f} ms  "
          f"(peak {full.peak_amplitude:.4f} at {full.peak_speed:.4f}, {full.final_state.value})")
    print(f"  scipy solve_ivp DOP853, Python rhs  {t_scipy * 1e3:8.1f} ms  "
          f"(nfev {ref.nfev})")
    print(f"  ratio scipy / compiled ramp         {t_scipy / t_ours:8.1f}x")
    print(f"  ratio scipy / whole spinup()        {t_scipy / t_full:8.1f}x")
    print(f"  largest |x~| difference of the two  {diff:.2e}")


if __name__ == "__main__":
    main()
