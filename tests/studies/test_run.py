"""Sweeps: labelled results, failures recorded, resumable after an interruption or a kill.

Oracles: (i) independent methods per point: the ``linear`` sweep's growth rate
against the roots of the characteristic polynomial ``Delta(s, 2 n0)``
(numpy.roots, not the state-matrix eigenvalues the sweep uses), the ``lco``
sweep against direct calls of ``nonlinear.polynomial.polynomial_cycles`` (identity: the sweep must
not alter what it stores); tolerance 1e-9 relative (root-finding round-off).
(ii) Properties: the result does not depend on the chunk size (hypothesis);
an interrupted-then-resumed sweep is identical to an uninterrupted one and
recomputes exactly the chunks that were not stored; chunk files stored before
an interruption are not rewritten. (iii) A subprocess killed with SIGKILL in
the middle of a sweep leaves only whole chunks, and a rerun completes it.
"""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings, strategies as st

from groundres import ModelError, characteristic_poly, get_example
from groundres.errors import ConvergenceError
from groundres.nonlinear import polynomial_cycles
from groundres.studies import STATUS, make_spec
from groundres.studies import ANALYSES, Analysis, Variable
from groundres.studies import ChunkStore, load_sweep, run_sweep, spec_from_dict, sweep

EX = get_example("tongue1984")
OMEGA = np.linspace(0.5, 8.0, 40)


def test_linear_sweep_matches_polynomial_roots():
    res = sweep(EX, "linear", OMEGA, {"nb": [0.04, 0.2], "n0": [0.0, 0.05]})
    ds = res.dataset
    assert ds["growth_rate"].dims == ("nb", "n0", "omega")
    for nb in (0.04, 0.2):
        for n0 in (0.0, 0.05):
            model = EX.model.with_(nb=nb, n0=n0)
            expected = [np.roots(characteristic_poly(model, w)[::-1]).real.max() for w in OMEGA]
            got = ds["growth_rate"].sel(nb=nb, n0=n0).values
            np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-12)
    assert (ds["unstable"] == (ds["growth_rate"] > 0)).all()
    assert (ds["status"] == 0).all() and res.success


def test_lco_sweep_stores_every_cycle_by_solution_index():
    ds = sweep(EX, "lco", OMEGA, {"nb": [0.04, 0.1]}).dataset
    assert ds["amplitude"].dims == ("nb", "omega", "solution")
    for nb in (0.04, 0.1):
        for k, w in enumerate(OMEGA):
            cycles = polynomial_cycles(EX.model.with_(nb=nb), w).cycles
            row = ds.sel(nb=nb).isel(omega=k)
            assert int(row["n_solutions"]) == len(cycles)
            np.testing.assert_allclose(row["amplitude"].values[: len(cycles)],
                                       [c.amplitude for c in cycles], rtol=1e-12)
            assert list(row["stable"].values[: len(cycles)]) == [int(c.stable) for c in cycles]
            assert np.isnan(row["amplitude"].values[len(cycles):]).all()
    assert ds["n_solutions"].max() >= 2  # the case is multi-valued somewhere


def test_attributes_carry_inputs_and_version(tmp_path):
    out = tmp_path / "r.nc"
    res = sweep(EX, "linear", OMEGA[:5], {"nb": [0.1]}, out=out)
    ds = xr.load_dataset(out)
    from groundres import __version__
    assert ds.attrs["groundres_version"] == __version__
    import json
    back = spec_from_dict(json.loads(ds.attrs["inputs"]))
    assert back.fingerprint == ds.attrs["fingerprint"] == res.dataset.attrs["fingerprint"]
    assert list(ds["omega"].values) == list(OMEGA[:5])


def test_dimensional_grid_and_rpm_coordinate():
    ham = get_example("hammond1974_x")
    ds = sweep(ham, "linear", None, {"nb": [0.0, 0.15]}).dataset
    np.testing.assert_allclose(ds["rpm"].values[[0, -1]], ham.rpm_range, rtol=1e-12)
    by_si = sweep(ham, "linear", None, {"lag_damper": [4067.5]}).dataset
    np.testing.assert_allclose(by_si["growth_rate"].values[0],
                               sweep(ham, "linear").dataset["growth_rate"].values, rtol=1e-12)
    assert "rpm" not in by_si.coords  # p0 might change with a swept SI parameter


