"""Stability of harmonic-balance solutions: the monodromy of the variational equations or
Hill's method (periodic) and the normal behaviour of the invariant curve of the
stroboscopic map (quasi-periodic).

Both work on the linearisation of Eq. (1) of :mod:`groundres.numerics.harmonic_balance`
about the solution, ``sum_j Q_j(theta) du^(j) = 0`` with ``Q_j = P_j + df/du^(j)``
(:func:`linearisation`).

**Periodic** (d = 1, Hill's method; Lazarus & Thomas, C. R. Mecanique 338, 2010;
Peletan et al., Nonlinear Dyn. 71, 2013): with ``du = e^{lambda t} sum_k v_k e^{i k w t}``,
``|k| <= H``, the projected linearisation is the polynomial eigenproblem
``sum_j G[Q_j] (lambda + D)^j v = 0`` (``G[Q]_{kl} = Q^_{k-l}``, ``D = diag(i k w)``). Each
Floquet exponent appears once per harmonic shift ``lambda + i m w``; the truncation adds
spurious ones. The exponents kept are the J n (state dimension) whose eigenvectors are the
most central (energy centroid over k nearest 0: Lazarus & Thomas's symmetry criterion),
whose multipliers ``mu = exp(lambda T)`` are then those of the monodromy (the test: shooting).
For an autonomous orbit the trivial one (eigenvector along ``u'``) is set apart.

**Quasi-periodic** (d = 2, one free angle theta_f, one forcing angle theta_s of period
``T_s = 2 pi / w_s``): the torus meets ``theta_s = 0`` in an invariant curve of the
stroboscopic map, rotated by ``rho = w_f T_s`` each period. With ``Phi(theta)`` the
fundamental matrix over one period of the variational equations started at phase theta on
the curve, the normal behaviour is the generalised eigenproblem
``Phi(theta) v(theta) = mu v(theta + rho)`` (Jorba, Nonlinearity 14, 2001, Sec. 2-3): for a
reducible curve the eigenvalues lie on circles ``|mu| = const`` (``mu e^{-i m rho}``, one per
harmonic of v); the radii are the multipliers (Lyapunov exponents ``log|mu| / T_s``). ``Phi`` is
integrated at K phases by the classical Runge-Kutta method (vectorised over the phases),
``v`` truncated to ``|k| <= H``; the most central eigenvectors are kept as above and the
trivial one (along the curve's tangent, ``|mu| = 1``) set apart.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from math import comb

import numpy as np

from ..errors import ModelError
from ..status import Outcome, Status
from .fourier import TorusBasis, fast_length, grid_interpolate
from .linear_steps import STAGE_NODES, fundamental, step_matrices

__all__ = ["linearisation", "Multipliers", "hill_multipliers", "monodromy_multipliers",
           "torus_multipliers"]


def linearisation(solution, theta) -> list:
    """``Q_j`` at the angles ``theta`` (P, d): a list of J + 1 arrays (P, n, n)."""
    sys_ = solution.system
    b = sys_.basis
    th = np.atleast_2d(np.asarray(theta, dtype=float))
    n = sys_.n_signals
    out = []
    # the coefficients vary along the coupled angles only: interpolated once per distinct
    # value of those (a monodromy's phases share their times)
    coupled = list(sys_.coupled_angles())
    if len(coupled) == 1:           # one angle: a 1-D unique (the rows' one is 20x dearer)
        at, where = np.unique(th[:, coupled[0]], return_inverse=True)
        at = at[:, None]
    else:
        at, where = np.unique(th[:, coupled], axis=0, return_inverse=True)
    # and along the coupled angles only: the grid's slice at 0 of every other angle
    cut = tuple(slice(None) if j in coupled else 0 for j in range(b.dimension))
    for p in sys_.linear_at(solution.parameter):
        if p.ndim == 2:
            out.append(np.broadcast_to(p, (th.shape[0], n, n)).copy())
        else:
            vals = grid_interpolate(np.moveaxis(p[cut], (-2, -1), (0, 1)), at)  # (n, n, U)
            out.append(np.moveaxis(vals, -1, 0)[where.ravel()])
    if sys_.nonlinear is not None and sys_.nonlinear_signals:
        kept = list(sys_.nonlinear_signals)
        x = solution.coefficients[kept]
        u = b.evaluate(x, th).T
        v = b.evaluate(b.differentiate(x, solution.frequencies), th).T
        _, fu, fv = sys_.nonlinear(u, v)
        ix = np.ix_(range(th.shape[0]), kept, kept)
        for j, deriv in ((0, fu), (1, fv)):
            if deriv is not None:
                out[j][ix] += deriv
    return out


@dataclass(frozen=True)
class Multipliers(Outcome):
    """Floquet (periodic) or normal (quasi-periodic) multipliers of a solution.

    Attributes
    ----------
    multipliers : ndarray of complex
        The non-trivial multipliers, by decreasing modulus (over the period ``period``).
    trivial : complex
        The phase multiplier set apart (ideally 1; nan without a free angle).
    period : float
        The time the multipliers are over: the orbit's period, or ``T_s``.
    exponents : ndarray
        ``log|mu| / period`` of ``multipliers`` (1/time): Re of the Floquet exponents, or
        the Lyapunov exponents of the torus.
    max_modulus : float
    stable : bool
        Every non-trivial ``|mu| < 1 + margin`` (the caller's margin: a multiplier within
        the numerical error of the unit circle, a marginal one, counts as stable).
    spectrum : ndarray of complex
        Every eigenvalue of the truncated problem (diagnostics).
    status : Status
        ``SUCCESS``, or ``FAILED`` when the eigenproblem was not finite.
    """

    multipliers: np.ndarray
    trivial: complex
    period: float
    exponents: np.ndarray
    max_modulus: float
    stable: bool
    spectrum: np.ndarray = field(repr=False)
    status: Status = Status.SUCCESS


def _centroids(vecs, n_blocks, harmonics):
    """Energy centroid over the harmonics of each eigenvector (columns of ``vecs``)."""
    w = np.abs(vecs.reshape(n_blocks, harmonics.size, -1)) ** 2
    w = w.sum(axis=0)
    return (harmonics[:, None] * w).sum(axis=0) / np.maximum(w.sum(axis=0), 1e-300)


def _select(vals, vecs, n_blocks, harmonics, count, tangent):
    """The ``count`` most central eigenpairs, and the index among them of the trivial one
    (largest alignment with the shifts of ``tangent``; None without)."""
    cent = np.abs(_centroids(vecs, n_blocks, harmonics))
    order = np.argsort(cent, kind="stable")[:count]
    trivial = None
    if tangent is not None:
        kk = harmonics.size
        t = tangent.reshape(n_blocks, kk)
        v = vecs[:, order].reshape(n_blocks, kk, -1)
        shifted = np.zeros((2 * kk - 1, n_blocks, kk), dtype=t.dtype)
        for s in range(-kk + 1, kk):                # the tangent shifted by s harmonics
            shifted[s + kk - 1, :, max(s, 0):kk + min(s, 0)] = t[:, max(-s, 0):kk - max(s, 0)]
        num = np.abs(np.einsum("sbk,bkj->sj", shifted.conj(), v))
        den = np.linalg.norm(shifted.reshape(2 * kk - 1, -1), axis=1)[:, None] * \
            np.linalg.norm(v.reshape(-1, order.size), axis=0)[None, :]
        best = np.max(num / np.maximum(den, 1e-300), axis=0)
        trivial = int(np.argmax(best))
    return order, trivial


def _result(mu, trivial, period, spectrum, margin):
    others = mu if trivial is None else np.delete(mu, trivial)
    others = others[np.argsort(-np.abs(others), kind="stable")]
    top = float(np.max(np.abs(others), initial=0.0))
    finite = bool(np.all(np.isfinite(mu)))
    with np.errstate(divide="ignore"):
        expo = np.log(np.abs(others)) / period
    return Multipliers(multipliers=others, trivial=complex(mu[trivial]) if trivial is not None
                       else complex(np.nan), period=float(period), exponents=expo,
                       max_modulus=top, stable=bool(finite and top < 1.0 + margin),
                       spectrum=spectrum, status=Status.SUCCESS if finite else Status.FAILED)


def hill_multipliers(solution, *, n_harmonics: int | None = None,
                     margin: float = 1e-6) -> Multipliers:
    """Floquet multipliers of a periodic harmonic-balance solution by Hill's method.

    ``n_harmonics`` H of the perturbation (default: the basis' highest harmonic); every
    harmonic ``|k| <= H`` (even ones too: the perturbation need not share the orbit's
    symmetry). Module docstring; the eigenproblem is solved in the real basis
    ``(1, cos k w t, sin k w t)``, which spans the same space as ``e^{i k w t}``.
    """
    b = solution.basis
    if b.dimension != 1:
        raise ModelError(f"hill_multipliers needs a periodic solution (d = 1), got d = "
                         f"{b.dimension}: use torus_multipliers")
    h = int(n_harmonics or np.max(b.harmonics))
    w = float(solution.frequencies[0])
    hb = TorusBasis.periodic(h, grid=fast_length(4 * h + 4))
    q = np.array(linearisation(solution, hb.angles()[0][:, None]))          # (J+1, N, n, n)
    order = q.shape[0] - 1
    ks = np.arange(-h, h + 1)
    du = None
    if solution.free:
        du = _complex_harmonics(hb, b.transfer(b.differentiate(solution.coefficients, [w]),
                                               hb)[:, :, None], None, True, h)[..., 0]
    period = 2.0 * np.pi / w
    mus, spectrum, trivial = [], [], None
    for part in _components(q):          # signals the linearisation does not couple
        sub = q[:, :, part][:, :, :, part]
        n = part.size
        tangent = None if du is None or not np.any(du[part]) else du[part].ravel()
        if tangent is None and np.all(sub == sub[:, :1]):
            # constant along the orbit and not moved by it (a linear block the orbit leaves
            # at rest, e.g. the collective and differential lag of a gear-damper whirl):
            # its multipliers are exp(lambda T) of the roots of sum_j lambda^j Q_j, which
            # Hill's problem holds once per harmonic shift
            vals = _polyeig(list(sub[:, 0]))[0]
            mus.append(np.exp(vals * period))
            spectrum.append(mus[-1])
            continue
        vals, vecs = _hill_eigen(hb, sub, w, h)
        order_, triv = _select(vals, vecs, n, ks, order * n, tangent)
        mu = np.exp(vals[order_] * period)
        if triv is not None and trivial is None:
            trivial = sum(m.size for m in mus) + triv
        mus.append(mu)
        spectrum.append(np.exp(vals * period))
    return _result(np.concatenate(mus), trivial, period, np.concatenate(spectrum), margin)


def monodromy_multipliers(solution, *, n_steps: int | None = None,
                          margin: float = 1e-6) -> Multipliers:
    """Floquet multipliers of a periodic harmonic-balance solution: the eigenvalues of the
    monodromy matrix of its variational equations ``sum_j Q_j(w t) du^(j) = 0`` over one
    period, by fixed eighth-order Runge-Kutta steps (:mod:`groundres.numerics.linear_steps`).

    The same multipliers as Hill's method (:func:`hill_multipliers`) without its truncation
    of the perturbation and its selection of the central eigenvalues: hammond1974_hydraulic
    at 260 rpm, shooting's largest 0.828603, this one's 0.828625, Hill's (H = 7) 0.828307.
    The trivial multiplier (of a free frequency) is the one whose eigenvector lies nearest
    the orbit's tangent ``(u', u'', ..)`` at t = 0.

    ``n_steps``: steps per period (default: 48, or more where ``h |lambda| <= 0.3`` needs
    them for the largest eigenvalue of the first-order matrix at 8 points of the orbit; a
    stiff orbit needing more than 4096 is answered by :func:`hill_multipliers`).
    """
    b = solution.basis
    if b.dimension != 1:
        raise ModelError(f"monodromy_multipliers needs a periodic solution (d = 1), got d = "
                         f"{b.dimension}: use torus_multipliers")
    w = float(solution.frequencies[0])
    period = 2.0 * np.pi / w
    steps = int(n_steps or _FIRST_STEPS)
    while True:
        h = period / steps
        t = (np.arange(steps)[:, None] + STAGE_NODES[None, :]) * h
        rows = _rows(solution, (w * t).ravel())
        if n_steps:
            break
        probe = _first_order(rows[::max(1, rows.shape[0] // 8)])
        finite = bool(np.all(np.isfinite(probe)))
        need = int(np.ceil(period * float(np.max(np.abs(np.linalg.eigvals(probe)))) / 0.3)) \
            if finite else steps
        if need <= steps:
            break
        if need > _MAX_STEPS:      # a stiff orbit: Hill's eigenproblem has no step size
            return hill_multipliers(solution, n_harmonics=min(int(np.max(b.harmonics)), 7),
                                    margin=margin)
        steps = need
    phi = fundamental(step_matrices(rows.reshape(steps, STAGE_NODES.size, *rows.shape[1:]),
                                    h))
    if not np.all(np.isfinite(phi)):
        mu = np.full(phi.shape[0], np.nan, dtype=complex)
        return _result(mu, None, period, mu, margin)
    mu, vecs = np.linalg.eig(phi)
    trivial = None
    if solution.free:
        x = solution.coefficients
        order = phi.shape[0] // x.shape[0]
        rates = [b.differentiate(x, [w])]
        for _ in range(order - 1):
            rates.append(b.differentiate(rates[-1], [w]))
        tangent = np.concatenate([b.evaluate(r, np.zeros((1, 1)))[:, 0] for r in rates])
        align = np.abs(vecs.conj().T @ tangent) / np.maximum(
            np.linalg.norm(vecs, axis=0) * np.linalg.norm(tangent), 1e-300)
        trivial = int(np.argmax(align))
    return _result(mu, trivial, period, mu.copy(), margin)


#: the steps a period the monodromy starts with (more where the orbit's rates need them)
_FIRST_STEPS = 48
#: the most steps a period the monodromy takes (its stage matrices: 12 stages of (J n)^2 a
#: step, 56 MB at 4096 steps of 12 states); beyond, Hill's method answers
_MAX_STEPS = 4096


def _rows(solution, theta):
    """The lower rows ``-Q_J^-1 [Q_0 .. Q_{J-1}]`` (P, n, J n) at the angles ``theta``
    (one inverse where ``Q_J`` is constant along the orbit)."""
    q = linearisation(solution, np.asarray(theta, dtype=float)[:, None])
    top = q[-1]
    inverse = np.linalg.inv(top[0])[None] if np.all(top == top[:1]) else None
    return _lower_rows(q, inverse)


def _first_order(rows):
    """The first-order matrices (P, J n, J n) of lower rows ``rows`` (P, n, J n)."""
    p, n, size = rows.shape
    a = np.zeros((p, size, size))
    a[:, :size - n, n:] = np.eye(size - n)
    a[:, size - n:] = rows
    return a


def _components(q):
    """Groups of signals coupled by some ``Q_j`` (connected components of the pattern)."""
    n = q.shape[-1]
    link = np.any(q != 0.0, axis=(0, 1)) | np.eye(n, dtype=bool)
    link = link | link.T
    seen, out = set(), []
    for start in range(n):
        if start in seen:
            continue
        stack, comp = [start], set()
        while stack:
            i = stack.pop()
            if i in comp:
                continue
            comp.add(i)
            stack += [int(j) for j in np.flatnonzero(link[i]) if j not in comp]
        seen |= comp
        out.append(np.array(sorted(comp), dtype=int))
    return out


def _hill_eigen(hb, q, w, h):
    """Eigenpairs of the Hill problem of ``Q_j`` (J+1, N, n, n) in the real basis ``hb``,
    each parity class apart (:func:`_classes`); eigenvectors as complex amplitudes over
    k = -h..h, signal-major (n (2h + 1), m)."""
    n, order = q.shape[2], q.shape[0] - 1
    vals, vecs = [], []
    for sub, mean in _classes(hb, q, axis=1):
        pos = hb.positions(sub, mean=mean)
        gal = hb.galerkin(np.moveaxis(q, 1, -1), sub, sub, mean=mean)      # (J+1,n,n,c,c)
        size = n * pos.size
        gal = gal.transpose(0, 1, 3, 2, 4).reshape(order + 1, size, size)
        dk = np.kron(np.eye(n), hb.derivative([w])[np.ix_(pos, pos)])
        powers = [np.eye(size)]
        for _ in range(order):
            powers.append(powers[-1] @ dk)
        coef = [sum(comb(i, j) * gal[i] @ powers[i - j] for i in range(j, order + 1))
                for j in range(order + 1)]                                  # sum_j lambda^j A_j
        lam, vec = _polyeig(coef)
        vals.append(lam)
        vecs.append(_complex_harmonics(hb, vec[:size].reshape(n, pos.size, -1), sub, mean, h))
    return np.concatenate(vals), np.concatenate(vecs, axis=-1).reshape(n * (2 * h + 1), -1)


def _classes(hb, values, axis):
    """``(harmonic subset, mean)`` classes of a 1-D real basis that the grid functions
    ``values`` (grid along ``axis``) do not couple: even and odd harmonics apart when the
    functions have only even harmonics (they repeat every half-turn: the linearisation of
    an odd solution of odd laws), else one class."""
    spec = np.fft.fft(values, axis=axis, norm="forward")
    n = values.shape[axis]
    odd = float(np.max(np.abs(np.take(spec, np.arange(1, n, 2), axis=axis)))) \
        if n % 2 == 0 else np.inf
    k = hb.harmonics[:, 0]
    if odd <= 1e-9 * float(np.max(np.abs(spec))):
        return [(np.flatnonzero(k % 2 == 0), True), (np.flatnonzero(k % 2 == 1), False)]
    return [(np.arange(k.size), True)]


def _complex_harmonics(hb, vec, sub, mean, h):
    """Complex amplitudes ``Z_k``, k = -h..h, of real-basis vectors ``vec`` (blocks, c, m)
    laid out as ``hb.positions(sub, mean)``: (blocks, 2h + 1, m)."""
    blocks, _, m = vec.shape
    sub = np.arange(hb.n_harmonics) if sub is None else np.asarray(sub, dtype=int)
    z = np.zeros((blocks, 2 * h + 1, m), dtype=complex)
    j0 = int(bool(mean and hb.mean))
    if j0:
        z[:, h] = vec[:, 0]
    ks = hb.harmonics[sub, 0]
    a, bb = vec[:, j0:j0 + ks.size], vec[:, j0 + ks.size:]
    z[:, h + ks] = 0.5 * (a - 1j * bb)
    z[:, h - ks] = 0.5 * (a + 1j * bb)
    return z


def _polyeig(coef):
    """Eigenpairs of ``sum_j lambda^j A_j v = 0`` by the companion form (A_J invertible)."""
    order = len(coef) - 1
    size = coef[0].shape[0]
    top = np.linalg.solve(coef[-1], np.hstack(coef[:-1]))
    comp = np.zeros((order * size, order * size), dtype=top.dtype)
    comp[:-size, size:] = np.eye((order - 1) * size)
    comp[-size:, :] = -top
    return np.linalg.eig(comp)


def _lower_rows(q, inverse=None):
    """The last block row ``-Q_J^-1 [Q_0 .. Q_{J-1}]`` (P, n, J n) of the first-order form
    of ``sum_j Q_j u^(j) = 0``, ``y = (u, .., u^(J-1))`` (the rows above it shift ``y``);
    ``inverse``: ``Q_J^-1`` when known (broadcast against the points)."""
    lower = np.concatenate(q[:-1], axis=2)
    return -(inverse @ lower if inverse is not None else np.linalg.solve(q[-1], lower))


def _monodromies(solution, free, strobe, phases, steps):
    """``Phi(theta_j)`` (K, Jn, Jn) over one period of the strobe angle (RK4)."""
    w = solution.frequencies
    period = 2.0 * np.pi / w[strobe]
    h = period / steps
    t = np.arange(2 * steps + 1) * (0.5 * h)                              # half steps
    th = np.zeros((phases.size, t.size, w.size))
    th[..., free] = phases[:, None] + w[free] * t[None, :]
    th[..., strobe] = w[strobe] * t[None, :]
    q = linearisation(solution, th.reshape(-1, w.size))
    inverse = None
    if free not in solution.system.coupled_angles():
        # Q_J is linear (the law takes no acceleration) and constant along the curve's
        # angle: one inverse per time, shared by every phase
        top = q[-1].reshape(phases.size, t.size, *q[-1].shape[1:])[0]
        inverse = np.tile(np.linalg.inv(top), (phases.size, 1, 1))
    rows = _lower_rows(q, inverse)
    rows = rows.reshape(phases.size, t.size, *rows.shape[1:])              # (K, T, n, J n)
    n, size = rows.shape[2], rows.shape[3]

    def rate(r, y):
        """``A y`` of the first-order form: the shifted rows, then ``r y`` (half the
        products of the full (J n)^2 matrix, which is mostly zeros and an identity)."""
        return np.concatenate([y[:, n:], r @ y], axis=1)

    phi = np.broadcast_to(np.eye(size), (phases.size, size, size)).copy()
    for s in range(steps):
        r0, r1, r2 = rows[:, 2 * s], rows[:, 2 * s + 1], rows[:, 2 * s + 2]
        k1 = rate(r0, phi)
        k2 = rate(r1, phi + 0.5 * h * k1)
        k3 = rate(r1, phi + 0.5 * h * k2)
        k4 = rate(r2, phi + h * k3)
        phi = phi + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return phi, period


def torus_multipliers(solution, *, n_harmonics: int | None = None, n_phases: int | None = None,
                      n_steps: int = 48, margin: float = 1e-4) -> Multipliers:
    """Normal multipliers of a quasi-periodic solution on a 2-torus (module docstring).

    Parameters
    ----------
    solution : HarmonicSolution
        d = 2 with exactly one free angle; the other is the stroboscopic one.
    n_harmonics : int, optional
        H of the invariant-curve eigenfunctions (default: the basis' highest harmonic along
        the free angle).
    n_phases : int, optional
        Phases K of the curve at which ``Phi`` is integrated (default ``4 H + 4``).
    n_steps : int
        Runge-Kutta steps per period ``T_s``.
    margin : float
        Tolerance of the verdict on ``|mu| < 1`` (the integration's error).
    """
    b = solution.basis
    if b.dimension != 2 or len(solution.free) != 1:
        raise ModelError("torus_multipliers needs a solution on a 2-torus with one free angle")
    free = solution.free[0]
    strobe = 1 - free
    h = int(n_harmonics or np.max(np.abs(b.harmonics[:, free])))
    k_ph = 2 * ((int(n_phases or fast_length(4 * h + 4)) + 1) // 2)
    phases = 2.0 * np.pi * np.arange(k_ph) / k_ph
    if not b.mean and np.all(b.harmonics[:, free] % 2 == 1):
        # an odd solution (odd laws): its linearisation repeats every half-turn of the
        # curve's angle, Phi(theta + pi) = Phi(theta); half the phases are integrated
        half, period = _monodromies(solution, free, strobe, phases[:k_ph // 2], int(n_steps))
        phi = np.concatenate([half, half])
    else:
        phi, period = _monodromies(solution, free, strobe, phases, int(n_steps))
    size = phi.shape[1]
    ks = np.arange(-h, h + 1)
    rho = solution.frequencies[free] * period
    vals, vecs = _curve_eigen(phi, h, rho)
    tangent = _curve_tangent(solution, free, strobe, h, size)
    order, trivial = _select(vals, vecs, size, ks, size, tangent)
    return _result(vals[order], trivial, period, vals, margin)


def _curve_eigen(phi, h, rho):
    """Eigenpairs of ``G[Phi] v = mu S(rho) v`` in the real basis of the curve's angle
    (``S(rho)`` the shift ``v(theta) -> v(theta + rho)``, a rotation of each harmonic's
    (cos, sin) pair), even and odd harmonics apart when ``Phi`` repeats every half-turn;
    eigenvectors as complex amplitudes over k = -h..h, state-major."""
    k_ph, size = phi.shape[0], phi.shape[1]
    hb = TorusBasis.periodic(h, grid=k_ph)
    vals, vecs = [], []
    for sub, mean in _classes(hb, phi, axis=0):
        pos = hb.positions(sub, mean=mean)
        gal = hb.galerkin(np.moveaxis(phi, 0, -1), sub, sub, mean=mean)       # (s, s, c, c)
        c = pos.size
        mat = gal.transpose(0, 2, 1, 3).reshape(size * c, size * c)
        ks = hb.harmonics[sub, 0]
        cs, sn = np.cos(ks * rho), np.sin(ks * rho)
        j0 = int(bool(mean))
        back = np.eye(c)                                                      # S(rho)^-1
        i, j = j0 + np.arange(ks.size), j0 + ks.size + np.arange(ks.size)
        back[i, i], back[i, j], back[j, i], back[j, j] = cs, -sn, sn, cs
        lam, vec = np.linalg.eig(np.kron(np.eye(size), back) @ mat)
        vals.append(lam)
        vecs.append(_complex_harmonics(hb, vec.reshape(size, c, -1), sub, mean, h))
    return np.concatenate(vals), np.concatenate(vecs, axis=-1).reshape(size * (2 * h + 1), -1)


def _curve_tangent(solution, free, strobe, h, size):
    """Fourier coefficients in the free angle (|k| <= h) of ``d y / d theta_f`` on the curve
    ``theta_s = 0``, ``y = (u, u', ..)``: shape (size * (2h + 1),), state-major."""
    b = solution.basis
    k_ph = fast_length(4 * h + 4)
    th = np.zeros((k_ph, 2))
    th[:, free] = 2.0 * np.pi * np.arange(k_ph) / k_ph
    x = solution.coefficients
    order = size // x.shape[0]
    rows = [x]
    for _ in range(order - 1):
        rows.append(b.differentiate(rows[-1], solution.frequencies))
    unit = np.zeros(2)
    unit[free] = 1.0
    y = np.concatenate([b.evaluate(b.differentiate(r, unit), th) for r in rows])  # (size, K)
    z = np.fft.fft(y, axis=1, norm="forward")
    ks = np.arange(-h, h + 1)
    return z[:, ks % k_ph].ravel()
