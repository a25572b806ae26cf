"""The probability of ground resonance when the model's parameters are uncertain.

:func:`reliability` draws ``n`` samples of the inputs of an
:class:`~groundres.studies.uncertainty.Uncertainty` (scrambled Sobol' or Monte
Carlo, :func:`groundres.numerics.probability.sample`), finds each sample's
linear stability at every rotor speed and returns a :class:`ReliabilityResult`:

* the probability of linear instability at each speed, with a binomial
  confidence interval (Wilson or Clopper-Pearson; for QMC points the interval
  is that of independent points, usually conservative:
  :func:`~groundres.numerics.probability.probability`), and of instability
  anywhere on the range;
* the convergence of the "anywhere" estimate with the sample count;
* the convergence of every estimate with the sample count (the first N samples
  drawn, N = 16, 32, ... a power of two, and n): of "anywhere" and per speed;
* optionally (``limit_cycle``, a :class:`LimitCycleBound`) the probability that a
  disturbance of a given size ends on a limit cycle above a bound (or grows
  without one), per speed, by equivalent linearisation (:func:`_ends_above`):
  :class:`LimitCycleRisk`;
* Sobol' indices (SALib, :func:`~groundres.numerics.probability.sobol_indices`)
  of the peak growth rate over the range, for the continuous parameters of the
  intact rotor. The failure indicators are left out: Saltelli's design mixes
  columns, so a fraction of its ``N (d + 2)`` points would have failed dampers,
  each needing Floquet theory at every speed; the failures' effect is read
  from the probabilities themselves.

**Stability of a sample.** With every damper working (identical blades, n >= 3)
the multiblade equations have constant ``M, C = C0 + W C1, K = K0 + W K1 + W^2
K2`` (:meth:`~groundres.model.ground.GroundModel.multiblade_matrices`, of the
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

**Running.** The samples are drawn at once (reproducibly by seed) and computed
in chunks; with an output file each finished chunk is stored atomically in
``OUT.parts/`` (:class:`~groundres.studies.store.ChunkStore`) and a rerun
computes only the missing chunks: an interrupted chunk is never stored. With a
Dask client each chunk is a task. The chunks stay in ``OUT.parts/`` after the
run, so the same call again computes nothing (delete the folder to free it). The
existing sweep runner
(:mod:`groundres.studies.run`) is a grid of parameter values times speeds with
a fingerprint of a :class:`~groundres.studies.spec.SweepSpec`; a sample set is
not a grid, so the chunks are run here on the same store and cluster.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np
from scipy.sparse.csgraph import connected_components

from ..errors import ModelError
from ..numerics.interrupt import check_stop
from ..numerics.probability import convergence, probability, sample, sobol_indices
from ..status import Status
from ..validation import check_int, check_real, check_speeds
from ..version import __version__
from .store import ChunkStore, recomputed_message
from .uncertainty import SampledModels, Uncertainty

__all__ = ["ReliabilityResult", "reliability", "growth_rates", "compute_chunk", "LimitCycleRisk",
           "LimitCycleBound", "limit_cycle_risk"]

#: per-sample status codes
SAMPLE_STATUS = {0: "ok", 1: "failed", -1: "not computed"}
#: a growth rate above ``NEUTRAL * W`` is unstable (round-off of a neutral mode is below)
NEUTRAL = 1e-9
#: default samples per chunk: the linear study; the limit-cycle study (sample-speeds)
_CHUNK, _CHUNK_LC = 1024, 32


# -- the stability kernel ---------------------------------------------------------------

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
        Also each sample's limit-cycle outcome at each speed (:func:`_ends_above`).

    Returns
    -------
    dict
        ``growth`` (s, k) (NaN where a sample failed), ``status`` (s,) int8
        (:data:`SAMPLE_STATUS`), ``message`` (s,) str; with ``limit_cycle`` also
        ``exceed`` (s, k) int8 (1 ends above the bound, 0 not, -1 not evaluated)
        and ``lc_message`` (s,) str (the first evaluation that failed).
    """
    cache = {} if cache is None else cache
    s = failed.shape[0]
    growth = np.full((s, len(speeds)), np.nan)
    ok, messages = models.valid(values)
    status = np.where(ok, 0, 1).astype("int8")
    intact = ok & ~failed.any(axis=1)
    multiblade = models.example.ground.has_multiblade_form   # intact: identical blades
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
            status[i], messages[i] = 1, f"ModelError: {exc}"[:500]
    out = {"growth": growth, "status": status, "message": np.asarray(messages, dtype=str)}
    if limit_cycle is not None:
        rows = [_limit_cycle_outcomes(models, {k: float(v[i]) for k, v in values.items()},
                                      tuple(np.flatnonzero(failed[i])), speeds, growth[i],
                                      limit_cycle) if status[i] == 0
                else (np.full(len(speeds), -1, dtype="int8"), "") for i in range(s)]
        out["exceed"] = np.array([r[0] for r in rows], dtype="int8").reshape(s, len(speeds))
        out["lc_message"] = np.asarray([r[1] for r in rows], dtype=str)
    return out


