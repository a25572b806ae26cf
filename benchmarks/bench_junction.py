"""Benchmark: the critical (junction) blade damping, direct vs a scanning baseline.

Run: ``python benchmarks/bench_junction.py``. Prints the time of
:func:`groundres.nonlinear.junction.branch_junction` on the paper's groups (what
:func:`groundres.junction` runs for a model of the paper's form; target: under 50 ms) and of the
baseline a user would write without it: bisection on nb~ where each step
asks "is there a zero-only gap between the branches?" by enumerating the
limit cycles (``groundres.nonlinear.polynomial.polynomial_cycles``) on a grid of speeds; both in this
process, with the ratio.
"""

from __future__ import annotations

import time

import numpy as np

from groundres.nonlinear.junction import branch_junction
from groundres.nonlinear.polynomial import polynomial_cycles
from groundres.paper.parameters import TONGUE1984


def _joined(model, speeds):
    counts = [len(polynomial_cycles(model, w)) for w in speeds]
    first = next(i for i, c in enumerate(counts) if c)
    return all(c > 0 for c in counts[first:])


def baseline(model, lo=0.01, hi=0.2, tol=1e-6, count=300):
    speeds = np.linspace(0.5, 6.0, count)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if _joined(model.with_(nb=mid), speeds):
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _best_of(fun, repeat):
    best, value = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fun()
        best = min(best, time.perf_counter() - t0)
    return best, value


def main():
    model = TONGUE1984
    branch_junction(model)                      # warm-up (imports)
    t_direct, jn = _best_of(lambda: branch_junction(model), 20)
    t_base, nb_base = _best_of(lambda: baseline(model), 1)
    print(f"direct  branch_junction: {t_direct * 1e3:8.2f} ms   nb_crit = {jn.nb:.10f} "
          f"(omega {jn.omega:.6f}, a {jn.frequency:.6f})  target < 50 ms: "
          f"{'met' if t_direct < 0.05 else 'NOT met'}")
    print(f"baseline bisection+scan: {t_base * 1e3:8.2f} ms   nb_crit = {nb_base:.10f} "
          f"(grid-limited)")
    print(f"ratio baseline / direct: {t_base / t_direct:8.1f}")


if __name__ == "__main__":
    main()