def _flaky_point(model, omega):
    if 2.0 < omega < 3.0:
        raise ConvergenceError(f"no convergence at omega={omega:.3f}")
    if omega > 7.0:
        return {"value": omega, "success": False, "message": "did not settle"}
    return {"value": omega}


@pytest.fixture
def flaky(monkeypatch):
    analysis = Analysis("flaky", (Variable("value", "float64", np.nan, "1", "omega"),),
                        __name__, "_flaky_point")
    monkeypatch.setitem(ANALYSES, "flaky", analysis)
    return "flaky"


def test_failed_points_are_recorded_with_reason(flaky, tmp_path):
    res = sweep(EX, flaky, OMEGA, out=tmp_path / "f.nc", chunk_size=7)
    ds = xr.load_dataset(tmp_path / "f.nc")
    bad = (OMEGA > 2) & (OMEGA < 3)
    assert (ds["status"].values[bad] == 1).all()
    assert all("ConvergenceError: no convergence" in m for m in ds["message"].values[bad])
    assert np.isnan(ds["value"].values[bad]).all()
    late = OMEGA > 7
    assert (ds["status"].values[late] == 2).all()
    assert set(ds["message"].values[late]) == {"did not settle"}
    ok = ~bad & ~late
    np.testing.assert_array_equal(ds["value"].values[ok], OMEGA[ok])
    assert res.failed_points == bad.sum() and res.unsuccessful_points == late.sum()
    assert set(STATUS) == {0, 1, 2, -1}


class _Stop(Exception):
    pass


def test_interrupted_sweep_resumes_without_recomputing(tmp_path):
    spec = make_spec(EX, "lco", OMEGA, {"nb": [0.04, 0.1, 0.2]})
    out = tmp_path / "r.nc"
    k = 4

    def stop_after(chunk, n_done, n_chunks):
        if n_done == k:
            raise _Stop

    with pytest.raises(_Stop):
        run_sweep(spec, out, chunk_size=10, on_chunk=stop_after)
    assert not out.exists()
    partial = load_sweep(out)
    assert int((partial["status"] == 0).sum()) == 10 * k
    assert int((partial["status"] == -1).sum()) == spec.n_points - 10 * k
    parts = sorted((tmp_path / "r.nc.parts").glob("chunk_*.npz"))
    stamps = {p.name: p.stat().st_mtime_ns for p in parts}
    computed = []
    res = run_sweep(spec, out, chunk_size=999, on_chunk=lambda c, *_: computed.append(c))
    assert res.chunk_size == 10                # the interrupted run's layout is kept
    assert res.skipped_chunks == k and res.computed_chunks == res.n_chunks - k
    assert not set(computed) & {int(p.name[6:12]) for p in parts}
    assert all(p.stat().st_mtime_ns == stamps[p.name] for p in parts)
    reference = run_sweep(spec, chunk_size=13).dataset
    xr.testing.assert_identical(xr.load_dataset(out).drop_attrs(), reference.drop_attrs())
    again = run_sweep(spec, out)
    assert again.computed_chunks == 0 and again.skipped_chunks == res.n_chunks


def test_resume_refuses_a_different_sweep(tmp_path):
    out = tmp_path / "r.nc"
    sweep(EX, "linear", OMEGA, {"nb": [0.1]}, out=out)
    with pytest.raises(ModelError, match="holds a different sweep"):
        sweep(EX, "linear", OMEGA, {"nb": [0.2]}, out=out)
    res = sweep(EX, "linear", OMEGA, {"nb": [0.2]}, out=out, overwrite=True)
    assert float(xr.load_dataset(out)["nb"][0]) == 0.2 and res.computed_chunks == res.n_chunks


