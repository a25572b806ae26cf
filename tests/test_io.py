"""TOML model files: the shipped files, strict validation, round trips.

Oracles: the shipped ``tongue1984.toml`` against ``groundres.paper.parameters.TONGUE1984``
read at test time (fails if the inferred set drifts from the file); the
shipped ``hammond1974.toml`` against the values printed in issue 5 (Hammond
1974, SI) typed here; the nonlinear variants against the base file and the changes
their sources state; each SI example's ``source`` and its entry in ``example``'s docstring
against the model's own nonlinear elements (every quadratic gear damper is stated); error messages
must name the file, the key and the reason (exact fragments); a hypothesis
round trip ``load(dump(model)) == model`` (exact: floats are written with repr).
"""

import math
import os
import stat

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from groundres import ModelError, PaperForm
from groundres import GroundModel, example
from groundres.io.writer import dumps_model, save_model
from groundres.io.reader import EXAMPLES, load_model, shipped_model_path
from groundres.paper.parameters import TONGUE1984


def test_tongue1984_file_matches_the_paper_parameters():
    """If the inferred set (issue 3, part B) changes, data/tongue1984.toml must follow."""
    ex = load_model(shipped_model_path("tongue1984"))
    assert ex.paper == TONGUE1984, (
        "src/groundres/data/tongue1984.toml no longer matches groundres.paper.TONGUE1984: "
        f"file {ex.paper} vs paper {TONGUE1984}")
    assert ex.speed_range == (0.5, 8.0) and ex.units == "scaled"


def test_hammond1974_file_has_the_published_values():
    ex = load_model(shipped_model_path("hammond1974_x"))
    h = ex.parameters
    published = dict(n_blades=4, blade_mass=94.9, first_moment=289.1, lag_inertia=1084.7,
                     hinge_offset=0.3048, fuselage_mass=8026.6, gear_stiffness=1_240_481.8,
                     gear_damping=51_078.7, lag_damper=4067.5, lag_spring=0.0)
    for key, value in published.items():
        assert getattr(h, key) == value, key
    assert h.hydraulic_coefficient == 1.0e5
    # nondimensional groups by hand from the nomenclature (M = m0 + n m_b)
    m_total = 8026.6 + 4 * 94.9
    p0 = math.sqrt(1_240_481.8 / m_total)
    assert ex.paper.epsilon == pytest.approx(4 * 289.1 ** 2 / (2 * 1084.7 * m_total), rel=1e-12)
    assert ex.paper.nb == pytest.approx(4067.5 / (2 * 1084.7 * p0), rel=1e-12)
    assert ex.speed_range == pytest.approx((50 * 2 * math.pi / 60, 400 * 2 * math.pi / 60),
                                           rel=1e-15)
    assert ex.to_omega(ex.speed_range[0]) == pytest.approx(50 * 2 * math.pi / 60 / p0,
                                                            rel=1e-12)
    assert ex.paper == example("hammond1974_x").paper


