"""Plots of one simulation: time history, phase plane, spectrum (``groundres simulate --plot``)."""

from __future__ import annotations

import numpy as np

__all__ = ["phase_plane_plot", "simulation_figure", "spectrum_plot", "time_history_plot"]


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    return ax


def time_history_plot(result, ax=None):
    """Fuselage motion x~(tau) of a :class:`~groundres.timedomain.simulate.Simulation`."""
    ax = _axes(ax)
    ax.plot(result.t, result.x, lw=0.6)
    if result.window:
        ax.axvspan(result.t[result.window[0]], result.t[-1], color="0.85", zorder=0,
                   label="analysis window")
        ax.legend(loc="lower right", fontsize="small")
    ax.set_xlabel(r"$\tau = p_0 t$")
    ax.set_ylabel(r"$\tilde x$")
    ax.set_title(f"{result.equations}, $\\tilde\\omega$ = {result.omega:g}: {result.status}")
    return ax


def phase_plane_plot(result, ax=None):
    """Phase plane (x~, x~'), the final window highlighted."""
    ax = _axes(ax)
    ax.plot(result.x, result.xdot, lw=0.4, color="0.6", label="transient")
    if result.window:
        w = slice(result.window[0], None)
        ax.plot(result.x[w], result.xdot[w], lw=1.2, color="C3", label="steady state")
        ax.legend(loc="upper right", fontsize="small")
    ax.set_xlabel(r"$\tilde x$")
    ax.set_ylabel(r"$\tilde x'$")
    return ax


def spectrum_plot(result, ax=None):
    """Amplitude spectrum of x~ over the final window (integer number of periods)."""
    ax = _axes(ax)
    if result.spectrum:
        freqs, amp = result.spectrum
        keep = (freqs > 0) & (freqs < 8 * result.frequency)
        ax.semilogy(freqs[keep], np.maximum(amp[keep], 1e-12), lw=0.8)
        k = np.arange(1, result.harmonics.size + 1) * result.frequency
        ax.semilogy(k, np.maximum(result.harmonics, 1e-12), "o", ms=4, label="harmonics")
        ax.legend(fontsize="small")
    else:
        ax.text(0.5, 0.5, f"no steady state ({result.status})", ha="center",
                transform=ax.transAxes)
    ax.set_xlabel(r"frequency $\tilde a$")
    ax.set_ylabel(r"amplitude of $\tilde x$")
    return ax


def simulation_figure(result):
    """The three panels in one figure; returns the Figure."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(11, 7))
    grid = fig.add_gridspec(2, 2)
    time_history_plot(result, fig.add_subplot(grid[0, :]))
    phase_plane_plot(result, fig.add_subplot(grid[1, 0]))
    spectrum_plot(result, fig.add_subplot(grid[1, 1]))
    fig.tight_layout()
    return fig