@settings(max_examples=15, deadline=None)
@given(chunk=st.integers(1, 70))
def test_result_independent_of_chunk_size(chunk):
    spec = make_spec(EX, "linear", OMEGA[:23], {"nb": [0.04, 0.3], "epsilon": [0.1, 0.2, 0.3]})
    base = run_sweep(spec, chunk_size=spec.n_points).dataset
    xr.testing.assert_identical(run_sweep(spec, chunk_size=chunk).dataset.drop_attrs(),
                                base.drop_attrs())


@pytest.mark.parametrize("grid,fragment", [
    ({"nbb": [1]}, "grid parameter must be one of"),
    ({"epsilon": [0.5, 1.5]}, "grid point {'epsilon': 1.5}: epsilon must be in (0, 1)"),
    ({"nb": [np.nan]}, "grid nb must be a non-empty list of finite numbers"),
    ({"nb": []}, "grid nb must be a non-empty list"),
])
def test_bad_grids(grid, fragment):
    with pytest.raises(ModelError) as info:
        make_spec(EX, "linear", OMEGA, grid)
    assert fragment in str(info.value)


def test_bad_speeds_and_analysis():
    with pytest.raises(ModelError, match="omega must be finite and in"):
        make_spec(EX, "linear", [1.0, -2.0])
    with pytest.raises(ModelError, match="analysis must be one of"):
        make_spec(EX, "eigen", OMEGA)
    with pytest.raises(ModelError, match="chunk_size must be an integer >= 1"):
        run_sweep(make_spec(EX, "linear", OMEGA), chunk_size=0)


