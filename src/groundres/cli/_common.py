"""Options shared by the commands: the model, the rotor speeds, JSON output."""

from __future__ import annotations

import json
import math
import os
import sys
from dataclasses import dataclass

import numpy as np

from ..validation import MAX_BLADES, check_int, check_real
from ..model.dampers import damper_from_dict
from ..errors import ModelError
from ..model.rotorcraft import Rotorcraft
from ..model.units import blade_damping_nd, lag_damper_si

__all__ = [
    "int_option",
    "example_names",
    "Target",
    "target_from_args",
    "target_speeds",
    "example_omega_tilde",
    "add_model_options",
    "model_from_args",
    "add_omega_option",
    "parse_omega",
    "parse_float",
    "emit_json",
    "jsonable",
    "speeds_from_args",
    "source_example",
    "parse_lag_dampers",
    "example_helicopter",
    "check_plot_path",
    "check_out_path",
    "check_out_folder",
    "MAX_SPEEDS",
    "save_figure",
]


def example_names() -> str:
    """The built-in examples, comma-separated (for help texts)."""
    from ..model.examples import EXAMPLES

    return ", ".join(sorted(EXAMPLES))


def add_model_options(parser, *, nb_required: bool = True) -> None:
    """The nondimensional model: ``--example`` or ``--epsilon --nu0 --n0 --nb``."""
    g = parser.add_argument_group("model (nondimensional, Tongue 1984)")
    g.add_argument("--example", metavar="NAME",
                   help=f"built-in model, one of {example_names()}; explicit options "
                        "override it")
    g.add_argument("--model", metavar="FILE.toml",
                   help="TOML model file (keys: docs/index.md); explicit options override it")
    g.add_argument("--epsilon", metavar="E", help="hinged mass ratio n S^2/(2 I M), in (0, 1)")
    g.add_argument("--nu0", metavar="V", help="lag frequency parameter, nu0^2 = l_vh S / I, "
                                              ">= 0")
    g.add_argument("--n0", metavar="A", help="fuselage damping n0~ >= 0")
    g.add_argument("--nb", metavar="B", help="blade damping nb~ >= 0")
    g.add_argument("--pb0", metavar="P", help="nonrotating lag frequency p_b0/p_0 >= 0 "
                                              "(default 0)")
    g.add_argument("--n-blades", metavar="N", help=f"number of blades, an integer in "
                                                   f"[2, {MAX_BLADES}] (default 4)")
    g.add_argument("--blade-damping", metavar="B1,B2,...",
                   help="per-blade nb~ >= 0 for a dissimilar rotor, one value per blade "
                        "(default: nb~ on every blade)")
    g.add_argument("--lag-dampers", dest="lag_dampers", metavar="C1,C2,...",
                   help="per-blade lag dampers in N m s/rad (>= 0, one per blade) of a "
                        "dimensional --example or --model, general ones included")
    g.add_argument("--kappa", metavar="K", help="gamma S / M > 0, the blade-angle scale "
                                                "(needed for blade angles in degrees and the "
                                                "blade equations)")
    g.add_argument("--damper", metavar="LAW[:k=v,...]",
                   help="gear damper law: quadratic (default), linear:c=1, coulomb:f=1, "
                        "powerlaw:c=1,p=1.5, reliefvalve:c1=1,v_relief=1,c2=0.1")
    parser.set_defaults(_nb_required=nb_required)


