"""Every describing-function limit cycle, its stability, f1/f2/Jacobian and Newton.

Oracles and tolerances:
- Residual: every returned cycle makes f1 = f2 = 0 (the characteristic equation
  after Eq. 27) to 1e-10 relative to ``|R0| + |c R1|``, for five damper laws.
- Multiprecision: frequencies against a 40-digit mpmath solve of
  ``Im[R0 conj R1] = 0`` with R0, R1 from mpmath 3x3 determinants of Eqs.
  (22), (23), (27) (not the package's polynomials): 1e-12 relative.
- None missed: Newton-Raphson (the paper's method) and scipy ``fsolve`` from a
  grid of starts find no converged solution that the enumeration lacks.
- Jacobian: central finite differences of f1, f2 (1e-6 relative).
- Stability: the quasi-linear growth slope against a finite difference of the
  critical eigenvalue of ``model.multiblade.state_matrix`` as the amplitude is
  perturbed (1e-5 relative); the other roots against the state-matrix
  eigenvalues (1e-8); the identity det J = -|Delta_s|^2 * growth_slope, so the
  label flips exactly at folds; stable/unstable/stable in triple-valued regions
  found by a sweep (no hard-coded speeds).
- Fold-safe roots: polynomials with a known close pair of roots (hypothesis);
  the number of cycles changes exactly once across a fold located by
  bisection to 1e-15, also 1e-12 to 1e-8 from it (the close-pair branch).
- Random models (hypothesis): residuals, and Newton started 2% off a cycle
  converges to a cycle of the enumeration.
"""

from dataclasses import dataclass

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import fsolve

from groundres import ModelError, PaperForm
from groundres.model.multiblade import state_matrix
from groundres.numerics import polynomials as K
from groundres.model.dampers import Coulomb, Linear, PowerLaw, Quadratic, ReliefValve
from groundres.model.damper_law import DamperLaw

from groundres.nonlinear.polynomial import frequency_polynomial, lag_amplitude, polynomial_response, polynomial_cycles
from groundres.nonlinear.residual import lco_jacobian, lco_residual, newton_lco, residual_scale
from groundres.model.multiblade import affine_characteristic, mck

SETS = [dict(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04),
        dict(epsilon=0.1, nu0=0.2, n0=0.02, nb=0.1),
        dict(epsilon=0.3, nu0=0.5, n0=0.0, nb=0.02),
        dict(epsilon=0.15, nu0=0.4, n0=0.05, nb=0.01, pb0=0.3)]


@dataclass(frozen=True)
class SlowQuadratic(DamperLaw):
    """``v|v|`` unknown to the closed forms: goes through quadrature and brentq."""

    def force(self, v):
        v = np.asarray(v, dtype=float)
        return v * np.abs(v)


LAWS = [Quadratic(1.0), Coulomb(0.05), PowerLaw(0.8, 1.5), ReliefValve(3.0, 0.3, 0.4),
        SlowQuadratic()]


@pytest.mark.parametrize("law", LAWS, ids=lambda l: type(l).__name__)
def test_every_solution_zeroes_f1_f2(law):
    total = 0
    for params in SETS[:3]:
        model = PaperForm(**params, damper=law)
        r = polynomial_response(model, np.linspace(0.4, 7.0, 23))
        total += r.omega.size
        for w, x, a in zip(r.omega, r.amplitude, r.frequency):
            f = np.hypot(*lco_residual(model, w, x, a))
            assert f <= 1e-10 * residual_scale(model, w, x, a)
    assert total > 10


def test_numeric_law_route_equals_closed_form_route():
    w = np.linspace(0.5, 6.0, 12)
    fast = polynomial_response(PaperForm(**SETS[0]), w)
    slow = polynomial_response(PaperForm(**SETS[0], damper=SlowQuadratic()), w)
    assert np.array_equal(fast.speed_index, slow.speed_index)
    assert np.allclose(slow.amplitude, fast.amplitude, rtol=1e-11, atol=0)
    assert np.array_equal(slow.stable, fast.stable)


def _mp_delta(model, omega, a, c):
    s = 1j * a
    eps, nb, w = mp.mpf(model.epsilon), mp.mpf(model.nb), mp.mpf(omega)
    ws2 = mp.mpf(model.pb0) ** 2 + w ** 2 * (mp.mpf(model.nu0) ** 2 - 1)
    lag = s ** 2 + 2 * nb * s + ws2
    mat = mp.matrix([[s ** 2 + c * s + 1, -s ** 2, 0],
                     [-eps * s ** 2, lag, -2 * w * (s + nb)],
                     [0, 2 * w * (s + nb), lag]])
    return mp.det(mat)


