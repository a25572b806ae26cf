"""Review of the public API, round s37: a new user's questions to each function of
``groundres.__all__`` on the shipped examples, the parts of a model, and their bad inputs.

One test per defect found (what s36 covered, ``test_review_api_s36.py``, is not redone);
each docstring names its oracle, an independent fact the answer is checked against.
"""

import numpy as np
import pytest

import groundres as gr
from groundres import ModelError

TONGUE = gr.example("tongue1984")
HYDRAULIC = gr.example("hammond1974_hydraulic")


def test_results_holding_arrays_compare_by_identity_not_by_numpys_ambiguous_truth():
    """limit_cycles(tongue1984, 1.3) == the same call raised numpy's "truth value of an
    array with more than one element is ambiguous" (the generated __eq__ compared the
    speeds and lag-amplitude arrays), as did a cycle with another, two Branches and two
    identifications; hash() raised TypeError. Oracle: the model's own rule
    (GroundModel is eq=False: a model equals itself only), which the results now share;
    the same call's numbers are equal, compared as numbers."""
    a, b = gr.limit_cycles(TONGUE, [1.2, 1.3]), gr.limit_cycles(TONGUE, [1.2, 1.3])
    assert (a == a) and not (a == b) and (a != b)
    assert not (a.cycles[0] == b.cycles[0]) and len({a, b, a.cycles[0]}) == 3
    assert a.to_dict() == b.to_dict()
    from groundres.nonlinear.branches import Branch, Branches

    def branches():     # two speeds of a branch, as branches() builds them
        w = np.array([1.0, 1.1])
        one = Branch(speed=w, frequency=w, amplitudes={"x": w}, lag_amplitude=w,
                     stable=np.array([True, True]))
        return Branches(model=TONGUE, speed_range=(1.0, 1.1), method="polynomial",
                        branches=(one,))
    ba, bb = branches(), branches()
    assert (ba == ba) and not (ba == bb) and not (ba.branches[0] == bb.branches[0])
    assert ba.to_dict() == bb.to_dict()
    ident = [gr.identify_modes(_decay_record(), speed=26.0, n_boot=None) for _ in range(2)]
    assert not (ident[0] == ident[1]) and not (ident[0].modes[0] == ident[1].modes[0])
    assert ident[0].modes[0].frequency == ident[1].modes[0].frequency   # plain numbers


@pytest.mark.parametrize("name", ["ds", "ds_max"])
def test_branch_step_none_is_the_methods_default(name):
    """branches(hammond1974_hydraulic, rpm=(240, 280), method="hb", ds=None) raised
    TypeError (float() of None inside the continuation; ds_max=None: None * float), and
    so did method="el", where the polynomial method's own default is ds_max=None. Oracle:
    the continuations' signatures, whose defaults are numbers (harmonic_branch ds=0.01,
    ds_max=0.02; equivalent_branches 0.02, 0.2): None now leaves the step to them (the
    options handed on no longer hold it), and a step given is still checked."""
    import inspect

    from groundres.nonlinear.branches import _checked_steps
    from groundres.nonlinear.equivalent_continuation import equivalent_branches
    from groundres.nonlinear.harmonic_branch import harmonic_branch

    for route in (harmonic_branch, equivalent_branches):
        assert isinstance(inspect.signature(route).parameters[name].default, float)
    assert _checked_steps({name: None, "n_seeds": 3}) == {"n_seeds": 3}
    assert _checked_steps({name: 0.05}) == {name: 0.05}
    with pytest.raises(ModelError, match=f"{name} must be in"):
        _checked_steps({name: -1.0})


@pytest.mark.parametrize("solver", [0, [], ""])
def test_a_falsy_solver_is_refused_not_taken_for_the_default(solver):
    """limit_cycles(hammond1974_hydraulic, 26, solver=0) (or [], "") ran with a fresh
    solver, as if solver had not been given (``solver or HarmonicSolver(...)``), where
    solver=5 is refused. Oracle: harmonic balance's own check of the solver, which
    refuses every other non-solver ("solver must be a HarmonicSolver of this model")."""
    with pytest.raises(ModelError, match="solver must be a HarmonicSolver"):
        gr.limit_cycles(HYDRAULIC, 26.0, solver=5)
    with pytest.raises(ModelError, match="solver must be a HarmonicSolver"):
        gr.limit_cycles(HYDRAULIC, 26.0, solver=solver)


