"""The chunk store trusts nothing without its checksum; damage is recomputed, not kept.

Oracles: (i) identity: a sweep resumed from a damaged store (a chunk truncated,
a byte flipped, a chunk file deleted, a checksum line lost, the manifest
damaged, a store without checksums, an interruption between a chunk's rename and
its checksum line) equals, bit for bit, the same sweep run without interruption
(``xarray.testing.assert_identical`` on the netCDF files, attributes included,
and numpy equality of every variable); (ii) the count of recomputed chunks is
the number of chunks damaged, by reason; (iii) the checksum file is checked by
an independent SHA-256 implementation, ``sha256sum -c`` (skipped where the tool
is missing).
"""

import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from groundres import ModelError, Status
from groundres.io.reader import example
from groundres.studies.netcdf import write_netcdf
from groundres.studies.run import load_sweep, run_sweep
from groundres.studies.spec import make_spec
from groundres.studies.store import CHECKSUMS, MANIFEST

SPEC = make_spec(example("tongue1984"), "linear", np.linspace(0.5, 8.0, 40),
                 {"nb": [0.04, 0.1, 0.2]})
SIZE = 10                                        # 12 chunks


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "r.nc"
    run_sweep(SPEC, out, chunk_size=SIZE)
    return xr.load_dataset(out)


def _same(out, reference):
    got = xr.load_dataset(out)
    xr.testing.assert_identical(got, reference)
    for name in reference.variables:
        np.testing.assert_array_equal(got[name].values, reference[name].values)


def _finished(tmp_path):
    out = tmp_path / "r.nc"
    run_sweep(SPEC, out, chunk_size=SIZE)
    return out, tmp_path / "r.nc.parts"


def _truncate(path):
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])


def _flip(path):
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0x01
    path.write_bytes(bytes(data))


def _drop_checksum(path):
    sums = path.parent / CHECKSUMS
    sums.write_text("".join(line for line in sums.read_text().splitlines(keepends=True)
                            if not line.endswith(f"  {path.name}\n")))


@pytest.mark.parametrize("damage,reason", [
    (_truncate, "checksum mismatch"), (_flip, "checksum mismatch"),
    (os.unlink, "missing"), (_drop_checksum, "no checksum")])
def test_a_damaged_chunk_is_recomputed(tmp_path, reference, damage, reason):
    out, parts = _finished(tmp_path)
    os.unlink(out)
    damage(parts / "chunk_000003.npz")
    partial = load_sweep(out)                    # the damaged chunk reads as not computed
    assert (partial["status"].values.reshape(-1)[30:40] == Status.INTERRUPTED).all()
    assert int((partial["status"] == Status.SUCCESS).sum()) == SPEC.n_points - SIZE
    computed = []
    res = run_sweep(SPEC, out, on_chunk=lambda c, *_: computed.append(c))
    assert computed == [3] and res.recomputed_chunks == 1 and res.skipped_chunks == 11
    assert res.message == f"1 stored chunk recomputed (not trusted): 1 {reason}"
    _same(out, reference)
    again = run_sweep(SPEC, out)
    assert again.computed_chunks == again.recomputed_chunks == 0 and again.message == ""


def test_several_damages_are_counted_by_reason(tmp_path, reference):
    out, parts = _finished(tmp_path)
    _truncate(parts / "chunk_000000.npz")
    _flip(parts / "chunk_000005.npz")
    _flip(parts / "chunk_000011.npz")
    os.unlink(parts / "chunk_000007.npz")
    res = run_sweep(SPEC, out)
    assert res.recomputed_chunks == res.computed_chunks == 4
    assert res.message == ("4 stored chunks recomputed (not trusted): "
                           "3 checksum mismatch, 1 missing")
    _same(out, reference)


