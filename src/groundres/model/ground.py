"""The general rotorcraft on its landing gear: any fuselage, any rotor, one assembled model.

A :class:`GroundModel` is a fuselage (:class:`Fuselage`: m coordinates with mass,
damping and stiffness matrices and the hub's in-plane participation T) carrying
a rotor (:class:`Rotor`: n >= 2 equally spaced, possibly dissimilar
:class:`Blade`\\ s; the parts are :mod:`groundres.model.components`) and, for the
nonlinear analyses, a set of nonlinear elements.
Every linear analysis of the package works on its two assembled forms:

* :meth:`GroundModel.periodic_matrices`: the individual-blade equations, linear
  in the small motions, periodic in the azimuth (the general form of Tongue's
  Eqs. 1-2; Floquet theory);
* :meth:`GroundModel.multiblade_matrices`: for n >= 3 identical blades, the
  Coleman (multiblade) transform makes them constant-coefficient (Eqs. 7-9 in
  general): collective, cyclic (1c, 1s), higher cyclic and differential lag
  coordinates, ``C = C0 + W C1``, ``K = K0 + W K1 + W^2 K2 + W' K3``.

The equations (derived by Lagrange's equations, ``tests/timedomain/test_kernel_derivation.py``
and ``tests/model/test_ground.py``): with the hub displacement ``(x_h, y_h) = T q``,
blade azimuths ``psi_k = W t + 2 pi k / n`` and ``s_k, c_k = sin psi_k, cos psi_k``,

    M q'' + C q' + K q = T^T sum_k S_k [ (zeta_k'' - W^2 zeta_k) (s_k, -c_k)
                                        + 2 W zeta_k' (c_k, s_k) ]
    I_k zeta_k'' + C_k zeta_k' + (K_k + e_k S_k W^2) zeta_k = S_k (s_k, -c_k) . T q''

where M includes the blades' masses at the hub (``M = M_fuselage + sum m_k T^T T``).
The paper's model is the case m = 1, ``T = (1, 0)``, identical blades
(:func:`from_rotorcraft`, in the paper's scaled units: total mass 1, p0 = 1).

Units are consistent but free: SI for a helicopter (rad/s), the paper's scaled
units for a nondimensional model (omega~).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ModelError
from ..validation import check_int
from .components import Blade, Fuselage, Rotor, frozen_array
from .elements import Element, linearised

__all__ = ["Blade", "Rotor", "Fuselage", "GroundModel", "from_rotorcraft", "as_ground",
           "multiblade_coordinates"]


def multiblade_coordinates(n_blades: int) -> tuple:
    """Names of the multiblade lag coordinates of n >= 3 blades, in assembly order.

    ``("lag 0", "lag 1c", "lag 1s", ["lag 2c", "lag 2s", ...], ["lag d"])``: the
    collective, the cyclic pair coupled to the hub, the higher cyclic pairs and,
    for even n, the differential (reactionless) coordinate; n in all.
    """
    n = check_int("n_blades", n_blades, 3)
    names = ["lag 0", "lag 1c", "lag 1s"]
    for h in range(2, (n - 1) // 2 + 1):
        names += [f"lag {h}c", f"lag {h}s"]
    if n % 2 == 0:
        names.append("lag d")
    return tuple(names)


@dataclass(frozen=True, eq=False)
class GroundModel:
    """A rotorcraft on its landing gear (module docstring): fuselage + rotor (+ elements).

    Attributes
    ----------
    fuselage : Fuselage
    rotor : Rotor
    elements : tuple
        Nonlinear elements (:mod:`groundres.model.elements`), empty for a linear model.
    name : str
    units : str
        ``"SI"`` (speeds in rad/s) or ``"scaled"`` (the paper's omega~).
    """

    fuselage: Fuselage
    rotor: Rotor
    elements: tuple = ()
    name: str = "model"
    units: str = "SI"
    body_mass: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        if not isinstance(self.fuselage, Fuselage) or not isinstance(self.rotor, Rotor):
            raise ModelError("GroundModel needs a Fuselage and a Rotor")
        if self.units not in ("SI", "scaled"):
            raise ModelError(f"units must be 'SI' or 'scaled', got {self.units!r}")
        object.__setattr__(self, "elements", tuple(self.elements))
        t = self.fuselage.hub
        object.__setattr__(self, "body_mass",
                           frozen_array(self.fuselage.mass + self.rotor.mass * (t.T @ t)))
        self._check_effective_mass()

    def _check_effective_mass(self) -> None:
        """The coupled mass matrix must stay positive definite at every azimuth."""
        psi = np.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
        for p in psi:
            mass = self.periodic_mass(p)
            if np.min(np.linalg.eigvalsh(0.5 * (mass + mass.T))) <= 0:
                raise ModelError(
                    "the coupled mass matrix is not positive definite: the blades' first "
                    "moments are too large for the fuselage mass (eps = n S^2/(2 I M) must "
                    "stay below 1, and below 1/2 for a two-bladed rotor)")

    # -- sizes and labels ------------------------------------------------------------
    @property
    def n_blades(self) -> int:
        return self.rotor.n_blades

    @property
    def n_body(self) -> int:
        return self.fuselage.n_coordinates

    @property
    def is_identical(self) -> bool:
        """Identical blades: the multiblade transform gives constant coefficients."""
        return self.rotor.is_identical

    @property
    def has_multiblade_form(self) -> bool:
        return self.is_identical and self.n_blades >= 3

    def with_rotor(self, rotor: Rotor) -> "GroundModel":
        return replace(self, rotor=rotor)

    def with_fuselage(self, fuselage: Fuselage) -> "GroundModel":
        return replace(self, fuselage=fuselage)

    def with_elements(self, elements) -> "GroundModel":
        return replace(self, elements=tuple(elements))

    # -- the individual-blade equations -----------------------------------------------
    def _blade_arrays(self):
        r = self.rotor
        return (r.column("inertia"), r.column("first_moment"),
                r.column("hinge_offset") * r.column("first_moment"), r.column("lag_spring"),
                r.column("lag_damper"))

    def periodic_mass(self, psi: float) -> np.ndarray:
        """Coupled mass matrix of the individual-blade equations at azimuth ``psi``."""
        m_, c_, _ = self.periodic_matrices(1.0, np.array([psi]))
        return m_[0]

    def periodic_matrices(self, omega: float, psi):
        """``M(psi), C(psi), K(psi)`` of the linear individual-blade equations, (k, N, N).

        Coordinates ``(q, zeta_1 .. zeta_n)``, ``N = m + n``, at rotor speed ``omega``
        and blade-1 azimuths ``psi`` (shape (k,)). Constant speed (no ``omega'``).
        """
        psi = np.atleast_1d(np.asarray(psi, dtype=float))
        n, m = self.n_blades, self.n_body
        inertia, s1, es, kz, cz = self._blade_arrays()
        t = self.fuselage.hub
        az = psi[:, None] + 2.0 * np.pi * np.arange(n) / n          # (k, n)
        sk, ck = np.sin(az), np.cos(az)
        w = float(omega)
        size = m + n
        mass = np.zeros((psi.size, size, size))
        damp = np.zeros_like(mass)
        stiff = np.zeros_like(mass)
        mass[:, :m, :m] = self.body_mass
        damp[:, :m, :m] = self.fuselage.damping
        stiff[:, :m, :m] = self.fuselage.stiffness
        # hub force of the rotor: T^T S [(zeta'' - w^2 zeta)(s, -c) + 2 w zeta' (c, s)]
        ax = s1 * sk                                                # acceleration, x
        ay = -s1 * ck                                               # acceleration, y
        couple_acc = t[0][None, :, None] * ax[:, None, :] + t[1][None, :, None] * ay[:, None, :]
        couple_vel = 2.0 * w * (t[0][None, :, None] * (s1 * ck)[:, None, :]
                                + t[1][None, :, None] * (s1 * sk)[:, None, :])
        mass[:, :m, m:] = -couple_acc
        damp[:, :m, m:] = -couple_vel
        stiff[:, :m, m:] = w * w * couple_acc
        mass[:, m:, :m] = -np.transpose(couple_acc, (0, 2, 1))
        idx = m + np.arange(n)
        mass[:, idx, idx] = inertia
        damp[:, idx, idx] = cz
        stiff[:, idx, idx] = kz + es * w * w
        return mass, damp, stiff

    # -- the multiblade equations -----------------------------------------------------
    def multiblade_matrices(self):
        """``M, C0, C1, K0, K1, K2, K3`` of the multiblade equations (identical blades, n >= 3).

        Coordinates: the fuselage's, then :func:`multiblade_coordinates`. The rows of
        the cyclic pair coupled to the hub are scaled by n/2 so that M is symmetric;
        ``C = C0 + W C1``, ``K = K0 + W K1 + W^2 K2 + W' K3`` at rotor speed W.
        """
        if not self.has_multiblade_form:
            raise ModelError("the multiblade equations need n >= 3 identical blades; this "
                             f"rotor has {self.n_blades} "
                             f"{'identical' if self.is_identical else 'dissimilar'} blades "
                             "(use the individual-blade, Floquet analysis)")
        n, m = self.n_blades, self.n_body
        blade = self.rotor.blades[0]
        inertia, s1, cz, kz = blade.inertia, blade.first_moment, blade.lag_damper, \
            blade.lag_spring
        es = blade.hinge_offset * s1
        names = multiblade_coordinates(n)
        size = m + n
        mats = [np.zeros((size, size)) for _ in range(7)]
        mass, c0, c1, k0, k1, k2, k3 = mats
        mass[:m, :m] = self.body_mass
        c0[:m, :m] = self.fuselage.damping
        k0[:m, :m] = self.fuselage.stiffness
        skew = np.array([[0.0, 1.0], [-1.0, 0.0]])
        j = m
        for name in names:
            if name in ("lag 0", "lag d"):
                mass[j, j], c0[j, j], k0[j, j], k2[j, j] = inertia, cz, kz, es
                j += 1
                continue
            if name.endswith("s"):
                continue
            h = int(name[4:-1])
            f = 0.5 * n if h == 1 else 1.0                          # symmetric M
            blk = slice(j, j + 2)
            mass[blk, blk] = f * inertia * np.eye(2)
            c0[blk, blk] = f * cz * np.eye(2)
            c1[blk, blk] = f * 2.0 * h * inertia * skew
            k0[blk, blk] = f * kz * np.eye(2)
            k1[blk, blk] = f * h * cz * skew
            k2[blk, blk] = f * (es - h * h * inertia) * np.eye(2)
            k3[blk, blk] = f * h * inertia * skew
            if h == 1:                                              # the hub coupling
                t = self.fuselage.hub
                mass[:m, j] = mass[j, :m] = f * s1 * t[1]           # cos row: + S y_h''
                mass[:m, j + 1] = mass[j + 1, :m] = -f * s1 * t[0]  # sin row: - S x_h''
            j += 2
        return mass, c0, c1, k0, k1, k2, k3

    def multiblade_mck(self, omega: float):
        """``M, C, K`` of the multiblade equations at the constant rotor speed ``omega``."""
        mass, c0, c1, k0, k1, k2, _ = self.multiblade_matrices()
        w = float(omega)
        return mass, c0 + w * c1, k0 + w * k1 + w * w * k2

    @property
    def coordinate_names(self) -> tuple:
        """Coordinate names of the multiblade form (fuselage, then lag coordinates)."""
        return self.fuselage.names + multiblade_coordinates(self.n_blades)

    # -- export ---------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {"name": self.name, "units": self.units, "fuselage": self.fuselage.to_dict(),
                "rotor": self.rotor.to_dict(),
                "elements": [e.to_dict() for e in self.elements]}


def from_rotorcraft(model) -> GroundModel:
    """The paper's nondimensional model (:class:`~groundres.model.Rotorcraft`) as a GroundModel.

    In the paper's scaled units: total mass 1, gear stiffness 1 (p0 = 1), fuselage
    damping ``2 n0~``; blade first moment ``S = kappa`` (1 if unknown: it scales the
    lag coordinates only), inertia ``I = n kappa^2 / (2 eps)`` (so ``n S^2 / (2 I M) =
    eps``), ``e S = nu0^2 I``, lag spring ``pb0^2 I``, lag damper ``2 nb_k I``; the
    blades' mass is put in the fuselage (M = 1 already holds it). The linear lag
    coordinates are then the paper's: ``eta~ = kappa (n/2) zeta_1s``,
    ``phi~ = kappa (n/2) zeta_1c``.
    """
    kappa = 1.0 if model.kappa is None else float(model.kappa)
    n = model.n_blades
    if n == 2 and not model.epsilon < 0.5:
        raise ModelError(f"epsilon must be in (0, 0.5) for a two-bladed rotor (the inertia "
                         f"matrix of Eqs. 1-2 is singular otherwise), got {model.epsilon:g}")
    inertia = n * kappa ** 2 / (2.0 * model.epsilon)
    blades = tuple(Blade(mass=0.0, first_moment=kappa, inertia=inertia,
                         hinge_offset=model.nu0 ** 2 * inertia / kappa,
                         lag_spring=model.pb0 ** 2 * inertia, lag_damper=2.0 * nb * inertia)
                   for nb in model.blade_dampings)
    fuselage = Fuselage(mass=[[1.0]], damping=[[2.0 * model.n0]], stiffness=[[1.0]],
                        hub=[[1.0], [0.0]], names=("x",))
    return GroundModel(fuselage=fuselage, rotor=Rotor(blades),
                       elements=(Element(law=model.damper, at="x"),), name="rotorcraft",
                       units="scaled")


def as_ground(model, *, linear: bool = False) -> GroundModel:
    """A GroundModel (a paper Rotorcraft is converted by :func:`from_rotorcraft`).

    With ``linear`` the elements' small-motion stiffness and damping are added
    (:func:`groundres.model.elements.linearised`): the model of the linear analyses.
    """
    ground = model if isinstance(model, GroundModel) else from_rotorcraft(model)
    if linear:
        ground = linearised(ground)
    return ground
