"""Branches of exact periodic orbits in omega~, and the describing function checked on them.

Each branch is continued from one describing-function cycle with the generic
:func:`groundres.numerics.continuation.pseudo_arclength` applied to the shooting equations
of :mod:`groundres.numerics.shooting` in ``u = (y0 / s, T, omega~)`` (``s`` the seed's
largest state component, so that the unknowns are of order one). Folds of the
branch in omega~ are located by the continuation; every point gets its Floquet
multipliers. Along the branch the describing-function cycle nearest to the
exact orbit at the same speed gives the DF amplitude and stability label, so the
branch carries the DF amplitude error and where the DF labels (Tongue 1984,
Figs. 10 and 12: solid stable, dashed unstable) agree with Floquet theory.

:func:`branches_joined` decides by continuation whether the left and right
branches are joined (one stable arc from the left branch to high speed); it
is the independent check of the junction solved directly in
:mod:`groundres.timedomain.orbit_junction`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.paper_form import PaperForm
from ..nonlinear.polynomial import PolynomialCycle, polynomial_cycles
from ..numerics.continuation import pseudo_arclength
from ..numerics.shooting import shooting_residual
from ..status import Status
from .orbits import _PHASE_INDEX, _flow, _make_orbit, df_seed

__all__ = ["PeriodicBranch", "branches_joined", "nearest_df_cycle", "periodic_branch"]


@dataclass(frozen=True)
class PeriodicBranch:
    """A continued branch of exact periodic orbits with the DF prediction at each point.

    Arrays have one entry per continuation point (shape (m,)); ``multipliers``
    has shape (m, 5). ``df_*`` are NaN (``df_stable`` False, ``df_found`` False)
    where the describing function has no cycle near the exact one.
    """

    omega: np.ndarray
    period: np.ndarray
    frequency: np.ndarray
    amplitude: np.ndarray
    max_abs_x: np.ndarray
    multipliers: np.ndarray = field(repr=False)
    stable: np.ndarray = field(repr=False)
    df_amplitude: np.ndarray = field(repr=False)
    df_frequency: np.ndarray = field(repr=False)
    df_stable: np.ndarray = field(repr=False)
    df_found: np.ndarray = field(repr=False)
    fold_omegas: tuple
    success: bool
    status: Status
    message: str

    @property
    def amplitude_error(self) -> np.ndarray:
        """``(X_DF - X_exact) / X_exact`` (first-harmonic amplitudes)."""
        return (self.df_amplitude - self.amplitude) / self.amplitude

    @property
    def frequency_error(self) -> np.ndarray:
        """``(a_DF - a_exact) / a_exact``."""
        return (self.df_frequency - self.frequency) / self.frequency

    @property
    def labels_agree(self) -> np.ndarray:
        """Where the DF stability label equals the Floquet verdict (False where no DF cycle)."""
        return self.df_found & (self.df_stable == self.stable)

    def label_disagreements(self) -> list[tuple[float, float]]:
        """Omega~ intervals (first, last point) where the DF label is wrong or missing."""
        bad = ~self.labels_agree
        edges = np.flatnonzero(np.diff(np.concatenate([[0], bad.astype(int), [0]])))
        return [(float(self.omega[i]), float(self.omega[j - 1]))
                for i, j in zip(edges[::2], edges[1::2])]

    def to_dict(self) -> dict:
        out = {k: getattr(self, k).tolist() if isinstance(getattr(self, k), np.ndarray)
               else getattr(self, k) for k in ("omega", "period", "frequency", "amplitude",
                                                "max_abs_x", "stable", "df_amplitude",
                                                "df_frequency", "df_stable", "df_found")}
        out["max_multiplier"] = np.abs(self.multipliers).max(axis=1).tolist()
        out.update(label_disagreements=self.label_disagreements(),
                   fold_omegas=list(self.fold_omegas), success=self.success,
                   status=self.status.code, message=self.message)
        return out


def nearest_df_cycle(model: PaperForm, omega: float, amplitude: float,
                     frequency: float, *, rel_tol: float = 0.3) -> PolynomialCycle | None:
    """The DF cycle at ``omega`` closest to ``(amplitude, frequency)``, or None.

    Distance: ``|log(X_DF / X)| + |a_DF - a| / a``; None if it exceeds ``rel_tol``.
    """
    best, dist = None, np.inf
    for c in polynomial_cycles(model, omega).cycles:
        d = abs(np.log(c.amplitude / amplitude)) + abs(c.frequency - frequency) / frequency
        if d < dist:
            best, dist = c, d
    return best if dist <= rel_tol else None


class _Shooting:
    """Residual and Jacobian of the scaled shooting equations, sharing one integration."""

    _CACHE = 64          # recent points kept (a continuation chunk revisits its points)

    def __init__(self, model: PaperForm, scale: float, floor: float):
        self.flow, self.scale, self._cache = _flow(model), scale, {}
        self.floor = floor

    def _eval(self, v):
        key = np.asarray(v, dtype=float).tobytes()
        if key not in self._cache:
            u = np.array(v, dtype=float)
            if np.abs(u[:6]).max() < self.floor:
                # Near a Hopf point the orbit shrinks onto the equilibrium, which
                # solves the shooting equations for every T: refuse to go there.
                nan = np.full(7, np.nan)
                return nan, np.full((7, 8), np.nan)
            u[:6] *= self.scale
            r, jm, _ = shooting_residual(self.flow, u, _PHASE_INDEX)
            jm[:, :6] *= self.scale
            if len(self._cache) >= self._CACHE:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = (r / self.scale, jm / self.scale)
        return self._cache[key]

    def residual(self, v):
        return self._eval(v)[0]

    def jacobian(self, v):
        return self._eval(v)[1]


def periodic_branch(model: PaperForm, seed: PolynomialCycle, omega_bounds, *,
                    direction: float = 1.0, ds: float = 0.05, ds_max: float = 0.3,
                    max_steps: int = 200, tol: float = 1e-8,
                    min_size: float = 0.02) -> PeriodicBranch:
    """Continue the exact orbit seeded by the DF cycle ``seed`` across ``omega_bounds``.

    Parameters
    ----------
    model : PaperForm
    seed : PolynomialCycle
        A describing-function cycle (:func:`groundres.nonlinear.polynomial.polynomial_cycles`).
    omega_bounds : (float, float)
        Continuation stops when omega~ leaves this interval.
    direction : float
        Sign of the initial omega~ step.
    ds, ds_max, max_steps, tol
        Passed to :func:`groundres.numerics.continuation.pseudo_arclength` (arclength in
        the scaled unknowns ``(y0 / s, T, omega~)``).
    min_size : float
        The branch ends (status ``SMALL_AMPLITUDE``, a success) where the
        orbit's largest state component falls below ``min_size`` times the
        seed's: it is shrinking onto the equilibrium at a Hopf point, where the
        trivial solution would otherwise capture the continuation.
    """
    y0, period = df_seed(seed)
    scale = float(np.abs(y0).max())
    shoot = _Shooting(model, scale, min_size)
    v0 = np.concatenate([y0 / scale, [period, seed.omega]])
    cont = pseudo_arclength(shoot.residual, v0, jacobian=shoot.jacobian, direction=direction,
                            ds=ds, ds_max=ds_max, max_steps=max_steps,
                            bounds=tuple(omega_bounds), tol=tol)
    orbits = [_point_orbit(model, shoot, v) for v in cont.points]
    status, message, success = cont.status, cont.message, cont.success
    if status is Status.STEP_TOO_SMALL and np.abs(cont.points[-1][:6]).max() < 3 * min_size:
        status, success = Status.SMALL_AMPLITUDE, True
        message = (f"the orbit shrank below min_size = {min_size:g} of the seed's size "
                   f"near omega~ = {cont.points[-1][7]:.6g}: it is closing in on the "
                   f"equilibrium, as at a Hopf point of Eqs. (21)-(23)")
    return _assemble(model, orbits, cont, status, message, success)


def _point_orbit(model, shoot, v):
    r, jm = shoot._eval(v)
    mono = jm[:6, :6] + np.eye(6)          # the scalings cancel in this block
    return _make_orbit(model, v[7], v[:6] * shoot.scale, v[6], mono, Status.CONVERGED, "on branch",
                       float(np.linalg.norm(r) * shoot.scale))


def _assemble(model, orbits, cont, status, message, success) -> PeriodicBranch:
    arr = {k: np.array([getattr(o, k) for o in orbits]) for k in
           ("omega", "period", "frequency", "amplitude", "max_abs_x", "stable")}
    mult = np.array([o.multipliers for o in orbits])
    dfa, dff, dfs, found = [], [], [], []
    for o in orbits:
        c = nearest_df_cycle(model, o.omega, o.amplitude, o.frequency)
        found.append(c is not None)
        dfa.append(np.nan if c is None else c.amplitude)
        dff.append(np.nan if c is None else c.frequency)
        dfs.append(False if c is None else c.stable)
    return PeriodicBranch(
        multipliers=mult, df_amplitude=np.array(dfa), df_frequency=np.array(dff),
        df_stable=np.array(dfs), df_found=np.array(found),
        fold_omegas=tuple(float(f.parameter) for f in cont.folds), success=success,
        status=status, message=message, **arr)


def branches_joined(model: PaperForm, seed_omega: float, omega_max: float, *,
                    ds_max: float = 0.3, max_steps: int = 300) -> bool:
    """True if one stable, continuous arc of exact orbits runs from the left branch to ``omega_max``.

    The orbit seeded by the largest DF cycle at ``seed_omega`` (which must lie
    on the left branch, below the junction) is continued towards larger omega~.
    The branches are joined (Tongue 1984, Fig. 9) when the continuation reaches
    ``omega_max`` while at every point

    * the orbit is stable (Floquet): the joined branch links the stable left
      cycle to the stable right arc; a fold turns onto the unstable middle arc
      of a separate left branch;
    * the orientation ``sign det [F_v; t^T]`` of the curve is unchanged: a step
      that hops across the narrow gap of a near-crossing onto another arc
      (the right branch's, stable or not) flips it (Allgower and Georg,
      *Introduction to Numerical Continuation Methods*, Sec. 8.1);
    * consecutive points differ in first-harmonic amplitude (relative to the
      seed's size) and period by at most 3 ``ds_max``: no jump.

    The continuation stops at the first point that fails a test (False).
    """
    joined, _ = _join_verdict(model, seed_omega, omega_max, ds_max, max_steps)
    return joined


def _join_verdict(model, seed_omega, omega_max, ds_max, max_steps, chunk=6):
    """``(joined, reason)``; continuation in chunks of ``chunk`` steps, checked as it goes."""
    cycles = polynomial_cycles(model, seed_omega).cycles
    if not cycles:
        raise ModelError(f"seed_omega = {seed_omega:g}: no describing-function cycle to "
                         f"seed from (choose a speed on the left branch)")
    y0, period = df_seed(cycles[-1])
    scale = float(np.abs(y0).max())
    shoot = _Shooting(model, scale, 0.02)
    v = np.concatenate([y0 / scale, [period, seed_omega]])
    direction, ds, prev, steps = 1.0, 0.1, None, 0
    while steps < max_steps:
        cont = pseudo_arclength(shoot.residual, v, jacobian=shoot.jacobian,
                                direction=direction, ds=ds, ds_max=ds_max, max_steps=chunk,
                                bounds=(0.5 * seed_omega, omega_max), tol=1e-8)
        start = 0 if prev is None else 1       # a restart repeats the last point
        for v_k, t_k in zip(cont.points[start:], cont.tangents[start:]):
            now = _join_point(model, shoot, v_k, t_k)
            bad = _join_break(prev, now, 3 * ds_max)
            if bad:
                return False, f"{bad} at omega~ = {v_k[7]:.6g}"
            prev = now
        if cont.status is Status.BOUNDS:
            return bool(cont.points[-1][7] >= omega_max * (1 - 1e-9)), "reached the bound"
        if cont.status is not Status.STEP_BUDGET:
            return False, cont.message
        steps += len(cont.points) - 1
        v, direction = cont.points[-1], cont.tangents[-1]
        ds = max(float(np.linalg.norm(cont.points[-1] - cont.points[-2])), 1e-3)
    return False, f"omega_max not reached in {max_steps} steps"


def _join_point(model, shoot, v, t):
    orbit = _point_orbit(model, shoot, v)
    jm = shoot.jacobian(v)
    orient = float(np.sign(np.linalg.det(np.vstack([jm, t]))))
    return {"stable": orbit.stable, "orient": orient, "x": orbit.amplitude / shoot.scale,
            "T": orbit.period}


def _join_break(prev, now, jump):
    """The reason the path is not one stable arc, or "" if the point continues it."""
    if not now["stable"]:
        return "unstable orbit"
    if prev is None:
        return ""
    if now["orient"] != prev["orient"]:
        return "orientation flip (hop to another arc)"
    if abs(now["x"] - prev["x"]) > jump or abs(now["T"] - prev["T"]) > jump:
        return "jump in amplitude or period"
    return ""
