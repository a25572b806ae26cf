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
when its growth rate exceeds ``1e-9 W`` (round-off of a neutral mode).

**Running.** The samples are drawn at once (reproducibly by seed) and computed
in chunks; with an output file each finished chunk is stored atomically in
``OUT.parts/`` (:class:`~groundres.studies.store.ChunkStore`) and a rerun
computes only the missing chunks: an interrupted chunk is never stored. With a
Dask client each chunk is a task. The existing sweep runner
(:mod:`groundres.studies.run`) is a grid of parameter values times speeds with
a fingerprint of a :class:`~groundres.studies.spec.SweepSpec`; a sample set is
not a grid, so the chunks are run here on the same store and cluster.
"""

from __future__ import annotations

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
           "limit_cycle_risk"]

#: per-sample status codes
SAMPLE_STATUS = {0: "ok", 1: "failed", -1: "not computed"}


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
                  threads: int = 1, cache: dict | None = None) -> dict:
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

    Returns
    -------
    dict
        ``growth`` (s, k) (NaN where a sample failed), ``status`` (s,) int8
        (:data:`SAMPLE_STATUS`), ``message`` (s,) str.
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
    return {"growth": growth, "status": status, "message": np.asarray(messages, dtype=str)}


# -- the result ---------------------------------------------------------------------------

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
    sobol : SobolIndices or None
        Of the peak growth rate (intact rotor, continuous parameters).
    status : Status
        ``SUCCESS``; ``FAILED`` when some samples could not be evaluated (then
        the probabilities are over the others; see ``message``).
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
    sobol: object = field(default=None, repr=False)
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
                "convergence": self.convergence.rows(), "samples": self.n,
                "failed_samples": int((self.sample_status == 1).sum()),
                "method": self.method, "seed": self.seed, "sobol": sobol,
                "sobol_status": None if self.sobol is None else self.sobol.status.code,
                "sobol_message": None if self.sobol is None else self.sobol.message,
                "uncertainty": self.uncertainty.to_dict(), "status": self.status.code,
                "success": self.success, "message": self.message,
                "elapsed": self.elapsed, "out": self.out,
                "computed_chunks": self.computed_chunks, "skipped_chunks": self.skipped_chunks,
                "recomputed_chunks": self.recomputed_chunks,
                "store_message": self.store_message}

    def to_dataset(self):
        """The result as an :class:`xarray.Dataset` (dims ``sample``, ``speed``, ...)."""
        import xarray as xr

        coords = {"speed": ("speed", self.speeds, {"units": "rad/s" if self.units == "SI"
                                                   else "1 (omega~)"})}
        if self.rpm is not None:
            coords["rpm"] = ("speed", self.rpm, {"units": "rev/min"})
        conv = self.convergence
        data = {"growth_rate": (("sample", "speed"), self.growth),
                "sample_status": ("sample", self.sample_status),
                "sample_message": ("sample", self.sample_message.astype(object)),
                "probability_unstable": ("speed", self.probability),
                "ci_lower": ("speed", self.lower), "ci_upper": ("speed", self.upper),
                "convergence_estimate": ("size", conv.estimates),
                "convergence_lower": ("size", conv.low),
                "convergence_upper": ("size", conv.high)}
        coords["size"] = ("size", conv.sizes)
        for name, arr in self.inputs.items():
            data[f"input_{name}"] = ("sample", np.asarray(arr, dtype=float))
        if self.sobol is not None:
            coords["parameter"] = ("parameter", list(self.sobol.names))
            for key in ("S1", "S1_conf", "ST", "ST_conf"):
                data[f"sobol_{key}"] = ("parameter", getattr(self.sobol, key))
        attrs = {"title": "groundres reliability", "groundres_version": __version__,
                 "status": self.status.code, "message": self.message,
                 "summary": json.dumps(self.to_dict() | {"convergence": None},
                                       default=repr)}
        return xr.Dataset(data, coords=coords, attrs=attrs)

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
                chunk_size: int = 1024, threads: int | None = None,
                overwrite: bool = False) -> ReliabilityResult:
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
        Base sample count N of the Sobol' indices (0: none).
    out : str, optional
        netCDF output; the chunks are kept in ``OUT.parts/`` (resumable).
    client : distributed.Client, optional
        Run the chunks on Dask.
    chunk_size : int
        Samples per chunk.
    threads : int, optional
        Threads of the eigenvalue calls in this process (default: the CPUs).
    overwrite : bool
        Discard stored chunks of an earlier run with other inputs.
    """
    t0 = time.perf_counter()
    n = check_int("samples", samples or uncertainty.samples or 1024, 1)
    method = method or uncertainty.method
    seed = uncertainty.seed if seed is None else seed
    confidence = check_real("confidence", confidence, 0.0, 1.0, low_open=True, high_open=True)
    chunk_size = check_int("chunk_size", chunk_size, 1)
    speeds = np.sort(check_speeds("speeds", speeds))
    if out is not None and seed is None:
        raise ModelError("seed must be given with an output file (a resumed run must draw "
                         "the same samples), got None")
    models = SampledModels(example, uncertainty)
    points = sample(uncertainty.distributions(), n, method, seed=seed)
    values = {k: np.asarray(points[k]) for k in uncertainty.parameters}
    failed = np.column_stack([np.asarray(points[k]) > 0.5 for k in uncertainty.failure_names]) \
        if uncertainty.failure_names else np.zeros((n, uncertainty.n_blades), dtype=bool)
    run = _Run(models, values, failed, speeds, chunk_size, threads)
    store = _open_store(out, run.fingerprint(n, method, seed), overwrite)
    done = set(store.done()) if store else set()
    todo = [c for c in range(run.n_chunks) if c not in done]
    chunks = {c: store.read(c) for c in done} if store else {}
    for c, arrays in run.compute(todo, client):
        if store is not None:
            store.write(c, arrays)
        chunks[c] = arrays
    growth, status, message = run.assemble(chunks)
    result = _summarise(example, uncertainty, models, speeds, points, growth, status, message,
                        dict(n=n, method=method, seed=seed, confidence=confidence,
                             interval=interval, sobol_samples=sobol_samples, threads=threads))
    recomputed = store.recomputed if store else {}
    result = _replace(result, elapsed=time.perf_counter() - t0, computed_chunks=len(todo),
                      skipped_chunks=len(done), out=None if out is None else os.fspath(out),
                      recomputed_chunks=len(recomputed),
                      store_message=recomputed_message(recomputed))
    if out is not None:
        result.to_netcdf(out)
    return result


