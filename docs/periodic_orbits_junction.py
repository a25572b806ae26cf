"""The branch junction of the exact equations (21)-(23), solved directly (~15 CPU s).

The junction is the singular point of the shooting equations in (orbit, omega~,
nb~) (:func:`groundres.timedomain.orbit_junction.exact_junction`, seeded from the
describing-function junction). The continuation check
(:func:`groundres.timedomain.orbit_branches.branches_joined`, the orbit continued from
the left branch's stable cycle at omega~ = 1.8 to omega~ = 3 on one stable arc)
confirms it: joined just below the solved nb~, separate just above.

    python docs/periodic_orbits_junction.py
"""

import groundres as gr
from groundres.timedomain.orbit_branches import branches_joined
from groundres.timedomain.orbit_junction import exact_junction

model = gr.example("tongue1984")
print("describing function:", gr.junction(model))
jn = exact_junction(model)
print("exact equations:", jn.to_dict())
for nb in (jn.nb - 2e-4, jn.nb + 2e-4):
    print(f"nb~ = {nb:.6f}: joined = {branches_joined(model.with_parameters(nb=nb), 1.8, 3.0)}")
