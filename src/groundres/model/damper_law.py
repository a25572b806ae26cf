"""What a damper law is: its force, its describing function and the inverse, with numeric fallbacks.

A law (:class:`DamperLaw`) is a frozen object with a vectorised :meth:`~DamperLaw.force`
of the velocity ``v`` (and :meth:`~DamperLaw.force_xv` of displacement and velocity,
which only the elastomer uses). It owns its mathematics: the first-harmonic describing
function (equivalent viscous damping) for ``v = V sin(theta)``,

    c_eq(V) = (1 / (pi V)) integral_0^{2 pi} F(V sin theta) sin theta dtheta
            = (4 / (pi V)) integral_0^{pi/2} F(V sin theta) sin theta dtheta   (F odd),

its derivative, its inverse (every V with ``c_eq(V) = c``), the force's slope and the
small-motion linearisation. Tongue (1984), Eq. (24): for ``F = v|v|``, ``c_eq = 8 V /
(3 pi)``. The laws of :mod:`groundres.model.dampers` give closed forms; this base class
gives what any other odd law needs: a tanh-sinh quadrature on the quarter period, split
at the law's kinks (exponential convergence even with the algebraic end behaviour of
``|v|^p`` and a relief valve's kink; about 1e-15 relative, measured), central
differences, and the inverse by sign changes on a log grid refined by Brent's method.
A new law is one subclass: ``force``, ``kernel_terms``, ``small_amplitude``, and closed
forms where it has them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..errors import ModelError

__all__ = ["DamperLaw", "check_velocity_amplitude"]


def check_velocity_amplitude(v_amplitude) -> np.ndarray:
    """Velocity amplitudes as an array, each finite and > 0 (ModelError otherwise)."""
    try:        # 'x' raised numpy's ValueError, None its TypeError, True was 1
        v = None if isinstance(v_amplitude, (bool, np.bool_, str, bytes)) else \
            np.asarray(v_amplitude, dtype=float)
    except (TypeError, ValueError):
        v = None
    if v is None:
        raise ModelError(f"velocity amplitude V must be a number or an array of numbers, "
                         f"got {v_amplitude!r}"[:200])
    if v.size and not (v.min() > 0 and v.max() < np.inf):        # NaN fails both
        bad = v[~np.isfinite(v) | (v <= 0)].ravel()[0]
        raise ModelError(f"velocity amplitude V must be finite and in (0, inf), got {bad:g}")
    return v


@dataclass(frozen=True)
class DamperLaw:
    """Base class: an odd force-velocity law ``F(v)`` and its describing function."""

    #: the force depends on the velocity only (False: the elastomer)
    velocity_only = True

    def force(self, v):
        """Damper force for velocity ``v`` (array_like), same shape as ``v``."""
        raise NotImplementedError

    def force_xv(self, x, v):
        """Force at displacement ``x`` and velocity ``v`` (the velocity laws ignore x)."""
        return self.force(v)

    def slope(self, v):
        """``dF/dv`` at ``v`` (central difference here; closed forms in the laws)."""
        v = np.asarray(v, dtype=float)
        h = 1e-6 * (np.abs(v) + 1e-6)
        return (self.force(v + h) - self.force(v - h)) / (2.0 * h)

    def kernel_terms(self) -> list:
        """Rows ``(law name, params, table)`` of the compiled kernel's element table."""
        raise NotImplementedError

    def small_amplitude(self) -> tuple[float, float]:
        """``(stiffness, damping)`` of the law linearised at vanishing motion.

        The linear analyses add these to the model; ``inf`` damping (Coulomb, a power
        law below 1) means the element sticks: the linear analyses leave it out.
        """
        raise NotImplementedError

    @property
    def continuous(self) -> bool:
        """``F`` is continuous in the velocity (False: it jumps at v = 0, dry friction;
        shooting's variational equations do not exist there)."""
        return True

    @property
    def kinks(self) -> tuple:
        """Velocities > 0 where ``F`` is not smooth (the quadrature splits there)."""
        return ()

    @property
    def constant_damping(self) -> float | None:
        """The equivalent damping when it does not depend on the amplitude (a linear law:
        limit cycles are then not isolated), else None."""
        return None

    # -- the describing function ---------------------------------------------------
    def equivalent_damping(self, v_amplitude):
        """``c_eq(V)`` (module docstring), same shape as ``v_amplitude`` (V > 0)."""
        return numeric_equivalent_damping(self.force, check_velocity_amplitude(v_amplitude),
                                          self.kinks)

    def equivalent_damping_derivative(self, v_amplitude):
        """``d c_eq / d V`` (central difference here)."""
        v = check_velocity_amplitude(v_amplitude)
        h = 1e-5 * v
        return (self.equivalent_damping(v + h) - self.equivalent_damping(v - h)) / (2.0 * h)

    def velocity_amplitudes(self, c_eq: float, *, v_range=(1e-8, 1e8), n_grid: int = 801):
        """Every velocity amplitude V > 0 with ``c_eq(V) = c_eq``, ascending.

        Here: sign changes of ``c_eq(V) - target`` on a log grid over ``v_range``, each
        refined by Brent's method (roots where the curve only touches the target are not
        found); closed forms in the laws. A law with constant ``c_eq`` has no isolated
        root: ModelError when the target equals the constant (every V solves).
        """
        target = float(c_eq)
        if not math.isfinite(target):
            return np.empty(0)
        if self.constant_damping is not None:
            return _constant(self.constant_damping, target, self.name)
        return _bracketed_inverse(self, target, v_range, n_grid)

    def invert_many(self, targets) -> tuple[np.ndarray, np.ndarray]:
        """Every root of ``c_eq(V) = targets[k]`` for many targets: ``(k, V)`` arrays, one
        entry per root, in target order (a loop over :meth:`velocity_amplitudes` here;
        vectorised in the laws whose inverse is one closed form)."""
        idx, vs = [], []
        for k, t in enumerate(np.asarray(targets, dtype=float)):
            found = self.velocity_amplitudes(t)
            idx.extend([k] * found.size)
            vs.extend(found)
        return np.asarray(idx, dtype=int), np.asarray(vs, dtype=float)

    @property
    def name(self) -> str:
        return type(self).__name__.lower()

    def to_dict(self) -> dict:
        data = {"law": self.name}
        data.update({k: getattr(self, k) for k in self.__dataclass_fields__})
        return data


