"""Whether a disturbance ends on a limit cycle above a bound, with uncertain parameters.

The question (:class:`LimitCycleBound`: a disturbance of amplitude ``d`` of a fuselage
coordinate, a bound on the amplitude it may end at), its answer for one sample at each
speed from the sample's limit cycles
(:func:`groundres.nonlinear.limit_cycles.limit_cycles`, the method chosen from the
model: :func:`limit_cycle_outcomes`, the rule in :func:`_ends_above`) and over all
samples (:class:`LimitCycleRisk`: the probability per speed, its interval and
convergence table). The samples are drawn and run by
:func:`groundres.studies.reliability.reliability` (with ``limit_cycle=``), whose
:func:`~groundres.studies.reliability.limit_cycle_risk` asks only this question.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.units import coordinate_unit
from ..numerics.interrupt import check_stop
from ..numerics.probability import convergence, probability
from ..status import Status
from ..validation import check_real
from .netcdf import FLAGS, NOT_COMPUTED, estimate_variables, interval_names, variable
from .uncertainty import SampledModels

__all__ = ["LimitCycleBound", "LimitCycleRisk", "NEUTRAL", "sample_cycles"]

#: a growth rate above ``NEUTRAL * W`` is unstable (round-off of a neutral mode is below)
NEUTRAL = 1e-9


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
    method : str
        Of :func:`~groundres.nonlinear.limit_cycles.limit_cycles`: ``"auto"`` (the
        paper's polynomial where the model has the paper's form, else harmonic balance;
        resolved by :func:`check_limit_cycle`), ``"polynomial"``, ``"hb"``
        (:func:`sample_cycles`), ``"el"``.
    """

    disturbance: float
    bound: float
    coordinate: str = "x"
    method: str = "auto"

    def __post_init__(self):
        object.__setattr__(self, "disturbance",
                           check_real("disturbance", self.disturbance, 0.0, low_open=True))
        object.__setattr__(self, "bound", check_real("bound", self.bound, 0.0, low_open=True))
        if not isinstance(self.coordinate, str):
            raise ModelError(f"coordinate must be a fuselage coordinate name, got "
                             f"{self.coordinate!r}")


