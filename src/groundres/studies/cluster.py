"""Sweep chunks on a Dask cluster: one task per chunk, results stored as they arrive.

Compiled kernels (numba, ``cache=True`` on disk) are warmed up once per worker
with :func:`groundres.studies.spec.warm_up` before any chunk runs, so no task pays a
compilation and a worker process loads the on-disk cache instead of compiling.
Chunks are sized (:func:`groundres.studies.spec.auto_chunk_size`) so that the ~2 ms a
task costs is under 1% of its work.
"""

from __future__ import annotations

import contextlib
import logging
import os
import uuid

import numpy as np

from ..errors import ModelError
from ..status import Status
from .analyses import get_analysis
from .spec import SweepSpec, chunk_bounds, compute_chunk, empty_arrays, warm_up

__all__ = ["dask_client", "run_chunks"]


@contextlib.contextmanager
def dask_client(scheduler: str | None = None, workers: int | None = None,
                processes: bool = True):
    """A ``distributed.Client``: to ``scheduler`` (``tcp://HOST:PORT``) or a new LocalCluster.

    Parameters
    ----------
    scheduler : str, optional
        Address of a running scheduler; if None a local cluster is started.
    workers : int, optional
        Workers of the local cluster (default: the number of CPUs), one thread each.
    processes : bool
        Local workers as processes (True) or threads in this process.
    """
    import dask
    from distributed import Client, LocalCluster

    if scheduler is not None:
        if not isinstance(scheduler, str) or "://" not in scheduler:
            raise ModelError(f"scheduler must be an address like tcp://HOST:PORT, "
                             f"got {scheduler!r}")
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise ModelError(f"scheduler {scheduler!r} cannot be reached: {exc}") from None
        with contextlib.closing(client):
            yield client
        return
    n = workers if workers is not None else (os.cpu_count() or 1)
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ModelError(f"workers must be an integer >= 1, got {workers!r}")
    # the workers' statistical profiler samples every 10 ms: CPU taken from the sweep
    with dask.config.set({"distributed.worker.profile.enabled": False}):
        # worker processes log at CRITICAL only: a task's failure reaches the caller as its
        # exception; at ERROR, a worker whose scheduler went away on Ctrl-C printed
        # heartbeat tracebacks after the command's one line
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=processes,
                               dashboard_address=None, silence_logs=logging.CRITICAL)
        with contextlib.closing(cluster), contextlib.closing(Client(cluster)) as client:
            yield client


def run_chunks(client, spec: SweepSpec, todo, chunk_size: int, handle) -> dict:
    """Compute the chunks ``todo`` on ``client``; ``handle(chunk, arrays)`` as each finishes.

    A task that fails as a whole (a worker lost) is recorded: its points get
    status ``"failed"`` and the reason. Interrupting (an exception from ``handle``,
    Ctrl-C) cancels the tasks not yet finished; stored chunks stay stored.

    Returns
    -------
    dict
        Seconds of the warm-up on each worker, by worker address.
    """
    from distributed import as_completed
    from distributed.client import CancelledError

    if not todo:
        return {}
    warm = client.run(warm_up, spec)
    # fresh keys per run (hash=False, a uuid): a rerun right after an interruption
    # must not meet the previous run's data or futures while the scheduler is still
    # releasing them (seen: its tasks were cancelled with them)
    remote = client.scatter(spec, broadcast=True, hash=False)
    tag = f"{spec.fingerprint[:10]}-{uuid.uuid4().hex[:8]}"
    futures = {client.submit(compute_chunk, remote, c, chunk_size, pure=False,
                             key=f"groundres-{tag}-chunk-{c}"): c for c in todo}
    try:
        for future in as_completed(futures):
            chunk = futures[future]
            try:
                arrays = future.result()
            except CancelledError:
                continue            # cancelled from outside: not stored, a rerun computes it
            except Exception as exc:  # noqa: BLE001 - any task failure is recorded
                arrays = _failed_chunk(spec, chunk, chunk_size, exc)
            future.release()
            handle(chunk, arrays)
    finally:
        client.cancel(list(futures))
    return warm


def _failed_chunk(spec, chunk, chunk_size, exc) -> dict:
    start, stop = chunk_bounds(spec, chunk, chunk_size)
    out = empty_arrays(get_analysis(spec.analysis), stop - start, Status.FAILED)
    out["message"] = np.full(stop - start, f"task failed: {type(exc).__name__}: {exc}"[:500])
    return out
