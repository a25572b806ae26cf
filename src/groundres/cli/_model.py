"""Which model a command analyses: the model options, and the one GroundModel built from them.

``--example NAME`` or ``--model FILE.toml`` give a model; the paper's nondimensional
options (``--epsilon`` ...) build one in the paper's scaled units or change an
example's paper form: damping options (``--n0``, ``--nb``, ``--blade-damping``) on a
helicopter of the paper's form change its SI dampers (the SI output stays), any other
group gives the paper's scaled model. ``--lag-dampers`` sets an SI model's dampers.
"""

from __future__ import annotations

import math

from ..errors import ModelError
from ..model.dampers import damper_from_dict
from ..model.ground import GroundModel
from ..model.paper_form import PaperForm
from ..model.units import lag_damper_si
from ..validation import MAX_BLADES, check_int, check_real, split_items

__all__ = ["add_model_options", "add_source_options", "model_from_args", "source_model",
           "example_names", "parse_float", "int_option"]

#: the paper's groups an option can set, as PaperForm fields
_GROUPS = ("epsilon", "nu0", "n0", "nb", "pb0", "kappa", "n_blades", "blade_damping", "damper")
#: the groups that change only dampers: an SI model of the paper's form keeps its units
_DAMPING = ("n0", "nb", "blade_damping")


def example_names() -> str:
    """The built-in examples, comma-separated (for help texts)."""
    from ..io.reader import EXAMPLES

    return ", ".join(sorted(EXAMPLES))


def add_model_options(parser, *, nb_required: bool = True) -> None:
    """The model: ``--example``/``--model``, or the paper's groups ``--epsilon --nu0 --n0 --nb``."""
    g = parser.add_argument_group("model (a built-in example, a model file, or the paper's "
                                  "nondimensional groups)")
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
                        "dimensional --example or --model")
    g.add_argument("--kappa", metavar="K", help="gamma S / M > 0, the blade-angle scale "
                                                "(needed for blade angles in degrees)")
    g.add_argument("--damper", metavar="LAW[:k=v,...]",
                   help="gear damper law: quadratic:g=1 (the paper's), linear:c=1, "
                        "coulomb:f=1, powerlaw:c=1,p=1.5, reliefvalve:c1=1,v_relief=1,c2=0.1")
    parser.set_defaults(_nb_required=nb_required)


def add_source_options(parser) -> None:
    """``--example NAME`` or ``--model FILE.toml`` (one of them required)."""
    g = parser.add_mutually_exclusive_group(required=True)
    g.add_argument("--example", metavar="NAME",
                   help=f"built-in model, one of {example_names()}")
    g.add_argument("--model", metavar="FILE", help="TOML model file (keys: docs/index.md)")


def parse_float(name: str, text: str) -> float:
    """A float from the command line, or ModelError naming the option (Python's ``1_0``,
    an underscore between digits, is not a number here: it read as 10)."""
    try:
        value = float(_no_underscore(text))
    except (TypeError, ValueError):
        raise ModelError(f"{name} must be a real number, got {text!r}") from None
    if not math.isfinite(value):
        raise ModelError(f"{name} must be a finite number, got {text!r}")
    return value


def _no_underscore(text):
    """``text``, or ValueError for an underscore (``float('1_0')`` and ``int('1_0')`` are 10)."""
    if isinstance(text, str) and "_" in text:
        raise ValueError(text)
    return text


def int_option(name: str, text, low: int, high: int | None = None):
    """An integer option ``--name`` (None when not given), ModelError outside the range."""
    if text is None:
        return None
    try:
        value = int(_no_underscore(text))
    except (TypeError, ValueError):
        allowed = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise ModelError(f"--{name} must be an integer {allowed}, got {text!r}") from None
    return check_int(f"--{name}", value, low, high)


def source_model(args) -> GroundModel | None:
    """The model of ``--example`` or ``--model``, or None."""
    from ..io.reader import example, load_model

    name, path = getattr(args, "example", None), getattr(args, "model", None)
    if name is not None and path is not None:
        raise ModelError(f"give --example or --model, not both (got {name!r} and {path!r})")
    if path is not None:
        return load_model(path)
    return example(name) if name is not None else None


def _parse_damper(text: str):
    law, _, rest = text.partition(":")
    data = {"law": law.strip().lower()}
    for item in (split_items("--damper parameters", rest) if rest.strip() else ()):
        key, sep, value = item.partition("=")
        if not sep:
            raise ModelError(f"--damper parameter must be key=value, got {item!r}")
        if key.strip() in data:
            raise ModelError(f"--damper {key.strip()}: given twice in {text!r}")
        data[key.strip()] = parse_float(f"--damper {key.strip()}", value)
    try:
        return damper_from_dict(data)
    except ModelError as exc:   # "p must be in (0, 10], got -1" named no option
        raise ModelError(f"--damper {text!r}: {exc}") from None


def _given(args) -> dict:
    """The paper's groups given on the command line, parsed."""
    out = {}
    for key in ("epsilon", "nu0", "n0", "nb", "pb0", "kappa"):
        text = getattr(args, key, None)
        if text is not None:
            out[key] = parse_float(f"--{key}", text)
    if getattr(args, "n_blades", None) is not None:
        out["n_blades"] = int_option("n-blades", args.n_blades, 2, MAX_BLADES)
    if getattr(args, "blade_damping", None) is not None:
        parts = split_items("--blade-damping", args.blade_damping)
        out["blade_damping"] = tuple(parse_float(f"--blade-damping[{k + 1}]", p)
                                     for k, p in enumerate(parts))
    if getattr(args, "damper", None) is not None:
        out["damper"] = _parse_damper(args.damper)
    return out