def _write(tmp_path, text, name="m.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


GOOD_ND = """
[groundres]
kind = "nondimensional"
[model]
epsilon = 0.2
nu0 = 0.3
n0 = 0.02
nb = 0.04
[damper]
law = "quadratic"
g = 1.0
[speeds]
omega = [0.5, 8.0]
"""


@pytest.mark.parametrize("edit,fragment", [
    (("nb = 0.04", "nb = 0.04\nnbb = 1"), "[model] nbb: unknown key; allowed keys:"),
    (("nb = 0.04", ""), "[model] nb: required key is missing"),
    (("epsilon = 0.2", "epsilon = 1.5"), "[model]: epsilon must be in (0, 1), got 1.5"),
    (("nu0 = 0.3", 'nu0 = "x"'), "nu0 must be a real number"),
    (("[0.5, 8.0]", "[8.0, 0.5]"), "[speeds] omega: must satisfy 0 < low < high"),
    (("[0.5, 8.0]", "[0.5]"), "[speeds] omega: must be a list [low, high]"),
    (("[0.5, 8.0]", "[0.5, 2e5]"), "[speeds] omega: must satisfy 0 < low < high <= 100000 "
     "(the highest rotor speed analysed), got [0.5, 200000]"),
    (('"nondimensional"', '"blimp"'), "[groundres] kind: must be one of"),
    (("[speeds]", "[rotor]\nx = 1\n[speeds]"), "[rotor]: unknown table"),
    (('law = "quadratic"', 'law = "sticky"'), "[damper]: damper law must be"),
    (("g = 1.0", "g = 1.0\nh = 2"), "[damper]: damper law 'quadratic' has no parameter 'h'"),
    (("g = 1.0", ""), "[damper]: damper law 'quadratic' needs 'g'"),
    (('[damper]\nlaw = "quadratic"\ng = 1.0\n', ""), "[damper]: table is missing"),
    (("nb = 0.04", "nb = 0.04\nblade_damping = [0.1, 0.1, 0.1]\nn_blades = 4"),
     "blade_damping must have one entry per blade"),
    (("epsilon = 0.2", "epsilon = = 0.2"), "not valid TOML"),
    # tomllib names a repeated key's line by number only: the line is quoted
    (("nb = 0.04", "nb = 0.04\nnb = 0.05"), "Cannot overwrite a value (at line 9, "
     "column 10): 'nb = 0.05'"),
    (("nb = 0.04", "nb = 0.04\nblade_damping = [0.1, \"x\", 0.1, 0.1]"),
     "[model] blade_damping (blade 2): must be a number, got 'x'"),
])
def test_nondimensional_errors_name_file_key_reason(tmp_path, edit, fragment):
    path = _write(tmp_path, GOOD_ND.replace(*edit, 1))
    with pytest.raises(ModelError) as info:
        load_model(path)
    message = str(info.value)
    assert message.startswith(str(path) + ": ")
    assert fragment in message


def test_a_speed_range_beyond_the_analysed_is_the_files_error(tmp_path, capsys):
    """A model file's [speeds] rpm above 100000 rad/s was read, and every command then
    refused it as "--rpm must be at most 954929", an option not typed (and report's
    sections failed one by one, exit 3): the file and its key are named, exit 2."""
    from groundres.cli import main
    from groundres.io.reader import shipped_model_path

    text = open(shipped_model_path("hammond1974")).read()
    assert "rpm = [50.0, 400.0]" in text
    path = _write(tmp_path, text.replace("rpm = [50.0, 400.0]", "rpm = [100, 1e10]"))
    with pytest.raises(ModelError, match=r"\[speeds\] rpm: must satisfy 0 < low < high <= "
                                         r"954929 \(the highest"):
        load_model(path)
    assert main(["linear", "--model", str(path)]) == 2
    err = capsys.readouterr().err
    assert "[speeds] rpm" in err and "--rpm" not in err and err.count("\n") == 1, err
    load_model(_write(tmp_path, text.replace("rpm = [50.0, 400.0]", "rpm = [100, 954929]")))


def test_good_nondimensional_file_and_damper_table(tmp_path):
    text = GOOD_ND.replace('law = "quadratic"\ng = 1.0', 'law = "powerlaw"\nc = 0.5\np = 1.5')
    ex = load_model(_write(tmp_path, text))
    assert ex.paper.damper.to_dict() == {"law": "powerlaw", "c": 0.5, "p": 1.5}
    assert ex.units == "scaled" and ex.speed_range == (0.5, 8.0)


def test_helicopter_errors(tmp_path):
    text = open(shipped_model_path("hammond1974_x")).read()
    cases = [
        (("lag_damper_N_m_s_per_rad = 4067.5", "lag_damper = 4067.5"),
         "[helicopter] lag_damper: unknown key"),
        (("blade_mass_kg = 94.9", "blade_mass_kg = -94.9"),
         "[helicopter] blade_mass_kg: blade_mass must be in (0, inf), got -94.9"),
        (("n_blades = 4", "n_blades = 1"), "n_blades must be an integer in [2, 100], got 1"),
        (("rpm = [50.0, 400.0]", "omega = [1.0, 2.0]"), "[speeds] omega: unknown key"),
        (("hinge_offset_m = 0.3048\n", ""), "[helicopter] hinge_offset_m: required key"),
        (("lag_spring_N_m_per_rad = 0.0", "lag_dampers_N_m_s_per_rad = [1.0, 2.0]"),
         "lag_dampers must have 4 entries"),
        (("lag_spring_N_m_per_rad = 0.0",
          "lag_dampers_N_m_s_per_rad = [1.0, 2.0, true, 4.0]"),
         "[helicopter] lag_dampers_N_m_s_per_rad (blade 3): must be a number, got True"),
    ]
    for k, (edit, fragment) in enumerate(cases):
        path = _write(tmp_path, text.replace(*edit, 1), f"h{k}.toml")
        with pytest.raises(ModelError) as info:
            load_model(path)
        assert str(info.value).startswith(str(path)), edit
        assert fragment in str(info.value), (edit, str(info.value))


def test_missing_file_and_unknown_shipped_name(tmp_path):
    with pytest.raises(ModelError, match="model file not found"):
        load_model(tmp_path / "none.toml")
    with pytest.raises(ModelError, match=r"example must be one of hammond1974, "
                                         r"hammond1974_failed, .*tongue1984, got 'bell47'"):
        shipped_model_path("bell47")
    with pytest.raises(ModelError, match=r"example must be one of"):
        example("bell47")


def test_per_blade_lag_dampers_make_a_dissimilar_rotor(tmp_path):
    text = open(shipped_model_path("hammond1974_x")).read().replace(
        "lag_spring_N_m_per_rad = 0.0",
        "lag_dampers_N_m_s_per_rad = [4067.5, 4067.5, 4067.5, 0.0]")
    ex = load_model(_write(tmp_path, text))
    assert not ex.paper.is_isotropic
    assert ex.paper.blade_dampings[3] == 0.0
    assert ex.paper.blade_dampings[0] == pytest.approx(ex.paper.nb)


@settings(max_examples=30, deadline=None)
@given(eps=st.floats(1e-3, 0.99), nu0=st.floats(0, 2), n0=st.floats(0, 1),
       nb=st.floats(0, 1), pb0=st.floats(0, 2), n=st.integers(2, 8))
def test_round_trip_nondimensional(tmp_path_factory, eps, nu0, n0, nb, pb0, n):
    if n == 2:                  # a two-bladed rotor's inertia matrix needs eps < 1/2
        eps = min(eps, 0.49)
    model = PaperForm(epsilon=eps, nu0=nu0, n0=n0, nb=nb, pb0=pb0, n_blades=n)
    ex = GroundModel.from_paper(model, name="rt", source="test", speed_range=(0.3, 5.0))
    path = tmp_path_factory.mktemp("rt") / "m.toml"
    back = load_model(save_model(ex, path))
    assert back.paper == model and back.speed_range == (0.3, 5.0) and back.name == "rt"


def test_round_trip_helicopter(tmp_path):
    ex = example("hammond1974_x")
    back = load_model(save_model(ex, tmp_path / "h.toml"))
    assert back.parameters == ex.parameters and back.paper == ex.paper
    assert back.speed_range == pytest.approx(ex.speed_range, rel=1e-15)
    assert "gear_stiffness_N_per_m = 1240481.8" in dumps_model(ex)


def test_a_byte_order_mark_reads_as_the_plain_file(tmp_path):
    """An editor's UTF-8 byte-order mark before the TOML (it was "not valid TOML: Invalid
    statement (at line 1, column 1)"): the same model as the shipped file."""
    text = open(shipped_model_path("hammond1974_failed"), encoding="utf-8").read()
    path = tmp_path / "bom.toml"
    path.write_text("\ufeff" + text, encoding="utf-8")
    back, ex = load_model(str(path)), example("hammond1974_failed")
    assert back.parameters == ex.parameters and back.speed_range == ex.speed_range


def test_every_text_reader_names_the_first_byte_that_is_not_utf8(tmp_path, capsys):
    """One reader of text for model files, records and speed profiles: a file with a byte
    that is not UTF-8 (0xff, written at a known place) is refused naming that byte and the
    format, at the command line as one line with exit 2."""
    from groundres.cli import main

    csv_path, toml_path = tmp_path / "r.csv", tmp_path / "m.toml"
    csv_path.write_bytes(b"time_s,x_m\n0,\xff1\n")                 # byte 13
    toml_path.write_bytes(b'name = "\xff"\n')                        # byte 8
    for argv, message in (
            (["identify", "--data", str(csv_path)], f"{csv_path}: not a text file (CSV is "
                                                     "UTF-8; byte 13 is not)"),
            (["lco", "--model", str(toml_path), "--rpm", "200"],
             f"{toml_path}: not a text file (TOML is UTF-8; byte 8 is not)"),
            (["spinup", "--example", "hammond1974", "--profile", str(csv_path)],
             f"--profile {csv_path}: not a text file (CSV is UTF-8; byte 13 is not)")):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].endswith(message), err


