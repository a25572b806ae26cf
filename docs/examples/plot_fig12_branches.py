"""
Limit-cycle branches up to omega~ = 8 (the paper's Fig. 12)
============================================================

Every describing-function limit cycle of the built-in ``tongue1984`` model
(Tongue's parameter set), traced by continuation with
:func:`groundres.branches` for two blade dampings, and drawn
with :func:`groundres.plots.lco.branches_plot`: solid stable, dashed unstable.
At ``nb~ = 0.04`` the large right-hand branch starts at a fold (A); at
``nb~ = 0.037`` it starts at a lower speed (B): as the blade damping falls the
right branch moves towards the left one, which it joins at ``nb~ = 0.0365``.
"""

import matplotlib.pyplot as plt

import groundres as gr
from groundres.plots.lco import branches_plot

model = gr.example("tongue1984")     # the paper's scaled units: speeds are omega~
lo, hi = 0.5, 8.0

fig, ax = plt.subplots(figsize=(7.2, 4.8))
for nb, colour in ((0.04, "k"), (0.037, "tab:orange")):
    diagram = gr.branches(model.with_parameters(nb=nb), lo, hi, method="polynomial",
                          ds_max=0.02, jumps=False)
    branches_plot(diagram, ax, color=colour, label=rf"$\tilde n_b$ = {nb:g}")
    # the right branch reaches the end of the range; it starts at its first fold
    folds = [f for b in diagram.branches if b.speed_span[1] >= hi - 1e-9
             and b.speed_span[0] > 1.5 for f in b.folds]
    start = min(folds, key=lambda f: f.speed)
    ax.plot(start.speed, start.amplitude, "o", color="tab:red")
    print(f"nb~ = {nb:g}: {len(diagram.branches)} branches, right branch from "
          f"omega~ = {start.speed:.3f} (X~ = {start.amplitude:.3f})")

ax.set_xlim(lo, hi)
ax.set_ylim(bottom=0)
ax.legend(fontsize=8, title="solid stable, dashed unstable", title_fontsize=8)
ax.set_title("Limit cycles of the hydraulic landing-gear damper (Fig. 12)")
plt.show()

# %%
# The same figure, annotated as in the paper, is one call:
# ``groundres.plots.lco.PAPER_FIGURES["fig12"]()``.
