"""Equivalent-linearisation branches of a GroundModel continued in speed through folds.

Oracles and tolerance policy:

* the paper's model as a GroundModel (``GroundModel.from_paper(tongue1984)``), where the
  equivalent linearisation is the describing function exactly: an independent
  route, the closed-form curve ``H(a~, omega~) = 0`` continued by
  :func:`groundres.nonlinear.branch_diagram`. Fold speeds to 1e-6 (measured
  4e-14), zero-amplitude ends to 1e-6 (measured 1e-13), every branch point on the
  curve with the curve's amplitude ``X~(a~, omega~)`` (Eq. 24) to 1e-8 relative
  (the continuation's tolerance 1e-11 on scaled residuals), the Loeb stability
  label that of the cycle of the same frequency enumerated at that speed
  (:func:`polynomial_cycles`, whose labels ``branch_diagram`` carries) away from the
  folds, and flipping at the folds only;
* ``hammond1974_hydraulic`` (SI, two gear dampers): points of the continued
  branch equal :func:`equivalent_cycles` solved afresh at their speed (the scan
  and Newton at fixed speed, not the continuation) to 1e-8 relative; the branches
  end on zero amplitude at the edges of the linear unstable bands
  (:func:`groundres.linear.unstable_bands`, eigenvalues of the linear model) to
  1e-7 relative (measured 1e-9).
"""

import math

import numpy as np
import pytest

from groundres.io.reader import example
from groundres.linear.bands import unstable_bands
from groundres.model.ground import GroundModel
from groundres.model.units import rpm_to_rad_s
from groundres.nonlinear.polynomial_branches import branch_diagram
from groundres.nonlinear.polynomial import polynomial_cycles
from groundres.nonlinear.curve import amplitude_on_curve
from groundres.nonlinear.equivalent import equivalent_cycles
from groundres.nonlinear.equivalent_continuation import equivalent_branches
from groundres.status import Status


@pytest.fixture(scope="module")
def paper():
    rc = example("tongue1984").paper
    return rc, equivalent_branches(GroundModel.from_paper(rc), 0.5, 8.0, n_seeds=7, n_scan=100), branch_diagram(rc, (0.5, 8.0))


@pytest.fixture(scope="module")
def hammond():
    g = example("hammond1974_hydraulic")
    lo, hi = float(rpm_to_rad_s(100.0)), float(rpm_to_rad_s(340.0))
    return g, equivalent_branches(g, lo, hi, n_seeds=5, n_scan=100)


def test_paper_folds_and_ends_equal_the_curve_route(paper):
    _, el, df = paper
    assert el.success, el.message
    assert len(el.branches) == len(df.branches) == 2
    assert len(el.folds) == 3
    np.testing.assert_allclose(el.folds, sorted(f.omega for f in df.folds), atol=1e-6)
    ends = sorted(e for b in el.branches for e in b.edges)
    df_ends = sorted(float(b.omega[k]) for b in df.branches for k in (0, -1)
                     if b.amplitude[k] < 1e-9)
    np.testing.assert_allclose(ends, df_ends, atol=1e-6)


def test_paper_points_lie_on_the_curve_with_its_labels(paper):
    rc, el, _ = paper
    for b in el.branches:
        x = amplitude_on_curve(rc, b.frequency, b.speed)
        big = b.scale > 1e-4            # below, X~ of the curve is cancellation noise
        np.testing.assert_allclose(b.amplitude("x")[big], x[big], rtol=1e-8)
        folds = np.array([f.speed for f in b.folds])
        for k in range(0, b.speed.size, 3):
            if folds.size and np.min(np.abs(folds - b.speed[k])) < 2e-3:
                continue
            df_cycles = polynomial_cycles(rc, float(b.speed[k])).cycles
            c = min(df_cycles, key=lambda c: abs(c.frequency - b.frequency[k]))
            assert c.frequency == pytest.approx(b.frequency[k], rel=1e-8)
            assert b.stable[k] == c.stable, (b.speed[k], b.frequency[k])


