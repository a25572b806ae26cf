"""Cycles, harmonic content and envelopes of sampled time histories.

Generic signal kernels (no rotorcraft): the steady-state detection of
:mod:`groundres.timedomain.simulate` and the harmonic content of Fig. A1 (Tongue 1984,
Appendix: "the Fourier series coefficients of the resulting data") are built
on them. For a periodic signal sampled uniformly over an integer number K of
periods, the DFT bin ``k K`` is exactly the k-th harmonic (no leakage), so no
window is applied there; :func:`spectrum` offers a Hann window for signals
that are not periodic (transients, quasi-periodic motion).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..status import Status

__all__ = [
    "Cycles",
    "Envelope",
    "HarmonicContent",
    "cycles",
    "envelope",
    "half_range",
    "harmonic_content",
    "log_linear_fit",
    "LogLinearFit",
    "significant_trend",
    "spectrum",
    "Spectrum",
]


@dataclass(frozen=True)
class Cycles:
    """The cycles of a signal between successive upward mean crossings.

    Attributes
    ----------
    t_start : ndarray (m,)
        Start time of each cycle (interpolated upward crossing).
    period : ndarray (m,)
        Duration of each cycle.
    amplitude : ndarray (m,)
        Half the peak-to-peak excursion within each cycle.
    t_peak : ndarray (m,)
        Time of the maximum within each cycle.
    """

    t_start: np.ndarray = field(repr=False)
    period: np.ndarray = field(repr=False)
    amplitude: np.ndarray = field(repr=False)
    t_peak: np.ndarray = field(repr=False)

    def __len__(self):
        return self.period.size

    def to_dict(self) -> dict:
        return {k: getattr(self, k).tolist() for k in self.__dataclass_fields__}


def cycles(t, x, level: float | None = None) -> Cycles:
    """Split ``x(t)`` into cycles at its upward crossings of ``level``.

    Parameters
    ----------
    t, x : array_like, shape (m,)
        Sample times (increasing) and values.
    level : float, optional
        Crossing level; default the mean of ``x``.
    """
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    level = float(np.mean(x)) if level is None else float(level)
    d = x - level
    up = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
    tc = t[up] - d[up] * (t[up + 1] - t[up]) / (d[up + 1] - d[up])
    if up.size < 2:
        empty = np.empty(0)
        return Cycles(empty, empty, empty, empty)
    amp, tpk = np.empty(up.size - 1), np.empty(up.size - 1)
    for i in range(up.size - 1):
        lo, hi = up[i], min(up[i + 1] + 2, x.size)
        t_max, x_max = _vertex(t, x, lo + int(np.argmax(x[lo:hi])))
        _, x_min = _vertex(t, x, lo + int(np.argmin(x[lo:hi])))
        amp[i] = 0.5 * (x_max - x_min)
        tpk[i] = t_max
    return Cycles(t_start=tc[:-1], period=np.diff(tc), amplitude=amp, t_peak=tpk)


def half_range(t, x) -> float:
    """Half the peak-to-peak excursion of ``x``, extremes refined by parabolas."""
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    return 0.5 * (_vertex(t, x, int(np.argmax(x)))[1] - _vertex(t, x, int(np.argmin(x)))[1])


def _vertex(t, x, k):
    """Extremum through the parabola on samples k-1, k, k+1 (uniform spacing).

    A sampled peak is low by ~ (a dt)^2 / 8 of the amplitude (1e-3 at 64 samples
    per period); the parabola's vertex reduces that to O(dt^4).
    """
    if k == 0 or k == x.size - 1:
        return t[k], x[k]
    y0, y1, y2 = x[k - 1], x[k], x[k + 1]
    den = y0 - 2.0 * y1 + y2
    if den == 0.0:
        return t[k], y1
    u = 0.5 * (y0 - y2) / den
    return t[k] + u * (t[k + 1] - t[k]), y1 - 0.25 * (y0 - y2) * u


@dataclass(frozen=True)
class HarmonicContent:
    """Harmonics of a periodic signal sampled over an integer number of periods.

    Attributes
    ----------
    frequency : float
        Fundamental angular frequency ``2 pi / period``.
    n_periods : int
        Periods in the analysed window.
    mean : float
        Mean value (zeroth harmonic).
    amplitudes, phases : ndarray (h,)
        Amplitude ``A_k`` and phase of harmonic k = 1..h:
        ``x ~ mean + sum A_k cos(k w t + phase_k)`` (t from the window start).
    freqs, spectrum : ndarray
        The full one-sided amplitude spectrum of the window (angular frequency).
    """

    frequency: float
    n_periods: int
    mean: float
    amplitudes: np.ndarray
    phases: np.ndarray = field(repr=False)
    freqs: np.ndarray = field(repr=False)
    spectrum: np.ndarray = field(repr=False)

    def to_dict(self) -> dict:
        return {"frequency": self.frequency, "n_periods": self.n_periods, "mean": self.mean,
                "amplitudes": self.amplitudes.tolist(), "phases": self.phases.tolist()}


def harmonic_content(x, period: float, n_periods: int, n_harmonics: int = 5) -> HarmonicContent:
    """FFT harmonics of ``x`` sampled uniformly over exactly ``n_periods`` periods.

    ``x`` holds ``N`` samples at ``t_j = j period n_periods / N`` (the end point
    excluded), so bin ``k n_periods`` is harmonic k without leakage.
    """
    x = np.asarray(x, dtype=float)
    n = x.size
    c = np.fft.rfft(x) / n
    amp = 2.0 * np.abs(c)
    amp[0] = abs(c[0].real)
    k = np.arange(1, n_harmonics + 1) * n_periods
    k = k[k < c.size]
    dt = period * n_periods / n
    return HarmonicContent(
        frequency=2.0 * np.pi / period, n_periods=int(n_periods), mean=float(c[0].real),
        amplitudes=amp[k], phases=np.angle(c[k]),
        freqs=2.0 * np.pi * np.fft.rfftfreq(n, dt), spectrum=amp)


class Spectrum(NamedTuple):
    """One-sided amplitude spectrum; unpacks as ``(omega, amplitude)``.

    ``omega``: angular frequencies (1 / the time unit of ``t``), shape (m,);
    ``amplitude``: amplitudes at them, shape (m,).
    """

    omega: np.ndarray
    amplitude: np.ndarray


def spectrum(t, x, *, window: str = "hann") -> Spectrum:
    """One-sided amplitude spectrum of a uniformly sampled signal.

    Returns a :class:`Spectrum` ``(omega, amplitude)``: angular frequencies and
    amplitudes scaled so that a sinusoid of amplitude A on a bin shows A
    (window ``"hann"`` or ``"none"``).
    """
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    w = np.hanning(x.size) if window == "hann" else np.ones(x.size)
    c = np.fft.rfft((x - x.mean()) * w) / w.sum()
    return Spectrum(2.0 * np.pi * np.fft.rfftfreq(x.size, t[1] - t[0]), 2.0 * np.abs(c))


@dataclass(frozen=True)
class Envelope:
    """Exponential fit ``A(t) ~ A0 exp(rate t)`` of cycle amplitudes.

    ``status`` is ``NOT_FOUND`` (``success`` False) when fewer than 3 cycles
    were available, else ``SUCCESS``; ``rate_error`` is the standard error of
    ``rate`` (NaN with fewer than 3 cycles).
    """

    rate: float
    log_a0: float
    t: np.ndarray = field(repr=False)
    amplitude: np.ndarray = field(repr=False)
    status: Status
    rate_error: float = np.nan

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def message(self) -> str:
        if self.status is Status.NOT_FOUND:
            return "fewer than 3 cycles to fit"
        return self.status.message

    def to_dict(self) -> dict:
        return {"rate": self.rate, "rate_error": self.rate_error, "log_a0": self.log_a0,
                "success": self.success, "status": self.status.code,
                "message": self.message,
                "t": self.t.tolist(), "amplitude": self.amplitude.tolist()}


def envelope(t, x, *, t_max: float | None = None) -> Envelope:
    """Growth (rate > 0) or decay exponent of the oscillation's cycle amplitudes.

    Least squares on ``log A_i`` vs the cycle peak times, over cycles that end
    before ``t_max`` (all by default).
    """
    cyc = cycles(t, x, level=0.0)
    keep = cyc.amplitude > 0
    if t_max is not None:
        keep &= cyc.t_start + cyc.period <= t_max
    tp, amp = cyc.t_peak[keep], cyc.amplitude[keep]
    if tp.size < 3:
        return Envelope(np.nan, np.nan, tp, amp, Status.NOT_FOUND)
    rate, log_a0, error = log_linear_fit(tp, amp)
    return Envelope(rate, log_a0, tp, amp, Status.SUCCESS, error)


class LogLinearFit(NamedTuple):
    """``log amp = log_a0 + rate t``; unpacks as ``(rate, log_a0, rate_error)``.

    ``rate`` in 1 / the unit of t; ``rate_error`` its standard error (NaN with
    fewer than 3 points).
    """

    rate: float
    log_a0: float
    rate_error: float


def log_linear_fit(t, amp) -> LogLinearFit:
    """Least squares ``log amp = log_a0 + rate t``: a :class:`LogLinearFit`.

    ``amp`` must be positive; with fewer than 3 points (or one time) the error is
    NaN (and so the rate too, with fewer than 2).
    """
    t, la = np.asarray(t, float), np.log(np.asarray(amp, float))
    if t.size < 2:
        return LogLinearFit(np.nan, np.nan, np.nan)
    tc = t - t.mean()
    sxx = float(np.sum(tc * tc))
    if not sxx > 0:
        return LogLinearFit(np.nan, float(la.mean()), np.nan)
    rate = float(np.sum(tc * (la - la.mean())) / sxx)
    log_a0 = float(la.mean() - rate * t.mean())
    if t.size < 3:
        return LogLinearFit(rate, log_a0, np.nan)
    resid = la - log_a0 - rate * t
    error = float(np.sqrt(np.sum(resid * resid) / (t.size - 2) / sxx))
    return LogLinearFit(rate, log_a0, error)


def significant_trend(t, amp, settle_tol) -> bool:
    """True when log(cycle amplitude) has a significant linear trend over the cycles given.

    ``t``, ``amp``: cycle times and amplitudes, shape (m,). Least squares of
    ``log A`` on ``t`` (:func:`log_linear_fit`, positive amplitudes, at least 8):
    significant when the slope exceeds 4 of its standard errors and changes the
    amplitude by more than ``10 settle_tol`` over the span. Near a stability
    boundary a modulated motion can decay by a few tenths of a per cent per cycle
    while consecutive blocks still agree within their spread (hammond1974_failed at
    210 rpm: -0.0045 1/s, 24 standard errors over 200 cycles); a quasi-periodic
    motion has no trend (within 1 error).

    Where the amplitudes repeat with a modulation period of P cycles (the first peak of
    their autocorrelation, above 0.5), the test is made again on their means over whole
    periods: the modulation, not noise, is most of the scatter about a line, and it hides a
    slow approach to the torus (hammond1974_failed at 210.8 rpm: -8.6e-4 1/s, 2.9 errors
    of the cycle-by-cycle fit, a torus 8 % too large declared steady).
    """
    t, amp = np.asarray(t, dtype=float), np.asarray(amp, dtype=float)
    ok = amp > 0
    t, amp = t[ok], amp[ok]
    if t.size < 8:
        return False

    def trend(tt, aa):
        slope, _, se = log_linear_fit(tt, aa)
        return bool(abs(slope) > 4.0 * se and abs(slope) * (tt[-1] - tt[0]) >
                    10.0 * settle_tol)

    if trend(t, amp):
        return True
    la = np.log(amp)
    period = _modulation_period(la)
    if period is None:
        return False
    k = la.size // period
    if k < 8:
        return False
    whole = slice(0, k * period)            # each period's mean time and geometric mean
    tm = t[whole].reshape(k, period).mean(axis=1)
    return trend(tm, np.exp(la[whole].reshape(k, period).mean(axis=1)))


def _modulation_period(values) -> int | None:
    """The period (samples) at which ``values`` repeat, detrended: the first local peak of
    their autocorrelation above 0.5, at lag 2 to a quarter of their length; None without."""
    x = np.asarray(values, dtype=float)
    k = np.arange(x.size)
    x = x - np.polyval(np.polyfit(k, x, 1), k)
    var = float(np.dot(x, x))
    if not var > 0:
        return None
    spec = np.fft.rfft(x, n=2 * x.size)                 # the autocorrelation by one FFT
    acf = np.fft.irfft(spec * spec.conj())[1:x.size // 4 + 1] / var   # lags 1 .. m / 4
    peaks = np.flatnonzero((acf[1:-1] > 0.5) & (acf[1:-1] >= acf[:-2]) &
                           (acf[1:-1] >= acf[2:]))
    return int(peaks[0]) + 2 if peaks.size else None
