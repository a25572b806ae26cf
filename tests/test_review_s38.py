"""Review s38: bad or unusual input through the Python API and model files.

Oracle: the project's input contract (README.md, docs/index.md): bad input is a
``groundres.ModelError`` naming the parameter, its value and the allowed range,
never another exception nor a wrong answer given as success.
"""

from __future__ import annotations

import pytest

import groundres as g
from groundres.io.reader import shipped_model_path


def test_an_element_on_a_hub_motion_no_coordinate_has_is_refused():
    # an x-only fuselage: its hub never moves in y; the element did nothing, and the
    # paper's form took it for the gear damper in x (limit_cycles answered 'success')
    model = g.example("hammond1974_x").with_elements(
        [g.Element(law=g.Quadratic(g=1000.0), at="hub y")])
    with pytest.raises(g.ModelError, match=r"hub y.*\(x\).*no effect"):
        g.limit_cycles(model, speed=[20.0, 25.0])


def test_one_element_on_every_lag_damper_is_no_paper_gear_damper():
    # one Element(at="lag") is one target per blade: the paper-form check unpacked one
    model = g.example("hammond1974_x").with_elements(
        [g.Element(law=g.Quadratic(g=1000.0), at="lag")])
    assert model.paper is None
    assert g.limit_cycles(model, speed=[20.0, 25.0]).status is g.Status.SUCCESS


def test_an_empty_per_blade_lag_damper_list_in_a_file_is_a_model_error(tmp_path):
    text = open(shipped_model_path("hammond1974")).read().replace(
        "lag_damper_N_m_s_per_rad = 4067.5", "lag_dampers_N_m_s_per_rad = []")
    path = tmp_path / "empty_list.toml"
    path.write_text(text)
    with pytest.raises(g.ModelError, match=r"lag_dampers_N_m_s_per_rad.*4 entries.*got 0"):
        g.load_model(path)


def test_a_record_of_a_rotor_with_more_than_64_blades_reads_as_its_model_does(tmp_path):
    # models have 2 to 100 blades (MAX_BLADES); identify refused the '# n_blades = 100'
    # header that simulate --save wrote for such a model ("a rotor has 2 to 64 blades")
    import numpy as np

    t = np.arange(2000) * 0.01
    x = 0.01 * np.exp(-0.2 * t) * np.cos(12.0 * t)
    lags = "".join(f",lag{k}_deg" for k in range(1, 5))
    rows = "\n".join(f"{a:.6g},{b:.6g}" + ",0.1" * 4 + ",250" for a, b in zip(t, x))
    path = tmp_path / "rec.csv"
    path.write_text(f"# n_blades = 100\ntime_s,x_m{lags},rpm\n{rows}\n")
    result = g.identify_modes(g.read_record(path), max_order=8)
    assert result.modes
    path.write_text(path.read_text().replace("n_blades = 100", "n_blades = 101"))
    with pytest.raises(g.ModelError, match=r"2 to 100 blades"):
        g.identify_modes(g.read_record(path), max_order=8)


@pytest.mark.parametrize("names,taken", [(("x", "lag"), "lag"), (("hub x", "y"), "hub x"),
                                         (("x", "hub y"), "hub y")])
def test_a_fuselage_coordinate_may_not_take_the_name_of_another_element_target(names, taken):
    # Element(at="lag") goes to the blades and at="hub x" to the hub's motion: a
    # coordinate so named was accepted and could never take an element
    import numpy as np

    with pytest.raises(g.ModelError, match=rf"must not be .*got '{taken}'"):
        g.Fuselage(mass=np.eye(2), damping=np.eye(2), stiffness=np.eye(2),
                   hub=np.eye(2), names=names)


def test_a_non_finite_fuselage_matrix_says_so_not_that_its_shape_is_wrong():
    import numpy as np

    # was "must be a finite (1, 1) matrix, got shape (1, 1)"
    with pytest.raises(g.ModelError, match=r"1 non-finite entries \(the first nan\)"):
        g.Fuselage(mass=np.array([[np.nan]]), damping=np.eye(1), stiffness=np.eye(1),
                   hub=np.array([[1.0], [0.0]]), names=("x",))


def _edited(tmp_path, name, old, new):
    text = open(shipped_model_path(name), encoding="utf-8").read()
    assert old in text
    path = tmp_path / f"{name}_edited.toml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return g.load_model(path)


@pytest.mark.parametrize("name,old,new,section", [
    # a two-bladed rotor of the paper's form: branch_junction's ModelError (n >= 3)
    ("tongue1984", "n_blades = 4", "n_blades = 2", "junction"),
    # a Coulomb gear damper: compare's shooting ModelError (laws must be continuous)
    ("tongue1984", 'law = "quadratic"  # the hydraulic damper x~\'|x~\'| of Eq. (21)\ng = 1.0',
     'law = "coulomb"\nf = 0.1', "check"),
])
def test_a_report_section_that_cannot_apply_says_so_and_does_not_fail(tmp_path, name, old, new,
                                                                       section):
    # report --model of these files ended 'section ... failed: ModelError', exit 3
    from groundres.report.page import build_report

    report = build_report(_edited(tmp_path, name, old, new), sections=[section])
    assert report.sections == {section: g.Status.NOT_APPLICABLE}
    assert report.status is g.Status.SUCCESS


