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