def test_paper_stability_flips_at_the_folds(paper):
    _, el, _ = paper
    for b in el.branches:
        # the fold row's own verdict is round-off (the Loeb slope vanishes there)
        flips = b.stability_changes
        assert len(flips) == len(b.folds)
        for k, f in zip(flips, b.folds):
            assert f.index in (k, k + 1)
        assert b.speed[[f.index for f in b.folds]].tolist() == [f.speed for f in b.folds]


def test_hammond_points_equal_fixed_speed_cycles(hammond):
    g, el = hammond
    assert el.success, el.message
    assert len(el.branches) == 2
    for b in el.branches:
        for k in np.linspace(0, b.speed.size - 1, 4).astype(int)[1:-1]:
            fixed = equivalent_cycles(g, float(b.speed[k]))
            c = min(fixed, key=lambda c: abs(math.log(c.scale / b.scale[k])))
            assert c.scale == pytest.approx(b.scale[k], rel=1e-8)
            assert c.frequency == pytest.approx(b.frequency[k], rel=1e-8)
            for name in ("x", "y"):
                assert c.body_amplitudes[name] == pytest.approx(b.amplitude(name)[k], rel=1e-8)
            assert c.stable == b.stable[k]


def test_hammond_branches_end_at_the_linear_band_edges(hammond):
    g, el = hammond
    lo, hi = el.speed_range
    edges = sorted(e for band in unstable_bands(g, lo, hi) for e in (band.low, band.high))
    np.testing.assert_allclose(edges, rpm_to_rad_s(np.array([124.66, 174.95, 180.26, 310.11])),
                               rtol=1e-4)
    ends = sorted(e for b in el.branches for e in b.edges)
    np.testing.assert_allclose(ends, edges, rtol=1e-7)
    for b in el.branches:
        assert b.status is Status.SMALL_AMPLITUDE and b.success
        assert b.scale[0] < 1e-5 * b.scale.max() and b.scale[-1] < 1e-5 * b.scale.max()
        assert b.stable.any()


def test_result_exports(hammond):
    _, el = hammond
    d = el.to_dict()
    assert d["status"] == "success" and len(d["branches"]) == 2
    br = d["branches"][0]
    assert len(br["rpm"]) == len(br["amplitudes"]["x"]) == len(br["stable"])
    assert br["status"] == "small_amplitude"


def test_a_seed_near_a_fold_is_on_the_branch_traced_through_it():
    """A seed is on a traced branch when it lies near the branch's polyline in (speed,
    log-scale), not only near its value interpolated at the seed's speed: near a fold the
    scale turns within one step (hammond1974_failed 20-34 rad/s traced its one branch
    twice, from a stable seed 0.03 rad/s short of the 32.754 fold, 0.022 off the
    interpolated log-scale). Oracle: geometry; a fold w = w_f - k s^2 (s = log r - s_f)
    sampled every 0.1 in s, the seed exactly on the curve between two samples."""
    from types import SimpleNamespace

    from groundres.nonlinear.equivalent_continuation import _on_branch

    w_f, k, s_f = 32.754, 10.0, -4.7
    s = s_f + np.arange(-1.0, 1.01, 0.1)
    branch = SimpleNamespace(speed=w_f - k * (s - s_f) ** 2, scale=np.exp(s))
    near = s_f + 0.05                                   # between the samples at the tip
    seed = SimpleNamespace(speed=w_f - k * 0.05 ** 2, scale=math.exp(near))
    assert _on_branch(seed, branch)
    other = SimpleNamespace(speed=seed.speed, scale=math.exp(near + 0.1))
    assert not _on_branch(other, branch)        # another cycle at that speed is not on it
    far = SimpleNamespace(speed=seed.speed * 1.01, scale=seed.scale)
    assert not _on_branch(far, branch)
