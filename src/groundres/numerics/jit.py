"""Compiling numba functions: two at once on a cold cache, and disk-cache entries by name.

Generic (nothing here knows about rotors). numba compiles one function at a
time per process (a global compiler lock), and a cold start of a simulation
compiles independent functions: the integrator's step loop and the caller's
right-hand side, each for seconds. On a machine with a core to spare
:func:`compile_elsewhere` compiles one of them in a second Python process
while this one compiles the other; the second process writes numba's disk
cache, from which this process then loads the function (a fraction of a
second). With a warm cache nothing is started.

The second process is a plain ``python -c`` that imports a module and calls
one function of it (``"package.module:function"``, with string arguments); it
inherits the environment (so ``NUMBA_CACHE_DIR`` and the cache location numba
picks are the same), prints nothing, and is killed if this process is
interrupted or fails before it finishes. If it fails, the caller simply
compiles the function itself: the result is the same, only slower.

:func:`compile_keyed` caches closures over compiled functions (which numba's
own cache key cannot name across processes) under a key the caller gives;
:func:`source_fingerprint` names modules by their source.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.util
import os
import subprocess
import sys

__all__ = ["cached", "compile_elsewhere", "core_free", "BackgroundCompile",
           "source_fingerprint", "compile_keyed", "keyed_cached", "scalar_loops"]

_RUN = ("import importlib, sys; m, f = sys.argv[1].split(':'); "
        "getattr(importlib.import_module(m), f)(*sys.argv[2:])")


def cached(py_func) -> bool:
    """True when numba's disk cache holds a current compiled version of ``py_func``.

    ``py_func`` is the plain Python function (before ``njit``). False when its
    cache index is missing or stale (the source changed). If numba's cache
    cannot be inspected, True: the caller then compiles in-process, as
    without this module.
    """
    try:
        from numba.core.caching import FunctionCache

        return bool(FunctionCache(py_func)._cache_file._load_index())
    except Exception:                   # noqa: BLE001 - an internal API: fall back safely
        return True


@contextlib.contextmanager
def scalar_loops():
    """numba compiles without LLVM's loop vectoriser inside the block.

    For kernels whose loops run over a few components (a state of 6 to 20): the
    vector versions of each loop, with their runtime checks, are compile time spent
    on code that does not run faster (measured: the integrator's loops and the paper
    model's stage loop 0.4 s less to compile, the same run time). numba reads the
    setting each time it builds its optimiser, so the block changes only what is
    compiled in it; the setting is restored after.
    """
    from numba.core import config

    before = config.LOOP_VECTORIZE
    config.LOOP_VECTORIZE = 0
    try:
        yield
    finally:
        config.LOOP_VECTORIZE = before


def source_fingerprint(*modules: str) -> str:
    """A hash of the source files of the named modules (found, not imported)."""
    digest = hashlib.sha256()
    for name in modules:
        with open(importlib.util.find_spec(name).origin, "rb") as src:
            digest.update(src.read())
    return digest.hexdigest()[:16]


def compile_keyed(py_func, signature, key: str, **options):
    """``njit(signature, cache=True, **options)(py_func)``, its disk-cache entry named by ``key``.

    For closures over numba functions (a step loop with its right-hand side compiled
    in): numba names a closure's cache entry by its values, pickled, and a compiled
    function pickles with a random identity, so a second process would never find the
    entry. ``key`` (a string) must name everything the closure compiles that its own
    source file does not (numba checks that file's stamp): the values, and the
    sources of the modules whose functions it compiles in (:func:`source_fingerprint`).
    The cache index holds one entry per function (``py_func``'s qualified name): an
    entry under another key is dropped when this one is saved. If numba's cache
    cannot be keyed so (its internals changed), the function is compiled without the
    disk cache: the same result, compiled in every process.
    """
    from numba import njit

    dispatcher = njit(**options)(py_func)
    try:
        dispatcher._cache = _keyed_cache(py_func, key)
    except Exception:                   # noqa: BLE001 - an internal API: fall back safely
        pass
    dispatcher.compile(signature)
    dispatcher.disable_compile()
    return dispatcher


def keyed_cached(py_func, key: str) -> bool:
    """True when numba's disk cache holds the entry ``key`` of :func:`compile_keyed` for
    ``py_func`` (True too if the cache cannot be inspected, as :func:`cached`)."""
    try:
        cache = _keyed_cache(py_func, key)
        return any(k[2] == cache.names for k in cache._cache_file._load_index())
    except Exception:                   # noqa: BLE001 - an internal API: fall back safely
        return True


def _keyed_cache(py_func, key):
    from numba.core.caching import FunctionCache

    names = (hashlib.sha256(py_func.__code__.co_code).hexdigest(),
             hashlib.sha256(key.encode()).hexdigest())

    class KeyedCache(FunctionCache):
        def _index_key(self, sig, codegen):
            return (sig, codegen.magic_tuple(), names)

        def _save_overload(self, sig, data):
            # one entry per function: those from other sources (an edited module) go,
            # and their data files are reused, instead of piling up with every edit
            try:
                index = self._cache_file._load_index()
                stale = [k for k in index if k[2] != names]
                if stale:
                    self._cache_file._save_index({k: v for k, v in index.items()
                                                  if k not in stale})
            except Exception:           # noqa: BLE001 - internal API: keep them instead
                pass
            super()._save_overload(sig, data)

    cache = KeyedCache(py_func)
    cache.names = names
    return cache


class BackgroundCompile:
    """A second process compiling one function into numba's disk cache.

    Use as a context manager around the work done meanwhile: on a normal exit
    it waits for the process (at most ``timeout`` seconds); on an exception
    (``KeyboardInterrupt`` included) it kills it. :attr:`ok` tells whether the
    process finished with exit status 0, :attr:`running` whether it is still going.
    """

    def __init__(self, target: str, timeout: float = 300.0, args=()):
        self.target = target
        self.timeout = float(timeout)
        self.ok = False
        self._proc = subprocess.Popen([sys.executable, "-c", _RUN, target, *args],
                                      stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL)

    @property
    def running(self) -> bool:
        """True while the second process has not exited."""
        return self._proc.poll() is None

    def __enter__(self) -> BackgroundCompile:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.wait()
        else:
            self.cancel()

    def wait(self) -> bool:
        try:
            self.ok = self._proc.wait(self.timeout) == 0
        except BaseException:
            self.cancel()
            raise
        return self.ok

    def cancel(self) -> None:
        if self._proc.poll() is None:
            self._proc.kill()
            self._proc.wait()
        self.ok = False


class _Nothing:
    ok = False

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        return None


def compile_elsewhere(target: str, *, py_funcs=(), args=(), needed=None):
    """Compile ``target`` (``"module:function"``, called with the strings ``args``) in a
    second process, if it helps.

    Returns a context manager (:class:`BackgroundCompile`, or one that does
    nothing): started only when the work is ``needed`` (default: any of
    ``py_funcs``, the plain functions the target compiles, is missing from
    numba's disk cache) and a core is free for it (:func:`core_free`).
    ``GROUNDRES_NO_BACKGROUND_COMPILE=1`` turns it off,
    ``GROUNDRES_BACKGROUND_COMPILE=1`` on whatever the load.
    """
    if needed is None:
        needed = not all(cached(f) for f in py_funcs)
    forced = os.environ.get("GROUNDRES_BACKGROUND_COMPILE") == "1"
    if (os.environ.get("GROUNDRES_NO_BACKGROUND_COMPILE") == "1" or not needed
            or not (forced or core_free())):
        return _Nothing()
    try:
        return BackgroundCompile(target, args=args)
    except OSError:                     # no process could be started: compile here
        return _Nothing()


def core_free() -> bool:
    """True when a second process would have a core of its own: two or more cores and a
    one-minute load average below ``cores - 1.5``. On a busy machine the second process
    only takes time from this one, and its own start (Python, numpy, numba: about a
    second) is lost (measured on 2 cores at load 2.6: a cold ``simulate`` 7.3 s with it,
    5.6 s without). True if the load cannot be read."""
    cores = os.cpu_count() or 1
    if cores < 2:
        return False
    try:
        return os.getloadavg()[0] < cores - 1.5
    except (OSError, AttributeError):
        return True
