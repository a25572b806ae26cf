"""Exact periodic orbits of Eqs. (21)-(23): shooting, Floquet multipliers, continuation.

Oracles and tolerance policy
----------------------------
* Independent integrator: the shot orbit (in the paper's coordinates, scipy), integrated
  over several periods by the package's compiled DOP853 on the model's multiblade
  equations (:mod:`groundres.numerics.integrate`, another assembly, no Newton, no
  variational equations), returns to its start to 1e-7 relative (shooting at
  rtol 1e-11, Newton tolerance 1e-9).
* Independent method for stable *and* unstable orbits: a multi-harmonic balance
  written in this module (alternating frequency/time, 11 and 21 harmonics,
  scipy ``root``) converges to the shot orbit: first harmonic within 1e-4
  (measured 1.2e-7 small cycle, 1.4e-5 large), frequency within 1e-5, no even
  harmonics (half-wave symmetry), third harmonic matching.
* Theory of autonomous systems: one Floquet multiplier is exactly 1 (to 1e-7).
* Liouville's formula: ``det Phi(T) = exp(int_0^T tr J dt)``, the product of all
  multipliers, with the trace integrated from a dense sampling of the orbit
  (trapezoid rule on 4,000 points: relative error below 1e-5), on the small
  cycle (the large one's determinant, ~1e-34, is below rounding).
* Hopf limit (a convergence property): approaching the linear stability
  boundary omega2 (root of the critical eigenvalue's real part, computed here
  from the state matrix) along the unstable branch, the orbit's amplitude -> 0,
  its frequency -> the neutral eigenfrequency and its unstable multiplier -> 1
  (both offsets ~ sqrt(omega - omega2), measured). The DF amplitude error stays
  below 1% there (measured 0.2-0.4%; it does not vanish as fast as the
  amplitude: near omega2 the amplitude is very sensitive to the frequency).
* Fold: at a fold of the branch in omega~ one real multiplier passes through 1,
  so Floquet stability must change across a fold found by the continuation,
  and the fold speed must be the extreme omega~ of the traced points.
* Junction: the exact branches are joined at nb~ = 0.033 and separate at 0.036,
  where the DF (which joins at 0.0365) has no gap, i.e. the DF cycle exists at
  omega~ = 2.5 while the exact continuation folds back before it.
The models are explicit (not the built-in example, whose values may change).
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from groundres.errors import ModelError
from groundres.io.reader import example
from groundres.model.ground import GroundModel
from groundres.model.multiblade import mck, state_matrix
from groundres.model.paper_form import PaperForm
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.nonlinear.polynomial import polynomial_cycles
from groundres.timedomain.equations import ground_multiblade_params, mbc_params
from groundres.timedomain.kernel import integrate
from groundres.timedomain.orbit_branches import OrbitBranch, branches_joined, orbit_branch
from groundres.timedomain.field import OrbitField
from groundres.timedomain.orbits import periodic_orbits

PAPER = PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04)
MODEL = GroundModel.from_paper(PAPER)
FOLDED = GroundModel.from_paper(PAPER.with_(nb=0.12))   # triple-valued near 2.1


@pytest.fixture(scope="module")
def orbits():
    return periodic_orbits(MODEL, 3.0).orbits


def test_orbit_returns_to_start_with_independent_integrator(orbits):
    # the orbits are shot in the paper's coordinates (scipy); the compiled kernel
    # integrates the model's multiblade equations (another assembly)
    assert len(orbits) == 2
    for orb in orbits:
        assert orb.success, orb.message and orb.method == "paper"
        res = integrate(ground_multiblade_params(MODEL, 3.0), orb.y0, (0.0, 5 * orb.period),
                        rtol=1e-11, atol=1e-13)
        scale = np.abs(orb.y0).max()
        assert np.abs(res.y_final - orb.y0).max() < 1e-7 * scale


def test_trivial_multiplier_is_one_and_stability_split(orbits):
    small, large = orbits
    for orb in orbits:
        assert abs(orb.trivial_multiplier - 1.0) < 1e-7
        assert orb.multipliers.shape == (5,)
    assert not small.stable and small.max_multiplier > 1.01
    assert large.stable and large.max_multiplier < 0.99


def test_liouville_formula(orbits):
    # Only where det Phi is resolvable in double precision: the large cycle's
    # determinant (~1e-34) sits far below the rounding of its O(1) entries.
    fld = OrbitField(MODEL, "paper")
    fun, jac = fld.fun, fld.jac
    small = orbits[0]
    assert np.prod(np.abs(small.multipliers)) > 1e-3
    for orb in [small]:
        t = np.linspace(0.0, orb.period, 4001)
        y = integrate(mbc_params(PAPER, 3.0), fld.from_model(orb.y0), (0.0, orb.period),
                      rtol=1e-11, atol=1e-13, t_eval=t).y
        trace = np.array([np.trace(jac(y[:, k], 3.0)) for k in range(t.size)])
        expected = np.exp(np.trapezoid(trace, t))
        product = np.prod(orb.multipliers) * orb.trivial_multiplier
        assert abs(product.real / expected - 1.0) < 1e-5
        assert abs(product.imag) < 1e-9


def _omega2(model):
    def crit(w):
        return np.linalg.eigvals(state_matrix(model, w)).real.max()
    return brentq(crit, 1.8, 2.6, xtol=1e-12)


def test_hopf_limit_of_the_unstable_branch():
    w2 = _omega2(PAPER)
    eig = np.linalg.eigvals(state_matrix(PAPER, w2))
    neutral = np.abs(eig[np.argmin(np.abs(eig.real))].imag)
    amps, offsets = [], []
    for delta in (1e-3, 1e-4, 1e-5):
        orb = periodic_orbits(MODEL, w2 + delta).orbits[0]               # the lower one
        df = limit_cycles(MODEL, w2 + delta).cycles[0]
        assert orb.success and not orb.stable
        assert orb.max_multiplier - 1.0 < 10 * delta ** 0.5     # weakly unstable
        first = orb.harmonics[0]                                 # the DF's X~
        assert abs(df.amplitude - first) < 0.01 * first
        amps.append(first)
        offsets.append(abs(orb.frequency - neutral))
    assert amps[0] > amps[1] > amps[2] and amps[2] < 1e-3
    assert offsets[0] > offsets[1] > offsets[2] and offsets[2] < 3e-3 * neutral


def test_continuation_through_a_fold_flips_floquet_stability():
    seed = limit_cycles(FOLDED, 2.1).cycles[0]                 # lowest: stable lower branch
    br = orbit_branch(FOLDED, seed, (2.0, 2.15), direction=-1.0, ds=0.1, ds_max=0.5)
    assert br.success, br.message
    assert br.method == "paper" and br.approx_found.any()
    assert len(br.folds) == 1
    fold = br.folds[0]
    assert abs(fold - br.speed.min()) < 2e-3
    k = int(np.argmin(br.speed))
    before, after = br.stable[:max(k - 1, 1)], br.stable[k + 2:]
    assert before.all() and not after.any()
    # the largest multiplier approaches 1 at the fold from both sides
    mu = np.abs(br.multipliers).max(axis=1)
    assert abs(mu[k] - 1.0) < 0.05


def test_bad_input_named():
    with pytest.raises(ModelError, match="speed must be"):
        periodic_orbits(MODEL, -1.0)
    with pytest.raises(ModelError, match="method must be"):
        periodic_orbits(MODEL, 3.0, method="middle")
    with pytest.raises(ModelError, match="method 'paper'"):
        periodic_orbits(example("hammond1974_hydraulic"), 27.0, method="paper")
    none = periodic_orbits(MODEL, 0.5)                 # no limit cycle to seed from
    assert len(none) == 0 and none.success and none.counts.tolist() == [0]


def test_exact_branches_join_below_the_df_junction():
    # Explicit model (tongue1984 as fitted on 2026-12-12; its DF junction is
    # nb~ = 0.0365). The exact branches are joined at 0.033 and still separate
    # at 0.036, where the DF has them joined: the exact junction lies lower
    # (docs/periodic_orbits_junction.py brackets it at 0.03558).
    model = PaperForm(epsilon=0.03974191, nu0=0.24673004, n0=0.02477575, nb=0.04)
    assert branches_joined(GroundModel.from_paper(model.with_(nb=0.033)), 1.25, 4.0)
    assert not branches_joined(GroundModel.from_paper(model.with_(nb=0.036)), 1.25, 4.0)
    assert len(polynomial_cycles(model.with_(nb=0.036), 2.5)) > 0       # DF: joined, no gap


def test_label_disagreement_intervals_by_hand():
    from groundres.status import Status

    z = np.zeros(5)
    br = OrbitBranch(
        orbits=(), speed=np.arange(5.0), period=z, frequency=z + 1, amplitudes={"x": z + 1},
        harmonic=z + 1, lag_amplitude=z, max_multiplier=z,
        stable=np.array([1, 1, 0, 0, 1], bool), approx_amplitude=z + 1,
        approx_frequency=z + 1, approx_stable=np.array([1, 0, 0, 1, 1], bool),
        approx_found=np.array([1, 1, 1, 1, 0], bool), folds=(), method="paper",
        status=Status.BOUNDS, message="")
    assert br.label_disagreements() == [(1.0, 1.0), (3.0, 4.0)]


def test_other_damper_law_power_law():
    # |v|^1.5 sign(v): the slope is taken by central differences; the orbits
    # still converge, the trivial multiplier is 1 and the DF labels hold.
    from groundres.model.dampers import PowerLaw

    model = GroundModel.from_paper(PAPER.with_(damper=PowerLaw(c=1.0, p=1.5)))
    cycles = limit_cycles(model, 3.0).cycles
    orbits = periodic_orbits(model, 3.0).orbits
    assert len(orbits) == len(cycles) == 2
    for orb, cyc in zip(orbits, cycles):
        assert orb.success, orb.message
        assert orb.seed.amplitude == cyc.amplitude
        assert abs(orb.trivial_multiplier - 1.0) < 1e-6
        assert orb.stable == cyc.stable
        assert abs(orb.harmonics[0] - cyc.amplitude) < 0.05 * orb.harmonics[0]


def _harmonic_balance(model, omega, cycle, n_harm, n_time=256):
    """Independent oracle: multi-harmonic balance of Eqs. (21)-(23), alternating
    frequency/time for F(v) = v|v|, phase Im X_1 = 0, scipy ``root``.
    Returns (first-harmonic amplitude of x~, frequency, |X_k| for k = 1..n_harm)."""
    from scipy.optimize import root

    m, c, k = mck(model, omega)
    ks = np.arange(1, n_harm + 1)
    basis = np.exp(1j * np.outer(ks, 2 * np.pi * np.arange(n_time) / n_time))
    n3 = 3 * n_harm

    def resid(z):
        q0, a = z[:3], z[-1]
        qk = (z[3:3 + n3] + 1j * z[3 + n3:3 + 2 * n3]).reshape(n_harm, 3)
        v = ((1j * ks * a * qk[:, 0])[:, None] * basis).sum(axis=0).real
        fk = np.fft.fft(v * np.abs(v)) / n_time
        r0 = k @ q0 + np.array([fk[0].real, 0, 0])
        rk = np.array([(-(j * a) ** 2 * m + 1j * j * a * c + k) @ qk[j - 1]
                       + np.array([2 * fk[j], 0, 0]) for j in ks])
        return np.concatenate([r0, rk.real.ravel(), rk.imag.ravel(), [qk[0, 0].imag]])

    z0 = np.zeros(4 + 2 * n3)
    z0[3:6], z0[3 + n3:6 + n3], z0[-1] = cycle.mode.real, cycle.mode.imag, cycle.frequency
    sol = root(resid, z0, method="hybr", options={"xtol": 1e-13})
    assert sol.success
    xk = sol.x[3:3 + n3:3] + 1j * sol.x[3 + n3:3 + 2 * n3:3]
    return abs(xk[0]), sol.x[-1], np.abs(xk)


def test_shooting_agrees_with_harmonic_balance(orbits):
    cycles = polynomial_cycles(PAPER, 3.0).cycles          # seeds in the paper's coordinates
    for cyc, orb in zip(cycles, orbits):
        first = orb.harmonics[0]
        errs = []
        for n_harm in (11, 21):
            amp, freq, xk = _harmonic_balance(PAPER, 3.0, cyc, n_harm)
            errs.append(abs(amp - first) / first)
        assert errs[1] < 1e-4 and errs[1] <= errs[0]
        assert abs(freq - orb.frequency) < 1e-5 * orb.frequency
        # half-wave symmetry of an odd nonlinearity: no even harmonics
        assert xk[1::2].max() < 1e-12 * xk[0]
        # the third harmonic agrees with the shot orbit's FFT
        assert abs(xk[2] - orb.harmonics[2]) < 1e-3 * first


def test_huge_df_cycle_is_not_shot_and_says_why():
    # nu0 = 0: the DF finds a second cycle at X~ ~ 7e6 (a nearly neutral, saturated mode);
    # shooting that stiff orbit took minutes. It is reported as not shot, the small one
    # is still shot
    from groundres.timedomain.orbits import MAX_SEED_AMPLITUDE

    model = GroundModel.from_paper(epsilon=0.04, nu0=0.0, n0=0.025, nb=0.04)
    small, huge = periodic_orbits(model, 1.5).orbits
    assert small.success and small.amplitude < 1.0
    assert not huge.success and "not shot" in huge.message
    assert f"{MAX_SEED_AMPLITUDE:g}" in huge.message


def test_a_law_that_jumps_is_refused_not_shot_for_minutes():
    """Dry friction jumps by 2 f at zero velocity: the orbit's variational equations do not
    exist there and DOP853 crawled through every crossing (orbit ran over 400 s with
    f = 0.01). Oracle: the law's own jump, F(0+) - F(0-); a continuous law (the sum of a
    linear and a quadratic one) is still shot."""
    from groundres.model.dampers import Coulomb, Linear, Quadratic, Sum
    from groundres.timedomain.orbits import periodic_orbits

    law = Coulomb(f=0.01)
    assert float(law.force(1e-12) - law.force(-1e-12)) == pytest.approx(0.02) and \
        not law.continuous and not Sum((law, Linear(c=0.1))).continuous
    model = example("tongue1984").with_parameters(damper=law)
    with pytest.raises(ModelError, match="jumps at zero velocity"):
        periodic_orbits(model, 5.0)
    smooth = example("tongue1984").with_parameters(
        damper=Sum((Linear(c=0.01), Quadratic(g=1.0))))
    assert smooth.elements[0].law.continuous
    assert periodic_orbits(smooth, 3.5).success


def test_tol_seeds_and_cycles_of_the_wrong_kind_are_refused():
    """A review: tol=-1 was accepted (limit_cycles refuses it: a residual tolerance in
    (0, MAX_TOL], 1e-4 since s37, where tol=1 had answered a wrong orbit); seeds="bogus"
    and cycles=5 were AttributeErrors from inside (field.py,
    orbits.py). Oracle: the docstring's types, named in the message."""
    tongue = example("tongue1984")
    for tol in (-1.0, 0.0, 2.0):
        with pytest.raises(ModelError, match=r"tol must be in \(0, 0.0001\]"):
            periodic_orbits(tongue, 1.3, tol=tol)
    for seeds in ("bogus", 5, [1.0], [(np.zeros(12),)]):
        with pytest.raises(ModelError, match=r"seeds must be limit cycles .* \(y0, period\) "
                                             r"pairs"):
            periodic_orbits(tongue, 1.3, seeds=seeds)
    with pytest.raises(ModelError, match="cycles must be a LimitCycles .*, got int 5"):
        periodic_orbits(tongue, 1.3, cycles=5)


