"""How a study's chunks are computed, here or on Dask, each stored as it finishes.

A sweep (:mod:`groundres.studies.run`) and a reliability study
(:mod:`groundres.studies.reliability`) split their points or samples into chunks,
each a pure function of the inputs. With an output file each finished chunk is
stored atomically in ``OUT.parts/`` (:class:`~groundres.studies.store.ChunkStore`,
keyed by the fingerprint of the inputs) and a rerun computes only the missing
chunks: an interrupted chunk is never stored, so a study's result does not depend
on how often it was interrupted. The chunks stay in ``OUT.parts/`` after the run,
so the same call again computes nothing (delete the folder to free it). One rule
for every writer: an existing output must hold the same study, or be overwritten.
"""

from __future__ import annotations

import contextlib
import os

from ..errors import ModelError
from ..io.files import is_netcdf
from ..numerics.interrupt import check_stop
from .netcdf import NOT_COMPUTED
from .store import ChunkStore, study_name

__all__ = ["output_path", "open_store", "run_chunks"]


def output_path(out) -> str | None:
    """A study's output ``out`` as a path (None stays None): ModelError for anything but a
    str or os.PathLike (an int reached os.fspath's TypeError)."""
    if out is not None and not isinstance(out, (str, os.PathLike)):
        raise ModelError(f"out must be a file path (str or os.PathLike), got "
                         f"{type(out).__name__} {out!r}"[:200])
    return None if out is None else os.fspath(out)


def open_store(out, manifest: dict, overwrite: bool):
    """``(store, manifest in force)``: the chunk store of ``out`` opened for ``manifest``
    (an existing store keeps its own: a resumed sweep its chunk size), ``(None,
    manifest)`` without ``out``. ModelError for a store of groundres < 0.2, an output
    of another study, or one whose chunk folder is gone (unless ``overwrite``)."""
    out = output_path(out)
    if out is None:
        return None, manifest
    folder = os.path.dirname(os.path.abspath(os.fspath(out)))
    if not os.path.isdir(folder):   # a typo is no folder to create (at the root, even)
        raise ModelError(f"out {os.fspath(out)!r}: its folder {folder!r} does not exist "
                         f"(create it first)")
    store = ChunkStore(out)
    if not overwrite and not store.check_format():
        _check_existing_output(os.fspath(out), manifest, store)
    return store, store.open(manifest, overwrite=overwrite)


def _check_existing_output(out, manifest, store) -> None:
    """An existing netCDF output must hold this study.

    With its chunk folder gone the study cannot be resumed (the netCDF file is not
    trusted as a store: it carries no checksums); only ``overwrite`` recomputes it.
    A chunk folder whose manifest cannot be trusted says nothing about whose output
    this is, so the netCDF file decides.
    """
    if not os.path.exists(out):
        return
    what = study_name(manifest)
    if not is_netcdf(out):
        raise ModelError(f"out {out!r} exists and is not a netCDF file; choose another "
                         f"output or overwrite (--overwrite, overwrite=True)")
    import xarray as xr
    try:
        with xr.open_dataset(out) as old:
            theirs = old.attrs.get("fingerprint")
            missing = sum(int((old[v] == NOT_COMPUTED.code).sum())
                          for v in ("status", "sample_status") if v in old)
    except (OSError, ValueError) as exc:
        raise ModelError(f"out {out!r} exists and is not a readable netCDF file ({exc}); "
                         f"choose another output or overwrite (--overwrite, "
                         f"overwrite=True)") from None
    if theirs != manifest["fingerprint"]:
        raise ModelError(f"out {out!r} exists and holds a different {what}; choose another "
                         f"output or overwrite (--overwrite, overwrite=True)")
    if store.exists():
        return                  # this study's damaged store: recomputed by store.open
    state = "complete" if missing == 0 else f"{missing} points not computed"
    raise ModelError(f"out {out!r} holds this {what} ({state}) but its chunk folder "
                     f"{store.dir!r} is gone, so it cannot be resumed; recompute it with "
                     f"--overwrite (overwrite=True)")


def run_chunks(todo, compute, *, store=None, client=None, task=None, on_chunk=None) -> dict:
    """``{chunk: arrays}`` of the chunks ``todo``, each stored in ``store`` and reported to
    ``on_chunk(chunk)`` as it finishes.

    Here ``compute(chunk)`` one after the other (a stop request is honoured between
    chunks); with a Dask ``client``, the tasks of :func:`groundres.studies.cluster.tasks`
    with the keywords ``task`` (function, payload, args, failed, kwargs).
    """
    if client is None:
        finished = _in_order(todo, compute)
    else:
        from .cluster import tasks

        finished = tasks(client, todo, **task)
    out = {}
    # closed at once when this loop ends by an exception (Ctrl-C): the Dask tasks are
    # cancelled while the client is still open, not when the generator is collected
    with contextlib.closing(finished):
        for c, arrays in finished:
            if store is not None:
                store.write(c, arrays)
            out[c] = arrays
            if on_chunk is not None:
                on_chunk(c)
    return out


def _in_order(todo, compute):
    for c in todo:
        check_stop()
        yield c, compute(c)