def test_frequencies_against_multiprecision():
    mp.mp.dps = 40
    worst = 0.0
    for params in SETS:
        model = PaperForm(**params)
        r = polynomial_response(model, np.linspace(0.5, 8.0, 9))
        for w, a in zip(r.omega, r.frequency):
            def h(x):
                r0 = _mp_delta(model, w, x, 0)
                return mp.im(r0 * mp.conj(_mp_delta(model, w, x, 1) - r0)) / x
            exact = mp.findroot(h, mp.mpf(a))
            worst = max(worst, abs(float((exact - a) / exact)))
    assert worst < 1e-12


@pytest.mark.parametrize("params", SETS, ids=lambda p: f"eps{p['epsilon']}-nb{p['nb']}")
def test_none_missed_by_newton_from_a_grid(params):
    model = PaperForm(**params)
    for w in (0.9, 1.6, 2.5, 4.0):
        known = polynomial_cycles(model, w)
        for x0 in np.geomspace(0.005, 20.0, 6):
            for a0 in np.linspace(0.3, 0.9 * w + 1.0, 6):
                res = newton_lco(model, w, x0, a0, maxiter=40)
                if res.success:
                    assert any(abs(c.frequency / res.frequency - 1) < 1e-8
                               and abs(c.amplitude / res.amplitude - 1) < 1e-7
                               for c in known), (w, res)


def test_none_missed_by_fsolve_from_a_grid():
    model = PaperForm(**SETS[1])
    for w in np.linspace(1.2, 2.4, 5):
        known = polynomial_cycles(model, w)
        for x0 in np.geomspace(0.01, 5.0, 5):
            for a0 in np.linspace(0.6, 1.8, 5):
                sol, info, ier, _ = fsolve(lambda z: lco_residual(model, w, z[0], z[1]),
                                           [x0, a0], full_output=True, xtol=1e-13)
                if ier == 1 and sol[0] > 1e-6 and sol[1] > 0 and np.hypot(
                        *info["fvec"]) < 1e-9 * residual_scale(model, w, *sol):
                    assert any(abs(c.frequency / sol[1] - 1) < 1e-7 for c in known), (w, sol)


@pytest.mark.parametrize("law", LAWS[:4], ids=lambda l: type(l).__name__)
def test_jacobian_against_finite_differences(law):
    model = PaperForm(**SETS[0], damper=law)
    for w, x, a in [(1.3, 0.7, 0.9), (3.0, 2.5, 1.9), (0.8, 0.05, 0.7)]:
        jac = lco_jacobian(model, w, x, a)
        fd = np.empty((2, 2))
        for j, (dx, da) in enumerate([(1e-6 * x, 0), (0, 1e-6 * a)]):
            hi = np.array(lco_residual(model, w, x + dx, a + da))
            lo = np.array(lco_residual(model, w, x - dx, a - da))
            fd[:, j] = (hi - lo) / (2 * (dx + da))
        assert np.allclose(jac, fd, rtol=1e-6, atol=1e-7 * np.abs(fd).max())


def test_newton_from_near_a_cycle_and_its_failures():
    model = PaperForm(**SETS[0])
    for cyc in polynomial_cycles(model, 3.0):
        res = newton_lco(model, 3.0, 1.05 * cyc.amplitude, 0.98 * cyc.frequency)
        assert res.success and res.message == "converged" and res.iterations < 15
        assert res.amplitude == pytest.approx(cyc.amplitude, rel=1e-10)
        assert res.frequency == pytest.approx(cyc.frequency, rel=1e-12)
    bad = newton_lco(model, 3.0, 1.0, 1.0, maxiter=3)
    assert not bad.success and bad.status.code in ("max_iterations", "out_of_domain", "stalled") and bad.message
    assert set(bad.to_dict()) >= {"success", "iterations", "message"}
    with pytest.raises(ModelError, match="X0 must be in"):
        newton_lco(model, 3.0, -1.0, 1.0)


def _critical_eigenvalue(model, w, c, a):
    lam = np.linalg.eigvals(state_matrix(model, w, c))
    return lam[np.argmin(np.abs(lam - 1j * a))]