def _constant(value: float, target: float, what: str) -> np.ndarray:
    if target == value:
        raise ModelError(f"c_eq of a {what} law is the constant {value:g}: every velocity "
                         f"amplitude V solves c_eq(V) = {target:g} (amplitude undetermined)")
    return np.empty(0)


# -- the numeric describing function -----------------------------------------------------
def _tanh_sinh(level_h: float = 1.0 / 32.0, t_max: float = 3.3):
    """Nodes as distances from each end of [0, 1] and weights (tanh-sinh rule)."""
    t = np.arange(-t_max, t_max + 0.5 * level_h, level_h)
    u = 0.5 * np.pi * np.sinh(np.abs(t))
    gap = 1.0 / (np.exp(u) * np.cosh(u))          # 1 - |x|, computed without cancellation
    weight = 0.5 * level_h * 0.5 * np.pi * np.cosh(t) / np.cosh(u) ** 2
    return t, 0.5 * gap, weight


_TS_T, _TS_GAP, _TS_W = _tanh_sinh()


def _panel_nodes(lo, hi):
    """Nodes and weights on [lo, hi] (arrays broadcast over leading axes)."""
    length = (hi - lo)[..., None]
    nodes = np.where(_TS_T < 0, lo[..., None] + length * _TS_GAP,
                     hi[..., None] - length * _TS_GAP)
    return nodes, length * _TS_W


def numeric_equivalent_damping(force, v_amplitude, kinks=()):
    """First-harmonic describing function of an odd ``force(v)`` by quadrature.

    ``c_eq(V) = (4 / (pi V)) int_0^{pi/2} F(V sin theta) sin theta dtheta``, by a
    tanh-sinh rule on each panel between the angles where ``V sin theta`` crosses a
    kink of F (an unlisted kink costs accuracy, ~1e-5).
    """
    v = check_velocity_amplitude(v_amplitude)
    flat = v.ravel()
    angles = [np.zeros_like(flat), np.full_like(flat, 0.5 * np.pi)]
    for vk in kinks:
        angles.append(np.arcsin(np.clip(vk / flat, 0.0, 1.0)))
    edges = np.sort(np.stack(angles, axis=1), axis=1)
    total = np.zeros_like(flat)
    for j in range(edges.shape[1] - 1):
        theta, w = _panel_nodes(edges[:, j], edges[:, j + 1])
        vel = flat[:, None] * np.sin(theta)
        f = np.asarray(force(vel), dtype=float)
        if j == 0:
            _check_odd(f, np.asarray(force(-vel), dtype=float))
        total += np.sum(w * f * np.sin(theta), axis=1)
    return (4.0 / (np.pi * flat) * total).reshape(v.shape)


def _check_odd(f_plus, f_minus) -> None:
    """The quarter-period formula needs ``F(-v) = -F(v)``; say so if it fails."""
    scale = np.max(np.abs(f_plus)) + 1e-300
    err = np.max(np.abs(f_plus + f_minus))
    if err > 1e-12 * scale:
        raise ModelError(f"damper law must be odd, F(-v) = -F(v); got |F(v) + F(-v)| up to "
                         f"{err:.3g} (relative {err / scale:.3g})")


# -- the inverse ----------------------------------------------------------------------------
@lru_cache(maxsize=16)
def _cached_grid(law, lo: float, hi: float, n: int):
    grid = np.geomspace(lo, hi, n)
    values = law.equivalent_damping(grid)
    grid.flags.writeable = values.flags.writeable = False
    return grid, values


def _grid(law, lo, hi, n):
    """``c_eq`` on the log grid, cached per law (a sweep inverts many targets)."""
    try:
        return _cached_grid(law, lo, hi, n)
    except TypeError:                              # an unhashable law: no cache
        grid = np.geomspace(lo, hi, n)
        return grid, law.equivalent_damping(grid)


def _bracketed_inverse(law, target, v_range, n_grid) -> np.ndarray:
    lo, hi = float(v_range[0]), float(v_range[1])
    if not 0 < lo < hi:
        raise ModelError(f"v_range must satisfy 0 < lo < hi, got {v_range!r}")
    grid, values = _grid(law, lo, hi, int(n_grid))
    g = values - target
    roots = list(grid[g == 0.0])
    idx = np.nonzero(g[:-1] * g[1:] < 0)[0]

    def f(v):
        return float(law.equivalent_damping(np.array([v]))[0]) - target

    from scipy.optimize import brentq     # here, not at the top: scipy.optimize costs ~0.4 s

    for i in idx:
        roots.append(brentq(f, grid[i], grid[i + 1], xtol=1e-14 * grid[i], rtol=1e-15))
    return np.unique(np.asarray(roots, dtype=float))
