"""Dimensional scales of the paper's helicopter (groundres.paper.scales).

Oracles: (1) the paper's ranges at nb~ = 0.20 (1.3 cm, 2 deg) define gamma and
kappa, and the shipped ``TONGUE1984.kappa`` must be what the inference gives
(to its 2 significant digits); (2) an independent published helicopter,
Hammond (1974), has S/M and (with the shipped hydraulic coefficient) gamma and
kappa within 20 % of the inferred ones; (3) the paper's nb~ = 0.02 fuselage range
(0.3 m) is met within 15 % (the speed range of Fig. 9 is not printed).
"""

import numpy as np
import pytest

from scipy.optimize import minimize_scalar

from groundres.nonlinear.polynomial_branches import branch_diagram
from groundres.nonlinear.polynomial import polynomial_cycles

from groundres.io.reader import example
from groundres.paper.scales import infer_scales, peak_response
from groundres.paper.parameters import TONGUE1984


@pytest.fixture(scope="module")
def scales():
    return infer_scales(TONGUE1984)


def test_shipped_kappa_is_the_inferred_one(scales):
    assert scales.kappa == pytest.approx(TONGUE1984.kappa, rel=0.01)


def test_peak_response_is_the_branch_maximum():
    # independent of peak_response's grid: continuation of the branch (branch_diagram),
    # then the maximum along it by bounded Brent on the speed (a grid sample cannot
    # exceed it, and its error is second order in the grid step)
    x20, _ = peak_response(TONGUE1984, 0.20)
    model = TONGUE1984.with_(nb=0.20, kappa=1.0)
    (branch,) = branch_diagram(model, (0.5, 3.0)).branches
    w0 = float(branch.omega[np.argmax(branch.amplitude)])

    def minus_amplitude(w):
        return -max((c.amplitude for c in polynomial_cycles(model, float(w)).cycles), default=0.0)

    best = minimize_scalar(minus_amplitude, bounds=(w0 - 0.05, w0 + 0.05), method="bounded",
                           options={"xatol": 1e-7})
    assert x20 <= -best.fun * (1 + 1e-9)
    assert x20 == pytest.approx(-best.fun, rel=1e-4)


def test_scales_match_a_real_helicopter(scales):
    heli = example("hammond1974_x").parameters
    assert scales.s_over_m == pytest.approx(heli.first_moment / heli.total_mass, rel=0.2)
    assert scales.gamma == pytest.approx(heli.gamma, rel=0.2)
    assert scales.kappa == pytest.approx(heli.kappa, rel=0.2)


def test_fuselage_range_at_light_damping(scales):
    assert scales.check_x_m == pytest.approx(0.3, rel=0.15)
    # the blade-lag range is the documented disagreement (factor ~2)
    assert 1.5 < scales.check_lag_deg / 360.0 < 3.0
