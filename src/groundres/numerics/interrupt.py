"""Stopping compiled loops cleanly: a process-wide stop flag and an interruptible call.

A compiled loop cannot raise ``KeyboardInterrupt``: while it runs, Python's
signal handler waits. So every long compiled loop of groundres takes the flag
:data:`STOP` (a one-element integer array) as an argument and returns with an
``INTERRUPTED`` status as soon as it is non-zero; its Python caller then
raises ``KeyboardInterrupt``, and nothing half-computed is returned as a result.

:func:`call_interruptible` runs a function in a worker thread while the main
thread waits, so that the signal lands in the main thread's wait (never inside
a compiled loop): on Ctrl-C it sets the flag, raises ``KeyboardInterrupt`` in
the worker (pure-Python loops stop at their next bytecode) and re-raises in
the main thread once the worker has unwound.
"""

from __future__ import annotations

import ctypes
import threading

import numpy as np

__all__ = ["STOP", "request_stop", "clear_stop", "stop_requested", "check_stop",
           "call_interruptible"]

#: The stop flag read by every compiled loop (0: run, 1: stop).
STOP = np.zeros(1, dtype=np.int64)


def request_stop() -> None:
    """Ask every compiled loop to return now (they report ``Status.INTERRUPTED``)."""
    STOP[0] = 1


def clear_stop() -> None:
    """Let compiled loops run again."""
    STOP[0] = 0


def stop_requested() -> bool:
    return bool(STOP[0])


def check_stop() -> None:
    """Raise ``KeyboardInterrupt`` if a stop was requested (for loops in Python)."""
    if STOP[0]:
        raise KeyboardInterrupt


def _raise_in(thread: threading.Thread, exc_type) -> None:
    ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread.ident),
                                               ctypes.py_object(exc_type))


def call_interruptible(fn, *args, grace: float = 10.0, poll: float = 0.05, **kwargs):
    """``fn(*args, **kwargs)`` in a worker thread; Ctrl-C stops it cleanly.

    Returns what ``fn`` returns, or re-raises what it raised. On
    ``KeyboardInterrupt`` (or any exception raised in the waiting thread, e.g.
    by a SIGTERM handler) the stop flag is set and the worker is asked to raise
    ``KeyboardInterrupt``; the exception is re-raised here once the worker has
    finished, or after ``grace`` seconds if it does not.
    """
    box: dict = {}

    def target():
        try:
            box["value"] = fn(*args, **kwargs)
        except BaseException as exc:  # noqa: BLE001 - handed to the waiting thread
            box["error"] = exc

    clear_stop()
    worker = threading.Thread(target=target, name="groundres-worker", daemon=True)
    worker.start()
    try:
        while worker.is_alive():
            worker.join(poll)
    except BaseException:
        request_stop()
        if worker.is_alive():
            _raise_in(worker, KeyboardInterrupt)
            worker.join(grace)
        raise
    finally:
        if not worker.is_alive():
            clear_stop()
    if "error" in box:
        raise box["error"]
    return box.get("value")
