"""What are a GroundModel's equations as a harmonic-balance system: periodic in multiblade
coordinates, on a 2-torus in individual-blade coordinates, or periodic in the azimuth
(locked to the rotor)?

The equations are those :func:`groundres.timedomain.simulate.simulate` integrates with
``kinematics="linear"`` (:mod:`groundres.timedomain.kernel`, LINEAR): the linear
individual-blade equations of :meth:`~groundres.model.ground.GroundModel.periodic_matrices`,
the rotor's steady centrifugal force on the hub and every element's exact law,

    M(psi) u'' + C(psi; W) u' + K(psi; W) u + sum_e b_e F_e(b_e . u, b_e . u')
        = T^T sum_k (S_k + m_k e_k) W^2 (cos psi_k, sin psi_k),        u = (q, zeta),

``psi = W t`` the azimuth of blade 1 (``psi_k = psi + 2 pi k / n``), ``C = C_0 + W C_1``,
``K = K_0 + W^2 K_2``: polynomial in the rotor speed W, which is also the base frequency of
the second angle of the torus ``(theta_1, theta_2) = (a t, W t)`` (``a`` the unknown
self-excited frequency). The force on the right is the imbalance of dissimilar blades (zero
for identical first moments and masses); without it every law of
:mod:`groundres.model.dampers` being odd, the solution has the symmetry
``u(theta_1 + pi, theta_2) = -u(theta_1, theta_2)`` and only odd ``k_1`` are kept.

**The half-turn of the rotor** (:func:`half_turn`): the blade terms of the linear
kinematics are odd in ``(cos psi_k, sin psi_k)`` times a lag angle, so turning the rotor by
half a revolution (``theta_2 + pi``) and changing every lag angle's sign leaves the equations
as they were when every law on a blade is odd and no imbalance forces the hub (checked on
the coefficients themselves, :class:`~groundres.numerics.harmonic_system.HalfTurn`). The
steady states the seeds reach have that symmetry (the fuselage's harmonics have even ``k_2``,
the blades' odd ``k_2``); a solve from a symmetric start is done on that half of the
unknowns (:meth:`~groundres.nonlinear.harmonic.HarmonicSolver.equations`).

**Locked route** (the rotor-locked steady state): where the rest state's critical Floquet
multiplier is real, the motion locks to the rotor and the steady state is periodic in the
azimuth alone, of period ``s`` revolutions (s = 1 for a positive multiplier, 2 for a
negative one: period-doubled): the same individual-blade equations on one angle
``theta = W t / s`` (``psi = s theta``), polynomial in its base frequency ``p = W / s``
(``C = C_0 + s p C_1``, ``K = K_0 + s^2 p^2 K_2``). Every frequency is known: no phase
condition, the solution is isolated (the equations are not autonomous in psi).

**Multiblade route** (identical blades, n >= 3, velocity laws on fuselage coordinates only:
the condition of the simulation's multiblade route): in the Coleman coordinates of
:meth:`~groundres.model.ground.GroundModel.multiblade_matrices` the equations have constant
coefficients ``M q'' + (C0 + W C1) q' + (K0 + W K1 + W^2 K2) q + sum_e b_e F_e = 0``: a
periodic solution, one angle ``a t``.

A velocity law's slope is its own (:meth:`DamperLaw.slope
<groundres.model.damper_law.DamperLaw.slope>`: closed forms, a central difference in the
base class); a law of displacement and velocity (the elastomer) is differenced at each grid
point (step ``1e-7 (1 + |x|)``).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import ModelError
from ..model.elements import same_laws_on_every_blade, targets
from ..model.ground import GroundModel, as_model
from ..numerics.fourier import TorusBasis
from ..numerics.harmonic_system import HalfTurn, HarmonicSystem

__all__ = ["MULTIBLADE", "TORUS", "LOCKED", "multiblade_form", "harmonic_route", "law_slopes",
           "has_imbalance",
           "ground_system", "signal_names", "basis_for", "is_odd", "half_turn",
           "modulation_order"]

MULTIBLADE, TORUS, LOCKED = "multiblade", "torus", "locked"


def multiblade_form(model) -> bool:
    """Identical blades (n >= 3) and velocity laws on fuselage coordinates only: the
    multiblade equations hold the motion with constant coefficients."""
    g = as_model(model)
    if not g.has_multiblade_form:
        return False
    return all(t.vector is not None and t.law.velocity_only for t in targets(g))


def harmonic_route(model, route: str | None = None) -> str:
    """``route`` checked against the model, or the default: multiblade where it holds."""
    applies = multiblade_form(model)
    if route is None:
        return MULTIBLADE if applies else TORUS
    if route not in (MULTIBLADE, TORUS, LOCKED):
        raise ModelError(f"route must be {MULTIBLADE!r}, {TORUS!r} or {LOCKED!r}, got "
                         f"{route!r}")
    if route == MULTIBLADE and not applies:
        raise ModelError("route 'multiblade' needs identical blades (n >= 3) and velocity "
                         "laws on fuselage coordinates only")
    return route


def law_slopes(law, x, v):
    """``(F, dF/dx, dF/dv)`` of a damper law at arrays ``x``, ``v`` (module docstring);
    ``dF/dx`` is None for a velocity law."""
    x, v = np.asarray(x, dtype=float), np.asarray(v, dtype=float)
    hv = 1e-7 * (1.0 + np.abs(v))
    if law.velocity_only:
        return law.force(v), None, law.slope(v)
    hx = 1e-7 * (1.0 + np.abs(x))
    f = law.force_xv(x, v)
    return (f, (law.force_xv(x + hx, v) - law.force_xv(x - hx, v)) / (2.0 * hx),
            (law.force_xv(x, v + hv) - law.force_xv(x, v - hv)) / (2.0 * hv))


def is_odd(law) -> bool:
    """``F(-x, -v) = -F(x, v)`` at sample points (every shipped law is odd)."""
    x = np.array([0.3, -1.2, 2.5, 1e-3, 0.0])
    v = np.array([0.7, 0.1, -3.0, -2e-3, 1.5])
    f = np.asarray(law.force_xv(x, v), dtype=float)
    return bool(np.allclose(np.asarray(law.force_xv(-x, -v), dtype=float), -f,
                            rtol=1e-12, atol=1e-12 * max(1.0, float(np.max(np.abs(f))))))


class _Elements:
    """``f(u, v)`` and its derivatives for the kept signals (the nonlinear callable)."""

    def __init__(self, laws, vectors):
        self.laws = laws
        self.vectors = vectors          # (n_el, k): each element's direction in kept signals

    def __call__(self, u, v):
        k = u.shape[1]
        f = np.zeros_like(u)
        fu = np.zeros((u.shape[0], k, k))
        fv = np.zeros_like(fu)
        any_x = False
        for law, b in zip(self.laws, self.vectors):
            force, dx, dv = law_slopes(law, u @ b, v @ b)
            bb = np.outer(b, b)
            f += force[:, None] * b[None, :]
            fv += dv[:, None, None] * bb[None]
            if dx is not None:
                any_x = True
                fu += dx[:, None, None] * bb[None]
        return f, (fu if any_x else None), fv


def signal_names(model: GroundModel, route: str) -> tuple:
    """Names of the signals: multiblade coordinates, or fuselage then ``lag1..lagn``."""
    if route == MULTIBLADE:
        return model.coordinate_names
    return model.fuselage.names + tuple(f"lag{k + 1}" for k in range(model.n_blades))


def _elements(model: GroundModel, route: str):
    size = len(signal_names(model, route))
    m = model.n_body
    laws, full = [], []
    for t in targets(model):
        b = np.zeros(size)
        if t.on_blade:
            b[m + t.blade] = 1.0
        else:
            b[:m] = t.vector
        laws.append(t.law)
        full.append(b)
    if not full:
        return None, ()
    full = np.array(full)
    kept = tuple(int(j) for j in np.flatnonzero(np.any(full != 0.0, axis=0)))
    return _Elements(laws, full[:, kept]), kept


def _imbalance(model: GroundModel, psi) -> np.ndarray:
    """``T^T sum_k (S_k + m_k e_k) (cos psi_k, sin psi_k)`` per unit W^2, (len(psi), m + n)."""
    r = model.rotor
    n, m = model.n_blades, model.n_body
    w = r.column("first_moment") + r.column("mass") * r.column("hinge_offset")
    az = psi[:, None] + 2.0 * np.pi * np.arange(n) / n
    fx, fy = (w * np.cos(az)).sum(axis=1), (w * np.sin(az)).sum(axis=1)
    out = np.zeros((psi.size, m + n))
    out[:, :m] = fx[:, None] * model.fuselage.hub[0] + fy[:, None] * model.fuselage.hub[1]
    return out


def has_imbalance(model: GroundModel) -> bool:
    """Dissimilar first moments or masses: a steady hub force at the rotor frequency."""
    psi = np.linspace(0.0, 2.0 * np.pi, 7, endpoint=False)
    f = _imbalance(model, psi)
    r = model.rotor
    scale = float(np.max(r.column("first_moment")))
    return bool(np.max(np.abs(f)) > 1e-12 * scale)


def basis_for(model: GroundModel, route: str, harmonics) -> TorusBasis:
    """The basis of ``route`` with ``harmonics`` (H, or (H1, H2) on the torus): odd in the
    self-excited angle unless the blades' imbalance forces the rotor frequency; every
    harmonic of the azimuth and the mean on the locked route (no self-excited angle)."""
    g = as_model(model)
    if route == LOCKED:
        return TorusBasis.periodic(int(np.atleast_1d(harmonics)[0]))
    odd = all(is_odd(t.law) for t in targets(g)) and not (route == TORUS and has_imbalance(g))
    if route == MULTIBLADE:
        h = int(np.atleast_1d(harmonics)[0])
        return TorusBasis.periodic(h, odd=odd)
    h1, h2 = (int(x) for x in np.broadcast_to(np.atleast_1d(harmonics), (2,)))
    return TorusBasis.torus(h1, h2, odd=odd)


def half_turn(model, route: str) -> HalfTurn | None:
    """The rotor's half-turn symmetry of the torus equations (module docstring) where every
    law on a blade is odd and no imbalance forces the hub (the coefficients are checked
    when the system is built); None on the multiblade route or otherwise."""
    g = as_model(model)
    if route != TORUS or has_imbalance(g) or not all(is_odd(t.law) for t in targets(g)
                                                      if t.on_blade):
        return None
    return HalfTurn(1, (1,) * g.n_body + (-1,) * g.n_blades)


def modulation_order(model, route: str) -> int | None:
    """The lowest rotor harmonic ``k2 != 0`` of the fuselage's motion on a cyclic-symmetric
    rotor's torus, or None where the rotor is not cyclic-symmetric (every ``k2`` may appear).

    Identical blades carrying the same laws: turning the rotor by one blade spacing and
    renumbering the blades leaves the torus equations as they were, and the torus the
    seeds reach (its fuselage motion led by the harmonic (1, 0)) is invariant under that
    turn, so the fuselage's harmonics have ``k2`` a multiple of n; with the half-turn
    (:func:`half_turn`) also even: ``2 n`` for an odd n. The fuselage's motion is
    quasi-periodic through these harmonics only (``(k1, 0)`` are multiples of one
    frequency), so a truncation ``H2 < modulation_order`` cannot hold the modulation at
    all, and its amplitudes cannot show that it is missing (3 blades with quadratic lag
    dampers at 250 rpm: (7, 5) settled to 1e-3 with a periodic fuselage, 5.4e-4 below the
    simulated x; (9, 7), which holds k2 = 6, is within 1.3e-5 of it and quasi-periodic, as
    the simulation is); any other harmonic of the fuselage is aliasing of the time grid."""
    g = as_model(model)
    n = g.n_blades
    if route != TORUS or n < 2 or has_imbalance(g) or not same_laws_on_every_blade(g):
        return None
    return 2 * n if n % 2 and half_turn(g, route) is not None else n


def ground_system(model, basis: TorusBasis, route: str, symmetric: bool = False,
                  revolutions: int = 1) -> HarmonicSystem:
    """The harmonic-balance system of ``model`` (module docstring), polynomial in the rotor
    speed ``p = W`` (``p = W / revolutions`` on the locked route, ``revolutions`` its
    period in revolutions): one system serves every speed. ``symmetric``: declare the
    rotor's half-turn (:func:`half_turn`) where the model has it."""
    g = as_model(model)
    system = _system(g, basis, route, int(revolutions))
    sym = half_turn(g, route) if symmetric else None
    if sym is not None and sym.holds(system.linear, system.forcing, basis.grid):
        return dataclasses.replace(system, symmetry=sym)
    return system


