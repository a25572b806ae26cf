"""Defects of the time-domain answers found by the s37 review (the Python API as a new user
calls it), each test naming its oracle.

- Tolerances looser than any simulation: ``simulate(tongue1984, 1.3, atol=2.5)`` answered a
  quasi-periodic motion of x~ 695 with success (its limit cycle is 0.831, the oracle: the
  same call at the default tolerances), ``spinup(..., atol=True)`` a final cycle of 19.06
  (0.744): refused, naming the parameter and the range.
- ``periodic_orbits(tongue1984, 1.3, tol=1.0)`` answered CONVERGED with x~ 0.8383 and a
  trivial multiplier 0.9963 (an orbit's trivial multiplier is 1: the oracle); ``seeds=[]``
  answered SUCCESS with no orbit.
- ``==`` on a simulation, an orbit, a spin-up raised numpy's "truth value of an array is
  ambiguous": results holding arrays compare by identity (as GroundModel does).
"""

import numpy as np
import pytest

from groundres import ModelError, example, periodic_orbits, simulate, spinup

TONGUE = example("tongue1984")


@pytest.mark.parametrize("kwargs", [dict(atol=2.5), dict(atol=1e10), dict(rtol=0.5),
                                    dict(atol=True), dict(atol="x")])
def test_simulate_refuses_tolerances_no_simulation_has(kwargs):
    (name,) = kwargs
    with pytest.raises(ModelError, match=rf"^{name} must be .*\[.*\]"):
        simulate(TONGUE, 1.3, **kwargs)


@pytest.mark.parametrize("kwargs", [dict(atol=True), dict(atol="x"), dict(atol=[]),
                                    dict(atol=2.5), dict(rtol=0.5), dict(rtol=0.0)])
def test_spinup_checks_its_tolerances_as_simulate_does(kwargs):
    (name,) = kwargs
    with pytest.raises(ModelError, match=rf"^{name} must be"):
        spinup(TONGUE, 0.8, 1.2, 0.05, **kwargs)


def test_the_loosest_tolerance_taken_still_simulates_the_equations():
    """At the bounds themselves the answer stays the limit cycle of the default run (the
    oracle) within 1e-3."""
    ref = simulate(TONGUE, 1.3).amplitudes["x"]
    loose = simulate(TONGUE, 1.3, atol=1e-4, rtol=1e-6).amplitudes["x"]
    assert loose == pytest.approx(ref, rel=1e-3)


def test_periodic_orbits_refuses_a_loose_tolerance_and_no_seed():
    with pytest.raises(ModelError, match=r"^tol must be in \(0, 0.0001\]"):
        periodic_orbits(TONGUE, 1.3, tol=1.0)
    with pytest.raises(ModelError, match="got none"):
        periodic_orbits(TONGUE, 1.3, seeds=[])
    orbit = periodic_orbits(TONGUE, 1.3, tol=1e-4)[0]       # the loosest: still an orbit
    assert orbit.success and abs(orbit.trivial_multiplier - 1.0) < 1e-3
    tight = periodic_orbits(TONGUE, 1.3)[0]
    assert orbit.amplitudes["x"] == pytest.approx(tight.amplitudes["x"], rel=1e-4)


def test_time_domain_results_compare_by_identity():
    a = simulate(TONGUE, 1.3, t_end=20.0)
    b = simulate(TONGUE, 1.3, t_end=20.0)
    assert a == a and not (a == b) and len({a, b}) == 2
    np.testing.assert_array_equal(a.states, b.states)       # the numbers: same run
    orbits = periodic_orbits(TONGUE, 1.5)
    assert orbits == orbits and orbits[0] == orbits[0]
    ramp = spinup(TONGUE, 0.8, 1.0, 0.05)
    assert ramp == ramp and ramp != spinup(TONGUE, 0.8, 1.0, 0.05)
