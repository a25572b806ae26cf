"""Branches of exact periodic orbits continued in rotor speed, and the approximation on them.

A periodic orbit of the autonomous multiblade equations (:mod:`~groundres.timedomain.orbits`)
solves the shooting equations of :mod:`groundres.numerics.shooting` in ``(y0, T)`` at fixed
speed: a curve in ``(y0, T, W)``, continued by the generic
:func:`groundres.numerics.continuation.pseudo_arclength` (folds of the speed located on the
way) in scaled unknowns ``u = (y0 / d_y, T / d_T, W / d_W)``: in the paper's coordinates
(``method="paper"``, Eqs. 21-23) ``d_y`` the seed's largest state component and ``d_T = d_W
= 1`` (tau and omega~ are already of order one); in a model's multiblade coordinates its
largest displacement and velocity, its period and speed, so that the arclength weighs every
unknown alike in SI units. Every point gets its Floquet multipliers and amplitudes
(:func:`~groundres.timedomain.orbits.make_orbit`), and the limit cycle of the approximation
(:func:`~groundres.nonlinear.limit_cycles.limit_cycles`) nearest it at the same speed its
amplitude and stability label, so that the branch carries the approximation's error and
where its labels (Tongue 1984, Figs. 10 and 12: solid stable, dashed unstable) agree with
Floquet theory.

The branch ends (status ``SMALL_AMPLITUDE``, a success) where the orbit shrinks below
``min_size`` of the seed's size: it closes in on the equilibrium at a Hopf point, where the
trivial solution would otherwise capture the continuation.

:func:`branches_joined` decides by continuation whether the paper's left and right branches
are joined (one stable arc from the left branch to high speed); it is the independent check
of the junction solved directly in :mod:`groundres.timedomain.orbit_junction`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.ground import as_model
from ..numerics.continuation import pseudo_arclength
from ..numerics.shooting import shooting_residual
from ..status import Status
from .field import OrbitField
from .orbits import PeriodicOrbit, choose_method, make_orbit

__all__ = ["OrbitBranch", "orbit_branch", "branches_joined", "ScaledShooting"]


@dataclass(frozen=True)
class OrbitBranch:
    """A continued branch of exact periodic orbits, in arclength order.

    Arrays have one entry per point; ``amplitudes`` maps each fuselage coordinate to its
    array (half peak-to-peak, model units), ``harmonic`` is the first harmonic of the
    coordinate that moves most (the describing function's X~). ``approx_*``: the nearest
    limit cycle of the approximation at each point's speed (NaN, ``approx_found`` False,
    where there is none within 30 %, or where it was not computed).
    """

    orbits: tuple = field(repr=False)
    speed: np.ndarray = field(repr=False)
    period: np.ndarray = field(repr=False)
    frequency: np.ndarray = field(repr=False)
    amplitudes: dict = field(repr=False)
    harmonic: np.ndarray = field(repr=False)
    lag_amplitude: np.ndarray = field(repr=False)
    max_multiplier: np.ndarray = field(repr=False)
    stable: np.ndarray = field(repr=False)
    approx_amplitude: np.ndarray = field(repr=False)
    approx_frequency: np.ndarray = field(repr=False)
    approx_stable: np.ndarray = field(repr=False)
    approx_found: np.ndarray = field(repr=False)
    folds: tuple
    method: str
    status: Status
    message: str

    @property
    def success(self) -> bool:
        return self.status.success and all(o.success for o in self.orbits)

    @property
    def amplitude(self) -> np.ndarray:
        """The first fuselage coordinate's amplitudes."""
        return next(iter(self.amplitudes.values()))

    @property
    def multipliers(self) -> np.ndarray:
        """Non-trivial Floquet multipliers, shape (points, 2 N - 1)."""
        return np.array([o.multipliers for o in self.orbits])

    @property
    def amplitude_error(self) -> np.ndarray:
        """``(A_approx - A) / A`` in the coordinate that moves most (half peak-to-peak)."""
        return (self.approx_amplitude - self._dominant) / self._dominant

    @property
    def frequency_error(self) -> np.ndarray:
        return (self.approx_frequency - self.frequency) / self.frequency

    @property
    def _dominant(self) -> np.ndarray:
        return np.max(np.array(list(self.amplitudes.values())), axis=0)

    @property
    def labels_agree(self) -> np.ndarray:
        """Where the approximation's stability label equals the Floquet verdict (False where
        it has no cycle)."""
        return self.approx_found & (self.approx_stable == self.stable)

    def label_disagreements(self) -> list[tuple[float, float]]:
        """Speed intervals (first, last point) where the label is wrong or missing."""
        bad = ~self.labels_agree
        edges = np.flatnonzero(np.diff(np.concatenate([[0], bad.astype(int), [0]])))
        return [(float(self.speed[i]), float(self.speed[j - 1]))
                for i, j in zip(edges[::2], edges[1::2])]

    @property
    def stability_changes(self) -> np.ndarray:
        """Rows ``k`` with ``stable[k] != stable[k + 1]``."""
        return np.flatnonzero(self.stable[1:] != self.stable[:-1])

    def to_dict(self) -> dict:
        out = {k: getattr(self, k).tolist() for k in (
            "speed", "period", "frequency", "harmonic", "lag_amplitude", "max_multiplier",
            "stable", "approx_amplitude", "approx_frequency", "approx_stable", "approx_found")}
        out["amplitudes"] = {k: v.tolist() for k, v in self.amplitudes.items()}
        out.update(label_disagreements=self.label_disagreements(), folds=list(self.folds),
                   method=self.method, status=self.status.code, success=self.success,
                   message=self.message)
        return out