def test_cycles_of_another_speed_or_model_are_refused():
    """cycles=limit_cycles(tongue1984, 1.5) at 1.3 gave no orbit, the 1.5 cycles dropped
    silently (a review), and those of another model would be shot as this one's. Oracle:
    the cycles' own model and speeds (1e-9 relative); an equal model loaded again and a
    speed off by 1e-12 relative are the same, and shoot the orbit of the cycles computed
    inside."""
    tongue = example("tongue1984")
    with pytest.raises(ModelError, match=r"cycles are at 1.5 omega~, not at the speeds asked "
                                         r"\(1.3 omega~\)"):
        periodic_orbits(tongue, 1.3, cycles=limit_cycles(tongue, 1.5))
    with pytest.raises(ModelError, match="cycles are at 1.3, 1.5 omega~"):
        periodic_orbits(tongue, 1.3, cycles=limit_cycles(tongue, [1.3, 1.5]))
    with pytest.raises(ModelError, match="cycles are of another model, 'paper model'"):
        periodic_orbits(tongue, 1.3, cycles=limit_cycles(MODEL, 1.3))
    inside = periodic_orbits(tongue, 1.3)
    given = periodic_orbits(tongue, 1.3, cycles=limit_cycles(example("tongue1984"),
                                                             1.3 * (1 + 1e-12)))
    assert len(given) == len(inside) == 1
    assert given.orbits[0].period == pytest.approx(inside.orbits[0].period, rel=1e-9)
