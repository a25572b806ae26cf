"""Sweeps: labelled results, failures recorded, resumable after an interruption or a kill.

Oracles: (i) independent methods per point: the ``linear`` sweep's growth rate
against the roots of the characteristic polynomial ``Delta(s, 2 n0)``
(numpy.roots, not the state-matrix eigenvalues the sweep uses), the ``lco``
sweep against direct calls of ``nonlinear.polynomial.polynomial_cycles`` (identity: the sweep must
not alter what it stores); tolerance 1e-9 relative (root-finding round-off); the
``lco`` sweep's fast path (the paper's polynomial) against equivalent linearisation,
the general method, on the paper's model (1e-8 relative: both solve the same
one-harmonic balance). (ii) Properties: the result does not depend on the chunk size
(hypothesis); an interrupted-then-resumed sweep is identical to an uninterrupted one and
recomputes exactly the chunks that were not stored; chunk files stored before
an interruption are not rewritten; every status is stored by name and read back as
the same :class:`~groundres.status.Status`. (iii) A subprocess killed with SIGKILL in
the middle of a sweep leaves only whole chunks, and a rerun completes it.
"""

import hashlib
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings, strategies as st

from groundres import ModelError, Status
from groundres.errors import ConvergenceError
from groundres.io.reader import example
from groundres.model.ground import GroundModel
from groundres.model.multiblade import characteristic_poly
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.nonlinear.polynomial import polynomial_cycles
from groundres.studies.analyses import ANALYSES, Analysis, Variable
from groundres.studies.run import load_sweep, run_sweep, sweep
from groundres.studies.spec import make_spec, sweep_parameters
from groundres.studies.store import ChunkStore

EX = example("tongue1984")
OMEGA = np.linspace(0.5, 8.0, 40)          # the paper's scaled model: speeds are omega~


def test_linear_sweep_matches_polynomial_roots():
    res = sweep(EX, "linear", OMEGA, {"nb": [0.04, 0.2], "n0": [0.0, 0.05]})
    ds = res.dataset
    assert ds["growth_rate"].dims == ("nb", "n0", "speed")
    for nb in (0.04, 0.2):
        for n0 in (0.0, 0.05):
            paper = EX.paper.with_(nb=nb, n0=n0)
            expected = [np.roots(characteristic_poly(paper, w)[::-1]).real.max() for w in OMEGA]
            got = ds["growth_rate"].sel(nb=nb, n0=n0).values
            np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-12)
    assert (ds["unstable"] == (ds["growth_rate"] > 0)).all()
    assert (ds["status"] == Status.SUCCESS).all() and res.success
    assert ds.attrs["method"] == "multiblade" and ds["growth_rate"].attrs["units"] == "1/tau"


def test_lco_sweep_stores_every_cycle_by_solution_index():
    ds = sweep(EX, "lco", OMEGA, {"nb": [0.04, 0.1]}).dataset
    assert ds["amplitude"].dims == ("nb", "speed", "solution")
    assert ds.attrs["method"] == "polynomial"
    for nb in (0.04, 0.1):
        for k, w in enumerate(OMEGA):
            cycles = polynomial_cycles(EX.paper.with_(nb=nb), w).cycles
            row = ds.sel(nb=nb).isel(speed=k)
            assert int(row["n_solutions"]) == len(cycles)
            np.testing.assert_allclose(row["amplitude"].values[: len(cycles)],
                                       [c.amplitude for c in cycles], rtol=1e-12)
            assert list(row["stable"].values[: len(cycles)]) == [int(c.stable) for c in cycles]
            assert np.isnan(row["amplitude"].values[len(cycles):]).all()
    assert ds["n_solutions"].max() >= 2  # the case is multi-valued somewhere


def test_lco_fast_path_agrees_with_equivalent_linearisation():
    """The paper's model: the sweep's polynomial enumeration (vectorised over speeds) and
    the general method, equivalent linearisation, find the same cycles to 1e-8."""
    speeds = [1.3, 4.0, 6.0]
    ds = sweep(EX, "lco", speeds).dataset
    for k, w in enumerate(speeds):
        el = limit_cycles(EX, w, method="el").cycles
        row = ds.isel(speed=k)
        assert int(row["n_solutions"]) == len(el) > 0
        for var, values in (("amplitude", [c.amplitude for c in el]),
                            ("frequency", [c.frequency for c in el])):
            np.testing.assert_allclose(row[var].values[: len(el)], values, rtol=1e-8)
        assert list(row["stable"].values[: len(el)]) == [int(c.stable) for c in el]