class ScaledShooting:
    """Residual and Jacobian of the shooting equations in scaled unknowns (module
    docstring), sharing one integration per point (the last 64 points cached: a
    continuation chunk revisits its points)."""

    _CACHE = 64

    def __init__(self, fld: OrbitField, y0, period, speed, min_size: float):
        self.fld, self.flow = fld, fld.flow(float(np.max(np.abs(y0))))
        n = y0.size // 2
        if fld.method == "paper":
            s = float(np.max(np.abs(y0)))
            self.d = np.concatenate([np.full(2 * n, s), [1.0, 1.0]])
        else:
            s_q = max(float(np.max(np.abs(y0[:n]))), 1e-300)
            s_v = max(float(np.max(np.abs(y0[n:]))), 1e-300)
            self.d = np.concatenate([np.full(n, s_q), np.full(n, s_v), [period, speed]])
        self.k = fld.phase_index(y0, speed)
        self.phase = float(y0[self.k])
        self.floor, self._cache = min_size, {}

    def start(self, y0, period, speed):
        return np.concatenate([y0, [period, speed]]) / self.d

    def point(self, v):
        """``(y0, T, W)`` of scaled unknowns, in the field's units."""
        p = np.asarray(v, dtype=float) * self.d
        return p[:-2], float(p[-2]), float(p[-1])

    def eval(self, v):
        key = np.asarray(v, dtype=float).tobytes()
        if key not in self._cache:
            v = np.asarray(v, dtype=float)
            m = v.size - 2
            if np.abs(v[:m]).max() < self.floor or not v[m] > 0:
                # near a Hopf point the orbit shrinks onto the equilibrium, which solves
                # the shooting equations for every T: refuse to go there
                return np.full(m + 1, np.nan), np.full((m + 1, m + 2), np.nan)
            r, jm, _ = shooting_residual(self.flow, v * self.d, self.k, self.phase)
            rows = self.d[:m + 1].copy()
            rows[m] = self.d[self.k]
            if len(self._cache) >= self._CACHE:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = (r / rows, jm * self.d[None, :] / rows[:, None])
        return self._cache[key]

    def residual(self, v):
        return self.eval(v)[0]

    def jacobian(self, v):
        return self.eval(v)[1]

    def orbit(self, v) -> PeriodicOrbit:
        """The orbit at a point of the curve (its monodromy from the cached Jacobian)."""
        r, jm = self.eval(v)
        m = v.size - 2
        mono = jm[:m, :m] * self.d[:m, None] / self.d[None, :m] + np.eye(m)
        y0, period, w = self.point(v)
        return make_orbit(self.fld, w, y0, period, mono, Status.CONVERGED, "on branch",
                          residual=float(np.max(np.abs(r))))


