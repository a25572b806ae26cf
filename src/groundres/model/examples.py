"""Built-in models from the literature, each with its source.

``tongue1984``
    The nondimensional set behind Figs. 9-13 of Tongue (1984). The paper does not
    print it; the values here were inferred from its quantitative statements by
    :func:`groundres.paper.fit_paper_parameters` (``tests/paper`` re-fits them and
    fails if the fit and these constants drift apart).
``hammond1974``
    The four-bladed helicopter of Hammond, "An Application of Floquet Theory to
    Prediction of Mechanical Instability", J. AHS 19 (1974), in SI units: the hub
    moves in x and y with the fuselage's effective masses in the two directions
    (his pitch and roll modes), on linear gear springs and dampers.
``hammond1974_x``
    The same helicopter with the fuselage moving in x only (the paper's
    idealisation), with a hydraulic gear damper added for the describing-function
    analyses (``HAMMOND_HYDRAULIC``, this package's choice: Hammond's gear is linear).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import ModelError
from .helicopter import Helicopter
from .nondimensional import Rotorcraft
from .units import rpm_to_rad_s

__all__ = ["Example", "get_example", "EXAMPLES", "HAMMOND_HYDRAULIC", "HAMMOND_Y",
           "TONGUE1984", "hammond1974_helicopter"]

#: Hydraulic gear coefficient c_h (N s^2/m^2) given to Hammond's helicopter:
#: a gear orifice damper producing 1 kN at 0.1 m/s and 100 kN at 1 m/s. Its
#: describing-function equivalent 8 c_h V / (3 pi) equals Hammond's linear gear
#: damper (51 078.7 N s/m) at a velocity amplitude V = 0.60 m/s, so the two are of
#: the same size at ground-resonance stroke speeds; gamma = c_h / M = 11.9 1/m,
#: so x~ = 1 is a fuselage amplitude of 8.4 cm. The same value is in
#: ``data/hammond1974.toml`` (tests/test_io.py checks they agree).
HAMMOND_HYDRAULIC = 1.0e5


@dataclass(frozen=True)
class Example:
    """A named model with the rotor-speed range its study covers.

    Attributes
    ----------
    name, source : str
    model : Rotorcraft or None
        The paper's nondimensional form (None when the fuselage is not x-only).
    omega_range : (float, float)
        The speed range in omega~ = Omega / p0.
    helicopter : Helicopter or None
        The SI description (None for a nondimensional model).
    rpm_range : (float, float) or None
    ground : GroundModel
        The general assembled model: SI (rad/s) from the helicopter, else the
        paper's scaled units (the ``general`` field if given, else built on first
        use).
    """

    name: str
    model: Rotorcraft | None
    omega_range: tuple[float, float]
    source: str
    helicopter: Helicopter | None = None
    rpm_range: tuple[float, float] | None = None
    general: object = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        if self.model is None and self.helicopter is None and self.general is None:
            raise ModelError("an Example needs a model or a helicopter")

    @property
    def ground(self):
        """The general model (built on first use from the helicopter or the model)."""
        if self.general is None:
            from .ground import from_rotorcraft

            ground = (self.helicopter.to_ground(self.name) if self.helicopter is not None
                      else from_rotorcraft(self.model))
            object.__setattr__(self, "general", ground)
        return self.general

    @property
    def speed_range(self) -> tuple[float, float]:
        """The speed range in the general model's units: rad/s (SI) or omega~ (scaled)."""
        if self.ground.units == "SI" and self.rpm_range is not None:
            return tuple(float(rpm_to_rad_s(r)) for r in self.rpm_range)
        return tuple(self.omega_range)


#: The Tongue (1984) set: epsilon, nu0 and n0~ as printed by
#: :func:`groundres.paper.fit_paper_parameters`; nb~ = 0.04 is the Fig. 12 case and
#: kappa = gamma S / M = 0.46 comes from the paper's dimensional ranges
#: (:func:`groundres.paper.infer_scales`).
TONGUE1984 = Rotorcraft(epsilon=0.03974191, nu0=0.24673004, n0=0.02477575, nb=0.04, pb0=0.0,
                        n_blades=4, kappa=0.46)


def _tongue1984() -> Example:
    return Example(
        name="tongue1984",
        model=TONGUE1984,
        omega_range=(0.5, 8.0),
        source="Tongue, AIAA J. 22 (1984); parameters inferred, see groundres.paper",
    )


