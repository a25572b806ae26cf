"""Harmonic balance on a d-torus, the AFT and the stability of its solutions (generic layer).

Oracles and tolerance policy:

* the AFT Jacobian: :meth:`TorusBasis.galerkin` is the matrix ``A diag(g) E`` built from
  the definitions (synthesis E, analysis A as dense matrices), to rounding (1e-13);
* van der Pol ``x'' - mu (1 - x^2) x' + x = 0``: the series of the limit cycle at small mu
  (Andersen & Geer, SIAM J. Appl. Math. 42, 1982): frequency ``1 - mu^2/16 + 17 mu^4/3072``
  and amplitude ``2 + mu^2/96 - 1033 mu^4/552960``, both to their O(mu^6) remainder at
  mu = 0.1 (1e-9); the period at mu = 1, 6.663286859323 (the classical value), to 1e-10;
* the Rayleigh oscillator ``x'' - mu (x' - x'^3/3) + x = 0``, whose velocity obeys van der
  Pol's equation: two problems, one physics, the same frequency and velocity series (1e-10);
* spectral convergence: van der Pol's law is a polynomial, the amplitude error against
  the harmonic count falls geometrically (a log-linear fit, every step a factor > 5);
* a quasi-periodically forced linear oscillator: its closed-form response (1e-12), and the
  exact condensation (a linear signal eliminated or solved for: the same solution, 1e-12);
* a forced Duffing oscillator (no free frequency): a long scipy DOP853 simulation's steady
  amplitude (1e-6);
* Hill's method: the Floquet multipliers of single shooting
  (:func:`groundres.numerics.shooting.solve_orbit`) on van der Pol coupled one way to a
  damped oscillator, whose linear block has the closed-form multipliers
  ``exp((-zeta +- i sqrt(1 - zeta^2)) T)``, and Liouville's ``exp(int div f dt)`` (1e-6);
  an unstable cycle (mu < 0) is labelled unstable;
* the invariant-curve multipliers of a 2-torus: van der Pol uncoupled from a forced damped
  oscillator, whose multipliers over the forcing period are those of the two parts,
  ``exp(lambda_vdP T_s)`` (Liouville) and ``exp(-zeta T_s)`` (1e-4, the Runge-Kutta error);
* a forced van der Pol torus against a long scipy simulation: its amplitude (5e-4, the
  window's coverage of the torus) and the simulation staying on the HB torus (1e-6).
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from groundres.errors import ModelError
from groundres.numerics.fourier import TorusBasis, fast_length, grid_interpolate
from groundres.numerics.harmonic_balance import harmonic_balance
from groundres.numerics.harmonic_equations import HarmonicEquations
from groundres.numerics.harmonic_system import HalfTurn, HarmonicSystem
from groundres.numerics.hill import hill_multipliers, torus_multipliers
from groundres.numerics.shooting import floquet_split, solve_orbit, variational_flow


def _vdp_law(mu, signal=0, n=1):
    """``f = mu x^2 x'`` on one signal (the nonlinear part of van der Pol)."""
    def law(u, v):
        x, xd = u[:, 0], v[:, 0]
        return (mu * x * x * xd)[:, None], (2 * mu * x * xd)[:, None, None], \
            (mu * x * x)[:, None, None]
    return law


def _vdp(mu, h, odd=True):
    b = TorusBasis.periodic(h, odd=odd)
    sys_ = HarmonicSystem(b, linear=([[1.0]], [[-mu]], [[1.0]]), nonlinear=_vdp_law(mu),
                          nonlinear_signals=(0,))
    x0 = np.zeros((1, b.n_coefficients))
    x0[0, int(b.mean)] = 2.0
    return harmonic_balance(sys_, x0, [1.0], free=(0,))


def _amplitude(sol, signal=0):
    lo, hi = sol.basis.extremes(sol.coefficients)
    return 0.5 * (hi[signal] - lo[signal])


# -- the Fourier layer ------------------------------------------------------------------

