"""Harmonic balance on a d-torus: the equations, their exact condensation, Newton's method.

The system, for n real signals ``u(theta)`` on a d-torus with ``theta = omega t``
(d = 1: a periodic solution, d = 2: a quasi-periodic one), is

    r = sum_{j=0}^{J} P_j(theta; p) u^(j) + f(u_N, u_N') - g(theta; p) = 0          (1)

``u^(j)`` the j-th time derivative (``d/dt = sum_i omega_i d/dtheta_i``), ``P_j`` linear
coefficient matrices (constant, or sampled on the torus grid: periodic coefficients),
``f`` a pointwise nonlinear law acting on, and depending on, the few signals ``N`` only,
``g`` a forcing, all polynomial in a scalar parameter ``p`` (``P_j = sum_m p^m P_jm``); the
base frequencies of ``parameter_angles`` equal ``p`` (the rotor speed of a rotor
on a 2-torus), the ``free`` ones are unknown (self-excited: autonomous directions).

**Harmonic balance** (Krack & Gross, *Harmonic Balance for Nonlinear Vibration Problems*,
2019, Eqs. 2.25-2.28 and Sec. 2.4 for a torus): ``u`` is a truncated Fourier series
(:class:`~groundres.numerics.fourier.TorusBasis`) and (1) is projected on the same basis.
The linear part is exact in the frequency domain; ``f`` goes through the AFT and its
Jacobian through the Galerkin matrices of the pointwise derivatives ``df/du``, ``df/du'``
(Sec. 3.2.3): no finite difference of the residual.

**Exact condensation** onto the nonlinear signals (Krack & Gross Sec. 3.4.1): with
constant or periodic coefficients the linear operator ``L(omega, p)`` is block diagonal over
groups of harmonics (harmonics that agree along the angles the coefficients do not depend
on); in each block the linear signals are eliminated, ``S = L_NN - L_Nl L_ll^-1 L_lN``, so
Newton solves ``S X_N + F(X_N) - b = 0`` for the coefficients of ``N`` alone and the rest
follow by ``X_l = L_ll^-1 (b_l - L_lN X_N)``.

**Phase condition**: one per free angle i (the solution family is ``u(theta + c e_i)``):
the sine coefficient of one harmonic ``e_i`` of one nonlinear signal vanishes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import lu_factor, lu_solve

from ..errors import ModelError
from ..status import Outcome, Status
from .fourier import TorusBasis
from .newton import newton

__all__ = ["HarmonicSystem", "HarmonicEquations", "HarmonicSolution", "harmonic_balance",
           "align_phase"]


@dataclass(frozen=True, eq=False)
class HarmonicSystem:
    """Equation (1) of the module docstring.

    Parameters
    ----------
    basis : TorusBasis
    linear : tuple
        ``linear[j]`` is a tuple of the powers ``P_jm`` (m = 0, 1, ..), each an (n, n)
        constant matrix or its samples on the basis grid, shape ``(*grid, n, n)``; a bare
        array is ``P_j0`` alone; j = 0 .. J (J = 2 for a mechanical system).
    nonlinear : callable, optional
        ``nonlinear(u, v) -> (f, df_du, df_dv)`` for values ``u``, ``v = u'`` of the
        signals ``nonlinear_signals`` at P points, shape (P, len(N)); returns the force
        (P, len(N)) and its derivatives (P, len(N), len(N)) (None for zero).
    nonlinear_signals : tuple of int
    forcing : tuple
        ``g_m``: an (n,) constant vector or samples ``(*grid, n)``.
    parameter_angles : tuple of int
        Angles whose base frequency is the parameter ``p``.
    """

    basis: TorusBasis
    linear: tuple
    nonlinear: object = None
    nonlinear_signals: tuple = ()
    forcing: tuple = ()
    parameter_angles: tuple = ()

    def __post_init__(self):
        if not isinstance(self.basis, TorusBasis):
            raise ModelError(f"basis must be a TorusBasis, got {self.basis!r}")
        lin = tuple(tuple(np.asarray(p, dtype=float) for p in (
            row if isinstance(row, tuple) else (row,))) for row in self.linear)
        if len(lin) < 1:
            raise ModelError("linear must hold at least P_0")
        n = lin[0][0].shape[-1]
        grid = self.basis.grid
        for j, row in enumerate(lin):
            for m, p in enumerate(row):
                if p.shape not in ((n, n), grid + (n, n)):
                    raise ModelError(f"linear[{j}][{m}] must have shape ({n}, {n}) or "
                                     f"{grid + (n, n)}, got {p.shape}")
        object.__setattr__(self, "linear", lin)
        sig = tuple(sorted(int(s) for s in self.nonlinear_signals))
        if any(not 0 <= s < n for s in sig) or len(set(sig)) != len(sig):
            raise ModelError(f"nonlinear_signals must be distinct signals in 0..{n - 1}, "
                             f"got {self.nonlinear_signals!r}")
        object.__setattr__(self, "nonlinear_signals", sig)
        forcing = tuple(np.asarray(g, dtype=float) for g in self.forcing)
        for m, g in enumerate(forcing):
            if g.shape not in ((n,), grid + (n,)):
                raise ModelError(f"forcing[{m}] must have shape ({n},) or {grid + (n,)}, got "
                                 f"{g.shape}")
        object.__setattr__(self, "forcing", forcing)
        object.__setattr__(self, "parameter_angles", tuple(int(i) for i in
                                                           self.parameter_angles))

    @property
    def n_signals(self) -> int:
        return self.linear[0][0].shape[-1]

    @property
    def order(self) -> int:
        return len(self.linear) - 1

    @property
    def kept(self) -> tuple:
        """The signals Newton solves for (the nonlinear ones; all without a law)."""
        if self.nonlinear is None or not self.nonlinear_signals:
            return tuple(range(self.n_signals))
        return self.nonlinear_signals

    def coupled_angles(self, rtol: float = 1e-13) -> tuple:
        """Angles along which some ``P_jm`` varies (they couple harmonics)."""
        d = self.basis.dimension
        out = set()
        for row in self.linear:
            for p in row:
                if p.ndim == 2:
                    continue
                scale = max(float(np.max(np.abs(p))), 1e-300)
                out |= {j for j in range(d) if np.max(np.ptp(p, axis=j)) > rtol * scale}
        return tuple(sorted(out))

    def linear_at(self, p: float) -> tuple:
        """``P_j(p)`` (each (n, n) or on the grid)."""
        return tuple(sum(p ** m * a for m, a in enumerate(row)) for row in self.linear)


@dataclass(frozen=True)
class HarmonicSolution(Outcome):
    """A harmonic-balance solution of a :class:`HarmonicSystem`.

    Attributes
    ----------
    system : HarmonicSystem
    coefficients : ndarray, shape (n, n_coefficients)
        Every signal's Fourier coefficients (basis layout).
    frequencies : ndarray, shape (d,)
        The base frequencies (the free ones solved for).
    parameter : float
    free : tuple of int
        The angles whose frequency was unknown.
    status : Status
        Newton's outcome (``FAILED`` when it converged onto ``u = 0``).
    iterations : int
    residual : float
        ``max |R|`` over the projected equations, relative to the largest linear force.
    """

    system: HarmonicSystem = field(repr=False)
    coefficients: np.ndarray = field(repr=False)
    frequencies: np.ndarray
    parameter: float
    free: tuple
    status: Status
    iterations: int
    residual: float

    @property
    def basis(self) -> TorusBasis:
        return self.system.basis


class _Group:
    """One block of the linear operator (harmonics it couples) and its condensation."""

    def __init__(self, system, idx, mean):
        b, n = system.basis, system.n_signals
        self.harmonics = tuple(int(i) for i in idx)
        self.pos = b.positions(idx, mean=mean)
        c = self.pos.size
        kept = system.kept
        self.keep = np.concatenate([s * c + np.arange(c) for s in kept]).astype(int)
        self.elim = np.setdiff1d(np.arange(n * c), self.keep)
        self.target = np.concatenate([r * b.n_coefficients + self.pos
                                      for r in range(len(kept))]).astype(int)
        order = np.concatenate([self.keep, self.elim])
        # d/dt on a harmonic's (a, b) columns is (k . omega) R, R = [[0, 1], [-1, 0]]:
        # G D^j = (k . omega)^j G R^j, a column permutation and scaling (no matmul)
        m, kk = int(b.mean), b.n_harmonics
        local = self.pos - m
        is_a = (self.pos >= m) & (local < kk)
        harm = np.where(self.pos < m, 0, np.where(is_a, local, local - kk))
        kcol = np.where((self.pos < m)[:, None], 0, b.harmonics[harm])     # (c, d)
        self.kcol = np.tile(kcol.T, (1, n))                                 # (d, n c)
        where = {int(q): i for i, q in enumerate(self.pos)}
        partner = [where.get(int(q + kk) if a else int(q - kk), i) if q >= m else i
                   for i, (q, a) in enumerate(zip(self.pos, is_a))]
        swap = np.concatenate([s * c + np.array(partner, dtype=int) for s in range(n)])
        inverse = np.empty(n * c, dtype=int)
        inverse[order] = np.arange(n * c)
        self.swap = inverse[swap[order]]
        self.sign = np.tile(np.where(self.pos < m, 0.0, np.where(is_a, -1.0, 1.0)), n)[order]
        self.kcol = self.kcol[:, order]
        # the group's rows and columns ordered kept signals first: slices, not gathers
        self.n_keep, self.order = self.keep.size, order
        self.gal = [[self._galerkin(system, p, idx, mean)[np.ix_(order, order)] for p in row]
                    for row in system.linear]
        self.force = [np.concatenate([self._project(system, g)[s] for s in range(n)])[order]
                      for g in system.forcing]

    def _galerkin(self, system, p, idx, mean):
        c, n = self.pos.size, system.n_signals
        if p.ndim == 2:
            return np.kron(p, np.eye(c))
        g = system.basis.galerkin(np.moveaxis(p, (-2, -1), (0, 1)), idx, idx, mean=mean)
        return g.transpose(0, 2, 1, 3).reshape(n * c, n * c)

    def _project(self, system, g):
        b = system.basis
        if g.ndim == 1:
            x = np.zeros((g.size, b.n_coefficients))
            if b.mean:
                x[:, 0] = g
            return x[:, self.pos]
        return b.analysis(np.moveaxis(g, -1, 0))[:, self.pos]

    def _turn(self, g, j):
        """``G R^j`` (R^2 = -I on the harmonics; zero on the mean for j > 0)."""
        if j % 2:
            g = g[:, self.swap] * self.sign
        return -g if j % 4 in (2, 3) else g

    def _at_parameter(self, p):
        """``P_j(p) R^j`` and ``P_j'(p) R^j`` per j, ``b(p)``, ``b'(p)`` (kept for the last p:
        a solve at one speed changes only omega)."""
        if getattr(self, "_pcache", None) is not None and self._pcache[0] == p:
            return self._pcache[1]
        size = self.keep.size + self.elim.size
        turned, dturned = [], []
        for j, row in enumerate(self.gal):
            turned.append(self._turn(sum(p ** m * g for m, g in enumerate(row)), j))
            dturned.append(self._turn(sum(m * p ** (m - 1) * g for m, g in enumerate(row)
                                          if m), j) if len(row) > 1 else None)
        force, dforce = np.zeros(size), np.zeros(size)
        for m, g in enumerate(self.force):
            force += p ** m * g
            if m:
                dforce += m * p ** (m - 1) * g
        out = (turned, dturned, force, dforce)
        self._pcache = (p, out)
        return out

    def operator(self, omega, p, angles, parameter=True):
        """``L``, ``dL/d omega_i`` (i in ``angles``), ``dL/dp`` at fixed omega (None without
        ``parameter``), ``b``, ``db/dp``; the coefficients are polynomial in p."""
        kappa = np.asarray(omega, dtype=float) @ self.kcol                    # (size,)
        turned, dturned, force, dforce = self._at_parameter(p)
        lin = turned[0].copy()
        dlin = [np.zeros_like(lin) for _ in angles]
        dlin_p = (dturned[0].copy() if dturned[0] is not None else np.zeros_like(lin)) \
            if parameter else None
        for j in range(1, len(turned)):
            lin += turned[j] * kappa ** j
            for a, i in enumerate(angles):
                dlin[a] += turned[j] * (j * kappa ** (j - 1) * self.kcol[i])
            if parameter and dturned[j] is not None:
                dlin_p += dturned[j] * kappa ** j
        return lin, dlin, dlin_p, force, dforce

    def condense(self, lin, dlins, force, dforces):
        """Schur complement onto the kept signals with its derivatives (module docstring)."""
        k = self.n_keep
        if k == lin.shape[0]:
            return lin, list(dlins), force, list(dforces), None, None
        lnn, lnl, lln, lll = lin[:k, :k], lin[:k, k:], lin[k:, :k], lin[k:, k:]
        lu = lu_factor(lll, check_finite=False)
        sol = lu_solve(lu, np.column_stack([lln, force[k:]]), check_finite=False)
        y, z = sol[:, :-1], sol[:, -1]
        w = lu_solve(lu, lnl.T, trans=1, check_finite=False).T
        s = lnn - lnl @ y
        ds, db = [], []
        for dl, df in zip(dlins, dforces):
            dnn, dnl, dln, dll = dl[:k, :k], dl[:k, k:], dl[k:, :k], dl[k:, k:]
            wd = w @ dll
            ds.append(dnn - dnl @ y - w @ dln + wd @ y)
            db.append(df[:k] - dnl @ z + wd @ z - w @ df[k:])
        return s, ds, force[:k] - w @ force[k:], db, y, z


class HarmonicEquations:
    """The projected, condensed equations of a :class:`HarmonicSystem` and their Jacobians.

    Unknowns: the coefficients ``X_N`` of the kept signals (flattened, signal-major) and
    the free frequencies; :meth:`evaluate` returns the residual and its derivatives in
    ``X_N``, in every base frequency and in ``p``.
    """

    def __init__(self, system: HarmonicSystem, only=None):
        """``only``: build the blocks holding these harmonics (indices) alone, for
        :meth:`linear_null_vector` (the residual then needs every block)."""
        self.system = system
        b = system.basis
        coupled = system.coupled_angles()
        free_axes = [j for j in range(b.dimension) if j not in coupled]
        keys = {}
        for i, k in enumerate(b.harmonics):
            u = k[free_axes]
            nz = np.flatnonzero(u)
            keys.setdefault(tuple(-u if nz.size and u[nz[0]] < 0 else u), []).append(i)
        zero = (0,) * len(free_axes)
        items = [(np.array(v, dtype=int), key == zero) for key, v in keys.items()]
        if b.mean and zero not in keys:
            items.append((np.zeros(0, dtype=int), True))
        if only is not None:
            want = {int(i) for i in np.atleast_1d(only)}
            items = [(idx, mean) for idx, mean in items if want & set(idx.tolist())]
        self.groups = [_Group(system, idx, mean) for idx, mean in items]
        self.n_kept = len(system.kept)
        self.size = self.n_kept * b.n_coefficients
        self._parts = b.derivative_parts()
        self._cache = None

    def condensed(self, omega, p, angles=None, parameter: bool = True):
        """``S``, ``dS`` (a row per angle of ``angles``, default every angle, then ``dS/dp``
        with ``parameter``), ``b``, ``db`` (the same rows), and the recovery data."""
        omega = np.asarray(omega, dtype=float)
        d = omega.size
        angles = tuple(range(d)) if angles is None else tuple(int(i) for i in angles)
        key = (tuple(omega), float(p), angles, bool(parameter))
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1]
        n, rows = self.size, len(angles) + int(parameter)
        s = np.zeros((n, n))
        ds = np.zeros((rows, n, n))
        bc = np.zeros(n)
        dbc = np.zeros((rows, n))
        recover = []
        for g in self.groups:
            lin, dl, dlp, force, dforce = g.operator(omega, p, angles, parameter)
            zeros = np.zeros_like(force)
            dforces = [zeros] * len(angles)
            if parameter:
                extra = [g.operator(omega, p, (i,), False)[1][0]
                         for i in self.system.parameter_angles if i not in angles]
                dl = dl + [dlp + sum(dl[angles.index(i)] for i in
                                     self.system.parameter_angles if i in angles)
                           + sum(extra)]
                dforces = dforces + [dforce]
            sg, dsg, bg, dbg, y, z = g.condense(lin, dl, force, dforces)
            ix = np.ix_(g.target, g.target)
            s[ix] = sg
            for i in range(rows):
                ds[i][ix] = dsg[i]
                dbc[i, g.target] = dbg[i]
            bc[g.target] = bg
            recover.append((y, z))
        out = (s, ds, bc, dbc, recover)
        self._cache = (key, out)
        return out

    def evaluate(self, xn, omega, p, jacobian: bool = True, angles=None,
                 parameter: bool = True):
        """``(R, dR/dX_N, dR/d omega (d, size), dR/dp)`` at ``X_N`` (flat), ``omega``, ``p``.

        ``angles``: the frequencies whose derivative is wanted (default all; the other rows
        of ``dR/d omega`` are zero); ``parameter``: compute ``dR/dp`` (else None); without
        ``jacobian``: ``R`` and three Nones.
        """
        omega = np.asarray(omega, dtype=float)
        d = omega.size
        angles = tuple(range(d)) if angles is None else tuple(int(i) for i in angles)
        fun = self.system.nonlinear
        live = fun is not None and bool(self.system.nonlinear_signals)
        if not jacobian:
            s, _, bc, _, _ = self.condensed(omega, p, (), False) if self._cache is None or \
                self._cache[0][:2] != (tuple(omega), float(p)) else self._cache[1]
            res = s @ xn - bc
            return (res + self._nonlinear(xn, omega, False)[0] if live else res), None, \
                None, None
        s, ds, bc, dbc, _ = self.condensed(omega, p, angles, parameter)
        res = s @ xn - bc
        jac = s.copy()
        dw = np.zeros((d, self.size))
        for r, i in enumerate(angles):
            dw[i] = ds[r] @ xn - dbc[r]
        dp = ds[-1] @ xn - dbc[-1] if parameter else None
        if live:
            f_res, f_jac, f_dw = self._nonlinear(xn, omega, True)
            res, jac = res + f_res, jac + f_jac
            dw[list(angles)] += f_dw[list(angles)]
            if parameter:
                dp = dp + sum(f_dw[i] for i in self.system.parameter_angles)
        return res, jac, dw, dp

    def _nonlinear(self, xn, omega, jacobian):
        b = self.system.basis
        k, nc, d = self.n_kept, b.n_coefficients, omega.size
        x = xn.reshape(k, nc)
        # u and its derivative along each angle in one synthesis: u' = sum_a omega_a u_a
        parts = self._parts
        stack = np.concatenate([x[None], np.einsum("anm,km->akn", parts, x)])
        vals = b.synthesis(stack).reshape(d + 1, k, -1).transpose(0, 2, 1)   # (1+d, P, k)
        u, rates = vals[0], vals[1:]
        v = np.tensordot(omega, rates, axes=1)
        f, fu, fv = self.system.nonlinear(u, v)
        res = b.analysis(np.asarray(f).T.reshape((k,) + b.grid)).ravel()
        if not jacobian:
            return res, None, None
        jac = np.zeros((self.size, self.size))
        dw = np.zeros((d, self.size))
        pairs = [(i, j) for i in range(k) for j in range(k)]
        for which, deriv in ((0, fu), (1, fv)):
            if deriv is None:
                continue
            live = [(i, j) for i, j in pairs if np.any(deriv[:, i, j])]
            if not live:
                continue
            grids = np.array([deriv[:, i, j].reshape(b.grid) for i, j in live])
            gal = b.galerkin(grids)
            if which:       # times D: G D = -(D applied to G's rows), D antisymmetric
                gal = -b.differentiate(gal, omega)
            for (i, j), g in zip(live, gal):
                jac[i * nc:(i + 1) * nc, j * nc:(j + 1) * nc] += g
            if which:
                pull = np.einsum("pij,apj->aip", deriv, rates).reshape((d, k) + b.grid)
                dw = b.analysis(pull).reshape(d, -1)
        return res, jac, dw

    def recover(self, xn, omega, p) -> np.ndarray:
        """Every signal's coefficients (n, nc) from the kept ones."""
        b, sys_ = self.system.basis, self.system
        omega = np.asarray(omega, dtype=float)
        rec = self._cache[1][4] if self._cache is not None and \
            self._cache[0][:2] == (tuple(omega), float(p)) else \
            self.condensed(omega, p, (), False)[4]
        full = np.zeros((sys_.n_signals, b.n_coefficients))
        full[list(sys_.kept)] = xn.reshape(self.n_kept, -1)
        for g, (y, z) in zip(self.groups, rec):
            if y is None:
                continue
            c = g.pos.size
            xk = xn[g.target]
            xl = z - y @ xk
            others = [s for s in range(sys_.n_signals) if s not in sys_.kept]
            for r, s in enumerate(others):
                full[s, g.pos] = xl[r * c:(r + 1) * c]
        return full

    def linear_null_vector(self, omega, p, harmonic: int):
        """The near-null vector of the linear operator's block holding harmonic
        ``harmonic`` (index into the basis) at ``omega``, ``p``: a neutral mode of the linear
        part (every signal, shape (n, nc)) and ``sigma_min / sigma_max`` of the block."""
        sys_ = self.system
        for g in self.groups:
            if harmonic in g.harmonics:
                break
        else:
            raise ModelError(f"harmonic must index the basis, got {harmonic!r}")
        lin = g.operator(np.asarray(omega, float), p, ())[0]
        _, sv, vt = np.linalg.svd(lin)
        c = g.pos.size
        vec = np.empty(vt.shape[1])
        vec[g.order] = vt[-1]
        full = np.zeros((sys_.n_signals, sys_.basis.n_coefficients))
        for s in range(sys_.n_signals):
            full[s, g.pos] = vec[s * c:(s + 1) * c]
        return full, float(sv[-1] / sv[0])

    def phase_position(self, xn, angle: int, phase=None) -> int:
        """Position in ``X_N`` of the sine coefficient fixed to zero along ``angle``:
        harmonic ``e_angle`` of the kept signal ``phase`` (default: whose is largest)."""
        b = self.system.basis
        unit = np.zeros(b.dimension, dtype=int)
        unit[angle] = 1
        hits = np.flatnonzero(np.all(b.harmonics == unit, axis=1))
        if not hits.size:
            raise ModelError(f"a free angle {angle} needs the harmonic {tuple(unit)} in the "
                             "basis (for its phase condition)")
        h, m, kk, nc = int(hits[0]), int(b.mean), b.n_harmonics, b.n_coefficients
        x = np.asarray(xn).reshape(self.n_kept, nc)
        if phase is None:
            amp = np.hypot(x[:, m + h], x[:, m + kk + h])
            phase = int(np.argmax(amp))
        else:
            phase = list(self.system.kept).index(int(phase))
        return phase * nc + m + kk + h