def orbit_branch(model, seed, speed_bounds, *, method: str = "auto", direction: float = 1.0,
                 ds: float = 0.05, ds_max: float = 0.3, max_steps: int = 200,
                 tol: float = 1e-9, min_size: float = 0.02,
                 approximation: bool | None = None) -> OrbitBranch:
    """Continue the exact orbit from ``seed`` across ``speed_bounds`` (module docstring).

    Parameters
    ----------
    model : GroundModel
        Identical blades, n >= 3, elements on fuselage coordinates (else ModelError).
    seed : PeriodicOrbit or LimitCycle
        A converged orbit (:func:`~groundres.timedomain.orbits.periodic_orbits`) or a limit
        cycle (shot first at its speed).
    speed_bounds : (float, float)
        Continuation stops when the speed leaves this interval (model unit).
    method : {"auto", "paper", "multiblade"}
        The coordinates (:func:`~groundres.timedomain.orbits.periodic_orbits`); a
        PeriodicOrbit seed keeps its own.
    direction, ds, ds_max, max_steps, tol
        Passed to :func:`~groundres.numerics.continuation.pseudo_arclength` (arclength in
        the scaled unknowns; ``tol`` on the scaled residual).
    min_size : float
        Fraction of the seed's size below which the branch ends (SMALL_AMPLITUDE).
    approximation : bool, optional
        Compare with the limit cycles at every point (default: where they are the paper's
        polynomial, which costs milliseconds; equivalent linearisation costs seconds a point).
    """
    g = as_model(model)
    if not isinstance(seed, PeriodicOrbit):
        from .orbits import periodic_orbits

        seed = max(periodic_orbits(g, seed.speed, seeds=[seed], method=method).orbits,
                   key=lambda o: o.success)
    fld = OrbitField(g, seed.method if method == "auto" else choose_method(g, method))
    y0, period, w = fld.from_model(seed.y0), seed.period * fld.clock, seed.speed / fld.clock
    shoot = ScaledShooting(fld, y0, period, w, min_size)
    lo, hi = (b / fld.clock / shoot.d[-1] for b in speed_bounds)
    cont = pseudo_arclength(shoot.residual, shoot.start(y0, period, w), jacobian=shoot.jacobian,
                            direction=direction, ds=ds, ds_max=ds_max, max_steps=max_steps,
                            bounds=(lo, hi), tol=tol)
    orbits = [shoot.orbit(v) for v in cont.points]
    status, message = cont.status, cont.message
    m = cont.points.shape[1] - 2
    if status is Status.STEP_TOO_SMALL and np.abs(cont.points[-1][:m]).max() < 3 * min_size:
        status = Status.SMALL_AMPLITUDE
        message = (f"the orbit shrank below min_size = {min_size:g} of the seed's size near "
                   f"speed {orbits[-1].speed:.6g}: it is closing in on the equilibrium (a "
                   f"Hopf point)")
    folds = tuple(float(f.parameter * shoot.d[-1] * fld.clock) for f in cont.folds)
    if approximation is None:
        from ..nonlinear.limit_cycles import methods_for

        approximation = methods_for(g)[:1] == ("polynomial",)
    return _assemble(g, orbits, folds, fld.method, status, message, approximation)


def _nearest(cycles, orbit, rel_tol=0.3):
    """The limit cycle nearest the orbit: ``|log(A_c / A)| + |a_c - a| / a`` within rel_tol."""
    c_name = max(orbit.amplitudes, key=orbit.amplitudes.get)
    amp = orbit.amplitudes[c_name]
    best, dist = None, np.inf
    for c in cycles:
        if c.speed != orbit.speed or not c.amplitudes.get(c_name, 0.0) > 0:
            continue
        d = abs(np.log(c.amplitudes[c_name] / amp)) + abs(c.frequency - orbit.frequency) \
            / orbit.frequency
        if d < dist:
            best, dist = c, d
    return best if dist <= rel_tol else None


def _assemble(g, orbits, folds, method, status, message, approximation) -> OrbitBranch:
    speeds = np.array([o.speed for o in orbits])
    near = [None] * len(orbits)
    if approximation and orbits:
        from ..nonlinear.limit_cycles import limit_cycles

        cycles = limit_cycles(g, np.unique(speeds)).cycles      # a fold may repeat one
        near = [_nearest(cycles, o) for o in orbits]
    nan = np.nan
    arr = lambda f: np.array([f(o) for o in orbits])       # noqa: E731
    return OrbitBranch(
        orbits=tuple(orbits), speed=speeds, period=arr(lambda o: o.period),
        frequency=arr(lambda o: o.frequency),
        amplitudes={c: arr(lambda o: o.amplitudes[c]) for c in g.fuselage.names},
        harmonic=arr(lambda o: o.harmonics[0]), lag_amplitude=arr(lambda o: o.lag_amplitude),
        max_multiplier=arr(lambda o: o.max_multiplier), stable=arr(lambda o: o.stable),
        approx_amplitude=np.array([nan if c is None else max(c.amplitudes.values())
                                   for c in near]),
        approx_frequency=np.array([nan if c is None else c.frequency for c in near]),
        approx_stable=np.array([False if c is None else c.stable for c in near]),
        approx_found=np.array([c is not None for c in near]), folds=folds, method=method,
        status=status, message=message)


