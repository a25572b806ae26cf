"""Plots of identified records: the stabilisation diagram, moving-block fits, and measured
against predicted damping over a speed sweep (``groundres identify --plot``)."""

from __future__ import annotations

import math

import numpy as np

from ..model.units import coordinate_unit

__all__ = ["stabilisation_plot", "moving_block_plot", "sweep_damping_plot",
           "sweep_frequency_plot", "identification_figure", "sweep_figure",
           "amplitude_damping_plot"]

_RPM = 30.0 / math.pi


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    return ax


def stabilisation_plot(ident, ax=None):
    """Poles (damped frequency) against model order: stable ones filled, the identified
    modes as vertical lines."""
    ax = _axes(ax)
    d = ident.diagram
    if d is not None and d.poles.size:
        ax.plot(d.frequency[~d.stable], d.orders[~d.stable], "o", mfc="none", ms=3,
                color="0.6", label="pole")
        ax.plot(d.frequency[d.stable], d.orders[d.stable], "o", ms=3, color="C0",
                label="stable pole")
    for m in ident.modes:
        ax.axvline(m.frequency.value, color="C3", lw=0.8)
    ax.set_xlabel("damped frequency, rad/s")
    ax.set_ylabel("model order")
    ax.set_title("stabilisation diagram")
    top = max([m.frequency.value for m in ident.modes] + [1.0])
    ax.set_xlim(0, 1.6 * top)
    ax.legend(loc="lower right", fontsize=7)
    return ax


def moving_block_plot(mode, ax=None):
    """``ln |F(tau)|`` of the moving-block analysis of one mode, and the fitted line."""
    ax = _axes(ax)
    mb = mode.moving_block
    if mb is None or mb.trace is None:
        ax.text(0.5, 0.5, "moving block not applicable", ha="center", transform=ax.transAxes)
        return ax
    tr = mb.trace
    # a growing mode was analysed on the reversed record: its blocks drawn where they are
    at = (lambda tau: tr.tau[-1] - tau) if mb.decay_rate.value < 0 else (lambda tau: tau)
    ax.plot(mb.start_s + at(tr.tau), tr.log_magnitude, lw=0.8, color="C0", label="ln |F|")
    fit = tr.tau[:tr.span]
    ax.plot(mb.start_s + at(fit), tr.intercept - tr.decay_rate * fit, "--", color="C3",
            label=f"slope {-mb.decay_rate.value:+.4g} 1/s")
    ax.set_xlabel("block start, s")
    ax.set_ylabel("ln |F|")
    ax.set_title(f"moving block, {mb.channel}, {mode.frequency.value:.4g} rad/s", fontsize=9)
    ax.legend(fontsize=7)
    return ax


def _measured(comparison, which):
    rows = []
    for ident, mode, name, _ in comparison.matched:
        if ident.speed is None:
            continue
        est = mode.damping_ratio if which == "damping" else mode.frequency
        rows.append((ident.speed * _RPM, est.value, est.ci95, name))
    return rows


def _predicted_curves(comparison, ax, which):
    pm = comparison.predicted
    names = sorted({n for *_, n, _ in comparison.matched if n is not None})
    for k, name in enumerate(names):
        j = pm.names.index(name)
        y = pm.damping_ratio[:, j] if which == "damping" else pm.frequency[:, j]
        ax.plot(pm.speeds * _RPM, y, color=f"C{k}", lw=1.2, label=f"{name} (predicted)")
    return names


def sweep_damping_plot(comparison, ax=None):
    """Damping ratio against rotor speed: the model's predicted modes (lines) and the
    measured ones with their 95 % intervals (points), matched by colour."""
    return _sweep(comparison, ax, "damping")


def sweep_frequency_plot(comparison, ax=None):
    """Damped frequency against rotor speed, predicted and measured."""
    return _sweep(comparison, ax, "frequency")


def _sweep(comparison, ax, which):
    ax = _axes(ax)
    names = _predicted_curves(comparison, ax, which)
    for speed, value, (lo, hi), name in _measured(comparison, which):
        color = f"C{names.index(name)}" if name in names else "k"
        ax.errorbar([speed], [value], yerr=[[value - lo], [hi - value]], fmt="o", ms=4,
                    color=color, capsize=3)
    ax.set_xlabel("rotor speed, rpm")
    ax.set_ylabel("damping ratio" if which == "damping" else "damped frequency, rad/s")
    if which == "damping":
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_title("measured (95 % intervals) against predicted", fontsize=9)
    ax.legend(fontsize=7)
    return ax


def identification_figure(ident, comparison=None, amplitude=()):
    """Stabilisation diagram and the moving-block fit of the least-damped mode (and, with
    a comparison, the measured against predicted damping; with ``amplitude``, the
    AmplitudeDamping results of a nonlinear model, the damping against amplitude)."""
    import matplotlib.pyplot as plt

    panels = 2 + (comparison is not None) + bool(amplitude)
    fig, axes = plt.subplots(1, panels, figsize=(5 * panels, 4))
    stabilisation_plot(ident, axes[0])
    with_mb = [m for m in ident.modes if m.moving_block is not None
               and m.moving_block.trace is not None]
    if with_mb:
        moving_block_plot(min(with_mb, key=lambda m: m.damping_ratio.value), axes[1])
    else:
        axes[1].text(0.5, 0.5, "no moving-block fit\n(not run, or not applicable)",
                     ha="center", transform=axes[1].transAxes)
        axes[1].set_axis_off()
    if comparison is not None:
        sweep_damping_plot(comparison, axes[2])
    _amplitude_panel(amplitude, axes[-1])
    fig.suptitle(ident.source, fontsize=9)
    fig.tight_layout()
    return fig


def sweep_figure(comparison, amplitude=()):
    """Measured against predicted over a speed sweep: damping ratio and frequency (and
    the damping against amplitude of ``amplitude``, as in :func:`identification_figure`)."""
    import matplotlib.pyplot as plt

    panels = 2 + bool(amplitude)
    fig, axes = plt.subplots(1, panels, figsize=(5.5 * panels, 4))
    sweep_damping_plot(comparison, axes[0])
    sweep_frequency_plot(comparison, axes[1])
    _amplitude_panel(amplitude, axes[-1])
    fig.suptitle(f"{comparison.model_name}: measured against predicted", fontsize=10)
    fig.tight_layout()
    return fig


def _amplitude_panel(results, ax):
    for i, res in enumerate(results):
        tag = f", {res.speed * 30.0 / np.pi:.4g} rpm" if len(results) > 1 else ""
        amplitude_damping_plot(res, ax, color=f"C{i % 10}" if tag else None, tag=tag)
    if results:
        ax.set_title("damping against amplitude", fontsize=9)


def amplitude_damping_plot(result, ax=None, *, color=None, tag=""):
    """Damping ratio against amplitude: the moving-block windows of a nonlinear record
    and the describing function's prediction (``result`` an ``AmplitudeDamping`` of
    :mod:`groundres.identify.amplitude`; ``tag`` ends both labels)."""
    ax = _axes(ax)
    ax.plot(result.amplitude, result.damping_ratio, "o", ms=3, color=color,
            label=f"moving block{tag}")
    order = np.argsort(result.amplitude)
    ax.plot(result.amplitude[order], result.predicted_damping_ratio[order], "-",
            color="C3" if color is None else color,
            label=f"describing function{tag}")
    ax.set_xlabel(f"amplitude of {result.coordinate} ({coordinate_unit(result.coordinate)})")
    ax.set_ylabel("damping ratio")
    ax.legend(fontsize=7)
    return ax
