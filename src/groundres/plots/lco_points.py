"""Every describing-function limit cycle as points: amplitude and frequency vs speed.

A direct picture of :func:`groundres.nonlinear.polynomial.polynomial_response` (no branch tracing):
stable cycles filled, unstable hollow, as the paper draws stable solid and
unstable dashed. Branch curves and the paper's Figs. 9-12 are in
:mod:`groundres.plots.lco`.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["lco_points_plot", "lco_points_figure", "equivalent_points_figure"]


def lco_points_plot(response, ax=None, *, quantity: str = "amplitude"):
    """Scatter of ``response.<quantity>`` against omega~ (stable filled, unstable hollow).

    Parameters
    ----------
    response : groundres.nonlinear.polynomial.PolynomialResponse
    ax : matplotlib Axes, optional
    quantity : {"amplitude", "frequency"}
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 4.2))
    y = getattr(response, quantity)
    st = np.asarray(response.stable, dtype=bool)
    ax.plot(response.omega[st], y[st], "o", ms=2.5, color="tab:blue", label="stable")
    ax.plot(response.omega[~st], y[~st], "o", ms=3, mfc="none", color="tab:red",
            label="unstable")
    ax.set_xlabel(r"rotor speed $\tilde\omega$")
    ax.set_ylabel(r"amplitude $\tilde X$" if quantity == "amplitude"
                  else r"frequency $\tilde a$")
    ax.grid(alpha=0.3)
    if response.omega.size:
        ax.legend(fontsize=8)
    return ax


def lco_points_figure(response):
    """Amplitude (top) and frequency (bottom) of every cycle; returns the figure."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
    lco_points_plot(response, top)
    lco_points_plot(response, bottom, quantity="frequency")
    m = response.model
    top.set_title(rf"describing-function limit cycles: $\epsilon$={m.epsilon:g}, "
                  rf"$\nu_0$={m.nu0:g}, $\tilde n_0$={m.n0:g}, $\tilde n_b$={m.nb:g}")
    bottom.set_xlabel(r"rotor speed $\tilde\omega$")
    fig.tight_layout()
    return fig


def equivalent_points_figure(solutions, si: bool = True):
    """Equivalent-linearisation cycles (rows of ``groundres lco``'s general route):
    largest fuselage amplitude and largest lag amplitude against rotor speed."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    key = "rpm" if si else "omega"
    for s in solutions:
        style = dict(marker="o" if s["stable"] else "x", color="C0" if s["stable"] else "C3")
        amp = [v for k, v in s.items() if k.startswith("amplitude_")]
        axes[0].plot(s[key], max(amp), ls="none", **style)
        axes[1].plot(s[key], s["lag_amplitude_deg" if si else "lag_amplitude_rad"], ls="none",
                     **style)
    axes[0].set_ylabel("largest fuselage amplitude" + (" (m)" if si else ""))
    axes[1].set_ylabel("largest lag amplitude" + (" (deg)" if si else " (rad)"))
    for a in axes:
        a.set_xlabel("rotor speed" + (" (rpm)" if si else r" $\tilde\omega$"))
        a.grid(alpha=0.3)
    axes[0].set_title("limit cycles (o stable, x unstable)", fontsize="small")
    return fig
