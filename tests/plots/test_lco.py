"""Smoke and content checks of the limit-cycle figures.

Oracles: properties of what is drawn - the Fig. 10 markers sit at the jump
points computed by :func:`groundres.branches` (its jumps); stable runs are
solid and unstable runs dashed; every paper figure is registered with
``groundres figures``; Fig. 5's curves are sin and sin|sin|.
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from groundres import branches  # noqa: E402
from groundres.cli.figures import paper_figures  # noqa: E402
from groundres.paper.parameters import TONGUE1984  # noqa: E402
from groundres.plots import lco  # noqa: E402


def test_registered():
    assert {"fig5", "fig9", "fig10", "fig11", "fig12", "fig13"} <= set(paper_figures())


def test_fig5_curves():
    fig = lco.PAPER_FIGURES["fig5"]()
    lines = fig.axes[0].get_lines()
    x, lin = lines[0].get_data()
    _, quad = lines[1].get_data()
    assert np.allclose(lin, np.sin(x)) and np.allclose(quad, np.sin(x) * np.abs(np.sin(x)))
    plt.close(fig)


def test_hysteresis_markers_and_styles():
    hy = branches(TONGUE1984, 0.5, 2.4, method="polynomial")
    ax = lco.hysteresis_plot(hy)
    texts = {t.get_text(): t.xy for t in ax.texts}
    assert set("ABCD") <= set(texts)
    assert texts["A"] == (hy.jump_down.speed, hy.jump_down.from_amplitude)
    assert texts["D"] == (hy.jump_up.speed, hy.jump_up.to_amplitude)
    styles = {ln.get_linestyle() for ln in ax.get_lines() if len(ln.get_xdata()) > 1}
    assert {"-", "--"} <= styles
    assert ax.get_ylim()[0] == 0
    plt.close(ax.figure)