def test_a_store_without_checksums_is_recomputed(tmp_path, reference):
    """Decision (see groundres.studies.store): chunks of an older store cannot be told
    from damaged ones, so none is trusted."""
    out, parts = _finished(tmp_path)
    os.unlink(parts / CHECKSUMS)
    manifest = parts / MANIFEST
    manifest.write_text(manifest.read_text().replace(f'"checksums": "{CHECKSUMS}",', ""))
    with pytest.raises(ModelError, match="has no checksums"):
        load_sweep(out)
    res = run_sweep(SPEC, out, chunk_size=SIZE)   # the same command again
    assert res.recomputed_chunks == res.computed_chunks == 12
    assert res.message.endswith("12 no checksum (older store)")
    _same(out, reference)


@pytest.mark.parametrize("what", ["flip", "delete checksums", "delete manifest"])
def test_a_damaged_manifest_discards_the_store(tmp_path, reference, what):
    out, parts = _finished(tmp_path)
    {"flip": lambda: _flip(parts / MANIFEST), "delete checksums":
     lambda: os.unlink(parts / CHECKSUMS), "delete manifest":
     lambda: os.unlink(parts / MANIFEST)}[what]()
    with pytest.raises(ModelError, match="rerun the sweep to recompute"):
        load_sweep(out)
    res = run_sweep(SPEC, out, chunk_size=SIZE)   # the same command again
    assert res.recomputed_chunks == res.computed_chunks == 12
    assert "12 manifest " in res.message
    _same(out, reference)


def test_a_damaged_store_does_not_hide_another_sweeps_output(tmp_path):
    out, parts = _finished(tmp_path)
    _flip(parts / MANIFEST)
    other = make_spec(example("tongue1984"), "linear", np.linspace(0.5, 8.0, 40),
                      {"nb": [0.3]})
    before = out.read_bytes()
    with pytest.raises(ModelError, match="exists and holds a different sweep"):
        run_sweep(other, out)
    assert out.read_bytes() == before


@pytest.mark.parametrize("complete", [True, False])
def test_a_deleted_chunk_folder_needs_overwrite(tmp_path, reference, complete):
    out, parts = _finished(tmp_path)
    if not complete:                             # the .nc of an unfinished sweep
        for c in (2, 4):
            os.unlink(parts / f"chunk_{c:06d}.npz")
        write_netcdf(load_sweep(out), out)
    shutil.rmtree(parts)
    state = "complete" if complete else f"{2 * SIZE} points not computed"
    with pytest.raises(ModelError, match=rf"\({state}\) but its chunk folder .* is gone, so "
                                         r"it cannot be resumed; recompute it with "
                                         r"--overwrite \(overwrite=True\)"):
        run_sweep(SPEC, out)
    res = run_sweep(SPEC, out, chunk_size=SIZE, overwrite=True)
    assert res.computed_chunks == 12 and res.recomputed_chunks == 0
    _same(out, reference)


def _dead_pid():
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_stale_temporaries_are_removed_at_the_next_start(tmp_path, reference):
    out, parts = _finished(tmp_path)
    dead = _dead_pid()
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        stale = [parts / f".tmp-{dead}-0badf00d-chunk_000001.npz", parts / ".tmp-x1y2z3w4",
                 tmp_path / f".tmp-{dead}-0badf00d-r.nc", tmp_path / f"r.nc.tmp-{dead}"]
        kept = [parts / f".tmp-{live.pid}-12345678-chunk_000002.npz",
                tmp_path / f".tmp-{dead}-0badf00d-other.nc"]
        for path in stale + kept:
            path.write_bytes(b"half a file")
        res = run_sweep(SPEC, out)
        assert res.computed_chunks == 0
        assert [p.exists() for p in stale + kept] == [False] * 4 + [True] * 2
    finally:
        live.kill()
        live.wait()
    _same(out, reference)


def test_a_partial_checksum_line_is_ignored_and_rewritten(tmp_path, reference):
    out, parts = _finished(tmp_path)
    sums = parts / CHECKSUMS
    whole = sums.read_bytes()
    sums.write_bytes(whole + b"3f2a9c")          # a kill in the middle of an append
    res = run_sweep(SPEC, out)
    assert res.computed_chunks == 0 and sums.read_bytes() == whole
    _same(out, reference)