def _replace(result, **changes):
    import dataclasses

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

    def __init__(self, models, values, failed, speeds, chunk_size, threads):
        self.models, self.values, self.failed = models, values, failed
        self.speeds, self.chunk_size, self.threads = speeds, chunk_size, threads
        self.n = failed.shape[0]
        self.n_chunks = math.ceil(self.n / chunk_size)
        self.cache = {}

    def fingerprint(self, n, method, seed) -> str:
        ex = self.models.example
        heli = ex.helicopter
        text = json.dumps({"model": ex.ground.to_dict(), "name": ex.name,
                           "helicopter": None if heli is None else heli.to_dict(),
                           "uncertainty": self.models.uncertainty.to_dict() | {"source": ""},
                           "speeds": self.speeds.tolist(), "n": n, "method": method,
                           "seed": seed, "chunk_size": self.chunk_size},
                          sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()

    def inputs(self, c):
        sl = slice(c * self.chunk_size, min((c + 1) * self.chunk_size, self.n))
        return {k: v[sl] for k, v in self.values.items()}, self.failed[sl]

    def compute(self, todo, client):
        """Yield ``(chunk, arrays)`` as chunks finish."""
        if client is None:
            for c in todo:
                check_stop()
                yield c, compute_chunk(self.models, *self.inputs(c), self.speeds,
                                       threads=self.threads or os.cpu_count() or 1,
                                       cache=self.cache)
            return
        from distributed import as_completed

        remote = client.scatter(self.models, broadcast=True, hash=False)
        futures = {client.submit(compute_chunk, remote, *self.inputs(c), self.speeds,
                                 pure=False): c for c in todo}
        try:
            for future in as_completed(futures):
                yield futures[future], future.result()
                future.release()
        finally:
            client.cancel(list(futures))

    def assemble(self, chunks):
        growth = np.full((self.n, self.speeds.size), np.nan)
        status = np.full(self.n, -1, dtype="int8")
        message = np.full(self.n, "not computed", dtype=object)
        for c, arrays in chunks.items():
            sl = slice(c * self.chunk_size, min((c + 1) * self.chunk_size, self.n))
            growth[sl], status[sl] = arrays["growth"], arrays["status"]
            message[sl] = arrays["message"]
        return growth, status, message


def _summarise(example, uncertainty, models, speeds, points, growth, status, message, opts):
    from ..model.units import rad_s_to_rpm

    valid = status == 0
    if not valid.any():
        raise ModelError(f"no sample could be evaluated: {message[0]}")
    unstable = growth[valid] > 1e-9 * speeds[None, :]
    per_speed = [probability(unstable[:, j], opts["confidence"], opts["interval"])
                 for j in range(speeds.size)]
    anywhere = probability(unstable.any(axis=1), opts["confidence"], opts["interval"])
    conv = convergence(unstable.any(axis=1), confidence=opts["confidence"],
                       interval=opts["interval"])
    sobol = _sobol(models, speeds, opts) if opts["sobol_samples"] else None
    n_bad = int((~valid).sum())
    status_, msg = Status.SUCCESS, Status.SUCCESS.message
    if n_bad:
        first = message[np.flatnonzero(~valid)[0]]
        status_ = Status.FAILED
        msg = (f"{n_bad} of {valid.size} samples could not be evaluated (first: {first}); "
               f"the probabilities are over the {int(valid.sum())} others")
    return ReliabilityResult(
        name=example.name, uncertainty=uncertainty, speeds=speeds,
        rpm=rad_s_to_rpm(speeds) if models.units == "SI" else None, units=models.units,
        n=opts["n"], method=opts["method"], seed=opts["seed"], confidence=opts["confidence"],
        interval=opts["interval"], inputs={k: np.asarray(v) for k, v in points.items()},
        growth=growth, sample_status=status, sample_message=np.asarray(message, dtype=str),
        probability=np.array([p.estimate for p in per_speed]),
        lower=np.array([p.low for p in per_speed]),
        upper=np.array([p.high for p in per_speed]), anywhere=anywhere, convergence=conv,
        sobol=sobol, status=status_, message=msg)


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

@dataclass(frozen=True, eq=False)
class LimitCycleRisk:
    """Probability that a disturbance of a given size ends on a limit cycle above a bound.

    The equivalent-linearisation estimate (:func:`limit_cycle_risk`), per speed.
    ``exceed`` (n, k) is the event per sample and speed, ``sample_status`` (n, k)
    0 ok / 1 failed (``message``); ``probability``, ``lower``, ``upper`` (k,)
    are over the evaluated samples.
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

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        return {"speed": self.speeds.tolist(), "disturbance": self.disturbance,
                "bound": self.bound, "coordinate": self.coordinate,
                "samples": int(self.exceed.shape[0]),
                "probability": self.probability.tolist(),
                "confidence_interval": {"lower": self.lower.tolist(),
                                        "upper": self.upper.tolist()},
                "status": self.status.code, "message": self.message}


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
                     interval: str = "wilson") -> LimitCycleRisk:
    """Probability that a disturbance of size ``disturbance`` ends above ``bound``.

    For each sample and speed: the zero state's linear stability (as in
    :func:`reliability`) and every limit cycle of the equivalent linearisation
    (:func:`groundres.nonlinear.equivalent.equivalent_cycles`, about 1 s each);
    the disturbance reaches a cycle above the bound when the zero state is
    unstable, or an unstable cycle (the threshold) lies below the disturbance,
    and the stable cycle the motion then settles on is above the bound (or none
    exists: the motion grows); rule in :func:`_ends_above`. This is the
    one-mode equivalent-linearisation estimate, not a time simulation; affordable
    for a few samples (default 16).

    Parameters
    ----------
    disturbance, bound : float
        Amplitudes of the fuselage ``coordinate`` (m or rad; the paper's scaled
        units for a nondimensional model), > 0.
    coordinate : str
        A fuselage coordinate name (``"x"``, ``"y"``, ...).
    """
    from ..linear.floquet import floquet_max_real
    from ..linear.modes import growth_rate
    from ..nonlinear.equivalent import equivalent_cycles

    d = check_real("disturbance", disturbance, 0.0, low_open=True)
    b = check_real("bound", bound, 0.0, low_open=True)
    speeds = np.sort(check_speeds("speeds", speeds))
    n = check_int("samples", samples, 1)
    models = SampledModels(example, uncertainty)
    if not models.model({k: dd.ppf(0.5) for k, dd in uncertainty.parameters.items()},
                        linear=False).elements:
        raise ModelError("limit_cycle_risk needs a model with nonlinear elements; this one "
                         "is linear (its probability of a large response is that of "
                         "instability: reliability)")
    if coordinate not in example.ground.fuselage.names:
        raise ModelError(f"coordinate must be one of {list(example.ground.fuselage.names)}, "
                         f"got {coordinate!r}")
    points = sample(uncertainty.distributions(), n, method or uncertainty.method,
                    seed=uncertainty.seed if seed is None else seed)
    exceed = np.zeros((n, speeds.size), dtype=bool)
    status = np.zeros((n, speeds.size), dtype="int8")
    messages = []
    for i in range(n):
        row = {k: float(points[k][i]) for k in uncertainty.parameters}
        failed = tuple(j for j, name in enumerate(uncertainty.failure_names)
                       if points[name][i] > 0.5)
        for j, w in enumerate(speeds):
            check_stop()
            try:
                linear = models.model(row, failed)
                g = growth_rate(linear, float(w)) if linear.has_multiblade_form else \
                    floquet_max_real(linear, float(w))
                cycles = equivalent_cycles(models.model(row, failed, linear=False), float(w))
                outcome = _ends_above(cycles, g > 1e-9 * w, d, b, coordinate)
                if outcome is None:
                    raise ArithmeticError("the cycles' stabilities do not alternate with "
                                          "amplitude (a cycle was missed by the search)")
                exceed[i, j] = outcome
            except (ModelError, ArithmeticError, np.linalg.LinAlgError) as exc:
                status[i, j] = 1
                messages.append(f"sample {i}, speed {w:g}: {type(exc).__name__}: {exc}")
    ests = [probability(exceed[status[:, j] == 0, j], confidence, interval)
            if (status[:, j] == 0).any() else None for j in range(speeds.size)]
    pick = (lambda a: np.array([np.nan if e is None else getattr(e, a) for e in ests]))
    st = Status.FAILED if messages else Status.SUCCESS
    msg = (f"{len(messages)} evaluations failed (first: {messages[0]})" if messages
           else st.message)
    return LimitCycleRisk(speeds=speeds, disturbance=d, bound=b, coordinate=coordinate,
                          inputs={k: np.asarray(v) for k, v in points.items()}, exceed=exceed,
                          sample_status=status, probability=pick("estimate"),
                          lower=pick("low"), upper=pick("high"), confidence=confidence,
                          status=st, message=msg)
