"""Figures of the HTML report (:mod:`groundres.report`), each returned as a Figure.

Each builder takes results and the :class:`~groundres.io.units.Units` they are shown
in (rpm and metres for a model in SI units) and returns a matplotlib Figure;
:func:`png_base64` turns one into the text embedded in the page.
"""

from __future__ import annotations

import base64
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["png_base64", "branches_figure", "junction_figure", "check_figure"]


def png_base64(fig, dpi: int = 110) -> str:
    """The figure as a base64 PNG string (the figure is closed)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _runs(mask):
    """(start, stop) of the runs of equal values in a boolean array."""
    edges = np.flatnonzero(np.diff(mask.astype(int))) + 1
    starts = np.concatenate([[0], edges])
    stops = np.concatenate([edges, [mask.size]])
    return zip(starts, stops)


def _draw_branches(ax, diagram, units, colours, widths, coordinate=None):
    """Each branch's amplitude of ``coordinate`` (default the first fuselage coordinate)
    against speed: stable runs solid, unstable dashed, in ``colours`` and ``widths``
    (stable, unstable)."""
    for b in diagram.branches:
        x = np.asarray(units.speed(b.speed), dtype=float)
        amp = b.amplitude if coordinate is None else b.amplitudes[coordinate]
        for i, j in _runs(b.stable):
            sl = slice(i, min(j + 1, b.speed.size))
            k = 0 if b.stable[i] else 1
            ax.plot(x[sl], amp[sl], "-" if k == 0 else "--", color=colours[k],
                    lw=widths[k])


def _panels(model, height):
    """One axis per translation of the fuselage (x and y where it has both: for Hammond's
    helicopter y is 2-5 times x in the second band), else its first coordinate; a shared
    speed axis."""
    names = model.fuselage.translations
    fig, axes = plt.subplots(len(names), 1, figsize=(9.0, height * (1.0 if len(names) == 1
                                                                   else 1.55)),
                             sharex=True, squeeze=False)
    return fig, list(zip(names, axes[:, 0]))


def _amplitude_label(name, units):
    return f"{name} amplitude, " + ("m" if units.si else "x~ (scaled)")


def branches_figure(diagram, bands, units):
    """Every branch's amplitude against rotor speed: stable solid, unstable dashed (Figs. 9-12),
    a panel per translation, the jumps as arrows (on the first coordinate's panel: their
    amplitudes are its), shaded where rest is unstable (a
    :class:`~groundres.nonlinear.branches.Branches`)."""
    fig, panels = _panels(diagram.model, 4.6)
    first = diagram.model.fuselage.names[0]
    for name, ax in panels:
        for lo, hi in bands:
            ax.axvspan(float(units.speed(lo)), float(units.speed(hi)), color="tab:red",
                       alpha=0.08)
        _draw_branches(ax, diagram, units, ("k", "tab:gray"), (1.6, 1.2), name)
        ax.set_ylim(bottom=0)
        top = ax.get_ylim()[1]
        if name == first:
            for jump in diagram.jumps:
                colour = "tab:blue" if jump.direction == "increasing" else "tab:purple"
                w = float(units.speed(jump.speed))
                grows = not np.isfinite(jump.to_amplitude)   # no stable state: to the top
                ax.annotate("", xy=(w, 0.97 * top if grows else jump.to_amplitude),
                            xytext=(w, jump.from_amplitude),
                            arrowprops=dict(arrowstyle="->", color=colour, lw=1.5))
                if grows:
                    ax.text(w, 0.9 * top, " grows", color=colour, fontsize=8, ha="left")
            if diagram.jumps:
                ax.plot([], [], color="tab:blue", label="jump, speed increasing")
                ax.plot([], [], color="tab:purple", label="jump, speed decreasing")
            ax.plot([], [], "k-", label="stable limit cycle")
            ax.plot([], [], "--", color="tab:gray", label="unstable limit cycle")
            ax.plot([], [], "s", color="tab:red", alpha=0.2, label="rest unstable")
            # the legend beside the axes: inside, it covered the peaks the summary quotes
            ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
        ax.set_xlim(*(float(units.speed(w)) for w in diagram.speed_range))
        ax.set_ylim(0, top)
        ax.set_ylabel(_amplitude_label(name, units))
        ax.grid(alpha=0.3)
    panels[-1][1].set_xlabel(f"rotor speed, {units.speed_unit}")
    fig.tight_layout()
    return fig


def junction_figure(curve, model_epsilon, junction=None, units=None):
    """Junction blade damping against epsilon (Fig. 13) with the model marked."""
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    for k, n0 in enumerate(curve.n0):
        ax.plot(curve.epsilon, curve.nb[k], "o-" if k == 0 else "x", ms=4,
                label=rf"$\tilde n_0$ = {n0:.4g}")
    eps = np.linspace(curve.epsilon.min(), curve.epsilon.max(), 50)
    ax.plot(eps, curve.slope * eps + curve.intercept, ":", color="0.4",
            label=f"fit {curve.slope:.4f} eps + {curve.intercept:.5f}")
    if junction is not None and junction.success:
        ax.plot([model_epsilon], [junction.nb], "*", ms=12, color="tab:red", label="this model")
    ax.set_xlabel(r"hinged mass ratio $\epsilon$")
    ax.set_ylabel(r"junction blade damping $\tilde n_{b,\mathrm{crit}}$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def check_figure(comparison, diagram, units):
    """The approximate cycles against the exact answers (a
    :class:`~groundres.timedomain.compare.Comparison`): the branches of ``diagram`` (a
    :class:`~groundres.nonlinear.branches.Branches`, or None) as lines, each compared cycle a
    dot, the exact periodic orbit a circle (only where the shooting converged), the
    simulation that settled on a cycle a cross and one that decayed to rest a triangle on
    the axis; a panel per translation."""
    from ..status import Status

    g = comparison.model
    fig, panels = _panels(g, 4.4)
    label = {"polynomial": "describing-function cycle", "el": "equivalent-linearisation "
             "cycle", "hb": "harmonic-balance cycle"}.get(comparison.method, "cycle")
    style = {"cycle": dict(marker=".", ms=9, color="k", label=label),
             "orbit": dict(marker="o", ms=9, mfc="none", color="tab:blue",
                           label="exact periodic orbit (shooting)"),
             "simulation": dict(marker="x", ms=8, color="tab:red",
                                label="simulation of the exact equations, settled"),
             "decayed": dict(marker="v", ms=8, color="tab:red", mfc="none",
                             label="simulation of the exact equations, decayed to rest")}
    for name, ax in panels:
        if diagram is not None:
            _draw_branches(ax, diagram, units, ("0.55", "0.75"), (1.0, 1.0), name)
        pts = {key: [] for key in style}
        for r in comparison.rows:
            w = float(units.speed(r.speed))
            if r.cycle is not None:
                pts["cycle"].append((w, r.cycle.amplitudes.get(name)))
            if r.orbit is not None and r.orbit.success:     # a stalled iterate is no orbit
                pts["orbit"].append((w, r.orbit.amplitudes.get(name)))
            sim = r.simulation
            if sim is not None and sim.status is Status.DECAYED:
                pts["decayed"].append((w, 0.0))
            elif sim is not None and sim.success:
                pts["simulation"].append((w, sim.amplitudes.get(name)))
        for key, xy in pts.items():
            xy = [(w, a) for w, a in xy if a is not None and np.isfinite(a)]
            if xy:
                ax.plot(*np.array(xy).T, ls="none", clip_on=False, **style[key])
        ax.set_ylabel(_amplitude_label(name, units))
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
    if panels[0][1].get_legend_handles_labels()[0]:    # nothing drawn: no legend (and no
        panels[0][1].legend(fontsize=8, loc="upper left",   # matplotlib warning on stderr)
                            bbox_to_anchor=(1.01, 1.0))
    panels[-1][1].set_xlabel(f"rotor speed, {units.speed_unit}")
    fig.tight_layout()
    return fig
