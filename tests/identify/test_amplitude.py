"""Amplitude-dependent damping of a nonlinear record against the describing function.

Oracle: the describing function of the quadratic gear damper (Tongue 1984, Eq. 24:
``c_eq = 8 c_h V / (3 pi)``), put into the linear model at each amplitude, against the
moving-block damping along a time simulation of the nonlinear equations (an independent
method: the simulation knows nothing of describing functions). Hammond's helicopter with
a weak linear gear damper (5000 N s/m) and the quadratic one (c_h = 1e5 N s^2/m^2) at 150
rpm, released from x = 0.1 m: the body-x mode decays fast at large amplitude, slowly at
small, and settles on a limit cycle. Tolerance: the damping ratios agree within 0.02 at
every amplitude above 5 mm, both grow with the amplitude (rank correlation > 0.8 where
the predicted damping ratio exceeds 0.003), and
the amplitude where the describing function's damping vanishes (its limit cycle) is
within 15 % of where the record's decay stops.
"""

from __future__ import annotations

import numpy as np
import pytest

from groundres.identify.amplitude import amplitude_damping
from groundres.identify.model_link import model_with
from groundres.identify.records import simulated_record


@pytest.fixture(scope="module")
def result():
    model = model_with("hammond1974", {"gear_damping_N_s_per_m": 5000.0})
    rec = simulated_record(model, 150.0 * np.pi / 30.0, init="x=0.1", duration=20.0,
                           sample_rate=100.0, noise_snr_db=30.0, seed=2)
    return amplitude_damping(rec, model, coordinate="x")


def _ranks(a):
    return np.argsort(np.argsort(a))


def test_moving_block_sees_the_describing_functions_damping(result):
    big = result.amplitude > 5e-3
    assert big.sum() >= 3
    diff = np.abs(result.damping_ratio[big] - result.predicted_damping_ratio[big])
    assert np.all(diff < 0.02), diff
    decaying = result.predicted_damping_ratio > 0.003      # clear of the limit cycle's noise
    rho = np.corrcoef(_ranks(result.amplitude[decaying]),
                      _ranks(result.damping_ratio[decaying]))[0, 1]
    assert rho > 0.8


def test_the_decay_stops_near_the_describing_function_limit_cycle(result):
    zero = np.interp(0.0, result.predicted_damping_ratio[::-1], result.amplitude[::-1])
    final = float(np.median(result.amplitude[-5:]))
    assert abs(final - zero) / zero < 0.15, (final, zero)


def test_a_mode_that_dies_out_is_not_given_its_neighbours_damping():
    """hammond1974 at 200 rpm (linear gear damper plus the quadratic one on x): the body x
    mode (zeta 0.26 at rest, 0.35 identified) dies out within a second or two, and the
    windows after it read the band's leak at 10.1 rad/s, tabulated as its damping: 0.06 to
    0.11 (a review). Oracle: the quadratic part only adds damping, so the x mode's
    damping ratio is at least its value at rest (the model linearised there, 0.262) at
    every amplitude; every window kept measures a frequency near the mode's. (None is
    kept here: the mode holds no window of its own; the lightly damped x mode of the
    fixture keeps its windows, test_moving_block_sees_the_describing_functions_damping.)"""
    from groundres.linear.modes import modal_response

    model = model_with("hammond1974")
    speed = 200.0 * np.pi / 30.0
    rec = simulated_record(model, speed, init="x=0.05,y=0.05", duration=30.0,
                           sample_rate=200.0, noise_snr_db=None, seed=0)
    res = amplitude_damping(rec, model, coordinate="x")
    rest = modal_response(model, [speed])
    zeta = rest.damping_ratio[0][np.argmin(np.abs(rest.frequency[0] - res.pole.imag))]
    assert zeta > 0.25
    assert np.all(res.damping_ratio >= zeta - 0.02), res.damping_ratio
    assert np.all(np.abs(res.frequency - res.pole.imag) < 0.1 * res.pole.imag)
