"""Where equivalent linearisation looks for limit cycles (groundres.nonlinear.speed_choice).

Oracle: the unstable band of the failed-damper example, 210.37-307.08 rpm (the linear
engine, :func:`groundres.linear.unstable_bands`, edges root-found to 1e-12; checked here
to 0.01 rpm): the speeds must fall inside it and within 1 % of the range outside each
edge, where a stable cycle can coexist with stable rest. Below the band (100-200 rpm)
nothing is unstable and the speeds are equally spaced.
"""

import numpy as np
import pytest

from groundres import example
from groundres.errors import ModelError
from groundres.linear.bands import unstable_bands
from groundres.model.units import rad_s_to_rpm, rpm_to_rad_s
from groundres.nonlinear.speed_choice import cycle_speeds


@pytest.fixture(scope="module")
def failed():
    ex = example("hammond1974_failed")
    lo, hi = ex.speed_range
    return ex, lo, hi, unstable_bands(ex, lo, hi)


def test_speeds_inside_the_band_and_just_outside_each_edge(failed):
    g, lo, hi, bands = failed
    (band,) = bands.bands
    assert rad_s_to_rpm(band.low) == pytest.approx(210.37, abs=0.01)
    assert rad_s_to_rpm(band.high) == pytest.approx(307.08, abs=0.01)
    w = cycle_speeds(g, lo, hi, 10, bands=bands)
    assert np.all(np.diff(w) > 0) and lo <= w[0] and w[-1] <= hi
    assert np.sum((w > band.low) & (w < band.high)) >= 3
    near = 0.01 * (hi - lo)
    assert np.any((w < band.low) & (w > band.low - near))
    assert np.any((w > band.high) & (w < band.high + near))
    assert w[0] == lo and w[-1] == hi                   # the whole range is seen too


def test_bands_come_from_the_linear_engine_by_default(failed):
    g, lo, hi, bands = failed
    np.testing.assert_array_equal(cycle_speeds(g, lo, hi, 10),
                                  cycle_speeds(g, lo, hi, 10, bands=bands))


def test_no_band_gives_equally_spaced_speeds(failed):
    g = failed[0]
    lo, hi = float(rpm_to_rad_s(100.0)), float(rpm_to_rad_s(200.0))
    np.testing.assert_allclose(cycle_speeds(g, lo, hi, 6), np.linspace(lo, hi, 6))


def test_bad_range_and_count_are_refused(failed):
    g, lo, hi, bands = failed
    with pytest.raises(ModelError, match="hi"):
        cycle_speeds(g, hi, lo, bands=bands)
    with pytest.raises(ModelError, match="n must be"):
        cycle_speeds(g, lo, hi, 2, bands=bands)
