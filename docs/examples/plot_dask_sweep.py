"""
A parameter sweep on a local Dask cluster
=========================================

Every limit cycle (analysis ``"lco"``: the paper's polynomial enumeration on this
model) of the ``tongue1984`` model at 60 rotor speeds for three blade dampings,
computed in chunks on a local Dask cluster with :func:`groundres.sweep`. The result is an
``xarray.Dataset`` labelled by the swept parameter, the speed and the solution
number. The workers here are threads of this process (``processes=False``),
which start at once; for real work use processes or an existing scheduler (see
:doc:`/studies`), and pass ``out="results.nc"`` to store the chunks as they
finish and resume after an interruption.
"""

import matplotlib.pyplot as plt
import numpy as np

import groundres as gr
from groundres.studies.cluster import dask_client

with dask_client(workers=2, processes=False) as client:
    res = gr.sweep(gr.example("tongue1984"), "lco", speeds=np.linspace(0.5, 8.0, 60),
                   grid={"nb": [0.036, 0.037, 0.04]}, client=client)

print(f"{res.n_chunks} chunks of {res.chunk_size} points in {res.elapsed:.2f} s, "
      f"points by status: {res.counts}, complete: {res.success}")
ds = res.dataset
print(ds)

# %%
# The largest stable limit cycle at each speed, for each blade damping:

largest = ds.amplitude.where(ds.stable == 1).max("solution")
fig, ax = plt.subplots(figsize=(6.4, 4.2))
for nb in ds.nb.values:
    largest.sel(nb=nb).plot(ax=ax, marker=".", label=rf"$\tilde n_b$ = {nb:g}")
ax.set_xlabel(r"nondimensional rotor speed $\tilde\omega$ (the model's speed unit)")
ax.set_ylabel(r"largest stable $\tilde X$")
ax.set_title("")
ax.legend()
plt.show()
