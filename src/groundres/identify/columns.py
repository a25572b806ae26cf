"""What a column of a measured record is: its name, its unit, and the factor to SI.

A record (CSV or netCDF, :mod:`groundres.identify.records`) has one column per signal,
each named with its unit:

==================  =========================================================  ==========
column              what                                                       units
==================  =========================================================  ==========
``time_s``          sample time                                                s
``x_m``, ``y_m``    fuselage (gear) displacement in x and y                    m, mm
``roll_deg``,       fuselage roll and pitch                                    deg, rad
``pitch_deg``
``ax_m_s2``,        hub (or fuselage) acceleration in x and y                  m_s2, g
``ay_m_s2``
``lag1_deg`` ...    blade k's lag angle, rotating frame; blades numbered in    deg, rad
``lagN_deg``        the direction of rotation, blade k at azimuth
                    ``azimuth + 360 (k - 1) / N``
``azimuth_deg``     blade 1's azimuth (any branch: it is unwrapped)            deg, rad
``rpm``             rotor speed                                                (rpm)
``rotor_rad_s``     rotor speed                                                (rad/s)
``once_per_rev``    once-per-revolution pulse train (any unit or none): blade  -
                    1 at azimuth 0 on each rising edge
==================  =========================================================  ==========

A known signal without its unit (``x``, ``lag2``) or with another (``x_ft``) is an error
that names the column; a column this package does not know but whose name ends in a
unit (``temperature_degC``, ``z_m``) is ignored with a warning.
"""

from __future__ import annotations

import math
import re
from typing import NamedTuple

from ..errors import ModelError

__all__ = ["Column", "parse_column", "FIXED_SIGNALS", "UNITS", "column_name",
           "STANDARD_GRAVITY"]

#: m/s^2 per g (the conventional standard gravity)
STANDARD_GRAVITY = 9.80665

#: unit -> factor to SI, by kind of quantity
UNITS = {
    "time": {"s": 1.0},
    "length": {"m": 1.0, "mm": 1e-3},
    "angle": {"deg": math.pi / 180.0, "rad": 1.0},
    "acceleration": {"m_s2": 1.0, "g": STANDARD_GRAVITY},
}

#: fixed-frame signal -> kind
FIXED_SIGNALS = {"x": "length", "y": "length", "roll": "angle", "pitch": "angle",
                 "ax": "acceleration", "ay": "acceleration"}

_KINDS = {"time": "time", "azimuth": "angle"} | FIXED_SIGNALS
_SI = {"time": "s", "length": "m", "angle": "rad", "acceleration": "m_s2"}
#: unit suffixes recognised in names this package does not know (ignored columns)
_OTHER_UNITS = ("_s", "_m", "_mm", "_deg", "_rad", "_m_s2", "_g", "_V", "_mV", "_N", "_Nm",
                "_N_m", "_Pa", "_bar", "_K", "_C", "_degC", "_Hz", "_rpm", "_m_s", "_A",
                "_percent", "_kg")


class Column(NamedTuple):
    """One parsed column name.

    ``signal`` is ``"time"``, a fixed-frame signal (``"x"`` ...), ``"lagK"``,
    ``"azimuth"``, ``"rpm"``, ``"rotor_rad_s"``, ``"once_per_rev"``, or None for an
    ignored column; ``factor`` converts the values to SI (m, rad, m/s^2, s; rpm stays
    rpm); ``blade`` is K for a lag column.
    """

    name: str
    signal: str | None
    unit: str
    factor: float
    blade: int | None = None


def _known(base: str):
    if base in _KINDS:
        return _KINDS[base], None
    m = re.fullmatch(r"lag(\d+)", base)
    if m and int(m.group(1)) >= 1:
        return "angle", int(m.group(1))
    return None, None


def parse_column(name: str, *, source: str = "record") -> Column:
    """The :class:`Column` of header ``name``; ModelError naming ``source`` and the column
    for a known signal without its unit or with an unknown one, or a name with no unit."""
    name = str(name).strip()
    if name in ("rpm", "rotor_rad_s"):
        return Column(name, name, name, 1.0)
    if re.fullmatch(r"once_per_rev(_\w+)?", name):
        return Column(name, "once_per_rev", "", 1.0)
    kind, blade = _known(name)
    if kind is not None:
        units = ", ".join(f"{name}_{u}" for u in UNITS[kind])
        raise ModelError(f"{source}: column {name!r}: no unit in the header; write {units}")
    for base_len in range(len(name) - 1, 0, -1):
        if name[base_len] != "_":
            continue
        base, unit = name[:base_len], name[base_len + 1:]
        kind, blade = _known(base)
        if kind is None:
            continue
        if unit not in UNITS[kind]:
            raise ModelError(f"{source}: column {name!r}: unit {unit!r} is not one of "
                             f"{', '.join(UNITS[kind])}")
        signal = f"lag{blade}" if blade else base
        return Column(name, signal, unit, UNITS[kind][unit], blade)
    if name.endswith(_OTHER_UNITS):
        return Column(name, None, name.rsplit("_", 1)[-1], 1.0)
    raise ModelError(f"{source}: column {name!r}: not a known signal and no unit in its name "
                     f"(known: time_s, x_m, y_m, roll_deg, pitch_deg, ax_m_s2, ay_m_s2, "
                     f"lag1_deg .. lagN_deg, azimuth_deg, rpm, once_per_rev)")


def column_name(signal: str) -> str:
    """The column a record is written with (SI units, degrees for angles): ``x`` -> ``x_m``,
    ``lag2`` -> ``lag2_deg``, ``ax`` -> ``ax_m_s2``."""
    if signal in ("rpm", "rotor_rad_s", "once_per_rev"):
        return signal
    kind = _KINDS.get(signal) or ("angle" if signal.startswith("lag") else None)
    if kind is None:
        raise ModelError(f"no column for signal {signal!r}")
    return f"{signal}_{'deg' if kind == 'angle' else _SI[kind]}"
