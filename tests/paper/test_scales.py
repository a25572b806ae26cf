"""Dimensional scales of the paper's helicopter (groundres.paperscales).

Oracles: (1) the paper's ranges at nb~ = 0.20 (1.3 cm, 2 deg) define gamma and
kappa, and the shipped ``TONGUE1984.kappa`` must be what the inference gives
(to its 2 significant digits); (2) an independent published helicopter,
Hammond (1974), has S/M and (with the shipped hydraulic coefficient) gamma and
kappa within 20 % of the inferred ones; (3) the paper's nb~ = 0.02 fuselage range
(0.3 m) is met within 15 % (the speed range of Fig. 9 is not printed).
"""

import pytest

from groundres.model import hammond1974_helicopter
from groundres.paper import infer_scales, peak_response
from groundres.paper import TONGUE1984


@pytest.fixture(scope="module")
def scales():
    return infer_scales(TONGUE1984)


def test_shipped_kappa_is_the_inferred_one(scales):
    assert scales.kappa == pytest.approx(TONGUE1984.kappa, rel=0.01)
    x20, lag20 = peak_response(TONGUE1984, 0.20)
    assert x20 / scales.gamma == pytest.approx(0.013, rel=1e-12)


def test_scales_match_a_real_helicopter(scales):
    heli = hammond1974_helicopter(y=False)
    assert scales.s_over_m == pytest.approx(heli.first_moment / heli.total_mass, rel=0.2)
    assert scales.gamma == pytest.approx(heli.gamma, rel=0.2)
    assert scales.kappa == pytest.approx(heli.kappa, rel=0.2)


def test_fuselage_range_at_light_damping(scales):
    assert scales.check_x_m == pytest.approx(0.3, rel=0.15)
    # the blade-lag range is the documented disagreement (factor ~2)
    assert 1.5 < scales.check_lag_deg / 360.0 < 3.0
