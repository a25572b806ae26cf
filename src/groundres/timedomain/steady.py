"""Has a simulated motion settled, and on what: the steady-state verdict and its measures.

Generic in the history (sample times and states of the individual-blade equations, in the
model's units); :func:`groundres.timedomain.simulate.simulate` runs the integration.

* :func:`verdict`: ``PERIODIC`` when the mean cycle amplitude and period of the last two
  blocks of cycles agree to ``settle_tol``; ``QUASI_PERIODIC`` when the cycle amplitudes
  fluctuate (spread above 10 ``settle_tol``: sidebands) but the block means of the last
  three blocks agree within three standard errors and show no significant trend
  (:func:`~groundres.numerics.spectra.significant_trend`); ``DECAYED`` below ``floor``
  times the run's peak; None while undecided.
* :func:`runaway`: the motion grows without bound, told early: a coordinate beyond the
  ceiling, or steady exponential growth of the envelope (rate above 4 standard errors, no
  slowing down, over 3 e-foldings) past a tenth of it.
* :func:`growth`: the envelope exponent of the transient (the divergence rate of a motion
  that grows).
* :func:`measures`: amplitudes (half peak-to-peak, extremes refined by parabolas), hub and
  lag amplitudes, frequency, harmonics and modulation over a final window.

**Periodic or quasi-periodic.** A model whose multiblade equations are not autonomous
(dissimilar blades, lag dampers, nonlinear blade kinematics: :attr:`GroundModel.is_autonomous
<groundres.model.ground.GroundModel.is_autonomous>`) answers a whirl with a torus: its motion
cannot be strictly periodic, however small the modulation (the spread of the cycle maxima,
:func:`modulation`). Such a motion is called quasi-periodic when its modulation is above
:func:`modulation_noise`, 30 times the level integration and sampling reach on motions that
are periodic: measured on the limit cycles of hammond1974_hydraulic (200, 260 rpm) and
tongue1984 (omega~ 1.5) integrated as individual blades, at most 35 rtol for rtol 1e-10 to
1e-6 (3e-8 at the default 1e-9), and 2.2e-7 at the coarsest sampling (8 samples a period).
A torus of the examples has 1e-3 to 0.12 (lag dampers, failed damper); one blade's lag damper
0.1 % off the others gives 7e-6 (``tests/timedomain/test_simulate.py``).
"""

from __future__ import annotations

import math

import numpy as np

from ..numerics.spectra import (cycles, envelope, half_range, harmonic_content,
                                log_linear_fit, significant_trend, spectrum)
from ..status import Status

__all__ = ["verdict", "runaway", "growth", "measures", "modulation", "modulation_noise",
           "dominant_coordinate"]


def modulation_noise(rtol: float) -> float:
    """The modulation above which a motion is not periodic: ``max(1e-6, 1e3 rtol)``, 30 times
    what integration at ``rtol`` and sampling leave on a periodic one (module docstring)."""
    return max(1e-6, 1e3 * float(rtol))


def dominant_coordinate(t, states, m: int) -> int:
    """The fuselage coordinate (of the first ``m`` states) that moves most over the second
    half of the samples: the one a steady state is judged on."""
    recent = t >= 0.5 * t[-1]
    return int(np.argmax(np.std(states[recent, :m], axis=0)))