BASES = [TorusBasis.periodic(6), TorusBasis.periodic(7, odd=True),
         TorusBasis.periodic(3, grid=9), TorusBasis.torus(3, 2),
         TorusBasis.torus(5, 3, odd=True), TorusBasis.torus(3, 2, grid=(9, 7)),
         TorusBasis.torus(2, 3, grid=(7, 8))]


@pytest.mark.parametrize("basis", BASES)
def test_synthesis_and_analysis_are_the_series_and_its_quadrature(basis):
    """Oracle: the series summed term by term (cos, sin) at the grid points (and at a grid
    twice as fine), and the trapezoidal quadrature of each coefficient's defining integral,
    on odd and even grid lengths (the real FFT's half spectrum has a Nyquist point only on
    even ones)."""
    rng = np.random.default_rng(3)
    x = rng.standard_normal((2, basis.n_coefficients))
    for grid in (basis.grid, tuple(2 * n for n in basis.grid)):
        th = np.array(np.meshgrid(*[2 * np.pi * np.arange(n) / n for n in grid],
                                  indexing="ij")).reshape(len(grid), -1).T
        m, kk = int(basis.mean), basis.n_harmonics
        ph = th @ basis.harmonics.T
        direct = x[:, m:m + kk] @ np.cos(ph).T + x[:, m + kk:] @ np.sin(ph).T
        if m:
            direct = direct + x[:, :1]
        assert np.allclose(basis.synthesis(x, grid=grid).reshape(2, -1), direct, atol=1e-13)
    th = np.array(np.meshgrid(*basis.angles(), indexing="ij")).reshape(basis.dimension, -1).T
    v = rng.standard_normal((2, basis.n_points))
    ph = th @ basis.harmonics.T
    quad = np.concatenate(([v.mean(axis=1, keepdims=True)] if basis.mean else [])
                          + [2 * v @ np.cos(ph) / v.shape[1], 2 * v @ np.sin(ph) / v.shape[1]],
                          axis=1)
    assert np.allclose(basis.analysis(v.reshape((2,) + basis.grid)), quad, atol=1e-13)
    # off the grid: the series at random angles (evaluate contracts one angle at a time)
    th = rng.uniform(-7.0, 7.0, (11, basis.dimension))
    ph = th @ basis.harmonics.T
    direct = x[:, m:m + kk] @ np.cos(ph).T + x[:, m + kk:] @ np.sin(ph).T
    if m:
        direct = direct + x[:, :1]
    assert np.allclose(basis.evaluate(x, th), direct, atol=1e-12)
    assert np.allclose(basis.evaluate(x[0], th), direct[0], atol=1e-12)


