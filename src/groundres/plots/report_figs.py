"""Figures of the HTML report (:mod:`groundres.report`), each returned as a Figure.

Each builder takes results (and an optional :class:`~groundres.model.Helicopter`
for the dimensional axes: rpm on top, metres on the right) and returns a
matplotlib Figure; :func:`png_base64` turns one into the text embedded in the
page.
"""

from __future__ import annotations

import base64
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..model.units import rad_s_to_rpm  # noqa: E402
from .linear import floquet_figure  # noqa: E402

__all__ = ["png_base64", "branches_figure", "junction_figure",
           "df_simulation_figure", "floquet_figure"]


def png_base64(fig, dpi: int = 110) -> str:
    """The figure as a base64 PNG string (the figure is closed)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _rpm_axis(ax, heli):
    if heli is None:
        return
    k = float(rad_s_to_rpm(heli.p0))
    top = ax.secondary_xaxis("top", functions=(lambda w: w * k, lambda r: r / k))
    top.set_xlabel("rotor speed, rpm")


def _metre_axis(ax, heli):
    if heli is None:
        return
    g = heli.gamma
    right = ax.secondary_yaxis("right", functions=(lambda x: x / g, lambda m: m * g))
    right.set_ylabel("fuselage amplitude, m")


def _runs(mask):
    """(start, stop) of the runs of equal values in a boolean array."""
    edges = np.flatnonzero(np.diff(mask.astype(int))) + 1
    starts = np.concatenate([[0], edges])
    stops = np.concatenate([edges, [mask.size]])
    return zip(starts, stops)


def branches_figure(diagram, jumps, bands, heli=None):
    """Limit-cycle amplitude X~ against omega~: stable solid, unstable dashed (Figs. 9-12).

    ``jumps`` are dicts with ``omega``, ``from_amplitude``, ``to_amplitude`` and
    ``direction`` ("up"/"down"); drawn as arrows.
    """
    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    for band in bands:
        ax.axvspan(band.low, band.high, color="tab:red", alpha=0.08)
    for b in diagram.branches:
        for i, j in _runs(b.stable):
            sl = slice(i, min(j + 1, b.omega.size))
            ax.plot(b.omega[sl], b.amplitude[sl], "-" if b.stable[i] else "--",
                    color="k" if b.stable[i] else "tab:gray", lw=1.6 if b.stable[i] else 1.2)
    ax.plot([], [], "k-", label="stable limit cycle")
    ax.plot([], [], "--", color="tab:gray", label="unstable limit cycle")
    ax.plot([], [], "s", color="tab:red", alpha=0.2, label="zero solution unstable")
    for jump in jumps:
        colour = "tab:blue" if jump["direction"] == "up" else "tab:purple"
        ax.annotate("", xy=(jump["omega"], jump["to_amplitude"]),
                    xytext=(jump["omega"], jump["from_amplitude"]),
                    arrowprops=dict(arrowstyle="->", color=colour, lw=1.5))
    ax.plot([], [], color="tab:blue", label="jump, speed increasing")
    ax.plot([], [], color="tab:purple", label="jump, speed decreasing")
    ax.set_xlim(*diagram.omega_range)
    ax.set_ylim(bottom=0)
    ax.set_xlabel(r"rotor speed $\tilde\omega$")
    ax.set_ylabel(r"fuselage amplitude $\tilde X$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    _rpm_axis(ax, heli)
    _metre_axis(ax, heli)
    fig.tight_layout()
    return fig


def junction_figure(curve, model_epsilon, junction=None):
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


def df_simulation_figure(lco, comparison, heli=None):
    """Describing-function cycles (dots) against exact orbits and simulations (markers)."""
    fig, ax = plt.subplots(figsize=(7.0, 4.4))
    st = lco.stable
    ax.plot(lco.omega[st], lco.amplitude[st], ".", ms=2, color="k",
            label="describing function, stable")
    ax.plot(lco.omega[~st], lco.amplitude[~st], ".", ms=1.5, color="0.6",
            label="describing function, unstable")
    c = comparison
    if c is not None and c.omega.size:
        ok = c.orbit_success
        ax.plot(c.omega[ok], c.orbit_amplitude[ok], "o", mfc="none", color="tab:blue",
                label="exact periodic orbit (shooting)")
        sim = np.isfinite(c.sim_amplitude)
        ax.plot(c.omega[sim], c.sim_amplitude[sim], "x", ms=8, color="tab:red",
                label="time simulation, settled")
    ax.set_xlabel(r"rotor speed $\tilde\omega$")
    ax.set_ylabel(r"fuselage amplitude $\tilde X$ (first harmonic)")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    _rpm_axis(ax, heli)
    _metre_axis(ax, heli)
    fig.tight_layout()
    return fig