#: each variant's changes from hammond1974.toml, as its source states them
VARIANTS = {
    "hammond1974_hydraulic": dict(gear_damping=5107.87, gear_damping_y=2553.93,
                                  hydraulic_coefficient=2e5, hydraulic_coefficient_y=1e5),
    "hammond1974_lagdampers": dict(lag_damper=1500.0, lag_damper_quadratic=2e4,
                                   hydraulic_coefficient=1e5),
    "hammond1974_failed": dict(lag_dampers=(0.0, 4067.5, 4067.5, 4067.5),
                               hydraulic_coefficient=2e5, hydraulic_coefficient_y=1e5),
}


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_shipped_nonlinear_variants_are_hammond_with_their_stated_changes(name):
    base = example("hammond1974").parameters.to_dict()
    variant = example(name)
    expected = base | {k: list(v) if isinstance(v, tuple) else v
                       for k, v in VARIANTS[name].items()}
    assert variant.parameters.to_dict() == expected
    assert variant.speed_range == pytest.approx((100 * math.pi / 30, 350 * math.pi / 30),
                                                rel=1e-15)
    assert len(variant.elements) >= 2


def test_element_tables_and_new_keys_round_trip(tmp_path):
    text = open(shipped_model_path("hammond1974_failed")).read() + """
[[element]]
at = "lag"
blade = 3
law = {law = "relief_valve", c1 = 4000.0, v_relief = 0.05, c2 = 400.0}
"""
    path = _write(tmp_path, text)
    ex = load_model(path)
    extra = ex.parameters.elements
    assert len(extra) == 1 and extra[0].blade == 2 and extra[0].at == "lag"
    back = load_model(save_model(ex, tmp_path / "back.toml"))
    assert back.parameters.to_dict() == ex.parameters.to_dict()


