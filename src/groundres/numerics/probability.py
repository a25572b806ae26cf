"""Statistics for uncertainty studies: distributions, sampling, probabilities, Sobol' indices.

Generic (knows nothing of rotors): an uncertain input is a :class:`Distribution`
(normal, uniform, lognormal, truncated normal, Bernoulli), named in a ``dict``;
:func:`sample` draws points by scrambled Sobol' (QMC) or plain Monte Carlo,
mapping uniform numbers through each distribution's :meth:`~Distribution.ppf`;
:func:`probability` estimates the probability of an event from a boolean
indicator with a binomial confidence interval, :func:`probability_rqmc` from
independent scramblings with a t-interval, :func:`convergence` tabulates the
estimate against the sample count; :func:`sobol_indices` computes first-order
and total Sobol' indices with SALib (Saltelli sampling, Saltelli 2010 / Jansen
estimators, bootstrap intervals).

Every input is drawn from the unit hypercube and mapped through its ``ppf``
(inverse CDF), so any distribution, discrete Bernoulli included, works in each
method. Inputs are independent; correlated inputs are outside this module.

A distribution is parsed from a ``dict`` (a TOML table) by
:func:`distribution_from_dict`::

    {"dist": "normal", "mean": 1.0, "std": 0.1}
    {"dist": "uniform", "low": 0.8, "high": 1.2}
    {"dist": "lognormal", "median": 1.0, "log_std": 0.2}
    {"dist": "lognormal", "mean": 1.0, "std": 0.2}                     # its own mean and std
    {"dist": "truncnorm", "mean": 1.0, "std": 0.3, "low": 0.0}        # high omitted: +inf
    {"dist": "bernoulli", "p": 0.01}

``"truncated"``, ``"truncnormal"`` and ``"truncated_normal"`` are accepted for
``"truncnorm"`` (:data:`ALIASES`).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Callable, ClassVar

import numpy as np
from scipy import stats
from scipy.stats import qmc

from ..errors import ModelError
from ..status import Status
from ..validation import check_int, check_real

__all__ = [
    "Distribution", "Normal", "Uniform", "LogNormal", "TruncatedNormal", "Bernoulli",
    "DISTRIBUTIONS", "ALIASES", "distribution_from_dict",
    "Sample", "sample",
    "ProbabilityEstimate", "probability", "RQMCEstimate", "probability_rqmc",
    "Convergence", "convergence",
    "SobolIndices", "sobol_indices",
]

#: Uniform numbers are clipped to ``[_U_MIN, _U_MAX]`` before a ppf when sampling, so an
#: unbounded distribution never returns an infinity (a Sobol' point or an MC draw can be
#: exactly 0). The clip moves a point by at most 2**-53: no measurable bias.
_U_MIN = 2.0 ** -54
_U_MAX = 1.0 - 2.0 ** -53


# ---------------------------------------------------------------------------------------
# distributions
# ---------------------------------------------------------------------------------------

class Distribution:
    """An uncertain scalar input: the base of :class:`Normal`, :class:`Uniform`,
    :class:`LogNormal`, :class:`TruncatedNormal` and :class:`Bernoulli`.

    Each subclass is a frozen dataclass of its parameters (checked on
    construction, :class:`~groundres.errors.ModelError` naming the parameter) and
    has ``mean`` (the distribution's mean), ``bounds`` (its support ``(low, high)``,
    infinite ends for unbounded distributions), :meth:`ppf`, :meth:`cdf`,
    ``variance`` and :meth:`to_dict` (the inverse of :func:`distribution_from_dict`).
    """

    #: the ``"dist"`` name in a dict
    kind: ClassVar[str] = ""
    #: ``(dict key, field name, required)`` for each parameter
    _keys: ClassVar[tuple[tuple[str, str, bool], ...]] = ()

    def frozen(self):
        """The equivalent frozen :mod:`scipy.stats` distribution."""
        raise NotImplementedError

    def ppf(self, u):
        """Inverse CDF: map uniform(0, 1) numbers ``u`` to samples of this distribution.

        Parameters
        ----------
        u : float or array_like
            Numbers in ``[0, 1]``; ``ppf(0)`` and ``ppf(1)`` are the ends of
            :attr:`bounds` (infinite for an unbounded distribution).

        Returns
        -------
        float or ndarray
            Same shape as ``u``.
        """
        arr = np.asarray(u, dtype=float)
        bad = ~((arr >= 0.0) & (arr <= 1.0))
        if bad.any():
            raise ModelError(f"u must be in [0, 1], got {np.ravel(arr[bad])[0]:g}")
        out = self._ppf(arr)
        return float(out) if arr.ndim == 0 else out

    def _ppf(self, u: np.ndarray) -> np.ndarray:
        return self.frozen().ppf(u)

    def cdf(self, x):
        """Cumulative distribution function at ``x`` (float or ndarray as ``x``)."""
        out = self.frozen().cdf(np.asarray(x, dtype=float))
        return float(out) if np.ndim(out) == 0 else out

    @property
    def variance(self) -> float:
        """Variance of the distribution."""
        return float(self.frozen().var())

    def to_dict(self) -> dict:
        """``{"dist": kind, key: value, ...}``, readable by :func:`distribution_from_dict`.

        An infinite optional end (a one-sided truncated normal) is left out.
        """
        out = {"dist": self.kind}
        for key, name, required in self._keys:
            value = getattr(self, name)
            if required or math.isfinite(value):
                out[key] = value
        return out


def _set(obj, name: str, value) -> None:
    object.__setattr__(obj, name, value)


def _check_order(low: float, high: float, low_name: str = "low",
                 high_name: str = "high") -> None:
    if not high > low:
        raise ModelError(f"{high_name} must be > {low_name} (= {low:g}), got {high:g}")


@dataclass(frozen=True)
class Normal(Distribution):
    """Normal distribution ``N(mean, std**2)``; dict keys ``mean``, ``std`` (> 0)."""

    mean: float
    std: float
    kind: ClassVar[str] = "normal"
    _keys: ClassVar = (("mean", "mean", True), ("std", "std", True))

    def __post_init__(self):
        _set(self, "mean", check_real("mean", self.mean))
        _set(self, "std", check_real("std", self.std, 0.0, low_open=True))

    def frozen(self):
        return stats.norm(loc=self.mean, scale=self.std)

    @property
    def bounds(self) -> tuple[float, float]:
        """Support ``(-inf, inf)``."""
        return (-math.inf, math.inf)


@dataclass(frozen=True)
class Uniform(Distribution):
    """Uniform distribution on ``[low, high]``; dict keys ``low``, ``high`` (finite, low < high)."""

    low: float
    high: float
    kind: ClassVar[str] = "uniform"
    _keys: ClassVar = (("low", "low", True), ("high", "high", True))

    def __post_init__(self):
        _set(self, "low", check_real("low", self.low))
        _set(self, "high", check_real("high", self.high))
        _check_order(self.low, self.high)

    def frozen(self):
        return stats.uniform(loc=self.low, scale=self.high - self.low)

    @property
    def mean(self) -> float:
        """``(low + high) / 2``."""
        return 0.5 * (self.low + self.high)

    @property
    def bounds(self) -> tuple[float, float]:
        """Support ``(low, high)``."""
        return (self.low, self.high)


@dataclass(frozen=True)
class LogNormal(Distribution):
    """Lognormal distribution ``X = median * exp(log_std * Z)``, ``Z`` standard normal.

    Parametrised by the **median** (> 0, the geometric mean ``exp(mu)``) and the
    **log-standard deviation** ``log_std`` (> 0, the ``sigma`` of ``ln X``); dict
    keys ``median`` and ``log_std``. The mean is ``median * exp(log_std**2 / 2)``;
    :meth:`from_mean_cv` converts from a mean and a coefficient of variation.
    This is scipy's ``lognorm(s=log_std, scale=median)``.
    """

    median: float
    log_std: float
    kind: ClassVar[str] = "lognormal"
    _keys: ClassVar = (("median", "median", True), ("log_std", "log_std", True))

    def __post_init__(self):
        _set(self, "median", check_real("median", self.median, 0.0, low_open=True))
        _set(self, "log_std", check_real("log_std", self.log_std, 0.0, low_open=True))

    @classmethod
    def from_mean_cv(cls, mean: float, cv: float) -> "LogNormal":
        """The lognormal with this mean (> 0) and coefficient of variation ``std / mean`` (> 0).

        ``log_std = sqrt(ln(1 + cv**2))`` and ``median = mean / sqrt(1 + cv**2)``.
        """
        mean = check_real("mean", mean, 0.0, low_open=True)
        cv = check_real("cv", cv, 0.0, low_open=True)
        return cls(median=mean / math.sqrt(1.0 + cv * cv),
                   log_std=math.sqrt(math.log1p(cv * cv)))

    def frozen(self):
        return stats.lognorm(s=self.log_std, scale=self.median)

    @property
    def mean(self) -> float:
        """``median * exp(log_std**2 / 2)``."""
        return float(self.frozen().mean())

    @property
    def bounds(self) -> tuple[float, float]:
        """Support ``(0, inf)``."""
        return (0.0, math.inf)


@dataclass(frozen=True)
class TruncatedNormal(Distribution):
    """A normal ``N(mu, sigma**2)`` restricted to ``[low, high]`` and renormalised.

    ``mu`` and ``sigma`` (> 0) are the mean and standard deviation of the parent
    normal before truncation; their dict keys are ``mean`` and ``std`` (and the
    error messages name those keys). ``low`` and ``high`` may be infinite (in a
    dict: left out) for a one-sided truncation, e.g. a damping coefficient kept
    >= 0. :attr:`mean` is the mean *after* truncation. This is scipy's
    ``truncnorm((low - mu) / sigma, (high - mu) / sigma, loc=mu, scale=sigma)``.
    """

    mu: float
    sigma: float
    low: float = -math.inf
    high: float = math.inf
    kind: ClassVar[str] = "truncnorm"
    _keys: ClassVar = (("mean", "mu", True), ("std", "sigma", True),
                       ("low", "low", False), ("high", "high", False))

    def __post_init__(self):
        _set(self, "mu", check_real("mean", self.mu))
        _set(self, "sigma", check_real("std", self.sigma, 0.0, low_open=True))
        _set(self, "low", _check_end("low", self.low))
        _set(self, "high", _check_end("high", self.high))
        _check_order(self.low, self.high)

    def frozen(self):
        a = (self.low - self.mu) / self.sigma
        b = (self.high - self.mu) / self.sigma
        return stats.truncnorm(a, b, loc=self.mu, scale=self.sigma)

    @property
    def mean(self) -> float:
        """Mean after truncation (differs from ``mu`` unless the cut is symmetric)."""
        return float(self.frozen().mean())

    @property
    def bounds(self) -> tuple[float, float]:
        """Support ``(low, high)``."""
        return (self.low, self.high)


def _check_end(name: str, value) -> float:
    """A truncation end: a real number, +-inf allowed, NaN not."""
    if isinstance(value, (float, np.floating)) and math.isinf(value):
        return float(value)
    return check_real(name, value)


@dataclass(frozen=True)
class Bernoulli(Distribution):
    """Bernoulli distribution: 1 (the event, e.g. a lag damper failed) with probability ``p``.

    Dict key ``p`` in ``[0, 1]``. Samples are the floats 0.0 and 1.0:
    ``ppf(u) = 1`` for ``u > 1 - p``, else 0 (the generalised inverse of
    ``scipy.stats.bernoulli(p).cdf``; equal to its ``ppf`` on ``(0, 1)``).
    """

    p: float
    kind: ClassVar[str] = "bernoulli"
    _keys: ClassVar = (("p", "p", True),)

    def __post_init__(self):
        _set(self, "p", check_real("p", self.p, 0.0, 1.0))

    def frozen(self):
        return stats.bernoulli(self.p)

    def _ppf(self, u: np.ndarray) -> np.ndarray:
        # the generalised inverse min{k : cdf(k) >= u}, cdf(0) = 1 - p; scipy's ppf agrees
        # on (0, 1) but returns -1 at u = 0 and 1 at u = 1 whatever p (its end conventions)
        return np.where(u > 1.0 - self.p, 1.0, 0.0)

    @property
    def mean(self) -> float:
        """``p``."""
        return self.p

    @property
    def bounds(self) -> tuple[float, float]:
        """Support ``(0, 1)``."""
        return (0.0, 1.0)


#: ``"dist"`` name -> class, for :func:`distribution_from_dict`
DISTRIBUTIONS: dict[str, type[Distribution]] = {
    cls.kind: cls for cls in (Normal, Uniform, LogNormal, TruncatedNormal, Bernoulli)}
#: other spellings of a ``"dist"`` name -> the name in :data:`DISTRIBUTIONS`
ALIASES: dict[str, str] = {"truncated": "truncnorm", "truncnormal": "truncnorm",
                           "truncated_normal": "truncnorm"}


def _lognormal_keys(d: Mapping, where: str) -> Mapping:
    """A lognormal given by its own ``mean`` and ``std`` as ``median``, ``log_std``.

    ``mean``/``std`` are the moments of X itself (not of ln X), converted by
    :meth:`LogNormal.from_mean_cv`; a mix of the two parametrisations is refused
    (``mean`` with ``log_std`` reads as the mean of X or of ln X).
    """
    given = [k for k in ("median", "log_std", "mean", "std") if k in d]
    if not {"mean", "std"} & set(given):
        return d
    if {"median", "log_std"} & set(given):
        shown = ", ".join(f"{k} = {d[k]!r}" for k in given)
        raise ModelError(f"{where}: lognormal takes median and log_std, or mean and std (of "
                         f"the variable itself), not a mix; got {shown}")
    for key in ("mean", "std"):
        if key not in d:
            raise ModelError(f"{where}: dist 'lognormal' with {given[0]!r} needs key {key!r} "
                             f"(or give median and log_std)")
    try:
        mean = check_real("mean", d["mean"], 0.0, low_open=True)
        std = check_real("std", d["std"], 0.0, low_open=True)
    except ModelError as exc:
        raise ModelError(f"{where}: {exc}") from None
    dist = LogNormal.from_mean_cv(mean, std / mean)
    return {k: v for k, v in d.items() if k not in ("mean", "std")} | {
        "median": dist.median, "log_std": dist.log_std}


def distribution_from_dict(d, where: str = "distribution") -> Distribution:
    """Parse ``{"dist": kind, key: value, ...}`` into a :class:`Distribution`.

    Parameters
    ----------
    d : Mapping
        ``dist`` is one of ``normal`` (``mean``, ``std``), ``uniform`` (``low``,
        ``high``), ``lognormal`` (``median``, ``log_std``; or ``mean``, ``std`` of
        the variable itself), ``truncnorm`` (``mean``, ``std``, optional ``low``,
        ``high``; also spelt as in :data:`ALIASES`), ``bernoulli`` (``p``).
    where : str
        Where ``d`` came from, put in front of every error message, e.g.
        ``"model.toml [uncertain.lag_damper]"``.

    Returns
    -------
    Distribution

    Raises
    ------
    ModelError
        ``d`` is not a mapping, ``dist`` is missing or unknown, a key is missing or
        unknown, or a value is out of range; the message names ``where`` and the
        key, e.g. ``"model.toml [uncertain.lag_damper]: std must be in (0, inf), got -1"``.
    """
    kinds = ", ".join(repr(k) for k in DISTRIBUTIONS)
    if not isinstance(d, Mapping):
        raise ModelError(f"{where}: must be a table with a 'dist' key (one of {kinds}), "
                         f"got {d!r}")
    if "dist" not in d:
        raise ModelError(f"{where}: missing key 'dist' (one of {kinds})")
    kind = ALIASES.get(d["dist"], d["dist"]) if isinstance(d["dist"], str) else d["dist"]
    cls = DISTRIBUTIONS.get(kind) if isinstance(kind, str) else None
    if cls is None:
        aliases = ", ".join(repr(k) for k in ALIASES)
        raise ModelError(f"{where}: dist must be one of {kinds} (or {aliases} for "
                         f"'truncnorm'), got {d['dist']!r}")
    if cls is LogNormal:
        d = _lognormal_keys(d, where)
    allowed = {key: name for key, name, _ in cls._keys}
    for key in d:
        if key != "dist" and key not in allowed:
            names = ", ".join(repr(k) for k in allowed)
            names += "; or 'mean', 'std'" if cls is LogNormal else ""
            raise ModelError(f"{where}: unknown key {key!r} for dist {kind!r} "
                             f"(allowed: {names})")
    for key, _, required in cls._keys:
        if required and key not in d:
            raise ModelError(f"{where}: dist {kind!r} needs key {key!r}")
    try:
        return cls(**{allowed[key]: value for key, value in d.items() if key != "dist"})
    except ModelError as exc:
        raise ModelError(f"{where}: {exc}") from None


def _check_distributions(distributions, name: str = "distributions"
                         ) -> dict[str, Distribution]:
    """A non-empty ``{str: Distribution}``; dict values are parsed."""
    if not isinstance(distributions, Mapping) or len(distributions) == 0:
        raise ModelError(f"{name} must be a non-empty mapping of names to distributions, "
                         f"got {distributions!r}")
    out = {}
    for key, dist in distributions.items():
        if not isinstance(key, str) or not key:
            raise ModelError(f"{name}: every name must be a non-empty string, got {key!r}")
        if isinstance(dist, Mapping):
            dist = distribution_from_dict(dist, where=f"{name}[{key!r}]")
        elif not isinstance(dist, Distribution):
            raise ModelError(f"{name}[{key!r}] must be a Distribution or a dict, got {dist!r}")
        out[key] = dist
    return out


# ---------------------------------------------------------------------------------------
# sampling
# ---------------------------------------------------------------------------------------

def _readonly(a) -> np.ndarray:
    a = np.array(a)
    a.setflags(write=False)
    return a


def _is_power_of_two(n: int) -> bool:
    return n > 0 and n & (n - 1) == 0


def _warn_power_of_two(name: str, n: int) -> None:
    lo = 1 << (n.bit_length() - 1)
    warnings.warn(f"{name} = {n} is not a power of two: scrambled Sobol' points keep their "
                  f"balance (and their small error) only for 2**m points; use {lo} or "
                  f"{2 * lo}", UserWarning, stacklevel=3)


def _sobol_engine(d: int, rng: np.random.Generator) -> qmc.Sobol:
    try:
        return qmc.Sobol(d, scramble=True, rng=rng)
    except TypeError:  # scipy < 1.15 names it seed
        return qmc.Sobol(d, scramble=True, seed=rng)


def _unit_points(d: int, n: int, method: str, seed) -> np.ndarray:
    """``(n, d)`` uniform numbers in the open unit cube, by scrambled Sobol' or MC."""
    rng = np.random.default_rng(seed)
    if method == "qmc":
        with warnings.catch_warnings():  # scipy's own power-of-two warning: ours is given
            warnings.simplefilter("ignore", UserWarning)
            u = _sobol_engine(d, rng).random(n)
    else:
        u = rng.random((n, d))
    return np.clip(u, _U_MIN, _U_MAX)


