"""Parallel efficiency of a simulation sweep on a local Dask cluster vs the serial run.

    python benchmarks/bench_sweep.py [--workers 2] [--speeds 48] [--analysis simulation]

Both runs happen in this process on the same spec: first serially (after a
warm-up, so neither side pays compilation), then on a ``LocalCluster`` of N
single-thread worker processes (cluster start-up excluded, per-worker warm-up
included). Prints the times, the speed-up and the parallel efficiency
``T_serial / (N * T_dask)``, with and without the one-time warm-up of the
workers (import + loading numba's on-disk cache); the target for 2 workers is
>= 85%. The machine's 2 cores are shared: run it when nothing else is running.
It also prints the CPU seconds of the serial run against those of all workers
together (the work efficiency: what the chunking, serialisation and warm-up
cost), which other processes on the machine hardly disturb.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from groundres.io.reader import example
from groundres.studies.cluster import dask_client
from groundres.studies.run import run_sweep
from groundres.studies.spec import make_spec, warm_up


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--speeds", type=int, default=64)
    ap.add_argument("--analysis", default="simulation")
    args = ap.parse_args(argv)
    ex = example("tongue1984")
    spec = make_spec(ex, args.analysis, np.linspace(1.0, 8.0, args.speeds),
                     {"nb": [0.04, 0.1, 0.2]})
    warm_up(spec)
    t0, c0 = time.perf_counter(), time.process_time()
    serial = run_sweep(spec, chunk_size=max(1, spec.n_points // (4 * args.workers)))
    t_serial, cpu_serial = time.perf_counter() - t0, time.process_time() - c0
    with dask_client(workers=args.workers) as client:
        t0 = time.perf_counter()
        par = run_sweep(spec, client=client)
        t_dask = time.perf_counter() - t0
        cpu0 = client.run(time.process_time)     # warm workers: the same sweep again
        t0 = time.perf_counter()
        run_sweep(spec, client=client)
        t_warm = time.perf_counter() - t0
        cpu1 = client.run(time.process_time)
        overhead = _task_overhead(client, ex)
    cpu_workers = sum(cpu1[w] - cpu0[w] for w in cpu0)
    same = bool(serial.dataset.drop_attrs().identical(par.dataset.drop_attrs()))
    eff = t_serial / (args.workers * t_dask)
    warm = max(par.warm_up.values(), default=0.0)
    eff_run = t_serial / (args.workers * (t_dask - warm))
    print(f"{args.analysis} sweep, {spec.n_points} points "
          f"({spec.n_points / t_serial:.1f} points/s serial)")
    print(f"serial          {t_serial:8.3f} s")
    print(f"dask x{args.workers}         {t_dask:8.3f} s   (chunk size {par.chunk_size}, "
          f"{par.n_chunks} tasks, warm-up per worker "
          f"{max(par.warm_up.values(), default=0):.3f} s)")
    print(f"speed-up        {t_serial / t_dask:8.2f}x")
    print(f"efficiency      {100 * eff:8.1f} %   (target >= 85 %; includes the workers' "
          f"one-time warm-up)")
    print(f"  excl. warm-up {100 * eff_run:8.1f} %   (the chunks alone)")
    print(f"warm cluster    {t_warm:8.3f} s   efficiency "
          f"{100 * t_serial / (args.workers * t_warm):.1f} % (same sweep, workers already warm)")
    print(f"CPU seconds     serial {cpu_serial:.3f}, all workers {cpu_workers:.3f}: work "
          f"efficiency {100 * cpu_serial / cpu_workers:.1f} % (insensitive to other load)")
    print(f"cores obtained  serial {cpu_serial / t_serial:.2f} of 1, the {args.workers} workers "
          f"{cpu_workers / t_warm:.2f} of {args.workers} (other processes take the rest)")
    print(f"results identical to serial: {same}")
    print(f"Dask cost per task here: {1e3 * overhead:.2f} ms (linear sweep of 400 points in "
          f"400 tasks vs in 4)")


def _task_overhead(client, ex) -> float:
    """Seconds each extra task costs: 400 one-point tasks against 4 hundred-point ones."""
    spec = make_spec(ex, "linear", np.linspace(0.5, 8.0, 400))
    times = []
    for size in (1, 100):
        t0 = time.perf_counter()
        run_sweep(spec, client=client, chunk_size=size)
        times.append(time.perf_counter() - t0)
    return (times[0] - times[1]) / (400 - 4)


if __name__ == "__main__":
    main()
