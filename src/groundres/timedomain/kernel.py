"""The one compiled right-hand side of every rotorcraft model, specialised on its shape.

State ``y = (q, zeta, q', zeta')``: ``q`` the m "body" coordinates with constant
mass matrix (fuselage degrees of freedom, and, for a multiblade model, the
multiblade lag coordinates too), ``zeta`` the lag angles of the individual
blades (rad; none for a multiblade model). The equations (derived with
Lagrange's equations in ``tests/timedomain/test_kernel_derivation.py``) are::

    M q'' + C(W) q' + K(W, W') q + sum_e b_e F_e(b_e . q') = T^T f_rotor + f sin(w t)
    I_k zeta_k'' + C_k zeta_k' + K_k zeta_k + e_k S_k W^2 sin(zeta_k) + F_k(zeta_k')
        = S_k (x_h'' sigma_k - y_h'' gamma_k) - (I_k + e_k S_k cos zeta_k) W'

with the rotor speed ``W(t)``, the azimuth ``psi_k = int W dt + psi0_k``, the hub's
in-plane displacement ``(x_h, y_h) = T q``, ``C = C0 + W C1`` and ``K = K0 + W K1 +
W^2 K2 + W' K3`` (the multiblade transform gives these polynomial speed
dependences), ``sigma_k = sin(psi_k + zeta_k)``, ``gamma_k = cos(psi_k + zeta_k)`` and
the rotor's force on the hub::

    f_x = sum_k S_k [(W' + zeta_k'') sigma_k + (W + zeta_k')^2 gamma_k]
          + m_k e_k (W' sin psi_k + W^2 cos psi_k)
    f_y = sum_k -S_k [(W' + zeta_k'') gamma_k - (W + zeta_k')^2 sigma_k]
          - m_k e_k (W' cos psi_k - W^2 sin psi_k).

Three kinematics: ``EXACT`` as written (Tongue's Eq. A1 for the x-only hub),
``SECOND_ORDER`` (Eq. A2: every product kept to second order in the small
motions) and ``LINEAR`` (Eqs. 1-2: first order, ``sin zeta = zeta``). The blade
accelerations are eliminated exactly: ``zeta_k'' = (r_k + S_k w_k . T q'') / I_k``
with ``w_k = (sigma_k, -gamma_k)``, leaving the m x m system
``(M - T^T [sum_k S_k^2 / I_k w_k w_k^T] T) q'' = ...``, solved by Gaussian
elimination at each call.

Nonlinear elements ``F_e`` act on a body coordinate ``b_e . q`` or on one
blade's lag angle, with the laws of :data:`LAWS`. Models without individual
blades at a constant speed whose elements are velocity laws (the multiblade
equations, Eqs. 21-23; the forced oscillator of Eq. 25) use :func:`_rhs_constant`,
every other model :func:`_rhs_general`: one code path, compiled for the model's
shape (:func:`shape_of`: sizes, kinematics, speed mode, forcing, each element's
target and law, the offsets of the blocks of ``p``) so that loops have known
lengths and no branch reads a table, while every number comes from the packed
parameter vector ``p`` (:func:`pack`). :func:`kernel_for` gives it fused into the
DOP853 stage loop; :func:`integrate` and :func:`integrate_batch` run it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types

from ..numerics.integrate.fused_rhs import FusedRhs, fused
from ..validation import check_real

__all__ = ["kernel_for", "shape_of", "integrate", "integrate_batch", "LINEAR", "EXACT",
           "SECOND_ORDER", "LAWS", "ELEMENT_WIDTH", "pack", "law_force", "elastomer_force",
           "MAX_RTOL", "MAX_ATOL", "check_rtol", "check_atol"]

#: the loosest tolerances a simulation takes: looser ones are no simulation of the
#: equations (tongue1984 at omega~ 1.3 with atol 2.5 answered a quasi-periodic motion of
#: x~ 695; its limit cycle is 0.831), with success
MAX_RTOL, MAX_ATOL = 1e-2, 1e-4


def check_rtol(rtol) -> float:
    """A simulation's relative tolerance, in [1e-15, :data:`MAX_RTOL`]."""
    return check_real("rtol", rtol, 1e-15, MAX_RTOL)


