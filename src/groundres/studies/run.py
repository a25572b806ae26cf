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
from ..status import Status
from .netcdf import NOT_COMPUTED, statuses, sweep_dataset, write_netcdf
from .analyses import get_analysis
from .spec import (Layout, SweepSpec, auto_chunk_size, chunk_bounds, compute_chunk,
                   iter_chunks, make_spec)
from .store import ChunkStore, recomputed_message

__all__ = ["SweepResult", "run_sweep", "sweep", "load_sweep"]


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did, with the labelled result.

    Attributes
    ----------
    dataset : xarray.Dataset
        The results (:func:`groundres.studies.netcdf.sweep_dataset`); its ``status``
        holds :class:`~groundres.status.Status` members (their names in the file).
    out : str or None
        The netCDF file written.
    chunk_size, n_chunks : int
        Points per chunk and number of chunks.
    computed_chunks, skipped_chunks : int
        Chunks computed by this call, and found already done on disk.
    recomputed_chunks : int
        Of ``computed_chunks``, those that had been stored but were found
        missing, damaged or without a checksum, so computed again.
    counts : dict
        Points per status name (``{"success": 380, "failed": 2}``).
    failed_points : int
        Points computed without success (an exception, ``"failed"``, or a solver
        that did not succeed: ``"max_iterations"``, ``"not_settled"`` ...).
    elapsed : float
        Wall-clock seconds of this call.
    warm_up : dict
        Dask only: seconds each worker spent warming up (compiling or loading
        cached kernels) before its first chunk, by worker address.
    status : Status
        ``SUCCESS`` when every point was computed (failed points are recorded,
        not lost), ``INTERRUPTED`` when some chunks are missing.
    success : bool
        ``status.success``.
    message : str
        What was recomputed and why (empty when nothing was).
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
        """True when every point was computed (failed points are recorded, not lost)."""
        return self.status.success

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__ if k != "dataset"} | {
            "success": self.success, "n_points": int(self.dataset["status"].size),
            "counts": self.counts, "failed_points": self.failed_points,
            "status": self.status.code}


def sweep(model, analysis: str, speeds=None, grid=None, out=None, **options) -> SweepResult:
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
    grid : dict, optional
        ``{parameter: values}``, outermost first.
    out : str or os.PathLike, optional
        netCDF output (resumable: :func:`run_sweep`).
    **options
        :func:`run_sweep`'s ``chunk_size``, ``client``, ``progress``, ``on_chunk``,
        ``overwrite``.
    """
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
        Show a tqdm progress bar on stderr.
    on_chunk : callable, optional
        ``on_chunk(chunk, n_done, n_chunks)`` after each chunk is stored.
    overwrite : bool
        Discard an existing output (even of a different sweep), or recompute a
        sweep whose chunk folder is gone.
    """
    t0 = time.perf_counter()
    out = None if out is None else os.fspath(out)
    store, chunk_size, done = _prepare(spec, out, chunk_size, _n_workers(client), overwrite)
    recomputed = {} if store is None else store.recomputed
    chunks = list(iter_chunks(spec, chunk_size))
    todo = [c for c in chunks if c not in done]
    sink = _Sink(spec, store, chunk_size, len(chunks), done, progress, on_chunk)
    warm = {}
    try:
        if client is None:
            for chunk in todo:
                sink(chunk, compute_chunk(spec, chunk, chunk_size))
        else:
            from .cluster import run_chunks
            warm = run_chunks(client, spec, todo, chunk_size, sink)
    finally:
        sink.bar.close()
    ds = sweep_dataset(spec, chunk_size, sink.stored(), _attrs(spec, chunk_size))
    if out is not None:
        write_netcdf(ds, out)
    return SweepResult(dataset=ds, out=out, chunk_size=chunk_size, n_chunks=len(chunks),
                       computed_chunks=len(todo), skipped_chunks=len(chunks) - len(todo),
                       elapsed=time.perf_counter() - t0, warm_up=warm,
                       recomputed_chunks=len(recomputed), message=recomputed_message(recomputed))


def _prepare(spec, out, chunk_size, workers, overwrite):
    """The chunk store (or None), the chunk size in force and the chunks already done."""
    if out is None:
        size = auto_chunk_size(spec, workers) if chunk_size is None else chunk_size
        return None, _check_chunk_size(size), set()
    store = ChunkStore(out)
    if not overwrite:
        store.check_format()    # a store of groundres < 0.2 is refused, naming --overwrite
    _check_existing_output(spec, out, store, overwrite)
    size = auto_chunk_size(spec, workers) if chunk_size is None else chunk_size
    size = store.open(_manifest(spec, size), overwrite=overwrite)["chunk_size"]
    return store, _check_chunk_size(size), set(store.done())


