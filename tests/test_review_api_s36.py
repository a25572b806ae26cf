"""Review of the public API, round s36: a new user's questions to each function of
``groundres.__all__`` on the shipped examples, and their bad inputs.

One test per defect found; each docstring names its oracle, an independent fact the
answer is checked against.
"""

import math

import numpy as np
import pytest

import groundres as gr
from groundres import ModelError

TONGUE = gr.example("tongue1984")


@pytest.mark.parametrize("options, match", [
    ({"tol": 1e10}, "tol must be in"), ({"tol": 0.1}, "tol must be in"),
    ({"tol": True}, "tol must be a real number"), ({"tol": 0}, "tol must be in"),
    ({"tol": math.nan}, "tol must be a finite number"),
    ({"max_iter": 2.5}, "max_iter must be an integer"), ({"max_iter": 0}, "max_iter must be"),
    ({"seed": (1.7, 2.3)}, "seed must be a Newton start"),
    ({"seed": "abc"}, "seed must be a Newton start"),
    ({"seed": (math.nan, 2.3, 0.03)}, "seed a~ must be a finite number"),
])
def test_junction_refuses_a_loose_tolerance_and_a_malformed_start(options, match):
    """junction(tongue1984, tol=1e10) (or tol=True, 0.1) stopped on Newton's first damped
    step and answered nb~ = 0.0507 with success=True; tol=0 or NaN ran every start out and
    answered NOT_FOUND; max_iter=2.5 and a seed of two numbers reached range() and tuple
    unpacking (TypeError, ValueError). Oracle: the paper's junction, nb~_crit in (0.036,
    0.037) (Tongue 1984, Fig. 13), which the loosest tolerance taken still gives."""
    with pytest.raises(ModelError, match=match):
        gr.junction(TONGUE, **options)
    from groundres.nonlinear.junction import MAX_TOL

    assert 0.036 < gr.junction(TONGUE, tol=MAX_TOL).nb < 0.037


def test_periodic_orbits_refuses_a_seed_pair_that_is_no_orbit_guess():
    """periodic_orbits(tongue1984, 1.3, seeds=[(zeros(10), 6.4)]) answered a CONVERGED
    orbit of amplitude 0 (the equilibrium; trivial multiplier 0.40, not 1) and counted it;
    a NaN period hung, a zero period raised AttributeError, a NaN state scipy's ValueError,
    a bool period was taken as 1, and another model's limit cycle reached numpy's
    broadcasting error. Oracle: the orbit shot from the limit cycle itself, whose state
    and period as a pair give the same orbit (amplitude 0.8313, trivial multiplier 1)."""
    cycle_orbit = gr.periodic_orbits(TONGUE, 1.3).orbits[0]
    y0, period = cycle_orbit.y0, cycle_orbit.period
    again = gr.periodic_orbits(TONGUE, 1.3, seeds=[(y0, period)]).orbits[0]
    assert again.success and again.amplitudes["x"] == pytest.approx(
        cycle_orbit.amplitudes["x"], rel=1e-6)
    other = gr.limit_cycles(gr.example("hammond1974_hydraulic"), 26.0).cycles
    for seeds, match in [([(0.0 * y0, period)], "rest state"),
                         ([(y0, math.nan)], "seed period must be a finite"),
                         ([(y0, 0.0)], "seed period must be in"),
                         ([(y0, True)], "seed period must be a real number"),
                         ([(y0 + math.nan, period)], "each finite"),
                         ([("abc", period)], "numbers"),
                         (other, "of another model")]:
        with pytest.raises(ModelError, match=match):
            gr.periodic_orbits(TONGUE, 1.3, seeds=seeds)


HYDRAULIC = gr.example("hammond1974_hydraulic")


@pytest.mark.parametrize("options, match", [
    ({"max_lag": -1.0}, "max_lag must be in"), ({"max_lag": 0.0}, "max_lag must be in"),
    ({"direction": 5}, "direction must be 1"), ({"stability": "no"}, "stability must be True"),
    ({"value": 5.0}, "not an option of branches"),
])
def test_branches_by_harmonic_balance_check_their_continuation_options(options, match):
    """branches(hammond1974_hydraulic, rpm=(240, 280), max_lag=-1) answered no branch at all
    with status SUCCESS (every seed's lag amplitude is above -1 rad, so every seed was
    skipped); direction=5 traced both ways, stability="no" computed the multipliers, and
    value=5 was ignored. Oracle: the same call without the option has one branch, stable
    at 26.18 rad/s (250 rpm), where limit_cycles finds a stable cycle."""
    w = 250.0 * math.pi / 30.0
    assert any(c.stable for c in gr.limit_cycles(HYDRAULIC, w).cycles)
    plain = gr.branches(HYDRAULIC, rpm=(240, 280), jumps=False)
    assert len(plain.branches) == 1 and plain.branches[0].speed.min() < w
    with pytest.raises(ModelError, match=match):
        gr.branches(HYDRAULIC, rpm=(240, 280), jumps=False, **options)


