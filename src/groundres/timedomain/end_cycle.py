"""Which fixed-speed limit cycle a spin-up ends on: the stable cycle at its final speed
nearest the amplitude it was held at.

Describing-function cycles (:func:`groundres.nonlinear.polynomial_cycles`) for the
paper's :class:`~groundres.model.rotorcraft.PaperForm`, equivalent-linearisation
cycles (:func:`groundres.nonlinear.equivalent_cycles`) for a
:class:`~groundres.model.ground.GroundModel`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model.paper_form import PaperForm
from ..model.units import rad_s_to_rpm
from ..status import Status

__all__ = ["FinalCycle", "final_cycle"]


@dataclass(frozen=True)
class FinalCycle:
    """The fixed-speed limit cycle a run ends on (:func:`final_cycle`).

    The stable cycle at the final speed whose amplitude (of the envelope coordinate)
    is nearest the held ``final_amplitude``: describing-function cycles
    (:func:`groundres.nonlinear.polynomial_cycles`) for the paper's model, equivalent-
    linearisation cycles (:func:`groundres.nonlinear.equivalent_cycles`) for a
    GroundModel. ``index`` is its place among all ``n_cycles`` cycles at that speed
    (ascending in amplitude; -1: none stable, ``status`` ``NOT_FOUND`` or ``FAILED``
    and ``message`` say why), ``branch`` among the stable ones (``"only"``,
    ``"lower"``, ``"upper"``, ``"middle"``).
    """

    method: str
    speed: float
    index: int
    n_cycles: int
    branch: str
    amplitude: float
    frequency: float
    held_amplitude: float
    status: Status = Status.SUCCESS
    message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self, si: bool = False) -> dict:
        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        out |= {"status": self.status.code, "success": self.success}
        out["relative_difference"] = (self.held_amplitude / self.amplitude - 1.0
                                      if self.amplitude > 0 else math.nan)
        if si:
            out |= {"speed": float(rad_s_to_rpm(self.speed)), "speed_rad_s": self.speed,
                    "amplitude_m": self.amplitude,
                    "frequency_hz": self.frequency / (2.0 * math.pi)}
        return out


def final_cycle(model, speed: float, coordinate: str, held: float) -> FinalCycle:
    """The stable fixed-speed cycle at ``speed`` nearest the held amplitude ``held``
    (:class:`FinalCycle`)."""
    from ..nonlinear import equivalent_cycles, polynomial_cycles

    paper = isinstance(model, PaperForm)
    method = "describing_function" if paper else "equivalent_linearisation"
    try:
        found = polynomial_cycles(model, speed) if paper else equivalent_cycles(model, speed)
    except ModelError as exc:
        return FinalCycle(method, float(speed), -1, 0, "", math.nan, math.nan, held,
                          Status.FAILED, str(exc))
    amp = [c.amplitude if paper else c.body_amplitudes.get(coordinate, math.nan)
           for c in found]
    stable = [k for k, c in enumerate(found) if c.stable and np.isfinite(amp[k])]
    if not stable:
        return FinalCycle(method, float(speed), -1, len(amp), "", math.nan, math.nan, held,
                          Status.NOT_FOUND,
                          f"no stable {method.replace('_', ' ')} cycle at speed {speed:g}")
    k = min(stable, key=lambda i: abs(amp[i] - held))
    branch = ("only" if len(stable) == 1 else "lower" if k == stable[0] else
              "upper" if k == stable[-1] else "middle")
    return FinalCycle(method, float(speed), k, len(amp), branch, float(amp[k]),
                      float(found[k].frequency), held)
