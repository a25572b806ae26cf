"""Which model a command analyses: the model options, and the model or target built from them.

``--example``/``--model`` and the nondimensional options (``--epsilon`` ...) give the
paper's :class:`~groundres.model.rotorcraft.PaperForm` (:func:`model_from_args`) or a
:class:`Target`, the general model with its paper form and SI data (:func:`target_from_args`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..validation import MAX_BLADES, check_int, check_real
from ..model.dampers import damper_from_dict
from ..errors import ModelError
from ..model.paper_form import PaperForm
from ..model.units import blade_damping_nd, lag_damper_si

__all__ = [
    "int_option",
    "example_names",
    "Target",
    "target_from_args",
    "add_model_options",
    "add_source_options",
    "model_from_args",
    "parse_float",
    "source_example",
    "parse_lag_dampers",
    "example_helicopter",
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
    from ..io.reader import load_model

    name, path = getattr(args, "example", None), getattr(args, "model", None)
    if name is not None and path is not None:
        raise ModelError(f"give --example or --model, not both (got {name!r} and {path!r})")
    if path is not None:
        return load_model(path)
    return get_example(name) if name is not None else None


_GROUPS = ("epsilon", "nu0", "n0", "nb", "pb0", "kappa", "n_blades", "blade_damping", "damper")


def _overrides(args) -> list:
    return [k for k in _GROUPS if getattr(args, k, None) is not None]


def model_from_args(args) -> PaperForm:
    """Build and validate the paper's PaperForm named by the options."""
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
    return PaperForm(**base)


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

@dataclass(frozen=True)
class Target:
    """What a command analyses: the general model, and the paper's form when it exists.

    ``ground`` is the GroundModel (SI for a dimensional model, the paper's scaled
    units otherwise); ``rotorcraft`` the paper's PaperForm (x-only fuselage,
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
    the analysis runs on that PaperForm's general model in scaled units, with SI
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
    return Target(ground=GroundModel.from_paper(model), rotorcraft=model, helicopter=None,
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
    from ..model.components import Fuselage

    fus = ground.fuselage
    damping = fus.damping.copy()
    damping[0, 0] = 2.0 * model.n0 * mass * p0
    fus = Fuselage(mass=fus.mass, damping=damping, stiffness=fus.stiffness, hub=fus.hub,
                   names=fus.names)
    return ground.with_rotor(rotor).with_fuselage(fus)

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
