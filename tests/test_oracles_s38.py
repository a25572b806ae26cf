"""Independent oracles for user-written model files (checker s38).

The shipped examples are checked in ``test_oracles_s37.py``; these tests write model files
of kinds the examples do not cover (3 and 5 blades, roll and pitch with a hub height, a
dissimilar rotor with nonlinear gear dampers, other damper laws) from the shipped
``hammond1974_hydraulic`` file and check groundres's answers on them against an oracle
derived and coded here, never from groundres's equations:

* one blade's Lagrangian (sympy) on a hub at ``(x + h theta, y - h phi)`` (roll phi about
  x, pitch theta about y, hub height h), blade points at ``hub + e u(psi) + r u(psi + z)``,
  ``u(a) = (cos a, sin a)``, ``psi = W t + 2 pi (k - 1) / n``; blade mass m, first moment S
  and inertia I about the hinge; Lagrange's equations linearised in the motion (linear
  blade kinematics, as the docs state the equations are), each entry ``a0 + ac cos psi +
  as sin psi``. The fuselage masses and the roll/pitch inertias are the file's, without
  the blades (the blades' m, m h, m h^2 come out of the Lagrangian): this reading of the
  keys reproduces groundres to 1e-13; the other reading (inertia with the blades) is off
  by 0.5 % at the band edge and 13 % in peak growth;
* the gear and lag dampers as generalised forces: linear ``C q'`` plus each element's law
  of ``docs/nonlinear_elements.md`` written out here;
* stability: the eigenvalues of the Coleman-transformed equations (applied numerically,
  checked constant in time) for identical blades, Floquet multipliers over one revolution
  (scipy DOP853, rtol 1e-10) for dissimilar ones;
* steady states: scipy ``solve_ivp(DOP853, rtol 1e-10, atol 1e-12)`` of the autonomous
  multiblade form (identical blades, laws on fuselage coordinates) or of the individual-
  blade equations. Long runs (150 s from 0.05 m for periodic cycles, 500 s for the tori)
  were made by the checker (report); here each run starts from harmonic balance's own
  state (``LimitCycle.state``) and runs long enough for the stable cycle to attract any
  error in that start (the cycles' multipliers 0.80-0.95 per period, their rates
  -0.2 to -0.6 1/s), so the answer is the oracle's, not the start's.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

import groundres as gr

DATA = Path(gr.__file__).parent / "data"
BASE = (DATA / "hammond1974_hydraulic.toml").read_text()
COORDS = ("x", "y", "roll", "pitch")


# -- the oracle's equations ---------------------------------------------------------
def _derive():
    t = sp.symbols("t")
    W, h, e, S, I, m, p0, tau, eps = sp.symbols("W h e S I m psi0 tau eps")
    f = [sp.Function(nm)(t) for nm in ("x", "y", "ph", "th", "z")]
    x, y, ph, th, z = f
    psi = W * t + p0
    vx, vy = sp.diff(x + h * th, t), sp.diff(y - h * ph, t)
    zd = sp.diff(z, t)
    T = (sp.Rational(1, 2) * m * (vx ** 2 + vy ** 2)
         + m * e * W * (-vx * sp.sin(psi) + vy * sp.cos(psi))
         + S * (W + zd) * (-vx * sp.sin(psi + z) + vy * sp.cos(psi + z))
         + sp.Rational(1, 2) * (m * e ** 2 * W ** 2 + 2 * S * e * W * (W + zd) * sp.cos(z)
                                + I * (W + zd) ** 2))
    Q, Qd, Qdd = sp.symbols("q0:5"), sp.symbols("qd0:5"), sp.symbols("qdd0:5")
    mats = [[], [], []]
    for q in f:
        E = sp.diff(sp.diff(T, sp.diff(q, t)), t) - sp.diff(T, q)
        E = E.subs({sp.diff(a, t, 2): eps * b for a, b in zip(f, Qdd)})
        E = E.subs({sp.diff(a, t): eps * b for a, b in zip(f, Qd)})
        E = E.subs({a: eps * b for a, b in zip(f, Q)}).subs(psi, tau)
        E1 = sp.diff(E, eps).subs(eps, 0)
        for out, sym in zip(mats, (Qdd, Qd, Q)):
            out.append([sp.diff(E1, s) for s in sym])
    args = (tau, W, h, e, S, I, m)
    return [sp.lambdify(args, sp.Matrix(M), "numpy") for M in mats]


FM, FC, FK = _derive()


def _law(d):
    name = d["law"]
    if name == "quadratic":
        return lambda v: d["g"] * v * abs(v)
    if name == "linear":
        return lambda v: d["c"] * v
    if name in ("coulomb", "friction"):
        return lambda v: d["f"] * np.sign(v)
    if name == "smooth_friction":
        return lambda v: d["f"] * np.tanh(v / d["v0"])
    if name in ("powerlaw", "power"):
        return lambda v: d["c"] * abs(v) ** d["p"] * np.sign(v)
    if name in ("reliefvalve", "relief_valve"):
        c1, vr, c2 = d["c1"], d["v_relief"], d["c2"]
        return lambda v: c1 * v if abs(v) <= vr else np.sign(v) * (c1 * vr + c2 * (abs(v) - vr))
    if name == "sum":
        parts = [_law(p) for p in d["parts"]]
        return lambda v: sum(p(v) for p in parts)
    raise ValueError(name)


class Heli:
    """The helicopter as its model file states it (keys of docs/index.md)."""

    def __init__(self, text):
        import tomllib
        d = tomllib.loads(text)
        h = d["helicopter"]
        self.n = n = h["n_blades"]
        self.m, self.S, self.I = h["blade_mass_kg"], h["first_moment_kg_m"], h["lag_inertia_kg_m2"]
        self.e, self.hh = h["hinge_offset_m"], h.get("hub_height_m", 0.0)
        self.Cz = np.broadcast_to(np.asarray(h.get("lag_dampers_N_m_s_per_rad",
                                                   h.get("lag_damper_N_m_s_per_rad")), float), (n,))
        self.Kz = h.get("lag_spring_N_m_per_rad", 0.0)
        act, Mf, Kf, Cf = [0], [h["fuselage_mass_kg"]], [h["gear_stiffness_N_per_m"]], [h["gear_damping_N_s_per_m"]]
        laws = {}
        if h.get("hydraulic_coefficient_N_s2_per_m2"):
            laws["x"] = [_law({"law": "quadratic", "g": h["hydraulic_coefficient_N_s2_per_m2"]})]
        if "fuselage_mass_y_kg" in h:
            act.append(1)
            Mf.append(h["fuselage_mass_y_kg"]); Kf.append(h["gear_stiffness_y_N_per_m"])
            Cf.append(h.get("gear_damping_y_N_s_per_m", 0.0))
            if h.get("hydraulic_coefficient_y_N_s2_per_m2"):
                laws["y"] = [_law({"law": "quadratic", "g": h["hydraulic_coefficient_y_N_s2_per_m2"]})]
        for j, nm in ((2, "roll"), (3, "pitch")):
            if nm in h:
                act.append(j)
                Mf.append(h[nm]["inertia_kg_m2"]); Kf.append(h[nm]["stiffness_N_m_per_rad"])
                Cf.append(h[nm]["damping_N_m_s_per_rad"])
        self.act, self.nf, self.N = act, len(act), len(act) + n
        self.Mf, self.Kf, self.Cf = map(np.array, (Mf, Kf, Cf))
        self.laws = [(act.index(COORDS.index(c)), law) for c, ls in laws.items() for law in ls]
        if h.get("lag_damper_quadratic_N_m_s2_per_rad2"):
            g = h["lag_damper_quadratic_N_m_s2_per_rad2"]
            self.laws += [(self.nf + k, _law({"law": "quadratic", "g": g})) for k in range(n)]
        for el in d.get("element", []):
            assert el["at"] != "lag"
            self.laws.append((act.index(COORDS.index(el["at"])), _law(el["law"])))

    def parts(self, W):
        """M, C, K = const + sum_k (cos psi_k Xc_k + sin psi_k Xs_k), stacked (2n+1, 3, N, N)."""
        n, nf, N = self.n, self.nf, self.N
        a = lambda tt: [np.asarray(F(tt, W, self.hh, self.e, self.S, self.I, self.m), float)
                        for F in (FM, FC, FK)]
        v0, v1, v2, v3 = a(0.0), a(np.pi / 2), a(np.pi), a(0.7)
        a0 = [(p + q) / 2 for p, q in zip(v0, v2)]
        ac = [(p - q) / 2 for p, q in zip(v0, v2)]
        as_ = [p - q for p, q in zip(v1, a0)]
        for j in range(3):   # every entry is a0 + ac cos + as sin
            assert np.allclose(v3[j], a0[j] + ac[j] * math.cos(0.7) + as_[j] * math.sin(0.7),
                               rtol=1e-13, atol=1e-9)
        st = np.zeros((2 * n + 1, 3, N, N))
        idx = self.act + [4]
        for k in range(n):
            sel = list(range(nf)) + [nf + k]
            for j in range(3):
                for ii, ri in zip(sel, idx):
                    for jj, cj in zip(sel, idx):
                        st[0, j, ii, jj] += a0[j][ri, cj]
                        st[1 + k, j, ii, jj] += ac[j][ri, cj]
                        st[1 + n + k, j, ii, jj] += as_[j][ri, cj]
        for i in range(nf):
            st[0, 0, i, i] += self.Mf[i]; st[0, 1, i, i] += self.Cf[i]; st[0, 2, i, i] += self.Kf[i]
        for k in range(n):
            st[0, 1, nf + k, nf + k] += self.Cz[k]; st[0, 2, nf + k, nf + k] += self.Kz
        return st

    def mck(self, W, t, st=None):
        st = self.parts(W) if st is None else st
        psi = W * t + 2 * np.pi * np.arange(self.n) / self.n
        coef = np.concatenate([[1.0], np.cos(psi), np.sin(psi)])
        return np.tensordot(coef, st, 1)

    def coleman(self, W, t=0.0):
        """Multiblade mass, damping, stiffness and state matrix by q = P(t) b."""
        N = self.N
        P = coleman_P(self, W, t, derivs=True)
        M, C, K = self.mck(W, t)
        Mb = P[0].T @ M @ P[0]
        Cb = P[0].T @ (2 * M @ P[1] + C @ P[0])
        Kb = P[0].T @ (M @ P[2] + C @ P[1] + K @ P[0])
        Mi = np.linalg.inv(Mb)
        return Mi, np.block([[np.zeros((N, N)), np.eye(N)], [-Mi @ Kb, -Mi @ Cb]])

    def growth(self, W):
        return float(np.max(np.linalg.eigvals(self.coleman(W)[1]).real))

    def floquet(self, W):
        N, st = self.N, self.parts(W)
        N2 = 2 * N

        def f(t, y):
            M, C, K = self.mck(W, t, st)
            Mi = np.linalg.inv(M)
            A = np.block([[np.zeros((N, N)), np.eye(N)], [-Mi @ K, -Mi @ C]])
            return (A @ y.reshape(N2, N2)).ravel()
        T = 2 * np.pi / W
        sol = solve_ivp(f, (0, T), np.eye(N2).ravel(), method="DOP853", rtol=1e-10, atol=1e-13)
        return float(np.log(np.max(np.abs(np.linalg.eigvals(sol.y[:, -1].reshape(N2, N2))))) / T)


def coleman_P(h, W, t, derivs=False):
    n, nf, N = h.n, h.nf, h.N
    psi = W * t + 2 * np.pi * np.arange(n) / n
    z = np.zeros(n)
    cols = [(np.ones(n), z, z)]
    for j in range(1, (n - 1) // 2 + 1):
        c, s = np.cos(j * psi), np.sin(j * psi)
        cols += [(c, -j * W * s, -(j * W) ** 2 * c), (s, j * W * c, -(j * W) ** 2 * s)]
    if n % 2 == 0:
        cols.append(((-1.0) ** np.arange(n), z, z))
    P = [np.zeros((N, N)) for _ in range(3)]
    P[0][:nf, :nf] = np.eye(nf)
    for j, col in enumerate(cols):
        for d in range(3):
            P[d][nf:, nf + j] = col[d]
    return P if derivs else P[0]


def steady_multiblade(h, W, state, t_settle, n_periods=1, freq_guess=None):
    """Integrate the autonomous multiblade form from the individual-blade ``state`` at t=0;
    after ``t_settle`` measure one period of the fuselage motion (dense output): half
    peak-to-peak of each fuselage coordinate, the largest blade's half peak-to-peak over
    the torus (blade angle at every azimuth of the rotor for each phase of the cycle), and
    the frequency from successive upward zero crossings of the largest coordinate."""
    N, nf = h.N, h.nf
    assert all(i < nf for i, _ in h.laws)   # laws on fuselage coordinates: autonomous
    Mi, A = h.coleman(W, 0.0)
    P0, P1, _ = coleman_P(h, W, 0.0, derivs=True)
    laws = h.laws

    def f(t, s):
        ds = A @ s
        F = np.zeros(N)
        for i, law in laws:
            F[i] += law(s[N + i])
        ds[N:] -= Mi @ F
        return ds
    q, qd = np.asarray(state[:N]), np.asarray(state[N:])
    b = np.linalg.solve(P0, q)
    bd = np.linalg.solve(P0, qd - P1 @ b)
    T = 2 * np.pi / freq_guess
    sol = solve_ivp(f, (0, t_settle + (n_periods + 2) * T), np.concatenate([b, bd]),
                    method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)
    tt = np.linspace(t_settle, t_settle + (n_periods + 2) * T, 4000 * (n_periods + 2))
    y = sol.sol(tt)
    j = int(np.argmax(y[:nf].max(axis=1) - y[:nf].min(axis=1)))
    u = y[j] - y[j].mean()
    i = np.nonzero((u[:-1] < 0) & (u[1:] >= 0))[0]
    tc = tt[i] - u[i] * (tt[i + 1] - tt[i]) / (u[i + 1] - u[i])
    freq = 2 * np.pi * (len(tc) - 1) / (tc[-1] - tc[0])
    win = (tt >= tc[0]) & (tt <= tc[-1])
    amps = 0.5 * (y[:nf, win].max(axis=1) - y[:nf, win].min(axis=1))
    # blade angle over the torus: z(theta, psi) = row(psi) . b(theta)
    ps = np.linspace(0, 2 * np.pi, 721)
    rows = [np.ones_like(ps)]
    for m in range(1, (h.n - 1) // 2 + 1):
        rows += [np.cos(m * ps), np.sin(m * ps)]
    lag = 0.0
    for sign in ((1.0, -1.0) if h.n % 2 == 0 else (1.0,)):
        R = np.array(rows + ([sign * np.ones_like(ps)] if h.n % 2 == 0 else []))
        Z = R.T @ y[nf:N, win]
        lag = max(lag, 0.5 * (Z.max() - Z.min()))
    fus = dict(zip([COORDS[j] for j in h.act], y[:nf, win]))
    hx = fus["x"] + h.hh * fus.get("pitch", 0.0)
    hy = fus.get("y", 0.0 * hx) - h.hh * fus.get("roll", 0.0)
    hub = (0.5 * (hx.max() - hx.min()), 0.5 * (hy.max() - hy.min()))
    return amps, math.degrees(lag), freq, hub


def write(tmp_path, name, n=None, rep=(), extra=""):
    s = BASE.replace('name = "hammond1974_hydraulic"', f'name = "{name}"')
    if n is not None:
        s = s.replace("n_blades = 4", f"n_blades = {n}")
    for a, b in rep:
        assert a in s, a
        s = s.replace(a, b)
    s = s.replace("[speeds]", extra + "\n[speeds]")
    p = tmp_path / f"{name}.toml"
    p.write_text(s)
    return p, s


HUB = ("lag_damper_N_m_s_per_rad = 4067.5\n", "lag_damper_N_m_s_per_rad = 4067.5\nhub_height_m = 1.8\n")
ROLL = ("[helicopter.roll]\ninertia_kg_m2 = 9000.0\nstiffness_N_m_per_rad = 3.0e6\n"
        "damping_N_m_s_per_rad = 2.0e4\n")
PITCH = ("\n[helicopter.pitch]\ninertia_kg_m2 = 20000.0\nstiffness_N_m_per_rad = 6.0e6\n"
         "damping_N_m_s_per_rad = 3.0e4\n")
rad_s = lambda rpm: rpm * math.pi / 30.0


def bands_against_oracle(path, text):
    h = Heli(text)
    got = gr.unstable_bands(gr.load_model(path)).bands
    out = []
    for b in got:
        lo = brentq(h.growth, b.low - 0.2, b.low + 0.2, xtol=1e-12)
        hi = brentq(h.growth, b.high - 0.2, b.high + 0.2, xtol=1e-12)
        mid = 0.5 * (lo + hi)
        r = minimize_scalar(lambda w: -h.growth(w), bounds=(lo, hi), method="bounded",
                            options={"xatol": 1e-9})
        w = np.linspace(lo, hi, 60)
        g = np.array([h.growth(x) for x in w])
        peak = max(-r.fun, g.max())
        out.append((b, lo, hi, peak, mid))
    return h, out


# -- 1. linear: bands of 3- and 5-blade rotors, roll and pitch ------------------------
def test_oracle_self_checks_coleman_constant_and_floquet():
    """Oracle self-check (no groundres numbers): the numerically transformed matrices of
    the 5-blade rotor and of the roll-pitch fuselage do not depend on time (1e-12), and the
    Floquet exponent of the 3-blade rotor's individual-blade equations equals the Coleman
    eigenvalues' largest real part (1e-8 1/s)."""
    s5 = BASE.replace("n_blades = 4", "n_blades = 5")
    s3 = BASE.replace("n_blades = 4", "n_blades = 3")
    srp = BASE.replace(*HUB).replace("[speeds]", ROLL + PITCH + "\n[speeds]")
    for s in (s5, srp):
        h = Heli(s)
        W = rad_s(240.0)
        A0, A1 = h.coleman(W, 0.0)[1], h.coleman(W, 0.37)[1]
        assert np.max(np.abs(A0 - A1)) < 1e-12 * np.max(np.abs(A0))
    h = Heli(s3)
    assert h.floquet(rad_s(250.0)) == pytest.approx(h.growth(rad_s(250.0)), abs=1e-8)