def test_killed_process_loses_no_stored_chunk(tmp_path):
    out = tmp_path / "k.nc"
    cmd = [sys.executable, "-m", "groundres", "sweep", "--example", "tongue1984",
           "--analysis", "linear", "--omega", "0.5:8:500", "--grid", "nb=0.03:0.2:8",
           "--chunk-size", "20", "--out", str(out), "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    trusted: list[int] = []
    while time.monotonic() < deadline and proc.poll() is None:
        # stored = the chunks whose file matches its recorded checksum (a chunk renamed into
        # place but not yet recorded is recomputed by design: tests/studies/test_store.py)
        trusted = ChunkStore(out).done()
        if len(trusted) >= 5:
            break
        time.sleep(0.02)
    assert proc.poll() is None, "the sweep finished before it could be killed"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    stored = ChunkStore(out).done()
    assert set(trusted) <= set(stored) and not out.exists()   # nothing stored was lost
    partial = load_sweep(out)                    # every stored chunk is whole and readable
    n_ok = int((partial["status"] == 0).sum())
    assert n_ok == 20 * len(stored)
    spec = make_spec(EX, "linear", np.linspace(0.5, 8, 500), {"nb": np.linspace(0.03, 0.2, 8)})
    res = run_sweep(spec, out)
    assert res.skipped_chunks == len(stored) and res.success
    assert res.computed_chunks == res.n_chunks - len(stored)
    done = xr.load_dataset(out)
    xr.testing.assert_identical(done.where(partial["status"] == 0).drop_attrs(),
                                partial.where(partial["status"] == 0).drop_attrs())


def test_junction_sweep_is_independent_of_n0_and_in_the_paper_interval():
    """Paper (Figs. 9, 12): the branches join for nb~ between 0.036 and 0.037; Fig. 13: n0~
    does not move it. No omega dimension (the junction is one point per model)."""
    ds = sweep(EX, "junction", grid={"n0": [0.0, 0.03, 0.1]}).dataset
    assert ds["nb_critical"].dims == ("n0",)
    nb = ds["nb_critical"].values
    assert (ds["status"] == 0).all()
    assert np.all((nb > 0.036) & (nb < 0.037)), nb
    np.testing.assert_allclose(nb, nb[0], rtol=1e-9)


def test_simulation_sweep_against_the_describing_function():
    """Independent method: time integration of Eqs. (21)-(23) vs the DF cycle it starts on.
    Tolerance 10% on the first-harmonic amplitude, 1% on the frequency (the single-harmonic
    error of the DF on this case is a few per cent). Where no stable DF
    cycle exists and the zero solution is linearly stable the motion must decay."""
    omega = [0.5, 2.5, 4.0, 6.0]
    ds = sweep(EX, "simulation", omega, chunk_size=2).dataset
    assert (ds["status"] == 0).all(), ds["message"].values
    starts = ds["start"].values == 1
    assert starts.sum() == 2
    np.testing.assert_allclose(ds["harmonic1"].values[starts], ds["df_amplitude"].values[starts],
                               rtol=0.10)
    np.testing.assert_allclose(ds["frequency"].values[starts], ds["df_frequency"].values[starts],
                               rtol=0.01)
    lin = sweep(EX, "linear", omega).dataset
    quiet = ~starts & (lin["unstable"].values == 0)
    assert quiet.any() and (ds["amplitude"].values[quiet] == 0).all()
    from groundres import Status
    from groundres.timedomain import OUTCOMES

    assert (ds["sim_status"].values[quiet] == OUTCOMES.index(Status.DECAYED)).all()


def test_damper_and_blade_grids_follow_the_scaling_laws():
    """Properties of Eqs. (22)-(27): with F = g v|v| the equivalent damping is 8 g V/(3 pi), so
    every amplitude scales exactly as 1/g; n enters the multiblade equations only through
    epsilon, so n_blades (epsilon held) changes nothing. rtol 1e-9 (root-finding round-off)."""
    ds = sweep(EX, "lco", [1.3, 4.0, 6.0], {"n_blades": [3, 4, 6],
                                             "damper.g": [0.5, 1.0, 2.0]}).dataset
    assert (ds["status"] == 0).all()
    scaled = ds["amplitude"] * ds["damper.g"]
    np.testing.assert_allclose(scaled.values, np.broadcast_to(
        scaled.sel({"damper.g": 1.0}).values[:, None], scaled.shape), rtol=1e-9)
    np.testing.assert_allclose(ds["amplitude"].values,
                               np.broadcast_to(ds["amplitude"].sel(n_blades=4).values,
                                               ds["amplitude"].shape), rtol=1e-9)
    assert int(ds["n_solutions"].sum()) > 0


def test_simulation_status_names_follow_the_outcomes():
    """The meaning stored with ``sim_status`` (both analyses that write it) lists the
    simulation outcomes in the order of their codes."""
    from groundres.studies.analyses import get_analysis
    from groundres.timedomain import OUTCOMES

    names = [s.code.replace("_", " ").replace("quasi periodic", "quasi-periodic")
             for s in OUTCOMES]
    want = ", ".join(f"{k} {n}" for k, n in enumerate(names))
    for analysis in ("simulation", "motion"):
        var = {v.name: v for v in get_analysis(analysis).variables}["sim_status"]
        assert var.long_name == want


def test_general_model_sweeps_equivalent_linearisation_against_simulation(tmp_path):
    """Any model: the 'equivalent' analysis (describing functions with several inputs) and
    the 'motion' analysis (time integration) are independent methods; on Hammond's x-y
    helicopter with hydraulic gear dampers (identical linear blades, a periodic steady
    state) the stable cycle's hub amplitudes agree with the simulated ones to 2 %."""
    from groundres.cli import main

    files = {}
    for analysis in ("equivalent", "motion"):
        files[analysis] = tmp_path / f"{analysis}.nc"
        assert main(["sweep", "--example", "hammond1974_hydraulic", "--analysis", analysis,
                     "--rpm", "200:250:2", "--out", str(files[analysis]), "--quiet"]) == 0
    el, sim = (xr.load_dataset(files[a]) for a in ("equivalent", "motion"))
    assert el["rpm"].values.tolist() == sim["rpm"].values.tolist() == [200.0, 250.0]
    assert (sim["sim_status"] == 0).all()                         # periodic
    for i in range(2):
        stable = el["stable"].values[i] == 1
        assert stable.sum() == 1
        for c in ("hub_amplitude_x", "hub_amplitude_y"):
            np.testing.assert_allclose(el[c].values[i][stable][0], sim[c].values[i], rtol=0.02)
