"""Model construction, validation and the dimensional <-> nondimensional conversion.

Oracles: the definitions in Tongue (1984)'s nomenclature (epsilon, nu0, p0, n0~,
nb~) evaluated by hand for Hammond's (1974) helicopter; round trips; the
multiblade determinant against an independent eigenvalue computation.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from groundres import Helicopter, ModelError, PaperForm
from groundres.model.multiblade import characteristic_poly, determinant, state_matrix
from groundres import example
from groundres.model.units import blade_lag_angles


@pytest.mark.parametrize("field,value,fragment", [
    ("epsilon", 1.2, "epsilon must be in (0, 1), got 1.2"),
    ("epsilon", 0.0, "epsilon must be in (0, 1), got 0"),
    ("nb", -0.1, "nb must be in [0, inf), got -0.1"),
    ("n0", float("nan"), "n0 must be a finite number"),
    ("nu0", "abc", "nu0 must be a real number"),
])
def test_bad_parameters_are_named(field, value, fragment):
    params = dict(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04)
    params[field] = value
    with pytest.raises(ModelError) as info:
        PaperForm(**params)
    assert fragment in str(info.value)


def test_n_blades_and_per_blade_damping_checked():
    with pytest.raises(ModelError, match=r"n_blades must be an integer in \[2, 100\], got 1"):
        PaperForm(epsilon=0.2, nu0=0.3, n0=0.0, nb=0.0, n_blades=1)
    with pytest.raises(ModelError, match="one entry per blade"):
        PaperForm(epsilon=0.2, nu0=0.3, n0=0.0, nb=0.0, blade_damping=(0.1, 0.1))
    m = PaperForm(epsilon=0.2, nu0=0.3, n0=0.0, nb=0.1, blade_damping=(0.1, 0.1, 0.0, 0.1))
    assert not m.is_isotropic
    with pytest.raises(ModelError, match="identical blades"):
        state_matrix(m, 1.0)


@pytest.mark.parametrize("changes, fragment", [
    ({"gear_damping_y": 25539.3}, "gear_damping_y = 25539.3 needs fuselage_mass_y"),
    ({"fuselage_mass_y": 3283.6}, "fuselage_mass_y needs gear_stiffness_y"),
    ({"hub_height": 1.8}, "hub_height = 1.8 needs roll or pitch"),
])
def test_a_y_or_height_value_without_its_direction_is_refused(changes, fragment):
    """A value that no coordinate of the model can carry is refused from Python, as from a
    model file (it used to be dropped, or the y stiffness taken from x)."""
    import dataclasses

    heli = example("hammond1974_x").parameters
    with pytest.raises(ModelError, match=fragment):
        dataclasses.replace(heli, **changes)


def test_hammond_groups_by_hand():
    """Hammond (1974) data; groups computed from the nomenclature definitions."""
    heli = example("hammond1974_x").parameters
    M = 8026.6 + 4 * 94.9
    assert heli.total_mass == pytest.approx(M)
    assert heli.p0 == pytest.approx(math.sqrt(1_240_481.8 / M))
    rc = heli.to_paper()
    assert rc.epsilon == pytest.approx(4 * 289.1 ** 2 / (2 * 1084.7 * M))
    assert rc.nu0 ** 2 == pytest.approx(0.3048 * 289.1 / 1084.7)
    assert rc.n0 == pytest.approx(51_078.7 / (2 * M * heli.p0))
    assert rc.nb == pytest.approx(4067.5 / (2 * 1084.7 * heli.p0))


@settings(max_examples=50, deadline=None)
@given(eps=st.floats(0.01, 0.9), nu0=st.floats(0.05, 0.9), n0=st.floats(0, 0.3),
       nb=st.floats(0, 0.3), pb0=st.floats(0, 1.0), kappa=st.floats(0.01, 10))
def test_round_trip_dimensional(eps, nu0, n0, nb, pb0, kappa):
    """PaperForm -> Helicopter -> PaperForm is the identity (property)."""
    rc = PaperForm(epsilon=eps, nu0=nu0, n0=n0, nb=nb, pb0=pb0, kappa=kappa)
    heli = Helicopter.from_paper(rc, total_mass=8000.0, p0=12.0, lag_inertia=1000.0,
                                      blade_mass=90.0)
    back = heli.to_paper()
    for key in ("epsilon", "nu0", "n0", "nb", "pb0", "kappa"):
        assert getattr(back, key) == pytest.approx(getattr(rc, key), rel=1e-12, abs=1e-14)


@settings(max_examples=40, deadline=None)
@given(eps=st.floats(0.01, 0.9), nu0=st.floats(0.05, 0.9), n0=st.floats(0, 0.3),
       nb=st.floats(0, 0.3), w=st.floats(0.1, 8.0))
def test_characteristic_poly_roots_are_eigenvalues(eps, nu0, n0, nb, w):
    """det(s^2 M + s C + K) roots == eigenvalues of the first-order matrix (independent)."""
    rc = PaperForm(epsilon=eps, nu0=nu0, n0=n0, nb=nb)
    ev = np.linalg.eigvals(state_matrix(rc, w))
    coeffs = characteristic_poly(rc, w)
    assert coeffs[-1] == pytest.approx(1 - eps)
    scale = 1 + np.abs(ev).max()
    residual = np.abs(determinant(rc, w, -1j * ev)) / np.abs(coeffs).sum() / scale ** 6
    assert residual.max() < 1e-10


def test_blade_angles_invert_multiblade_transform():
    """Eqs. (3)-(4) applied to xi_k from blade_lag_angles give back eta, phi."""
    n = 5
    psi = np.linspace(0, 7, 50)
    eta, phi = np.cos(0.3 * psi), np.sin(1.7 * psi)
    xi = blade_lag_angles(eta, phi, psi, n)
    psik = psi[:, None] + 2 * np.pi * np.arange(n) / n
    assert np.allclose((xi * np.sin(psik)).sum(1), eta)
    assert np.allclose((xi * np.cos(psik)).sum(1), phi)
