"""Individual-blade Floquet analysis of Eqs. (1)-(2).

Oracles and tolerances
----------------------
* independent method: for n >= 3 identical blades the Floquet exponents' real
  parts are the multiblade roots' real parts (Eqs. 7-9) plus n - 2 decoupled
  lag pairs (collective and, for even n, differential modes, which neither
  force nor feel the fuselage): ``s^2 + 2 nb s + omega_b^2 = 0``. Tolerance
  1e-9 (RK8 error ~1e-12 in the multipliers, divided by the period).
* independent integrator and assembly: scipy ``solve_ivp`` (DOP853, rtol 1e-12)
  on a right-hand side that builds M, C, K from Eqs. (1)-(2) and calls
  ``numpy.linalg.solve`` (no Schur complement), for a two-bladed and a
  dissimilar rotor; multipliers agree to 1e-8.
* the cyclic symmetry of identical rotors, ``Phi(T) = (Q^T Phi(T/n))^n``,
  against the full-period integration (1e-10);
* Liouville's formula (exact): ``log det Phi(T) = int_0^T tr A``, the trace in
  closed form; hypothesis over n = 2..5 and dissimilar dampings, 1e-9.
* convergence order: halving the RK8 step divides the monodromy error by
  2^8 (ratio between 120 and 700 accepted).
* the paper's model through the Floquet route: its band edges equal the
  roots of the characteristic polynomial (Eqs. 7-9) to 1e-10 relative, on any
  grid (issue 10 part 4; before the edges were refined to 1e-12 they moved by
  ~5e-10 with the grid).
* the Floquet route's mode names against the multiblade modes' (another route: the
  eigenvectors of the multiblade equations) on a nearly identical rotor, root by root;
  hammond1974_failed's least damped exponent is the regressive lag, as ``design`` names
  it (CHANGELOG 0.2, "Floquet modes have names");
* measured physics (numbers in docs/linear.md): one failed lag damper makes
  Hammond's (1974) helicopter unstable where it was stable, and widens the
  band of a light-damping rotor; a two-bladed rotor has a different answer.
"""

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st
from scipy.integrate import solve_ivp
from scipy.optimize import linear_sum_assignment

from groundres import ModelError, PaperForm
from groundres import example
from groundres.linear.design import failed_damper_study
from groundres.linear.floquet import monodromy, state_matrix_periodic, trace_integral
from groundres.linear.floquet_modes import floquet_response
from groundres.linear.eigen import eigenvalues
from groundres.linear.bands import unstable_bands

LIGHT = PaperForm(epsilon=0.02, nu0=0.3, n0=0.05, nb=0.1)


def _reference_real_parts(model, w):
    lag = np.roots([1.0, 2.0 * model.nb, float(model.omega_b2(w))]).real
    return np.sort(np.concatenate([eigenvalues(model, w).real,
                                   np.tile(lag, model.n_blades - 2)]))


@settings(max_examples=12, deadline=None)
@given(st.integers(3, 5), st.floats(0.01, 0.4), st.floats(0.1, 0.8), st.floats(0.0, 0.2),
       st.floats(0.0, 0.2), st.floats(0.0, 0.8), st.floats(0.2, 5.0))
def test_identical_blades_match_multiblade(n, eps, nu0, n0, nb, pb0, w):
    model = PaperForm(epsilon=eps, nu0=nu0, n0=n0, nb=nb, pb0=pb0, n_blades=n)
    got = np.sort(floquet_response(model, [w]).growth_rate[0])
    assert np.abs(got - _reference_real_parts(model, w)).max() < 1e-9


def _direct_rhs(model, w):
    """Eqs. (1)-(2) assembled as written, inertia solved numerically."""
    n = model.n_blades
    nbk = model.blade_dampings
    wb2 = float(model.omega_b2(w))

    def rhs(tau, y):
        ymat = y.reshape(2 * n + 2, -1)
        q, qd = ymat[:n + 1], ymat[n + 1:]
        psi = w * tau + 2 * np.pi * np.arange(n) / n
        m = np.eye(n + 1)
        m[:n, n] = -(2 * model.epsilon / n) * np.sin(psi)          # blade: -(2 eps/n) x'' sin
        m[n, :n] = -np.sin(psi)                                    # fuselage: -sum xi'' sin
        force = np.empty_like(q)
        force[:n] = -(2 * nbk[:, None] * qd[:n] + wb2 * q[:n])
        force[n] = -(2 * model.n0 * qd[n] + q[n]
                     + np.sin(psi) @ (w * w * q[:n]) - np.cos(psi) @ (2 * w * qd[:n]))
        return np.concatenate([qd, np.linalg.solve(m, force)]).ravel()
    return rhs


