"""Limit cycles of a general model (equivalent linearisation) against rotor speed.

:func:`general_lco_plot` draws one amplitude of every cycle of an
:class:`~groundres.nonlinear.equivalent.EquivalentResponse` (a fuselage
coordinate, or the largest blade lag angle) against the rotor speed: stable
cycles filled and joined by solid lines, unstable ones open and dashed, the
linearly unstable bands shaded. SI models are drawn in rpm, metres and degrees.
:func:`general_lco_figure` stacks the fuselage x, y (or every fuselage
coordinate) and lag panels.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.units import rad_s_to_rpm

__all__ = ["general_lco_plot", "general_lco_figure"]

_ROTATIONS = ("roll", "pitch")


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6.4, 3.2))
    return ax


def _value(cycle, quantity, si):
    if quantity == "lag":
        v = cycle.lag_amplitude
        return math.degrees(v) if si else v
    v = cycle.body_amplitudes[quantity]
    return math.degrees(v) if si and quantity in _ROTATIONS else v


def _label(quantity, si):
    if quantity == "lag":
        return "largest lag amplitude, deg" if si else "largest lag amplitude, rad"
    if not si:
        return f"{quantity} amplitude"
    return f"{quantity} amplitude, " + ("deg" if quantity in _ROTATIONS else "m")


def _lines(response, quantity, si):
    """Polylines ``(stable, speeds, values)``: the k-th stable (or unstable) cycle in
    ascending scale at each speed, broken where a speed has no k-th one."""
    out = []
    for stable in (True, False):
        per_speed = [[c for c in cs if c.stable == stable] for cs in response.at_speed]
        depth = max((len(p) for p in per_speed), default=0)
        for k in range(depth):
            xs, ys = [], []
            for w, p in zip(response.speeds, per_speed):
                if k < len(p):
                    xs.append(w)
                    ys.append(_value(p[k], quantity, si))
                else:
                    xs.append(np.nan)
                    ys.append(np.nan)
            out.append((stable, np.array(xs, float), np.array(ys, float)))
    return out


def general_lco_plot(response, quantity: str = "x", ax=None, *, bands=()):
    """One amplitude of every cycle against rotor speed.

    Parameters
    ----------
    response : EquivalentResponse
        Cycles at each speed (:func:`groundres.nonlinear.equivalent.equivalent_response`).
    quantity : str
        A fuselage coordinate name, or ``"lag"`` (the largest blade lag amplitude).
    ax : matplotlib Axes, optional
    bands : sequence
        Linearly unstable bands (objects with ``low`` and ``high``, the model's speed
        unit), shaded.

    Returns
    -------
    Axes
    """
    ax = _axes(ax)
    si = response.model.units == "SI"
    conv = (lambda w: np.asarray(rad_s_to_rpm(w), float)) if si else \
        (lambda w: np.asarray(w, float))
    for b in bands:
        ax.axvspan(float(conv(b.low)), float(conv(b.high)), color="C3", alpha=0.12, lw=0)
    for stable, xs, ys in _lines(response, quantity, si):
        style = dict(color="C0" if stable else "C1", lw=1.4 if stable else 1.0,
                     ls="-" if stable else "--")
        ax.plot(conv(xs), ys, **style)
        ax.plot(conv(xs), ys, ls="none", marker="o", ms=4.5, color=style["color"],
                mfc=style["color"] if stable else "white")
    lo, hi = float(conv(response.speeds[0])), float(conv(response.speeds[-1]))
    ax.set_xlim(lo, hi)
    ax.set_ylim(bottom=0.0)
    ax.set_ylabel(_label(quantity, si))
    ax.grid(True, lw=0.3, alpha=0.5)
    return ax


def general_lco_figure(response, bands=()):
    """The fuselage x and y (or every fuselage coordinate) and the lag panels, one figure."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    names = list(response.model.fuselage.names)
    coords = [c for c in ("x", "y") if c in names] or names
    quantities = coords + ["lag"]
    fig, axes = plt.subplots(len(quantities), 1, figsize=(6.8, 2.3 * len(quantities)),
                             sharex=True)
    for ax, q in zip(np.atleast_1d(axes), quantities):
        general_lco_plot(response, q, ax, bands=bands)
    last = np.atleast_1d(axes)[-1]
    last.set_xlabel("rotor speed, rpm" if response.model.units == "SI" else
                    r"rotor speed $\tilde\omega$")
    handles = [Line2D([], [], color="C0", marker="o", label="stable cycle"),
               Line2D([], [], color="C1", ls="--", marker="o", mfc="white",
                      label="unstable cycle"),
               Patch(color="C3", alpha=0.12, label="rest linearly unstable")]
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.legend(handles=handles, loc="upper center", ncol=3, fontsize="small", frameon=False)
    return fig