@pytest.mark.parametrize("options, match", [
    ({"n_speed": 100}, "n_speed: not an option of write_report"),
    ({"progress": 5}, "progress must be a function"),
    ({"names": 5}, "names must be a pair of names"),
    ({"names": ("--out",)}, "names must be a pair of names"),
    ({"sections": ["model", "model"]}, "sections names a section twice"),
])
def test_write_report_names_its_own_bad_keyword(tmp_path, options, match):
    """write_report(tongue1984, out, n_speed=100) raised TypeError "build_report() got an
    unexpected keyword argument" (an internal function's name); progress=5 raised TypeError
    ('int' object is not callable) once the report had started; names=5 raised TypeError
    from unpacking. Oracle: build_report's keywords, the documented options (n_speeds is
    one), with which the same report is written; no file is left by a refusal."""
    ok = gr.write_report(TONGUE, tmp_path / "ok.html", sections=["model"], figures=False,
                         n_speeds=100, progress=lambda key: None)
    assert ok.success and list(ok.sections) == ["model"]
    with pytest.raises(ModelError, match=match):
        gr.write_report(TONGUE, tmp_path / "r.html", **({"sections": ["model"]} | options))
    assert not (tmp_path / "r.html").exists()


@pytest.mark.parametrize("call, match", [
    (lambda: gr.Sum(5), "parts of a Sum law must be a sequence"),
    (lambda: gr.Sum("ab"), "parts of a Sum law must be a sequence"),
    (lambda: gr.PaperForm(0.04, 0.25, 0.025, 0.04, blade_damping=0.05),
     "blade_damping must be a sequence of one nb~ per blade"),
])
def test_a_scalar_for_a_sequence_of_a_law_or_blades_is_a_model_error(call, match):
    """Sum(5) and PaperForm(..., blade_damping=0.05) raised TypeError ('int' object is not
    iterable) from tuple(). Oracle: the documented types (Sum of a tuple of laws,
    blade_damping one nb~ per blade), which are built, and the laws' own parameters,
    refused by name when wrong."""
    assert gr.Sum((gr.Linear(1.0),)).force(2.0) == pytest.approx(2.0)
    assert gr.PaperForm(0.04, 0.25, 0.025, 0.04, blade_damping=[0.04] * 4).is_isotropic
    with pytest.raises(ModelError, match=match):
        call()


@pytest.mark.parametrize("call, match", [
    (lambda: TONGUE.with_speed_range(0), "speed_range must be a pair"),
    (lambda: TONGUE.with_speed_range(()), "speed_range must be a pair"),
    (lambda: TONGUE.with_speed_range((1.0, 2.0, 3.0)), "speed_range must be a pair"),
    (lambda: TONGUE.with_speed_range((True, 2.0)), "speed_range low must be a real number"),
    (lambda: TONGUE.with_speed_range(("0.5", "8")), "speed_range low must be a real number"),
    (lambda: TONGUE.with_speed_range((1.0, 1e9)), r"speed_range high must be in \(0, 100000\]"),
    (lambda: HYDRAULIC.with_elements((1.0, 2.0)), "elements must be a sequence of groundres"),
    (lambda: HYDRAULIC.with_elements(5), "elements must be a sequence of groundres"),
    (lambda: TONGUE.with_name(None), "name must be a string"),
])
def test_a_models_speed_range_elements_and_name_are_checked(call, match):
    """with_speed_range(0) raised TypeError, () and a triple ValueError from unpacking,
    (True, 2) and ("0.5", "8") were taken as 1-2 and 0.5-8 (float()), 1e9 was kept beyond
    every function's speed bound; with_elements((1.0, 2.0)) built a model whose elements
    are two numbers (AttributeError at the first analysis), with_elements(5) TypeError;
    with_name(None) named the model 'None'. Oracle: the speed check of every function
    (lo, hi finite in (0, 100000], "must be a real number"), and the documented range,
    which is kept: with_speed_range((0.8, 2.0)) gives unstable_bands over 0.8-2.0."""
    narrowed = TONGUE.with_speed_range((0.8, 2.0))
    assert narrowed.speed_range == (0.8, 2.0)
    assert gr.unstable_bands(narrowed).speed_range == (0.8, 2.0)
    with pytest.raises(ModelError, match=match):
        call()


