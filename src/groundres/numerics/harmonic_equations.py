"""What harmonic balance solves: the system on a d-torus, its projected equations, their
exact condensation onto the nonlinear signals and their Jacobians.

The system, for n real signals ``u(theta)`` on a d-torus with ``theta = omega t``
(d = 1: a periodic solution, d = 2: a quasi-periodic one), is

    r = sum_{j=0}^{J} P_j(theta; p) u^(j) + f(u_N, u_N') - g(theta; p) = 0          (1)

``u^(j)`` the j-th time derivative (``d/dt = sum_i omega_i d/dtheta_i``), ``P_j`` linear
coefficient matrices (constant, or sampled on the torus grid: periodic coefficients),
``f`` a pointwise nonlinear law acting on, and depending on, the few signals ``N`` only,
``g`` a forcing, all polynomial in a scalar parameter ``p`` (``P_j = sum_m p^m P_jm``); the
base frequencies of ``parameter_angles`` equal ``p`` (the rotor speed of a rotor on a
2-torus).

**Projection** (Krack & Gross, *Harmonic Balance for Nonlinear Vibration Problems*, 2019,
Eqs. 2.25-2.28 and Sec. 2.4 for a torus): ``u`` is a truncated Fourier series
(:class:`~groundres.numerics.fourier.TorusBasis`) and (1) is projected on the same basis.
The linear part is exact in the frequency domain; ``f`` goes through the alternating
frequency-time scheme and its Jacobian through the Galerkin matrices of the pointwise
derivatives ``df/du``, ``df/du'`` (Sec. 3.2.3): no finite difference of the residual.

**Exact condensation** onto the nonlinear signals (Krack & Gross Sec. 3.4.1): with
constant or periodic coefficients the linear operator ``L(omega, p)`` is block diagonal over
groups of harmonics (harmonics that agree along the angles the coefficients do not depend
on); in each block the linear signals are eliminated, ``S = L_NN - L_Nl L_ll^-1 L_lN``, so
the unknowns are the coefficients of ``N`` alone and the rest follow by
``X_l = L_ll^-1 (b_l - L_lN X_N)``. The solver is :mod:`groundres.numerics.harmonic_balance`.
"""

from __future__ import annotations

import numpy as np

from ..errors import ModelError
from .harmonic_system import HarmonicSystem

__all__ = ["HarmonicEquations"]


def _blocks(pattern) -> list:
    """Connected components of a symmetric boolean ``pattern`` (e, e) as index arrays, each
    sorted, ordered by their first index, the components of one size stacked (k, size).

    Each index takes the smallest label among its neighbours until none changes (as many
    O(e^2) passes as the longest chain, a few here): the closure by repeated squaring
    before it cost 0.86 of a 1.2 s build of hammond1974_failed's five torus counts, and
    scipy's graph search 0.23 s of import in every command that builds equations."""
    if not pattern.size:
        return []
    e = pattern.shape[0]
    link = pattern | np.eye(e, dtype=bool)
    labels = np.arange(e)
    while True:
        nxt = np.where(link, labels[None, :], e).min(axis=1)
        if np.array_equal(nxt, labels):
            break
        labels = nxt
    order = np.argsort(labels, kind="stable")              # each component's indices sorted
    comps = np.split(order, np.cumsum(np.bincount(labels)[np.unique(labels)])[:-1])
    sizes = sorted({c.size for c in comps})
    return [np.array([c for c in comps if c.size == z]) for z in sizes]


