"""Exact periodic orbits continued in speed (shooting + pseudo-arclength), any model.

Oracles and tolerance policy:

* the paper's model in its two coordinate systems (timedomain.orbits): the model's
  multiblade coordinates with SI-style scaling of the unknowns against the paper's
  (x~, eta~, phi~) of Eqs. (21)-(23) with the paper's scaling: the fold of the upper branch
  (exact 1.8463, docs/periodic_orbits.md) to 1e-5 (measured 7e-14), and Floquet stability
  flipping at that fold only;
* ``hammond1974_hydraulic`` (SI): points of the continued branch equal the orbits shot
  afresh at their speed by :func:`periodic_orbits` (seeded by the equivalent linearisation
  there, not by the branch): amplitudes and period to 1e-6 relative (both converge to 1e-9
  on the shooting residual).
"""

import numpy as np
import pytest

from groundres.io.reader import example
from groundres.model.units import rpm_to_rad_s
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.timedomain.orbit_branches import orbit_branch
from groundres.timedomain.orbits import periodic_orbits


def test_paper_fold_in_both_coordinate_systems():
    g = example("tongue1984")
    ref = orbit_branch(g, limit_cycles(g, 1.8).cycles[-1], (1.78, 1.9), direction=1.0)
    seed = max(periodic_orbits(g, 1.8, method="multiblade").converged,
               key=lambda o: o.amplitudes["x"])
    br = orbit_branch(g, seed, (1.78, 1.9), direction=1.0)
    assert (ref.method, br.method) == ("paper", "multiblade")
    assert br.success and ref.success, (br.message, ref.message)
    assert len(br.folds) == len(ref.folds) == 1
    assert br.folds[0] == pytest.approx(ref.folds[0], abs=1e-5)
    assert br.folds[0] == pytest.approx(1.8463, abs=1e-4)
    assert br.speed.max() <= br.folds[0] + 1e-9
    flips = br.stability_changes
    assert len(flips) == 1 and br.stable[0] and not br.stable[-1]
    k = int(np.argmax(br.speed))
    assert abs(int(flips[0]) - k) <= 1
    d = br.to_dict()
    assert d["status"] == br.status.code and len(d["amplitudes"]["x"]) == br.speed.size
    # the DF next to its fold: 8 % here (20-25 % right at the folds, docs/periodic_orbits.md)
    assert ref.approx_found[0] and abs(ref.amplitude_error[0]) < 0.15


def test_hammond_points_equal_fixed_speed_orbits():
    g = example("hammond1974_hydraulic")
    w = float(rpm_to_rad_s(260.0))
    seed = max(periodic_orbits(g, w).converged, key=lambda o: o.amplitudes["y"])
    br = orbit_branch(g, seed, (0.9 * w, 1.1 * w), direction=1.0, max_steps=3)
    assert br.success, br.message
    assert br.speed.size == 4 and br.speed[-1] > w
    assert not br.approx_found.any()              # EL is not computed along the way
    k = br.speed.size - 1
    fixed = periodic_orbits(g, float(br.speed[k])).converged
    o = min(fixed, key=lambda o: abs(o.period - br.period[k]))
    assert o.period == pytest.approx(br.period[k], rel=1e-6)
    for name in ("x", "y"):
        assert o.amplitudes[name] == pytest.approx(br.amplitudes[name][k], rel=1e-6)
    assert o.stable == br.stable[k]
