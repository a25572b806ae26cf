"""A right-hand side compiled into the integrator's stage loop, cached on disk by name.

The DOP853 step loop (:func:`~groundres.numerics.integrate.dop853.drive_kernel`) is
compiled once for every right-hand side; per step it calls a ``stages`` function
through a function value, and that function evaluates the right-hand side at
the 12 (or 15) stages with the right-hand side compiled in: a call the compiler
sees into, not one through a function value per stage (which costs about as
much as a small right-hand side itself). :class:`FusedRhs` holds that
``stages`` function, for one ``rhs(aux, t, y, p, dydt)`` and one constant
``aux``, and the right-hand side alone for calls from Python.

``aux`` is typed at compile time: a tuple of ints arrives as literals, so the
right-hand side is compiled for those values (sizes, codes: loops of known
length, branches decided) while the numbers stay in ``p``. Both functions are
closures over ``(rhs, aux)``; their disk-cache entries are named by a key that
is the same in every process (:func:`groundres.numerics.jit.compile_keyed`):
``rhs`` by module, name and source, ``aux`` by value, and the integrator's
stage sums by source. On a cold cache the stage loop compiles in a second
process while this one compiles the step loop, when a core is free for it
(:func:`groundres.numerics.jit.compile_elsewhere`).
"""

from __future__ import annotations

import ast
import hashlib
import importlib
import threading
from functools import lru_cache

from numba import njit

from ..interrupt import shielded
from ..jit import (cached, compile_elsewhere, compile_keyed, keyed_cached, scalar_loops,
                   source_fingerprint)
from .dop853 import (RHS_SIGNATURE, STAGE_SUM_SIGNATURE, STAGES_SIGNATURE, alone,
                     drive_compiled, drive_function, drive_kernel, stages_with)
from .stages import stage_sum

__all__ = ["FusedRhs", "fused", "compile_fused"]

_MAKERS = {"stages": (stages_with, STAGES_SIGNATURE), "rhs": (alone, RHS_SIGNATURE)}
_OPTIONS = dict(nogil=True, error_model="numpy")
#: the stage loop allocates nothing: without numba's reference counting it takes and
#: gives back no reference to its five arrays at each call, once a step (their
#: owner, the step loop, holds them; measured 4-7 % of the paper run)
_EXTRA = {"stages": dict(_nrt=False), "rhs": {}}


class FusedRhs:
    """The right-hand side ``rhs(aux, t, y, p, dydt)`` compiled into the stage loop.

    ``rhs`` is a numba function (``njit`` without a signature: it is compiled for
    the type of ``aux``). :attr:`stages` is the stage loop with ``rhs`` compiled in
    (:data:`~groundres.numerics.integrate.dop853.STAGES_SIGNATURE`: all a run
    needs), :attr:`rhs` the right-hand side alone
    (:data:`~groundres.numerics.integrate.RHS_SIGNATURE`), each compiled on first
    use, or loaded from the disk cache. Callable as ``fused(t, y, p, dydt)`` (the
    latter). :func:`groundres.numerics.integrate.solve` takes it as its ``rhs``.
    Make them with :func:`fused`.

    ``helpers``: ``(function, signature)`` pairs of numba functions with their own
    disk cache that ``rhs`` calls; on a cold cache :meth:`prepare` compiles them
    first, here, so that the second process compiling ``rhs`` finds them cached.
    """

    def __init__(self, rhs, aux, helpers=()):
        self.function, self.aux, self.helpers = rhs, aux, tuple(helpers)
        self.key = _cache_key(rhs, aux)
        self._name = _describe((rhs, aux), sources=False)
        self._compiled = {}

    #: what :func:`groundres.numerics.integrate.solve` checks: callable with this signature
    signatures = (RHS_SIGNATURE.args,)

    def _py(self, name):
        fn = _MAKERS[name][0](self.function, self.aux)
        if self.key is not None:
            # A name of its own: numba names a compiled closure by its qualified name and
            # a counter of the process that compiled it, so closures loaded from the cache
            # can share a symbol, and the address looked up by name is then another's
            # (measured: a second kernel's stage loop ran for the first). The name leaves
            # the sources out: one cache index per (rhs, aux), whose entry an edited
            # source replaces (jit.compile_keyed)
            tag = hashlib.sha256(f"{name}|{self._name}".encode()).hexdigest()[:16]
            fn.__name__ = f"{fn.__name__}_{tag}"
            fn.__qualname__ = f"{fn.__qualname__}_{tag}"
        return fn

    def _get(self, name):
        fn = self._compiled.get(name)
        if fn is not None:
            return fn
        with _LOCK:
            return self._compile(name)

    def _compile(self, name):
        fn = self._compiled.get(name)
        if fn is None:
            with shielded(), scalar_loops():    # no interrupt inside numba's callbacks
                try:
                    fn = self._build(name, dict(_OPTIONS, **_EXTRA[name]))
                except Exception:       # noqa: BLE001 - _nrt is numba's internal option:
                    if not _EXTRA[name]:    # without it, the same function, a bit slower
                        raise
                    fn = self._build(name, _OPTIONS)
            self._compiled[name] = fn
        return fn

    def _build(self, name, opts):
        sig = _MAKERS[name][1]
        if self.key is None:
            return njit(sig, **opts)(self._py(name))
        return compile_keyed(self._py(name), sig, f"{name}|{self.key}", **opts)

    @property
    def stages(self):
        """The compiled stage loop."""
        return self._get("stages")

    @property
    def rhs(self):
        """The compiled right-hand side alone."""
        return self._get("rhs")

    def cached(self) -> bool:
        """True when numba's disk cache holds the stage loop (or it cannot be cached)."""
        return self.key is None or keyed_cached(self._py("stages"), f"stages|{self.key}")

    def prepare(self) -> None:
        """Compile, or load, the step loop and the stage loop (what a run needs).

        On a cold cache the stage loop compiles in a second process while this one
        compiles the step loop; then this one loads it from the cache.
        """
        if "stages" in self._compiled:
            return
        with _LOCK:                     # solve_batch's threads: one compiles, the others wait
            self._prepare()

    def _prepare(self) -> None:
        if "stages" in self._compiled:
            return
        if not (drive_compiled() or cached(drive_function())):
            specs = _specs(self.function, self.aux)
            needed = specs is not None and not self.cached()
            with compile_elsewhere(f"{__name__}:compile_fused", args=specs or (),
                                   needed=needed):
                # what the second process needs early first (it loads them from the
                # cache), then the step loop, which only this process needs
                with shielded(), scalar_loops():
                    for function, sig in self.helpers + ((stage_sum, STAGE_SUM_SIGNATURE),):
                        function.compile(sig)
                drive_kernel()
        _ = self.stages

    def __call__(self, t, y, p, dydt) -> None:
        self.rhs(t, y, p, dydt)


