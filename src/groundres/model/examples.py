"""Built-in models from the literature, each with its source.

``tongue1984``
    The nondimensional set behind Figs. 9-13 of Tongue (1984). The paper does not
    print it; the values here were inferred from its quantitative statements by
    :func:`groundres.paper.fit_paper_parameters` (``tests/paper`` re-fits them and
    fails if the fit and these constants drift apart).
``hammond1974``
    The four-bladed helicopter of Hammond, "An Application of Floquet Theory to
    Prediction of Mechanical Instability", J. AHS 19 (1974), in SI units, with the
    fuselage moving in x only. Hammond's landing gear is linear; the hydraulic
    coefficient is this package's choice (see ``HAMMOND_HYDRAULIC``).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ModelError
from .rotorcraft import Helicopter, Rotorcraft

__all__ = ["Example", "get_example", "EXAMPLES", "HAMMOND_HYDRAULIC", "TONGUE1984",
           "hammond1974_helicopter"]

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
    """A named model with the rotor-speed range its study covers."""

    name: str
    model: Rotorcraft
    omega_range: tuple[float, float]
    source: str
    helicopter: Helicopter | None = None
    rpm_range: tuple[float, float] | None = None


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


def hammond1974_helicopter() -> Helicopter:
    """Hammond (1974) helicopter, SI units (his values converted from slug-ft)."""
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
    )


def _hammond1974() -> Example:
    heli = hammond1974_helicopter()
    rpm = (50.0, 400.0)
    lo, hi = (float(heli.omega_tilde(r * 2 * 3.141592653589793 / 60)) for r in rpm)
    return Example(
        name="hammond1974",
        model=heli.to_rotorcraft(),
        omega_range=(lo, hi),
        source="Hammond, J. AHS 19 (1974), fuselage in x only; hydraulic gear damper added",
        helicopter=heli,
        rpm_range=rpm,
    )


EXAMPLES = {"tongue1984": _tongue1984, "hammond1974": _hammond1974}


def get_example(name: str) -> Example:
    """The built-in example ``name``; ModelError listing the names otherwise."""
    try:
        return EXAMPLES[name]()
    except KeyError:
        raise ModelError(f"example must be one of {sorted(EXAMPLES)}, got {name!r}") from None
