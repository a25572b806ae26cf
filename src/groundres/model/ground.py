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
blade azimuths ``psi_k = W t + 2 pi k / n`` and ``s_k, c_k = sin psi_k, cos psi_k``::

    M q'' + C q' + K q = T^T sum_k S_k [ (zeta_k'' - W^2 zeta_k) (s_k, -c_k)
                                        + 2 W zeta_k' (c_k, s_k) ]
    I_k zeta_k'' + C_k zeta_k' + (K_k + e_k S_k W^2) zeta_k = S_k (s_k, -c_k) . T q''

where M includes the blades' masses at the hub (``M = M_fuselage + sum m_k T^T T``).
The paper's model is the case m = 1, ``T = (1, 0)``, identical blades
(:meth:`GroundModel.from_paper`, in the paper's scaled units: total mass 1, p0 = 1).

Units are consistent but free: SI for a helicopter (rad/s), the paper's scaled
units for a nondimensional model (omega~).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from ..errors import ModelError
from ..validation import check_int, sequence_items
from .components import Blade, Fuselage, Rotor, frozen_array
from .dampers import Quadratic
from .elements import Element, linearised, targets
from .paper_form import PaperForm, Scales

__all__ = ["GroundModel", "PER_BLADE", "as_model", "multiblade_coordinates", "paper_form",
           "model_speeds", "model_range"]


def _speed_range(speed_range) -> tuple:
    """``speed_range`` as ``(lo, hi)``, floats with 0 < lo < hi <= MAX_SPEED (the model's
    unit): ModelError naming it otherwise (a number or () raised TypeError or ValueError
    from unpacking)."""
    from ..validation import MAX_SPEED, check_real

    pair = sequence_items(speed_range)
    if len(pair) != 2:
        raise ModelError(f"speed_range must be a pair (low, high) with 0 < low < high, got "
                         f"{speed_range!r}"[:200])
    lo, hi = (check_real(f"speed_range {end}", v, 0.0, MAX_SPEED, low_open=True)
              for end, v in zip(("low", "high"), pair))
    if not lo < hi:
        raise ModelError(f"speed_range must be (low, high) with 0 < low < high, got "
                         f"{speed_range!r}"[:200])
    return lo, hi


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


#: a scalar description field that a per-blade field overrides when that one is set
PER_BLADE = {"nb": "blade_damping", "lag_damper": "lag_dampers",
             "lag_damper_quadratic": "lag_dampers_quadratic"}


@dataclass(frozen=True, eq=False)
class GroundModel:
    """A rotorcraft on its landing gear (module docstring): fuselage + rotor (+ elements).

    The one model of every analysis. Build it from its parts, from the paper's
    nondimensional groups (:meth:`from_paper`), from SI data
    (:class:`groundres.io.Helicopter`), from a model file
    (:func:`groundres.load_model`) or take a built-in one
    (:func:`groundres.io.example`).

    Attributes
    ----------
    fuselage : Fuselage
    rotor : Rotor
    elements : tuple
        Nonlinear elements (:mod:`groundres.model.elements`), empty for a linear model.
    name, source : str
    units : str
        ``"SI"`` (speeds in rad/s) or ``"scaled"`` (the paper's omega~).
    speed_range : (float, float) or None
        The speed range its study covers, in the model's speed unit
        (:attr:`speed_unit`).
    parameters : PaperForm or Helicopter or None
        The description the model was built from (what :meth:`with_parameters`
        changes); None for a model built from its parts or changed since.
    """

    fuselage: Fuselage
    rotor: Rotor
    elements: tuple = ()
    name: str = "model"
    units: str = "SI"
    source: str = ""
    speed_range: tuple | None = None
    parameters: object = field(default=None, repr=False)
    body_mass: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        if not isinstance(self.fuselage, Fuselage) or not isinstance(self.rotor, Rotor):
            raise ModelError("GroundModel needs a Fuselage and a Rotor")
        if self.units not in ("SI", "scaled"):
            raise ModelError(f"units must be 'SI' or 'scaled', got {self.units!r}")
        for key in ("name", "source"):      # with_name(None) named the model 'None'
            if not isinstance(getattr(self, key), str):
                raise ModelError(f"{key} must be a string, got {getattr(self, key)!r}"[:200])
        # the items as given: tuple() took a number or a string letter by letter (a model
        # with elements (1.0, 2.0) was built), float() took True and '2' for speeds
        elements = sequence_items(self.elements)
        if not isinstance(self.elements, (tuple, list)) or not all(
                isinstance(e, Element) for e in elements):
            raise ModelError(f"elements must be a sequence of groundres Elements, got "
                             f"{self.elements!r}"[:200])
        object.__setattr__(self, "elements", elements)
        if self.speed_range is not None:
            object.__setattr__(self, "speed_range", _speed_range(self.speed_range))
        t = self.fuselage.hub
        object.__setattr__(self, "body_mass",
                           frozen_array(self.fuselage.mass + self.rotor.mass * (t.T @ t)))
        self._check_effective_mass()

    # -- building -----------------------------------------------------------------
    @classmethod
    def from_paper(cls, paper: PaperForm | None = None, *, name: str = "paper model",
                   source: str = "", speed_range=None, **groups) -> "GroundModel":
        """The paper's nondimensional model (Tongue 1984) from its groups.

        ``paper`` is a :class:`PaperForm`, or the groups are given as keywords
        (``epsilon``, ``nu0``, ``n0``, ``nb``, and optionally ``pb0``, ``n_blades``,
        ``blade_damping``, ``kappa``, ``damper``). In the paper's scaled units: total
        mass 1, gear stiffness 1 (p0 = 1), fuselage damping ``2 n0~``; blade first
        moment ``S = kappa`` (1 if unknown: it scales the lag coordinates only),
        inertia ``I = n kappa^2 / (2 eps)`` (so ``n S^2 / (2 I M) = eps``), ``e S =
        nu0^2 I``, lag spring ``pb0^2 I``, lag damper ``2 nb_k I``; the blades' mass
        is put in the fuselage (M = 1 already holds it). The linear lag coordinates
        are then the paper's: ``eta~ = kappa (n/2) zeta_1s``, ``phi~ = kappa (n/2)
        zeta_1c``.
        """
        if paper is not None and not isinstance(paper, PaperForm):
            raise ModelError(f"from_paper needs a PaperForm or the paper's groups, got "
                             f"{paper!r}"[:200])
        from dataclasses import fields

        # the groups by name (a misspelt or missing one raised PaperForm's TypeError)
        known = [f.name for f in fields(PaperForm)]
        unknown = sorted(set(groups) - set(known))
        missing = [k for k in ("epsilon", "nu0", "n0", "nb") if k not in groups]
        if unknown or (paper is None and missing):
            raise ModelError("from_paper needs a PaperForm or the paper's groups epsilon, "
                             "nu0, n0, nb (and optionally pb0, n_blades, blade_damping, "
                             "kappa, damper); "
                             + (f"{', '.join(unknown)}: not a group" if unknown else
                                f"missing: {', '.join(missing)}"))
        paper = PaperForm(**groups) if paper is None else \
            paper.with_(**groups) if groups else paper
        kappa = 1.0 if paper.kappa is None else float(paper.kappa)
        n = paper.n_blades
        if n == 2 and not paper.epsilon < 0.5:
            raise ModelError(f"epsilon must be in (0, 0.5) for a two-bladed rotor (the "
                             f"inertia matrix of Eqs. 1-2 is singular otherwise), got "
                             f"{paper.epsilon:g}")
        inertia = n * kappa ** 2 / (2.0 * paper.epsilon)
        try:
            blades = tuple(Blade(mass=0.0, first_moment=kappa, inertia=inertia,
                                 hinge_offset=paper.nu0 ** 2 * inertia / kappa,
                                 lag_spring=paper.pb0 ** 2 * inertia,
                                 lag_damper=2.0 * nb * inertia)
                           for nb in paper.blade_dampings)
            fuselage = Fuselage(mass=[[1.0]], damping=[[2.0 * paper.n0]], stiffness=[[1.0]],
                                hub=[[1.0], [0.0]], names=("x",))
        except ModelError as exc:       # name what the user gave, not a derived quantity
            raise ModelError(f"the paper's groups epsilon = {paper.epsilon:g}, nu0 = "
                             f"{paper.nu0:g}, pb0 = {paper.pb0:g}, nb = {paper.nb:g}, kappa = "
                             f"{kappa:g} are beyond what the model can hold in double "
                             f"precision ({exc})") from None
        return cls(fuselage=fuselage, rotor=Rotor(blades),
                   elements=(Element(law=paper.damper, at="x"),), name=name,
                   units="scaled", source=source, speed_range=speed_range, parameters=paper)

    def with_parameters(self, **changes) -> "GroundModel":
        """The model rebuilt from :attr:`parameters` with some of them changed
        (``lag_damper=2000.0`` for a helicopter, ``nb=0.05`` for a paper model)."""
        p = self.parameters
        if p is None:
            raise ModelError(f"model {self.name!r} was not built from a description "
                             f"(PaperForm or Helicopter): change its parts instead "
                             f"(with_rotor, with_fuselage, with_elements)")
        from dataclasses import fields

        known = [f.name for f in fields(p)]
        unknown = sorted(set(changes) - set(known))
        if unknown:
            raise ModelError(f"{', '.join(unknown)}: not a parameter of {self.name!r} "
                             f"({type(p).__name__}); its parameters: {', '.join(known)}")
        for key in changes:
            per_blade = PER_BLADE.get(key)
            if not per_blade:
                continue
            # per-blade values, the description's or given beside it, would silently win
            if changes.get(per_blade) is not None:
                raise ModelError(f"{key} and {per_blade} both given: {per_blade} sets every "
                                 f"blade and would override {key}; give one of them")
            if per_blade not in changes and getattr(p, per_blade, None) is not None:
                raise ModelError(
                    f"{key} is set blade by blade on {self.name!r} ({per_blade} = "
                    f"{list(getattr(p, per_blade))}), which overrides it: change "
                    f"{per_blade} instead")
        meta = {"name": self.name, "source": self.source, "speed_range": self.speed_range}
        if isinstance(p, PaperForm):
            return GroundModel.from_paper(p.with_(**changes), **meta)
        return replace(p, **changes).build(**meta)

    def with_name(self, name: str) -> "GroundModel":
        return replace(self, name=name)

    def with_speed_range(self, speed_range) -> "GroundModel":
        return replace(self, speed_range=speed_range)

    def _check_effective_mass(self) -> None:
        """The coupled mass matrix must stay positive definite at every azimuth."""
        mass, _, _ = self.periodic_matrices(1.0, np.linspace(0.0, 2.0 * np.pi, 16,
                                                              endpoint=False))
        if np.min(np.linalg.eigvalsh(0.5 * (mass + mass.transpose(0, 2, 1)))) <= 0:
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

    @property
    def is_autonomous(self) -> bool:
        """The multiblade equations with every element have constant coefficients:
        identical blades (n >= 3) and velocity laws on fuselage coordinates only. Its
        limit cycles are then periodic; otherwise (dissimilar blades, lag dampers)
        the steady states are quasi-periodic in general (tori with the rotor speed)."""
        if not self.has_multiblade_form:
            return False
        return all(t.vector is not None and t.law.velocity_only for t in targets(self))

    def with_rotor(self, rotor: Rotor) -> "GroundModel":
        """A copy with another rotor (no longer described by :attr:`parameters`)."""
        return replace(self, rotor=rotor, parameters=None)

    def with_fuselage(self, fuselage: Fuselage) -> "GroundModel":
        """A copy with another fuselage (no longer described by :attr:`parameters`)."""
        return replace(self, fuselage=fuselage, parameters=None)

    def with_elements(self, elements) -> "GroundModel":
        """A copy with other nonlinear elements (no longer described by :attr:`parameters`)."""
        if not isinstance(elements, (str, bytes)) and hasattr(elements, "__iter__"):
            elements = tuple(elements)          # a generator too; the rest is checked
        return replace(self, elements=elements, parameters=None)

    # -- speeds and the paper's form ----------------------------------------------------
    @property
    def speed_unit(self) -> str:
        """``"rad/s"`` for an SI model, ``"omega~"`` for the paper's scaled units."""
        return "rad/s" if self.units == "SI" else "omega~"

    @cached_property
    def scales(self) -> Scales:
        """The paper's scales (:class:`~groundres.model.paper_form.Scales`): ``speed`` = p0
        (model speed unit per omega~), ``length`` = gamma (x~ per model length, None
        without the paper's form)."""
        return _scales(self)

    @property
    def reference_frequency(self) -> float:
        """p0, the rotor speed of omega~ = 1: the first fuselage coordinate's frequency
        ``sqrt(K_11 / M_11)`` (blades included), 1 in the paper's scaled units."""
        return self.scales.speed

    def to_omega(self, speed):
        """omega~ = speed / p0 of speeds in the model's unit."""
        return np.asarray(speed, dtype=float) / self.scales.speed

    def from_omega(self, omega):
        """Speeds in the model's unit of omega~ values."""
        return np.asarray(omega, dtype=float) * self.scales.speed

    @cached_property
    def paper(self) -> PaperForm | None:
        """The paper's nondimensional form (Tongue 1984, Eqs. 7-9, 21-23), or None.

        It exists for a fuselage moving in x only (one coordinate, the hub's x) with
        identical blades but for their lag dampers, whose one nonlinear element is the
        gear damper in x: any velocity law in the paper's scaled units, the quadratic
        (hydraulic) damper in SI units (scaled out by gamma = c_h / M).
        """
        return paper_form(self)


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
        return {"name": self.name, "units": self.units, "source": self.source,
                "speed_range": None if self.speed_range is None else list(self.speed_range),
                "fuselage": self.fuselage.to_dict(), "rotor": self.rotor.to_dict(),
                "elements": [e.to_dict() for e in self.elements]}


def _paper_elements_ok(model) -> bool:
    """The model's elements are the paper's one gear damper in x."""
    if len(model.elements) != 1:
        return False
    expanded = targets(model)
    if len(expanded) != 1:                  # one element at "lag" is one per blade
        return False
    (target,) = expanded
    law = target.law
    if target.vector is None or not law.velocity_only:
        return False
    return model.units == "scaled" or type(law) is Quadratic


def _has_paper_shape(model) -> bool:
    fus, rotor = model.fuselage, model.rotor
    if fus.n_coordinates != 1 or not np.array_equal(fus.hub, [[1.0], [0.0]]):
        return False
    first = rotor.blades[0]
    same = all(b.with_(lag_damper=first.lag_damper) == first for b in rotor.blades)
    return same and fus.stiffness[0, 0] > 0 and _paper_elements_ok(model)


def _scales(model) -> Scales:
    p = model.parameters
    if isinstance(p, PaperForm):
        return Scales(speed=1.0, length=1.0)
    if p is not None and hasattr(p, "scales"):
        return p.scales()
    mass = float(model.body_mass[0, 0])
    k = float(model.fuselage.stiffness[0, 0])
    speed = math.sqrt(k / mass) if k > 0 else 1.0
    if model.units == "scaled":
        return Scales(speed=speed, length=1.0)
    length = model.elements[0].law.g / mass if _has_paper_shape(model) else None
    return Scales(speed=speed, length=length)


def paper_form(model) -> PaperForm | None:
    """The paper's nondimensional form of a GroundModel (:attr:`GroundModel.paper`), or None."""
    p = model.parameters
    if isinstance(p, PaperForm):
        return p
    if p is not None and hasattr(p, "to_paper"):
        return p.to_paper() if p.is_paper_form else None
    if not _has_paper_shape(model):
        return None
    mass = float(model.body_mass[0, 0])
    sc = _scales(model)
    p0 = sc.speed
    blade = model.rotor.blades[0]
    inertia, s1 = blade.inertia, blade.first_moment
    nbs = tuple(b.lag_damper / (2.0 * inertia * p0) for b in model.rotor.blades)
    n = model.n_blades
    law = model.elements[0].law
    return PaperForm(epsilon=n * s1 ** 2 / (2.0 * inertia * mass),
                     nu0=math.sqrt(blade.hinge_offset * s1 / inertia),
                     n0=float(model.fuselage.damping[0, 0]) / (2.0 * mass * p0),
                     nb=nbs[0], pb0=math.sqrt(blade.lag_spring / inertia) / p0, n_blades=n,
                     blade_damping=None if len(set(nbs)) == 1 else nbs,
                     kappa=sc.length * s1 / mass,
                     damper=law if model.units == "scaled" else Quadratic())


def as_model(model, *, linear: bool = False) -> GroundModel:
    """A GroundModel (a :class:`PaperForm` is built by :meth:`GroundModel.from_paper`).

    With ``linear`` the elements' small-motion stiffness and damping are added
    (:func:`groundres.model.elements.linearised`): the model of the linear analyses.
    """
    if isinstance(model, GroundModel):
        ground = model
    elif isinstance(model, PaperForm):
        ground = GroundModel.from_paper(model)
    else:
        raise ModelError(f"expected a GroundModel (or the paper's PaperForm), got "
                         f"{type(model).__name__}")
    if linear:
        ground = linearised(ground)
    return ground


def model_speeds(model: GroundModel, speed=None, rpm=None, *, name: str = "speed",
                 distinct: bool = False):
    """Rotor speeds in the model's unit, from ``speed`` (that unit) or ``rpm`` (SI models).

    One of the two must be given; a scalar gives a length-1 array. ModelError names
    the parameter otherwise (``rpm`` on a model in the paper's scaled units, both,
    neither, a speed that is not finite and > 0; with ``distinct``, a speed given twice:
    a result that lists its answers by speed would list that speed's twice).
    """
    from ..validation import MAX_RPM, check_speeds
    from .units import rpm_to_rad_s

    if (speed is None) == (rpm is None):
        raise ModelError(f"give {name} (in the model's unit, {model.speed_unit}) or rpm, "
                         f"{'not both' if speed is not None else 'one of them'}")
    if rpm is not None:
        _rpm_needs_si(model, name)
        given = check_speeds("rpm", rpm, MAX_RPM)
        out = np.asarray(rpm_to_rad_s(given), dtype=float)
    else:
        given = out = check_speeds(name, speed)
    if distinct and np.unique(out).size != out.size:
        values, counts = np.unique(given, return_counts=True)
        raise ModelError(f"{'rpm' if rpm is not None else name} gives {values[counts > 1][0]:g} "
                         f"twice: give each speed once (the answers are listed by speed)")
    return out


def _rpm_needs_si(model: GroundModel, instead: str) -> None:
    """ModelError unless ``model`` is in SI units (rpm given ``instead`` of a speed)."""
    if model.units != "SI":
        raise ModelError(f"rpm needs a model in SI units; {model.name!r} is in the "
                         f"paper's scaled units: give {instead} as omega~")


def rpm_pair(model: GroundModel, rpm, given=(None, None), names=("lo", "hi"),
             ends=("low", "high")) -> tuple:
    """Two speeds in rad/s from ``rpm`` = a pair in rpm, given instead of the two
    parameters ``names`` (``given``, which must be None). ModelError names what is wrong
    (both given, a model in scaled units, not a pair, a speed not in (0, 954929] rpm:
    1e5 rad/s)."""
    from ..validation import MAX_RPM, check_real
    from .units import rpm_to_rad_s

    a, b = names
    if any(v is not None for v in given):
        raise ModelError(f"give {a} and {b} (in the model's unit) or rpm = ({ends[0]}, "
                         f"{ends[1]}), not both")
    _rpm_needs_si(model, f"{a} and {b}")
    pair = sequence_items(rpm)      # as given: float() took True for 1 rpm, "100" for 100
    if len(pair) != 2:
        raise ModelError(f"rpm must be a pair ({ends[0]}, {ends[1]}) of speeds in rpm, got "
                         f"{rpm!r}")
    return tuple(float(rpm_to_rad_s(check_real("rpm", v, 0.0, MAX_RPM, low_open=True)))
                 for v in pair)


def model_range(model: GroundModel, lo=None, hi=None, rpm=None) -> tuple:
    """``(lo, hi)``, a speed range in the model's unit: ``lo`` and ``hi`` in that unit,
    or ``rpm = (low, high)`` for a model in SI units, or neither (``model.speed_range``).
    ModelError names what is wrong (both given, rpm on a scaled model, no range, an
    empty or reversed one)."""
    from ..validation import MAX_SPEED, check_real

    if rpm is not None:
        lo, hi = rpm_pair(model, rpm, (lo, hi), ("lo", "hi"), ("low", "high"))
    elif lo is None and hi is None:
        if model.speed_range is None:
            raise ModelError(f"give lo and hi: {model.name!r} has no speed_range")
        lo, hi = model.speed_range
    lo = check_real("lo", lo, 0.0, MAX_SPEED, low_open=True)
    hi = check_real("hi", hi, 0.0, MAX_SPEED, low_open=True)
    if not hi > lo:
        raise ModelError(f"the speed range must have lo < hi, got [{lo:g}, {hi:g}]")
    return lo, hi