_FUSED: dict = {}
_LOCK = threading.RLock()


def fused(rhs, aux, helpers=()) -> FusedRhs:
    """The :class:`FusedRhs` of ``rhs(aux, t, y, p, dydt)`` (one per ``(rhs, aux)``)."""
    key = (rhs, aux)
    with _LOCK:
        if key not in _FUSED:
            _FUSED[key] = FusedRhs(rhs, aux, helpers)
        return _FUSED[key]


def compile_fused(rhs_spec: str, aux_spec: str) -> None:
    """Compile the stage loop of a :class:`FusedRhs` into the disk cache (what the second
    process of :meth:`FusedRhs.prepare` runs)."""
    _ = fused(_resolve(rhs_spec), _resolve(aux_spec)).stages


@lru_cache(maxsize=None)
def _fingerprint(*modules):
    try:
        return source_fingerprint(*modules)
    except (ImportError, AttributeError, TypeError, ValueError, OSError):
        return None                     # no source file to name it by


def _function_name(obj):
    py = getattr(obj, "py_func", None)
    if py is None or py.__closure__ is not None or "<locals>" in py.__qualname__:
        return None                     # not found again by name in another process
    return py.__module__, py.__qualname__


def _describe(obj, sources=True):
    """A name for ``obj`` that is the same in every process (with the source of the
    functions in it), or None."""
    name = _function_name(obj)
    if name is not None:
        source = _fingerprint(name[0]) if sources else ""
        return None if source is None else f"{name[0]}.{name[1]}@{source}"
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return repr(obj)
    if isinstance(obj, tuple):
        parts = [_describe(x, sources) for x in obj]
        return None if None in parts else "(" + ",".join(parts) + ")"
    return None


def _cache_key(rhs, aux):
    """rhs, aux, and the sources compiled in beside dop853.py (numba checks its stamp)."""
    parts = (_describe(rhs), _describe(aux))
    if None in parts:
        return None
    stages = __name__.rsplit(".", 1)[0] + ".stages"
    return "|".join(parts + (_fingerprint(stages, "groundres.numerics.tableau"),))


def _spec(obj):
    """``obj`` as a string another process can rebuild (:func:`_resolve`), or None."""
    name = _function_name(obj)
    if name is not None:
        return f"function:{name[0]}:{name[1]}"
    try:
        if ast.literal_eval(repr(obj)) == obj:
            return f"literal:{obj!r}"
    except (ValueError, SyntaxError):
        pass
    return None


def _specs(rhs, aux):
    specs = (_spec(rhs), _spec(aux))
    return None if None in specs else specs


def _resolve(spec: str):
    kind, _, rest = spec.partition(":")
    if kind == "literal":
        return ast.literal_eval(rest)
    module, _, qualname = rest.partition(":")
    obj = importlib.import_module(module)
    for part in qualname.split("."):
        obj = getattr(obj, part)
    return obj
