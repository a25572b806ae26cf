"""How the report states a rotor speed: in rpm for a model in SI units, as omega~ otherwise."""

from __future__ import annotations

from ..model.units import rad_s_to_rpm

__all__ = ["is_si", "shown_speed", "speed_unit"]


def is_si(ctx) -> bool:
    """Whether the report's model is dimensional (SI units)."""
    return ctx.ground.units == "SI"


def shown_speed(ctx, w) -> float:
    """The rotor speed ``w`` (the ground model's unit) as the page shows it."""
    return float(rad_s_to_rpm(w)) if is_si(ctx) else float(w)


def speed_unit(ctx) -> str:
    """The unit of :func:`shown_speed`: ``"rpm"`` or ``"omega~"``."""
    return "rpm" if is_si(ctx) else "omega~"