def _check_method(method) -> str:
    if method not in ("qmc", "mc"):
        raise ModelError(f"method must be 'qmc' or 'mc', got {method!r}")
    return method


@dataclass(frozen=True, eq=False)
class Sample(Mapping):
    """Points drawn by :func:`sample`: a read-only mapping ``name -> ndarray (n,)``.

    Pass it straight to a vectorised model ``f(sample)``. ``len(sample)`` is the
    number of inputs; :attr:`n` the number of points.

    Attributes
    ----------
    distributions : dict[str, Distribution]
        The inputs, in column order.
    n : int
        Number of points.
    method : str
        ``"qmc"`` (scrambled Sobol') or ``"mc"``.
    seed
        The seed given (``None``: fresh entropy, not reproducible).
    unit : ndarray, shape (n, d)
        The uniform numbers, column ``j`` for the ``j``-th input.
    arrays : dict[str, ndarray]
        ``distributions[name].ppf(unit[:, j])``.
    """

    distributions: dict
    n: int
    method: str
    seed: object
    unit: np.ndarray
    arrays: dict = field(repr=False)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.distributions)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.arrays[name]

    def __iter__(self):
        return iter(self.arrays)

    def __len__(self) -> int:
        return len(self.arrays)

    # arrays do not compare to one bool: a sample is equal only to itself
    __eq__ = object.__eq__
    __hash__ = object.__hash__

    def as_dict(self) -> dict[str, np.ndarray]:
        """A plain ``dict`` of the arrays."""
        return dict(self.arrays)


