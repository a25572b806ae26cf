"""The generic interval finder groundres.numerics.intervals.bands_of.

Oracle (closed form): growth functions whose sign changes are known exactly,
``0.01 - |w - 2|`` (unstable on (1.99, 2.01)) and its negative (stable there), on
a bracketing grid of spacing 0.22, twenty times wider than the band: the edges
to 1e-12 (brentq's ``xtol``), the peak to 1e-7 (the bounded search's tolerance).
"""

from groundres.numerics.intervals import bands_of


def test_generic_bracketing_finds_hidden_band_and_hidden_gap():
    band = bands_of(lambda w: 0.01 - abs(w - 2.0), 1.0, 3.0, n_grid=10)
    assert len(band) == 1 and abs(band[0].low - 1.99) < 1e-12 and abs(band[0].high - 2.01) < 1e-12
    assert abs(band[0].peak_omega - 2.0) < 1e-7 and abs(band[0].peak_growth - 0.01) < 1e-7
    gap = bands_of(lambda w: abs(w - 2.0) - 0.01, 1.0, 3.0, n_grid=10)
    assert [(b.open_low, b.open_high) for b in gap] == [(True, False), (False, True)]
    assert abs(gap[0].high - 1.99) < 1e-12 and abs(gap[1].low - 2.01) < 1e-12


def test_a_band_at_the_range_end_is_open_and_a_stable_range_has_none():
    ramp = bands_of(lambda w: w - 2.5, 1.0, 3.0, n_grid=7)
    assert len(ramp) == 1 and abs(ramp[0].low - 2.5) < 1e-12
    assert ramp[0].high == 3.0 and ramp[0].open_high and not ramp[0].open_low
    assert bands_of(lambda w: -1.0 - w * w, 1.0, 3.0, n_grid=7) == []
