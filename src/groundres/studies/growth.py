"""The growth rates of many sampled models at many rotor speeds, one chunk of samples at a time.

With every damper working (identical blades, n >= 3) the multiblade equations
have constant ``M, C = C0 + W C1, K = K0 + W K1 + W^2 K2``
(:meth:`~groundres.model.ground.GroundModel.multiblade_matrices`, of the
linearised model as the linear analyses see it). The samples' matrices come
from :class:`~groundres.studies.uncertainty.SampledModels`; the coordinates are
split into the blocks that the matrices do not couple (for n = 4: fuselage +
cyclic lag, collective, differential), and the eigenvalues of every sample's
and speed's first-order matrix of each block are found by one
``numpy.linalg.eigvals`` call on a stacked array (in threads). A sample with a
failed damper has dissimilar blades: the largest Floquet exponent of its
individual-blade equations (:func:`~groundres.linear.floquet.floquet_max_real`),
cached by parameter values and failure pattern. A sample is unstable at a speed
when its growth rate exceeds ``NEUTRAL W = 1e-9 W`` (round-off of a neutral mode).
:func:`compute_chunk` is the unit of work of
:func:`groundres.studies.reliability.reliability` (pure: run serially and on Dask);
:class:`SampleRun` splits the samples into chunks and puts them together.
"""

from __future__ import annotations

import dataclasses
import math
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy.sparse.csgraph import connected_components

from ..errors import ModelError
from ..status import Status
from .cycle_risk import NEUTRAL, LimitCycleBound, limit_cycle_outcomes
from .netcdf import NOT_COMPUTED
from .spec import fingerprint, model_inputs
from .uncertainty import SampledModels

__all__ = ["growth_rates", "compute_chunk", "SampleRun"]



def _blocks(mats) -> list[np.ndarray]:
    """Index sets of the coordinates the matrices (over every sample) do not couple."""
    pattern = sum(np.abs(m).max(axis=0) for m in mats) > 0
    n, labels = connected_components(pattern, directed=False)
    return [np.flatnonzero(labels == j) for j in range(n)]


def _eigvals(a: np.ndarray, threads: int) -> np.ndarray:
    if threads <= 1 or a.shape[0] < 256:
        return np.linalg.eigvals(a)
    parts = np.array_split(a, 4 * threads)
    with ThreadPoolExecutor(threads) as pool:        # LAPACK releases the GIL
        return np.concatenate(list(pool.map(np.linalg.eigvals, parts)))


def growth_rates(mats, speeds, *, threads: int | None = None) -> np.ndarray:
    """Largest real part of the multiblade eigenvalues of many samples at many speeds.

    Parameters
    ----------
    mats : tuple of ndarray
        ``M, C0, C1, K0, K1, K2``, each (s, N, N) (one per sample).
    speeds : array_like, shape (k,)
        Rotor speeds W (the model's unit).
    threads : int, optional
        Threads for the eigenvalue calls (default: the CPUs).

    Returns
    -------
    ndarray, shape (s, k)
        1/s (SI) or per unit of scaled time.
    """
    w = np.asarray(speeds, dtype=float)[None, :, None, None]
    threads = threads or os.cpu_count() or 1
    mass, c0, c1, k0, k1, k2 = (np.asarray(m, dtype=float) for m in mats)
    s, k = mass.shape[0], w.shape[1]
    out = np.full((s, k), -np.inf)
    for idx in _blocks((mass, c0, c1, k0, k1, k2)):
        sub = np.ix_(idx, idx)
        minv = np.linalg.inv(mass[:, sub[0], sub[1]])
        mk = [(minv @ m[:, sub[0], sub[1]])[:, None] for m in (c0, c1, k0, k1, k2)]
        b = idx.size
        a = np.zeros((s, k, 2 * b, 2 * b))
        a[..., :b, b:] = np.eye(b)
        a[..., b:, :b] = -(mk[2] + w * mk[3] + w * w * mk[4])
        a[..., b:, b:] = -(mk[0] + w * mk[1])
        lam = _eigvals(a.reshape(s * k, 2 * b, 2 * b), threads)
        out = np.maximum(out, lam.real.max(axis=1).reshape(s, k))
    return out


def _floquet_growth(models: SampledModels, row: dict, failed: tuple, speeds, cache) -> list:
    from ..linear.floquet import floquet_max_real

    key = (tuple(sorted(row.items())), failed)
    if key not in cache:
        ground = models.model(row, failed)
        cache[key] = [floquet_max_real(ground, float(w)) for w in speeds]
    return cache[key]


