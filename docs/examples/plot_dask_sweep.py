"""
A parameter sweep on a local Dask cluster
=========================================

Every describing-function limit cycle (analysis ``"lco"``) of the ``tongue1984``
model at 60 rotor speeds for three blade dampings, computed in chunks on a
local Dask cluster with :func:`groundres.studies.run_sweep`. The result is an
``xarray.Dataset`` labelled by the swept parameter, the speed and the solution
number. The workers here are threads of this process (``processes=False``),
which start at once; for real work use processes or an existing scheduler (see
:doc:`/studies`), and pass ``out="results.nc"`` to store the chunks as they
finish and resume after an interruption.
"""

import matplotlib.pyplot as plt
import numpy as np

from groundres import example
from groundres.studies import dask_client, make_spec, run_sweep

spec = make_spec(example("tongue1984"), "lco", omega=np.linspace(0.5, 8.0, 60),
                 grid={"nb": [0.036, 0.037, 0.04]})
with dask_client(workers=2, processes=False) as client:
    res = run_sweep(spec, client=client)

print(f"{res.n_chunks} chunks of {res.chunk_size} points in {res.elapsed:.2f} s, "
      f"failed points: {res.failed_points}, complete: {res.success}")
ds = res.dataset
print(ds)

# %%
# The largest stable limit cycle at each speed, for each blade damping:

largest = ds.amplitude.where(ds.stable == 1).max("solution")
fig, ax = plt.subplots(figsize=(6.4, 4.2))
for nb in ds.nb.values:
    largest.sel(nb=nb).plot(ax=ax, marker=".", label=rf"$\tilde n_b$ = {nb:g}")
ax.set_xlabel(r"nondimensional rotor speed $\tilde\omega$")
ax.set_ylabel(r"largest stable $\tilde X$")
ax.set_title("")
ax.legend()
plt.show()