def test_the_check_figure_of_a_report_with_nothing_to_draw_warns_nothing(tmp_path):
    # lag_damper 0: matplotlib's "No artists with labels found to put in legend" on stderr
    import warnings

    from groundres.report.page import build_report

    model = _edited(tmp_path, "hammond1974", "lag_damper_N_m_s_per_rad = 4067.5",
                    "lag_damper_N_m_s_per_rad = 0.0")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        report = build_report(model, sections=["check"], check_speeds=2, n_speeds=50)
    assert report.sections == {"check": g.Status.SUCCESS}


def _elastomer_paper():
    law = g.Elastomer(amplitudes=[0.1, 1.0], storage=[1.0, 0.5], loss=[0.3, 0.2],
                      frequency=1.0)
    return g.example("tongue1984").paper.with_(damper=law)


def test_a_paper_form_with_an_elastomer_is_not_the_polynomials_case():
    # lco of such a nondimensional file stopped at every speed with the law's own
    # "an elastomer's force depends on displacement and velocity: use force_xv(x, v)"
    from groundres.nonlinear.limit_cycles import methods_for

    paper = _elastomer_paper()
    assert "polynomial" not in methods_for(paper)
    assert g.limit_cycles(paper, speed=[1.0]).method == "hb"


def test_the_junction_of_an_elastomer_says_why_it_does_not_apply(tmp_path):
    # critical said only "use force_xv(x, v)"; report's junction section failed, exit 3
    from groundres.report.page import build_report

    with pytest.raises(g.ModelError, match=r"velocity damper law; the elastomer"):
        g.junction(_elastomer_paper())
    report = build_report(_elastomer_paper(), sections=["junction"], speed_range=(0.5, 8.0))
    assert report.sections == {"junction": g.Status.NOT_APPLICABLE}


def _modal_file(tmp_path):
    """hammond1974's file with its physical fuselage replaced by one [[helicopter.mode]]."""
    text = open(shipped_model_path("hammond1974"), encoding="utf-8").read()
    physical = ("fuselage_mass", "gear_", "hydraulic")
    text = "\n".join(line for line in text.splitlines() if not line.startswith(physical))
    text += ("\n[[helicopter.mode]]\nmass_kg = 8026.6\nstiffness_N_per_m = 1240481.8\n"
             "damping_N_s_per_m = 51078.7\nhub_x = 1.0\nhub_y = 0.0\n")
    source = tmp_path / "modal.toml"
    source.write_text(text, encoding="utf-8")
    return source


def test_a_model_with_a_modal_fuselage_is_written_and_reads_back(tmp_path):
    # save_model (and identify --fit --out) of a [[helicopter.mode]] model: KeyError
    # 'gear_damping_y_N_s_per_m' (the y keys were dropped twice)
    source = _modal_file(tmp_path)
    model = g.load_model(source)
    written = g.save_model(model, tmp_path / "written.toml")
    assert repr(g.load_model(written)) == repr(model)


@pytest.mark.parametrize("name,key", [
    ("hammond1974_x", "gear_damping_y_N_s_per_m"),          # no fuselage in y
    ("hammond1974", "hub_height_m"),                       # no roll or pitch
    ("hammond1974_failed", "lag_damper_N_m_s_per_rad"),    # the per-blade list overrides it
])
def test_model_updating_offers_no_key_without_effect_on_the_model(name, key):
    # fitting such a key 'succeeded': the value unchanged, its interval nan (a modal
    # fuselage's gear_stiffness_N_per_m: "fitted = 1.24048e+06 +- nan (from 1.24048e+06)")
    from groundres.identify.model_link import fit_keys

    assert key not in fit_keys(g.example(name))
    assert "lag_spring_N_m_per_rad" in fit_keys(g.example(name))


def test_a_study_of_a_modal_fuselage_may_not_vary_the_physical_fuselage_it_replaced(tmp_path):
    # sweep --grid gear_stiffness=... and an uncertain gear_stiffness_N_per_m of a
    # [[helicopter.mode]] file ran, every point the same model (the modes replace it)
    from groundres.studies.spec import sweep_parameters

    source = _modal_file(tmp_path)
    names = sweep_parameters(g.load_model(source))
    assert "lag_damper" in names
    assert not {"fuselage_mass", "gear_stiffness", "gear_damping", "hub_height",
                "hydraulic_coefficient"} & set(names)


@pytest.mark.parametrize("name,field", [
    ("hammond1974", "hub_height"),               # no roll or pitch
    ("hammond1974_x", "gear_damping_y"),          # no fuselage in y
    ("hammond1974_x", "hydraulic_coefficient_y"),
])
def test_a_study_offers_no_field_that_acts_on_nothing(name, field):
    # model updating and studies ask the same question (Helicopter.idle_fields): a sweep
    # of hub_height on hammond1974, which has no roll or pitch, varied nothing. Property:
    # the field is offered to neither, and a sweep grid naming it is refused
    from groundres.identify.model_link import fit_keys
    from groundres.io.keys import HELICOPTER_KEYS
    from groundres.studies.spec import sweep_parameters

    model = g.example(name)
    assert field not in sweep_parameters(model)
    assert field not in {HELICOPTER_KEYS[k.split("[")[0]][0] for k in fit_keys(model)}
    with pytest.raises(g.ModelError, match=field):
        g.sweep(model, "linear", speeds=[20.0], grid={field: [0.0, 1.0]})