def parse_float(name: str, text: str) -> float:
    """A float from the command line, or ModelError naming the option."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise ModelError(f"{name} must be a real number, got {text!r}") from None
    if not math.isfinite(value):
        raise ModelError(f"{name} must be a finite number, got {text!r}")
    return value


def _parse_damper(text: str):
    law, _, rest = text.partition(":")
    data = {"law": law.strip().lower()}
    for item in filter(None, (p.strip() for p in rest.split(","))):
        key, sep, value = item.partition("=")
        if not sep:
            raise ModelError(f"--damper parameter must be key=value, got {item!r}")
        data[key.strip()] = parse_float(f"--damper {key.strip()}", value)
    return damper_from_dict(data)


def add_source_options(parser) -> None:
    """``--example NAME`` or ``--model FILE.toml`` (one of them required)."""
    g = parser.add_mutually_exclusive_group(required=True)
    g.add_argument("--example", metavar="NAME",
                   help=f"built-in model, one of {example_names()}")
    g.add_argument("--model", metavar="FILE", help="TOML model file (keys: docs/index.md)")


def source_example(args):
    """The :class:`~groundres.model.examples.Example` of ``--example`` or ``--model``, or None."""
    from ..model.examples import get_example
    from ..io import load_model

    name, path = getattr(args, "example", None), getattr(args, "model", None)
    if name is not None and path is not None:
        raise ModelError(f"give --example or --model, not both (got {name!r} and {path!r})")
    if path is not None:
        return load_model(path)
    return get_example(name) if name is not None else None


_GROUPS = ("epsilon", "nu0", "n0", "nb", "pb0", "kappa", "n_blades", "blade_damping", "damper")


def _overrides(args) -> list:
    return [k for k in _GROUPS if getattr(args, k, None) is not None]


def model_from_args(args) -> Rotorcraft:
    """Build and validate the paper's Rotorcraft named by the options."""
    base = {}
    example = source_example(args)
    if example is not None:
        if example.model is None:
            raise ModelError(f"{example.name!r} is a general model (its fuselage moves in more "
                             f"than x): this analysis needs the paper's x-only form; use an "
                             f"x-only model (e.g. --example hammond1974_x)")
        base = dict(example.model.to_dict())
        base.pop("damper")
        base["damper"] = example.model.damper
    for key in ("epsilon", "nu0", "n0", "nb", "pb0", "kappa"):
        text = getattr(args, key)
        if text is not None:
            base[key] = parse_float(key, text)
    if args.n_blades is not None:
        base["n_blades"] = check_int("n_blades", _int_or_text(args.n_blades), 2)
    if args.blade_damping is not None:
        parts = [p for p in args.blade_damping.split(",") if p.strip()]
        base["blade_damping"] = tuple(
            parse_float(f"blade_damping[{k}]", p) for k, p in enumerate(parts))
        if args.n_blades is None and example is None:
            base["n_blades"] = len(parts)
    if getattr(args, "lag_dampers", None) is not None:
        target = _lag_dampers_target(args, example, _overrides(args))
        base["blade_damping"] = target.rotorcraft.blade_damping
    if args.damper is not None:
        base["damper"] = _parse_damper(args.damper)
    required = ["epsilon", "nu0", "n0"] + (["nb"] if args._nb_required else [])
    if "nb" not in base and not args._nb_required:
        base["nb"] = 0.0
    missing = [k for k in required if k not in base]
    if missing:
        raise ModelError(f"--{missing[0]} is required (or give --example NAME or --model FILE)")
    base.setdefault("blade_damping", None)
    if base["blade_damping"] is not None:
        base["blade_damping"] = tuple(base["blade_damping"])
    return Rotorcraft(**base)


def int_option(name: str, text, low: int):
    """An integer option ``--name`` (None when not given), ModelError below ``low``."""
    if text is None:
        return None
    try:
        value = int(text)
    except ValueError:
        raise ModelError(f"--{name} must be an integer >= {low}, got {text!r}") from None
    return check_int(f"--{name}", value, low)


def _int_or_text(text):
    try:
        return int(text)
    except ValueError:
        return text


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


@dataclass(frozen=True)
class Target:
    """What a command analyses: the general model, and the paper's form when it exists.

    ``ground`` is the GroundModel (SI for a dimensional model, the paper's scaled
    units otherwise); ``rotorcraft`` the paper's Rotorcraft (x-only fuselage,
    overrides applied) or None; ``helicopter`` the SI data for dimensional output,
    None when an override changed the groups its scales depend on.
    """

    ground: object
    rotorcraft: object
    helicopter: object
    example: object

    @property
    def dimensional(self) -> bool:
        return self.ground.units == "SI"

    def to_ground_speed(self, omega_tilde):
        """omega~ -> the ground model's speed unit (rad/s for SI)."""
        if self.dimensional:
            return self.helicopter.omega_rad_s(omega_tilde)
        return np.asarray(omega_tilde, dtype=float)

    def to_omega_tilde(self, speeds):
        if self.dimensional:
            return self.helicopter.omega_tilde(speeds)
        return np.asarray(speeds, dtype=float)


def target_from_args(args) -> Target:
    """The model of ``--example``/``--model`` (general) or of the nondimensional options.

    Nondimensional overrides of an example (``--nb`` ...) act on its paper form; then
    the analysis runs on that Rotorcraft's general model in scaled units, with SI
    output kept when the override leaves the scales alone (:func:`example_helicopter`).
    """
    from ..model.ground import from_rotorcraft

    example = source_example(args)
    overrides = _overrides(args)
    if getattr(args, "lag_dampers", None) is not None:
        return _lag_dampers_target(args, example, overrides)
    if example is not None and not overrides:
        heli = example.helicopter
        return Target(ground=example.ground, rotorcraft=example.model, helicopter=heli,
                      example=example)
    model = model_from_args(args)
    heli = example_helicopter(args)
    if heli is not None:                     # damping overrides of a dimensional x-only model
        ground = heli.to_ground(example.name)
        ground = _apply_damping(ground, heli, model)
        return Target(ground=ground, rotorcraft=model, helicopter=heli, example=example)
    return Target(ground=from_rotorcraft(model), rotorcraft=model, helicopter=None,
                  example=example)