@pytest.mark.parametrize("grid", [(9, 8), (10, 7), (16,)])
def test_grid_interpolation_is_exact_for_what_the_grid_resolves(grid):
    """Oracle: a trigonometric polynomial in closed form, sampled on odd and even grids
    (the last angle's Nyquist mode of an even grid is real: cos 4 theta on 8 points)."""
    def fun(t):
        if len(grid) == 1:
            return 0.3 + np.cos(3 * t[..., 0]) - 0.7 * np.sin(5 * t[..., 0])
        return 0.3 + np.cos(2 * t[..., 0] - 3 * t[..., 1]) + 0.5 * np.sin(t[..., 1]) \
            + 0.2 * np.cos(grid[1] // 2 * t[..., 1] * (grid[1] % 2 == 0))
    axes = np.meshgrid(*[2 * np.pi * np.arange(n) / n for n in grid], indexing="ij")
    samples = fun(np.stack(axes, axis=-1))
    th = np.random.default_rng(5).uniform(0.0, 2 * np.pi, (13, len(grid)))
    assert np.allclose(grid_interpolate(samples, th), fun(th), atol=1e-12)
    both = grid_interpolate(np.stack([samples, 2 * samples]), th)
    assert np.allclose(both, [fun(th), 2 * fun(th)], atol=1e-12)


def test_fast_length_is_scipys():
    """Oracle: ``scipy.fft.next_fast_len`` (the 11-smooth lengths), which the grid sizes
    followed before the FFT moved to numpy's."""
    from scipy.fft import next_fast_len

    lengths = range(1, 3000)
    assert [fast_length(n) for n in lengths] == [next_fast_len(n) for n in lengths]


@pytest.mark.parametrize("basis", BASES)
def test_galerkin_matrix_is_the_aft_jacobian(basis):
    rng = np.random.default_rng(1)
    nc = basis.n_coefficients
    synth = basis.synthesis(np.eye(nc)).reshape(nc, -1).T                 # (points, nc)
    anal = np.stack([basis.analysis(e.reshape(basis.grid)) for e in np.eye(basis.n_points)],
                    axis=1)
    x = rng.standard_normal(nc)
    assert np.allclose(basis.analysis(basis.synthesis(x)), x, atol=1e-13)
    g = rng.standard_normal(basis.grid)
    assert np.allclose(basis.galerkin(g), anal @ np.diag(g.ravel()) @ synth, atol=1e-13)
    sub = np.arange(0, basis.n_harmonics, 2)
    pos = basis.positions(sub)
    assert np.allclose(basis.galerkin(g, sub, sub),
                       (anal @ np.diag(g.ravel()) @ synth)[np.ix_(pos, pos)], atol=1e-13)
    theta = rng.uniform(0.0, 2 * np.pi, (5, basis.dimension))
    assert np.allclose(basis.evaluate(x, theta), grid_interpolate(basis.synthesis(x), theta),
                       atol=1e-12)


def test_galerkin_of_a_function_of_one_angle_is_shared_and_from_a_slice():
    """A grid function that varies along the rotor angle only: its spectrum from one slice
    (``constant=(0,)``) is the full FFT's, and its Galerkin matrix (the AFT Jacobian,
    ``analysis(g * synthesis(X))``, the oracle) is the same on every block of harmonics
    whose first component is a given nonzero k1 (what HarmonicEquations shares)."""
    basis = TorusBasis.torus(5, 3, odd=True)
    rng = np.random.default_rng(7)
    g = np.broadcast_to(rng.standard_normal(basis.grid[1]), basis.grid).copy()
    assert np.allclose(basis.spectrum(g, constant=(0,)), basis.spectrum(g), atol=1e-14)
    nc = basis.n_coefficients
    synth = basis.synthesis(np.eye(nc)).reshape(nc, -1).T
    anal = np.stack([basis.analysis(e.reshape(basis.grid)) for e in np.eye(basis.n_points)],
                    axis=1)
    full = anal @ np.diag(g.ravel()) @ synth
    spec = basis.spectrum(g, constant=(0,))
    blocks = [np.flatnonzero(basis.harmonics[:, 0] == k1) for k1 in (1, 3, 5)]
    mats = [basis.galerkin(None, b, b, spectrum=spec) for b in blocks]
    for b, mat in zip(blocks, mats):
        pos = basis.positions(b)
        assert np.allclose(mat, full[np.ix_(pos, pos)], atol=1e-13)
        assert np.allclose(mat, mats[0], atol=1e-13)


def test_a_basis_that_cannot_resolve_its_harmonics_is_refused():
    with pytest.raises(ModelError, match="grid\\[0\\] must be at least 11"):
        TorusBasis(np.arange(1, 6)[:, None], True, (8,))
    with pytest.raises(ModelError, match="half set"):
        TorusBasis(np.array([[-1, 2]]), False, (8, 8))


# -- periodic solutions --------------------------------------------------------------------

def test_eliminated_blocks_are_the_connected_components_of_their_pattern():
    """The condensation's blocks against a breadth-first search written here: every
    component once, sorted, components of one size stacked, sizes increasing, each size's
    components by their first index (the order the elimination's layout relies on)."""
    from groundres.numerics.harmonic_equations import _blocks

    rng = np.random.default_rng(7)
    for _ in range(60):
        e = int(rng.integers(1, 50))
        pattern = rng.random((e, e)) < 0.08 * rng.random()
        pattern = pattern | pattern.T | np.eye(e, dtype=bool)
        seen, comps = set(), []
        for start in range(e):
            if start in seen:
                continue
            todo, comp = [start], {start}
            while todo:
                i = todo.pop()
                for j in np.flatnonzero(pattern[i]):
                    if int(j) not in comp:
                        comp.add(int(j))
                        todo.append(int(j))
            seen |= comp
            comps.append(sorted(comp))
        want = [np.array([c for c in comps if len(c) == z])
                for z in sorted({len(c) for c in comps})]
        got = _blocks(pattern)
        assert len(got) == len(want)
        for g, w in zip(got, want):
            np.testing.assert_array_equal(g, w)


def test_van_der_pol_matches_its_small_mu_series():
    mu = 0.1
    sol = _vdp(mu, 21)
    assert sol.success and sol.residual < 1e-12
    assert sol.frequencies[0] == pytest.approx(1 - mu ** 2 / 16 + 17 * mu ** 4 / 3072,
                                               abs=1e-9)
    assert _amplitude(sol) == pytest.approx(2 + mu ** 2 / 96 - 1033 * mu ** 4 / 552960,
                                            abs=1e-9)


def test_van_der_pol_period_at_mu_one():
    sol = _vdp(1.0, 41)
    assert 2 * np.pi / sol.frequencies[0] == pytest.approx(6.663286859323, abs=1e-10)


def test_rayleigh_velocity_is_van_der_pol():
    mu, h = 1.5, 31
    b = TorusBasis.periodic(h, odd=True)

    def rayleigh(u, v):
        xd = v[:, 0]
        return (mu * xd ** 3 / 3)[:, None], None, (mu * xd ** 2)[:, None, None]

    sys_ = HarmonicSystem(b, linear=([[1.0]], [[-mu]], [[1.0]]), nonlinear=rayleigh,
                          nonlinear_signals=(0,))
    x0 = np.zeros((1, b.n_coefficients))
    x0[0, 0] = 2.0
    ray = harmonic_balance(sys_, x0, [1.0], free=(0,))
    vdp = _vdp(mu, h)
    assert ray.frequencies[0] == pytest.approx(vdp.frequencies[0], rel=1e-10)
    vel = b.differentiate(ray.coefficients, ray.frequencies)
    assert _amplitude(dataclasses.replace(ray, coefficients=vel)) == \
        pytest.approx(_amplitude(vdp), rel=1e-10)


def test_amplitude_converges_geometrically_in_the_harmonic_count():
    ref = _vdp(1.0, 41)
    counts = np.arange(3, 23, 2)
    sols = [_vdp(1.0, int(h)) for h in counts]
    amp = np.array([abs(_amplitude(s) - _amplitude(ref)) for s in sols])
    freq = np.array([abs(s.frequencies[0] - ref.frequencies[0]) for s in sols])
    # the peak of a truncated series oscillates about the limit: its error has a
    # geometric envelope; the frequency (a smooth functional) falls at every step
    assert np.polyfit(counts, np.log(amp), 1)[0] < -0.5
    assert np.polyfit(counts, np.log(freq), 1)[0] < -1.0
    assert np.all(freq[1:8] < freq[:7] / 5)


def test_forced_duffing_matches_a_long_simulation():
    c, k3, f, w = 0.2, 0.5, 0.3, 1.4
    b = TorusBasis.periodic(15, odd=True)
    grid = np.zeros(b.grid + (1,))
    grid[:, 0] = f * np.cos(b.angles()[0])

    def cubic(u, v):
        return k3 * u ** 3, (3 * k3 * u ** 2)[:, :, None], None

    sys_ = HarmonicSystem(b, linear=([[1.0]], [[c]], [[1.0]]), nonlinear=cubic,
                          nonlinear_signals=(0,), forcing=(grid,))
    x0 = np.zeros((1, b.n_coefficients))
    x0[0, 0] = 0.3
    sol = harmonic_balance(sys_, x0, [w])
    sim = solve_ivp(lambda t, y: [y[1], f * np.cos(w * t) - c * y[1] - y[0] - k3 * y[0] ** 3],
                    (0.0, 400.0), [0.0, 0.0], method="DOP853", rtol=1e-11, atol=1e-12,
                    dense_output=True)
    t = 400.0 - np.linspace(0.0, 2 * np.pi / w, 2000)
    assert _amplitude(sol) == pytest.approx(0.5 * np.ptp(sim.sol(t)[0]), rel=1e-6)
    assert np.allclose(b.evaluate(sol.coefficients, (w * t)[:, None])[0], sim.sol(t)[0],
                       atol=1e-7)


# -- quasi-periodic solutions ------------------------------------------------------------

def _two_tone(keep_linear_signal):
    """``x'' + 2 zeta x' + x + y = F1 cos(theta_1) + F2 sin(theta_2)``, ``y = 2 x'`` (a
    linear second signal), no law: solved with y condensed or kept."""
    zeta, f1, f2 = 0.05, 0.7, 0.2
    b = TorusBasis.torus(2, 2)
    th1, th2 = np.meshgrid(*b.angles(), indexing="ij")
    g = np.zeros(b.grid + (2,))
    g[..., 0] = f1 * np.cos(th1) + f2 * np.sin(th2)
    p0 = np.array([[1.0, 1.0], [0.0, 1.0]])
    p1 = np.array([[2 * zeta, 0.0], [-2.0, 0.0]])
    p2 = np.array([[1.0, 0.0], [0.0, 0.0]])

    def none(u, v):
        return np.zeros_like(u), None, None

    sys_ = HarmonicSystem(b, linear=(p0, p1, p2), nonlinear=none,
                          nonlinear_signals=(0, 1) if keep_linear_signal else (0,),
                          forcing=(g,))
    w = np.array([1.3, math.sqrt(5.0)])
    return b, harmonic_balance(sys_, np.zeros((2, b.n_coefficients)), w), (zeta, f1, f2, w)


def test_quasi_periodically_forced_linear_system_is_exact():
    b, sol, (zeta, f1, f2, w) = _two_tone(False)
    assert sol.success
    for k, (amp, phase) in ((0, (f1, 0.0)), (1, (f2, -0.5 * np.pi))):
        s = 1j * w[k]
        z = amp * np.exp(1j * phase) / (s * s + 2 * zeta * s + 1 + 2 * s)   # y = 2 x'
        unit = [1, 0] if k == 0 else [0, 1]
        i = int(np.flatnonzero(np.all(b.harmonics == unit, axis=1))[0])
        m, kk = int(b.mean), b.n_harmonics
        got = sol.coefficients[0, m + i] - 1j * sol.coefficients[0, m + kk + i]
        assert got == pytest.approx(z, abs=1e-12)
    _, kept, _ = _two_tone(True)
    assert np.allclose(kept.coefficients, sol.coefficients, atol=1e-12)


def _forced_vdp(mu, zeta, force, om, h1=15, coupled=0.0):
    """van der Pol (signal 0, free angle) and a damped oscillator forced at ``om`` (signal 1),
    optionally forcing van der Pol by ``coupled`` times the forcing."""
    b = TorusBasis.torus(h1, 1 if not coupled else 5)
    g = np.zeros(b.grid + (2,))
    g[..., 1] = force * np.cos(b.angles()[1])[None, :]
    g[..., 0] = coupled * np.cos(b.angles()[1])[None, :]
    sys_ = HarmonicSystem(b, linear=(np.eye(2), np.diag([-mu, 2 * zeta]), np.eye(2)),
                          nonlinear=_vdp_law(mu), nonlinear_signals=(0,), forcing=(g,),
                          parameter_angles=(1,))
    x0 = np.zeros((2, b.n_coefficients))
    i = int(np.flatnonzero(np.all(b.harmonics == [1, 0], axis=1))[0])
    x0[0, int(b.mean) + i] = 2.0
    return harmonic_balance(sys_, x0, [1.0, om], free=(0,), parameter=om)


def test_torus_multipliers_of_uncoupled_parts():
    mu, zeta, om = 0.5, 0.05, math.sqrt(2.0)
    sol = _forced_vdp(mu, zeta, 0.7, om)
    assert sol.success
    res = torus_multipliers(sol)
    period = 2 * np.pi / om
    vdp = _vdp(mu, 31)
    x = vdp.basis.synthesis(vdp.coefficients, grid=(4096,))[0]
    lam = mu * np.mean(1.0 - x ** 2)                      # Liouville: mean of div f
    assert abs(res.trivial) == pytest.approx(1.0, abs=1e-4)
    assert sorted(np.abs(res.multipliers)) == pytest.approx(
        sorted([math.exp(lam * period), math.exp(-zeta * period), math.exp(-zeta * period)]),
        rel=1e-4)
    assert res.stable


def test_forced_van_der_pol_torus_matches_a_simulation():
    mu, om, eps = 0.3, math.sqrt(5.0), 0.4
    sol = _forced_vdp(mu, 0.1, 0.0, om, h1=13, coupled=eps)
    assert sol.success and sol.residual < 1e-10
    a = sol.frequencies[0]

    def rhs(t, y):
        return [y[1], mu * (1 - y[0] ** 2) * y[1] - y[0] + eps * np.cos(om * t)]

    t = np.linspace(0.0, 40.0, 400)
    th = np.column_stack([a * t, om * t])
    start = [sol.basis.evaluate(sol.coefficients[0], th[:1])[0],
             sol.basis.evaluate(sol.basis.differentiate(sol.coefficients[0], sol.frequencies),
                                th[:1])[0]]
    sim = solve_ivp(rhs, (0.0, 40.0), start, method="DOP853", rtol=1e-12, atol=1e-12,
                    t_eval=t)
    assert np.allclose(sim.y[0], sol.basis.evaluate(sol.coefficients[0], th), atol=1e-6)
    long = solve_ivp(rhs, (0.0, 800.0), [2.0, 0.0], method="DOP853", rtol=1e-10,
                     atol=1e-10, t_eval=np.linspace(200.0, 800.0, 60000))
    assert _amplitude(sol) == pytest.approx(0.5 * np.ptp(long.y[0]), rel=5e-4)
    assert torus_multipliers(sol).stable


# -- Hill's method ------------------------------------------------------------------------

def _distance(got, want) -> float:
    """Largest distance from each wanted multiplier to the nearest one got (same count)."""
    got, want = np.asarray(got), np.asarray(want)
    assert got.size == want.size
    return float(max(np.min(np.abs(got - w)) for w in want))


def _vdp_driving_oscillator(mu, zeta):
    """x: van der Pol; y'' + 2 zeta y' + y = x (one way): HB solution and shooting orbit."""
    b = TorusBasis.periodic(21)
    sys_ = HarmonicSystem(b, linear=(np.array([[1.0, 0.0], [-1.0, 1.0]]),
                                     np.diag([-mu, 2 * zeta]), np.eye(2)),
                          nonlinear=_vdp_law(mu), nonlinear_signals=(0,))
    x0 = np.zeros((2, b.n_coefficients))
    x0[0, 1] = 2.0
    sol = harmonic_balance(sys_, x0, [1.0], free=(0,))

    def f(y, p):
        x, y1, xd, yd = y
        return np.array([xd, yd, mu * (1 - x * x) * xd - x, x - 2 * zeta * yd - y1])

    def jac(y, p):
        x, _, xd, _ = y
        return np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                         [-2 * mu * x * xd - 1, 0, mu * (1 - x * x), 0],
                         [1, -1, 0, -2 * zeta]])

    flow = variational_flow(f, jac, lambda y, p: np.zeros(4), rtol=1e-12, atol=1e-13)
    th = np.array([[0.0]])
    y0 = np.concatenate([b.evaluate(sol.coefficients, th)[:, 0],
                         b.evaluate(b.differentiate(sol.coefficients, sol.frequencies),
                                    th)[:, 0]])
    orbit = solve_orbit(flow, y0, 2 * np.pi / sol.frequencies[0], 0.0, phase_index=2,
                        tol=1e-11)
    return sol, orbit, f


