"""Modes identified from records of the linear model against the model's eigenvalues.

Oracle: the eigenvalues of the linear multiblade state matrix of Hammond's helicopter
(linear gear), which are exactly the poles of the records made from it (conftest.py).
Tolerance policy (issue 18): 15 s at 100 Hz with 20 dB noise in each channel, the
regressive lag mode's damping ratio within 5 % (relative) and its frequency within 0.5 %;
the 95 % intervals cover the truth in about 95 % of the records (here a cheap version, 8
seeds, at least 6 covered; 200 seeds in benchmarks/identify_coverage.py); the rotating-
frame record (blade lag angles only) gives the regressive lag mode of the fixed-frame
(hub) record within their intervals; the moving-block estimate agrees with the
least-squares one.
"""

from __future__ import annotations

import numpy as np
import pytest

from groundres.errors import ModelError
from groundres.identify.analysis import identify_modes
from groundres.identify.results import Z95

from .conftest import SPEED, linear_record, nearest, true_poles

RL = -0.32953 + 18.53924j         # the regressive lag mode at 250 rpm (checked below)


def _mode(ident, pole):
    return min(ident.modes, key=lambda m: abs(m.pole - pole))


def test_the_oracle_pole_is_the_regressive_lag_mode(hammond_poles):
    from groundres.identify.model_link import predicted_modes

    pm = predicted_modes(_hammond(), [SPEED])
    rl = pm.poles[0, pm.names.index("regressive lag")]
    assert abs(nearest(hammond_poles, RL) - rl) < 1e-9
    assert abs(rl - RL) < 1e-4


def _hammond():
    from .conftest import linear_example
    return linear_example()


@pytest.mark.parametrize("channels", [None, ("x", "y"), ("lag1", "lag2", "lag3", "lag4")])
def test_regressive_lag_mode_within_tolerance(hammond, hammond_poles, channels):
    rec = linear_record(hammond, SPEED, seed=3, channels=channels)
    ident = identify_modes(rec, n_boot=None)
    truth = nearest(hammond_poles, RL)
    m = _mode(ident, truth)
    zeta = -truth.real / abs(truth)
    assert abs(m.damping_ratio.value - zeta) / zeta < 0.05
    assert abs(m.frequency.value - truth.imag) / truth.imag < 0.005
    assert abs(m.decay_rate.value + truth.real) / -truth.real < 0.05
    if channels is None or channels[0] == "lag1":
        assert ident.frame in ("multiblade", "fixed+multiblade")
        assert m.whirl > 0.9                          # with the rotor, in the fixed frame
        assert abs(m.rotating_frequency - (SPEED - truth.imag)) < 0.01


def test_every_excited_mode_of_the_full_record(hammond, hammond_poles):
    """Fixed and rotating channels together: four of the five distinct poles (collective
    and differential lag share one) found, each within 3 standard errors; the heavily
    damped body and lag modes (zeta 0.25, gone in 2 s) hold no 0.5 % frequency."""
    ident = identify_modes(linear_record(hammond, SPEED, seed=5), n_boot=None)
    distinct = [p for i, p in enumerate(hammond_poles)
                if all(abs(p - q) > 1e-6 for q in hammond_poles[:i])]
    found = 0
    for p in distinct:
        m = _mode(ident, p)
        if abs(m.pole - p) < 0.05 * abs(p):
            found += 1
            zeta = -p.real / abs(p)
            assert abs(m.damping_ratio.value - zeta) < 3 * m.damping_ratio.std_error, p
            assert abs(m.frequency.value - p.imag) < 3 * m.frequency.std_error, p
            assert abs(m.damping_ratio.value - zeta) / zeta < 0.1, p
    assert found >= 4


def test_rotating_frame_record_gives_the_hub_records_mode(hammond):
    hub = identify_modes(linear_record(hammond, SPEED, seed=7, channels=("x", "y")), n_boot=None)
    lags = identify_modes(linear_record(hammond, SPEED, seed=8,
                                  channels=("lag1", "lag2", "lag3", "lag4")), n_boot=None)
    a, b = _mode(hub, RL), _mode(lags, RL)
    for key in ("frequency", "damping_ratio"):
        ea, eb = getattr(a, key), getattr(b, key)
        assert abs(ea.value - eb.value) < Z95 * np.hypot(ea.std_error, eb.std_error) * 1.5