def check_atol(atol) -> float:
    """A simulation's absolute tolerance, in [0, :data:`MAX_ATOL`] (the state's units: m,
    rad or x~)."""
    return check_real("atol", atol, 0.0, MAX_ATOL)

LINEAR, EXACT, SECOND_ORDER = 0, 1, 2
#: law name -> code; parameters in element columns 3.. (see :func:`law_force`)
LAWS = {"linear": 0, "quadratic": 1, "linear_quadratic": 2, "power": 3, "coulomb": 4,
        "smooth_friction": 5, "relief_valve": 6, "elastomer": 7}
#: element row: target kind (0 body vector, 1 blade), target index / vector offset,
#: law, 6 law parameters, table offset, table length, offset of M^-1 b (fast path)
ELEMENT_WIDTH = 12
_HEAD = 16
_BLADE_WIDTH = 8


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def law_force(law, a, b, c, x, v):
    """Force of element law ``law`` at displacement ``x`` and velocity ``v`` (scalars).

    0 linear ``a v``; 1 quadratic ``a v|v|``; 2 linear + quadratic ``a v + b v|v|``;
    3 power ``a |v|^b sign v``; 4 Coulomb ``a sign v``; 5 smoothed friction
    ``a tanh(v / b)``; 6 relief valve ``a v`` up to ``|v| = b``, slope ``c`` beyond.
    The elastomer (7) is :func:`elastomer_force`. Inlined into the kernels, where
    ``law`` is a compile-time constant and the other laws' branches go.
    """
    if law == 0:
        return a * v
    if law == 1:
        return a * v * abs(v)
    if law == 2:
        return a * v + b * v * abs(v)
    s = 1.0 if v > 0 else (-1.0 if v < 0 else 0.0)
    if law == 3:
        return a * s * abs(v) ** b
    if law == 4:
        return a * s
    if law == 5:
        return a * math.tanh(v / b)
    if abs(v) <= b:
        return a * v
    return s * (a * b + c * (abs(v) - b))


@njit(cache=True, nogil=True, error_model="numpy")
def elastomer_force(p, tab, n_tab, w_ref, x, v):
    """Elastomer ``K'(A) x + C(A) v``, ``A = sqrt(x^2 + (v / w_ref)^2)``, from the table.

    ``p[tab:]`` holds the amplitudes ``A_i`` (ascending), storage stiffnesses
    ``K'_i`` and dampings ``C_i = K''_i / w_ref``; linear interpolation, constant
    beyond the ends.
    """
    amp = math.sqrt(x * x + (v / w_ref) ** 2)
    k_s, c_s = p[tab + n_tab], p[tab + 2 * n_tab]
    if amp >= p[tab + n_tab - 1]:
        k_s, c_s = p[tab + 2 * n_tab - 1], p[tab + 3 * n_tab - 1]
    elif amp > p[tab]:
        j = 0
        while p[tab + j + 1] < amp:
            j += 1
        u = (amp - p[tab + j]) / (p[tab + j + 1] - p[tab + j])
        k_s = p[tab + n_tab + j] + u * (p[tab + n_tab + j + 1] - p[tab + n_tab + j])
        c_s = p[tab + 2 * n_tab + j] + u * (p[tab + 2 * n_tab + j + 1]
                                            - p[tab + 2 * n_tab + j])
    return k_s * x + c_s * v


@njit(cache=True, nogil=True, error_model="numpy")
def _speed(t, p, o):
    """Rotor speed W, its rate W' and the azimuth psi = int W dt at time t (a ramp or a
    table; a constant speed is the kernels' own branch)."""
    mode = int(p[4])
    if mode == 1:                       # ramp: W0 from t_a to t_b at rate r, constant outside
        w0, rate, ta, tb = p[o], p[o + 1], p[o + 2], p[o + 3]
        if t <= ta:
            return w0, 0.0, w0 * t
        if t < tb:
            return w0 + rate * (t - ta), rate, w0 * t + 0.5 * rate * (t - ta) ** 2
        w1 = w0 + rate * (tb - ta)
        return w1, 0.0, w0 * tb + 0.5 * rate * (tb - ta) ** 2 + w1 * (t - tb)
    n = int(p[o])                       # table: times, speeds, azimuths at the nodes
    tt, ww, pp = o + 1, o + 1 + n, o + 1 + 2 * n
    if t <= p[tt]:
        return p[ww], 0.0, p[pp] + p[ww] * (t - p[tt])
    if t >= p[tt + n - 1]:
        return p[ww + n - 1], 0.0, p[pp + n - 1] + p[ww + n - 1] * (t - p[tt + n - 1])
    j = 0
    while p[tt + j + 1] < t:
        j += 1
    dt = t - p[tt + j]
    rate = (p[ww + j + 1] - p[ww + j]) / (p[tt + j + 1] - p[tt + j])
    return p[ww + j] + rate * dt, rate, p[pp + j] + p[ww + j] * dt + 0.5 * rate * dt * dt


