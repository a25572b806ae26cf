"""How a model is written as a TOML model file that :func:`groundres.io.load_model` reads back."""

from __future__ import annotations

from .model.examples import Example
from .toml_keys import HELICOPTER_KEYS, MODE_KEYS, MODEL_KEYS, PHYSICAL_FUSELAGE, ROTATION_KEYS

__all__ = ["dumps_model", "save_model"]


def _toml_value(value) -> str:
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, int):
        return str(value)
    return repr(float(value))


def _table(name: str, items: dict) -> list[str]:
    return [f"[{name}]"] + [f"{k} = {_toml_value(v)}" for k, v in items.items()
                            if v is not None] + [""]


def dumps_model(example: Example) -> str:
    """TOML text of ``example`` that :func:`~groundres.io.load_model` reads back to the same
    model."""
    meta = {"kind": "helicopter" if example.helicopter is not None else "nondimensional",
            "name": example.name, "source": example.source}
    lines = _table("groundres", meta)
    if example.helicopter is not None:
        heli = example.helicopter
        items = {key: getattr(heli, field) for key, (field, _) in HELICOPTER_KEYS.items()}
        if heli.modes is not None:
            items = {k: v for k, v in items.items() if k not in PHYSICAL_FUSELAGE}
        if heli.fuselage_mass_y is None:
            for key in ("gear_damping_y_N_s_per_m", "hydraulic_coefficient_y_N_s2_per_m2"):
                items.pop(key)
        if heli.roll is None and heli.pitch is None:
            items.pop("hub_height_m", None)
        items.pop("elements", None)
        lines += _table("helicopter", items)
        for name in ("roll", "pitch"):
            if getattr(heli, name) is not None:
                lines += _table(f"helicopter.{name}", dict(zip(ROTATION_KEYS, getattr(heli, name))))
        for mode in heli.modes or ():
            lines += _table("[helicopter.mode]", dict(zip(MODE_KEYS, mode)))
        for e in heli.elements:
            lines += _table("[element]", {"at": e.at} | (
                {} if e.blade is None else {"blade": e.blade + 1}))
            lines += _table("element.law", e.law.to_dict())
        rpm = example.rpm_range
        if rpm is None:
            from .model.units import rad_s_to_rpm
            rpm = tuple(float(rad_s_to_rpm(heli.omega_rad_s(w))) for w in example.omega_range)
        return "\n".join(lines + _table("speeds", {"rpm": list(rpm)}))
    model = example.model
    lines += _table("model", {k: getattr(model, k) for k in MODEL_KEYS})
    lines += _table("damper", model.damper.to_dict())
    return "\n".join(lines + _table("speeds", {"omega": list(example.omega_range)}))


def save_model(example: Example, path) -> str:
    """Write ``example`` as a TOML model file; returns the path."""
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(dumps_model(example))
    return str(path)
