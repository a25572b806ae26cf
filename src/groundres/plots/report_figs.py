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


def _draw_branches(ax, diagram, units, colours, widths):
    """Each branch's amplitude against speed: stable runs solid, unstable dashed, in
    ``colours`` and ``widths`` (stable, unstable)."""
    for b in diagram.branches:
        x = np.asarray(units.speed(b.speed), dtype=float)
        for i, j in _runs(b.stable):
            sl = slice(i, min(j + 1, b.speed.size))
            k = 0 if b.stable[i] else 1
            ax.plot(x[sl], b.amplitude[sl], "-" if k == 0 else "--", color=colours[k],
                    lw=widths[k])


def branches_figure(diagram, bands, units):
    """Every branch's amplitude against rotor speed: stable solid, unstable dashed (Figs. 9-12),
    the jumps as arrows, shaded where rest is unstable (a :class:`~groundres.nonlinear.branches.Branches`)."""
    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    for lo, hi in bands:
        ax.axvspan(float(units.speed(lo)), float(units.speed(hi)), color="tab:red", alpha=0.08)
    _draw_branches(ax, diagram, units, ("k", "tab:gray"), (1.6, 1.2))
    ax.plot([], [], "k-", label="stable limit cycle")
    ax.plot([], [], "--", color="tab:gray", label="unstable limit cycle")
    ax.plot([], [], "s", color="tab:red", alpha=0.2, label="rest unstable")
    ax.set_ylim(bottom=0)
    top = ax.get_ylim()[1]
    for jump in diagram.jumps:
        colour = "tab:blue" if jump.direction == "increasing" else "tab:purple"
        w = float(units.speed(jump.speed))
        grows = not np.isfinite(jump.to_amplitude)    # no stable state: to the top, marked
        ax.annotate("", xy=(w, 0.97 * top if grows else jump.to_amplitude),
                    xytext=(w, jump.from_amplitude),
                    arrowprops=dict(arrowstyle="->", color=colour, lw=1.5))
        if grows:
            ax.text(w, 0.9 * top, " grows", color=colour, fontsize=8, ha="left")
    ax.plot([], [], color="tab:blue", label="jump, speed increasing")
    ax.plot([], [], color="tab:purple", label="jump, speed decreasing")
    ax.set_xlim(*(float(units.speed(w)) for w in diagram.speed_range))
    ax.set_ylim(0, top)
    ax.set_xlabel(f"rotor speed, {units.speed_unit}")
    name = diagram.model.fuselage.names[0]
    ax.set_ylabel(f"{name} amplitude, " + ("m" if units.si else "x~ (scaled)"))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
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
    dot, the exact periodic orbit a circle, the settled simulation a cross; amplitude of the
    first fuselage coordinate."""
    g = comparison.model
    name = g.fuselage.names[0]
    fig, ax = plt.subplots(figsize=(7.0, 4.4))
    if diagram is not None:
        _draw_branches(ax, diagram, units, ("0.55", "0.75"), (1.0, 1.0))
    pts = {"cycle": [], "orbit": [], "simulation": []}
    for r in comparison.rows:
        w = float(units.speed(r.speed))
        for key in pts:
            obj = getattr(r, key)
            amp = getattr(obj, "amplitudes", {}).get(name) if obj is not None else None
            if amp is not None and np.isfinite(amp):
                pts[key].append((w, amp))
    label = {"polynomial": "describing-function cycle", "el": "equivalent-linearisation "
             "cycle", "hb": "harmonic-balance cycle"}.get(comparison.method, "cycle")
    style = {"cycle": dict(marker=".", ms=9, color="k", label=label),
             "orbit": dict(marker="o", ms=9, mfc="none", color="tab:blue",
                           label="exact periodic orbit (shooting)"),
             "simulation": dict(marker="x", ms=8, color="tab:red",
                                label="simulation of the exact equations, settled")}
    for key, xy in pts.items():
        if xy:
            ax.plot(*np.array(xy).T, ls="none", **style[key])
    ax.set_xlabel(f"rotor speed, {units.speed_unit}")
    ax.set_ylabel(f"{name} amplitude, " + ("m" if units.si else "x~ (scaled)"))
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")          # the points sit anywhere on the branch
    fig.tight_layout()
    return fig
