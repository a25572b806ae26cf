"""Crash-safe chunk store behind a resumable sweep.

A sweep writing ``results.nc`` keeps its completed chunks in the folder
``results.nc.parts/``: a ``manifest.json`` (the sweep's fingerprint, chunk
size and inputs) and one ``chunk_NNNNNN.npz`` per completed chunk. Each chunk
file is written to a temporary name, flushed to disk and renamed
(``os.replace`` is atomic), so a process killed at any instant leaves only
whole chunks behind; a rerun reads which chunks exist and computes the rest.
HDF5-based netCDF files are not safe against a kill mid-write, which is why the
netCDF file is assembled from the chunks rather than appended to.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import tempfile

import numpy as np

from ..errors import ModelError

__all__ = ["ChunkStore"]

_CHUNK = re.compile(r"^chunk_(\d{6,})\.npz$")


class ChunkStore:
    """The ``OUT.parts`` folder of a sweep writing ``OUT``."""

    def __init__(self, out):
        self.out = os.fspath(out)
        self.dir = self.out + ".parts"
        self.manifest_path = os.path.join(self.dir, "manifest.json")

    def manifest(self) -> dict | None:
        """The stored manifest, or None if there is no store."""
        try:
            with open(self.manifest_path, encoding="utf-8") as fh:
                return json.load(fh)
        except FileNotFoundError:
            return None
        except (OSError, json.JSONDecodeError) as exc:
            raise ModelError(f"{self.manifest_path}: unreadable sweep manifest ({exc}); "
                             f"delete {self.dir} or pass overwrite") from None

    def open(self, manifest: dict, *, overwrite: bool = False) -> dict:
        """Create the store, or check an existing one belongs to the same sweep.

        Returns the manifest in force (an existing store keeps its chunk size,
        so the chunk layout of an interrupted run is reused).
        """
        old = self.manifest()
        if old is not None and overwrite:
            self.remove()
            old = None
        if old is not None:
            if old.get("fingerprint") != manifest["fingerprint"]:
                raise ModelError(
                    f"out {self.out!r} holds a different sweep (its inputs differ: fingerprint "
                    f"{old.get('fingerprint', '?')[:12]} vs {manifest['fingerprint'][:12]}); "
                    f"choose another output or overwrite")
            return old
        os.makedirs(self.dir, exist_ok=True)
        self._atomic_write(self.manifest_path,
                           json.dumps(manifest, indent=1, sort_keys=True).encode())
        return manifest

    def done(self) -> list[int]:
        """Indices of the chunks already on disk, ascending."""
        try:
            names = os.listdir(self.dir)
        except FileNotFoundError:
            return []
        return sorted(int(m.group(1)) for m in map(_CHUNK.match, names) if m)

    def path(self, chunk: int) -> str:
        return os.path.join(self.dir, f"chunk_{chunk:06d}.npz")

    def write(self, chunk: int, arrays: dict) -> None:
        """Store one completed chunk atomically."""
        def dump(fh):
            np.savez(fh, **arrays)
        self._atomic_write(self.path(chunk), dump)

    def read(self, chunk: int) -> dict:
        with np.load(self.path(chunk), allow_pickle=False) as data:
            return {k: data[k] for k in data.files}

    def remove(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)

    def _atomic_write(self, path: str, content) -> None:
        fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix=".tmp-")
        try:
            with os.fdopen(fd, "wb") as fh:
                if callable(content):
                    content(fh)
                else:
                    fh.write(content)
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
