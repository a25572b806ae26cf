"""Plots of the describing-function limit cycles: Figs. 5 and 9-13 of Tongue (1984).

Every ``*_plot`` takes a result and an optional ``ax`` and returns the axes;
stable limit cycles are solid, unstable ones dashed, as in the paper.
``PAPER_FIGURES`` builds the paper's figures from the built-in ``tongue1984``
model (the inferred parameter set, :mod:`groundres.paper.parameters`) at call time.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["branches_plot", "hysteresis_plot", "solution_curve_plot", "junction_curve_plot",
           "damper_waveform_plot", "PAPER_FIGURES"]

_XLABEL = r"nondimensional rotor speed $\tilde\omega$"
_YLABEL = r"fuselage amplitude $\tilde X$"


def _axes(ax):
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 4.4))
    return ax


def _runs(stable):
    """Index ranges of equal stability, each sharing its end point with the next."""
    cuts = np.nonzero(np.diff(stable.astype(int)))[0] + 1
    bounds = np.concatenate([[0], cuts, [stable.size]])
    return [(int(i0), int(min(i1 + 1, stable.size)), bool(stable[i0]))
            for i0, i1 in zip(bounds[:-1], bounds[1:])]


def _branch_lines(ax, branch, x, y, color, label):
    for i0, i1, st in _runs(branch.stable):
        ax.plot(x[i0:i1], y[i0:i1], "-" if st else "--", color=color, lw=1.6, label=label)
        label = None


def branches_plot(result, ax=None, *, color="k", label=None):
    """X~ against omega~ for every branch of a :class:`~groundres.nonlinear.branches.Branches`
    of a scaled model (the paper's groups)."""
    from ..errors import ModelError
    from ..nonlinear.branches import Branches

    if not isinstance(result, Branches):    # a LimitCycles raised AttributeError
        raise ModelError(f"result must be a Branches (the result of branches), got "
                         f"{type(result).__name__}")
    ax = _axes(ax)
    for b in result.branches:
        _branch_lines(ax, b, b.speed, b.amplitude, color, label)
        label = None
    ax.set_xlabel(_XLABEL)
    ax.set_ylabel(_YLABEL)
    ax.set_ybound(lower=0)
    ax.grid(alpha=0.3)
    return ax


def hysteresis_plot(result, ax=None, *, color="k"):
    """Branches with the jumps A -> B (down) and C -> D (up) of Fig. 10 (``result``: a
    :class:`~groundres.nonlinear.branches.Branches` with its jumps)."""
    ax = branches_plot(result, ax, color=color)
    marks = []
    if result.jump_down is not None:
        j = result.jump_down
        marks += [("A", j.speed, j.from_amplitude), ("B", j.speed, j.to_amplitude)]
    if result.jump_up is not None:
        j = result.jump_up
        marks += [("C", j.speed, j.from_amplitude), ("D", j.speed, j.to_amplitude)]
    for (name, w, x), (name2, w2, x2) in zip(marks[::2], marks[1::2]):
        ax.annotate("", xy=(w2, x2), xytext=(w, x),
                    arrowprops=dict(arrowstyle="->", color="tab:red", lw=1.2))
    for name, w, x in marks:
        ax.plot(w, x, "o", color="tab:red", ms=5)
        ax.annotate(name, (w, x), textcoords="offset points", xytext=(6, 4),
                    color="tab:red", fontsize=11, fontweight="bold")
    ax.set_ylim(bottom=0)
    return ax


def solution_curve_plot(branch, ax=None):
    """A branch in the (a~, X~) plane (Fig. 11), split into top/middle/bottom at its folds."""
    ax = _axes(ax)
    cuts = sorted(f.index for f in branch.folds)
    edges = [0] + cuts + [branch.speed.size - 1]
    parts = list(zip(edges[:-1], edges[1:]))
    names = [f"part {k + 1}" for k in range(len(parts))]
    if len(parts) == 3:         # between the folds: middle; the higher outer part: top
        high = [branch.amplitude[i0:i1 + 1].max() for i0, i1 in parts]
        names = (["top", "middle", "bottom"] if high[0] >= high[2]
                 else ["bottom", "middle", "top"])
    styles = {"top": ("-", "tab:blue"), "middle": ("--", "tab:red"),
              "bottom": ("-", "tab:green")}
    for name, (i0, i1) in zip(names, parts):
        ls, col = styles.get(name, ("-", None))
        ax.plot(branch.frequency[i0:i1 + 1], branch.amplitude[i0:i1 + 1], ls, color=col,
                lw=1.8, label=f"{name} branch")
    for f in branch.folds:
        ax.plot(f.frequency, f.amplitude, "ko", ms=4)
    ax.set_xlabel(r"oscillation frequency $\tilde a$")
    ax.set_ylabel(_YLABEL)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=9)
    return ax


