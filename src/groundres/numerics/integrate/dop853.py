"""Compiled kernel of the adaptive Dormand-Prince 8(5,3) integrator (DOP853).

The method is the explicit Runge-Kutta pair of Hairer, Norsett & Wanner,
*Solving Ordinary Differential Equations I*, Sec. II.10 (code DOP853): 12
stages of order 8, an error estimate combining the embedded 5th- and 3rd-order
formulas, and a 7th-degree continuous extension from 3 extra stages, used to
fill the output times; the starting step of Sec. II.4. The tableau is data
(:mod:`groundres.numerics.tableau`, unrolled into :mod:`.stages`).

The kernel knows nothing of the equations it integrates. The step loop
(:func:`_drive`, compiled once) hands every evaluation of the right-hand side to
a stage loop ``stages(rhs, t, h, s_from, s_to, ...)`` given by the caller, one
call a step through a function value: :func:`stages_with` makes one with the
caller's right-hand side ``rhs(aux, t, y, p, dydt)`` compiled in (``aux`` a
constant of the caller's: a tuple of ints arrives as literals, so ``rhs`` is
compiled for those values; :mod:`.fused_rhs` compiles and caches them), and
:func:`_stages_any` calls a right-hand side ``rhs(t, y, p, dydt)`` given as a
function value (:data:`RHS_SIGNATURE`), one call per stage, which the compiler
cannot see into (the indirect call, its arguments and the lost optimisations
cost about as much as a small right-hand side itself). The loop releases the
GIL (``nogil``) so that runs proceed in threads, and checks a stop flag at
every step so that an interrupted run returns at once with a status.

Speed: the stage sums, error and extension sums are unrolled with literal
coefficients (:mod:`.stages`). The stage array ``K`` is (n, 17), stage last
(the 16 stages, then the probe of the starting step): a right-hand side writes
its components one by one, and a stage-first array makes the copy into ``K[s]``
a vector load of those fresh scalar stores, which the processor cannot forward
(measured: a fifth of the stage loop's time on one store). A view such as
``K[:, s]`` is never made in the loop (each costs two atomic operations).

Integration runs forward in time (``t1 > t0``); the starting-step estimate is
Hairer's with the ``y0 + h0 f0`` probe.
"""

import math
import threading

import numpy as np
from numba import njit, types

from .. import tableau as _tab
from ..interrupt import shielded
from ..jit import scalar_loops
from .stages import dense_terms, error_terms, stage_sum

#: ``rhs(t, y, p, dydt)``: writes ``dy/dt`` at ``(t, y)`` with parameters ``p``.
RHS_SIGNATURE = types.void(types.float64, types.float64[::1], types.float64[::1],
                           types.float64[::1])
RHS_TYPE = types.FunctionType(RHS_SIGNATURE)

N_STAGES = _tab.N_STAGES                    # 12
#: the nodes c of the tableau (16 entries: the 12 stages, the FSAL one, 3 dense ones),
#: and 1 for Hairer's probe of the starting step (the stage loop's "stage" 16)
NODES = np.ascontiguousarray(np.r_[_tab.C, 1.0], dtype=np.float64)

#: status codes returned by the kernel (the front end maps them to ``Status``)
DONE, UNDERFLOW, MAX_STEPS, NONFINITE, INTERRUPTED = 0, -1, -2, -3, -4

_SAFETY, _MIN_FACTOR, _MAX_FACTOR = 0.9, 0.2, 10.0
_EXPONENT = -1.0 / 8.0                       # error estimator of order 7 (Hairer II.10)