class _Group:
    """One block of the linear operator (harmonics it couples) and its condensation."""

    def __init__(self, system, idx, mean, spectra, active, packed_index):
        b, n = system.basis, system.n_signals
        self.idx, self.mean = idx, mean
        self.harmonics = tuple(int(i) for i in idx)
        self.pos = b.positions(idx, mean=mean)
        c = self.pos.size
        kept = system.kept
        # the block's coefficients, signal-major (s c + j), those of the symmetry's
        # invariant subspace only (``active``, (n, nc))
        here = active[:, self.pos].ravel()
        self.keep = np.concatenate([s * c + np.arange(c) for s in kept]).astype(int)
        self.keep = self.keep[here[self.keep]]
        self.elim = np.setdiff1d(np.flatnonzero(here), self.keep)
        full = np.concatenate([r * b.n_coefficients + self.pos for r in range(len(kept))])
        self.target = packed_index[full[here[np.concatenate(
            [s * c + np.arange(c) for s in kept])]]].astype(int)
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
        inverse = np.full(n * c, -1, dtype=int)
        inverse[order] = np.arange(order.size)
        self.swap = inverse[swap[order]]
        self.sign = np.tile(np.where(self.pos < m, 0.0, np.where(is_a, -1.0, 1.0)), n)[order]
        self.kcol = self.kcol[:, order]
        # the group's rows and columns ordered kept signals first: slices, not gathers
        self.n_keep, self.order = self.keep.size, order
        self.gal = [[self._galerkin(system, p, idx, mean, spectra, order) for p in row]
                    for row in system.linear]
        # the eliminated coefficients the linear part couples, at any omega and p: L_ll is
        # block diagonal over their components (each blade apart, as blades couple through
        # the hub only; each of its harmonics apart where its own coefficients are
        # constant), solved block by block, the blocks of one size stacked
        self.blocks = _blocks(self._link())
        self.force = self._forces(system)

    def _link(self):
        """Which eliminated coefficients the linear part couples (at any omega and p)."""
        k, e = self.n_keep, self.order.size - self.n_keep
        link = np.eye(e, dtype=bool)
        for row in self.gal:
            for g in row:
                link |= g[k:, k:] != 0.0
        link[np.arange(e), self.swap[k:] - k] = True           # d/dt pairs (a, b)
        return link | link.T

    def _forces(self, system):
        n = system.n_signals
        return [np.concatenate([self._project(system, g)[s] for s in range(n)])[self.order]
                for g in system.forcing]

    def rebound(self, system, spectra):
        """This group of ``system``, another system of the same structure (the same
        basis, signals and coefficient shapes, :meth:`HarmonicEquations.rebound`): only its
        matrices are computed again; None where the eliminated coefficients' coupling
        pattern (the blocks) differs."""
        new = object.__new__(_Group)
        new.__dict__.update(self.__dict__)
        new._pcache = None
        new.gal = [[new._galerkin(system, p, self.idx, self.mean, spectra, self.order)
                    for p in row] for row in system.linear]
        if not np.array_equal(new._link(), self._link()):
            return None
        new.force = new._forces(system)
        return new

    def _galerkin(self, system, p, idx, mean, spectra, order):
        """The Galerkin matrix of the coefficient ``p`` on this block, its rows and columns
        in ``order`` (``spectra``: the coefficients' spectra by ``id`` and the blocks'
        matrices, shared by the blocks; read only).

        ``p`` varies along the coupled angles only, so its spectrum is zero wherever a
        wave vector has a component along another angle (computed so, from one slice). A
        block's matrix reads the spectrum at ``k_r -+ k_c``: it depends on the harmonics'
        coupled components and on the signs of their common free component (``k_r + k_c``
        has a free part unless the signs are opposite), so the blocks that agree in both
        share one matrix (on the torus every block of a nonzero free harmonic)."""
        c, n = self.pos.size, system.n_signals
        if p.ndim == 2:             # kron(p, I_c) in ``order``, without forming the kron
            sig, har = np.divmod(order, c)
            return p[np.ix_(sig, sig)] * (har[:, None] == har[None, :])
        b = system.basis
        coupled = list(system.coupled_angles())
        free = [j for j in range(b.dimension) if j not in coupled]
        if id(p) not in spectra:
            spectra[id(p)] = b.spectrum(np.moveaxis(p, (-2, -1), (0, 1)), constant=free)
        k = b.harmonics[np.asarray(idx, dtype=int)]
        u = k[:, free]
        signs = ()
        if u.size:                  # each harmonic's free part is +-lead (or zero)
            lead = u[np.argmax(np.any(u != 0, axis=1))]
            signs = tuple(int(np.sign(row @ lead)) for row in u)
        key = ("galerkin", id(p), bool(mean), k[:, coupled].tobytes(), signs)
        if key not in spectra:
            g = b.galerkin(None, idx, idx, mean=mean, spectrum=spectra[id(p)])
            spectra[key] = g.transpose(0, 2, 1, 3).reshape(n * c, n * c)
        ordered = key + (order.tobytes(),)
        if ordered not in spectra:
            spectra[ordered] = spectra[key][np.ix_(order, order)]
        return spectra[ordered]

    def _project(self, system, g):
        b = system.basis
        if g.ndim == 1:
            x = np.zeros((g.size, b.n_coefficients))
            if b.mean:
                x[:, 0] = g
            return x[:, self.pos]
        return b.analysis(np.moveaxis(g, -1, 0))[:, self.pos]

    def turned(self, g, j):
        """``G R^j`` (R^2 = -I on the harmonics; zero on the mean for j > 0), G in the
        block's kept-first layout."""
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
            turned.append(self.turned(sum(p ** m * g for m, g in enumerate(row)), j))
            dturned.append(self.turned(sum(m * p ** (m - 1) * g for m, g in enumerate(row)
                                          if m), j) if len(row) > 1 else None)
        force, dforce = np.zeros(size), np.zeros(size)
        for m, g in enumerate(self.force):
            force += p ** m * g
            if m:
                dforce += m * p ** (m - 1) * g
        out = (turned, dturned, force, dforce)
        self._pcache = (p, out)
        return out

    def structure(self) -> tuple:
        """What :func:`_schur` depends on besides the numbers: groups that agree in it are
        condensed together."""
        return (self.keep.size + self.elim.size, self.n_keep,
                tuple((b.shape, b.tobytes()) for b in self.blocks))


