"""Crash-safe, self-checking chunk store behind a resumable sweep.

A sweep writing ``results.nc`` keeps its completed chunks in the folder
``results.nc.parts/``:

``manifest.json``
    the sweep's fingerprint, chunk size and inputs;
``chunk_NNNNNN.npz``
    one file per completed chunk;
``checksums.sha256``
    the SHA-256 of ``manifest.json`` and of every chunk file, one line each in
    the format of ``sha256sum`` (so ``sha256sum -c checksums.sha256`` checks a
    store by hand).

Every file is written to a temporary name ``.tmp-PID-...``, flushed and
fsynced, and renamed (``os.replace`` is atomic); the folder is fsynced so the
rename is durable. The checksum line of a chunk is appended (and fsynced) right
after its rename, so at any instant of a kill a chunk is either recorded with
the checksum of its whole file, or not recorded.

Nothing on disk is trusted without its checksum. When a store is opened, a
chunk whose file is missing, truncated or altered (its SHA-256 differs from the
recorded one), and a chunk file with no recorded checksum, is deleted and left
to be computed again; :attr:`ChunkStore.recomputed` says which and why. A store
whose manifest is missing, unreadable or fails its checksum is discarded as a
whole. Stores written before checksums existed (no ``checksums.sha256``) are
treated the same way: their chunks cannot be told from damaged ones, so they
are recomputed, not trusted (the reason given is ``"no checksum (older
store)"``). Temporary files left by a killed process are removed at the next
open.

A store records that its chunks hold statuses by name (``"status": "names"`` in the
manifest); a store of groundres < 0.2, whose chunks hold integer status codes, is
refused, naming ``--overwrite`` (its analyses' variables and units differ too, so
its chunks are not converted).

HDF5-based netCDF files are not safe against a kill mid-write, which is why the
netCDF file is assembled from the chunks rather than appended to.
"""

from __future__ import annotations

import contextlib
import glob
import hashlib
import io
import json
import os
import re
import shutil

import numpy as np

from ..errors import ModelError
from ..io.files import replacing
from ..numerics.interrupt import shielded

__all__ = ["ChunkStore", "atomic_write", "recomputed_message", "study_name"]

_CHUNK = re.compile(r"^chunk_(\d{6,})\.npz$")
_LINE = re.compile(r"^([0-9a-f]{64})  (\S+)$")
_TMP = re.compile(r"\.tmp-(\d+)(?:-|$)")
MANIFEST, CHECKSUMS = "manifest.json", "checksums.sha256"
#: the manifest's mark of chunks holding statuses by name (groundres >= 0.2)
STATUS_FORMAT = "names"
MISSING, ALTERED, UNRECORDED, OLDER = ("missing", "checksum mismatch", "no checksum",
                                       "no checksum (older store)")


def study_name(manifest: dict) -> str:
    """What a store with ``manifest`` holds, for messages: a sweep, or a reliability study
    (its manifest's ``kind``)."""
    return "reliability study" if manifest.get("kind") == "reliability" else "sweep"


