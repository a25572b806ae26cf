"""How points of independent uncertain inputs are drawn: scrambled Sobol' (QMC) or Monte Carlo.

Generic (knows nothing of rotors): :func:`sample` draws uniform numbers in the
open unit cube and maps each column through its input's
:meth:`~groundres.numerics.distributions.Distribution.ppf` (inverse CDF).
Inputs are independent; correlated inputs are outside this module.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy.stats import qmc

from ..errors import ModelError
from ..validation import check_int
from .distributions import check_distributions

__all__ = ["Sample", "sample", "open_unit", "U_MIN", "U_MAX"]

#: Uniform numbers are clipped to ``[U_MIN, U_MAX]`` before a ppf when sampling, so an
#: unbounded distribution never returns an infinity (a Sobol' point or an MC draw can be
#: exactly 0). The clip moves a point by at most 2**-53: no measurable bias.
U_MIN = 2.0 ** -54
U_MAX = 1.0 - 2.0 ** -53


def open_unit(u) -> np.ndarray:
    """``u`` clipped to ``[U_MIN, U_MAX]``: uniform numbers every ppf maps to a finite value."""
    return np.clip(u, U_MIN, U_MAX)


def readonly(a) -> np.ndarray:
    """A read-only copy of ``a`` (the arrays of a frozen result)."""
    a = np.array(a)
    a.setflags(write=False)
    return a


def is_power_of_two(n: int) -> bool:
    return n > 0 and n & (n - 1) == 0


def warn_power_of_two(name: str, n: int) -> None:
    """The ``UserWarning`` that ``n`` scrambled Sobol' points, not a power of two, lose
    their balance (at the caller of the function that calls this one)."""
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
    return open_unit(u)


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
    dists = check_distributions(distributions)
    n = check_int("n", n, 1)
    method = _check_method(method)
    if method == "qmc" and not is_power_of_two(n):
        warn_power_of_two("n", n)
    u = readonly(_unit_points(len(dists), n, method, seed))
    arrays = {name: readonly(dist.ppf(u[:, j])) for j, (name, dist) in enumerate(dists.items())}
    return Sample(distributions=dists, n=n, method=method, seed=seed, unit=u, arrays=arrays)
