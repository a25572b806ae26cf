"""Branches of exact periodic orbits of a GroundModel continued in rotor speed.

The multiblade equations of :mod:`groundres.timedomain.ground_orbits` (identical
blades, n >= 3, elements on fuselage coordinates) are autonomous at constant speed
``W``; a periodic orbit solves the shooting equations of
:mod:`groundres.numerics.shooting` in ``(y0, T)`` at fixed ``W``, a curve in
``(y0, T, W)``. It is continued by the generic
:func:`groundres.numerics.continuation.pseudo_arclength` (folds of ``W`` located on
the minimally augmented system), as :mod:`groundres.timedomain.orbit_branches` does
for the paper's Eqs. (21)-(23), in the scaled unknowns
``(q / s_q, q' / s_v, T / T_0, W / W_0)`` (``s_q``, ``s_v`` the seed's largest
displacement and velocity, ``T_0``, ``W_0`` its period and speed) so that the
arclength weighs every unknown alike in SI units. Every point is then polished and
measured by :func:`~groundres.timedomain.ground_orbits.ground_orbit_from_seed` at its
speed (amplitudes, Floquet multipliers, stability).

The branch ends (status ``SMALL_AMPLITUDE``, a success) where the orbit shrinks
below ``min_size`` of the seed's size: it closes in on the equilibrium at a Hopf
point, where the trivial solution would otherwise capture the continuation.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model.ground import as_model
from ..model.units import rad_s_to_rpm
from ..numerics.continuation import pseudo_arclength
from ..numerics.shooting import shooting_residual, variational_flow
from ..status import Status
from .ground_orbits import (GroundOrbit, equivalent_seed, ground_orbit_from_seed,
                            multiblade_vector_field)

__all__ = ["GroundOrbitBranch", "ground_orbit_branch"]


@dataclass(frozen=True)
class GroundOrbitBranch:
    """A continued branch of exact periodic orbits, in arclength order.

    Arrays have one entry per point (shape (m,)); ``amplitudes`` maps each fuselage
    coordinate to its array (half peak-to-peak, m or rad); ``max_multiplier`` is the
    largest non-trivial Floquet multiplier's modulus.
    """

    orbits: tuple = field(repr=False)
    speed: np.ndarray = field(repr=False)
    period: np.ndarray = field(repr=False)
    frequency: np.ndarray = field(repr=False)
    amplitudes: dict = field(repr=False)
    lag_amplitude: np.ndarray = field(repr=False)
    max_multiplier: np.ndarray = field(repr=False)
    stable: np.ndarray = field(repr=False)
    fold_speeds: tuple
    status: Status
    success: bool
    message: str
    units: str = "SI"

    def amplitude(self, coordinate: str = "x") -> np.ndarray:
        return self.amplitudes[coordinate]

    @property
    def stability_changes(self) -> np.ndarray:
        """Rows ``k`` with ``stable[k] != stable[k + 1]``."""
        return np.flatnonzero(self.stable[1:] != self.stable[:-1])

    def to_dict(self) -> dict:
        out = {"speed": self.speed.tolist(), "period": self.period.tolist(),
               "frequency": self.frequency.tolist(),
               "amplitudes": {k: v.tolist() for k, v in self.amplitudes.items()},
               "lag_amplitude_rad": self.lag_amplitude.tolist(),
               "max_multiplier": self.max_multiplier.tolist(),
               "stable": self.stable.tolist(), "fold_speeds": list(self.fold_speeds),
               "status": self.status.code, "success": self.success, "message": self.message}
        if self.units == "SI":
            out["rpm"] = rad_s_to_rpm(self.speed).tolist()
        return out


class _Scaled:
    """Residual and Jacobian of the shooting equations in scaled unknowns, one flow each."""

    def __init__(self, g, y0, period, speed, min_size):
        fun, jac, dfdp = multiblade_vector_field(g)
        n = y0.size // 2
        size = float(np.max(np.abs(y0)))
        self.flow = variational_flow(fun, jac, dfdp, rtol=1e-11, atol=1e-13 * size)
        s_q = max(float(np.max(np.abs(y0[:n]))), 1e-300)
        s_v = max(float(np.max(np.abs(y0[n:]))), 1e-300)
        self.d = np.concatenate([np.full(n, s_q), np.full(n, s_v), [period, speed]])
        acc = fun(y0, speed)[n:n + g.n_body]
        self.k = n + int(np.argmax(np.abs(acc)))          # phase: that velocity
        self.phase = float(y0[self.k])
        self.floor = min_size
        self._key, self._val = None, None

    def start(self, y0, period, speed):
        return np.concatenate([y0, [period, speed]]) / self.d

    def _eval(self, v):
        key = np.asarray(v, float).tobytes()
        if key != self._key:
            v = np.asarray(v, float)
            m = v.size - 2
            if np.abs(v[:m // 2]).max() < self.floor or not v[m] > 0:
                self._key, self._val = key, (np.full(m + 1, np.nan),
                                             np.full((m + 1, m + 2), np.nan))
                return self._val
            r, jm, _ = shooting_residual(self.flow, v * self.d, self.k, self.phase)
            rows = self.d[:m + 1].copy()
            rows[m] = self.d[self.k]
            self._key, self._val = key, (r / rows, jm * self.d[None, :] / rows[:, None])
        return self._val

    def residual(self, v):
        return self._eval(v)[0]

    def jacobian(self, v):
        return self._eval(v)[1]


def ground_orbit_branch(model, seed, speed_bounds, *, direction: float = 1.0,
                        ds: float = 0.05, ds_max: float = 0.3, max_steps: int = 200,
                        tol: float = 1e-9, min_size: float = 0.02) -> GroundOrbitBranch:
    """Continue the exact orbit from ``seed`` across ``speed_bounds`` (module docstring).

    Parameters
    ----------
    model : GroundModel or PaperForm
        Identical blades, n >= 3, elements on fuselage coordinates (else ModelError).
    seed : GroundOrbit or EquivalentCycle
        A converged orbit (:func:`ground_periodic_orbits`) or an equivalent-
        linearisation cycle (shot first at its speed).
    speed_bounds : (float, float)
        Continuation stops when the speed leaves this interval (rad/s, or omega~).
    direction : float
        Sign of the first speed step.
    ds, ds_max, max_steps, tol
        Passed to :func:`groundres.numerics.continuation.pseudo_arclength` (arclength
        in the scaled unknowns; ``tol`` on the scaled residual).
    min_size : float
        Fraction of the seed's largest displacement below which the branch ends.
    """
    g = as_model(model)
    if not isinstance(seed, GroundOrbit):
        y0, period = equivalent_seed(g, seed)
        seed = ground_orbit_from_seed(g, seed.speed, y0, period, seed=seed)
    shoot = _Scaled(g, seed.y0, seed.period, seed.speed, min_size)
    bounds = (speed_bounds[0] / seed.speed, speed_bounds[1] / seed.speed)
    cont = pseudo_arclength(shoot.residual, shoot.start(seed.y0, seed.period, seed.speed),
                            jacobian=shoot.jacobian, direction=direction, ds=ds,
                            ds_max=ds_max, max_steps=max_steps, bounds=bounds, tol=tol)
    pts = cont.points * shoot.d[None, :]
    orbits = [ground_orbit_from_seed(g, float(p[-1]), p[:-2], float(p[-2])) for p in pts]
    status, message = cont.status, cont.message
    n = pts.shape[1] // 2 - 1
    if status is Status.STEP_TOO_SMALL and \
            np.abs(cont.points[-1][:n]).max() < 3 * min_size:
        status = Status.SMALL_AMPLITUDE
        message = (f"the orbit shrank below min_size = {min_size:g} of the seed's size near "
                   f"speed {pts[-1][-1]:.6g}: it is closing in on the equilibrium (a Hopf "
                   f"point)")
    folds = tuple(float(f.parameter * seed.speed) for f in cont.folds)
    return _assemble(g, orbits, folds, status, message)


def _assemble(g, orbits, folds, status, message) -> GroundOrbitBranch:
    names = g.fuselage.names
    return GroundOrbitBranch(
        orbits=tuple(orbits), speed=np.array([o.speed for o in orbits]),
        period=np.array([o.period for o in orbits]),
        frequency=np.array([o.frequency for o in orbits]),
        amplitudes={c: np.array([o.amplitudes[c] for o in orbits]) for c in names},
        lag_amplitude=np.array([o.lag_amplitude for o in orbits]),
        max_multiplier=np.array([o.max_multiplier for o in orbits]),
        stable=np.array([o.stable for o in orbits]), fold_speeds=folds, status=status,
        success=status.success and all(o.success for o in orbits), message=message,
        units=g.units)