def _system(g, basis, route, revolutions):
    fun, kept = _elements(g, route)
    if route == MULTIBLADE:
        mass, c0, c1, k0, k1, k2, _ = g.multiblade_matrices()
        return HarmonicSystem(basis, linear=((k0, k1, k2), (c0, c1), mass), nonlinear=fun,
                              nonlinear_signals=kept)
    # the azimuth is the torus's second angle, or s times the locked route's one angle,
    # whose base frequency p = W / s the coefficients are then polynomial in
    locked = route == LOCKED
    s = revolutions if locked else 1
    psi = s * basis.angles()[0] if locked else basis.angles()[1]
    m0, c0, k0 = g.periodic_matrices(0.0, psi)
    _, c1, k1 = g.periodic_matrices(1.0, psi)
    shape = basis.grid + m0.shape[1:]

    def grid(a):
        """Samples along the azimuth (N2, ...) on the basis grid."""
        return a.copy() if locked else np.broadcast_to(a[None], basis.grid + a.shape[1:]).copy()

    linear = ((grid(k0), np.zeros(shape), s * s * grid(k1 - k0)),
              (grid(c0), s * grid(c1 - c0)), grid(m0))
    forcing = ()
    if has_imbalance(g):
        f = s * s * grid(_imbalance(g, psi))
        forcing = (np.zeros(m0.shape[1]), np.zeros(m0.shape[1]), f)
    return HarmonicSystem(basis, linear=linear, nonlinear=fun, nonlinear_signals=kept,
                          forcing=forcing, parameter_angles=(0,) if locked else (1,))
