"""Exact periodic orbits of a GroundModel continued in speed (shooting + pseudo-arclength).

Oracles and tolerance policy:

* the paper's model as a GroundModel (``GroundModel.from_paper(tongue1984)``, the
  individual coordinates' multiblade assembly) against the paper route
  (:func:`groundres.timedomain.orbit_branches.periodic_branch` on Eqs. 21-23,
  other equations assembly, other scaling of the unknowns): the fold of the upper
  branch (exact 1.8463, docs/periodic_orbits.md) to 1e-5 (measured 7e-14), and
  Floquet stability flipping at that fold only;
* ``hammond1974_hydraulic`` (SI): points of the continued branch equal the orbits
  shot afresh at their speed by :func:`ground_periodic_orbits` (seeded by the
  equivalent linearisation there, not by the branch): amplitudes and period to 1e-6
  relative (both converge to 1e-9 on the shooting residual).
"""

import numpy as np
import pytest

import groundres.io as gio
from groundres.model.examples import get_example
from groundres.model.ground import from_rotorcraft
from groundres.model.units import rpm_to_rad_s
from groundres.nonlinear import polynomial_cycles
from groundres.timedomain.ground_orbit_branches import ground_orbit_branch
from groundres.timedomain.ground_orbits import ground_periodic_orbits
from groundres.timedomain.orbit_branches import periodic_branch


def test_paper_fold_equals_the_paper_route():
    rc = gio.load_model(gio.shipped_model_path("tongue1984")).model
    g = GroundModel.from_paper(rc)
    ref = periodic_branch(rc, polynomial_cycles(rc, 1.8).cycles[-1], (1.78, 1.9), direction=1.0)
    seed = max(ground_periodic_orbits(g, 1.8).converged, key=lambda o: o.amplitudes["x"])
    br = ground_orbit_branch(g, seed, (1.78, 1.9), direction=1.0)
    assert br.success and ref.success, (br.message, ref.message)
    assert len(br.fold_speeds) == len(ref.fold_omegas) == 1
    assert br.fold_speeds[0] == pytest.approx(ref.fold_omegas[0], abs=1e-5)
    assert br.fold_speeds[0] == pytest.approx(1.8463, abs=1e-4)
    assert br.speed.max() <= br.fold_speeds[0] + 1e-9
    flips = br.stability_changes
    assert len(flips) == 1 and br.stable[0] and not br.stable[-1]
    k = int(np.argmax(br.speed))
    assert abs(int(flips[0]) - k) <= 1
    d = br.to_dict()
    assert d["status"] == br.status.code and len(d["amplitudes"]["x"]) == br.speed.size


def test_hammond_points_equal_fixed_speed_orbits():
    g = get_example("hammond1974_hydraulic").ground
    w = float(rpm_to_rad_s(260.0))
    seed = max(ground_periodic_orbits(g, w).converged, key=lambda o: o.amplitudes["y"])
    br = ground_orbit_branch(g, seed, (0.9 * w, 1.1 * w), direction=1.0, max_steps=3)
    assert br.success, br.message
    assert br.speed.size == 4 and br.speed[-1] > w
    k = br.speed.size - 1
    fixed = ground_periodic_orbits(g, float(br.speed[k])).converged
    o = min(fixed, key=lambda o: abs(o.period - br.period[k]))
    assert o.period == pytest.approx(br.period[k], rel=1e-6)
    for name in ("x", "y"):
        assert o.amplitudes[name] == pytest.approx(br.amplitude(name)[k], rel=1e-6)
    assert o.stable == br.stable[k]