def sample(distributions: Mapping, n: int, method: str = "qmc", seed=None) -> Sample:
    """Draw ``n`` points of independent inputs by scrambled Sobol' (QMC) or Monte Carlo.

    Parameters
    ----------
    distributions : Mapping[str, Distribution or dict]
        The inputs; a dict value is parsed by :func:`distribution_from_dict`. The
        insertion order is the column order: the same seed and the same order give
        the same points.
    n : int
        Number of points (>= 1). For ``"qmc"`` a power of two is preferred: the
        scrambled Sobol' points are balanced (each of the ``n`` elementary
        intervals of every coordinate holds exactly one point) only for
        ``n = 2**m``; another ``n`` is used as asked, with a ``UserWarning``.
    method : {"qmc", "mc"}
        ``"qmc"``: :class:`scipy.stats.qmc.Sobol` with LMS + digital-shift
        scrambling; ``"mc"``: independent uniforms from a
        :class:`numpy.random.Generator`.
    seed : int, numpy.random.SeedSequence, numpy.random.Generator or None
        Passed to :func:`numpy.random.default_rng` (which also drives the
        scrambling); ``None`` draws fresh entropy.

    Returns
    -------
    Sample
        ``name -> ndarray (n,)``, each the uniforms mapped through the input's ``ppf``.
    """
    dists = _check_distributions(distributions)
    n = check_int("n", n, 1)
    method = _check_method(method)
    if method == "qmc" and not _is_power_of_two(n):
        _warn_power_of_two("n", n)
    u = _readonly(_unit_points(len(dists), n, method, seed))
    arrays = {name: _readonly(dist.ppf(u[:, j])) for j, (name, dist) in enumerate(dists.items())}
    return Sample(distributions=dists, n=n, method=method, seed=seed, unit=u, arrays=arrays)


