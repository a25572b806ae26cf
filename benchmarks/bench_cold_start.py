"""Benchmark: the first ``simulate`` of a fresh install, a warm CLI call, the single-run speed.

Three numbers against baselines measured in the same run (issue 11, part 4):

1. cold start: ``groundres simulate`` in a new process with an empty numba cache
   (``NUMBA_CACHE_DIR`` a fresh folder: every compiled function is compiled), for the
   paper's model (``--example tongue1984 --omega 2``) and for a general model
   (``--example hammond1974_hydraulic --rpm 260``: gear dampers on identical blades, run
   on the multiblade equations by the same constant-matrix kernel) and a model with
   lag dampers (``hammond1974_lagdampers``: the general kernel);
2. warm: the same commands again with that cache filled;
3. single run: the compiled kernel against scipy ``solve_ivp`` DOP853 with a Python
   right-hand side (``benchmarks/bench_integrate.py``'s problem).

On a cold cache the model's stage loop (its right-hand side compiled in) compiles
in a second process while the integrator's step loop compiles in this one, when a
core is free for it (``groundres.numerics.jit.core_free``: the load average is
printed); the "second process" line forces it (``GROUNDRES_BACKGROUND_COMPILE=1``),
the "one process" line switches it off (``GROUNDRES_NO_BACKGROUND_COMPILE=1``).

Baseline for 1 and 2: ``python -c "import numpy, scipy.integrate, numba"`` in a new
process (what any numba program pays before its own work).

    python benchmarks/bench_cold_start.py
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

COMMANDS = {
    "paper (tongue1984, omega~ 2)": ["simulate", "--example", "tongue1984", "--omega", "2",
                                    "--json"],
    "general, gear dampers (hammond1974_hydraulic, 260 rpm; multiblade equations)": [
        "simulate", "--example", "hammond1974_hydraulic", "--rpm", "260", "--json"],
    "general, lag dampers (hammond1974_lagdampers, 260 rpm; the general kernel)": [
        "simulate", "--example", "hammond1974_lagdampers", "--rpm", "260", "--json"],
}


def _run(argv, cache, **env_extra) -> float:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache, **env_extra)
    start = time.perf_counter()
    done = subprocess.run(argv, env=env, capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} failed: {done.stderr.strip()}")
    return elapsed


def main() -> None:
    py = sys.executable
    single = "--no-single" not in sys.argv
    with tempfile.TemporaryDirectory() as empty:
        base = min(_run([py, "-c", "import numpy, scipy.integrate, numba"], empty)
                   for _ in range(3))
    print(f"baseline: python -c 'import numpy, scipy.integrate, numba'  {base:6.2f} s   "
          f"(load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores)")
    for label, args in COMMANDS.items():
        with tempfile.TemporaryDirectory() as cache:
            cold = _run([py, "-m", "groundres", *args], cache)
            warm = min(_run([py, "-m", "groundres", *args], cache) for _ in range(3))
        with tempfile.TemporaryDirectory() as cache:
            forced = _run([py, "-m", "groundres", *args], cache,
                          GROUNDRES_BACKGROUND_COMPILE="1")
        with tempfile.TemporaryDirectory() as cache:
            serial = _run([py, "-m", "groundres", *args], cache,
                          GROUNDRES_NO_BACKGROUND_COMPILE="1")
        print(f"{label}:")
        print(f"  cold (empty cache)  {cold:6.2f} s   {cold / base:5.1f}x baseline   "
              f"(target 5 s)")
        print(f"  cold, second process {forced:5.2f} s   {forced / cold:5.2f}x the cold start "
              f"above (the stage loop compiled beside the step loop)")
        print(f"  cold, one process   {serial:6.2f} s   {serial / cold:5.2f}x the cold start "
              f"above (stage loop and step loop compiled one after the other)")
        print(f"  warm                {warm:6.2f} s   {warm / base:5.1f}x baseline   "
              f"(target 1 s; the simulation itself included)")
    if single:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import bench_integrate

        bench_integrate.single_run_ratio()


if __name__ == "__main__":
    main()
