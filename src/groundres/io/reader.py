"""Reading TOML model files: a dimensional helicopter or a nondimensional model, as a GroundModel.

A file has a ``[groundres]`` table naming its ``kind`` and either a
``[helicopter]`` table (SI units, the unit in every key name) or a ``[model]``
table (the paper's nondimensional groups) with its ``[damper]`` table, and a
``[speeds]`` table. Every key is checked: an unknown key, a missing
key, a wrong type or a value out of range raises
:class:`~groundres.errors.ModelError` naming the file, the key and the reason.

Dimensional file (``kind = "helicopter"``)::

    [groundres]
    kind = "helicopter"
    name = "hammond1974"                     # optional
    source = "Hammond, J. AHS 19 (1974)"     # optional

    [helicopter]
    n_blades = 4
    blade_mass_kg = 94.9
    first_moment_kg_m = 289.1
    lag_inertia_kg_m2 = 1084.7
    hinge_offset_m = 0.3048
    fuselage_mass_kg = 8026.6
    gear_stiffness_N_per_m = 1240481.8
    gear_damping_N_s_per_m = 51078.7
    hydraulic_coefficient_N_s2_per_m2 = 1.0e5   # force c_h xdot |xdot|
    lag_damper_N_m_s_per_rad = 4067.5
    lag_dampers_N_m_s_per_rad = [...]           # optional, one per blade
    lag_spring_N_m_per_rad = 0.0                # optional
    lag_damper_quadratic_N_m_s2_per_rad2 = 0.0  # optional, c2 zeta'|zeta'| on every blade
    lag_dampers_quadratic_N_m_s2_per_rad2 = [...]   # optional, one per blade
    fuselage_mass_y_kg = 3283.6                 # optional: the fuselage moves in y too
    gear_stiffness_y_N_per_m = 1240481.8        # required with fuselage_mass_y_kg
    gear_damping_y_N_s_per_m = 25539.3          # optional (0), only with fuselage_mass_y_kg
    hydraulic_coefficient_y_N_s2_per_m2 = 0.0   # optional (0), only with fuselage_mass_y_kg
    hub_height_m = 1.8                          # optional, only with roll or pitch

    [helicopter.roll]                           # optional, about x (moves the hub by -h phi in y)
    inertia_kg_m2 = 9000.0                      # > 0; all three keys required
    stiffness_N_m_per_rad = 3.0e6               # >= 0
    damping_N_m_s_per_rad = 2.0e4               # >= 0

    [helicopter.pitch]                          # optional, about y (moves the hub by +h theta in x)
    inertia_kg_m2 = 20000.0
    stiffness_N_m_per_rad = 6.0e6
    damping_N_m_s_per_rad = 3.0e4

    [[helicopter.mode]]                         # or: the fuselage as modes (one table each,
    mass_kg = 8026.6                            # all five keys); replaces fuselage_mass_kg,
    stiffness_N_per_m = 1240481.8               # the gear keys, the y keys, hub_height_m,
    damping_N_s_per_m = 51078.7                 # roll and pitch
    hub_x = 1.0                                 # hub motion in x per unit modal coordinate
    hub_y = 0.0                                 # hub motion in y per unit modal coordinate

    [[element]]                                 # optional, any number: a nonlinear
    at = "lag"                                  # law on "x", "y", "roll", "pitch", a
    blade = 2                                   # mode name, "hub x", "hub y" or "lag"
    law = {law = "relief_valve", c1 = 4000.0, v_relief = 0.05, c2 = 400.0}   # (1-based blade;
                                                # none = every blade)

    [speeds]
    rpm = [50.0, 400.0]

A key that would have no effect (a y gear key without ``fuselage_mass_y_kg``, a
hub height without roll or pitch) is refused rather than dropped; the y gear
stiffness has no default from x. The keys are tabulated in docs/index.md (a
test checks that every key accepted here is there).

Nondimensional file (``kind = "nondimensional"``): ``[model]`` with
``epsilon, nu0, n0, nb`` and optional ``pb0, n_blades, kappa, blade_damping``;
``[damper]`` (required) with ``law`` and its parameters (see :mod:`groundres.model.dampers`);
``[speeds]`` with ``omega = [lo, hi]`` (nondimensional).

The key tables are in :mod:`groundres.io.keys`, the writer in :mod:`groundres.io.writer`.
"""

