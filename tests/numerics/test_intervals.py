"""The generic interval finders of groundres.numerics.intervals: bands_of, bisect_outcome.

Oracle (closed form): growth functions whose sign changes are known exactly,
``0.01 - |w - 2|`` (unstable on (1.99, 2.01)) and its negative (stable there), on
a bracketing grid of spacing 0.22, twenty times wider than the band: the edges
to 1e-12 (brentq's ``xtol``), the peak to 1e-7 (the bounded search's tolerance).

bisect_outcome: classifiers with a known switch point ``x*`` (``x >= x*``): the final
bracket holds ``x*`` and is narrower than ``rtol`` (its stated criterion, linear or log),
with the step count of halving the bracket (``ceil(log2(width / tolerance))``, exact,
the largest over the problems when several are bisected at once);
a third outcome stops its problem and names the point.
"""

import math

import numpy as np
import pytest

from groundres.errors import ModelError
from groundres.numerics.intervals import bands_of, bisect_outcome
from groundres.status import Status


def test_generic_bracketing_finds_hidden_band_and_hidden_gap():
    band = bands_of(lambda w: 0.01 - abs(w - 2.0), 1.0, 3.0, n_grid=10)
    assert len(band) == 1 and abs(band[0].low - 1.99) < 1e-12 and abs(band[0].high - 2.01) < 1e-12
    assert abs(band[0].peak_speed - 2.0) < 1e-7 and abs(band[0].peak_growth - 0.01) < 1e-7
    gap = bands_of(lambda w: abs(w - 2.0) - 0.01, 1.0, 3.0, n_grid=10)
    assert [(b.open_low, b.open_high) for b in gap] == [(True, False), (False, True)]
    assert abs(gap[0].high - 1.99) < 1e-12 and abs(gap[1].low - 2.01) < 1e-12


def test_a_band_at_the_range_end_is_open_and_a_stable_range_has_none():
    ramp = bands_of(lambda w: w - 2.5, 1.0, 3.0, n_grid=7)
    assert len(ramp) == 1 and abs(ramp[0].low - 2.5) < 1e-12
    assert ramp[0].high == 3.0 and ramp[0].open_high and not ramp[0].open_low
    assert bands_of(lambda w: -1.0 - w * w, 1.0, 3.0, n_grid=7) == []


def test_bisection_brackets_a_known_switch_for_several_problems_in_one_batch():
    switch = np.array([0.3, 1.7, 9.1])
    calls = []

    def classify(x, rows):
        calls.append(rows.copy())
        return ["above" if v >= switch[i] else "below" for v, i in zip(x, rows)]

    res = bisect_outcome(classify, [0.0, 1.0, 2.0], [1.0, 2.0, 10.0], rtol=1e-6,
                         outcomes=("below", "above"))
    assert res.success and res.status is Status.CONVERGED
    assert np.all(res.lower < switch) and np.all(switch <= res.upper)
    assert np.all(res.upper - res.lower <= 1e-6 * res.upper)
    assert np.all(np.abs(res.estimate - switch) <= 0.5e-6 * res.upper)
    # one call per step covering every open problem, as many as the widest relative
    # bracket needs: 1 / (1e-6 * 0.3), 22 halvings
    need = np.ceil(np.log2(np.array([1.0, 1.0, 8.0]) / (1e-6 * switch)))
    assert res.iterations == len(calls) == int(need.max()) == 22
    assert list(calls[0]) == [0, 1, 2]


def test_log_bisection_and_boolean_outcomes():
    res = bisect_outcome(lambda x, rows: x >= 3e-4, 1e-6, 1.0, rtol=0.01, log=True)
    lo, hi = res.lower[0], res.upper[0]
    assert lo < 3e-4 <= hi and hi / lo - 1 < 0.01 and res.statuses == (Status.CONVERGED,)
    # the log width halves per step: log(1e6) down to below log(1.01)
    assert res.iterations == math.ceil(math.log2(math.log(1e6) / math.log(1.01)))
    assert abs(res.estimate[0] - math.sqrt(lo * hi)) < 1e-18


def test_a_third_outcome_or_the_step_limit_stops_only_its_problem():
    def classify(x, rows):
        return [None if i == 0 and 0.6 < v < 0.8 else v >= 0.7 for v, i in zip(x, rows)]

    res = bisect_outcome(classify, [0.0, 0.0], [1.0, 1.0], rtol=1e-3)
    assert res.statuses == (Status.FAILED, Status.CONVERGED) and not res.success
    assert res.stopped_on[0] is None and res.stopped_at[0] == 0.75
    assert (res.lower[0], res.upper[0]) == (0.5, 1.0)      # the bracket before it
    assert "0.75" in res.message and res.to_dict()["statuses"] == ["failed", "converged"]
    short = bisect_outcome(lambda x, rows: x >= 0.7, 0.0, 1.0, rtol=1e-9, max_iter=3)
    assert short.status is Status.MAX_ITERATIONS and short.upper[0] - short.lower[0] == 0.125


def test_bisection_bad_input():
    with pytest.raises(ModelError, match="low < high"):
        bisect_outcome(lambda x, rows: x > 0, 1.0, 0.5, rtol=0.1)
    with pytest.raises(ModelError, match="0 < low"):
        bisect_outcome(lambda x, rows: x > 0, -1.0, 1.0, rtol=0.1, log=True)
