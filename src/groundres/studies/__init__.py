"""Parameter sweeps: the spec, the analyses, the resumable run, the chunk store, Dask."""