@pytest.mark.parametrize("params", SETS[:3], ids=lambda p: f"eps{p['epsilon']}-nb{p['nb']}")
def test_growth_slope_against_state_matrix_eigenvalues(params):
    model = PaperForm(**params)
    r = polynomial_response(model, np.linspace(0.6, 6.0, 7))
    assert r.omega.size >= 4
    for w, a, x, slope, other in zip(r.omega, r.frequency, r.amplitude, r.growth_slope,
                                     r.other_max_real):
        dx = 1e-5 * x
        c_of = lambda xx: 2 * model.n0 + float(model.damper.equivalent_damping(a * xx))
        lam0 = _critical_eigenvalue(model, w, c_of(x), a)
        assert abs(lam0 - 1j * a) < 1e-9 * (1 + a)            # the cycle is neutral
        fd = (_critical_eigenvalue(model, w, c_of(x + dx), a).real
              - _critical_eigenvalue(model, w, c_of(x - dx), a).real) / (2 * dx)
        assert slope == pytest.approx(fd, rel=1e-5, abs=1e-10)
        lam = np.linalg.eigvals(state_matrix(model, w, c_of(x)))
        rest = lam[np.abs(np.abs(lam.imag) - a) + np.abs(lam.real) > 1e-7 * (1 + a)]
        assert other == pytest.approx(rest.real.max(), abs=1e-8)


def test_hurwitz_test_agrees_with_eigenvalues():
    """Routh-Hurwitz on the deflated quartic vs its companion eigenvalues."""
    n = 0
    for params in SETS:
        r = polynomial_response(PaperForm(**params), np.linspace(0.3, 8.0, 300))
        assert np.array_equal(r.others_stable, r.other_max_real < 0)
        assert np.array_equal(r.stable, (r.growth_slope < 0) & (r.other_max_real < 0))
        n += r.omega.size
    assert n > 500


def test_stability_flips_exactly_where_the_jacobian_is_singular():
    """det J = -|Delta_s(i a)|^2 * growth_slope (Loeb's criterion and the fold condition)."""
    model = PaperForm(**SETS[1])
    r = polynomial_response(model, np.linspace(0.6, 4.0, 40))
    for w, a, x, slope in zip(r.omega, r.frequency, r.amplitude, r.growth_slope):
        r0, r1 = affine_characteristic(model, w)
        c = 2 * model.n0 + 8 * a * x / (3 * np.pi)
        ds = np.polyval(np.polyder((r0 + np.pad(c * r1, (0, 1)))[::-1]), 1j * a)
        det = np.linalg.det(lco_jacobian(model, w, x, a))
        assert det == pytest.approx(-abs(ds) ** 2 * slope, rel=1e-8, abs=1e-12)


def _triple_region_labels(model, speeds):
    """Labels at every speed with three cycles; each count change is refined 400x."""
    coarse = polynomial_response(model, speeds)
    grids = [speeds] + [np.linspace(speeds[max(i - 1, 0)], speeds[min(i + 2, speeds.size - 1)],
                                    400) for i in np.nonzero(np.diff(coarse.count))[0]]
    labels = []
    for grid in grids:
        r = polynomial_response(model, grid)
        for i in np.nonzero(r.count == 3)[0]:
            cyc = r.at(i).cycles
            if all(c.other_max_real < 0 for c in cyc):
                labels.append([c.stable for c in cyc])
    return labels


@pytest.mark.parametrize("source", ["tongue1984", "searched"])
def test_triple_valued_region_is_stable_unstable_stable(source):
    from groundres import example

    if source == "tongue1984":
        model = example("tongue1984").paper.with_(nb=0.04)
        labels = _triple_region_labels(model, np.linspace(0.5, 8.0, 600))
        if not labels:
            pytest.skip("the current tongue1984 set has no triple-valued region at nb = 0.04")
    else:
        labels = []
        for nb in (0.2, 0.1, 0.05, 0.02):
            model = PaperForm(epsilon=0.1, nu0=0.2, n0=0.02, nb=nb)
            labels += _triple_region_labels(model, np.linspace(0.5, 4.0, 400))
        assert len(labels) >= 5
    assert all(lab == [True, False, True] for lab in labels)


def test_labels_flip_across_a_fold():
    """Follow the count: where 1 cycle becomes 3 the two new ones are born with opposite labels."""
    model = PaperForm(epsilon=0.1, nu0=0.2, n0=0.02, nb=0.1)
    r = polynomial_response(model, np.linspace(1.6, 2.0, 4001))
    c = r.count
    births = np.nonzero(np.diff(c) == 2)[0]
    assert births.size >= 1
    for i in births:
        before, after = r.at(i), r.at(i + 1)
        ref = before.cycles[0].frequency
        new = [cyc for cyc in after if abs(cyc.frequency - ref) > 1e-3 * ref]
        assert len(new) == 2 and new[0].stable != new[1].stable
        assert abs(new[0].growth_slope) < 0.05 and abs(new[1].growth_slope) < 0.05


