"""Which fixed-speed limit cycle a spin-up ends on: the stable cycle at its final speed
nearest the amplitude it was held at, among the cycles of
:func:`~groundres.nonlinear.limit_cycles.limit_cycles` (the method the model takes: the
paper's polynomial describing function, equivalent linearisation, ...).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..status import Status

__all__ = ["FinalCycle", "final_cycle"]


@dataclass(frozen=True)
class FinalCycle:
    """The fixed-speed limit cycle a run ends on (:func:`final_cycle`).

    The stable cycle at the final speed whose amplitude (of the envelope coordinate)
    is nearest the held ``final_amplitude``; ``method`` the limit cycles' (``"polynomial"``,
    ``"el"``, ...). ``index`` is its place among all ``n_cycles`` cycles at that speed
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

    def to_dict(self) -> dict:
        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        out |= {"status": self.status.code, "success": self.success}
        out["relative_difference"] = (self.held_amplitude / self.amplitude - 1.0
                                      if self.amplitude > 0 else math.nan)
        return out


def final_cycle(model, speed: float, coordinate: str, held: float, *,
                method: str = "auto") -> FinalCycle:
    """The stable fixed-speed cycle at ``speed`` nearest the held amplitude ``held``
    (:class:`FinalCycle`), among the limit cycles of ``method``."""
    from ..nonlinear.limit_cycles import limit_cycles

    try:
        res = limit_cycles(model, speed, method=method)
    except ModelError as exc:
        return FinalCycle("", float(speed), -1, 0, "", math.nan, math.nan, held,
                          Status.FAILED, str(exc))
    found = list(res.cycles)                    # ascending in amplitude
    amp = [c.amplitudes.get(coordinate, math.nan) for c in found]
    stable = [k for k, c in enumerate(found) if c.stable and np.isfinite(amp[k])]
    if not stable:
        return FinalCycle(res.method, float(speed), -1, len(amp), "", math.nan, math.nan,
                          held, Status.NOT_FOUND,
                          f"no stable {res.method} limit cycle at speed {speed:g}")
    k = min(stable, key=lambda i: abs(amp[i] - held))
    branch = ("only" if len(stable) == 1 else "lower" if k == stable[0] else
              "upper" if k == stable[-1] else "middle")
    return FinalCycle(res.method, float(speed), k, len(amp), branch, float(amp[k]),
                      float(found[k].frequency), held)
