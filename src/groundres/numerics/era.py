"""Poles of a multi-channel free decay by the eigensystem realization algorithm, at many orders.

(Module text below: the response form; the default works on the correlations, see
:func:`era_poles`.)

A linear system released from a state ``x0`` and sampled every ``dt`` gives
``y_k = C A^k x0``: the free decay *is* an impulse response (the one of the initial
state), so the eigensystem realization algorithm (ERA; Juang & Pappa, J. Guidance 8,
1985, Eqs. 9-19) applies to it as it stands. The block Hankel matrix of the samples

    H = [y_0 y_1 ... y_{q-1}; y_1 y_2 ... y_q; ...; y_{r-1} ... y_{r+q-2}]   (r l x q)

has rank 2N (the number of excited poles) and factors as ``H = O Gamma`` (observability
times controllability). Its singular value decomposition truncated to an order ``n``
gives ``O = U_n S_n^(1/2)``, and the shift invariance of O (``O_up A = O_down``, the
"shift" form of Eq. 19, as in covariance-driven SSI) gives the discrete state matrix A
and so the poles ``s = ln(lambda) / dt`` and the observed shapes ``C psi``.

Noise adds poles that move from one order to the next; physical poles stay. The
**stabilisation diagram** (:func:`stabilisation_diagram`) marks a pole stable when the
next lower order has one within a relative frequency, damping and shape (MAC) tolerance,
and :func:`stable_clusters` groups the stable poles across orders into modes.

Generic: any multi-channel free decay, nothing about rotors. Units: ``dt`` in any time
unit, poles in rad per that unit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..status import Outcome, Status

__all__ = ["EraPoles", "era_poles", "correlations", "StabilisationDiagram",
           "stabilisation_diagram", "PoleCluster", "stable_clusters", "mac"]


def mac(u: np.ndarray, v: np.ndarray) -> float:
    """Modal assurance criterion ``|u^H v|^2 / (|u|^2 |v|^2)`` of two shapes, in [0, 1]."""
    den = float(np.vdot(u, u).real * np.vdot(v, v).real)
    return float(abs(np.vdot(u, v)) ** 2 / den) if den > 0 else 0.0


@dataclass(frozen=True)
class EraPoles(Outcome):
    """Poles of a free decay at each model order (:func:`era_poles`).

    Attributes
    ----------
    dt : float
        Sample interval.
    rows : int
        Block rows r of the Hankel matrix.
    orders : tuple of int
        Model orders n (state dimension), ascending.
    poles : tuple of ndarray
        Per order, the continuous poles with ``Im s > 0`` (one of each complex pair;
        real poles dropped), rad per time unit, sorted by frequency.
    shapes : tuple of ndarray
        Per order, the observed shapes ``C psi``, shape (l, k) for k poles.
    contributions : tuple of ndarray
        Per order, each pole's share of the first block row's energy, ``|C psi_j| |z0_j|``
        normalised to sum 1 (small for noise poles); of the samples (``"response"``), its
        share of the record, weighed by its RMS size over the samples (a growing mode
        starts small).
    singular_values : ndarray
        Of the Hankel matrix, descending.
    status : Status
    """

    dt: float
    rows: int
    orders: tuple
    poles: tuple = field(repr=False)
    shapes: tuple = field(repr=False)
    contributions: tuple = field(repr=False)
    singular_values: np.ndarray = field(repr=False)
    status: Status = Status.SUCCESS


def _hankel(y: np.ndarray, rows: int) -> np.ndarray:
    n, _ = y.shape
    cols = n - rows + 1
    return np.vstack([y[i:i + cols].T for i in range(rows)])


def correlations(y: np.ndarray, max_lag: int) -> np.ndarray:
    """``R[k] = sum_t y_(t+k) y_t^T / (N - k)``, k = 0 .. max_lag, shape (max_lag+1, l, l)."""
    n, l = y.shape
    f = np.fft.rfft(y, 2 * n, axis=0)
    cross = np.fft.irfft(f[:, :, None] * f[:, None, :].conj(), 2 * n, axis=0)[:max_lag + 1]
    return cross / (n - np.arange(max_lag + 1))[:, None, None]


def _covariance_hankel(y: np.ndarray, rows: int) -> np.ndarray:
    """Block Hankel matrix of the correlations from lag 1: white noise, correlated with
    itself at lag 0 only, stays out of it (covariance-driven SSI, Peeters & De Roeck
    1999, Eq. 12; NExT-ERA)."""
    r = correlations(y, 2 * rows)
    return np.vstack([np.hstack([r[i + j + 1] for j in range(rows)]) for i in range(rows)])


def _record_size(lam: np.ndarray, n: int) -> np.ndarray:
    """``sqrt(sum_{k<n} |lam|^(2k))``: the RMS size over n samples of a mode of unit start
    (its contribution to a response record; a growing mode starts small)."""
    log_r2 = np.minimum(2.0 * np.log(np.maximum(np.abs(lam), 1e-300)), 700.0 / n)
    with np.errstate(divide="ignore", invalid="ignore"):
        total = np.where(np.abs(log_r2) < 1e-12, float(n),
                         np.expm1(n * log_r2) / np.expm1(log_r2))
    return np.sqrt(total)


def era_poles(y, dt: float, orders, *, rows: int | None = None,
              data: str = "covariance") -> EraPoles:
    """ERA poles of the free decay ``y`` at each model order (module docstring).

    Parameters
    ----------
    y : array_like, shape (N, l)
        Samples of l channels at a uniform interval, starting at the release; each
        channel best scaled to unit standard deviation (the SVD weighs channels by
        size).
    dt : float
        Sample interval (> 0).
    orders : iterable of int
        Model orders (state dimensions) to realise, each even and >= 2.
    rows : int, optional
        Block rows of the Hankel matrix; default ``r l`` about 240 (at least the largest
        order plus l), at most N / 3.
    data : {"covariance", "response"}
        The Hankel matrix of the channels' correlations from lag 1 (default: white
        measurement noise, which ERA on the samples takes for signal, stays out), or of
        the samples themselves (Juang & Pappa's ERA of a free decay).
    """
    y = np.asarray(y, dtype=float)
    if y.ndim == 1:
        y = y[:, None]
    n, l = y.shape
    orders = tuple(sorted({int(o) for o in orders}))
    top = orders[-1]
    if rows is None:
        rows = max(math.ceil((top + l) / l), math.ceil(240 / l))
    rows = int(min(max(rows, 2), n // 3))
    if rows * l < top + l or n - 2 * rows - 1 < top:
        raise ValueError(f"the record ({n} samples, {l} channels) is too short for model "
                         f"order {top}")
    if data not in ("covariance", "response"):
        raise ValueError(f"data must be 'covariance' or 'response', got {data!r}")
    h = _covariance_hankel(y, rows) if data == "covariance" else _hankel(y, rows)
    # the left singular vectors from the (r l x r l) Gram matrix: the same subspace,
    # much cheaper than the SVD of the wide Hankel matrix
    gram = h @ h.T
    vals, vecs = np.linalg.eigh(gram)
    order = np.argsort(vals)[::-1]
    sing = np.sqrt(np.maximum(vals[order], 0.0))
    u = vecs[:, order]
    poles, shapes, contrib = [], [], []
    for o in orders:
        obs = u[:, :o] * np.sqrt(sing[:o])
        a = np.linalg.lstsq(obs[:-l], obs[l:], rcond=None)[0]
        lam, psi = np.linalg.eig(a)
        # the released state from the first block column: Gamma = S^(-1/2) U^T H
        z0 = np.linalg.solve(psi, (u[:, :o].T @ h[:, 0]) / np.sqrt(sing[:o]))
        with np.errstate(divide="ignore", invalid="ignore"):
            s = np.log(lam.astype(complex)) / dt
        phi = obs[:l] @ psi
        keep = np.isfinite(s) & (s.imag > 1e-9 / dt)
        s, phi = s[keep], phi[:, keep]
        w = np.linalg.norm(phi, axis=0) * np.abs(z0[keep])
        if data == "response":
            w = w * _record_size(lam[keep], n)
        w = w / w.sum() if w.sum() > 0 else w
        idx = np.argsort(s.imag)
        poles.append(s[idx])
        shapes.append(phi[:, idx])
        contrib.append(w[idx])
    return EraPoles(dt=float(dt), rows=rows, orders=orders, poles=tuple(poles),
                    shapes=tuple(shapes), contributions=tuple(contrib), singular_values=sing)


@dataclass(frozen=True)
class StabilisationDiagram:
    """Every pole at every order, and which are stable (:func:`stabilisation_diagram`).

    Attributes
    ----------
    orders : ndarray of int, shape (P,)
        The order of each pole.
    poles : ndarray of complex, shape (P,)
    shapes : ndarray of complex, shape (l, P)
    contributions : ndarray, shape (P,)
    stable : ndarray of bool, shape (P,)
        Within the tolerances of a pole of the next lower order.
    tolerances : dict
        ``frequency`` and ``damping`` (relative) and ``mac`` (least MAC).
    """

    orders: np.ndarray = field(repr=False)
    poles: np.ndarray = field(repr=False)
    shapes: np.ndarray = field(repr=False)
    contributions: np.ndarray = field(repr=False)
    stable: np.ndarray = field(repr=False)
    tolerances: dict = field(default_factory=dict)

    @property
    def frequency(self) -> np.ndarray:
        """Damped frequency ``Im s`` of each pole."""
        return self.poles.imag

    @property
    def damping_ratio(self) -> np.ndarray:
        return -self.poles.real / np.abs(self.poles)

    def to_dict(self) -> dict:
        return {"order": self.orders.tolist(), "frequency": self.frequency.tolist(),
                "damping_ratio": self.damping_ratio.tolist(), "stable": self.stable.tolist(),
                "tolerances": dict(self.tolerances)}


def _ratio(s):
    return -s.real / np.abs(s)


def stabilisation_diagram(era: EraPoles, *, frequency: float = 0.01, damping: float = 0.05,
                          min_mac: float = 0.95) -> StabilisationDiagram:
    """Mark each pole stable when the next lower order has a pole within the tolerances.

    ``frequency`` and ``damping`` are relative differences (of ``|s|`` and of the
    damping ratio), ``min_mac`` the least MAC of the shapes (the usual criteria of
    stabilisation diagrams, e.g. Peeters & De Roeck, MSSP 13, 1999).
    """
    orders, poles, shapes, contrib, stable = [], [], [], [], []
    for i, o in enumerate(era.orders):
        s, phi = era.poles[i], era.shapes[i]
        prev_s = era.poles[i - 1] if i else np.zeros(0, dtype=complex)
        prev_phi = era.shapes[i - 1] if i else None
        for j in range(s.size):
            ok = False
            if prev_s.size:
                k = int(np.argmin(np.abs(np.abs(prev_s) - abs(s[j]))))
                df = abs(abs(prev_s[k]) - abs(s[j])) / abs(s[j])
                zj, zk = _ratio(s[j]), _ratio(prev_s[k])
                dz = abs(zj - zk) / max(abs(zj), 1e-12)
                ok = (df <= frequency and dz <= damping
                      and mac(phi[:, j], prev_phi[:, k]) >= min_mac)
            orders.append(o)
            stable.append(ok)
        poles.append(s)
        shapes.append(phi)
        contrib.append(era.contributions[i])
    l = era.shapes[0].shape[0]
    return StabilisationDiagram(
        orders=np.array(orders, dtype=int),
        poles=np.concatenate(poles) if poles else np.zeros(0, complex),
        shapes=np.hstack(shapes) if shapes else np.zeros((l, 0), complex),
        contributions=np.concatenate(contrib) if contrib else np.zeros(0),
        stable=np.array(stable, dtype=bool),
        tolerances={"frequency": frequency, "damping": damping, "mac": min_mac})


@dataclass(frozen=True)
class PoleCluster:
    """Stable poles of one mode across orders (:func:`stable_clusters`).

    Attributes
    ----------
    pole : complex
        The median pole of the cluster (median real and imaginary parts).
    shape : ndarray of complex, shape (l,)
        The shape of the member nearest the median pole.
    count : int
        Stable members (at most one per order).
    contribution : float
        The largest contribution of a member.
    members : ndarray of complex
    """

    pole: complex
    shape: np.ndarray = field(repr=False)
    count: int = 0
    contribution: float = 0.0
    members: np.ndarray = field(repr=False, default=None)


def stable_clusters(diagram: StabilisationDiagram, *, frequency: float = 0.02,
                    min_count: int = 3) -> list:
    """Group the stable poles whose ``|s|`` agree within ``frequency`` (relative) into modes.

    Poles are taken in order of ``|s|``; a pole joins the current cluster while it is
    within ``frequency`` of the cluster's median, keeping at most one pole per order (the
    nearest). Clusters of at least ``min_count`` members are returned, by frequency.
    """
    idx = np.flatnonzero(diagram.stable)
    idx = idx[np.argsort(np.abs(diagram.poles[idx]))]
    groups, current = [], []
    for i in idx:
        if current and abs(abs(diagram.poles[i]) - np.median(np.abs(diagram.poles[current]))) \
                > frequency * abs(diagram.poles[i]):
            groups.append(current)
            current = []
        current.append(i)
    if current:
        groups.append(current)
    out = []
    for g in groups:
        g = np.array(g)
        centre = np.median(diagram.poles[g].real) + 1j * np.median(diagram.poles[g].imag)
        best = {}
        for i in g:
            o = diagram.orders[i]
            if o not in best or abs(diagram.poles[i] - centre) < abs(diagram.poles[best[o]] - centre):
                best[o] = i
        g = np.array(sorted(best.values()))
        if g.size < min_count:
            continue
        centre = np.median(diagram.poles[g].real) + 1j * np.median(diagram.poles[g].imag)
        near = g[int(np.argmin(np.abs(diagram.poles[g] - centre)))]
        out.append(PoleCluster(pole=complex(centre), shape=diagram.shapes[:, near].copy(),
                               count=int(g.size),
                               contribution=float(diagram.contributions[g].max()),
                               members=diagram.poles[g].copy()))
    return sorted(out, key=lambda c: c.pole.imag)