@njit(nogil=True, error_model="numpy", inline="always")
def _element_force(shape, e, p, xb, vb):
    """Force of element ``e``: its law from the shape, its numbers from its row of p."""
    law = shape[_S_ELEMENTS + _S_ELEMENT_WIDTH * e + 1]
    row = shape[_S_ELEMENT_ROWS] + ELEMENT_WIDTH * e
    if law == 7:
        return elastomer_force(p, int(p[row + 9]), int(p[row + 10]), p[row + 3], xb, vb)
    return law_force(law, p[row + 3], p[row + 4], p[row + 5], xb, vb)


@njit(nogil=True, error_model="numpy")
def _rhs_constant(shape, t, y, p, dydt):
    """No blades, constant speed: ``q'' = -M^-1 (C q' + K q + sum_e b_e F_e - f sin(w t))``.

    ``p`` holds ``M^-1 C``, ``M^-1 K``, ``M^-1 f`` (rows) and, per element, ``M^-1 b``
    (:func:`pack`) at the offsets in ``shape`` (:func:`shape_of`). Elements are
    velocity laws (no elastomer: an elastomer acts on a blade's lag angle, which
    needs the general kernel).
    """
    m, n_el = shape[_S_M], shape[_S_N_ELEMENTS]
    oa, ofo = shape[_S_FAST], shape[_S_FORCE]
    mm = m * m
    sf = math.sin(p[ofo] * t) if shape[_S_FORCED] else 1.0
    for i in range(m):
        acc = p[oa + 2 * mm + i] * sf
        for j in range(m):
            acc -= p[oa + i * m + j] * y[m + j] + p[oa + mm + i * m + j] * y[j]
        dydt[m + i] = acc
        dydt[i] = y[m + i]
    for e in range(n_el):
        el = _S_ELEMENTS + _S_ELEMENT_WIDTH * e
        idx = shape[el + 2]
        xb, vb = 0.0, 0.0
        for j in range(m):
            xb += p[idx + j] * y[j]
            vb += p[idx + j] * y[m + j]
        row = shape[_S_ELEMENT_ROWS] + ELEMENT_WIDTH * e
        force = law_force(shape[el + 1], p[row + 3], p[row + 4], p[row + 5], xb, vb)
        ob = shape[el + 3]
        for i in range(m):
            dydt[m + i] -= p[ob + i] * force