def test_attributes_carry_inputs_and_version(tmp_path):
    out = tmp_path / "r.nc"
    res = sweep(EX, "linear", OMEGA[:5], {"nb": [0.1]}, out=out)
    ds = xr.load_dataset(out)
    from groundres import __version__
    assert ds.attrs["groundres_version"] == __version__
    inputs = json.dumps(json.loads(ds.attrs["inputs"]), sort_keys=True)
    assert hashlib.sha256(inputs.encode()).hexdigest() == ds.attrs["fingerprint"] \
        == res.dataset.attrs["fingerprint"]
    assert json.loads(ds.attrs["inputs"])["model"]["description"]["nb"] == EX.paper.nb
    assert list(ds["speed"].values) == list(OMEGA[:5]) == list(ds["omega"].values)


def test_si_grid_and_speed_coordinates():
    """An SI model sweeps its helicopter's fields, at speeds in rad/s: ``rpm`` always beside
    them; ``omega`` only while p0 is the same at every grid point (not with the gear
    stiffness swept). Oracle for the values: the unswept sweep, and the unit conversion."""
    ham = example("hammond1974_x")
    ds = sweep(ham, "linear").dataset
    np.testing.assert_allclose(ds["speed"].values[[0, -1]], ham.speed_range, rtol=1e-12)
    np.testing.assert_allclose(ds["rpm"].values, ds["speed"].values * 30 / np.pi, rtol=1e-12)
    np.testing.assert_allclose(ds["omega"].values, ds["speed"].values / ham.reference_frequency,
                               rtol=1e-12)
    by_si = sweep(ham, "linear", None, {"lag_damper": [ham.parameters.lag_damper]}).dataset
    np.testing.assert_allclose(by_si["growth_rate"].values[0], ds["growth_rate"].values,
                               rtol=1e-12)
    assert "omega" in by_si.coords
    stiff = sweep(ham, "linear", ds["speed"].values[:3], {"gear_stiffness": [1.2e6, 1.3e6]})
    assert "omega" not in stiff.dataset.coords and "rpm" in stiff.dataset.coords
    with pytest.raises(ModelError, match=r"grid parameter must be one of \[.*'lag_damper'.*"
                                         r"got 'nb'"):
        make_spec(ham, "linear", None, {"nb": [0.1]})       # a group of the paper: not here
    failed = example("hammond1974_failed")          # lag_dampers set blade by blade
    with pytest.raises(ModelError, match=r"'lag_damper' is set blade by blade on "
                                         r"'hammond1974_failed' \(lag_dampers = \[0\.0, "):
        make_spec(failed, "linear", None, {"lag_damper": [3000.0]})
    assert "damper.g" in sweep_parameters(EX) and "gear_stiffness" in sweep_parameters(ham)


def test_a_model_without_parameters_cannot_be_swept_over_a_grid():
    parts = GroundModel(fuselage=EX.fuselage, rotor=EX.rotor, elements=EX.elements,
                        units="scaled", name="parts")
    with pytest.raises(ModelError, match="'parts' was built from its parts .* no parameters "
                                         "to sweep"):
        make_spec(parts, "linear", OMEGA, {"nb": [0.1]})
    res = sweep(parts, "linear", OMEGA[:3])                 # its speeds alone: no parameter
    np.testing.assert_allclose(res.dataset["growth_rate"].values,
                               sweep(EX, "linear", OMEGA[:3]).dataset["growth_rate"].values,
                               rtol=1e-12)


_FLAKY = {"singular": Status.SINGULAR, "max_iterations": Status.MAX_ITERATIONS}