def _limit_cycle_outcomes(models, row, failed, speeds, growth, question):
    """One sample's :func:`_ends_above` at each speed: ``(exceed (k,) int8, message)``."""
    from ..nonlinear.equivalent import EquivalentModel, equivalent_cycles

    exceed, message = np.full(len(speeds), -1, dtype="int8"), ""
    try:
        em = EquivalentModel(models.model(row, failed, linear=False))
    except ModelError as exc:
        return exceed, f"ModelError: {exc}"[:500]
    for j, w in enumerate(speeds):
        check_stop()
        try:
            cycles = equivalent_cycles(em, float(w))
            outcome = _ends_above(cycles, growth[j] > NEUTRAL * w, question.disturbance,
                                  question.bound, question.coordinate)
            if outcome is None:
                raise ArithmeticError("the cycles' stabilities do not alternate with "
                                      "amplitude (a cycle was missed by the search)")
            exceed[j] = outcome
        except (ModelError, ArithmeticError, np.linalg.LinAlgError) as exc:
            message = message or f"speed {w:g}: {type(exc).__name__}: {exc}"[:500]
    return exceed, message


# -- the result ---------------------------------------------------------------------------

def _var(dims, values, units, long_name, **attrs):
    """An xarray variable tuple with its ``units`` (None: text, no units) and ``long_name``."""
    meta = {"long_name": long_name} | ({} if units is None else {"units": units}) | attrs
    return (dims, values, meta)


def _estimates(names, what, dims, estimate, low, high, confidence):
    """The variables ``names`` (estimate, lower end, upper end) of an estimate and its
    interval."""
    level = f"{100 * confidence:g} % confidence interval"
    return {names[0]: _var(dims, estimate, "1", what),
            names[1]: _var(dims, low, "1", f"{what}: lower end of the {level}"),
            names[2]: _var(dims, high, "1", f"{what}: upper end of the {level}")}


def _names(prefix):
    """``prefix`` and its ``_lower``, ``_upper``."""
    return prefix, f"{prefix}_lower", f"{prefix}_upper"


_FLAGS = {"flag_values": np.array([-1, 0, 1], dtype="int8")}
#: units of the [helicopter] keys, by their ending (longest first)
_KEY_UNITS = (("_N_m_s2_per_rad2", "N m s2 rad-2"), ("_N_s2_per_m2", "N s2 m-2"),
              ("_N_m_s_per_rad", "N m s rad-1"), ("_N_m_per_rad", "N m rad-1"),
              ("_N_s_per_m", "N s m-1"), ("_N_per_m", "N m-1"), ("_kg_m2", "kg m2"),
              ("_kg_m", "kg m"), ("_kg", "kg"), ("_m", "m"))


def _key_units(key: str, si: bool) -> str:
    """The unit of an uncertain parameter's file key (nondimensional keys: "1")."""
    return next((u for end, u in _KEY_UNITS if si and key.endswith(end)), "1")