@njit(nogil=True, error_model="numpy")
def _rhs_general(shape, t, y, p, dydt):
    """``dydt = f(t, y; p)`` of any model packed in ``p`` (module docstring), compiled for
    its ``shape`` (:func:`shape_of`)."""
    m, nbl, kin, n_el = shape[_S_M], shape[_S_BLADES], shape[_S_KINEMATICS], \
        shape[_S_N_ELEMENTS]
    ob, obl, ofo, osc = shape[_S_BODY], shape[_S_BLADE], shape[_S_FORCE], shape[_S_SCRATCH]
    osp = int(p[8])
    mm = m * m
    nq = m + nbl
    if shape[_S_SPEED] == 0:
        w, wd, psi = p[osp], 0.0, p[osp] * t
    else:
        w, wd, psi = _speed(t, p, osp)
    # r_b = -C q' - K q + f sin(w_f t): in the scratch vector at osc + mm
    forced = shape[_S_FORCED]
    sf = math.sin(p[ofo] * t) if forced else 0.0
    for i in range(m):
        acc = p[ofo + 1 + i] * sf if forced else p[ofo + 1 + i]
        for j in range(m):
            ij = i * m + j
            c_ij = p[ob + mm + ij] + w * p[ob + 2 * mm + ij]
            k_ij = (p[ob + 3 * mm + ij] + w * p[ob + 4 * mm + ij]
                    + w * w * p[ob + 5 * mm + ij] + wd * p[ob + 6 * mm + ij])
            acc -= c_ij * y[nq + j] + k_ij * y[j]
        p[osc + mm + i] = acc
    # blade rows: keep sigma_k in dydt[m + k] and r_k in dydt[nq + m + k] until q'' is known
    fx, fy = 0.0, 0.0                       # rotor force on the hub (acceleration-free part)
    wxx, wxy, wyy = 0.0, 0.0, 0.0           # sum_k S_k^2 / I_k w_k w_k^T
    for k in range(nbl):
        base = obl + _BLADE_WIDTH * k
        inertia, s1, es, me = p[base], p[base + 1], p[base + 2], p[base + 3]
        z, zd = y[m + k], y[nq + m + k]
        ps = psi + p[base + 6]
        if kin == EXACT:
            sg, cg = math.sin(ps + z), math.cos(ps + z)
            rk = -p[base + 5] * zd - p[base + 4] * z - es * w * w * math.sin(z) \
                - (inertia + es * math.cos(z)) * wd
            fx += s1 * (wd * sg + (w + zd) ** 2 * cg)
            fy += s1 * (-wd * cg + (w + zd) ** 2 * sg)
            if me != 0.0:                   # sin and cos are the cost: none for m e = 0
                sp, cp = math.sin(ps), math.cos(ps)
                fx += me * (wd * sp + w * w * cp)
                fy += me * (-wd * cp + w * w * sp)
        else:
            sp, cp = math.sin(ps), math.cos(ps)
            if kin == SECOND_ORDER:
                sg, cg = sp + z * cp, cp - z * sp
                rk = -p[base + 5] * zd - (p[base + 4] + es * w * w) * z \
                    - (inertia + es * (1.0 - 0.5 * z * z)) * wd
                quad = w * w + 2.0 * w * zd + zd * zd
                fx += s1 * (wd * (sg - 0.5 * z * z * sp) + quad * cp
                            - (w * w * z + 2.0 * w * zd * z) * sp - 0.5 * w * w * z * z * cp)
                fy += s1 * (-wd * (cg - 0.5 * z * z * cp) + quad * sp
                            + (w * w * z + 2.0 * w * zd * z) * cp - 0.5 * w * w * z * z * sp)
            else:
                sg, cg = sp, cp
                rk = -p[base + 5] * zd - (p[base + 4] + es * w * w) * z - (inertia + es) * wd
                fx += s1 * (wd * sp + w * w * cp + wd * z * cp + 2.0 * w * zd * cp
                            - w * w * z * sp)
                fy += s1 * (-wd * cp + w * w * sp + wd * z * sp + 2.0 * w * zd * sp
                            + w * w * z * cp)
            fx += me * (wd * sp + w * w * cp)
            fy += me * (-wd * cp + w * w * sp)
        g = s1 * s1 / inertia
        wxx += g * sg * sg
        wxy -= g * sg * cg
        wyy += g * cg * cg
        dydt[m + k] = sg
        dydt[nq + m + k] = rk
        p[osc + mm + 2 * m + k] = cg        # kept: the sines and cosines are the cost
    # nonlinear elements: on a body coordinate b . q (force -b F) or on one blade
    for e in range(n_el):
        el = _S_ELEMENTS + _S_ELEMENT_WIDTH * e
        on_blade, idx = shape[el] == 1, shape[el + 2]
        xb, vb = 0.0, 0.0
        if on_blade:
            xb, vb = y[m + idx], y[nq + m + idx]
        else:
            for j in range(m):
                xb += p[idx + j] * y[j]
                vb += p[idx + j] * y[nq + j]
        force = _element_force(shape, e, p, xb, vb)
        if on_blade:
            dydt[nq + m + idx] -= force
        else:
            for j in range(m):
                p[osc + mm + j] -= p[idx + j] * force
    # T^T (rotor force + sum_k S_k r_k / I_k w_k) into the right-hand side; A = M - T^T W T
    gx, gy = fx, fy
    for k in range(nbl):
        base = obl + _BLADE_WIDTH * k
        sg, cg = dydt[m + k], p[osc + mm + 2 * m + k]
        fac = p[base + 1] * dydt[nq + m + k] / p[base]
        gx += fac * sg
        gy -= fac * cg
    ot = ob + 7 * mm
    for i in range(m):
        ti_x, ti_y = p[ot + i], p[ot + m + i]
        p[osc + mm + i] += ti_x * gx + ti_y * gy
        for j in range(m):
            tj_x, tj_y = p[ot + j], p[ot + m + j]
            p[osc + i * m + j] = p[ob + i * m + j] - (
                ti_x * (wxx * tj_x + wxy * tj_y) + ti_y * (wxy * tj_x + wyy * tj_y))
    # Gaussian elimination with partial pivoting: A q'' = rhs (in place in the scratch)
    a0, r0 = osc, osc + mm
    for col in range(m):
        piv, big = col, abs(p[a0 + col * m + col])
        for r in range(col + 1, m):
            if abs(p[a0 + r * m + col]) > big:
                piv, big = r, abs(p[a0 + r * m + col])
        if piv != col:
            for j in range(m):
                tmp = p[a0 + col * m + j]
                p[a0 + col * m + j] = p[a0 + piv * m + j]
                p[a0 + piv * m + j] = tmp
            tmp = p[r0 + col]
            p[r0 + col] = p[r0 + piv]
            p[r0 + piv] = tmp
        d = p[a0 + col * m + col]
        for r in range(col + 1, m):
            fct = p[a0 + r * m + col] / d
            if fct != 0.0:
                for j in range(col, m):
                    p[a0 + r * m + j] -= fct * p[a0 + col * m + j]
                p[r0 + r] -= fct * p[r0 + col]
    for i in range(m - 1, -1, -1):
        acc = p[r0 + i]
        for j in range(i + 1, m):
            acc -= p[a0 + i * m + j] * dydt[nq + j]
        dydt[nq + i] = acc / p[a0 + i * m + i]
    for i in range(m):
        dydt[i] = y[nq + i]
    # hub acceleration, then the blade accelerations
    xh, yh = 0.0, 0.0
    for j in range(m):
        xh += p[ot + j] * dydt[nq + j]
        yh += p[ot + m + j] * dydt[nq + j]
    for k in range(nbl):
        base = obl + _BLADE_WIDTH * k
        sg, cg = dydt[m + k], p[osc + mm + 2 * m + k]
        dydt[nq + m + k] = (dydt[nq + m + k] + p[base + 1] * (sg * xh - cg * yh)) / p[base]
        dydt[m + k] = y[nq + m + k]


