"""The unstable limit cycle as the basin boundary, and the threshold perturbation.

Oracles and tolerance policy
----------------------------
* The paper's statement (Tongue 1984, discussion of Fig. 12): the unstable
  locus separates the zero solution's basin from the large stable cycle's.
  Started from the unstable DF cycle's shape scaled by 0.9 the exact motion
  (Eqs. 21-23, compiled DOP853) decays; scaled by 1.1 it grows to the large
  cycle. Checked where an unstable and a stable cycle coexist.
* Independent method: the bisected threshold along the DF shape,
  ``s* X~_u``, lands on the exact unstable periodic orbit found by shooting
  (the basin boundary is that orbit's stable manifold, which contains it);
  tolerance 5% (measured 0.2-3%, the residual being the DF shape's error).
* The paper's "progressively smaller perturbation ... as omega grows": the
  critical amplitude decreases with omega~ on the right branch, like
  ``1 / omega~`` (``omega~ * X_crit`` varies by less than 25% over the range,
  measured 16% from 3.5 to 8).
The speeds are taken relative to the example's range, not hard-coded values.
"""

import numpy as np
import pytest

from groundres import ModelError, Status, get_example
from groundres.timedomain import df_seed, periodic_orbit
from groundres.timedomain import basin_threshold, classify_starts, coexisting_pair

EX = get_example("tongue1984")
HI = EX.omega_range[1]
SPEEDS = [0.5 * HI, 0.75 * HI, HI]


def test_unstable_cycle_separates_the_basins():
    starts, xu, xs, ws = [], [], [], []
    for w in SPEEDS[1:]:
        pair = coexisting_pair(EX.model, w)
        assert pair is not None
        y0 = df_seed(pair[0])[0]
        for scale in (0.9, 1.1):
            starts.append(scale * y0)
            xu.append(pair[0].amplitude)
            xs.append(pair[1].amplitude)
            ws.append(w)
    out = classify_starts(EX.model, ws, np.array(starts), xu, xs)
    assert out == ["decays", "grows"] * 2


@pytest.fixture(scope="module")
def threshold():
    return basin_threshold(EX.model, SPEEDS, shape="lco", rel_tol=1e-3)


def test_threshold_lands_on_the_exact_unstable_orbit(threshold):
    assert threshold.success and threshold.row_success.all(), threshold.message
    for w, amp in zip(threshold.omega, threshold.critical_amplitude):
        orbit = periodic_orbit(EX.model, w, "lower")
        assert orbit.success and not orbit.stable
        assert abs(amp - orbit.amplitude) < 0.05 * orbit.amplitude


def test_progressively_smaller_perturbation(threshold):
    amp = threshold.critical_amplitude
    assert np.all(np.diff(amp) < 0)
    product = threshold.omega * amp
    assert product.max() / product.min() < 1.25


def test_failures_recorded_and_bad_shape_named():
    res = basin_threshold(EX.model, [EX.omega_range[0]], shape="eta0")
    assert not res.success and not res.row_success[0]
    assert res.statuses[0] is Status.NOT_APPLICABLE and "no unstable cycle" in res.messages[0]
    assert np.isnan(res.critical_scale[0])
    with pytest.raises(ModelError, match="shape must be one of"):
        basin_threshold(EX.model, [HI], shape="phi9")


def test_bisection_cut_short_is_not_a_threshold():
    """Two halvings of the bracket (0.5, 2) leave it 0.375 wide, far above rel_tol: the
    speed is MAX_ITERATIONS with no critical scale, not a number of that precision."""
    res = basin_threshold(EX.model, [HI], shape="lco", max_iter=2)
    assert res.statuses == (Status.MAX_ITERATIONS,) and not res.success
    assert np.isnan(res.critical_scale[0]) and "after 2 bisection steps" in res.messages[0]