from __future__ import annotations

import math
import os
import re
from importlib import resources

from ..errors import ModelError
from ..model.dampers import damper_from_dict
from ..model.elements import element_from_dict
from ..model.ground import GroundModel
from ..model.paper_form import PaperForm
from ..model.units import rpm_to_rad_s
from ..validation import MAX_RPM, MAX_SPEED
from .files import read_toml
from .helicopter import Helicopter
from .keys import (HELICOPTER_KEYS, LIST_FIELDS, MODE_KEYS, MODEL_KEYS, PHYSICAL_FUSELAGE,
                   ROTATION_KEYS, TABLES)

__all__ = ["load_model", "shipped_model_path", "example", "EXAMPLES"]


class _File:
    """Error messages that carry the file name (``FILE: [table] key: reason``)."""

    def __init__(self, path):
        self.path = str(path)

    def error(self, where: str, reason: str) -> ModelError:
        return ModelError(f"{self.path}: {where}: {reason}")

    def table(self, data: dict, name: str, required: bool = True) -> dict:
        if name not in data:
            if required:
                raise self.error(f"[{name}]", "table is missing")
            return {}
        if not isinstance(data[name], dict):
            raise self.error(f"[{name}]", f"must be a table, got {data[name]!r}")
        return data[name]

    def keys(self, table: dict, name: str, allowed, required) -> None:
        unknown = sorted(set(table) - set(allowed))
        if unknown:
            raise self.error(f"[{name}] {unknown[0]}",
                             f"unknown key; allowed keys: {', '.join(sorted(allowed))}")
        missing = [k for k in required if k not in table]
        if missing:
            raise self.error(f"[{name}] {missing[0]}", "required key is missing")


def _number(f: _File, where: str, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise f.error(where, f"must be a number, got {value!r}")
    return value


def _range(f: _File, where: str, value, top: float) -> tuple[float, float]:
    """A speed range ``[low, high]`` with ``0 < low < high <= top``, the highest rotor speed
    analysed in the key's unit (a file's range above it was refused later as if the user
    had typed ``--rpm``)."""
    if not (isinstance(value, list) and len(value) == 2):
        raise f.error(where, f"must be a list [low, high] of two numbers, got {value!r}")
    lo, hi = (float(_number(f, where, v)) for v in value)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi <= top):
        raise f.error(where, f"must satisfy 0 < low < high <= {top:g} (the highest rotor speed "
                             f"analysed), got [{lo:g}, {hi:g}]")
    return lo, hi


def _build(f: _File, where: str, cls, kwargs, keys=None):
    """``cls(**kwargs)``; its ModelError names the file and, when ``keys`` maps the
    field the message starts with to its TOML key, that key."""
    try:
        return cls(**kwargs)
    except ModelError as exc:
        text = str(exc)
        # the longest match first: "roll inertia ..." is [helicopter.roll] inertia_kg_m2
        for field in (re.match(r"[\w\[\]]+ \w+", text), re.match(r"[A-Za-z_]+", text)):
            if keys and field and field.group() in keys:
                key = keys[field.group()]
                where = key if key.startswith("[") else f"{where} {key}"
                break
        raise f.error(where, text) from None


def _sub_table(f: _File, value, where: str, keys) -> tuple:
    if not isinstance(value, dict):
        raise f.error(where, f"must be a table, got {value!r}")
    f.keys(value, where[1:-1], keys, keys)
    return tuple(float(_number(f, f"{where} {k}", value[k])) for k in keys)


def _modes(f: _File, value) -> tuple:
    if not isinstance(value, list) or not value:
        raise f.error("[[helicopter.mode]]", f"must be one or more tables, got {value!r}")
    return tuple(_sub_table(f, mode, f"[helicopter.mode {k + 1}]", MODE_KEYS)
                 for k, mode in enumerate(value))


