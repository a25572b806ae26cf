"""How a set of samples is computed: in chunks, each stored as it finishes, here or on Dask.

The samples are drawn at once (reproducibly by seed) and computed in chunks; with
an output file each finished chunk is stored atomically in ``OUT.parts/``
(:class:`~groundres.studies.store.ChunkStore`, keyed by a fingerprint of the
run's inputs) and a rerun computes only the missing chunks: an interrupted chunk
is never stored. With a Dask client each chunk is a task. The chunks stay in
``OUT.parts/`` after the run, so the same call again computes nothing (delete
the folder to free it). The sweep runner (:mod:`groundres.studies.run`) is a grid
of parameter values times speeds; a sample set is not a grid, so its chunks are
run here on the same store and cluster.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os

import numpy as np

from ..numerics.interrupt import check_stop
from ..version import __version__
from .netcdf import NOT_COMPUTED
from .spec import model_inputs
from .store import ChunkStore

__all__ = ["SampleRun", "open_store"]


def open_store(out, fingerprint, overwrite):
    """The :class:`~groundres.studies.store.ChunkStore` of ``out`` opened for this run
    (None without ``out``)."""
    if out is None:
        return None
    store = ChunkStore(out)
    store.open({"fingerprint": fingerprint, "groundres_version": __version__,
                "kind": "reliability"}, overwrite=overwrite)
    return store


class SampleRun:
    """The chunks of one run: their inputs, computing them, putting them together.

    ``compute_chunk`` computes one chunk (the caller passes
    :func:`groundres.studies.growth.compute_chunk`, looked up when the run starts).
    """

    def __init__(self, models, points, speeds, chunk_size, threads, limit_cycle,
                 compute_chunk):
        unc = models.uncertainty
        self.models, self.speeds, self.chunk_size = models, speeds, chunk_size
        self.threads, self.limit_cycle = threads, limit_cycle
        self.values = {k: np.asarray(points[k]) for k in unc.parameters}
        self.n = points.n
        self.failed = np.column_stack([np.asarray(points[k]) > 0.5
                                       for k in unc.failure_names]) \
            if unc.failure_names else np.zeros((self.n, unc.n_blades), dtype=bool)
        self.n_chunks = math.ceil(self.n / chunk_size)
        self.cache = {}
        self.compute_chunk = compute_chunk

    def fingerprint(self, n, method, seed) -> str:
        base = self.models.base
        inputs = {"model": model_inputs(base), "name": base.name,
                  "uncertainty": self.models.uncertainty.to_dict() | {"source": ""},
                  "speeds": self.speeds.tolist(), "n": n, "method": method,
                  "seed": seed, "chunk_size": self.chunk_size}
        if self.limit_cycle is not None:
            inputs["limit_cycle"] = dataclasses.asdict(self.limit_cycle)
        text = json.dumps(inputs, sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()

    def _slice(self, c):
        return slice(c * self.chunk_size, min((c + 1) * self.chunk_size, self.n))

    def inputs(self, c):
        sl = self._slice(c)
        return {k: v[sl] for k, v in self.values.items()}, self.failed[sl]

    def all_chunks(self, store, client):
        """``(chunks, todo, done)``: the stored chunks read, the others computed (and
        stored as each finishes)."""
        done = set(store.done()) if store else set()
        todo = [c for c in range(self.n_chunks) if c not in done]
        chunks = {c: store.read(c) for c in done} if store else {}
        for c, arrays in self.compute(todo, client):
            if store is not None:
                store.write(c, arrays)
            chunks[c] = arrays
        return chunks, todo, done

    def compute(self, todo, client):
        """Yield ``(chunk, arrays)`` as chunks finish."""
        if client is None:
            for c in todo:
                check_stop()
                yield c, self.compute_chunk(self.models, *self.inputs(c), self.speeds,
                                            threads=self.threads or os.cpu_count() or 1,
                                            cache=self.cache, limit_cycle=self.limit_cycle)
            return
        from distributed import as_completed

        remote = client.scatter(self.models, broadcast=True, hash=False)
        futures = {client.submit(self.compute_chunk, remote, *self.inputs(c), self.speeds,
                                 limit_cycle=self.limit_cycle, pure=False): c for c in todo}
        try:
            for future in as_completed(futures):
                yield futures[future], future.result()
                future.release()
        finally:
            client.cancel(list(futures))

    def assemble(self, chunks) -> dict:
        """The chunks' arrays over all samples (``status`` :data:`NOT_COMPUTED` where not
        computed)."""
        k = self.speeds.size
        out = {"growth": np.full((self.n, k), np.nan),
               "status": np.full(self.n, NOT_COMPUTED.code, dtype="U20"),
               "message": np.full(self.n, "not computed", dtype=object)}
        if self.limit_cycle is not None:
            out |= {"exceed": np.full((self.n, k), -1, dtype="int8"),
                    "lc_message": np.full(self.n, "", dtype=object)}
        for c, arrays in chunks.items():
            for key in out:
                out[key][self._slice(c)] = arrays[key]
        return out

