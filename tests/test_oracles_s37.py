"""Independent oracles for the numbers the command line prints (checker s37).

Every oracle here is computed inside the test from the physics, never from groundres's
own functions: the model parameters are read from the shipped TOML files, and the
equations are written out afresh.

The equations (derived from a Lagrangian with sympy by the checker, then hand-coded
here): a hub on gear springs and dampers in x (and y), with n lag-hinged blades at
``psi_k = psi + 2 pi (k - 1) / n`` (first moment S and inertia I about the hinge, hinge
offset e, total translating masses Mx, My = fuselage + n m_b), linearised in the motion:

    blade k: I z'' + C_k z' + (K_z + e S W^2) z - S x'' sin psi_k + S y'' cos psi_k = 0
    x: Mx x'' + Cx x' + Kx x + S sum(-z'' sin psi - 2 W z' cos psi + W^2 z sin psi) = 0
    y: My y'' + Cy y' + Ky y + S sum( z'' cos psi - 2 W z' sin psi - W^2 z cos psi) = 0

For identical blades the Coleman transform ``z_k = b0 + bc cos psi_k + bs sin psi_k +
bd (-1)^k`` is applied numerically (``q = P(t) b``), and the transformed matrices are
checked to be constant; for dissimilar blades Floquet's monodromy over one revolution is
integrated with scipy's DOP853. The paper's nondimensional set is the same system with
``p0 = M = I = 1``, ``S = sqrt(2 eps / n)``, ``e = nu0^2 / S``, ``Cx = 2 n0``,
``C_k = 2 nb``; with the hydraulic damper ``x'|x'|`` the Coleman form of the x-only
rotor is (x = x~, b = the cyclic lag of that stand-in)

    x'' + 2 n0 x' + x'|x'| + x - sqrt(2 eps) bs'' = 0
    2 bc'' + 4 nb bc' + 4 W bs' + 2 W^2 (nu0^2 - 1) bc + (4 nb W + 2 W') bs = 0
    -sqrt(2 eps) x'' + 2 bs'' - 4 W bc' + 4 nb bs' - (4 nb W + 2 W') bc + 2 W^2 (nu0^2 - 1) bs = 0

(the ``W'`` terms from the same Lagrangian with ``psi = theta(t)``).
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, fsolve, minimize_scalar

import groundres as gr

DATA = Path(gr.__file__).parent / "data"


# -- the oracle: hand-linearised individual-blade equations ---------------------------
class Rotorcraft:
    """Dimensional hub-and-blades model (x, or x and y) from the equations above."""

    def __init__(self, n, S, I, e, Cz, Kz, Mx, Kx, Cx, My=None, Ky=None, Cy=None):
        self.n, self.S, self.I, self.e, self.Kz = n, S, I, e, Kz
        self.Cz = np.broadcast_to(np.asarray(Cz, float), (n,)).copy()
        self.Mx, self.Kx, self.Cx, self.My, self.Ky, self.Cy = Mx, Kx, Cx, My, Ky, Cy
        self.nf = 1 if My is None else 2

    @property
    def p0(self):
        return math.sqrt(self.Kx / self.Mx)

    def scaled(self, lag=1.0, gear=1.0, Cz=None):
        """A copy with the lag dampers (or ``Cz``) and the gear dampers scaled."""
        out = Rotorcraft(self.n, self.S, self.I, self.e, self.Cz * lag if Cz is None else Cz,
                         self.Kz, self.Mx, self.Kx, self.Cx * gear, self.My, self.Ky,
                         None if self.Cy is None else self.Cy * gear)
        return out

    def mck(self, W, t):
        n, nf = self.n, self.nf
        N = nf + n
        psi = W * t + 2 * np.pi * np.arange(n) / n
        s, c = np.sin(psi), np.cos(psi)
        M, C, K = np.zeros((N, N)), np.zeros((N, N)), np.zeros((N, N))
        M[0, 0], C[0, 0], K[0, 0] = self.Mx, self.Cx, self.Kx
        M[0, nf:], C[0, nf:], K[0, nf:] = -self.S * s, -2 * W * self.S * c, W * W * self.S * s
        if nf == 2:
            M[1, 1], C[1, 1], K[1, 1] = self.My, self.Cy, self.Ky
            M[1, nf:], C[1, nf:], K[1, nf:] = self.S * c, -2 * W * self.S * s, -W * W * self.S * c
        for k in range(n):
            j = nf + k
            M[j, j], C[j, j], K[j, j] = self.I, self.Cz[k], self.Kz + self.e * self.S * W * W
            M[j, 0] = -self.S * s[k]
            if nf == 2:
                M[j, 1] = self.S * c[k]
        return M, C, K

    def first_order(self, W, t):
        M, C, K = self.mck(W, t)
        N = M.shape[0]
        Mi = np.linalg.inv(M)
        return np.block([[np.zeros((N, N)), np.eye(N)], [-Mi @ K, -Mi @ C]])

    def coleman(self, W, t=0.0):
        """The multiblade state matrix, by the transform ``q = P(t) b`` applied numerically."""
        n, nf = self.n, self.nf
        psi = W * t + 2 * np.pi * np.arange(n) / n
        cols = [(np.ones(n), np.zeros(n), np.zeros(n))]
        for h in range(1, (n - 1) // 2 + 1):
            cols.append((np.cos(h * psi), -h * W * np.sin(h * psi), -(h * W) ** 2 * np.cos(h * psi)))
            cols.append((np.sin(h * psi), h * W * np.cos(h * psi), -(h * W) ** 2 * np.sin(h * psi)))
        if n % 2 == 0:
            alt = (-1.0) ** np.arange(n)
            cols.append((alt, 0 * alt, 0 * alt))
        P = [np.zeros((nf + n, nf + n)) for _ in range(3)]
        P[0][:nf, :nf] = np.eye(nf)
        for j, col in enumerate(cols):
            for d in range(3):
                P[d][nf:, nf + j] = col[d]
        M, C, K = self.mck(W, t)
        Mb = P[0].T @ M @ P[0]
        Cb = P[0].T @ (2 * M @ P[1] + C @ P[0])
        Kb = P[0].T @ (M @ P[2] + C @ P[1] + K @ P[0])
        N = nf + n
        Mi = np.linalg.inv(Mb)
        return np.block([[np.zeros((N, N)), np.eye(N)], [-Mi @ Kb, -Mi @ Cb]])

    def growth(self, W):
        return float(np.max(np.linalg.eigvals(self.coleman(W)).real))

    def floquet_growth(self, W, rtol=1e-10):
        N = 2 * (self.nf + self.n)
        T = 2 * np.pi / W
        sol = solve_ivp(lambda t, y: (self.first_order(W, t) @ y.reshape(N, N)).ravel(),
                        (0, T), np.eye(N).ravel(), method="DOP853", rtol=rtol, atol=1e-13)
        mu = np.linalg.eigvals(sol.y[:, -1].reshape(N, N))
        return float(np.log(np.max(np.abs(mu))) / T)


def helicopter(name, lag_dampers=None):
    d = tomllib.loads((DATA / f"{name}.toml").read_text())["helicopter"]
    n, mb = d["n_blades"], d["blade_mass_kg"]
    Cz = d.get("lag_dampers_N_m_s_per_rad", d["lag_damper_N_m_s_per_rad"])
    kw = dict(n=n, S=d["first_moment_kg_m"], I=d["lag_inertia_kg_m2"], e=d["hinge_offset_m"],
              Cz=Cz if lag_dampers is None else lag_dampers,
              Kz=d.get("lag_spring_N_m_per_rad", 0.0), Mx=d["fuselage_mass_kg"] + n * mb,
              Kx=d["gear_stiffness_N_per_m"], Cx=d["gear_damping_N_s_per_m"])
    if "fuselage_mass_y_kg" in d:
        kw.update(My=d["fuselage_mass_y_kg"] + n * mb, Ky=d["gear_stiffness_y_N_per_m"],
                  Cy=d["gear_damping_y_N_s_per_m"])
    return Rotorcraft(**kw)


def paper_set():
    return tomllib.loads((DATA / "tongue1984.toml").read_text())["model"]


def paper_rotor(eps, nu0, n0, nb, n=4, pb0=0.0):
    S = math.sqrt(2 * eps / n)
    return Rotorcraft(n=n, S=S, I=1.0, e=nu0 ** 2 / S, Cz=2 * nb, Kz=pb0 ** 2,
                      Mx=1.0, Kx=1.0, Cx=2 * n0)


def rad_s(rpm):
    return rpm * math.pi / 30.0


def peak(g, lo, hi, n=80):
    """Largest value of ``g`` on [lo, hi]: a grid, then a bounded refinement."""
    w = np.linspace(lo, hi, n)
    v = np.array([g(x) for x in w])
    i = int(np.argmax(v))
    a, b = w[max(i - 1, 0)], w[min(i + 1, n - 1)]
    r = minimize_scalar(lambda x: -g(x), bounds=(a, b), method="bounded",
                        options={"xatol": 1e-9})
    return max((v[i], w[i]), (-r.fun, r.x))


# -- 1. linear / critical band edges ----------------------------------------------------
def test_coleman_transform_of_blade_equations_is_constant():
    """Oracle self-check: the numerically transformed hammond1974 (x-y) matrices do not
    depend on time, and the Floquet exponents of the blade equations have the same real
    parts (so the oracle's two routes agree before they are used on groundres)."""
    h = helicopter("hammond1974")
    W = rad_s(240.0)
    B0, B1 = h.coleman(W, 0.0), h.coleman(W, 0.37)
    assert np.max(np.abs(B0 - B1)) < 1e-9 * np.max(np.abs(B0))
    assert h.floquet_growth(W) == pytest.approx(h.growth(W), abs=1e-8)


def test_tongue1984_band_edges_and_peak_against_blade_equations():
    """``groundres linear --example tongue1984``: band [0.98201194, 1.64067432] and peak
    growth 0.0809911 at omega~ 1.33714. Oracle: the sign change of the largest real part
    of the Coleman-transformed individual-blade equations (module docstring), root-found
    by Brent; the peak by a bounded maximisation."""
    p = paper_set()
    rotor = paper_rotor(p["epsilon"], p["nu0"], p["n0"], p["nb"], p["n_blades"], p["pb0"])
    lo = brentq(rotor.growth, 0.9, 1.1, xtol=1e-13)
    hi = brentq(rotor.growth, 1.5, 1.8, xtol=1e-13)
    g_peak, w_peak = peak(rotor.growth, lo, hi, 40)
    bands = gr.unstable_bands(gr.example("tongue1984"))
    assert len(bands.bands) == 1
    band = bands.bands[0]
    assert band.low == pytest.approx(lo, rel=1e-10)
    assert band.high == pytest.approx(hi, rel=1e-10)
    assert band.peak_growth == pytest.approx(g_peak, rel=1e-9)


def test_hammond1974_xy_growth_rates_and_stability_against_blade_equations():
    """``groundres linear --example hammond1974``: no unstable band on 50-400 rpm and its
    growth rates (1/s). Oracle: the Coleman-transformed x-y blade equations; the largest
    real part is negative on the whole range (its peak -0.3296 1/s near 251 rpm)."""
    h = helicopter("hammond1974")
    model = gr.example("hammond1974")
    rpm = np.array([50.0, 155.0, 251.0, 330.0, 400.0])
    response = gr.linear_response(model, rpm=rpm)
    mine = np.array([h.growth(rad_s(r)) for r in rpm])
    theirs = np.max(response.eigenvalues.real, axis=1)
    np.testing.assert_allclose(theirs, mine, rtol=1e-9)
    g_peak, _ = peak(lambda r: h.growth(rad_s(r)), 50.0, 400.0, 60)
    assert g_peak < -0.3
    assert gr.unstable_bands(model, rpm=(50.0, 400.0)).bands == ()


def test_hammond1974_failed_damper_band_edges_by_own_floquet():
    """``groundres linear --example hammond1974_failed``: 210.3711277-307.0754537 rpm.
    Oracle: Floquet multipliers of the individual-blade equations (blade 1's damper 0),
    monodromy over one revolution by scipy DOP853 (rtol 1e-10): the largest log-modulus
    changes sign within 1e-4 rpm of each reported edge (the checker's Brent root of it:
    210.37112772, 307.07545367). Narrow ranges keep the groundres side fast."""
    h = helicopter("hammond1974_failed")
    g = lambda r: h.floquet_growth(rad_s(r))
    model = gr.example("hammond1974_failed")
    lo = gr.unstable_bands(model, rpm=(200.0, 220.0)).bands[0].low * 30 / math.pi
    hi = gr.unstable_bands(model, rpm=(300.0, 315.0)).bands[-1].high * 30 / math.pi
    assert h.p0 == pytest.approx(12.14773583443688, rel=1e-12)   # sqrt(Kx / (M_f + n m_b))
    d = 1e-4
    assert g(lo - d) < 0 < g(lo + d)
    assert g(hi - d) > 0 > g(hi + d)


# -- 2. design ------------------------------------------------------------------------
def test_design_least_lag_and_gear_damping_hammond1974():
    """``groundres design --example hammond1974``: least lag damper 2982.597 N m s/rad,
    least gear factor 0.689777. Oracle: the peak growth over 50-400 rpm of the
    Coleman-transformed x-y blade equations with every lag damper (or both gear dampers)
    scaled changes sign within 1e-5 (relative) of each answer (the checker's Brent roots:
    2982.59738, 0.68977696)."""
    h = helicopter("hammond1974")
    d = gr.design(gr.example("hammond1974"), parts=("lag", "gear"))

    def worst(model):
        return peak(lambda r: model.growth(rad_s(r)), 50.0, 400.0, 30)[0]

    c0, lag, gear, e = h.Cz[0], d.lag.value, d.gear.value, 1e-5
    assert worst(h.scaled(lag=(1 - e) * lag / c0)) > 0 > worst(h.scaled(lag=(1 + e) * lag / c0))
    assert worst(h.scaled(gear=(1 - e) * gear)) > 0 > worst(h.scaled(gear=(1 + e) * gear))


def test_design_gear_factor_tongue1984_unstable_again():
    """``groundres design --example tongue1984``: least gear factor 17.9207 on omega~
    0.5-8, and twice that is unstable again (at omega~ 8). Oracle: the peak growth of the
    Coleman-transformed blade equations with n0~ scaled (a grid of 300 and a bounded
    refinement on [0.5, 8])."""
    p = paper_set()

    def worst(f):
        rotor = paper_rotor(p["epsilon"], p["nu0"], f * p["n0"], p["nb"])
        return peak(rotor.growth, 0.5, 8.0, 150)[0]

    d = gr.design(gr.example("tongue1984"), parts=("gear",))
    f = d.gear.value
    assert worst(0.999 * f) > 0 > worst(1.001 * f)
    assert d.gear.unstable_again and worst(2.0 * f) > 0


def test_failed_damper_one_blade_quarter_band_hammond1974():
    """``groundres linear --example hammond1974 --lag-dampers 1016.875,4067.5,4067.5,4067.5``
    (the 25 % case of ``groundres design``'s failed_dampers, which prints the same band):
    unstable on 235.0349-273.8612 rpm. Oracle: own Floquet (DOP853) growth
    changes sign within 1e-4 rpm of both edges (checker's Brent roots 235.03492165,
    273.86116938)."""
    h = helicopter("hammond1974")
    c = h.Cz[0]
    q = h.scaled(Cz=[0.25 * c, c, c, c])
    g = lambda r: q.floquet_growth(rad_s(r))
    model = gr.example("hammond1974").with_parameters(lag_dampers=(0.25 * c, c, c, c))
    bands = gr.unstable_bands(model, rpm=(225.0, 285.0)).bands
    assert len(bands) == 1
    lo, hi = (v * 30 / math.pi for v in (bands[0].low, bands[0].high))
    d = 1e-4
    assert g(lo - d) < 0 < g(lo + d)
    assert g(hi - d) > 0 > g(hi + d)


# -- 3. the describing-function junction ------------------------------------------------
def test_describing_function_junction_tongue1984_singular_point_of_own_determinant():
    """``groundres critical --example tongue1984``: nb~ = 0.0364999966 at omega~ 2.2927083,
    a~ 1.692305, X~ 0.790729. Oracle: Delta(s, c) = det(s I - B(c)) of the numerically
    Coleman-transformed blade equations, affine in the fuselage damping c; the harmonic
    condition Im(Delta0 conj Delta1) = 0 and its a- and omega-derivatives (central
    differences) vanish together at the junction (fsolve); X from c = 2 n0 + 8 a X / (3 pi).
    The paper (Fig. 9): the branches join between nb~ = 0.036 and 0.037 (the fitted set is
    built to put the DF junction at 0.0365, so this only confirms the fit)."""
    p = paper_set()

    def delta(a, w, nb, c):
        B = paper_rotor(p["epsilon"], p["nu0"], c / 2, nb).coleman(w)
        return np.linalg.det(1j * a * np.eye(B.shape[0]) - B)

    def F(a, w, nb):
        d0 = delta(a, w, nb, 0.0)
        d1 = delta(a, w, nb, 1.0) - d0
        return np.imag(d0 * np.conj(d1)) / abs(d1) ** 2

    h = 1e-5

    def system(u):
        a, w, nb = u
        return [F(a, w, nb), (F(a + h, w, nb) - F(a - h, w, nb)) / (2 * h),
                (F(a, w + h, nb) - F(a, w - h, nb)) / (2 * h)]

    a, w, nb = fsolve(system, [1.69, 2.29, 0.0365], xtol=1e-13)
    d0 = delta(a, w, nb, 0.0)
    c = (-(d0 / (delta(a, w, nb, 1.0) - d0))).real
    X = 3 * math.pi * (c - 2 * p["n0"]) / (8 * a)
    j = gr.junction(gr.example("tongue1984"))
    assert j.nb == pytest.approx(nb, rel=1e-7)
    assert j.omega == pytest.approx(w, rel=2e-6)
    assert j.frequency == pytest.approx(a, rel=2e-6)
    assert j.amplitude == pytest.approx(X, rel=2e-6)
    assert 0.036 < nb < 0.037


def _df_residual(p, nb):
    """``F(a, w)``: minus the imaginary part of the fuselage damping c that makes s = i a a
    root of det(s I - B(c)) (B: the Coleman-transformed blade equations, affine in c), so
    F = 0 is the describing function's curve (X from c = 2 n0 + 8 a X / (3 pi))."""
    def delta(a, w, c):
        B = paper_rotor(p["epsilon"], p["nu0"], c / 2, nb).coleman(w)
        return np.linalg.det(1j * a * np.eye(B.shape[0]) - B)

    def F(a, w):
        d0 = delta(a, w, 0.0)
        d1 = delta(a, w, 1.0) - d0
        return np.imag(d0 * np.conj(d1)) / abs(d1) ** 2, (-(d0 / d1)).real
    return F


def test_describing_function_gap_at_nb_004_against_own_determinant_and_paper():
    """``groundres lco --example tongue1984`` (nb~ = 0.04, Fig. 12): no limit cycle between
    the left branch's fold A (omega~ 1.87439) and the right branch's first fold (3.05453);
    the triple-valued fold C at 1.63847. Oracle: the folds of the curve F(a, w) = 0 of
    ``_df_residual`` (F = dF/da = 0, fsolve, central differences). The paper: "zero
    amplitude is the only solution from about omega = 1.8 up to about 3.1" (the fitted set
    puts the ends 4.1 % high and 1.5 % low: docs/limit_cycles.md section 6)."""
    p = paper_set()
    F = _df_residual(p, p["nb"])
    h = 1e-6
    mine = []
    for guess in ((1.0989, 1.6385), (1.3732, 1.8744), (2.2629, 3.0545)):
        a, w = fsolve(lambda u: [F(*u)[0], (F(u[0] + h, u[1])[0] - F(u[0] - h, u[1])[0]) / (2 * h)],
                      guess, xtol=1e-10)
        X = 3 * math.pi * (F(a, w)[1] - 2 * p["n0"]) / (8 * a)
        mine.append((w, X))
    folds = sorted(gr.branches(gr.example("tongue1984")).folds, key=lambda f: f.speed)
    assert len(folds) == 3
    for f, (w, X) in zip(folds, mine):
        assert f.speed == pytest.approx(w, rel=1e-7)
        assert f.amplitude == pytest.approx(X, rel=1e-6)
    assert abs(mine[1][0] - 1.8) / 1.8 < 0.05 and abs(mine[2][0] - 3.1) / 3.1 < 0.05


# -- 4./5./6. time domain ---------------------------------------------------------------
def _paper_rhs(p, nb, W, dW=lambda t: 0.0):
    r = math.sqrt(2 * p["epsilon"])
    Mi = np.linalg.inv(np.array([[1, 0, -r], [0, 2, 0], [-r, 0, 2.0]]))
    n0, nu0 = p["n0"], p["nu0"]

    def f(t, y):
        w, dw = W(t), dW(t)
        q, v = y[:3], y[3:]
        k = 2 * w * w * (nu0 ** 2 - 1)
        g = 4 * nb * w + 2 * dw
        F = np.array([2 * n0 * v[0] + v[0] * abs(v[0]) + q[0],
                      4 * nb * v[1] + 4 * w * v[2] + k * q[1] + g * q[2],
                      -4 * w * v[1] + 4 * nb * v[2] - g * q[1] + k * q[2]])
        return np.concatenate([v, -Mi @ F])
    return f


def _half_range_cycles(t, x):
    """Half peak-to-peak of each cycle (a maximum and the following minimum), extremes
    refined by parabolas; returns (times of the maxima, amplitudes)."""
    dt = t[1] - t[0]

    def refine(k):
        y0, y1, y2 = x[k - 1], x[k], x[k + 1]
        d = y0 - 2 * y1 + y2
        o = 0.5 * (y0 - y2) / d if d else 0.0
        return t[k] + o * dt, y1 - 0.25 * (y0 - y2) * o
    imax = np.nonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]))[0] + 1
    imin = np.nonzero((x[1:-1] < x[:-2]) & (x[1:-1] <= x[2:]))[0] + 1
    mx = np.array([refine(k) for k in imax])
    mn = np.array([refine(k) for k in imin])
    out = []
    for tm, vm in mx:
        k = np.searchsorted(mn[:, 0], tm)
        if k < len(mn):
            out.append((tm, 0.5 * (vm - mn[k, 1])))
    out = np.array(out)
    return out[:, 0], out[:, 1]


