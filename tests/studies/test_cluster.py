"""The same sweep on a Dask cluster: identical results, resumable, reachable by address.

Oracle: the serial sweep of the same spec, computed in this process (the Dask
result must be identical, not merely close: the same point functions run on
the same inputs). Properties: an interrupted Dask sweep resumed on the cluster
recomputes only the chunks not stored and ends identical to the serial run;
each worker is warmed up exactly once per sweep (one warm-up entry per worker
address). The cluster is a small in-process ``LocalCluster`` on TCP (2
single-thread workers) so the suite stays fast; the CLI reaches it by
``--scheduler tcp://HOST:PORT`` as a user reaches a separately started one.
"""

import numpy as np
import pytest
import xarray as xr

distributed = pytest.importorskip("distributed")

from groundres import ModelError, Status  # noqa: E402
from groundres.cli import main  # noqa: E402
from groundres.io.reader import example  # noqa: E402
from groundres.studies.cluster import dask_client  # noqa: E402
from groundres.studies.run import load_sweep, run_sweep  # noqa: E402
from groundres.studies.spec import make_spec  # noqa: E402

EX = example("tongue1984")
OMEGA = np.linspace(0.5, 8.0, 60)


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  protocol="tcp", dashboard_address=None) as cluster, \
            distributed.Client(cluster) as c:
        yield c


@pytest.fixture(scope="module")
def spec():
    return make_spec(EX, "lco", OMEGA, {"nb": [0.036, 0.04, 0.1]})


@pytest.fixture(scope="module")
def serial(spec):
    return run_sweep(spec, chunk_size=17).dataset.drop_attrs()


def test_dask_equals_serial_and_warms_each_worker_once(client, spec, serial, tmp_path):
    res = run_sweep(spec, tmp_path / "d.nc", client=client, chunk_size=17)
    xr.testing.assert_identical(load_sweep(tmp_path / "d.nc").drop_attrs(), serial)
    assert set(res.warm_up) == set(client.scheduler_info()["workers"])
    assert res.computed_chunks == res.n_chunks and res.success


class _Stop(Exception):
    pass


def test_interrupted_dask_sweep_resumes(client, spec, serial, tmp_path):
    out = tmp_path / "r.nc"

    def stop(chunk, n_done, n_chunks):
        if n_done == 3:
            raise _Stop

    with pytest.raises(_Stop):
        run_sweep(spec, out, client=client, chunk_size=17, on_chunk=stop)
    stored = len(list((tmp_path / "r.nc.parts").glob("chunk_*.npz")))
    assert stored == 3
    res = run_sweep(spec, out, client=client)
    assert res.skipped_chunks == 3 and res.computed_chunks == res.n_chunks - 3
    xr.testing.assert_identical(load_sweep(out).drop_attrs(), serial)


def test_cli_reaches_the_cluster_by_address(client, serial, tmp_path):
    address = client.scheduler.address
    assert address.startswith("tcp://")
    out = tmp_path / "c.nc"
    argv = ["sweep", "--example", "tongue1984", "--analysis", "lco", "--omega", "0.5:8:60",
            "--grid", "nb=0.036,0.04,0.1", "--out", str(out), "--scheduler", address,
            "--quiet", "--chunk-size", "17"]
    assert main(argv) == 0
    xr.testing.assert_identical(load_sweep(out).drop_attrs(), serial)


def test_auto_chunks_balance_two_workers(client, spec):
    """Automatic chunks: several points per task (overhead amortised), >= 4 tasks per worker."""
    res = run_sweep(spec, client=client)
    assert res.chunk_size > 1 and res.n_chunks >= 8


def test_bad_scheduler_and_workers():
    with pytest.raises(ModelError, match="scheduler must be an address like tcp://HOST:PORT"):
        with dask_client("localhost:8786"):
            pass
    with pytest.raises(ModelError, match="workers must be an integer >= 1, got 0"):
        with dask_client(workers=0):
            pass


def test_a_task_that_fails_as_a_whole_is_recorded(client, spec, serial, monkeypatch):
    """A task-level failure (here: the chunk function itself raising, as when a worker is
    lost) marks that chunk's points failed with the reason; every other chunk is intact."""
    import groundres.studies.run as sd

    real = sd.compute_chunk

    def flaky(s, chunk, size):
        if chunk == 1:
            raise RuntimeError("worker lost")
        return real(s, chunk, size)
    monkeypatch.setattr(sd, "compute_chunk", flaky)
    res = run_sweep(spec, client=client, chunk_size=17)
    status = res.dataset["status"].values.ravel()
    msgs = res.dataset["message"].values.ravel()
    assert (status[17:34] == Status.FAILED).all()
    assert (np.delete(status, np.s_[17:34]) == Status.SUCCESS).all()
    assert all(m == "task failed: RuntimeError: worker lost" for m in msgs[17:34])
    ok = res.dataset.where(res.dataset["status"] == Status.SUCCESS)
    xr.testing.assert_identical(ok.drop_vars("message").drop_attrs(), serial.where(
        res.dataset["status"] == Status.SUCCESS).drop_vars("message"))


def test_an_interrupt_while_the_local_cluster_closes_stops_it_at_once(monkeypatch):
    """A Ctrl-C landing in the closes after a finished sweep left the cluster to
    distributed's exit handler, which waited 10 s for it (the command stopped 10.6 s after
    the Ctrl-C). Property: the interrupted close ends the cluster as an interrupted run does,
    its worker processes terminated and the closes given a short timeout. Fakes stand in for
    LocalCluster and Client (no cluster starts)."""
    calls = []

    class Proc:
        def terminate(self):
            calls.append("terminate")

    class Nanny:
        process = type("P", (), {"process": Proc()})()

    class Cluster:
        def __init__(self, **_):
            self.workers = {0: Nanny(), 1: Nanny()}

        def close(self, timeout=None):
            calls.append(("cluster.close", timeout))
            if timeout is None:
                raise KeyboardInterrupt

    class Client:
        def __init__(self, cluster):
            pass

        def close(self, timeout=None):
            calls.append(("client.close", timeout))

    monkeypatch.setattr(distributed, "LocalCluster", Cluster)
    monkeypatch.setattr(distributed, "Client", Client)
    with pytest.raises(KeyboardInterrupt):
        with dask_client(workers=2):
            pass
    assert calls == [("client.close", None), ("cluster.close", None), "terminate",
                     "terminate", ("client.close", 1), ("cluster.close", 1)]
