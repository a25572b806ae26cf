"""Which uncertain inputs matter: first-order and total Sobol' indices (SALib).

Generic (knows nothing of rotors): :func:`sobol_indices` evaluates a vectorised
function on Saltelli's points (scrambled Sobol'), mapped through each input's
:meth:`~groundres.numerics.distributions.Distribution.ppf`, and returns the
Saltelli 2010 (first-order) and Jansen (total) estimates with bootstrap
intervals.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..errors import ModelError
from ..status import Status
from ..validation import check_int, check_real
from .distributions import check_distributions
from .sampling import is_power_of_two, open_unit, readonly, warn_power_of_two

__all__ = ["SobolIndices", "sobol_indices"]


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

    dists = check_distributions(distributions)
    n = check_int("n", n, 2)
    confidence = check_real("confidence", confidence, 0.0, 1.0, low_open=True,
                            high_open=True)
    num_resamples = check_int("num_resamples", num_resamples, 10)
    if not is_power_of_two(n):
        warn_power_of_two("n", n)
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
    u = open_unit(u)
    inputs = {name: dist.ppf(u[:, j]) for j, (name, dist) in enumerate(dists.items())}
    y = np.asarray(function(inputs), dtype=float)
    n_eval = u.shape[0]
    if y.size != n_eval or (y.ndim > 1 and max(y.shape) != y.size):
        raise ModelError(f"function must return one value per point, shape ({n_eval},), "
                         f"got shape {y.shape}")
    y = y.reshape(n_eval)
    common = dict(names=names, n=n, n_evaluations=n_eval, distributions=dists,
                  confidence=confidence, seed=seed)
    nan = readonly(np.full(d, np.nan))
    nan2 = readonly(np.full((d, d), np.nan)) if calc_second_order else None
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
        S1=readonly(res["S1"]), S1_conf=readonly(res["S1_conf"]),
        ST=readonly(res["ST"]), ST_conf=readonly(res["ST_conf"]),
        S2=readonly(res["S2"]) if calc_second_order else None,
        S2_conf=readonly(res["S2_conf"]) if calc_second_order else None,
        variance=variance, status=Status.SUCCESS, message=Status.SUCCESS.message, **common)