#: Hammond's (1974) fuselage in y: effective mass (kg, without the blades), gear spring
#: (N/m) and damper (N s/m); the x values are in :func:`hammond1974_helicopter`.
HAMMOND_Y = (3283.6, 1_240_481.8, 25_539.3)


def hammond1974_helicopter(*, y: bool = True) -> Helicopter:
    """Hammond (1974) helicopter, SI units (his values converted from slug-ft).

    ``y`` False gives the x-only variant with the hydraulic gear damper added.
    """
    extra = dict(fuselage_mass_y=HAMMOND_Y[0], gear_stiffness_y=HAMMOND_Y[1],
                 gear_damping_y=HAMMOND_Y[2]) if y else {}
    return Helicopter(
        n_blades=4,
        blade_mass=94.9,
        lag_inertia=1084.7,
        first_moment=289.1,
        hinge_offset=0.3048,
        fuselage_mass=8026.6,
        gear_stiffness=1_240_481.8,
        gear_damping=51_078.7,
        lag_damper=4067.5,
        lag_spring=0.0,
        hydraulic_coefficient=HAMMOND_HYDRAULIC,
        **extra,
    )


def _hammond(name: str, y: bool, source: str) -> Example:
    heli = hammond1974_helicopter(y=y)
    rpm = (50.0, 400.0)
    lo, hi = (float(heli.omega_tilde(rpm_to_rad_s(r))) for r in rpm)
    return Example(name=name, model=heli.to_rotorcraft() if heli.is_paper_form else None,
                   omega_range=(lo, hi), source=source, helicopter=heli, rpm_range=rpm)


def _hammond1974() -> Example:
    return _hammond("hammond1974", True, "Hammond, J. AHS 19 (1974): hub in x and y, linear "
                    "gear (his effective masses, springs and dampers)")


def _hammond1974_x() -> Example:
    return _hammond("hammond1974_x", False, "Hammond, J. AHS 19 (1974), fuselage in x only; "
                    "hydraulic gear damper c_h = 1e5 N s^2/m^2 added")


def _variant(name: str, source: str, **changes) -> Example:
    from dataclasses import replace

    heli = replace(hammond1974_helicopter(y=True), **changes)
    rpm = (100.0, 350.0)
    lo, hi = (float(heli.omega_tilde(rpm_to_rad_s(r))) for r in rpm)
    return Example(name=name, model=None, omega_range=(lo, hi), source=source,
                   helicopter=heli, rpm_range=rpm)


def _hammond1974_hydraulic() -> Example:
    base = hammond1974_helicopter(y=True)
    return _variant("hammond1974_hydraulic", "Hammond (1974) x-y helicopter; gear dampers "
                    "hydraulic in x and y (linear parts at 10 %, quadratic 2e5 and 1e5 "
                    "N s^2/m^2): unstable at rest in the band, limit cycles",
                    gear_damping=0.1 * base.gear_damping,
                    gear_damping_y=0.1 * base.gear_damping_y,
                    hydraulic_coefficient=2.0e5, hydraulic_coefficient_y=1.0e5)


def _hammond1974_lagdampers() -> Example:
    return _variant("hammond1974_lagdampers", "Hammond (1974) x-y helicopter; nonlinear lag "
                    "dampers 1500 N m s/rad + 2e4 N m s^2/rad^2 (quadratic) on every blade: "
                    "unstable at rest in the band, limit cycles",
                    lag_damper=1500.0, lag_damper_quadratic=2.0e4)


def _hammond1974_failed() -> Example:
    base = hammond1974_helicopter(y=True)
    return _variant("hammond1974_failed", "Hammond (1974) x-y helicopter; blade 1's lag "
                    "damper failed, hydraulic gear dampers (quadratic 2e5 and 1e5 N s^2/m^2) "
                    "in x and y on the linear ones: quasi-periodic limit cycles",
                    lag_dampers=(0.0,) + (base.lag_damper,) * 3,
                    hydraulic_coefficient=2.0e5, hydraulic_coefficient_y=1.0e5)


EXAMPLES = {"tongue1984": _tongue1984, "hammond1974": _hammond1974,
            "hammond1974_x": _hammond1974_x, "hammond1974_hydraulic": _hammond1974_hydraulic,
            "hammond1974_lagdampers": _hammond1974_lagdampers,
            "hammond1974_failed": _hammond1974_failed}


def get_example(name: str) -> Example:
    """The built-in example ``name``; ModelError listing the names otherwise."""
    if not isinstance(name, str) or name not in EXAMPLES:
        raise ModelError(f"example must be one of {', '.join(sorted(EXAMPLES))}, got {name!r}")
    return EXAMPLES[name]()