@pytest.mark.parametrize("option, match", [
    ({"rtol": 5.0}, "rtol must be in"), ({"floor": 3.0}, "floor must be in"),
    ({"n_window": 1}, "n_window must be an integer"), ({"t_max": -1.0}, "t_max must be in"),
    ({"ceiling": -1.0}, "ceiling must be in"),
    ({"atol": -1.0}, r"atol must be in \[0, 0.0001\], got -1$"),
])
def test_compare_refuses_a_bad_simulate_option_instead_of_failing_every_row(option, match):
    """compare(tongue1984, 1.3, rtol=5) answered status FAILED, its one row "simulation
    failed: rtol must be in [1e-15, 1), got 5" (each row's simulation caught the bad input
    as its own failure); atol=-1 was named as an array of six. Oracle: simulate itself,
    given the same option, refuses it with the same ModelError; basin_threshold (which passes
    its options to simulate too) already did."""
    with pytest.raises(ModelError, match=match):
        gr.simulate(TONGUE, 1.3, **option)
    with pytest.raises(ModelError, match=match):
        gr.compare(TONGUE, 1.3, **option)


@pytest.mark.parametrize("call, match", [
    (lambda: gr.sweep(HYDRAULIC, "linear", rpm=[200.0], grid=5), "grid must be a dict"),
    (lambda: gr.sweep(HYDRAULIC, "linear", rpm=[200.0], grid=["gear_damping"]),
     "grid must be a dict"),
    (lambda: gr.sweep(HYDRAULIC, "linear", rpm=[200.0], out=5), "out must be a file path"),
    (lambda: gr.sweep(HYDRAULIC, "linear", rpm=[200.0], chunksize=4),
     "chunksize: not an option of sweep"),
])
def test_sweep_refuses_inputs_that_reached_a_type_error(call, match):
    """sweep(model, "linear", rpm=[200], grid=5) raised TypeError ('int' object is not
    iterable) from spec.py, out=5 TypeError from os.fspath, a misspelt option TypeError
    naming run_sweep, not sweep. Oracle: the documented types (grid a dict of parameter ->
    values, out a path, options run_sweep's keywords), of which a well-typed call runs."""
    assert gr.sweep(HYDRAULIC, "linear", rpm=[200.0], grid={"gear_damping": [5000.0]},
                    chunk_size=1).success
    with pytest.raises(ModelError, match=match):
        call()


@pytest.mark.parametrize("call, match", [
    (lambda: gr.sweep(HYDRAULIC, "linear", rpm=[200.0, 200.0]), "rpm gives 200 twice"),
    (lambda: gr.sweep(TONGUE, "linear", [1.0, 1.0]), "speeds gives a value twice"),
    (lambda: gr.sweep(HYDRAULIC, "linear", rpm=[200.0],
                      grid={"gear_damping": [5000.0, 5000.0]}), "gives a value twice"),
    (lambda: gr.sweep(HYDRAULIC, "linear", rpm=[200.0], grid={"gear_damping": [True]}),
     "must be a non-empty list of finite numbers"),
    (lambda: gr.sweep(HYDRAULIC, "linear", rpm=[200.0], overwrite="yes"),
     "overwrite must be True or False"),
    (lambda: gr.sweep(HYDRAULIC, "linear", rpm=[200.0], progress="no"),
     "progress must be True or False"),
])
def test_sweep_refuses_repeated_points_and_a_bool_for_a_number(call, match):
    """sweep(model, "linear", rpm=[200, 200]) computed the speed twice and wrote a dataset
    with a repeated speed coordinate; a grid value given twice was computed twice, a grid
    value True swept the gear damping at 1 N s/m, progress="no" and overwrite="yes" were
    taken for their truth. Oracle: limit_cycles and periodic_orbits, which refuse a speed
    given twice ("give each speed once"), and validation.check_bool's rule for flags."""
    with pytest.raises(ModelError, match="twice"):
        gr.limit_cycles(HYDRAULIC, rpm=[200.0, 200.0])
    with pytest.raises(ModelError, match=match):
        call()


