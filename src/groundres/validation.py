"""Checks shared by every constructor and by the command line.

Each check raises :class:`~groundres.errors.ModelError` with a message that names
the parameter, the value it got and the allowed range, e.g.
``epsilon must be in (0, 1), got 1.2``.
"""

from __future__ import annotations

import math
from numbers import Integral, Real

import numpy as np

from .errors import ModelError

__all__ = ["check_real", "check_int", "check_count", "check_bool", "check_speeds",
           "check_blades", "check_text", "check_options", "sequence_items", "LARGE",
           "MAX_BLADES", "MAX_GRID", "MAX_SEED", "check_seed"]

#: Largest magnitude of any real input whose range is otherwise unbounded. Beyond it
#: squares and products of the model's coefficients overflow double precision
#: (1e300 ** 2) or swamp the other terms of the equations; no helicopter quantity
#: in SI units (a gear stiffness ~1e6 N/m, a fuselage mass ~1e4 kg) comes near it.
LARGE = 1e12

#: the largest rotor speed taken anywhere, rad/s or omega~ (an SI model's in rpm: 954,929):
#: no rotor comes near it (a helicopter's is ~30 rad/s, the paper's omega~ ~1-8), and far
#: beyond it the blade equations' terms in Omega^2 swamp the rest
MAX_SPEED = 1e5
#: the same in rpm (an SI model's speeds typed as rpm), rounded down so that it is itself a
#: speed taken: 954,929 (954,929.66 is MAX_SPEED; "at most 954930" refused 954930)
MAX_RPM = math.floor(MAX_SPEED * 30.0 / math.pi)
#: Most points of a grid a question lays over a speed range (unstable_bands' n_grid,
#: design's n_speeds): edges and margins are root-found or sampled well within 1e5 points
#: (about 10 s by the multiblade eigenvalues), and a larger count only runs on (1e9 hung)
MAX_GRID = 100_000
#: Most blades of any rotor groundres builds (real rotors have 2 to 8); the
#: individual-blade equations grow as the square of the count.
MAX_BLADES = 100
#: The largest seed of a random stream (sampling, the bootstrap): numpy's SeedSequence takes
#: any integer >= 0, and 2**63 - 1 is the largest a TOML integer and a netCDF int64
#: attribute hold, so that a study's file can record the seed it ran with
MAX_SEED = 2 ** 63 - 1


def _fmt(value) -> str:
    return repr(value) if isinstance(value, str) else f"{value!r}"


def check_real(name: str, value, low: float = -math.inf, high: float = math.inf,
               *, low_open: bool = False, high_open: bool = False) -> float:
    """Return ``value`` as a float after checking it is finite and inside the range.

    The range is ``[low, high]`` with either end open on request; an infinite
    end is always open, and stands for :data:`LARGE` in magnitude (1e300 is
    rejected). NaN, infinities, booleans and non-numbers are rejected.
    """
    interval = (("(" if low_open or math.isinf(low) else "[")
                + _end(low) + ", " + _end(high)
                + (")" if high_open or math.isinf(high) else "]"))
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise ModelError(f"{name} must be a real number in {interval}, got {_fmt(value)}")
    v = float(value)
    if not math.isfinite(v):
        raise ModelError(f"{name} must be a finite number in {interval}, got {v}")
    too_low = v <= low if low_open else v < low
    too_high = v >= high if high_open else v > high
    if too_low or too_high:
        raise ModelError(f"{name} must be in {interval}, got {v:g}")
    if (math.isinf(low) and v < -LARGE) or (math.isinf(high) and v > LARGE):
        bounded = (("[" + _end(-LARGE) if math.isinf(low) else interval.split(",")[0])
                   + ", " + (_end(LARGE) + "]" if math.isinf(high) else
                             interval.split(", ")[1]))
        raise ModelError(f"{name} must be in {bounded}, got {v:g}")
    return v


def _end(x: float) -> str:
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:g}"


def check_text(name: str, value) -> str:
    """``value`` if it is a string, else ModelError naming ``name`` (a method, a name)."""
    if not isinstance(value, str):
        raise ModelError(f"{name} must be a name (a string), got {_fmt(value)[:80]}")
    return value


def split_items(name: str, text: str) -> list:
    """The comma-separated items of ``text``, stripped; ModelError naming ``name`` for an
    empty item (``a,,b``, a trailing comma), which a list would otherwise drop silently."""
    items = [p.strip() for p in str(text).split(",")]
    if not any(items):
        raise ModelError(f"{name} must list at least one item, got {text!r}")
    if not all(items):
        raise ModelError(f"{name} has an empty item (two commas, or one at an end): "
                         f"{text!r}")
    return items


def check_distinct(name: str, items, text, what: str = "gives a value") -> None:
    """ModelError naming ``name`` when ``items``, the parsed items of the list ``text``
    (names, or numbers compared as numbers: 1e-3 and 0.001 are one), repeat one, which
    would be computed or written twice: ``{name} {what} twice: {text!r}``."""
    if len(set(items)) != len(items):
        raise ModelError(f"{name} {what} twice: {text!r}")