def _drive(rhs, stages, t, t1, y, f, p, rtol, atol, h_abs, max_step, max_steps, t_eval, ie, ys,
           stop, nodes, stats):
    """Adaptive DOP853 steps from ``(t, y)`` forward to ``t1``; output at ``t_eval``.

    ``stages(rhs, t, h, s_from, s_to, y, p, K, tmp, kk)`` evaluates the right-hand
    side at the stages ``s_from .. s_to - 1`` of a step (:func:`stages_with`, or
    :func:`_stages_any`, which calls ``rhs``); every evaluation goes through it,
    those at the start too: stage 0 (``f`` at ``(t, y)``, ``tmp = y``) and 16
    (Hairer's probe at ``t + h``, ``tmp`` the probe state), for which the stage sums
    leave ``tmp`` as it is. ``y`` and ``f = rhs(t, y)`` are updated in place (``f``
    is computed first when ``stats[0]`` is 0); ``h_abs <= 0`` asks for Hairer's
    starting step.
    ``ys[ie]`` is filled at each ``t_eval[ie]`` from the continuous extension.
    ``stats`` = [rhs calls, accepted steps, rejected steps]. Returns ``(status,
    t, h_abs, ie)``: ``DONE`` at ``t1`` or a failure code; ``INTERRUPTED`` as
    soon as ``stop[0]`` is non-zero.

    One function, longer than the house rule: its helpers written out in it
    compile faster than as functions of their own.
    """
    n = y.size
    ns = N_STAGES
    K = np.empty((n, 17))                   # the 16 stages, then the probe
    y_new, tmp, kk, coef = np.empty(n), np.empty(n), np.empty(n), np.empty((7, n))
    if stats[0] == 0:                       # first call: f = rhs(t0, y0), stage 0
        for i in range(n):
            tmp[i] = y[i]
        stages(rhs, t, 0.0, 0, 1, y, p, K, tmp, kk)
        for i in range(n):
            f[i] = K[i, 0]
        stats[0] = 1
    if h_abs <= 0.0:                        # starting step, Sec. II.4, order 8
        d0, d1 = 0.0, 0.0
        for i in range(n):
            sc = atol[i] + abs(y[i]) * rtol
            d0 += (y[i] / sc) ** 2
            d1 += (f[i] / sc) ** 2
        # d0, d1 >= 1e-5 in the RMS norm, then h0 = 0.01 d0 / d1
        h_abs = 0.01 * math.sqrt(d0 / d1) if d0 >= 1e-10 * n and d1 >= 1e-10 * n else 1e-6
        for i in range(n):
            tmp[i] = y[i] + h_abs * f[i]
        stages(rhs, t, h_abs, 16, 17, y, p, K, tmp, kk)    # rhs(t + h0, y + h0 f)
        stats[0] += 1
        d2 = 0.0
        for i in range(n):
            d2 += ((K[i, 16] - f[i]) / (atol[i] + abs(y[i]) * rtol)) ** 2
        d2 = math.sqrt(d2 / n) / h_abs
        d1 = math.sqrt(d1 / n)
        h1 = max(1e-6, h_abs * 1e-3) if (d1 <= 1e-15 and d2 <= 1e-15) else \
            (0.01 / max(d1, d2)) ** (1.0 / 8.0)
        h_abs = min(100.0 * h_abs, h1)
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
            for i in range(n):
                K[i, 0] = f[i]
            stages(rhs, t, h, 1, ns + 1, y, p, K, tmp, kk)  # 12: the solution (c = 1), FSAL
            stats[0] += ns
            e5, e3 = 0.0, 0.0               # Hairer's combined 5th/3rd-order error norm
            for i in range(n):
                y_new[i] = tmp[i]
                a5, a3 = error_terms(K, i)
                sc = atol[i] + rtol * max(abs(y[i]), abs(y_new[i]))
                e5 += (a5 / sc) ** 2
                e3 += (a3 / sc) ** 2
            err = 0.0 if e5 == 0.0 and e3 == 0.0 else h * e5 / math.sqrt((e5 + 0.01 * e3) * n)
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
        if ie < ne and t_eval[ie] <= t_new:
            stages(rhs, t, h, ns + 1, 16, y, p, K, tmp, kk)  # the three extra stages
            stats[0] += 3
            for i in range(n):                    # the 7 rows of the extension
                dy = y_new[i] - y[i]
                coef[0, i] = dy
                coef[1, i] = h * K[i, 0] - dy
                coef[2, i] = 2.0 * dy - h * (K[i, ns] + K[i, 0])
                d0, d1, d2, d3 = dense_terms(K, i)
                coef[3, i], coef[4, i], coef[5, i], coef[6, i] = h * d0, h * d1, h * d2, h * d3
            while ie < ne and t_eval[ie] <= t_new:
                x = (t_eval[ie] - t) / h
                u = 1.0 - x
                for i in range(n):   # y + x (F0 + (1-x)(F1 + x (F2 + (1-x)(F3 + ... x F6))))
                    v = coef[0, i] + u * (coef[1, i] + x * (coef[2, i] + u * (
                        coef[3, i] + x * (coef[4, i] + u * (coef[5, i] + x * coef[6, i])))))
                    ys[ie, i] = y[i] + x * v
                ie += 1
        t, h_abs = t_new, h_next
        for i in range(n):
            y[i] = y_new[i]
            f[i] = K[i, ns]
        stats[1] += 1
    return status, t, h_abs, ie


def stages_with(rhs, aux):
    """The stage loop of :func:`_drive` with the right-hand side ``rhs(aux, t, y, p, dydt)``
    compiled in (a plain function; compile it with :data:`STAGES_SIGNATURE`).

    ``stages(plain, t, h, s_from, s_to, y, p, K, tmp, kk)``: for each stage ``s`` of
    ``s_from .. s_to - 1``, ``K[:, s] = rhs(t + c_s h, y + h sum_j a_sj K[:, j])`` (the
    argument left in ``tmp``). ``rhs`` and ``aux`` are the closure's values,
    constants of the compiled loop: no call through a function value per stage
    (``plain``, the same right-hand side as a function value, is not called).
    """
    nodes = NODES

    def stages(plain, t, h, s_from, s_to, y, p, K, tmp, kk):
        n = y.size
        for s in range(s_from, s_to):
            stage_sum(s, K, y, h, tmp)
            rhs(aux, t + nodes[s] * h, tmp, p, kk)
            for i in range(n):
                K[i, s] = kk[i]
    return stages