# ---------------------------------------------------------------------------------------
# probability estimation
# ---------------------------------------------------------------------------------------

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
    dists = _check_distributions(distributions)
    n = check_int("n", n, 1)
    repeats = check_int("repeats", repeats, 2)
    confidence = _check_confidence(confidence)
    if not _is_power_of_two(n):
        _warn_power_of_two("n", n)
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
                        repeat_estimates=_readonly(est), n=n, repeats=repeats,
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
        pick = (lambda a: None if a is None else _readonly(a[:, j]))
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
    return Convergence(sizes=_readonly(np.array(sz, dtype=np.int64)), estimates=_readonly(est),
                       low=_readonly(low), high=_readonly(high), confidence=confidence,
                       interval=interval, counts=_readonly(counts.astype(np.int64)))


# ---------------------------------------------------------------------------------------
# global sensitivity (Sobol' indices by SALib)
# ---------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class SobolIndices:
    """First-order and total Sobol' indices of a scalar output.

    Attributes
    ----------
    names : tuple[str, ...]
    S1, ST : ndarray, shape (d,)
        First-order (share of the output variance due to the input alone) and
        total (share involving the input, interactions included) indices.
        Estimates: they may fall slightly below 0 or, for S1, above ST.
    S1_conf, ST_conf : ndarray, shape (d,)
        Half-widths of the bootstrap intervals at level ``confidence`` (SALib:
        ``z * std`` of ``num_resamples`` bootstrap resamples).
    S2, S2_conf : ndarray (d, d) or None
        Second-order indices (upper triangle) when asked for.
    n : int
        Base sample count ``N``; the function was evaluated ``n_evaluations``
        = ``N (d + 2)`` times (``N (2 d + 2)`` with second order).
    variance : float
        Variance of the output over all evaluations.
    distributions : dict[str, Distribution]
    confidence : float
    seed
    status : Status
        ``SUCCESS``; ``FAILED`` when some outputs were not finite;
        ``NOT_APPLICABLE`` when the output was constant (indices 0/0). The indices
        are NaN unless ``success``.
    """

    names: tuple
    S1: np.ndarray
    S1_conf: np.ndarray
    ST: np.ndarray
    ST_conf: np.ndarray
    S2: np.ndarray | None
    S2_conf: np.ndarray | None
    n: int
    n_evaluations: int
    variance: float
    distributions: dict
    confidence: float
    seed: object
    status: Status = Status.SUCCESS
    message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    def __getitem__(self, name: str) -> dict:
        """``{"S1", "S1_conf", "ST", "ST_conf"}`` of one input."""
        j = self.names.index(name)
        return {"S1": float(self.S1[j]), "S1_conf": float(self.S1_conf[j]),
                "ST": float(self.ST[j]), "ST_conf": float(self.ST_conf[j])}

    def rows(self) -> list[dict]:
        """One dict per input (``name``, ``S1``, ``S1_conf``, ``ST``, ``ST_conf``)."""
        return [{"name": name, **self[name]} for name in self.names]

    def to_dict(self) -> dict:
        out = {"names": list(self.names), "S1": self.S1.tolist(),
               "S1_conf": self.S1_conf.tolist(), "ST": self.ST.tolist(),
               "ST_conf": self.ST_conf.tolist(), "n": self.n,
               "n_evaluations": self.n_evaluations, "variance": self.variance,
               "distributions": {k: v.to_dict() for k, v in self.distributions.items()},
               "confidence": self.confidence, "status": self.status.code,
               "message": self.message}
        if self.S2 is not None:
            out["S2"] = self.S2.tolist()
            out["S2_conf"] = self.S2_conf.tolist()
        return out