def junction_curve_plot(curve, ax=None):
    """nb~_crit against epsilon for each n0~, with the straight-line fit (Fig. 13)."""
    ax = _axes(ax)
    markers = "os^vD"
    for k, n0 in enumerate(curve.n0):
        ax.plot(curve.epsilon, curve.nb[k], markers[k % 5], mfc="none", ms=5 + 3 * k,
                label=rf"$\tilde n_0$ = {n0:g}")
    e = np.linspace(curve.epsilon.min(), curve.epsilon.max(), 50)
    ax.plot(e, curve.slope * e + curve.intercept, "k-", lw=1,
            label=f"fit {curve.slope:.3f} eps + {curve.intercept:.4f} "
                  f"(max dev {curve.max_residual:.1e})")
    ax.set_xlabel(r"hinged mass ratio $\epsilon$")
    ax.set_ylabel(r"blade damping for bifurcation $\tilde n_b$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def damper_waveform_plot(ax=None, *, cycles=2.0):
    """Fig. 5: hydraulic ``x'|x'|`` vs linear ``x'`` for ``x' = sin(a t)``."""
    ax = _axes(ax)
    at = np.linspace(0, 2 * np.pi * cycles, 600)
    v = np.sin(at)
    ax.plot(at, v, "k--", label=r"linear: $\tilde x' = \sin \tilde a\tau$")
    ax.plot(at, v * np.abs(v), "k-", label=r"hydraulic: $\tilde x'|\tilde x'|$")
    ax.plot(at, 8 / (3 * np.pi) * v, ":", color="tab:blue",
            label=r"describing function $\frac{8}{3\pi}\sin\tilde a\tau$ (Eq. 24)")
    ax.set_xlabel(r"$\tilde a \tau$")
    ax.set_ylabel("damper force")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3)
    return ax


# -- the paper's figures ---------------------------------------------------------------
def _model():
    from ..paper.parameters import TONGUE1984

    return TONGUE1984


_NB_COLOURS = {0.2: "tab:blue", 0.1: "tab:green", 0.04: "k", 0.037: "tab:orange",
               0.036: "tab:red"}


def _fig5():
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    damper_waveform_plot(ax)
    ax.set_title("Fig. 5  Hydraulic damper (sin|sin| at) vs linear (sin at)")
    return fig


def _branches(model, lo, hi, ds_max, jumps=False):
    from ..nonlinear.branches import branches

    return branches(model, lo, hi, method="polynomial", ds_max=ds_max, jumps=jumps)


def _fig9(omega_range=(0.5, 3.0)):
    model = _model()
    fig, ax = plt.subplots(figsize=(7.2, 4.8))
    for nb, col in _NB_COLOURS.items():
        d = _branches(model.with_(nb=nb), *omega_range, ds_max=0.02)
        branches_plot(d, ax, color=col, label=rf"$\tilde n_b$ = {nb:g}")
    ax.set_xlim(*omega_range)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8, title="solid stable, dashed unstable", title_fontsize=8)
    ax.set_title("Fig. 9  Limit cycles with the hydraulic landing-gear damper")
    return fig


def _fig10():
    model = _model()
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    hysteresis_plot(_branches(model, 0.5, 2.4, ds_max=0.01, jumps=True), ax)
    ax.set_xlim(0.8, 2.1)
    ax.set_title(rf"Fig. 10  Hysteresis, $\tilde n_b$ = {model.nb:g} (B on the zero "
                 "solution: A lies beyond $\\tilde\\omega_2$)", fontsize=9)
    return fig


def _fig11():
    model = _model()
    d = _branches(model, 0.5, 2.4, ds_max=0.01)
    left = min(d.branches, key=lambda b: b.speed_span[0])
    fig, (ax, axz) = plt.subplots(1, 2, figsize=(10, 4.4))
    solution_curve_plot(left, ax)
    ax.set_title(rf"Fig. 11  $f_1 = f_2 = 0$ in the ($\tilde a$, $\tilde X$) plane, "
                 rf"$\tilde n_b$ = {model.nb:g}", fontsize=9)
    solution_curve_plot(left, axz)
    if left.folds:
        c = min(left.folds, key=lambda f: f.amplitude)
        axz.set_xlim(c.frequency - 0.03, c.frequency + 0.03)
        axz.set_ylim(0, 4 * max(c.amplitude, 1e-3))
    axz.set_title("zoom: the bottom branch near fold C", fontsize=9)
    return fig


def _fig12():
    model = _model()
    fig, ax = plt.subplots(figsize=(7.2, 4.8))
    starts = {}
    for nb, col in ((0.04, "k"), (0.037, "tab:orange")):
        d = _branches(model.with_(nb=nb), 0.5, 8.0, ds_max=0.02)
        branches_plot(d, ax, color=col, label=rf"$\tilde n_b$ = {nb:g}")
        # the right branch: the one reaching the end of the range; its first fold
        right = [f for b in d.branches if b.speed_span[1] >= 8.0 - 1e-9
                 and b.speed_span[0] > 1.5 for f in b.folds]
        starts[nb] = min(right, key=lambda f: f.speed) if right else None
    for name, nb in (("A", 0.04), ("B", 0.037)):
        f = starts[nb]
        if f is not None:
            ax.plot(f.speed, f.amplitude, "o", color="tab:red")
            ax.annotate(name, (f.speed, f.amplitude), xytext=(-12, 6),
                        textcoords="offset points", color="tab:red", fontweight="bold")
    ax.set_xlim(0.5, 8.0)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8, title="solid stable, dashed unstable", title_fontsize=8)
    ax.set_title("Fig. 12  Limit cycles up to omega~ = 8 (right branches start at A, B)")
    return fig


def _fig13():
    from ..nonlinear.junction import junction_curve

    model = _model()
    curve = junction_curve(model, np.linspace(0.01, 0.1, 10), n0_values=[0.0, model.n0, 0.1])
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    junction_curve_plot(curve, ax)
    ax.set_title(r"Fig. 13  $\epsilon$ vs $\tilde n_b$ required for bifurcation")
    return fig


PAPER_FIGURES = {"fig5": _fig5, "fig9": _fig9, "fig10": _fig10, "fig11": _fig11,
                 "fig12": _fig12, "fig13": _fig13}
