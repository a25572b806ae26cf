"""The basin threshold of any GroundModel: the smallest disturbance that leaves rest.

Where the rest state is linearly stable and a stable limit cycle coexists with
it, an unstable cycle separates the two basins (Tongue 1984, Fig. 12, for the
paper's model: :mod:`groundres.timedomain.threshold`). For any
:class:`~groundres.model.ground.GroundModel` (any fuselage, dissimilar blades,
nonlinear elements anywhere) :func:`ground_threshold` finds the size ``s*`` of
the smallest start ``s * direction`` whose motion reaches a cycle, by bisection
on ``log s`` (:func:`groundres.numerics.intervals.bisect_outcome`) with one
:func:`~groundres.timedomain.motion.simulate_ground` per step. A start's outcome is

``"rest"``
    the motion decayed (:attr:`Status.DECAYED`);
``"cycle"``
    it settled on a periodic or quasi-periodic motion, or grew without bound
    (:attr:`Status.DIVERGED`: no bounding cycle; the rest state was left all the
    same);
``"undecided"``
    the integration failed, or the motion did not settle (:attr:`Status.NOT_SETTLED`)
    and its course is not clear. A motion still going at the time cap is called
    by where it is heading: ``"rest"`` when the envelope of its second half decays
    significantly (rate below -4 standard errors) and its size (largest lag
    amplitude, or fuselage amplitude without blades) is below half that of the
    large start's cycle; ``"cycle"`` when the envelope grows significantly or its
    size has reached half the cycle's. Near a band edge the rest state is barely
    stable and a small start decays at 1 %/s: it would not reach the rest floor
    in any sensible time (hammond1974_failed at 308.3 rpm).

``direction`` maps coordinates to weights, in the units of
:func:`~groundres.timedomain.motion.ground_initial_state`: fuselage coordinates in
the model's units (m, rad), blade lag angles ``lag1..lagn`` in degrees, ``NAME_dot``
rates. A cyclic lag pattern ``lag_k = cos(2 pi (k - 1) / n)`` starts the motion
close to the regressive lag mode that drives ground resonance, so its threshold
is comparable with the unstable cycle's lag amplitude; a fuselage displacement
mostly excites the well-damped fuselage mode and needs a larger start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import ModelError
from ..model.ground import GroundModel, as_model
from ..model.units import rad_s_to_rpm
from ..status import Status
from ..numerics.intervals import bisect_outcome
from ..numerics.spectra import envelope
from ..validation import check_int, check_real
from .motion import dominant_coordinate, simulate_ground

__all__ = ["GroundThreshold", "ground_threshold", "start_outcome", "motion_size",
           "cyclic_lag_direction", "OUTCOMES"]

#: the outcomes of one start (module docstring)
OUTCOMES = ("rest", "cycle", "undecided")


def start_outcome(sim, reference: float | None = None) -> str:
    """``"rest"``, ``"cycle"`` or ``"undecided"`` of one simulation (module docstring).

    ``reference``: the size (:func:`motion_size`) of the cycle the large start
    reached, used to call a motion that did not settle.
    """
    if sim.status is Status.DECAYED:
        return "rest"
    if sim.status in (Status.PERIODIC, Status.QUASI_PERIODIC, Status.DIVERGED):
        return "cycle"
    if sim.status is not Status.NOT_SETTLED:
        return "undecided"
    size = motion_size(sim)
    near = reference is not None and size >= 0.5 * reference
    env = _late_envelope(sim)
    if env.success and env.rate < -4.0 * env.rate_error and not near:
        return "rest"
    if near or (env.success and env.rate > 4.0 * env.rate_error):
        return "cycle"
    return "undecided"


def motion_size(sim) -> float:
    """The largest blade lag amplitude of a simulation (its largest fuselage amplitude
    for a model without blades), over its final window."""
    if sim.lag_amplitudes.size:
        return sim.lag_amplitude
    return max(sim.amplitudes.values(), default=0.0)


def _late_envelope(sim):
    """Envelope fit of the fuselage coordinate that moves most, over the second half."""
    t, s = sim.t, sim.states
    j = dominant_coordinate(t, s, sim.model.n_body)
    half = t >= 0.5 * t[-1]
    return envelope(t[half], s[half, j])


def cyclic_lag_direction(n_blades: int) -> dict:
    """``{"lag1": 1, "lag2": cos(2 pi / n), ...}``: the blades displaced in a cyclic
    (whirling) pattern, unit peak angle (degrees in the start)."""
    n = check_int("n_blades", n_blades, 2)
    return {f"lag{k + 1}": round(math.cos(2.0 * math.pi * k / n), 15) for k in range(n)}


@dataclass(frozen=True)
class GroundThreshold:
    """The basin threshold at one speed (module docstring).

    Attributes
    ----------
    model : GroundModel
    speed : float
        Rotor speed (rad/s for an SI model, omega~ for a scaled one).
    direction : dict
        Coordinate -> weight of the start (lag angles in degrees).
    low, high : float
        The bracket asked for (sizes ``s``).
    lower, upper : float
        The final bracket: the largest size that came to rest and the smallest
        that reached a cycle (nan where not found).
    threshold : float
        Geometric mean of ``lower`` and ``upper`` (nan unless ``success``).
    starts : tuple of dict
        Every start simulated: ``size``, ``outcome``, ``status``, ``amplitudes``,
        ``lag_amplitude`` (rad), in the order run.
    cycle_amplitudes : dict
        Fuselage amplitudes of the cycle reached by ``upper``.
    cycle_lag_amplitude : float
        Its largest lag amplitude (rad).
    status : Status
        ``CONVERGED`` (bracket narrower than ``rel_tol``), ``NOT_FOUND`` (the
        ends of the bracket do not differ in outcome), ``MAX_ITERATIONS`` or
        ``FAILED`` (a start neither came to rest nor settled).
    message : str
    """

    model: GroundModel = field(repr=False)
    speed: float
    direction: dict
    low: float
    high: float
    lower: float
    upper: float
    threshold: float
    starts: tuple = field(repr=False)
    cycle_amplitudes: dict
    cycle_lag_amplitude: float
    status: Status
    message: str

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        out = {"speed": self.speed, "direction": dict(self.direction), "low": self.low,
               "high": self.high, "lower": self.lower, "upper": self.upper,
               "threshold": self.threshold, "cycle_amplitudes": dict(self.cycle_amplitudes),
               "cycle_lag_amplitude_rad": self.cycle_lag_amplitude,
               "cycle_lag_amplitude_deg": math.degrees(self.cycle_lag_amplitude),
               "starts": [dict(s) for s in self.starts], "status": self.status.code,
               "success": self.success, "message": self.message}
        if self.model.units == "SI":
            out["rpm"] = float(rad_s_to_rpm(self.speed))
        return out


def _check_direction(g: GroundModel, direction) -> dict:
    if direction is None:
        return {g.fuselage.names[0]: 1.0}
    if not isinstance(direction, dict) or not direction:
        raise ModelError(f"direction must be a non-empty dict coordinate -> weight, got "
                         f"{direction!r}")
    out = {str(k): check_real(f"direction {k}", v, -1e3, 1e3) for k, v in direction.items()}
    if not any(v != 0.0 for v in out.values()):
        raise ModelError("direction must have a nonzero weight")
    return out


def ground_threshold(model, speed: float, *, low: float, high: float, direction=None,
                     rel_tol: float = 0.02, max_iter: int = 40,
                     **simulate_options) -> GroundThreshold:
    """The smallest start ``s * direction`` whose motion reaches a limit cycle.

    Parameters
    ----------
    model : GroundModel or PaperForm
    speed : float
        Rotor speed (rad/s for an SI model, omega~ for a scaled one).
    low, high : float
        Sizes bracketing the threshold: ``low * direction`` must come to rest and
        ``high * direction`` reach a cycle (else ``NOT_FOUND``).
    direction : dict, optional
        Coordinate -> weight (module docstring); default a unit displacement of
        the first fuselage coordinate.
    rel_tol : float
        Stop when ``upper / lower - 1 < rel_tol``.
    max_iter : int
        Bisection steps at most.
    **simulate_options
        Passed to :func:`~groundres.timedomain.motion.simulate_ground`
        (``kinematics``, ``t_end``, ...).
    """
    g = as_model(model)
    w = check_real("speed", speed, 0.0, low_open=True)
    low = check_real("low", low, 0.0, low_open=True)
    high = check_real("high", high, low, low_open=True)
    rel_tol = check_real("rel_tol", rel_tol, 0.0, 1.0, low_open=True)
    max_iter = check_int("max_iter", max_iter, 1, 200)
    direction = _check_direction(g, direction)
    starts, sims = [], {}
    reference = [None]

    def run(s):
        sim = simulate_ground(g, w, init={k: s * v for k, v in direction.items()},
                              **simulate_options)
        out = start_outcome(sim, reference[0])
        starts.append({"size": s, "outcome": out, "status": sim.status.code,
                       "amplitudes": dict(sim.amplitudes),
                       "lag_amplitude": sim.lag_amplitude})
        sims[s] = sim
        return out

    high_end = run(high)                # first: its cycle's size calls unsettled starts
    if high_end == "cycle":
        reference[0] = motion_size(sims[high])
    ends = (run(low), high_end)
    if ends != ("rest", "cycle"):
        status, message = _bad_bracket(ends, low, high)
        return _result(g, w, direction, low, high, math.nan, math.nan, starts, None, status,
                       message)
    # one start per step: bisect log s (the threshold's scale is not known in advance)
    bis = bisect_outcome(lambda x, rows: [run(float(x[0]))], low, high, rtol=rel_tol,
                         max_iter=max_iter, outcomes=("rest", "cycle"), log=True)
    lo, hi, status = float(bis.lower[0]), float(bis.upper[0]), bis.statuses[0]
    if status is Status.FAILED:
        mid = float(bis.stopped_at[0])
        return _result(g, w, direction, low, high, lo, hi, starts, sims[hi], status,
                       f"the start of size {mid:.6g} did not settle ({sims[mid].message}); "
                       f"bracket [{lo:.6g}, {hi:.6g}]")
    message = (f"threshold bracketed to {100 * (hi / lo - 1):.2g} %" if status.success else
               f"{status.message}; bracket [{lo:.6g}, {hi:.6g}]")
    return _result(g, w, direction, low, high, lo, hi, starts, sims[hi], status, message)


def _bad_bracket(ends, low, high):
    if "undecided" in ends:
        which = low if ends[0] == "undecided" else high
        return Status.FAILED, f"the start of size {which:.6g} did not settle"
    if ends == ("cycle", "cycle"):
        return Status.NOT_FOUND, (f"already the smallest start ({low:.6g}) reaches a cycle: "
                                  f"no threshold above it")
    if ends == ("rest", "rest"):
        return Status.NOT_FOUND, (f"even the largest start ({high:.6g}) comes to rest: no "
                                  f"threshold below it")
    return Status.NOT_FOUND, (f"the small start ({low:.6g}) reaches a cycle and the large "
                              f"one ({high:.6g}) comes to rest")


def _result(g, w, direction, low, high, lo, hi, starts, sim_hi, status, message):
    ok = status.success
    return GroundThreshold(
        model=g, speed=float(w), direction=dict(direction), low=float(low), high=float(high),
        lower=float(lo), upper=float(hi), threshold=math.sqrt(lo * hi) if ok else math.nan,
        starts=tuple(starts),
        cycle_amplitudes={} if sim_hi is None else dict(sim_hi.amplitudes),
        cycle_lag_amplitude=math.nan if sim_hi is None else sim_hi.lag_amplitude,
        status=status, message=message)
