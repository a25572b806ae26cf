"""The single-channel route: moving-block analysis of one mode in a band-passed channel.

The industry's standard (Hammond & Doggett, NASA SP-415, 1975; Bousman & Winkler, AIAA
81-0653, 1981; :mod:`groundres.numerics.moving_block`): the channel where the mode is
largest against the noise is band-pass filtered around the mode (Butterworth, order 4,
forward and backward so the phase is kept: :func:`scipy.signal.sosfiltfilt`), the
filter's start-up transient is skipped, and the decay rate is the slope of the
moving-block log-magnitude. A neighbouring mode that decays faster is waited out rather
than filtered: the analysis starts when it has fallen to 1 % of the mode in this
channel, if that is within the first 40 % of the record (Hammond's helicopter: the
heavily damped body modes beside the regressive lag mode). The band reaches halfway to
the nearest neighbour that is not waited out (at most +-50 % of the frequency); where
that band is narrower than twice the mode's half-power bandwidth, or the start would
come after 40 % of the record, the mode is not one moving-block analysis can isolate,
and the result says so.

Its standard errors come from a parametric bootstrap: the fitted damped cosine plus
fresh white noise at the channel's residual level (from the multi-channel fit), filtered
the same way.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.signal import butter, sosfilt, sosfiltfilt

from ..numerics.moving_block import bootstrap_moving_block, decay_residual, moving_block
from ..status import Status
from .results import Estimate, MovingBlockEstimate

__all__ = ["moving_block_mode", "settling_time", "neighbour_wait"]


def settling_time(sos: np.ndarray, dt: float, level: float = 0.01) -> float:
    """Time after which the filter's impulse response stays below ``level`` of its peak,
    s (doubled: the forward-backward filter starts up at both passes)."""
    n = 1
    while True:
        n *= 2
        imp = np.zeros(n)
        imp[0] = 1.0
        h = np.abs(sosfilt(sos, imp))
        above = np.flatnonzero(h > level * h.max())
        if above[-1] < 0.75 * n or n > 2 ** 20:
            return 2.0 * (above[-1] + 1) * dt


def _not_applicable(channel, band, why) -> MovingBlockEstimate:
    return MovingBlockEstimate(channel=channel, band=tuple(band), frequency=None,
                               damping_ratio=None, decay_rate=None,
                               status=Status.NOT_APPLICABLE, message=why)


def neighbour_wait(pole, amplitude, others, duration):
    """When each faster-decaying neighbour has fallen to 1 % of the mode (s), and the
    neighbours that cannot be waited out within 40 % of the record."""
    wait, persistent = 0.0, []
    for o, a in others:
        gap = (-o.real) - (-pole.real)
        ratio = 100.0 * max(abs(a), 1e-300) / max(abs(amplitude), 1e-300)
        t_w = math.log(max(ratio, 1.0)) / gap if gap > 0 else math.inf
        if t_w <= 0.4 * duration:
            wait = max(wait, t_w)
        else:
            persistent.append(o)
    return wait, persistent


def moving_block_mode(t, y, pole: complex, amplitude: complex, others, noise_std: float,
                      channel: str, *, n_boot: int = 200, seed=None) -> MovingBlockEstimate:
    """Moving-block estimate of the mode with pole ``pole`` in channel ``y``.

    Parameters
    ----------
    t, y : ndarray, shape (N,)
        Times (s, uniform) and the channel, from the release.
    pole, amplitude : complex
        The mode's pole and its amplitude in this channel (multi-channel estimate), to
        centre the band.
    others : sequence of (complex, complex)
        The other modes' poles and amplitudes in this channel: they bound the band, or are
        waited out.
    noise_std : float
        The channel's noise standard deviation (white), for the bootstrap.
    channel : str
    n_boot : int
        Bootstrap repeats (0: no standard errors).
    """
    dt = float(np.median(np.diff(t)))
    w, sigma = pole.imag, -pole.real
    nyq = math.pi / dt
    duration = float(t[-1] - t[0])
    wait, persistent = neighbour_wait(pole, amplitude, others, duration)
    gaps = [abs(o.imag - w) for o in persistent]
    half = min([0.5 * w, 0.95 * (nyq - w)] + [0.5 * g for g in gaps])
    band = (w - half, w + half)
    if half < 2.0 * max(abs(sigma), 1e-12) or half < 2.0 * (2.0 * math.pi / duration):
        near = min(persistent, key=lambda o: abs(o.imag - w)) if gaps else None
        why = ("the band around the mode that excludes its neighbour at "
               f"{near.imag:.4g} rad/s is narrower than the mode itself") if near is not None \
            else "the mode is too broad for a band-pass filter"
        return _not_applicable(channel, band, why)
    sos = butter(4, [band[0] / (2 * math.pi), band[1] / (2 * math.pi)], btype="bandpass",
                 fs=1.0 / dt, output="sos")
    settle = max(settling_time(sos, dt), wait)
    if settle > 0.4 * duration:
        return _not_applicable(channel, band, f"the analysis could start only after "
                                              f"{settle:.3g} s (filter transient, faster "
                                              f"neighbours), over 40 % of the record")
    k0 = int(math.ceil(settle / dt))
    # a growing mode read backwards is a decay at the same frequency: the analysis runs on
    # the reversed record from its end (the filter's transient there skipped as well) and
    # the rate changes sign
    sign = -1.0 if sigma < 0 else 1.0
    k1 = int(math.ceil(settling_time(sos, dt) / dt)) if sign < 0 else 0

    def window(x):
        return x[k0:x.size - k1][::-1] if sign < 0 else x[k0:]

    yf = window(sosfiltfilt(sos, y - np.mean(y)))
    if yf.size < 8:
        return _not_applicable(channel, band, "the filter's transients leave too little of "
                                              "the record")
    est = moving_block(yf, dt, w)
    if not est.success or not math.isfinite(est.decay_rate):
        return _not_applicable(channel, band, "fewer than two blocks in the record")
    if not band[0] < est.frequency < band[1] or not est.decay_rate > 0:
        return _not_applicable(channel, band, f"no {'growing' if sign < 0 else 'decaying'} "
                                              f"mode stands out of the noise in the band")
    se = (math.nan,) * 3
    if n_boot > 0:
        model = yf - decay_residual(yf, dt, est)
        n = y.size

        def noise(rng):
            return window(sosfiltfilt(sos, rng.standard_normal(n) * noise_std))

        se, _ = bootstrap_moving_block(model, dt, est, noise, n_boot=n_boot, seed=seed)
    return MovingBlockEstimate(
        channel=channel, band=band, frequency=Estimate(est.frequency, se[0]),
        damping_ratio=Estimate(sign * est.damping_ratio, se[2]),
        decay_rate=Estimate(sign * est.decay_rate, se[1]), block_s=est.block * dt,
        span_s=est.span * dt, start_s=float(t[0] + k0 * dt), n_boot=int(n_boot),
        trace=est)
