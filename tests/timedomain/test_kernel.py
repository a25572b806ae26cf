"""The compiled kernel as the paper's equations (21)-(23), (25)-(26), (A1), (A2).

Oracles (independent of the code under test):
- the multiblade rhs with a zero damper equals ``state_matrix(model, omega) @ y``
  (matrices assembled separately in ``groundres.model.multiblade``); tolerance 1e-12;
- the constant-matrix kernel and the general kernel give the same derivative for
  the same packed model (the general one forced by a constant speed "profile");
- the compiled element laws equal ``DamperLaw.force`` (numpy); tolerance 1e-14 relative;
- (A2) is the second-order truncation of (A1): on states of size delta the
  difference of the two right-hand sides is O(delta^3) (Taylor order; the
  observed slope must exceed 2.7 between delta and delta/2);
- (A1) linearised reproduces the multiblade Eqs. (21)-(23): with the blade state
  built from a multiblade state of size delta, the fuselage and multiblade
  accelerations agree to O(delta^2), i.e. relative to delta the difference
  is O(delta) (observed slope > 0.8, and below 1e-2 at delta = 1e-3);
- the self-consistent amplitude of Eq. (26) satisfies its defining quadratic.
"""

import numpy as np
import pytest

from groundres.model.dampers import Coulomb, Elastomer, Linear, LinearQuadratic, PowerLaw, Quadratic, ReliefValve, SmoothFriction, Sum
from groundres.errors import ModelError
from groundres.model.paper_form import PaperForm
from groundres.model.multiblade import state_matrix
from groundres.model.units import blade_lag_angles
from groundres.timedomain.equations import blades_params, damper_element, forced_params, mbc_params, quasilinear_amplitude
from groundres.timedomain.kernel import kernel_for, pack

MODEL = PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04, kappa=0.4, n_blades=4)
KIND_MBC, KIND_BLADES, KIND_BLADES2 = "mbc", "exact", "second_order"


def f(kind, t, y, p):
    """The kernel's derivative; ``kind`` only documents the equations packed in ``p``."""
    out = np.empty(len(y))
    kernel_for(p)(float(t), np.asarray(y, float), p.copy(), out)
    return out


def _blades(model, omega, kinematics):
    return blades_params(model, omega, kinematics)


def test_mbc_linear_part_is_state_matrix():
    model = MODEL.with_(damper=Linear(c=0.0))
    rng = np.random.default_rng(1)
    for omega in (0.7, 2.0, 4.5):
        a = state_matrix(model, omega)
        p = mbc_params(model, omega)
        for _ in range(5):
            y = rng.normal(size=6)
            np.testing.assert_allclose(f(KIND_MBC, 0.3, y, p), a @ y, rtol=1e-12, atol=1e-12)


def test_mbc_quadratic_damper_adds_xdot_abs_xdot():
    p_lin = mbc_params(MODEL.with_(damper=Linear(c=0.0)), 2.0)
    p_quad = mbc_params(MODEL, 2.0)
    y = np.array([0.1, 0.2, -0.3, 0.7, 0.1, 0.2])
    d = f(KIND_MBC, 0.0, y, p_quad) - f(KIND_MBC, 0.0, y, p_lin)
    # M^-1 applied to -F e1: M = [[1,-1,0],[-eps,1,0],[0,0,1]] (Eq. 21, 23)
    eps = MODEL.epsilon
    force = 0.7 * 0.7
    np.testing.assert_allclose(d[3:], -force * np.array([1.0, eps, 0.0]) / (1 - eps), rtol=1e-12)


@pytest.mark.parametrize("law", [
    Linear(0.7), Quadratic(1.3), Coulomb(0.4), PowerLaw(0.8, 1.5), ReliefValve(1.0, 0.5, 0.1),
    LinearQuadratic(0.3, 1.1), SmoothFriction(0.6, 0.05),
    Elastomer(amplitudes=(0.1, 0.5, 1.0), storage=(3.0, 2.0, 1.5), loss=(1.0, 0.8, 0.5),
              frequency=2.0),
    Sum((Coulomb(0.2), Linear(0.5)))], ids=lambda law: law.name)
def test_element_laws_match_numpy_law(law):
    """The compiled element table evaluates every law as its numpy definition (force_xv),
    a Sum as the sum of its parts' rows."""
    from groundres.timedomain.kernel import LAWS
    from groundres.timedomain.kernel import pack

    rows = damper_element(law, [1.0])
    p = pack(mass=[[1.0]], c0=[[0.0]], k0=[[0.0]], elements=rows, speed=(1, (0.0, 0.0, 0.0, 1.0)))
    rng = np.random.default_rng(3)
    x, v = rng.uniform(-1.5, 1.5, 40), rng.uniform(-3, 3, 40)
    got = []
    for xi, vi in zip(x, v):
        dydt = np.zeros(2)
        kernel_for(p)(0.0, np.array([xi, vi]), p, dydt)
        got.append(-dydt[1])                       # q'' = -F(x, v) with M = 1, no C, K
    np.testing.assert_allclose(got, law.force_xv(x, v), rtol=1e-13, atol=1e-13)
    assert all(name in LAWS for _, name, _, _ in rows)