class ChunkStore:
    """The ``OUT.parts`` folder of a sweep writing ``OUT``.

    Attributes
    ----------
    recomputed : dict
        After :meth:`open`: ``{chunk: reason}`` for every stored chunk found
        missing, damaged or unrecorded, and so deleted to be computed again.
    """

    def __init__(self, out):
        self.out = os.fspath(out)
        self.dir = self.out + ".parts"
        self.manifest_path = os.path.join(self.dir, MANIFEST)
        self.checksums_path = os.path.join(self.dir, CHECKSUMS)
        self.recomputed: dict[int, str] = {}
        self._sums: dict[str, str] | None = None

    def exists(self) -> bool:
        """True when the chunk folder is there (whole or not)."""
        return os.path.isdir(self.dir)

    def manifest(self) -> dict | None:
        """The stored manifest, None if there is no store; ModelError if it cannot be trusted."""
        manifest, problem = self._read_manifest()
        if problem is not None:
            raise ModelError(f"{self.manifest_path}: {problem}; rerun the sweep to recompute "
                             f"it, or delete {self.dir}")
        self.check_format(manifest)
        return manifest

    def check_format(self, manifest=None) -> bool:
        """Whether the store's manifest is there and can be trusted (a damaged one is left
        to :meth:`open`, which recomputes the store); ModelError for a store of
        groundres < 0.2."""
        manifest = self._read_manifest()[0] if manifest is None else manifest
        if manifest is not None and manifest.get("status") != STATUS_FORMAT:
            raise ModelError(f"{self.dir} was written by groundres < 0.2 (integer status "
                             f"codes) and cannot be resumed or read; recompute it with "
                             f"--overwrite (overwrite=True), or delete it")
        return manifest is not None

    def open(self, manifest: dict, *, overwrite: bool = False) -> dict:
        """Create the store, or check an existing one belongs to the same sweep.

        Returns the manifest in force (an existing store keeps its chunk size,
        so the chunk layout of an interrupted run is reused). Removes stale
        temporary files, and every chunk that fails its check (see
        :attr:`recomputed`).
        """
        self.remove_stale_temporaries()
        old, problem = (None, None) if overwrite else self._read_manifest()
        if old is not None:
            self.check_format(old)
            if old.get("fingerprint") != manifest["fingerprint"]:
                raise ModelError(
                    f"out {self.out!r}: its chunk folder {self.dir!r} holds a different "
                    f"{study_name(manifest)} (its inputs differ: fingerprint "
                    f"{str(old.get('fingerprint', '?'))[:12]} vs "
                    f"{manifest['fingerprint'][:12]}); choose another output, remove that "
                    f"folder, or overwrite (--overwrite, overwrite=True)")
            self._check_chunks()
            return old
        self.recomputed = {} if overwrite else self._all_chunks(
            OLDER if problem == _NO_CHECKSUMS else f"manifest {problem}")
        return self._create(manifest)

    def done(self) -> list[int]:
        """Indices of the chunks on disk whose file matches its checksum, ascending."""
        sums = self._checksums()
        return [c for c in self._chunk_files() if sums.get(self._name(c)) == self._hash(c)]

    def path(self, chunk: int) -> str:
        return os.path.join(self.dir, self._name(chunk))

    def write(self, chunk: int, arrays: dict) -> None:
        """Store one completed chunk atomically, then record its checksum.

        Ctrl-C and SIGTERM wait for it (milliseconds): a KeyboardInterrupt inside
        ``np.savez`` made zipfile's cleanup raise a ValueError in its place, and the
        command ended in a traceback instead of exit 130 (seen once in CI)."""
        with shielded():
            buffer = io.BytesIO()
            np.savez(buffer, **arrays)
            content = buffer.getvalue()
            atomic_write(self.path(chunk), content)
            self._record(self._name(chunk), hashlib.sha256(content).hexdigest())

    def read(self, chunk: int) -> dict:
        """The arrays of one stored chunk; ModelError if it no longer matches its checksum."""
        with open(self.path(chunk), "rb") as fh:
            content = fh.read()
        if hashlib.sha256(content).hexdigest() != self._checksums().get(self._name(chunk)):
            raise ModelError(f"{self.path(chunk)} was altered after it was checked; rerun the "
                             f"sweep to recompute it")
        with np.load(io.BytesIO(content), allow_pickle=False) as data:
            return {k: data[k] for k in data.files}

    def remove(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)
        self._sums = None

    def remove_stale_temporaries(self) -> list[str]:
        """Delete the temporary files of processes no longer running; returns their paths."""
        head, tail = (glob.escape(p) for p in os.path.split(self.out))
        patterns = (os.path.join(glob.escape(self.dir), ".tmp-*"),
                    os.path.join(head, f".tmp-*-{tail}"), f"{head}{os.sep}{tail}.tmp-*")
        stale = [p for g in patterns for p in glob.glob(g) if not _owner_alive(p)]
        for path in stale:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(path)
        return stale

    # -- private -----------------------------------------------------------------

    @staticmethod
    def _name(chunk: int) -> str:
        return f"chunk_{chunk:06d}.npz"

    def _create(self, manifest: dict) -> dict:
        self.remove()
        os.makedirs(self.dir)
        manifest = manifest | {"checksums": CHECKSUMS, "status": STATUS_FORMAT}
        content = json.dumps(manifest, indent=1, sort_keys=True).encode()
        atomic_write(self.manifest_path, content)
        self._sums = {MANIFEST: hashlib.sha256(content).hexdigest()}
        atomic_write(self.checksums_path, _render(self._sums))
        return manifest

    def _read_manifest(self) -> tuple[dict | None, str | None]:
        """(manifest, None), (None, None) with no store, or (None, what is wrong)."""
        try:
            with open(self.manifest_path, "rb") as fh:
                content = fh.read()
        except FileNotFoundError:
            return None, ("is missing" if self.exists() else None)
        except OSError as exc:
            return None, f"is unreadable ({exc})"
        if not os.path.exists(self.checksums_path):
            return None, _NO_CHECKSUMS if b'"checksums"' not in content else _LOST_CHECKSUMS
        if self._checksums().get(MANIFEST) != hashlib.sha256(content).hexdigest():
            return None, "does not match its checksum"
        try:
            return json.loads(content), None
        except ValueError as exc:       # recorded so: written damaged (a disk error)
            return None, f"is unreadable ({exc})"

    def _check_chunks(self) -> None:
        """Delete chunks that fail their check, noting why; rewrite the checksum file."""
        sums = self._checksums()
        files = set(self._chunk_files())
        recorded = {int(m.group(1)) for m in map(_CHUNK.match, sums) if m}
        bad = {c: MISSING for c in recorded - files}
        for c in sorted(files):
            expected = sums.get(self._name(c))
            if expected is None or expected != self._hash(c):
                bad[c] = UNRECORDED if expected is None else ALTERED
        for c in bad:
            sums.pop(self._name(c), None)
            with contextlib.suppress(FileNotFoundError):
                os.unlink(self.path(c))
        self.recomputed = dict(sorted(bad.items()))
        with open(self.checksums_path, "rb") as fh:
            if fh.read() != _render(sums):
                atomic_write(self.checksums_path, _render(sums))

    def _all_chunks(self, reason: str) -> dict:
        return {c: reason for c in self._chunk_files()}

    def _chunk_files(self) -> list[int]:
        try:
            names = os.listdir(self.dir)
        except FileNotFoundError:
            return []
        return sorted(int(m.group(1)) for m in map(_CHUNK.match, names) if m)

    def _checksums(self) -> dict:
        """``{file name: sha256}`` as recorded; malformed lines (a kill mid-append) ignored."""
        if self._sums is None:
            self._sums = {}
            try:
                with open(self.checksums_path, encoding="ascii", errors="replace") as fh:
                    for m in map(_LINE.match, fh.read().splitlines()):
                        if m:
                            self._sums[m.group(2)] = m.group(1)
            except FileNotFoundError:
                pass
        return self._sums

    def _hash(self, chunk: int) -> str | None:
        try:
            with open(self.path(chunk), "rb") as fh:
                return hashlib.sha256(fh.read()).hexdigest()
        except FileNotFoundError:
            return None

    def _record(self, name: str, digest: str) -> None:
        self._checksums()[name] = digest
        with open(self.checksums_path, "ab") as fh:
            fh.write(_render({name: digest}))
            fh.flush()
            os.fsync(fh.fileno())