def _uncertain_hydraulic(path):
    """The model and uncertainty of conftest's ``hydraulic_uncertain_path``."""
    model = gr.load_model(path)
    return model, gr.read_uncertainty(path, model)


@pytest.mark.parametrize("options, match", [
    ({"rpm": [200.0, 200.0]}, "rpm gives 200 twice"),
    ({"rpm": [200.0], "overwrite": 1}, "overwrite must be True or False"),
    ({"rpm": [200.0], "out": 5}, "out must be a file path"),
])
def test_reliability_refuses_a_repeated_speed_a_non_bool_flag_and_a_non_path(
        hydraulic_uncertain_path, options, match):
    """reliability(model, u, rpm=[200, 200]) computed the speed twice (probability and
    interval columns repeated); overwrite=1 was taken for True; out=5 raised TypeError from
    os.fspath in chunks.py. Oracle: the same study at rpm=[200] answers one speed, and
    limit_cycles refuses a speed given twice."""
    model, u = _uncertain_hydraulic(hydraulic_uncertain_path)
    once = gr.reliability(model, u, rpm=[200.0], sobol_samples=0)
    assert once.speeds.size == 1 and once.success
    with pytest.raises(ModelError, match=match):
        gr.reliability(model, u, sobol_samples=0, **options)


@pytest.mark.parametrize("call, match", [
    (lambda: gr.unstable_bands(TONGUE, n_grid=10 ** 9), "n_grid must be at most 100000, got 1e"),
    (lambda: gr.design(HYDRAULIC, parts="margin", n_speeds=10 ** 9),
     "n_speeds must be at most 100000, got 1e"),
    (lambda: gr.branches(TONGUE, n_seeds=10 ** 9), "n_seeds must be at most 1000, got 1e"),
])
def test_a_grid_or_seed_count_beyond_any_use_is_refused_not_run(call, match):
    """unstable_bands(tongue1984, n_grid=10**9), design(..., n_speeds=10**9) and
    branches(tongue1984, n_seeds=10**9) ran on (no answer in minutes; 8 GB for the grid
    alone), where simulate's samples_per_period and n_window, and limit_cycles' n_scan, have
    an upper end. Oracle: the band edges are root-found, so the largest grid taken gives
    the default grid's band to 1e-9 (tongue1984: 0.98-1.64) on a grid ten times finer."""
    coarse, fine = gr.unstable_bands(TONGUE), gr.unstable_bands(TONGUE, n_grid=4000)
    assert [e for b in fine.bands for e in (b.low, b.high)] == pytest.approx(
        [e for b in coarse.bands for e in (b.low, b.high)], rel=1e-9)
    with pytest.raises(ModelError, match=match):
        call()


@pytest.mark.parametrize("profile", [([0.0, True], [0.8, 1.0]), ([0.0, 100.0], [0.8, np.True_])])
def test_spinup_refuses_a_bool_in_its_speed_profile(profile):
    """spinup(tongue1984, profile=([0, True], [0.8, 1.0])) ran a ramp of one time unit
    (True taken as 1) and answered SUCCESS. Oracle: validation's rule, which every other
    number of the API follows (simulate's t_end=True, spinup's own rate=True are refused:
    "must be a real number")."""
    with pytest.raises(ModelError, match="must be a real number"):
        gr.spinup(TONGUE, 0.8, 1.0, True)
    with pytest.raises(ModelError, match="profile must be a pair"):
        gr.spinup(TONGUE, profile=profile)


@pytest.mark.parametrize("speed", [2.0, 4.0])
def test_basin_threshold_names_direction_for_an_unknown_coordinate(speed):
    """basin_threshold(tongue1984, 2.0, direction={"z": 1}) answered NOT_APPLICABLE (no
    cycle pair at omega~ 2: the direction was never read) and at 4.0 refused it as "init:
    unknown coordinate 'z'", a parameter the call does not have. Oracle: the model's
    coordinates, x and lag1..lag4 (GroundModel.fuselage.names and its blades), which the
    message lists, and the same direction in x, which is taken."""
    assert TONGUE.fuselage.names == ("x",) and TONGUE.n_blades == 4
    assert gr.basin_threshold(TONGUE, 2.0, direction={"x": 1.0}).rows[0].status \
        is gr.Status.NOT_APPLICABLE
    with pytest.raises(ModelError, match="^direction: unknown coordinate 'z'; allowed: x, lag1"):
        gr.basin_threshold(TONGUE, speed, direction={"z": 1.0})


