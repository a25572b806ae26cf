"""How likely an event is, and within what interval: probabilities from sample points.

Generic (knows nothing of rotors): :func:`probability` estimates the probability
of an event from a boolean indicator with a binomial confidence interval
(Wilson or Clopper-Pearson), :func:`probability_rqmc` from independent
scramblings with a t-interval, :func:`convergence` tabulates the estimate
against the sample count.

The inputs and their points come from :mod:`groundres.numerics.distributions`
and :mod:`groundres.numerics.sampling`, the Sobol' indices from
:mod:`groundres.numerics.sobol`; their names are re-exported here (this module
held them all before).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy import stats

from ..errors import ModelError
from ..validation import check_int, check_real
from .distributions import ALIASES, DISTRIBUTIONS, check_distributions
from .sampling import is_power_of_two, readonly, sample, warn_power_of_two

__all__ = ["DISTRIBUTIONS", "ALIASES", "ProbabilityEstimate", "probability",
           "RQMCEstimate", "probability_rqmc", "Convergence", "convergence"]

_INTERVALS = ("wilson", "clopper-pearson")


def _check_confidence(confidence) -> float:
    return check_real("confidence", confidence, 0.0, 1.0, low_open=True, high_open=True)


def _check_interval(interval) -> str:
    if interval not in _INTERVALS:
        raise ModelError(f"interval must be one of {', '.join(map(repr, _INTERVALS))}, "
                         f"got {interval!r}")
    return interval


def _check_indicator(indicator, name: str = "indicator", n: int | None = None) -> np.ndarray:
    """A 1-D bool array (booleans, or numbers that are all 0 or 1)."""
    arr = np.asarray(indicator)
    if arr.ndim != 1 or arr.size == 0:
        raise ModelError(f"{name} must be a non-empty 1-D array of booleans, "
                         f"got shape {arr.shape}")
    if n is not None and arr.size != n:
        raise ModelError(f"{name} must have one value per point ({n}), got {arr.size}")
    if arr.dtype == bool:
        return arr
    if arr.dtype.kind in "iuf":
        bad = (arr != 0) & (arr != 1)
        if not bad.any():
            return arr == 1
        raise ModelError(f"{name} must hold booleans (or 0/1), got {arr[bad][0]!r}")
    raise ModelError(f"{name} must hold booleans (or 0/1), got dtype {arr.dtype}")


def _binomial_interval(k: int, n: int, confidence: float, interval: str
                       ) -> tuple[float, float]:
    alpha = 1.0 - confidence
    if interval == "wilson":
        z = float(stats.norm.isf(alpha / 2.0))
        z2 = z * z
        centre = (k + z2 / 2.0) / (n + z2)
        half = z / (n + z2) * math.sqrt(k * (n - k) / n + z2 / 4.0)
        low, high = centre - half, centre + half
        # exact ends where the formula has them (k = 0, k = n), up to rounding
        low = 0.0 if k == 0 else low
        high = 1.0 if k == n else high
    else:  # Clopper-Pearson: the exact (inverted two one-sided binomial tests) interval
        low = 0.0 if k == 0 else float(stats.beta.ppf(alpha / 2.0, k, n - k + 1))
        high = 1.0 if k == n else float(stats.beta.isf(alpha / 2.0, k + 1, n - k))
    return max(0.0, low), min(1.0, high)


@dataclass(frozen=True)
class ProbabilityEstimate:
    """Estimate of a probability from ``hits`` events in ``n`` points, with an interval.

    Attributes
    ----------
    estimate : float
        ``hits / n``.
    low, high : float
        The binomial confidence interval at level ``confidence``.
    hits, n : int
    confidence : float
    interval : str
        ``"wilson"`` or ``"clopper-pearson"``.
    """

    estimate: float
    low: float
    high: float
    hits: int
    n: int
    confidence: float
    interval: str

    @property
    def std_error(self) -> float:
        """Binomial standard error ``sqrt(p (1 - p) / n)`` at the estimate."""
        return math.sqrt(self.estimate * (1.0 - self.estimate) / self.n)

    @property
    def half_width(self) -> float:
        """``(high - low) / 2``."""
        return 0.5 * (self.high - self.low)

    def contains(self, p: float) -> bool:
        """Whether ``low <= p <= high``."""
        return self.low <= p <= self.high

    def to_dict(self) -> dict:
        return {"estimate": self.estimate, "low": self.low, "high": self.high,
                "hits": self.hits, "n": self.n, "confidence": self.confidence,
                "interval": self.interval}


def probability(indicator, confidence: float = 0.95, interval: str = "wilson"
                ) -> ProbabilityEstimate:
    """Probability of an event from its indicator over sample points, with a binomial interval.

    Parameters
    ----------
    indicator : array_like of bool, shape (n,)
        ``True`` where the event happened (e.g. the machine is unstable at that
        point); numbers that are all 0 or 1 are accepted. NaN is rejected: decide
        what a failed evaluation counts as before calling.
    confidence : float
        Level of the interval, in (0, 1).
    interval : {"wilson", "clopper-pearson"}
        Wilson's score interval (coverage close to nominal on average, good at
        small ``n`` and near 0 or 1) or Clopper-Pearson's exact interval
        (coverage >= ``confidence`` for every ``p``; wider).

    Returns
    -------
    ProbabilityEstimate

    Notes
    -----
    The binomial interval assumes independent points (Monte Carlo). For
    scrambled Sobol' (QMC) points it is approximate: usually conservative, since
    the QMC error of a probability is typically far below the binomial one, but
    not guaranteed (the variance of a scrambled-net estimate is bounded only by a
    dimension-dependent constant times the MC variance). For an interval that
    measures the QMC error itself use :func:`probability_rqmc`.
    """
    ind = _check_indicator(indicator)
    confidence = _check_confidence(confidence)
    interval = _check_interval(interval)
    n, k = int(ind.size), int(np.count_nonzero(ind))
    low, high = _binomial_interval(k, n, confidence, interval)
    return ProbabilityEstimate(estimate=k / n, low=low, high=high, hits=k, n=n,
                               confidence=confidence, interval=interval)


@dataclass(frozen=True, eq=False)
class RQMCEstimate:
    """Randomised-QMC estimate of a probability: the mean over independent scramblings.

    Attributes
    ----------
    estimate : float
        Mean of :attr:`repeat_estimates`.
    low, high : float
        Student-t interval ``estimate -+ t * s / sqrt(repeats)`` at ``confidence``,
        clipped to [0, 1]. It has zero width when every repeat gives the same value
        (e.g. no repeat saw the event): then see :attr:`pooled`.
    repeat_estimates : ndarray, shape (repeats,)
        The estimate of each independently scrambled set of ``n`` Sobol' points.
    n, repeats : int
    confidence : float
    seed
        The seed given.
    pooled : ProbabilityEstimate
        Wilson interval of all ``n * repeats`` points taken together (treating
        them as independent: conservative in practice, a fallback for rare events).
    """

    estimate: float
    low: float
    high: float
    repeat_estimates: np.ndarray
    n: int
    repeats: int
    confidence: float
    seed: object
    pooled: ProbabilityEstimate

    @property
    def std_error(self) -> float:
        """Standard error of the mean over repeats, ``s / sqrt(repeats)``."""
        return float(np.std(self.repeat_estimates, ddof=1) / math.sqrt(self.repeats))

    @property
    def half_width(self) -> float:
        return 0.5 * (self.high - self.low)

    def contains(self, p: float) -> bool:
        return self.low <= p <= self.high

    def to_dict(self) -> dict:
        return {"estimate": self.estimate, "low": self.low, "high": self.high,
                "repeat_estimates": self.repeat_estimates.tolist(), "n": self.n,
                "repeats": self.repeats, "confidence": self.confidence,
                "pooled": self.pooled.to_dict()}


def probability_rqmc(indicator_fn: Callable[[Mapping], np.ndarray], distributions: Mapping,
                     n: int, repeats: int = 16, seed=None, confidence: float = 0.95
                     ) -> RQMCEstimate:
    """Probability of an event by randomised QMC: ``repeats`` independent scramblings.

    Each repeat draws ``n`` scrambled Sobol' points (:func:`sample` with an
    independent child of ``numpy.random.SeedSequence(seed)``), evaluates
    ``indicator_fn`` on them and takes the fraction of events. The repeats are
    independent and each is unbiased, so the t-interval over them is a valid
    interval for the QMC error, unlike the binomial one.

    Parameters
    ----------
    indicator_fn : callable
        ``indicator_fn(sample) -> bool array (n,)``; ``sample`` maps each name to
        an ndarray ``(n,)`` (a :class:`Sample`).
    distributions : Mapping[str, Distribution or dict]
    n : int
        Points per repeat, a power of two preferred (see :func:`sample`).
    repeats : int
        Number of independent scramblings, >= 2 (10 to 30 is usual).
    seed : int, SeedSequence or None
        Reproducible by seed.
    confidence : float
        Level of the t-interval, in (0, 1).

    Returns
    -------
    RQMCEstimate
    """
    dists = check_distributions(distributions)
    n = check_int("n", n, 1)
    repeats = check_int("repeats", repeats, 2)
    confidence = _check_confidence(confidence)
    if not is_power_of_two(n):
        warn_power_of_two("n", n)
    children = np.random.SeedSequence(seed).spawn(repeats)
    hits = np.empty(repeats, dtype=np.int64)
    with warnings.catch_warnings():  # warned above, once
        warnings.simplefilter("ignore", UserWarning)
        for r, child in enumerate(children):
            pts = sample(dists, n, "qmc", seed=child)
            ind = _check_indicator(indicator_fn(pts), name="indicator_fn(sample)", n=n)
            hits[r] = np.count_nonzero(ind)
    est = hits / n
    mean = float(est.mean())
    t = float(stats.t.isf((1.0 - confidence) / 2.0, repeats - 1))
    half = t * float(np.std(est, ddof=1)) / math.sqrt(repeats)
    total, k = n * repeats, int(hits.sum())
    plo, phi = _binomial_interval(k, total, confidence, "wilson")
    pooled = ProbabilityEstimate(estimate=k / total, low=plo, high=phi, hits=k, n=total,
                                 confidence=confidence, interval="wilson")
    return RQMCEstimate(estimate=mean, low=max(0.0, mean - half), high=min(1.0, mean + half),
                        repeat_estimates=readonly(est), n=n, repeats=repeats,
                        confidence=confidence, seed=seed, pooled=pooled)


@dataclass(frozen=True, eq=False)
class Convergence:
    """Estimate and interval of a probability at increasing sample counts (the first points).

    Attributes
    ----------
    sizes : ndarray of int, shape (m,)
        Sample counts; row ``i`` uses the first ``sizes[i]`` points drawn.
    estimates, low, high : ndarray, shape (m,) or (m, k)
        As :func:`probability` on the valid points among the first ``sizes[i]``,
        one column per event of a 2-D indicator (NaN where no point is valid).
    confidence : float
    interval : str
    counts : ndarray of int, shape as ``estimates``
        Valid points among the first ``sizes[i]`` (the ``n`` of each estimate).
    """

    sizes: np.ndarray
    estimates: np.ndarray
    low: np.ndarray
    high: np.ndarray
    confidence: float
    interval: str
    counts: np.ndarray | None = None

    @property
    def half_width(self) -> np.ndarray:
        """``(high - low) / 2``, shape as ``estimates``."""
        return 0.5 * (self.high - self.low)

    def column(self, j: int) -> "Convergence":
        """The table of event ``j`` of a 2-D indicator (a 1-D one: itself)."""
        if self.estimates.ndim == 1:
            return self
        pick = (lambda a: None if a is None else readonly(a[:, j]))
        return Convergence(sizes=self.sizes, estimates=pick(self.estimates),
                           low=pick(self.low), high=pick(self.high),
                           confidence=self.confidence, interval=self.interval,
                           counts=pick(self.counts))

    def rows(self) -> list[dict]:
        """One dict per size (``n``, ``estimate``, ``low``, ``high``), for a table
        (of a 1-D indicator: see :meth:`column`)."""
        return [{"n": int(m), "estimate": float(e), "low": float(lo), "high": float(hi)}
                for m, e, lo, hi in zip(self.sizes, self.estimates, self.low, self.high)]

    def to_dict(self) -> dict:
        return {"sizes": self.sizes.tolist(), "estimates": self.estimates.tolist(),
                "low": self.low.tolist(), "high": self.high.tolist(),
                "confidence": self.confidence, "interval": self.interval}


def _default_sizes(n: int) -> list[int]:
    """Powers of two from 16 (from 1 when ``n < 16``) up to ``n``, and ``n`` itself."""
    start = 16 if n >= 16 else 1
    sz = [1 << k for k in range(start.bit_length() - 1, n.bit_length()) if 1 << k <= n]
    return sz if sz[-1] == n else sz + [n]


def convergence(indicator, sizes=None, confidence: float = 0.95, interval: str = "wilson",
                valid=None) -> Convergence:
    """Estimate and interval on the first ``m`` points, for each ``m`` in ``sizes``.

    Parameters
    ----------
    indicator : array_like of bool, shape (n,) or (n, k)
        In sampling order (for QMC points, the Sobol' order: its first ``2**k``
        points are balanced, so powers of two are the natural sizes); a 2-D
        indicator holds ``k`` events over the same points (e.g. one per speed).
    sizes : sequence of int, optional
        Strictly increasing counts in ``[1, n]``; default the powers of two from 16
        (or from 1 when ``n < 16``) up to ``n``, and ``n`` itself.
    confidence, interval
        As :func:`probability`.
    valid : array_like of bool, shape as ``indicator``, optional
        Points to count (e.g. the evaluations that succeeded); a size ``m`` is
        still the first ``m`` points drawn, its estimate over the valid ones.

    Returns
    -------
    Convergence
    """
    arr = np.asarray(indicator)
    if arr.ndim not in (1, 2) or arr.size == 0:
        raise ModelError(f"indicator must be a non-empty 1-D or 2-D array of booleans, "
                         f"got shape {arr.shape}")
    ind = _check_indicator(arr.reshape(-1)).reshape(arr.shape)
    ok = np.ones(ind.shape, bool) if valid is None else \
        _check_indicator(np.asarray(valid).reshape(-1), "valid", ind.size).reshape(ind.shape)
    confidence = _check_confidence(confidence)
    interval = _check_interval(interval)
    n = int(ind.shape[0])
    if sizes is None:
        sz = _default_sizes(n)
    else:
        sz = [check_int("sizes[]", m, 1, n) for m in np.atleast_1d(sizes).tolist()]
        if not sz or any(b <= a for a, b in zip(sz, sz[1:])):
            raise ModelError(f"sizes must be a non-empty, strictly increasing sequence, "
                             f"got {sz}")
    hits = np.cumsum(ind & ok, axis=0)[np.array(sz) - 1]
    counts = np.cumsum(ok, axis=0)[np.array(sz) - 1]
    est, low, high = (np.full(hits.shape, np.nan) for _ in range(3))
    for idx in zip(*np.nonzero(counts)):
        k, m = int(hits[idx]), int(counts[idx])
        est[idx] = k / m
        low[idx], high[idx] = _binomial_interval(k, m, confidence, interval)
    return Convergence(sizes=readonly(np.array(sz, dtype=np.int64)), estimates=readonly(est),
                       low=readonly(low), high=readonly(high), confidence=confidence,
                       interval=interval, counts=readonly(counts.astype(np.int64)))

