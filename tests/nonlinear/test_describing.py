"""Describing functions and their inversion: each law's own (closed forms) against the
base class's numeric fallback.

Oracles:
- Closed forms derived by hand (module docstring of ``groundres.model.dampers``):
  Eq. (24) of Tongue (1984) for ``v|v|`` (``8/(3 pi)``), ``4 f / (pi V)`` for
  Coulomb friction, the Gamma-function power law, the saturation-type form of
  the relief valve; against the numeric quadrature over the period, for random
  parameters (hypothesis). Tolerance 1e-12 relative (quadrature reaches ~1e-15).
- A law the package does not know, ``F = v - 0.6 v^3 + 0.1 v^5``, whose
  ``c_eq = 1 - 0.45 V^2 + 0.0625 V^4`` follows from the Wallis integrals; its
  two inverse roots from the quadratic formula in V^2 (1e-10).
- ``scipy.integrate.quad`` of the defining integral (an independent adaptive
  rule) for the relief valve with the kink (1e-9).
- Inversion round trips for every law (hypothesis, 1e-10); derivatives against
  central differences of the closed forms (1e-6).
"""

from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from groundres import ModelError
from groundres.model.dampers import Coulomb, Linear, PowerLaw, Quadratic, ReliefValve
from groundres.model.damper_law import DamperLaw
from groundres.model.damper_law import numeric_equivalent_damping as _numeric


def equivalent_damping(law, v):
    return law.equivalent_damping(v)


def equivalent_damping_derivative(law, v):
    return law.equivalent_damping_derivative(v)


def velocity_amplitudes(law, c_eq):
    return law.velocity_amplitudes(c_eq)


def numeric_equivalent_damping(law, v):
    """The base class's quadrature (what a law without a closed form gets)."""
    if isinstance(law, DamperLaw):
        return _numeric(law.force, v, law.kinks)
    return _numeric(law, v)

pos = st.floats(0.05, 20.0)
vel = st.floats(1e-3, 1e3)


@dataclass(frozen=True)
class Quintic(DamperLaw):
    """``F = v - 0.6 v^3 + 0.1 v^5``: c_eq not monotone (minimum 0.19 at V^2 = 3.6)."""

    def force(self, v):
        v = np.asarray(v, dtype=float)
        return v - 0.6 * v ** 3 + 0.1 * v ** 5


def laws():
    return st.one_of(
        st.builds(Linear, pos), st.builds(Quadratic, pos), st.builds(Coulomb, pos),
        st.builds(PowerLaw, pos, st.floats(0.2, 4.0)),
        st.builds(ReliefValve, pos, pos, st.floats(0.0, 20.0)))


@settings(max_examples=150, deadline=None)
@given(law=laws(), v=vel)
def test_numeric_matches_closed_form(law, v):
    exact = equivalent_damping(law, v)
    numeric = numeric_equivalent_damping(law, v)
    assert numeric == pytest.approx(exact, rel=1e-12)


def test_eq24_constant_and_special_cases():
    v = np.array([0.1, 1.0, 7.0])
    assert np.allclose(numeric_equivalent_damping(lambda x: x * np.abs(x), v),
                       8 * v / (3 * np.pi), rtol=1e-13, atol=0)          # Eq. (24)
    assert np.allclose(equivalent_damping(PowerLaw(1.3, 2.0), v),
                       equivalent_damping(Quadratic(1.3), v), rtol=1e-14, atol=0)
    assert np.allclose(equivalent_damping(PowerLaw(0.7, 1.0), v), 0.7, rtol=1e-14, atol=0)
    assert np.allclose(equivalent_damping(PowerLaw(2.0, 0.0 + 1e-9), v),
                       equivalent_damping(Coulomb(2.0), v), rtol=1e-8, atol=0)
    relief = ReliefValve(c1=2.0, v_relief=1.5, c2=0.3)
    assert equivalent_damping(relief, 1.0) == 2.0                          # valve closed
    big = 1e6                              # wide open: c2 + (c1 - c2)(4/pi) v_r/V + O(V^-3)
    assert equivalent_damping(relief, big) - 0.3 == pytest.approx(
        1.7 * 4 / np.pi * 1.5 / big, rel=1e-9)


