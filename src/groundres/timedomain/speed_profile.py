"""What speed the rotor turns at, and through which azimuth, at each time of a spin-up.

:func:`ramp_profile` checks a linear ramp (``speed_from`` to ``speed_to`` at
``rate``) or a piecewise-linear table of ``(time, speed)`` and gives the kernel's
speed profile ``(mode, values)`` (the speed modes of
:func:`groundres.timedomain.kernel.pack`); :func:`speed_history` evaluates such a
profile: the rotor speed ``W(t)`` and the azimuth ``psi = int W dt``.
"""

from __future__ import annotations

import numpy as np

from ..errors import ModelError
from ..validation import MAX_SPEED, check_real, sequence_items

__all__ = ["ramp_profile", "speed_history"]


def ramp_profile(speed_from, speed_to, rate, profile):
    """``(kernel speed tuple, ramp end time, first speed, last speed)``."""
    if profile is not None:
        if any(v is not None for v in (speed_from, speed_to, rate)):
            raise ModelError("give a ramp (speed_from, speed_to, rate) or a profile, not both")
        times, speeds = _table(profile)
        if times.size < 2 or times.size != speeds.size:
            raise ModelError(f"profile needs >= 2 (time, speed) pairs of equal length, got "
                             f"{times.size} times and {speeds.size} speeds")
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(speeds))):
            raise ModelError("profile times and speeds must be finite")
        if abs(times[0]) > 0 or not np.all(np.diff(times) > 0):
            raise ModelError(f"profile times must start at 0 and increase, got "
                             f"{times[0]:g} .. {times[-1]:g}")
        if not np.all(speeds > 0):
            raise ModelError(f"profile speeds must be > 0, got min {speeds.min():g}")
        return (2, (times, speeds)), float(times[-1]), float(speeds[0]), float(speeds[-1])
    for name, value in (("speed_from", speed_from), ("speed_to", speed_to), ("rate", rate)):
        if value is None:
            raise ModelError(f"a spin-up needs speed_from, speed_to and rate (the speed's "
                             f"change per unit time: rad/s per s, rpm per s with rpm=, or "
                             f"omega~ per unit tau), or a profile; {name} is missing")
    w0 = check_real("speed_from", speed_from, 0.0, MAX_SPEED, low_open=True)
    w1 = check_real("speed_to", speed_to, 0.0, MAX_SPEED, low_open=True)
    r = check_real("rate", rate, 0.0, 1e6, low_open=True)
    if w0 == w1:
        raise ModelError(f"speed_to must differ from speed_from, got {w1:g} for both")
    signed = r if w1 > w0 else -r
    t_b = abs(w1 - w0) / r
    return (1, (w0, signed, 0.0, t_b)), t_b, w0, w1


def _table(profile) -> tuple[np.ndarray, np.ndarray]:
    """The ``(times, speeds)`` of a profile as two 1-D float arrays: ModelError for anything
    else (a string, a single sequence, non-numbers), which numpy would turn into a bare
    ValueError or TypeError, or a bool, which it would take for 0 or 1."""
    def bad():
        return ModelError(f"profile must be a pair (times, speeds) of sequences of numbers, "
                          f"got {profile!r}"[:200])
    pair = sequence_items(profile)
    if len(pair) != 2 or any(isinstance(v, (str, bytes)) for v in pair):
        raise bad()
    try:
        if any(isinstance(x, (bool, np.bool_)) for v in pair
               for x in np.asarray(v, dtype=object).ravel()):
            raise TypeError("a bool is no time or speed")      # True would be taken as 1
        return tuple(np.asarray(v, dtype=float).ravel() for v in pair)
    except (TypeError, ValueError):
        raise bad() from None


def speed_history(t, speed) -> tuple[np.ndarray, np.ndarray]:
    """Rotor speed ``W(t)`` and azimuth ``psi(t) = int W dt`` of a kernel speed profile
    (the numpy twin of the kernel's ``_speed``)."""
    t = np.asarray(t, dtype=float)
    mode, values = speed
    if mode == 0:
        return np.full_like(t, values[0]), values[0] * t
    if mode == 1:
        w0, rate, ta, tb = values
        tau = np.clip(t - ta, 0.0, tb - ta)
        w = w0 + rate * tau
        return w, w0 * np.minimum(t, tb) + 0.5 * rate * tau ** 2 + w * np.maximum(t - tb, 0)
    times, speeds = (np.asarray(v, dtype=float) for v in values)
    psi_nodes = np.concatenate([[0.0], np.cumsum(0.5 * (speeds[1:] + speeds[:-1])
                                                 * np.diff(times))]) + speeds[0] * times[0]
    w = np.interp(t, times, speeds)
    j = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 1)
    dt = t - times[j]
    inside = (t > times[0]) & (t < times[-1])
    rate = np.where(inside, (speeds[np.minimum(j + 1, times.size - 1)] - speeds[j])
                    / np.where(j + 1 < times.size, times[np.minimum(j + 1, times.size - 1)]
                               - times[j], 1.0), 0.0)
    psi = psi_nodes[j] + speeds[j] * dt + 0.5 * rate * dt * dt
    return w, psi
