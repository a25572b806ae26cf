"""Benchmark: the exact stable limit cycle by shooting vs by the simulation a user would run.

Baseline (same process): scipy ``solve_ivp`` DOP853 on Eqs. (21)-(23) with a
Python right-hand side, from the DF shape, for 3,000 time units (enough to
settle at the largest multiplier ~0.98), rtol 1e-9, then the last period read
off. The package: Newton shooting seeded from the DF cycle (variational
equations, scipy DOP853 at rtol 1e-11), which also gives the Floquet
multipliers and works for unstable cycles, which no simulation reaches.

    python benchmarks/bench_periodic.py

Times are CPU seconds of this process (time.process_time), robust on a shared machine.
"""

import time

import numpy as np
from scipy.integrate import solve_ivp

from groundres.io.reader import example
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.timedomain.field import OrbitField
from groundres.timedomain.orbits import periodic_orbits


def baseline(model, omega, tau=3000.0):
    fld = OrbitField(model, "paper")
    fun = fld.fun
    y0, period, _ = fld.seed(limit_cycles(model, omega).cycles[-1])
    t = np.linspace(tau - 3 * period, tau, 600)
    sol = solve_ivp(lambda _t, y: fun(y, omega), (0.0, tau), y0, method="DOP853",
                    rtol=1e-9, atol=1e-12, t_eval=t)
    return np.abs(sol.y[0]).max()


def main():
    model = example("tongue1984")
    omega = 6.0
    upper = limit_cycles(model, omega).cycles[-1]
    periodic_orbits(model, omega, seeds=[upper])   # warm caches
    t0 = time.process_time()
    (orb,) = periodic_orbits(model, omega, seeds=[upper]).orbits
    t_shoot = time.process_time() - t0
    t0 = time.process_time()
    xmax = baseline(model, omega)
    t_base = time.process_time() - t0
    print(f"shooting: {t_shoot:.3f} s, max|x~| = {orb.amplitude:.6f}, "
          f"max |mu| = {orb.max_multiplier:.4f}")
    print(f"baseline simulation (scipy, 3000 tau): {t_base:.3f} s, max|x~| = {xmax:.6f}")
    print(f"ratio baseline / shooting: {t_base / t_shoot:.1f}x")


if __name__ == "__main__":
    main()