_NO_CHECKSUMS = "has no checksums (a store of an older groundres)"
_LOST_CHECKSUMS = f"has lost its {CHECKSUMS}"


def _render(sums: dict) -> bytes:
    return "".join(f"{digest}  {name}\n" for name, digest in sums.items()).encode("ascii")


def atomic_write(path: str, content: bytes) -> None:
    """Write ``content`` to ``path`` so that a kill leaves the old file or the new, whole."""
    with replacing(path) as tmp, open(tmp, "xb") as fh:
        fh.write(content)
        fh.flush()
        os.fsync(fh.fileno())
    fsync_folder(os.path.dirname(tmp))      # where the rename was (a link's target's folder)


def write_netcdf(dataset, path) -> str:
    """Write an xarray ``dataset`` to ``path`` atomically (a temporary file next to it,
    flushed, then renamed: a kill or Ctrl-C leaves the old file or the new, whole);
    returns the path. The temporary carries this process's id like the chunks' do, so
    a killed run's leftover is recognised as stale."""
    path = os.fspath(path)
    with replacing(path) as tmp:
        dataset.to_netcdf(tmp, engine="netcdf4")
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
    fsync_folder(os.path.dirname(tmp))      # where the rename was (a link's target's folder)
    return path


def fsync_folder(folder: str) -> None:
    """Make a rename in ``folder`` durable (a no-op where folders cannot be opened)."""
    try:
        fd = os.open(folder or ".", os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _owner_alive(path: str) -> bool:
    """Whether the process that named the temporary file ``path`` is still running."""
    m = _TMP.search(os.path.basename(path))
    # this process's own id: a leftover of an earlier process that had the same
    # id (containers reuse small ids), since a run removes its temporaries itself
    if m is None or int(m.group(1)) == os.getpid():
        return False
    try:
        os.kill(int(m.group(1)), 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, OSError):
        return True
    return True


def recomputed_message(recomputed: dict) -> str:
    """``"3 stored chunks recomputed (not trusted): 2 checksum mismatch, 1 missing"``."""
    if not recomputed:
        return ""
    reasons = list(recomputed.values())
    counts = ", ".join(f"{reasons.count(r)} {r}" for r in dict.fromkeys(reasons))
    return (f"{len(recomputed)} stored chunk{'s' * (len(recomputed) != 1)} recomputed "
            f"(not trusted): {counts}")