def _flaky_point(model, speed):
    if 2.0 < speed < 3.0:
        raise ConvergenceError(f"no convergence at omega={speed:.3f}")
    if speed > 7.0:
        return {"value": speed, "status": Status.NOT_SETTLED, "message": "did not settle"}
    if 5.0 < speed < 5.5:
        return {"value": speed, "status": Status.SINGULAR}
    if 5.5 < speed < 6.0:
        return {"value": speed, "status": Status.MAX_ITERATIONS}
    return {"value": speed, "status": Status.CONVERGED}


@pytest.fixture
def flaky(monkeypatch):
    analysis = Analysis("flaky", (Variable("value", "float64", np.nan, "speed", "omega"),),
                        _flaky_point)
    monkeypatch.setitem(ANALYSES, "flaky", analysis)
    return "flaky"


def test_failed_points_are_recorded_with_reason(flaky, tmp_path):
    res = sweep(EX, flaky, OMEGA, out=tmp_path / "f.nc", chunk_size=7)
    ds = load_sweep(tmp_path / "f.nc")
    bad = (OMEGA > 2) & (OMEGA < 3)
    assert (ds["status"].values[bad] == Status.FAILED).all()
    assert all("ConvergenceError: no convergence" in m for m in ds["message"].values[bad])
    assert np.isnan(ds["value"].values[bad]).all()
    late = OMEGA > 7
    assert (ds["status"].values[late] == Status.NOT_SETTLED).all()
    assert set(ds["message"].values[late]) == {"did not settle"}
    ok = ~bad & ~late
    np.testing.assert_array_equal(ds["value"].values[ok], OMEGA[ok])
    singular, limit = (OMEGA > 5) & (OMEGA < 5.5), (OMEGA > 5.5) & (OMEGA < 6)
    assert set(ds["message"].values[singular]) == {Status.SINGULAR.message}
    converged = ok & ~singular & ~limit
    assert res.failed_points == (~converged).sum()
    assert res.counts == {"converged": converged.sum(), "failed": bad.sum(),
                          "max_iterations": limit.sum(), "not_settled": late.sum(),
                          "singular": singular.sum()}


def test_status_names_round_trip(flaky, tmp_path):
    """The file holds each point's status by name (so it tells SINGULAR from
    MAX_ITERATIONS); load_sweep reads the same Status members back, from the file and
    from the chunk store."""
    out = tmp_path / "s.nc"
    res = sweep(EX, flaky, OMEGA, out=out, chunk_size=9)
    names = xr.load_dataset(out)["status"].values
    assert names.dtype.kind in "UO" and set(names) == {
        "converged", "failed", "not_settled", "singular", "max_iterations"}
    want = res.dataset["status"].values
    assert all(isinstance(s, Status) for s in want)
    assert [s.code for s in want] == list(names)
    assert list(load_sweep(out)["status"].values) == list(want)        # from the store
    os.rename(tmp_path / "s.nc.parts", tmp_path / "gone.parts")
    assert list(load_sweep(out)["status"].values) == list(want)        # from the file


def test_an_older_store_with_integer_codes_is_refused_naming_overwrite(tmp_path):
    """Decision (groundres.studies.store): a chunk store of groundres < 0.2 holds integer
    status codes and other variables; it is refused, not converted."""
    out = tmp_path / "o.nc"
    spec = make_spec(EX, "linear", OMEGA[:6])
    run_sweep(spec, out, chunk_size=2)
    parts = tmp_path / "o.nc.parts"
    manifest = json.loads((parts / "manifest.json").read_text())
    manifest.pop("status")
    content = json.dumps(manifest, indent=1, sort_keys=True).encode()
    (parts / "manifest.json").write_bytes(content)
    sums = [f"{hashlib.sha256(content).hexdigest()}  manifest.json" if
            line.endswith("  manifest.json") else line
            for line in (parts / "checksums.sha256").read_text().splitlines()]
    (parts / "checksums.sha256").write_text("\n".join(sums) + "\n")
    for call in (lambda: run_sweep(spec, out), lambda: load_sweep(out)):
        with pytest.raises(ModelError, match=r"groundres < 0.2 \(integer status codes\).*"
                                             r"--overwrite"):
            call()
    assert run_sweep(spec, out, chunk_size=2, overwrite=True).computed_chunks == 3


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
    assert int((partial["status"] == Status.SUCCESS).sum()) == 10 * k
    assert int((partial["status"] == Status.INTERRUPTED).sum()) == spec.n_points - 10 * k
    parts = sorted((tmp_path / "r.nc.parts").glob("chunk_*.npz"))
    stamps = {p.name: p.stat().st_mtime_ns for p in parts}
    computed = []
    res = run_sweep(spec, out, chunk_size=999, on_chunk=lambda c, *_: computed.append(c))
    assert res.chunk_size == 10                # the interrupted run's layout is kept
    assert res.skipped_chunks == k and res.computed_chunks == res.n_chunks - k
    assert not set(computed) & {int(p.name[6:12]) for p in parts}
    assert all(p.stat().st_mtime_ns == stamps[p.name] for p in parts)
    reference = run_sweep(spec, chunk_size=13).dataset
    xr.testing.assert_identical(load_sweep(out).drop_attrs(), reference.drop_attrs())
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
    ({"nb": ["a"]}, "grid nb must be a non-empty list of finite numbers"),
    ({"n_blades": [3.5]}, "grid n_blades must be integers, got [3.5]"),
])
def test_bad_grids(grid, fragment):
    with pytest.raises(ModelError) as info:
        make_spec(EX, "linear", OMEGA, grid)
    assert fragment in str(info.value)