def test_hill_multipliers_match_shooting_and_closed_forms():
    mu, zeta = 1.0, 0.1
    sol, orbit, f = _vdp_driving_oscillator(mu, zeta)
    assert sol.success and orbit.success
    hill = hill_multipliers(sol)
    _, others = floquet_split(orbit.monodromy, f(orbit.y0, 0.0))
    assert abs(hill.trivial - 1.0) < 1e-6
    assert _distance(hill.multipliers, others) < 1e-6
    period = 2 * np.pi / sol.frequencies[0]
    lin = np.exp((-zeta + 1j * math.sqrt(1 - zeta ** 2)) * period)
    x = sol.basis.synthesis(sol.coefficients[0], grid=(4096,))
    liouville = math.exp(mu * np.mean(1 - x ** 2) * period)
    assert _distance(hill.multipliers, [lin, np.conj(lin), liouville]) < 1e-6
    assert hill.stable


def test_an_unstable_cycle_is_labelled_unstable():
    sol = _vdp(-0.5, 21)                                  # the time-reversed van der Pol
    assert sol.success
    res = hill_multipliers(sol)
    assert not res.stable and res.max_modulus > 1.5


def _from_rest():
    """Van der Pol (mu 0.1) solved from a start at rest (1e-14)."""
    b = TorusBasis.periodic(5, odd=True)
    sys_ = HarmonicSystem(b, linear=([[1.0]], [[-0.1]], [[1.0]]), nonlinear=_vdp_law(0.1),
                          nonlinear_signals=(0,))
    x0 = np.zeros((1, b.n_coefficients))
    x0[0, 0] = 1e-14
    return harmonic_balance(sys_, x0, [1.0], free=(0,))