_S_FAMILY, _S_M, _S_BLADES, _S_KINEMATICS, _S_SPEED, _S_FORCED, _S_N_ELEMENTS, _S_BODY, \
    _S_BLADE, _S_ELEMENT_ROWS, _S_FORCE, _S_SCRATCH, _S_FAST, _S_ELEMENTS = range(14)
_S_ELEMENT_WIDTH = 4
_CONSTANT, _GENERAL = 0, 1
_F8, _I8, _V = types.float64, types.int64, types.float64[::1]
#: the general kernel's helpers with their own disk cache (compiled first on a cold cache)
_HELPERS = ((elastomer_force, types.float64(_V, _I8, _I8, _F8, _F8, _F8)),
            (_speed, types.UniTuple(_F8, 3)(_F8, _V, _I8)))


def shape_of(p) -> tuple:
    """The static shape of the packed model ``p``: what its kernel is compiled for.

    Ints: the family (0 the constant-matrix kernel, 1 the general one), m, blades,
    kinematics, speed mode, forced (0/1), the number of elements, the offsets in
    ``p`` of the body matrices, blades, element rows, force, scratch and
    constant-matrix blocks (functions of the sizes, :func:`pack`), then per
    element: on a blade (0/1), law code, target (vector offset or blade), offset
    of ``M^-1 b``. Every number of the model (and the tables and speed profile, of
    any length) stays in ``p``.
    """
    p = np.asarray(p, dtype=float)
    m, nbl, kin, n_el, mode = (int(v) for v in p[:5])
    o_body, o_blade, o_elem, _, o_force, o_scratch, o_fast = (int(v) for v in p[5:12])
    rows = p[o_elem:o_elem + ELEMENT_WIDTH * n_el].reshape(n_el, ELEMENT_WIDTH)
    elements = tuple(int(v) for r in rows for v in (r[0], r[2], r[1], r[11]))
    family = _CONSTANT if o_fast != 0 else _GENERAL
    return (family, m, nbl, kin, mode, int(p[o_force] != 0.0), n_el, o_body, o_blade, o_elem,
            o_force, o_scratch, o_fast) + elements