def verdict(t, x, n_cycles: int, settle_tol: float, floor: float, peak: float):
    """Steady-state test on the recent history of one coordinate: a Status or None."""
    if np.max(np.abs(x[-max(8, x.size // 10):])) < floor * max(peak, 1e-300):
        return Status.DECAYED
    cyc = cycles(t, x)
    if len(cyc) < 2 * n_cycles:
        return None
    amp, per = (v[-3 * n_cycles:][::-1] for v in (cyc.amplitude, cyc.period))
    blocks = [slice(k * n_cycles, (k + 1) * n_cycles) for k in range(len(amp) // n_cycles)]
    a, p = [amp[b].mean() for b in blocks], [per[b].mean() for b in blocks]
    if abs(a[0] - a[1]) <= settle_tol * a[0] and abs(p[0] - p[1]) <= settle_tol * p[0]:
        return Status.PERIODIC
    if len(blocks) < 3 or np.std(amp[blocks[0]]) <= 10 * settle_tol * a[0]:
        return None
    se_a = 3.0 * np.sqrt(2.0 / n_cycles) * max(np.std(amp[b]) for b in blocks)
    se_p = 3.0 * np.sqrt(2.0 / n_cycles) * max(np.std(per[b]) for b in blocks)
    steady = all(abs(a[k] - a[k + 1]) <= se_a and abs(p[k] - p[k + 1]) <= se_p + settle_tol * p[0]
                 for k in range(2))
    if steady and significant_trend(cyc.t_start, cyc.amplitude, settle_tol):
        return None             # a slow decay (or growth) under the modulation: not steady
    return Status.QUASI_PERIODIC if steady else None


def runaway(t, x, ceiling: float) -> bool:
    """Steady exponential growth of ``x`` over 3 e-foldings, past a tenth of the ceiling.

    The envelope (cycle amplitudes) of the recent history: its log-linear rate above 4 of
    its standard errors, the later half of the cycles growing at least 0.8 times as fast as
    the earlier half (no saturation onto a cycle), growth by e^3 over the cycles, and the
    last amplitude above ``ceiling / 10``.
    """
    cyc = cycles(t, x, level=0.0)
    a = cyc.amplitude
    if a.size < 8 or not np.all(a > 0) or a[-1] < 0.1 * ceiling:
        return False
    rate, _, se = log_linear_fit(cyc.t_peak, a)
    if not (rate > 4.0 * se) or math.log(a[-1] / a[0]) < 3.0:
        return False
    half = a.size // 2
    early = log_linear_fit(cyc.t_peak[:half], a[:half]).rate
    late = log_linear_fit(cyc.t_peak[half:], a[half:]).rate
    return bool(late >= 0.8 * early > 0)


def growth(t, x) -> float:
    """Envelope exponent of the transient (:func:`~groundres.numerics.spectra.envelope`).

    Fitted over the cycles before ``x`` first reaches half its final level (a growing
    start), or over the cycles above 1e-4 of the largest (a decay: cycles near round-off
    carry no information).
    """
    cyc = cycles(t, x, level=0.0)
    if len(cyc) < 3:
        return math.nan
    amp = cyc.amplitude
    if amp[-1] > amp[0]:
        big = np.nonzero(amp > 0.5 * amp[-1])[0]
        t_max = cyc.t_start[big[0]] if big[0] >= 3 else None
    else:
        small = np.nonzero(amp < 1e-4 * amp.max())[0]
        t_max = cyc.t_start[small[0]] if small.size and small[0] >= 3 else None
    return float(envelope(t, x, t_max=t_max).rate)


def modulation(t, x) -> float:
    """``(max - min) / (max + min)`` of the cycle amplitudes of ``x`` (nan below 2 cycles).

    Where that of the window's second half is below half its first half's, the spread is a
    transient fading inside the window, not a modulation (a torus's cycle amplitudes spread
    alike over either half of the window that covers it, a beat's maximum and minimum in
    each): the second half's is the motion's. The 2-bladed hammond1974_hydraulic at 113.8
    rpm, locked to the rotor, entered its window 2.1e-6 above its cycle and within 1e-8 of
    it after 60 of 1163 cycles: 1.1e-6 against the noise 1e-6, "quasi_periodic" where the
    motion is periodic at the rotor speed; at 11.6806 rad/s from its locked cycle, near the
    band's edge, the halves spread 1.4e-6 and 4.7e-7 (0.33)."""
    a = cycles(t, x).amplitude
    if a.size < 2 or not a.max() > 0:
        return math.nan
    whole = _spread(a)
    if a.size >= 16:
        first, second = _spread(a[:a.size // 2]), _spread(a[a.size // 2:])
        if second < 0.5 * first:
            return second
    return whole


def _spread(a) -> float:
    return float((a.max() - a.min()) / (a.max() + a.min()))


def measures(model, t, states, j: int, periodic: bool, n_periods: int, n_harmonics: int):
    """``(amplitudes, hub, lag, frequency, harmonics, modulation)`` of a final window.

    ``t``, ``states``: the window (individual-blade states, model units), for a periodic
    motion ``n_periods`` periods sampled uniformly with the end point (so that the
    harmonics, of coordinate ``j``, are exact FFT bins).
    """
    m, n = model.n_body, model.n_blades
    amps = {c: float(half_range(t, states[:, k])) for k, c in enumerate(model.fuselage.names)}
    hub_xy = states[:, :m] @ model.fuselage.hub.T
    hub = tuple(float(half_range(t, hub_xy[:, k])) for k in range(2))
    lag = np.array([half_range(t, states[:, m + k]) for k in range(n)])
    x = states[:, j]
    cyc = cycles(t, x)
    harmonics = np.zeros(0)
    if periodic and len(cyc) >= 2:
        freq = 2.0 * math.pi / float(np.mean(cyc.period))
        period = (t[-1] - t[0]) / n_periods
        harmonics = harmonic_content(x[:-1], period, n_periods, n_harmonics).amplitudes
    else:
        freq = _spectral_peak(t, x)
    return amps, hub, lag, float(freq), harmonics, modulation(t, x)


def _spectral_peak(t, x) -> float:
    f, power = spectrum(t, x - np.mean(x))
    k = int(np.argmax(power[1:])) + 1
    if 1 <= k < power.size - 1:         # parabolic peak interpolation
        a, b, c = np.log(power[k - 1:k + 2] + 1e-300)
        shift = 0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c != 0 else 0.0
        return float(f[k] + shift * (f[1] - f[0]))
    return float(f[k])
