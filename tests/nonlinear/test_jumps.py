"""The jumps of Fig. 10 (the ``jumps`` of ``groundres.nonlinear.branches.branches``) against an independent method.

Oracle: a slow walk of the rotor speed over a fine grid, up and down, each starting on
the smallest and on the largest state, following whichever attainable state (a stable limit cycle from the
enumeration, or rest where the zero solution is linearly stable) is nearest to the
current one; a jump is where that state disappears. It uses no continuation, no fold
location and no band edge, so it cannot share a mistake with ``jumps``, which
works from the traced branches and the linear bands. Tolerance: the walk places a
jump within two grid steps; every jump of ``jumps`` must be met by a walk in the
same direction and every walked jump must be one of ``jumps``; the direct enumeration at +-1e-4 of each fold jump must show
the stable cycle on the side the speed comes from only.
"""

import numpy as np
import pytest

from groundres import example
from groundres.linear.modes import modal_response
from groundres.model.ground import GroundModel
from groundres.nonlinear.branches import branches
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.nonlinear.polynomial import polynomial_response, polynomial_cycles


def walk(model, grid):
    """``(direction, omega)`` of every jump met walking the grid up and down."""
    lco = polynomial_response(model, grid)
    growth = modal_response(model, grid).critical.real
    states = []
    for i in range(grid.size):
        sel = (lco.speed_index == i) & lco.stable
        row = [float(a) for a in lco.amplitude[sel]] + ([0.0] if growth[i] < 0 else [])
        states.append(row)
    scale = max([a for row in states for a in row] or [1.0])
    out = []
    walks = [(d, o, pick) for d, o in (("up", range(grid.size)),
                                       ("down", range(grid.size - 1, -1, -1)))
             for pick in (min, max)]
    for direction, order, pick in walks:
        current, prev = None, None
        for i in order:
            if not states[i]:
                current = None
            elif current is None:
                current = pick(states[i])
            else:
                nearest = min(states[i], key=lambda a: abs(a - current))
                if abs(nearest - current) > 0.05 * scale + 0.2 * current:
                    out.append((direction, 0.5 * (grid[prev] + grid[i])))
                current = nearest
            prev = i
    return out


def _check(model, omega_range, n=1500):
    grid = np.linspace(*omega_range, n)
    step = grid[1] - grid[0]
    walked = walk(model, grid)
    jumps = branches(GroundModel.from_paper(model), *omega_range).jumps
    assert jumps
    for j in jumps:
        way = "up" if j.direction == "increasing" else "down"
        assert any(d == way and abs(w - j.speed) < 2 * step for d, w in walked), (j, walked)
    for d, w in walked:
        assert any(d == ("up" if j.direction == "increasing" else "down")
                   and abs(w - j.speed) < 2 * step for j in jumps), ((d, w), jumps)
    return jumps


def test_fold_jumps_of_the_paper_set_match_the_walk_and_the_enumeration():
    model = example("tongue1984").paper
    jumps = _check(model, (0.5, 8.0))
    for j in jumps:
        amp = j.from_amplitude

        def near(w):
            return [c for c in polynomial_cycles(model, w).cycles
                    if c.stable and abs(c.amplitude - amp) < 0.2 * amp + 0.01]
        side = -1 if j.direction == "increasing" else 1
        assert near(j.speed + side * 1e-4), j
        assert not near(j.speed - side * 1e-4), j


def test_band_edge_jumps_of_a_weakly_damped_hammond_match_the_walk():
    ex = example("hammond1974_x")
    model = ex.paper.with_(nb=0.01, n0=0.02)
    jumps = _check(model, tuple(ex.to_omega(ex.speed_range)))
    assert any(j.from_amplitude == 0.0 for j in jumps)


def test_a_subcritical_edge_of_a_torus_branch_is_a_jump_up_whatever_the_range():
    """hammond1974_failed: the stable torus grows out of rest at the band's lower edge
    (22.03 rad/s), folds at 32.82 and returns unstable to the upper edge (32.157), where the
    response at rest jumps up with decreasing speed. Over 200-320 rpm the continuation ran
    on to 1e-6 m at that edge, where the tiny tori's multipliers tend to 1 and came out
    'stable': the edge was taken for supercritical and the jump was lost (the default range,
    whose continuation stopped at 5.6e-5 m, had it). Oracles: the linear band edge
    (unstable_bands), and the branch's side of it (the unstable cycles lie where rest is
    stable, above the edge)."""
    from groundres import branches, example, unstable_bands

    g = example("hammond1974_failed")
    res = branches(g, rpm=(200, 320))
    edge = unstable_bands(g, rpm=(200, 320)).bands[0][1]
    ups = [j for j in res.jumps if j.kind == "up"]
    assert len(ups) == 1 and ups[0].direction == "decreasing"
    assert ups[0].speed == pytest.approx(edge, rel=1e-9) and ups[0].from_amplitude == 0.0
    assert res.jump_up is ups[0]
    stable = [c for c in limit_cycles(g, edge - 1e-3).cycles if c.stable]
    assert ups[0].to_amplitude == pytest.approx(stable[0].amplitude, rel=2e-2)
