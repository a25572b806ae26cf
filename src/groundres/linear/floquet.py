"""Individual-blade linear equations (1)-(2) and their Floquet multipliers.

In the scaled variables ``x~ = gamma x``, ``xi~_k = kappa xi_k`` (kappa drops out)
and nondimensional time tau, Eqs. (1)-(2) read, for blade k = 1..n,

    xi~_k'' + 2 nb_k xi~_k' + omega_b^2 xi~_k = (2 eps / n) x~'' sin psi_k          (1)
    x~'' + 2 n0 x~' + x~ = sum_k [(xi~_k'' - w^2 xi~_k) sin psi_k
                                  + 2 w xi~_k' cos psi_k]                            (2)

with ``psi_k = w tau + 2 pi (k - 1) / n``, ``omega_b^2 = pb0^2 + nu0^2 w^2`` and a
damping ``nb_k`` per blade (:attr:`Rotorcraft.blade_dampings`). The coefficients
are periodic with period ``T = 2 pi / w``. Written ``M(tau) q'' + C(tau) q' +
K(tau) q = 0`` with ``q = (xi~_1 .. xi~_n, x~)`` the inertia is

    M = [[I, -b], [-s^T, 1]],   b_k = (2 eps / n) sin psi_k,  s_k = sin psi_k,

inverted in closed form by its Schur complement ``delta = 1 - s.b`` (``1 - eps``
for n >= 3; ``1 - 2 eps sin^2 psi_1`` for n = 2, so a two-bladed rotor needs
``eps < 1/2``, which every physical rotor satisfies: ``eps <= n m_b / 2M``).

The monodromy matrix ``Phi(T)`` of ``y' = A(tau) y``, ``y = (q, q')``, is
integrated by a fixed-step explicit Runge-Kutta method of order 8 (the
Dormand-Prince 8(5,3) tableau of :class:`scipy.integrate.DOP853`) on the
matrix ODE; the number of steps follows from the spectral radius of A so that
``h |lambda| <= h_lambda``. Its eigenvalues are the Floquet multipliers
``mu = exp(lambda T)``; the characteristic exponents' real parts
``log|mu| / T`` are unique (the imaginary parts only modulo w).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import DOP853

from ..validation import check_real, check_speeds
from ..errors import ModelError
from ..numerics.intervals import bands_of
from .eigen import UnstableBands
from ..model.rotorcraft import Rotorcraft

__all__ = [
    "FloquetResponse",
    "state_matrix_periodic",
    "monodromy",
    "floquet_response",
    "floquet_bands",
    "floquet_max_real",
    "trace_integral",
    "DamperDegradation",
    "damper_degradation",
]

_RK_A, _RK_B, _RK_C = DOP853.A, DOP853.B, DOP853.C


def _check_inertia(model: Rotorcraft) -> None:
    if model.n_blades == 2 and not model.epsilon < 0.5:
        raise ModelError(f"epsilon must be in (0, 0.5) for a two-bladed rotor (the inertia "
                         f"matrix of Eqs. 1-2 is singular otherwise), got {model.epsilon:g}")


def state_matrix_periodic(model: Rotorcraft, omega: float, tau) -> np.ndarray:
    """``A(tau)`` of Eqs. (1)-(2) as first-order system, shape (k, 2n+2, 2n+2).

    Parameters
    ----------
    model : Rotorcraft
        n >= 2 blades, per-blade damping allowed.
    omega : float
        Rotor speed omega~.
    tau : array_like, shape (k,)
        Nondimensional times.
    """
    n, w = model.n_blades, float(omega)
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    psi = w * tau[:, None] + 2.0 * np.pi * np.arange(n) / n          # (k, n)
    s, c = np.sin(psi), np.cos(psi)
    b = (2.0 * model.epsilon / n) * s
    delta = 1.0 - np.sum(s * b, axis=1)                              # Schur complement
    d = n + 1
    kk, cc = np.zeros((tau.size, d, d)), np.zeros((tau.size, d, d))
    idx = np.arange(n)
    kk[:, idx, idx] = float(model.omega_b2(w))
    kk[:, n, :n] = w * w * s
    kk[:, n, n] = 1.0
    cc[:, idx, idx] = 2.0 * model.blade_dampings
    cc[:, n, :n] = -2.0 * w * c
    cc[:, n, n] = 2.0 * model.n0
    minv = np.zeros((tau.size, d, d))
    minv[:, idx, idx] = 1.0
    minv[:, :n, :n] += b[:, :, None] * s[:, None, :] / delta[:, None, None]
    minv[:, :n, n] = b / delta[:, None]
    minv[:, n, :n] = s / delta[:, None]
    minv[:, n, n] = 1.0 / delta
    a = np.zeros((tau.size, 2 * d, 2 * d))
    a[:, :d, d:] = np.eye(d)
    a[:, d:, :d] = -minv @ kk
    a[:, d:, d:] = -minv @ cc
    return a


def _step_count(model: Rotorcraft, omega: float, h_lambda: float) -> int:
    period = 2.0 * np.pi / omega
    probe = state_matrix_periodic(model, omega, np.linspace(0.0, period, 8, endpoint=False))
    radius = float(np.abs(np.linalg.eigvals(probe)).max())
    return max(16, int(math.ceil(period * max(radius, 1e-3) / h_lambda)))


def monodromy(model: Rotorcraft, omega: float, *, h_lambda: float = 0.15,
              steps: int | None = None, symmetry: bool = True) -> np.ndarray:
    """Monodromy matrix ``Phi(2 pi / omega~)`` of Eqs. (1)-(2), shape (2n+2, 2n+2).

    ``steps`` fixes the number of RK8 steps per period; otherwise it is chosen
    so that ``h * (spectral radius of A) <= h_lambda``. For identical blades
    (and ``symmetry``) the cyclic symmetry ``A(tau + T/n) = Q A(tau) Q^T`` (Q
    moves blade k to k+1) gives ``Phi(T) = (Q^T Phi(T/n))^n``: only 1/n of the
    period is integrated.
    """
    _check_inertia(model)
    w = check_real("omega", omega, 0.0, low_open=True)
    n_steps = _step_count(model, w, h_lambda) if steps is None else int(steps)
    n = model.n_blades
    period = 2.0 * np.pi / w
    if not (symmetry and model.is_isotropic):
        return _propagate(model, w, period, n_steps)
    phi = _propagate(model, w, period / n, max(1, -(-n_steps // n)))
    k = np.arange(n)
    perm = np.concatenate([(k + 1) % n, [n], n + 1 + (k + 1) % n, [2 * n + 1]])
    q = np.eye(2 * n + 2)[perm]
    return np.linalg.matrix_power(q.T @ phi, n)


def _propagate(model: Rotorcraft, w: float, t_end: float, n_steps: int) -> np.ndarray:
    """Fundamental matrix at ``t_end`` by ``n_steps`` fixed RK8 steps (DOP853 tableau)."""
    h = t_end / n_steps
    d = 2 * model.n_blades + 2
    stages = (np.arange(n_steps)[:, None] + _RK_C[None, :]) * h
    amat = state_matrix_periodic(model, w, stages.ravel()).reshape(n_steps, _RK_C.size, d, d)
    phi = np.eye(d)
    k = np.empty((_RK_C.size, d, d))
    for j in range(n_steps):
        for i in range(_RK_C.size):
            y = phi + h * np.tensordot(_RK_A[i, :i], k[:i], axes=1) if i else phi
            k[i] = amat[j, i] @ y
        phi = phi + h * np.tensordot(_RK_B, k, axes=1)
    return phi


def trace_integral(model: Rotorcraft, omega: float, n_points: int = 4096) -> float:
    """``int_0^T tr A(tau) dtau`` in closed form of the trace (Liouville's formula).

    ``tr A = -[sum_k 2 nb_k (1 + b_k s_k / delta) - (2 w / delta) sum_k b_k cos psi_k
    + 2 n0 / delta]``; integrated by the trapezoidal rule, which is spectrally
    accurate for this smooth periodic integrand.
    """
    n, w = model.n_blades, float(omega)
    tau = np.arange(n_points) * (2.0 * np.pi / w / n_points)
    psi = w * tau[:, None] + 2.0 * np.pi * np.arange(n) / n
    s, c = np.sin(psi), np.cos(psi)
    b = (2.0 * model.epsilon / n) * s
    delta = 1.0 - np.sum(s * b, axis=1)
    tr = -(np.sum(2.0 * model.blade_dampings * (1.0 + b * s / delta[:, None]), axis=1)
           - 2.0 * w * np.sum(b * c, axis=1) / delta + 2.0 * model.n0 / delta)
    return float(tr.mean() * 2.0 * np.pi / w)


@dataclass(frozen=True)
class FloquetResponse:
    """Floquet multipliers of Eqs. (1)-(2) against rotor speed.

    Attributes
    ----------
    model : Rotorcraft
    omega : ndarray, shape (m,)
    multipliers : ndarray of complex, shape (m, 2n+2)
        Eigenvalues of the monodromy matrix, descending in modulus.
    steps : ndarray of int, shape (m,)
        RK8 steps per period used.
    """

    model: Rotorcraft
    omega: np.ndarray
    multipliers: np.ndarray = field(repr=False)
    steps: np.ndarray = field(repr=False)

    @property
    def exponents_real(self) -> np.ndarray:
        """Real parts ``log|mu| / T`` of the characteristic exponents, (m, 2n+2)."""
        period = 2.0 * np.pi / self.omega
        return np.log(np.abs(self.multipliers)) / period[:, None]

    @property
    def exponents(self) -> np.ndarray:
        """Characteristic exponents ``log(mu) / T`` (principal branch: the
        imaginary parts are defined only modulo omega~), shape (m, 2n+2)."""
        period = 2.0 * np.pi / self.omega
        return np.log(self.multipliers.astype(complex)) / period[:, None]

    @property
    def max_real(self) -> np.ndarray:
        """Largest real part at each speed (growth rate, 1/tau), shape (m,)."""
        return self.exponents_real.max(axis=1)

    @property
    def unstable(self) -> np.ndarray:
        return self.max_real > 0

    def to_dataframe(self):
        """Long-form pandas DataFrame: one row per (speed, multiplier)."""
        import pandas as pd

        k = self.multipliers.shape[1]
        return pd.DataFrame({
            "omega": np.repeat(self.omega, k),
            "multiplier_real": self.multipliers.real.ravel(),
            "multiplier_imag": self.multipliers.imag.ravel(),
            "exponent_real": self.exponents_real.ravel(),
            "index": np.tile(np.arange(k), self.omega.size),
        })

    def to_dict(self) -> dict:
        return {"model": self.model.to_dict(), "omega": self.omega.tolist(),
                "multipliers_abs": np.abs(self.multipliers).tolist(),
                "exponents_real": self.exponents_real.tolist(),
                "max_real": self.max_real.tolist(), "steps": self.steps.tolist()}


def _multipliers(model, w, h_lambda):
    steps = _step_count(model, w, h_lambda)
    mu = np.linalg.eigvals(monodromy(model, w, steps=steps))
    return mu[np.argsort(-np.abs(mu))], steps


def floquet_response(model: Rotorcraft, omegas, *, h_lambda: float = 0.15) -> FloquetResponse:
    """Floquet multipliers of the individual-blade equations (1)-(2) against speed.

    Parameters
    ----------
    model : Rotorcraft
        Any n >= 2; per-blade damping (``blade_damping``) allowed.
    omegas : array_like, shape (m,) or scalar
        Rotor speeds omega~ > 0.
    h_lambda : float
        Step-size control (see :func:`monodromy`); 0.15 gives multipliers to
        about 1e-12 relative.
    """
    _check_inertia(model)
    omega = check_speeds("omega", omegas)
    h_lambda = check_real("h_lambda", h_lambda, 0.0, 1.0, low_open=True)
    mus, steps = zip(*(_multipliers(model, float(w), h_lambda) for w in omega))
    return FloquetResponse(model=model, omega=omega, multipliers=np.array(mus),
                           steps=np.array(steps))


def floquet_max_real(model: Rotorcraft, omega: float, *, h_lambda: float = 0.15) -> float:
    """Largest characteristic-exponent real part at one speed."""
    mu, _ = _multipliers(model, float(omega), h_lambda)
    return float(np.log(np.abs(mu[0])) * omega / (2.0 * np.pi))


def floquet_bands(model: Rotorcraft, lo: float, hi: float, *, n_grid: int = 60,
                  xtol: float = 1e-9, h_lambda: float = 0.15, noise: float = 1e-11
                  ) -> "UnstableBands":
    """Unstable bands of Eqs. (1)-(2) (dissimilar or two-bladed rotors).

    A grid of ``n_grid`` speeds brackets, Brent's method refines each edge to
    ``xtol``. Grid values below ``noise / 2`` count as stable, so an exactly
    neutral mode (an undamped blade without fuselage coupling) is not
    reported as a band of round-off.
    """
    _check_inertia(model)
    bands = bands_of(lambda w: floquet_max_real(model, w, h_lambda=h_lambda), lo, hi,
                     n_grid=n_grid, xtol=xtol, noise=noise)
    return UnstableBands(model=model, omega_range=(float(lo), float(hi)), bands=tuple(bands),
                         method="floquet")


@dataclass(frozen=True)
class DamperDegradation:
    """Unstable bands as one blade's lag damper degrades (a certification case).

    ``bands[i]`` are the Floquet bands (Eqs. 1-2) with blade ``blade`` at
    ``fractions[i]`` of its damping, the other blades intact.
    """

    model: Rotorcraft
    blade: int
    fractions: np.ndarray
    bands: tuple = field(repr=False)

    @property
    def width(self) -> np.ndarray:
        """Total unstable width in omega~ at each fraction."""
        return np.array([sum(b.high - b.low for b in bs) for bs in self.bands])

    @property
    def peak_growth(self) -> np.ndarray:
        """Largest growth rate at each fraction (NaN if stable)."""
        return np.array([max((b.peak_growth for b in bs), default=np.nan) for bs in self.bands])

    def to_dict(self) -> dict:
        return {"model": self.model.to_dict(), "blade": self.blade,
                "fractions": self.fractions.tolist(),
                "bands": [[b.to_dict() for b in bs] for bs in self.bands],
                "width": self.width.tolist(), "peak_growth": self.peak_growth.tolist()}


def damper_degradation(model: Rotorcraft, fractions, lo: float, hi: float, *, blade: int = 0,
                       n_grid: int = 40) -> DamperDegradation:
    """Floquet bands with one lag damper at ``fractions`` of its nominal damping.

    Parameters
    ----------
    model : Rotorcraft
        Nominal rotor (per-blade dampings taken from ``blade_dampings``).
    fractions : array_like
        Remaining damping of blade ``blade`` (1 intact, 0 failed), each in [0, 1].
    lo, hi : float
        Rotor-speed range omega~.
    """
    fr = np.atleast_1d(np.asarray(fractions, dtype=float))
    for k, f in enumerate(fr):
        check_real(f"fractions[{k}]", f, 0.0, 1.0)
    if not 0 <= int(blade) < model.n_blades:
        raise ModelError(f"blade must be in [0, {model.n_blades - 1}], got {blade}")
    nominal = model.blade_dampings
    out = []
    for f in fr:
        damp = nominal.copy()
        damp[int(blade)] *= f
        out.append(tuple(floquet_bands(model.with_(blade_damping=tuple(damp)), lo, hi,
                                       n_grid=n_grid)))
    return DamperDegradation(model=model, blade=int(blade), fractions=fr, bands=tuple(out))