def test_a_sweep_grid_value_given_as_text_is_refused():
    """sweep(tongue1984, "linear", [1.3], grid={"nb": "0.04"}) swept nb = 0.04, the string
    read as a number, where rpm="100" and a bool grid value are refused (s36). Oracle:
    the same grid given as numbers, which runs at its one point."""
    from groundres.studies.spec import make_spec      # what sweep checks first

    assert make_spec(TONGUE, "linear", [1.3], grid={"nb": [0.04]}).grid == (("nb", (0.04,)),)
    for values in ("0.04", ["0.04"]):
        with pytest.raises(ModelError, match="grid nb must be a non-empty list of finite"):
            make_spec(TONGUE, "linear", [1.3], grid={"nb": values})


@pytest.mark.parametrize("code", ["nope", 5, None])
def test_an_unknown_status_code_is_refused_listing_the_codes(code):
    """Status.from_code("nope") said only "unknown status code", and 5 was looked up as
    "5". Oracle: the members' own codes (Status.PERIODIC.code == "periodic"), each of
    which reads back to its member. A ValueError (ModelError's base), not a ModelError:
    groundres.errors imports status, which therefore cannot import errors
    (test_architecture's no-cycle rule)."""
    assert all(gr.Status.from_code(s.code) is s for s in gr.Status)
    with pytest.raises(ValueError, match="code must be a status code, one of success"):
        gr.Status.from_code(code)


def test_read_uncertainty_refuses_a_model_that_is_no_model(hydraulic_uncertain_path):
    """read_uncertainty(path, 5) raised AttributeError ('int' object has no attribute
    'parameters'). Oracle: the same file read with its own model (or none), which gives
    the table's 32 samples."""
    path = hydraulic_uncertain_path
    assert gr.read_uncertainty(path).samples == 32
    assert gr.read_uncertainty(path, gr.load_model(path)).samples == 32
    with pytest.raises(ModelError, match="model must be the file's GroundModel"):
        gr.read_uncertainty(path, 5)


def _decay_record(**changes):
    from groundres.identify.records import Record

    t = np.arange(0.0, 15.0, 0.01)
    x = 0.05 * np.exp(-0.3 * t) * np.cos(12.0 * t)
    x += 1e-5 * np.random.default_rng(0).standard_normal(t.size)
    return Record(**({"time": t, "channels": {"x": x}, "source": "synthetic"} | changes))


@pytest.mark.parametrize("changes, match", [
    ({"channels": 5}, "channels must be a dict"),
    ({"time": "abc"}, "time must be a 1-D sequence of numbers"),
    ({"channels": {"x": np.zeros(10)}}, "channel 'x' has 10 samples, the time 1500"),
    ({"source": 5}, "source must be a string"),
])
def test_a_record_checks_its_shapes_where_it_is_made(changes, match):
    """Record(time, channels=5) and Record(time="abc", ...) were made, and identify_modes
    of them raised TypeError ('int' object is not iterable; ufunc 'isfinite' not
    supported); a channel of 10 samples beside 1500 times was identified as "the record
    (10 samples)". Oracle: the well-formed record's known mode, 12 rad/s, which
    identify_modes finds."""
    mode = gr.identify_modes(_decay_record(), n_boot=None).modes[0]
    assert mode.frequency.value == pytest.approx(12.0, rel=1e-4)
    with pytest.raises(ModelError, match=match):
        _decay_record(**changes)