# -- the junction by continuation (the paper's model) ----------------------------------------
def branches_joined(model, seed_speed: float, speed_max: float, *, ds_max: float = 0.3,
                    max_steps: int = 300) -> bool:
    """True if one stable, continuous arc of exact orbits runs from the left branch to
    ``speed_max`` (the paper's model, in its coordinates).

    The orbit seeded by the largest limit cycle at ``seed_speed`` (which must lie on the
    left branch, below the junction) is continued towards larger speeds. The branches are
    joined (Tongue 1984, Fig. 9) when the continuation reaches ``speed_max`` while at every
    point

    * the orbit is stable (Floquet): the joined branch links the stable left cycle to the
      stable right arc; a fold turns onto the unstable middle arc of a separate left branch;
    * the orientation ``sign det [F_v; t^T]`` of the curve is unchanged: a step that hops
      across the narrow gap of a near-crossing onto another arc flips it (Allgower and
      Georg, *Introduction to Numerical Continuation Methods*, Sec. 8.1);
    * consecutive points differ in first-harmonic amplitude (relative to the seed's size)
      and period by at most 3 ``ds_max``: no jump.

    The continuation stops at the first point that fails a test (False).
    """
    joined, _ = _join_verdict(as_model(model), seed_speed, speed_max, ds_max, max_steps)
    return joined


def _join_verdict(g, seed_speed, speed_max, ds_max, max_steps, chunk=6):
    """``(joined, reason)``; continuation in chunks of ``chunk`` steps, checked as it goes."""
    from ..nonlinear.limit_cycles import limit_cycles

    fld = OrbitField(g, "paper")
    cycles = [c for c in limit_cycles(g, seed_speed).cycles if c.mode is not None]
    if not cycles:
        raise ModelError(f"seed_speed = {seed_speed:g}: no limit cycle to seed from (choose "
                         f"a speed on the left branch)")
    y0, period, _ = fld.seed(max(cycles, key=lambda c: c.amplitude))
    shoot = ScaledShooting(fld, y0, period, seed_speed / fld.clock, 0.02)
    v = shoot.start(y0, period, seed_speed / fld.clock)
    direction, ds, prev, steps = 1.0, 0.1, None, 0
    bounds = (0.5 * seed_speed / fld.clock, speed_max / fld.clock)
    while steps < max_steps:
        cont = pseudo_arclength(shoot.residual, v, jacobian=shoot.jacobian, direction=direction,
                                ds=ds, ds_max=ds_max, max_steps=chunk, bounds=bounds, tol=1e-8)
        start = 0 if prev is None else 1       # a restart repeats the last point
        for v_k, t_k in zip(cont.points[start:], cont.tangents[start:]):
            now = _join_point(shoot, v_k, t_k)
            bad = _join_break(prev, now, 3 * ds_max)
            if bad:
                return False, f"{bad} at omega~ = {v_k[-1]:.6g}"
            prev = now
        if cont.status is Status.BOUNDS:
            return bool(cont.points[-1][-1] >= bounds[1] * (1 - 1e-9)), "reached the bound"
        if cont.status is not Status.STEP_BUDGET:
            return False, cont.message
        steps += len(cont.points) - 1
        v, direction = cont.points[-1], cont.tangents[-1]
        ds = max(float(np.linalg.norm(cont.points[-1] - cont.points[-2])), 1e-3)
    return False, f"speed_max not reached in {max_steps} steps"


def _join_point(shoot, v, t):
    orbit = shoot.orbit(v)
    jm = shoot.jacobian(v)
    orient = float(np.sign(np.linalg.det(np.vstack([jm, t]))))
    x_field = orbit.harmonics[0] / shoot.fld.basis[0, 0]          # x~ of the first harmonic
    return {"stable": orbit.stable, "orient": orient, "x": x_field / shoot.d[0],
            "T": orbit.period * shoot.fld.clock}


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