def align_phase(basis, x, angle: int, pos_b: int, nc: int) -> np.ndarray:
    """Shift the series ``x`` (kept signals, (k, nc)) along ``angle`` so that the sine
    coefficient at flat position ``pos_b`` (:meth:`HarmonicEquations.phase_position`)
    vanishes and its cosine partner is positive."""
    h = (pos_b % nc) - int(basis.mean) - basis.n_harmonics
    row = pos_b // nc
    m, kk = int(basis.mean), basis.n_harmonics
    a, b = x[row, m + h], x[row, m + kk + h]
    c = np.arctan2(b, a)                    # a cos + b sin = r cos(theta - c)
    k = basis.harmonics[:, angle]
    ca, sa = np.cos(k * c), np.sin(k * c)
    xa, xb = x[:, m:m + kk].copy(), x[:, m + kk:].copy()
    out = x.copy()
    out[:, m:m + kk] = xa * ca + xb * sa
    out[:, m + kk:] = -xa * sa + xb * ca
    return out


def harmonic_balance(system: HarmonicSystem, coefficients, frequencies, *, free=(),
                     parameter: float = 0.0, phase=None, tol: float = 1e-10,
                     maxiter: int = 40, equations: HarmonicEquations | None = None
                     ) -> HarmonicSolution:
    """Solve the harmonic-balance equations of ``system`` by Newton's method.

    Parameters
    ----------
    system : HarmonicSystem
    coefficients : array_like, shape (n, nc)
        Start (every signal; only the kept ones are used).
    frequencies : array_like, shape (d,)
        Base frequencies; the ``free`` ones are initial guesses, those of the parameter
        angles are replaced by ``parameter``.
    free : tuple of int
        Angles with an unknown frequency (one phase condition each).
    phase : tuple of int, optional
        Per free angle, the kept signal whose ``e_i`` sine coefficient is fixed to zero.
    tol : float
        Newton step tolerance on the scaled unknowns (max norm).

    Returns
    -------
    HarmonicSolution
    """
    eq = HarmonicEquations(system) if equations is None else equations
    b = system.basis
    free = tuple(int(i) for i in free)
    omega = np.array(frequencies, dtype=float)
    for i in system.parameter_angles:
        omega[i] = parameter
    x = np.asarray(coefficients, dtype=float)[list(system.kept)]
    nc = b.n_coefficients
    positions = []
    for j, i in enumerate(free):
        pos = eq.phase_position(x.ravel(), i, None if phase is None else phase[j])
        x = align_phase(b, x, i, pos, nc)
        positions.append(pos)
    xs = max(float(np.max(np.abs(x))), 1e-300)
    ws = np.array([max(abs(omega[i]), 1e-300) for i in free])

    def fun(z):
        omega[list(free)] = z[eq.size:] * ws
        r, jx, dw, _ = eq.evaluate(z[:eq.size] * xs, omega, parameter, angles=free,
                                   parameter=False)
        rows = np.zeros((len(free), z.size))
        rows[np.arange(len(free)), positions] = 1.0
        jac = np.vstack([np.column_stack([jx * xs] + [dw[i] * w for i, w in zip(free, ws)]),
                         rows])
        return np.concatenate([r, z[positions]]), jac

    z0 = np.concatenate([x.ravel() / xs, omega[list(free)] / ws])
    res = newton(fun, z0, True, xtol=tol, maxiter=maxiter, line_search=True)
    z = res.x
    omega[list(free)] = z[eq.size:] * ws
    xn = z[:eq.size] * xs
    r, *_ = eq.evaluate(xn, omega, parameter, jacobian=False)
    s = eq.condensed(omega, parameter, (), False)[0]
    scale = max(float(np.max(np.abs(s @ xn))), 1e-300)
    status = res.status
    if status in (Status.STALLED, Status.MAX_ITERATIONS) and np.all(np.isfinite(r)) and \
            float(np.max(np.abs(r))) <= 1e-11 * scale:
        status = Status.CONVERGED            # the line search met the round-off floor
    if status.success and float(np.max(np.abs(xn))) < 1e-8 * xs:
        status = Status.FAILED               # the trivial solution u = 0
    return HarmonicSolution(system=system, coefficients=eq.recover(xn, omega, parameter),
                            frequencies=omega.copy(), parameter=float(parameter), free=free,
                            status=status, iterations=res.iterations,
                            residual=float(np.max(np.abs(r)) / scale))