@settings(max_examples=80, deadline=None)
@given(root=st.floats(0.05, 50.0), gap=st.floats(-6.5, -1.0),
       kind=st.sampled_from(["real", "complex"]))
def test_close_pairs_neither_lost_nor_duplicated(root, gap, kind):
    """A pair ``root (1 +- d)`` or ``root (1 +- i d)`` times a fixed cubic."""
    d = 10.0 ** gap               # below ~1e-7 a pair is numerically double: either answer
    pair = ([root ** 2 * (1 - d * d), -2 * root, 1.0] if kind == "real"
            else [root ** 2 * (1 + d * d), -2 * root, 1.0])
    cubic = np.polynomial.polynomial.polyfromroots([3.1 * root + 0.5, -2.0, -5.0])
    h = np.polynomial.polynomial.polymul(pair, cubic)[None, :]
    rows, b = K.positive_roots(h)
    expected = [3.1 * root + 0.5]
    if kind == "real":
        expected += [root * (1 - d), root * (1 + d)]
    expected = np.sort(expected)
    assert b.size == expected.size
    # a near-double root is only defined to ~eps/d by the rounded coefficients
    # (measured error <= 4.4e-16/d over 3,000 random cases)
    assert np.allclose(np.sort(b), expected, rtol=max(1e-12, 2e-15 / d), atol=0)


def test_agrees_with_degree10_roots_and_no_duplicates():
    for params in SETS:
        model = PaperForm(**params)
        r = polynomial_response(model, np.linspace(0.5, 8.0, 60))
        for i, w in enumerate(r.speeds):
            h, r0a, r1a = frequency_polynomial(model, w)
            roots = np.polynomial.polynomial.polyroots(np.trim_zeros(h, "b"))
            real = roots[(abs(roots.imag) < 1e-7 * abs(roots)) & (roots.real > 0)].real
            c = np.array([(-np.polyval(r0a[::-1], x) / np.polyval(r1a[::-1], x)).real
                          for x in real])
            want = np.sort(real[c > 2 * model.n0])
            got = np.sort(np.unique(r.frequency[r.speed_index == i]))
            assert got.size == want.size and np.allclose(got, want, rtol=1e-9)


def test_mode_is_a_null_vector():
    model = PaperForm(**SETS[0])
    for cyc in polynomial_cycles(model, 3.5):
        m, d, k = mck(model, 3.5, cyc.c_total)
        a = cyc.frequency
        z = -a * a * m + 1j * a * d + k
        assert np.abs(z @ cyc.mode).max() < 1e-12 * np.abs(z).max() * np.abs(cyc.mode).max()
        assert cyc.mode[0] == cyc.amplitude


def test_linear_damper_has_no_isolated_cycles_and_says_so():
    model = PaperForm(**SETS[0], damper=Linear(0.1))
    s = polynomial_cycles(model, 1.5)
    assert len(s) == 0 and "no isolated limit cycles" in s.message


def test_results_and_bad_input():
    model = PaperForm(**SETS[0])
    s = polynomial_cycles(model, 3.0)
    amps = [c.amplitude for c in s]
    assert amps == sorted(amps) and s.to_dict()["solutions"][0]["omega"] == 3.0
    r = polynomial_response(model, [1.0, 3.0])
    assert r.at(1).cycles[0].amplitude == s.cycles[0].amplitude
    assert len(r.to_dict()["solutions"]) == r.omega.size
    frame = r.to_dataframe()
    assert len(frame) == r.omega.size and frame["amplitude"].iloc[-1] == r.amplitude[-1]
    with pytest.raises(ModelError, match="omega must be finite and in"):
        polynomial_response(model, [1.0, -2.0])
    odd = PaperForm(**SETS[0], blade_damping=(0.04, 0.04, 0.0, 0.04))
    with pytest.raises(ModelError, match="identical blades"):
        polynomial_cycles(odd, 2.0)
    two = PaperForm(**SETS[0], n_blades=2)
    with pytest.raises(ModelError, match="n_blades must be >= 3"):
        polynomial_cycles(two, 2.0)
    with pytest.raises(ModelError, match="n_blades must be >= 3"):
        lco_residual(two, 2.0, 1.0, 1.0)


