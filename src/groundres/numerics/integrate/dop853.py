"""Compiled kernel of the adaptive Dormand-Prince 8(5,3) integrator (DOP853).

The method is the explicit Runge-Kutta pair of Hairer, Norsett & Wanner,
*Solving Ordinary Differential Equations I*, Sec. II.10 (code DOP853): 12
stages of order 8, an error estimate combining the embedded 5th- and 3rd-order
formulas, and a 7th-degree continuous extension from 3 extra stages, used to
fill the output times; the starting step of Sec. II.4. The tableau is data
(:mod:`groundres.numerics.tableau`, unrolled into :mod:`.stages`).

The kernel knows nothing of the equations it integrates: the right-hand side is
a first-class function ``rhs(t, y, p, dydt)`` of the signature
:data:`RHS_SIGNATURE` (a numba ``FunctionType``), given by the caller with its
flat parameter vector ``p``. Because the argument's type is the signature and
not the particular function, the kernel is compiled once (on first use) and
cached on disk for every right-hand side. It releases the GIL (``nogil``) so
that runs proceed in threads, and checks a stop flag at every step so that an
interrupted run returns at once with a status.

Speed: the stage sums are a leaf function (it calls nothing that takes arrays),
so numba prunes its reference counting; a view such as ``K[:, s]`` is never
made in the loop (each costs two atomic operations). Compile time (the first
run of a fresh install pays it): one function for the step loop, with every
helper written out in it, and one for the unrolled stage sums.

Integration runs forward in time (``t1 > t0``); the starting-step estimate is
Hairer's with the ``y0 + h0 f0`` probe.
"""

import math

import numpy as np
from numba import njit, types

from .. import tableau as _tab
from ..interrupt import shielded
from .stages import dense_terms, error_terms, stage_sum

#: ``rhs(t, y, p, dydt)``: writes ``dy/dt`` at ``(t, y)`` with parameters ``p``.
RHS_SIGNATURE = types.void(types.float64, types.float64[::1], types.float64[::1],
                           types.float64[::1])
RHS_TYPE = types.FunctionType(RHS_SIGNATURE)

N_STAGES = _tab.N_STAGES                    # 12
#: the nodes c of the tableau (16 entries: the 12 stages, the FSAL one, 3 dense ones)
NODES = np.ascontiguousarray(_tab.C, dtype=np.float64)

#: status codes returned by the kernel (the front end maps them to ``Status``)
DONE, UNDERFLOW, MAX_STEPS, NONFINITE, INTERRUPTED = 0, -1, -2, -3, -4

_SAFETY, _MIN_FACTOR, _MAX_FACTOR = 0.9, 0.2, 10.0
_EXPONENT = -1.0 / 8.0                       # error estimator of order 7 (Hairer II.10)


@njit(cache=True, nogil=True, error_model="numpy")
def _first_guess(y, f, atol, rtol, probe):
    """Hairer's first guess h0 of the starting step (Sec. II.4); ``probe = y + h0 f``."""
    n = y.size
    d0, d1 = 0.0, 0.0
    for i in range(n):
        sc = atol[i] + abs(y[i]) * rtol
        d0 += (y[i] / sc) ** 2
        d1 += (f[i] / sc) ** 2
    # d0, d1 >= 1e-5 in the RMS norm, then h0 = 0.01 d0 / d1
    h0 = 0.01 * math.sqrt(d0 / d1) if d0 >= 1e-10 * n and d1 >= 1e-10 * n else 1e-6
    for i in range(n):
        probe[i] = y[i] + h0 * f[i]
    return h0


@njit(cache=True, nogil=True, error_model="numpy")
def _starting_step(y, f, f_probe, atol, rtol, h0):
    """The starting step of order 8 from the probe's derivative (Sec. II.4)."""
    n = y.size
    d1, d2 = 0.0, 0.0
    for i in range(n):
        sc = atol[i] + abs(y[i]) * rtol
        d1 += (f[i] / sc) ** 2
        d2 += ((f_probe[i] - f[i]) / sc) ** 2
    d2 = math.sqrt(d2 / n) / h0
    d1 = math.sqrt(d1 / n)
    h1 = max(1e-6, h0 * 1e-3) if (d1 <= 1e-15 and d2 <= 1e-15) else \
        (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100.0 * h0, h1)