@dataclass(frozen=True, eq=False)
class ReliabilityResult:
    """The probability of linear instability against rotor speed (module docstring).

    Attributes
    ----------
    name : str
        The model's name.
    uncertainty : Uncertainty
    speeds : ndarray (k,)
        Rotor speeds, rad/s (SI) or omega~ (a nondimensional model).
    rpm : ndarray (k,) or None
    units : str
    n, method, seed, confidence, interval
        The sampling and the interval asked for.
    inputs : dict[str, ndarray (n,)]
        Every sample's inputs (parameters, then failure indicators 0/1).
    growth : ndarray (n, k)
        Growth rate of each sample at each speed (NaN: not evaluated).
    sample_status : ndarray (n,) int8
        :data:`SAMPLE_STATUS`; ``sample_message`` says why a sample failed.
    probability, lower, upper : ndarray (k,)
        Probability of instability at each speed and its confidence interval,
        over the valid samples.
    anywhere : ProbabilityEstimate
        Probability of instability at some speed of the range.
    convergence : Convergence
        Of ``anywhere`` against the sample count.
    convergence_per_speed : Convergence
        Of ``probability`` against the sample count, (sizes, k).
    sobol : SobolIndices or None
        Of the peak growth rate (intact rotor, continuous parameters).
    limit_cycle : LimitCycleRisk or None
        The limit-cycle question's answer when it was asked.
    status : Status
        ``SUCCESS``; ``FAILED`` when some samples (or limit-cycle evaluations)
        could not be evaluated (then the probabilities are over the others; see
        ``message``).
    """

    name: str
    uncertainty: Uncertainty
    speeds: np.ndarray
    rpm: np.ndarray | None
    units: str
    n: int
    method: str
    seed: object
    confidence: float
    interval: str
    inputs: dict = field(repr=False)
    growth: np.ndarray = field(repr=False)
    sample_status: np.ndarray = field(repr=False)
    sample_message: np.ndarray = field(repr=False)
    probability: np.ndarray = field(repr=False)
    lower: np.ndarray = field(repr=False)
    upper: np.ndarray = field(repr=False)
    anywhere: object = None
    convergence: object = field(default=None, repr=False)
    convergence_per_speed: object = field(default=None, repr=False)
    sobol: object = field(default=None, repr=False)
    limit_cycle: object = field(default=None, repr=False)
    status: Status = Status.SUCCESS
    message: str = ""
    elapsed: float = math.nan
    computed_chunks: int = 0
    skipped_chunks: int = 0
    out: str | None = None
    recomputed_chunks: int = 0
    store_message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def peak_growth(self) -> np.ndarray:
        """Each sample's largest growth rate over the speeds, (n,)."""
        return np.max(self.growth, axis=1)

    def to_dict(self) -> dict:
        sobol = None
        if self.sobol is not None and self.sobol.success:
            sobol = {r["name"]: {"first": r["S1"], "first_conf": r["S1_conf"],
                                 "total": r["ST"], "total_conf": r["ST_conf"]}
                     for r in self.sobol.rows()}
        return {"name": self.name, "units": self.units, "speed": self.speeds.tolist(),
                "rpm": None if self.rpm is None else self.rpm.tolist(),
                "probability_unstable": self.probability.tolist(),
                "confidence_interval": {"lower": self.lower.tolist(),
                                        "upper": self.upper.tolist()},
                "confidence": self.confidence, "interval": self.interval,
                "probability_unstable_anywhere": self.anywhere.to_dict(),
                "convergence": self.convergence.rows(),
                "convergence_per_speed": self.convergence_per_speed.to_dict(),
                "samples": self.n, "failed_samples": int((self.sample_status == 1).sum()),
                "method": self.method, "seed": self.seed, "sobol": sobol,
                "sobol_status": None if self.sobol is None else self.sobol.status.code,
                "sobol_message": None if self.sobol is None else self.sobol.message,
                "limit_cycle": None if self.limit_cycle is None else self.limit_cycle.to_dict(),
                "uncertainty": self.uncertainty.to_dict(), "status": self.status.code,
                "success": self.success, "message": self.message,
                "elapsed": self.elapsed, "out": self.out,
                "computed_chunks": self.computed_chunks, "skipped_chunks": self.skipped_chunks,
                "recomputed_chunks": self.recomputed_chunks,
                "store_message": self.store_message}

    def to_dataset(self):
        """The result as an :class:`xarray.Dataset` (dims ``sample``, ``speed``, ``size``,
        ``parameter``); every numeric variable has ``units`` and ``long_name``, the text
        variables ``long_name`` (docs/reliability.md lists them)."""
        import xarray as xr

        si, conv, c = self.units == "SI", self.convergence, self.confidence
        coords = {"speed": _var("speed", self.speeds, "rad/s" if si else "1",
                                "rotor speed" if si else "rotor speed omega~ = Omega/p0"),
                  "size": _var("size", conv.sizes, "1", "samples drawn (the first N) of a "
                                                        "convergence table")}
        if self.rpm is not None:
            coords["rpm"] = _var("speed", self.rpm, "rpm", "rotor speed")
        any_ = self.anywhere
        data = {"growth_rate": _var(("sample", "speed"), self.growth, "1/s" if si else "1",
                                    "largest real part of the eigenvalues (Floquet exponents "
                                    "with a failed damper); > 0 unstable, NaN not evaluated"),
                "sample_status": _var("sample", self.sample_status, "1", "sample status "
                                      "(-1 not computed, 0 ok, 1 failed)",
                                      flag_meanings="not_computed ok failed", **_FLAGS),
                "sample_message": _var("sample", self.sample_message.astype(object), None,
                                       "why the sample could not be evaluated (empty: it "
                                       "was)")}
        data |= _estimates(("probability_unstable", "ci_lower", "ci_upper"),
                           "probability of linear instability", "speed", self.probability,
                           self.lower, self.upper, c)
        data |= _estimates(("probability_unstable_anywhere", "anywhere_ci_lower",
                            "anywhere_ci_upper"), "probability of linear instability "
                           "somewhere on the speed range", (), any_.estimate, any_.low,
                           any_.high, c)
        data |= _estimates(("convergence_estimate", "convergence_lower", "convergence_upper"),
                           "probability of linear instability somewhere on the speed range, "
                           "over the first N samples", "size", conv.estimates, conv.low,
                           conv.high, c)
        per = self.convergence_per_speed
        data |= _estimates(_names("convergence_unstable"), "probability of linear "
                           "instability, over the first N samples", ("size", "speed"),
                           per.estimates, per.low, per.high, c)
        data |= self._input_variables(si)
        if self.sobol is not None:
            coords["parameter"] = _var("parameter", list(self.sobol.names), None,
                                       "uncertain parameter (file key)")
            data |= self._sobol_variables()
        if self.limit_cycle is not None:
            data |= self.limit_cycle.variables(si)
        attrs = {"title": "groundres reliability", "groundres_version": __version__,
                 "status": self.status.code, "message": self.message,
                 "summary": json.dumps(self.to_dict() | {"convergence": None,
                                                         "convergence_per_speed": None},
                                       default=repr)}
        return xr.Dataset(data, coords=coords, attrs=attrs)

    def _input_variables(self, si: bool) -> dict:
        out = {}
        for name, arr in self.inputs.items():
            fails = name in self.uncertainty.failure_names
            out[f"input_{name}"] = _var(
                "sample", np.asarray(arr, dtype=float), "1" if fails else _key_units(name, si),
                "lag damper failed (1) or working (0)" if fails else f"sampled {name}")
        return out

    def _sobol_variables(self) -> dict:
        out = {}
        for key, what in (("S1", "first-order"), ("ST", "total")):
            long = f"{what} Sobol' index of the peak growth rate"
            out[f"sobol_{key}"] = _var("parameter", getattr(self.sobol, key), "1", long)
            out[f"sobol_{key}_conf"] = _var("parameter", getattr(self.sobol, key + "_conf"),
                                            "1", f"{long}: bootstrap half-width at "
                                                 f"{100 * self.confidence:g} %")
        return out

    def to_netcdf(self, path) -> str:
        """Write :meth:`to_dataset` to ``path`` (through a temporary file: atomic)."""
        path = os.fspath(path)
        tmp = f"{path}.tmp-{os.getpid()}"
        try:
            self.to_dataset().to_netcdf(tmp, engine="netcdf4")
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
        return path