def test_a_start_at_rest_is_reported_as_failed():
    assert not _from_rest().success


def test_a_failed_solve_says_what_failed():
    """The message of a failure is the failure's, not FAILED's generic "see the message"
    (``lco --example hammond1974_failed --rpm 260 --harmonics 1`` said only that). Oracle:
    what the solution itself shows: the start at rest ends with every coefficient zero (the
    trivial solution, which the message names); two Newton iterations from van der Pol's
    start leave a residual far above the tolerance (the message gives the same residual
    and count as the result's fields)."""
    rest = _from_rest()
    assert np.max(np.abs(rest.coefficients)) < 1e-8
    assert "trivial solution" in rest.message and "see the message" not in rest.message
    b = TorusBasis.periodic(7, odd=True)
    sys_ = HarmonicSystem(b, linear=([[1.0]], [[-1.0]], [[1.0]]), nonlinear=_vdp_law(1.0),
                          nonlinear_signals=(0,))
    x0 = np.zeros((1, b.n_coefficients))
    x0[0, int(b.mean)] = 0.5
    short = harmonic_balance(sys_, x0, [1.3], free=(0,), maxiter=2)
    assert not short.success and short.residual > 1e-6
    assert f"{short.residual:.3g}" in short.message
    assert f"after {short.iterations} iterations" in short.message
    good = _vdp(1.0, 15)
    assert good.success and good.message == good.status.message


