"""What does an equivalent-linearisation limit cycle look like as a result: one cycle, every
cycle at a speed, cycles at many speeds?

The results of :func:`~groundres.nonlinear.equivalent.equivalent_cycles` and
:func:`~groundres.nonlinear.equivalent.equivalent_response`; frozen, with a status, and
``to_dict`` for export.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..model.ground import GroundModel
from ..model.units import rad_s_to_rpm
from ..status import Items, Outcome, Status

__all__ = ["EquivalentCycle", "EquivalentCycles", "EquivalentResponse"]


@dataclass(frozen=True)
class EquivalentCycle(Outcome):
    """One limit cycle of the equivalent linearisation.

    Attributes
    ----------
    speed : float
        Rotor speed (rad/s for an SI model, omega~ for a scaled one).
    frequency : float
        Dominant fixed-frame frequency of the fuselage motion (same unit).
    scale : float
        ``r``, RMS displacement of the reference element group (``reference``, an
        index into the model's element groups) over the torus.
    body_amplitudes : dict
        Fuselage coordinate -> amplitude (half peak-to-peak), m or rad.
    hub_amplitudes : (float, float)
        Hub x and y amplitudes.
    lag_amplitudes : ndarray (n,)
        Peak lag angle of each blade, rad.
    coefficients : tuple of (label, stiffness, damping)
        Equivalent coefficients per element group.
    stable : bool
    growth_slope : float
        ``d Re lambda / d log r`` at fixed mode shape (Loeb; < 0 for a stable cycle).
    others_stable : bool
    status : Status
    """

    speed: float
    frequency: float
    scale: float
    body_amplitudes: dict
    hub_amplitudes: tuple
    lag_amplitudes: np.ndarray = field(repr=False)
    coefficients: tuple = field(repr=False)
    stable: bool = False
    growth_slope: float = math.nan
    others_stable: bool = False
    status: Status = Status.CONVERGED
    vector: np.ndarray = field(repr=False, default=None)
    unknowns: np.ndarray = field(repr=False, default=None)
    reference: int = 0

    @property
    def lag_amplitude(self) -> float:
        """Largest peak lag angle over the blades, rad."""
        return float(np.max(self.lag_amplitudes)) if self.lag_amplitudes.size else 0.0

    def to_dict(self, units: str = "SI") -> dict:
        out = {"speed": self.speed, "frequency": self.frequency, "scale": self.scale,
               "body_amplitudes": dict(self.body_amplitudes),
               "hub_amplitudes": list(self.hub_amplitudes),
               "lag_amplitude_rad": self.lag_amplitude,
               "lag_amplitudes_rad": self.lag_amplitudes.tolist(),
               "coefficients": [{"element": lab, "stiffness": k, "damping": c}
                                for lab, k, c in self.coefficients],
               "stable": self.stable, "growth_slope": self.growth_slope,
               "others_stable": self.others_stable, "status": self.status.code}
        if units == "SI":
            out["rpm"] = float(rad_s_to_rpm(self.speed))
            out["lag_amplitude_deg"] = math.degrees(self.lag_amplitude)
        return out


@dataclass(frozen=True)
class EquivalentCycles(Items):
    """Every equivalent-linearisation limit cycle at one speed, ascending in scale.

    ``success``: every cycle's status is a success (True when there is none);
    ``status`` ``SUCCESS`` or ``FAILED``; ``message`` joins ``messages``.
    ``near_misses``: not cycles, the modes whose growth rate peaked just short of zero
    along the amplitude scan with no root however finely scanned (a fold of the
    approximation just beyond this speed; the exact fold may lie past it), each as the
    EquivalentCycle of that point (status ``FAILED``): starts for an exact method.
    """

    items = "cycles"                # the parts (status.Items)

    model: GroundModel = field(repr=False)
    speed: float
    cycles: tuple
    messages: tuple = ()
    near_misses: tuple = field(default=(), repr=False)


    @property
    def success(self) -> bool:
        return all(c.status.success for c in self.cycles)

    @property
    def status(self) -> Status:
        return Status.SUCCESS if self.success else Status.FAILED

    @property
    def message(self) -> str:
        return "; ".join(self.messages) if self.messages else self.status.message


@dataclass(frozen=True)
class EquivalentResponse:
    """Equivalent-linearisation cycles at many speeds."""

    model: GroundModel = field(repr=False)
    speeds: np.ndarray
    at_speed: tuple = field(repr=False)

    @property
    def cycles(self) -> list:
        return [c for cs in self.at_speed for c in cs]

    @property
    def counts(self) -> np.ndarray:
        return np.array([len(c) for c in self.at_speed])

    @property
    def messages(self) -> tuple:
        return tuple(m for cs in self.at_speed for m in cs.messages)
