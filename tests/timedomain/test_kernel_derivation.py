"""The compiled right-hand side (``groundres.timedomain.kernel``) against Lagrange's equations.

Oracle: the equations of motion are derived here from scratch with sympy (Lagrange's
equations), independently of the hand-derived formulas in ``kernel.py``:

- generalized coordinates: m body coordinates ``q`` and the n blade lag angles ``zeta_k``;
- the hub's in-plane displacement ``h = T q``; a mass element ``dm`` of blade k, at
  distance ``r`` from its lag hinge, is at ``h + e_k (cos psi_k, sin psi_k)
  + r (cos(psi_k + zeta_k), sin(psi_k + zeta_k))`` with ``psi_k = psi(t) + psi0_k`` and
  ``psi' = W(t)`` a prescribed (generic sympy) function, so ``W'`` appears;
- kinetic energy ``1/2 q'^T M_body q' + sum_k int 1/2 |velocity|^2 dm``; the integral
  over the blade is taken exactly from the moments ``int dm = m_k``, ``int r dm = S_k``,
  ``int r^2 dm = I_k`` (``|velocity|^2`` is a quadratic polynomial in ``r``); the
  kernel's mass matrix already contains the blades' hub mass, so
  ``M_body = M - (sum_k m_k) T^T T``;
- potential ``1/2 q^T K q + sum_k 1/2 K_k zeta_k^2``, generalized damping forces
  ``-C q'`` and ``-C_k zeta_k'``.

The derived equations are linear in the accelerations; they are solved numerically
(sympy ``lambdify`` of the mass matrix and of the acceleration-free part, then
``numpy.linalg.solve``) at random states and random times, and compared with the
kernel for body coordinates ``m = 2`` (hub x, y, ``T = I``) and ``m = 3`` (a roll
angle moving the hub, and a general 2 x 3 ``T``), three dissimilar blades, constant
speed and a speed ramp (evaluated inside the ramp, ``W' = rate``).

The linearised and second-order equations are the formal truncations of the derived
equations of motion: every small quantity ``q, q', q'', zeta, zeta', zeta''`` is scaled
by ``eps`` and the equations are Taylor-expanded to ``eps^1`` (``eps^2``); the
zeroth-order terms (rotating imbalance ``m_k e_k W^2``, ``S_k W^2``, the torque
``-(I_k + e_k S_k) W'``) are kept.

Tolerance policy:

- EXACT against the derived nonlinear equations, LINEAR and SECOND_ORDER against the
  truncated derived equations: relative error ``max|kernel - oracle| / max|oracle|``
  below 1e-10 (round-off only; the two sides solve the same linear systems by
  different elimination orders);
- Taylor-order properties, on states ``delta * y`` about the equilibrium ``y = 0`` of
  a balanced rotor at constant speed (identical, equally spaced blades: there the
  zeroth-order terms cancel and ``y = 0`` is an equilibrium): the log-log slope of
  ``|EXACT - LINEAR|`` over delta = 1e-3, 5e-4, 2.5e-4 lies in [1.9, 2.1], that of
  ``|EXACT - SECOND_ORDER|`` exceeds 2.7;
- off equilibrium (dissimilar blades or ``W' != 0``) the accelerations are O(1) at
  ``y = 0``, so the formal linearisation (which drops ``zeta_k x_h''``, ``zeta_k
  zeta_k''``, ...) differs from EXACT by O(delta) and SECOND_ORDER by O(delta^2); the
  slopes are checked to be 1 and 2 there (within 0.15), documenting that property.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
import sympy as sp

from groundres.timedomain.kernel import EXACT, LINEAR, SECOND_ORDER
from groundres.timedomain.kernel import kernel_for, pack

KINDS = {"exact": EXACT, "linear": LINEAR, "second_order": SECOND_ORDER}
_ORDER = {"linear": 1, "second_order": 2}
RTOL = 1e-10
DELTAS = (1e-3, 5e-4, 2.5e-4)


# ---------------------------------------------------------------------------------------
# the oracle: Lagrange's equations with sympy
# ---------------------------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def derivation(m, n):
    """Equations of motion ``E(acc, state, psi, W, W'; params) = 0`` derived with sympy.

    Returns ``(exprs, symbols)``: ``exprs`` the list of the m + n equations (body rows
    first, then the blades, as the kernel's layout), ``symbols`` a dict of the symbols.
    """
    t = sp.Symbol("t", real=True)
    W = sp.Function("W", real=True)(t)
    psi = sp.Function("psi", real=True)(t)
    q = [sp.Function(f"q{i}", real=True)(t) for i in range(m)]
    z = [sp.Function(f"z{k}", real=True)(t) for k in range(n)]
    # parameters
    M = sp.Matrix(m, m, lambda i, j: sp.Symbol(f"M{min(i, j)}{max(i, j)}", real=True))
    K = sp.Matrix(m, m, lambda i, j: sp.Symbol(f"K{min(i, j)}{max(i, j)}", real=True))
    C = sp.Matrix(m, m, lambda i, j: sp.Symbol(f"C{i}{j}", real=True))
    T = sp.Matrix(2, m, lambda i, j: sp.Symbol(f"T{i}{j}", real=True))
    mk = sp.symbols(f"m_0:{n}", real=True)
    Sk = sp.symbols(f"S_0:{n}", real=True)
    Ik = sp.symbols(f"I_0:{n}", real=True)
    ek = sp.symbols(f"e_0:{n}", real=True)
    Kk = sp.symbols(f"Kz_0:{n}", real=True)
    Ck = sp.symbols(f"Cz_0:{n}", real=True)
    p0 = sp.symbols(f"psi0_0:{n}", real=True)
    r = sp.Symbol("r", real=True)

    qv = sp.Matrix(q)
    qd = qv.diff(t)
    hub = T * qv
    m_body = M - sum(mk) * (T.T * T)
    kinetic = sp.Rational(1, 2) * (qd.T * m_body * qd)[0]
    potential = sp.Rational(1, 2) * (qv.T * K * qv)[0]
    for k in range(n):
        ps = psi + p0[k]
        pos = hub + ek[k] * sp.Matrix([sp.cos(ps), sp.sin(ps)]) \
            + r * sp.Matrix([sp.cos(ps + z[k]), sp.sin(ps + z[k])])
        vel = pos.diff(t)
        v2 = (vel.T * vel)[0]
        # int 1/2 |v|^2 dm, |v|^2 = a0 + a1 r + a2 r^2 exactly (pos is affine in r)
        a0 = v2.subs(r, 0)
        a1 = v2.diff(r).subs(r, 0)
        a2 = v2.diff(r, 2) / 2
        kinetic += sp.Rational(1, 2) * (mk[k] * a0 + Sk[k] * a1 + Ik[k] * a2)
        potential += sp.Rational(1, 2) * Kk[k] * z[k] ** 2
    lagrangian = (kinetic - potential).subs(psi.diff(t), W)

    coords = q + z
    forces = [-(C[i, :] * qd)[0] for i in range(m)] + [-Ck[k] * z[k].diff(t) for k in range(n)]
    eqs = []
    for x, force in zip(coords, forces):
        xd = x.diff(t)
        eqs.append(lagrangian.diff(xd).diff(t) - lagrangian.diff(x) - force)

    # plain symbols for the state, the accelerations and the speed
    qs = sp.symbols(f"q_0:{m}", real=True)
    zs = sp.symbols(f"z_0:{n}", real=True)
    qds = sp.symbols(f"qd_0:{m}", real=True)
    zds = sp.symbols(f"zd_0:{n}", real=True)
    qdds = sp.symbols(f"qdd_0:{m}", real=True)
    zdds = sp.symbols(f"zdd_0:{n}", real=True)
    psi_s, w_s, wd_s = sp.symbols("psi_s W_s Wd_s", real=True)
    rules = [(psi.diff(t, 2), W.diff(t)), (psi.diff(t), W)]
    rules += [(x.diff(t, 2), s) for x, s in zip(coords, qdds + zdds)]
    rules += [(x.diff(t), s) for x, s in zip(coords, qds + zds)]
    rules += [(W.diff(t), wd_s), (W, w_s), (psi, psi_s)]
    rules += [(x, s) for x, s in zip(coords, qs + zs)]
    out = []
    for e in eqs:
        for old, new in rules:
            e = e.subs(old, new)
        out.append(e)
    assert not any(e.has(t) for e in out)
    params = (list(M.values()) + list(C) + list(K.values()) + list(T)
              + list(mk + Sk + Ik + ek + Kk + Ck + p0))
    params = list(dict.fromkeys(params))            # symmetric M, K: unique symbols
    symbols = dict(state=qs + zs + qds + zds, acc=qdds + zdds, speed=(psi_s, w_s, wd_s),
                   params=params, M=M, C=C, K=K, T=T, blades=(mk, Sk, Ik, ek, Kk, Ck, p0))
    return out, symbols


@functools.lru_cache(maxsize=None)
def oracle(m, n, kind):
    """Lambdified ``(A, b)``, ``A acc = b``, of the derived equations (``kind`` truncation)."""
    exprs, s = derivation(m, n)
    small = s["state"] + s["acc"]
    if kind != "exact":
        eps = sp.Symbol("eps")
        order = _ORDER[kind]
        scaled = [e.xreplace({x: eps * x for x in small}) for e in exprs]
        exprs = []
        for e in scaled:
            series, d = 0, e
            for j in range(order + 1):
                series += d.subs(eps, 0) / math.factorial(j)
                d = d.diff(eps)
            exprs.append(series)
    eqs = sp.Matrix(exprs)
    acc = sp.Matrix(s["acc"])
    a = eqs.jacobian(acc)
    assert not any(x.has(*s["acc"]) for x in a)       # linear in the accelerations
    b = -eqs.xreplace({x: 0 for x in s["acc"]})
    args = (list(s["state"]), list(s["speed"]), s["params"])
    return sp.lambdify(args, a, modules="numpy", cse=True), \
        sp.lambdify(args, b, modules="numpy", cse=True)


# ---------------------------------------------------------------------------------------
# models, speeds, evaluation
# ---------------------------------------------------------------------------------------

class Model:
    """Numerical parameters of one case: body matrices, hub participation, blades."""

    def __init__(self, mass, damping, stiffness, hub, blades, speed):
        self.mass, self.damping, self.stiffness = mass, damping, stiffness
        self.hub = np.asarray(hub, float)
        self.blades = np.asarray(blades, float)   # rows (m, S, I, e, K_lag, C_lag, psi0)
        self.speed = speed
        self.m, self.n = mass.shape[0], len(blades)

    def packed(self, kind):
        mb, sb, ib, eb, kb, cb, pb = self.blades.T
        rows = np.column_stack([ib, sb, eb * sb, mb * eb, kb, cb, pb])
        return pack(mass=self.mass, c0=self.damping, k0=self.stiffness, hub=self.hub,
                    blades=rows, kinematics=KINDS[kind], speed=self.speed)

    def speed_at(self, t):
        """``(psi, W, W')`` of the speed law, written out independently of the kernel."""
        mode, values = self.speed
        if mode == 0:
            return values[0] * t, values[0], 0.0
        w0, rate, ta, tb = values
        assert ta < t < tb
        return w0 * t + 0.5 * rate * (t - ta) ** 2, w0 + rate * (t - ta), rate

    def param_values(self, m, n):
        """Values in the order of ``derivation(m, n)[1]['params']``."""
        _, s = derivation(m, n)
        value = {}
        for name, mat in (("M", self.mass), ("C", self.damping), ("K", self.stiffness),
                          ("T", self.hub)):
            for (i, j), sym in np.ndenumerate(np.array(s[name].tolist(), dtype=object)):
                value[sym] = float(mat[i, j])
        for col, syms in enumerate(s["blades"]):
            for k, sym in enumerate(syms):
                value[sym] = float(self.blades[k, col])
        return [value[x] for x in s["params"]]


def derived_rhs(model, kind, t, y):
    """``dy/dt`` from the sympy-derived equations (``kind`` exact or a truncation)."""
    a_fun, b_fun = oracle(model.m, model.n, kind)
    args = (list(y), list(model.speed_at(t)), model.param_values(model.m, model.n))
    acc = np.linalg.solve(np.asarray(a_fun(*args), float),
                          np.asarray(b_fun(*args), float).ravel())
    nq = model.m + model.n
    return np.concatenate([y[nq:], acc])


def kernel_rhs(p, t, y):
    out = np.empty(len(y))
    kernel_for(p)(float(t), np.ascontiguousarray(y, dtype=float), p.copy(), out)
    return out


def _spd(rng, m, scale):
    a = rng.normal(size=(m, m))
    return scale * (np.eye(m) + 0.2 * (a + a.T))


def _blades(rng, n, identical=False):
    rows = []
    for k in range(n):
        mass = 0.3 if identical else rng.uniform(0.2, 0.5)
        length = 1.0 if identical else rng.uniform(0.7, 1.3)
        frac = 0.9 if identical else rng.uniform(0.6, 1.0)   # non-uniform: S^2 < m I
        s1 = 0.5 * mass * length * frac
        inertia = mass * length ** 2 / 3.0
        e = 0.15 if identical else rng.uniform(0.05, 0.3)
        k_lag = 0.4 if identical else rng.uniform(0.0, 1.0)
        c_lag = 0.05 if identical else rng.uniform(0.0, 0.2)
        psi0 = 2 * np.pi * k / n + (0.0 if identical else rng.uniform(-0.3, 0.3))
        rows.append((mass, s1, inertia, e, k_lag, c_lag, psi0))
    return rows


def _model(case, speed, seed=0, identical=False):
    rng = np.random.default_rng(seed)
    blades = _blades(rng, 3, identical)
    m = 2 if case == "hub_xy" else 3
    if case == "hub_xy":
        hub = np.eye(2)
    elif case == "roll":
        height = 0.8                                    # x_h = x, y_h = y - h phi
        hub = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, -height]])
    else:
        hub = rng.normal(size=(2, 3))
    total = sum(b[0] for b in blades)
    mass = _spd(rng, m, 3.0) + total * hub.T @ hub      # blades' hub mass included
    damping = rng.normal(scale=0.1, size=(m, m))        # need not be symmetric
    stiffness = _spd(rng, m, 2.0)
    return Model(mass, damping, stiffness, hub, blades, speed)