def compute_chunk(models: SampledModels, values: dict, failed: np.ndarray, speeds,
                  threads: int = 1, cache: dict | None = None,
                  limit_cycle: "LimitCycleBound | None" = None) -> dict:
    """Growth rates of one chunk of samples (pure: run serially and on Dask).

    Parameters
    ----------
    models : SampledModels
    values : dict[str, ndarray (s,)]
        The continuous parameters' sampled values, by file key.
    failed : ndarray of bool, shape (s, n_blades)
        Failed lag dampers.
    speeds : ndarray (k,)
        Rotor speeds (the model's unit).
    limit_cycle : LimitCycleBound, optional
        Also each sample's limit-cycle outcome at each speed
        (:func:`~groundres.studies.cycle_risk.limit_cycle_outcomes`).

    Returns
    -------
    dict
        ``growth`` (s, k) (NaN where a sample failed), ``status`` (s,) the status names
        (``"success"``, ``"failed"``), ``message`` (s,) str; with ``limit_cycle`` also
        ``exceed`` (s, k) int8 (1 ends above the bound, 0 not, -1 not evaluated)
        and ``lc_message`` (s,) str (the first evaluation that failed).
    """
    cache = {} if cache is None else cache
    s = failed.shape[0]
    growth = np.full((s, len(speeds)), np.nan)
    ok, messages = models.valid(values, s)
    intact = ok & ~failed.any(axis=1)
    multiblade = models.base.has_multiblade_form   # intact: identical blades
    if intact.any() and multiblade:
        mats = models.multiblade({k: v[intact] for k, v in values.items()})
        growth[intact] = growth_rates(mats, speeds, threads=threads)
    floquet = ok & ~intact if multiblade else ok
    for i in np.flatnonzero(floquet):
        row = {k: float(v[i]) for k, v in values.items()}
        try:
            growth[i] = _floquet_growth(models, row, tuple(np.flatnonzero(failed[i])), speeds,
                                        cache)
        except ModelError as exc:
            ok[i], messages[i] = False, f"ModelError: {exc}"[:500]
    missing = ok & ~np.all(np.isfinite(growth), axis=1)
    for i in np.flatnonzero(missing):   # never counted as stable: a failed sample
        ok[i], messages[i] = False, "the growth rate was not evaluated (not finite)"
    status = np.where(ok, Status.SUCCESS.code, Status.FAILED.code)
    out = {"growth": growth, "status": status, "message": np.asarray(messages, dtype=str)}
    if limit_cycle is not None:
        unstable = growth > NEUTRAL * np.asarray(speeds, dtype=float)[None, :]
        # a rotation of a failure pattern has the same limit cycles: one reference each
        rows = [limit_cycle_outcomes(models, {k: float(v[i]) for k, v in values.items()},
                                     models.canonical_failures(np.flatnonzero(failed[i])),
                                     speeds, unstable[i], limit_cycle, cache) if ok[i]
                else (np.full(len(speeds), -1, dtype="int8"), "") for i in range(s)]
        out["exceed"] = np.array([r[0] for r in rows], dtype="int8").reshape(s, len(speeds))
        out["lc_message"] = np.asarray([r[1] for r in rows], dtype=str)
    return out


class SampleRun:
    """The chunks of one study's samples: their inputs, their fingerprint, putting them
    together (:func:`compute_chunk` computes one)."""

    def __init__(self, models, points, speeds, chunk_size, limit_cycle):
        unc = models.uncertainty
        self.models, self.speeds, self.chunk_size = models, speeds, chunk_size
        self.limit_cycle = limit_cycle
        self.values = {k: np.asarray(points[k]) for k in unc.parameters}
        self.n = points.n
        self.failed = np.column_stack([np.asarray(points[k]) > 0.5
                                       for k in unc.failure_names]) \
            if unc.failure_names else np.zeros((self.n, unc.n_blades), dtype=bool)
        self.n_chunks = math.ceil(self.n / chunk_size)
        self.cache = {}

    def fingerprint(self, n, method, seed) -> str:
        base = self.models.base
        inputs = {"model": model_inputs(base), "name": base.name,
                  "uncertainty": self.models.uncertainty.to_dict() | {"source": ""},
                  "speeds": self.speeds.tolist(), "n": n, "method": method,
                  "seed": seed, "chunk_size": self.chunk_size}
        if self.limit_cycle is not None:
            inputs["limit_cycle"] = dataclasses.asdict(self.limit_cycle)
        return fingerprint(inputs)

    def _slice(self, c):
        return slice(c * self.chunk_size, min((c + 1) * self.chunk_size, self.n))

    def inputs(self, c):
        sl = self._slice(c)
        return {k: v[sl] for k, v in self.values.items()}, self.failed[sl]

    def assemble(self, chunks) -> dict:
        """The chunks' arrays over all samples (``status`` :data:`NOT_COMPUTED` where not
        computed)."""
        k = self.speeds.size
        out = {"growth": np.full((self.n, k), np.nan),
               "status": np.full(self.n, NOT_COMPUTED.code, dtype="U20"),
               "message": np.full(self.n, "not computed", dtype=object)}
        if self.limit_cycle is not None:
            out |= {"exceed": np.full((self.n, k), -1, dtype="int8"),
                    "lc_message": np.full(self.n, "", dtype=object)}
        for c, arrays in chunks.items():
            for key in out:
                out[key][self._slice(c)] = arrays[key]
        return out