@dataclass(frozen=True, eq=False)
class LimitCycleRisk:
    """Probability that a disturbance of a given size ends on a limit cycle above a bound.

    The one-mode estimate of the limit cycles (:func:`_ends_above`) by ``method``, per
    speed. ``exceed`` (n, k) is the event per sample and speed, ``sample_status`` (n, k)
    its Status (``SUCCESS``, ``FAILED`` with ``sample_message``, ``INTERRUPTED`` not
    computed); ``probability``, ``lower``,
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
    method: str = "el"

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        unit = coordinate_unit(self.coordinate, self.units == "SI")
        return {"speed": self.speeds.tolist(), "disturbance": self.disturbance,
                "bound": self.bound, "coordinate": self.coordinate, "unit": unit,
                "method": self.method, "samples": int(self.exceed.shape[0]),
                "evaluated": (self.sample_status == Status.SUCCESS).sum(axis=0).tolist(),
                "probability": self.probability.tolist(),
                "confidence_interval": {"lower": self.lower.tolist(),
                                        "upper": self.upper.tolist()},
                "convergence": None if self.convergence is None else self.convergence.to_dict(),
                "status": self.status.code, "message": self.message}

    def variables(self, si: bool) -> dict:
        """The netCDF variables of
        :meth:`~groundres.studies.reliability.ReliabilityResult.to_dataset`."""
        unit = coordinate_unit(self.coordinate, si)
        what = (f"probability that a disturbance of {self.disturbance:g} {unit} in "
                f"{self.coordinate} ends on a limit cycle above {self.bound:g} {unit} "
                f"(limit cycles by {self.method})")
        conv, c = self.convergence, self.confidence
        code = np.where(self.sample_status == Status.SUCCESS, self.exceed.astype("int8"),
                        -1).astype("int8")
        out = {"limit_cycle_disturbance": variable((), self.disturbance, unit, f"amplitude of "
                                                   f"the {self.coordinate} disturbance"),
               "limit_cycle_bound": variable((), self.bound, unit, f"bound on the "
                                                   f"{self.coordinate} limit-cycle amplitude"),
               "limit_cycle_exceeds": variable(("sample", "speed"), code, "1", what + ", per "
                                               "sample (-1 not evaluated, 0 no, 1 yes)",
                                               flag_meanings="not_evaluated no yes", **FLAGS),
               "limit_cycle_message": variable("sample", self.sample_message.astype(object),
                                               None, "why a limit-cycle evaluation failed "
                                                     "(empty: none)")}
        out |= estimate_variables(("probability_limit_cycle", "limit_cycle_ci_lower",
                                   "limit_cycle_ci_upper"), what, "speed", self.probability,
                                  self.lower, self.upper, c)
        out |= estimate_variables(interval_names("convergence_limit_cycle"), what + ", over the "
                                  "first N samples", ("size", "speed"), conv.estimates,
                                  conv.low, conv.high, c)
        return out


def limit_cycle_outcomes(models, row, failed, speeds, unstable, question, cache=None):
    """One sample's :func:`_ends_above` at each speed: ``(exceed (k,) int8, message)``.

    ``row`` holds the sample's parameter values, ``failed`` its failed dampers and
    ``unstable`` (k,) whether its state at rest is linearly unstable at each speed;
    ``cache`` (a dict kept over the samples of a run) holds the reference cycles of
    :func:`sample_cycles`.
    """
    exceed, message = np.full(len(speeds), -1, dtype="int8"), ""
    try:
        model = models.model(row, failed, linear=False)
    except ModelError as exc:
        return exceed, f"ModelError: {exc}"[:500]
    for j, w in enumerate(speeds):
        check_stop()
        try:
            cycles = sample_cycles(models, model, row, tuple(failed), float(w),
                                   bool(unstable[j]), question.method,
                                   {} if cache is None else cache)
            outcome = _ends_above(cycles, unstable[j], question.disturbance,
                                  question.bound, question.coordinate)
            if outcome is None:
                raise ArithmeticError("the cycles' stabilities do not alternate with "
                                      "amplitude (a cycle was missed by the search)")
            exceed[j] = outcome
        except (ModelError, ArithmeticError, np.linalg.LinAlgError) as exc:
            message = message or f"speed {w:g}: {type(exc).__name__}: {exc}"[:500]
    return exceed, message


def sample_cycles(models, model, row: dict, failed: tuple, speed: float, unstable: bool,
                  method: str, cache: dict) -> tuple:
    """The limit cycles of one sample's ``model`` (parameter values ``row``) at ``speed``,
    as LimitCycle objects.

    With harmonic balance a sample is a small change of the samples solved before it: the
    model at the medians (with the same failed dampers), whose cycles at this speed the full
    search finds once per run (equivalent-linearisation seeds, the branch truncation), and
    every sample solved since. The cycles of the nearest of them (parameters relative to
    the medians) seed one solve each, 10 to 50 times cheaper than the search. The search
    runs for the sample itself when the shortcut could miss a cycle: the reference has no
    cycle here, its state at rest is not as stable as the sample's, a seed fails, or two
    seeds land on one cycle. Other methods: :func:`~groundres.nonlinear.limit_cycles.
    limit_cycles` itself.
    """
    from ..nonlinear.limit_cycles import from_harmonic, limit_cycles

    if method != "hb":
        return limit_cycles(model, speed, method=method).cycles
    from ..linear.bands import growth_rate
    from ..nonlinear.branches import BRANCH_HARMONICS
    from ..nonlinear.harmonic import HarmonicSolver
    from ..nonlinear.harmonic_cycles import harmonic_cycles
    from ..nonlinear.harmonic_model import harmonic_route

    h = BRANCH_HARMONICS[harmonic_route(model)]
    medians = models.uncertainty.medians
    key = ("limit-cycle reference", failed, speed)
    if key not in cache:
        ref = models.model(medians, failed, linear=False)
        rest = growth_rate(models.model(medians, failed), speed) > NEUTRAL * speed
        template = HarmonicSolver(ref)
        found = harmonic_cycles(ref, speed, harmonics=h, tol=None, solver=template)
        cache[key] = (rest, _Solved(np.ones(len(medians)),
                                    found.cycles if found.success else ()), template)
    rest, solved, template = cache[key]
    # the sample's equations: the reference's structure, the sample's numbers
    solver = HarmonicSolver(model, template=template)
    z = np.array([row[k] / medians[k] if medians[k] else row[k] for k in medians], dtype=float)
    seeds = solved.nearest(z)
    if solved.cycles[0] and rest == unstable:
        res = harmonic_cycles(model, speed, harmonics=h, tol=None, seeds=seeds,
                              solver=solver)
        if not res.failed and len(res.cycles) == len(seeds):
            solved.add(z, res.cycles)
            return tuple(from_harmonic(c, speed) for c in res.cycles)
    found = harmonic_cycles(model, speed, harmonics=h, tol=None, solver=solver)
    return tuple(from_harmonic(c, speed) for c in found.cycles)


class _Solved:
    """The samples solved so far at one speed and failure pattern: their parameters
    (relative to the medians) in an array that doubles when full, and their cycles; the
    nearest is one vectorised distance (a sample's search was a Python loop over every
    earlier sample: quadratic in the run)."""

    def __init__(self, z, cycles):
        self.points = np.empty((64, z.size))
        self.points[0] = z
        self.cycles = [cycles]

    def __len__(self):
        return len(self.cycles)

    def nearest(self, z):
        pts = self.points[:len(self.cycles)]
        return self.cycles[int(np.argmin(np.sum((pts - z) ** 2, axis=1)))]

    def add(self, z, cycles):
        n = len(self.cycles)
        if n == self.points.shape[0]:
            self.points = np.concatenate([self.points, np.empty_like(self.points)])
        self.points[n] = z
        self.cycles.append(cycles)


def check_limit_cycle(models: SampledModels, question: LimitCycleBound) -> LimitCycleBound:
    """The question with its method resolved for the model at the medians; ModelError for
    a question the model cannot answer (an unknown coordinate, no nonlinear element, a
    method that does not apply)."""
    from ..nonlinear.limit_cycles import methods_for

    names = list(models.base.fuselage.names)
    if question.coordinate not in names:
        raise ModelError(f"coordinate must be one of {names}, got {question.coordinate!r}")
    medians = models.uncertainty.medians
    model = models.model(medians, linear=False)
    if not model.elements:
        raise ModelError("the limit-cycle risk needs a model with nonlinear elements; this "
                         "one is linear (its probability of a large response is that of "
                         "instability)")
    available = methods_for(model)
    if models.uncertainty.failure_probability > 0.0:
        # a sample with a failed lag damper has dissimilar blades, so no paper form: the
        # run's one method must apply to it too (auto took the polynomial route from the
        # intact medians, and every sample with a failure was a failed evaluation)
        failed = models.model(medians, failed=(0,), linear=False)
        available = [m for m in available if m in methods_for(failed)]
    method = available[0] if question.method == "auto" else question.method
    if method not in available:
        raise ModelError(f"method {method!r} does not apply to {model.name!r}; use one of "
                         f"{', '.join(available)}")
    return dataclasses.replace(question, method=method)


def limit_cycle_summary(speeds, question, points, arrays, valid, units, level
                        ) -> LimitCycleRisk:
    """The :class:`LimitCycleRisk` of the assembled chunks (``exceed``, ``lc_message``)."""
    exceed = arrays["exceed"]
    ok = exceed >= 0
    status = np.where(ok, Status.SUCCESS, np.where(valid[:, None], Status.FAILED,
                                                   NOT_COMPUTED)).astype(object)
    ests = [probability(exceed[ok[:, j], j] == 1, **level) if ok[:, j].any() else None
            for j in range(speeds.size)]
    pick = (lambda a: np.array([np.nan if e is None else getattr(e, a) for e in ests]))
    bad = status == Status.FAILED
    failed = np.flatnonzero(bad.any(axis=1))
    st, msg = Status.SUCCESS, Status.SUCCESS.message
    if failed.size:
        first = arrays["lc_message"][failed[0]]
        st = Status.FAILED
        msg = (f"{int(bad.sum())} of {status.size} limit-cycle evaluations failed "
               f"(first: sample {failed[0]}, {first}); that probability is over the others")
    return LimitCycleRisk(speeds=speeds, disturbance=question.disturbance, bound=question.bound,
                          coordinate=question.coordinate,
                          inputs={k: np.asarray(v) for k, v in points.items()},
                          exceed=exceed == 1, sample_status=status, probability=pick("estimate"),
                          lower=pick("low"), upper=pick("high"),
                          confidence=level["confidence"], status=st, message=msg,
                          convergence=convergence(exceed == 1, valid=ok, **level),
                          sample_message=np.asarray(arrays["lc_message"], dtype=str),
                          units=units, method=question.method)


def _ends_above(cycles, unstable_at_rest: bool, d: float, bound: float, coordinate: str):
    """The outcome of a disturbance of amplitude ``d`` among the limit ``cycles``.

    Along the amplitude of the mode the cycles alternate in stability; the state
    at rest counts as a stable (or, linearly unstable, an unstable) cycle of
    amplitude 0. Below ``d`` the nearest cycle decides: a stable one attracts the
    motion (it ends there), an unstable one repels it to the next stable cycle
    above ``d``; no stable cycle above: the motion grows without bound.
    """
    amp = [(0.0, not unstable_at_rest)] + sorted(
        (c.amplitudes[coordinate], c.stable) for c in cycles)
    if any(a[1] == b[1] for a, b in zip(amp, amp[1:])):
        return None                  # the stabilities do not alternate: a cycle was missed
    below = [a for a in amp if a[0] <= d][-1]
    if below[1]:
        return below[0] > bound
    above = [a for a, stable in amp if a > d and stable]
    return not above or above[0] > bound