@pytest.mark.parametrize("n", [3, 5])
def test_band_edges_three_and_five_blades_against_lagrange_coleman(tmp_path, n):
    """``groundres linear --model FILE`` for hammond1974_hydraulic with 3 or 5 blades
    (3: 135.631-168.247 and 188.688-304.318 rpm, peaks 0.0720 and 0.814 1/s; 5:
    117.633-314.232 rpm, peak 1.120 1/s). Oracle: Brent roots (xtol 1e-12 rad/s) of the
    largest real part of the Coleman-transformed Lagrange equations, peak by a grid and a
    bounded maximisation. Agreement found 1e-13 (edges), 1e-14 (peaks); asserted 1e-9, 1e-8."""
    path, text = write(tmp_path, f"b{n}", n=n)
    _, rows = bands_against_oracle(path, text)
    assert len(rows) == (2 if n == 3 else 1)
    for b, lo, hi, peak, _ in rows:
        assert b.low == pytest.approx(lo, rel=1e-9)
        assert b.high == pytest.approx(hi, rel=1e-9)
        assert b.peak_growth == pytest.approx(peak, rel=1e-8)


@pytest.mark.parametrize("pitch", [False, True])
def test_band_edges_roll_pitch_hub_height_against_lagrange_coleman(tmp_path, pitch):
    """``groundres linear`` for hammond1974_hydraulic with a hub 1.8 m above the roll axis,
    roll 9000 kg m^2, 3e6 N m/rad, 2e4 N m s/rad (and pitch 20000, 6e6, 3e4): bands
    115.556-295.286 rpm, peak 1.1602 1/s (roll), 111.282-304.582 rpm, peak 1.3651 (roll and
    pitch). Oracle: the Lagrange equations with the hub at (x + h theta, y - h phi) and the
    roll/pitch inertias without the blades; Brent roots; agreement found 1e-13, asserted
    1e-9 (edges) and 1e-8 (peaks)."""
    path, text = write(tmp_path, "rollpitch" if pitch else "roll", rep=[HUB],
                       extra=ROLL + (PITCH if pitch else ""))
    _, rows = bands_against_oracle(path, text)
    assert len(rows) == 1
    for b, lo, hi, peak, _ in rows:
        assert b.low == pytest.approx(lo, rel=1e-9)
        assert b.high == pytest.approx(hi, rel=1e-9)
        assert b.peak_growth == pytest.approx(peak, rel=1e-8)


