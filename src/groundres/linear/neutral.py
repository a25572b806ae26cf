"""The paper's polynomial route to neutral stability: Eqs. (13)-(14) and Fig. 4.

With ``x~ = X e^{i a tau}`` etc. the determinant of Eqs. (10)-(12) (coupling
derived from Eq. 8, i.e. ``2 omega~ (nb~ + i a)``, not the printed
``2 omega~ (2 nb~ + i a)``) is ``Delta(i a, 2 n0~)``. Derived with sympy from
``(s^2 + 2 n0 s + 1)(D^2 + G^2) - eps s^4 D`` (:mod:`groundres.model.multiblade`),
and in the sign convention of the paper's printed characteristic equation after
Eq. (27) (which reduces to this one at X~ = 0):

    -Re Delta(i a)      = A1 a^6 + A2 a^4 + A3 a^2 + A4                  (13)
     Im Delta(i a) / 2a = B1 a^4 + B2 a^2 + B3                           (14)

    A1 = 1 - eps
    A2 = -[4 w^2 + 4 nb (2 n0 + nb) + 1 + ws2 (2 - eps)]
    A3 = ws2 (2 + ws2 + 8 n0 nb) + 4 nb^2 + 4 w^2 (1 + nb^2 + 4 nb n0)
    A4 = -(ws2^2 + 4 w^2 nb^2)
    B1 = nb (2 - eps) + n0
    B2 = -2 [ws2 (n0 + nb) + nb (1 + 2 n0 nb) + 2 w^2 (nb + n0)]
    B3 = ws2 (ws2 n0 + 2 nb) + 4 nb w^2 (1 + nb n0)

with ``w = omega~``, ``ws2 = pb0~^2 + omega~^2 (nu0^2 - 1)``. A neutrally stable
motion ``s = i a`` (a real) satisfies both. The paper's route: Eq. (14) is a
quadratic in ``a^2``; each positive root ``a^2`` is put into Eq. (13), and a
parameter is changed until (13) vanishes too. Here, for given n0~ and omega~, the
blade damping nb~ is the parameter (Brent's method on the residual of Eq. 13
along each root branch of Eq. 14), giving the neutral curve nb~(omega~) of Fig. 4.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ..validation import check_int, check_real, check_speeds
from ..model.paper_form import PaperForm

__all__ = [
    "ABCoefficients",
    "ab_coefficients",
    "eq13_residuals",
    "NeutralPoints",
    "NeutralCurve",
    "neutral_curve",
    "neutral_nb",
    "neutral_speeds",
    "required_blade_damping",
    "RequiredBladeDamping",
]


class ABCoefficients(NamedTuple):
    """The coefficients of Eqs. (13)-(14) at one speed (unpacks as ``a, b``)."""

    a: tuple
    """``(A1, A2, A3, A4)`` of Eq. (14)."""
    b: tuple
    """``(B1, B2, B3)`` of Eq. (13)."""


class NeutralPoints(NamedTuple):
    """Neutral points found along one parameter (unpacks as ``value, frequency``)."""

    value: np.ndarray
    """The neutral speeds omega~ (:func:`neutral_speeds`) or blade dampings nb~
    (:func:`neutral_nb`), ascending."""
    frequency: np.ndarray
    """The neutral frequency a~ at each."""


def ab_coefficients(model: PaperForm, omega: float, nb: float | None = None
                    ) -> ABCoefficients:
    """``(A1, A2, A3, A4), (B1, B2, B3)`` of Eqs. (13)-(14) at one speed.

    Parameters
    ----------
    model : PaperForm
        epsilon, nu0, pb0, n0 (and nb unless given).
    omega : float
        Nondimensional rotor speed omega~.
    nb : float, optional
        Blade damping nb~ overriding ``model.nb``.
    """
    eps, n0 = model.epsilon, model.n0
    b = model.nb if nb is None else float(nb)
    w = float(omega)
    ws2 = float(model.omega_s2(w))
    a = (1.0 - eps,
         -(4 * w * w + 4 * b * (2 * n0 + b) + 1 + ws2 * (2 - eps)),
         ws2 * (2 + ws2 + 8 * n0 * b) + 4 * b * b + 4 * w * w * (1 + b * b + 4 * b * n0),
         -(ws2 * ws2 + 4 * w * w * b * b))
    bb = (b * (2 - eps) + n0,
          -2 * (ws2 * (n0 + b) + b * (1 + 2 * n0 * b) + 2 * w * w * (b + n0)),
          ws2 * (ws2 * n0 + 2 * b) + 4 * b * w * w * (1 + b * n0))
    return ABCoefficients(a, bb)


def eq13_residuals(model: PaperForm, omega: float, nb: float | None = None):
    """The positive roots ``a^2`` of Eq. (14) and Eq. (13) evaluated at each.

    Returns
    -------
    u, r : ndarray, shape (2,)
        The two roots of ``B1 u^2 + B2 u + B3 = 0`` in ascending order and the
        residual ``A1 u^3 + A2 u^2 + A3 u + A4`` there, normalised by
        ``sum |A_k| u^k``; NaN where a root is complex or not positive.
    """
    (a1, a2, a3, a4), (b1, b2, b3) = ab_coefficients(model, omega, nb)
    u = np.full(2, np.nan)
    disc = b2 * b2 - 4 * b1 * b3
    if b1 != 0 and disc >= 0:
        q = -0.5 * (b2 + np.copysign(np.sqrt(disc), b2))     # stable quadratic roots
        roots = sorted([q / b1, b3 / q] if q != 0 else [0.0, 0.0])
        u = np.where(np.array(roots) > 0, roots, np.nan)
    scale = np.abs(a1) * u ** 3 + np.abs(a2) * u ** 2 + np.abs(a3) * u + np.abs(a4)
    r = (((a1 * u + a2) * u + a3) * u + a4) / scale
    return u, r


@dataclass(frozen=True)
class NeutralCurve:
    """The neutral-stability blade damping nb~(omega~) for fixed n0~ (Fig. 4).

    ``nb[j, k]`` is the k-th neutral nb~ (ascending) at ``omega[j]``, NaN where
    there are fewer; ``frequency[j, k]`` is the neutral frequency ``a~`` there.
    Each neutral point is a root crossing the imaginary axis (checked against
    the eigenvalues in the tests). The curve can have several branches: besides
    the resonance branch there is a low-damping one (with very little blade
    damping the fuselage damper destabilises a lag mode, the classical effect
    of damping in the fixed frame on a backward-whirling mode), so which side is
    unstable is read from :func:`groundres.linear.stability_map`, not assumed.
    """

    model: PaperForm
    omega: np.ndarray
    nb: np.ndarray = field(repr=False)
    frequency: np.ndarray = field(repr=False)

    @property
    def upper(self) -> np.ndarray:
        """Largest neutral nb~ at each speed (NaN if none), shape (m,)."""
        with np.errstate(invalid="ignore"):
            return np.where(np.isnan(self.nb).all(axis=1), np.nan,
                            np.nanmax(np.where(np.isnan(self.nb), -np.inf, self.nb), axis=1))

    def to_dict(self) -> dict:
        return {"model": self.model.to_dict(), "omega": self.omega.tolist(),
                "nb": self.nb.tolist(), "frequency": self.frequency.tolist()}


def neutral_nb(model: PaperForm, omega: float, *, nb_max: float = 2.0,
               n_grid: int = 200, xtol: float = 1e-13) -> NeutralPoints:
    """All neutral blade dampings at one speed by the route of Eqs. (13)-(14).

    nb~ is scanned on a grid (geometric near 0) up to ``nb_max``; along each
    root branch ``a^2`` of Eq. (14) a sign change of Eq. (13) is refined by
    Brent's method.

    Returns
    -------
    nbs, freqs : ndarray
        Neutral nb~ (ascending) and the neutral frequencies a~ = sqrt(a^2).
    """
    nb_max = check_real("nb_max", nb_max, 0.0, low_open=True)
    n_grid = check_int("n_grid", n_grid, 4)
    grid = np.concatenate([[0.0], np.geomspace(1e-6, nb_max, n_grid - 1)])
    res = np.array([eq13_residuals(model, omega, b)[1] for b in grid])
    found = []
    for branch in (0, 1):
        r = res[:, branch]
        for k in np.nonzero(np.isfinite(r[:-1]) & np.isfinite(r[1:])
                            & (np.sign(r[:-1]) != np.sign(r[1:])))[0]:
            f = lambda b: eq13_residuals(model, omega, b)[1][branch]  # noqa: E731
            try:
                root = brentq(f, grid[k], grid[k + 1], xtol=xtol)
            except ValueError:       # the branch ended inside the bracket
                continue
            u, r_root = eq13_residuals(model, omega, root)
            if not (np.isfinite(r_root[branch]) and abs(r_root[branch]) < 1e-9):
                continue             # a NaN (vanished branch) fooled the bracket
            found.append((root, float(np.sqrt(u[branch]))))
    found.sort()
    return NeutralPoints(np.array([f[0] for f in found]), np.array([f[1] for f in found]))


def neutral_speeds(model: PaperForm, lo: float, hi: float, *, n_grid: int = 400,
                   xtol: float = 1e-13) -> NeutralPoints:
    """Rotor speeds where the model is neutrally stable, by the paper's route.

    As the paper describes after Eq. (14): at fixed parameters omega~ "is altered
    until both Eqs. (13) and (14) are satisfied". Along each root branch
    ``a^2(omega~)`` of Eq. (14) the residual of Eq. (13) is scanned on a grid of
    ``n_grid`` speeds and every sign change refined by Brent's method. The band
    edges omega~1, omega~2 of Figs. 4 and 7 are among the results.

    Returns
    -------
    omegas, freqs : ndarray
        Neutral speeds (ascending) and the neutral frequencies a~ there.
    """
    grid = np.linspace(lo, hi, check_int("n_grid", n_grid, 3))
    res = np.array([eq13_residuals(model, w)[1] for w in grid])
    found = []
    for branch in (0, 1):
        r = res[:, branch]
        ok = np.isfinite(r[:-1]) & np.isfinite(r[1:]) & (np.sign(r[:-1]) != np.sign(r[1:]))
        for k in np.nonzero(ok)[0]:
            f = lambda w: eq13_residuals(model, w)[1][branch]  # noqa: E731
            try:
                w0 = brentq(f, grid[k], grid[k + 1], xtol=xtol)
            except ValueError:
                continue
            u, r0 = eq13_residuals(model, w0)
            if np.isfinite(r0[branch]) and abs(r0[branch]) < 1e-9:
                found.append((w0, float(np.sqrt(u[branch]))))
    found.sort()
    return NeutralPoints(np.array([f[0] for f in found]), np.array([f[1] for f in found]))


def neutral_curve(model: PaperForm, omegas, *, nb_max: float = 2.0,
                  n_grid: int = 200) -> NeutralCurve:
    """Neutral-stability curve nb~(omega~) for the model's n0~ (Fig. 4).

    Parameters
    ----------
    model : PaperForm
        epsilon, nu0, pb0, n0; ``nb`` is ignored.
    omegas : array_like, shape (m,)
        Rotor speeds omega~ > 0.
    """
    omega = check_speeds("omega", omegas)
    rows = [neutral_nb(model, float(w), nb_max=nb_max, n_grid=n_grid) for w in omega]
    width = max([1] + [r[0].size for r in rows])
    nb = np.full((omega.size, width), np.nan)
    freq = np.full((omega.size, width), np.nan)
    for j, (b, a) in enumerate(rows):
        nb[j, :b.size], freq[j, :a.size] = b, a
    return NeutralCurve(model=model, omega=omega, nb=nb, frequency=freq)


@dataclass(frozen=True)
class RequiredBladeDamping:
    """Smallest blade damping with no unstable speed on ``omega_range`` (peak of Fig. 4).

    ``nb`` is ``inf`` when no ``nb~ <= nb_max`` is enough and 0 when the neutral
    curve has no point; ``omega`` is the speed of the peak. Unpacks as
    ``(nb, omega)``.
    """

    model: PaperForm
    omega_range: tuple
    nb: float
    omega: float
    nb_max: float

    def __iter__(self):
        return iter((self.nb, self.omega))

    def __getitem__(self, k):
        return (self.nb, self.omega)[k]

    def to_dict(self) -> dict:
        return {"omega_range": list(self.omega_range), "nb": self.nb, "omega": self.omega,
                "nb_max": self.nb_max}


def required_blade_damping(model: PaperForm, lo: float, hi: float, *,
                           n_grid: int = 60, nb_max: float = 2.0) -> RequiredBladeDamping:
    """Smallest nb~ with no unstable speed in ``[lo, hi]``: the peak of Fig. 4.

    The peak of the largest neutral nb~ over omega~, by a grid and a bounded
    scalar maximisation (Eqs. 13-14 route), searching nb~ up to ``nb_max``.

    Returns
    -------
    RequiredBladeDamping
        ``nb = inf`` when the neutral curve reaches ``nb_max``: no blade damping
        up to ``nb_max`` stabilises every speed (strongly coupled rotors keep a
        weak instability, growth ~ 1/nb~, just below omega~ = 1); ``nb = 0``
        (omega NaN) when there is no neutral point at all.
    """
    omega = np.linspace(lo, hi, check_int("n_grid", n_grid, 3))

    def top(w):
        b, _ = neutral_nb(model, float(w), nb_max=nb_max)
        return float(b.max()) if b.size else 0.0

    def result(nb, w):
        return RequiredBladeDamping(model=model, omega_range=(float(lo), float(hi)),
                                    nb=float(nb), omega=float(w), nb_max=float(nb_max))

    vals = np.array([top(w) for w in omega])
    k = int(np.argmax(vals))
    if vals[k] == 0.0:
        return result(0.0, float("nan"))
    a, b = omega[max(k - 1, 0)], omega[min(k + 1, omega.size - 1)]
    res = minimize_scalar(lambda w: -top(w), bounds=(a, b), method="bounded",
                          options={"xatol": 1e-9})
    if -res.fun > nb_max * (1.0 - 1e-3):
        return result(float("inf"), res.x)
    return result(-res.fun, res.x)
