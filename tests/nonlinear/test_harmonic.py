"""Harmonic balance of GroundModels: periodic (multiblade) and quasi-periodic (2-torus)
steady states, their stability and their branches.

Oracles and tolerance policy:

* two formulations of one physics: on the identical-blade ``hammond1974_hydraulic`` the
  periodic HB in multiblade coordinates and the 2-torus HB in individual-blade coordinates
  give the same cycle (frequency 1e-5, amplitudes 2e-4: each at its own converged harmonic
  count, measured 5e-5) and the same Floquet exponents (4e-3 relative, measured 2e-3: Hill
  at 7 harmonics; the torus' per revolution, Hill's per period);
* an independent method, single shooting of the multiblade equations
  (:func:`groundres.timedomain.orbits.periodic_orbits`: time integration,
  Floquet multipliers of the monodromy): frequency 1e-5 (measured 2e-6), amplitudes 3e-4
  (measured 1e-4 and 2.4e-4: the HB truncation at its 1e-3 amplitude tolerance), Hill's
  largest multiplier 1e-3 (measured 3e-4 and 4e-4 with 7 harmonics), the same stability,
  on Hammond's helicopter and
  on the paper's model at omega~ = 5 (an unstable and a stable cycle);
* the HB residual of the shooting orbit (an exact periodic solution of the ODE, sampled)
  is its Fourier truncation: below 5e-6 of the linear forces at 31 harmonics, falling by
  more than 5 per doubling of the count (measured 8: the ``k^-3`` decay of ``v|v|``);
* the simulation of the individual-blade equations (``simulate``, compiled kernel,
  another integrator): started on the failed-damper torus it stays on it (0.5 % of each
  displacement's amplitude over 3 s at (9, 7) harmonics, error falling with the count;
  1 % with a 5 % heavier blade, whose imbalance force at the rotor frequency brings the
  even harmonics and the mean into the basis, measured 0.7 %; 0.5 % with an elastomer,
  a law of displacement and velocity, on the failed blade, measured 0.12 %); a
  long simulation (300 s, a 75 s window) settles on the HB torus: its window's peaks are
  below the torus's (5e-4, the HB truncation) and within 0.4 % of them (measured 0.05 to
  0.25 %: a window meets the torus's peaks only approximately; 30 s fall 0.7 % short);
  started 3 % inside the paper model's
  unstable cycle it decays, 3 % outside it reaches the stable one (which HB labels unstable
  and stable);
* the unrestricted equations: where every blade law is odd and no imbalance forces the
  hub, the torus equations are equivariant under the rotor's half-turn with the lag signs
  changed, and Newton solves them on its invariant subspace; from the same start Newton on
  every coefficient reaches the same torus (1e-9), whose other half is zero (1e-12), and
  at a random point of the subspace the restricted residual and Jacobians are the full
  ones' rows and columns (1e-12);
* dense linear algebra: each harmonic group's condensation, which splits the eliminated
  coefficients by the operator's sparsity (on the failed-damper torus each blade's
  harmonics apart, blocks 2 x 2), is the Schur complement of the group's whole operator by
  one dense solve, with its derivatives in the frequency and the speed (1e-12);
* a closed form for the branch in a model parameter: every gear law quadratic and scaled by
  ``s``, the motion scales as ``1 / s`` exactly (``u -> u / s`` maps the equations onto
  themselves), so ``s x amplitude`` and the frequency stay constant (1e-8) along the branch;
  a speed branch's points are the steady states solved there directly (1e-7), and its fold
  is where the stability changes.
"""

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from groundres.errors import ModelError
from groundres.io.reader import example
from groundres.model.dampers import Elastomer, Quadratic
from groundres.model.elements import Element
from groundres.model.units import rad_s_to_rpm, rpm_to_rad_s
from groundres.numerics.harmonic_balance import harmonic_balance
from groundres.numerics.harmonic_equations import _schur, _Stack
from groundres.numerics.harmonic_system import HalfTurn
from groundres.nonlinear.equivalent import equivalent_cycles
from groundres.nonlinear.harmonic import HarmonicSolver, harmonic_cycle
from groundres.nonlinear.harmonic_cycles import harmonic_cycles
from groundres.nonlinear.branches import branches
from groundres.nonlinear.harmonic_branch import harmonic_branch
from groundres.nonlinear.harmonic_model import basis_for, ground_system, half_turn
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.timedomain.field import OrbitField
from groundres.timedomain.orbits import periodic_orbits
from groundres.timedomain.simulate import simulate


def ground_periodic_orbits(g, w):
    """The exact multiblade periodic orbits shot from each equivalent-linearisation cycle."""
    return periodic_orbits(g, w, seeds=limit_cycles(g, w, method="el").cycles,
                           method="multiblade")


def simulate_ground(g, w, *, init, multiblade=True, **options):
    return simulate(g, w, init=init, method="multiblade" if multiblade else "blades",
                    **options)

W260 = float(rpm_to_rad_s(260.0))


@pytest.fixture(scope="module")
def hydraulic():
    g = example("hammond1974_hydraulic")
    el = equivalent_cycles(g, W260)
    return g, el, harmonic_cycles(g, W260, cycles=el)


@pytest.fixture(scope="module")
def failed():
    g = example("hammond1974_failed")
    return g, equivalent_cycles(g, W260)


@pytest.fixture(scope="module")
def paper():
    g = example("tongue1984")
    el = equivalent_cycles(g, 5.0)
    return g, el, harmonic_cycles(g, 5.0, cycles=el)


def _init(g, y):
    """simulate's start from an individual-blade state vector (it takes one as it is)."""
    return np.asarray(y, dtype=float)