class _Sink:
    """Receives each completed chunk: stores it, advances the bar, calls back."""

    def __init__(self, spec, store, chunk_size, n_chunks, done, progress, on_chunk):
        self.spec, self.store, self.chunk_size = spec, store, chunk_size
        self.n_chunks, self.count, self.on_chunk = n_chunks, len(done), on_chunk
        self.memory = {}
        self.bar = _progress(spec, chunk_size, done, progress)

    def __call__(self, chunk, arrays):
        if self.store is not None:
            self.store.write(chunk, arrays)
        else:
            self.memory[chunk] = arrays
        self.count += 1
        start, stop = chunk_bounds(self.spec, chunk, self.chunk_size)
        self.bar.update(stop - start)
        if self.on_chunk is not None:
            self.on_chunk(chunk, self.count, self.n_chunks)

    def stored(self) -> dict:
        if self.store is None:
            return self.memory
        return {c: self.store.read(c) for c in self.store.done()}


def _check_chunk_size(chunk_size) -> int:
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, (int, np.integer)) \
            or chunk_size < 1:
        raise ModelError(f"chunk_size must be an integer >= 1, got {chunk_size!r}")
    return int(chunk_size)


def _n_workers(client) -> int:
    if client is None:
        return 1
    return max(1, sum(w.get("nthreads", 1) for w in
                      client.scheduler_info()["workers"].values()))


def _manifest(spec: SweepSpec, chunk_size: int) -> dict:
    return {"fingerprint": spec.fingerprint, "chunk_size": _check_chunk_size(chunk_size),
            "n_points": spec.n_points, "groundres_version": __version__,
            "layout": spec.layout_dict(), "attrs": _attrs(spec, chunk_size)}


def _attrs(spec: SweepSpec, chunk_size: int) -> dict:
    """The dataset's attributes: the inputs (as JSON) and their fingerprint."""
    method = get_analysis(spec.analysis).method(spec.model)
    return {"title": f"groundres {spec.analysis} sweep", "groundres_version": __version__,
            "analysis": spec.analysis, "method": method or "", "model": spec.name,
            "source": spec.source, "units": spec.units,
            "inputs": json.dumps(spec.to_dict(), default=repr),
            "fingerprint": spec.fingerprint, "chunk_size": int(chunk_size)}


def _check_existing_output(spec, out, store, overwrite) -> None:
    """An existing netCDF output must belong to this sweep (or be overwritten).

    With its chunk folder gone the sweep cannot be resumed (the netCDF file is
    not trusted as a store: it carries no checksums); only ``overwrite``
    recomputes it. A chunk folder whose manifest cannot be trusted says
    nothing about whose output this is, so the netCDF file decides.
    """
    if overwrite or not os.path.exists(out) or _trusted_store(store):
        return
    import xarray as xr
    try:
        with xr.open_dataset(out) as old:
            fingerprint = old.attrs.get("fingerprint")
            missing = (int((old["status"] == NOT_COMPUTED.code).sum()) if "status" in old
                       else -1)
    except (OSError, ValueError) as exc:
        raise ModelError(f"out {out!r} exists and is not a readable netCDF file ({exc}); "
                         f"choose another output or overwrite") from None
    if fingerprint != spec.fingerprint:
        raise ModelError(f"out {out!r} exists and holds a different sweep; choose another "
                         f"output or overwrite")
    if store.exists():
        return                  # this sweep's damaged store: recomputed by store.open
    state = "complete" if missing == 0 else (
        f"{missing} points not computed" if missing > 0 else "unreadable status")
    raise ModelError(f"out {out!r} holds this sweep ({state}) but its chunk folder "
                     f"{store.dir!r} is gone, so it cannot be resumed; recompute it with "
                     f"--overwrite (overwrite=True)")


def _trusted_store(store) -> bool:
    try:
        return store.manifest() is not None
    except ModelError:
        return False


def _progress(spec, chunk_size, done, enabled):
    from tqdm import tqdm

    initial = sum(np.subtract(*chunk_bounds(spec, c, chunk_size)[::-1]) for c in done)
    return tqdm(total=spec.n_points, initial=int(initial), file=sys.stderr, unit="pt",
                desc=f"{spec.analysis} sweep", disable=not enabled, smoothing=0.1)


def load_sweep(out):
    """The results of the sweep writing ``out``: complete, or as far as it got.

    Reads the chunk folder when it exists (an interrupted sweep: points not yet
    computed, and those of a chunk that fails its checksum, have status
    ``INTERRUPTED``), else the netCDF file; the ``status`` variable holds
    :class:`~groundres.status.Status` members. A store or file of groundres < 0.2
    (integer status codes) is refused (ModelError).
    """
    import xarray as xr

    out = os.fspath(out)
    store = ChunkStore(out)
    manifest = store.manifest()
    if manifest is not None:
        layout = Layout.from_dict(manifest["layout"])
        return sweep_dataset(layout, manifest["chunk_size"],
                             {c: store.read(c) for c in store.done()}, manifest["attrs"])
    if not os.path.exists(out):
        raise ModelError(f"out {out!r}: no sweep results found")
    ds = xr.load_dataset(out)
    try:
        return ds.assign(status=ds["status"].copy(data=statuses(ds["status"].values)))
    except (KeyError, TypeError, ValueError) as exc:
        raise ModelError(f"out {out!r}: not a sweep of groundres >= 0.2 ({exc})") from None