class _Stack:
    """Groups of one structure (:meth:`_Group.structure`), their operators computed at once,
    stacked along a first axis (one call per stack, not per group: the groups are small)."""

    def __init__(self, groups, indices):
        self.indices = tuple(indices)
        self.groups = [groups[i] for i in self.indices]
        first = self.groups[0]
        self.n_keep, self.blocks = first.n_keep, first.blocks
        self.kcol = _stacked([g.kcol for g in self.groups])                # (G, d, size)
        self.target = _stacked([g.target for g in self.groups])            # (G, k)
        self._pcache = None

    def _at_parameter(self, p):
        """The groups' ``P_j(p) R^j``, ``P_j'(p) R^j`` per j, ``b(p)``, ``b'(p)``, stacked
        (kept for the last p: a solve at one speed changes only omega)."""
        if self._pcache is not None and self._pcache[0] == p:
            return self._pcache[1]
        parts = [g._at_parameter(p) for g in self.groups]
        turned = [_stacked([q[0][j] for q in parts]) for j in range(len(parts[0][0]))]
        dturned = [None if parts[0][1][j] is None else _stacked([q[1][j] for q in parts])
                   for j in range(len(parts[0][1]))]
        out = (turned, dturned, _stacked([q[2] for q in parts]),
               _stacked([q[3] for q in parts]))
        self._pcache = (p, out)
        return out

    def operator(self, omega, p, angles, parameter=True):
        """``L``, ``dL/d omega_i`` (i in ``angles``), ``dL/dp`` at fixed omega (None without
        ``parameter``), ``b``, ``db/dp``, each (G, ...); the coefficients are polynomial in
        p, and ``d/dt`` is ``kappa R`` on a harmonic's columns (:class:`_Group`)."""
        kappa = np.einsum("d,gdc->gc", np.asarray(omega, dtype=float), self.kcol)[:, None]
        turned, dturned, force, dforce = self._at_parameter(p)
        lin = turned[0].copy()
        dlin = [np.zeros_like(lin) for _ in angles]
        dlin_p = (dturned[0].copy() if dturned[0] is not None else np.zeros_like(lin)) \
            if parameter else None
        for j in range(1, len(turned)):
            lin += turned[j] * kappa ** j
            for a, i in enumerate(angles):
                dlin[a] += turned[j] * (j * kappa ** (j - 1) * self.kcol[:, i][:, None])
            if parameter and dturned[j] is not None:
                dlin_p += dturned[j] * kappa ** j
        return lin, dlin, dlin_p, force, dforce