def sequence_items(value) -> tuple:
    """The items of ``value`` as given (not converted: ``float()`` would take True for 1 and
    "100" for 100), or ``()`` when it is no sequence: a number, or a str or bytes (whose
    letters are no items). The caller checks their count and kind."""
    if isinstance(value, (str, bytes)):
        return ()
    try:
        return tuple(value)
    except TypeError:
        return ()


def check_bool(name: str, value) -> bool:
    """Return ``value`` as a bool after checking it is True or False (a string such as
    ``"yes"`` or a number is refused, not taken for its truth)."""
    if not isinstance(value, (bool, np.bool_)):
        raise ModelError(f"{name} must be True or False, got {value!r}"[:200])
    return bool(value)


def _int_text(v: int) -> str:
    """An integer in a message: its digits, up to 30 (9223372036854775808 read "9.22e+18",
    below the limit it broke); beyond, its size (10**400 raised OverflowError in a '.3g'
    format, a traceback at the command line)."""
    if abs(v) < 10 ** 30:
        return str(v)
    digits = int(abs(v).bit_length() * math.log10(2)) + 1
    return f"{'a negative' if v < 0 else 'an'} integer of about {digits} digits"


def check_int(name: str, value, low: int, high: int | None = None) -> int:
    """Return ``value`` as an int after checking it is an integer in ``[low, high]``."""
    allowed = f"an integer >= {low}" if high is None else f"an integer in [{low}, {high}]"
    given = value
    if isinstance(value, bool) or not isinstance(value, Integral):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise ModelError(f"{name} must be {allowed}, got {_fmt(value)}")
    v = int(value)
    if v < low or (high is not None and v > high):
        shown = f"{given:g}" if isinstance(given, float) else _int_text(v)   # 1e+300 as given
        raise ModelError(f"{name} must be {allowed}, got {shown}")
    return v


def check_seed(name: str, value) -> int:
    """Return a seed of a random stream, an integer in ``[0, MAX_SEED]`` (every seed's one
    range: --seed, an [uncertainty] table's seed, the functions' ``seed``)."""
    return check_int(name, value, 0, MAX_SEED)


def check_count(name: str, value, low: int, high: int) -> int:
    """:func:`check_int` with ``low`` (its message for a value below it or of another type),
    and at most ``high``: a count of grid points or seeds beyond any use, refused by name
    rather than run (``n_grid must be at most 100000, got 1e+09``)."""
    v = check_int(name, value, low)
    if v > high:
        raise ModelError(f"{name} must be at most {high}, got "
                         f"{f'{v:.3g}' if v.bit_length() < 1000 else _int_text(v)}")
    return v


def check_blades(name: str, value) -> int:
    """Return a number of blades, an integer in ``[2, MAX_BLADES]``."""
    return check_int(name, value, 2, MAX_BLADES)


def check_speeds(name: str, omega, top: float = MAX_SPEED) -> np.ndarray:
    """Return a 1-D float array of rotor speeds, each finite and in ``(0, top]``.

    A scalar is accepted and returned as a length-1 array.
    """
    numeric = isinstance(omega, np.ndarray) and omega.dtype.kind in "iuf"   # the fast case
    raw = () if numeric else np.atleast_1d(np.asarray(omega, dtype=object)).ravel()
    if any(isinstance(v, (bool, np.bool_, str, bytes)) or v is None for v in raw):
        raise ModelError(f"{name} must be a speed or a sequence of speeds (numbers), got "
                         f"{_fmt(omega)}")
    try:
        arr = np.atleast_1d(np.asarray(omega, dtype=float))
    except (TypeError, ValueError):
        raise ModelError(f"{name} must be a speed or a sequence of speeds (numbers), got "
                         f"{_fmt(omega)}") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ModelError(f"{name} must be a non-empty 1-D set of speeds, got shape {arr.shape}")
    bad = ~np.isfinite(arr) | (arr <= 0) | (arr > top)
    if bad.any():
        raise ModelError(f"{name} must be finite and in (0, {top:g}], got {arr[bad][0]:g}")
    return arr


def check_options(options: dict, target, what: str, skip=(), extra=()) -> None:
    """The keyword ``options`` passed on to ``target`` must be among its keyword parameters
    (those in ``skip`` excepted; ``extra``: names the caller takes itself): a ModelError
    naming the unknown ones and the allowed, before anything runs (a typo is not ignored
    and no TypeError comes from inside)."""
    import inspect

    kinds = (inspect.Parameter.KEYWORD_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)
    names = list(extra) + [p.name for p in inspect.signature(target).parameters.values()
                           if p.kind in kinds and p.name not in skip]
    unknown = sorted(set(options) - set(names))
    if unknown:
        raise ModelError(f"{', '.join(unknown)}: not an option of {what} (its options: "
                         f"{', '.join(names) or 'none'})")