@njit(cache=True, nogil=True, error_model="numpy")
def _error_norm(K, y, y_new, solution, atol, rtol, h):
    """Hairer's combined 5th/3rd-order error norm of a step; copies ``solution`` to ``y_new``."""
    n = y.size
    e5, e3 = 0.0, 0.0
    for i in range(n):
        y_new[i] = solution[i]
        a5, a3 = error_terms(K, i)
        sc = atol[i] + rtol * max(abs(y[i]), abs(y_new[i]))
        e5 += (a5 / sc) ** 2
        e3 += (a3 / sc) ** 2
    return 0.0 if e5 == 0.0 and e3 == 0.0 else h * e5 / math.sqrt((e5 + 0.01 * e3) * n)


@njit(cache=True, nogil=True, error_model="numpy")
def _output(K, y, y_new, t, t_new, h, t_eval, ie, ys, coef):
    """``ys[ie], ...`` at the output times up to ``t_new = t + h`` from the 7th-degree
    extension (stages 13-15 in K); returns the next ``ie``."""
    n, ns = y.size, N_STAGES
    for i in range(n):                    # the 7 rows of the extension
        dy = y_new[i] - y[i]
        coef[0, i] = dy
        coef[1, i] = h * K[0, i] - dy
        coef[2, i] = 2.0 * dy - h * (K[ns, i] + K[0, i])
        d0, d1, d2, d3 = dense_terms(K, i)
        coef[3, i], coef[4, i], coef[5, i], coef[6, i] = h * d0, h * d1, h * d2, h * d3
    while ie < t_eval.size and t_eval[ie] <= t_new:
        x = (t_eval[ie] - t) / h
        u = 1.0 - x
        for i in range(n):   # y + x (F0 + (1-x)(F1 + x (F2 + (1-x)(F3 + ... x F6))))
            v = coef[0, i] + u * (coef[1, i] + x * (coef[2, i] + u * (
                coef[3, i] + x * (coef[4, i] + u * (coef[5, i] + x * coef[6, i])))))
            ys[ie, i] = y[i] + x * v
        ie += 1
    return ie


def _steps(rhs, aux, t, t1, y, f, p, rtol, atol, h_abs, max_step, max_steps, t_eval, ie, ys,
           stop, nodes, stats):
    """Adaptive DOP853 steps from ``(t, y)`` forward to ``t1``; output at ``t_eval``.

    ``rhs(aux, t, y, p, dydt)`` is the right-hand side. ``y`` and ``f = rhs(t, y)``
    are updated in place (``f`` is computed first when ``stats[0]`` is 0);
    ``h_abs <= 0`` asks for Hairer's starting step. ``ys[ie]`` is filled at each
    ``t_eval[ie]`` from the continuous extension. ``stats`` = [rhs calls, accepted
    steps, rejected steps]. Returns ``(status, t, h_abs, ie)``: ``DONE`` at ``t1``
    or a failure code; ``INTERRUPTED`` as soon as ``stop[0]`` is non-zero.

    ``rhs`` is called at two places only (the start, the stages): a caller that
    compiles it into this loop compiles two copies of it.
    """
    n = y.size
    ns = N_STAGES
    K = np.empty((16, n))
    y_new, tmp, kk, coef = np.empty(n), np.empty(n), np.empty(n), np.empty((7, n))
    probe = h_abs <= 0.0
    for k in range(2):                  # f = rhs(t0, y0) unless given, then Hairer's probe
        if k == 0:
            if stats[0] != 0:
                continue
            t_k, y_k, out = t, y, f
        else:
            if not probe:
                break
            h_abs = _first_guess(y, f, atol, rtol, tmp)
            t_k, y_k, out = t + h_abs, tmp, kk
        rhs(aux, t_k, y_k, p, out)
        stats[0] += 1
    if probe:
        h_abs = _starting_step(y, f, kk, atol, rtol, h_abs)
    ne = t_eval.size
    status = DONE
    while t < t1:
        if stop[0] != 0:
            status = INTERRUPTED
            break
        if stats[1] >= max_steps:
            status = MAX_STEPS
            break
        h_abs = min(h_abs, max_step)
        min_step = 10.0 * 2.220446049250313e-16 * max(abs(t), 1e-300)
        rejected, nonfinite = False, False
        while True:                         # one step, retried until accepted
            if h_abs < min_step:
                status = NONFINITE if nonfinite else UNDERFLOW
                break
            t_new = min(t + h_abs, t1)
            h = t_new - t
            dense = ie < ne and t_eval[ie] <= t_new
            for i in range(n):
                K[0, i] = f[i]
            err = 0.0
            # stages 1-12 (12: the solution, c = 1, the FSAL stage); if the step is
            # accepted and an output time falls in it, stages 13-15 of the extension
            for s in range(1, 16):
                if s == ns + 1:
                    err = _error_norm(K, y, y_new, tmp, atol, rtol, h)
                    if not (err < 1.0 and dense):
                        break
                stage_sum(s, K, y, h, tmp)
                rhs(aux, t + nodes[s] * h, tmp, p, kk)
                for i in range(n):
                    K[s, i] = kk[i]
            stats[0] += ns
            nonfinite = not math.isfinite(err)
            if err < 1.0:
                factor = _MAX_FACTOR if err == 0.0 else min(_MAX_FACTOR,
                                                            _SAFETY * err ** _EXPONENT)
                h_next = h * (min(1.0, factor) if rejected else factor)
                break
            h_abs = h * (_MIN_FACTOR if nonfinite else max(_MIN_FACTOR,
                                                          _SAFETY * err ** _EXPONENT))
            rejected = True
            stats[2] += 1
        if status != DONE:
            break
        if dense:
            stats[0] += 3
            ie = _output(K, y, y_new, t, t_new, h, t_eval, ie, ys, coef)
        t, h_abs = t_new, h_next
        for i in range(n):
            y[i] = y_new[i]
            f[i] = K[ns, i]
        stats[1] += 1
    return status, t, h_abs, ie


