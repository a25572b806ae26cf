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
shared objects), more than many of the calls it guards: one controller is made per
process, and a call inside a call already limited (in the same thread) limits nothing.
"""

from __future__ import annotations

import functools
import threading

__all__ = ["single_blas_thread"]

_controller = None
_inside = threading.local()


def _blas_controller():
    global _controller
    if _controller is None:
        from threadpoolctl import ThreadpoolController

        _controller = ThreadpoolController()
    return _controller


def single_blas_thread(fn):
    """Decorator: run ``fn`` with the BLAS limited to one thread (module docstring)."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        if getattr(_inside, "depth", 0):
            return fn(*args, **kwargs)
        _inside.depth = 1
        try:
            with _blas_controller().limit(limits=1, user_api="blas"):
                return fn(*args, **kwargs)
        finally:
            _inside.depth = 0
    return wrapper
