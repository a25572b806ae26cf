"""The paper's equation sets as parameter vectors of the one compiled kernel.

Each builder returns the flat ``p`` of :func:`groundres.timedomain.kernel.integrate`
(time ``tau = p0 t``, the paper's scaled variables):

``mbc_params``
    Eqs. (21)-(23), multiblade, state ``(x~, eta~, phi~, x~', eta~', phi~')``,
    with the exact damper law ``F(x~')``; the matrices are those of
    :func:`groundres.model.multiblade.mck`.
``blades_params``
    The individual-blade equations with state ``(x~, xi_1..xi_n, x~', xi_1'..xi_n')``
    (lag angles in radians): the full nonlinear Eq. (A1) (``kinematics="exact"``),
    its second-order form (A2) (``"second_order"``; the centrifugal stiffness is
    ``nu0^2 w^2``, the paper prints ``w nu0^2``) or the linear Eqs. (1)-(2). In the
    kernel's terms: total mass 1, blade first moment ``S = kappa`` and inertia
    ``I = n kappa^2 / (2 eps)`` (so ``S^2 / I = 2 eps / n`` and ``S / M = kappa``),
    ``e S = nu0^2 I``, lag spring ``pb0^2 I``, lag damper ``2 nb_k I``.
``forced_params``
    Eq. (25) ``x'' + b x'|x'| + wn^2 x = F sin(w t)``, or with ``amplitude`` Eq. (26),
    its quasilinear counterpart with damping ``8 w A b / (3 pi)``.

A speed profile (``speed``: a ramp or a table, :func:`groundres.timedomain.kernel.pack`)
replaces the constant ``omega`` for spin-up studies.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ModelError
from ..model.damper_law import DamperLaw
from ..model.multiblade import speed_matrices
from ..model.paper_form import PaperForm
from .kernel import EXACT, LINEAR, SECOND_ORDER, pack

__all__ = ["KINEMATICS", "damper_element", "mbc_params", "blades_params", "ground_params",
           "ground_multiblade_params", "forced_params", "quasilinear_amplitude", "state_size"]

KINEMATICS = {"linear": LINEAR, "exact": EXACT, "second_order": SECOND_ORDER}


def damper_element(law: DamperLaw, target) -> list:
    """The kernel element rows ``(target, law, params, table)`` of a damper law."""
    return [(target, name, params, table) for name, params, table in law.kernel_terms()]


def _speed(omega, speed):
    return (0, (float(omega),)) if speed is None else speed


def mbc_params(model: PaperForm, omega: float, *, speed=None) -> np.ndarray:
    """Kernel parameters of the multiblade Eqs. (21)-(23) at rotor speed ``omega``."""
    model.require_isotropic("the multiblade equations (21)-(23)")
    m, c0, c1, k0, k1, k2, k3 = speed_matrices(model)
    return pack(mass=m, c0=c0, c1=c1, k0=k0, k1=k1, k2=k2, k3=k3,
                elements=damper_element(model.damper, [1.0, 0.0, 0.0]),
                speed=_speed(omega, speed))


def blades_params(model: PaperForm, omega: float, kinematics: str = "exact", *,
                  speed=None) -> np.ndarray:
    """Kernel parameters of the individual-blade equations (A1), (A2) or (1)-(2)."""
    if kinematics not in KINEMATICS:
        raise ModelError(f"kinematics must be one of {sorted(KINEMATICS)}, got {kinematics!r}")
    kappa = model.require_kappa("the individual-blade equations (A1), (A2)")
    n = model.n_blades
    inertia = n * kappa ** 2 / (2.0 * model.epsilon)
    psi0 = 2.0 * np.pi * np.arange(n) / n
    blades = np.column_stack([
        np.full(n, inertia), np.full(n, kappa), np.full(n, model.nu0 ** 2 * inertia),
        np.zeros(n), np.full(n, model.pb0 ** 2 * inertia), 2.0 * model.blade_dampings * inertia,
        psi0])
    return pack(mass=[[1.0]], c0=[[2.0 * model.n0]], k0=[[1.0]], hub=[[1.0], [0.0]],
                blades=blades, kinematics=KINEMATICS[kinematics],
                elements=damper_element(model.damper, [1.0]), speed=_speed(omega, speed))


def ground_params(model, speed: float, kinematics: str = "linear", *,
                  profile=None) -> np.ndarray:
    """Kernel parameters of the individual-blade equations of a GroundModel.

    State ``(q, zeta_1..zeta_n, q', zeta')``: the fuselage coordinates (the
    model's units, SI for a helicopter) and the blades' lag angles (rad).
    ``kinematics`` ``"linear"`` is the GroundModel's own equations (linear in the
    small motions: the model of every linear analysis and of the equivalent
    linearisation) with the elements' exact laws; ``"exact"`` keeps the blade
    kinematics nonlinear (``sin zeta``, ``(W + zeta')^2``), ``"second_order"``
    their second-order form. ``profile`` a speed profile of :func:`pack` (spin-up).
    """
    from ..model.elements import targets

    if kinematics not in KINEMATICS:
        raise ModelError(f"kinematics must be one of {sorted(KINEMATICS)}, got {kinematics!r}")
    r = model.rotor
    n = r.n_blades
    blades = np.column_stack([
        r.column("inertia"), r.column("first_moment"),
        r.column("hinge_offset") * r.column("first_moment"),
        r.column("mass") * r.column("hinge_offset"), r.column("lag_spring"),
        r.column("lag_damper"), 2.0 * np.pi * np.arange(n) / n])
    elements = []
    for t in targets(model):
        elements += damper_element(t.law, ("blade", t.blade) if t.on_blade else t.vector)
    fus = model.fuselage
    return pack(mass=model.body_mass, c0=fus.damping, k0=fus.stiffness, hub=fus.hub,
                blades=blades, kinematics=KINEMATICS[kinematics], elements=elements,
                speed=_speed(speed, profile))


def ground_multiblade_params(model, speed: float, *, profile=None) -> np.ndarray:
    """Kernel parameters of the multiblade equations of a GroundModel (identical blades,
    n >= 3, elements on fuselage coordinates or the hub only).

    State ``(q, lag multiblade coordinates, their rates)``
    (:meth:`~groundres.model.ground.GroundModel.multiblade_matrices`): an
    independent route to the same motion as :func:`ground_params` with
    ``kinematics="linear"`` (the Coleman transform in the time domain).
    """
    from ..model.elements import targets

    mass, c0, c1, k0, k1, k2, k3 = model.multiblade_matrices()
    size = mass.shape[0]
    elements = []
    for t in targets(model):
        if t.on_blade:
            raise ModelError("the multiblade equations carry elements on the fuselage only; "
                             f"element {t.element + 1} acts on a blade")
        vec = np.zeros(size)
        vec[:model.n_body] = t.vector
        elements += damper_element(t.law, vec)
    return pack(mass=mass, c0=c0, c1=c1, k0=k0, k1=k1, k2=k2, k3=k3, elements=elements,
                speed=_speed(speed, profile))


def forced_params(b: float, wn: float, force: float, w: float,
                  amplitude: float | None = None) -> np.ndarray:
    """Kernel parameters of Eq. (25) (``amplitude`` None) or Eq. (26).

    For Eq. (26) ``amplitude`` is the response amplitude A in the quasilinear
    damping ``8 w A b / (3 pi)``; :func:`quasilinear_amplitude` gives the
    self-consistent value.
    """
    values = [b, wn, force, w, 0.0 if amplitude is None else amplitude]
    for name, v in zip(("b", "wn", "F", "w", "A"), values):
        if not (isinstance(v, (int, float, np.floating)) and math.isfinite(v) and v >= 0):
            raise ModelError(f"{name} must be a finite number >= 0, got {v!r}")
    if amplitude is None:
        return pack(mass=[[1.0]], c0=[[0.0]], k0=[[wn * wn]],
                    elements=[([1.0], "quadratic", (b,), None)], forcing=(w, [force]))
    c = 8.0 * w * amplitude * b / (3.0 * math.pi)
    return pack(mass=[[1.0]], c0=[[c]], k0=[[wn * wn]], forcing=(w, [force]))


def quasilinear_amplitude(b: float, wn: float, force: float, w: float) -> float:
    """Steady amplitude A of Eq. (26), solved self-consistently.

    ``A^2 [(wn^2 - w^2)^2 + (8 b w^2 A / (3 pi))^2] = F^2`` is a quadratic in
    ``u = A^2``: ``q^2 u^2 + d^2 u - F^2 = 0`` with ``q = 8 b w^2 / (3 pi)``.
    """
    d2 = (wn * wn - w * w) ** 2
    q2 = (8.0 * b * w * w / (3.0 * math.pi)) ** 2
    if q2 == 0.0:
        return abs(force) / math.sqrt(d2) if d2 > 0 else math.inf
    u = 2.0 * force * force / (d2 + math.sqrt(d2 * d2 + 4.0 * q2 * force * force))
    return math.sqrt(u)


def state_size(params: np.ndarray) -> int:
    """Length of the state vector of the kernel parameter vector ``params``."""
    return 2 * (int(params[0]) + int(params[1]))
