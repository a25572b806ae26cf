"""Plots of a spin-up or run-down (``groundres spinup --plot``).

:func:`spinup_plot` draws the envelope of the motion against the rotor speed on
top of the fixed-speed limit cycles (stable solid, unstable dashed, as in Tongue
1984, Figs. 10 and 12): the describing-function branches of the paper's model, the
equivalent-linearisation branches of a GroundModel (on request); and marks the
envelope's jumps; :func:`history_plot` the fuselage motion and the speed against time;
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


def _speed_axis(result):
    """Speeds in the plot's unit (rpm for an SI model) and the axis label."""
    if result.si:
        from ..model.units import rad_s_to_rpm

        return (lambda w: np.asarray(rad_s_to_rpm(w))), "rotor speed, rpm"
    return (lambda w: np.asarray(w)), r"rotor speed $\tilde\omega$"


def spinup_plot(result, ax=None, *, diagram=None, equivalent: bool = False):
    """Envelope against speed over the fixed-speed limit cycles: ``diagram`` a
    BranchDiagram (describing function) or an EquivalentDiagram (equivalent
    linearisation); when not given, computed over the run's speeds (:func:`_diagram`)
    for a PaperForm, and for a GroundModel with ``equivalent`` (a few seconds)."""
    ax = _axes(ax)
    conv, label = _speed_axis(result)
    diagram = _diagram(result, equivalent) if diagram is None else diagram
    seen = set()
    for b in () if diagram is None else diagram.branches:
        if hasattr(b, "omega"):                         # describing function, omega~
            _branch(ax, b.omega, b.amplitude, b.stable, "DF", seen)
        else:                                           # equivalent linearisation
            amp = b.amplitudes.get(result.coordinate)
            if amp is not None:
                _branch(ax, conv(b.speed), amp, b.stable, "EL", seen)
    ax.plot(conv(result.env_speed), result.env_amplitude, color="C3", lw=1.0,
            label=f"envelope ({'spin-up' if result.speed_to > result.speed_from else 'run-down'})")
    for j in result.jumps:
        ax.axvline(float(conv(j.speed)), color="C3", lw=0.6, ls=":")
    if result.jumps:
        ax.plot([], [], color="C3", lw=0.6, ls=":", label="envelope jumps")
    ax.set_xlabel(label)
    ax.set_ylabel("fuselage amplitude, m" if result.si else r"fuselage amplitude $\tilde X$")
    ax.set_ylim(bottom=0.0)
    ax.legend(loc="best", fontsize="small")
    return ax


def _diagram(result, equivalent):
    """The limit-cycle diagram over the run's speeds: the DF branches of the paper's
    model (Tongue 1984, Figs. 10, 12); for a GroundModel its equivalent-linearisation
    branches, cheaply (4 seeds, coarse scan and steps: a few seconds; None when the
    model has no nonlinear element)."""
    from ..errors import ModelError
    from ..model.paper_form import PaperForm

    lo, hi = float(np.min(result.speeds)), float(np.max(result.speeds))
    if isinstance(result.model, PaperForm):
        from ..nonlinear.polynomial_branches import branch_diagram

        return branch_diagram(result.model, (lo, hi))
    if not equivalent:
        return None
    from ..nonlinear import equivalent_branches

    try:
        return equivalent_branches(result.model, lo, hi, n_seeds=4, n_scan=40, ds=0.05,
                                   ds_max=0.4)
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


def history_plot(result, ax=None):
    """Fuselage coordinate and rotor speed (twin axis) against time."""
    ax = _axes(ax)
    conv, label = _speed_axis(result)
    j = 0 if not result.coordinate else _index(result)
    ax.plot(result.t, result.states[:, j], lw=0.4, color="C0")
    ax.axvline(result.t_ramp, color="0.5", lw=0.6, ls=":")
    ax.set_xlabel("time, s" if result.si else r"$\tau = p_0 t$")
    ax.set_ylabel(f"{result.coordinate}" + (", m" if result.si else r" ($\tilde x$)"))
    twin = ax.twinx()
    twin.plot(result.t, conv(result.speeds), color="C1", lw=1.0)
    twin.set_ylabel(label, color="C1")
    return ax


def _index(result):
    names = getattr(result.model, "fuselage", None)
    names = names.names if names is not None else ("x",)
    return names.index(result.coordinate) if result.coordinate in names else 0


def passage_plot(study, ax=None):
    """Peak amplitude against ramp rate (log axes) of a PassageStudy."""
    ax = _axes(ax)
    ok = np.isfinite(study.peak_amplitude)
    ax.loglog(study.rates[ok], study.peak_amplitude[ok], "o-", color="C0")
    ax.set_xlabel("ramp rate")
    ax.set_ylabel("peak fuselage amplitude")
    return ax


def spinup_figure(result, diagram=None, equivalent: bool = False):
    """Two panels: the envelope over the limit-cycle diagram (:func:`spinup_plot`), and
    the time history."""
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(2, 1, figsize=(7.0, 7.6))
    spinup_plot(result, a, diagram=diagram, equivalent=equivalent)
    history_plot(result, b)
    fig.tight_layout()
    return fig
