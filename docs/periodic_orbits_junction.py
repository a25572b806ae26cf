"""The branch junction of the exact equations (21)-(23), by bisection on nb~ (~2 CPU min).

The left and right branches are joined when the exact orbit continued from
the left branch's stable cycle at omega~ = 1.25 runs to omega~ = 6 without a
fold; they are separate when it folds back (and ends at the Hopf point).

    python docs/periodic_orbits_junction.py
"""

from groundres import get_example
from groundres.nonlinear import branch_junction
from groundres.timedomain import exact_junction

model = get_example("tongue1984").model
print("describing function:", branch_junction(model))
print("exact equations:", exact_junction(model, (0.033, 0.036), seed_omega=1.25,
                                         omega_max=6.0, tol=1e-4).to_dict())
