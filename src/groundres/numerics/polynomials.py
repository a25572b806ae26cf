"""Vectorised polynomial kernel of the limit-cycle enumeration (private).

Everything here works on many rotor speeds at once: coefficient arrays have
shape (N, m), increasing powers, one row per speed. With ``s = i a`` and
``b = a^2`` a real polynomial ``r(s)`` splits as ``r(i a) = E(b) + i a O(b)``
with ``E_j = (-1)^j r_{2j}`` and ``O_j = (-1)^j r_{2j+1}``. For
``Delta = R0 + c R1`` (:func:`groundres.model.multiblade.affine_characteristic`),

    h(b) = Im[R0(i a) conj(R1(i a))] / a = O0 E1 - E0 O1          (degree 5 in b)
    c(b) = -Re[R0 / R1](i a) = -(E0 E1 + b O0 O1) / (E1^2 + b O1^2)

so the admissible frequencies are ``a = sqrt(b)`` for the positive real roots
b of a quintic whose leading coefficient is ``1 - epsilon`` at every speed.
(The degree-10 polynomial of :func:`groundres.nonlinear.polynomial.frequency_polynomial` is the
same polynomial in a: only even powers occur because ``R0``, ``R1`` are real.)
"""

from __future__ import annotations

import numpy as np

__all__ = ["affine_rows", "even_odd", "frequency_rows", "damping_rows", "polyval_rows",
           "positive_roots", "deflate_pair",
           "hurwitz_quartic", "max_real_root"]

#: Pairs of roots closer than this (relative) are re-examined as a possible fold.
FOLD_TOL = 1e-5


