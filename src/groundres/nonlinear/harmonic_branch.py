"""How does a harmonic-balance steady state change with the rotor speed (or any model
parameter), through its folds, and where does it lose stability?

A branch is the curve ``R(X_N, a; lambda) = 0`` (the condensed harmonic-balance equations of
:mod:`groundres.numerics.harmonic_balance` and the phase condition, the unknown frequency a)
traced by :func:`groundres.numerics.continuation.pseudo_arclength` (Keller's method: the
continuation knows nothing of harmonic balance, this module is the glue). The unknowns are
scaled to O(1) on the branch: the coefficients by the start's largest (raised to the largest
of the branch so far where that grows past twice the scale, between segments of the trace), a
by its start value, ``lambda`` by the length of ``[lo, hi]``.

* ``lambda`` the rotor speed W: the equations are polynomial in W and their derivative in
  it is exact (:meth:`~groundres.numerics.harmonic_equations.HarmonicEquations.evaluate`);
* ``lambda`` any scalar through ``model_at(value) -> GroundModel`` at a fixed speed: the
  equations are rebuilt at each value and their derivative in it is a forward difference
  of the residual (step ``1e-7`` of the range: only the corrector's convergence rate
  depends on it, not the points).

The harmonic count is the start's along the whole branch. Every point carries its
amplitudes and stability (:class:`~groundres.nonlinear.harmonic_results.HarmonicCycle`);
folds are those of ``lambda``, located by the continuation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel
from ..numerics.continuation import pseudo_arclength
from ..numerics.harmonic_balance import HarmonicSolution, align_phase
from ..numerics.harmonic_equations import HarmonicEquations
from ..status import Status
from ..validation import check_bool, check_int, check_real
from .harmonic import HarmonicSolver
from .harmonic_model import LOCKED, basis_for, ground_system, modulation_order
from .harmonic_results import HarmonicCycle, cycle_amplitudes
from ..numerics.threads import single_blas_thread

__all__ = ["HarmonicBranch", "harmonic_branch"]


@dataclass(frozen=True)
class HarmonicBranch:
    """A branch of harmonic-balance steady states (module docstring).

    Attributes
    ----------
    parameter : str
        ``"speed"`` or ``"value"`` (a parameter of ``model_at``).
    values : ndarray
        The parameter at the points, in arclength order.
    cycles : tuple of HarmonicCycle
        The steady state at each point (amplitudes, frequency, stability).
    folds : tuple of (float, HarmonicCycle)
        Each fold's parameter value and steady state.
    stability_changes : tuple of int
        Indices i where ``cycles[i].stable != cycles[i + 1].stable``.
    status : Status
        The continuation's (``BOUNDS``, ``STEP_BUDGET``, ``STEP_TOO_SMALL``, ...).
    message : str
    """

    model: GroundModel = field(repr=False)
    parameter: str
    values: np.ndarray
    cycles: tuple = field(repr=False)
    folds: tuple = ()
    stability_changes: tuple = ()
    status: Status = Status.BOUNDS
    message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    def __len__(self):
        return len(self.cycles)

    @property
    def frequencies(self) -> np.ndarray:
        return np.array([c.frequency for c in self.cycles])

    @property
    def stable(self) -> np.ndarray:
        return np.array([c.stable for c in self.cycles], dtype=bool)

    def amplitudes(self, coordinate: str) -> np.ndarray:
        """A fuselage coordinate's amplitude (or ``"lag"``: the largest blade's) per point."""
        if coordinate == "lag":
            return np.array([c.lag_amplitude for c in self.cycles])
        return np.array([c.body_amplitudes[coordinate] for c in self.cycles])

    def to_dict(self) -> dict:
        return {"parameter": self.parameter, "values": self.values.tolist(),
                "cycles": [c.to_dict() for c in self.cycles],
                "folds": [{"value": v, "cycle": c.to_dict()} for v, c in self.folds],
                "stability_changes": list(self.stability_changes),
                "status": self.status.code, "success": self.success, "message": self.message}


class _Curve:
    """``F(u)`` and its Jacobian for pseudo_arclength: ``u = (X_N / xs, a / as, lambda~)``."""

    def __init__(self, solver, start, lo, hi, model_at, value):
        self.solver, self.model_at = solver, model_at
        self.h = tuple(start.harmonics)
        b = solver.basis(self.h)
        full = start.basis.transfer(start.coefficients, b)
        # a branch in a model parameter rebuilds the equations at each value: on every
        # coefficient (the symmetry might not hold at every value)
        self.eq = solver.equations(self.h, full if model_at is None else None)
        self.kept = list(self.eq.system.kept)
        nc = b.n_coefficients
        x = full[self.kept]
        self.pos = self.eq.phase_position(self.eq.pack(x), 0)
        self.cos = self.eq.cosine_position(self.pos)
        x = align_phase(b, x, 0, self.eq.full_position(self.pos), nc)
        self.xs = float(np.max(np.abs(x)))
        self.ws = abs(float(start.frequencies[0]))
        self.lo, self.span = lo, hi - lo
        self.speed = start.speed
        p0 = start.speed if model_at is None else value
        self.u0 = np.concatenate([self.eq.pack(x) / self.xs, [start.frequencies[0] / self.ws,
                                                        (p0 - lo) / self.span]])
        self._eqs = {}

    def physical(self, u) -> np.ndarray:
        """``u`` with its coefficients unscaled (comparable whatever the scale since)."""
        return np.concatenate([u[:-2] * self.xs, u[-2:]])

    def scaled(self, v) -> np.ndarray:
        """A :meth:`physical` point in the present scale."""
        return np.concatenate([v[:-2] / self.xs, v[-2:]])

    def grow(self, u, factor: float = 2.0) -> float:
        """Rescale the coefficients where point ``u`` has grown past ``factor`` times the
        scale (the arclength would otherwise be spent on the coefficients alone, in steps
        ever smaller relative to them): the new scale is its largest coefficient, returned
        as the ratio to the old one (1: unchanged). The scale only grows, so the steps do
        not shrink towards a Hopf point."""
        top = float(np.max(np.abs(u[:-2])))
        if not top > factor:
            return 1.0
        self.xs *= top
        self.u0 = np.concatenate([self.u0[:-2] / top, self.u0[-2:]])
        return top

    def cosine(self, u) -> float:
        """The phase harmonic's cosine coefficient relative to the start's (1 at the start;
        0 on the equilibrium)."""
        return float(u[self.cos]) / float(self.u0[self.cos])

    def parameter(self, u) -> float:
        return self.lo + self.span * float(u[-1])

    def _equations(self, value) -> HarmonicEquations:
        if value not in self._eqs:
            if len(self._eqs) > 32:
                self._eqs.clear()
            g = self.model_at(value)
            basis = basis_for(g, self.solver.route, self.h)
            self._eqs[value] = HarmonicEquations(ground_system(g, basis, self.solver.route))
        return self._eqs[value]

    def _at(self, u):
        """``(equations, omega, speed)`` of point u."""
        lam = self.parameter(u)
        if self.model_at is None:
            return self.eq, self.solver.omega(u[-2] * self.ws, lam), lam
        return self._equations(lam), self.solver.omega(u[-2] * self.ws, self.speed), \
            self.speed

    def residual(self, u):
        eq, om, w = self._at(u)
        # the derivatives the Jacobian at this point will want: one condensation for both
        r, *_ = eq.evaluate(u[:-2] * self.xs, om, w, jacobian=False, angles=(0,),
                            parameter=self.model_at is None)
        return np.concatenate([r, [u[self.pos]]])

    def jacobian(self, u):
        eq, om, w = self._at(u)
        xn = u[:-2] * self.xs
        _, jx, dw, dp = eq.evaluate(xn, om, w, angles=(0,), parameter=self.model_at is None)
        if self.model_at is not None:       # one more model per Jacobian: a forward step
            lam, step = self.parameter(u), 1e-7 * self.span
            up = self._equations(lam + step).evaluate(xn, om, w, jacobian=False, angles=(),
                                                      parameter=False)[0]
            dp = (up - eq.evaluate(xn, om, w, jacobian=False, angles=(0,),
                                   parameter=False)[0]) / step
        top = np.column_stack([jx * self.xs, dw[0] * self.ws, dp * self.span])
        row = np.zeros(u.size)
        row[self.pos] = 1.0
        return np.vstack([top, row])

    def solution(self, u) -> HarmonicSolution:
        eq, om, w = self._at(u)
        xn = u[:-2] * self.xs
        r, *_ = eq.evaluate(xn, om, w, jacobian=False, angles=(), parameter=False)
        return HarmonicSolution(system=eq.system, coefficients=eq.recover(xn, om, w),
                                frequencies=om, parameter=w, free=(0,),
                                status=Status.CONVERGED, iterations=0,
                                residual=float(np.max(np.abs(r))))


def _trace(curve, direction, ds, ds_max, max_steps, beyond=None, segment: int = 25):
    """Points and folds towards ``direction``, in segments of ``segment`` steps so that the
    branch stops where it reaches the equilibrium (the phase harmonic's cosine coefficient,
    positive along the branch, reaches zero: a Hopf point) instead of running on along the
    mirror image or the trivial solution, and where a segment ends ``beyond`` (a blade
    past the lag the caller keeps: the rest would be cut). Between segments the
    coefficients' scale grows with the branch (:meth:`_Curve.grow`). Returns ``(points,
    folds, status)``, the points and folds unscaled (:meth:`_Curve.physical`)."""
    points, folds, status = [curve.physical(curve.u0)], [], Status.STEP_BUDGET
    orient, step = float(direction), ds
    while len(points) - 1 < max_steps:
        res = pseudo_arclength(curve.residual, curve.scaled(points[-1]),
                               jacobian=curve.jacobian,
                               direction=orient, ds=step, ds_min=1e-6 * ds_max,
                               ds_max=ds_max, max_steps=min(segment, max_steps + 1 -
                                                            len(points)),
                               bounds=(0.0, 1.0), tol=1e-9)
        new = list(res.points[1:])
        small = [i for i, u in enumerate(new) if curve.cosine(u) <= 1e-6]
        keep = small[0] if small else len(new)
        folds += [curve.physical(f.point) for f in res.folds if f.success and f.index < keep
                  and curve.cosine(f.point) > 1e-6]
        points += [curve.physical(u) for u in new[:keep]]
        if small:
            return points, folds, Status.SMALL_AMPLITUDE
        if res.status is not Status.STEP_BUDGET or len(new) < 2:
            return points, folds, res.status if new or not res.success else Status.STALLED
        if beyond is not None and beyond(points[-1]):
            return points, folds, Status.BOUNDS
        orient = np.array(res.tangents[-1], dtype=float)
        factor = curve.grow(new[-1])
        if factor != 1.0:           # the tangent and the last step in the new scale
            orient[:-2] /= factor
            orient /= np.linalg.norm(orient)
        step = min(ds_max, float(np.linalg.norm(curve.scaled(points[-1]) -
                                                curve.scaled(points[-2]))))
    return points, folds, status


@single_blas_thread
def harmonic_branch(model, start: HarmonicCycle, lo: float, hi: float, *, model_at=None,
                    value: float | None = None, direction: int | None = None,
                    ds: float = 0.01, ds_max: float = 0.02, max_steps: int = 400,
                    stability: bool = True, max_lag: float | None = None) -> HarmonicBranch:
    """Continue the steady state ``start`` in rotor speed (or in ``value``) over ``[lo, hi]``.

    Parameters
    ----------
    model : GroundModel
        The model of ``start`` (at ``value`` when ``model_at`` is given).
    start : HarmonicCycle
        A converged steady state (its harmonic count is kept).
    lo, hi : float
        Parameter range: speeds (model units), or values of ``model_at``.
    model_at : callable, optional
        ``model_at(value) -> GroundModel`` at the start's speed; ``value`` is the start's.
    direction : {1, -1}, optional
        Trace towards ``hi`` or ``lo``; default both (joined in order).
    ds, ds_max : float
        First and largest arclength step in the scaled unknowns (the range has length 1):
        ``ds_max = 1 / 200`` gives about 200 points over a gently varying branch.
    max_steps : int
        Steps per direction.
    stability : bool
        Multipliers at every point.
    max_lag : float, optional
        The branch ends where a blade's lag amplitude passes this (rad), on either side of
        the start (kept whatever its own): beyond the equations' small-angle blade
        kinematics and any lag damper's travel a steady state says where the model leaves
        its range, not what the rotor does. Default: no end.
    """
    if not isinstance(start, HarmonicCycle) or not start.success:
        raise ModelError("start must be a converged HarmonicCycle (harmonic_cycles)")
    if start.route == LOCKED:       # its curve would free a frequency it does not have
        raise ModelError("a rotor-locked steady state (route 'locked') is not continued "
                         "here: solve it speed by speed (limit_cycles, locked_cycles)")
    lo, hi = check_real("lo", lo), check_real("hi", hi)
    if not hi > lo:
        raise ModelError(f"hi must be greater than lo, got [{lo:g}, {hi:g}]")
    if model_at is not None and value is None:
        raise ModelError("value (the start's parameter value) is needed with model_at")
    if model_at is None and value is not None:
        raise ModelError(f"value (the start's parameter value) is only for model_at; a "
                         f"continuation in speed starts at the start's, got value={value!r}")
    if direction is not None and (isinstance(direction, (bool, np.bool_)) or
                                  direction not in (1, -1)):
        raise ModelError(f"direction must be 1 (towards hi), -1 (towards lo) or None (both), "
                         f"got {direction!r}")
    stability = check_bool("stability", stability)
    p0 = start.speed if model_at is None else check_real("value", value)
    if not lo <= p0 <= hi:
        raise ModelError(f"the start ({p0:g}) must lie in [{lo:g}, {hi:g}]")
    max_steps = check_int("max_steps", max_steps, 1, 100000)
    if max_lag is not None:
        max_lag = check_real("max_lag", max_lag, 0.0, low_open=True)
    solver = HarmonicSolver(model, start.route)
    curve = _Curve(solver, start, lo, hi, model_at, value)
    runs = [direction] if direction in (1, -1) else [-1, 1]
    beyond = None if max_lag is None else \
        (lambda v: float(np.max(_amplitudes(solver, curve, curve.scaled(v))[1][2],
                                initial=-np.inf)) > max_lag)
    points, folds, status, message = _runs(curve, runs, ds, ds_max, max_steps, beyond)
    points = [curve.scaled(v) for v in points]          # all in the final scale
    folds = [curve.scaled(v) for v in folds]
    name = "speed" if model_at is None else "value"
    # amplitudes first: the points past max_lag are cut before their stability is computed
    known = [_amplitudes(solver, curve, u) for u in points]
    cut = ""
    if max_lag is not None:
        lags = [float(np.max(a[2], initial=-np.inf)) for _, a in known]
        keep, folds, cut = _within_lag(curve, points, lags, folds, max_lag)
        points, known = points[keep], known[keep]
    cycles = tuple(_cycle(solver, curve, u, sol, amps, start, stability)
                   for u, (sol, amps) in zip(points, known))
    fold_cycles = tuple((curve.parameter(u), _cycle(solver, curve, u, *_amplitudes(
        solver, curve, u), start, stability)) for u in folds)
    if cut:
        message = f"{message}; {cut}" if message else cut
    flips = tuple(i for i in range(len(cycles) - 1) if cycles[i].stable != cycles[i + 1].stable)
    return HarmonicBranch(model=solver.model, parameter=name,
                          values=np.array([curve.parameter(u) for u in points]), cycles=cycles,
                          folds=fold_cycles, stability_changes=flips, status=status,
                          message=message)


def _within_lag(curve, points, lags, folds, max_lag):
    """The run of points around the start whose lag amplitudes ``lags`` stay within
    ``max_lag``: ``(slice of the points, the folds on it (those whose nearest point is in
    it), a note where it was cut ("" if not))``."""
    inside = [not (np.isfinite(v) and v > max_lag) for v in lags]
    if all(inside):
        return slice(None), folds, ""
    k0 = int(np.argmin([float(np.max(np.abs(u - curve.u0))) for u in points]))
    lo = hi = k0
    while lo > 0 and inside[lo - 1]:
        lo -= 1
    while hi < len(points) - 1 and inside[hi + 1]:
        hi += 1
    kept = [u for u in folds
            if lo <= int(np.argmin([float(np.max(np.abs(p - u))) for p in points])) <= hi]
    return slice(lo, hi + 1), kept, (
        f"the branch ends where a blade's lag amplitude passes {math.degrees(max_lag):.3g} "
        f"deg (outside the equations' small lag angles)")


def _runs(curve, runs, ds, ds_max, max_steps, beyond=None):
    """Trace each direction and join them in parameter order: ``(points, folds, status,
    message)``, the points and folds unscaled; the status is the first failure's, else the
    first end that is not a bound (a Hopf point, the step budget)."""
    points, folds, statuses, messages = [], [], [], []
    for d in runs:
        pts, found, st = _trace(curve, float(d), ds, ds_max, max_steps, beyond)
        end = curve.parameter(curve.scaled(pts[-1]))
        pts = pts[::-1] if d == -1 and len(runs) == 2 else pts
        points = pts if not points else points + pts[1:]
        folds += found
        where = "hi" if d > 0 else "lo"
        if st is Status.SMALL_AMPLITUDE:
            messages.append(f"towards {where}: the branch shrank onto the equilibrium (a "
                            f"Hopf point) past {end:.6g}")
        elif not st.success:
            messages.append(f"towards {where}: {st.message}")
        statuses.append(st)
    failures = [st for st in statuses if not st.success]
    others = [st for st in statuses if st is not Status.BOUNDS]
    status = failures[0] if failures else (others[0] if others else Status.BOUNDS)
    return points, folds, status, "; ".join(messages) or status.message


def _amplitudes(solver, curve, u):
    """``(solution, amplitudes)`` of point ``u`` (as
    :func:`~groundres.nonlinear.harmonic_results.cycle_amplitudes` gives them)."""
    sol = curve.solution(u)
    if curve.model_at is None:
        return sol, solver.amplitudes(sol)
    model = curve.model_at(curve.parameter(u))
    return sol, cycle_amplitudes(model, solver.route, sol, modulation_order(model, solver.route))


def _cycle(solver, curve, u, sol, amps, start, stability) -> HarmonicCycle:
    here = solver if curve.model_at is None else \
        HarmonicSolver(curve.model_at(curve.parameter(u)), solver.route)
    return here.cycle(sol.parameter, sol, curve.h, math.nan, (), None, stability, seed=start,
                      amplitudes=amps)