@pytest.mark.parametrize("rpm", [(True, 300.0), ("100", "300")])
def test_an_rpm_range_of_a_bool_or_strings_is_refused(rpm):
    """unstable_bands(hammond1974_hydraulic, rpm=(True, 300)) answered for 1-300 rpm (True
    taken as 1 rpm by float()), rpm=("100", "300") for 100-300 rpm, where lo=True and
    lo="100" are refused. Oracle: the same range given as lo, hi in rad/s, whose check
    refuses these values ("must be a real number")."""
    with pytest.raises(ModelError, match="lo must be a real number"):
        gr.unstable_bands(HYDRAULIC, rpm[0], 300.0 * math.pi / 30.0)
    for call in (lambda: gr.unstable_bands(HYDRAULIC, rpm=rpm),
                 lambda: gr.design(HYDRAULIC, rpm=rpm, parts="margin"),
                 lambda: gr.spinup(HYDRAULIC, rate=30.0, rpm=rpm)):
        with pytest.raises(ModelError, match="rpm must be a real number"):
            call()


def _decay_record():
    from groundres.identify.records import Record

    t = np.arange(0.0, 15.0, 0.01)
    x = 0.05 * np.exp(-0.3 * t) * np.cos(12.0 * t)
    x += 1e-5 * np.random.default_rng(0).standard_normal(t.size)
    return Record(time=t, channels={"x": x}, source="synthetic")


@pytest.mark.parametrize("options, match", [
    ({"max_order": 0}, r"max_order must be an integer in \[2, 200\]"),
    ({"max_order": 3}, "max_order must be even"),
    ({"max_order": 10 ** 6}, "max_order must be an integer"),
    ({"n_boot": 2.5}, "n_boot must be an integer"), ({"n_boot": -1}, "n_boot must be"),
    ({"seed": -1}, "seed must be an integer"), ({"start_s": -1.0}, "start_s must be in"),
    ({"n_blades": 3.5}, "n_blades must be an integer"),
    ({"n_blades": True}, "n_blades must be an integer"),
])
def test_identify_modes_checks_its_numbers_at_the_edge(options, match):
    """identify_modes(record, max_order=0) raised IndexError from the ERA, max_order=10**6
    its ValueError, n_boot=2.5 numpy's TypeError; n_blades=3.5 and True were taken as 3 and
    1 blades, max_order=3 (documented even), n_boot=-1, seed=-1 and start_s=-1 were taken.
    Oracle: the command line's bounds for the same numbers (--max-order even in [4, 200],
    --bootstrap in [0, 10000], --seed >= 0, --start >= 0), and the record's known mode,
    12 rad/s at 2.5 % damping, which the defaults identify."""
    rec = _decay_record()
    mode = gr.identify_modes(rec, n_boot=None).modes[0]
    assert mode.frequency.value == pytest.approx(12.0, rel=1e-4)
    assert mode.damping_ratio.value == pytest.approx(0.3 / math.hypot(12.0, 0.3), rel=1e-3)
    with pytest.raises(ModelError, match=match):
        gr.identify_modes(rec, **({"n_boot": None} | options))


@pytest.mark.parametrize("args, options, match", [
    (("gear_damping_N_s_per_m",), {}, "keys must be a sequence"),
    ((["gear_damping_N_s_per_m"] * 2,), {}, "keys names a key twice"),
    ((["gear_damping_N_s_per_m"],), {"max_nfev": 0}, "max_nfev must be an integer"),
    ((["gear_damping_N_s_per_m"],), {"max_nfev": 2.5}, "max_nfev must be an integer"),
    ((["gear_damping_N_s_per_m"],), {"identifications": [5]}, "must be a sequence of Ident"),
])
def test_fit_model_checks_its_keys_identifications_and_budget(args, options, match):
    """fit_model(ids, "hammond1974", "gear_damping_N_s_per_m") read the key's letters as
    keys ("key 'g' is not a numeric key"); a key given twice was fitted as two parameters;
    max_nfev=0 reached scipy's ValueError, max_nfev=2.5 hung in least_squares; [5] for the
    identifications raised AttributeError. Oracle: the same fit with the key in a list and
    the default budget runs and reports exactly the one key, its value > 0."""
    ident = gr.identify_modes(_decay_record(), speed=250.0 * math.pi / 30.0, n_boot=None)
    ok = gr.fit_model([ident], "hammond1974", ["gear_damping_N_s_per_m"])
    assert ok.keys == ("gear_damping_N_s_per_m",) and ok.values[0] > 0
    options = {"identifications": [ident]} | options
    with pytest.raises(ModelError, match=match):
        gr.fit_model(options.pop("identifications"), "hammond1974", *args, **options)


