"""Speed sweeps: a run-up record cut at its rpm dwells, and measured against predicted.

Oracles: the eigenvalues of the linear model at each dwell's speed (the records are made
from them, conftest.py); the dwell boundaries the record was built with; the section's
HTML states each measured mode beside the prediction it matched, the regressive lag
mode's prediction inside its interval.
"""

from __future__ import annotations

import numpy as np
import pytest

from groundres.identify.sweep import compare_sweep, identify_sweep, rpm_windows
from groundres.identify.records import Record

from .conftest import linear_example, linear_record, nearest, true_poles

RPMS = (200.0, 260.0)


@pytest.fixture(scope="module")
def runup():
    """Two 12 s dwells joined by a 2 s ramp of pure noise (the rotor speeding up)."""
    ex = linear_example()
    parts = [linear_record(ex, r * np.pi / 30.0, duration=12.0, seed=k)
             for k, r in enumerate(RPMS)]
    rng = np.random.default_rng(9)
    dt = parts[0].dt
    ramp_t = np.arange(1, 201) * dt
    time = np.concatenate([parts[0].time, parts[0].time[-1] + ramp_t,
                           parts[0].time[-1] + ramp_t[-1] + dt + parts[1].time])
    rpm = np.concatenate([parts[0].rpm, np.linspace(RPMS[0], RPMS[1], ramp_t.size),
                          parts[1].rpm])
    chans = {k: np.concatenate([parts[0].channels[k],
                                1e-4 * rng.standard_normal(ramp_t.size),
                                parts[1].channels[k]]) for k in parts[0].channels}
    az = np.concatenate([[0.0], np.cumsum(rpm[1:] * np.pi / 30.0 * dt)])
    return Record(time=time, channels=chans, source="runup.csv", azimuth=az, rpm=rpm)


def test_the_runup_is_cut_at_its_dwells(runup):
    windows = rpm_windows(runup)
    assert len(windows) == 2
    for w, r in zip(windows, RPMS):
        assert np.allclose(w.rpm, r, rtol=3e-3)      # the dwell, at most a sample of ramp
        assert w.duration == pytest.approx(12.0, abs=0.02)
        assert "runup.csv[" in w.source


@pytest.fixture(scope="module")
def sweep(runup):
    return identify_sweep([runup], n_boot=None)


def test_measured_against_predicted(sweep):
    from groundres.report.measured import measured_section

    ex = linear_example()
    assert len(sweep.identifications) == 2
    comp = compare_sweep(sweep, ex)
    for ident, r in zip(sweep.identifications, RPMS):
        truth = nearest(true_poles(ex, r * np.pi / 30.0), -0.33 + 18.5j)
        rl = [m for i, m, name, _ in comp.matched if i is ident and name == "regressive lag"]
        assert len(rl) == 1
        zeta = -truth.real / abs(truth)
        assert abs(rl[0].damping_ratio.value - zeta) / zeta < 0.05
    text = measured_section(sweep, ex, figures=False)
    assert "Measured against predicted" in text and text.count("regressive lag") == 2
    assert "<table" in text


def test_the_sweep_figure_draws(sweep):
    import matplotlib

    matplotlib.use("Agg")
    from groundres.plots.identify import sweep_figure

    fig = sweep_figure(compare_sweep(sweep, linear_example()))
    assert len(fig.axes) == 2 and fig.axes[0].get_ylabel() == "damping ratio"