def test_bad_speeds_and_analysis():
    with pytest.raises(ModelError, match="speeds must be finite and in"):
        make_spec(EX, "linear", [1.0, -2.0])
    with pytest.raises(ModelError, match="analysis must be one of"):
        make_spec(EX, "eigen", OMEGA)
    with pytest.raises(ModelError, match="chunk_size must be an integer >= 1"):
        run_sweep(make_spec(EX, "linear", OMEGA), chunk_size=0)
    with pytest.raises(ModelError, match="at most 10000000 points, got 20000000"):
        make_spec(EX, "linear", np.linspace(0.5, 8, 20000), {"nb": np.linspace(0, 1, 1000)})


def test_analyses_that_do_not_apply_are_refused_before_they_start():
    with pytest.raises(ModelError, match="junction analysis needs the paper's form"):
        make_spec(example("hammond1974_hydraulic"), "junction")
    linear = EX.with_elements(())
    with pytest.raises(ModelError, match="lco analysis needs a nonlinear element"):
        make_spec(linear, "lco", OMEGA)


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
    n_ok = int((partial["status"] == Status.SUCCESS).sum())
    assert n_ok == 20 * len(stored)
    spec = make_spec(EX, "linear", np.linspace(0.5, 8, 500), {"nb": np.linspace(0.03, 0.2, 8)})
    res = run_sweep(spec, out)
    assert res.skipped_chunks == len(stored) and res.success
    assert res.computed_chunks == res.n_chunks - len(stored)
    done = load_sweep(out)
    ok = partial["status"] == Status.SUCCESS
    xr.testing.assert_identical(done.where(ok).drop_attrs(), partial.where(ok).drop_attrs())


def test_junction_sweep_is_independent_of_n0_and_in_the_paper_interval():
    """Paper (Figs. 9, 12): the branches join for nb~ between 0.036 and 0.037; Fig. 13: n0~
    does not move it. No speed dimension (the junction is one point per model)."""
    ds = sweep(EX, "junction", grid={"n0": [0.0, 0.03, 0.1]}).dataset
    assert ds["nb_critical"].dims == ("n0",)
    nb = ds["nb_critical"].values
    assert (ds["status"] == Status.CONVERGED).all()
    assert np.all((nb > 0.036) & (nb < 0.037)), nb
    np.testing.assert_allclose(nb, nb[0], rtol=1e-9)