def test_intervals_cover_the_truth_cheap(hammond, hammond_poles):
    truth = nearest(hammond_poles, RL)
    zeta = -truth.real / abs(truth)
    covered = []
    for seed in range(8):
        m = _mode(identify_modes(linear_record(hammond, SPEED, seed=100 + seed, duration=10.0),
                           n_boot=None), truth)
        covered.append(m.damping_ratio.covers(zeta) and m.frequency.covers(truth.imag))
    assert sum(covered) >= 6          # P(<= 5 of 8 | 95 %) = 0.6 %


def test_moving_block_agrees_with_least_squares(hammond, hammond_poles):
    truth = nearest(hammond_poles, RL)
    ident = identify_modes(linear_record(hammond, SPEED, seed=11, channels=("x", "y")),
                     n_boot=60, seed=1)
    m = _mode(ident, truth)
    mb = m.moving_block
    assert mb is not None and mb.success, mb
    zeta = -truth.real / abs(truth)
    assert abs(mb.damping_ratio.value - zeta) / zeta < 0.08
    assert abs(mb.frequency.value - truth.imag) / truth.imag < 0.005
    assert m.cross_check["consistent"] is True


def test_a_record_without_a_decay_finds_no_mode():
    from groundres.identify.records import Record

    rng = np.random.default_rng(0)
    t = np.arange(0.0, 10.0, 0.01)
    rec = Record(time=t, channels={"x": rng.standard_normal(t.size)}, source="noise.csv")
    ident = identify_modes(rec, n_boot=None)
    assert all(m.damping_ratio.std_error > 0.1 * abs(m.damping_ratio.value) or
               abs(m.damping_ratio.value) > 0.2 for m in ident.modes) or not ident.modes


@pytest.mark.parametrize("seed", [2, 6])
def test_blade_record_keeps_the_two_body_modes_apart(hammond, hammond_poles, seed):
    """Oracle: the state matrix's eigenvalues. Blade lag angles only, 10 s: the two heavily
    damped body modes (-4.44+17.35j, -3.09+11.78j) are two reported poles, not one merged
    pole between them (in these seeds the diagram and the BIC steps gave one near
    -3.2+16.7j, and the regressive lag mode's damping interval missed the truth)."""
    rec = linear_record(hammond, SPEED, seed=seed, duration=10.0,
                        channels=("lag1", "lag2", "lag3", "lag4"))
    ident = identify_modes(rec, n_boot=None)
    poles = np.array([m.pole for m in ident.modes])
    body = sorted(hammond_poles, key=lambda p: -p.real)[-2:]       # the two most damped
    assert {round(p.imag, 2) for p in body} == {17.35, 11.78}
    # each body eigenvalue is the nearest eigenvalue of some reported pole
    claimed = {complex(nearest(hammond_poles, q)) for q in poles}
    assert all(complex(p) in claimed for p in body), poles
    truth = nearest(hammond_poles, RL)
    m = _mode(ident, truth)
    zeta = -truth.real / abs(truth)
    assert abs(m.damping_ratio.value - zeta) / zeta < 0.05
    assert abs(m.frequency.value - truth.imag) / truth.imag < 0.005
    assert m.damping_ratio.covers(zeta) and m.frequency.covers(truth.imag)