def sobol_indices(function: Callable[[Mapping], np.ndarray], distributions: Mapping, n: int,
                  seed=None, calc_second_order: bool = False, confidence: float = 0.95,
                  num_resamples: int = 100) -> SobolIndices:
    """Sobol' first-order and total indices of ``function`` by SALib (Saltelli sampling).

    The SALib problem has unit bounds ``[0, 1]`` for every input; its Saltelli
    points (:func:`SALib.sample.sobol.sample`, scrambled Sobol') are mapped through
    each input's ``ppf``, so any :class:`Distribution` works, Bernoulli included.
    The indices come from :func:`SALib.analyze.sobol.analyze` (Saltelli 2010 for
    S1, Jansen for ST), with bootstrap intervals.

    Parameters
    ----------
    function : callable
        ``function(inputs) -> ndarray (N_eval,)``, vectorised: ``inputs`` maps each
        name to an ndarray of its ``N_eval`` values.
    distributions : Mapping[str, Distribution or dict]
        Independent inputs.
    n : int
        Base sample count ``N`` (>= 2), a power of two preferred (a
        ``UserWarning`` otherwise); ``N (d + 2)`` evaluations, ``N (2 d + 2)`` with
        second order.
    seed : int, SeedSequence or None
        Drives the scrambling and the bootstrap; reproducible by seed.
    calc_second_order : bool
        Also the second-order indices ``S2``.
    confidence : float
        Level of the bootstrap intervals, in (0, 1).
    num_resamples : int
        Bootstrap resamples (>= 10).

    Returns
    -------
    SobolIndices
    """
    from SALib.analyze import sobol as salib_analyze  # heavy (pandas): only when used
    from SALib.sample import sobol as salib_sample

    dists = _check_distributions(distributions)
    n = check_int("n", n, 2)
    confidence = _check_confidence(confidence)
    num_resamples = check_int("num_resamples", num_resamples, 10)
    if not _is_power_of_two(n):
        _warn_power_of_two("n", n)
    names = tuple(dists)
    d = len(names)
    problem = {"num_vars": d, "names": list(names), "bounds": [[0.0, 1.0]] * d}
    # SALib's analyze treats seed 0 as "no seed": use positive ints
    s_sample, s_boot = (int(c.generate_state(1)[0]) + 1
                        for c in np.random.SeedSequence(seed).spawn(2))
    with warnings.catch_warnings():  # scipy's power-of-two warning: ours is given
        warnings.simplefilter("ignore", UserWarning)
        u = salib_sample.sample(problem, n, calc_second_order=bool(calc_second_order),
                                seed=s_sample)
    u = np.clip(u, _U_MIN, _U_MAX)
    inputs = {name: dist.ppf(u[:, j]) for j, (name, dist) in enumerate(dists.items())}
    y = np.asarray(function(inputs), dtype=float)
    n_eval = u.shape[0]
    if y.size != n_eval or (y.ndim > 1 and max(y.shape) != y.size):
        raise ModelError(f"function must return one value per point, shape ({n_eval},), "
                         f"got shape {y.shape}")
    y = y.reshape(n_eval)
    common = dict(names=names, n=n, n_evaluations=n_eval, distributions=dists,
                  confidence=confidence, seed=seed)
    nan = _readonly(np.full(d, np.nan))
    nan2 = _readonly(np.full((d, d), np.nan)) if calc_second_order else None
    finite = np.isfinite(y)
    if not finite.all():
        return SobolIndices(S1=nan, S1_conf=nan, ST=nan, ST_conf=nan, S2=nan2, S2_conf=nan2,
                            variance=math.nan, status=Status.FAILED,
                            message=f"{n_eval - int(finite.sum())} of {n_eval} outputs are "
                                    f"not finite: the indices are undefined", **common)
    variance = float(np.var(y))
    if not variance > 0.0:
        return SobolIndices(S1=nan, S1_conf=nan, ST=nan, ST_conf=nan, S2=nan2, S2_conf=nan2,
                            variance=variance, status=Status.NOT_APPLICABLE,
                            message="the output is constant over the samples: the indices "
                                    "are undefined (0/0)", **common)
    res = salib_analyze.analyze(problem, y, calc_second_order=bool(calc_second_order),
                                num_resamples=num_resamples, conf_level=confidence,
                                print_to_console=False, seed=s_boot)
    return SobolIndices(
        S1=_readonly(res["S1"]), S1_conf=_readonly(res["S1_conf"]),
        ST=_readonly(res["ST"]), ST_conf=_readonly(res["ST_conf"]),
        S2=_readonly(res["S2"]) if calc_second_order else None,
        S2_conf=_readonly(res["S2_conf"]) if calc_second_order else None,
        variance=variance, status=Status.SUCCESS, message=Status.SUCCESS.message, **common)
