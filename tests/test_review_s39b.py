"""Review of s39 (10e6916..a719a29): the rotor-locked branches in ``branches`` and what the
report takes from them. The case: tongue1984 with 2 blades, whose band 0.7806-1.0007
omega~ loses stability through a real Floquet multiplier (1.57 a revolution at its
centre); ``lco`` there finds a stable locked cycle (x 0.311 x~ at 0.89 omega~, which
``simulate`` started from rest settles on)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest

import groundres as gr

DATA = Path(gr.__file__).parent / "data"


@pytest.fixture(scope="module")
def locked_band(tmp_path_factory):
    """branches (hb) over the locked band of the 2-bladed tongue1984 only (2.3 s)."""
    text = (DATA / "tongue1984.toml").read_text().replace("n_blades = 4", "n_blades = 2")
    path = tmp_path_factory.mktemp("s39b") / "t2.toml"
    path.write_text(text)
    g = gr.load_model(path)
    return g, gr.branches(g, 0.77, 1.01, method="hb")


def test_raw_holds_the_locked_branch_points(locked_band):
    # the report's cycle table and check section take their harmonic-balance cycles from
    # Branches.raw: the locked branch was drawn but missing there, so the check said 'the
    # approximation has rest, the simulation is periodic' at 0.7814 and 0.87 omega~
    from groundres.report.check import _known_cycles
    from groundres.report.sections import _branch_points

    g, b = locked_band
    (branch,) = b.branches
    assert branch.stable.all() and branch.speed.size >= 20
    points = _branch_points(g, b)
    assert [c.speed for c in points] == list(branch.speed)
    at = [float(branch.speed[3]), float(branch.speed[12])]
    known = _known_cycles(SimpleNamespace(cache={"branches": b}, model=g), at)
    assert sorted(c.speed for c in known.cycles) == sorted(at)
    assert all(c.stable and c.amplitudes["x"] > 0.01 for c in known.cycles)


def test_the_locked_branch_meets_rest_at_both_band_edges(locked_band):
    # its first point (0.78145 omega~, 0.4 % of the band's width in) is 6 % of the branch's
    # largest amplitude, above the continuation's 5 % rule for an end that shrank onto
    # rest: the band's lower edge read as a jump up to a motion that grows (the report's
    # glance: 'Jump with speed increasing at 0.7806 omega~: 0 x~ (scaled) to a motion that
    # grows (no stable state known)') beside the stable branch
    g, b = locked_band
    (band,) = gr.unstable_bands(g, 0.77, 1.01)
    (branch,) = b.branches
    assert branch.edges == pytest.approx((band.low, band.high), rel=1e-12)
    assert b.jumps == ()


def test_the_glance_says_the_check_measured_nothing_where_no_exact_answer_settled():
    # s39's n_unsettled left the unsettled rows out of the error; where every row was
    # unsettled the glance then said nothing of the check at all (its section 'success')
    from groundres.report.common import glance

    ctx = SimpleNamespace(si=True, speed=lambda w: w, length_label="m")
    check = {"method": "hb", "n_compared": 3, "n_speeds": 3, "max_error_percent": None,
             "max_lag_error_percent": None, "n_unsettled": 3, "no_exact_cycle": []}
    text = glance({"check": check}, {}, ctx)
    assert "not measured, the exact answer did not settle at any of the 3 cycles" in text
    settled = dict(check, max_error_percent=0.5, n_unsettled=1)
    assert "error up to 0.5 %, 3 cycles at 3 speeds checked (1 whose" in glance(
        {"check": settled}, {}, ctx)
    assert "Approximation" not in glance({"check": dict(check, n_unsettled=0)}, {}, ctx)


@pytest.fixture(scope="module")
def two_blade_locked(tmp_path_factory):
    """The 2-bladed hammond1974_hydraulic and its locked cycle at 17.8 rad/s (0.3 s)."""
    from groundres.nonlinear.harmonic_locked import locked_cycles

    text = (DATA / "hammond1974_hydraulic.toml").read_text().replace("n_blades = 4",
                                                                     "n_blades = 2")
    path = tmp_path_factory.mktemp("s39b") / "b2.toml"
    path.write_text(text)
    g = gr.load_model(path)
    (cycle,) = locked_cycles(g, 17.8).cycles
    return g, cycle


def test_a_locked_cycle_does_not_seed_the_torus_and_says_which_route_it_does(
        two_blade_locked):
    # the torus (a 2-blade rotor's default route) shares the locked route's coordinates:
    # the seed was taken, transferred onto the torus as zeros, and Newton failed 'singular:
    # the Jacobian is singular' (limit_cycles(seeds=[it]): FAILED, the locked search skipped)
    from groundres.errors import ModelError
    from groundres.nonlinear.harmonic import harmonic_cycle
    from groundres.nonlinear.harmonic_cycles import harmonic_cycles

    g, locked = two_blade_locked
    assert locked.route == "locked"
    with pytest.raises(ModelError, match=r"route 'locked' does not seed the 'torus' route.*"
                                         r"give route='locked'"):
        harmonic_cycle(g, 17.8, locked)
    with pytest.raises(ModelError, match="does not seed the 'torus' route"):
        harmonic_cycles(g, 17.8, cycles=[locked])
    on = harmonic_cycle(g, 18.0, locked, route="locked")
    assert on.success and on.route == "locked" and on.frequency == pytest.approx(18.0)


def test_a_torus_cycle_does_not_seed_the_locked_route(two_blade_locked):
    # the converse: the torus's coefficients read as one revolution's, its period taken
    # from round(W / a)
    from groundres.errors import ModelError
    from groundres.nonlinear.harmonic import harmonic_cycle
    from groundres.nonlinear.harmonic_cycles import harmonic_cycles

    g, _ = two_blade_locked
    (torus,) = harmonic_cycles(g, 27.0, harmonics=(5, 3), tol=None).cycles
    assert torus.route == "torus"
    with pytest.raises(ModelError, match="route 'torus' does not seed the 'locked' route"):
        harmonic_cycle(g, 27.0, torus, route="locked")


@pytest.mark.parametrize("kwargs, match", [
    ({"multiplier": "a"}, "multiplier must be a real number"),
    ({"multiplier": float("nan")}, "multiplier must be a finite number"),
])
def test_locked_cycles_checks_a_given_multiplier(two_blade_locked, kwargs, match):
    # 'a' reached abs() as a TypeError; nan passed 'abs(mu) <= 1' and was solved as a
    # period-doubled (negative) multiplier
    from groundres.errors import ModelError
    from groundres.nonlinear.harmonic_locked import locked_cycles

    g, _ = two_blade_locked
    with pytest.raises(ModelError, match=match):
        locked_cycles(g, 17.8, **kwargs)


@pytest.mark.parametrize("args, kwargs, match", [
    (("x", 18.8), {}, "lo must be a real number"),
    ((18.8, 17.2), {}, r"hi must be greater than lo, got \[18.8, 17.2\]"),
    ((17.2, 18.8), {"n_points": 2.5}, "n_points must be an integer"),
    ((17.2, 18.8), {"n_points": 0}, "n_points must be an integer >= 1"),
])
def test_locked_branch_checks_its_band_and_points(two_blade_locked, args, kwargs, match):
    # 'x' was a ValueError from float(); an inverted band was followed (14 points, 'ended
    # short'), 2.5 points taken as 2 and 0 as the centre alone
    from groundres.errors import ModelError
    from groundres.nonlinear.harmonic_locked import locked_branch

    g, _ = two_blade_locked
    with pytest.raises(ModelError, match=match):
        locked_branch(g, *args, **kwargs)