def _elements(f: _File, value) -> tuple:
    """The ``[[element]]`` tables: ``at``, optional ``blade`` (1-based), ``law`` table."""
    if isinstance(value, dict):
        value = [value]
    if not isinstance(value, list):
        raise f.error("[[element]]", f"must be an array of tables, got {value!r}")
    out = []
    for k, item in enumerate(value):
        where = f"[[element]] {k + 1}"
        if not isinstance(item, dict):
            raise f.error(where, f"must be a table, got {item!r}")
        item = dict(item)
        if "blade" in item:
            b = item["blade"]
            if isinstance(b, bool) or not isinstance(b, int) or b < 1:
                raise f.error(f"{where} blade", f"must be a blade number >= 1, got {b!r}")
            item["blade"] = b - 1
        out.append(element_from_dict(item, where=f"{f.path}: {where}"))
    return tuple(out)


def _element_where(heli, exc: ModelError) -> tuple[str, str]:
    """Where an error of the assembled model belongs: an element made by an
    ``[[element]]`` table is named by its table (the [helicopter] keys' elements come
    first, :meth:`Helicopter.nonlinear_elements`)."""
    keyed = len(heli.nonlinear_elements()) - len(heli.elements)
    index = getattr(exc, "element", None)
    if index is not None and index >= keyed:
        return f"[[element]] {index - keyed + 1}", exc.reason
    return "[helicopter]", str(exc)


def _check_dependent_keys(f: _File, table: dict, extra: dict) -> None:
    """Refuse keys that would otherwise be dropped or defaulted silently: the y gear
    (stiffness and damping) needs the fuselage in y and vice versa, and the hub height
    acts only through roll or pitch."""
    if "fuselage_mass_y_kg" in table and "gear_stiffness_y_N_per_m" not in table:
        raise f.error("[helicopter] gear_stiffness_y_N_per_m",
                      "required key is missing: a fuselage in y (fuselage_mass_y_kg) "
                      "needs its own gear stiffness (> 0); give it even when equal to "
                      "gear_stiffness_N_per_m")
    for key in ("gear_stiffness_y_N_per_m", "gear_damping_y_N_s_per_m",
                "hydraulic_coefficient_y_N_s2_per_m2"):
        if key in table and "fuselage_mass_y_kg" not in table:
            raise f.error(f"[helicopter] {key}",
                          f"needs fuselage_mass_y_kg (the fuselage in y), got {table[key]!r} "
                          f"without it")
    rotations = [name for name in ("roll", "pitch") if name in extra]
    if rotations and "hub_height_m" not in table:
        # without it the hub height was 0: the rotation never moved the hub, a table with
        # no effect on the rotor (a key that would have none is refused, not dropped)
        raise f.error("[helicopter] hub_height_m",
                      f"required with [helicopter.{rotations[0]}] (the height of the hub "
                      f"above the roll/pitch axis, >= 0 m, is how the rotation moves the "
                      f"hub; no default)")
    if "hub_height_m" in table and "roll" not in extra and "pitch" not in extra:
        raise f.error("[helicopter] hub_height_m",
                      f"acts only through roll or pitch; give [helicopter.roll] or "
                      f"[helicopter.pitch], got {table['hub_height_m']!r} without them")


def _field_keys(n_modes: int) -> dict:
    """Helicopter field (as its error messages start) -> the file's table and key."""
    keys = {field: key for key, (field, _) in HELICOPTER_KEYS.items()}
    for name in ("roll", "pitch"):
        for key in ROTATION_KEYS:
            keys[f"{name} {key.split('_')[0]}"] = f"[helicopter.{name}] {key}"
    for j in range(n_modes):
        for key in MODE_KEYS:
            field = key if key.startswith("hub") else key.split("_")[0]
            keys[f"modes[{j}] {field}"] = f"[helicopter.mode {j + 1}] {key}"
    return keys