def test_spinup_peak_tongue1984_against_own_ramp_integration():
    """``groundres spinup --example tongue1984 --omega-from 1.2 --omega-to 1.95 --rate 0.01``
    from x~ = 0.1: the largest cycle (half peak-to-peak) on the ramp, and the final state at
    rest (1.95 lies in the paper's gap, "zero amplitude is the only solution from about 1.8
    up to 3.1"). Oracle: the Coleman form with the ramp's W' terms (module docstring),
    scipy DOP853 at rtol 1e-11, cycles measured as a maximum and the following minimum."""
    p = paper_set()
    w0, w1, rate = 1.2, 1.95, 0.01
    T = (w1 - w0) / rate
    f = _paper_rhs(p, p["nb"], lambda t: w0 + rate * min(t, T),
                   lambda t: rate if t < T else 0.0)
    y0 = np.zeros(6)
    y0[0] = 0.1
    sol = solve_ivp(f, (0, T), y0, method="DOP853", rtol=1e-11, atol=1e-13, dense_output=True)
    t = np.linspace(0, T, 100001)
    tm, amp = _half_range_cycles(t, sol.sol(t)[0])
    k = int(np.argmax(amp))
    s = gr.spinup(gr.example("tongue1984"), w0, w1, rate, rtol=1e-10)
    assert s.final_state.name == "REST"
    assert s.peak_amplitude == pytest.approx(amp[k], rel=2e-5)
    assert np.max(s.env_amplitude) == pytest.approx(amp[k], rel=2e-5)
    assert s.peak_speed == pytest.approx(w0 + rate * tm[k], abs=0.01)