_F8, _I8 = types.float64, types.int64
_V, _M, _IV = types.float64[::1], types.float64[:, ::1], types.int64[::1]
#: the step loop fused with one right-hand side (:data:`steps_inline` called with it)
FUSED_STEPS_SIGNATURE = types.Tuple((_I8, _F8, _F8, _I8))(
    _F8, _F8, _V, _V, _V, _F8, _V, _F8, _F8, _I8, _V, _I8, _M, _IV, _V, _IV)
_STEPS_SIGNATURE = types.Tuple((_I8, _F8, _F8, _I8))(RHS_TYPE, *FUSED_STEPS_SIGNATURE.args)
_compiled = {}

#: :func:`_steps` compiled for the right-hand side its caller passes (a numba function
#: ``rhs(aux, t, y, p, dydt)``) and the type of ``aux``, a constant of the caller's (a
#: tuple of ints arrives as literals: the right-hand side is compiled for those values).
#: Not cached on its own: its specialisations are compiled into the callers' caches.
steps_inline = njit(inline="always", nogil=True, error_model="numpy")(_steps)


@njit(nogil=True, error_model="numpy", inline="always")
def _call(rhs, t, y, p, dydt):
    rhs(t, y, p, dydt)


def _steps_any(rhs, t, t1, y, f, p, rtol, atol, h_abs, max_step, max_steps, t_eval, ie, ys,
               stop, nodes, stats):
    return steps_inline(_call, rhs, t, t1, y, f, p, rtol, atol, h_abs, max_step, max_steps,
                        t_eval, ie, ys, stop, nodes, stats)


def steps_compiled() -> bool:
    """True once :func:`steps_kernel` has compiled or loaded the step loop in this process."""
    return "steps" in _compiled


def steps_function():
    """The plain Python step loop (what :func:`steps_kernel` compiles)."""
    return _steps_any


def steps_kernel():
    """The compiled :func:`_steps` (compiled, or loaded from the disk cache, on first use)."""
    kernel = _compiled.get("steps")
    if kernel is None:
        with shielded():                # numba calls back into Python: no interrupt inside
            kernel = njit(_STEPS_SIGNATURE, cache=True, nogil=True, error_model="numpy")(_steps_any)
        _compiled["steps"] = kernel
    return kernel