def model_from_args(args) -> GroundModel:
    """The GroundModel named by the options (module docstring)."""
    base = source_model(args)
    given = _given(args)
    try:
        return _built(args, base, given)
    except ModelError as exc:
        raise _named(exc, given) from None


def _named(exc: ModelError, given: dict) -> ModelError:
    """``exc`` with the paper's group it names as the option typed: the model's check says
    "epsilon must be in (0, 1), got 1" (or "blade_damping of blade 2 ..."), the command line
    "--epsilon must be ..."."""
    text = str(exc)
    for key in sorted(given, key=len, reverse=True):
        if text.startswith(key + " "):
            return ModelError("--" + key.replace("_", "-") + text[len(key):])
    return exc


def _built(args, base, given) -> GroundModel:
    if getattr(args, "lag_dampers", None) is not None:
        if given:
            raise ModelError(f"--lag-dampers (SI) cannot be combined with the nondimensional "
                             f"--{sorted(given)[0].replace('_', '-')}; give the dampers in "
                             f"one form")
        return _with_lag_dampers(base, args.lag_dampers)
    if base is not None and not given:
        return base
    if base is None:
        return _paper_model(args, given)
    paper = base.paper
    if paper is None:
        raise ModelError(f"--{sorted(given)[0].replace('_', '-')} sets one of the paper's "
                         f"nondimensional groups, and {base.name!r} has no paper form (its "
                         f"fuselage moves in more than x, or it has other nonlinear "
                         f"elements); change its model file instead (or --lag-dampers)")
    _check_blade_count(given, paper.n_blades)
    other = sorted(set(given) - set(_DAMPING))
    if base.units == "SI" and other:
        # the SI model would silently become the paper's scaled one, its groups kept
        # where they follow from the changed one (a 3-bladed hammond1974_x kept the
        # 4-blade epsilon = n S^2 / (2 I M)), and --rpm then refused "a scaled model"
        raise ModelError(f"--{other[0].replace('_', '-')} changes the paper's form of "
                         f"{base.name!r}, a model in SI units, which would become the "
                         f"paper's scaled model; on an SI model only the "
                         f"dampings change from the command line (--nb, --n0, "
                         f"--blade-damping, --lag-dampers): change its model file for the "
                         f"rest")
    changed = paper.with_(**given)
    if base.units == "SI" and base.parameters is not None:
        return _si_damping(base, changed)
    lo_hi = None if base.speed_range is None else tuple(base.to_omega(base.speed_range))
    return GroundModel.from_paper(changed, name=base.name, source=base.source,
                                  speed_range=lo_hi)


def _check_blade_count(given, n_model) -> None:
    """``--blade-damping`` has one value per blade: of ``--n-blades`` where given, else of
    the model (``n_model``; None: any count)."""
    if "blade_damping" not in given:
        return
    n = given.get("n_blades", n_model)
    if n is not None and len(given["blade_damping"]) != n:
        where = "--n-blades" if "n_blades" in given else "the model"
        raise ModelError(f"--blade-damping must have {n} values (one per blade, {where}), "
                         f"got {len(given['blade_damping'])}")


def _paper_model(args, given) -> GroundModel:
    if not getattr(args, "_nb_required", True):
        given.setdefault("nb", 0.0)
    missing = [k for k in ("epsilon", "nu0", "n0", "nb") if k not in given]
    if missing:
        raise ModelError(f"--{missing[0]} is required (or give --example NAME or --model FILE)")
    _check_blade_count(given, None)
    if "blade_damping" in given and "n_blades" not in given:
        given["n_blades"] = len(given["blade_damping"])
    return GroundModel.from_paper(PaperForm(**given), name="paper model",
                                  source="command-line groups")


def _si_damping(base, paper) -> GroundModel:
    """The SI helicopter with the paper form's dampings (``C0 = 2 n0~ M p0``, ``C_b =
    2 nb~ I p0``): only the dampers change, the SI units stay."""
    heli = base.parameters
    p0, inertia = heli.p0, heli.lag_inertia
    per_blade = None if paper.blade_damping is None else tuple(
        lag_damper_si(nb, inertia, p0) for nb in paper.blade_damping)
    changes = {"gear_damping": 2.0 * paper.n0 * heli.total_mass * p0,
               "lag_dampers": per_blade}
    if per_blade is None:                # one value for every blade
        changes["lag_damper"] = lag_damper_si(paper.nb, inertia, p0)
    return base.with_parameters(**changes)


def _with_lag_dampers(base, text) -> GroundModel:
    """The SI model with each blade's lag damper from ``--lag-dampers`` (N m s/rad)."""
    if base is None or base.units != "SI":
        raise ModelError("--lag-dampers needs a dimensional model (--example or --model of "
                         "a helicopter in SI units); for a nondimensional one use "
                         "--blade-damping")
    parts = split_items("--lag-dampers", text)
    if len(parts) != base.n_blades:
        raise ModelError(f"--lag-dampers must have {base.n_blades} values (one per blade, "
                         f"N m s/rad), got {len(parts)} in {text!r}")
    values = tuple(check_real(f"--lag-dampers[{k + 1}] (N m s/rad)",
                              parse_float(f"--lag-dampers[{k + 1}]", p), 0.0)
                   for k, p in enumerate(parts))
    if base.parameters is not None and hasattr(base.parameters, "lag_dampers"):
        return base.with_parameters(lag_dampers=values)
    rotor = base.rotor
    for k, c in enumerate(values):
        rotor = rotor.with_blade(k, lag_damper=c)
    return base.with_rotor(rotor)