def _conv(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.zeros((a.shape[0], a.shape[1] + b.shape[1] - 1), dtype=np.result_type(a, b))
    for j in range(b.shape[1]):
        out[:, j:j + a.shape[1]] += a * b[:, j:j + 1]
    return out


def affine_rows(model, omegas: np.ndarray):
    """``R0`` (N, 7) and ``R1`` (N, 6) of Eqs. (22), (23), (27) at each speed.

    Same construction as :func:`groundres.model.multiblade.affine_characteristic`:
    ``R0 = (s^2 + 1) Q - eps s^4 D``, ``R1 = s Q``, ``Q = D^2 + G^2``,
    ``D = s^2 + 2 nb s + ws2``, ``G = 2 w (s + nb)``.
    """
    w = np.asarray(omegas, dtype=float)
    n = w.size
    ws2 = model.omega_s2(w)
    d = np.stack([ws2, np.full(n, 2 * model.nb), np.ones(n)], axis=1)
    g = np.stack([2 * w * model.nb, 2 * w], axis=1)
    q = _conv(d, d)
    q[:, :3] += _conv(g, g)
    r0 = _conv(q, np.tile([1.0, 0.0, 1.0], (n, 1)))
    r0[:, 4:] -= model.epsilon * d
    r1 = np.zeros((n, 6))
    r1[:, 1:] = q
    return r0, r1


def even_odd(r: np.ndarray):
    """``E(b)``, ``O(b)`` with ``r(i a) = E(a^2) + i a O(a^2)``."""
    e = r[:, 0::2].copy()
    o = r[:, 1::2].copy()
    e[:, 1::2] *= -1.0
    o[:, 1::2] *= -1.0
    return e, o


def _sub(a, b):
    m = max(a.shape[1], b.shape[1])
    out = np.zeros((a.shape[0], m))
    out[:, :a.shape[1]] += a
    out[:, :b.shape[1]] -= b
    return out


def frequency_rows(r0: np.ndarray, r1: np.ndarray) -> np.ndarray:
    """Coefficients (N, 6) of ``h(b)`` in increasing powers of ``b = a^2``."""
    e0, o0 = even_odd(r0)
    e1, o1 = even_odd(r1)
    return _sub(_conv(o0, e1), _conv(e0, o1))


def polyval_rows(coef: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Horner: ``sum_k coef[i, k] x[i]^k`` for each row i (x may be complex)."""
    out = np.zeros_like(x, dtype=np.result_type(coef, x))
    for k in range(coef.shape[1] - 1, -1, -1):
        out = out * x + coef[:, k]
    return out


def damping_rows(r0, r1, b):
    """``c(b) = -Re[R0/R1](i sqrt(b))`` (nan where ``R1(i a) = 0``)."""
    e0, o0 = even_odd(r0)
    e1, o1 = even_odd(r1)
    ve0, vo0, ve1, vo1 = (polyval_rows(p, b) for p in (e0, o0, e1, o1))
    den = ve1 * ve1 + b * vo1 * vo1
    with np.errstate(divide="ignore", invalid="ignore"):
        c = -(ve0 * ve1 + b * vo0 * vo1) / den
    return np.where(den > 0, c, np.nan)


def _companion_roots(coef: np.ndarray) -> np.ndarray:
    """All roots (N, deg) of each row by LAPACK eigenvalues of the companion matrix."""
    n, m = coef.shape
    deg = m - 1
    comp = np.zeros((n, deg, deg))
    comp[:, 1:, :-1] = np.eye(deg - 1)
    comp[:, :, -1] = -coef[:, :-1] / coef[:, -1:]
    return np.linalg.eigvals(comp)


def positive_roots(h: np.ndarray):
    """Every positive real root of each row of ``h``, polished to machine precision.

    Returns
    -------
    rows, b : ndarray
        Row index and root, one entry per root, sorted by (row, b).

    Notes
    -----
    Near a double root (a fold of the limit-cycle curve) eigenvalues are only
    accurate to ~sqrt(machine eps), so two close real roots may come out as a
    complex pair or vice versa. Every pair closer than ``FOLD_TOL`` is decided
    by the local quadratic model at the nearby critical point ``h'(bm) = 0``:
    real roots iff ``h(bm) h''(bm) <= 0``; they are ``bm +- sqrt(-2h/h'')``.
    """
    roots = _companion_roots(h)
    scale = np.abs(roots) + 1e-300
    near_real = np.abs(roots.imag) <= FOLD_TOL * scale
    rows, cols = np.nonzero(near_real & (roots.real > 0))
    b = roots.real[rows, cols]
    order = np.lexsort((b, rows))
    rows, b = rows[order], b[order]
    rows, b, lo, hi = _resolve_folds(h, rows, b)
    b = _polish(h, rows, b, lo, hi)
    keep = b > 0
    return rows[keep], b[keep]


def _derivs(h, rows, x):
    c = h[rows]
    k = np.arange(c.shape[1])
    d1 = c[:, 1:] * k[1:]
    d2 = d1[:, 1:] * k[1:-1]
    return polyval_rows(c, x), polyval_rows(d1, x), polyval_rows(d2, x)


def _resolve_folds(h, rows, b):
    """Replace each close pair by the pair the quadratic model says (or none)."""
    lo = np.full(b.shape, -np.inf)
    hi = np.full(b.shape, np.inf)
    close = np.nonzero((rows[1:] == rows[:-1])
                       & (np.abs(b[1:] - b[:-1]) <= FOLD_TOL * np.abs(b[1:])))[0]
    if close.size == 0:
        return rows, b, lo, hi
    drop = np.zeros(b.shape, dtype=bool)
    for i in close:
        if drop[i]:
            continue
        bm = 0.5 * (b[i] + b[i + 1])
        r = rows[i:i + 1]
        for _ in range(8):                       # Newton on h' for the critical point
            _, d1, d2 = _derivs(h, r, np.array([bm]))
            bm = bm - d1[0] / d2[0] if d2[0] != 0 else bm
        f, _, d2 = _derivs(h, r, np.array([bm]))
        disc = -2.0 * f[0] / d2[0] if d2[0] != 0 else -1.0
        if disc < 0:
            drop[i] = drop[i + 1] = True
            continue
        half = np.sqrt(disc)
        b[i], b[i + 1] = bm - half, bm + half
        hi[i], lo[i + 1] = bm, bm
    keep = ~drop
    return rows[keep], b[keep], lo[keep], hi[keep]


def _polish(h, rows, b, lo, hi, iterations: int = 2):
    """Newton on h; a step is kept only if it is a small correction inside (lo, hi).

    Eigenvalues of simple roots are already within a few ulps times the
    condition number, so two steps reach machine precision; the guard keeps
    each root of a close pair on its side of the critical point ``bm``.
    """
    if b.size == 0:
        return b
    c = h[rows]
    d1 = c[:, 1:] * np.arange(1, c.shape[1])
    for _ in range(iterations):
        f = polyval_rows(c, b)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = f / polyval_rows(d1, b)
        trial = b - step
        ok = (np.abs(step) <= 1e-6 * np.abs(b)) & (trial > lo) & (trial < hi)
        b = np.where(ok, trial, b)
    return b


def hurwitz_quartic(q: np.ndarray) -> np.ndarray:
    """True where every root of the quartic row (increasing powers) has Re < 0.

    Routh-Hurwitz (Lienard-Chipart) conditions for ``s^4 + a3 s^3 + a2 s^2 + a1 s + a0``.
    """
    a0, a1, a2, a3 = (q[:, k] / q[:, 4] for k in range(4))
    return ((a0 > 0) & (a1 > 0) & (a3 > 0) & (a3 * a2 - a1 > 0)
            & (a3 * a2 * a1 - a1 * a1 - a3 * a3 * a0 > 0))


def max_real_root(q: np.ndarray) -> np.ndarray:
    """Largest real part of the roots of each row (companion eigenvalues)."""
    if q.shape[0] == 0:
        return np.empty(0)
    return _companion_roots(q).real.max(axis=1)


def deflate_pair(delta: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Quotient (K, m-2) of each row of ``delta`` (increasing powers) by ``s^2 + b``."""
    desc = delta[:, ::-1]
    n, m = desc.shape
    q = np.zeros((n, m - 2))
    for k in range(m - 2):
        q[:, k] = desc[:, k] - (b * q[:, k - 2] if k >= 2 else 0.0)
    return q[:, ::-1]