@pytest.mark.parametrize("edit, needle", [
    (('blade = 3', 'blade = 0'), "blade number >= 1"),
    (("blade = 3", "blade = 9"), "blade 9 (index 8) does not exist on a 4-bladed rotor"),
    (('at = "lag"', 'at = "z"'), "only for at = 'lag'"),
    (('c2 = 400.0', 'c3 = 400.0'), "no parameter 'c3'"),
])
def test_element_table_errors_name_file_and_key(tmp_path, edit, needle):
    text = open(shipped_model_path("hammond1974_failed")).read() + """
[[element]]
at = "lag"
blade = 3
law = {law = "relief_valve", c1 = 4000.0, v_relief = 0.05, c2 = 400.0}
"""
    path = _write(tmp_path, text.replace(*edit))
    with pytest.raises(ModelError, match="element") as info:
        load_model(path)
    assert needle in str(info.value) and str(path) in str(info.value)


def test_bad_element_target_names_its_table(tmp_path):
    text = open(shipped_model_path("hammond1974_failed")).read() + """
[[element]]
at = "q"
law = {law = "quadratic", g = 1.0}
"""
    path = _write(tmp_path, text)
    with pytest.raises(ModelError, match=r"\[\[element\]\] 1: at must be") as info:
        load_model(path)
    assert str(path) in str(info.value) and "'q'" in str(info.value)


XY_KEYS = ("fuselage_mass_y_kg = 3283.6", "gear_stiffness_y_N_per_m = 1240481.8",
           "gear_damping_y_N_s_per_m = 25539.3")
ROLL = ("\n[helicopter.roll]\ninertia_kg_m2 = 9000.0\nstiffness_N_m_per_rad = 3e6\n"
        "damping_N_m_s_per_rad = 2e4\n")


@pytest.mark.parametrize("drop, add, fragment", [
    # keys that used to be dropped or defaulted silently (audit of issue 10)
    ((0, 1), "", "[helicopter] gear_damping_y_N_s_per_m: needs fuselage_mass_y_kg"),
    ((0,), "", "[helicopter] gear_stiffness_y_N_per_m: needs fuselage_mass_y_kg"),
    ((1,), "", "[helicopter] gear_stiffness_y_N_per_m: required key is missing"),
    ((), "hub_height_m = 1.8\n", "[helicopter] hub_height_m: acts only through roll or pitch"),
    ((), "hub_height_m = 1.8\n" + ROLL.replace("9000.0", "-9000.0"),
     "[helicopter.roll] inertia_kg_m2: roll inertia must be in (0, inf), got -9000"),
    ((), "hub_height_m = 1.8\n" + ROLL.replace("3e6", "-3e6").replace("roll", "pitch"),
     "[helicopter.pitch] stiffness_N_m_per_rad: pitch stiffness must be in [0, inf)"),
    ((), ROLL.replace("roll", "rol"), "[helicopter] rol: unknown key; allowed keys: "
                                      "[[helicopter.mode]], [helicopter.pitch], "
                                      "[helicopter.roll], blade_mass_kg"),
])
def test_dependent_keys_are_refused_not_dropped(tmp_path, drop, add, fragment):
    text = open(shipped_model_path("hammond1974")).read()
    for k in drop:
        assert XY_KEYS[k] in text
        text = text.replace(XY_KEYS[k], "")
    text = text.replace("[speeds]", add + "\n[speeds]")
    with pytest.raises(ModelError) as info:
        load_model(_write(tmp_path, text))
    assert fragment in str(info.value), str(info.value)


