"""Floquet sidebands in the records of a rotor with dissimilar blades.

With blade 1's lag damper failed the equations have periodic coefficients, and one Floquet
mode ``e^{s t} p(t)`` shows in the fixed frame at ``Im s + k W`` for every k, with one decay
rate. Oracle: the monodromy matrix of the individual-blade equations
(:func:`groundres.linear.floquet.monodromy`; an independent route from the record's time
integration and its identification): the exponent ``log(mu) / T`` of the least damped mode
gives the decay rate, and its frequency modulo W those of the images. A record of identical
blades (constant coefficients in multiblade coordinates) has no such images, and no note:
its fit keeps the constant-coefficient form. The record's ``method`` is its modes'.
"""

import math

import numpy as np

from groundres.identify.analysis import identify_modes
from groundres.identify.model_link import model_with
from groundres.identify.records import simulated_record
from groundres.linear.floquet import monodromy

from .conftest import SPEED, linear_example, linear_record

FAILED = {"hydraulic_coefficient_N_s2_per_m2": 0.0, "hydraulic_coefficient_y_N_s2_per_m2": 0.0}


def test_failed_damper_images_are_one_floquet_mode():
    """The images 5.39, 13.46 and 24.24 rad/s of the regressive lag exponent are one mode of
    the Floquet fit (their decay rate tied), reported at the strongest, the others in
    ``images``; its decay rate is the monodromy's within 1 % and its 95 % interval covers
    it (the constant-coefficient fit gave the images 0.151-0.164 1/s, their intervals
    covering 0.1597 in 13 of 36 images over 12 records)."""
    model = model_with("hammond1974_failed", FAILED)
    w = 180.0 * math.pi / 30.0
    mu = np.linalg.eigvals(monodromy(model, w))
    top = mu[np.argmax(np.abs(mu))]
    decay = -math.log(abs(top)) / (2.0 * math.pi / w)
    phase = (np.angle(top) / (2.0 * math.pi / w)) % w          # Im s modulo W
    rec = simulated_record(model, w, init={"x": 0.05, "y": 0.03, "lag1": 2.0}, duration=15.0,
                           noise_snr_db=20, seed=1)
    res = identify_modes(rec, n_boot=None)
    assert any("Floquet exponents" in x for x in res.warnings)
    # the record's method is the one its modes were fitted by (Identification had none)
    assert res.method == res.to_dict()["method"] == "era+floquet_least_squares"
    assert {m.method for m in res.modes} == {res.method}
    (m,) = [m for m in res.modes if abs(m.decay_rate.value - decay) < 0.1 * decay]
    assert m.method == "era+floquet_least_squares" and len(m.images) >= 2
    for f in (m.frequency.value,) + m.images:    # each at +-Im s + k W
        offset = min(abs(((sign * f - phase + 0.5 * w) % w) - 0.5 * w) for sign in (1, -1))
        assert offset < 0.003 * w
    assert abs(m.decay_rate.value - decay) < 0.01 * decay
    lo, hi = m.decay_rate.ci95
    assert lo < decay < hi


def test_identical_blades_have_no_images():
    rec = linear_record(linear_example(), SPEED, seed=4)
    res = identify_modes(rec, n_boot=None)
    assert len(res.modes) >= 4
    assert not [x for x in res.warnings if "Floquet" in x]
    assert all(m.method == "era+least_squares" and not m.images for m in res.modes)
    assert res.method == res.to_dict()["method"] == "era+least_squares"


def test_the_speed_of_a_record_without_rpm_is_its_azimuths():
    """A record with blade 1's azimuth but no rpm column: the rotor speed is the azimuth's
    mean slope (oracle: the simulation's 180 rpm), and the failed-damper record is fitted in
    Floquet form as with the rpm column."""
    from dataclasses import replace

    model = model_with("hammond1974_failed", FAILED)
    w = 180.0 * math.pi / 30.0
    rec = simulated_record(model, w, init={"x": 0.05, "y": 0.03, "lag1": 2.0}, duration=15.0,
                           noise_snr_db=20, seed=1)
    res = identify_modes(replace(rec, rpm=None), n_boot=None)
    assert res.speed_source == "azimuth" and abs(res.speed - w) < 1e-6 * w
    assert any(m.method == "era+floquet_least_squares" for m in res.modes)
