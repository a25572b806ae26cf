"""How many threads the linear algebra may use: one, for the many small dense problems.

The harmonic-balance Jacobians, the equivalent-linearisation eigenproblems and the Floquet
monodromy products are matrices of tens to a few hundred rows, solved thousands of times.
A multithreaded BLAS spends more on waking its threads than on such a product, and on a
shared machine far more (measured here with the other core busy: a 100 x 100 eigenproblem
in 58 ms with the default threads, 9 ms with one; a torus harmonic balance of
``hammond1974_failed`` in 8.5 s against 1.7 s). :func:`single_blas_thread` runs a
function with the BLAS limited to one thread (``threadpoolctl``, the library numpy's and
scikit-learn's maintainers keep for this), restoring the limit after.
"""

from __future__ import annotations

import functools

__all__ = ["single_blas_thread"]


def single_blas_thread(fn):
    """Decorator: run ``fn`` with the BLAS limited to one thread (module docstring)."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        from threadpoolctl import threadpool_limits

        with threadpool_limits(limits=1, user_api="blas"):
            return fn(*args, **kwargs)
    return wrapper