def test_dissimilar_rotor_band_edges_against_own_floquet(tmp_path):
    """``groundres linear --model FILE`` (method floquet) for hammond1974_hydraulic with
    blade 1's lag damper at 30 % (``lag_dampers_N_m_s_per_rad = [1220.25, 4067.5, 4067.5,
    4067.5]``): bands 127.910-178.512 and 183.790-307.083 rpm. Oracle: Floquet multipliers
    of the individual-blade Lagrange equations, monodromy over one revolution by scipy
    DOP853 (rtol 1e-10): the largest log-modulus changes sign within 2e-4 rpm of the upper
    band's edges (the checker's Brent roots agree to 4e-12 relative, all four edges)."""
    path, text = write(tmp_path, "dis", rep=[("lag_damper_N_m_s_per_rad = 4067.5",
                                              "lag_dampers_N_m_s_per_rad = [1220.25, 4067.5, 4067.5, 4067.5]")])
    h = Heli(text)
    model = gr.load_model(path)
    lo = gr.unstable_bands(model, rpm=(180.0, 190.0)).bands[0].low
    hi = gr.unstable_bands(model, rpm=(300.0, 312.0)).bands[0].high
    d = rad_s(2e-4)
    assert h.floquet(lo - d) < 0 < h.floquet(lo + d)
    assert h.floquet(hi - d) > 0 > h.floquet(hi + d)


