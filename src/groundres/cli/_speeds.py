"""Which rotor speeds a command runs at: ``--omega``/``--rpm``/``--rad-s``, in the model's unit.

The unit the user types is remembered only for printing (:class:`~groundres.cli._output.Units`):
the speeds reach the engines in the model's own unit (rad/s for an SI model, omega~ in
the paper's scaled units), so that the unit never picks the method.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ModelError
from ..validation import MAX_SPEED, check_int, check_real
from ._model import parse_float

__all__ = ["add_speed_options", "speeds_from_args", "parse_range", "typed_unit", "MAX_SPEEDS",
           "MAX_SPEED", "restated"]

#: Most speeds of one range: a linear analysis of 20000 speeds takes seconds; a
#: million takes minutes and resolves nothing more.
MAX_SPEEDS = 20_000


def add_speed_options(parser, *, help_extra: str = "", single: bool = False) -> None:
    """``--omega``, ``--rpm``, ``--rad-s`` (one value with ``single``, else a value or a range)."""
    what = "one value" if single else (f"a value, or a range lo:hi[:count], count in "
                                       f"[2, {MAX_SPEEDS}] (default 200)")
    parser.add_argument("--omega", metavar="W",
                        help=f"rotor speed as omega~ = Omega/p0 > 0: {what}{help_extra}")
    # help_extra (a cap, the default) holds in every unit: orbit's "at most 50 speeds" was
    # on --omega only, and --rpm 150:350:51, "count in [2, 20000]" by its help, refused
    parser.add_argument("--rpm", metavar="R",
                        help=f"rotor speed in rpm > 0 (a model in SI units): {what}"
                             f"{help_extra}")
    parser.add_argument("--rad-s", dest="rad_s", metavar="R",
                        help=f"rotor speed in rad/s > 0 (a model in SI units): {what}"
                             f"{help_extra}")


def typed_unit(args, model) -> str:
    """``"omega"``, ``"rpm"`` or ``"rad_s"``: the unit given, or the model's own (rpm for an
    SI model, omega~ otherwise)."""
    given = [o for o in ("omega", "rpm", "rad_s") if getattr(args, o, None) is not None]
    if len(given) > 1:
        raise ModelError(f"give one of --omega, --rpm, --rad-s, not {len(given)} "
                         f"({', '.join('--' + g.replace('_', '-') for g in given)})")
    if given:
        if given[0] != "omega" and model.units != "SI":
            raise ModelError(f"--{given[0].replace('_', '-')} needs a model in SI units; "
                             f"{model.name!r} is in the paper's scaled units: use --omega")
        return given[0]
    return "rpm" if model.units == "SI" else "omega"


def speeds_from_args(args, model, *, default_count: int = 200, single: bool = False,
                     max_count: int | None = None, max_why: str = "") -> np.ndarray:
    """Rotor speeds in the model's unit (ascending for a range); default: the model's
    ``speed_range`` at ``default_count`` speeds; at most ``max_count`` (``max_why``: for
    what, in the message)."""
    from ..model.units import rad_s_to_rpm, rpm_to_rad_s

    unit = typed_unit(args, model)
    text = getattr(args, unit, None)
    if text is None:
        if single:
            raise ModelError(f"give the rotor speed: --{'rpm' if model.units == 'SI' else 'omega'}"
                             f" (one value)")
        if model.speed_range is None:
            raise ModelError("--omega is required (a value or a range lo:hi[:count]) (or "
                             "give --example NAME or --model FILE)")
        values = np.linspace(*model.speed_range, default_count)
    else:
        name = "--" + unit.replace("_", "-")
        values = parse_range(text, name=name, default_count=default_count)
        if single and values.size != 1:
            raise ModelError(f"{name} must be one value here, got the range {text!r}")
        values = (model.from_omega(values) if unit == "omega" else
                  np.asarray(rpm_to_rad_s(values)) if unit == "rpm" else values)
    if max_count is not None and values.size > max_count:
        # "at most 400 speeds here" named neither the option nor why
        name = "--" + unit.replace("_", "-")
        raise ModelError(f"{name} must give at most {max_count} speeds{max_why}, got "
                         f"{values.size} speeds")
    values = np.asarray(values, dtype=float)
    if values.size and values.max() > MAX_SPEED:
        name = "--" + unit.replace("_", "-")
        typed = {"omega": model.to_omega, "rpm": rad_s_to_rpm}.get(unit, float)
        own = "rad/s" if model.units == "SI" else "omega~"
        raise ModelError(f"{name} must be at most {_down(float(typed(MAX_SPEED)))} ({MAX_SPEED:g} "
                         f"{own}, the highest rotor speed analysed), got "
                         f"{float(typed(values.max())):.6g}")
    return values


def restated(error, args) -> str:
    """``error``'s message with the rotor speeds it states
    (:func:`groundres.errors.speed_error`, in its model's unit) in the unit the command
    typed (or the model's own by default: rpm for an SI model); as it is otherwise."""
    from ..io.units import Units
    from ..status import SpeedMessage

    message = error.args[0] if len(error.args) == 1 else None
    if not isinstance(message, SpeedMessage) or args is None:
        return str(error)
    try:
        units = Units(message.model, typed_unit(args, message.model))
    except ModelError:
        return str(error)
    return units.restated(message)


def _down(x: float, digits: int = 6) -> str:
    """``x`` rounded down to ``digits`` significant digits: a limit shown so that the value
    shown is itself taken (954929.66 rpm is shown 954929, not 954930)."""
    if not (math.isfinite(x) and x > 0):
        return f"{x:g}"
    step = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    return f"{math.floor(x / step) * step:.{digits}g}"


def parse_range(text: str, *, name: str = "--omega", default_count: int = 200) -> np.ndarray:
    """``'1.5'`` -> [1.5]; ``'0.2:6'`` -> 200 speeds; ``'0.2:6:50'`` -> 50 speeds."""
    parts = str(text).split(":")
    if len(parts) == 1:
        value = check_real(name, parse_float(name, parts[0]), 0.0, low_open=True)
        return np.array([value])
    if len(parts) not in (2, 3):
        raise ModelError(f"{name} must be a value or a range lo:hi[:count], got {text!r}")
    lo = check_real(f"{name} lower end", parse_float(name, parts[0]), 0.0, low_open=True)
    hi = check_real(f"{name} upper end", parse_float(name, parts[1]), 0.0, low_open=True)
    if not hi > lo:
        raise ModelError(f"{name} range must have lo < hi, got {text!r}")
    count = default_count
    if len(parts) == 3:
        try:
            count = int(parts[2])
        except ValueError:
            raise ModelError(f"{name} count must be an integer in [2, {MAX_SPEEDS}], got "
                             f"{parts[2]!r}") from None
        check_int(f"{name} count", count, 2, MAX_SPEEDS)
    return np.linspace(lo, hi, count)