@pytest.mark.parametrize("model,w", [
    (LIGHT.with_(n_blades=2), 0.95),
    (LIGHT.with_(blade_damping=(0.0, 0.1, 0.1, 0.1)), 1.5),
    (LIGHT.with_(n_blades=3, blade_damping=(0.02, 0.1, 0.3), pb0=0.3), 0.6),
])
def test_monodromy_matches_independent_integration(model, w):
    d = 2 * model.n_blades + 2
    sol = solve_ivp(_direct_rhs(model, w), (0, 2 * np.pi / w), np.eye(d).ravel(),
                    method="DOP853", rtol=1e-12, atol=1e-13)
    ref = sol.y[:, -1].reshape(d, d)
    # the package orders the coordinates (x, xi_1..xi_n), the reference (xi_1..xi_n, x)
    n = model.n_blades
    order = np.r_[n, np.arange(n)]
    order = np.r_[order, n + 1 + order]
    ref = ref[np.ix_(order, order)]
    phi = monodromy(model, w)
    assert np.abs(phi - ref).max() < 1e-8 * (1 + np.abs(ref).max())
    mu, mu_ref = np.linalg.eigvals(phi), np.linalg.eigvals(ref)
    cost = np.abs(mu[:, None] - mu_ref[None, :])
    i, j = linear_sum_assignment(cost)
    assert cost[i, j].max() < 1e-7


@settings(max_examples=25, deadline=None)
@given(st.integers(2, 5), st.floats(0.01, 0.45), st.floats(0.0, 0.8), st.floats(0.0, 0.3),
       st.lists(st.floats(0.0, 0.3), min_size=5, max_size=5), st.floats(0.2, 5.0))
def test_liouville_formula(n, eps, nu0, n0, dampings, w):
    model = PaperForm(epsilon=eps, nu0=nu0, n0=n0, nb=0.1, n_blades=n,
                       blade_damping=tuple(dampings[:n]))
    ref = trace_integral(model, w)
    # det Phi = exp(ref): below e^-25 the smallest multipliers are lost in the round-off
    # of the largest (slogdet of so ill-conditioned a matrix is good to ~1e-7 only)
    assume(abs(ref) < 25)
    _, logdet = np.linalg.slogdet(monodromy(model, w))
    assert abs(logdet - ref) < 1e-9 * (1 + abs(ref))


def test_trace_closed_form_matches_state_matrix():
    model = LIGHT.with_(n_blades=2, blade_damping=(0.03, 0.2))
    w = 1.3
    tau = np.linspace(0, 2 * np.pi / w, 2048, endpoint=False)
    tr = np.trace(state_matrix_periodic(model, w, tau), axis1=1, axis2=2)
    assert abs(tr.mean() * 2 * np.pi / w - trace_integral(model, w)) < 1e-11


@pytest.mark.parametrize("n", [2, 3, 4, 5])
def test_cyclic_symmetry_shortcut(n):
    """Phi(T) = (Q^T Phi(T/n))^n for identical blades equals the full integration."""
    model = LIGHT.with_(n_blades=n, pb0=0.2)
    for w in (0.4, 1.37):
        full = monodromy(model, w, symmetry=False)
        assert np.abs(monodromy(model, w) - full).max() < 1e-10 * (1 + np.abs(full).max())


def test_rk8_convergence_order():
    model = LIGHT.with_(n_blades=2, blade_damping=(0.1, 0.05))
    w = 1.1
    ref = monodromy(model, w, steps=400)
    err = [np.abs(monodromy(model, w, steps=k) - ref).max() for k in (12, 24, 48)]
    ratios = np.array(err[:-1]) / np.array(err[1:])
    assert np.all((ratios > 120) & (ratios < 700)), ratios


@pytest.mark.parametrize("n_grid", [40, 57])
def test_floquet_bands_reproduce_the_polynomial_bands(n_grid):
    ex = example("tongue1984")
    lo, hi = ex.speed_range
    exact = unstable_bands(ex.paper, lo, hi, method="polynomial").as_lists()   # Eqs. 7-9
    floq = unstable_bands(ex.paper, lo, hi, n_grid=n_grid, method="floquet").as_lists()
    assert len(floq) == len(exact) == 1
    np.testing.assert_allclose(floq, exact, rtol=1e-10, atol=0)


def test_failed_damper_destabilises_hammond():
    ex = example("hammond1974_x")
    model = ex.paper
    lo, hi = ex.to_omega(ex.speed_range)
    assert unstable_bands(model, lo, hi) == []
    assert unstable_bands(model, lo, hi, n_grid=30, method="floquet") == []
    failed = model.with_(blade_damping=(0.0,) + (model.nb,) * 3)
    bands = unstable_bands(failed, lo, hi, n_grid=30, method="floquet")
    assert len(bands) == 1 and 0.2 < bands[0].high - bands[0].low < 0.5
    assert bands[0].peak_growth > 0