def kernel_for(p) -> FusedRhs:
    """The compiled right-hand side of the packed model ``p``, specialised on its shape.

    One code path for every model: :func:`_rhs_constant` (models without individual
    blades at a constant speed whose elements are velocity laws: the multiblade
    equations, Eqs. 21-23; the forced oscillator of Eq. 25) or :func:`_rhs_general`,
    compiled for the model's :func:`shape_of` (sizes, kinematics, speed mode,
    element laws, offsets: loops of known length, no branches on tables), the
    numbers read from ``p``. The result
    (:func:`groundres.numerics.integrate.fused_rhs.fused`) has the right-hand side
    compiled into the DOP853 stage loop, and is callable as ``kernel(t, y, p,
    dydt)``. Each shape compiles once (about a second), then loads from numba's disk
    cache.
    """
    shape = shape_of(p)
    if shape[_S_FAMILY] == _CONSTANT:
        return fused(_rhs_constant, shape)
    return fused(_rhs_general, shape, _HELPERS)


def pack(*, mass, c0, k0, c1=None, k1=None, k2=None, k3=None, hub=None, blades=None,
         kinematics=LINEAR, elements=(), speed=(0, (0.0,)), forcing=None) -> np.ndarray:
    """The flat parameter vector ``p`` of a model (the layout; the compiled right-hand sides
    read it at the offsets :func:`shape_of` takes from its header).

    Parameters
    ----------
    mass, c0, k0 : array_like (m, m)
        Body mass matrix (the blades' masses at the hub included), damping and
        stiffness at zero rotor speed; ``c1``, ``k1``, ``k2``, ``k3`` the speed
        terms (default zero).
    hub : array_like (2, m), optional
        ``T``: hub displacement (x, y) per unit body coordinate (needed with blades).
    blades : array_like (n, 7), optional
        Per blade ``I, S, e S, m e, K_lag, C_lag, psi0``.
    kinematics : {LINEAR, EXACT, SECOND_ORDER}
    elements : sequence of (target, law, params, table)
        ``target`` a body vector b (length m) or ``("blade", k)``; ``law`` a key
        of :data:`LAWS`; ``params`` up to 4 floats; ``table`` None or an array
        (3, j) of amplitudes, storage stiffnesses and dampings (elastomer).
    speed : (mode, values)
        ``(0, (W,))`` constant; ``(1, (W0, rate, t_a, t_b))`` a ramp; ``(2, (times,
        speeds))`` a piecewise-linear profile.
    forcing : (w, f), optional
        Body force ``f sin(w t)`` (``w = 0``: the constant force f).
    """
    mass = np.atleast_2d(np.asarray(mass, dtype=float))
    m = mass.shape[0]
    zero = np.zeros((m, m))
    mats = [mass] + [zero if x is None else np.atleast_2d(np.asarray(x, dtype=float))
                     for x in (c0, c1, k0, k1, k2, k3)]
    hub = np.zeros((2, m)) if hub is None else np.asarray(hub, dtype=float).reshape(2, m)
    bl = np.zeros((0, 7)) if blades is None else np.atleast_2d(np.asarray(blades, float))
    body = np.concatenate([x.ravel() for x in mats] + [hub.ravel()])
    blade_block = np.zeros(_BLADE_WIDTH * bl.shape[0])
    for k, row in enumerate(bl):
        blade_block[_BLADE_WIDTH * k:_BLADE_WIDTH * k + 7] = row
    speed_block = _speed_block(*speed)
    fw, fvec = (0.0, np.zeros(m)) if forcing is None else (float(forcing[0]),
                                                             np.asarray(forcing[1], float))
    head = np.zeros(_HEAD)
    head[:5] = (m, bl.shape[0], kinematics, len(elements), speed[0])
    # the blocks whose sizes the shape fixes first (their offsets are compile-time
    # constants of the kernel, shape_of), then the tables and the speed block (any length)
    o_body = _HEAD
    o_blade = o_body + body.size
    o_elem = o_blade + blade_block.size
    rows = [np.zeros(ELEMENT_WIDTH) for _ in elements]
    vectors = [np.asarray(target, dtype=float).ravel() for target, _, _, _ in elements
               if not isinstance(target, tuple)]
    o_vec = o_elem + ELEMENT_WIDTH * len(elements)
    o_force = o_vec + m * len(vectors)
    o_scratch = o_force + 1 + m
    n_scratch = m * m + 2 * m + bl.shape[0]     # A, its right-hand side, spare, cos per blade
    o_end = o_scratch + n_scratch
    fast = []
    velocity_laws = all(law != "elastomer" for _, law, _, _ in elements)
    if bl.shape[0] == 0 and speed[0] == 0 and velocity_laws:   # M^-1 C, M^-1 K, M^-1 f
        w = float(speed[1][0])
        minv = np.linalg.inv(mats[0])
        cw = mats[1] + w * mats[2]
        kw = mats[3] + w * mats[4] + w * w * mats[5]
        head[11] = o_end
        fast = [minv @ cw, minv @ kw, minv @ fvec]
        for r, (target, _, _, _) in zip(rows, elements):
            r[11] = o_end + sum(np.asarray(x).size for x in fast)
            fast.append(minv @ np.asarray(target, dtype=float).ravel())
        o_end += sum(x.size for x in fast)
    tables, n_vec = [], 0
    for row, (target, law, params, table) in zip(rows, elements):
        row[2] = LAWS[law]
        row[3:3 + len(params)] = params
        if isinstance(target, tuple):
            row[0], row[1] = 1, target[1]
        else:
            row[1] = o_vec + m * n_vec
            n_vec += 1
        if table is not None:
            tab = np.asarray(table, dtype=float)
            row[9] = o_end + sum(x.size for x in tables)
            row[10] = tab.shape[1]
            tables.append(tab.ravel())
    o_speed = o_end + sum(x.size for x in tables)
    head[5:11] = (o_body, o_blade, o_elem, o_speed, o_force, o_scratch)
    parts = [head, body, blade_block] + rows + vectors + [[fw], fvec, np.zeros(n_scratch)] \
        + fast + tables + [speed_block]
    return np.concatenate([np.asarray(x, dtype=float).ravel() for x in parts])


