"""Where the envelope of a spin-up jumps: its sudden level changes along the speed path,
told apart from the changes at the linear growth rate.

:func:`envelope_jumps` finds the level changes of an envelope (the half
peak-to-peak of each cycle against the speed at its peak); a change whose level
before moved at the linear growth rate (:func:`_follows_linear`) is flagged
``linear``: a delayed onset or a decay at the linear rate, no jump (no fold of
the cycles).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["EnvelopeJump", "envelope_jumps"]


@dataclass(frozen=True)
class EnvelopeJump:
    """A sudden change of the envelope level (:func:`envelope_jumps`).

    ``speed``, ``time``: where the envelope crosses halfway between the levels
    before and after; ``kind`` ``"up"`` or ``"down"``; ``direction`` of the speed
    there (``"increasing"`` or ``"decreasing"``); ``linear``: the level before the
    change moved at the linear growth rate (:func:`_follows_linear`): a delayed onset
    (growth from rest into the band) or a decay at the linear rate, no jump.
    """

    speed: float
    time: float
    kind: str
    direction: str
    level_before: float
    level_after: float
    linear: bool = False

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}



def envelope_jumps(t, speed, amplitude, *, window: float | None = None,
                   ratio: float = 0.5, share: float = 0.2, growth=None) -> list:
    """The jumps of an envelope: sudden changes of its level along the speed path.

    With ``u`` the distance travelled in speed and ``w`` the ``window`` (default
    4% of the whole path), the levels before and after cycle i are the medians of
    the envelope over ``[u_i - w, u_i)`` and ``(u_i, u_i + w]`` (both inside the
    path: the last window is no jump). A jump is a run of cycles where the two
    levels differ by at least ``ratio`` times the larger and ``share`` times the
    envelope's peak, where the higher side is a steady level (its spread within
    the window at most ``ratio`` times it: the decay of the start's disturbance is
    no jump), and where the middle half of the change
    (its 1/4 to 3/4 crossings) takes at most half a window of speed: a steady level
    that moves with speed, even steeply as next to a Hopf point, changes more
    slowly. Its speed is where the envelope crosses halfway between the two levels
    of the run's largest difference.

    ``growth`` (optional): a callable giving the linear growth rate at an array of
    speeds; a change whose preceding level moved at that rate is flagged ``linear``
    (:func:`_follows_linear`).
    """
    t, speed, a = (np.asarray(v, dtype=float) for v in (t, speed, amplitude))
    if a.size < 12:
        return []
    u = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(speed)))])
    w = 0.04 * u[-1] if window is None else float(window)
    if not w > 0:
        return []
    lo = np.searchsorted(u, u - w, side="left")
    hi = np.searchsorted(u, u + w, side="right")
    diff, before, after = np.zeros(a.size), np.zeros(a.size), np.zeros(a.size)
    top = float(np.max(a))
    for i in range(a.size):
        inside = u[i] - w >= u[0] and u[i] + w <= u[-1]     # both levels seen in full
        if not (inside and i - lo[i] >= 5 and hi[i] - i - 1 >= 5):    # >= 5 cycles each
            continue
        b_win, a_win = a[lo[i]:i], a[i + 1:hi[i]]
        if max(b_win.max() - a_win.min(), a_win.max() - b_win.min()) < share * top:
            continue                                    # no level change can be large
        before[i], after[i] = np.median(b_win), np.median(a_win)
        high = b_win if before[i] > after[i] else a_win
        if np.ptp(high) <= ratio * max(before[i], after[i]):       # a steady upper level
            diff[i] = after[i] - before[i]
    big = (np.abs(diff) >= ratio * np.maximum(before, after)) & \
        (np.abs(diff) >= share * top) & (diff != 0)
    out, i = [], 0
    while i < a.size:
        if not big[i]:
            i += 1
            continue
        k = i
        while k + 1 < a.size and big[k + 1] and np.sign(diff[k + 1]) == np.sign(diff[i]):
            k += 1
        c = i + int(np.argmax(np.abs(diff[i:k + 1])))
        q1, mid, q3 = _crossing(t, speed, a, c, before[c], after[c], lo[c], hi[c])
        # sudden: the middle half of the change within half a window of speed
        if mid is not None and q1 is not None and q3 is not None and \
                abs(q3[0] - q1[0]) <= 0.5 * w:
            d = speed[min(c + 1, a.size - 1)] - speed[max(c - 1, 0)]
            out.append(EnvelopeJump(
                speed=float(mid[0]), time=float(mid[1]),
                kind="up" if diff[c] > 0 else "down",
                direction="increasing" if d >= 0 else "decreasing",
                level_before=float(before[c]), level_after=float(after[c]),
                linear=growth is not None and _follows_linear(t, speed, a, lo[c], c,
                                                              growth)))
        i = k + 1
    return out


def _follows_linear(t, speed, a, lo, c, growth, band=(0.45, 1.5), least=0.3):
    """Did the envelope over the window before cycle ``c`` change at the linear rate?

    The log change ``log(a_c / a_lo)`` against ``int sigma dt`` over the same cycles
    (sigma the linear growth rate, trapezoids on 9 speeds): within ``band`` of it and
    ``int sigma dt`` at least ``least``. A level change so explained is a delayed
    onset (the motion grows from rest at sigma > 0 and saturates on the cycle) or the
    decay after the band, not a jump: on a slow ramp over a fold the level before the
    jump is a cycle, steady while sigma < 0 (measured ratio 0.01-0.15 on tongue1984's
    folds; 0.72-0.81 on hammond1974_hydraulic's delayed onset, 0.53-1.08 for a linear
    damper).
    """
    idx = np.unique(np.linspace(lo, c, 9).astype(int))
    if idx.size < 3 or not (a[lo] > 0 and a[c] > 0):
        return False
    sig = np.array([np.nan if g is None else g for g in growth(speed[idx])], dtype=float)
    if not np.all(np.isfinite(sig)):
        return False
    integral = float(np.sum(0.5 * (sig[1:] + sig[:-1]) * np.diff(t[idx])))
    if abs(integral) < least:
        return False
    return band[0] <= math.log(a[c] / a[lo]) / integral <= band[1]


def _crossing(t, speed, a, c, before, after, lo, hi):
    """The crossing of the level ``before + f (after - before)`` nearest cycle ``c``
    within its windows, as ``(speed, time)``, for ``f`` = 1/4, 1/2, 3/4 (None: no crossing)."""
    out = []
    for f in (0.25, 0.5, 0.75):
        level = before + f * (after - before)
        s = np.sign(a - level)
        idx = [i for i in range(max(lo, 0), min(hi, a.size) - 1) if s[i] != s[i + 1]
               and np.sign(after - before) == s[i + 1]]
        if not idx:
            out.append(None)
            continue
        i = min(idx, key=lambda i: abs(i - c))
        g = (level - a[i]) / (a[i + 1] - a[i])
        out.append((speed[i] + g * (speed[i + 1] - speed[i]), t[i] + g * (t[i + 1] - t[i])))
    return out
