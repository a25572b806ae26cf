"""How a model is written as a TOML model file that :func:`groundres.load_model` reads back."""

from __future__ import annotations

from ..errors import ModelError
from ..model.paper_form import PaperForm
from ..model.units import rad_s_to_rpm
from .helicopter import Helicopter
from .keys import HELICOPTER_KEYS, MODE_KEYS, MODEL_KEYS, PHYSICAL_FUSELAGE, ROTATION_KEYS

__all__ = ["dumps_model", "save_model"]


#: TOML basic-string escapes (TOML 1.0, "Basic strings"): every other control character,
#: U+0000-U+001F and U+007F, is written as \uXXXX (raw, it is invalid TOML: a model whose
#: ``source`` was a multi-line string was written as a file that could not be read back)
_ESCAPES = {"\\": "\\\\", '"': '\\"', "\b": "\\b", "\t": "\\t", "\n": "\\n",
            "\f": "\\f", "\r": "\\r"}


def _toml_string(text: str) -> str:
    return '"' + "".join(_ESCAPES.get(c, f"\\u{ord(c):04X}" if c < " " or c == "\x7f" else c)
                         for c in text) + '"'


def _toml_value(value) -> str:
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):     # an inline table: a 'sum' law's parts
        return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()
                               if v is not None) + "}"
    if isinstance(value, int):
        return str(value)
    return repr(float(value))


def _table(name: str, items: dict) -> list[str]:
    return [f"[{name}]"] + [f"{k} = {_toml_value(v)}" for k, v in items.items()
                            if v is not None] + [""]


def _key(key: str) -> str:
    """A TOML key: bare where it may be, else quoted."""
    return key if key and all(c.isascii() and (c.isalnum() or c in "_-") for c in key) \
        else _toml_string(key)


def _nested(name: str, items: dict) -> list[str]:
    """A table with its sub-tables (a dict value) below it, as TOML reads them back."""
    lines = _table(name, {_key(k): v for k, v in items.items() if not isinstance(v, dict)})
    for k, v in items.items():
        if isinstance(v, dict):
            lines += _nested(f"{name}.{_key(k)}", v)
    return lines


def dumps_model(model) -> str:
    """TOML text of a GroundModel that :func:`~groundres.load_model` reads back to the same
    model (one built from a description: a helicopter file's or the paper's groups)."""
    desc = model.parameters
    if not isinstance(desc, (Helicopter, PaperForm)):
        raise ModelError(f"model {model.name!r} has no description to write (built from its "
                         f"parts, or changed since): only a model built from a Helicopter or "
                         f"the paper's groups is written as a model file")
    if model.speed_range is None:
        raise ModelError(f"model {model.name!r} has no speed_range; a model file needs one")
    heli = isinstance(desc, Helicopter)
    meta = {"kind": "helicopter" if heli else "nondimensional", "name": model.name,
            "source": model.source}
    lines = _table("groundres", meta)
    if not heli:
        lines += _table("model", {k: getattr(desc, k) for k in MODEL_KEYS})
        lines += _table("damper", desc.damper.to_dict())
        return "\n".join(lines + _table("speeds", {"omega": list(model.speed_range)}))
    items = {key: getattr(desc, field) for key, (field, _) in HELICOPTER_KEYS.items()}
    if desc.modes is not None:
        items = {k: v for k, v in items.items() if k not in PHYSICAL_FUSELAGE}
    if desc.fuselage_mass_y is None:
        for key in ("gear_damping_y_N_s_per_m", "hydraulic_coefficient_y_N_s2_per_m2"):
            items.pop(key, None)        # a modal fuselage's were dropped above (KeyError)
    if desc.roll is None and desc.pitch is None:
        items.pop("hub_height_m", None)
    items.pop("elements", None)
    lines += _table("helicopter", items)
    for name in ("roll", "pitch"):
        if getattr(desc, name) is not None:
            lines += _table(f"helicopter.{name}", dict(zip(ROTATION_KEYS, getattr(desc, name))))
    for mode in desc.modes or ():
        lines += _table("[helicopter.mode]", dict(zip(MODE_KEYS, mode)))
    for e in desc.elements:
        lines += _table("[element]", {"at": e.at} | ({} if e.blade is None else
                                                     {"blade": e.blade + 1}))
        lines += _table("element.law", e.law.to_dict())
    rpm = [float(rad_s_to_rpm(w)) for w in model.speed_range]
    return "\n".join(lines + _table("speeds", {"rpm": rpm}))


def save_model(model, path, *, tables: dict | None = None) -> str:
    """Write a GroundModel as a TOML model file (:func:`dumps_model`); returns the path.

    ``tables``: other top-level tables of a model file to write after the model's, as
    parsed (``{"uncertainty": {...}, "report": {...}}``): a model fitted to records keeps
    its file's ``[uncertainty]`` and ``[report]`` tables."""
    import os

    from ..model.ground import GroundModel
    from .files import file_path, final_target, replacing

    if not isinstance(model, GroundModel):
        raise ModelError(f"model must be a GroundModel (load_model, example), got "
                         f"{type(model).__name__} {model!r}"[:200])
    text_path = file_path(path, "model file")
    folder = os.path.dirname(os.path.abspath(final_target(text_path)))   # a link's target's
    if os.path.isdir(text_path) or not os.path.isdir(folder):
        raise ModelError(f"{text_path}: " + ("is a folder, not a model file" if
                                             os.path.isdir(text_path) else
                                             f"its folder {folder!r} does not exist"))
    text = dumps_model(model)
    for name, items in (tables or {}).items():
        if not isinstance(items, dict):
            raise ModelError(f"tables[{name!r}] must be a table (dict), got "
                             f"{type(items).__name__}")
        text += "\n" + "\n".join(_nested(_key(name), items))
    with replacing(text_path) as tmp, open(tmp, "w", encoding="utf-8") as fh:
        fh.write(text)
    return str(path)