# -- 2. limit cycles and simulations of user models ---------------------------------
def blades_window(h, W, state, t_end, t_from):
    """Individual-blade equations from ``state`` (q, q') to ``t_end``; half peak-to-peak of
    each coordinate (fuselage, then blades) over [t_from, t_end], sampled at 0.5 ms."""
    N, n = h.N, h.n
    st = h.parts(W).reshape(2 * n + 1, -1)
    ph = 2 * np.pi * np.arange(n) / n
    coef = np.empty(2 * n + 1)
    coef[0] = 1.0

    def f(t, s):
        psi = W * t + ph
        coef[1:n + 1] = np.cos(psi)
        coef[n + 1:] = np.sin(psi)
        M, C, K = (coef @ st).reshape(3, N, N)
        v = s[N:]
        r = -C @ v - K @ s[:N]
        for i, law in h.laws:
            r[i] -= law(v[i])
        return np.concatenate([v, np.linalg.solve(M, r)])
    tt = np.arange(t_from, t_end, 5e-4)
    sol = solve_ivp(f, (0, t_end), np.asarray(state, float), method="DOP853", rtol=1e-10,
                    atol=1e-12, t_eval=tt)
    y = sol.y[:N]
    return 0.5 * (y.max(axis=1) - y.min(axis=1))


CASES = {
    "b3": dict(n=3),
    "b5": dict(n=5),
    "relief_y": dict(rep=[("hydraulic_coefficient_y_N_s2_per_m2 = 1.0e5",
                           "hydraulic_coefficient_y_N_s2_per_m2 = 0.0")],
                     extra='[[element]]\nat = "y"\nlaw = {law = "relief_valve", c1 = 2000.0, '
                           'v_relief = 0.05, c2 = 1.5e5}\n'),
    "power_x": dict(rep=[("hydraulic_coefficient_N_s2_per_m2 = 2.0e5",
                          "hydraulic_coefficient_N_s2_per_m2 = 0.0")],
                    extra='[[element]]\nat = "x"\nlaw = {law = "powerlaw", c = 1.0e5, p = 1.5}\n'),
    "smfric_y": dict(extra='[[element]]\nat = "y"\nlaw = {law = "smooth_friction", f = 100.0, '
                           'v0 = 0.01}\n'),
    "fric_y": dict(extra='[[element]]\nat = "y"\nlaw = {law = "sum", parts = [{law = "coulomb", '
                         'f = 100.0}, {law = "linear", c = 2000.0}]}\n'),
    "roll_nl": dict(rep=[HUB], extra=ROLL + '\n[[element]]\nat = "roll"\nlaw = {law = "quadratic", '
                                            'g = 5.8e5}\n'),
    "rollpitch_nl": dict(rep=[HUB], extra=ROLL + PITCH + '\n[[element]]\nat = "roll"\nlaw = '
                         '{law = "quadratic", g = 5.8e5}\n\n[[element]]\nat = "pitch"\nlaw = '
                         '{law = "quadratic", g = 1.2e6}\n'),
}


@pytest.mark.parametrize("name,rpm,tol", [
    ("b3", 250.0, 1e-4), ("b5", 220.0, 1e-4), ("relief_y", 250.0, 5e-4),
    ("power_x", 250.0, 2e-4), ("fric_y", 250.0, 3e-3),
    ("roll_nl", 250.0, 2e-4), ("rollpitch_nl", 250.0, 2e-4)])
def test_lco_harmonic_balance_against_own_multiblade_simulation(tmp_path, name, rpm, tol):
    """``groundres lco --model FILE --rpm R --json``: the stable cycle's amplitude_x_m,
    amplitude_y_m (roll, pitch), hub amplitudes, lag_amplitude_deg and frequency_rad_s on
    user models: 3 and 5 blades (hydraulic gear dampers), a relief valve on the y gear (c1
    2000, 0.05 m/s, c2 1.5e5), a power law 1e5 |v|^1.5 in x, Coulomb 100 N plus 2000 N s/m
    in y, a quadratic roll damper 5.8e5 with the roll fuselage (and a pitch damper 1.2e6
    with roll and pitch). Oracle: the autonomous multiblade form of the Lagrange equations
    (scipy DOP853, rtol 1e-10) from harmonic balance's state, 3 s, then one period measured,
    the blade angle over the whole torus (the checker's 150 s runs from 0.05 m agree with
    these within 7e-6, 3e-4 for the Coulomb law). Found (HB against it, relative): 2e-6 to
    2e-5 (hydraulic, roll, roll and pitch), 2e-4 (relief valve; frequency 4e-5), 5e-5 (power
    law; smooth friction 100 tanh(v/0.01), not run here, too), 1.0e-3 to 1.3e-3 (Coulomb:
    the law's jump at v = 0; 15 harmonics); docs: HB within 0.3 % of simulation for periodic
    cycles. Asserted: ``tol`` per case."""
    path, text = write(tmp_path, name, **CASES[name])
    h = Heli(text)
    W = rad_s(rpm)
    cyc = [c for c in gr.limit_cycles(gr.load_model(path), rpm=rpm).cycles if c.stable]
    assert len(cyc) == 1
    c = cyc[0]
    assert c.method == "hb" and not c.quasi_periodic
    amps, lag, freq, hub = steady_multiblade(h, W, c.state, 3.0, freq_guess=c.frequency)
    names = [COORDS[j] for j in h.act]
    for i, nm in enumerate(names):
        assert c.amplitudes[nm] == pytest.approx(amps[i], rel=tol), nm
    np.testing.assert_allclose(c.hub_amplitudes, hub, rtol=tol)
    assert math.degrees(np.max(c.lag_amplitudes)) == pytest.approx(lag, rel=tol)
    assert c.frequency == pytest.approx(freq, rel=tol)


DISSIMILAR = dict(rep=[("lag_damper_N_m_s_per_rad = 4067.5",
                        "lag_dampers_N_m_s_per_rad = [1220.25, 4067.5, 4067.5, 4067.5]")])


def test_dissimilar_rotor_torus_against_own_blade_simulation(tmp_path):
    """``groundres lco --model FILE --rpm 260 --json`` for hammond1974_hydraulic with
    blade 1's lag damper at 30 % (a quasi-periodic torus, harmonics (7, 5)): x 3.7551 mm,
    y 14.1815 mm, blade lags 2.8194, 1.4961, 1.1136, 1.4961 deg. Oracle: the individual-
    blade Lagrange equations (scipy DOP853, rtol 1e-10) from harmonic balance's state, half
    peak-to-peak over 1.5-5 s (the checker's 500 s run from 0.05 m, measured over its last
    250 s: x 3.75501, y 14.1810 mm, lags 2.81922, 1.49601, 1.11356 deg, all within 7e-5 of
    HB at 240, 260, 280 rpm). The short window covers 15 revolutions of the torus; asserted
    within 1 % (docs: HB within 2 % on a torus)."""
    path, text = write(tmp_path, "dis", **DISSIMILAR)
    h = Heli(text)
    rpm = 260.0
    cyc = [c for c in gr.limit_cycles(gr.load_model(path), rpm=rpm).cycles if c.stable]
    assert len(cyc) == 1 and cyc[0].quasi_periodic
    c = cyc[0]
    amps = blades_window(h, rad_s(rpm), c.state, 5.0, 1.5)
    assert c.amplitudes["x"] == pytest.approx(amps[0], rel=1e-2)
    assert c.amplitudes["y"] == pytest.approx(amps[1], rel=1e-2)
    np.testing.assert_allclose(c.lag_amplitudes, amps[2:], rtol=1e-2)