def test_roll_and_hub_height_accepted_and_round_trip(tmp_path):
    text = open(shipped_model_path("hammond1974")).read().replace(
        "[speeds]", "hub_height_m = 1.8\n" + ROLL + "\n[speeds]")
    ex = load_model(_write(tmp_path, text))
    assert ex.parameters.roll == (9000.0, 3e6, 2e4) and ex.parameters.hub_height == 1.8
    back = load_model(save_model(ex, tmp_path / "back.toml"))
    assert back.parameters == ex.parameters


def test_every_accepted_key_is_documented():
    """docs/index.md (model files) must name every key io.py accepts, so the two
    cannot drift; the oracle is the documentation text, read at test time."""
    import pathlib
    from groundres.io import keys as io
    from groundres.io import reader
    doc = (pathlib.Path(__file__).parents[1] / "docs" / "index.md").read_text()
    keys = (list(io.HELICOPTER_KEYS) + list(io.ROTATION_KEYS) + list(io.MODE_KEYS)
            + list(io.MODEL_KEYS) + ["[helicopter.roll]", "[helicopter.pitch]",
                                     "[[helicopter.mode]]", "[[element]]", "[speeds]"])
    missing = [k for k in keys if f"`{k}" not in doc and f"{k} =" not in doc]
    assert not missing, f"keys accepted by io.py but not in docs/index.md: {missing}"
    for key in keys:  # and in the reader's docstring
        assert key in reader.__doc__, key


def _docstring_entries(doc: str) -> dict:
    """``example``'s docstring: each example name -> the text of the entry naming it."""
    entries, names = {}, []
    for line in doc.splitlines():
        if line.startswith("    ``"):
            names = [n.strip("`, ") for n in line.split(",")]
        elif line.startswith("        ") and names:
            for n in names:
                entries[n] = entries.get(n, "") + " " + line.strip()
    return entries


@pytest.mark.parametrize("name", [n for n in EXAMPLES if n != "tongue1984"])
def test_each_example_states_its_gear_dampers(name):
    """hammond1974's source and docstring said "linear gear" (and the docstring that
    hammond1974_x adds a hydraulic damper) while the model carries a quadratic hydraulic
    gear damper in x; hammond1974_lagdampers' source left its damper out. Oracle: the
    model's own elements: every quadratic gear damper's coefficient (as 1e5) is in the
    source, and the docstring's entry for the example says hydraulic."""
    from groundres.model.dampers import Quadratic

    model = example(name)
    gear = [e for e in model.elements if e.at in ("x", "y") and isinstance(e.law, Quadratic)]
    assert gear, name
    for e in gear:
        mantissa, exponent = f"{e.law.g:.0e}".split("e")
        assert f"{mantissa}e{int(exponent)}" in model.source, (name, e)
    assert "hydraulic" in model.source and "N s^2/m^2" in model.source
    entry = _docstring_entries(example.__doc__)[name]
    assert "hydraulic" in entry, (name, entry)
    if name == "hammond1974":
        assert "1e5 N s^2/m^2 added in x" in entry


def test_a_per_blade_lag_damper_list_needs_no_single_value(tmp_path):
    """With lag_dampers_N_m_s_per_rad the blades have the list's values, yet the single
    lag_damper_N_m_s_per_rad was required ("required key is missing") and then not used (a
    new-user review: 99999 beside the list changed nothing). Oracle: the shipped
    hammond1974_failed, the same list beside a single value: the same rotor and bands."""
    from groundres import unstable_bands
    from groundres.io.reader import load_model, shipped_model_path

    text = open(shipped_model_path("hammond1974_failed")).read()
    assert "lag_damper_N_m_s_per_rad = 4067.5\n" in text
    path = tmp_path / "list_only.toml"
    path.write_text(text.replace("lag_damper_N_m_s_per_rad = 4067.5\n", ""))
    alone, shipped = load_model(path), load_model(shipped_model_path("hammond1974_failed"))
    assert alone.rotor.column("lag_damper").tolist() == \
        shipped.rotor.column("lag_damper").tolist() == [0.0, 4067.5, 4067.5, 4067.5]
    a, b = unstable_bands(alone, rpm=(200, 330)), unstable_bands(shipped, rpm=(200, 330))
    assert [(x.low, x.high) for x in a.bands] == [(x.low, x.high) for x in b.bands]


