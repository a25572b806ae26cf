"""A helicopter in SI units: the description a model file gives, and the model built from it.

:class:`Helicopter` is a builder at the file edge: it validates the SI data of a
``[helicopter]`` table and builds the one :class:`~groundres.model.ground.GroundModel`
(:meth:`Helicopter.build`), which keeps it as its ``parameters`` (so that a sweep or a
fit can change a key and build again). Its nondimensional groups are the paper's
:class:`~groundres.model.paper_form.PaperForm` (:meth:`Helicopter.to_paper`), with these
conventions.

Tongue (1984) writes the equations of motion with a factor 2 in front of the
dimensional damping constants (``I xi'' + 2 C_b xi' ...``) and defines
``n_b = C_b / I``, ``n_0 = C_0 / M``. This package takes dimensional dampers in
the ordinary convention used by Hammond (1974) and most data sheets: the damper
moment is ``C_b * xi_dot`` and the landing-gear force is ``C_0 * x_dot``. Hence::

    n_b = C_b / (2 I),   n_0 = C_0 / (2 M),   nb~ = n_b / p_0,   n0~ = n_0 / p_0.

The other groups follow the paper's nomenclature::

    M      = m_0 + n m_b                       total mass, kg
    p_0^2  = K_0 / M                           fuselage frequency, rad/s
    eps    = n S^2 / (2 I M)                   hinged mass ratio
    nu0^2  = l_vh S / I                        centrifugal lag stiffness
    pb0~   = sqrt(K_b / I) / p_0               nonrotating lag frequency
    gamma  = c_h / M                           1/m; hydraulic force c_h x_dot |x_dot|
    kappa  = gamma S / M                       the group that scales blade motion
    omega~ = Omega / p_0                       rotor speed

and the amplitude scalings of Eqs. (21)-(23): ``x~ = gamma x`` and
``eta~ = kappa eta``, ``phi~ = kappa phi``. ``kappa`` only matters where blade
angles appear on their own: in the individual-blade nonlinear equations (A1),
(A2) (there ``sigma = 1 / kappa``) and in the conversion to degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model.paper_form import PaperForm, Scales
from ..model.units import blade_damping_nd, lag_damper_si
from ..validation import check_blades, check_real, sequence_items

__all__ = ["Helicopter"]


def _per_blade(name: str, value, n_blades: int) -> tuple:
    """``value``'s items, one per blade: ModelError naming ``name`` otherwise (a number or
    a string raised TypeError from tuple())."""
    items = sequence_items(value)          # () for a number, a str or bytes
    if not items and not isinstance(value, (tuple, list)):
        raise ModelError(f"{name} must be a sequence of {n_blades} numbers (one per blade), "
                         f"got {value!r}"[:200])
    if len(items) != n_blades:
        raise ModelError(f"{name} must have {n_blades} entries (one per blade), got "
                         f"{len(items)}")
    return items


@dataclass(frozen=True)
class Helicopter:
    """A dimensional rotorcraft in SI units (see the module docstring for conventions).

    Parameters
    ----------
    n_blades : int
        Number of blades, >= 2.
    blade_mass : float
        Mass of one blade m_b, kg, > 0.
    lag_inertia : float
        Blade moment of inertia about the lag hinge I, kg m^2, > 0.
    first_moment : float
        Blade first mass moment about the lag hinge S, kg m, > 0.
    hinge_offset : float
        Lag-hinge offset from the rotor axis l_vh, m, >= 0.
    fuselage_mass : float
        Fuselage mass m_0 (without blades), kg, > 0.
    gear_stiffness : float
        Landing-gear spring K_0, N/m, > 0.
    gear_damping : float
        Linear landing-gear damper C_0 (force ``C_0 x_dot``), N s/m, >= 0.
    lag_damper : float
        Linear lag damper C_b (moment ``C_b xi_dot``), N m s/rad, >= 0.
    lag_spring : float, optional
        Lag spring K_b, N m/rad, >= 0 (0: no spring).
    hydraulic_coefficient : float, optional
        c_h of the hydraulic gear damper in x, force ``c_h x_dot |x_dot|``,
        N s^2/m^2, >= 0 (0: none; the paper's scaled units need it > 0).
    hydraulic_coefficient_y : float, optional
        The same in y (needs the fuselage in y), N s^2/m^2, >= 0.
    lag_damper_quadratic : float, optional
        c2 of a quadratic part ``c2 zeta_dot |zeta_dot|`` of every lag damper,
        N m s^2/rad^2, >= 0.
    lag_dampers_quadratic : tuple of float, optional
        The quadratic part per blade (replaces ``lag_damper_quadratic``).
    elements : tuple of Element, optional
        Further nonlinear elements (:mod:`groundres.model.elements`, SI units).
    lag_dampers : tuple of float, optional
        Per-blade C_b for a dissimilar rotor, N m s/rad.
    fuselage_mass_y, gear_stiffness_y, gear_damping_y : float, optional
        The fuselage in y (kg without the blades, N/m, N s/m): with them the hub
        moves in x and y (Hammond 1974); without, in x only (Tongue 1984).
    roll, pitch : (float, float, float), optional
        Roll / pitch inertia (kg m^2), gear rotational stiffness (N m/rad) and
        damping (N m s/rad) about the gear.
    hub_height : float, optional
        Height of the hub above the roll/pitch axis (m).
    modes : tuple of (float, float, float, float, float), optional
        The fuselage as modes instead: per mode the modal mass (kg), stiffness
        (N/m), damping (N s/m) and the hub's x and y displacement per unit modal
        coordinate (shake test, finite elements). Replaces the x, y, roll and
        pitch description.

    The model is :meth:`build`; :meth:`to_paper` is the paper's nondimensional
    form, which exists for the x-only fuselage with the hydraulic gear damper.
    """

    n_blades: int
    blade_mass: float
    lag_inertia: float
    first_moment: float
    hinge_offset: float
    fuselage_mass: float
    gear_stiffness: float
    gear_damping: float
    lag_damper: float
    lag_spring: float = 0.0
    hydraulic_coefficient: float = 0.0
    lag_dampers: tuple[float, ...] | None = None
    fuselage_mass_y: float | None = None
    gear_stiffness_y: float | None = None
    gear_damping_y: float = 0.0
    roll: tuple | None = None
    pitch: tuple | None = None
    hub_height: float = 0.0
    modes: tuple | None = None
    hydraulic_coefficient_y: float = 0.0
    lag_damper_quadratic: float = 0.0
    lag_dampers_quadratic: tuple | None = None
    elements: tuple = ()

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "hydraulic_coefficient_y",
             check_real("hydraulic_coefficient_y", self.hydraulic_coefficient_y, 0.0))
        if self.hydraulic_coefficient_y > 0 and (self.fuselage_mass_y is None
                                                 or self.modes is not None):
            raise ModelError("hydraulic_coefficient_y needs a physical fuselage in y "
                             "(fuselage_mass_y; a modal fuselage takes element tables on its "
                             "modes)")
        set_(self, "lag_damper_quadratic",
             check_real("lag_damper_quadratic", self.lag_damper_quadratic, 0.0))
        if self.lag_dampers_quadratic is not None:
            values = _per_blade("lag_dampers_quadratic", self.lag_dampers_quadratic,
                                check_blades("n_blades", self.n_blades))
            set_(self, "lag_dampers_quadratic", tuple(
                check_real(f"lag_dampers_quadratic of blade {k + 1}", v, 0.0) for k, v in enumerate(values)))
        if not isinstance(self.elements, (tuple, list)):
            raise ModelError(f"elements must be a sequence of element objects, got "
                             f"{self.elements!r}"[:200])
        set_(self, "elements", tuple(self.elements))
        set_(self, "n_blades", check_blades("n_blades", self.n_blades))
        for name in ("fuselage_mass_y", "gear_stiffness_y"):
            if getattr(self, name) is not None:
                set_(self, name, check_real(name, getattr(self, name), 0.0, low_open=True))
        if (self.gear_stiffness_y is not None) and self.fuselage_mass_y is None:
            raise ModelError("gear_stiffness_y needs fuselage_mass_y (the fuselage in y)")
        if self.fuselage_mass_y is not None and self.gear_stiffness_y is None:
            raise ModelError("fuselage_mass_y needs gear_stiffness_y (the gear in y); it is "
                             "not taken from the x direction")
        set_(self, "gear_damping_y", check_real("gear_damping_y", self.gear_damping_y, 0.0))
        if self.gear_damping_y > 0 and self.fuselage_mass_y is None:
            raise ModelError(f"gear_damping_y = {self.gear_damping_y} needs fuselage_mass_y "
                             "(the fuselage in y)")
        set_(self, "hub_height", check_real("hub_height", self.hub_height, 0.0))
        if self.hub_height > 0 and self.roll is None and self.pitch is None:
            raise ModelError(f"hub_height = {self.hub_height} needs roll or pitch (the height "
                             "acts only through the fuselage's rotations)")
        for name in ("roll", "pitch"):
            spec = getattr(self, name)
            if spec is not None:
                vals = sequence_items(spec)
                if len(vals) != 3:
                    raise ModelError(f"{name} must be (inertia, stiffness, damping), got {spec!r}")
                set_(self, name, (check_real(f"{name} inertia", vals[0], 0.0, low_open=True),
                                  check_real(f"{name} stiffness", vals[1], 0.0),
                                  check_real(f"{name} damping", vals[2], 0.0)))
        if self.modes is not None:
            rows = []
            if not sequence_items(self.modes):         # () for a number or a string
                raise ModelError(f"modes must list at least one fuselage mode (mass, "
                                 f"stiffness, damping, hub_x, hub_y), got {self.modes!r}"[:200])
            for j, mode in enumerate(self.modes):
                vals = sequence_items(mode)
                if len(vals) != 5:
                    raise ModelError(f"mode {j + 1} must be (mass, stiffness, damping, hub_x, "
                                     f"hub_y), got {mode!r}")
                rows.append((check_real(f"mode {j + 1} mass", vals[0], 0.0, low_open=True),
                             check_real(f"mode {j + 1} stiffness", vals[1], 0.0),
                             check_real(f"mode {j + 1} damping", vals[2], 0.0),
                             check_real(f"mode {j + 1} hub_x", vals[3]),
                             check_real(f"mode {j + 1} hub_y", vals[4])))
            if not rows:
                raise ModelError("modes must list at least one fuselage mode")
            set_(self, "modes", tuple(rows))
        positive = ("blade_mass", "lag_inertia", "first_moment", "fuselage_mass",
                    "gear_stiffness")
        for name in positive:
            set_(self, name, check_real(name, getattr(self, name), 0.0, low_open=True))
        for name in ("hinge_offset", "gear_damping", "lag_damper", "lag_spring",
                     "hydraulic_coefficient"):
            set_(self, name, check_real(name, getattr(self, name), 0.0))
        if self.lag_dampers is not None:
            values = _per_blade("lag_dampers", self.lag_dampers, self.n_blades)
            set_(self, "lag_dampers", tuple(
                check_real(f"lag_dampers of blade {k + 1}", v, 0.0) for k, v in enumerate(values)))
        eps = self.epsilon
        if not eps < 1.0:
            raise ModelError(
                f"epsilon = n S^2 / (2 I M) must be < 1 (blade inertia consistent with its "
                f"first moment), got {eps:g}")

    # -- the general model -------------------------------------------------------
    def idle_fields(self) -> frozenset:
        """The fields that act on nothing in this description, so that a fit or a study
        varying one changes no model (one 'succeeded' unchanged with a nan interval): a
        modal fuselage's physical fields (the modes replace them), the y gear's without the
        fuselage in y, the hub height without roll or pitch, a single lag damper beside the
        per-blade list that overrides it."""
        from .keys import HELICOPTER_KEYS, PHYSICAL_FUSELAGE

        idle = set()
        if self.modes is not None:
            idle |= {HELICOPTER_KEYS[k][0] for k in PHYSICAL_FUSELAGE}
            idle.add("hydraulic_coefficient")
        if self.fuselage_mass_y is None:
            idle |= {"gear_damping_y", "hydraulic_coefficient_y"}
        if self.roll is None and self.pitch is None:
            idle.add("hub_height")
        if self.lag_dampers is not None:
            idle.add("lag_damper")
        if self.lag_dampers_quadratic is not None:
            idle.add("lag_damper_quadratic")
        return frozenset(idle)

    @property
    def is_paper_form(self) -> bool:
        """Tongue's model: x-only fuselage (no y, roll, pitch or modes) whose one nonlinear
        element is the hydraulic gear damper in x (c_h > 0)."""
        return (self.fuselage_mass_y is None and self.roll is None and self.pitch is None
                and self.modes is None and self.hydraulic_coefficient > 0
                and not self.elements and self.lag_damper_quadratic == 0
                and not any(self.lag_dampers_quadratic or ()))

    def nonlinear_elements(self) -> tuple:
        """The nonlinear elements of the general model (hydraulic dampers, quadratic lag
        dampers, then :attr:`elements`)."""
        from ..model.dampers import Quadratic
        from ..model.elements import Element

        out = []
        if self.hydraulic_coefficient > 0:
            out.append(Element(Quadratic(self.hydraulic_coefficient), "x"))
        if self.hydraulic_coefficient_y > 0:
            out.append(Element(Quadratic(self.hydraulic_coefficient_y), "y"))
        if self.lag_dampers_quadratic is not None:
            out.extend(Element(Quadratic(c), "lag", k)
                       for k, c in enumerate(self.lag_dampers_quadratic) if c > 0)
        elif self.lag_damper_quadratic > 0:
            out.append(Element(Quadratic(self.lag_damper_quadratic), "lag"))
        return tuple(out) + tuple(self.elements)

    def fuselage(self):
        """The :class:`~groundres.model.components.Fuselage` (physical or modal form)."""
        from ..model.components import Fuselage

        if self.modes is not None:
            rows = np.array(self.modes)
            return Fuselage.modal(masses=rows[:, 0], stiffnesses=rows[:, 1],
                                  dampings=rows[:, 2], hub_x=rows[:, 3], hub_y=rows[:, 4])
        return Fuselage.physical(
            mass_x=self.fuselage_mass, stiffness_x=self.gear_stiffness,
            damping_x=self.gear_damping, mass_y=self.fuselage_mass_y,
            stiffness_y=self.gear_stiffness_y, damping_y=self.gear_damping_y,
            roll=self.roll, pitch=self.pitch, hub_height=self.hub_height)

    def rotor(self):
        """The :class:`~groundres.model.components.Rotor` (per-blade lag dampers if given)."""
        from ..model.components import Blade, Rotor

        dampers = self.lag_dampers or (self.lag_damper,) * self.n_blades
        return Rotor(tuple(Blade(mass=self.blade_mass, first_moment=self.first_moment,
                                 inertia=self.lag_inertia, hinge_offset=self.hinge_offset,
                                 lag_spring=self.lag_spring, lag_damper=c) for c in dampers))

    def build(self, name: str = "helicopter", *, source: str = "", speed_range=None):
        """The model (SI units, speeds in rad/s), with this description as its
        ``parameters``; ``speed_range`` in rad/s."""
        from ..model.elements import targets
        from ..model.ground import GroundModel

        model = GroundModel(fuselage=self.fuselage(), rotor=self.rotor(),
                            elements=self.nonlinear_elements(), name=name, units="SI",
                            source=source, speed_range=speed_range, parameters=self)
        targets(model)                      # every element on a coordinate of this model
        return model

    def scales(self) -> Scales:
        """The paper's scales: p0 (rad/s) and, for the paper's form, gamma = c_h / M (1/m)."""
        return Scales(speed=self.p0, length=self.gamma if self.is_paper_form else None)

    # -- groups ---------------------------------------------------------------
    @property
    def total_mass(self) -> float:
        """M = m_0 + n m_b, kg."""
        return self.fuselage_mass + self.n_blades * self.blade_mass

    @property
    def p0(self) -> float:
        """Fuselage natural frequency on the gear, ``sqrt(K_0 / M)``, rad/s."""
        return math.sqrt(self.gear_stiffness / self.total_mass)

    @property
    def epsilon(self) -> float:
        """Hinged mass ratio ``n S^2 / (2 I M)``."""
        return self.n_blades * self.first_moment ** 2 / (
            2.0 * self.lag_inertia * self.total_mass)

    @property
    def gamma(self) -> float:
        """Hydraulic coefficient per unit mass ``c_h / M``, 1/m (Eq. 15)."""
        return self.hydraulic_coefficient / self.total_mass

    @property
    def kappa(self) -> float:
        """``gamma S / M``, the scale of the blade coordinates (Eqs. 21-23)."""
        return self.gamma * self.first_moment / self.total_mass

    def omega_tilde(self, omega_rad_s):
        """Nondimensional rotor speed ``Omega / p_0`` from rad/s."""
        return np.asarray(omega_rad_s, dtype=float) / self.p0

    def omega_rad_s(self, omega_tilde):
        """Rotor speed in rad/s from ``omega~``."""
        return np.asarray(omega_tilde, dtype=float) * self.p0

    def lag_damper_for(self, nb: float) -> float:
        """Lag damper ``C_b = 2 nb~ I p_0``, N m s/rad, of the blade damping ``nb~``
        (nondimensional; the ordinary convention ``nb~ = C_b / (2 I p_0)``, module
        docstring)."""
        return lag_damper_si(float(nb), self.lag_inertia, self.p0)

    def to_paper(self) -> PaperForm:
        """The nondimensional model (Eqs. 21-23) of this helicopter (x-only fuselage)."""
        if not self.is_paper_form:
            raise ModelError("the paper's nondimensional model needs a fuselage moving in x "
                             "only with the hydraulic gear damper (c_h > 0) as its one "
                             "nonlinear element; this helicopter also moves in y, rolls, "
                             "pitches, is given as modes or has other nonlinear elements "
                             "(use its model, build())")
        p0, inertia = self.p0, self.lag_inertia
        per_blade = None
        if self.lag_dampers is not None:
            per_blade = tuple(blade_damping_nd(c, inertia, p0) for c in self.lag_dampers)
        return PaperForm(
            epsilon=self.epsilon,
            nu0=math.sqrt(self.hinge_offset * self.first_moment / inertia),
            n0=self.gear_damping / (2.0 * self.total_mass * p0),
            nb=blade_damping_nd(self.lag_damper, inertia, p0),
            pb0=math.sqrt(self.lag_spring / inertia) / p0,
            n_blades=self.n_blades,
            blade_damping=per_blade,
            kappa=self.kappa,
        )

    @classmethod
    def from_paper(cls, model: PaperForm, *, total_mass: float, p0: float,
                        lag_inertia: float, blade_mass: float) -> "Helicopter":
        """Rebuild a dimensional helicopter from the nondimensional groups.

        The groups fix the helicopter only up to its scale, so the total mass M
        (kg), the fuselage frequency p_0 (rad/s), the lag inertia I (kg m^2) and
        the blade mass (kg) are given. ``model.kappa`` must be set.
        """
        total_mass = check_real("total_mass", total_mass, 0.0, low_open=True)
        p0 = check_real("p0", p0, 0.0, low_open=True)
        inertia = check_real("lag_inertia", lag_inertia, 0.0, low_open=True)
        blade_mass = check_real("blade_mass", blade_mass, 0.0, low_open=True)
        kappa = model.require_kappa("Helicopter.from_paper")
        n = model.n_blades
        fuselage_mass = total_mass - n * blade_mass
        if fuselage_mass <= 0:
            raise ModelError(f"blade_mass must be < total_mass / n_blades = "
                             f"{total_mass / n:g}, got {blade_mass:g}")
        s = math.sqrt(2.0 * model.epsilon * inertia * total_mass / n)
        per_blade = None
        if model.blade_damping is not None:
            per_blade = tuple(lag_damper_si(nb, inertia, p0) for nb in model.blade_damping)
        return cls(
            n_blades=n, blade_mass=blade_mass, lag_inertia=inertia, first_moment=s,
            hinge_offset=model.nu0 ** 2 * inertia / s, fuselage_mass=fuselage_mass,
            gear_stiffness=total_mass * p0 ** 2,
            gear_damping=2.0 * model.n0 * total_mass * p0,
            lag_damper=2.0 * model.nb * inertia * p0,
            lag_spring=(model.pb0 * p0) ** 2 * inertia,
            hydraulic_coefficient=kappa * total_mass ** 2 / s,
            lag_dampers=per_blade,
        )

    # -- amplitudes -------------------------------------------------------------
    def fuselage_m(self, x_tilde):
        """Fuselage displacement in metres from ``x~ = gamma x``."""
        return np.asarray(x_tilde, dtype=float) / self.gamma

    def to_dict(self) -> dict:
        out = {}
        for name in self.__dataclass_fields__:
            v = getattr(self, name)
            if name == "elements":
                out[name] = [e.to_dict() for e in v]
                continue
            out[name] = [list(r) for r in v] if name == "modes" and v is not None else (
                list(v) if isinstance(v, tuple) else v)
        return out