@pytest.mark.parametrize("call, match", [
    (lambda rec: gr.identify_sweep(rec), "records must be a sequence"),
    (lambda rec: gr.identify_sweep([rec], n_boots=10), "n_boots: not an option of identify_sw"),
    (lambda rec: gr.identify_sweep([rec], windows=1), "windows must be True or False"),
])
def test_identify_sweep_refuses_one_record_a_misspelt_option_and_a_non_bool(call, match):
    """identify_sweep(record) raised TypeError ('Record' object is not iterable), a misspelt
    option TypeError naming identify_modes, and windows=1 was taken for True. Oracle: the
    same record in a list is identified at its known mode (12 rad/s), as identify_modes
    identifies it alone."""
    rec = _decay_record()
    sweep = gr.identify_sweep([rec], speed=26.0, n_boot=None)
    assert sweep.identifications[0].modes[0].frequency.value == pytest.approx(
        gr.identify_modes(rec, speed=26.0, n_boot=None).modes[0].frequency.value, rel=1e-12)
    with pytest.raises(ModelError, match=match):
        call(rec)


@pytest.mark.parametrize("call, match", [
    (lambda tmp: gr.load_model(5), "must be given by its path"),
    (lambda tmp: gr.read_uncertainty(5), "must be given by its path"),
    (lambda tmp: gr.save_model(HYDRAULIC, 5), "must be given by its path"),
    (lambda tmp: gr.save_model(5, tmp / "m.toml"), "model must be a GroundModel"),
    (lambda tmp: gr.save_model(HYDRAULIC, tmp), "is a folder, not a model file"),
    (lambda tmp: gr.save_model(HYDRAULIC, tmp / "no" / "m.toml"), "does not exist"),
])
def test_model_files_refuse_a_non_path_a_non_model_and_a_folder(tmp_path, call, match):
    """load_model(5) and read_uncertainty(5) raised TypeError from os.fspath, save_model(m,
    5) the same; save_model(5, path) AttributeError; save_model(m, folder) IsADirectoryError
    (renaming its temporary file onto the folder), a missing folder FileNotFoundError. Oracle:
    load_model of a missing file or of a folder, which already names the path in a
    ModelError; and the round trip, which gives the saved model back."""
    back = gr.load_model(gr.save_model(HYDRAULIC, tmp_path / "back.toml"))
    assert back.to_dict() == HYDRAULIC.to_dict()
    with pytest.raises(ModelError, match="is a folder"):
        gr.load_model(tmp_path)
    with pytest.raises(ModelError, match=match):
        call(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["back.toml"]


@pytest.mark.parametrize("options, match", [
    ({"sections": ["lineer"]}, "sections must be a sequence of section keys"),
    ({"sections": "linear"}, "sections must be a sequence of section keys"),
    ({"n_speeds": 2.5}, r"n_speeds must be an integer in \[10, 20000\]"),
    ({"check_speeds": -1}, "check_speeds must be an integer"),
    ({"figures": 1}, "figures must be True or False"),
    ({"speed_range": (3.0, 1.0)}, "lo < hi"), ({"speed_range": (math.nan, 1.0)}, "finite"),
    ({"overwrite": 1}, "overwrite must be True or False"),
])
def test_write_report_checks_its_options_before_computing(tmp_path, options, match):
    """write_report(tongue1984, out, sections=["lineer"]) wrote an empty report with status
    SUCCESS; sections="linear" (a string) ran the sections whose keys are substrings of it;
    n_speeds=2.5 and check_speeds=-1 were taken; speed_range=(3, 1) answered a FAILED
    report; overwrite=1 was taken for True; out=5 raised TypeError from os.fspath.
    Oracle: the command line's bounds for the grid (--speeds in [50, 20000]), SECTIONS' keys,
    and the same report with its options spelt right, which has the linear section."""
    ok = gr.write_report(TONGUE, tmp_path / "ok.html", sections=["linear"], n_speeds=100,
                         figures=False)
    assert ok.success and list(ok.sections) == ["linear"]
    with pytest.raises(ModelError, match="must be given by its path"):
        gr.write_report(TONGUE, 5)
    with pytest.raises(ModelError, match=match):
        gr.write_report(TONGUE, tmp_path / "r.html", **options)
    assert not (tmp_path / "r.html").exists()


def test_a_study_refuses_a_client_that_is_no_dask_client(hydraulic_uncertain_path):
    """reliability(model, u, rpm=[200], client=5) raised AttributeError ('int' object has
    no attribute 'scatter') from cluster.py after sampling; sweep(..., client=5) the same
    from scheduler_info. Oracle: the same studies with client=None run here and succeed."""
    model, u = _uncertain_hydraulic(hydraulic_uncertain_path)
    assert gr.reliability(model, u, rpm=[200.0], sobol_samples=0, client=None).success
    assert gr.sweep(HYDRAULIC, "linear", rpm=[200.0], client=None).success
    for call in (lambda: gr.reliability(model, u, rpm=[200.0], sobol_samples=0, client=5),
                 lambda: gr.sweep(HYDRAULIC, "linear", rpm=[200.0], client=5)):
        with pytest.raises(ModelError, match="client must be a distributed.Client"):
            call()


@pytest.mark.parametrize("index", [5, -1, 1.0, True])
def test_periodic_orbits_at_refuses_an_index_as_limit_cycles_at_does(index):
    """periodic_orbits(tongue1984, [1.2, 1.3]).at(5) raised numpy's IndexError, at(-1) gave
    the last speed's orbits and at(1.0) raised IndexError too, where LimitCycles.at refuses
    each by name. Oracle: LimitCycles.at on the same speeds, and at(1), which gives the
    orbits at 1.3."""
    orbits, cycles = gr.periodic_orbits(TONGUE, [1.2, 1.3]), gr.limit_cycles(TONGUE, [1.2, 1.3])
    assert [o.speed for o in orbits.at(1).orbits] == [1.3]
    for result in (cycles, orbits):
        with pytest.raises(ModelError, match="at takes the index of a speed"):
            result.at(index)


def test_a_spinup_held_on_a_modulated_limit_cycle_is_not_called_rest():
    """spinup(hammond1974_failed, rate=20, rpm=(240, 270)) ended final_state REST (status
    NOT_SETTLED) with the motion at 0.0126 m in x: at the time cap one cycle's amplitude
    was compared with another's, and the beat of the torus (dissimilar blades) read as a
    decay (the last cycle under 0.9 of the middle one). Oracle: limit_cycles at 270 rpm,
    a stable cycle of 0.0267 m in y (harmonic balance), and simulate at 270 rpm, which
    settles on it; the spin-up's final amplitude is that cycle's."""
    failed = gr.example("hammond1974_failed")
    cycle = [c for c in gr.limit_cycles(failed, rpm=270.0).cycles if c.stable][0]
    assert gr.simulate(failed, rpm=270.0).amplitudes["y"] == pytest.approx(
        cycle.amplitudes["y"], rel=0.01)
    run = gr.spinup(failed, rate=20.0, rpm=(240.0, 270.0))
    assert run.final_amplitude == pytest.approx(cycle.amplitudes["y"], rel=0.02)
    from groundres.timedomain.final_state import FinalState

    assert run.final_state is FinalState.LIMIT_CYCLE


def test_an_si_seed_far_beyond_the_small_motion_model_is_not_shot():
    """Oracle: the approximation's own amplitude scan, which ends at 10 m (rad): an SI
    seed 1e5 times hammond1974_hydraulic's orbit at 26 rad/s (1.4 km) ran for minutes;
    it is now not shot, as a paper-form seed beyond MAX_SEED_AMPLITUDE already was, and a
    seed 1 % off the orbit still converges onto it."""
    from groundres.timedomain.orbits import MAX_SEED_SI

    g = gr.example("hammond1974_hydraulic")
    orbit = gr.periodic_orbits(g, 26.0).orbits[0]
    far = gr.periodic_orbits(g, 26.0, seeds=[(orbit.y0 * 1e5, orbit.period)]).orbits
    assert [o.status for o in far] == [gr.Status.NOT_APPLICABLE]
    assert f"beyond {MAX_SEED_SI:g}" in far[0].message
    near = gr.periodic_orbits(g, 26.0, seeds=[(orbit.y0 * 1.01, orbit.period)]).orbits
    assert near[0].success
    assert near[0].amplitudes["y"] == pytest.approx(orbit.amplitudes["y"], rel=1e-6)