@pytest.mark.parametrize("args, match", [
    (("hammond1974", [5]), r"keys must be a sequence of \[helicopter\] key names"),
    (("hammond1974", 5), r"keys must be a sequence of \[helicopter\] key names"),
    ((5, ["gear_damping_N_s_per_m"]), "model must be a GroundModel, a model file"),
])
def test_fit_model_refuses_a_key_or_model_that_is_no_name(args, match):
    """fit_model(ids, "hammond1974", [5]) raised TypeError from re ("expected string");
    keys=5 TypeError from tuple(); model=5 was looked up as the example '5' ("example
    must be one of ..."). Oracle: the same fit with the key as a string and the model as
    its example name, which runs and reports the key, its value > 0."""
    ident = gr.identify_modes(_decay_record(), speed=26.0, n_boot=None)
    ok = gr.fit_model([ident], "hammond1974", ["gear_damping_N_s_per_m"])
    assert ok.keys == ("gear_damping_N_s_per_m",) and ok.values[0] > 0
    with pytest.raises(ModelError, match=match):
        gr.fit_model([ident], *args)


def test_identify_sweep_of_no_record_is_refused():
    """identify_sweep([]) answered an empty Sweep (no identification, nothing said), where
    fit_model of no key and a sweep of no speed are refused. Oracle: identify_sweep of
    one record, which identifies its known mode (12 rad/s)."""
    one = gr.identify_sweep([_decay_record()], speed=26.0, n_boot=None)
    assert one.identifications[0].modes[0].frequency.value == pytest.approx(12.0, rel=1e-4)
    with pytest.raises(ModelError, match="records must name at least one record"):
        gr.identify_sweep([])


def test_write_reports_options_are_build_reports_keywords():
    """The options write_report passes on (BUILD_OPTIONS, which a misspelt keyword is
    checked against) are exactly build_report's keywords. Oracle: build_report's
    signature."""
    import inspect

    from groundres.report.page import BUILD_OPTIONS, build_report

    assert set(BUILD_OPTIONS) == set(inspect.signature(build_report).parameters) - {"model"}


def test_limit_cycles_at_one_speed_keeps_that_speeds_notes_only():
    """limit_cycles(tongue1984, [1.2, 2.0]).at(1), the speed with no cycle, carried the
    note "at 1.2 omega~: 1 cycle(s) swing a blade by up to 32.1 deg": every speed's notes
    went to each at(i). Oracle: limit_cycles at each speed alone, whose messages at(i)
    now gives (none at omega~ 2, the large-lag note at 1.2)."""
    both = gr.limit_cycles(TONGUE, [1.2, 2.0])
    for i, w in enumerate((1.2, 2.0)):
        alone = gr.limit_cycles(TONGUE, w)
        assert [str(m) for m in both.at(i).messages] == [str(m) for m in alone.messages]
    assert both.at(1).messages == () and len(both.at(0).messages) == 1


def _fuselage(**changes):
    f = HYDRAULIC.fuselage
    return gr.Fuselage(**({"mass": f.mass, "damping": f.damping, "stiffness": f.stiffness,
                           "hub": f.hub, "names": f.names} | changes))


@pytest.mark.parametrize("call, match", [
    (lambda: gr.Rotor(5), "rotor blades must be a sequence of groundres Blade"),
    (lambda: _fuselage(mass="x"), "fuselage mass must be a matrix of numbers"),
    (lambda: _fuselage(hub=0.0), r"fuselage hub participation must be a finite \(2, 2\)"),
    (lambda: _fuselage(names=5), "fuselage names must be 2 distinct coordinate names"),
    (lambda: _fuselage(names=0), "fuselage names must be 2 distinct coordinate names"),
    (lambda: _fuselage(names=np.eye(2)), "fuselage names must be 2 distinct coordinate"),
    (lambda: _fuselage(names=("x", "x")), "fuselage names must be 2 distinct coordinate"),
    (lambda: gr.Fuselage.physical(mass_x=1.0, stiffness_x=1.0, roll=5.0),
     r"roll must be \(inertia, stiffness\[, damping\]\)"),
])
def test_the_parts_of_a_model_refuse_what_is_no_part(call, match):
    """Rotor(5) raised TypeError ('int' object is not iterable); Fuselage(mass="x") numpy's
    ValueError (could not convert string to float), hub=0 a reshape ValueError, names=5
    TypeError and names=np.eye(2) numpy's ambiguous truth; names=0 was taken for the
    default (q1, q2) and ("x", "x") named two coordinates alike (one amplitude key for
    both); physical(roll=5.0) raised TypeError. Oracle: hammond1974_hydraulic's own
    parts, which rebuild it (the same names x, y) and the documented shapes."""
    rebuilt = _fuselage()
    assert rebuilt.names == ("x", "y") and np.array_equal(rebuilt.hub, HYDRAULIC.fuselage.hub)
    assert gr.Rotor(list(HYDRAULIC.rotor.blades)).n_blades == 4
    with pytest.raises(ModelError, match=match):
        call()


