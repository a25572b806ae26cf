"""Every limit cycle of a model against rotor speed, whatever method found them.

:func:`limit_cycles_plot` draws one quantity of every cycle of a
:class:`~groundres.nonlinear.limit_cycles.LimitCycles` (a fuselage coordinate's
amplitude, the largest blade lag amplitude, or the frequency) against the rotor speed:
stable cycles filled and joined by solid lines, unstable ones open and dashed, the
linearly unstable bands shaded. Speeds, lengths and angles as the
:class:`~groundres.io.units.Units` given say (rpm, m and deg for an SI model by
default). :func:`limit_cycles_figure` stacks the fuselage x and y (or every
coordinate), lag and frequency panels.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["limit_cycles_plot", "limit_cycles_figure"]

_ROTATIONS = ("roll", "pitch")


def _value(cycle, quantity, units):
    if quantity == "lag":
        return math.degrees(cycle.lag_amplitude)
    if quantity == "frequency":
        return float(units.frequency(cycle.frequency))
    v = cycle.amplitudes[quantity]
    return math.degrees(v) if units.si and quantity in _ROTATIONS else v


def _label(quantity, units):
    if quantity == "lag":
        return "largest lag amplitude, deg"
    if quantity == "frequency":
        return "frequency, " + units.block()["frequency"]
    if not units.si:
        return f"{quantity} amplitude (scaled)"
    return f"{quantity} amplitude, " + ("deg" if quantity in _ROTATIONS else "m")


def _lines(result, quantity, units):
    """Polylines ``(stable, speeds, values)``: the k-th stable (or unstable) cycle by
    amplitude at each speed, broken where a speed has no k-th one."""
    out = []
    at_speed = [result.at(i).cycles for i in range(result.speeds.size)]
    for stable in (True, False):
        per_speed = [sorted((c for c in cs if c.stable == stable), key=lambda c: c.amplitude)
                     for cs in at_speed]
        for k in range(max((len(p) for p in per_speed), default=0)):
            ys = [_value(p[k], quantity, units) if k < len(p) else np.nan for p in per_speed]
            out.append((stable, np.asarray(units.speed(result.speeds), float),
                        np.array(ys, float)))
    return out


def limit_cycles_plot(result, quantity: str = "x", ax=None, *, units=None, bands=()):
    """One quantity of every cycle against rotor speed.

    Parameters
    ----------
    result : LimitCycles
    quantity : str
        A fuselage coordinate name, ``"lag"`` or ``"frequency"``.
    ax : matplotlib Axes, optional
    units : Units, optional
        How speeds and amplitudes are shown (default: the model's own units).
    bands : sequence
        Linearly unstable bands ``(low, high)`` in the model's speed unit, shaded.

    Returns
    -------
    Axes
    """
    import matplotlib.pyplot as plt

    from ..errors import ModelError
    from ..io.units import Units
    from ..nonlinear.limit_cycles import LimitCycles

    # what the plot can draw, by name (another result raised AttributeError, a quantity
    # the model has not, "y" of tongue1984, a KeyError from the cycle's amplitudes)
    if not isinstance(result, LimitCycles):
        raise ModelError(f"result must be a LimitCycles (the result of limit_cycles), got "
                         f"{type(result).__name__}")
    allowed = tuple(result.model.fuselage.names) + ("lag", "frequency")
    if quantity not in allowed:
        raise ModelError(f"quantity must be one of {', '.join(allowed)}, got "
                         f"{quantity!r}"[:200])
    units = Units(result.model) if units is None else units
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 3.2))
    for lo, hi in bands:
        ax.axvspan(float(units.speed(lo)), float(units.speed(hi)), color="C3", alpha=0.12,
                   lw=0)
    for stable, xs, ys in _lines(result, quantity, units):
        style = dict(color="C0" if stable else "C1", lw=1.4 if stable else 1.0,
                     ls="-" if stable else "--")
        ax.plot(xs, ys, **style)
        ax.plot(xs, ys, ls="none", marker="o", ms=3.5, color=style["color"],
                mfc=style["color"] if stable else "white")
    shown = units.speed(result.speeds)
    if np.size(shown) > 1:
        ax.set_xlim(float(np.min(shown)), float(np.max(shown)))
    if quantity != "frequency":
        ax.set_ylim(bottom=0.0)
    ax.set_ylabel(_label(quantity, units))
    ax.grid(True, lw=0.3, alpha=0.5)
    return ax


def limit_cycles_figure(result, units=None, bands=()):
    """The fuselage x and y (or every coordinate), lag and frequency panels, one figure."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from ..io.units import Units

    units = Units(result.model) if units is None else units
    names = list(result.model.fuselage.names)
    coords = [c for c in ("x", "y") if c in names] or names
    lag_known = any(math.isfinite(c.lag_amplitude) for c in result.cycles)
    quantities = coords + (["lag"] if lag_known else []) + ["frequency"]
    fig, axes = plt.subplots(len(quantities), 1, figsize=(6.8, 2.3 * len(quantities)),
                             sharex=True)
    for ax, q in zip(np.atleast_1d(axes), quantities):
        limit_cycles_plot(result, q, ax, units=units, bands=bands)
    np.atleast_1d(axes)[-1].set_xlabel(f"rotor speed, {units.speed_unit}")
    handles = [Line2D([], [], color="C0", marker="o", label="stable cycle"),
               Line2D([], [], color="C1", ls="--", marker="o", mfc="white",
                      label="unstable cycle")]
    if len(bands):                      # the shading's key only where there is shading
        handles.append(Patch(color="C3", alpha=0.12, label="rest linearly unstable"))
    fig.suptitle(f"limit cycles of {result.model.name} ({result.method})", fontsize="small",
                 y=0.995)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.legend(handles=handles, loc="upper center", ncol=len(handles), fontsize="small",
               frameon=False, bbox_to_anchor=(0.5, 0.975))
    return fig
