"""How many threads the linear algebra may use: one, for the many small dense problems.

The harmonic-balance Jacobians, the equivalent-linearisation eigenproblems and the Floquet
monodromy products are matrices of tens to a few hundred rows, solved thousands of times.
A multithreaded BLAS spends more on waking its threads than on such a product, and on a
shared machine far more (measured here with the other core busy: a 100 x 100 eigenproblem
in 58 ms with the default threads, 9 ms with one; a torus harmonic balance of
``hammond1974_failed`` in 8.5 s against 1.7 s). :func:`single_blas_thread` runs a
function with the BLAS limited to one thread (``threadpoolctl``, the library numpy's and
scikit-learn's maintainers keep for this), restoring the limit after.

Finding the loaded BLAS libraries costs about 2 ms (threadpoolctl walks the process's
shared objects), more than many of the calls it guards: the controller is kept, and made
again only when modules were imported since (a module can bring a BLAS library of its own:
scipy's OpenBLAS is another library than numpy's, and a controller made before scipy was
imported left it at every core: ``identify`` of a 20 s, 8-channel record took 108 s instead
of 25 s on a busy 2-core machine, its least-squares SVDs multithreaded). A call inside a
call already limited (in the same thread) limits nothing.
"""

from __future__ import annotations

import functools
import sys
import threading

__all__ = ["single_blas_thread"]

_controller = None
_modules = 0                    # len(sys.modules) when the controller was made
_inside = threading.local()


def _blas_controller():
    global _controller, _modules
    if _controller is None or len(sys.modules) != _modules:
        from threadpoolctl import ThreadpoolController

        _controller = ThreadpoolController()
        _modules = len(sys.modules)
    return _controller


def single_blas_thread(fn):
    """Decorator: run ``fn`` with the BLAS limited to one thread (module docstring). A call
    inside a limited one limits again only when modules were imported since the limit was
    set (a BLAS library loaded inside the outer call, e.g. by a lazy scipy import); the
    outermost call restores every limit it and its inner calls set."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        state = _inside.__dict__
        if state.get("limits"):
            if state["modules"] != len(sys.modules):
                state["limits"].append(_blas_controller().limit(limits=1, user_api="blas"))
                state["modules"] = len(sys.modules)
            return fn(*args, **kwargs)
        state["limits"] = [_blas_controller().limit(limits=1, user_api="blas")]
        state["modules"] = len(sys.modules)
        try:
            return fn(*args, **kwargs)
        finally:
            for limiter in reversed(state.pop("limits")):
                limiter.restore_original_limits()
    return wrapper
