"""The probability of ground resonance when the model's parameters are uncertain.

:func:`reliability` draws ``n`` samples of the inputs of an
:class:`~groundres.studies.uncertainty.Uncertainty` (scrambled Sobol' or Monte
Carlo, :func:`groundres.numerics.sampling.sample`), finds each sample's
linear stability at every rotor speed and returns a :class:`ReliabilityResult`:

* the probability of linear instability at each speed, with a binomial
  confidence interval (Wilson or Clopper-Pearson; for QMC points the interval
  is that of independent points, usually conservative:
  :func:`~groundres.numerics.probability.probability`), and of instability
  "anywhere": at one or more of the speeds (not between them);
* the convergence of the "anywhere" estimate with the sample count;
* the convergence of every estimate with the sample count (the first N samples
  drawn, N = 16, 32, ... a power of two, and n): of "anywhere" and per speed;
* optionally (``limit_cycle``, a :class:`~groundres.studies.cycle_risk.LimitCycleBound`)
  the probability that a disturbance of a given size ends on a limit cycle above
  a bound (or grows without one), per speed, from each sample's limit cycles
  (the paper's polynomial or equivalent linearisation, chosen from the model):
  :class:`~groundres.studies.cycle_risk.LimitCycleRisk`;
* Sobol' indices (SALib, :func:`~groundres.numerics.sobol.sobol_indices`)
  of the peak growth rate over the range, for the continuous parameters of the
  intact rotor. The failure indicators are left out: Saltelli's design mixes
  columns, so a fraction of its ``N (d + 2)`` points would have failed dampers,
  each needing Floquet theory at every speed; the failures' effect is read
  from the probabilities themselves.

The stability of a sample: :mod:`groundres.studies.growth`; the limit-cycle question:
:mod:`groundres.studies.cycle_risk`; the netCDF layout: :mod:`groundres.studies.netcdf`.
The samples are drawn at once (reproducibly by seed) and computed in chunks,
resumable with an output file, on Dask with a client (:mod:`groundres.studies.chunks`).
"""

from __future__ import annotations

import dataclasses
import math
import os
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..numerics.probability import convergence, probability
from ..numerics.sampling import sample
from ..numerics.sobol import sobol_indices
from ..status import Status
from ..model.ground import as_model, model_speeds
from ..validation import check_bool, check_count, check_int, check_real, check_seed
from ..version import __version__
from .chunks import open_store, run_chunks
from .cluster import check_client
from .cycle_risk import (NEUTRAL, LimitCycleBound, LimitCycleRisk, check_limit_cycle,
                         limit_cycle_summary)
from .growth import SampleRun, compute_chunk, growth_rates
from .netcdf import reliability_dataset, statuses, write_netcdf
from .store import recomputed_message
from .uncertainty import SampledModels, Uncertainty

__all__ = ["ReliabilityResult", "reliability", "limit_cycle_risk", "check_sobol_samples",
           "MIN_SOBOL"]

#: default samples per chunk: the linear study; the limit-cycle study (sample-speeds)
_CHUNK, _CHUNK_LC = 1024, 32
#: most growth rates (samples x speeds) of one study, allocated at once (0.8 GB)
MAX_VALUES = 100_000_000
#: most worker threads of one study (reliability(threads=1e300) was taken)
MAX_THREADS = 1024


