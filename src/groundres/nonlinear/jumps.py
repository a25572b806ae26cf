"""Jumps of the response as the rotor speed is swept slowly up and down (Fig. 10).

At each speed of a fine grid the attainable steady states are the stable
describing-function cycles plus the zero solution where it is linearly stable.
Following the state the machine is in, speed step by speed step, a jump is
where that state ceases to exist (a fold of its branch, or the zero solution
losing stability at a band edge) and the motion must settle on another one.
Speed increasing starts on the smallest state at the lowest speed (a quiet
machine spinning up); speed decreasing on the largest state at the top speed
(the worst case: already on the large cycle a disturbance can put it on).
The jump speed is the grid interval's fold (from the traced branches) or band
edge when one lies in it, else the interval's midpoint; the grid spacing bounds
the error of the latter.
"""

from __future__ import annotations

import numpy as np

__all__ = ["find_jumps"]


def _states(lco, growth):
    """Per speed: list of (amplitude, frequency) of the attainable states."""
    out = []
    for i in range(lco.speeds.size):
        sel = (lco.speed_index == i) & lco.stable
        states = [(float(a), float(f)) for a, f in zip(lco.amplitude[sel], lco.frequency[sel])]
        if growth[i] < 0:
            states.append((0.0, np.nan))
        out.append(states)
    return out


def _follow(states, order, scale, start_high):
    """Jumps met walking the grid in ``order``: (i_before, i_after, from, to).

    The walk starts on the smallest state (a quiet machine) or, with
    ``start_high``, on the largest (the worst case: already oscillating).
    """
    events = []
    current = None
    pick = max if start_high else min
    for prev, i in zip([None] + list(order[:-1]), order):
        here = states[i]
        if not here:
            current = None
            continue
        if current is None:
            current = pick(here, key=lambda s: s[0])
            continue
        nearest = min(here, key=lambda s: abs(s[0] - current[0]))
        if abs(nearest[0] - current[0]) > 0.05 * scale + 0.2 * current[0]:
            events.append((prev, i, current, nearest))
        current = nearest
    return events


def _refine(w_lo, w_hi, *candidates):
    """The first candidate list with a speed inside the interval gives the jump speed."""
    for marks in candidates:
        inside = [m for m in marks if w_lo - 1e-12 <= m <= w_hi + 1e-12]
        if inside:
            return min(inside, key=lambda m: abs(m - 0.5 * (w_lo + w_hi))), True
    return 0.5 * (w_lo + w_hi), False


def find_jumps(lco, growth, folds=(), edges=(), fold_amplitudes=None) -> list[dict]:
    """Jumps up and down the speed range.

    Parameters
    ----------
    lco : groundres.lco.LcoResponse
        Every cycle on a fine, ascending speed grid.
    growth : ndarray, shape (N,)
        Critical real part of the zero solution at each speed (Eqs. 7-9).
    folds, edges : sequence of float
        Fold speeds of the traced branches and linear band edges, used to place
        each jump exactly.
    fold_amplitudes : sequence of float, optional
        Amplitude at each fold: a jump placed on a fold starts from it.

    Returns
    -------
    list of dict
        ``direction`` ("up"/"down"), ``omega``, ``located`` (True if placed on a
        fold or edge), ``from_amplitude``, ``to_amplitude``, ``from_frequency``,
        ``to_frequency`` (NaN for the zero solution).
    """
    states = _states(lco, np.asarray(growth))
    amps = [s[0] for row in states for s in row]
    scale = max(amps) if amps else 1.0
    w = lco.speeds
    jumps = []
    n = w.size
    for direction, order in (("up", range(n)), ("down", range(n - 1, -1, -1))):
        for i0, i1, frm, to in _follow(states, list(order), scale, direction == "down"):
            lo, hi = sorted((w[i0], w[i1]))
            # a cycle ends at a fold; the zero solution at a band edge, unless a small
            # stable cycle born there folds within the same grid step (then the fold)
            omega, located = _refine(lo, hi, folds) if frm[0] > 0 else _refine(
                lo, hi, folds, edges)
            start = frm[0]
            if located and start > 0 and fold_amplitudes is not None and omega in folds:
                start = float(fold_amplitudes[list(folds).index(omega)])
            jumps.append({"direction": direction, "omega": float(omega), "located": located,
                          "from_amplitude": start, "to_amplitude": to[0],
                          "from_frequency": frm[1], "to_frequency": to[1],
                          "grid_step": float(hi - lo)})
    return jumps