def test_equations_derivatives_are_those_of_the_residual():
    sol = _forced_vdp(0.5, 0.05, 0.7, math.sqrt(2.0), h1=5)
    eq = HarmonicEquations(sol.system)
    xn = sol.coefficients[list(sol.system.kept)].ravel() * 1.1
    om, p = sol.frequencies, sol.parameter
    r, jx, dw, dp = eq.evaluate(xn, om, p)
    h = 1e-6
    fd = np.column_stack([(eq.evaluate(xn + h * e, om, p, False)[0]
                           - eq.evaluate(xn - h * e, om, p, False)[0]) / (2 * h)
                          for e in np.eye(xn.size)])
    assert np.allclose(jx, fd, atol=1e-6 * np.abs(fd).max())
    step = np.array([h, 0.0])
    fdw = (eq.evaluate(xn, om + step, p, False)[0] - eq.evaluate(xn, om - step, p, False)[0])
    assert np.allclose(dw[0], fdw / (2 * h), atol=1e-6 * np.abs(fdw).max() / h)
    fdp = (eq.evaluate(xn, om + step[::-1], p + h, False)[0]
           - eq.evaluate(xn, om - step[::-1], p - h, False)[0]) / (2 * h)
    assert np.allclose(dp, fdp, atol=1e-6 * np.abs(fdp).max())


