"""Design answers: the least damping that makes the rotor linearly stable over a speed range.

The critical growth rate ``g(c) = max over the speed grid of max Re s`` is found as
a function of one damping ``c`` (blade ``nb`` or fuselage ``n0``, the other held);
the answer is the smallest ``c`` with ``g(c) < 0``, bracketed from ``c = 0`` and
refined by bisection on the sign of ``g`` (``g`` need not be monotone far from the
answer, but its sign change is what is wanted: with too little damping some speed
is unstable).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model.rotorcraft import Rotorcraft
from ..validation import check_real, check_speeds
from .eigen import max_real_part

__all__ = ["StabilisingDamping", "stabilising_damping"]


@dataclass(frozen=True)
class StabilisingDamping:
    """The least ``parameter`` (``"nb"`` or ``"n0"``) stable at every speed of ``omega``.

    ``value`` is 0 when the model is stable without it and NaN when no value up
    to ``upper`` is enough (``success`` False, the message says so).
    """

    model: Rotorcraft
    parameter: str
    omega_range: tuple
    value: float
    upper: float
    success: bool
    message: str

    def to_dict(self) -> dict:
        return {"parameter": self.parameter, "omega_range": list(self.omega_range),
                "value": self.value, "upper": self.upper, "success": self.success,
                "message": self.message}


def stabilising_damping(model: Rotorcraft, parameter: str, omegas, *, upper: float = 4.0,
                        xtol: float = 1e-10) -> StabilisingDamping:
    """Smallest damping ``parameter`` making every speed of ``omegas`` stable (Eqs. 7-9).

    Parameters
    ----------
    model : Rotorcraft
        Identical blades; the other damping is held at the model's value.
    parameter : {"nb", "n0"}
    omegas : array_like
        Speed grid (nondimensional omega~).
    upper : float
        Largest damping tried.
    """
    if parameter not in ("nb", "n0"):
        raise ModelError(f"parameter must be 'nb' or 'n0', got {parameter!r}")
    grid = check_speeds("omegas", omegas)
    upper = check_real("upper", upper, 0.0, low_open=True)

    def unstable(value):
        trial = model.with_(**{parameter: value})
        return max(max_real_part(trial, float(w)) for w in grid) > 0

    rng = (float(grid[0]), float(grid[-1]))
    if not unstable(0.0):
        return StabilisingDamping(model, parameter, rng, 0.0, upper, True,
                                  "stable at every speed without this damping")
    if unstable(upper):
        return StabilisingDamping(model, parameter, rng, math.nan, upper, False,
                                  f"no {parameter} <= {upper:g} stabilises every speed with "
                                  f"the other damping held")
    lo, hi = 0.0, upper
    while hi - lo > xtol * max(hi, 1e-12):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if unstable(mid) else (lo, mid)
    return StabilisingDamping(model, parameter, rng, float(hi), upper, True,
                              "smallest value stable at every speed of the grid")