class _Kill(BaseException):
    pass


def test_interrupted_between_rename_and_checksum(tmp_path, reference):
    """The one window where a whole chunk file has no checksum yet: recomputed.

    The kill comes after chunk 3 is stored (``on_chunk``); the state the window
    leaves (chunk 4's whole file in place, its checksum not yet appended) is made
    by copying chunk 4 of a finished run of the same sweep into the folder.
    """
    (tmp_path / "whole").mkdir()
    _, finished = _finished(tmp_path / "whole")
    out = tmp_path / "r.nc"

    def die_after_chunk_3(chunk, n_done, n_chunks):
        if chunk == 3:
            raise _Kill

    with pytest.raises(_Kill):
        run_sweep(SPEC, out, chunk_size=SIZE, on_chunk=die_after_chunk_3)
    parts = tmp_path / "r.nc.parts"
    assert not (parts / "chunk_000004.npz").exists()
    shutil.copyfile(finished / "chunk_000004.npz", parts / "chunk_000004.npz")
    res = run_sweep(SPEC, out)
    assert res.recomputed_chunks == 1 and res.computed_chunks == 8
    assert res.message.endswith("1 no checksum")
    _same(out, reference)


def test_interrupted_write_leaves_no_temporary(tmp_path, reference, monkeypatch):
    out, parts = tmp_path / "r.nc", tmp_path / "r.nc.parts"
    replace = os.replace

    def die_on_chunk_6(src, dst):
        if str(dst).endswith("chunk_000006.npz"):
            raise KeyboardInterrupt
        replace(src, dst)

    monkeypatch.setattr(os, "replace", die_on_chunk_6)
    with pytest.raises(KeyboardInterrupt):
        run_sweep(SPEC, out, chunk_size=SIZE)
    monkeypatch.undo()
    assert not list(parts.glob(".tmp-*")) and not out.exists()
    assert len(list(parts.glob("chunk_*.npz"))) == 6
    res = run_sweep(SPEC, out)
    assert res.computed_chunks == 6 and res.recomputed_chunks == 0
    _same(out, reference)


def test_ctrl_c_during_a_chunk_write_takes_effect_after_it(tmp_path, reference, monkeypatch):
    """A real SIGINT delivered while chunk 2 is serialised (inside ``np.savez``, where
    zipfile's cleanup used to replace the KeyboardInterrupt by a ValueError): the run
    still stops with KeyboardInterrupt, after chunk 2 is whole and has its checksum."""
    import signal

    out, parts = tmp_path / "r.nc", tmp_path / "r.nc.parts"
    savez, calls = np.savez, []

    def signal_inside(file, **arrays):
        calls.append(1)
        if len(calls) == 3:                       # the third chunk written: chunk 2
            signal.raise_signal(signal.SIGINT)
        savez(file, **arrays)

    monkeypatch.setattr(np, "savez", signal_inside)
    with pytest.raises(KeyboardInterrupt):
        run_sweep(SPEC, out, chunk_size=SIZE)
    monkeypatch.undo()
    assert len(calls) == 3 and not list(parts.glob(".tmp-*")) and not out.exists()
    res = run_sweep(SPEC, out)
    assert res.computed_chunks == 12 - 3 and res.recomputed_chunks == 0
    _same(out, reference)


def test_checksums_agree_with_sha256sum(tmp_path):
    if shutil.which("sha256sum") is None:
        pytest.skip("sha256sum is not installed")
    _, parts = _finished(tmp_path)
    check = subprocess.run(["sha256sum", "-c", "--strict", CHECKSUMS], cwd=parts,
                           capture_output=True, text=True)
    assert check.returncode == 0, check.stdout + check.stderr
    assert check.stdout.count(": OK") == 13     # the manifest and 12 chunks