SPEEDS = {"constant": (0, (2.3,)), "ramp": (1, (1.1, 0.7, 0.2, 5.0))}
CASES = [(c, s) for c in ("hub_xy", "roll", "general_hub") for s in SPEEDS]


def _random_state(rng, model, scale=1.0):
    nq = model.m + model.n
    y = np.concatenate([0.2 * rng.normal(size=model.m), 0.5 * rng.normal(size=model.n),
                        rng.normal(size=nq)])
    return scale * y


def _random_time(rng, model):
    return rng.uniform(0.3, 4.9) if model.speed[0] == 1 else rng.uniform(-10.0, 10.0)


def _rel(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


# ---------------------------------------------------------------------------------------
# kernel == derivation
# ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("kind", list(KINDS))
@pytest.mark.parametrize("case,speed", CASES)
def test_kernel_equals_lagrange_equations(case, speed, kind):
    model = _model(case, SPEEDS[speed], seed=len(case) + 7 * len(speed))
    p = model.packed(kind)
    rng = np.random.default_rng(11)
    worst = 0.0
    for _ in range(12):
        y = _random_state(rng, model)
        t = _random_time(rng, model)
        worst = max(worst, _rel(kernel_rhs(p, t, y), derived_rhs(model, kind, t, y)))
    assert worst < RTOL, f"{kind} {case} {speed}: max relative error {worst:.3e}"


def test_oracle_is_not_trivial():
    """The derived equations do distinguish the kinematics (and the tests can fail)."""
    model = _model("roll", SPEEDS["ramp"], seed=3)
    rng = np.random.default_rng(5)
    y, t = _random_state(rng, model), 1.3
    exact = derived_rhs(model, "exact", t, y)
    for kind in ("linear", "second_order"):
        assert _rel(derived_rhs(model, kind, t, y), exact) > 1e-3
        assert _rel(kernel_rhs(model.packed(kind), t, y), exact) > 1e-3


# ---------------------------------------------------------------------------------------
# Taylor order of the truncations
# ---------------------------------------------------------------------------------------

def _slopes(model, kind, seed=2):
    """Observed log-log slopes of ``|EXACT - kind|`` (accelerations) over ``DELTAS``."""
    rng = np.random.default_rng(seed)
    nq = model.m + model.n
    p_exact, p_kind = model.packed("exact"), model.packed(kind)
    slopes = []
    for _ in range(4):
        y = _random_state(rng, model)
        t = _random_time(rng, model)
        d = [np.max(np.abs(kernel_rhs(p_exact, t, x * y)[nq:] - kernel_rhs(p_kind, t, x * y)[nq:]))
             for x in DELTAS]
        slopes += [math.log(d[i] / d[i + 1]) / math.log(DELTAS[i] / DELTAS[i + 1])
                   for i in range(len(d) - 1)]
    return np.array(slopes)


@pytest.mark.parametrize("case", ["hub_xy", "roll", "general_hub"])
def test_taylor_order_about_equilibrium(case):
    model = _model(case, SPEEDS["constant"], seed=4, identical=True)
    lin = _slopes(model, "linear")
    sec = _slopes(model, "second_order")
    assert np.all(np.abs(lin - 2.0) < 0.1), lin
    assert np.all(sec > 2.7), sec


@pytest.mark.parametrize("identical,speed", [(False, "constant"), (True, "ramp"),
                                             (False, "ramp")])
def test_taylor_order_off_equilibrium(identical, speed):
    """O(1) accelerations at y = 0: the formal truncations lose one order."""
    model = _model("roll", SPEEDS[speed], seed=4, identical=identical)
    lin = _slopes(model, "linear")
    sec = _slopes(model, "second_order")
    assert np.all(np.abs(lin - 1.0) < 0.15), lin
    assert np.all(np.abs(sec - 2.0) < 0.15), sec
