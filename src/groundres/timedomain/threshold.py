"""The basin threshold: how large a disturbance must be to leave rest for a limit cycle.

Where the rest state is stable and a stable limit cycle coexists with it, an unstable cycle
separates the two basins (Tongue 1984, Fig. 12, right branch: "a progressively smaller
perturbation to the system is required to drive the oscillation amplitude from zero, through
the unstable locus and to the stable, high amplitude solution locus"). :func:`basin_threshold`
finds the size ``s*`` of the smallest start ``s * direction`` whose motion reaches a cycle,
by bisection (:func:`groundres.numerics.intervals.bisect_outcome`), at each speed. The start's
:class:`Outcome` is ``REST``, ``CYCLE`` (a stable cycle reached, or growth without bound:
rest was left all the same), ``UNDECIDED`` or ``FAILED``.

``direction``
    ``"cycle"``: the lowest unstable limit cycle below a stable one
    (:func:`coexisting_pair`, cycles of :func:`~groundres.nonlinear.limit_cycles.limit_cycles`):
    its own state at t = 0, so that ``s* ~ 1`` and the critical amplitude is ``s*`` times
    its amplitude; or a dict coordinate -> weight in the units of
    :func:`~groundres.timedomain.simulate.initial_state` (fuselage coordinates in model
    units, ``lag1..lagn`` in degrees, ``NAME_dot`` rates). :func:`cyclic_lag_direction`
    starts the blades in the whirling pattern of the regressive lag mode that drives ground
    resonance; a fuselage displacement mostly excites the well-damped fuselage mode.

Two methods (``method``):

``"batch"``
    For a model of the paper's form: every start of a bisection step, over all speeds, is
    one batch of the paper's Eqs. (21)-(23) (:func:`~groundres.timedomain.kernel.integrate_batch`,
    ``t_end`` 1500 tau, extended 3 times while undecided: a start near the boundary lingers
    by the unstable cycle for ``log(1 / distance) / log(mu)``); a start decays when the
    fuselage motion over the last 30 tau is below half the unstable cycle's amplitude and
    reaches the cycle above the geometric mean of the pair's amplitudes. Linear bisection of
    the scale to ``rel_tol`` (default 1e-3); the threshold is the bracket's midpoint.
``"simulate"``
    Any model: one :func:`~groundres.timedomain.simulate.simulate` per start, its steady
    state the outcome (:func:`start_outcome`); bisection of ``log s`` to ``rel_tol``
    (default 0.02), the threshold the bracket's geometric mean.

With no bracket given (``low``, ``high``) it is ``(0.5, 2)`` times the unstable cycle's size
along the direction (its scale for ``"cycle"``), widened (the upper end doubled, the lower
halved, up to 7 times) until its ends differ; a given bracket is used as it is (NOT_FOUND
when its ends do not differ).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel, as_model, model_speeds
from ..model.units import rad_s_to_rpm
from ..numerics.intervals import bisect_outcome
from ..numerics.spectra import envelope
from ..status import RowsOutcome, Status
from ..validation import check_int, check_options, check_real
from .forms import Form, paper_applies, paper_coordinates
from .steady import dominant_coordinate

__all__ = ["Outcome", "BasinThreshold", "ThresholdRow", "basin_threshold", "start_outcome",
           "coexisting_pair", "cyclic_lag_direction", "motion_size"]


class Outcome(enum.Enum):
    """Where one start ended (module docstring)."""

    REST = "rest"
    CYCLE = "cycle"
    UNDECIDED = "undecided"
    FAILED = "failed"


@dataclass(frozen=True)
class ThresholdRow:
    """The threshold at one speed.

    ``lower``, ``upper``: the final bracket (the largest size that came to rest, the
    smallest that reached a cycle; NaN where not found); ``threshold`` its midpoint
    (geometric for ``"simulate"``; NaN unless ``success``); ``critical_amplitude`` the first
    fuselage coordinate's amplitude in the critical start; ``unstable_amplitude``,
    ``stable_amplitude`` the coexisting cycles' (NaN where not sought); ``starts`` every start
    run (size, outcome, and for ``"simulate"`` status, amplitudes, lag amplitude);
    ``cycle_amplitudes``, ``cycle_lag_amplitude`` the cycle the upper start reached
    (``"simulate"``); ``status`` ``CONVERGED``, ``NOT_APPLICABLE`` (no unstable cycle below a
    stable one, for a direction or a bracket that needs one), ``NOT_FOUND`` (the bracket's
    ends do not differ), ``MAX_ITERATIONS`` or ``FAILED``.
    """

    speed: float
    lower: float
    upper: float
    threshold: float
    critical_amplitude: float
    unstable_amplitude: float
    stable_amplitude: float
    starts: tuple = field(repr=False)
    cycle_amplitudes: dict = field(repr=False)
    cycle_lag_amplitude: float
    status: Status
    message: str

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self, si: bool = False) -> dict:
        out = {k: getattr(self, k) for k in ("speed", "lower", "upper", "threshold",
                                             "critical_amplitude", "unstable_amplitude",
                                             "stable_amplitude", "cycle_lag_amplitude")}
        out = {k: (v if math.isfinite(v) else None) for k, v in out.items()}
        out |= {"cycle_amplitudes": dict(self.cycle_amplitudes),
                "starts": [dict(s) for s in self.starts], "status": self.status.code,
                "success": self.success, "message": self.message}
        if si:
            out["rpm"] = float(rad_s_to_rpm(self.speed))
        return out


@dataclass(frozen=True)
class BasinThreshold(RowsOutcome):
    """The basin threshold at each speed (one :class:`ThresholdRow` a speed)."""

    model: GroundModel = field(repr=False)
    speeds: np.ndarray
    direction: object
    method: str
    rows: tuple

    @property
    def statuses(self) -> tuple:
        return tuple(r.status for r in self.rows)

    @property
    def messages(self) -> tuple:
        return tuple(r.message for r in self.rows)

    def row_label(self, i: int) -> str:
        return f"speed {self.speeds[i]:.6g}"

    def column(self, name: str) -> np.ndarray:
        """One field of every row, as an array (``"threshold"``, ``"lower"``, ...)."""
        return np.array([getattr(r, name) for r in self.rows], dtype=float)

    @property
    def threshold(self) -> np.ndarray:
        return self.column("threshold")

    @property
    def critical_amplitude(self) -> np.ndarray:
        return self.column("critical_amplitude")

    def to_dict(self) -> dict:
        si = self.model.units == "SI"
        return {"model": self.model.name, "method": self.method,
                "direction": self.direction, "speeds": self.speeds.tolist(),
                "rows": [r.to_dict(si) for r in self.rows], "status": self.status.code,
                "success": self.success, "message": self.message}


# -- outcomes of one start -------------------------------------------------------------------
def start_outcome(sim, reference: float | None = None) -> Outcome:
    """The outcome of one simulation.

    ``REST`` decayed, ``CYCLE`` periodic, quasi-periodic or diverged, ``UNDECIDED`` when the
    integration failed or the motion did not settle and its course is not clear. A motion
    still going at the time cap is called by where it is heading: ``REST`` when the envelope
    of its second half decays significantly (rate below -4 standard errors) and its size
    (:func:`motion_size`) is below half ``reference`` (the large start's cycle), ``CYCLE``
    when the envelope grows significantly or its size has reached half the cycle's. Near a
    band edge the rest state is barely stable and a small start decays at 1 %/s: it would
    not reach the rest floor in any sensible time (hammond1974_failed at 308.3 rpm).
    """
    if sim.status is Status.DECAYED:
        return Outcome.REST
    if sim.status in (Status.PERIODIC, Status.QUASI_PERIODIC, Status.DIVERGED):
        return Outcome.CYCLE
    if sim.status is not Status.NOT_SETTLED:
        return Outcome.UNDECIDED
    near = reference is not None and motion_size(sim) >= 0.5 * reference
    half = sim.t >= 0.5 * sim.t[-1]
    j = dominant_coordinate(sim.t, sim.states, sim.model.n_body)
    env = envelope(sim.t[half], sim.states[half, j])
    if env.success and env.rate < -4.0 * env.rate_error and not near:
        return Outcome.REST
    if near or (env.success and env.rate > 4.0 * env.rate_error):
        return Outcome.CYCLE
    return Outcome.UNDECIDED


def motion_size(sim) -> float:
    """The largest blade lag amplitude of a simulation (its largest fuselage amplitude for a
    model without blades), over its final window."""
    if sim.lag_amplitudes.size and np.all(np.isfinite(sim.lag_amplitudes)):
        return sim.lag_amplitude
    return max(sim.amplitudes.values(), default=0.0)


def coexisting_pair(cycles):
    """(lowest unstable cycle, nearest stable cycle above it) among ``cycles`` (one speed,
    ascending amplitude), or None.

    The nearest, not the largest: the lowest unstable cycle bounds the basin of rest, and a
    start just beyond it ends on the next stable cycle up; a larger stable cycle lies behind
    a further unstable one (on tongue1984, 300 speeds over omega~ = 0.5 to 8, at most one
    stable cycle lies above the lowest unstable one).
    """
    cycles = sorted(cycles, key=lambda c: max(c.amplitudes.values()))
    for i, c in enumerate(cycles):
        if not c.stable:
            above = [d for d in cycles[i + 1:] if d.stable]
            if above:
                return c, above[0]
    return None


def cyclic_lag_direction(n_blades: int) -> dict:
    """``{"lag1": 1, "lag2": cos(2 pi / n), ...}``: the blades displaced in a cyclic
    (whirling) pattern, unit peak angle (degrees in the start)."""
    n = check_int("n_blades", n_blades, 2)
    return {f"lag{k + 1}": round(math.cos(2.0 * math.pi * k / n), 15) for k in range(n)}


# -- the two methods ---------------------------------------------------------------------------
class _Simulations:
    """One simulate per start; outcomes by :func:`start_outcome`."""

    def __init__(self, g, speeds, units, options):
        self.g, self.speeds, self.units, self.options = g, speeds, units, options
        self.reference = [None] * speeds.size
        self.starts = [[] for _ in speeds]
        self.sims = [{} for _ in speeds]

    def run(self, sizes, rows):
        from .simulate import simulate

        out = []
        for s, i in zip(sizes, rows):
            sim = simulate(self.g, float(self.speeds[i]), init=float(s) * self.units[i],
                           **self.options)
            o = start_outcome(sim, self.reference[i])
            self.starts[i].append({"size": float(s), "outcome": o.value,
                                   "status": sim.status.code, "amplitudes": dict(sim.amplitudes),
                                   "lag_amplitude": sim.lag_amplitude})
            self.sims[i][float(s)] = sim
            if self.reference[i] is None and o is Outcome.CYCLE:
                self.reference[i] = motion_size(sim)   # the large start's cycle, run first
            out.append(o)
        return out

    def reached(self, i, size):
        sim = self.sims[i].get(float(size))
        return ({}, math.nan) if sim is None else (dict(sim.amplitudes), sim.lag_amplitude)


class _Batch:
    """The paper's Eqs. (21)-(23), every start of a step in one batch (module docstring)."""

    def __init__(self, g, speeds, units, pairs, t_end, decay_fraction=0.5, extensions=3):
        from .equations import mbc_params

        p0 = g.reference_frequency
        self.form = [Form("paper", g, mbc_params(g.paper, w / p0), clock=p0,
                          basis=paper_coordinates(g)) for w in speeds]
        self.units = [f.start(u, w) for f, u, w in zip(self.form, units, speeds)]
        if any(u is None for u in self.units):
            raise ModelError("method 'batch' runs the paper's Eqs. (21)-(23): the direction "
                             "must not move the collective or differential lag; use "
                             "method 'simulate'")
        x_scale = 1.0 / paper_coordinates(g)[0, 0]                # x~ per model unit
        self.xu = np.array([p[0].amplitude * x_scale if p else np.nan for p in pairs])
        self.xs = np.array([p[1].amplitude * x_scale if p else np.nan for p in pairs])
        self.tau = 1500.0 if t_end is None else float(t_end) * p0
        self.decay, self.extensions = decay_fraction, extensions
        self.starts = [[] for _ in speeds]

    def run(self, sizes, rows):
        from .kernel import integrate_batch

        rows = np.asarray(rows, dtype=int)
        params = np.array([self.form[i].params for i in rows])
        state = np.array([s * self.units[i] for s, i in zip(sizes, rows)])
        out = np.array([Outcome.UNDECIDED] * rows.size, dtype=object)
        open_ = np.arange(rows.size)
        tau = self.tau
        for _ in range(self.extensions + 1):
            # the last 30 tau: several periods of any cycle here (a~ > 0.6)
            res = integrate_batch(params[open_], state[open_], (0.0, tau), rtol=1e-9,
                                  atol=1e-12, t_eval=np.linspace(tau - 30.0, tau, 601))
            level = np.abs(res.y[:, :, 0]).max(axis=1)
            xu, xs = self.xu[rows[open_]], self.xs[rows[open_]]
            out[open_] = np.where(~res.row_success, Outcome.FAILED, np.where(
                level < self.decay * xu, Outcome.REST,
                np.where(level > np.sqrt(xu * xs), Outcome.CYCLE, Outcome.UNDECIDED)))
            state[open_] = res.y_final
            open_ = open_[out[open_] == Outcome.UNDECIDED]
            if open_.size == 0:
                break
        for s, i, o in zip(sizes, rows, out):
            self.starts[i].append({"size": float(s), "outcome": o.value})
        return list(out)

    def reached(self, i, size):
        return {}, math.nan


# -- the threshold ---------------------------------------------------------------------------
def basin_threshold(model, speed=None, *, rpm=None, direction="cycle", low=None, high=None,
                    rel_tol: float | None = None, max_iter: int = 40, method: str = "auto",
                    t_end: float | None = None, **simulate_options) -> BasinThreshold:
    """The smallest start ``s * direction`` whose motion reaches a limit cycle, per speed.

    Parameters
    ----------
    model : GroundModel
    speed : float or array_like
        Rotor speed(s) in the model's unit; or ``rpm`` for an SI model.
    direction : "cycle" or dict
        The start's shape (module docstring).
    low, high : float, optional
        Sizes bracketing the threshold, > 0, both or neither (default: from the unstable
        cycle, widened).
    rel_tol : float, optional
        Relative bracket width to stop at (default 1e-3 ``"batch"``, 0.02 ``"simulate"``).
    max_iter : int
        Bisection steps at most.
    method : {"auto", "batch", "simulate"}
        ``"auto"``: ``"batch"`` for a model of the paper's form, else ``"simulate"``.
    t_end : float, optional
        Simulated time per start (model unit; ``"batch"`` default 1500 tau).
    **simulate_options
        Passed to :func:`~groundres.timedomain.simulate.simulate` (``"simulate"``).
    """
    from .starts import cycle_state, initial_state

    from .simulate import simulate

    g = as_model(model)
    check_options(simulate_options, simulate, "basin_threshold (passed to simulate)",
                  skip=("model", "speed", "rpm", "init", "t_end", "method"))
    speeds = model_speeds(g, speed, rpm)
    method = _method(g, method)
    if method == "batch" and simulate_options:
        raise ModelError(f"{', '.join(sorted(simulate_options))}: simulate options apply to "
                         f"method 'simulate'; the batch kernel ('batch') takes t_end only")
    max_iter = check_int("max_iter", max_iter, 1, 200)
    rel_tol = check_real("rel_tol", (1e-3 if method == "batch" else 0.02) if rel_tol is None
                         else rel_tol, 0.0, 1.0, low_open=True)
    direction = _check_direction(direction)
    if direction != "cycle":    # its coordinates, whether or not a speed has a cycle pair
        initial_state(g, float(speeds[0]), direction, name="direction")
    low = None if low is None else check_real("low", low, 0.0, low_open=True)
    high = None if high is None else check_real("high", high, low or 0.0, low_open=True)
    given = low is not None and high is not None
    if (low is None) != (high is None):
        raise ModelError(f"give low and high together (sizes bracketing the threshold), or "
                         f"neither; got only {'low' if high is None else 'high'}")
    if t_end is not None:
        t_end = check_real("t_end", t_end, 0.0, 1e7, low_open=True)
    pairs = [None] * speeds.size
    if direction == "cycle" or not given or method == "batch":
        from ..nonlinear.limit_cycles import limit_cycles

        found = limit_cycles(g, speeds)
        pairs = [coexisting_pair(found.at(i).cycles) for i in range(speeds.size)]
    units, unit_size, status, msg = [], [], [None] * speeds.size, [""] * speeds.size
    for i, (w, pair) in enumerate(zip(speeds, pairs)):
        if pair is None and (direction == "cycle" or not given or method == "batch"):
            status[i] = Status.NOT_APPLICABLE
            msg[i] = "no unstable cycle below a stable one at this speed"
            units.append(np.zeros(2 * (g.n_body + g.n_blades)))
            unit_size.append(math.nan)
            continue
        if direction == "cycle":
            units.append(cycle_state(g, pair[0]))
            unit_size.append(1.0)
        else:
            units.append(initial_state(g, float(w), direction)[0])
            unit_size.append(math.nan if pair is None else _size_along(pair[0], direction))
    if method == "batch":
        runner = _Batch(g, speeds, units, pairs, t_end)
    else:
        options = dict(simulate_options) | ({} if t_end is None else {"t_end": t_end})
        runner = _Simulations(g, speeds, units, options)
    lo = np.array([low if given else 0.5 * u for u in unit_size], dtype=float)
    hi = np.array([high if given else 2.0 * u for u in unit_size], dtype=float)
    rows = [i for i in range(speeds.size) if status[i] is None]
    for end, want, factor in ((hi, Outcome.CYCLE, 2.0), (lo, Outcome.REST, 0.5)):
        bad = _expand(runner.run, end, rows, want, factor, 1 if given else 7)
        for i, o in bad:
            status[i], msg[i] = _bad_end(want, o, end[i], given)
        rows = [i for i in rows if status[i] is None]
    log = method == "simulate"
    if rows:
        idx = np.array(rows)
        bis = bisect_outcome(lambda x, r: runner.run(x, idx[r]), lo[idx], hi[idx],
                             rtol=rel_tol, max_iter=max_iter,
                             outcomes=(Outcome.REST, Outcome.CYCLE), log=log)
        for k, i in enumerate(idx):
            lo[i], hi[i], status[i] = bis.lower[k], bis.upper[k], bis.statuses[k]
            msg[i] = _bisection_message(bis, k, max_iter)
    out = []
    for i, w in enumerate(speeds):
        ok = status[i] is Status.CONVERGED
        mid = (math.sqrt(lo[i] * hi[i]) if log else 0.5 * (lo[i] + hi[i])) if ok else math.nan
        first = g.fuselage.names[0]
        along = (pairs[i][0].amplitude if direction == "cycle" and pairs[i] else
                 direction.get(first, math.nan) if isinstance(direction, dict) else math.nan)
        cyc, lag = runner.reached(i, hi[i]) if ok else ({}, math.nan)
        out.append(ThresholdRow(
            speed=float(w), lower=float(lo[i]) if ok else math.nan,
            upper=float(hi[i]) if ok else math.nan, threshold=float(mid),
            critical_amplitude=float(mid * along),
            unstable_amplitude=pairs[i][0].amplitude if pairs[i] else math.nan,
            stable_amplitude=pairs[i][1].amplitude if pairs[i] else math.nan,
            starts=tuple(runner.starts[i]), cycle_amplitudes=cyc, cycle_lag_amplitude=lag,
            status=status[i], message=msg[i]))
    return BasinThreshold(model=g, speeds=speeds, direction=direction, method=method,
                          rows=tuple(out))


def _method(g, method):
    if method == "auto":
        return "batch" if paper_applies(g) else "simulate"
    if method not in ("batch", "simulate"):
        raise ModelError(f"method must be 'auto', 'batch' or 'simulate', got {method!r}")
    if method == "batch" and not paper_applies(g):
        raise ModelError("method 'batch' needs the paper's form (Eqs. 21-23); use 'simulate'")
    return method


def _check_direction(direction):
    if direction == "cycle":
        return direction
    if not isinstance(direction, dict) or not direction:
        raise ModelError(f"direction must be 'cycle' or a non-empty dict coordinate -> weight, "
                         f"got {direction!r}")
    out = {str(k): check_real(f"direction {k}", v, -1e3, 1e3) for k, v in direction.items()}
    if not any(v != 0.0 for v in out.values()):
        raise ModelError("direction must have a nonzero weight")
    return out


def _size_along(cycle, direction: dict) -> float:
    """The unstable cycle's size in the direction's units: its amplitude in the direction's
    first coordinate (degrees for a lag angle) per unit weight."""
    name, weight = next((k, v) for k, v in direction.items() if v != 0.0)
    base = name[:-4] if name.endswith("_dot") else name
    size = cycle.amplitudes.get(base)
    if size is None:
        size = math.degrees(cycle.lag_amplitude)
    return abs(size / weight) if math.isfinite(size) and size > 0 else math.nan


def _expand(run, end, rows, want, factor, times):
    """Run ``end[rows]``, multiplying by ``factor`` (``times`` runs at most) until each
    start has outcome ``want``; the rows that never did, with their last outcome."""
    last = {}
    for k in range(times):
        if not rows:
            break
        outs = run(end[rows], rows)
        last = dict(zip(rows, outs))
        rows = [i for i, o in zip(rows, outs) if o is not want]
        if k + 1 < times:
            end[rows] *= factor
    return [(i, last[i]) for i in rows]


def _bad_end(want, got, size, given):
    if got in (Outcome.UNDECIDED, Outcome.FAILED):
        return Status.FAILED, f"the start of size {size:.6g} did not settle ({got.value})"
    if not given:
        return Status.FAILED, f"no start reaches {want.value} within a factor 2^7 of the bracket"
    if want is Outcome.CYCLE:
        return Status.NOT_FOUND, (f"even the largest start ({size:.6g}) comes to rest: no "
                                  f"threshold below it")
    return Status.NOT_FOUND, (f"already the smallest start ({size:.6g}) reaches a cycle: no "
                              f"threshold above it")


def _bisection_message(bis, k, max_iter) -> str:
    st, lower, upper = bis.statuses[k], bis.lower[k], bis.upper[k]
    if st is Status.CONVERGED:
        return f"threshold bracketed to {100 * (upper / lower - 1):.2g} %"
    if st is Status.FAILED:
        return f"the start of size {bis.stopped_at[k]:.6g} {bis.stopped_on[k].value}; " \
               f"bracket [{lower:.6g}, {upper:.6g}]"
    return f"bracket [{lower:.6g}, {upper:.6g}] after {max_iter} bisection steps"