def _schur(k, blocks, lin, dlins, force, dforces):
    """Schur complements of a stack of groups' operators (G, n, n) onto their first ``k``
    coefficients, with the derivatives ``dlins``, ``dforces`` (lists of (G, n, n), (G, n)):
    ``(S, dS, b, db, y, z)`` stacked the same way (y, z None when nothing is eliminated).
    ``blocks``: the eliminated coefficients' components (:func:`_blocks`), the same for
    every group of the stack."""
    if k == lin.shape[-1]:
        return lin, list(dlins), force, list(dforces), None, None
    lnn, lnl, lln, lll = lin[:, :k, :k], lin[:, :k, k:], lin[:, k:, :k], lin[:, k:, k:]
    rhs = np.concatenate([lln, force[:, k:, None]], axis=2)              # (G, e, k + 1)
    sol, w = np.empty_like(rhs), np.empty_like(lnl)
    # block by block, the blocks of one size stacked: their inverses at once (LAPACK
    # getri), then products; numpy's stacked solve costs ten times as much on these
    # small blocks (0.3 ms for 92 blocks 2 x 2 with 47 right-hand sides, 30 us this way)
    for b in blocks:                                                     # (blocks, size)
        inv = np.linalg.inv(lll[:, b[:, :, None], b[:, None, :]])         # (G, m, z, z)
        sol[:, b] = inv @ rhs[:, b]
        w[:, :, b] = np.swapaxes(np.swapaxes(lnl[:, :, b], 1, 2) @ inv, 1, 2)
    y, z = sol[..., :-1], sol[..., -1:]
    s = lnn - lnl @ y
    ds, db = [], []
    for dl, df in zip(dlins, dforces):
        dnn, dnl, dln, dll = dl[:, :k, :k], dl[:, :k, k:], dl[:, k:, :k], dl[:, k:, k:]
        wd = w @ dll
        ds.append(dnn - dnl @ y - w @ dln + wd @ y)
        db.append(df[:, :k] - (dnl @ z - wd @ z + w @ df[:, k:, None])[..., 0])
    return s, ds, force[:, :k] - (w @ force[:, k:, None])[..., 0], db, y, z[..., 0]


def _stacked(arrays) -> np.ndarray:
    """``arrays`` along a new first axis; a view for one array alone (no copy)."""
    return arrays[0][None] if len(arrays) == 1 else np.stack(arrays)


def _times_derivative(gal, basis, subset, mean, omega):
    """``G D`` for Galerkin matrices ``gal`` (..., r, c) whose columns are the harmonics
    ``subset`` (None: all) laid out ``[c_0 (if mean), a's, b's]``: ``D`` couples each
    ``(a_k, b_k)`` alone (``a_k' = kappa_k b_k``), so the product is a column permutation and
    scaling, ``(G D)[:, a_k] = -kappa_k G[:, b_k]``, ``(G D)[:, b_k] = kappa_k G[:, a_k]``."""
    ks = basis.harmonics if subset is None else basis.harmonics[subset]
    kappa = ks @ np.asarray(omega, dtype=float)
    m, kk = int(mean), ks.shape[0]
    out = np.empty_like(gal)
    if m:
        out[..., 0] = 0.0
    out[..., m:m + kk] = -kappa * gal[..., m + kk:]
    out[..., m + kk:] = kappa * gal[..., m:m + kk]
    return out