@pytest.mark.parametrize("grid", [(5, 7), (5, 8)])
def test_half_turn_mask_and_check_follow_the_parity_rule(grid):
    """On an odd grid (the spectrum's parity) and an even one (the samples shifted by half
    the grid): ``u_i(theta + pi e_1) = s_i u_i``: harmonic k of signal i is kept iff
    ``s_i (-1)^(k_1) = 1`` (counted by hand on a (1, 2) torus); a coefficient ``cos theta_1``
    between signals of opposite signs and ``cos 2 theta_1`` on the diagonal are equivariant,
    ``cos theta_1`` on the diagonal is not, and a system declaring it is refused."""
    basis = TorusBasis.torus(1, 2, grid=grid)
    turn = HalfTurn(1, (1, -1))
    mask = turn.mask(basis)
    k2 = np.concatenate([[0], basis.harmonics[:, 1], basis.harmonics[:, 1]])
    assert mask[0].tolist() == (k2 % 2 == 0).tolist()
    assert mask[1].tolist() == (k2 % 2 == 1).tolist()
    th1, th2 = np.meshgrid(*basis.angles(), indexing="ij")
    good = np.zeros(basis.grid + (2, 2))
    good[..., 0, 1] = good[..., 1, 0] = np.cos(th2)
    good[..., 0, 0] = 2.0 + np.cos(2 * th2) + np.sin(th1)
    good[..., 1, 1] = 1.0
    bad = good.copy()
    bad[..., 1, 1] += 1e-6 * np.cos(th2)
    assert turn.holds(((good,),), (), basis.grid)
    assert not turn.holds(((bad,),), (), basis.grid)
    assert not turn.holds(((np.ones((2, 2)),),), (), basis.grid)   # a constant coupling
    assert not turn.holds(((good,),), (np.ones(2),), basis.grid)    # a constant force on 2
    assert turn.contains(basis, np.where(mask, 1.0, 0.0))
    assert not turn.contains(basis, np.where(mask, 1.0, 1e-6))
    HarmonicSystem(basis, linear=(good,), symmetry=turn)
    with pytest.raises(ModelError, match="not equivariant"):
        HarmonicSystem(basis, linear=(bad,), symmetry=turn)
    with pytest.raises(ModelError, match="HalfTurn"):
        HarmonicSystem(basis, linear=(good,), symmetry=HalfTurn(1, (1, -1, 1)))
    with pytest.raises(ModelError, match="signs"):
        HalfTurn(1, (1, 0))