def _stages_any(rhs, t, h, s_from, s_to, y, p, K, tmp, kk):
    """The stage loop for a right-hand side given as a function value (one call through
    it per stage: compiled once for every such right-hand side)."""
    n = y.size
    for s in range(s_from, s_to):
        stage_sum(s, K, y, h, tmp)
        rhs(t + NODES[s] * h, tmp, p, kk)
        for i in range(n):
            K[i, s] = kk[i]


def _no_rhs(t, y, p, dydt):
    """The function value a fused stage loop is handed and does not call."""


def alone(rhs, aux):
    """``rhs(aux, t, y, p, dydt)`` as a plain ``rhs(t, y, p, dydt)`` (:data:`RHS_SIGNATURE`)."""
    def rhs_alone(t, y, p, dydt):
        rhs(aux, t, y, p, dydt)
    return rhs_alone


_F8, _I8 = types.float64, types.int64
_V, _M, _IV = types.float64[::1], types.float64[:, ::1], types.int64[::1]
#: ``stage_sum(s, K, y, h, out)`` (:mod:`.stages`)
STAGE_SUM_SIGNATURE = types.void(_I8, _M, _V, _F8, _V)
#: ``stages(rhs, t, h, s_from, s_to, y, p, K, tmp, kk)`` of :func:`stages_with`
STAGES_SIGNATURE = types.void(RHS_TYPE, _F8, _F8, _I8, _I8, _V, _V, _M, _V, _V)
STAGES_TYPE = types.FunctionType(STAGES_SIGNATURE)
_DRIVE_SIGNATURE = types.Tuple((_I8, _F8, _F8, _I8))(
    RHS_TYPE, STAGES_TYPE, _F8, _F8, _V, _V, _V, _F8, _V, _F8, _F8, _I8, _V, _I8, _M, _IV, _V,
    _IV)
_compiled = {}
_lock = threading.Lock()


def _kernel(name, py_func, signature):
    kernel = _compiled.get(name)
    if kernel is None:
        with _lock, shielded(), scalar_loops():     # solve_batch's threads; no interrupt
            kernel = _compiled.get(name)
            if kernel is None:
                kernel = njit(signature, cache=True, nogil=True, error_model="numpy")(py_func)
                _compiled[name] = kernel
    return kernel


def drive_function():
    """The plain Python step loop (what :func:`drive_kernel` compiles)."""
    return _drive


def drive_compiled() -> bool:
    """True once :func:`drive_kernel` has compiled or loaded the step loop in this process."""
    return "drive" in _compiled


def drive_kernel():
    """The compiled :func:`_drive` (compiled, or loaded from the disk cache, on first use).

    One for every right-hand side: the per-stage work is the ``stages`` function
    handed to it (one call per step through a function value, not one per stage).
    """
    return _kernel("drive", _drive, _DRIVE_SIGNATURE)


def _run_steps(rhs, t, t1, y, f, p, rtol, atol, h_abs, max_step, max_steps, t_eval, ie, ys,
               stop, nodes, stats):
    """:func:`_drive` for ``rhs``: a right-hand side fused into its stage loop (an object
    with ``prepare``, ``rhs`` and ``stages``: ``numerics.integrate.fused_rhs.FusedRhs``)
    or a numba function with :data:`RHS_SIGNATURE` (the shared stage loop calls it)."""
    if hasattr(rhs, "prepare"):        # not "stages": a property that compiles
        rhs.prepare()
        plain, stages = _kernel("no_rhs", _no_rhs, RHS_SIGNATURE), rhs.stages
    else:
        plain, stages = rhs, _kernel("stages_any", _stages_any, STAGES_SIGNATURE)
    return drive_kernel()(plain, stages, t, t1, y, f, p, rtol, atol, h_abs, max_step,
                          max_steps, t_eval, ie, ys, stop, nodes, stats)


def steps_function():
    """The plain Python step loop (what :func:`steps_kernel` compiles)."""
    return _drive


def steps_compiled() -> bool:
    """True once :func:`steps_kernel` has compiled or loaded the step loop in this process."""
    return drive_compiled()


def steps_kernel():
    """The step loop as the front end calls it: ``steps(rhs, t, t1, y, f, p, rtol, atol,
    h_abs, max_step, max_steps, t_eval, ie, ys, stop, nodes, stats) -> (status, t, h_abs,
    ie)``. Compiled, or loaded from the disk cache, on the first run: a fused right-hand
    side's ``prepare`` compiles the step loop while a second process compiles its own
    functions (:mod:`.fused_rhs`)."""
    return _run_steps
