"""How a spin-up ends: at rest, on a limit cycle or growing, decided by holding the final speed.

:func:`hold_final_speed` holds the last speed of the ramp in chunks until
:func:`_verdict` can tell the final state:

* ``rest``: the cycle amplitude falls below ``floor`` times the run's peak, or,
  below a tenth of the peak with the zero solution stable, decays at its linear
  rate or at one rate over two blocks of 10 cycles, not levelling off onto a cycle;
* ``limit_cycle``: the mean amplitude of the last two blocks of 10 cycles agrees to
  ``settle_tol``;
* ``growing``: the zero solution is unstable and the motion grows at its linear
  rate, or leaves ``ceiling`` while not decaying at a stable final speed (a linear
  model is scale-free).
"""

from __future__ import annotations

import enum
import math

import numpy as np

from ..numerics.spectra import cycles, half_range
from ..status import Status

__all__ = ["FinalState", "hold_final_speed"]

_BLOCK = 10


class FinalState(enum.Enum):
    """How a spin-up ends (module docstring)."""

    REST = "rest"
    LIMIT_CYCLE = "limit_cycle"
    GROWING = "growing"


def hold_final_speed(run, j, peak, dt, hold, hold_max, floor, settle_tol, ceiling, sigma):
    """Hold the final speed in chunks until the final state is clear (module docstring).

    ``run`` integrates on (``run.t0``, ``run.advance(grid) -> (t, states, result)``, the
    states individual-blade, the ramp's history in ``run.ts``, ``run.ys``); ``j`` the
    envelope coordinate; ``peak`` the ramp's peak amplitude (the scale of ``floor``);
    ``sigma`` the linear growth rate at the final speed (None if unknown). Returns
    ``(final state, final amplitude, status)``; the held motion is appended to ``run``.
    """
    t_ramp = run.t0
    first = len(run.ts) - 1
    held_t, held_x = [run.ts[-1][-1:]], [run.ys[-1][-1:, j]]   # from the ramp's end
    t0, final, status = t_ramp, None, None
    while final is None:
        t1 = t0 + hold
        grid = t0 + dt * np.arange(1, int(round(hold / dt)) + 1)
        t, y, res = run.advance(grid)
        if not res.success:
            final, status = FinalState.GROWING, Status.DIVERGED \
                if res.status is Status.NONFINITE else Status.FAILED
            break
        t0 = float(t[-1])
        held_t.append(t)
        held_x.append(y[:, j])
        th, xh = np.concatenate(held_t), np.concatenate(held_x)
        final, status = _verdict(th, xh, peak, floor, settle_tol, ceiling, sigma)
        if final is None and t1 >= t_ramp + hold_max:
            a = cycles(th, xh, level=0.0).amplitude
            # the last quarter's mean amplitude over the second quarter's: one cycle against
            # another read a modulated motion's beat (a torus, dissimilar blades) as a decay
            # (hammond1974_failed held at 270 rpm on its limit cycle: 0.93, "rest")
            q = a.size // 4
            base = a[q:2 * q].mean() if q else (a[a.size // 2] if a.size >= 2 else 0.0)
            last = a[-q:].mean() if q else (a[-1] if a.size else 0.0)
            trend = last / base if base > 0 else 1.0
            final = (FinalState.REST if trend < 0.9 else FinalState.GROWING if trend > 1.1
                     else FinalState.LIMIT_CYCLE)
            status = Status.NOT_SETTLED
    t_h = np.concatenate([run.ts[first][-1:]] + run.ts[first + 1:])
    x_h = np.concatenate([run.ys[first][-1:, j]] + [y[:, j] for y in run.ys[first + 1:]])
    cyc = cycles(t_h, x_h, level=0.0)
    start = cyc.t_start[-min(_BLOCK, len(cyc))] if len(cyc) else t_ramp
    tail = t_h >= start
    amp = float(half_range(t_h[tail], x_h[tail])) if np.count_nonzero(tail) > 2 else math.nan
    return final, amp, status


def _verdict(t, x, peak, floor, settle_tol, ceiling, sigma):
    """``(final state, status)`` of the held motion, or ``(None, None)``: not yet clear."""
    if not np.all(np.isfinite(x)):
        return FinalState.GROWING, Status.DIVERGED
    cyc = cycles(t, x, level=0.0)
    if np.max(np.abs(x)) > ceiling and not _decaying(cyc, sigma):
        return FinalState.GROWING, Status.DIVERGED
    if len(cyc) < 2 * _BLOCK:
        return None, None
    a = cyc.amplitude
    if a[-1] < floor * peak:
        return FinalState.REST, Status.SUCCESS
    rate = np.polyfit(cyc.t_peak[-_BLOCK:], np.log(np.maximum(a[-_BLOCK:], 1e-300)), 1)[0]
    if sigma is not None and abs(sigma) > 1e-9 and abs(rate - sigma) < 0.1 * abs(sigma) \
            and (sigma > 0 or a[-1] < 0.1 * peak):
        return (FinalState.GROWING if sigma > 0 else FinalState.REST), Status.SUCCESS
    # a steady exponential decay (two blocks at one rate, no levelling off onto a
    # cycle) of a small motion with the zero solution stable: rest
    older = np.polyfit(cyc.t_peak[-2 * _BLOCK:-_BLOCK],
                       np.log(np.maximum(a[-2 * _BLOCK:-_BLOCK], 1e-300)), 1)[0]
    if sigma is not None and sigma < 0 and a[-1] < 0.1 * peak and rate < 0 and older < 0 \
            and abs(rate - older) < 0.2 * abs(older):
        return FinalState.REST, Status.SUCCESS
    m0, m1 = a[-2 * _BLOCK:-_BLOCK].mean(), a[-_BLOCK:].mean()
    if abs(m1 - m0) <= settle_tol * m1:
        return FinalState.LIMIT_CYCLE, Status.SUCCESS
    return None, None


def _decaying(cyc, sigma):
    """The held motion dies away with the zero solution stable: then ``ceiling`` does not
    apply (a linear model is scale-free; a large but decaying motion is no divergence)."""
    if (sigma is not None and sigma > 0) or len(cyc) < 4:
        return False
    a = cyc.amplitude
    rate = np.polyfit(cyc.t_peak[-4:], np.log(np.maximum(a[-4:], 1e-300)), 1)[0]
    return bool(a[-1] < a[0] and rate < 0)