# -- the run --------------------------------------------------------------------------------

def reliability(example, uncertainty: Uncertainty, speeds, *, samples: int | None = None,
                method: str | None = None, seed=None, confidence: float = 0.95,
                interval: str = "wilson", sobol_samples: int = 256, out=None, client=None,
                chunk_size: int | None = None, threads: int | None = None,
                overwrite: bool = False,
                limit_cycle: "LimitCycleBound | None" = None) -> ReliabilityResult:
    """The probability of linear instability at each speed (module docstring).

    Parameters
    ----------
    example : Example
        The model (:func:`groundres.io.load_model`).
    uncertainty : Uncertainty
        :func:`groundres.studies.uncertainty.read_uncertainty`.
    speeds : array_like
        Rotor speeds, rad/s for a helicopter, omega~ for a nondimensional model.
    samples, method, seed
        Default: the uncertainty's (1024 samples, ``"qmc"``); ``seed`` None draws
        fresh entropy, not allowed with ``out`` (a resumed run must draw the same
        samples).
    confidence, interval
        Of the binomial intervals.
    sobol_samples : int
        Base sample count N of the Sobol' indices: 0 (none) or >= 2.
    out : str, optional
        netCDF output; the chunks are kept in ``OUT.parts/`` (resumable; they stay
        after the run, so the same call again computes nothing).
    client : distributed.Client, optional
        Run the chunks on Dask.
    chunk_size : int, optional
        Samples per chunk (default 1024; with ``limit_cycle`` about 32 sample-speeds).
    threads : int, optional
        Threads of the eigenvalue calls in this process (default: the CPUs).
    overwrite : bool
        Discard stored chunks of an earlier run with other inputs.
    limit_cycle : LimitCycleBound, optional
        Also the probability that this disturbance ends on a limit cycle above this
        bound (:class:`LimitCycleRisk`; about 0.4 s per sample and speed).
    """
    t0 = time.perf_counter()
    n = check_int("samples", samples or uncertainty.samples or 1024, 1)
    method = method or uncertainty.method
    seed = uncertainty.seed if seed is None else seed
    confidence = check_real("confidence", confidence, 0.0, 1.0, low_open=True, high_open=True)
    sobol_samples = _check_sobol(sobol_samples)
    speeds = np.sort(check_speeds("speeds", speeds))
    default = _CHUNK if limit_cycle is None else math.ceil(_CHUNK_LC / speeds.size)
    chunk_size = check_int("chunk_size", default if chunk_size is None else chunk_size, 1)
    if out is not None and seed is None:
        raise ModelError("seed must be given with an output file (a resumed run must draw "
                         "the same samples), got None")
    models = SampledModels(example, uncertainty)
    if limit_cycle is not None:
        _check_limit_cycle(models, limit_cycle)
    points = sample(uncertainty.distributions(), n, method, seed=seed)
    run = _Run(models, points, speeds, chunk_size, threads, limit_cycle)
    store = _open_store(out, run.fingerprint(n, method, seed), overwrite)
    chunks, todo, done = run.all_chunks(store, client)
    arrays = run.assemble(chunks)
    result = _summarise(example, uncertainty, models, speeds, points, arrays,
                        dict(n=n, method=method, seed=seed, confidence=confidence,
                             interval=interval, sobol_samples=sobol_samples, threads=threads,
                             limit_cycle=limit_cycle))
    recomputed = store.recomputed if store else {}
    result = _replace(result, elapsed=time.perf_counter() - t0, computed_chunks=len(todo),
                      skipped_chunks=len(done), out=None if out is None else os.fspath(out),
                      recomputed_chunks=len(recomputed),
                      store_message=recomputed_message(recomputed))
    if out is not None:
        result.to_netcdf(out)
    return result


