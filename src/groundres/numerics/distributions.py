"""What an uncertain input is: the distributions and their parsing from a dict.

Generic (knows nothing of rotors): an uncertain scalar input is a
:class:`Distribution` (normal, uniform, lognormal, truncated normal, Bernoulli),
with a :meth:`~Distribution.ppf` through which the samplers
(:mod:`groundres.numerics.sampling`, :mod:`groundres.numerics.sobol`) map uniform
numbers, so any distribution, discrete Bernoulli included, works in each method.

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
from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from scipy import stats

from ..errors import ModelError
from ..validation import check_real

__all__ = [
    "Distribution", "Normal", "Uniform", "LogNormal", "TruncatedNormal", "Bernoulli",
    "DISTRIBUTIONS", "ALIASES", "distribution_from_dict", "check_distributions",
]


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


def check_distributions(distributions, name: str = "distributions"
                         ) -> dict[str, Distribution]:
    """A non-empty ``{str: Distribution}``; dict values are parsed (the samplers' check)."""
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
