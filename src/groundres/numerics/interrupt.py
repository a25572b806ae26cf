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

import contextlib
import ctypes
import os
import signal
import threading

import numpy as np

__all__ = ["STOP", "request_stop", "clear_stop", "stop_requested", "check_stop",
           "call_interruptible", "shielded"]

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


_lock = threading.Lock()
_depth: dict = {}           # thread ident -> nesting depth of shielded()
_pending: set = set()       # threads whose interrupt waits for the end of their shield


def _interrupt(thread: threading.Thread) -> None:
    """Raise KeyboardInterrupt in ``thread`` now, or when its shielded block ends."""
    with _lock:
        if _depth.get(thread.ident):
            _pending.add(thread.ident)
            return
    _raise_in(thread, KeyboardInterrupt)


@contextlib.contextmanager
def shielded():
    """A block that Ctrl-C and SIGTERM do not interrupt; they take effect when it ends.

    For code that C calls back into Python, such as numba's compiler (its LLVM
    object-cache callback): an exception raised inside a ctypes callback is
    printed as "Exception ignored" and lost, and the compilation then fails with
    an unrelated error. In the main thread the signals are held (handlers
    swapped for a recorder, the originals run at the end); in a worker of
    :func:`call_interruptible` the asynchronous ``KeyboardInterrupt`` waits.
    Keep the block short (seconds): the interrupt waits for it.
    """
    ident = threading.get_ident()
    main = threading.current_thread() is threading.main_thread()
    caught, previous = [], {}
    if main:
        for sig in (signal.SIGINT, signal.SIGTERM):
            previous[sig] = signal.signal(sig, lambda signum, _frame: caught.append(signum))
    with _lock:
        _depth[ident] = _depth.get(ident, 0) + 1
    try:
        yield
    finally:
        with _lock:
            _depth[ident] -= 1
            late = _depth[ident] == 0 and ident in _pending
            if _depth[ident] == 0:
                del _depth[ident]
                _pending.discard(ident)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        for signum in caught[:1]:
            handler = previous[signum]
            if callable(handler):
                handler(signum, None)
            elif handler == signal.SIG_DFL:
                os.kill(os.getpid(), signum)
        if late:
            raise KeyboardInterrupt


def call_interruptible(fn, *args, grace: float = 10.0, poll: float = 0.05, **kwargs):
    """``fn(*args, **kwargs)`` in a worker thread; Ctrl-C stops it cleanly.

    Returns what ``fn`` returns, or re-raises what it raised. On
    ``KeyboardInterrupt`` (or any exception raised in the waiting thread, e.g.
    by a SIGTERM handler) the stop flag is set and the worker is asked to raise
    ``KeyboardInterrupt``; the exception is re-raised here once the worker has
    finished, or after ``grace`` seconds if it does not.
    """
    box: dict = {}
    # an Event, not Thread.join: a join interrupted by a signal can leave is_alive()
    # False while the thread still runs (CPython 3.11), so the worker was not waited for
    finished = threading.Event()

    def target():
        try:
            box["value"] = fn(*args, **kwargs)
        except BaseException as exc:  # noqa: BLE001 - handed to the waiting thread
            box["error"] = exc
        finally:
            finished.set()

    clear_stop()
    worker = threading.Thread(target=target, name="groundres-worker", daemon=True)
    try:
        worker.start()                  # inside: a signal during start still stops the worker
        while not finished.wait(poll):
            pass
    except BaseException:
        request_stop()
        if worker.ident is not None and not finished.is_set():
            _interrupt(worker)
            finished.wait(grace)
        raise
    finally:
        if finished.is_set():
            clear_stop()
    if "error" in box:
        raise box["error"]
    return box.get("value")
