"""The branch junction of the exact equations (21)-(23), solved directly (~15 CPU s).

The junction is the singular point of the shooting equations in (orbit, omega~,
nb~) (:func:`groundres.timedomain.exact_junction`, seeded from the
describing-function junction). The continuation check
(:func:`groundres.timedomain.branches_joined`, the orbit continued from the
left branch's stable cycle at omega~ = 1.8 to omega~ = 3 on one stable arc)
confirms it: joined just below the solved nb~, separate just above.

    python docs/periodic_orbits_junction.py
"""

from groundres import example
from groundres.nonlinear import branch_junction
from groundres.timedomain import branches_joined, exact_junction

model = example("tongue1984").paper
print("describing function:", branch_junction(model))
jn = exact_junction(model)
print("exact equations:", jn.to_dict())
for nb in (jn.nb - 2e-4, jn.nb + 2e-4):
    print(f"nb~ = {nb:.6f}: joined = {branches_joined(model.with_(nb=nb), 1.8, 3.0)}")
