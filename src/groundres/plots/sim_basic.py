"""The figure of one simulation, for every model (``groundres simulate --plot``)."""

from __future__ import annotations

import numpy as np

__all__ = ["simulation_figure"]


def simulation_figure(result, units=None):
    """A :class:`~groundres.timedomain.simulate.Simulation`: the fuselage coordinates and the
    blade lag angles against time (the final window shaded), the hub's orbit over the final
    window, and the spectrum of the coordinate that moves most there with its harmonics.
    ``units`` (:class:`groundres.io.units.Units`) labels the speed; returns the Figure."""
    import matplotlib.pyplot as plt

    from ..numerics.spectra import spectrum

    g = result.model
    m, n = g.n_body, g.n_blades
    si = g.units == "SI"
    fig = plt.figure(figsize=(11, 8))
    grid = fig.add_gridspec(3, 2)
    ax = fig.add_subplot(grid[0, :])
    for j, name in enumerate(g.fuselage.names):
        ax.plot(result.t, result.states[:, j], lw=0.5, label=name)
    ax.set_ylabel("fuselage (m, rad)" if si else r"fuselage ($\tilde x$)")
    ax.legend(loc="upper right", fontsize="small", ncol=m)
    speed = (f"{float(units.speed(result.speed)):.5g} {units.speed_unit}" if units is not None
             else f"speed {result.speed:.5g}")
    ax.set_title(f"{g.name}, {speed}, {result.method}, {result.kinematics} kinematics: "
                 f"{result.status.code}")
    ax = fig.add_subplot(grid[1, :])
    for k in range(n):
        ax.plot(result.t, np.degrees(result.states[:, m + k]), lw=0.5, label=f"blade {k + 1}")
    ax.set_ylabel("lag angle (deg)")
    ax.set_xlabel("time (s)" if si else r"$\tau = p_0 t$")
    ax.legend(loc="upper right", fontsize="small", ncol=n)
    if result.window:
        for a in fig.axes:
            a.axvspan(result.t[result.window[0]], result.t[-1], color="0.9", zorder=0)
    tail = slice(*result.window) if result.window else slice(None)
    ax = fig.add_subplot(grid[2, 0])
    hub = result.states[tail, :m] @ g.fuselage.hub.T
    ax.plot(hub[:, 0], hub[:, 1], lw=0.6)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("hub x")
    ax.set_ylabel("hub y")
    ax.set_title("hub orbit (final window)", fontsize="small")
    ax = fig.add_subplot(grid[2, 1])
    j = int(np.argmax(np.std(result.states[tail, :m], axis=0)))
    if result.window:
        f, amp = spectrum(result.t[tail], result.states[tail, j])
        ax.semilogy(f[1:], np.maximum(amp[1:], 1e-12), lw=0.7)
        if result.harmonics.size:
            k = np.arange(1, result.harmonics.size + 1) * result.frequency
            ax.semilogy(k, np.maximum(result.harmonics, 1e-12), "o", ms=4, label="harmonics")
            ax.legend(fontsize="small")
        if np.isfinite(result.frequency):
            ax.set_xlim(0, (result.harmonics.size + 1 if result.harmonics.size else 3)
                        * result.frequency)
    else:
        ax.text(0.5, 0.5, f"no steady state ({result.status.code})", ha="center",
                transform=ax.transAxes)
    ax.set_xlabel("frequency (rad/s)" if si else r"frequency $\tilde a$")
    ax.set_ylabel(f"amplitude of {g.fuselage.names[j]}")
    fig.tight_layout()
    return fig