def _helicopter(f: _File, data: dict) -> GroundModel:
    table = dict(f.table(data, "helicopter"))
    extra = {}
    for name in ("roll", "pitch"):
        if name in table:
            extra[name] = _sub_table(f, table.pop(name), f"[helicopter.{name}]", ROTATION_KEYS)
    if "mode" in table:
        extra["modes"] = _modes(f, table.pop("mode"))
        bad = [k for k in PHYSICAL_FUSELAGE if k in table]
        if bad or "roll" in extra or "pitch" in extra:
            raise f.error(f"[helicopter] {bad[0] if bad else 'roll/pitch'}",
                          "a modal fuselage ([[helicopter.mode]]) replaces the physical "
                          "description; give one or the other")
        first = extra["modes"][0]
        table["fuselage_mass_kg"], table["gear_stiffness_N_per_m"] = first[0], first[1]
        table["gear_damping_N_s_per_m"] = first[2]
    # the sub-tables are listed with the keys so that a misspelt one is told where to look
    required = [k for k, (_, r) in HELICOPTER_KEYS.items() if r]
    if "lag_dampers_N_m_s_per_rad" in table:
        # the blades have the per-blade list: the single value is only a nominal one then,
        # not required (a file had to carry one that nothing used)
        required.remove("lag_damper_N_m_s_per_rad")
    f.keys(table, "helicopter", list(HELICOPTER_KEYS) + [
        "[helicopter.roll]", "[helicopter.pitch]", "[[helicopter.mode]]"], required)
    if "modes" not in extra:
        _check_dependent_keys(f, table, extra)
    kwargs = dict(extra)
    for key, value in table.items():
        field = HELICOPTER_KEYS[key][0]
        if field in LIST_FIELDS:
            if not isinstance(value, list):
                raise f.error(f"[helicopter] {key}", f"must be a list of numbers, got {value!r}")
            kwargs[field] = tuple(_number(f, f"[helicopter] {key} (blade {i})", v)
                                  for i, v in enumerate(value, 1))
        elif field == "n_blades":
            kwargs[field] = value
        else:
            kwargs[field] = _number(f, f"[helicopter] {key}", value)
    if "lag_damper" not in kwargs and "lag_dampers" in kwargs:
        # an empty list has no mean: Helicopter then says how many entries it needs
        dampers = kwargs["lag_dampers"]
        kwargs["lag_damper"] = sum(dampers) / len(dampers) if dampers else 0.0
    kwargs["elements"] = _elements(f, data.get("element", []))
    heli = _build(f, "[helicopter]", Helicopter, kwargs,
                  _field_keys(len(extra.get("modes", ()))))
    speeds = f.table(data, "speeds")
    f.keys(speeds, "speeds", {"rpm"}, ["rpm"])
    rpm = _range(f, "[speeds] rpm", speeds["rpm"], MAX_RPM)
    meta = data["groundres"]
    name = meta.get("name", os.path.basename(f.path))
    try:
        return heli.build(name, source=meta.get("source", f.path),
                          speed_range=tuple(float(rpm_to_rad_s(r)) for r in rpm))
    except ModelError as exc:
        raise f.error(*_element_where(heli, exc)) from None


def _nondimensional(f: _File, data: dict) -> GroundModel:
    table = f.table(data, "model")
    f.keys(table, "model", MODEL_KEYS, [k for k, r in MODEL_KEYS.items() if r])
    kwargs = {}
    for key, value in table.items():
        if key == "blade_damping":
            if not isinstance(value, list):
                raise f.error(f"[model] {key}", f"must be a list of numbers, got {value!r}")
            kwargs[key] = tuple(_number(f, f"[model] {key} (blade {i})", v)
                                for i, v in enumerate(value, 1))
        else:
            kwargs[key] = value
    if "blade_damping" in kwargs and "n_blades" not in kwargs:
        kwargs["n_blades"] = len(kwargs["blade_damping"])
    damper = f.table(data, "damper")
    try:
        kwargs["damper"] = damper_from_dict(damper)
    except (ModelError, TypeError) as exc:
        raise f.error("[damper]", str(exc)) from None
    paper = _build(f, "[model]", PaperForm, kwargs)
    speeds = f.table(data, "speeds")
    f.keys(speeds, "speeds", {"omega"}, ["omega"])
    meta = data["groundres"]
    return GroundModel.from_paper(paper, name=meta.get("name", os.path.basename(f.path)),
                                  source=meta.get("source", f.path),
                                  speed_range=_range(f, "[speeds] omega", speeds["omega"],
                                                     MAX_SPEED))


