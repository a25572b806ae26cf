"""Model updating recovers a lag damper hidden in synthetic records.

Oracle: the lag damper the records were made with (3000 N m s/rad, the model file says
4067.5): records of the linear model at two rotor speeds, 20 dB noise; the fitted value
within 5 % of the hidden one (issue 18) and within 3 of its standard errors. A second fit
of two keys (lag damper and gear damping in x) gives the correlation matrix of the pair,
symmetric with a unit diagonal. The written model file is read back by
:func:`groundres.io.load_model` with the fitted value. A nondimensional model (the
paper's groups: no [helicopter] keys) is refused for what it is.
"""

from __future__ import annotations

import numpy as np
import pytest

from groundres.identify.updating import fit_model
from groundres.identify.analysis import identify_modes
from groundres.identify.model_link import key_value

from .conftest import linear_example, linear_record

HIDDEN = 3000.0
KEY = "lag_damper_N_m_s_per_rad"


@pytest.fixture(scope="module")
def idents():
    hidden = linear_example(**{KEY: HIDDEN})
    out = []
    for rpm, seed in ((200.0, 1), (260.0, 2)):
        rec = linear_record(hidden, rpm * np.pi / 30.0, seed=seed)
        out.append(identify_modes(rec, n_boot=None))
    return out


def test_the_hidden_lag_damper_is_recovered(idents):
    fit = fit_model(idents, linear_example(), [KEY])
    assert fit.success, fit.message
    value, se = fit.values[0], fit.std_errors[0]
    assert abs(value - HIDDEN) / HIDDEN < 0.05
    assert abs(value - HIDDEN) < 3 * se
    assert fit.initial[0] == pytest.approx(4067.5)
    out = fit.to_dict()
    assert set(out["fitted"][KEY]) >= {"value", "std_error"}


def test_two_keys_give_their_correlation(idents):
    keys = [KEY, "gear_damping_N_s_per_m"]
    fit = fit_model(idents, linear_example(), keys)
    c = fit.correlation
    assert c.shape == (2, 2)
    assert np.allclose(np.diag(c), 1.0) and abs(c[0, 1] - c[1, 0]) < 1e-12
    assert abs(c[0, 1]) < 1.0
    assert abs(fit.values[0] - HIDDEN) / HIDDEN < 0.05
    assert abs(fit.values[1] - 51078.7) / 51078.7 < 0.1      # the gear damping was right


def test_the_fitted_model_file_reads_back(idents, tmp_path):
    from groundres import load_model, save_model

    fit = fit_model(idents, linear_example(), [KEY])
    path = save_model(fit.model, tmp_path / "fitted.toml")
    assert key_value(load_model(path), KEY) == pytest.approx(fit.values[0], rel=1e-12)


def test_a_key_the_records_cannot_fix_is_reported(idents):
    """Oracle (a property of the physics): a lag spring of 1 N m/rad is ~2e-5 of the lag
    stiffness the centrifugal field gives the blade at these speeds (e S W^2, 4e4-7e4
    N m/rad at 200-260 rpm), so the records' modes cannot fix it: it comes back with a standard error
    as large as its value, and the fit says so instead of reporting a number."""
    from groundres.identify.model_link import model_with

    model = model_with(linear_example(), {"lag_spring_N_m_per_rad": 1.0})
    fit = fit_model(idents, model, ["lag_spring_N_m_per_rad"])
    assert not fit.std_errors[0] < fit.values[0]
    assert "not determined" in fit.message
    # a key the records do fix carries no such message
    assert "not determined" not in fit_model(idents, linear_example(), [KEY]).message


def test_a_nondimensional_model_is_refused_for_what_it_is(idents):
    """fit_model on tongue1984 said "key 'nb' is not a numeric [helicopter] key of this
    model", as if another key would do; and its docstring named Example, removed in 0.2.
    Oracle: tongue1984's description is the paper's groups (PaperForm), which has no
    [helicopter] key at all; CHANGELOG 0.2 (Example -> GroundModel)."""
    from groundres import example
    from groundres.errors import ModelError
    from groundres.model.paper_form import PaperForm

    assert isinstance(example("tongue1984").parameters, PaperForm)
    with pytest.raises(ModelError) as err:
        fit_model(idents, "tongue1984", ["nb"])
    assert str(err.value) == ("'tongue1984' is a nondimensional model (the paper's groups), "
                              "which cannot be fitted to a record: only a helicopter in SI "
                              "units (kind = 'helicopter') has keys to fit")
    assert "Example" not in fit_model.__doc__ and "GroundModel or str" in fit_model.__doc__