@pytest.mark.parametrize("index", [5, -3, "x", True, 1.0])
def test_indexing_a_result_beyond_its_parts_says_what_it_has(index):
    """limit_cycles(tongue1984, [1.2, 1.3])[5] raised "tuple index out of range" (naming no
    result), ["x"] "tuple indices must be integers" and [True] gave the second cycle.
    Oracle: the result's own parts (two cycles, lc[0] and lc[-1] the cycles at 1.2 and
    1.3, a slice a tuple of them). The IndexError or TypeError of a sequence, with the
    count: status cannot import groundres.errors (errors imports status)."""
    lc = gr.limit_cycles(TONGUE, [1.2, 1.3])
    assert (lc[0].speed, lc[-1].speed) == (1.2, 1.3) and lc[0:2] == lc.cycles
    kind = IndexError if isinstance(index, int) and not isinstance(index, bool) else TypeError
    with pytest.raises(kind, match=r"LimitCycles has 2 cycles \(index 0\.\.1 or -2\.\.-1\)"):
        lc[index]


def test_branches_says_why_the_polynomial_method_does_not_apply():
    """branches(hammond1974_hydraulic, method="polynomial") said "method must be 'auto' or
    one of hb, el ..., got 'polynomial'", as if the method were misspelt, where
    limit_cycles says it does not apply and why. Oracle: limit_cycles' refusal of the same
    method on the same model, whose words branches now uses."""
    with pytest.raises(ModelError, match="does not apply to 'hammond1974_hydraulic': the "
                                         "polynomial method needs the paper's form"):
        gr.limit_cycles(HYDRAULIC, 26.0, method="polynomial")
    with pytest.raises(ModelError, match="does not apply to 'hammond1974_hydraulic': the "
                                         "polynomial method needs the paper's form"):
        gr.branches(HYDRAULIC, method="polynomial")
    with pytest.raises(ModelError, match="method must be 'auto' or one of hb, el"):
        gr.branches(HYDRAULIC, method="polynomal")


def test_load_sweep_refuses_a_path_that_is_no_path_or_no_sweep(tmp_path):
    """load_sweep(5) raised TypeError from os.fspath, load_sweep of an HTML page or of a
    folder xarray's ValueError ("did not find a match in any of xarray's currently
    installed IO backends"). Oracle: load_sweep of a missing file, which already says
    "no sweep results found" in a ModelError, and the rule of every other path of the
    API (load_model(5): "must be given by its path")."""
    with pytest.raises(ModelError, match="no sweep results found"):
        gr.load_sweep(tmp_path / "missing.nc")
    page = tmp_path / "page.html"
    page.write_text("<html></html>")
    for path, match in [(5, "must be given by its path"),
                        (page, "not a netCDF file of sweep results"),
                        (tmp_path, "not a netCDF file of sweep results")]:
        with pytest.raises(ModelError, match=match):
            gr.load_sweep(path)