def test_multiblade_and_torus_formulations_give_one_cycle(hydraulic):
    g, el, periodic = hydraulic
    torus = harmonic_cycles(g, W260, cycles=el, route="torus")
    (a,), (b,) = periodic.cycles, torus.cycles
    assert a.route == "multiblade" and b.route == "torus" and a.harmonics_converged
    assert not a.quasi_periodic and not b.quasi_periodic     # a circular whirl in x, y
    assert b.frequency == pytest.approx(a.frequency, rel=1e-5)
    for c in ("x", "y"):
        assert b.body_amplitudes[c] == pytest.approx(a.body_amplitudes[c], rel=2e-4)
    assert b.lag_amplitudes == pytest.approx(a.lag_amplitudes, rel=2e-4)
    exp_a = np.sort(np.log(np.abs(a.multipliers)) / a.stability_period)[::-1][:3]
    exp_b = np.sort(np.log(np.abs(b.multipliers)) / b.stability_period)[::-1][:3]
    assert exp_b == pytest.approx(exp_a, rel=4e-3)
    assert a.stable and b.stable


def test_periodic_cycle_matches_shooting(hydraulic):
    g, el, hb = hydraulic
    (orbit,) = ground_periodic_orbits(g, W260).orbits
    (c,) = hb.cycles
    assert c.frequency == pytest.approx(orbit.frequency, rel=1e-5)
    for name in ("x", "y"):
        assert c.body_amplitudes[name] == pytest.approx(orbit.amplitudes[name], rel=3e-4)
    assert c.lag_amplitude == pytest.approx(orbit.lag_amplitude, rel=3e-4)
    assert c.max_multiplier == pytest.approx(orbit.max_multiplier, abs=1e-3)
    assert c.stable == orbit.stable


def test_hill_multipliers_of_the_blocks_the_orbit_leaves_at_rest(hydraulic, monkeypatch):
    """The gear dampers' whirl leaves the collective and differential lag at rest, and no
    law acts on them: their multipliers are exp(lambda T) of their roots at rest, which
    Hill's method now takes from those constant blocks directly, and the cycle's (the
    monodromy's, RK8 steps) holds too. Oracle: the roots of the linear multiblade equations
    (groundres.linear, another module), each within 1e-9 of a multiplier of both."""
    from groundres.linear.modes import modal_response

    g, _, hb = hydraulic
    (c,) = hb.cycles
    lin = modal_response(g, [W260])
    for name in ("collective lag", "differential lag"):
        mu = np.exp(lin.mode_root(name)[0] * c.stability_period)
        assert np.min(np.abs(c.multipliers - mu)) < 1e-9 * abs(mu), name
        assert np.min(np.abs(c.multipliers - np.conj(mu))) < 1e-9 * abs(mu), name
    import groundres.numerics.hill as hill

    calls, inner = [], hill._hill_eigen
    monkeypatch.setattr(hill, "_hill_eigen",
                        lambda hb_, q, w, h: calls.append(q.shape[-1]) or inner(hb_, q, w, h))
    again = hill.hill_multipliers(_solution(g, c), n_harmonics=7)
    assert calls == [4]                  # Hill's problem for the coupled block alone
    for name in ("collective lag", "differential lag"):
        mu = np.exp(lin.mode_root(name)[0] * c.stability_period)
        assert np.min(np.abs(again.multipliers - mu)) < 1e-9 * abs(mu), name
    # the cycle's multipliers are the monodromy's now: Hill's within its 5e-4 of shooting's
    assert again.max_modulus == pytest.approx(c.max_multiplier, abs=5e-4)


def _solution(g, cycle):
    """The HarmonicSolution of ``cycle`` (solved again from its own coefficients)."""
    solver = HarmonicSolver(g)
    x0, om = solver.seed(cycle, cycle.speed, cycle.harmonics)
    return solver.solve(cycle.speed, cycle.harmonics, x0, om)


