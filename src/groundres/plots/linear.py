"""Plots of the linear analysis: Coleman diagram, growth rates, Figs. 4 and 7.

Every ``*_plot`` takes a result and an optional ``ax`` and returns the axes.
``PAPER_FIGURES`` builds the paper's linear figures from the built-in
``tongue1984`` model at call time.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = [
    "coleman_plot",
    "growth_plot",
    "floquet_plot",
    "stability_map_plot",
    "neutral_curve_plot",
    "coleman_figure",
    "floquet_figure",
    "PAPER_FIGURES",
]

def _axes(ax):
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 4.2))
    return ax


def _speed_axis(response, rpm):
    """The x values and label: rpm for a dimensional model when asked, else the unit."""
    from ..model.units import rad_s_to_rpm

    if rpm and response.model.units == "SI":
        return rad_s_to_rpm(response.speeds), "rotor speed, rpm"
    if response.model.units == "SI":
        return response.speeds, "rotor speed, rad/s"
    return response.speeds, r"rotor speed $\tilde\omega$"


def _colours(modes):
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    return {name: cycle[k % len(cycle)] for k, name in enumerate(modes)}


def _mode_lines(ax, x, y, whirl, colour, label):
    """Solid where the mode whirls with the rotor, dashed against it, dotted: no clear
    whirl (``|whirl| < 0.5``: nearly straight, or none)."""
    kind = np.where(whirl >= 0.5, 1, np.where(whirl <= -0.5, -1, 0))
    styles = {1: "-", -1: "--", 0: ":"}
    first = True
    for sign, style in styles.items():
        seg = np.where(kind == sign, y, np.nan)
        if np.all(np.isnan(seg)):
            continue
        ax.plot(x, seg, style, color=colour, lw=1.4, label=label if first else None)
        first = False


def coleman_plot(response, ax=None, *, rotating: bool = False, rpm: bool = True):
    """Modal frequencies of the tracked modes against rotor speed (Coleman diagram).

    ``response`` is a :class:`groundres.linear.modes.ModalResponse`. Fixed-frame
    ``|Im s|``, or with ``rotating`` the frequency the blades see; solid lines
    whirl with the rotor, dashed against it; unstable roots are ringed in red.
    """
    ax = _axes(ax)
    x, xlabel = _speed_axis(response, rpm)
    colours = _colours(response.modes)
    for name in response.modes:
        cols = response.mode_columns(name)
        vals = response.eigenvalues[:, cols]
        pick = np.argmax(vals.imag, axis=1)
        rows = np.arange(vals.shape[0])
        whirl = response.whirl[:, cols][rows, pick]
        fixed = np.abs(vals[rows, pick].imag)
        freq = response.rotating_frequency(name) if rotating else fixed
        _mode_lines(ax, x, freq, whirl, colours[name], name)
        if rotating:        # a straight motion: the blades see |f - W| (and f + W, off scale)
            straight = np.where(np.isnan(freq), np.abs(fixed - response.speeds), np.nan)
            if not np.all(np.isnan(straight)):
                ax.plot(x, straight, ":", color=colours[name], lw=0.9)
        bad = vals[rows, pick].real > 0
        if bad.any():
            ax.plot(x[bad], freq[bad], "o", ms=4, mfc="none", color="tab:red")
    if not rotating:
        ax.plot(x, response.speeds, color="0.7", lw=0.8, label="1/rev")
    unit = "rad/s" if response.model.units == "SI" else "(nondimensional)"
    ax.set_xlabel(xlabel)
    ax.set_ylabel(f"{'rotating' if rotating else 'fixed'}-frame frequency, {unit}")
    ax.set_title("Rotating frame, thin dotted: a straight motion at f seen as |f - W|"
                 if rotating else "Fixed frame: solid whirls with the rotor, dashed against, "
                 "dotted neither; red rings: unstable", fontsize=9)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    return ax


def growth_plot(response, ax=None, *, rpm: bool = True):
    """Real parts of the tracked modes against rotor speed (positive: unstable)."""
    ax = _axes(ax)
    x, xlabel = _speed_axis(response, rpm)
    colours = _colours(response.modes)
    for name in response.modes:
        ax.plot(x, response.mode_root(name).real, color=colours[name], lw=1.4, label=name)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.fill_between(x, 0, 1, where=response.unstable, color="tab:red", alpha=0.12,
                    transform=ax.get_xaxis_transform(), label="unstable band")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("growth rate Re s, " + ("1/s" if response.model.units == "SI" else "1/tau"))
    ax.grid(alpha=0.3)
    # below the axes: inside, it covered the critical mode's curve and its zero crossing
    # (hammond1974_lagdampers' regressive lag at 199 rpm, the band's start)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=4)
    return ax


def floquet_plot(response, ax=None, *, rpm: bool = True):
    """Real parts of the Floquet exponents against rotor speed (Eqs. 1-2): rpm for a
    dimensional model (as the text output), unless ``rpm`` is False; else omega~."""
    ax = _axes(ax)
    x, xlabel = _speed_axis(response, rpm)
    # the exponents as points: their columns are sorted at each speed, not followed along
    # it, and lines through them drew zig-zags and closed 'diamonds' where two cross
    ax.plot(x, response.growth_rate, ".", ms=1.5, color="0.6")
    ax.plot(x, response.critical.real, color="tab:red", lw=1.8, label="largest")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.fill_between(x, 0, 1, where=response.unstable, color="tab:red",
                    alpha=0.12, transform=ax.get_xaxis_transform(), label="unstable")
    ax.set_xlabel(xlabel)
    si = response.model.units == "SI"
    ax.set_ylabel(r"Floquet exponent $\log|\mu|/T$, " + ("1/s" if si else "1/tau"))
    bd = response.model.rotor.column("lag_damper")
    ax.set_title(f"Individual blades, n = {response.model.n_blades}, lag dampers "
                 f"{', '.join(f'{b:.4g}' for b in bd)}" + (" N m s/rad" if si else
                                                            " (scaled)"), fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def stability_map_plot(smap, ax=None):
    """Unstable region of the (omega~, nb~) plane shaded, neutral line drawn (Fig. 7)."""
    ax = _axes(ax)
    ww, bb = np.meshgrid(smap.omega, smap.nb)
    ax.contourf(ww, bb, smap.unstable.astype(float), levels=[0.5, 1.5], colors=["tab:red"],
                alpha=0.35)
    ax.contour(ww, bb, smap.growth, levels=[0.0], colors="k", linewidths=1.2)
    ax.set_xlabel(r"rotor speed $\tilde\omega$")
    ax.set_ylabel(r"blade damping $\tilde n_b$")
    ax.set_title(rf"Regions of instability (shaded) and stability, linear case, "
                 rf"$\tilde n_0$ = {smap.model.n0:g}", fontsize=9)
    ax.text(0.02, 0.95, "stable", transform=ax.transAxes, va="top")
    return ax


def neutral_curve_plot(curve, ax=None, label=None):
    """Neutral-stability nb~ against omega~ (Fig. 4), from Eqs. (13)-(14)."""
    ax = _axes(ax)
    lab = label if label is not None else rf"$\tilde n_0$ = {curve.model.n0:g}"
    line = None
    for k in range(curve.nb.shape[1]):
        pts = ax.plot(curve.omega, curve.nb[:, k], ".", ms=2.5,
                      color=None if line is None else line.get_color(),
                      label=lab if k == 0 else None)
        line = pts[0] if line is None else line
    ax.set_xlabel(r"rotor speed $\tilde\omega$")
    ax.set_ylabel(r"blade damping $\tilde n_b$ for neutral stability")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def coleman_figure(response, rpm: bool = True):
    """Three panels: fixed- and rotating-frame Coleman diagrams and growth rates."""
    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(6.6, 10.0), sharex=True)
    coleman_plot(response, a1, rpm=rpm)
    coleman_plot(response, a2, rotating=True, rpm=rpm)
    growth_plot(response, a3, rpm=rpm)
    x, _ = _speed_axis(response, rpm)
    at = float(np.interp(response.label_speed, response.speeds, x))
    unit = "rpm" if rpm and response.model.units == "SI" else (
        "rad/s" if response.model.units == "SI" else "omega~")
    fig.suptitle(f"{response.model.name}: modes tracked by their shapes (MAC), named by "
                 f"their shapes at {at:.4g} {unit}", fontsize=10)
    fig.tight_layout()
    return fig


def floquet_figure(response, rpm: bool = True):
    """One panel of Floquet exponent real parts (the CLI's ``--plot`` for Eqs. 1-2)."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    floquet_plot(response, ax, rpm=rpm)
    fig.tight_layout()
    return fig


def _fig4():
    from ..paper.parameters import TONGUE1984
    from ..linear.neutral import neutral_curve

    model = TONGUE1984
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    omega = np.linspace(0.4, 4.0, 361)
    for n0 in (model.n0, 2 * model.n0, 4 * model.n0):
        neutral_curve_plot(neutral_curve(model.with_(n0=n0), omega, nb_max=5.0), ax)
    ax.set_title(r"Fig. 4  $\tilde n_b$ vs $\tilde\omega$ for neutrally stable motion "
                 rf"($\epsilon$ = {model.epsilon:g}, $\nu_0$ = {model.nu0:g})", fontsize=9)
    ax.set_yscale("log")
    return fig


def _fig7():
    from ..paper.parameters import TONGUE1984
    from ..linear.eigen import stability_map

    from ..linear.neutral import required_blade_damping

    model = TONGUE1984
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    nb_top = 1.3 * min(required_blade_damping(model, 0.5, 4.0)[0], 2.0)
    smap = stability_map(model, np.linspace(0.4, 4.0, 241), np.linspace(0.0, nb_top, 151))
    stability_map_plot(smap, ax)
    ax.set_title("Fig. 7  Regions of instability and stability for linear case\n"
                 rf"($\epsilon$ = {model.epsilon:g}, $\nu_0$ = {model.nu0:g}, "
                 rf"$\tilde n_0$ = {model.n0:g})", fontsize=9)
    return fig


def _coleman():
    from ..paper.parameters import TONGUE1984
    from ..linear.modes import modal_response

    return coleman_figure(modal_response(TONGUE1984, np.linspace(0.2, 6.0, 400)))


PAPER_FIGURES = {"fig4": _fig4, "fig7": _fig7, "coleman": _coleman}
