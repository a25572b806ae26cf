"""Describing functions of odd velocity-dependent damper laws, and their inversion.

For a damper force ``F(v)`` driven by ``v = V sin(theta)`` the first-harmonic
describing function is an *equivalent viscous damping*

    c_eq(V) = (1 / (pi V)) * integral_0^{2 pi} F(V sin theta) sin theta dtheta
            = (4 / (pi V)) * integral_0^{pi/2} F(V sin theta) sin theta dtheta   (F odd),

so ``F(v) ~ c_eq(V) v``. Tongue (1984), Eq. (24): for ``F = v|v|``,
``c_eq = 8 V / (3 pi)`` with ``V = a~ X~`` (Eq. 27). Closed forms used here:

=============  =====================================================================
law            c_eq(V)
=============  =====================================================================
Linear         ``c``
Quadratic      ``8 g V / (3 pi)``                                       (Eq. 24)
Coulomb        ``4 f / (pi V)``
PowerLaw       ``(2 c V^(p-1) / sqrt(pi)) Gamma(p/2 + 1) / Gamma(p/2 + 3/2)``
ReliefValve    ``c1`` for ``V <= v_r``; beyond, with ``r = v_r / V``,
               ``c2 + (c1 - c2) (2 / pi) (arcsin r + r sqrt(1 - r^2))``
=============  =====================================================================

(The power law follows from ``int_0^{pi/2} sin^{p+1} = (sqrt(pi)/2)
Gamma(p/2+1)/Gamma(p/2+3/2)``; the relief valve by splitting the quarter period at
``theta_0 = arcsin(v_r/V)``, where the valve opens.) Any other odd law (a
:class:`~groundres.model.dampers.DamperLaw` subclass, or a plain callable) goes through
:func:`numeric_equivalent_damping`: tanh-sinh quadrature on the quarter period,
split at the law's kinks, which converges exponentially even with the algebraic
endpoint behaviour of ``|v|^p`` and the kink of a relief valve.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..model.dampers import (Coulomb, DamperLaw, Linear, LinearQuadratic, PowerLaw, Quadratic,
                             ReliefValve, Sum)
from ..errors import ModelError

__all__ = [
    "equivalent_damping",
    "equivalent_damping_derivative",
    "numeric_equivalent_damping",
    "velocity_amplitudes",
]

_CLOSED = (Linear, Quadratic, LinearQuadratic, Coulomb, PowerLaw, ReliefValve)


def _power_factor(p: float) -> float:
    """``(4/pi) int_0^{pi/2} sin^{p+1}``, so ``c_eq = c V^(p-1) * factor``."""
    from scipy.special import gammaln      # imported here: scipy.special costs ~0.1 s

    return 2.0 / math.sqrt(math.pi) * math.exp(gammaln(p / 2 + 1) - gammaln(p / 2 + 1.5))


def _relief_shape(r):
    """``(2/pi)(arcsin r + r sqrt(1 - r^2))``: 0 at r = 0, 1 at r = 1."""
    return (2.0 / np.pi) * (np.arcsin(r) + r * np.sqrt(np.clip(1.0 - r * r, 0.0, None)))


def _check_v(v_amplitude) -> np.ndarray:
    v = np.asarray(v_amplitude, dtype=float)
    if np.any(~np.isfinite(v)) or np.any(v <= 0):
        bad = v[~np.isfinite(v) | (v <= 0)].ravel()[0]
        raise ModelError(f"velocity amplitude V must be finite and in (0, inf), got {bad:g}")
    return v


def equivalent_damping(law, v_amplitude):
    """``c_eq(V)``: analytic for the built-in laws, numeric otherwise.

    Parameters
    ----------
    law : DamperLaw or callable
        Odd force-velocity law ``F(v)`` (nondimensional, scaled as in Eq. 21).
    v_amplitude : array_like
        Velocity amplitudes ``V = a~ X~`` > 0.

    Returns
    -------
    ndarray
        Equivalent viscous damping, same shape as ``v_amplitude`` (Eq. 24 for the
        quadratic law).
    """
    v = _check_v(v_amplitude)
    if isinstance(law, Linear) and type(law) is Linear:
        return np.full_like(v, law.c)
    if type(law) is Quadratic:
        return law.g * 8.0 * v / (3.0 * np.pi)                    # Eq. (24)
    if type(law) is LinearQuadratic:
        return law.c + law.g * 8.0 * v / (3.0 * np.pi)
    if type(law) is Sum and law.velocity_only:                    # c_eq is linear in F
        return sum(equivalent_damping(part, v) for part in law.parts)
    if type(law) is Coulomb:
        return 4.0 * law.f / (np.pi * v)
    if type(law) is PowerLaw:
        if law.p == 1.0:
            return np.full_like(v, law.c)
        return law.c * _power_factor(law.p) * v ** (law.p - 1.0)
    if type(law) is ReliefValve:
        r = np.minimum(law.v_relief / v, 1.0)
        return np.where(r < 1.0, law.c2 + (law.c1 - law.c2) * _relief_shape(r), law.c1)
    return numeric_equivalent_damping(law, v)


def equivalent_damping_derivative(law, v_amplitude):
    """``d c_eq / d V`` (analytic for built-in laws, central difference otherwise)."""
    v = _check_v(v_amplitude)
    if type(law) is Linear:
        return np.zeros_like(v)
    if type(law) in (Quadratic, LinearQuadratic):
        return np.full_like(v, law.g * 8.0 / (3.0 * np.pi))
    if type(law) is Sum and law.velocity_only:
        return sum(equivalent_damping_derivative(part, v) for part in law.parts)
    if type(law) is Coulomb:
        return -4.0 * law.f / (np.pi * v * v)
    if type(law) is PowerLaw:
        return (law.p - 1.0) * law.c * _power_factor(law.p) * v ** (law.p - 2.0)
    if type(law) is ReliefValve:
        r = np.minimum(law.v_relief / v, 1.0)
        return -(4.0 / np.pi) * (law.c1 - law.c2) * r * np.sqrt(1.0 - r * r) / v
    h = 1e-5 * v
    return (numeric_equivalent_damping(law, v + h)
            - numeric_equivalent_damping(law, v - h)) / (2.0 * h)


# -- numeric describing function ---------------------------------------------------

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


def _law_kinks(law) -> tuple[float, ...]:
    if isinstance(law, ReliefValve):
        return (law.v_relief,)
    return tuple(getattr(law, "kinks", ()))


def numeric_equivalent_damping(law, v_amplitude, kinks=None):
    """First-harmonic describing function by quadrature over one period.

    ``c_eq(V) = (4 / (pi V)) int_0^{pi/2} F(V sin theta) sin theta dtheta`` (odd F),
    by a tanh-sinh rule on each panel between the angles where ``V sin theta``
    crosses a kink of F. About 1e-15 relative (measured) for smooth laws and for laws
    with kinks at known velocities; an unlisted kink costs accuracy (~1e-5).

    Parameters
    ----------
    law : DamperLaw or callable
        ``F(v)`` vectorised over arrays (``law.force`` for a DamperLaw).
    v_amplitude : array_like
        Velocity amplitudes V > 0.
    kinks : sequence of float, optional
        Velocities > 0 where F is not smooth; default from the law
        (``ReliefValve.v_relief``, or an attribute ``kinks``).
    """
    v = _check_v(v_amplitude)
    force = law.force if isinstance(law, DamperLaw) else law
    kinks = _law_kinks(law) if kinks is None else tuple(kinks)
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


# -- inversion ---------------------------------------------------------------------

def velocity_amplitudes(law, c_eq: float, *, v_range=(1e-8, 1e8), n_grid: int = 801):
    """Every velocity amplitude V > 0 with ``c_eq(V) = c_eq``, ascending.

    Monotone built-in laws in closed form (one root or none). A linear law
    (or PowerLaw with p = 1, or the closed valve of a ReliefValve) has constant
    ``c_eq``: no isolated root; if the target equals that constant every V
    solves and ModelError says so. Any other law: sign changes of
    ``c_eq(V) - target`` on a log grid over ``v_range``, each refined by brentq
    (roots where the curve only touches the target are not found).

    Returns
    -------
    ndarray
        Velocity amplitudes V (nondimensional, ``V = a~ X~``).
    """
    target = float(c_eq)
    if not math.isfinite(target):
        return np.empty(0)
    if type(law) in _CLOSED:
        return _closed_inverse(law, target)
    return _bracketed_inverse(law, target, v_range, n_grid)


def _constant(value: float, target: float, what: str) -> np.ndarray:
    if target == value:
        raise ModelError(f"c_eq of {what} is the constant {value:g}: every velocity "
                         f"amplitude V solves c_eq(V) = {target:g} (amplitude undetermined)")
    return np.empty(0)


def _closed_inverse(law, target: float) -> np.ndarray:
    if type(law) is Linear:
        return _constant(law.c, target, "a linear damper")
    if type(law) is Quadratic:
        return np.array([3.0 * np.pi * target / (8.0 * law.g)]) if target > 0 else np.empty(0)
    if type(law) is LinearQuadratic:
        if law.g == 0:
            return _constant(law.c, target, "a linear damper")
        extra = target - law.c
        return np.array([3.0 * np.pi * extra / (8.0 * law.g)]) if extra > 0 else np.empty(0)
    if type(law) is Coulomb:
        return np.array([4.0 * law.f / (np.pi * target)]) if target > 0 else np.empty(0)
    if type(law) is PowerLaw:
        if law.p == 1.0:
            return _constant(law.c, target, "a power law with p = 1")
        if target <= 0:
            return np.empty(0)
        return np.array([(target / (law.c * _power_factor(law.p))) ** (1.0 / (law.p - 1.0))])
    return _relief_inverse(law, target)


def _relief_inverse(law: ReliefValve, target: float) -> np.ndarray:
    """Invert ``c2 + (c1 - c2) shape(v_r / V)`` on the open-valve part V > v_r."""
    if target == law.c1:
        return _constant(law.c1, target, f"a closed relief valve (V <= {law.v_relief:g})")
    if law.c1 == law.c2:
        return np.empty(0)
    y = (target - law.c2) / (law.c1 - law.c2)
    if not 0.0 < y < 1.0:
        return np.empty(0)
    from scipy.optimize import brentq     # here, not at the top: scipy.optimize costs ~0.4 s

    r = brentq(lambda r: _relief_shape(r) - y, 0.0, 1.0, xtol=1e-17, rtol=1e-15)
    return np.array([law.v_relief / r])


@lru_cache(maxsize=16)
def _cached_grid(law, lo: float, hi: float, n: int):
    grid = np.geomspace(lo, hi, n)
    values = equivalent_damping(law, grid)
    grid.flags.writeable = values.flags.writeable = False
    return grid, values


def _grid(law, lo, hi, n):
    """``c_eq`` on the log grid, cached per law (a sweep inverts many targets)."""
    try:
        return _cached_grid(law, lo, hi, n)
    except TypeError:                              # an unhashable law: no cache
        grid = np.geomspace(lo, hi, n)
        return grid, equivalent_damping(law, grid)


def _bracketed_inverse(law, target, v_range, n_grid) -> np.ndarray:
    lo, hi = float(v_range[0]), float(v_range[1])
    if not 0 < lo < hi:
        raise ModelError(f"v_range must satisfy 0 < lo < hi, got {v_range!r}")
    grid, values = _grid(law, lo, hi, int(n_grid))
    g = values - target
    roots = list(grid[g == 0.0])
    idx = np.nonzero(g[:-1] * g[1:] < 0)[0]

    def f(v):
        return float(equivalent_damping(law, np.array([v]))[0]) - target

    from scipy.optimize import brentq     # here, not at the top: scipy.optimize costs ~0.4 s

    for i in idx:
        roots.append(brentq(f, grid[i], grid[i + 1], xtol=1e-14 * grid[i], rtol=1e-15))
    return np.unique(np.asarray(roots, dtype=float))
