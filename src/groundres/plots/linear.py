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

_COLOURS = {"body": "tab:blue", "regressive lag": "tab:green", "progressive lag": "tab:orange"}
_COLUMNS = {"body": 0, "regressive lag": 4, "progressive lag": 2}


def _axes(ax):
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 4.2))
    return ax


def coleman_plot(response, ax=None):
    """Modal frequencies ``|Im s|`` against omega~; unstable roots drawn in red.

    ``response`` is a :class:`groundres.linear.LinearResponse`.
    """
    ax = _axes(ax)
    w = response.omega
    for label, col in _COLUMNS.items():
        f = np.abs(response.eigenvalues[:, col].imag)
        # dots, not lines: a label can change where two modes exchange character
        ax.plot(w, f, ".", ms=2.5, color=_COLOURS[label], label=label)
    unstable = response.eigenvalues.real > 0
    if unstable.any():
        ax.plot(np.broadcast_to(w[:, None], unstable.shape)[unstable],
                response.frequency[unstable], "o", ms=4, mfc="none", color="tab:red",
                label="unstable (Re s > 0)")
    ax.set_xlabel(r"rotor speed $\tilde\omega$")
    ax.set_ylabel(r"modal frequency $|\mathrm{Im}\,s|$")
    ax.set_title("Coleman diagram (Eqs. 7-9)")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def growth_plot(response, ax=None):
    """Real parts ``Re s`` of the three modes against omega~ (positive: unstable)."""
    ax = _axes(ax)
    w = response.omega
    for label, col in _COLUMNS.items():
        ax.plot(w, response.eigenvalues[:, col].real, ".", ms=2.5, color=_COLOURS[label],
                label=label)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.fill_between(w, 0, 1, where=response.unstable, color="tab:red", alpha=0.12,
                    transform=ax.get_xaxis_transform(), label="unstable band")
    ax.set_xlabel(r"rotor speed $\tilde\omega$")
    ax.set_ylabel(r"growth rate $\mathrm{Re}\,s$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def floquet_plot(response, ax=None):
    """Real parts of the Floquet exponents against omega~ (Eqs. 1-2)."""
    ax = _axes(ax)
    ax.plot(response.omega, response.exponents_real, color="0.6", lw=0.8)
    ax.plot(response.omega, response.max_real, color="tab:red", lw=1.8, label="largest")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.fill_between(response.omega, 0, 1, where=response.unstable, color="tab:red",
                    alpha=0.12, transform=ax.get_xaxis_transform(), label="unstable")
    ax.set_xlabel(r"rotor speed $\tilde\omega$")
    ax.set_ylabel(r"Floquet exponent $\log|\mu|/T$")
    bd = response.model.blade_dampings
    ax.set_title(f"Individual blades (Eqs. 1-2), n = {response.model.n_blades}, "
                 f"nb~ = {', '.join(f'{b:g}' for b in bd)}", fontsize=9)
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


def coleman_figure(response):
    """Two panels: Coleman diagram and growth rates (the CLI's ``--plot``)."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 7.2), sharex=True)
    coleman_plot(response, a1)
    growth_plot(response, a2)
    m = response.model
    fig.suptitle(rf"$\epsilon$ = {m.epsilon:g}, $\nu_0$ = {m.nu0:g}, "
                 rf"$\tilde n_0$ = {m.n0:g}, $\tilde n_b$ = {m.nb:g}", fontsize=10)
    fig.tight_layout()
    return fig


def floquet_figure(response):
    """One panel of Floquet exponent real parts (the CLI's ``--plot`` for Eqs. 1-2)."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    floquet_plot(response, ax)
    fig.tight_layout()
    return fig


def _fig4():
    from ..model.examples import get_example
    from ..linear.neutral import neutral_curve

    model = get_example("tongue1984").model
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    omega = np.linspace(0.4, 4.0, 361)
    for n0 in (model.n0, 2 * model.n0, 4 * model.n0):
        neutral_curve_plot(neutral_curve(model.with_(n0=n0), omega, nb_max=5.0), ax)
    ax.set_title(r"Fig. 4  $\tilde n_b$ vs $\tilde\omega$ for neutrally stable motion "
                 rf"($\epsilon$ = {model.epsilon:g}, $\nu_0$ = {model.nu0:g})", fontsize=9)
    ax.set_yscale("log")
    return fig


def _fig7():
    from ..model.examples import get_example
    from ..linear.eigen import stability_map

    from ..linear.neutral import required_blade_damping

    model = get_example("tongue1984").model
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    nb_top = 1.3 * min(required_blade_damping(model, 0.5, 4.0)[0], 2.0)
    smap = stability_map(model, np.linspace(0.4, 4.0, 241), np.linspace(0.0, nb_top, 151))
    stability_map_plot(smap, ax)
    ax.set_title("Fig. 7  Regions of instability and stability for linear case\n"
                 rf"($\epsilon$ = {model.epsilon:g}, $\nu_0$ = {model.nu0:g}, "
                 rf"$\tilde n_0$ = {model.n0:g})", fontsize=9)
    return fig


def _coleman():
    from ..model.examples import get_example
    from ..linear.eigen import linear_response

    model = get_example("tongue1984").model
    return coleman_figure(linear_response(model, np.linspace(0.2, 6.0, 400)))


PAPER_FIGURES = {"fig4": _fig4, "fig7": _fig7, "coleman": _coleman}