@pytest.mark.parametrize("rpm", [160.0, 200.0, 300.0])
def test_a_growing_record_gives_the_growth(rpm):
    """A weak lag damper (300 N m s/rad): the regressive lag mode grows (0.25-0.75 1/s at
    160-300 rpm), the oracle the eigenvalue of the state matrix. The correlations of a
    growing record fall with lag at the growth rate, so ERA of them had reported a decay
    (+0.38 1/s for -0.53 at 200 rpm, +0.64 for -0.75 at 300), and the moving block, which
    asked for a decay, was not applicable."""
    from .conftest import linear_example, true_poles

    weak = linear_example(lag_damper_N_m_s_per_rad=300.0)
    speed = rpm * np.pi / 30.0
    truth = max(true_poles(weak, speed), key=lambda s: s.real)
    assert truth.real > 0.2                                  # it grows
    ident = identify_modes(linear_record(weak, speed, duration=8.0, seed=4,
                                         start={"x": 0.001, "lag 1c": 0.002}),
                           n_boot=40, seed=1)
    m = _mode(ident, truth)
    error = abs(m.decay_rate.value + truth.real)
    assert error < 0.02 * truth.real and error < 3.0 * m.decay_rate.std_error
    assert m.damping_ratio.value < 0
    assert abs(m.frequency.value - truth.imag) < 0.002 * truth.imag
    mb = m.moving_block
    assert mb is not None and mb.success, mb
    assert abs(mb.decay_rate.value + truth.real) < 0.05 * truth.real
    assert abs(mb.frequency.value - truth.imag) < 0.002 * truth.imag
    assert m.cross_check["consistent"] is not None          # the two were compared


def test_lag_angles_of_some_blades_are_left_out_not_taken_for_a_smaller_rotor(
        hammond, hammond_poles):
    """Three of the four blades' lag angles were turned into the multiblade coordinates of a
    three-bladed rotor: modes at the rotor-speed sidebands of the lag modes that the rotor
    does not have. Given the blade count (the model's, or a ``# n_blades`` header line)
    those columns are left out beside the fixed-frame ones, with a warning, and every mode
    found is one of the state matrix's eigenvalues (the oracle); alone they are refused."""
    from groundres.identify.records import Record

    rec = linear_record(hammond, SPEED, seed=5, channels=("x", "y", "lag1", "lag2", "lag3"))
    ident = identify_modes(rec, n_boot=None, n_blades=4)
    assert ident.frame == "fixed" and any("lag4_deg is missing" in w for w in ident.warnings)
    assert ident.modes
    for m in ident.modes:
        assert np.min(np.abs(hammond_poles - m.pole) / np.abs(hammond_poles)) < 0.05
    meta = Record(time=rec.time, channels=rec.channels, source="r.csv", azimuth=rec.azimuth,
                  rpm=rec.rpm, metadata={"n_blades": "4"})
    assert identify_modes(meta, n_boot=None).frame == "fixed"
    lags = linear_record(hammond, SPEED, seed=5, channels=("lag1", "lag2", "lag3"))
    with pytest.raises(ModelError, match="lag4_deg is missing"):
        identify_modes(lags, n_boot=None, n_blades=4)
    gap = identify_modes(rec.without({"lag2"}), n_boot=None)       # lag1, lag3: a gap
    assert gap.frame == "fixed" and any("lag2_deg is missing" in w for w in gap.warnings)


def test_a_noise_free_xy_record_gives_the_model_s_modes_and_no_others(hammond):
    """A noise-free record (snr None) of x and y at 200 rpm: the information criteria
    weighed the channels by their residual, round-off, and every pole the fit could hold
    was 'needed': the split test added two modes at 50.7 and 78.2 rad/s of 1e-11 m that the
    model does not have, with damping standard errors of 1e-20 (a review). Oracle: the
    model's eigenvalues, exactly the record's poles (conftest.py): every mode found is one
    of them to 1e-6, and there are no more modes than distinct poles that move x, y."""
    speed = 200.0 * np.pi / 30.0
    truth = [p for p in true_poles(hammond, speed) if p.imag > 6.0]   # the x, y-coupled
    ident = identify_modes(linear_record(hammond, speed, snr_db=None, duration=30.0,
                                         channels=("x", "y")), n_boot=None)
    poles = [m.pole for m in ident.modes]
    assert len(poles) == len(truth) == 4
    for p in poles:
        assert min(abs(p - q) for q in truth) < 1e-6 * abs(p)