def test_rebound_equations_fall_back_to_a_fresh_build_where_the_structure_differs():
    """``HarmonicEquations.rebound`` reuses groups only for a system of the same structure:
    a coefficient that varies along an angle where the template's is constant couples
    other harmonics (other groups): a fresh build. Other numbers (a coupling of the kept
    and eliminated signals removed, a scaling) keep the structure. Oracle: the equations
    built from scratch; residuals and Jacobians agree exactly."""
    b = TorusBasis.torus(3, 2)
    th1, th2 = np.meshgrid(*b.angles(), indexing="ij")

    def system(k):
        return HarmonicSystem(b, linear=(k, np.array([[0.1, 0.0], [0.0, 0.2]]), np.eye(2)),
                              nonlinear=lambda u, v: (u ** 3, 3 * u[..., None] ** 2
                                                      * np.eye(1), None),
                              nonlinear_signals=(0,))

    const = np.broadcast_to(np.array([[1.0, 0.3], [0.3, 2.0]]), b.grid + (2, 2)).copy()
    varying = const.copy()
    varying[..., 0, 1] += 0.2 * np.cos(th2)
    varying[..., 1, 0] += 0.2 * np.cos(th2)
    diag = const.copy()
    diag[..., 0, 1] = diag[..., 1, 0] = 0.0
    template = HarmonicEquations(system(const))
    for k in (varying, diag, 1.5 * const):
        target = system(k)
        rebound, fresh = template.rebound(target), HarmonicEquations(target)
        shares = rebound.groups[0].order is template.groups[0].order
        assert shares == (k is not varying)
        x = 1e-2 * np.random.default_rng(3).standard_normal(fresh.size)
        for u, v in zip(fresh.evaluate(x, [1.1, 1.7], 0.0),
                        rebound.evaluate(x, [1.1, 1.7], 0.0)):
            if u is not None:
                assert np.array_equal(u, v)