def test_failed_damper_widens_light_damping_band():
    lo, hi = 0.5, 3.0
    base = unstable_bands(LIGHT, lo, hi)
    width = lambda bands: sum(b.high - b.low for b in bands)  # noqa: E731
    iso = unstable_bands(LIGHT, lo, hi, n_grid=30, method="floquet")
    assert len(iso) == 1 and abs(iso[0].low - base[0].low) < 1e-8 \
        and abs(iso[0].high - base[0].high) < 1e-8
    study = failed_damper_study(LIGHT, lo, hi, fractions=[1.0, 0.5, 0.25, 0.0], n_grid=30)
    widths = np.array([c["width"] for c in study.cases])
    peaks = np.array([c["peak_growth"] for c in study.cases])
    # measured: widths 0.187, 0.241, 0.261, 0.308 and peak growth 0.0056 .. 0.028
    assert abs(widths[0] - width(base)) < 1e-8
    assert np.all(np.diff(widths) > 0) and np.all(np.diff(peaks) > 0)
    assert abs(peaks[0] - base[0].peak_growth) < 1e-9
    assert len(study.cases) == 4


def test_two_bladed_rotor_differs_from_multiblade():
    two = LIGHT.with_(n_blades=2)
    bands2 = unstable_bands(two, 0.5, 3.0, n_grid=40, method="floquet")
    bands4 = unstable_bands(LIGHT, 0.5, 3.0)
    assert bands2 and bands4
    assert all(abs(a.low - bands4[0].low) > 0.1 for a in bands2)
    # the multiblade prediction would be wrong pointwise too
    w = 0.5 * (bands2[0].low + bands2[0].high)
    resp = floquet_response(two, [w])
    assert resp.critical.real[0] > 0 > eigenvalues(LIGHT, w).real.max()


def test_bad_input():
    with pytest.raises(ModelError, match="two-bladed"):
        monodromy(LIGHT.with_(n_blades=2, epsilon=0.6), 1.0)
    with pytest.raises(ModelError, match="omega must be finite"):
        floquet_response(LIGHT, [float("inf")])
    with pytest.raises(ModelError, match="lo < hi"):
        unstable_bands(LIGHT, 2.0, 2.0, method="floquet")
    with pytest.raises(ModelError, match=r"fractions\[0\] must be in \[0, 1\]"):
        failed_damper_study(LIGHT, 0.5, 3.0, fractions=[1.5])
    resp = floquet_response(LIGHT, [1.0, 2.0])
    assert resp.to_dict()["steps"][0] >= 16
    assert np.allclose(resp.eigenvalues.real, resp.growth_rate)
    assert np.allclose(np.exp(resp.eigenvalues * 2 * np.pi / resp.speeds[:, None]),
                       resp.multipliers)
    assert len(resp.to_dataframe()) == 2 * 10


def test_floquet_response_names_its_modes():
    """linear_response on the Floquet route labelled its columns "exponent 1" ... while
    the mode names exist (fixed_frame_modes, used by design's margin). Each column is now
    named at label_speed (the largest growth) as the multiblade modes are named."""
    from groundres import design, linear_response

    g = example("hammond1974")
    near = g.with_rotor(g.rotor.with_blade(0, lag_damper=4067.5 * 0.999999))
    speeds = np.linspace(20.0, 32.0, 5)
    fl = linear_response(near, speeds)
    mb = linear_response(g, speeds)
    assert fl.method == "floquet" and mb.method == "multiblade"
    k = int(np.flatnonzero(speeds == fl.label_speed)[0])
    assert fl.label_speed == speeds[np.argmax(fl.eigenvalues.real.max(axis=1))]
    w = speeds[k]
    for value, name in zip(fl.eigenvalues[k], fl.labels):
        if name in ("collective lag", "differential lag"):
            continue                    # one repeated root: either name fits either vector
        # the same root: equal real part, the frequency equal modulo w, either sign
        gap = np.abs(mb.eigenvalues[k].real - value.real) + np.minimum(
            np.abs((mb.eigenvalues[k].imag - value.imag + w / 2) % w - w / 2),
            np.abs((mb.eigenvalues[k].imag + value.imag + w / 2) % w - w / 2))
        j = int(np.argmin(gap))
        assert gap[j] < 1e-6 * abs(value), (value, name)
        assert name == mb.labels[j], (value, name, mb.labels[j])
    failed = example("hammond1974_failed")
    r = linear_response(failed, np.linspace(20.0, 32.0, 7))
    assert r.method == "floquet" and not [n for n in r.labels if n.startswith("exponent")]
    k = int(np.flatnonzero(r.speeds == r.label_speed)[0])
    top = r.labels[int(np.argmax(r.eigenvalues[k].real))]
    assert top == "regressive lag" == design(failed, 20.0, 32.0, parts="margin").margin.mode