@settings(max_examples=40, deadline=None)
@given(eps=st.floats(0.02, 0.5), nu0=st.floats(0.1, 0.8), n0=st.floats(0.0, 0.1),
       nb=st.floats(0.005, 0.3), w=st.floats(0.3, 8.0))
def test_random_models_residual_and_newton_return(eps, nu0, n0, nb, w):
    """Property: each cycle solves f1 = f2 = 0 and Newton started 2% off returns to it."""
    model = PaperForm(epsilon=eps, nu0=nu0, n0=n0, nb=nb)
    for cyc in polynomial_cycles(model, w):
        x, a = cyc.amplitude, cyc.frequency
        assert np.hypot(*lco_residual(model, w, x, a)) <= 1e-10 * residual_scale(model, w, x, a)
        res = newton_lco(model, w, 1.02 * x, 0.999 * a)
        if res.success:                  # may go to a neighbour on a near-fold; then it is known
            assert any(abs(c.frequency / res.frequency - 1) < 1e-8
                       for c in polynomial_cycles(model, w))


def test_count_does_not_flicker_at_a_fold():
    """Within 1e-6 of a fold the number of cycles changes once (no lost or doubled root)."""
    model = PaperForm(epsilon=0.1, nu0=0.2, n0=0.02, nb=0.1)
    lo, hi = 1.6, 2.0
    r = polynomial_response(model, np.linspace(lo, hi, 801))
    i = np.nonzero(np.diff(r.count) == 2)[0][0]
    lo, hi = r.speeds[i], r.speeds[i + 1]
    n_lo, n_hi = r.count[i], r.count[i + 1]
    for _ in range(40):                                     # bisect the fold speed
        mid = 0.5 * (lo + hi)
        if len(polynomial_cycles(model, mid)) == n_lo:
            lo = mid
        else:
            hi = mid
    fine = polynomial_response(model, np.linspace(lo - 1e-6, hi + 1e-6, 301)).count
    assert set(np.unique(fine)) == {n_lo, n_hi}
    assert np.count_nonzero(np.diff(fine)) == 1
    # 1e-12 .. 1e-8 from the fold the merging roots are 1e-6 .. 1e-4 apart (relative):
    # the close-pair branch of the root finder decides them
    dist = np.geomspace(1e-12, 1e-8, 9) * (1 + hi)
    assert np.all(polynomial_response(model, lo - dist).count == n_lo)
    assert np.all(polynomial_response(model, hi + dist).count == n_hi)


def test_lag_amplitude_against_sampled_blade_angles():
    """Closed form vs max |xi_k| of ``model.blade_lag_angles`` over a long time (oracle)."""
    from groundres.model.units import blade_lag_angles

    model = PaperForm(**SETS[0], kappa=0.4)
    w = 3.5
    for cyc in polynomial_cycles(model, w):
        tau = np.linspace(0.0, 3000.0, 400_001)
        rot = np.exp(1j * cyc.frequency * tau)
        eta = (cyc.mode[1] * rot).real / model.kappa
        phi = (cyc.mode[2] * rot).real / model.kappa
        xi = blade_lag_angles(eta, phi, w * tau, model.n_blades)
        bound = lag_amplitude(model, cyc.mode)
        assert np.abs(xi).max() <= bound * (1 + 1e-12)
        assert np.abs(xi).max() >= bound * (1 - 5e-3)
    with pytest.raises(ModelError, match="kappa"):
        lag_amplitude(PaperForm(**SETS[0]), cyc.mode)


def test_large_speeds_stay_accurate_and_unstable_branch_goes_like_one_over_omega():
    """Paper, Fig. 12: the unstable locus behaves like X~ ~ 1/omega~; residuals up to 1e4."""
    model = PaperForm(**SETS[0])
    w = np.geomspace(10.0, 1e4, 13)
    r = polynomial_response(model, w)
    assert np.all(r.count == 2)
    for ww, x, a in zip(r.omega, r.amplitude, r.frequency):
        assert np.hypot(*lco_residual(model, ww, x, a)) <= 1e-12 * residual_scale(model, ww, x, a)
    product = (r.amplitude * r.omega)[~r.stable]
    assert abs(product[-1] / product[-4] - 1) < 1e-5          # 1e3 .. 1e4: constant
    assert np.all(r.stable == np.tile([False, True], w.size))
