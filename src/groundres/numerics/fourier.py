"""Truncated real Fourier series on a d-torus and the alternating frequency-time method.

A real signal on the torus ``theta in [0, 2 pi)^d`` (``theta = omega t`` for the base
frequencies ``omega``: d = 1 periodic, d = 2 quasi-periodic) is written

    u(theta) = c_0 + sum_{k in K} (a_k cos(k . theta) + b_k sin(k . theta))

with ``K`` a *half set* of nonzero integer vectors (the first nonzero component of each
is positive, so that ``k`` and ``-k`` are not both in it) and the mean ``c_0`` kept or
not (an odd basis drops it). One signal's coefficient vector is laid out
``[c_0 (if kept), a_1 .. a_K, b_1 .. b_K]``; ``n`` signals are an ``(n, n_coefficients)``
array. Krack & Gross, *Harmonic Balance for Nonlinear Vibration Problems* (2019), Sec. 2.4
(quasi-periodic bases on a torus) and Sec. 3.2 (the alternating frequency-time scheme).

**AFT** (Cameron & Griffin, J. Appl. Mech. 56, 1989): the coefficients are synthesised on a
grid of ``N_1 x .. x N_d`` points by an inverse FFT, a nonlinear law is applied pointwise
and the result is projected back by an FFT (:meth:`TorusBasis.synthesis`,
:meth:`TorusBasis.analysis`). The projection of ``g(theta) u(theta)`` onto the basis, for a
grid function ``g`` (the pointwise derivative of a law), is linear in the coefficients of
``u``: its matrix (:meth:`TorusBasis.galerkin`) comes from the discrete Fourier
coefficients ``g^_m`` of ``g`` alone, by the product-to-sum identities,

    [a_k, a_l] = Re g^_{k-l} + Re g^_{k+l}     [a_k, b_l] = Im g^_{k-l} - Im g^_{k+l}
    [b_k, a_l] = -Im g^_{k-l} - Im g^_{k+l}    [b_k, b_l] = Re g^_{k-l} - Re g^_{k+l}
    [a_k, c_0] = 2 Re g^_k,  [b_k, c_0] = -2 Im g^_k,  [c_0, a_l] = Re g^_l,
    [c_0, b_l] = -Im g^_l,   [c_0, c_0] = g^_0,

(indices modulo the grid) which is exactly the Jacobian of the discrete AFT projection
(no O(grid) sum per entry; Krack & Gross Sec. 3.2.3 build it as ``E^T diag(g) E``). The
discrete basis is orthogonal when ``N_j > 2 max |k_j|``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError

__all__ = ["TorusBasis", "grid_interpolate", "fast_length"]


def fast_length(n: int) -> int:
    """The smallest length ``>= n`` with no prime factor above 11 (what
    ``scipy.fft.next_fast_len`` returns; numpy's FFT is used here, whose import costs nothing
    beside numpy's, where scipy.fft's costs 0.26 s of every command's start)."""
    n = max(int(n), 1)
    while True:
        m = n
        for p in (2, 3, 5, 7, 11):
            while m % p == 0:
                m //= p
        if m == 1:
            return n
        n += 1


def _half_size(grid) -> int:
    """Points of the real FFT's half spectrum of ``grid``."""
    return int(np.prod(grid[:-1], dtype=int)) * (grid[-1] // 2 + 1)


def _half_index(k, grid) -> tuple:
    """Flat index in the real FFT's half spectrum of ``grid`` of the wave vectors ``k``
    (M, d), where the last component (modulo its grid) is at most ``N/2``, else of ``-k``;
    and whether it is ``k``'s own (else the conjugate's)."""
    k = np.asarray(k, dtype=int).reshape(-1, len(grid))
    g = np.array(grid)
    p, q = k % g, (-k) % g
    direct = p[:, -1] <= g[-1] // 2
    src = np.where(direct[:, None], p, q)
    shape = tuple(grid[:-1]) + (grid[-1] // 2 + 1,)
    flat = np.ravel_multi_index(tuple(src.T), shape) if k.size else np.zeros(0, dtype=int)
    return flat, direct


def _default_points(h: int) -> int:
    """Grid points along an angle with harmonics up to ``h``: four per harmonic (the
    aliasing of a non-polynomial law falls on harmonics above the basis), at least 8."""
    return fast_length(max(8, 4 * int(h) + 4))


@dataclass(frozen=True, eq=False)
class TorusBasis:
    """A truncated real Fourier basis on a d-torus and its grid (module docstring).

    Parameters
    ----------
    harmonics : array_like of int, shape (K, d)
        The half set of nonzero wave vectors (first nonzero component positive), unique.
    mean : bool
        Keep the constant ``c_0``.
    grid : tuple of int
        Grid points per angle, each ``> 2 max |k_j|``.
    """

    harmonics: np.ndarray
    mean: bool
    grid: tuple
    _half: tuple = field(init=False, repr=False)
    _indices: dict = field(init=False, repr=False)     # index arrays, kept per use

    def __post_init__(self):
        k = np.atleast_2d(np.asarray(self.harmonics, dtype=int))
        if k.size == 0:
            k = np.zeros((0, len(self.grid)), dtype=int)
        grid = tuple(int(n) for n in self.grid)
        if k.shape[1] != len(grid) or len(grid) < 1:
            raise ModelError(f"harmonics must have shape (K, {len(grid)}) for a grid of "
                             f"{len(grid)} angles, got {k.shape}")
        first = np.array([row[np.flatnonzero(row)[0]] if np.any(row) else 0 for row in k])
        if np.any(first <= 0):
            raise ModelError("harmonics must be nonzero with their first nonzero component "
                             "positive (a half set)")
        if len({tuple(r) for r in k}) != len(k):
            raise ModelError("harmonics must be unique")
        for j, n in enumerate(grid):
            need = 2 * int(np.max(np.abs(k[:, j]), initial=0)) + 1
            if n < need:
                raise ModelError(f"grid[{j}] must be at least {need} for harmonics up to "
                                 f"{(need - 1) // 2} along angle {j}, got {n}")
        k.flags.writeable = False
        set_ = object.__setattr__
        set_(self, "harmonics", k)
        set_(self, "grid", grid)
        set_(self, "mean", bool(self.mean))
        set_(self, "_half", _half_index(k, grid))
        set_(self, "_indices", {})

    # -- construction ---------------------------------------------------------------
    @classmethod
    def periodic(cls, n_harmonics: int, *, odd: bool = False, grid: int | None = None):
        """Harmonics 1..H of one angle (odd ones only, and no mean, when ``odd``)."""
        h = int(n_harmonics)
        if h < 1:
            raise ModelError(f"n_harmonics must be an integer >= 1, got {n_harmonics!r}")
        ks = np.arange(1, h + 1, 2 if odd else 1)[:, None]
        return cls(ks, not odd, (grid or _default_points(h),))

    @classmethod
    def torus(cls, h1: int, h2: int, *, odd: bool = False, grid=None):
        """The rectangle ``|k_1| <= h1``, ``|k_2| <= h2`` of a 2-torus (half set).

        ``odd``: ``k_1`` odd only (no mean, no ``k_1 = 0`` harmonics), the basis of a
        solution with ``u(theta_1 + pi, theta_2) = -u(theta_1, theta_2)``.
        """
        h1, h2 = int(h1), int(h2)
        if h1 < 1 or h2 < 0:
            raise ModelError(f"torus harmonics need h1 >= 1 and h2 >= 0, got ({h1}, {h2})")
        rows = [] if odd else [(0, j) for j in range(1, h2 + 1)]
        rows += [(i, j) for i in range(1, h1 + 1, 2 if odd else 1) for j in range(-h2, h2 + 1)]
        grid = grid or (_default_points(h1), _default_points(max(h2, 1)))
        return cls(np.array(rows, dtype=int), not odd, tuple(grid))

    # -- sizes and layout ---------------------------------------------------------------
    @property
    def dimension(self) -> int:
        return len(self.grid)

    @property
    def n_harmonics(self) -> int:
        return self.harmonics.shape[0]

    @property
    def n_coefficients(self) -> int:
        return int(self.mean) + 2 * self.n_harmonics

    @property
    def n_points(self) -> int:
        return int(np.prod(self.grid))

    def positions(self, subset=None, *, mean: bool | None = None) -> np.ndarray:
        """Layout positions of the harmonics ``subset`` (indices into ``harmonics``, default
        all): ``[c_0 (if ``mean``, default: when kept)], a's, b's``."""
        idx = np.arange(self.n_harmonics) if subset is None else np.asarray(subset, int)
        m = int(self.mean)
        head = [0] if (self.mean if mean is None else mean and self.mean) else []
        return np.concatenate([np.array(head, dtype=int), m + idx,
                               m + self.n_harmonics + idx]).astype(int)

    def wave_numbers(self, omega) -> np.ndarray:
        """``k . omega`` of every harmonic, shape (K,)."""
        return self.harmonics @ np.asarray(omega, dtype=float)

    def angles(self) -> tuple:
        """The grid's angles, one array per dimension."""
        return tuple(2.0 * np.pi * np.arange(n) / n for n in self.grid)

    # -- the time derivative ---------------------------------------------------------------
    def derivative_parts(self) -> np.ndarray:
        """``D_j`` (d, nc, nc): ``d/dt = sum_j omega_j D_j`` on the coefficients
        (``a_k' = (k . omega) b_k``, ``b_k' = -(k . omega) a_k``)."""
        nc, m, kk = self.n_coefficients, int(self.mean), self.n_harmonics
        out = np.zeros((self.dimension, nc, nc))
        i = np.arange(kk)
        for j in range(self.dimension):
            out[j, m + i, m + kk + i] = self.harmonics[:, j]
            out[j, m + kk + i, m + i] = -self.harmonics[:, j]
        return out

    def derivative(self, omega) -> np.ndarray:
        """``D(omega)`` (nc, nc), the matrix of d/dt."""
        return np.tensordot(np.asarray(omega, dtype=float), self.derivative_parts(), axes=1)

    def differentiate(self, coefficients, omega, order: int = 1) -> np.ndarray:
        """Coefficients of the ``order``-th time derivative, same shape as ``coefficients``."""
        x = np.array(coefficients, dtype=float)
        m, kk = int(self.mean), self.n_harmonics
        kw = self.wave_numbers(omega)
        for _ in range(int(order)):
            a, b = x[..., m:m + kk].copy(), x[..., m + kk:].copy()
            x[..., m:m + kk], x[..., m + kk:] = kw * b, -kw * a
            if m:
                x[..., 0] = 0.0
        return x

    # -- synthesis and analysis (the AFT) ------------------------------------------------
    def synthesis(self, coefficients, grid=None) -> np.ndarray:
        """Values on the grid (or on a finer ``grid``): ``(..., nc) -> (..., *grid)``.

        By the real inverse FFT: the half spectrum (last angle's wave number in
        ``0 .. N/2``) holds ``c_k / 2`` at ``k`` and its conjugate at ``-k``, whichever of
        the two lies in it (both when ``k``'s last component is 0)."""
        x = np.asarray(coefficients, dtype=float)
        grid = self.grid if grid is None else tuple(int(g) for g in grid)
        m, kk = int(self.mean), self.n_harmonics
        key = ("synthesis", grid)
        if key not in self._indices:        # every Newton step synthesises on one grid
            pos, direct = _half_index(self.harmonics, grid)
            neg, reverse = _half_index(-self.harmonics, grid)
            self._indices[key] = (pos[direct], direct, neg[reverse], reverse)
        pos, direct, neg, reverse = self._indices[key]
        spec = np.zeros(x.shape[:-1] + (_half_size(grid),), dtype=complex)
        half = 0.5 * (x[..., m:m + kk] - 1j * x[..., m + kk:])
        spec[..., pos] = half[..., direct]
        spec[..., neg] = np.conj(half[..., reverse])
        if m:
            spec[..., 0] += x[..., 0]
        spec = spec.reshape(x.shape[:-1] + grid[:-1] + (grid[-1] // 2 + 1,))
        axes = tuple(range(-len(grid), 0))
        return np.fft.irfftn(spec, s=grid, axes=axes, norm="forward")

    def analysis(self, values) -> np.ndarray:
        """Coefficients of the projection of grid values: ``(..., *grid) -> (..., nc)``."""
        v = np.asarray(values, dtype=float)
        d = self.dimension
        spec = np.fft.rfftn(v, axes=tuple(range(-d, 0)), norm="forward")
        spec = spec.reshape(v.shape[:-d] + (-1,))
        pos, direct = self._half
        sign = np.where(direct, 1.0, -1.0)
        parts = [2.0 * spec.real[..., pos], -2.0 * sign * spec.imag[..., pos]]
        if self.mean:
            parts.insert(0, spec[..., :1].real)
        return np.concatenate(parts, axis=-1)

    def spectrum(self, g, constant=()) -> np.ndarray:
        """The grid functions' Fourier coefficients, as :meth:`galerkin` reads them: the
        half spectrum of the real FFT and its conjugate, flattened, ``(..., *grid) ->
        (..., 2 n_half)`` (one spectrum serves every harmonic subset).

        ``constant``: angles along which the functions do not vary; their spectrum is
        computed from the slice at angle 0 and is zero off the wave number 0 there."""
        gv = np.asarray(g, dtype=float)
        d = self.dimension
        axes = tuple(range(-d, 0))
        if constant:
            cut = [slice(None)] * gv.ndim
            for j in constant:
                cut[gv.ndim - d + j] = slice(0, 1)
            small = np.fft.rfftn(gv[tuple(cut)], axes=axes, norm="forward")
            spec = np.zeros(gv.shape[:-d] + self.grid[:-1] + (self.grid[-1] // 2 + 1,),
                            dtype=complex)
            spec[tuple(slice(0, n) for n in small.shape)] = small
        else:
            spec = np.fft.rfftn(gv, axes=axes, norm="forward")
        spec = spec.reshape(gv.shape[:-d] + (-1,))
        return np.concatenate([spec, np.conj(spec)], axis=-1)

    def _spectral(self, k) -> np.ndarray:
        """Index into :meth:`spectrum` of the wave vectors ``k`` (M, d)."""
        pos, direct = _half_index(k, self.grid)
        return pos + np.where(direct, 0, _half_size(self.grid))

    def galerkin(self, g, rows=None, cols=None, *, mean: bool | None = None,
                 spectrum=None) -> np.ndarray:
        """Matrix of ``X -> analysis(g * synthesis(X))`` (module docstring).

        Parameters
        ----------
        g : array_like, shape ``(..., *grid)``
            Grid functions (a batch).
        rows, cols : array_like of int, optional
            Harmonic subsets (indices into ``harmonics``) of the rows and columns.
        mean : bool, optional
            Include the mean in both (default: when the basis keeps it); the layout is
            that of :meth:`positions` with the same arguments.
        spectrum : ndarray, optional
            ``spectrum(g)``, computed once for several subsets (``g`` is then unused).

        Returns
        -------
        ndarray, shape (..., len(positions(rows)), len(positions(cols)))
        """
        spec = self.spectrum(g) if spectrum is None else spectrum
        kr = self.harmonics if rows is None else self.harmonics[np.asarray(rows, int)]
        kc = self.harmonics if cols is None else self.harmonics[np.asarray(cols, int)]
        key = (kr.tobytes(), kc.tobytes())
        if key not in self._indices:        # the same subsets at every Newton step
            d = self.dimension
            self._indices[key] = tuple(
                self._spectral(k.reshape(-1, d)).reshape(len(kr), len(kc))
                for k in (kr[:, None, :] - kc[None, :, :], kr[:, None, :] + kc[None, :, :]))
        diff, summ = self._indices[key]
        gd, gs = spec[..., diff], spec[..., summ]
        top = np.concatenate([gd.real + gs.real, gd.imag - gs.imag], axis=-1)
        bottom = np.concatenate([-gd.imag - gs.imag, gd.real - gs.real], axis=-1)
        out = np.concatenate([top, bottom], axis=-2)
        if not (self.mean if mean is None else mean and self.mean):
            return out
        gr, gc = spec[..., self._spectral(kr)], spec[..., self._spectral(kc)]
        col = np.concatenate([2.0 * gr.real, -2.0 * gr.imag], axis=-1)[..., :, None]
        row = np.concatenate([gc.real, -gc.imag], axis=-1)[..., None, :]
        corner = spec[..., :1].real[..., None]
        return np.concatenate([np.concatenate([corner, row], axis=-1),
                               np.concatenate([col, out], axis=-1)], axis=-2)

    def evaluate(self, coefficients, theta) -> np.ndarray:
        """Values at arbitrary angles ``theta`` (P, d): ``(..., nc) -> (..., P)``."""
        x = np.asarray(coefficients, dtype=float)
        th = np.atleast_2d(np.asarray(theta, dtype=float))
        m, kk = int(self.mean), self.n_harmonics
        # a cos + b sin = Re((a - i b) e^{i k . theta})
        out = _series_at(x[..., m:m + kk] - 1j * x[..., m + kk:], self.harmonics, th).real
        if m:
            out = out + x[..., :1]
        return out

    def transfer(self, coefficients, other: "TorusBasis") -> np.ndarray:
        """The same series in the basis ``other``: shared harmonics copied, others zero
        (a continuation seed at another truncation). ``(..., nc) -> (..., other nc)``."""
        x = np.asarray(coefficients, dtype=float)
        out = np.zeros(x.shape[:-1] + (other.n_coefficients,))
        here = {tuple(k): i for i, k in enumerate(self.harmonics)}
        m, kk, mo, ko = int(self.mean), self.n_harmonics, int(other.mean), other.n_harmonics
        for j, k in enumerate(other.harmonics):
            i = here.get(tuple(k))
            if i is not None:
                out[..., mo + j], out[..., mo + ko + j] = x[..., m + i], x[..., m + kk + i]
        if m and mo:
            out[..., 0] = x[..., 0]
        return out

    def outer_fraction(self, coefficients) -> float:
        """The fraction of the series' energy (every row, the mean left out) in its outermost
        harmonics, those whose ``|k_d|`` is the largest kept in some dimension d: where the
        coefficients have fallen, small; a truncation too short for the series (the
        harmonics still rising at its edge) holds much there."""
        x = np.asarray(coefficients, dtype=float)
        m, kk = int(self.mean), self.n_harmonics
        k = np.abs(self.harmonics)
        outer = np.any(k == k.max(axis=0), axis=1)
        e = x[..., m:m + kk] ** 2 + x[..., m + kk:m + 2 * kk] ** 2
        total = float(e.sum())
        return float(e[..., outer].sum()) / total if total > 0 else 0.0

    def extremes(self, coefficients, *, refine: int = 4) -> tuple:
        """``(min, max)`` of each signal over the whole torus, shape (n,) each.

        The extremes of a grid twice as fine as the basis grid, each refined by ``refine``
        Newton steps on the gradient of the series (its Hessian from the same
        coefficients); a step that does not improve the value is not taken.
        """
        x = np.atleast_2d(np.asarray(coefficients, dtype=float))
        fine = tuple(2 * n for n in self.grid)
        vals = self.synthesis(x, grid=fine).reshape(x.shape[0], -1)
        angles = np.array(np.meshgrid(*[2.0 * np.pi * np.arange(n) / n for n in fine],
                                      indexing="ij")).reshape(len(fine), -1).T
        n = x.shape[0]
        sign = np.repeat([1.0, -1.0], n)
        both = np.concatenate([vals, -vals])
        start = np.argmax(both.reshape(2, n, -1), axis=-1).ravel()
        value = self._polish(np.concatenate([x, x]), angles[start], sign, refine)
        return value[n:], value[:n]

    def _polish(self, x, theta, sign, steps):
        """Newton steps towards the extrema (``sign`` +1 max, -1 min) of each row's series
        from ``theta`` (rows, d); a step that does not improve a row is not taken."""
        m, kk = int(self.mean), self.n_harmonics
        a, b, k = x[:, m:m + kk], x[:, m + kk:], self.harmonics.astype(float)
        mean = x[:, 0] if m else 0.0

        def at(th):
            ph = th @ k.T
            c, s = np.cos(ph), np.sin(ph)
            return c, s, np.sum(a * c + b * s, axis=1) + mean

        c, s, value = at(theta)
        for _ in range(steps):
            grad = (-a * s + b * c) @ k
            hess = -np.einsum("rk,ki,kj->rij", a * c + b * s, k, k)
            hess -= 1e-300 * np.eye(k.shape[1])
            try:
                step = -np.linalg.solve(hess, grad[:, :, None])[:, :, 0]
            except np.linalg.LinAlgError:
                break
            trial = theta + np.where(np.isfinite(step), step, 0.0)
            c2, s2, v2 = at(trial)
            better = sign * v2 > sign * value
            if not np.any(better):
                break
            theta = np.where(better[:, None], trial, theta)
            value = np.where(better, v2, value)
            c, s = np.where(better[:, None], c2, c), np.where(better[:, None], s2, s)
        return value


def _series_at(c, k, theta) -> np.ndarray:
    """``sum_m c_m exp(i k_m . theta)`` (..., P) for complex coefficients ``c`` (..., M) of
    wave vectors ``k`` (M, d) at angles ``theta`` (P, d), separably: ``c`` on the (d)-grid
    of each angle's distinct wave numbers, contracted with ``exp(i k_j theta_j)`` one angle
    at a time (a product by the last angle's table, then sums against the others'), not
    the (P, M) matrix of every ``exp(i k . theta)``."""
    c = np.asarray(c)
    p, d = theta.shape
    tables, where = [], []
    for j in range(d):
        vals, inv = np.unique(k[:, j], return_inverse=True)
        tables.append(np.exp(1j * theta[:, j:j + 1] * vals[None, :]))      # (P, U_j)
        where.append(inv.ravel())
    grid = np.zeros(c.shape[:-1] + tuple(t.shape[1] for t in tables), dtype=complex)
    grid[(Ellipsis,) + tuple(where)] = c
    out = grid @ tables[-1].T                                           # (..., U.., P)
    for j in range(d - 2, -1, -1):
        out = np.einsum("...up,pu->...p", out, tables[j])
    return out


def grid_interpolate(values, theta, *, rtol: float = 1e-13) -> np.ndarray:
    """Trigonometric interpolation of grid samples at arbitrary angles.

    ``values`` ``(..., *grid)`` are samples of smooth periodic functions on a uniform grid of
    ``d = theta.shape[1]`` angles; the discrete Fourier modes above ``rtol`` of the largest
    are summed at the points ``theta`` (P, d): exact for trigonometric polynomials the grid
    resolves (periodic coefficient matrices). Returns (..., P).
    """
    th = np.atleast_2d(np.asarray(theta, dtype=float))
    d = th.shape[1]
    v = np.asarray(values, dtype=float)
    grid = v.shape[-d:]
    half = tuple(grid[:-1]) + (grid[-1] // 2 + 1,)
    spec = np.fft.rfftn(v, axes=tuple(range(-d, 0)), norm="forward").reshape(
        v.shape[:-d] + (-1,))
    size = np.max(np.abs(spec), axis=tuple(range(spec.ndim - 1))) if spec.ndim > 1 \
        else np.abs(spec)
    keep = np.flatnonzero(size > rtol * max(float(np.max(size, initial=0.0)), 1e-300))
    idx = np.array(np.unravel_index(keep, half)).T                       # (M, d)
    n = np.array(grid)
    k = np.where(idx > n // 2, idx - n, idx)                             # signed wave numbers
    k[:, -1] = idx[:, -1]
    # the half spectrum's mode and its conjugate partner (not stored) sum to twice its real
    # part, but for a last wave number 0 or N/2, whose partner is in the half itself
    last = idx[:, -1]
    weight = np.where((last == 0) | (2 * last == grid[-1]), 1.0, 2.0)
    return _series_at(spec[..., keep] * weight, k, th).real