def load_model(path) -> GroundModel:
    """Read and validate a TOML model file.

    Parameters
    ----------
    path : str or os.PathLike
        The file, or the name of a shipped file (``"hammond1974"``,
        ``"tongue1984"``; see :func:`shipped_model_path`).

    Returns
    -------
    GroundModel
        The model, with the file's name, source and speed range (rad/s for a
        helicopter, whose ``[speeds] rpm`` are converted; omega~ otherwise) and the
        description it was built from as its ``parameters``.
    """
    f = _File(path)
    data = read_toml(path)
    meta = f.table(data, "groundres")
    f.keys(meta, "groundres", {"kind", "name", "source", "description"}, ["kind"])
    kind = meta["kind"]
    if not isinstance(kind, str) or kind not in TABLES:
        raise f.error("[groundres] kind", f"must be one of {sorted(TABLES)}, got {kind!r}")
    unknown = sorted(set(data) - TABLES[kind])
    if unknown:
        raise f.error(f"[{unknown[0]}]", f"unknown table for kind {kind!r}; allowed: "
                      f"{', '.join(sorted(TABLES[kind]))}")
    for key in ("name", "source", "description"):
        if key in meta and not isinstance(meta[key], str):
            raise f.error(f"[groundres] {key}", f"must be a string, got {meta[key]!r}")
    return _helicopter(f, data) if kind == "helicopter" else _nondimensional(f, data)


#: The built-in examples: the model files shipped in ``groundres/data``.
EXAMPLES = ("tongue1984", "hammond1974", "hammond1974_x", "hammond1974_hydraulic",
            "hammond1974_lagdampers", "hammond1974_failed")


def shipped_model_path(name: str) -> str:
    """Path of a model file shipped in ``groundres/data`` (``name`` without ``.toml``)."""
    if not isinstance(name, str) or name not in EXAMPLES:
        raise ModelError(f"example must be one of {', '.join(sorted(EXAMPLES))}, got "
                         f"{name!r}")
    return str(resources.files("groundres") / "data" / f"{name}.toml")


def example(name: str) -> GroundModel:
    """The built-in example ``name``, each from the literature with its source (:data:`EXAMPLES`).

    ``tongue1984``
        The nondimensional set behind Figs. 9-13 of Tongue (1984), inferred from the
        paper's statements (:mod:`groundres.paper`); omega~ 0.5-8.
    ``hammond1974``
        The four-bladed helicopter of Hammond, J. AHS 19 (1974), in SI units: the hub
        moves in x and y on his linear gear springs and dampers, with a quadratic
        hydraulic gear damper c_h = 1e5 N s^2/m^2 added in x (this package's choice,
        Hammond has none); 50-400 rpm.
    ``hammond1974_x``
        The same with the fuselage in x only (the paper's form), with the same hydraulic
        gear damper in x; 50-400 rpm.
    ``hammond1974_hydraulic``, ``hammond1974_lagdampers``, ``hammond1974_failed``
        The x-y helicopter with hydraulic gear dampers in x and y (quadratic, 2e5 and
        1e5 N s^2/m^2, on linear parts cut to 10 %); with quadratic lag dampers (and
        hammond1974's hydraulic gear damper in x); with blade 1's lag damper failed
        (and hammond1974_hydraulic's hydraulic gear dampers, on the full linear ones);
        100-350 rpm.
    """
    return load_model(shipped_model_path(name))