def parse_lag_dampers(text: str, heli) -> tuple:
    """``--lag-dampers C1,C2,...`` (N m s/rad): one value >= 0 per blade of ``heli``."""
    parts = [p for p in text.split(",") if p.strip()]
    if len(parts) != heli.n_blades:
        raise ModelError(f"--lag-dampers must have {heli.n_blades} values (one per blade, "
                         f"N m s/rad), got {len(parts)} in {text!r}")
    return tuple(check_real(f"--lag-dampers[{k + 1}] (N m s/rad)",
                            parse_float("--lag-dampers", p), 0.0) for k, p in enumerate(parts))


def _lag_dampers_target(args, example, overrides) -> Target:
    """The example's SI model with each blade's lag damper from ``--lag-dampers``."""
    heli = example.helicopter if example is not None else None
    if heli is None:
        raise ModelError("--lag-dampers needs a dimensional model (--example or --model of "
                         "a helicopter in SI units); for a nondimensional one use "
                         "--blade-damping")
    if overrides:
        raise ModelError(f"--lag-dampers (SI) cannot be combined with the nondimensional "
                         f"--{overrides[0].replace('_', '-')}; give the dampers in one form")
    values = parse_lag_dampers(args.lag_dampers, heli)
    rotor = example.ground.rotor
    for k, c in enumerate(values):
        rotor = rotor.with_blade(k, lag_damper=c)
    model = example.model
    if model is not None:                    # the paper form: nb~ = Cb / (2 I p0) per blade
        model = model.with_(blade_damping=tuple(
            blade_damping_nd(c, heli.lag_inertia, heli.p0) for c in values))
    return Target(ground=example.ground.with_rotor(rotor), rotorcraft=model, helicopter=heli,
                  example=example)


def _apply_damping(ground, heli, model):
    """The SI model with the nondimensional dampings of ``model`` (n0~, nb~ per blade)."""
    inertia, p0, mass = heli.lag_inertia, heli.p0, heli.total_mass
    rotor = ground.rotor
    for k, nb in enumerate(model.blade_dampings):
        rotor = rotor.with_blade(k, lag_damper=lag_damper_si(nb, inertia, p0))
    from ..model.ground import Fuselage

    fus = ground.fuselage
    damping = fus.damping.copy()
    damping[0, 0] = 2.0 * model.n0 * mass * p0
    fus = Fuselage(mass=fus.mass, damping=damping, stiffness=fus.stiffness, hub=fus.hub,
                   names=fus.names)
    return ground.with_rotor(rotor).with_fuselage(fus)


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


def example_helicopter(args):
    """The example's SI helicopter for dimensional output, or None.

    None without an example, or when an option changes a group the SI scales
    depend on (gamma, p0, kappa); damping overrides keep the scales valid.
    """
    example = source_example(args)
    if example is None:
        return None
    keys = ("epsilon", "nu0", "pb0", "kappa", "n_blades", "damper")
    explicit = any(getattr(args, k, None) is not None for k in keys)
    return None if explicit else example.helicopter


def check_out_path(option: str, path, suffixes: tuple) -> None:
    """ModelError unless ``path`` is None or a new or plain file ending in one of
    ``suffixes``, in a folder that exists: checked before any computing."""
    if path is None:
        return
    kinds = ("an " if suffixes[0][1:2] in "aeiouh" else "a ") + suffixes[0]
    if not str(path).strip() or not str(path).lower().endswith(suffixes):
        raise ModelError(f"{option} must name {kinds} file, got {path!r}")
    if os.path.isdir(path):
        raise ModelError(f"{option} must name {kinds} file, got the folder {path!r}")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        what = "is a file, not a folder" if os.path.exists(folder) else "does not exist"
        raise ModelError(f"{option} folder must exist, got {folder!r} (it {what})")
    if not os.access(folder, os.W_OK):
        raise ModelError(f"{option} folder must be writable, got {folder!r}")


def check_out_folder(option: str, path) -> None:
    """ModelError unless ``path`` is a folder, or can be created as one."""
    if not str(path).strip():
        raise ModelError(f"{option} must name a folder, got {path!r}")
    probe = os.path.abspath(path)
    while not os.path.exists(probe):
        probe = os.path.dirname(probe)
    if not os.path.isdir(probe):
        raise ModelError(f"{option} must be a folder or a new path, got {path!r} "
                         f"({probe!r} is a file)")
    if not os.access(probe, os.W_OK):
        raise ModelError(f"{option} folder must be writable, got {probe!r}")


def check_plot_path(path) -> None:
    """ModelError unless ``path`` is None or a ``.png`` file in an existing folder."""
    check_out_path("--plot", path, (".png",))


def save_figure(fig, path: str, dpi: int = 120) -> None:
    """Write a matplotlib figure (non-interactive backend) and close it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)


def jsonable(obj):
    """Convert numpy scalars/arrays and non-finite floats (-> None) for JSON."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, complex):
        return {"re": jsonable(obj.real), "im": jsonable(obj.imag)}
    return obj


def emit_json(obj, stream=None) -> None:
    """Print one JSON object on stdout (non-finite numbers become null)."""
    stream = sys.stdout if stream is None else stream
    stream.write(json.dumps(jsonable(obj), allow_nan=False) + "\n")
