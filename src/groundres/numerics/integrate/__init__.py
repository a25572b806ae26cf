"""Adaptive Dormand-Prince 8(5,3) integration (DOP853), compiled with numba.

Generic: :func:`solve` integrates any right-hand side ``rhs(t, y, p, dydt)``
compiled with the signature :data:`RHS_SIGNATURE` (the caller supplies it and
its flat parameter vector ``p``; see :mod:`groundres.timedomain.kernel` for the
rotorcraft one), with scipy ``solve_ivp`` conventions: output at ``t_eval``
from the 7th-order continuous extension, or every accepted step; failures are
returned as a :class:`~groundres.status.Status`, never raised. An interrupted
run (the stop flag of :mod:`groundres.numerics.interrupt`) raises
``KeyboardInterrupt``: it is not a result. :func:`solve_batch` runs many
parameter sets or initial states in threads (the kernels release the GIL).
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from ...errors import ModelError
from ...status import Outcome, RowsOutcome, Status
from ..interrupt import STOP
from ..jit import cached, compile_elsewhere
from . import dop853 as _k
from .dop853 import RHS_SIGNATURE, RHS_TYPE

__all__ = ["RHS_SIGNATURE", "RHS_TYPE", "OdeResult", "DenseSolution", "BatchResult", "solve",
           "solve_batch", "compile_alongside", "output_grid", "storable_end", "MAX_SAMPLES"]

#: Most output times one run may store: 50 million (2 GB for five states); beyond it
#: a simulation takes hours and its result more memory than a workstation has.
MAX_SAMPLES = 50_000_000

_STATUS = {_k.DONE: Status.END_REACHED, _k.UNDERFLOW: Status.STEP_UNDERFLOW,
           _k.MAX_STEPS: Status.MAX_STEPS, _k.NONFINITE: Status.NONFINITE,
           _k.INTERRUPTED: Status.INTERRUPTED}


@dataclass(frozen=True)
class OdeResult(Outcome):
    """Result of :func:`solve` (scipy ``solve_ivp`` conventions).

    Attributes
    ----------
    t : ndarray, shape (m,)
        ``t_eval`` (as far as reached) if given, else the start and the end.
    y : ndarray, shape (n, m)
        States at ``t``.
    t_final, y_final : float, ndarray (n,)
        Where the integration stopped (``t_span[1]`` on success).
    status : Status
        ``END_REACHED``, ``STEP_UNDERFLOW``, ``MAX_STEPS`` or ``NONFINITE``.
    nfev, nsteps, nrejected : int
        Right-hand side calls, accepted and rejected steps.
    """

    t: np.ndarray = field(repr=False)
    y: np.ndarray = field(repr=False)
    t_final: float
    y_final: np.ndarray = field(repr=False)
    status: Status
    nfev: int
    nsteps: int
    nrejected: int

    def to_dict(self) -> dict:
        return {"t": self.t.tolist(), "y": self.y.tolist(), "t_final": self.t_final,
                "status": self.status.code, "success": self.success, "message": self.message,
                "nfev": self.nfev, "nsteps": self.nsteps, "nrejected": self.nrejected}


#: The former name (groundres 0.1's top-level ``DenseSolution``, the per-step interpolant of
#: a run). The integrator now evaluates its continuous extension at ``t_eval`` while it
#: runs, so the states at any requested times are in an :class:`OdeResult`; the name is
#: kept so that imports of it keep working.
DenseSolution = OdeResult


def compile_alongside(target: str, py_funcs) -> None:
    """Compile the step loop, and meanwhile the caller's right-hand side in a second process.

    Call before the right-hand side's first compilation. ``target``
    (``"module:function"``) compiles it into numba's disk cache; ``py_funcs``
    are the plain functions it compiles. Does nothing when the step loop is
    already compiled or cached; the second process starts only if one of
    ``py_funcs`` is not cached (:func:`groundres.numerics.jit.compile_elsewhere`).
    The caller then compiles as usual, loading from the cache what the second
    process wrote.
    """
    if _k.steps_compiled() or cached(_k.steps_function()):
        return
    with compile_elsewhere(target, py_funcs=py_funcs):
        _k.steps_kernel()


def output_grid(t0: float, t1: float, dt: float, *, what: str = "the run",
                hint: str = "shorten it") -> np.ndarray:
    """Output times ``t0 + dt, t0 + 2 dt, ...`` up to ``t1``: at least one, at most MAX_SAMPLES.

    Call it with the least span asked for first (``t0 = 0``) to refuse a run
    that could not be stored before computing anything; ``what`` and ``hint`` go
    into that ModelError (what was asked, how to ask less). A cap on later
    extensions is :func:`storable_end`.
    """
    n = (float(t1) - float(t0)) / float(dt)
    if not n <= MAX_SAMPLES:
        raise ModelError(f"{what} would store {n:.3g} output samples (limit "
                         f"{MAX_SAMPLES:.0e}): {hint}")
    count = max(1, int(math.floor(n + 1e-9)))
    return t0 + dt * np.arange(1, count + 1)


def storable_end(t_cap: float, dt: float) -> float:
    """``t_cap``, or less: the latest end whose output (step ``dt`` from 0) can be stored."""
    return min(float(t_cap), MAX_SAMPLES * float(dt))


def _check_rhs(rhs) -> None:
    sigs = getattr(rhs, "signatures", None)
    if not sigs or not any(tuple(s) == tuple(RHS_SIGNATURE.args) for s in sigs):
        raise ModelError("rhs must be a numba function compiled with "
                         "groundres.numerics.integrate.RHS_SIGNATURE")


def _options(n, t_span, rtol, atol, first_step, max_step, max_steps, t_eval):
    try:
        t0, t1 = (float(v) for v in t_span)
    except (TypeError, ValueError):
        raise ModelError(f"t_span must be two finite times, got {t_span!r}") from None
    if not (math.isfinite(t0) and math.isfinite(t1)):
        raise ModelError(f"t_span must be two finite times, got {t_span!r}")
    if not (isinstance(rtol, (int, float, np.floating)) and 1e-15 <= rtol < 1):
        raise ModelError(f"rtol must be in [1e-15, 1), got {rtol!r}")
    atol = np.ascontiguousarray(np.broadcast_to(np.asarray(atol, dtype=float), (n,)))
    if not np.all(atol >= 0) or not np.all(np.isfinite(atol)):
        raise ModelError(f"atol must be finite and >= 0, got {atol!r}")
    h0 = 0.0 if first_step is None else float(first_step)
    if not (h0 >= 0 and math.isfinite(h0)) or not float(max_step) > 0:
        raise ModelError(f"first_step must be >= 0 and max_step > 0, got {first_step!r}, "
                         f"{max_step!r}")
    te = np.empty(0) if t_eval is None else np.ascontiguousarray(t_eval, dtype=float).ravel()
    if not t1 >= t0:
        raise ModelError(f"t_span must have t0 <= t1 (forward integration), got {t_span!r}")
    if te.size and (not np.all(np.isfinite(te)) or np.any(np.diff(te) < 0)
                    or te[0] < t0 or te[-1] > t1):
        raise ModelError("t_eval must be sorted and lie within t_span = "
                         f"({t0:g}, {t1:g})")
    if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) \
            or max_steps < 1:
        raise ModelError(f"max_steps must be an integer >= 1, got {max_steps!r}")
    return t0, t1, float(rtol), atol, h0, float(max_step), int(max_steps), te


def _run(rhs, y0, p, t0, t1, rtol, atol, h0, hmax, nmax, te, stop):
    """One integration; returns (Status, t, y, ys, n_filled, stats)."""
    n = y0.size
    y, f, p = y0.copy(), np.empty(n), p.copy()      # the kernel may use p as scratch
    stats = np.zeros(3, np.int64)
    ys = np.full((te.size, n), np.nan)
    ie = 0
    while ie < te.size and te[ie] <= t0:
        ys[ie] = y
        ie += 1
    code, t, _, ie = _k.steps_kernel()(rhs, t0, t1, y, f, p, rtol, atol, h0, hmax, nmax, te,
                                       ie, ys, stop, _k.NODES, stats)
    return _STATUS[code], t, y, ys, ie, stats


def solve(rhs, y0, t_span, params, *, rtol=1e-9, atol=1e-12, t_eval=None, first_step=None,
          max_step=np.inf, max_steps=10_000_000, stop=None) -> OdeResult:
    """Integrate ``y' = rhs(t, y; params)`` by DOP853.

    Parameters
    ----------
    rhs : numba function
        Compiled with :data:`RHS_SIGNATURE`: ``rhs(t, y, p, dydt)``.
    y0 : array_like, shape (n,)
        Initial state.
    t_span : (float, float)
        Start and end times, ``t0 <= t1``.
    params : array_like
        The flat parameter vector ``p`` handed to ``rhs``.
    rtol, atol : float, float or array_like (n,)
        Local error tolerance ``atol + rtol |y|`` per component.
    t_eval : array_like, optional
        Output times (sorted, within t_span); default: the start and end only.
    first_step, max_step, max_steps
        Initial step (default: Hairer's estimate), largest step, step budget.
    stop : ndarray of int64, shape (1,), optional
        The stop flag (default: :data:`groundres.numerics.interrupt.STOP`).

    Returns
    -------
    OdeResult

    Raises
    ------
    KeyboardInterrupt
        When the stop flag was set during the run.
    """
    _check_rhs(rhs)
    p = np.ascontiguousarray(params, dtype=float).ravel()
    y0 = np.ascontiguousarray(y0, dtype=float).ravel()
    if not np.all(np.isfinite(y0)):
        raise ModelError("y0 must be finite")
    t0, t1, rtol, atol, h0, hmax, nmax, te = _options(
        y0.size, t_span, rtol, atol, first_step, max_step, max_steps, t_eval)
    status, t, y, ys, filled, stats = _run(
        rhs, y0, p, t0, t1, rtol, atol, h0, hmax, nmax, te, STOP if stop is None else stop)
    if status is Status.INTERRUPTED:
        raise KeyboardInterrupt
    if te.size:
        tt, yy = te[:filled], ys[:filled].T.copy()
    else:
        tt, yy = np.array([t0, t]), np.column_stack([y0, y])
    return OdeResult(t=tt, y=yy, t_final=float(t), y_final=y, status=status,
                     nfev=int(stats[0]), nsteps=int(stats[1]), nrejected=int(stats[2]))


@dataclass(frozen=True)
class BatchResult(RowsOutcome):
    """Result of :func:`solve_batch` for m runs.

    Attributes
    ----------
    t : ndarray (k,)
        Common output times (may be empty).
    y : ndarray (m, k, n)
        States of each run at ``t`` (NaN after a failure).
    y_final : ndarray (m, n)
        Final states.
    statuses : tuple of Status
        Per run (``row_success``, ``messages``: its success and message).
    nfev : ndarray (m,) of int
    status : Status
        ``END_REACHED`` when every run reached the end, else ``FAILED``.
    success, message
        Derived from ``status``; ``message`` names the failed runs.
    """

    t: np.ndarray = field(repr=False)
    y: np.ndarray = field(repr=False)
    y_final: np.ndarray = field(repr=False)
    statuses: tuple
    nfev: np.ndarray = field(repr=False)

    all_succeeded = Status.END_REACHED

    @property
    def messages(self) -> list[str]:
        return [s.message for s in self.statuses]

    def to_dict(self) -> dict:
        return {"t": self.t.tolist(), "y_final": self.y_final.tolist(),
                "statuses": [s.code for s in self.statuses], "nfev": self.nfev.tolist(),
                "messages": self.messages, "status": self.status.code,
                "success": self.success, "message": self.message}


def solve_batch(rhs, y0s, t_span, params, *, rtol=1e-9, atol=1e-12, t_eval=None,
                first_step=None, max_step=np.inf, max_steps=10_000_000, threads=None,
                stop=None) -> BatchResult:
    """Many runs of one right-hand side, in ``threads`` threads (default: the CPUs).

    Parameters
    ----------
    y0s : array_like, shape (m, n) or (n,)
        Initial states (one row per run; a single row is broadcast).
    params : array_like, shape (m, p) or (p,)
        Parameter vectors (one row per run; a single row is broadcast).
    Other parameters as :func:`solve`; ``t_eval`` is common to all runs. Each
    run is the same computation as :func:`solve` on its row (bit for bit).
    """
    _check_rhs(rhs)
    ps = np.atleast_2d(np.asarray(params, dtype=float))
    y0s = np.atleast_2d(np.asarray(y0s, dtype=float))
    m = max(ps.shape[0], y0s.shape[0])
    if ps.shape[0] not in (1, m) or y0s.shape[0] not in (1, m):
        raise ModelError(f"y0s and params must have the same number of rows (or 1), got "
                         f"{y0s.shape[0]} and {ps.shape[0]}")
    ps = np.ascontiguousarray(np.broadcast_to(ps, (m, ps.shape[1])))
    y0s = np.ascontiguousarray(np.broadcast_to(y0s, (m, y0s.shape[1])))
    n = y0s.shape[1]
    t0, t1, rtol, atol, h0, hmax, nmax, te = _options(
        n, t_span, rtol, atol, first_step, max_step, max_steps,
        np.empty(0) if t_eval is None else t_eval)
    flag = STOP if stop is None else stop

    def one(i):
        return _run(rhs, y0s[i].copy(), ps[i], t0, t1, rtol, atol, h0, hmax, nmax, te, flag)

    workers = threads or min(m, os.cpu_count() or 1)
    if workers > 1 and m > 1:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            runs = list(pool.map(one, range(m)))
    else:
        runs = [one(i) for i in range(m)]
    if any(r[0] is Status.INTERRUPTED for r in runs):
        raise KeyboardInterrupt
    out = np.stack([r[3] for r in runs]) if te.size else np.empty((m, 0, n))
    return BatchResult(t=te, y=out, y_final=np.stack([r[2] for r in runs]),
                       statuses=tuple(r[0] for r in runs),
                       nfev=np.array([r[5][0] for r in runs], dtype=np.int64))
