"""Ctrl-C never changes a sweep's result; a damaged or deleted store is said, and recomputed.

Oracles: (i) the command-line contract (``groundres sweep --help``, exit
statuses): an interrupted sweep exits 130 with one line on stderr, no
traceback and nothing on stdout; a bad store is exit 2 with one line naming the
option that recomputes it. (ii) Identity: a sweep interrupted by SIGINT at
random instants (seeded) and rerun to completion writes a netCDF file identical,
bit for bit, to an uninterrupted run of the same command (every variable and
attribute: ``xarray.testing.assert_identical``, and numpy equality).
"""

import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from groundres.cli import main

#: ~4 s of work on one core, 1920 chunks of one point each (measured: ~2 ms a chunk; at
#: 480 chunks the run could end before its third interrupt)
ARGS = ["sweep", "--example", "tongue1984", "--analysis", "lco", "--grid", "nb=0.02:0.2:12",
        "--omega", "0.5:4:160", "--chunk-size", "1", "--quiet"]
N_CHUNKS = 1920


def _command(out, *extra):
    return [sys.executable, "-m", "groundres", *ARGS, "--out", str(out), *extra]


def _identical(out, reference):
    got, ref = xr.load_dataset(out), xr.load_dataset(reference)
    xr.testing.assert_identical(got, ref)
    for name in ref.variables:
        np.testing.assert_array_equal(got[name].values, ref[name].values)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "ref.nc"
    done = subprocess.run(_command(out), capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return out


def _n_chunks(parts):
    return len(list(parts.glob("chunk_*.npz")))


def _interrupt_once(cmd, parts, delay, wait_s):
    """Start ``cmd``; once it stores a new chunk, wait ``delay`` s and send SIGINT.

    Returns the finished process's (returncode, stdout, stderr, interrupted).
    """
    before = _n_chunks(parts) if parts.exists() else 0
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + wait_s
    while proc.poll() is None and time.monotonic() < deadline:
        if parts.exists() and _n_chunks(parts) > before:
            break
        time.sleep(0.005)
    time.sleep(delay)
    interrupted = proc.poll() is None
    if interrupted:
        proc.send_signal(signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail("SIGINT did not stop the sweep within 30 s")
    return proc.returncode, out, err, interrupted


def _interrupt_and_resume(tmp_path, reference, extra, delays, wait_s, least=2):
    """Interrupt ``cmd + extra`` at each delay, then finish the sweep without ``extra``: the
    stored chunks are the same whichever scheduler computed them."""
    out, parts = tmp_path / "r.nc", tmp_path / "r.nc.parts"
    cmd = _command(out, *extra)
    effective = 0
    for delay in delays:
        status, stdout, stderr, interrupted = _interrupt_once(cmd, parts, delay, wait_s)
        if not interrupted:                       # it finished first: nothing left to test
            assert status == 0, stderr
            break
        effective += 1
        assert status == 130, (status, stderr)
        assert stderr == "groundres: interrupted\n" and stdout == "", (stdout, stderr)
        assert not out.exists() and not list(parts.glob(".tmp-*"))
    assert effective >= least, "the sweep ended before it could be interrupted enough"
    stored = _n_chunks(parts)
    assert 0 < stored < N_CHUNKS
    done = subprocess.run(_command(out), capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    # a SIGINT between a chunk's rename and its checksum line leaves it unrecorded:
    # computed again, and said on one line
    lines = done.stderr.splitlines()
    assert lines == [] or (len(lines) == 1 and "recomputed (not trusted)" in lines[0]
                           and int(lines[0].split(": warning: ")[1].split()[0])
                           <= effective), done.stderr
    assert f"{N_CHUNKS} points" in done.stdout
    _identical(out, reference)


def test_sigint_at_random_instants_never_changes_the_result(tmp_path, reference):
    rng = np.random.default_rng(20240917)
    _interrupt_and_resume(tmp_path, reference, [], rng.uniform(0.0, 0.6, 3), wait_s=30)


def test_sigint_on_a_dask_cluster_never_changes_the_result(tmp_path, reference):
    pytest.importorskip("distributed")
    # one interrupt of the cluster (each start of one costs seconds); a resumed store
    # interrupted again is the serial test's
    rng = np.random.default_rng(1984)
    _interrupt_and_resume(tmp_path, reference, ["--dask", "--workers", "2"],
                          rng.uniform(0.0, 0.4, 1), wait_s=30, least=1)


SMALL = ["sweep", "--example", "tongue1984", "--analysis", "linear", "--omega", "0.5:8:30",
         "--grid", "nb=0.02:0.2:4", "--chunk-size", "10", "--quiet"]


def test_a_damaged_store_is_said_in_one_line_and_recomputed(tmp_path, capsys):
    out, parts = tmp_path / "s.nc", tmp_path / "s.nc.parts"
    assert main([*SMALL, "--out", str(out)]) == 0
    reference = tmp_path / "reference.nc"
    shutil.copy(out, reference)
    capsys.readouterr()
    (parts / "chunk_000001.npz").write_bytes(b"PK\x03\x04")     # truncated
    os.unlink(parts / "chunk_000009.npz")
    assert main([*SMALL, "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.err == ("groundres sweep: warning: 2 stored chunks recomputed (not "
                            "trusted): 1 checksum mismatch, 1 missing\n")
    assert "2 chunks computed, 10 already done" in captured.out
    _identical(out, reference)


def test_a_deleted_chunk_folder_names_overwrite(tmp_path, capsys):
    out, parts = tmp_path / "s.nc", tmp_path / "s.nc.parts"
    assert main([*SMALL, "--out", str(out)]) == 0
    reference = tmp_path / "reference.nc"
    shutil.copy(out, reference)
    shutil.rmtree(parts)
    capsys.readouterr()
    assert main([*SMALL, "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    assert "(complete) but its chunk folder" in captured.err
    assert "recompute it with --overwrite" in captured.err
    assert main([*SMALL, "--out", str(out), "--overwrite"]) == 0
    assert "12 chunks computed, 0 already done" in capsys.readouterr().out
    _identical(out, reference)
