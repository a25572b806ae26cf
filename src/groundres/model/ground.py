"""The general rotorcraft on its landing gear: any fuselage, any rotor, one assembled model.

A :class:`GroundModel` is a fuselage (:class:`Fuselage`: m coordinates with mass,
damping and stiffness matrices and the hub's in-plane participation T) carrying
a rotor (:class:`Rotor`: n >= 2 equally spaced, possibly dissimilar
:class:`Blade`\\ s) and, for the nonlinear analyses, a set of nonlinear elements.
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
from ..validation import check_int, check_real
from .elements import Element, linearised

__all__ = ["Blade", "Rotor", "Fuselage", "GroundModel", "from_rotorcraft", "as_ground",
           "multiblade_coordinates"]


def _frozen(a) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a


@dataclass(frozen=True)
class Blade:
    """One lag-hinged blade (SI, or the model's consistent units).

    Parameters
    ----------
    mass : float
        Blade mass m (kg), >= 0.
    first_moment : float
        ``S = int r dm`` about the lag hinge (kg m), > 0.
    inertia : float
        ``I = int r^2 dm`` about the lag hinge (kg m^2), > 0; ``S^2 <= m I``
        when ``mass`` > 0 (a real mass distribution).
    hinge_offset : float
        Lag-hinge distance e from the rotor axis (m), >= 0.
    lag_spring : float
        Lag spring K (N m/rad), >= 0.
    lag_damper : float
        Linear lag damper C (N m s/rad), moment ``C zeta'``, >= 0.
    """

    mass: float
    first_moment: float
    inertia: float
    hinge_offset: float
    lag_spring: float = 0.0
    lag_damper: float = 0.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "mass", check_real("blade mass", self.mass, 0.0))
        set_(self, "first_moment", check_real("blade first_moment", self.first_moment, 0.0,
                                              low_open=True))
        set_(self, "inertia", check_real("blade inertia", self.inertia, 0.0, low_open=True))
        set_(self, "hinge_offset", check_real("blade hinge_offset", self.hinge_offset, 0.0))
        set_(self, "lag_spring", check_real("blade lag_spring", self.lag_spring, 0.0))
        set_(self, "lag_damper", check_real("blade lag_damper", self.lag_damper, 0.0))
        if self.mass > 0 and self.first_moment ** 2 > self.mass * self.inertia * (1 + 1e-12):
            raise ModelError(f"blade first_moment^2 must be <= mass * inertia (S^2 <= m I for a "
                             f"real mass distribution), got S^2 = {self.first_moment ** 2:g} > "
                             f"m I = {self.mass * self.inertia:g}")

    def with_(self, **changes) -> "Blade":
        return replace(self, **changes)

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


@dataclass(frozen=True)
class Rotor:
    """n >= 2 equally spaced blades (blade k at azimuth ``psi + 2 pi k / n``)."""

    blades: tuple

    def __post_init__(self):
        blades = tuple(self.blades)
        if len(blades) < 2:
            raise ModelError(f"rotor must have at least 2 blades, got {len(blades)}")
        if not all(isinstance(b, Blade) for b in blades):
            raise ModelError("rotor blades must be groundres Blade objects")
        object.__setattr__(self, "blades", blades)

    @classmethod
    def identical(cls, n_blades: int, blade: Blade) -> "Rotor":
        """``n_blades`` copies of ``blade``."""
        return cls((blade,) * check_int("n_blades", n_blades, 2, 10_000))

    @property
    def n_blades(self) -> int:
        return len(self.blades)

    @property
    def is_identical(self) -> bool:
        return all(b == self.blades[0] for b in self.blades[1:])

    @property
    def mass(self) -> float:
        """Total blade mass, kg (carried by the hub)."""
        return float(sum(b.mass for b in self.blades))

    def column(self, name: str) -> np.ndarray:
        """Per-blade values of a :class:`Blade` field, shape (n,)."""
        return np.array([getattr(b, name) for b in self.blades], dtype=float)

    def with_blade(self, k: int, **changes) -> "Rotor":
        """A copy with blade ``k`` changed (e.g. ``lag_damper=0``: a failed damper)."""
        k = check_int("blade", k, 0, self.n_blades - 1)
        blades = list(self.blades)
        blades[k] = blades[k].with_(**changes)
        return Rotor(tuple(blades))

    def with_all(self, **changes) -> "Rotor":
        """A copy with every blade changed."""
        return Rotor(tuple(b.with_(**changes) for b in self.blades))

    def to_dict(self) -> dict:
        return {"blades": [b.to_dict() for b in self.blades]}


@dataclass(frozen=True, eq=False)
class Fuselage:
    """The fuselage on its gear: m coordinates q with ``M q'' + C q' + K q = forces``.

    ``mass``, ``damping``, ``stiffness`` are (m, m) (symmetric; M positive
    definite, C and K semi-definite), without the blades (the assembly adds
    them at the hub); ``hub`` (2, m) maps q to the hub's in-plane displacement
    ``(x_h, y_h) = hub @ q``; ``names`` labels the coordinates. Build it with
    :meth:`physical` (translations x, y, roll, pitch) or :meth:`modal`.
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    hub: np.ndarray
    names: tuple = ()

    def __post_init__(self):
        set_ = object.__setattr__
        m = np.atleast_2d(np.asarray(self.mass, dtype=float)).shape[0]
        for name in ("mass", "damping", "stiffness"):
            a = np.atleast_2d(np.asarray(getattr(self, name), dtype=float))
            if a.shape != (m, m) or not np.all(np.isfinite(a)):
                raise ModelError(f"fuselage {name} must be a finite ({m}, {m}) matrix, got "
                                 f"shape {a.shape}")
            if not np.allclose(a, a.T, rtol=1e-12, atol=0.0):
                raise ModelError(f"fuselage {name} matrix must be symmetric")
            set_(self, name, _frozen(a))
        hub = np.asarray(self.hub, dtype=float).reshape(2, -1) if np.size(self.hub) else None
        if hub is None or hub.shape != (2, m) or not np.all(np.isfinite(hub)):
            raise ModelError(f"fuselage hub participation must be a finite (2, {m}) matrix")
        set_(self, "hub", _frozen(hub))
        if np.min(np.linalg.eigvalsh(self.mass)) <= 0:
            raise ModelError("fuselage mass matrix must be positive definite")
        for name in ("damping", "stiffness"):
            low = np.min(np.linalg.eigvalsh(getattr(self, name)))
            scale = max(np.max(np.abs(getattr(self, name))), 1e-300)
            if low < -1e-12 * scale:
                raise ModelError(f"fuselage {name} matrix must be positive semi-definite, its "
                                 f"smallest eigenvalue is {low:g}")
        names = tuple(self.names) if self.names else tuple(f"q{j + 1}" for j in range(m))
        if len(names) != m:
            raise ModelError(f"fuselage names must have {m} entries, got {len(names)}")
        set_(self, "names", tuple(str(n) for n in names))

    @property
    def n_coordinates(self) -> int:
        return self.mass.shape[0]

    @classmethod
    def physical(cls, *, mass_x: float, stiffness_x: float, damping_x: float = 0.0,
                 mass_y: float | None = None, stiffness_y: float | None = None,
                 damping_y: float = 0.0, roll=None, pitch=None,
                 hub_height: float = 0.0) -> "Fuselage":
        """Translations x (and y) on the gear, optionally roll and pitch about the gear.

        Parameters
        ----------
        mass_x, stiffness_x, damping_x : float
            Fuselage mass moving in x without the blades (kg), gear spring (N/m)
            and linear gear damper (N s/m) in x.
        mass_y, stiffness_y, damping_y : float, optional
            The same in y; without ``mass_y`` the fuselage moves in x only (the
            paper's idealisation).
        roll, pitch : (inertia, stiffness, damping), optional
            Roll (about x) and pitch (about y) inertia (kg m^2), gear rotational
            stiffness (N m/rad) and damping (N m s/rad).
        hub_height : float
            Height h of the hub above the roll/pitch axis (m): roll phi moves the
            hub by ``-h phi`` in y, pitch theta by ``+h theta`` in x.
        """
        def pos(name, v, open_low=True):
            return check_real(name, v, 0.0, low_open=open_low)
        diag_m = [pos("mass_x", mass_x)]
        diag_k = [pos("stiffness_x", stiffness_x, False)]
        diag_c = [pos("damping_x", damping_x, False)]
        names, hub_x, hub_y = ["x"], [1.0], [0.0]
        if mass_y is not None:
            diag_m.append(pos("mass_y", mass_y))
            diag_k.append(pos("stiffness_y", stiffness_x if stiffness_y is None else stiffness_y,
                              False))
            diag_c.append(pos("damping_y", damping_y, False))
            names.append("y")
            hub_x.append(0.0)
            hub_y.append(1.0)
        h = check_real("hub_height", hub_height, 0.0)
        for label, spec, hx, hy in (("roll", roll, 0.0, -h), ("pitch", pitch, h, 0.0)):
            if spec is None:
                continue
            inertia, stiff, damp = (tuple(spec) + (0.0,))[:3]
            diag_m.append(pos(f"{label} inertia", inertia))
            diag_k.append(pos(f"{label} stiffness", stiff, False))
            diag_c.append(pos(f"{label} damping", damp, False))
            names.append(label)
            hub_x.append(hx)
            hub_y.append(hy)
        return cls(mass=np.diag(diag_m), damping=np.diag(diag_c), stiffness=np.diag(diag_k),
                   hub=np.array([hub_x, hub_y]), names=tuple(names))

    @classmethod
    def modal(cls, *, masses, stiffnesses, dampings, hub_x, hub_y, names=None) -> "Fuselage":
        """Fuselage modes (shake test, finite elements): modal masses (kg), stiffnesses
        (N/m), dampings (N s/m) and each mode's hub displacement per unit modal
        coordinate in x and y (``hub_x``, ``hub_y``, m/m)."""
        m = np.atleast_1d(np.asarray(masses, dtype=float))
        names = names or tuple(f"mode {j + 1}" for j in range(m.size))
        return cls(mass=np.diag(m), damping=np.diag(np.asarray(dampings, dtype=float)),
                   stiffness=np.diag(np.asarray(stiffnesses, dtype=float)),
                   hub=np.array([np.asarray(hub_x, float), np.asarray(hub_y, float)]),
                   names=tuple(names))

    def to_modal(self) -> "Fuselage":
        """The same fuselage in its modes: ``q = Phi eta`` with ``Phi^T K Phi``, ``Phi^T M Phi``
        diagonal (unit modal mass scaled back to the physical masses' order). The
        damping ``Phi^T C Phi`` is kept whole (it is diagonal only for proportional
        damping)."""
        m, k = self.mass, self.stiffness
        lm = np.linalg.cholesky(m)
        inv = np.linalg.inv(lm)
        w2, v = np.linalg.eigh(inv @ k @ inv.T)
        phi = inv.T @ v                                  # M-orthonormal modes
        scale = np.sqrt(np.diag(m).max())
        phi = phi * scale                                # modal masses of the size of M
        sym = (lambda a: 0.5 * (a + a.T))
        return Fuselage(mass=sym(phi.T @ m @ phi), damping=sym(phi.T @ self.damping @ phi),
                        stiffness=sym(phi.T @ k @ phi), hub=self.hub @ phi,
                        names=tuple(f"mode {j + 1}" for j in range(w2.size)))

    def to_dict(self) -> dict:
        return {"mass": self.mass.tolist(), "damping": self.damping.tolist(),
                "stiffness": self.stiffness.tolist(), "hub": self.hub.tolist(),
                "names": list(self.names)}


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
                           _frozen(self.fuselage.mass + self.rotor.mass * (t.T @ t)))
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
