"""Equivalent-linearisation limit cycles of any GroundModel, continued in rotor speed.

A cycle of :mod:`groundres.nonlinear.equivalent` solves ``n + 1`` equations in the
equivalent coefficients ``u``, the log-scale ``s = log r`` and the speed ``W``
(self-consistency per unknown and ``Re lambda = 0``): a curve in ``(u, s, W)``.
Each cycle found by :func:`~groundres.nonlinear.equivalent.equivalent_response` at a
few seeding speeds, not already on a traced branch, is continued both ways by the
generic :func:`groundres.numerics.continuation.pseudo_arclength` (Keller's
pseudo-arclength, folds of ``W`` located on the minimally augmented system), with
``W`` scaled by the model's reference frequency so that the unknowns are of order one.

**Ends.** A branch ends where it leaves the speed range, closes on itself, or
shrinks onto the equilibrium: in ``s = log r`` the curve then runs off to
``s -> -inf`` at a speed where the *linear* model (elements at their
small-amplitude coefficients) is neutral, an edge of
:func:`groundres.linear.unstable_bands` (a Hopf point). The continuation is stopped
at ``r = min_scale`` and that speed is solved for (``Re lambda = 0`` at rest) and
reported in ``edges``.

**Stability** at every point is Loeb's criterion as in the fixed-speed cycles
(``d Re lambda / d log r < 0`` at fixed mode shape, the other roots stable). Along
a branch ``d Re lambda / d s`` vanishes where ``dW/ds`` does, so the verdict flips at
the folds (and wherever another root crosses the axis).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..model.ground import GroundModel
from ..model.units import rad_s_to_rpm
from ..numerics.continuation import pseudo_arclength
from ..numerics.newton import fd_jacobian, newton
from ..status import Outcome, Status
from ..validation import check_real
from .equivalent import equivalent_response
from .equivalent_model import EquivalentModel
from .equivalent_results import EquivalentResponse
from .equivalent_track import ModeTrack, cycle_from_point
from ..numerics.threads import single_blas_thread

__all__ = ["EquivalentFold", "EquivalentBranch", "EquivalentDiagram", "equivalent_branches"]


@dataclass(frozen=True)
class EquivalentFold(Outcome):
    """A fold (turning point in speed) of a branch; ``index`` is its row in the branch.

    ``status``: ``CONVERGED`` when the fold was located, else ``FAILED``.
    """

    speed: float
    frequency: float
    scale: float
    index: int
    status: Status

    def to_dict(self) -> dict:
        return {"speed": self.speed, "frequency": self.frequency, "scale": self.scale,
                "index": self.index, "success": self.success, "status": self.status.code}


@dataclass(frozen=True)
class EquivalentBranch:
    """A branch of equivalent-linearisation cycles in arclength order (folds included).

    Attributes
    ----------
    cycles : tuple of EquivalentCycle
        One per point (shape (m,) of every array below).
    speed, frequency, scale : ndarray
        Rotor speed, dominant frequency (rad/s, or the scaled unit) and the scale
        ``r`` (RMS displacement of the reference element group).
    amplitudes : dict
        Fuselage coordinate -> amplitude array (m or rad).
    lag_amplitude : ndarray
        Largest peak lag angle over the blades, rad.
    stable : ndarray of bool
        Loeb's criterion (module docstring).
    folds : tuple of EquivalentFold
    edges : tuple of float
        Speeds where the branch shrinks onto the equilibrium (linear neutral points).
    status, success, message
        Of the continuation (the worse of the two directions).
    """

    cycles: tuple = field(repr=False)
    speed: np.ndarray = field(repr=False)
    frequency: np.ndarray = field(repr=False)
    scale: np.ndarray = field(repr=False)
    amplitudes: dict = field(repr=False)
    lag_amplitude: np.ndarray = field(repr=False)
    stable: np.ndarray = field(repr=False)
    folds: tuple
    edges: tuple
    status: Status
    success: bool
    message: str

    @classmethod
    def from_cycles(cls, cycles, folds, edges, status, message):
        names = tuple(cycles[0].body_amplitudes)
        return cls(cycles=tuple(cycles), speed=np.array([c.speed for c in cycles]),
                   frequency=np.array([c.frequency for c in cycles]),
                   scale=np.array([c.scale for c in cycles]),
                   amplitudes={n: np.array([c.body_amplitudes[n] for c in cycles])
                               for n in names},
                   lag_amplitude=np.array([c.lag_amplitude for c in cycles]),
                   stable=np.array([c.stable for c in cycles]), folds=tuple(folds),
                   edges=tuple(edges), status=status, success=status.success,
                   message=message)

    def amplitude(self, coordinate: str = "x") -> np.ndarray:
        return self.amplitudes[coordinate]

    @property
    def speed_span(self) -> tuple[float, float]:
        return float(self.speed.min()), float(self.speed.max())

    @property
    def stability_changes(self) -> np.ndarray:
        """Rows ``k`` with ``stable[k] != stable[k + 1]``."""
        return np.flatnonzero(self.stable[1:] != self.stable[:-1])

    def to_dict(self, units: str = "SI") -> dict:
        out = {"speed": self.speed.tolist(), "frequency": self.frequency.tolist(),
               "scale": self.scale.tolist(),
               "amplitudes": {k: v.tolist() for k, v in self.amplitudes.items()},
               "lag_amplitude_rad": self.lag_amplitude.tolist(),
               "stable": self.stable.tolist(), "folds": [f.to_dict() for f in self.folds],
               "edges": list(self.edges), "status": self.status.code,
               "success": self.success, "message": self.message}
        if units == "SI":
            out["rpm"] = rad_s_to_rpm(self.speed).tolist()
        return out


@dataclass(frozen=True)
class EquivalentDiagram:
    """Every branch found on ``speed_range`` (the result of :func:`equivalent_branches`)."""

    model: GroundModel = field(repr=False)
    speed_range: tuple
    branches: tuple
    seeds: EquivalentResponse = field(repr=False)
    status: Status = Status.SUCCESS
    message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def folds(self) -> list:
        """Every fold speed, ascending."""
        return sorted(f.speed for b in self.branches for f in b.folds)

    def to_dict(self) -> dict:
        units = self.model.units
        return {"speed_range": list(self.speed_range), "status": self.status.code,
                "success": self.success, "message": self.message,
                "branches": [b.to_dict(units) for b in self.branches]}


@single_blas_thread
def equivalent_branches(model, lo: float, hi: float, *, n_seeds: int = 12,
                        n_scan: int = 160, max_steps: int = 400, ds: float = 0.02,
                        ds_max: float = 0.2, min_scale: float = 1e-6) -> EquivalentDiagram:
    """The limit-cycle branches on ``[lo, hi]``: seeds at ``n_seeds`` speeds, continued.

    Parameters
    ----------
    model : GroundModel, PaperForm or EquivalentModel
        With one or more nonlinear elements.
    lo, hi : float
        Speed range (rad/s for an SI model, omega~ for a scaled one), ``0 < lo < hi``.
    n_seeds, n_scan : int
        Seeding speeds, and points of each one's amplitude scan.
    max_steps, ds, ds_max : int, float
        Per direction: continuation steps, first and largest arclength step in
        ``(u, log r, W / W_ref)``.
    min_scale : float
        A branch ends (status ``SMALL_AMPLITUDE``) where ``r`` falls below
        ``min_scale`` times its seed's ``r`` (module docstring, "Ends").
    """
    em = model if isinstance(model, EquivalentModel) else EquivalentModel(model)
    lo = check_real("lo", lo, 0.0, low_open=True)
    hi = check_real("hi", hi, lo, low_open=True)
    seeds = equivalent_response(em, np.linspace(lo, hi, n_seeds), n_scan=n_scan)
    kw = dict(max_steps=max_steps, ds=ds, ds_max=ds_max, min_scale=min_scale)
    branches = []
    for cycle in seeds.cycles:
        if not any(_on_branch(cycle, b) for b in branches):
            branches.append(_branch(em, cycle, (lo, hi), **kw))
    bad = [b for b in branches if not b.success]
    status = bad[0].status if bad else Status.SUCCESS
    message = "; ".join(b.message for b in bad) if bad else status.message
    return EquivalentDiagram(model=em.model, speed_range=(lo, hi), branches=tuple(branches),
                             seeds=seeds, status=status, message=message)


# -- one branch ------------------------------------------------------------------------
def _branch(em, cycle, bounds, *, max_steps, ds, ds_max, min_scale) -> EquivalentBranch:
    w_ref = em.reference_frequency
    floor = math.log(cycle.scale * min_scale)
    x0 = np.concatenate([cycle.unknowns, [math.log(cycle.scale), cycle.speed / w_ref]])
    runs = []
    for direction in (1.0, -1.0):
        track = _seed_track(em, cycle)

        def raw(x, track=track):
            return track.residual(x[:-2], x[-2], x[-1] * w_ref)

        def fun(x, raw=raw):
            if not x[-2] >= floor:          # shrinking onto the equilibrium: stop here
                return np.full(x.size - 1, np.nan)
            return raw(x)

        # the Jacobian of the unguarded residual, finite on both sides of the floor
        res = pseudo_arclength(fun, x0, jacobian=fd_jacobian(raw, 6e-6), direction=direction,
                               ds=ds, ds_max=ds_max,
                               max_steps=max_steps, tol=1e-11,
                               bounds=(bounds[0] / w_ref, bounds[1] / w_ref))
        runs.append(_walk(em, cycle, res, floor, w_ref))
        if res.status is Status.CLOSED:
            break
    return _assemble(runs)


def _seed_track(em, cycle):
    return ModeTrack(em, cycle.vector, complex(0.0, cycle.frequency), cycle.reference)


def _walk(em, cycle, res, floor, w_ref):
    """Cycles along one run (its folds inserted as points), its folds, end and status."""
    rows = [(x, None) for x in res.points]
    for f in sorted(res.folds, key=lambda f: -f.index):
        rows.insert(f.index + 1, (f.point, f))
    track = _seed_track(em, cycle)
    cycles, folds = [], []
    for x, f in rows:
        c = cycle_from_point(em, track, x[:-2], x[-2], x[-1] * w_ref, Status.CONVERGED)
        cycles.append(c)
        if f is not None:
            folds.append((len(cycles) - 1, c, f.success))
    status, message, edge = res.status, res.message, None
    if status is Status.STEP_TOO_SMALL and res.points[-1][-2] < floor + 1.0:
        status = Status.SMALL_AMPLITUDE
        edge = _neutral_speed(em, track, res.points[-1][-1] * w_ref)
        message = (f"the cycle shrank onto the equilibrium near speed {edge:.10g}, where "
                   f"the linear model is neutral (a Hopf point)")
    return cycles, folds, edge, status, message


def _neutral_speed(em, track, w0):
    """The speed near ``w0`` where the tracked mode of the linear model is neutral."""
    u = em.at_rest()
    w_ref = em.reference_frequency

    def fun(v):
        lam, _, j = track.mode(float(v[0]) * w_ref, u)
        return np.array([lam[j].real / w_ref])

    res = newton(fun, np.array([w0 / w_ref]), None, xtol=1e-14, maxiter=30)
    return float(res.x[0] * w_ref) if res.success else math.nan


def _assemble(runs) -> EquivalentBranch:
    """One branch from the forward run and (unless it closed) the backward one."""
    cycles, folds, edges = list(runs[0][0]), list(runs[0][1]), [runs[0][2]]
    if len(runs) > 1:
        back_c, back_f, back_edge, back_status, back_message = runs[1]
        n = len(back_c)
        # the backward run reversed, then the forward one without the shared start
        folds = [(n - 1 - k, c, ok) for k, c, ok in reversed(back_f)] + \
                [(n - 1 + k, c, ok) for k, c, ok in folds]
        cycles = back_c[::-1] + cycles[1:]
        edges = [back_edge] + edges
    status, message = _worst([(r[3], r[4]) for r in runs])
    out_folds = tuple(EquivalentFold(speed=c.speed, frequency=c.frequency, scale=c.scale,
                                     index=k,
                                     status=Status.CONVERGED if ok else Status.FAILED)
                      for k, c, ok in folds)
    return EquivalentBranch.from_cycles(cycles, out_folds,
                                        tuple(e for e in edges if e is not None),
                                        status, message)


def _worst(outcomes):
    """A failure if any run failed, else zero amplitude if any end is a Hopf point."""
    for test in (lambda st: not st.success, lambda st: st is Status.SMALL_AMPLITUDE):
        hit = [(st, m) for st, m in outcomes if test(st)]
        if hit:
            return hit[0][0], "; ".join(m for _, m in hit)
    return outcomes[0]


def _on_branch(cycle, branch) -> bool:
    """Does ``cycle`` lie on ``branch``: within 0.2 % in speed and 0.02 in log-scale of its
    polyline (the nearest point of a segment, not the value at the cycle's speed: near a
    fold the scale turns within one step, and hammond1974_failed's stable seed 0.03 rad/s
    short of its 32.754 rad/s fold was 0.022 off the interpolated value, so its branch was
    traced a second time)?"""
    x = (np.asarray(branch.speed) / cycle.speed - 1.0) / 2e-3
    y = (np.log(branch.scale) - math.log(cycle.scale)) / 0.02
    if x.size == 1:
        return bool(math.hypot(x[0], y[0]) < 1.0)
    dx, dy = np.diff(x), np.diff(y)
    t = np.clip(-(x[:-1] * dx + y[:-1] * dy) / np.maximum(dx * dx + dy * dy, 1e-300), 0, 1)
    return bool(np.min(np.hypot(x[:-1] + t * dx, y[:-1] + t * dy)) < 1.0)