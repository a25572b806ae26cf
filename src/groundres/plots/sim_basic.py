"""Plots of one simulation: time history, phase plane, spectrum (``groundres simulate --plot``)."""

from __future__ import annotations

import numpy as np

__all__ = ["phase_plane_plot", "simulation_figure", "spectrum_plot", "time_history_plot",
           "ground_simulation_figure"]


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



def ground_simulation_figure(result):
    """A :class:`~groundres.timedomain.motion.GroundSimulation`: fuselage coordinates and
    blade lag angles against time, the hub's orbit over the final window; returns the Figure."""
    import matplotlib.pyplot as plt

    g = result.model
    m, n = g.n_body, g.n_blades
    si = g.units == "SI"
    fig = plt.figure(figsize=(11, 8))
    grid = fig.add_gridspec(3, 2)
    ax = fig.add_subplot(grid[0, :])
    for j, name in enumerate(g.fuselage.names):
        ax.plot(result.t, result.states[:, j], lw=0.5, label=name)
    ax.set_ylabel("fuselage (m, rad)" if si else "fuselage (scaled)")
    ax.legend(loc="upper right", fontsize="small", ncol=m)
    speed = f"{result.to_dict().get('rpm', result.speed):.5g} {'rpm' if si else ''}"
    ax.set_title(f"{g.name}, {speed}, {result.kinematics} kinematics: {result.status.code}")
    ax = fig.add_subplot(grid[1, :])
    for k in range(n):
        ax.plot(result.t, np.degrees(result.states[:, m + k]), lw=0.5, label=f"blade {k + 1}")
    ax.set_ylabel("lag angle (deg)")
    ax.set_xlabel("time (s)" if si else "time (scaled)")
    ax.legend(loc="upper right", fontsize="small", ncol=n)
    for a in fig.axes:
        if result.window:
            a.axvspan(result.t[result.window[0]], result.t[-1], color="0.9", zorder=0)
    ax = fig.add_subplot(grid[2, 0])
    tail = slice(result.window[0], None) if result.window else slice(None)
    hub = result.states[tail, :m] @ g.fuselage.hub.T
    ax.plot(hub[:, 0], hub[:, 1], lw=0.6)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("hub x")
    ax.set_ylabel("hub y")
    ax.set_title("hub orbit (final window)", fontsize="small")
    ax = fig.add_subplot(grid[2, 1])
    j = int(np.argmax(np.std(result.states[tail, :m], axis=0)))
    from ..numerics.spectra import spectrum

    if result.window:
        f, amp = spectrum(result.t[tail], result.states[tail, j])
        ax.semilogy(f[1:], np.maximum(amp[1:], 1e-12), lw=0.7)
        ax.set_xlim(0, 3 * max(result.frequency, 1e-9) if np.isfinite(result.frequency)
                    else None)
    ax.set_xlabel("frequency (rad/s)" if si else "frequency")
    ax.set_ylabel(f"amplitude of {g.fuselage.names[j]}")
    fig.tight_layout()
    return fig