def _df_seed(p, w, nb, a, X):
    """A harmonic start x~ = X cos(a tau), the cyclic lag from the linear lag equations."""
    s = 1j * a
    k = 2 * w * w * (p["nu0"] ** 2 - 1)
    A = np.array([[2 * s * s + 4 * nb * s + k, 4 * w * s + 4 * nb * w],
                  [-4 * w * s - 4 * nb * w, 2 * s * s + 4 * nb * s + k]])
    b = np.linalg.solve(A, [0, math.sqrt(2 * p["epsilon"]) * s * s * X])
    y = np.array([X, b[0].real, b[1].real, 0.0, (s * b[0]).real, (s * b[1]).real])
    return np.concatenate([y[[0, 1, 2, 4, 5]], [2 * math.pi / a]])


def _own_orbit(p, w, nb, u0):
    """Own shooting for a periodic orbit of the Coleman form at constant speed ``w``
    (unknowns: the state with x'(0) = 0 and the period; Newton, fsolve given the exact
    Jacobian from the variational equations, from ``u0``). Returns the period, the half
    peak-to-peak of x~, the residual and the largest non-trivial multiplier modulus."""
    f = _paper_rhs(p, nb, lambda t: w)
    r = math.sqrt(2 * p["epsilon"])
    Mi = np.linalg.inv(np.array([[1, 0, -r], [0, 2, 0], [-r, 0, 2.0]]))
    k = 2 * w * w * (p["nu0"] ** 2 - 1)
    C = np.array([[2 * p["n0"], 0, 0], [0, 4 * nb, 4 * w], [0, -4 * w, 4 * nb]])
    K = np.array([[1, 0, 0], [0, k, 4 * nb * w], [0, -4 * nb * w, k]])
    free = [0, 1, 2, 4, 5]

    def variational(t, Y):
        y, P = Y[:6], Y[6:].reshape(6, 6)
        J = np.zeros((6, 6))
        J[:3, 3:] = np.eye(3)
        Cv = C.copy()
        Cv[0, 0] += 2 * abs(y[3])                  # d(v|v|)/dv
        J[3:, :3], J[3:, 3:] = -Mi @ K, -Mi @ Cv
        return np.concatenate([f(t, y), (J @ P).ravel()])

    memo = {}

    def shoot(u):
        key = np.asarray(u, float).tobytes()
        if key not in memo:                 # fsolve asks for G and dG at the same points
            y = np.zeros(6)
            y[free] = u[:5]
            Y = solve_ivp(variational, (0, u[5]), np.concatenate([y, np.eye(6).ravel()]),
                          method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
            memo[key] = (y, Y[:6], Y[6:].reshape(6, 6))
        return memo[key]

    def G(u):
        y, yT, _ = shoot(u)
        return yT - y

    def dG(u):
        _, yT, P = shoot(u)
        return np.column_stack([P[:, free] - np.eye(6)[:, free], f(u[5], yT)])
    u = fsolve(G, u0, fprime=dG, xtol=1e-12)
    y, yT, P = shoot(u)
    tt = np.linspace(0, u[5], 4001)
    x = solve_ivp(f, (0, u[5]), y, method="DOP853", rtol=1e-12, atol=1e-14,
                  t_eval=tt).y[0]
    mu = np.linalg.eigvals(P)
    nontrivial = np.delete(mu, np.argmin(np.abs(mu - 1.0)))   # drop the trivial one
    return u[5], 0.5 * (x.max() - x.min()), np.max(np.abs(yT - y)), float(np.max(np.abs(nontrivial)))


def test_simulate_periodic_above_band_tongue1984_against_own_orbit():
    """``groundres simulate --example tongue1984 --omega 1.65`` (above the upper band edge
    1.6407, where the zero solution is stable): periodic, x~ 0.782885, a~ 1.2226045.
    Oracle: own shooting (``_own_orbit``), started from a harmonic guess at simulate's
    amplitude and frequency; the orbit is stable (multipliers inside the unit circle), so
    'periodic' is the right class, and its half peak-to-peak and frequency are simulate's.
    Tolerance: simulate measures the half peak-to-peak on 32 samples per period of the
    fastest motion with parabolic vertices; on this orbit (3rd harmonic 1.6 % of the
    fundamental) that leaves ~1e-5 (0.782885 at 32, 0.78289385 at 128 samples, against
    the orbit's 0.78289388)."""
    p = paper_set()
    s = gr.simulate(gr.example("tongue1984"), 1.65)
    u0 = _df_seed(p, 1.65, p["nb"], s.frequency, s.amplitudes["x"])
    T, amp, res, mu = _own_orbit(p, 1.65, p["nb"], u0)
    assert res < 1e-9 and mu < 1.0
    assert s.status.name == "PERIODIC"
    assert s.amplitudes["x"] == pytest.approx(amp, rel=3e-5)
    assert s.frequency == pytest.approx(2 * math.pi / T, rel=1e-6)


def test_orbit_tongue1984_against_own_shooting():
    """``groundres orbit --example tongue1984 --omega 1.5``: the one exact orbit, period
    5.619307, half peak-to-peak 0.842767, stable (largest multiplier 0.91798). Oracle: own
    shooting (``_own_orbit``) from a harmonic guess at the describing function's cycle
    (a~ 1.1194, X~ 0.8508, as groundres lco prints it: only the start of Newton)."""
    p = paper_set()
    T, amp, res, mu = _own_orbit(p, 1.5, p["nb"], _df_seed(p, 1.5, p["nb"], 1.1194, 0.8508))
    orbits = gr.periodic_orbits(gr.example("tongue1984"), 1.5)
    good = [o for o in orbits.orbits if o.success]
    assert res < 1e-9 and len(good) == 1 and good[0].stable
    assert good[0].period == pytest.approx(T, rel=1e-8)
    assert good[0].amplitudes["x"] == pytest.approx(amp, rel=1e-7)
    assert np.max(np.abs(good[0].multipliers)) == pytest.approx(mu, rel=1e-5)


# -- 6. reliability ---------------------------------------------------------------------
def test_reliability_uniform_lag_damper_hammond1974_against_exact_probability(tmp_path):
    """``groundres reliability`` on hammond1974 with every lag damper uniform on
    [2000, 4000] N m s/rad (no failures), 256 scrambled Sobol' samples, at 245, 253 and
    260 rpm. Oracle: at each speed the sample is unstable exactly when its damper is
    below the critical damper c*(W) where the largest real part of the Coleman-transformed
    x-y blade equations crosses zero (Brent), so P = (c* - 2000) / 2000; in one dimension
    the 256 scrambled Sobol' points put one point in each 1/256 of the range, so the
    estimate is within 1/256 of P. "Anywhere" is the largest of them (the events nest).
    (The checker's 4096-sample run on 240-265 rpm agreed to 2.1e-4 at every speed.)"""
    text = (DATA / "hammond1974.toml").read_text() + (
        "\n[uncertainty]\nsamples = 256\nmethod = \"qmc\"\nseed = 3\n\n"
        "[uncertainty.parameters]\n"
        "lag_damper_N_m_s_per_rad = {distribution = \"uniform\", low = 2000.0, high = 4000.0}\n")
    path = tmp_path / "h.toml"
    path.write_text(text)
    from groundres.studies.uncertainty import read_uncertainty

    model = gr.load_model(path)
    rpm = np.array([245.0, 253.0, 260.0])
    result = gr.reliability(model, read_uncertainty(path, model=model), rad_s(rpm),
                            samples=256, sobol_samples=0)
    h = helicopter("hammond1974")
    c0 = h.Cz[0]
    exact = []
    for r in rpm:
        c = brentq(lambda c: h.scaled(lag=c / c0).growth(rad_s(r)), 1000.0, 4067.5, xtol=1e-6)
        exact.append((c - 2000.0) / 2000.0)
    np.testing.assert_allclose(np.asarray(result.probability, float), exact, atol=1 / 256 + 1e-12)
    assert abs(result.anywhere.estimate - max(exact)) <= 1 / 256 + 1e-12
