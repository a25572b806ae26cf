"""Where a time integration starts: named coordinates, a state, or a limit cycle's shape.

The individual-blade state ``(q, zeta, q', zeta')`` at t = 0 (model units, lag angles in
rad) of what a user gives: ``"NAME=VALUE,..."`` or a dict (fuselage coordinates in model
units, ``lag1..lagN`` in degrees, ``NAME_dot`` rates; ``x0`` the first fuselage coordinate,
the paper's syntax), a state array, or ``"lco:upper"``/``"lco:lower[:scale]"``: a limit
cycle's state at t = 0 (harmonic balance's, periodic or on a torus), or its mode
``Re(mode e^{i a t})`` (the multiblade coordinates turned into blade angles by the inverse
Coleman transform, :class:`~groundres.timedomain.forms.Form`).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel, as_model
from ..model.units import rad_s_to_rpm
from ..validation import check_real, split_items
from .forms import Form

__all__ = ["initial_state", "cycle_state", "default_init"]


def initial_state(model, speed: float, init, *, name: str = "init") -> tuple[np.ndarray, dict]:
    """The individual-blade state at t = 0 of ``init`` and its dict form (:class:`Simulation`).

    ``init``: ``"NAME=VALUE,..."`` or a dict (fuselage coordinates in model units,
    ``lag1..lagN`` in degrees, ``NAME_dot`` rates; ``x0`` names the first fuselage
    coordinate, the paper's syntax), a state array ``(q, zeta, q', zeta')``, or
    ``"lco:upper"``, ``"lco:lower"``, ``"lco:lower:1.1"``: the largest (smallest) limit
    cycle of :func:`~groundres.nonlinear.limit_cycles.limit_cycles` at ``speed``, its state
    at t = 0 (:func:`cycle_state`), scaled. ``name``: the parameter an unknown coordinate's
    ModelError names (basin_threshold's ``direction`` is a dict of this form).
    """
    g = as_model(model)
    m, n = g.n_body, g.n_blades
    if isinstance(init, str) and init.strip().startswith("lco:"):
        y = _lco_state(g, speed, init.strip())
    elif isinstance(init, (str, dict)):
        y = _named_state(g, _items(init), name)
    else:
        try:
            y = np.asarray(init, dtype=float).ravel()
        except (TypeError, ValueError):
            raise ModelError(f"init must be NAME=VALUE,..., a dict, lco:upper|lower[:scale] or "
                             f"a state of numbers, got {init!r}"[:300]) from None
        if y.size != 2 * (m + n) or not np.all(np.isfinite(y)):
            raise ModelError(f"init state must have {2 * (m + n)} finite entries (q, zeta, "
                             f"q', zeta'), got {y.size}")
    return y, _state_dict(g, y)


def _items(init) -> dict:
    if isinstance(init, dict):
        return dict(init)
    if not init.strip(" ,"):
        raise ModelError(f"init must name at least one NAME=VALUE (or lco:upper|lower"
                         f"[:scale]), got {init!r}; leave it out for the default start")
    items = {}
    for part in split_items("init", init):
        key, sep, value = part.partition("=")
        key = key.strip()
        if not sep:
            raise ModelError(f"init: expected NAME=VALUE or lco:upper|lower[:scale], got "
                             f"{part!r}")
        if key in items:
            raise ModelError(f"init {key}: given twice in {init!r}")
        try:
            items[key] = float(value)
        except ValueError:
            raise ModelError(f"init {key}: not a number: {value.strip()!r}") from None
    return items


def _names(g) -> list:
    return list(g.fuselage.names) + [f"lag{k + 1}" for k in range(g.n_blades)]


def _named_state(g, items: dict, name: str = "init") -> np.ndarray:
    m, n = g.n_body, g.n_blades
    names = _names(g)
    y = np.zeros(2 * (m + n))
    for key, value in items.items():
        rate = key.endswith("_dot")
        base = key[:-4] if rate else key
        if base == "x0" and "x0" not in names:
            base = names[0]
        if base not in names:
            raise ModelError(f"{name}: unknown coordinate {key!r}; allowed: {', '.join(names)} "
                             f"(and NAME_dot for a rate)")
        v = check_real(f"init {key}", value, -1e6, 1e6)
        j = names.index(base)
        y[j + (m + n if rate else 0)] = math.radians(v) if j >= m else v
    return y


def _state_dict(g, y) -> dict:
    m, n = g.n_body, g.n_blades
    out = {}
    for j, name in enumerate(_names(g)):
        for key, v in ((name, y[j]), (f"{name}_dot", y[m + n + j])):
            if v != 0.0:
                out[key] = math.degrees(v) if j >= m else float(v)
    return out


def _lco_state(g, speed, spec: str) -> np.ndarray:
    from ..nonlinear.limit_cycles import limit_cycles

    parts = spec.split(":")
    if len(parts) not in (2, 3) or parts[1] not in ("upper", "lower"):
        raise ModelError(f"init must be NAME=VALUE,... or lco:upper|lower[:scale], got {spec!r}")
    scale = 1.0
    if len(parts) == 3:
        try:
            scale = float(parts[2])
        except ValueError:
            raise ModelError(f"init scale must be a number > 0, got {parts[2]!r}") from None
        check_real("init scale", scale, 0.0, 1e3, low_open=True)
    found = [c for c in limit_cycles(g, speed).cycles
             if c.mode is not None or c.state is not None]
    if not found:               # the speed as typed too: an SI model's may be given in rpm
        at = f"{speed:.6g} {g.speed_unit}" + (f" ({float(rad_s_to_rpm(speed)):.6g} rpm)"
                                              if g.units == "SI" else "")
        raise ModelError(f"init {spec!r}: no limit cycle at speed {at}; start from "
                         f"NAME=VALUE instead")
    size = [max(c.amplitudes.values()) for c in found]
    return cycle_state(g, found[int(np.argmax(size) if parts[1] == "upper" else
                                    np.argmin(size))], scale)


def cycle_state(model, cycle, scale: float = 1.0) -> np.ndarray:
    """The individual-blade state at t = 0 of a limit cycle, scaled: its own state where the
    method gives one (harmonic balance), else its mode ``Re(mode e^{i a t})`` (the cycle's
    speed: the blades' azimuth rate)."""
    g = as_model(model)
    state = getattr(cycle, "state", None)
    if state is not None:
        return scale * np.asarray(state, dtype=float)
    if cycle.mode is None:
        raise ModelError(f"the {'quasi-periodic ' if cycle.quasi_periodic else ''}limit cycle "
                         f"at speed {cycle.speed:g} has no periodic mode to start from; give "
                         f"the start's shape (a direction, or NAME=VALUE)")
    mode = scale * np.asarray(cycle.mode, dtype=complex)
    mb = np.concatenate([mode.real, (1j * cycle.frequency * mode).real])
    basis = np.eye(g.n_body + g.n_blades)
    return Form("multiblade", g, np.zeros(0), basis=basis).blades(mb, [0.0],
                                                                  [cycle.speed])[0]


def default_init(g: GroundModel, size: float) -> str:
    """``size`` (model units; 0.1 in scaled units) in x and y, or the first coordinate."""
    scale = 0.1 if g.units == "scaled" else size
    return ",".join(f"{c}={scale}" for c in g.fuselage.names if c in ("x", "y")) or \
        f"{g.fuselage.names[0]}={scale}"
