"""Plots of a spin-up or run-down (``groundres spinup --plot``).

:func:`spinup_plot` draws the envelope of the motion against the rotor speed on
top of the fixed-speed limit cycles (stable solid, unstable dashed, as in Tongue
1984, Figs. 10 and 12): the branches of :func:`groundres.nonlinear.branches.branches`
(the describing function's for the paper's model, computed at once; equivalent
linearisation's for another, seconds, on request); and marks the envelope's jumps; :func:`history_plot` the fuselage motion and the speed against time;
:func:`passage_plot` the peak amplitude against the ramp rate.
"""

from __future__ import annotations

import numpy as np

__all__ = ["spinup_plot", "history_plot", "passage_plot", "spinup_figure"]


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6.4, 4.4))
    return ax


def _speed_axis(result, units=None):
    """Speeds in the plot's unit (the unit typed, else rpm for an SI model) and the label."""
    if units is None:
        from ..io.units import Units

        units = Units(result.model)
    label = {"rpm": "rotor speed, rpm", "rad_s": "rotor speed, rad/s",
             "omega": r"rotor speed $\tilde\omega$"}[units.typed]
    return (lambda w: np.asarray(units.speed(w))), label


def spinup_plot(result, ax=None, *, diagram=None, equivalent: bool = False, units=None):
    """Envelope against speed over the fixed-speed limit cycles: ``diagram`` a
    :class:`~groundres.nonlinear.branches.Branches`; when not given, the model's branches
    over the run's speeds by its own method, or by equivalent linearisation with
    ``equivalent`` (:func:`_diagram`)."""
    ax = _axes(ax)
    conv, label = _speed_axis(result, units)
    diagram = _diagram(result, equivalent) if diagram is None else diagram
    seen = set()
    for b in () if diagram is None else diagram.branches:
        amp = b.amplitudes.get(result.coordinate)
        if amp is not None:
            _branch(ax, conv(b.speed), amp, b.stable, "limit cycles", seen)
    ax.plot(conv(result.env_speed), result.env_amplitude, color="C3", lw=1.0,
            label=f"envelope ({'spin-up' if result.speed_to > result.speed_from else 'run-down'})")
    for j in result.jumps:
        ax.axvline(float(conv(j.speed)), color="C3", lw=0.6, ls=":")
    if result.jumps:
        ax.plot([], [], color="C3", lw=0.6, ls=":", label="envelope jumps")
    si = result.model.units == "SI"
    ax.set_xlabel(label)
    ax.set_ylabel(f"{result.coordinate} amplitude, m" if si else
                  rf"{result.coordinate} amplitude ($\tilde x$)")
    ax.set_ylim(bottom=0.0)
    ax.legend(loc="best", fontsize="small")
    return ax


def _diagram(result, equivalent):
    """The limit-cycle branches over the run's speeds by the model's own method (the
    paper's polynomial, or harmonic balance: a few seconds on a failed-damper rotor), or
    by equivalent linearisation with ``equivalent``; None where the model has no nonlinear
    element or the branches cannot be computed."""
    from ..errors import ModelError
    from ..nonlinear.branches import branches
    from ..nonlinear.limit_cycles import methods_for

    lo, hi = float(np.min(result.speeds)), float(np.max(result.speeds))
    if not result.model.elements:
        return None
    method = "el" if equivalent and "el" in methods_for(result.model) else "auto"
    try:
        return branches(result.model, lo, hi, method=method, jumps=False)
    except ModelError:
        return None


def _branch(ax, speed, amplitude, stable, method, seen):
    """One branch, stable parts solid and unstable dashed."""
    stable = np.asarray(stable, dtype=bool)
    cuts = np.nonzero(np.diff(stable.astype(int)))[0] + 1
    bounds = np.concatenate([[0], cuts, [stable.size]])
    for i, j in zip(bounds[:-1], bounds[1:]):
        seg = slice(i, min(j + 1, stable.size))
        name = f"{method} {'stable' if stable[i] else 'unstable'}"
        ax.plot(np.asarray(speed)[seg], np.asarray(amplitude)[seg], color="k",
                lw=1.2 if stable[i] else 0.9, ls="-" if stable[i] else "--",
                label=None if name in seen else name)
        seen.add(name)


def history_plot(result, ax=None, *, units=None):
    """Fuselage coordinate and rotor speed (twin axis) against time."""
    ax = _axes(ax)
    conv, label = _speed_axis(result, units)
    si = result.model.units == "SI"
    j = result.model.fuselage.names.index(result.coordinate)
    ax.plot(result.t, result.states[:, j], lw=0.4, color="C0")
    ax.axvline(result.t_ramp, color="0.5", lw=0.6, ls=":")
    ax.set_xlabel("time, s" if si else r"$\tau = p_0 t$")
    ax.set_ylabel(f"{result.coordinate}" + (", m" if si else r" ($\tilde x$)"))
    twin = ax.twinx()
    twin.plot(result.t, conv(result.speeds), color="C1", lw=1.0)
    twin.set_ylabel(label, color="C1")
    return ax


def passage_plot(study, ax=None):
    """Peak amplitude against ramp rate (log axes) of a PassageStudy."""
    ax = _axes(ax)
    ok = np.isfinite(study.peak_amplitude)
    ax.loglog(study.rates[ok], study.peak_amplitude[ok], "o-", color="C0")
    ax.set_xlabel("ramp rate")
    ax.set_ylabel("peak fuselage amplitude")
    return ax


def spinup_figure(result, diagram=None, equivalent: bool = False, units=None):
    """Two panels: the envelope over the limit-cycle diagram (:func:`spinup_plot`), and
    the time history."""
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(2, 1, figsize=(7.0, 7.6))
    spinup_plot(result, a, diagram=diagram, equivalent=equivalent, units=units)
    history_plot(result, b, units=units)
    fig.tight_layout()
    return fig