def test_constant_kernel_equals_general_kernel():
    """Same packed multiblade model through both kernels (the ramp of rate 0 selects
    the general one): identical derivatives."""
    from groundres.model.multiblade import speed_matrices

    omega = 2.0
    m, c0, c1, k0, k1, k2, k3 = speed_matrices(MODEL)
    args = dict(mass=m, c0=c0, c1=c1, k0=k0, k1=k1, k2=k2, k3=k3,
                elements=damper_element(MODEL.damper, [1.0, 0.0, 0.0]),
                forcing=(0.7, [0.1, 0.0, 0.2]))
    fast = pack(speed=(0, (omega,)), **args)
    general = pack(speed=(1, (omega, 0.0, 0.0, 1.0)), **args)
    assert kernel_for(fast) is not kernel_for(general)
    rng = np.random.default_rng(4)
    for _ in range(5):
        y = rng.normal(size=6)
        np.testing.assert_allclose(f("mbc", 0.3, y, fast), f("mbc", 0.3, y, general),
                                   rtol=1e-13, atol=1e-14)


def blade_state(model, omega, q):
    """The paper's multiblade state (q, q') at tau = 0 as the blade state (x~, xi, x~', xi')
    (Eqs. 3-4 with the kappa scaling; the oracle's own conversion)."""
    n, kappa = model.n_blades, model.kappa
    eta, phi, deta, dphi = q[1] / kappa, q[2] / kappa, q[4] / kappa, q[5] / kappa
    psi = np.zeros(1)
    xi = blade_lag_angles([eta], [phi], psi, n)[0]
    # d/dtau of (2/n)(eta sin psi + phi cos psi): the rates plus the rotation w dpsi
    dxi = (blade_lag_angles([deta], [dphi], psi, n)[0]
           + omega * blade_lag_angles([eta], [phi], psi + np.pi / 2, n)[0])
    return np.concatenate([[q[0]], xi, [q[3]], dxi])


def _random_blade_state(rng, delta, n):
    return delta * rng.normal(size=2 * (n + 1))


def test_a2_is_second_order_truncation_of_a1():
    p1, p2 = _blades(MODEL, 2.3, KIND_BLADES), _blades(MODEL, 2.3, KIND_BLADES2)
    rng = np.random.default_rng(7)
    y = _random_blade_state(rng, 1.0, MODEL.n_blades)
    diffs = []
    for delta in (1e-2, 5e-3, 2.5e-3):
        d = f(KIND_BLADES, 0.37, delta * y, p1) - f(KIND_BLADES2, 0.37, delta * y, p2)
        diffs.append(np.max(np.abs(d)))
    slopes = np.log2(np.array(diffs[:-1]) / np.array(diffs[1:]))
    assert np.all(slopes > 2.7), slopes
    # and the difference is not identically zero (the equations do differ)
    assert diffs[0] > 1e-9


def _multiblade_accel(model, omega, t, yb):
    """(x~'', eta~'', phi~'') implied by blade accelerations (Eqs. 3-4, kappa scaling)."""
    n, kappa = model.n_blades, model.kappa
    dy = f(KIND_BLADES, t, yb, _blades(model, omega, KIND_BLADES))
    xi, xid, xidd = yb[1:n + 1], yb[n + 2:], dy[n + 2:]
    psi = omega * t + 2 * np.pi * np.arange(n) / n
    s, c = np.sin(psi), np.cos(psi)
    eta_dd = kappa * np.sum(xidd * s + 2 * omega * xid * c - omega ** 2 * xi * s)
    phi_dd = kappa * np.sum(xidd * c - 2 * omega * xid * s - omega ** 2 * xi * c)
    return np.array([dy[n + 1], eta_dd, phi_dd])


def test_a1_linearised_is_multiblade():
    omega = 2.0
    rng = np.random.default_rng(3)
    q = rng.normal(size=6)
    pm = mbc_params(MODEL.with_(damper=Linear(c=0.0)), omega)
    model = MODEL.with_(damper=Linear(c=0.0))
    errs = []
    for delta in (1e-3, 5e-4, 2.5e-4):
        yb = blade_state(model, omega, delta * q)
        got = _multiblade_accel(model, omega, 0.0, yb)
        want = f(KIND_MBC, 0.0, delta * q, pm)[3:]
        errs.append(np.max(np.abs(got - want)) / delta)
    slopes = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert errs[0] < 1e-2 and np.all(slopes > 0.8), (errs, slopes)


def test_per_blade_damping_enters_its_blade_only():
    model = MODEL.with_(blade_damping=(0.04, 0.04, 0.2, 0.04))
    p0, p1 = _blades(MODEL, 2.0, KIND_BLADES2), _blades(model, 2.0, KIND_BLADES2)
    y = np.zeros(10)
    y[6 + 2] = 0.1                       # blade 3 lag rate only
    d = f(KIND_BLADES2, 0.0, y, p1) - f(KIND_BLADES2, 0.0, y, p0)
    assert abs(d[6 + 2]) > 0 and np.all(np.abs(np.delete(d, [5, 6 + 0, 6 + 1, 6 + 2, 6 + 3]))
                                        == 0)
    # the blade-3 row changes by -2 (0.2 - 0.04) xi' directly (plus coupling via x~'')
    assert d[8] == pytest.approx(-2 * 0.16 * 0.1, rel=0.2)


def test_quasilinear_amplitude_solves_eq26():
    for b, wn, force, w in [(0.5, 1.0, 1.0, 0.9), (2.0, 1.0, 0.3, 1.0), (0.1, 2.0, 1.0, 0.5)]:
        a = quasilinear_amplitude(b, wn, force, w)
        c = 8 * w * a * b / (3 * np.pi)
        assert a * np.hypot(wn ** 2 - w ** 2, c * w) == pytest.approx(force, rel=1e-12)


def test_bad_parameters():
    with pytest.raises(ModelError, match="b must be"):
        forced_params(-1.0, 1.0, 1.0, 1.0)
    with pytest.raises(ModelError, match="kappa"):
        blades_params(MODEL.with_(kappa=None), 2.0)