def test_simulation_sweep_against_the_describing_function():
    """Independent method: time integration of the equations of motion vs the
    describing-function cycle it starts on. Tolerance 10% on the settled amplitude (half
    peak-to-peak: the simulation's contract has no harmonics, so the first-harmonic
    amplitude of 0.1 is no longer compared; the two differ by 2-4 % here, the
    single-harmonic error of the DF on this case), 1% on the frequency. Where no stable
    DF cycle exists and the zero solution is linearly stable the motion must decay."""
    omega = [0.5, 2.5, 4.0, 6.0]
    ds = sweep(EX, "simulation", omega, chunk_size=2).dataset
    assert all(s.success for s in ds["status"].values), ds["message"].values
    starts = ds["start"].values == 1
    assert starts.sum() == 2
    np.testing.assert_allclose(ds["amplitude"].values[starts],
                               ds["cycle_amplitude"].values[starts], rtol=0.10)
    np.testing.assert_allclose(ds["frequency"].values[starts],
                               ds["cycle_frequency"].values[starts], rtol=0.01)
    assert (ds["status"].values[starts] == Status.PERIODIC).all()
    lin = sweep(EX, "linear", omega).dataset
    quiet = ~starts & (lin["unstable"].values == 0)
    assert quiet.any() and (ds["amplitude"].values[quiet] == 0).all()
    assert (ds["status"].values[quiet] == Status.DECAYED).all()


def test_damper_and_blade_grids_follow_the_scaling_laws():
    """Properties of Eqs. (22)-(27): with F = g v|v| the equivalent damping is 8 g V/(3 pi), so
    every amplitude scales exactly as 1/g; n enters the multiblade equations only through
    epsilon, so n_blades (epsilon held) changes nothing. rtol 1e-9 (root-finding round-off)."""
    ds = sweep(EX, "lco", [1.3, 4.0, 6.0], {"n_blades": [3, 4, 6],
                                             "damper.g": [0.5, 1.0, 2.0]}).dataset
    assert (ds["status"] == Status.SUCCESS).all()
    scaled = ds["amplitude"] * ds["damper.g"]
    np.testing.assert_allclose(scaled.values, np.broadcast_to(
        scaled.sel({"damper.g": 1.0}).values[:, None], scaled.shape), rtol=1e-9)
    np.testing.assert_allclose(ds["amplitude"].values,
                               np.broadcast_to(ds["amplitude"].sel(n_blades=4).values,
                                               ds["amplitude"].shape), rtol=1e-9)
    assert int(ds["n_solutions"].sum()) > 0


def test_general_model_sweeps_harmonic_balance_against_simulation(tmp_path):
    """Any model: the lco analysis (harmonic balance, the model having no paper form) and
    the simulation analysis (time integration) are independent methods; on Hammond's x-y
    helicopter with hydraulic gear dampers (identical linear blades, a periodic steady
    state) the stable cycle's hub amplitudes agree with the simulated ones to 0.5 % (the
    simulation's window amplitude approaches the orbit's from below)."""
    from groundres.cli import main

    files = {}
    for analysis in ("lco", "simulation"):
        files[analysis] = tmp_path / f"{analysis}.nc"
        assert main(["sweep", "--example", "hammond1974_hydraulic", "--analysis", analysis,
                     "--rpm", "200:250:2", "--out", str(files[analysis]), "--quiet"]) == 0
    el, sim = (xr.load_dataset(files[a]) for a in ("lco", "simulation"))
    assert el.attrs["method"] == "hb"
    assert el["rpm"].values.tolist() == sim["rpm"].values.tolist() == [200.0, 250.0]
    assert (sim["status"] == "periodic").all() and (sim["start"] == 0).all()
    for i in range(2):
        stable = el["stable"].values[i] == 1
        assert stable.sum() == 1
        for c in ("hub_amplitude_x", "hub_amplitude_y"):
            np.testing.assert_allclose(el[c].values[i][stable][0], sim[c].values[i], rtol=0.005)


def test_a_sweep_records_its_method():
    """CHANGELOG 0.2: every question records its method in its result; SweepResult had
    none (only its dataset's attrs). Oracle: the method of the function each point runs
    (linear_response's on the model: multiblade; the junction's: polynomial) and the
    dataset's attribute."""
    from groundres.linear.bands import linear_response
    from groundres.nonlinear.junction import junction

    res = sweep(EX, "linear", OMEGA[:5], {"nb": [0.02, 0.04]})
    assert res.method == linear_response(EX, OMEGA[:5]).method == "multiblade"
    assert res.to_dict()["method"] == res.dataset.attrs["method"] == res.method
    res = sweep(EX, "junction", grid={"n0": [0.0, 0.03]})
    assert res.method == res.to_dict()["method"] == junction(EX).method == "polynomial"