def test_a_speed_message_states_its_speeds_in_any_unit_and_pickles():
    """One mechanism states a message's speeds in the unit shown (errors, lco's notes,
    design's "none suffices"). Oracles: rpm = 60 W / (2 pi), omega~ = W / p0 of the
    model's description; a pickled message (Dask, a store) keeps its speeds."""
    import math
    import pickle

    from groundres import example
    from groundres.io.units import Units
    from groundres.status import SpeedMessage, at_speed

    g = example("hammond1974_hydraulic")
    w = 27.0
    msg = at_speed(g, w, SpeedMessage("peak {p:.6g} {unit} (a {{brace}})", g, p=2 * w))
    assert msg == "at 27 rad/s: peak 54 rad/s (a {brace})"
    assert Units(g, "rpm").restated(msg) == \
        f"at {w * 30 / math.pi:.6g} rpm: peak {2 * w * 30 / math.pi:.6g} rpm (a {{brace}})"
    p0 = g.parameters.p0 if hasattr(g.parameters, "p0") else g.reference_frequency
    assert Units(g, "omega").restated(msg).startswith(f"at {w / p0:.6g} omega~: ")
    back = pickle.loads(pickle.dumps(msg))
    assert back == msg and Units(g, "rpm").restated(back) == Units(g, "rpm").restated(msg)
    plain = at_speed(g, w, "a note with {braces}")
    assert Units(g, "rpm").restated(plain) == f"at {w * 30 / math.pi:.6g} rpm: a note " \
        "with {braces}"


@pytest.mark.parametrize("field, value, match", [
    ("roll", 5, r"roll must be \(inertia, stiffness, damping\), got 5"),
    ("lag_dampers", 5, r"lag_dampers must be a sequence of 4 numbers \(one per blade\), got 5"),
    ("lag_dampers", "1,2,3,4", r"lag_dampers must be a sequence of 4 numbers"),
    ("lag_dampers_quadratic", 5.0, r"lag_dampers_quadratic must be a sequence of 4 numbers"),
    ("modes", 5, r"modes must list at least one fuselage mode"),
    ("elements", 5, r"elements must be a sequence of element objects, got 5"),
])
def test_a_helicopter_field_that_is_no_sequence_is_named(field, value, match):
    """The s37 API review: Helicopter(roll=5) or (lag_dampers=5) raised TypeError from
    tuple(). Oracle: the fields' documented kinds (a triple; one number per blade; a list
    of modes or elements), each refused by name with what was given."""
    import dataclasses

    from groundres import Helicopter

    base = Helicopter.from_paper(PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.05, pb0=0.5,
                                           kappa=5.0),
                                 total_mass=8000.0, p0=12.0, lag_inertia=1000.0,
                                 blade_mass=90.0)
    with pytest.raises(ModelError, match=match):
        dataclasses.replace(base, **{field: value})


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_a_writer_never_replaces_what_is_not_a_regular_file(tmp_path):
    """``save_model(model, '/dev/null')`` renamed its temporary file onto the device node
    (as root, /dev/null became a regular file), and onto a FIFO the same; ``write_record``
    too. Every writer goes through ``io.files.replacing``, which now refuses, naming the
    path and what it is. Property checked on FIFOs in a temporary folder (never on a real
    device): the call is refused and the FIFO is still a FIFO; a regular file is still
    written."""
    from groundres.identify.records import Record, write_record
    from groundres.io.writer import save_model

    model = example("hammond1974")
    rec = Record(time=np.arange(5) * 0.01, channels={"x": np.zeros(5)}, source="test")
    for name, call in (("m.toml", lambda p: save_model(model, p)),
                       ("r.csv", lambda p: write_record(rec, p)),
                       ("r.nc", lambda p: write_record(rec, p))):
        fifo = tmp_path / f"fifo-{name}"
        os.mkfifo(fifo)
        with pytest.raises(ModelError, match="is a FIFO .named pipe.: groundres never "
                                             "replaces anything but a regular file"):
            call(fifo)
        assert stat.S_ISFIFO(os.stat(fifo).st_mode)
        assert os.path.isfile(call(tmp_path / name))
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["fifo-m.toml", "fifo-r.csv", "fifo-r.nc", "m.toml", "r.csv", "r.nc"])
