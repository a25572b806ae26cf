"""Chunks on a Dask cluster: one task per chunk, results stored as they arrive.

:func:`tasks` runs the chunks of a sweep and of a reliability study alike
(:func:`groundres.studies.chunks.run_chunks`).

Compiled kernels (numba, ``cache=True`` on disk) are warmed up once per worker
with :func:`groundres.studies.spec.warm_up` before a sweep's chunks run, so no task
pays a compilation and a worker process loads the on-disk cache instead of compiling.
Chunks are sized (:func:`groundres.studies.spec.auto_chunk_size`) so that the ~2 ms a
task costs is under 1% of its work.
"""

from __future__ import annotations

import contextlib
import logging
import os
import uuid

from ..errors import ModelError
from ..validation import check_count

__all__ = ["dask_client", "check_scheduler", "check_client", "tasks"]


#: the address schemes a Dask scheduler listens on
SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")
#: Most workers of a local cluster (one process each, on this machine): --workers
#: 99999999999999999999 was taken and the cluster's start hung
MAX_WORKERS = 256


def check_client(client):
    """``client`` if it is None or a Dask client (what a study's chunks are submitted to):
    ModelError for anything else, which reached an AttributeError (``client.scatter``)."""
    if client is not None and not all(callable(getattr(client, a, None)) for a in
                                      ("submit", "scatter", "scheduler_info")):
        raise ModelError(f"client must be a distributed.Client (or None: run here), got "
                         f"{type(client).__name__} {client!r}"[:200])
    return client


def check_scheduler(address, name: str = "scheduler") -> str:
    """``address`` if it is a scheduler address ``SCHEME://HOST:PORT`` (port 1-65535), else
    ModelError naming ``name``, the value and the form (before anything is computed)."""
    from urllib.parse import urlsplit

    form = f"an address like tcp://HOST:PORT (scheme one of {', '.join(SCHEMES)}, port 1-65535)"
    if not isinstance(address, str) or "://" not in address:
        raise ModelError(f"{name} must be {form}, got {address!r}")
    parts = urlsplit(address)
    try:
        port = parts.port
    except ValueError:
        port = None
    if parts.scheme not in SCHEMES or not parts.hostname or port is None or not 1 <= port \
            or parts.path not in ("", "/") or parts.query or parts.fragment:
        raise ModelError(f"{name} must be {form}, got {address!r}")
    return address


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
        check_scheduler(scheduler)
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise ModelError(f"scheduler {scheduler!r} cannot be reached: {exc}") from None
        with contextlib.closing(client):
            yield client
        return
    n = workers if workers is not None else min(os.cpu_count() or 1, MAX_WORKERS)
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ModelError(f"workers must be an integer >= 1, got {workers!r}")
    n = check_count("workers", n, 1, MAX_WORKERS)
    # the workers' statistical profiler samples every 10 ms: CPU taken from the sweep
    with dask.config.set({"distributed.worker.profile.enabled": False}):
        # worker processes log at CRITICAL only: a task's failure reaches the caller as its
        # exception; at ERROR, a worker whose scheduler went away on Ctrl-C printed
        # heartbeat tracebacks after the command's one line
        # the dashboard on a free port (":0"): the default 8787 of another cluster on this
        # machine made it warn on stderr
        try:
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=processes,
                                   dashboard_address=":0", silence_logs=logging.CRITICAL)
        except BaseException:
            _forget_unstarted()
            raise
        client = None
        try:
            client = Client(cluster)
            yield client
            client.close()
            cluster.close()
        except BaseException:
            # Ctrl-C, SIGTERM, an error: end at once; also a Ctrl-C during the closes
            # above, which left the cluster to distributed's exit handler: it waited 10 s
            # for the cluster's close, then the command ended (a sweep interrupted as it
            # finished stopped in 10.6 s)
            _stop_now(cluster, client)
            raise


def _stop_now(cluster, client) -> None:
    """End a local cluster without waiting for its busy workers: their processes are
    terminated (a worker in a compiled task answers a polite close only after the task,
    seconds), then the client and cluster are closed with short timeouts."""
    for nanny in list(getattr(cluster, "workers", {}).values()):
        proc = getattr(getattr(nanny, "process", None), "process", None)
        try:
            if proc is not None:
                proc.terminate()
        except Exception:  # noqa: BLE001 - already gone
            pass
    for part in (client, cluster):
        try:
            if part is not None:
                part.close(timeout=1)
        except Exception:  # noqa: BLE001 - closing after an interruption: best effort
            pass
    _forget_unstarted()


def _forget_unstarted() -> None:
    """Drop the clusters whose start was interrupted (Ctrl-C during ``LocalCluster``) from
    distributed's exit hook, which would close them at exit and print an AssertionError
    traceback after the command's one line (their worker processes end with this one)."""
    try:
        from distributed.deploy.spec import SpecCluster

        SpecCluster._instances.clear()
    except (ImportError, AttributeError):      # another distributed: nothing to drop
        pass


def tasks(client, todo, function, payload, args, failed=None, kwargs=None):
    """Yield ``(chunk, function(payload, *args(chunk), **kwargs))`` as the tasks finish.

    ``payload`` is sent to every worker once. A task that fails as a whole (a worker
    lost) yields ``failed(chunk, exc)`` (raises without ``failed``); one cancelled from
    outside yields nothing (a rerun computes it). Interrupting (an exception from the
    caller, Ctrl-C) cancels the tasks not yet finished.
    """
    from distributed import as_completed
    from distributed.client import CancelledError

    # fresh keys per run (hash=False, a uuid): a rerun right after an interruption
    # must not meet the previous run's data or futures while the scheduler is still
    # releasing them (seen: its tasks were cancelled with them)
    remote = client.scatter(payload, broadcast=True, hash=False)
    tag = uuid.uuid4().hex[:12]
    futures = {client.submit(function, remote, *args(c), pure=False, **(kwargs or {}),
                             key=f"groundres-{tag}-chunk-{c}"): c for c in todo}
    try:
        for future in as_completed(futures):
            chunk = futures[future]
            try:
                arrays = future.result()
            except CancelledError:
                continue
            except Exception as exc:  # noqa: BLE001 - any task failure is recorded
                if failed is None:
                    raise
                arrays = failed(chunk, exc)
            future.release()
            yield chunk, arrays
    finally:
        client.cancel(list(futures))