def _speed_block(mode, values):
    if mode == 0:
        return np.array([float(values[0])])
    if mode == 1:
        return np.asarray(values, dtype=float)
    times, speeds = (np.asarray(v, dtype=float) for v in values)
    psi = np.concatenate([[0.0], np.cumsum(0.5 * (speeds[1:] + speeds[:-1]) * np.diff(times))])
    psi += speeds[0] * times[0]
    return np.concatenate([[times.size], times, speeds, psi])


def integrate(p, y0, t_span, **options):
    """:func:`groundres.numerics.integrate.solve` of the packed model ``p`` with its kernel."""
    from ..numerics.integrate import solve

    return solve(kernel_for(p), y0, t_span, p, **options)


def integrate_batch(ps, y0s, t_span, **options):
    """:func:`groundres.numerics.integrate.solve_batch` of packed models (one row each).

    Rows of different shapes (another law, a forcing switched on) run as one batch
    per shape; the result is in the rows' order.
    """
    from dataclasses import replace

    from ..numerics.integrate import solve_batch

    ps = np.atleast_2d(np.asarray(ps, dtype=float))
    shapes = [shape_of(row) for row in ps]
    if len(set(shapes)) == 1:
        return solve_batch(kernel_for(ps[0]), y0s, t_span, ps, **options)
    y0s = np.broadcast_to(np.atleast_2d(np.asarray(y0s, dtype=float)),
                          (ps.shape[0], np.shape(np.atleast_2d(y0s))[1]))
    groups = {}
    for i, shape in enumerate(shapes):
        groups.setdefault(shape, []).append(i)
    parts = [(rows, solve_batch(kernel_for(ps[rows[0]]), y0s[rows], t_span, ps[rows],
                                **options)) for rows in groups.values()]
    order = np.argsort(np.concatenate([rows for rows, _ in parts]))
    first = parts[0][1]
    statuses = sum((r.statuses for _, r in parts), ())
    return replace(first, y=np.concatenate([r.y for _, r in parts])[order],
                   y_final=np.concatenate([r.y_final for _, r in parts])[order],
                   statuses=tuple(statuses[i] for i in order),
                   nfev=np.concatenate([r.nfev for _, r in parts])[order])
