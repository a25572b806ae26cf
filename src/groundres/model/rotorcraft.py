"""The rotorcraft, nondimensional (the paper's groups) and dimensional (SI units): where both are imported from.

The paper's nondimensional :class:`Rotorcraft` is defined in
:mod:`groundres.model.nondimensional`, the SI :class:`Helicopter` (with the
conventions that connect the two) in :mod:`groundres.model.helicopter`; the
speed and angle conversions in :mod:`groundres.model.units`. This module keeps
the names importable from their old path (the same objects).
"""

from .helicopter import Helicopter
from .nondimensional import Rotorcraft
from .units import blade_lag_angles, rad_s_to_rpm, rpm_to_rad_s

__all__ = [
    "Rotorcraft",
    "Helicopter",
    "blade_lag_angles",
    "rpm_to_rad_s",
    "rad_s_to_rpm",
]
