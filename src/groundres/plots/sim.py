"""Plots of the time-domain verification: Figs. 6 and A1 of Tongue (1984), and more.

Every ``*_plot`` takes a result and an optional ``ax`` and returns the axes.
``PAPER_FIGURES`` builds the paper's figures at call time:

``fig6``
    Eq. (25) (nonlinear, solid) against Eq. (26) (quasilinear, dashed) in the
    phase plane, a strongly nonlinear case (forcing at resonance, all damping
    from the quadratic damper, ``b F / wn^2 = 10``).
``figA1``
    Harmonic content of the steady fuselage motion: the limit-cycle (DF) line
    against the spectrum of a simulation with the blade inertial nonlinearities
    (A2), built-in ``tongue1984`` model (nb~ = 0.04, a Fig. 9 case) at
    omega~ = 1.5 with kappa = 1 (blade lag about 19 deg).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["forced_phase_plot", "harmonic_content_plot", "periodic_branch_plot",
           "threshold_plot", "PAPER_FIGURES"]

FIG6_CASE = dict(b=1.0, wn=1.0, force=10.0, w=1.0)
FIGA1_CASE = dict(omega=1.5, kappa=1.0)


def _axes(ax, size=(6.0, 4.4)):
    if ax is None:
        _, ax = plt.subplots(figsize=size)
    return ax


def forced_phase_plot(comparison, ax=None):
    """Phase plane ``(x, x')`` of a :class:`~groundres.timedomain.harmonics.ForcedComparison`."""
    ax = _axes(ax, (5.2, 5.0))
    c = comparison
    ax.plot(c.x, c.v, "-", color="k", lw=1.6, label=r"nonlinear, Eq. (25): $b\dot x|\dot x|$")
    ax.plot(c.x_ql, c.v_ql, "--", color="k", lw=1.4,
            label=r"quasilinear, Eq. (26): $\frac{8\omega A b}{3\pi}\dot x$")
    ax.set_xlabel(r"$x$")
    ax.set_ylabel(r"$\dot x$")
    ax.set_aspect("equal", adjustable="datalim")
    lo, hi = c.radius_range
    ax.set_title(f"b = {c.b:g}, $\\omega_n$ = {c.wn:g}, F = {c.force:g}, "
                 f"$\\omega$ = {c.w:g}: radius / A in [{lo:.3f}, {hi:.3f}]", fontsize=9)
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    return ax


def harmonic_content_plot(contents, ax=None, *, log=True):
    """Spectra of :class:`~groundres.timedomain.harmonics.HarmonicContent` results and the DF line.

    ``contents``: one result or a sequence; the DF line is drawn from the first.
    """
    ax = _axes(ax)
    contents = [contents] if not isinstance(contents, (list, tuple)) else list(contents)
    styles = {"second_order": ("-", "k", "simulation, blade nonlinearities (A2)"),
              "exact": ("-", "tab:red", "simulation, full equations (A1)"),
              "linear": (":", "tab:blue", "simulation, Eqs. (21)-(23)")}
    for h in contents:
        ls, color, label = styles[h.kinematics]
        ax.plot(h.frequency, h.amplitude, ls, color=color, lw=1.2, label=label)
    first = contents[0]
    ax.vlines(first.cycle_frequency, 1e-12 if log else 0.0, first.cycle_amplitude, color="k",
              lw=3.0, alpha=0.45, label="limit cycle analysis (describing function)")
    ax.plot([first.cycle_frequency], [first.cycle_amplitude], "o", color="k", ms=5, alpha=0.6)
    if log:
        ax.set_yscale("log")
        ax.set_ylim(first.cycle_amplitude * 1e-6, first.cycle_amplitude * 3)
    ax.set_xlim(0, 4 * first.cycle_frequency)
    ax.set_xlabel(r"frequency $\tilde a$")
    ax.set_ylabel(r"amplitude of $\tilde x$")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return ax


def periodic_branch_plot(branch, ax=None, *, color="k", df=True):
    """First-harmonic amplitude of an :class:`~groundres.timedomain.orbit_branches.OrbitBranch`
    against speed (solid Floquet-stable, dashed unstable), with the limit cycles' dots."""
    ax = _axes(ax)
    st = branch.stable
    cuts = np.nonzero(np.diff(st.astype(int)))[0] + 1
    edges = np.concatenate([[0], cuts, [st.size]])
    for i0, i1 in zip(edges[:-1], edges[1:]):
        j1 = min(i1 + 1, st.size)
        ax.plot(branch.speed[i0:j1], branch.harmonic[i0:j1], "-" if st[i0] else "--",
                color=color, lw=1.6)
    if df:
        good = branch.approx_found
        ax.plot(branch.speed[good], branch.approx_amplitude[good], ".", color="tab:orange",
                ms=3, label="limit cycles (approximation)")
    for f in branch.folds:
        ax.axvline(f, color=color, lw=0.6, alpha=0.5)
    ax.set_xlabel(r"rotor speed ($\tilde\omega$ or rad/s)")
    ax.set_ylabel(r"first-harmonic amplitude $\tilde X$")
    ax.grid(alpha=0.3)
    return ax


def threshold_plot(result, ax=None, *, label=None):
    """Critical perturbation amplitude against speed of a
    :class:`~groundres.timedomain.threshold.BasinThreshold`."""
    ax = _axes(ax)
    ok = result.row_success
    ax.plot(result.speeds[ok], result.critical_amplitude[ok], "o-", ms=4,
            label=label or f"direction {result.direction!r}")
    ax.set_xlabel(r"rotor speed ($\tilde\omega$ or rad/s)")
    ax.set_ylabel("smallest perturbation reaching the large cycle")
    ax.grid(alpha=0.3)
    return ax


def _fig6():
    from ..timedomain.harmonics import forced_comparison

    ax = forced_phase_plot(forced_comparison(**FIG6_CASE))
    ax.figure.suptitle("Fig. 6  Nonlinear system (solid) vs quasilinearized system (dashed)",
                       fontsize=10)
    return ax.figure


def _figA1():
    from ..model.ground import GroundModel
    from ..paper.parameters import TONGUE1984
    from ..timedomain.harmonics import harmonic_content

    paper = TONGUE1984.with_(kappa=FIGA1_CASE["kappa"])
    model = GroundModel.from_paper(paper)
    w = FIGA1_CASE["omega"]
    runs = [harmonic_content(model, w, kinematics=k) for k in ("second_order", "linear")]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 7.2), sharex=True)
    harmonic_content_plot(runs, top, log=False)
    harmonic_content_plot(runs, bottom, log=True)
    top.set_xlabel("")
    fig.suptitle(f"Fig. A1  Harmonic content of steady-state motion, tongue1984, "
                 f"$\\tilde n_b$ = {paper.nb:g}, $\\tilde\\omega$ = {w:g}, "
                 f"$\\kappa$ = {paper.kappa:g}", fontsize=10)
    return fig


PAPER_FIGURES = {"fig6": _fig6, "figA1": _figA1}
