"""Which rotor speeds a command runs at: ``--omega``/``--rpm``/``--rad-s`` and their parsing."""

from __future__ import annotations

import numpy as np

from ..validation import check_int, check_real
from ..errors import ModelError
from ._model import Target, parse_float, source_example

__all__ = [
    "add_omega_option",
    "target_speeds",
    "example_omega_tilde",
    "MAX_SPEEDS",
    "parse_omega",
    "speeds_from_args",
]


def add_omega_option(parser, *, default: str | None = None, help_extra: str = "",
                     dimensional: bool = True) -> None:
    parser.add_argument("--omega", metavar="W", default=default,
                        help="nondimensional rotor speed omega~ = Omega/p0 > 0: a value, or a "
                             f"range lo:hi[:count], count in [2, {MAX_SPEEDS}] (default 200)"
                             f"{help_extra}")
    if dimensional:
        parser.add_argument("--rpm", metavar="R", help="rotor speed in rpm (a dimensional "
                                                        f"model): R or LO:HI[:N], > 0, N in [2, {MAX_SPEEDS}] "
                                                        "(default 200)")
        parser.add_argument("--rad-s", dest="rad_s", metavar="R",
                            help="rotor speed in rad/s (a dimensional model): R or LO:HI[:N], "
                                 "as --rpm")

def target_speeds(args, target: Target, *, default_count: int = 200) -> np.ndarray:
    """Rotor speeds in the ground model's unit from ``--omega``/``--rpm``/``--rad-s``.

    Default: the example's range (``default_count`` speeds).
    """
    from ..model.units import rpm_to_rad_s

    given = [o for o in ("omega", "rpm", "rad_s") if getattr(args, o, None) is not None]
    if len(given) > 1:
        raise ModelError(f"give one of --omega, --rpm, --rad-s, not {len(given)} "
                         f"({', '.join('--' + g.replace('_', '-') for g in given)})")
    if given and given[0] in ("rpm", "rad_s") and not target.dimensional:
        raise ModelError(f"--{given[0].replace('_', '-')} needs a dimensional model (a "
                         f"helicopter in SI units); this one is nondimensional: use --omega")
    if given and given[0] == "omega" and target.dimensional and target.helicopter is None:
        raise ModelError("--omega needs the helicopter's p0; give --rpm or --rad-s")
    if not given:
        if target.example is None:
            raise ModelError("--omega is required (a value or a range lo:hi[:count]) "
                             "(or give --example NAME or --model FILE)")
        lo, hi = target.example.speed_range if target.dimensional else \
            target.example.omega_range
        return np.linspace(lo, hi, default_count)
    name = given[0]
    values = parse_omega(getattr(args, name), default_count=default_count,
                         name=name.replace("_", "-"))
    if name == "rpm":
        return np.asarray(rpm_to_rad_s(values))
    if name == "omega":
        return target.to_ground_speed(values)
    return values


def example_omega_tilde(args, example, *, default_count: int = 200) -> np.ndarray:
    """omega~ of ``--omega``/``--rpm``/``--rad-s`` for ``example`` (as :func:`target_speeds`,
    the same checks and messages); default its range, ``default_count`` speeds."""
    target = Target(ground=example.ground, rotorcraft=example.model,
                    helicopter=example.helicopter, example=example)
    speeds = target_speeds(args, target, default_count=default_count)
    if target.dimensional and target.helicopter is None:
        raise ModelError(f"{example.name!r} has no helicopter p0 for omega~; this analysis "
                         f"needs one")
    return np.asarray(target.to_omega_tilde(speeds), dtype=float)


#: Most speeds of one range: a linear analysis of 20000 speeds takes seconds; a
#: million takes minutes and resolves nothing more.
MAX_SPEEDS = 20_000


def parse_omega(text: str | None, *, default_count: int = 200, name: str = "omega") -> np.ndarray:
    """``'1.5'`` -> [1.5]; ``'0.2:6'`` -> 200 speeds; ``'0.2:6:50'`` -> 50 speeds."""
    if text is None:
        raise ModelError(f"--{name} is required (a value or a range lo:hi)")
    parts = text.split(":")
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
            raise ModelError(f"{name} count must be an integer >= 2, got {parts[2]!r}") from None
        check_int(f"{name} count", count, 2, MAX_SPEEDS)
    return np.linspace(lo, hi, count)


def speeds_from_args(args) -> np.ndarray:
    """``--omega``, or the example's own speed range when ``--omega`` is absent."""
    text = args.omega
    example = source_example(args)
    if text is None and example is not None:
        lo, hi = example.omega_range
        text = f"{lo!r}:{hi!r}"
    return parse_omega(text)
