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

import math

import numpy as np

from ..numerics.spectra import cycles, half_range
from ..status import Status
from .kernel import integrate

__all__ = ["FINAL_STATES", "hold_final_speed"]

#: the final states a spin-up reports
FINAL_STATES = ("rest", "limit_cycle", "growing")
_BLOCK = 10


def hold_final_speed(p, t, states, j, peak, dt, hold, hold_max, floor, settle_tol, ceiling,
                     sigma, opts):
    """Hold the final speed in chunks until the final state is clear (module docstring).

    ``t``, ``states``: the ramp so far (kernel parameters ``p``, envelope coordinate
    ``j``); ``peak`` its peak amplitude (the scale of ``floor``); ``sigma`` the linear
    growth rate at the final speed (None if unknown). Returns ``(t, states, final
    state, final amplitude, status, nfev)``, the held motion appended.
    """
    t_ramp = float(t[-1])
    ts, ys, nfev, y = [t], [states], 0, states[-1]
    held_t, held_x = [t[-1:]], [states[-1:, j]]      # the held motion, from the ramp's end
    t0, final, status = t_ramp, None, None
    while final is None:
        t1 = t0 + hold
        grid = t0 + dt * np.arange(1, int(round(hold / dt)) + 1)
        res = integrate(p, y, (t0, float(grid[-1])), t_eval=grid, **opts)
        nfev += res.nfev
        ts.append(res.t)
        ys.append(res.y.T)
        if not res.success:
            final, status = "growing", Status.DIVERGED if res.status is Status.NONFINITE \
                else Status.FAILED
            break
        t0, y = float(res.t[-1]), res.y_final
        held_t.append(res.t)
        held_x.append(res.y[j])
        th, xh = np.concatenate(held_t), np.concatenate(held_x)
        final, status = _verdict(th, xh, peak, floor, settle_tol, ceiling, sigma)
        if final is None and t1 >= t_ramp + hold_max:
            a = cycles(th, xh, level=0.0).amplitude
            trend = a[-1] / a[a.size // 2] if a.size >= 2 and a[a.size // 2] > 0 else 1.0
            final = "rest" if trend < 0.9 else ("growing" if trend > 1.1 else "limit_cycle")
            status = Status.NOT_SETTLED
    t_all, s_all = np.concatenate(ts), np.vstack(ys)
    cyc = cycles(t_all[t.size - 1:], s_all[t.size - 1:, j], level=0.0)
    start = cyc.t_start[-min(_BLOCK, len(cyc))] if len(cyc) else t_ramp
    tail = t_all >= start
    amp = float(half_range(t_all[tail], s_all[tail, j])) if np.count_nonzero(tail) > 2 \
        else math.nan
    return t_all, s_all, final, amp, status, nfev


def _verdict(t, x, peak, floor, settle_tol, ceiling, sigma):
    """``(final state, status)`` of the held motion, or ``(None, None)``: not yet clear."""
    if not np.all(np.isfinite(x)):
        return "growing", Status.DIVERGED
    cyc = cycles(t, x, level=0.0)
    if np.max(np.abs(x)) > ceiling and not _decaying(cyc, sigma):
        return "growing", Status.DIVERGED
    if len(cyc) < 2 * _BLOCK:
        return None, None
    a = cyc.amplitude
    if a[-1] < floor * peak:
        return "rest", Status.SUCCESS
    rate = np.polyfit(cyc.t_peak[-_BLOCK:], np.log(np.maximum(a[-_BLOCK:], 1e-300)), 1)[0]
    if sigma is not None and abs(sigma) > 1e-9 and abs(rate - sigma) < 0.1 * abs(sigma) \
            and (sigma > 0 or a[-1] < 0.1 * peak):
        return ("growing" if sigma > 0 else "rest"), Status.SUCCESS
    # a steady exponential decay (two blocks at one rate, no levelling off onto a
    # cycle) of a small motion with the zero solution stable: rest
    older = np.polyfit(cyc.t_peak[-2 * _BLOCK:-_BLOCK],
                       np.log(np.maximum(a[-2 * _BLOCK:-_BLOCK], 1e-300)), 1)[0]
    if sigma is not None and sigma < 0 and a[-1] < 0.1 * peak and rate < 0 and older < 0 \
            and abs(rate - older) < 0.2 * abs(older):
        return "rest", Status.SUCCESS
    m0, m1 = a[-2 * _BLOCK:-_BLOCK].mean(), a[-_BLOCK:].mean()
    if abs(m1 - m0) <= settle_tol * m1:
        return "limit_cycle", Status.SUCCESS
    return None, None


def _decaying(cyc, sigma):
    """The held motion dies away with the zero solution stable: then ``ceiling`` does not
    apply (a linear model is scale-free; a large but decaying motion is no divergence)."""
    if (sigma is not None and sigma > 0) or len(cyc) < 4:
        return False
    a = cyc.amplitude
    rate = np.polyfit(cyc.t_peak[-4:], np.log(np.maximum(a[-4:], 1e-300)), 1)[0]
    return bool(a[-1] < a[0] and rate < 0)