@dataclass(frozen=True, eq=False)
class ReliabilityResult:
    """The probability of linear instability against rotor speed (module docstring).

    Attributes
    ----------
    name : str
        The model's name.
    uncertainty : Uncertainty
    speeds : ndarray (k,)
        Rotor speeds in the model's unit: rad/s (SI) or omega~ (the paper's scaled units).
    units : str
    n, method, seed, confidence, interval
        The sampling and the interval asked for.
    inputs : dict[str, ndarray (n,)]
        Every sample's inputs (parameters, then failure indicators 0/1).
    growth : ndarray (n, k)
        Growth rate of each sample at each speed (NaN: not evaluated).
    sample_status : ndarray (n,) of Status
        ``SUCCESS``, ``FAILED`` (``sample_message`` says why) or ``INTERRUPTED`` (not
        computed); stored by name.
    probability, lower, upper : ndarray (k,)
        Probability of instability at each speed and its confidence interval,
        over the valid samples.
    anywhere : ProbabilityEstimate
        Probability of instability at one or more of ``speeds`` (a sample unstable
        only between two of them is not counted: the grid must resolve the bands).
    convergence : Convergence
        Of ``anywhere`` against the sample count.
    convergence_per_speed : Convergence
        Of ``probability`` against the sample count, (sizes, k).
    sobol : SobolIndices or None
        Of the peak growth rate (intact rotor, continuous parameters).
    limit_cycle : LimitCycleRisk or None
        The limit-cycle question's answer when it was asked.
    stability_method : str
        The linear method of the samples' stability: ``"multiblade"`` (identical blades),
        ``"floquet"``, or ``"multiblade, floquet where a damper failed"`` (``method`` is the
        sampling's).
    status : Status
        ``SUCCESS``; ``FAILED`` when some samples (or limit-cycle evaluations)
        could not be evaluated (then the probabilities are over the others; see
        ``message``).
    """

    name: str
    uncertainty: Uncertainty
    speeds: np.ndarray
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
    fingerprint: str = ""
    stability_method: str = "multiblade"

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
        return {"name": self.name, "units": self.units, "speeds": self.speeds.tolist(),
                "probability_unstable": self.probability.tolist(),
                "confidence_interval": {"lower": self.lower.tolist(),
                                        "upper": self.upper.tolist()},
                "confidence": self.confidence, "interval": self.interval,
                "probability_unstable_anywhere": self.anywhere.to_dict(),
                "convergence": self.convergence.rows(),
                "convergence_per_speed": self.convergence_per_speed.to_dict(),
                "samples": self.n,
                "failed_samples": int((self.sample_status == Status.FAILED).sum()),
                "method": self.method, "stability_method": self.stability_method,
                "seed": self.seed, "sobol": sobol,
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
        variables ``long_name`` (:func:`groundres.studies.netcdf.reliability_dataset`;
        docs/reliability.md lists them)."""
        return reliability_dataset(self)

    def to_netcdf(self, path) -> str:
        """Write :meth:`to_dataset` to ``path`` (through a temporary file: atomic)."""
        return write_netcdf(self.to_dataset(), path)


# -- the run --------------------------------------------------------------------------------

def reliability(model, uncertainty: Uncertainty, speeds=None, *, rpm=None,
                samples: int | None = None,
                method: str | None = None, seed=None, confidence: float = 0.95,
                interval: str = "wilson", sobol_samples: int = 256, out=None, client=None,
                chunk_size: int | None = None, threads: int | None = None,
                overwrite: bool = False,
                limit_cycle: "LimitCycleBound | None" = None) -> ReliabilityResult:
    """The probability of linear instability at each speed (module docstring).

    Parameters
    ----------
    model : GroundModel
        The model (:func:`groundres.load_model`); the uncertain parameters are its
        ``parameters``.
    uncertainty : Uncertainty
        :func:`groundres.studies.uncertainty.read_uncertainty`.
    speeds : array_like
        Rotor speeds in the model's unit (rad/s for a helicopter, omega~ for the paper's
        scaled model).
    rpm : array_like, optional
        Instead of ``speeds``, for a model in SI units.
    samples, method, seed
        Default: the uncertainty's (1024 samples, ``"qmc"``); ``seed`` None draws
        fresh entropy, not allowed with ``out`` (a resumed run must draw the same
        samples).
    confidence, interval
        Of the binomial intervals.
    sobol_samples : int
        Base sample count N of the Sobol' indices: 0 (none) or >= 16 (:data:`MIN_SOBOL`).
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
        bound (:class:`~groundres.studies.cycle_risk.LimitCycleRisk`; per sample and
        speed about 20 ms by harmonic balance, 0.5 s by equivalent linearisation,
        milliseconds by the paper's polynomial).
    """
    t0 = time.perf_counter()
    if not isinstance(uncertainty, Uncertainty):
        raise ModelError(f"uncertainty must be an Uncertainty (from read_uncertainty), got "
                         f"{type(uncertainty).__name__}")
    if limit_cycle is not None and not isinstance(limit_cycle, LimitCycleBound):
        raise ModelError(f"limit_cycle must be a LimitCycleBound (disturbance, bound, "
                         f"coordinate, method), got {type(limit_cycle).__name__} "
                         f"{limit_cycle!r}"[:200])
    n = check_count("samples", (uncertainty.samples or 1024) if samples is None else samples,
                    1, MAX_VALUES)          # 10**400 was printed whole, twice, in one line
    method = uncertainty.method if method is None else method
    seed = uncertainty.seed if seed is None else check_seed("seed", seed)
    threads = None if threads is None else check_count("threads", threads, 1, MAX_THREADS)
    confidence = check_real("confidence", confidence, 0.0, 1.0, low_open=True, high_open=True)
    sobol_samples = check_sobol_samples(sobol_samples)
    speeds = np.sort(model_speeds(as_model(model), speeds, rpm, name="speeds", distinct=True))
    overwrite = check_bool("overwrite", overwrite)
    client = check_client(client)
    if n * speeds.size > MAX_VALUES:
        raise ModelError(f"samples x speeds must be at most {MAX_VALUES} (8 bytes each), got "
                         f"{n} x {speeds.size} = {n * speeds.size}: run fewer samples or "
                         f"speeds, or several studies")
    if sobol_samples > MAX_VALUES // 64:
        raise ModelError(f"sobol_samples must be at most {MAX_VALUES // 64}, got "
                         f"{sobol_samples}")
    default = _CHUNK if limit_cycle is None else math.ceil(_CHUNK_LC / speeds.size)
    chunk_size = check_int("chunk_size", default if chunk_size is None else chunk_size, 1)
    if out is not None and seed is None:
        raise ModelError("seed must be given with an output file (a resumed run must draw "
                         "the same samples), got None")
    models = SampledModels(model, uncertainty)
    if limit_cycle is not None:
        limit_cycle = check_limit_cycle(models, limit_cycle)
    points = sample(uncertainty.distributions(), n, method, seed=seed)
    run = SampleRun(models, points, speeds, chunk_size, limit_cycle)
    fingerprint = run.fingerprint(n, method, seed)
    store, _ = open_store(out, {"fingerprint": fingerprint, "kind": "reliability",
                                "groundres_version": __version__}, overwrite)
    done = set(store.done()) if store is not None else set()
    todo = [c for c in range(run.n_chunks) if c not in done]

    def here(c):
        return compute_chunk(models, *run.inputs(c), speeds, cache=run.cache,
                             threads=threads or os.cpu_count() or 1, limit_cycle=limit_cycle)

    computed = run_chunks(todo, here, store=store, client=client, task=dict(
        function=compute_chunk, payload=models, args=lambda c: (*run.inputs(c), speeds),
        kwargs={"limit_cycle": limit_cycle}))
    arrays = run.assemble(({c: store.read(c) for c in done} if store is not None else {})
                          | computed)
    result = _summarise(model, uncertainty, models, speeds, points, arrays,
                        dict(n=n, method=method, seed=seed, confidence=confidence,
                             interval=interval, sobol_samples=sobol_samples, threads=threads,
                             limit_cycle=limit_cycle))
    recomputed = store.recomputed if store else {}
    result = dataclasses.replace(
        result, elapsed=time.perf_counter() - t0, computed_chunks=len(todo),
        skipped_chunks=len(done), out=None if out is None else os.fspath(out),
        recomputed_chunks=len(recomputed), store_message=recomputed_message(recomputed),
        fingerprint=fingerprint)
    if out is not None:
        result.to_netcdf(out)
    return result


#: the least base count of the Sobol' indices: below it the estimates and their bootstrap
#: intervals mean nothing (hammond1974 with three parameters: N = 2 gave a first-order index
#: of 2.25 +- 0.15, N = 3 first 1.95 above total 1.79; N = 16 gives 1.10 +- 0.71, N = 1024
#: 0.996 +- 0.087)
MIN_SOBOL = 16


def check_sobol_samples(n, name: str = "sobol_samples") -> int:
    """``n`` as a base count of the Sobol' indices: 0 (none) or an integer >= MIN_SOBOL."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0 or \
            0 < n < MIN_SOBOL:
        raise ModelError(f"{name} must be 0 (no Sobol' indices) or an integer >= {MIN_SOBOL} "
                         f"(a power of two preferred; fewer samples give indices and "
                         f"intervals that mean nothing), got {n!r}")
    return int(n)


def _summarise(model, uncertainty, models, speeds, points, arrays, opts):
    growth, status, message = arrays["growth"], arrays["status"], arrays["message"]
    valid = status == Status.SUCCESS.code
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
    risk = None if opts["limit_cycle"] is None else limit_cycle_summary(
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
    intact = "multiblade" if models.base.has_multiblade_form else "floquet"
    failures = uncertainty.failure_probability
    return ReliabilityResult(
        stability_method=intact if intact == "floquet" or not failures else
        "multiblade, floquet where a damper failed",
        name=model.name, uncertainty=uncertainty, speeds=speeds, units=models.units,
        n=opts["n"], method=opts["method"], seed=opts["seed"], confidence=opts["confidence"],
        interval=opts["interval"], inputs={k: np.asarray(v) for k, v in points.items()},
        growth=growth, sample_status=statuses(status),
        sample_message=np.asarray(message, dtype=str),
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
    if not models.base.has_multiblade_form:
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


# Here, not in cycle_risk: it runs reliability(), whose chunks ask cycle_risk for each
# sample's outcome (cycle_risk importing this module would close an import loop).
def limit_cycle_risk(model, uncertainty: Uncertainty, speeds=None, *, rpm=None,
                     disturbance: float, bound: float, coordinate: str = "x",
                     cycle_method: str = "auto",
                     samples: int = 16, method: str | None = None,
                     seed=None, confidence: float = 0.95, interval: str = "wilson",
                     **run) -> LimitCycleRisk:
    """Probability that a disturbance of size ``disturbance`` ends above ``bound``.

    :func:`reliability` with ``limit_cycle=LimitCycleBound(disturbance, bound,
    coordinate, cycle_method)`` (``run``: its ``out``, ``client``, ``chunk_size``, ...)
    and without Sobol' indices: for each sample and speed, the zero state's linear
    stability and every limit cycle (the paper's polynomial, milliseconds; harmonic
    balance, about 20 ms; equivalent linearisation, about 0.5 s; default 16 samples), by the rule
    of :func:`groundres.studies.cycle_risk._ends_above`. A one-mode estimate of the
    cycles, not a time simulation.

    Parameters
    ----------
    disturbance, bound : float
        Amplitudes of the fuselage ``coordinate`` (m or rad; the paper's scaled
        units for a nondimensional model), > 0.
    coordinate : str
        A fuselage coordinate name (``"x"``, ``"y"``, ...).
    speeds, rpm
        As :func:`reliability`.
    """
    question = LimitCycleBound(disturbance, bound, coordinate, cycle_method)
    res = reliability(model, uncertainty, speeds, rpm=rpm,
                      samples=check_int("samples", samples, 1),
                      method=method, seed=seed, confidence=confidence, interval=interval,
                      sobol_samples=0, limit_cycle=question, **run)
    return res.limit_cycle
