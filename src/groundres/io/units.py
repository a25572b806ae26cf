"""How a result is stated for a reader: the speed in the unit typed, the SI keys, the units block.

One convention for every command's JSON and for the report. A speed is printed in the
unit the user typed (``--rpm``, ``--rad-s``, ``--omega``; the model's own by default:
rpm for a model in SI units, omega~ otherwise) under the key ``speed`` (and the fixed
keys ``rpm``, ``rad_s``, ``omega`` for an SI model, ``omega`` for a scaled one); the
frequency under ``frequency`` in the same family (a~ = frequency / p0 when omega~ was
typed, rad/s otherwise) and always ``frequency_rad_s``, ``frequency_hz`` for an SI
model; lengths in the model's unit (m, or x~) with the SI keys ``amplitude_x_m`` ...
for an SI model. The ``units`` block says which. The unit typed changes numbers and
that block, never the keys: the keys depend on the command and on whether the model
is in SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.units import rad_s_to_hz, rad_s_to_rpm
from ..status import json_number

__all__ = ["Units", "model_summary"]

_SPEED = {"rpm": "rpm", "rad_s": "rad/s", "omega": "omega~"}


@dataclass(frozen=True)
class Units:
    """Printing conventions for ``model`` with the speed unit ``typed`` (module docstring)."""

    model: object
    typed: str = "auto"

    def __post_init__(self):
        if self.typed == "auto":
            object.__setattr__(self, "typed", "rpm" if self.si else "omega")

    @property
    def si(self) -> bool:
        return self.model.units == "SI"

    @property
    def speed_unit(self) -> str:
        return _SPEED[self.typed]

    @property
    def frequency_unit(self) -> str:
        """The unit of :meth:`frequency`'s numbers."""
        return "a~" if self.typed == "omega" or not self.si else "rad/s"

    def block(self) -> dict:
        """The ``units`` block of a JSON output."""
        nondim = self.typed == "omega"
        return {"speed": self.speed_unit,
                "frequency": ("a~ (frequency / p0)" if nondim and self.si else
                              "a~" if nondim else "rad/s"),
                "length": "m" if self.si else "x~ (scaled)",
                "angle": "deg", "time": "s" if self.si else "tau (p0 t)",
                "model": self.model.units}

    # -- numbers ---------------------------------------------------------------------
    def speed(self, w):
        """A speed (model unit) in the typed unit."""
        w = np.asarray(w, dtype=float)
        if self.typed == "rpm":
            return rad_s_to_rpm(w)
        if self.typed == "omega" and self.si:
            return self.model.to_omega(w)
        return w

    def restated(self, message) -> str:
        """``message`` with the rotor speeds it states in the typed unit (a
        :class:`~groundres.status.SpeedMessage`; any other message as it is)."""
        from ..status import SpeedMessage

        if not isinstance(message, SpeedMessage) or message.model.units != self.model.units:
            return str(message)
        own = Units(message.model, self.typed)
        return message.restated(lambda w: float(own.speed(w)), own.speed_unit)

    def frequency(self, f):
        """A frequency (model unit) in the typed family: a~ for omega~, else rad/s."""
        f = np.asarray(f, dtype=float)
        return self.model.to_omega(f) if self.typed == "omega" and self.si else f

    # -- keys ------------------------------------------------------------------------
    def speed_keys(self, w, key: str = "speed") -> dict:
        """``{key: typed value, "omega": ..., ["rpm", "rad_s"]}`` of one speed or an array."""
        out = {key: json_number(self.speed(w)), f"{_prefix(key)}omega": json_number(self.model.to_omega(w))}
        if self.si:
            out[f"{_prefix(key)}rpm"] = json_number(rad_s_to_rpm(w))
            out[f"{_prefix(key)}rad_s"] = json_number(w)
        return out

    def frequency_keys(self, f, key: str = "frequency") -> dict:
        out = {key: json_number(self.frequency(f))}
        if self.si:
            out[f"{key}_rad_s"] = json_number(f)
            out[f"{key}_hz"] = json_number(rad_s_to_hz(np.asarray(f, dtype=float)))
        return out

    def amplitude_keys(self, amplitudes: dict, hub=None) -> dict:
        """``amplitude`` (first coordinate), ``amplitudes`` {coordinate: value} in the model's
        units, and for an SI model ``amplitude_<c>_m`` (``_deg`` for roll and pitch),
        ``hub_amplitude_x_m``, ``hub_amplitude_y_m`` (and ``amplitude_x_m``,
        ``amplitude_y_m`` from the hub where the fuselage has no such coordinate)."""
        out = {"amplitude": json_number(next(iter(amplitudes.values()))) if amplitudes else None,
               "amplitudes": {k: json_number(v) for k, v in amplitudes.items()}}
        if not self.si:
            return out
        for name, a in amplitudes.items():
            if name in ("roll", "pitch"):
                out[f"amplitude_{name}_deg"] = json_number(np.degrees(a))
            else:
                out[f"amplitude_{name}_m"] = json_number(a)
        hub = (math.nan, math.nan) if hub is None else hub
        out["hub_amplitude_x_m"], out["hub_amplitude_y_m"] = json_number(hub[0]), json_number(hub[1])
        out.setdefault("amplitude_x_m", json_number(hub[0]))
        out.setdefault("amplitude_y_m", json_number(hub[1]))
        return out

    def amplitude_text(self, name: str, value) -> str:
        """One fuselage amplitude (model units) for the text output, with its unit: roll
        and pitch in deg (as their JSON keys), the other coordinates in m; x~ scaled."""
        if value is None or not math.isfinite(value):
            return f"{name} -"
        if not self.si:
            return f"{name} {value:.6g} x~"
        if name in ("roll", "pitch"):
            return f"{name} {math.degrees(value):.6g} deg"
        return f"{name} {value:.6g} m"

    def lag_keys(self, lag_amplitudes) -> dict:
        """``lag_amplitude_deg`` (largest blade) and ``lag_amplitudes_deg`` (each), null
        where not known."""
        lag = np.degrees(np.asarray(lag_amplitudes, dtype=float))
        known = lag.size and np.all(np.isfinite(lag))
        return {"lag_amplitude_deg": json_number(np.max(lag)) if known else None,
                "lag_amplitudes_deg": json_number(lag)}


def model_summary(model) -> dict:
    """The ``model`` block of a JSON output: name, units, source, the paper's groups (null
    where the model has no paper form) and the description it was built from."""
    paper = model.paper
    params = model.parameters
    return {"name": model.name, "units": model.units, "source": model.source,
            "speed_range": json_number(model.speed_range) if model.speed_range else None,
            "n_blades": model.n_blades, "coordinates": list(model.fuselage.names),
            "paper": None if paper is None else paper.to_dict(),
            "parameters": None if params is None or params is paper else params.to_dict()}


def _prefix(key: str) -> str:
    """``speed`` -> ``""`` (keys ``omega``, ``rpm``, ``rad_s``), ``peak_speed`` -> ``peak_speed_``."""
    return "" if key == "speed" else key + "_"