def test_the_residual_of_the_shooting_orbit_is_its_truncation(hydraulic):
    g, el, hb = hydraulic
    (orbit,) = ground_periodic_orbits(g, W260).orbits
    fun = OrbitField(g, "multiblade").fun
    solver = HarmonicSolver(g)
    rel = []
    for h in (7, 15, 31):
        eq = solver.equations((h,))
        b = eq.system.basis
        t = np.arange(b.grid[0]) * orbit.period / b.grid[0]
        sol = solve_ivp(lambda _t, y: fun(y, W260), (0.0, t[-1]), orbit.y0, method="DOP853",
                        rtol=1e-13, atol=1e-16, t_eval=t)
        x = b.analysis(sol.y[:orbit.y0.size // 2])               # multiblade coordinates
        xn = x[list(eq.system.kept)].ravel()
        r, *_ = eq.evaluate(xn, [orbit.frequency], W260, jacobian=False, angles=(),
                            parameter=False)
        s = eq.condensed([orbit.frequency], W260)[0]
        rel.append(np.max(np.abs(r)) / np.max(np.abs(s @ xn)))
    # v|v| has Fourier coefficients ~ k^-3: the residual falls ~8x per doubling
    assert rel[2] < 5e-6 and rel[1] < rel[0] / 5 and rel[2] < rel[1] / 5


def test_torus_stays_with_a_simulation_of_the_failed_damper(failed):
    g, el = failed
    errors = []
    for h in ((5, 3), (9, 7)):
        c = harmonic_cycle(g, W260, el[0], harmonics=h, tol=None)
        assert c.success and c.quasi_periodic and c.route == "torus"
        sim = simulate_ground(g, W260, init=_init(g, c.time_history([0.0])[0]), t_end=3.0,
                              multiblade=False, rtol=1e-10, atol=1e-13)
        keep = sim.t <= 3.0
        ref = c.time_history(sim.t[keep])[:, :g.n_body + g.n_blades]
        got = sim.states[keep, :g.n_body + g.n_blades]
        errors.append(np.max(np.abs(got - ref).max(axis=0) / np.abs(ref).max(axis=0)))
    assert errors[1] < 5e-3 and errors[1] < errors[0] / 3


def test_a_blade_imbalance_forces_the_torus_and_a_simulation_follows(failed):
    g, el = failed
    blade = g.rotor.blades[1]
    heavy = g.with_rotor(g.rotor.with_blade(1, first_moment=1.05 * blade.first_moment))
    c = harmonic_cycle(heavy, W260, el[0], harmonics=(9, 7), tol=None, stability=False)
    assert c.success and c.basis.mean                # even harmonics: the forced response
    sim = simulate_ground(heavy, W260, init=_init(heavy, c.time_history([0.0])[0]),
                          t_end=3.0, multiblade=False, rtol=1e-10, atol=1e-13)
    keep = sim.t <= 3.0
    ref = c.time_history(sim.t[keep])[:, :heavy.n_body + heavy.n_blades]
    got = sim.states[keep, :heavy.n_body + heavy.n_blades]
    assert np.max(np.abs(got - ref).max(axis=0) / np.abs(ref).max(axis=0)) < 1e-2


def test_a_displacement_dependent_lag_law_and_a_simulation_agree(failed):
    """An elastomer (stiffness and loss from a test table, a function of x and v) on the
    failed blade, seeded by the failed-damper torus (a HarmonicCycle seed)."""
    g, el = failed
    law = Elastomer(amplitudes=(0.01, 0.1, 0.3), storage=(3e3, 2e3, 1e3),
                    loss=(1e3, 1.5e3, 2e3), frequency=8.0)
    soft = g.with_elements(g.elements + (Element(law=law, at="lag", blade=0),))
    seed = harmonic_cycle(g, W260, el[0], harmonics=(9, 7), tol=None, stability=False)
    c = harmonic_cycle(soft, W260, seed, tol=None, stability=False)
    assert c.success and c.harmonics == (9, 7)
    assert c.body_amplitudes["y"] < 0.6 * seed.body_amplitudes["y"]
    sim = simulate_ground(soft, W260, init=_init(soft, c.time_history([0.0])[0]), t_end=3.0,
                          multiblade=False, rtol=1e-10, atol=1e-13)
    keep = sim.t <= 3.0
    ref = c.time_history(sim.t[keep])[:, :soft.n_body + soft.n_blades]
    got = sim.states[keep, :soft.n_body + soft.n_blades]
    assert np.max(np.abs(got - ref).max(axis=0) / np.abs(ref).max(axis=0)) < 5e-3


def _group_operator(grp, omega, speed, angles, parameter):
    """One group's operator alone (a stack of one)."""
    lin, dl, dlp, force, dforce = _Stack([grp], [0]).operator(omega, speed, angles, parameter)
    return lin[0], [d[0] for d in dl], dlp[0], force[0], dforce[0]


def test_the_block_condensation_is_the_dense_schur_complement(failed):
    g, _ = failed
    eq = HarmonicSolver(g).equations((7, 5))
    omega, speed = np.array([19.2, W260]), W260
    for grp in eq.groups:
        assert max(b.shape[1] for b in grp.blocks) == 2
        lin, dl, dlp, force, dforce = _group_operator(grp, omega, speed, (0,), True)
        k = grp.n_keep
        zero = np.zeros_like(force)
        out = _schur(k, grp.blocks, lin[None], [d[None] for d in dl + [dlp]], force[None],
                     [zero[None], dforce[None]])                     # one group's stack
        s_, b_ = out[0][0], out[2][0]
        ds, db = [d[0] for d in out[1]], [d[0] for d in out[3]]
        inv = np.linalg.inv(lin[k:, k:])
        dense = lin[:k, :k] - lin[:k, k:] @ inv @ lin[k:, :k]
        scale = np.abs(dense).max()
        np.testing.assert_allclose(s_, dense, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(b_, force[:k] - lin[:k, k:] @ inv @ force[k:], rtol=0,
                                   atol=1e-12 * max(np.abs(force).max(), 1e-300))
        for d, d_s, d_b, df in zip(dl + [dlp], ds, db, [zero, dforce]):
            # d(A - B C^-1 D) = dA - dB C^-1 D - B C^-1 dD + B C^-1 dC C^-1 D
            ref = d[:k, :k] - d[:k, k:] @ inv @ lin[k:, :k] - lin[:k, k:] @ inv @ d[k:, :k] \
                + lin[:k, k:] @ inv @ d[k:, k:] @ inv @ lin[k:, :k]
            np.testing.assert_allclose(d_s, ref, rtol=0, atol=1e-12 * max(np.abs(ref).max(),
                                                                            scale))
            ref_b = df[:k] - d[:k, k:] @ inv @ force[k:] + lin[:k, k:] @ inv @ d[k:, k:] @ \
                inv @ force[k:] - lin[:k, k:] @ inv @ df[k:]
            np.testing.assert_allclose(d_b, ref_b, rtol=0, atol=1e-12 * max(
                np.abs(ref_b).max(), np.abs(force).max(), 1e-300))


def test_the_stacked_condensation_is_each_groups_dense_schur_complement(hydraulic):
    """The multiblade (7,) equations condense their four groups of one structure as one
    stack: the assembled S and b (and their derivatives in the frequency and the speed)
    are, group by group, the dense Schur complement of that group's whole operator (one
    dense solve per group, the oracle of the test above)."""
    g, _, _ = hydraulic
    eq = HarmonicSolver(g).equations((7,))
    assert any(len(st.indices) > 1 for st in eq._stacks)
    omega, speed = np.array([18.8]), W260
    s, ds, bc, dbc, _ = eq.condensed(omega, speed, (0,), True)
    for grp in eq.groups:
        lin, dl, dlp, force, _ = _group_operator(grp, omega, speed, (0,), True)
        k, t = grp.n_keep, grp.target
        inv = np.linalg.inv(lin[k:, k:])
        dense = lin[:k, :k] - lin[:k, k:] @ inv @ lin[k:, :k]
        scale = np.abs(dense).max()
        np.testing.assert_allclose(s[np.ix_(t, t)], dense, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(bc[t], force[:k] - lin[:k, k:] @ inv @ force[k:],
                                   rtol=0, atol=1e-12 * max(np.abs(force).max(), 1e-300))
        d = dl[0]
        ref = d[:k, :k] - d[:k, k:] @ inv @ lin[k:, :k] - lin[:k, k:] @ inv @ d[k:, :k] \
            + lin[:k, k:] @ inv @ d[k:, k:] @ inv @ lin[k:, :k]
        np.testing.assert_allclose(ds[0][np.ix_(t, t)], ref, rtol=0,
                                   atol=1e-12 * max(np.abs(ref).max(), scale))


def test_the_half_turn_solve_is_the_full_solve(failed):
    """Newton on the half-turn's invariant subspace (fuselage: even k_2, blades: odd k_2)
    against Newton on every coefficient from the same start: the same torus, and the
    full solve's other half is zero (the physics' symmetry, not imposed there)."""
    g, el = failed
    s = HarmonicSolver(g)
    h = (7, 5)
    x0, om0 = s.seed(el[0], W260, h)
    full, half = s.equations(h), s.equations(h, x0)
    assert full.system.symmetry is None and half.system.symmetry is not None
    assert half.size <= full.size // 2                # fuselage: even k_2 of -5..5
    a = harmonic_balance(full.system, x0, om0, free=(0,), parameter=W260, equations=full)
    b = harmonic_balance(half.system, x0, om0, free=(0,), parameter=W260, equations=half)
    assert a.success and b.success
    scale = np.abs(a.coefficients).max()
    np.testing.assert_allclose(b.coefficients, a.coefficients, rtol=0, atol=1e-9 * scale)
    assert b.frequencies == pytest.approx(a.frequencies, rel=1e-12)
    outside = ~half.system.symmetry.mask(a.basis)
    assert np.abs(a.coefficients[outside]).max() < 1e-12 * scale


def test_the_half_turn_equations_are_the_full_ones_on_its_subspace(failed):
    """At a random point of the subspace the restricted residual and Jacobians (the
    Galerkin blocks built per harmonic class, the derivative as a column operation) are
    the full equations' rows and columns, and the full residual has no other rows (the
    equations are equivariant)."""
    g, el = failed
    s = HarmonicSolver(g)
    h = (5, 3)
    x0, om0 = s.seed(el[0], W260, h)
    full, half = s.equations(h), s.equations(h, x0)
    mask = half.system.symmetry.mask(full.system.basis)[list(full.system.kept)].ravel()
    rng = np.random.default_rng(3)
    x = np.where(mask, rng.normal(scale=np.abs(x0).max(), size=mask.size), 0.0)
    om = np.array([om0[0] * 1.01, W260])
    rf, jf, dwf, dpf = full.evaluate(x, om, W260)
    rh, jh, dwh, dph = half.evaluate(x[mask], om, W260)
    scale = np.abs(rf).max()
    np.testing.assert_allclose(rh, rf[mask], rtol=0, atol=1e-12 * scale)
    assert np.abs(rf[~mask]).max() < 1e-12 * scale
    np.testing.assert_allclose(jh, jf[np.ix_(mask, mask)], rtol=0,
                               atol=1e-12 * np.abs(jf).max())
    np.testing.assert_allclose(dwh, dwf[:, mask], rtol=0, atol=1e-12 * np.abs(dwf).max())
    np.testing.assert_allclose(dph, dpf[mask], rtol=0, atol=1e-12 * np.abs(dpf).max())


def test_a_blade_imbalance_breaks_the_half_turn(failed):
    """The heavier blade's hub force at the rotor frequency (odd k_2 on the fuselage) is
    not equivariant: the coefficients' check refuses the symmetry, the linear part keeps it."""
    g, _ = failed
    blade = g.rotor.blades[1]
    heavy = g.with_rotor(g.rotor.with_blade(1, first_moment=1.05 * blade.first_moment))
    basis = basis_for(heavy, "torus", (5, 3))
    system = ground_system(heavy, basis, "torus")
    turn = HalfTurn(1, half_turn(g, "torus").signs)
    assert half_turn(heavy, "torus") is None and half_turn(g, "multiblade") is None
    assert turn.holds(system.linear, (), basis.grid)
    assert not turn.holds(system.linear, system.forcing, basis.grid)
    assert ground_system(heavy, basis, "torus", symmetric=True).symmetry is None


def test_lag_dampers_alone_find_their_torus_and_a_simulation_stays_on_it():
    """Nonlinear lag dampers and no gear law: the Newton unknowns are the blades', whose
    (1, 0) harmonic the symmetry makes zero, so the phase is fixed on a (1, +-1) one (the
    old choice, (1, 0), left the phase free and the steps stalled at 220 and 260 rpm). The
    individual-blade simulation started on the torus stays on it (2e-3 over 3 s at (9, 7),
    measured 1.6e-4) and simulate's defaults reach its amplitudes (1e-4, measured 2e-6)."""
    g = example("hammond1974_lagdampers")
    g = g.with_elements((Element(law=Quadratic(g=2e4), at="lag"),))
    for rpm in (220.0, 260.0):
        (c,) = harmonic_cycles(g, float(rpm_to_rad_s(rpm))).cycles
        assert c.success and c.harmonics_converged and c.stable and c.quasi_periodic
    sim = simulate_ground(g, W260, init=_init(g, c.time_history([0.0])[0]), t_end=3.0,
                          multiblade=False, rtol=1e-10, atol=1e-13)
    n = g.n_body + g.n_blades
    keep = sim.t <= 3.0
    ref = c.time_history(sim.t[keep])[:, :n]
    got = sim.states[keep, :n]
    assert np.max(np.abs(got - ref).max(axis=0) / np.abs(ref).max(axis=0)) < 2e-3
    free = simulate(g, W260)
    for name in ("x", "y"):
        assert free.amplitudes[name] == pytest.approx(c.body_amplitudes[name], rel=1e-4)


def test_failed_damper_amplitudes_match_a_long_simulation(failed):
    g, el = failed
    (c,) = harmonic_cycles(g, W260, cycles=el).cycles
    assert c.harmonics_converged and c.harmonic_change < 1e-3 and c.stable
    assert len(c.history) >= 2 and c.history[-1][0] == c.harmonics
    sim = simulate_ground(g, W260, init=_init(g, c.time_history([0.0])[0]), t_end=300.0,
                          multiblade=False, rtol=1e-10, atol=1e-13)
    assert sim.status.code == "quasi_periodic"
    # the window's peaks are points of the torus: below its peaks, and approaching them
    got = np.array([c.body_amplitudes["x"], c.body_amplitudes["y"], *c.lag_amplitudes])
    seen = np.array([sim.amplitudes["x"], sim.amplitudes["y"], *sim.lag_amplitudes])
    assert np.all(seen <= got * (1 + 5e-4)) and np.all(seen >= got * (1 - 4e-3))
    assert c.frequency == pytest.approx(sim.frequency, rel=1e-3)


def test_unstable_cycle_is_unstable_and_a_simulation_leaves_it(paper):
    g, el, hb = paper
    small, big = hb.cycles
    shoot_small, shoot_big = ground_periodic_orbits(g, 5.0).orbits
    assert not small.stable and big.stable
    assert small.max_multiplier == pytest.approx(shoot_small.max_multiplier, abs=1e-3)
    assert big.max_multiplier == pytest.approx(shoot_big.max_multiplier, abs=1e-3)
    torus = harmonic_cycles(g, 5.0, cycles=el, route="torus")
    assert [c.stable for c in torus.cycles] == [False, True]
    y0 = small.time_history([0.0])[0]
    for factor, settles_at in ((0.97, None), (1.03, big.body_amplitudes["x"])):
        sim = simulate_ground(g, 5.0, init=_init(g, factor * y0))
        if settles_at is None:
            assert sim.status.code == "decayed"
        else:
            assert sim.status.code == "periodic"
            assert sim.amplitudes["x"] == pytest.approx(settles_at, rel=1e-3)


def test_speed_branch_points_and_fold(paper):
    g, _, hb = paper
    _, big = hb.cycles
    br = harmonic_branch(g, big, 3.0, 5.0, ds_max=0.25, direction=-1)
    assert br.success and len(br) > 8
    (fold,) = br.folds
    value, at_fold = fold
    assert 3.0 < value < 3.5 and abs(at_fold.max_multiplier - 1.0) < 2e-3
    (flip,) = br.stability_changes
    assert min(br.values[flip], br.values[flip + 1]) >= value - 1e-9
    assert br.stable[0] and not br.stable[-1]         # from the big cycle round to the small
    solver = HarmonicSolver(g)
    for i in (3, len(br) - 3):
        c = br.cycles[i]
        direct = harmonic_cycle(g, br.values[i], c, tol=None, stability=False, solver=solver)
        assert direct.body_amplitudes["x"] == pytest.approx(c.body_amplitudes["x"], rel=1e-7)


def test_branch_in_a_model_parameter_follows_the_scaling_law(hydraulic):
    g, el, _ = hydraulic
    start = harmonic_cycle(g, W260, el[0], harmonics=5, tol=None, stability=False)
    laws = [e.law.g for e in g.elements]

    def model_at(s):
        return g.with_elements(tuple(dataclasses.replace(e, law=Quadratic(g=s * law))
                                     for e, law in zip(g.elements, laws)))

    assert all(isinstance(e.law, Quadratic) for e in g.elements)
    br = harmonic_branch(model_at(1.0), start, 0.7, 1.5, model_at=model_at, value=1.0,
                         ds_max=0.4, stability=False)
    assert br.success and br.values.min() == pytest.approx(0.7) and \
        br.values.max() == pytest.approx(1.5)
    scaled = br.values * br.amplitudes("y")
    assert scaled == pytest.approx(scaled[0], rel=1e-8)
    assert br.frequencies == pytest.approx(start.frequency, rel=1e-8)


def test_bad_input_is_refused(hydraulic):
    g, el, hb = hydraulic
    with pytest.raises(ModelError, match="no nonlinear element"):
        harmonic_cycles(g.with_elements(()), W260, seeds=[])
    with pytest.raises(ModelError, match="route 'multiblade' needs"):
        harmonic_cycles(g.with_elements(g.elements + (Element(law=Quadratic(1.0), at="lag"),)),
                        W260, seeds=[], route="multiblade")
    with pytest.raises(ModelError, match="speed must be in"):
        harmonic_cycles(g, -1.0, seeds=[])
    with pytest.raises(ModelError, match="hi must be greater"):
        harmonic_branch(g, hb[0], 30.0, 20.0)
    with pytest.raises(ModelError, match="route 'multiblade' against 'torus'"):
        harmonic_cycle(g, W260, hb[0], route="torus")
    with pytest.raises(ModelError, match="EquivalentCycle or a HarmonicCycle"):
        harmonic_cycle(g, W260, (1.0, 2.0))


def test_no_stable_cycle_above_an_unstable_rest_is_said_and_a_simulation_diverges():
    """Blade 1's damper failed and the others' only nonlinear law quadratic: at 260 rpm
    the rest state is unstable and no cycle bounds the motion (the individual-blade
    simulation diverges); lco says so in a note rather than an empty table alone. At 200
    rpm a stable torus exists (simulate's defaults reach its amplitudes, 1e-3) and no note.
    A cycle beyond the equations' small lag angles is noted too."""
    g = example("hammond1974_lagdampers").with_parameters(
        hydraulic_coefficient=0.0, lag_dampers=[0.0, 1500.0, 1500.0, 1500.0],
        lag_dampers_quadratic=[0.0, 2e4, 2e4, 2e4])
    res = limit_cycles(g, W260)
    assert res.success and not res.cycles
    (note,) = [m for m in res.messages if "rest state is unstable" in m]
    assert note.startswith("at 27.2271 rad/s")
    assert limit_cycles(g, W260, method="el").messages == (note,)
    assert simulate(g, W260).status.code == "diverged"
    w = float(rpm_to_rad_s(200.0))
    low = limit_cycles(g, w)
    (c,) = low.cycles
    assert c.stable and not any("rest state" in m for m in low.messages)
    sim = simulate(g, w)
    for name in ("x", "y"):
        assert sim.amplitudes[name] == pytest.approx(c.amplitudes[name], rel=1e-3)
    # at 320 rpm the unstable cycle swings the undamped blade through 285 deg: a note names
    # it as beyond the equations' small lag angles (none at 200 rpm, 2.4 deg)
    high = limit_cycles(g, float(rpm_to_rad_s(320.0)))
    big = max(high.cycles, key=lambda c: c.lag_amplitude)
    assert not big.stable and np.degrees(big.lag_amplitude) > 200.0
    (note,) = [m for m in high.messages if "small lag angles" in m]
    assert f"{np.degrees(big.lag_amplitude):.3g} deg" in note
    assert not any("small lag angles" in m for m in low.messages)


def test_branches_born_at_the_band_edges_that_end_inside_it_are_found():
    """The same model (blade 1's damper failed, quadratic lag dampers on the others): the
    branch from each band edge ends at a fold inside the band (240 and 294 rpm) with no
    stable state beyond it, so neither passes the band's centre, where the continuation
    used to start only (and found nothing: "no stable limit cycle on the range"). The
    branches hold the steady states solved directly at 200 and 320 rpm (2 %: the branch's
    fixed (7, 5) harmonics against the converged count), and past each fold the motion
    grows: a jump to infinity (the simulation between the folds diverges, previous test)."""
    g = example("hammond1974_lagdampers").with_parameters(
        hydraulic_coefficient=0.0, lag_dampers=[0.0, 1500.0, 1500.0, 1500.0],
        lag_dampers_quadratic=[0.0, 2e4, 2e4, 2e4])
    br = branches(g)
    assert br.success
    for rpm in (200.0, 320.0):
        w = float(rpm_to_rad_s(rpm))
        (direct,) = [c for c in limit_cycles(g, w).cycles if c.stable]
        near = [float(np.interp(w, *_sorted(b.speed[b.stable], b.amplitudes["x"][b.stable])))
                for b in br.branches if b.stable.any() and
                b.speed[b.stable].min() <= w <= b.speed[b.stable].max()]
        assert near and min(abs(x / direct.amplitudes["x"] - 1.0) for x in near) < 0.02
    grows = sorted((float(rad_s_to_rpm(j.speed)), j.direction) for j in br.jumps
                   if j.to_amplitude == np.inf)
    assert len(grows) == 2
    assert 235.0 < grows[0][0] < 245.0 and grows[0][1] == "increasing"
    assert 290.0 < grows[1][0] < 300.0 and grows[1][1] == "decreasing"


def _sorted(x, y):
    order = np.argsort(x)
    return x[order], y[order]


def test_torus_multipliers_are_continuous_along_a_branch(failed):
    """A multiplier moves continuously with the rotor speed (the physics: the torus and its
    linearisation do). At 309.4, 309.93 and 310.42 rpm on the failed damper's stable branch
    the (7, 5) truncation's curve eigenproblem gave 0.9944, then a spurious 1.0035 (an
    unstable label on a stable branch, drawn in the report), then 0.9951; the largest
    multiplier must lie between its neighbours', and the three must be stable."""
    g, _ = failed
    solver = HarmonicSolver(g)
    tops = []
    for rpm in (309.4, 309.93, 310.42):
        w = float(rpm_to_rad_s(rpm))
        seed = max(equivalent_cycles(g, w), key=lambda c: c.scale)      # the stable one
        c = harmonic_cycle(g, w, seed, harmonics=(7, 5), tol=None, solver=solver)
        assert c.success
        tops.append((c.max_multiplier, c.stable))
    (a, sa), (b, sb), (c, sc) = tops
    assert sa and sb and sc
    assert min(a, c) - 1e-3 <= b <= max(a, c) + 1e-3


def test_torus_stability_changes_only_at_the_fold_past_large_lag():
    """Blade 1 failed, quadratic lag dampers on the others: the stable torus branch folds
    at 240.16 rpm and returns unstable (a saddle-node: one multiplier through +1, the
    stability changes at the fold and nowhere else on the traced piece). Past the fold, at
    54-57 deg of lag, the (7, 5) curve eigenproblem's central selection took two heavily
    damped eigenpairs and left out the pair near 1 (trivial multiplier 0.42, 'stable'
    between unstable neighbours, at 2 of 134 points from 236 rpm); the oracle: the fold as
    the only change, at the largest speed of the traced piece."""
    g = example("hammond1974_lagdampers").with_parameters(
        lag_dampers=[0.0, 1500.0, 1500.0, 1500.0],
        lag_dampers_quadratic=[0.0, 2e4, 2e4, 2e4], hydraulic_coefficient=0.0)
    w0, w1 = (float(rpm_to_rad_s(r)) for r in (236.0, 240.5))
    start = harmonic_cycles(g, w0, harmonics=(7, 5), tol=None).cycles[0]
    assert start.stable
    br = harmonic_branch(g, start, w0, w1, direction=1, max_lag=np.radians(90.0))
    stable = np.array([c.stable for c in br.cycles])
    fold = int(np.argmax(br.values))
    assert rad_s_to_rpm(br.values[fold]) == pytest.approx(240.16, abs=0.01)
    (change,) = np.flatnonzero(np.diff(stable.astype(int)))
    assert abs(change - fold) <= 3
    assert stable[:change + 1].all() and not stable[change + 1:].any()
    lag = np.degrees([c.lag_amplitude for c in br.cycles])
    assert lag[-1] > 60.0                      # the piece reaches past 57 deg


@pytest.mark.parametrize("name, keys, harmonics", [
    ("hammond1974_hydraulic", {"lag_damper_N_m_s_per_rad": 3500.0,
                               "gear_damping_N_s_per_m": 4800.0}, (11,)),
    ("hammond1974_failed", {"fuselage_mass_kg": 8200.0,
                            "gear_stiffness_N_per_m": 1.2e6}, (7, 5))])
def test_equations_rebound_to_another_sample_are_a_fresh_build(name, keys, harmonics):
    """An uncertainty study's sample reuses the reference model's equation structure with
    its own numbers (``HarmonicSolver(template=...)``). Oracle: the equations built from
    scratch for the sample; residual and every Jacobian agree bit for bit, and the solved
    cycle is the same."""
    from groundres.identify.model_link import model_with
    from groundres.nonlinear.harmonic import HarmonicSolver
    from groundres.nonlinear.harmonic_cycles import harmonic_cycles

    base, other = example(name), model_with(name, keys)
    template = HarmonicSolver(base)
    w = float(rpm_to_rad_s(260.0))
    harmonic_cycles(base, w, harmonics=harmonics, tol=None, solver=template)
    fresh, shared = HarmonicSolver(other), HarmonicSolver(other, template=template)
    for sym in (False, True):
        coefficients = None
        if sym:       # a start in the half-turn's invariant subspace selects its equations
            coefficients = harmonic_cycles(base, w, harmonics=harmonics, tol=None,
                                           solver=template).cycles[0].coefficients
        a = fresh.equations(harmonics, coefficients)
        b = shared.equations(harmonics, coefficients)
        assert b.groups[0].order is template.equations(harmonics, coefficients).groups[0].order
        rng = np.random.default_rng(1)
        x = 1e-3 * rng.standard_normal(a.size)
        om = np.array([17.0, w][:a.system.basis.dimension])
        for u, v in zip(a.evaluate(x, om, w), b.evaluate(x, om, w)):
            assert np.array_equal(u, v)
    c1 = harmonic_cycles(other, w, harmonics=harmonics, tol=None, solver=fresh).cycles
    c2 = harmonic_cycles(other, w, harmonics=harmonics, tol=None, solver=shared).cycles
    assert len(c1) == len(c2) > 0
    for p, q in zip(c1, c2):
        assert np.array_equal(p.coefficients, q.coefficients) and p.stable == q.stable


def test_both_cycles_of_a_fold_pair_past_the_approximations_fold_are_found():
    """hammond1974_failed at 32.8 rad/s: equivalent linearisation's fold pair ends at about
    32.76, the exact one at 32.82 (its branch's fold); limit_cycles found no cycle at
    32.76-32.815 (a new-user review, against branches). Now the approximation's near miss
    there seeds one solve and the fold's continuation gives the other. Oracles: the stable
    one is where a simulation started on it stays (quasi-periodic, 1 %); the unstable one
    lies below it and above rest, and the pair is the default range's branch at 32.8 (its
    two crossings there, at the branch's first harmonic count: 2 %)."""
    g = example("hammond1974_failed")
    w = 32.8
    assert equivalent_cycles(g, w).cycles == () and equivalent_cycles(g, w).near_misses
    res = limit_cycles(g, w)
    assert res.success and len(res.cycles) == 2
    low, high = sorted(res.cycles, key=lambda c: c.amplitudes["x"])
    assert not low.stable and high.stable
    sim = simulate(g, w, init=high.state, t_end=300.0)
    assert sim.status == "quasi_periodic"
    for c in ("x", "y"):
        assert sim.amplitudes[c] == pytest.approx(high.amplitudes[c], rel=1e-2)
    br = branches(g).branches[0]
    v, x = br.speed, br.amplitude
    cross = [x[i] + (w - v[i]) / (v[i + 1] - v[i]) * (x[i + 1] - x[i])
             for i in range(v.size - 1) if (v[i] - w) * (v[i + 1] - w) < 0]
    assert len(cross) == 2
    assert sorted(cross) == pytest.approx([low.amplitude, high.amplitude], rel=2e-2)


@pytest.mark.parametrize("rpm", [200.0, 300.0])
def test_periodic_multipliers_match_shootings_to_1e4(rpm):
    """A periodic cycle's multipliers are the monodromy's of its variational equations
    (RK8 steps over one period): within 1e-4 of single shooting's largest (an independent
    method: the exact orbit of the ODE and its monodromy by the integrator), where Hill's
    method with 7 harmonics was 2e-4 to 3e-4 off (0.920503 against 0.920710 at 300 rpm)."""
    g = example("hammond1974_hydraulic")
    w = float(rpm_to_rad_s(rpm))
    (c,) = limit_cycles(g, w).cycles
    (orbit,) = ground_periodic_orbits(g, w).orbits
    assert c.details["max_multiplier"] == pytest.approx(orbit.max_multiplier, abs=1e-4)
    assert c.stable == orbit.stable


def test_the_torus_just_inside_a_band_edge_is_found_from_a_larger_start():
    """hammond1974_failed at 210.6 rpm, 0.2 rpm inside its band: equivalent linearisation
    gives 0.55 mm in x where the torus has 0.85 mm, Newton stalled from it and limit_cycles
    FAILED with no cycle, where a stable torus exists (an independent DOP853 simulation of
    separately derived equations settles on x 0.8517 mm, y 1.946 mm; a review). The solve
    is retried from larger starts. Oracle: the branch continued in speed from the torus at
    210.8 rpm (reached from its seed directly), interpolated at 210.6: to 1e-4; and the
    simulation's amplitudes to 0.5 %."""
    g = example("hammond1974_failed")
    w8, w6 = (float(rpm_to_rad_s(r)) for r in (210.8, 210.6))
    (start,) = harmonic_cycles(g, w8, harmonics=(5, 3), tol=None).cycles
    br = harmonic_branch(g, start, w6 - 0.002, w8, direction=-1, stability=False)
    order = np.argsort(br.values)
    x_branch = np.interp(w6, br.values[order],
                         np.array([c.body_amplitudes["x"] for c in br.cycles])[order])
    (c,) = harmonic_cycles(g, w6, harmonics=(5, 3), tol=None).cycles
    assert c.body_amplitudes["x"] == pytest.approx(x_branch, rel=1e-4)
    (cycle,) = limit_cycles(g, rpm=210.6).cycles
    assert cycle.stable and cycle.quasi_periodic
    assert cycle.amplitudes["x"] == pytest.approx(0.8517e-3, rel=5e-3)
    assert cycle.amplitudes["y"] == pytest.approx(1.946e-3, rel=5e-3)


def test_a_stiff_orbit_falls_back_to_hills_method(hydraulic, monkeypatch):
    """The monodromy takes at most 4096 steps a period (its stage matrices' memory); an
    orbit that needs more is answered by Hill's method, which has no step. Oracle: Hill's
    own multipliers of that solution, called directly."""
    import groundres.numerics.hill as hill

    g, _, hb = hydraulic
    (c,) = hb.cycles
    sol = _solution(g, c)
    monkeypatch.setattr(hill, "_FIRST_STEPS", 16)       # this orbit needs about 42
    monkeypatch.setattr(hill, "_MAX_STEPS", 20)         # and is "stiff" now
    res = hill.monodromy_multipliers(sol)
    ref = hill.hill_multipliers(sol, n_harmonics=7)
    assert np.array_equal(np.abs(res.multipliers), np.abs(ref.multipliers))


def test_a_harmonic_count_is_checked_for_its_route():
    """Oracle: the route's own bounds (START, LARGEST: the counts the raising stays within)
    and the command line's N -> (N, N - 2) on a torus. Before: ``harmonics=10**6`` built a
    basis until memory ran out, 0 and -3 were refused as ``n_harmonics``, True was taken as
    1, (5, 3) on the multiblade route used 5 silently, and one count on the torus route was
    an IndexError when the count was raised."""
    from groundres import ModelError, example, limit_cycles
    from groundres.nonlinear.harmonic import LARGEST, harmonic_counts
    from groundres.nonlinear.harmonic_model import MULTIBLADE, TORUS

    for bad, match in ((10 ** 6, "at most 41"), (0, "at least 1"), (-3, "at least 1"),
                       (True, "integer count"), ((5, 3), "one count"), (2.5, "integer")):
        with pytest.raises(ModelError, match=match):
            harmonic_counts(bad, MULTIBLADE)
    with pytest.raises(ModelError, match=r"at most \(15, 13\)"):
        harmonic_counts((99, 3), TORUS)
    assert harmonic_counts(7, TORUS) == (7, 5) and harmonic_counts(1, TORUS) == (1, 1)
    assert harmonic_counts(LARGEST[TORUS], TORUS) == LARGEST[TORUS]
    failed = example("hammond1974_failed")
    res = limit_cycles(failed, 26.0, method="hb", harmonics=7, tol=None)
    assert res.success and [c.details["harmonics"] for c in res.cycles] == [[7, 5]]
    with pytest.raises(ModelError, match="harmonics"):
        limit_cycles(example("hammond1974_hydraulic"), 26.0, method="hb", harmonics=10 ** 6)