def test_two_blade_rotor_locked_cycle_found_by_lco(tmp_path, capsys):
    """``groundres lco --model FILE --rpm 175 --json`` for hammond1974_hydraulic with 2 blades:
    the rest state is unstable there (band 164.179-180.091 rpm, which ``linear`` gets right
    to 1e-13 against the oracle's Floquet multipliers; the largest multiplier is real,
    1.1657 per revolution at 175 rpm), and until s39 ``lco`` answered "no stable limit cycle
    was found: the motion grows", then a failure naming the real multiplier. Oracle: the
    individual-blade Lagrange equations (scipy DOP853, rtol 1e-10) from 0.05 m in x and y,
    400 s, measured over the last 150 s: periodic at the rotor speed 18.32596 rad/s, x
    0.243653 mm, y 2.526902 mm, blade lags 0.005304 deg (``groundres simulate`` agrees: x
    0.2436535, y 2.526902 mm, periodic). Harmonic balance's locked route (found: x 2.2e-5, y
    1.3e-5, lag 1e-4 relative off at 11 harmonics) asserted within the 0.3 % the docs give
    for periodic cycles; the frequency is the rotor's, the motion periodic (not a torus)."""
    from groundres.cli import main

    path, _ = write(tmp_path, "b2", n=2)
    res = gr.limit_cycles(gr.load_model(path), rpm=175.0)
    assert res.success
    cyc = [c for c in res.cycles if c.stable]
    assert len(cyc) == 1 and len(res.cycles) == 1
    c = cyc[0]
    assert c.method == "hb" and not c.quasi_periodic and c.details["route"] == "locked"
    assert c.frequency == pytest.approx(rad_s(175.0), rel=1e-12)
    assert c.amplitudes["x"] == pytest.approx(0.2436535e-3, rel=3e-3)
    assert c.amplitudes["y"] == pytest.approx(2.526902e-3, rel=3e-3)
    assert math.degrees(c.lag_amplitude) == pytest.approx(0.005304, rel=3e-3)
    assert main(["lco", "--model", str(path), "--rpm", "175", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["success"] and len(out["solutions"]) == 1
    sol = out["solutions"][0]
    assert sol["amplitude_y_m"] == pytest.approx(2.526902e-3, rel=3e-3)
    assert sol["amplitude_x_m"] == pytest.approx(0.2436535e-3, rel=3e-3)
    assert sol["frequency_rad_s"] == pytest.approx(rad_s(175.0), rel=1e-12)
    assert sol["stable"] is True and sol["quasi_periodic"] is False and sol["method"] == "hb"
    assert sol["lag_amplitude_deg"] == pytest.approx(0.005304, rel=3e-3)


def test_two_blade_rotor_locked_band_is_not_answered_as_growing(tmp_path):
    """Where the motion locks to the rotor, no method may answer 'the motion grows', with
    success, where a simulation settles. Oracle: groundres.simulate (time integration, an
    independent method) settles there on a periodic motion of y 2.527 mm, the helper's own
    Lagrange equations' 2.526902 mm within 1e-4; the rest state's largest Floquet
    multiplier is real (1.1657 a revolution, the oracle's Floquet multipliers). Property:
    equivalent linearisation, which searches no cycle locked to the rotor, is not a success
    there and its note names the real multiplier and simulate; harmonic balance answers
    with one stable cycle of the rotor's frequency, the one simulate settles on (within
    1e-4), and no note; never 'the motion grows'."""
    path, _ = write(tmp_path, "b2", n=2)
    model = gr.load_model(path)
    el = gr.limit_cycles(model, rpm=175.0, method="el")
    assert not el.success and not [c for c in el.cycles if c.stable]
    text = " ".join(el.messages)
    assert "real Floquet multiplier (1.166 a revolution)" in text and "simulate" in text
    assert "the motion grows" not in text
    hb = gr.limit_cycles(model, rpm=175.0, method="hb")
    assert hb.success and not hb.messages
    assert [(c.stable, c.quasi_periodic) for c in hb.cycles] == [(True, False)]
    assert hb.cycles[0].frequency == pytest.approx(rad_s(175.0), rel=1e-12)
    sim = gr.simulate(model, rpm=175.0)
    assert sim.status.code == "periodic"
    assert sim.amplitudes["y"] == pytest.approx(2.526902e-3, rel=1e-4)
    assert hb.cycles[0].amplitudes["y"] == pytest.approx(sim.amplitudes["y"], rel=1e-4)
    assert sim.frequency == pytest.approx(hb.cycles[0].frequency, rel=1e-9)


def test_two_blade_rotor_slow_locked_cycle_against_own_blade_simulation(tmp_path):
    """The same rotor at 113.8 rpm, near its lower locked band's peak (real multiplier 1.0449
    a revolution): ``lco`` answers one stable cycle periodic at the rotor speed (harmonic
    balance's locked route, 11 harmonics). Oracle: the individual-blade Lagrange equations
    (scipy DOP853, rtol 1e-10) from harmonic balance's state, half peak-to-peak over 4-12 s
    (``groundres simulate`` from rest settles there too, at x 0.87094 mm); found: x 5e-7, y
    6e-6, lags 3e-5 relative; asserted within 1e-4 (the cycle's multiplier 0.957 a
    revolution: a start off the cycle would drift in 23 revolutions by more)."""
    path, text = write(tmp_path, "b2", n=2)
    rpm = 113.8
    res = gr.limit_cycles(gr.load_model(path), rpm=rpm)
    assert res.success and len(res.cycles) == 1
    c = res.cycles[0]
    assert c.stable and not c.quasi_periodic and c.details["route"] == "locked"
    assert c.frequency == pytest.approx(rad_s(rpm), rel=1e-12)
    amps = blades_window(Heli(text), rad_s(rpm), c.state, 12.0, 4.0)
    assert c.amplitudes["x"] == pytest.approx(amps[0], rel=1e-4)
    assert c.amplitudes["y"] == pytest.approx(amps[1], rel=1e-4)
    np.testing.assert_allclose(c.lag_amplitudes, amps[2:], rtol=1e-4)


# -- 3. a fuselage given by its modes ------------------------------------------------
MODAL = """[groundres]
kind = "helicopter"
name = "modal2"

[helicopter]
n_blades = 4
blade_mass_kg = 94.9
first_moment_kg_m = 289.1
lag_inertia_kg_m2 = 1084.7
hinge_offset_m = 0.3048
lag_damper_N_m_s_per_rad = 4067.5

[[helicopter.mode]]
mass_kg = 8026.6
stiffness_N_per_m = 1240481.8
damping_N_s_per_m = 5107.87
hub_x = 1.0
hub_y = 0.25

[[helicopter.mode]]
mass_kg = 3283.6
stiffness_N_per_m = 1.5e6
damping_N_s_per_m = 2553.93
hub_x = -0.2
hub_y = 1.0

[[element]]
at = "hub x"
law = {law = "quadratic", g = 2.0e5}

[[element]]
at = "hub y"
law = {law = "quadratic", g = 1.0e5}

[speeds]
rpm = [100.0, 350.0]
"""


class Modal:
    """Modal fuselage (modal masses without the blades), the hub at T eta, the blades'
    Lagrange equations on the hub as in :class:`Heli`, the laws on the hub's velocity."""

    def __init__(self, text):
        import tomllib
        d = tomllib.loads(text)
        modes = d["helicopter"]["mode"]
        hub = "\n".join(line for line in text.split("[[helicopter.mode]]")[0].splitlines()
                        if not line.startswith("[groundres]") and "kind" not in line)
        hub = hub.replace("[helicopter]", "[helicopter]\nfuselage_mass_kg = 0.0\n"
                          "gear_stiffness_N_per_m = 0.0\ngear_damping_N_s_per_m = 0.0\n"
                          "fuselage_mass_y_kg = 0.0\ngear_stiffness_y_N_per_m = 0.0")
        self.blades = Heli(hub)
        self.n, self.nf = self.blades.n, len(modes)
        self.N = self.nf + self.n
        self.T = np.array([[m["hub_x"] for m in modes], [m["hub_y"] for m in modes]])
        self.G = np.zeros((2 + self.n, self.N))
        self.G[:2, :self.nf] = self.T
        self.G[2:, self.nf:] = np.eye(self.n)
        self.diag = [np.array([m[k] for m in modes]) for k in
                     ("mass_kg", "damping_N_s_per_m", "stiffness_N_per_m")]
        self.laws = [({"hub x": 0, "hub y": 1}[el["at"]], _law(el["law"])) for el in d["element"]]

    def parts(self, W):
        st = self.blades.parts(W)
        out = np.einsum("ai,kjab,bl->kjil", self.G, st, self.G)
        for j in range(3):
            out[0, j, :self.nf, :self.nf] += np.diag(self.diag[j])
        return out

    def mck(self, W, t, st=None):
        return Heli.mck(self, W, t, self.parts(W) if st is None else st)

    floquet = Heli.floquet


def test_modal_fuselage_bands_and_cycle_against_own_equations(tmp_path):
    """``groundres linear`` and ``groundres lco --rpm 250`` for a user fuselage of two modes
    (8026.6 kg, 1.2405e6 N/m, hub (1, 0.25); 3283.6 kg, 1.5e6 N/m, hub (-0.2, 1)) with
    quadratic dampers on the hub's x (2e5) and y (1e5) motion, Hammond's 4 blades: bands
    124.443-176.628 and 195.133-343.149 rpm; at 250 rpm a periodic cycle, modes 1.75288 and
    8.91658 mm, hub 0.44093 and 9.34359 mm. Oracle: the blades' Lagrange equations on the
    hub, transformed by the modes' participations (modal masses without the blades, the
    reading that reproduces groundres); Floquet multipliers change sign within 2e-4 rpm of
    each edge (the checker's Brent roots: 4e-13 relative); the individual-blade equations
    (DOP853, rtol 1e-10) from HB's state, half peak-to-peak over 1.5-5 s (the checker's
    20-60 s window: modes within 7e-6, hub 1e-4); asserted 1e-3."""
    p = tmp_path / "modal2.toml"
    p.write_text(MODAL)
    h = Modal(MODAL)
    model = gr.load_model(p)
    bands = gr.unstable_bands(model).bands
    assert len(bands) == 2
    d = rad_s(2e-4)
    for b in bands:
        assert h.floquet(b.low - d) < 0 < h.floquet(b.low + d)
        assert h.floquet(b.high - d) > 0 > h.floquet(b.high + d)
    rpm = 250.0
    W = rad_s(rpm)
    cyc = [c for c in gr.limit_cycles(model, rpm=rpm).cycles if c.stable]
    assert len(cyc) == 1
    c = cyc[0]
    N, nf, n = h.N, h.nf, h.n
    st = h.parts(W).reshape(2 * n + 1, -1)
    ph = 2 * np.pi * np.arange(n) / n

    def f(t, s):
        coef = np.concatenate([[1.0], np.cos(W * t + ph), np.sin(W * t + ph)])
        M, C, K = (coef @ st).reshape(3, N, N)
        v = s[N:]
        vh = h.T @ v[:nf]
        Fh = np.zeros(2)
        for i, law in h.laws:
            Fh[i] += law(vh[i])
        r = -C @ v - K @ s[:N]
        r[:nf] -= h.T.T @ Fh
        return np.concatenate([v, np.linalg.solve(M, r)])
    tt = np.arange(1.5, 5.0, 5e-4)
    y = solve_ivp(f, (0, 5.0), c.state, method="DOP853", rtol=1e-10, atol=1e-12, t_eval=tt).y
    half = lambda u: 0.5 * (u.max(axis=-1) - u.min(axis=-1))
    modes, hub = half(y[:nf]), half(h.T @ y[:nf])
    assert c.amplitudes["mode 1"] == pytest.approx(modes[0], rel=1e-3)
    assert c.amplitudes["mode 2"] == pytest.approx(modes[1], rel=1e-3)
    np.testing.assert_allclose(c.hub_amplitudes, hub, rtol=1e-3)
    assert math.degrees(np.max(c.lag_amplitudes)) == pytest.approx(math.degrees(half(y[nf:N]).max()), rel=2e-3)


# -- 4. exact blade kinematics: trajectories -----------------------------------------
def _derive_exact():
    """The same blade Lagrangian on a hub at (x, y), not linearised: E = M(tau, z) qdd + r."""
    t = sp.symbols("t")
    W, e, S, I, m, p0 = sp.symbols("W e S I m psi0")
    f = [sp.Function(nm)(t) for nm in ("x", "y", "z")]
    x, y, z = f
    psi = W * t + p0
    vx, vy, zd = sp.diff(x, t), sp.diff(y, t), sp.diff(z, t)
    T = (sp.Rational(1, 2) * m * (vx ** 2 + vy ** 2)
         + m * e * W * (-vx * sp.sin(psi) + vy * sp.cos(psi))
         + S * (W + zd) * (-vx * sp.sin(psi + z) + vy * sp.cos(psi + z))
         + sp.Rational(1, 2) * (m * e ** 2 * W ** 2 + 2 * S * e * W * (W + zd) * sp.cos(z)
                                + I * (W + zd) ** 2))
    tau, zz, xd, yd, zdd = sp.symbols("tau zz xd yd zd")
    Qdd = sp.symbols("qdd0:3")
    Ms, rs = [], []
    for q in f:
        E = sp.diff(sp.diff(T, sp.diff(q, t)), t) - sp.diff(T, q)
        E = E.subs({sp.diff(a, t, 2): b for a, b in zip(f, Qdd)})
        E = sp.expand(E.subs({vx: xd, vy: yd, zd: zdd}).subs(z, zz).subs(psi, tau))
        Ms.append([E.coeff(a) for a in Qdd])
        rs.append(E - sum(E.coeff(a) * a for a in Qdd))
    args = (tau, zz, xd, yd, zdd, W, e, S, I, m)
    return sp.lambdify(args, sp.Matrix(Ms), "numpy"), sp.lambdify(args, sp.Matrix(rs), "numpy")


def test_exact_and_linear_kinematics_trajectories_dissimilar_rotor(tmp_path):
    """``groundres simulate --model FILE --rpm 260 --equations blades`` (exact kinematics,
    (A1)) and the default linear kinematics, blade 1's lag damper at 30 %, from x 10 mm, y
    20 mm, blade 1 at 20 deg: the recorded states over the first 0.6 s. Oracle: the blade
    Lagrangian on an x-y hub without linearisation (sympy), and its linearisation, scipy
    DOP853 (rtol 1e-10) from the recorded first state. Found: 1.8e-7 (exact) and 3.2e-8
    (linear) of each state's largest value; the two kinematics differ by 0.21 (so the
    check discriminates); asserted 1e-6. (Steady state, checker's 150 s exact run from HB's state at 260 rpm:
    x 3.75802, y 14.2093 mm, lags 2.81816, 1.49481, 1.11361, 1.49530 deg; ``simulate
    --equations blades`` 3.75802, 14.2094 mm, 2.81816, 1.49481, 1.11361, 1.49531 deg.)"""
    path, text = write(tmp_path, "dis", **DISSIMILAR)
    h = Heli(text)
    model = gr.load_model(path)
    rpm = 260.0
    W = rad_s(rpm)
    FMe, Fre = _derive_exact()
    N, n = h.N, h.n
    gx, gy = 2.0e5, 1.0e5

    def exact(t, s):
        q, v = s[:N], s[N:]
        M, r = np.zeros((N, N)), np.zeros(N)
        M[0, 0], M[1, 1] = h.Mf[0], h.Mf[1]
        r[:2] = h.Cf[:2] * v[:2] + h.Kf[:2] * q[:2] + np.array([gx, gy]) * v[:2] * np.abs(v[:2])
        for k in range(n):
            a = (W * t + 2 * np.pi * k / n, q[2 + k], v[0], v[1], v[2 + k], W, h.e, h.S, h.I, h.m)
            sel = [0, 1, 2 + k]
            M[np.ix_(sel, sel)] += np.asarray(FMe(*a), float)
            r[sel] += np.asarray(Fre(*a), float).ravel()
            r[2 + k] += h.Cz[k] * v[2 + k] + h.Kz * q[2 + k]
        return np.concatenate([v, np.linalg.solve(M, -r)])
    st = h.parts(W)

    def linear(t, s):
        M, C, K = h.mck(W, t, st)
        v = s[N:]
        r = -C @ v - K @ s[:N]
        r[:2] -= np.array([gx, gy]) * v[:2] * np.abs(v[:2])
        return np.concatenate([v, np.linalg.solve(M, r)])
    runs = {}
    for kin, rhs in (("exact", exact), ("linear", linear)):
        sim = gr.simulate(model, rpm=rpm, kinematics=kin, method="blades", t_end=0.6, t_max=0.6,
                          init="x=0.01,y=0.02,lag1=20")
        keep = sim.t <= 0.6
        tt, ys = sim.t[keep], sim.states[keep]
        assert ys[0, 2] == pytest.approx(math.radians(20.0))
        mine = solve_ivp(rhs, (0, tt[-1]), ys[0], method="DOP853", rtol=1e-10, atol=1e-12,
                         t_eval=tt).y.T
        scale = np.max(np.abs(mine), axis=0)
        assert np.max(np.abs(ys - mine) / scale) < 1e-6, kin
        runs[kin] = ys
    assert np.max(np.abs(runs["exact"] - runs["linear"]) / scale) > 0.05


# -- 5. a nondimensional file with other damper laws: the describing function --------
@pytest.mark.parametrize("law,params,X", [
    ("powerlaw", dict(c=1.0, p=1.5), 0.5711419164063543),
    ("reliefvalve", dict(c1=0.02, v_relief=0.3, c2=1.0), 1.198675371381952),
    ("coulomb", dict(f=0.02), 0.037859772956579905)])
def test_nondimensional_other_laws_describing_function_against_own_determinant(tmp_path, law, params, X):
    """``groundres lco --model FILE --omega 1.3`` for tongue1984's groups with the gear law
    replaced (``[damper] law = "powerlaw"``, c 1, p 1.5; ``"reliefvalve"`` c1 0.02, v_relief
    0.3, c2 1; ``"coulomb"`` f 0.02): one cycle each, X~ 0.571142, 1.198675, 0.0378598 at
    a~ 0.981478 (the coulomb cycle unstable). Oracle: the Coleman-transformed Lagrange
    equations of the paper's model (p0 = M = I = 1, S = sqrt(2 eps / n), e = nu0^2 / S)
    with a linear x damper c: the c whose largest real part is zero (Brent), a~ its
    eigenvalue's imaginary part; X~ = V / a~ with V the root of the law's first-harmonic
    gain (quadrature of F(V sin t) sin t, written here) equal to c - 2 n0. Agreement found
    1e-13; asserted 1e-9. (Not the exact answer: the checker's simulation of the power-law
    model, 3000 tau, gives X~ 0.573630 at 0.981149, as ``groundres simulate`` does,
    0.573628; DF 0.43 % low, docs: 5 % away from folds.)"""
    import tomllib
    from scipy.integrate import quad
    text = (DATA / "tongue1984.toml").read_text()
    d = tomllib.loads(text)["model"]
    lines = "\n".join(f"{k} = {v}" for k, v in params.items())
    head, damper = text.split("[damper]")
    rest = damper.split("[speeds]")[1]
    text = f'{head}[damper]\nlaw = "{law}"\n{lines}\n\n[speeds]{rest}'
    p = tmp_path / f"nd_{law}.toml"
    p.write_text(text)
    n = d["n_blades"]
    S = math.sqrt(2 * d["epsilon"] / n)
    h = Heli(f"""[helicopter]
n_blades = {n}
blade_mass_kg = 0.0
first_moment_kg_m = {S!r}
lag_inertia_kg_m2 = 1.0
hinge_offset_m = {d['nu0'] ** 2 / S!r}
lag_damper_N_m_s_per_rad = {2 * d['nb']!r}
lag_spring_N_m_per_rad = {d['pb0'] ** 2!r}
fuselage_mass_kg = 1.0
gear_stiffness_N_per_m = 1.0
gear_damping_N_s_per_m = 0.0
""")
    w = 1.3

    def g(c):
        h.Cf[0] = c
        return h.growth(w)
    c = brentq(g, 0.5, 1.0, xtol=1e-15)
    h.Cf[0] = c
    ev = np.linalg.eigvals(h.coleman(w)[1])
    a = abs(ev[np.argmax(ev.real)].imag)
    F = _law(dict(law=law, **params))
    gain = lambda V: 4 / (math.pi * V) * quad(lambda t: F(V * math.sin(t)) * math.sin(t), 0,
                                              math.pi / 2, epsabs=1e-15, epsrel=1e-13, limit=200)[0]
    V = brentq(lambda V: gain(V) - (c - 2 * d["n0"]), 1e-3, 10.0, xtol=1e-15)
    cyc = gr.limit_cycles(gr.load_model(p), w).cycles
    assert len(cyc) == 1
    assert cyc[0].amplitude == pytest.approx(V / a, rel=1e-9)
    assert cyc[0].frequency == pytest.approx(a, rel=1e-9)
    assert cyc[0].amplitude == pytest.approx(X, rel=1e-9)
    assert cyc[0].stable is (law != "coulomb")


LAGQ3 = dict(n=3, rep=[("lag_damper_N_m_s_per_rad = 4067.5",
                        "lag_damper_N_m_s_per_rad = 1500.0\n"
                        "lag_damper_quadratic_N_m_s2_per_rad2 = 2.0e4")])


def test_three_blade_nonlinear_lag_dampers_torus_flagged_quasi_periodic(tmp_path):
    """``groundres lco --model FILE --rpm 250 --json`` for hammond1974_hydraulic with 3
    blades and lag dampers 1500 N m s/rad + 2e4 N m s^2/rad^2 (quadratic): one stable
    cycle, quasi-periodic, as ``simulate`` says. Until s39 it said ``quasi_periodic: false``
    at harmonics (7, 5): the fuselage of a 3-bladed rotor with identical blades moves in the
    rotor harmonics k2 = 0, +-6 only (cyclic symmetry and the half-turn), which (7, 5)
    cannot hold, and its amplitudes settled to 1e-3 without them (x 5.4e-4 low). Oracle: the
    individual-blade Lagrange equations (DOP853, rtol 1e-10) from HB's state, 10-60 s: the x
    cycle maxima range over 1.40059-1.40212 mm (spread 1.1e-3): quasi-periodic; its half
    peak-to-peak (400 s run, the last 200 s) x 1.402122, y 8.031331 mm, lags 0.884189 deg
    (HB now: x 1.402138, y 8.031227 mm, lag 0.884183 deg at (9, 7), within 1.3e-5)."""
    path, _ = write(tmp_path, "b3lagq", **LAGQ3)
    cyc = [c for c in gr.limit_cycles(gr.load_model(path), rpm=250.0).cycles if c.stable]
    assert len(cyc) == 1
    c = cyc[0]
    assert c.quasi_periodic
    assert c.amplitudes["x"] == pytest.approx(1.402122e-3, rel=1e-4)
    assert c.amplitudes["y"] == pytest.approx(8.031331e-3, rel=1e-4)
    assert math.degrees(float(np.max(c.lag_amplitudes))) == pytest.approx(0.884189, rel=1e-4)


def test_five_blade_torus_holds_the_fuselage_modulation_and_agrees_with_simulate(tmp_path):
    """The same rotor with 5 blades: the fuselage's first modulation harmonic is k2 = 10
    (a multiple of n by the cyclic symmetry, even by the half-turn: the physics of
    identical blades), so the default raising must reach H2 >= 10 before it stops. At
    (7, 5) and (9, 7) the fuselage had no admissible k2 != 0 and its "quasi-periodic"
    verdict came from aliasing of k2 = 10 onto -4 (and (11, 9) said periodic). Oracle:
    ``groundres.simulate`` (time integration, an independent method) from HB's own state,
    10 s: quasi_periodic (modulation 1.8e-5), x and y within 1e-5 of HB's."""
    path, _ = write(tmp_path, "b5lagq", **dict(LAGQ3, n=5))
    model = gr.load_model(path)
    (c,) = [c for c in gr.limit_cycles(model, rpm=250.0).cycles if c.stable]
    assert c.quasi_periodic and c.details["harmonics"][1] >= 10
    sim = gr.simulate(model, rpm=250.0, init=c.state, t_end=10.0)
    assert sim.status.code == "quasi_periodic"
    for k in ("x", "y"):
        assert c.amplitudes[k] == pytest.approx(sim.amplitudes[k], rel=1e-5)


@pytest.mark.parametrize("name,rpm", [("b3lagq", 250.0), ("disroll", 260.0)])
def test_tori_nonlinear_lag_dampers_and_dissimilar_roll_against_own_blade_simulation(tmp_path, name, rpm):
    """``groundres lco --model FILE --rpm R --json`` on two tori: (a) 3 blades with lag
    dampers 1500 + 2e4 v|v| (x 1.40214, y 8.03123 mm, lag 0.88418 deg); (b) blade 1's lag
    damper at 30 %, a rolling fuselage (hub 1.8 m, 9000 kg m^2, 3e6, 2e4) with a quadratic
    roll damper 5.8e5 N m s^2/rad^2 (x 12.4613, y 27.7827 mm, roll 0.015082 rad, lags
    9.7953, 5.6661, 4.1829, 5.6661 deg). Oracle: the individual-blade Lagrange equations
    (DOP853, rtol 1e-10) from HB's state, half peak-to-peak over 1.5-5 s (the checker's
    400 s runs, last 200 s: (a) x 1.402122, y 8.031331 mm, lag 0.884189 deg; (b) x
    12.46153, y 27.78383 mm, roll 0.01508416, lags 9.79532, 5.66614, 4.18275, 5.66614 deg:
    within 1.3e-5 of HB for (a), 1.5e-4 for (b) (its roll), ``simulate`` within 2e-5 of
    them). Asserted 1 % (docs: 2 % on a torus; the short window covers 15 revolutions)."""
    cases = {"b3lagq": LAGQ3,
             "disroll": dict(rep=[("lag_damper_N_m_s_per_rad = 4067.5",
                                   "lag_dampers_N_m_s_per_rad = [1220.25, 4067.5, 4067.5, 4067.5]"
                                   "\nhub_height_m = 1.8")],
                             extra=ROLL + '\n[[element]]\nat = "roll"\nlaw = {law = "quadratic", '
                                          'g = 5.8e5}\n')}
    path, text = write(tmp_path, name, **cases[name])
    h = Heli(text)
    cyc = [c for c in gr.limit_cycles(gr.load_model(path), rpm=rpm).cycles if c.stable]
    assert len(cyc) == 1
    c = cyc[0]
    amps = blades_window(h, rad_s(rpm), c.state, 5.0, 1.5)
    for i, j in enumerate(h.act):
        assert c.amplitudes[COORDS[j]] == pytest.approx(amps[i], rel=1e-2)
    np.testing.assert_allclose(c.lag_amplitudes, amps[h.nf:], rtol=1e-2)


# -- 6. design answers of a user model -----------------------------------------------
def test_design_three_blade_rotor_against_lagrange_coleman(tmp_path):
    """``groundres design --model FILE`` for hammond1974_hydraulic with 3 blades: least gear
    damping factor 5.2452428 (both linear gear dampers scaled) on 100-350 rpm; no lag
    damping up to 1000 times the model's stabilises every speed (peak growth 0.00954 1/s at
    174.88 rpm). Oracle: the peak over 100-350 rpm (grid of 120, bounded refinement) of the
    largest real part of the Coleman-transformed Lagrange equations: with the gear dampers
    scaled by the answer times 1 -+ 1e-5 it is +8.2e-6 and -8.2e-6 1/s (asserted: a sign
    change); with 1000 times the lag damper 0.00954201 1/s at 174.880 rpm (asserted 1e-5, the growth and its speed).
    (Also checked, not here: the one-blade degraded-damper bands of the same answer, 50 %
    and 25 %, against own Floquet multipliers: every edge within 2.3e-12.)"""
    path, text = write(tmp_path, "b3", n=3)
    h = Heli(text)
    d = gr.design(gr.load_model(path), parts=("lag", "gear"))
    assert d.lag.status == "none_suffices" and math.isnan(d.lag.value)

    def worst():
        w = np.linspace(rad_s(100.0), rad_s(350.0), 120)
        g = np.array([h.growth(x) for x in w])
        i = int(np.argmax(g))
        r = minimize_scalar(lambda x: -h.growth(x), bounds=(w[max(i - 1, 0)], w[min(i + 1, 119)]),
                            method="bounded", options={"xatol": 1e-10})
        return max(-r.fun, g[i]), r.x
    Cf, Cz = h.Cf.copy(), h.Cz.copy()
    s = d.gear.value
    h.Cf = Cf * s * (1 - 1e-5)
    assert worst()[0] > 0
    h.Cf = Cf * s * (1 + 1e-5)
    assert worst()[0] < 0
    h.Cf, h.Cz = Cf, Cz * 1000.0
    g, w = worst()
    assert g == pytest.approx(0.00954201, rel=1e-5)
    assert d.lag.peak_speed == pytest.approx(w, rel=1e-5)
