"""Harmonic balance's locked route: the rotor-locked periodic steady state where the rest
state's critical Floquet multiplier is real (:mod:`groundres.nonlinear.harmonic_locked`).

The case: ``hammond1974_hydraulic`` with 2 blades, whose rest state loses stability through
a real multiplier (1.045 a revolution at 113.8 rpm, 1.166 at 175 rpm). Oracles and
tolerance policy:

* an independent method, the time simulation (``simulate``, compiled kernel, another
  integrator) started on the HB cycle settles periodic at the rotor frequency on it:
  amplitudes within 1e-4 (measured 3e-6 and 9e-6 at 113.8 rpm, 11 harmonics); the
  individual-blade Lagrange oracle of ``tests/test_oracles_s38.py`` at 175 rpm (y
  2.526902 mm) there;
* a convergence property: the amplitude approaches the oracle's as the harmonic count
  rises (``v|v|`` has a jump in its second derivative: algebraic, not geometric, measured
  relative errors 2.0e-4, 1.3e-5, 3.2e-6 at 5, 11, 23 harmonics);
* two formulations of one solution: the period-doubled equations (s = 2, ``theta = W t /
  2``, the same azimuths sampled) hold the one-revolution cycle as their even harmonics:
  Newton from it stays on it (coefficients 1e-9 of the largest) and its multipliers over
  two revolutions are the squares of those over one (1e-6; both monodromies, 48 steps a
  revolution);
* the trivial solution: starts that fall onto ``u = 0`` give no cycle, a failure that says
  so.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import groundres as gr
from groundres.errors import ModelError
from groundres.nonlinear import harmonic_locked
from groundres.nonlinear.harmonic import HarmonicSolver
from groundres.nonlinear.harmonic_cycles import harmonic_cycles
from groundres.nonlinear.harmonic_locked import locked_cycles
from groundres.nonlinear.harmonic_model import ground_system
from groundres.numerics.fourier import TorusBasis
from groundres.numerics.harmonic_balance import harmonic_balance
from groundres.numerics.hill import monodromy_multipliers

DATA = Path(gr.__file__).parent / "data"
Y_175 = 2.526902e-3                 # the Lagrange oracle's y amplitude at 175 rpm, m


def rad_s(rpm):
    return rpm * math.pi / 30.0


@pytest.fixture(scope="module")
def two_blades(tmp_path_factory):
    text = (DATA / "hammond1974_hydraulic.toml").read_text().replace(
        "n_blades = 4", "n_blades = 2")
    path = tmp_path_factory.mktemp("locked") / "b2.toml"
    path.write_text(text)
    return gr.load_model(path)


def test_locked_cycle_is_where_a_simulation_settles(two_blades):
    w = rad_s(113.8)
    res = gr.limit_cycles(two_blades, rpm=113.8)
    assert res.success and len(res.cycles) == 1
    c = res.cycles[0]
    assert c.stable and not c.quasi_periodic and c.details["route"] == "locked"
    assert c.frequency == pytest.approx(w, rel=1e-12)
    sim = gr.simulate(two_blades, rpm=113.8, init=c.state)
    assert sim.status.code == "periodic"
    assert sim.frequency == pytest.approx(w, rel=1e-9)
    for k in ("x", "y"):
        assert c.amplitudes[k] == pytest.approx(sim.amplitudes[k], rel=1e-4), k
    np.testing.assert_allclose(c.lag_amplitudes, sim.lag_amplitudes, rtol=1e-4)


def test_amplitude_converges_with_the_harmonic_count(two_blades):
    w = rad_s(175.0)
    err = []
    for h in (5, 11, 23):
        res = locked_cycles(two_blades, w, harmonics=h, tol=None, stability=False)
        assert len(res.cycles) == 1 and res.cycles[0].harmonics == (h,)
        err.append(abs(res.cycles[0].body_amplitudes["y"] / Y_175 - 1.0))
    assert err[0] > err[1] > err[2] and err[2] < 1e-5, err


def test_period_doubled_equations_hold_the_one_revolution_cycle(two_blades):
    # the same azimuths (32 a revolution) in both: the law's aliasing is the same
    w = rad_s(175.0)
    one = locked_cycles(two_blades, w, harmonics=7, tol=None).cycles[0]
    assert one.basis.grid == (32,)
    basis2 = TorusBasis.periodic(14, grid=64)
    x2 = np.zeros((one.coefficients.shape[0], basis2.n_coefficients))
    kk1, kk2 = one.basis.n_harmonics, basis2.n_harmonics
    x2[:, 0] = one.coefficients[:, 0]
    for i, k in enumerate(one.basis.harmonics[:, 0]):      # harmonic k of W t: 2k of W t / 2
        j = int(np.flatnonzero(basis2.harmonics[:, 0] == 2 * k)[0])
        x2[:, 1 + j] = one.coefficients[:, 1 + i]
        x2[:, 1 + kk2 + j] = one.coefficients[:, 1 + kk1 + i]
    system = ground_system(two_blades, basis2, "locked", revolutions=2)
    sol = harmonic_balance(system, x2, [w / 2.0], parameter=w / 2.0)
    assert sol.success
    np.testing.assert_allclose(sol.coefficients, x2, rtol=0, atol=1e-9 * np.abs(x2).max())
    two = monodromy_multipliers(sol, n_steps=96)         # 48 a revolution, as the one
    assert two.period == pytest.approx(2.0 * one.stability_period, rel=1e-12)
    squared = np.sort(np.abs(one.multipliers) ** 2)
    np.testing.assert_allclose(np.sort(np.abs(two.multipliers)), squared, rtol=1e-6,
                               atol=1e-9)


def test_starts_falling_onto_the_rest_state_give_no_cycle(two_blades, monkeypatch):
    # below 1e-3 m of fuselage amplitude every start falls onto u = 0 at 175 rpm
    monkeypatch.setattr(harmonic_locked, "SEED_AMPLITUDES", np.array([1e-6, 1e-5]))
    res = locked_cycles(two_blades, rad_s(175.0))
    assert not res.cycles and len(res.failed) == 1 and not res.success
    assert "fell onto the rest state" in res.message


def test_no_lock_no_locked_cycle_and_the_route_is_asked_for_by_name(two_blades):
    # at 150 rpm the rest state is stable: nothing branches from it
    res = locked_cycles(two_blades, rad_s(150.0))
    assert res.success and not res.cycles
    assert "no growing real Floquet multiplier" in res.message
    # harmonic_cycles on the locked route is locked_cycles
    w = rad_s(175.0)
    a = harmonic_cycles(two_blades, w, route="locked")
    b = locked_cycles(two_blades, w)
    assert [c.body_amplitudes for c in a.cycles] == [c.body_amplitudes for c in b.cycles]
    # an approximation's cycle (a frequency of its own) is no seed of it
    s = HarmonicSolver(two_blades, "locked")
    with pytest.raises(ModelError, match="locked route is seeded"):
        s.seed(type("Cycle", (), {"unknowns": np.zeros(2), "frequency": w})(), w, (7,))


def test_branches_follow_the_locked_cycle_across_its_band(two_blades):
    """``branches`` over 160-185 rpm (the band 164.18-180.09 rpm, a real multiplier): it
    drew no branch there and read both band edges as jumps up to a motion that grows,
    beside ``limit_cycles``' stable locked cycle at every speed inside. Oracle: the
    individual-blade Lagrange simulation's y amplitude at 175 rpm (2.526902 mm), read off
    the branch by linear interpolation (24 points: 5e-3; measured 2.9e-3); each point is
    the cycle ``limit_cycles`` finds at its speed from its own seeds (the branch's fixed 11
    harmonics against the raised count: 2e-4); the physics of a supercritical band: the
    branch's ends meet rest at the band's edges (the linear neutral points,
    ``unstable_bands``) and nothing jumps."""
    lo, hi = rad_s(160.0), rad_s(185.0)
    (band,) = gr.unstable_bands(two_blades, lo, hi).bands
    br = gr.branches(two_blades, lo, hi)
    assert br.success and not br.jumps
    (b,) = br.branches
    assert b.stable.all() and b.edges == (band.low, band.high)
    assert float(np.interp(rad_s(175.0), b.speed, b.amplitudes["y"])) == \
        pytest.approx(Y_175, rel=5e-3)
    for k in (3, 12, 20):
        (c,) = gr.limit_cycles(two_blades, float(b.speed[k])).cycles
        for name in ("x", "y"):
            assert b.amplitudes[name][k] == pytest.approx(c.amplitudes[name], rel=2e-4)


def test_simulate_from_rest_calls_the_locked_motion_periodic(two_blades):
    """``simulate`` from rest at 113.8 rpm said ``quasi_periodic`` (modulation 1.1e-6
    against its noise, 1e-6): its final window began while the transient still faded, 2.1e-6
    above the cycle, within 1e-8 of it after 60 of 1163 cycles. Oracle: harmonic balance's
    class and amplitudes of the same steady state (the locked cycle, periodic at the rotor
    speed; an independent method), and the physics: a motion at the rotor's frequency
    exactly (1e-9) is periodic."""
    (c,) = gr.limit_cycles(two_blades, rpm=113.8).cycles
    sim = gr.simulate(two_blades, rpm=113.8)
    assert not c.quasi_periodic and sim.status.code == "periodic"
    assert sim.frequency == pytest.approx(rad_s(113.8), rel=1e-9)
    assert sim.modulation < 1e-6
    for k in ("x", "y"):
        assert sim.amplitudes[k] == pytest.approx(c.amplitudes[k], rel=1e-4), k


def test_a_torus_branch_is_solved_again_where_its_count_is_short(two_blades):
    """The same rotor's torus at 266.4 rpm: the branch's fixed (7, 5) harmonics gave y 6 %
    high (2.831 against 2.670 mm; the outermost harmonics held 0.67 % of the fuselage's
    motion, a resonance of its two frequencies near 2:3), a spike in the report's branch.
    Oracle: ``simulate`` (an independent method) started on the raised count's cycle at
    that speed stays on it (50 s): the branch, read off by interpolation, within 1 % of it,
    and the branch says which points it solved again."""
    w = rad_s(266.4)
    br = gr.branches(two_blades, rad_s(265.5), rad_s(267.5))
    (b,) = [b for b in br.branches if b.speed.min() < w < b.speed.max()]
    assert "solved again with the harmonic count raised" in b.message
    (c,) = [c for c in gr.limit_cycles(two_blades, w).cycles if c.stable]
    sim = gr.simulate(two_blades, w, init=c.state, t_end=50.0)
    order = np.argsort(b.speed)
    on_branch = float(np.interp(w, b.speed[order], b.amplitudes["y"][order]))
    assert on_branch == pytest.approx(sim.amplitudes["y"], rel=1e-2)


def test_simulate_on_the_locked_cycle_near_the_band_edge_is_periodic(two_blades):
    """At 11.6806 rad/s (0.03 rad/s inside the 111.24 rpm band edge) ``simulate`` started
    on the locked cycle said ``quasi_periodic`` (modulation 1.4e-6): a transient fading in
    the window's first eighth, the window's halves spreading 1.4e-6 and 4.7e-7 (the
    review of s39). Oracle: harmonic balance's class of the same motion (periodic at the
    rotor speed) and its amplitudes."""
    w = 11.680592706636542
    (c,) = gr.limit_cycles(two_blades, w).cycles
    sim = gr.simulate(two_blades, w, init=c.state)
    assert sim.status.code == "periodic" and sim.modulation < 1e-6
    assert sim.amplitudes["x"] == pytest.approx(c.amplitudes["x"], rel=1e-4)


def test_without_stability_the_locked_cycle_is_an_answer(two_blades):
    """``limit_cycles(..., stability=False)`` at 175 rpm found the locked cycle and still
    ended FAILED with "no stable cycle of that period was found" (the review of s39): a
    cycle whose stability was not computed may bound the motion. Property of the contract:
    the answer is a success with the cycle (its amplitude the stable one's, the Lagrange
    oracle's 2.526902 mm) and no note; equivalent linearisation's note names the method
    that searches locked cycles."""
    res = gr.limit_cycles(two_blades, rpm=175.0, stability=False)
    assert res.success and not res.messages
    (c,) = res.cycles
    assert c.amplitudes["y"] == pytest.approx(Y_175, rel=3e-3)
    el = gr.limit_cycles(two_blades, rpm=175.0, method="el")
    assert not el.success and "method 'hb'" in " ".join(el.messages)
