"""Running a sweep: serially or on Dask, in chunks, resumable, to netCDF.

See :mod:`groundres.studies.spec` for what a sweep computes,
:mod:`groundres.studies.netcdf` for the layout of the result and
:mod:`groundres.studies.store` for how completed chunks survive a crash and
why a damaged chunk is computed again rather than trusted. A sweep's result
does not depend on how often it was interrupted: every point is computed by the
same pure function of the inputs, whichever run computes it.
"""

from __future__ import annotations

import collections
import json
import os
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from ..version import __version__
from ..errors import ModelError
from ..io.files import is_netcdf
from ..model.ground import as_model, model_speeds
from ..status import Status
from ..validation import check_bool, check_int, check_options
from .netcdf import NOT_COMPUTED, statuses, sweep_dataset, write_netcdf
from .analyses import get_analysis
from .chunks import open_store, output_path, run_chunks
from .cluster import check_client
from .spec import (Layout, SweepSpec, auto_chunk_size, chunk_bounds, compute_chunk,
                   empty_arrays, iter_chunks, make_spec, warm_up)
from .store import ChunkStore, recomputed_message

__all__ = ["SweepResult", "run_sweep", "sweep", "load_sweep"]


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did, with the labelled result.

    ``dataset`` holds the results (:func:`groundres.studies.netcdf.sweep_dataset`; its
    ``status`` the points' :class:`~groundres.status.Status`), ``out`` the netCDF file
    written. Of the ``n_chunks`` chunks of ``chunk_size`` points, this call computed
    ``computed_chunks`` (``recomputed_chunks`` of them stored before but missing,
    damaged or without a checksum: ``message`` says which) and found
    ``skipped_chunks`` done. ``counts`` gives the points per status name,
    ``failed_points`` those computed without success (an exception, ``"failed"``, or a
    solver's ``"max_iterations"``, ``"not_settled"`` ...). ``status`` is ``SUCCESS``
    when every point was computed (failed points are recorded, not lost),
    ``INTERRUPTED`` when some are missing. ``warm_up`` (Dask): the seconds each worker
    spent loading or compiling kernels before its first chunk, by address.
    """

    dataset: object = field(repr=False)
    out: str | None
    chunk_size: int
    n_chunks: int
    computed_chunks: int
    skipped_chunks: int
    elapsed: float
    warm_up: dict = field(default_factory=dict)
    recomputed_chunks: int = 0
    message: str = ""

    @property
    def method(self) -> str | None:
        """The analysis's method, chosen from the model (the dataset's ``method``
        attribute: ``multiblade``, ``floquet``, ``polynomial``, ``blades`` ...; None for
        an analysis without one)."""
        return self.dataset.attrs.get("method") or None

    @property
    def counts(self) -> dict:
        return dict(sorted(collections.Counter(
            s.code for s in self.dataset["status"].values.ravel()).items()))

    @property
    def failed_points(self) -> int:
        return sum(n for code, n in self.counts.items()
                   if not Status.from_code(code).success and code != NOT_COMPUTED.code)

    @property
    def status(self) -> Status:
        return Status.INTERRUPTED if NOT_COMPUTED.code in self.counts else Status.SUCCESS

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__ if k != "dataset"} | {
            "method": self.method,
            "success": self.success, "n_points": int(self.dataset["status"].size),
            "counts": self.counts, "failed_points": self.failed_points,
            "status": self.status.code}


def sweep(model, analysis: str, speeds=None, grid=None, out=None, *, rpm=None,
          **options) -> SweepResult:
    """A parameter sweep of ``model``: ``analysis`` at every point of ``grid`` x ``speeds``.

    Parameters
    ----------
    model : GroundModel
        The model; the grid's names are its parameters
        (:func:`~groundres.studies.spec.sweep_parameters`).
    analysis : str
        ``"linear"``, ``"lco"``, ``"junction"`` or ``"simulation"``
        (:mod:`groundres.studies.analyses`).
    speeds : array_like, optional
        Rotor speeds in the model's unit (rad/s, or omega~); default 200 over its range.
        ``rpm`` in its place for an SI model.
    grid : dict, optional
        ``{parameter: values}``, outermost first.
    out : str or os.PathLike, optional
        netCDF output (resumable: :func:`run_sweep`).
    **options
        :func:`run_sweep`'s ``chunk_size``, ``client``, ``progress``, ``on_chunk``,
        ``overwrite``.
    """
    check_options(options, run_sweep, "sweep", skip=("spec", "out"))
    if rpm is not None:
        speeds = model_speeds(as_model(model), speeds, rpm, name="speeds", distinct=True)
    return run_sweep(make_spec(model, analysis, speeds, grid), out, **options)


def run_sweep(spec: SweepSpec, out=None, *, chunk_size: int | None = None, client=None,
              progress: bool = False, on_chunk=None, overwrite: bool = False) -> SweepResult:
    """Run ``spec``, storing each chunk as it completes when ``out`` is given.

    Parameters
    ----------
    spec : SweepSpec
    out : str or os.PathLike, optional
        netCDF file to write. Chunks are kept in ``OUT.parts/``; rerunning with
        the same ``out`` and inputs computes only the chunks not yet there.
    chunk_size : int, optional
        Points per chunk (default: about 0.25 s of work, >= 4 chunks per
        worker). An interrupted sweep keeps the chunk size it started with.
    client : distributed.Client, optional
        Run the chunks on this Dask cluster (one task per chunk).
    progress : bool
        Show a tqdm progress bar on stderr when it is a terminal (cleared at the end).
    on_chunk : callable, optional
        ``on_chunk(chunk, n_done, n_chunks)`` after each chunk is stored.
    overwrite : bool
        Discard an existing output (even of a different sweep), or recompute a
        sweep whose chunk folder is gone.
    """
    t0 = time.perf_counter()
    out, client = output_path(out), check_client(client)
    progress, overwrite = check_bool("progress", progress), check_bool("overwrite", overwrite)
    size = auto_chunk_size(spec, _n_workers(client)) if chunk_size is None else chunk_size
    size = check_int("chunk_size", size, 1)
    store, manifest = open_store(out, _manifest(spec, size), overwrite)
    chunk_size = manifest["chunk_size"]
    chunks = list(iter_chunks(spec, chunk_size))
    done = set(store.done()) if store is not None else set()
    todo = [c for c in chunks if c not in done]
    bar = _progress(spec, chunk_size, done, progress)
    count = [len(done)]

    def stored(chunk):
        start, stop = chunk_bounds(spec, chunk, chunk_size)
        bar.update(stop - start)
        count[0] += 1
        if on_chunk is not None:
            on_chunk(chunk, count[0], len(chunks))

    def failed(chunk, exc):                 # a task lost as a whole (Dask)
        start, stop = chunk_bounds(spec, chunk, chunk_size)
        arrays = empty_arrays(get_analysis(spec.analysis), stop - start, Status.FAILED)
        arrays["message"] = np.full(stop - start, f"task failed: {type(exc).__name__}: "
                                                  f"{exc}"[:500])
        return arrays

    warm = client.run(warm_up, spec) if client is not None and todo else {}
    try:
        computed = run_chunks(todo, lambda c: compute_chunk(spec, c, chunk_size), store=store,
                              client=client, on_chunk=stored, task=dict(
                                  function=compute_chunk, payload=spec, failed=failed,
                                  args=lambda c: (c, chunk_size)))
    finally:
        bar.close()
    arrays = ({c: store.read(c) for c in done} if store is not None else {}) | computed
    ds = sweep_dataset(spec, chunk_size, arrays, manifest["attrs"])
    if out is not None:
        write_netcdf(ds, out)
    recomputed = {} if store is None else store.recomputed
    return SweepResult(dataset=ds, out=out, chunk_size=chunk_size, n_chunks=len(chunks),
                       computed_chunks=len(todo), skipped_chunks=len(chunks) - len(todo),
                       elapsed=time.perf_counter() - t0, warm_up=warm,
                       recomputed_chunks=len(recomputed), message=recomputed_message(recomputed))


def _n_workers(client) -> int:
    if client is None:
        return 1
    return max(1, sum(w.get("nthreads", 1) for w in
                      client.scheduler_info()["workers"].values()))


def _manifest(spec: SweepSpec, chunk_size: int) -> dict:
    """The store's manifest, with the layout and the dataset's attributes (the inputs as
    JSON and their fingerprint)."""
    attrs = {"title": f"groundres {spec.analysis} sweep", "groundres_version": __version__,
             "analysis": spec.analysis, "method": get_analysis(spec.analysis).method(
                 spec.model) or "", "model": spec.name, "source": spec.source,
             "units": spec.units, "inputs": json.dumps(spec.to_dict(), default=repr),
             "fingerprint": spec.fingerprint, "chunk_size": chunk_size}
    return {"fingerprint": spec.fingerprint, "chunk_size": chunk_size, "n_points":
            spec.n_points, "groundres_version": __version__, "layout": spec.layout_dict(),
            "attrs": attrs}


def _progress(spec, chunk_size, done, enabled):
    from tqdm import tqdm

    initial = sum(np.subtract(*chunk_bounds(spec, c, chunk_size)[::-1]) for c in done)
    # only on a terminal, and cleared when done or interrupted (no line left behind)
    on = enabled and hasattr(sys.stderr, "isatty") and sys.stderr.isatty()
    return tqdm(total=spec.n_points, initial=int(initial), file=sys.stderr, unit="pt",
                desc=f"{spec.analysis} sweep", disable=not on, leave=False, smoothing=0.1)


def load_sweep(out):
    """The results of the sweep writing ``out``: complete, or as far as it got.

    Reads the chunk folder when it exists (an interrupted sweep: points not yet
    computed, and those of a chunk that fails its checksum, have status
    ``INTERRUPTED``), else the netCDF file; the ``status`` variable holds
    :class:`~groundres.status.Status` members. A store or file of groundres < 0.2
    (integer status codes) is refused (ModelError).
    """
    import xarray as xr

    from ..io.files import file_path

    out = file_path(out, "sweep output")        # 5 raised TypeError from os.fspath
    store = ChunkStore(out)
    manifest = store.manifest()
    if manifest is not None:
        layout = Layout.from_dict(manifest["layout"])
        return sweep_dataset(layout, manifest["chunk_size"],
                             {c: store.read(c) for c in store.done()}, manifest["attrs"])
    if not os.path.exists(out):
        raise ModelError(f"out {out!r}: no sweep results found")
    if not is_netcdf(out):
        raise ModelError(f"out {out!r}: not a netCDF file of sweep results (it does not "
                         f"start as a netCDF file does)")
    try:        # a file of another kind (or a folder) raised xarray's ValueError, OSError
        ds = xr.load_dataset(out)
    except (OSError, ValueError) as exc:
        raise ModelError(f"out {out!r}: not a netCDF file of sweep results "
                         f"({str(exc).splitlines()[0][:160]})") from None
    try:
        return ds.assign(status=ds["status"].copy(data=statuses(ds["status"].values)))
    except (KeyError, TypeError, ValueError) as exc:
        raise ModelError(f"out {out!r}: not a sweep of groundres >= 0.2 ({exc})") from None