def _check_sobol(n) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0 or n == 1:
        raise ModelError(f"sobol_samples must be 0 (no Sobol' indices) or an integer >= 2 "
                         f"(a power of two preferred), got {n!r}")
    return int(n)


def _replace(result, **changes):
    return dataclasses.replace(result, **changes)


def _open_store(out, fingerprint, overwrite):
    if out is None:
        return None
    store = ChunkStore(out)
    store.open({"fingerprint": fingerprint, "groundres_version": __version__,
                "kind": "reliability"}, overwrite=overwrite)
    return store


class _Run:
    """The chunks of one run: their inputs, computing them, putting them together."""

    def __init__(self, models, points, speeds, chunk_size, threads, limit_cycle):
        unc = models.uncertainty
        self.models, self.speeds, self.chunk_size = models, speeds, chunk_size
        self.threads, self.limit_cycle = threads, limit_cycle
        self.values = {k: np.asarray(points[k]) for k in unc.parameters}
        self.n = points.n
        self.failed = np.column_stack([np.asarray(points[k]) > 0.5
                                       for k in unc.failure_names]) \
            if unc.failure_names else np.zeros((self.n, unc.n_blades), dtype=bool)
        self.n_chunks = math.ceil(self.n / chunk_size)
        self.cache = {}

    def fingerprint(self, n, method, seed) -> str:
        ex = self.models.example
        heli = ex.helicopter
        inputs = {"model": ex.ground.to_dict(), "name": ex.name,
                  "helicopter": None if heli is None else heli.to_dict(),
                  "uncertainty": self.models.uncertainty.to_dict() | {"source": ""},
                  "speeds": self.speeds.tolist(), "n": n, "method": method,
                  "seed": seed, "chunk_size": self.chunk_size}
        if self.limit_cycle is not None:          # absent otherwise: older stores still match
            inputs["limit_cycle"] = dataclasses.asdict(self.limit_cycle)
        text = json.dumps(inputs, sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()

    def _slice(self, c):
        return slice(c * self.chunk_size, min((c + 1) * self.chunk_size, self.n))

    def inputs(self, c):
        sl = self._slice(c)
        return {k: v[sl] for k, v in self.values.items()}, self.failed[sl]

    def all_chunks(self, store, client):
        """``(chunks, todo, done)``: the stored chunks read, the others computed (and
        stored as each finishes)."""
        done = set(store.done()) if store else set()
        todo = [c for c in range(self.n_chunks) if c not in done]
        chunks = {c: store.read(c) for c in done} if store else {}
        for c, arrays in self.compute(todo, client):
            if store is not None:
                store.write(c, arrays)
            chunks[c] = arrays
        return chunks, todo, done

    def compute(self, todo, client):
        """Yield ``(chunk, arrays)`` as chunks finish."""
        if client is None:
            for c in todo:
                check_stop()
                yield c, compute_chunk(self.models, *self.inputs(c), self.speeds,
                                       threads=self.threads or os.cpu_count() or 1,
                                       cache=self.cache, limit_cycle=self.limit_cycle)
            return
        from distributed import as_completed

        remote = client.scatter(self.models, broadcast=True, hash=False)
        futures = {client.submit(compute_chunk, remote, *self.inputs(c), self.speeds,
                                 limit_cycle=self.limit_cycle, pure=False): c for c in todo}
        try:
            for future in as_completed(futures):
                yield futures[future], future.result()
                future.release()
        finally:
            client.cancel(list(futures))

    def assemble(self, chunks) -> dict:
        """The chunks' arrays over all samples (``status`` -1 where not computed)."""
        k = self.speeds.size
        out = {"growth": np.full((self.n, k), np.nan),
               "status": np.full(self.n, -1, dtype="int8"),
               "message": np.full(self.n, "not computed", dtype=object)}
        if self.limit_cycle is not None:
            out |= {"exceed": np.full((self.n, k), -1, dtype="int8"),
                    "lc_message": np.full(self.n, "", dtype=object)}
        for c, arrays in chunks.items():
            for key in out:
                out[key][self._slice(c)] = arrays[key]
        return out


def _summarise(example, uncertainty, models, speeds, points, arrays, opts):
    from ..model.units import rad_s_to_rpm

    growth, status, message = arrays["growth"], arrays["status"], arrays["message"]
    valid = status == 0
    if not valid.any():
        raise ModelError(f"no sample could be evaluated: {message[0]}")
    unstable = growth > NEUTRAL * speeds[None, :]
    per_speed = [probability(unstable[valid, j], opts["confidence"], opts["interval"])
                 for j in range(speeds.size)]
    level = dict(confidence=opts["confidence"], interval=opts["interval"])
    anywhere = probability(unstable[valid].any(axis=1), **level)
    conv = convergence(unstable.any(axis=1), valid=valid, **level)
    conv_speed = convergence(unstable, valid=np.repeat(valid[:, None], speeds.size, 1), **level)
    sobol = _sobol(models, speeds, opts) if opts["sobol_samples"] else None
    risk = None if opts["limit_cycle"] is None else _risk(
        speeds, opts["limit_cycle"], points, arrays, valid, models.units, level)
    n_bad = int((~valid).sum())
    status_, msg = Status.SUCCESS, Status.SUCCESS.message
    if n_bad:
        first = message[np.flatnonzero(~valid)[0]]
        status_ = Status.FAILED
        msg = (f"{n_bad} of {valid.size} samples could not be evaluated (first: {first}); "
               f"the probabilities are over the {int(valid.sum())} others")
    if risk is not None and not risk.success:
        status_, msg = Status.FAILED, (msg + "; " if n_bad else "") + risk.message
    return ReliabilityResult(
        name=example.name, uncertainty=uncertainty, speeds=speeds,
        rpm=rad_s_to_rpm(speeds) if models.units == "SI" else None, units=models.units,
        n=opts["n"], method=opts["method"], seed=opts["seed"], confidence=opts["confidence"],
        interval=opts["interval"], inputs={k: np.asarray(v) for k, v in points.items()},
        growth=growth, sample_status=status, sample_message=np.asarray(message, dtype=str),
        probability=np.array([p.estimate for p in per_speed]),
        lower=np.array([p.low for p in per_speed]),
        upper=np.array([p.high for p in per_speed]), anywhere=anywhere, convergence=conv,
        convergence_per_speed=conv_speed, sobol=sobol, limit_cycle=risk, status=status_,
        message=msg)


def _sobol(models: SampledModels, speeds, opts):
    """Sobol' indices of the intact rotor's peak growth rate over ``speeds``."""
    params = models.uncertainty.parameters
    if not params:
        return None
    if not models.example.ground.has_multiblade_form:
        return None

    def peak(inputs):
        ok, _ = models.valid(inputs)
        g = np.full(ok.size, np.nan)
        if ok.any():
            mats = models.multiblade({k: np.asarray(v)[ok] for k, v in inputs.items()})
            g[ok] = growth_rates(mats, speeds, threads=opts["threads"]).max(axis=1)
        return g

    return sobol_indices(peak, params, opts["sobol_samples"], seed=opts["seed"],
                         confidence=opts["confidence"])


# -- limit cycles above a bound (nonlinear elements) ------------------------------------------

@dataclass(frozen=True)
class LimitCycleBound:
    """The limit-cycle question: does a disturbance of size ``disturbance`` end on a limit
    cycle above ``bound`` (or grow without one)?

    Parameters
    ----------
    disturbance, bound : float
        Amplitudes (half peak-to-peak) of the fuselage ``coordinate``, > 0: m (or
        rad for ``roll``/``pitch``) for a helicopter, the paper's scaled x~ for a
        nondimensional model.
    coordinate : str
        A fuselage coordinate name (``"x"``, ``"y"``, ``"roll"``, ``"mode 1"``, ...).
    """

    disturbance: float
    bound: float
    coordinate: str = "x"

    def __post_init__(self):
        object.__setattr__(self, "disturbance",
                           check_real("disturbance", self.disturbance, 0.0, low_open=True))
        object.__setattr__(self, "bound", check_real("bound", self.bound, 0.0, low_open=True))
        if not isinstance(self.coordinate, str):
            raise ModelError(f"coordinate must be a fuselage coordinate name, got "
                             f"{self.coordinate!r}")


def coordinate_unit(coordinate: str, si: bool) -> str:
    """The unit of a fuselage coordinate's amplitude: m, rad, or "1" (scaled)."""
    return ("rad" if coordinate in ("roll", "pitch") else "m") if si else "1"


@dataclass(frozen=True, eq=False)
class LimitCycleRisk:
    """Probability that a disturbance of a given size ends on a limit cycle above a bound.

    The equivalent-linearisation estimate (:func:`_ends_above`), per speed.
    ``exceed`` (n, k) is the event per sample and speed, ``sample_status`` (n, k)
    0 ok / 1 failed / -1 not computed (``message``); ``probability``, ``lower``,
    ``upper`` (k,) are over the evaluated samples, ``convergence`` their table
    against the sample count, (sizes, k).
    """

    speeds: np.ndarray
    disturbance: float
    bound: float
    coordinate: str
    inputs: dict = field(repr=False)
    exceed: np.ndarray = field(repr=False)
    sample_status: np.ndarray = field(repr=False)
    probability: np.ndarray = field(repr=False)
    lower: np.ndarray = field(repr=False)
    upper: np.ndarray = field(repr=False)
    confidence: float = 0.95
    status: Status = Status.SUCCESS
    message: str = ""
    convergence: object = field(default=None, repr=False)
    sample_message: np.ndarray = field(default=None, repr=False)
    units: str = "SI"

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        unit = coordinate_unit(self.coordinate, self.units == "SI")
        return {"speed": self.speeds.tolist(), "disturbance": self.disturbance,
                "bound": self.bound, "coordinate": self.coordinate, "unit": unit,
                "method": "equivalent linearisation", "samples": int(self.exceed.shape[0]),
                "evaluated": (self.sample_status == 0).sum(axis=0).tolist(),
                "probability": self.probability.tolist(),
                "confidence_interval": {"lower": self.lower.tolist(),
                                        "upper": self.upper.tolist()},
                "convergence": None if self.convergence is None else self.convergence.to_dict(),
                "status": self.status.code, "message": self.message}

    def variables(self, si: bool) -> dict:
        """The netCDF variables of :meth:`ReliabilityResult.to_dataset`."""
        unit = coordinate_unit(self.coordinate, si)
        what = (f"probability that a disturbance of {self.disturbance:g} {unit} in "
                f"{self.coordinate} ends on a limit cycle above {self.bound:g} {unit} "
                f"(equivalent linearisation)")
        conv, c = self.convergence, self.confidence
        code = np.where(self.sample_status == 0, self.exceed.astype("int8"), -1).astype("int8")
        out = {"limit_cycle_disturbance": _var((), self.disturbance, unit, f"amplitude of the "
                                               f"{self.coordinate} disturbance"),
               "limit_cycle_bound": _var((), self.bound, unit, f"bound on the {self.coordinate} "
                                                               f"limit-cycle amplitude"),
               "limit_cycle_exceeds": _var(("sample", "speed"), code, "1", what + ", per sample "
                                           "(-1 not evaluated, 0 no, 1 yes)",
                                           flag_meanings="not_evaluated no yes",
                                           **_FLAGS),
               "limit_cycle_message": _var("sample", self.sample_message.astype(object), None,
                                           "why a limit-cycle evaluation failed (empty: none)")}
        out |= _estimates(("probability_limit_cycle", "limit_cycle_ci_lower",
                           "limit_cycle_ci_upper"), what, "speed", self.probability,
                          self.lower, self.upper, c)
        out |= _estimates(_names("convergence_limit_cycle"), what + ", over the first N "
                          "samples", ("size", "speed"), conv.estimates, conv.low, conv.high, c)
        return out


def _check_limit_cycle(models: SampledModels, question: LimitCycleBound) -> None:
    names = list(models.example.ground.fuselage.names)
    if question.coordinate not in names:
        raise ModelError(f"coordinate must be one of {names}, got {question.coordinate!r}")
    medians = {k: d.ppf(0.5) for k, d in models.uncertainty.parameters.items()}
    if not models.model(medians, linear=False).elements:
        raise ModelError("the limit-cycle risk needs a model with nonlinear elements; this "
                         "one is linear (its probability of a large response is that of "
                         "instability)")


def _risk(speeds, question, points, arrays, valid, units, level) -> LimitCycleRisk:
    """The :class:`LimitCycleRisk` of the assembled chunks."""
    exceed = arrays["exceed"]
    status = np.where(exceed >= 0, 0, np.where(valid[:, None], 1, -1)).astype("int8")
    ok = status == 0
    ests = [probability(exceed[ok[:, j], j] == 1, **level) if ok[:, j].any() else None
            for j in range(speeds.size)]
    pick = (lambda a: np.array([np.nan if e is None else getattr(e, a) for e in ests]))
    failed = np.flatnonzero((status == 1).any(axis=1))
    st, msg = Status.SUCCESS, Status.SUCCESS.message
    if failed.size:
        first = arrays["lc_message"][failed[0]]
        st = Status.FAILED
        msg = (f"{int((status == 1).sum())} of {status.size} limit-cycle evaluations failed "
               f"(first: sample {failed[0]}, {first}); that probability is over the others")
    return LimitCycleRisk(speeds=speeds, disturbance=question.disturbance, bound=question.bound,
                          coordinate=question.coordinate,
                          inputs={k: np.asarray(v) for k, v in points.items()},
                          exceed=exceed == 1, sample_status=status, probability=pick("estimate"),
                          lower=pick("low"), upper=pick("high"),
                          confidence=level["confidence"], status=st, message=msg,
                          convergence=convergence(exceed == 1, valid=ok, **level),
                          sample_message=np.asarray(arrays["lc_message"], dtype=str),
                          units=units)


def _ends_above(cycles, unstable_at_rest: bool, d: float, bound: float, coordinate: str):
    """The equivalent-linearisation outcome of a disturbance of amplitude ``d``.

    Along the amplitude of the mode the cycles alternate in stability; the state
    at rest counts as a stable (or, linearly unstable, an unstable) cycle of
    amplitude 0. Below ``d`` the nearest cycle decides: a stable one attracts the
    motion (it ends there), an unstable one repels it to the next stable cycle
    above ``d``; no stable cycle above: the motion grows without bound.
    """
    amp = [(0.0, not unstable_at_rest)] + sorted(
        (c.body_amplitudes[coordinate], c.stable) for c in cycles)
    if any(a[1] == b[1] for a, b in zip(amp, amp[1:])):
        return None                  # the stabilities do not alternate: a cycle was missed
    below = [a for a in amp if a[0] <= d][-1]
    if below[1]:
        return below[0] > bound
    above = [a for a, stable in amp if a > d and stable]
    return not above or above[0] > bound


def limit_cycle_risk(example, uncertainty: Uncertainty, speeds, *, disturbance: float,
                     bound: float, coordinate: str = "x", samples: int = 16,
                     method: str | None = None, seed=None, confidence: float = 0.95,
                     interval: str = "wilson", **run) -> LimitCycleRisk:
    """Probability that a disturbance of size ``disturbance`` ends above ``bound``.

    For each sample and speed: the zero state's linear stability (as in
    :func:`reliability`) and every limit cycle of the equivalent linearisation
    (:func:`groundres.nonlinear.equivalent.equivalent_cycles`, about 0.4 s each);
    the disturbance reaches a cycle above the bound when the zero state is
    unstable, or an unstable cycle (the threshold) lies below the disturbance,
    and the stable cycle the motion then settles on is above the bound (or none
    exists: the motion grows); rule in :func:`_ends_above`. This is the
    one-mode equivalent-linearisation estimate, not a time simulation; affordable
    for a few samples (default 16). It is :func:`reliability` with
    ``limit_cycle=LimitCycleBound(disturbance, bound, coordinate)`` (``run``:
    its ``out``, ``client``, ``chunk_size``, ...), without Sobol' indices.

    Parameters
    ----------
    disturbance, bound : float
        Amplitudes of the fuselage ``coordinate`` (m or rad; the paper's scaled
        units for a nondimensional model), > 0.
    coordinate : str
        A fuselage coordinate name (``"x"``, ``"y"``, ...).
    """
    question = LimitCycleBound(disturbance, bound, coordinate)
    res = reliability(example, uncertainty, speeds, samples=check_int("samples", samples, 1),
                      method=method, seed=seed, confidence=confidence, interval=interval,
                      sobol_samples=0, limit_cycle=question, **run)
    return res.limit_cycle