def test_the_limit_cycle_plots_name_a_quantity_or_result_they_cannot_draw():
    """plots.limit_cycles.limit_cycles_plot(limit_cycles(tongue1984, ...), "y") raised
    KeyError 'y' (tongue1984 moves in x only), a Branches given to it AttributeError
    ('Branches' object has no attribute 'speeds'), and plots.lco.branches_plot of a
    LimitCycles AttributeError too. Oracle: the model's coordinates (x) and the
    documented quantities lag and frequency, each of which is drawn."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from groundres.plots.lco import branches_plot
    from groundres.plots.limit_cycles import limit_cycles_plot

    cycles = gr.limit_cycles(TONGUE, [1.2, 1.5])
    for quantity in ("x", "lag", "frequency"):
        assert limit_cycles_plot(cycles, quantity) is not None
    plt.close("all")
    with pytest.raises(ModelError, match="quantity must be one of x, lag, frequency, got 'y'"):
        limit_cycles_plot(cycles, "y")
    with pytest.raises(ModelError, match="result must be a LimitCycles"):
        limit_cycles_plot(object())
    with pytest.raises(ModelError, match="result must be a Branches"):
        branches_plot(cycles)


@pytest.mark.parametrize("groups, match", [
    ({}, "missing: epsilon, nu0, n0, nb"), ({"epsilon": 0.04}, "missing: nu0, n0, nb"),
    ({"epsilon": 0.04, "nu0": 0.25, "n0": 0.025, "nb": 0.04, "eps": 0.1}, "eps: not a group"),
])
def test_from_paper_names_a_missing_or_misspelt_group(groups, match):
    """GroundModel.from_paper() and from_paper(epsilon=0.04) raised PaperForm's TypeError
    ("missing 4 required positional arguments"), a misspelt group its "unexpected keyword
    argument". Oracle: the paper's four groups of Eqs. (7)-(9), with which the model is
    built and has them (its paper form's nb is the one given)."""
    full = {"epsilon": 0.04, "nu0": 0.25, "n0": 0.025, "nb": 0.04}
    assert gr.GroundModel.from_paper(**full).paper.nb == 0.04
    with pytest.raises(ModelError, match=match):
        gr.GroundModel.from_paper(**groups)


@pytest.mark.parametrize("law", [gr.Quadratic(1.0), gr.Coulomb(1.0), gr.Linear(1.0)])
def test_a_laws_equivalent_damping_refuses_text_and_bools(law):
    """Quadratic(1.0).equivalent_damping('x') raised numpy's ValueError (could not convert
    string to float), equivalent_damping(True) answered the damping at V = 1. Oracle: the
    law's own check of a number out of range ("V must be finite and in (0, inf)"), and
    the closed form at a number, c_eq = 8 g V / (3 pi) for the quadratic law."""
    assert gr.Quadratic(1.0).equivalent_damping(2.0) == pytest.approx(16.0 / (3.0 * np.pi))
    with pytest.raises(ModelError, match=r"V must be finite and in \(0, inf\)"):
        law.equivalent_damping(-1.0)
    for v in ("x", True):
        with pytest.raises(ModelError, match="V must be a number or an array of numbers"):
            law.equivalent_damping(v)


def test_blade_counts_seeds_and_threads_beyond_any_use_are_refused(hydraulic_uncertain_path):
    """Left by the review, fixed by the lead: Rotor.identical took up to 10,000 blades and
    Rotor(...) any number (the rest of the package, the CLI's --n-blades included, stops at
    MAX_BLADES = 100); reliability took seed=1e300 and threads=1e300. Oracle: the bounds
    the docstrings and validation.MAX_BLADES state; 100 blades is still a rotor."""
    from groundres.model.components import Rotor
    from groundres.validation import MAX_BLADES

    blade = gr.example("hammond1974").rotor.blades[0]
    assert Rotor.identical(MAX_BLADES, blade).n_blades == MAX_BLADES
    with pytest.raises(ModelError, match=r"n_blades must be an integer in \[2, 100\], got 101"):
        Rotor.identical(MAX_BLADES + 1, blade)
    with pytest.raises(ModelError, match="rotor must have at most 100 blades, got 101"):
        Rotor((blade,) * (MAX_BLADES + 1))
    path = hydraulic_uncertain_path
    model, unc = gr.load_model(path), gr.read_uncertainty(path)
    for key, value in (("threads", 1e300), ("threads", 1025)):
        with pytest.raises(ModelError, match=rf"^{key} must be at most"):
            gr.reliability(model, unc, rpm=(200.0, 300.0), **{key: value})
    # every seed's one range since s39 (validation.check_seed)
    with pytest.raises(ModelError, match=r"^seed must be an integer in "
                       r"\[0, 9223372036854775807\], got 1e\+300$"):
        gr.reliability(model, unc, rpm=(200.0, 300.0), seed=1e300)