#: the largest group (coefficients of every signal) condensed in a stack with the groups of
#: its structure: stacking saves the per-group calls where they cost most (one residual and
#: Jacobian: multiblade (7,), groups of 12, 1.15 -> 0.91 ms; torus (5, 3), 44, 1.60 -> 1.46
#: ms) and costs copies where the blocks are large (torus (9, 7), 92: 3.7 -> 4.9 ms;
#: (13, 11), 140: 8.8 -> 15.5 ms)
_STACK_MAX = 64


class HarmonicEquations:
    """The projected, condensed equations of a :class:`HarmonicSystem` and their Jacobians.

    Unknowns: the coefficients ``X_N`` of the kept signals (flattened, signal-major; with
    the system's symmetry, those of its invariant subspace only: :meth:`pack`,
    :meth:`unpack`) and the free frequencies; :meth:`evaluate` returns the residual and its
    derivatives in ``X_N``, in every base frequency and in ``p``.
    """

    def __init__(self, system: HarmonicSystem):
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
        spectra = {}
        self.n_kept = len(system.kept)
        nc = b.n_coefficients
        active = (system.symmetry.mask(b) if system.symmetry is not None else
                  np.ones((system.n_signals, nc), dtype=bool))
        flat = active[list(system.kept)].ravel()
        # positions of X_N in the flat (kept, nc) layout; None: all of them
        self.packed = None if flat.all() else np.flatnonzero(flat)
        index = np.full(flat.size, -1, dtype=int)
        index[flat] = np.arange(int(flat.sum()))
        self._index = index
        self.groups = [_Group(system, idx, mean, spectra, active, index)
                       for idx, mean in items]
        batches = {}                    # small groups of one structure: one stack
        for i, g in enumerate(self.groups):
            key = g.structure() if g.keep.size + g.elim.size <= _STACK_MAX else i
            batches.setdefault(key, []).append(i)
        self._stacks = [_Stack(self.groups, batch) for batch in batches.values()]
        self.size = int(flat.sum())
        # each kept signal's (class, start, stop) in X_N; a class is its harmonics (None:
        # all) and whether it has the mean
        self._classes, self._layout, start, known = [], [], 0, {}
        for s in system.kept:
            pos = np.flatnonzero(active[s])
            has_mean = bool(b.mean and pos.size and pos[0] == 0)
            sub = pos[(pos >= int(b.mean)) & (pos < int(b.mean) + b.n_harmonics)] - int(b.mean)
            whole = sub.size == b.n_harmonics
            key = (None if whole else sub.tobytes(), has_mean)
            if key not in known:
                known[key] = len(self._classes)
                self._classes.append((None if whole else sub, has_mean))
            self._layout.append((known[key], start, start + pos.size))
            start += pos.size
        self._units = np.eye(b.dimension)            # d/d theta_a: differentiate at e_a
        self._cache = None

    def rebound(self, system: HarmonicSystem) -> "HarmonicEquations":
        """The equations of ``system``, which differs from this one's in its numbers only
        (the model with other parameter values): the layout, groups and blocks are this
        one's, the matrices computed anew (a fresh build where the structure differs).
        Bit-identical to ``HarmonicEquations(system)``."""
        old = self.system
        same = (system.basis is old.basis and tuple(system.kept) == tuple(old.kept)
                and system.n_signals == old.n_signals
                and tuple(system.nonlinear_signals) == tuple(old.nonlinear_signals)
                and system.symmetry == old.symmetry
                and system.parameter_angles == old.parameter_angles
                and len(system.forcing) == len(old.forcing)
                and all(np.shape(p) == np.shape(q) for a, b in zip(system.linear, old.linear)
                        for p, q in zip(a, b))
                and [len(r) for r in system.linear] == [len(r) for r in old.linear]
                # the groups are the harmonics that the coefficients' angles couple
                and system.coupled_angles() == old.coupled_angles())
        if not same:
            return HarmonicEquations(system)
        spectra = {}
        groups = [g.rebound(system, spectra) for g in self.groups]
        if any(g is None for g in groups):
            return HarmonicEquations(system)
        new = object.__new__(HarmonicEquations)
        new.__dict__.update(self.__dict__)
        new.system, new.groups, new._cache = system, groups, None
        new._stacks = [_Stack(groups, st.indices) for st in self._stacks]
        return new

    def pack(self, x) -> np.ndarray:
        """``X_N`` (flat) of the kept signals' coefficients ``x`` (kept, nc)."""
        flat = np.asarray(x, dtype=float).ravel()
        return flat.copy() if self.packed is None else flat[self.packed]

    def unpack(self, xn) -> np.ndarray:
        """The kept signals' coefficients (kept, nc) of ``X_N``."""
        nc = self.system.basis.n_coefficients
        if self.packed is None:
            return np.asarray(xn, dtype=float).reshape(self.n_kept, nc)
        full = np.zeros(self.n_kept * nc)
        full[self.packed] = xn
        return full.reshape(self.n_kept, nc)

    def full_position(self, position: int) -> int:
        """The flat (kept, nc) position of ``X_N``'s entry ``position``."""
        return int(position) if self.packed is None else int(self.packed[position])

    def cosine_position(self, position: int) -> int:
        """Position in ``X_N`` of the cosine partner of the sine entry ``position``."""
        full = self.full_position(position) - self.system.basis.n_harmonics
        return full if self.packed is None else int(self._index[full])

    def _operator(self, st, omega, p, angles, parameter):
        """Stack ``st``'s ``(L, dL rows, b, db rows)`` at ``omega``, ``p``: a row per angle
        of ``angles``, then (``parameter``) the total derivative in p, the base frequencies
        of ``parameter_angles`` moving with it."""
        lin, dl, dlp, force, dforce = st.operator(omega, p, angles, parameter)
        dforces = [np.zeros_like(force)] * len(angles)
        if parameter:
            extra = [st.operator(omega, p, (i,), False)[1][0]
                     for i in self.system.parameter_angles if i not in angles]
            dl = dl + [dlp + sum(dl[angles.index(i)] for i in
                                 self.system.parameter_angles if i in angles)
                       + sum(extra)]
            dforces = dforces + [dforce]
        return lin, dl, force, dforces

    def condensed(self, omega, p, angles=None, parameter: bool = True):
        """``S``, ``dS`` (a row per angle of ``angles``, default every angle, then ``dS/dp``
        with ``parameter``), ``b``, ``db`` (the same rows), and the recovery data."""
        omega = np.asarray(omega, dtype=float)
        d = omega.size
        angles = tuple(range(d)) if angles is None else tuple(int(i) for i in angles)
        key = (tuple(omega), float(p), angles, bool(parameter))
        if self._cache is not None and (self._cache[0] == key or (
                not angles and not parameter and self._cache[0][:2] == key[:2])):
            return self._cache[1]               # (S and b alone: any cached derivatives)
        n, rows = self.size, len(angles) + int(parameter)
        s = np.zeros((n, n))
        ds = np.zeros((rows, n, n))
        bc = np.zeros(n)
        dbc = np.zeros((rows, n))
        recover = [None] * len(self.groups)
        for st in self._stacks:
            lin, dl, force, dforces = self._operator(st, omega, p, angles, parameter)
            sg, dsg, bg, dbg, y, z = _schur(st.n_keep, st.blocks, lin, dl, force, dforces)
            rows_, cols_ = st.target[:, :, None], st.target[:, None, :]
            s[rows_, cols_] = sg
            for r in range(rows):
                ds[r][rows_, cols_] = dsg[r]
                dbc[r][st.target] = dbg[r]
            bc[st.target] = bg
            for j, i in enumerate(st.indices):
                recover[i] = (None, None) if y is None else (y[j], z[j])
        out = (s, ds, bc, dbc, recover)
        self._cache = (key, out)
        return out

    def evaluate(self, xn, omega, p, jacobian: bool = True, angles=None,
                 parameter: bool = True):
        """``(R, dR/dX_N, dR/d omega (d, size), dR/dp)`` at ``X_N`` (flat), ``omega``, ``p``.

        ``angles``: the frequencies whose derivative is wanted (default all; the other rows
        of ``dR/d omega`` are zero); ``parameter``: compute ``dR/dp`` (else None); without
        ``jacobian``: ``R`` and three Nones (the condensation is still done for ``angles``
        and ``parameter``, and kept: a Jacobian at the same point reuses it; pass ``()`` and
        False for a residual alone).
        """
        omega = np.asarray(omega, dtype=float)
        d = omega.size
        angles = tuple(range(d)) if angles is None else tuple(int(i) for i in angles)
        fun = self.system.nonlinear
        live = fun is not None and bool(self.system.nonlinear_signals)
        if not jacobian:
            s, _, bc, _, _ = self.condensed(omega, p, angles, parameter)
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
        x = self.unpack(xn)
        # u and its derivative along each angle in one synthesis: u' = sum_a omega_a u_a
        stack = np.stack([x] + [b.differentiate(x, unit) for unit in self._units])
        vals = b.synthesis(stack).reshape(d + 1, k, -1).transpose(0, 2, 1)   # (1+d, P, k)
        u, rates = vals[0], vals[1:]
        v = np.tensordot(omega, rates, axes=1)
        f, fu, fv = self.system.nonlinear(u, v)
        res = b.analysis(np.asarray(f).T.reshape((k,) + b.grid)).ravel()
        packed = self.packed
        if not jacobian:
            return (res if packed is None else res[packed]), None, None
        jac = np.zeros((self.size, self.size))
        dw = np.zeros((d, k * nc))
        pairs = [(i, j) for i in range(k) for j in range(k)]
        lay = self._layout
        for which, deriv in ((0, fu), (1, fv)):
            if deriv is None:
                continue
            live = [(i, j) for i, j in pairs if np.any(deriv[:, i, j])]
            if not live:
                continue
            # each (row, column) signal pair on its own harmonics (the subspace's), the
            # pairs of one (row class, column class) in one batch
            spec = b.spectrum(np.array([deriv[:, i, j].reshape(b.grid) for i, j in live]))
            batches = {}
            for q, (i, j) in enumerate(live):
                batches.setdefault((lay[i][0], lay[j][0]), []).append(q)
            for (ci, cj), qs in batches.items():
                (sub_i, mean_i), (sub_j, mean_j) = self._classes[ci], self._classes[cj]
                gal = b.galerkin(None, sub_i, sub_j, spectrum=spec[qs])
                if b.mean:          # the mean row and column where a class has it
                    gal = gal[:, int(not mean_i):, int(not mean_j):]
                if which:           # times D: a column permutation and scaling
                    gal = _times_derivative(gal, b, sub_j, mean_j, omega)
                for q, g in zip(qs, gal):
                    i, j = live[q]
                    jac[lay[i][1]:lay[i][2], lay[j][1]:lay[j][2]] += g
            if which:
                pull = np.einsum("pij,apj->aip", deriv, rates).reshape((d, k) + b.grid)
                dw = b.analysis(pull).reshape(d, -1)
        if packed is not None:
            res, dw = res[packed], dw[:, packed]
        return res, jac, dw

    def recover(self, xn, omega, p) -> np.ndarray:
        """Every signal's coefficients (n, nc) from the kept ones."""
        b, sys_ = self.system.basis, self.system
        rec = self.condensed(omega, p, (), False)[4]
        full = np.zeros((sys_.n_signals, b.n_coefficients))
        full[list(sys_.kept)] = self.unpack(xn)
        others = [s for s in range(sys_.n_signals) if s not in sys_.kept]
        for g, (y, z) in zip(self.groups, rec):
            if y is None:
                continue
            c = g.pos.size
            local = np.zeros(sys_.n_signals * c)
            local[g.elim] = z - y @ xn[g.target]
            for s in others:
                full[s, g.pos] = local[s * c:(s + 1) * c]
        return full

    def linear_null_vector(self, omega, p, harmonic: int, extra=()):
        """The near-null vector of the linear operator's block holding harmonic
        ``harmonic`` (index into the basis) at ``omega``, ``p``: a neutral mode of the linear
        part (every signal, shape (n, nc)) and ``sigma_min / sigma_max`` of the block.

        ``extra``: constant (n, n) matrices added to ``P_0, P_1, ..`` (an equivalent
        linear model: the law replaced by a stiffness and a damping).
        """
        sys_ = self.system
        for g in self.groups:
            if harmonic in g.harmonics:
                break
        else:
            raise ModelError(f"harmonic must index the basis, got {harmonic!r}")
        omega = np.asarray(omega, float)
        lin = _Stack([g], [0]).operator(omega, p, (), False)[0][0]
        c = g.pos.size
        kappa = omega @ g.kcol
        for j, e in enumerate(extra):
            block = np.kron(np.asarray(e, dtype=float), np.eye(c))[np.ix_(g.order, g.order)]
            lin = lin + g.turned(block, j) * kappa ** j
        _, sv, vt = np.linalg.svd(lin)
        vec = np.zeros(sys_.n_signals * c)
        vec[g.order] = vt[-1]
        full = np.zeros((sys_.n_signals, sys_.basis.n_coefficients))
        for s in range(sys_.n_signals):
            full[s, g.pos] = vec[s * c:(s + 1) * c]
        return full, float(sv[-1] / sv[0])

    def phase_position(self, xn, angle: int, phase=None) -> int:
        """Position in ``X_N`` of the sine coefficient fixed to zero along ``angle``:
        harmonic ``e_angle`` of the kept signal ``phase`` (default: whose is largest); where
        the symmetry leaves no kept signal that harmonic, the largest harmonic ``k`` with
        ``k_angle = 1`` (a shift along the angle turns it as it turns ``e_angle``)."""
        b = self.system.basis
        unit = np.zeros(b.dimension, dtype=int)
        unit[angle] = 1
        hits = np.flatnonzero(np.all(b.harmonics == unit, axis=1))
        if not hits.size:
            raise ModelError(f"a free angle {angle} needs the harmonic {tuple(unit)} in the "
                             "basis (for its phase condition)")
        m, kk, nc = int(b.mean), b.n_harmonics, b.n_coefficients
        x = self.unpack(xn)
        rows = (np.arange(self.n_kept) if phase is None else
                np.array([list(self.system.kept).index(int(phase))]))
        h = int(hits[0])
        if self._index[rows * nc + m + kk + h].max() < 0:      # none in the subspace
            cand = np.flatnonzero(b.harmonics[:, angle] == 1)
            amp = np.hypot(x[rows][:, m + cand], x[rows][:, m + kk + cand])
            h = int(cand[np.unravel_index(np.argmax(amp), amp.shape)[1]])
        amp = np.hypot(x[rows, m + h], x[rows, m + kk + h])
        amp[self._index[rows * nc + m + kk + h] < 0] = -1.0
        row = int(rows[int(np.argmax(amp))])
        out = int(self._index[row * nc + m + kk + h])
        if out < 0:
            raise ModelError(f"no harmonic with k_{angle} = 1 of the kept signals is in the "
                             f"solution's subspace: no phase condition along angle {angle}")
        return out