def test_relief_valve_against_adaptive_quadrature():
    law = ReliefValve(c1=1.7, v_relief=0.4, c2=0.2)
    for v in (0.5, 1.3, 9.0):
        integral, _ = quad(lambda t: float(law.force(v * np.sin(t))) * np.sin(t),
                           0, 2 * np.pi, points=[np.arcsin(0.4 / v), np.pi - np.arcsin(0.4 / v)],
                           epsabs=0, epsrel=1e-13, limit=200)
        assert equivalent_damping(law, v) == pytest.approx(integral / (np.pi * v), rel=1e-9)


def test_unknown_law_numeric_and_both_inverse_roots():
    law = Quintic()
    v = np.array([0.3, 1.0, 2.0, 3.0])
    assert np.allclose(equivalent_damping(law, v), 1 - 0.45 * v ** 2 + 0.0625 * v ** 4,
                       rtol=1e-13, atol=0)
    y = (0.45 + np.array([-1, 1]) * np.sqrt(0.45 ** 2 - 4 * 0.0625 * 0.5)) / (2 * 0.0625)
    assert np.allclose(velocity_amplitudes(law, 0.5), np.sqrt(y), rtol=1e-10, atol=0)
    assert velocity_amplitudes(law, 0.1).size == 0          # below the minimum 0.19
    d = equivalent_damping_derivative(law, 1.5)
    assert d == pytest.approx(-0.9 * 1.5 + 0.25 * 1.5 ** 3, rel=1e-7)


@settings(max_examples=150, deadline=None)
@given(law=laws(), v=st.floats(1e-2, 1e2))
def test_inversion_round_trip(law, v):
    target = float(equivalent_damping(law, v))
    constant = (isinstance(law, Linear) or (isinstance(law, PowerLaw) and law.p == 1.0)
                or (isinstance(law, ReliefValve) and (v <= law.v_relief or law.c1 == law.c2)))
    if constant:
        with pytest.raises(ModelError, match="every velocity amplitude"):
            velocity_amplitudes(law, target)
        return
    found = velocity_amplitudes(law, target)
    assert found.size == 1                                    # monotone laws: one root
    assert found[0] == pytest.approx(v, rel=1e-10)


def test_linear_law_has_no_isolated_amplitude():
    assert velocity_amplitudes(Linear(0.5), 0.4).size == 0
    with pytest.raises(ModelError, match="amplitude undetermined"):
        velocity_amplitudes(Linear(0.5), 0.5)
    assert velocity_amplitudes(Quadratic(1.0), -0.1).size == 0   # needs c_eq > 0


@settings(max_examples=60, deadline=None)
@given(law=laws(), v=st.floats(1e-2, 1e2))
def test_derivative_matches_central_difference(law, v):
    if isinstance(law, ReliefValve) and abs(v / law.v_relief - 1) < 1e-3:
        return                                                # the kink
    h = 1e-6 * v
    fd = (equivalent_damping(law, v + h) - equivalent_damping(law, v - h)) / (2 * h)
    got = equivalent_damping_derivative(law, v)
    scale = abs(equivalent_damping(law, v)) / v
    assert got == pytest.approx(fd, rel=1e-6, abs=1e-7 * scale)


def test_non_odd_law_is_refused():
    with pytest.raises(ModelError, match="damper law must be odd"):
        numeric_equivalent_damping(lambda v: np.maximum(v, 0.0) ** 2, 1.0)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_velocity_is_named(bad):
    with pytest.raises(ModelError, match="velocity amplitude V must be finite and in"):
        equivalent_damping(Quadratic(), bad)
