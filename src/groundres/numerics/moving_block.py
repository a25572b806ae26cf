"""Moving-block analysis of one decaying mode: frequency, decay rate, and their scatter.

Hammond & Doggett (NASA SP-415, 1975, pp. 59-76): the Fourier transform of a block of
length T of the decay ``y = A e^(-sigma t) cos(w t + phi)``, taken at the modal
frequency and moved along the record by its start ``tau``, has::

    ln |F(tau, w)| = ln(A/2) - sigma tau + ln((1 - e^(-sigma T)) / sigma)
                     + (1/2) ln(1 + small terms oscillating at 2 w tau),     (HD Eq. 7)

so the slope of a straight line through ``ln |F|`` against ``tau`` is ``-sigma``; the
frequency is the peak of the block's spectrum. Bousman & Winkler (AIAA 81-0653,
1981) give the practical rules followed here: the channel band-pass filtered so that
one mode dominates, a block of a whole number of cycles (the oscillating term then
averages out over the fit), and the fit stopped where the block amplitude nears the
noise floor.

The spectral peak of a decaying sinusoid lies at ``sqrt(w_d^2 - sigma^2)``, not at the
damped frequency ``w_d`` (the peak of ``|1 / ((sigma + i w)^2 + w_d^2)|``), and a finite
block and a band-pass filter move it further (by 0.1-0.3 % in the tests). The phase of
the same transform carries the frequency exactly: ``arg F(tau, w) = const + (w_d - w)
tau`` (the same HD Eq. 7 before the modulus is taken), so the frequency returned is the
peak plus the slope of the unwrapped phase over the fitted span.

The scatter (:func:`bootstrap_moving_block`) is a parametric bootstrap: the record is
rebuilt as the fitted damped cosine plus fresh noise of the record's spectrum (the
caller says how to draw it), and the analysis repeated; the standard deviation of the
repeats is the standard error.
:func:`local_decay` gives the decay rate block by block along the record, the
amplitude-dependent damping of a nonlinear system.

Generic: any signal; times in any unit, frequencies in rad per that unit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

from ..status import Outcome, Status

__all__ = ["MovingBlock", "moving_block", "bootstrap_moving_block", "decay_residual",
           "LocalDecay", "local_decay", "block_spectrum"]


def block_spectrum(y: np.ndarray, dt: float, omega: float, m: int) -> np.ndarray:
    """``F(tau_k, omega)`` (complex) of every block of ``m`` samples, ``tau_k = k dt``,
    shape (N - m + 1,)."""
    t = np.arange(y.size) * dt
    c = np.concatenate([[0.0], np.cumsum(y * np.exp(-1j * omega * t))])
    return (c[m:] - c[:-m]) * dt


def _peak(y, dt, omega, m, width=0.15):
    """Frequency of the largest ``|F(0, w)|`` of the first block near ``omega``."""
    t = np.arange(m) * dt
    seg = y[:m]

    def neg(w):
        return -abs(np.sum(seg * np.exp(-1j * w * t)))

    res = minimize_scalar(neg, bounds=(omega * (1 - width), omega * (1 + width)),
                          method="bounded", options={"xatol": 1e-7 * omega})
    return float(res.x)


@dataclass(frozen=True)
class MovingBlock(Outcome):
    """One mode by moving-block analysis (:func:`moving_block`).

    Attributes
    ----------
    frequency : float
        Damped frequency ``w_d`` (corrected spectral peak), rad per time unit.
    decay_rate : float
        ``sigma``, 1 per time unit (negative: a growing mode).
    block : int
        Block length in samples.
    span : int
        Block starts used in the straight-line fit (from the first).
    tau, log_magnitude : ndarray
        Every block start and ``ln |F|`` (for the plot).
    intercept : float
        Of the fitted line, ``ln |F(0)|``.
    status : Status
    """

    frequency: float
    decay_rate: float
    block: int
    span: int
    dt: float
    tau: np.ndarray = field(repr=False)
    log_magnitude: np.ndarray = field(repr=False)
    intercept: float = 0.0
    status: Status = Status.SUCCESS

    @property
    def damping_ratio(self) -> float:
        return self.decay_rate / math.hypot(self.decay_rate, self.frequency)

    @property
    def amplitude(self) -> float:
        """Amplitude A at the first sample from the fitted line (HD Eq. 7)."""
        s, big_t = self.decay_rate, self.block * self.dt
        g = big_t if abs(s * big_t) < 1e-9 else (1.0 - math.exp(-s * big_t)) / s
        return 2.0 * math.exp(self.intercept) / g


def _fit_line(tau, logf):
    a = np.column_stack([np.ones_like(tau), tau])
    coef, *_ = np.linalg.lstsq(a, logf, rcond=None)
    return float(coef[0]), float(-coef[1])


def moving_block(y, dt: float, omega: float, *, block: int | None = None,
                 noise_std: float | None = None) -> MovingBlock:
    """Moving-block analysis of the (band-passed) signal ``y`` near frequency ``omega``.

    Parameters
    ----------
    y : array_like, shape (N,)
        One mode dominant, starting at the release.
    dt : float
        Sample interval.
    omega : float
        Approximate damped frequency (the peak is sought within 15 %).
    block : int, optional
        Block length in samples; default a whole number of cycles, about a third of the
        span over which the decay stays above the noise, at least 3 cycles.
    noise_std : float, optional
        Noise standard deviation of ``y``; default that of the residual of the fitted
        damped cosine after the first block.

    Returns
    -------
    MovingBlock
        ``status`` FAILED when the record holds fewer than two blocks.
    """
    y = np.asarray(y, dtype=float)
    n = y.size
    cyc = max(2.0 * math.pi / omega / dt, 1.0)
    given = noise_std is not None
    noise = float(noise_std) if given else float(np.std(y[-max(n // 5, 4):]))
    if block is None:
        block = _default_block(y, dt, omega, cyc, noise)
    block = int(min(block, n // 2))
    if block < 4 or n - block < 4:
        return MovingBlock(frequency=omega, decay_rate=math.nan, block=block, span=0, dt=dt,
                           tau=np.zeros(0), log_magnitude=np.zeros(0),
                           status=Status.FAILED)
    w_peak = _peak(y, dt, omega, block)
    spec = block_spectrum(y, dt, w_peak, block)
    tau = np.arange(spec.size) * dt
    logf = np.log(np.maximum(np.abs(spec), 1e-300))
    a, sigma, w_d, span = _line(tau, logf, spec, w_peak, noise, block, dt, cyc)
    if not given and sigma > 0:
        # the tail of y overstates the noise while the decay is still above it: the
        # residual of the fitted cosine after the first block says what the noise is
        noise = float(np.std(_residual(y, dt, sigma, w_d, block, span + block)[block:]))
        a, sigma, w_d, span = _line(tau, logf, spec, w_peak, noise, block, dt, cyc)
    return MovingBlock(frequency=w_d, decay_rate=sigma, block=block, span=int(span), dt=dt,
                       tau=tau, log_magnitude=logf, intercept=a)


#: the fit stops where the block amplitude is this many times the noise's (20 dB;
#: the log of a block nearer the noise is biased upwards, Bousman & Winkler 1981)
_FLOOR = 10.0


def _default_block(y, dt, omega, cyc, noise) -> int:
    """A whole number of cycles, a third of the span above the noise, at least 3 cycles."""
    n = y.size
    m0 = min(int(round(3 * cyc)), n // 2)
    mag = np.abs(block_spectrum(y, dt, omega, m0))
    above = np.flatnonzero(mag > _FLOOR * noise * math.sqrt(m0) * dt)
    usable = (above[-1] + m0) if above.size else n
    return int(round(max(int(round(usable / 3.0 / cyc)), 3) * cyc))


def _line(tau, logf, spec, w_peak, noise, block, dt, cyc):
    """The straight line through ``ln |F|`` down to the noise floor, and the phase slope."""
    floor = math.log(_FLOOR * max(noise, 1e-300) * math.sqrt(block) * dt)
    span = tau.size
    for _ in range(3):
        a, sigma = _fit_line(tau[:span], logf[:span])
        if sigma > 0:
            span = int(np.clip((a - floor) / sigma / dt, max(2 * cyc, 4), tau.size))
    a, sigma = _fit_line(tau[:span], logf[:span])
    _, slope = _fit_line(tau[:span], np.unwrap(np.angle(spec[:span])))
    return a, sigma, w_peak - slope, span


def _residual(y, dt, sigma, omega, start, upto):
    """``y`` less the damped cosine, its amplitude and phase fitted from sample ``start``
    to ``upto`` (after the first block: a band-pass filter's transient at the release
    would pull them)."""
    t = np.arange(y.size) * dt
    basis = np.exp(-sigma * t)[:, None] * np.column_stack([np.cos(omega * t),
                                                           np.sin(omega * t)])
    use = slice(min(int(start), y.size // 2), min(int(upto), y.size))
    coef, *_ = np.linalg.lstsq(basis[use], y[use], rcond=None)
    return y - basis @ coef


def bootstrap_moving_block(model, dt: float, estimate: MovingBlock, noise, *,
                           n_boot: int = 200, seed=None) -> tuple:
    """Standard errors of ``(frequency, decay_rate, damping_ratio)`` of ``estimate``.

    Parameters
    ----------
    model : array_like, shape (N,)
        The record without its noise (e.g. ``y`` less :func:`decay_residual`).
    dt : float
    estimate : MovingBlock
        Of the record; its block length is kept in every repeat.
    noise : callable
        ``noise(rng) -> ndarray (N,)``: one fresh realisation of the record's noise,
        filtered as the record was. Not the residual itself: a fit of the decay absorbs
        the noise nearest the modal frequency (a few spectral cells of the record), the
        very part that moves the estimate, so resampled residuals understate the scatter
        by half (measured in the tests).
    n_boot : int
    seed : int or Generator, optional

    Returns
    -------
    (se_frequency, se_decay_rate, se_damping_ratio), replicates (n_boot, 3)
    """
    model = np.asarray(model, dtype=float)
    rng = np.random.default_rng(seed)
    reps = np.full((n_boot, 3), np.nan)
    for b in range(n_boot):
        e = noise(rng)
        rep = moving_block(model + e, dt, estimate.frequency, block=estimate.block,
                           noise_std=float(np.std(e)))
        if rep.success:
            reps[b] = rep.frequency, rep.decay_rate, rep.damping_ratio
    good = np.all(np.isfinite(reps), axis=1)
    se = np.std(reps[good], axis=0, ddof=1) if good.sum() > 2 else np.full(3, np.nan)
    return tuple(float(v) for v in se), reps


def decay_residual(y, dt: float, estimate: MovingBlock) -> np.ndarray:
    """``y`` less the damped cosine of ``estimate`` (amplitude and phase fitted after the
    first block, over the fitted span)."""
    return _residual(np.asarray(y, dtype=float), dt, estimate.decay_rate,
                     estimate.frequency, estimate.block, estimate.span + estimate.block)


@dataclass(frozen=True)
class LocalDecay:
    """Decay rate and amplitude along the record, block by block (:func:`local_decay`).

    Attributes
    ----------
    time : ndarray, shape (k,)
        Centre of each fit window.
    amplitude : ndarray, shape (k,)
        Amplitude of the cosine at that time.
    decay_rate : ndarray, shape (k,)
    frequency : ndarray, shape (k,)
        Damped frequency (phase slope) in each window.
    """

    time: np.ndarray
    amplitude: np.ndarray
    decay_rate: np.ndarray
    frequency: np.ndarray

    @property
    def damping_ratio(self) -> np.ndarray:
        return self.decay_rate / np.hypot(self.decay_rate, self.frequency)


def local_decay(y, dt: float, omega: float, *, cycles: float = 2.0,
                window_cycles: float = 3.0, step_cycles: float = 1.0) -> LocalDecay:
    """Moving-block decay rate over short windows: the damping at each amplitude.

    Blocks of ``cycles`` cycles; the slope of ``ln |F|`` fitted over windows of
    ``window_cycles`` cycles of block starts (a whole number of half cycles, so that the
    ripple at twice the frequency averages out), every ``step_cycles`` cycles. The
    amplitude at the window's centre follows from HD Eq. 7 with the local rate.
    """
    y = np.asarray(y, dtype=float)
    cyc = 2.0 * math.pi / omega / dt
    m = max(int(round(cycles * cyc)), 4)
    w_peak = _peak(y, dt, omega, min(m, y.size))
    spec = block_spectrum(y, dt, w_peak, m)
    mag = np.abs(spec)
    tau = np.arange(mag.size) * dt
    phase = np.unwrap(np.angle(spec))
    logf = np.log(np.maximum(mag, 1e-300))
    width = max(int(round(window_cycles * cyc)), 3)
    step = max(int(round(step_cycles * cyc)), 1)
    times, amps, rates, freqs = [], [], [], []
    for k in range(0, mag.size - width, step):
        a, s = _fit_line(tau[k:k + width], logf[k:k + width])
        freqs.append(w_peak - _fit_line(tau[k:k + width], phase[k:k + width])[1])
        centre = tau[k] + 0.5 * width * dt
        big_t = m * dt
        g = big_t if abs(s * big_t) < 1e-9 else (1.0 - math.exp(-s * big_t)) / s
        # |F(tau)| = (A(tau) / 2) g: the amplitude at the block start, carried to the
        # middle of the block and window
        amp0 = 2.0 * math.exp(a - s * centre) / g
        times.append(centre + 0.5 * big_t)
        amps.append(amp0 * math.exp(-s * 0.5 * big_t))
        rates.append(s)
    return LocalDecay(time=np.array(times), amplitude=np.array(amps),
                      decay_rate=np.array(rates), frequency=np.array(freqs))
