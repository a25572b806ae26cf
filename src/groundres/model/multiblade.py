"""Multiblade (Coleman) equations of the rotorcraft, Eqs. (7)-(9) and (21)-(23).

In the scaled coordinates ``q = (x~, eta~, phi~)`` the linear equations are::

    x''   + c x'  + x                                   - eta'' = 0      (7), (27)
    eta'' + 2 nb eta' + ws2 eta - 2 w (phi' + nb phi)  - eps x'' = 0     (8)
    phi'' + 2 nb phi' + ws2 phi + 2 w (eta' + nb eta)              = 0   (9)

with ``ws2 = pb0^2 + w^2 (nu0^2 - 1)`` and ``c`` the fuselage damping: ``2 n0`` in
the linear problem, ``2 n0 + c_eq`` once the nonlinear damper is replaced by its
describing function (Eq. 27). Note the coupling in (8), (9) is
``2 w (nb + s)`` in the Laplace variable; Eq. (11) as printed, ``2 w (2 nb + i a)``,
does not follow from Eq. (8).

Written as ``M q'' + C q' + K q = 0`` the characteristic function is::

    Delta(s, c) = det(s^2 M + s C + K)
                = (s^2 + c s + 1) (D^2 + G^2) - eps s^4 D,
    D = s^2 + 2 nb s + ws2,   G = 2 w (s + nb),

a real polynomial of degree 6 in s that is *affine in c*:
``Delta = R0(s) + c R1(s)`` with ``R1 = s (D^2 + G^2)``. With ``s = i a`` this is the
determinant of Eqs. (10)-(12) and of the system after Eq. (27). Everything that
follows (eigenvalues, the A/B polynomials of Eqs. 13-14, the limit-cycle
polynomial) is built from these two polynomials. ``D^2 + G^2`` factors into the
progressive and regressive lag operators ``(D + iG)(D - iG)``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.polynomial import polynomial as P

from .ground import multiblade_coordinates
from .paper_form import PaperForm

__all__ = [
    "InverseColeman",
    "inverse_coleman",
    "mck",
    "speed_matrices",
    "state_matrix",
    "affine_characteristic",
    "characteristic_poly",
    "determinant",
]


def mck(model: PaperForm, omega: float, c: float | None = None):
    """Mass, damping and stiffness matrices of Eqs. (7)-(9), each shape (3, 3).

    Parameters
    ----------
    model : PaperForm
        Identical blades required.
    omega : float
        Nondimensional rotor speed omega~.
    c : float, optional
        Total equivalent fuselage damping coefficient (the coefficient of x~');
        default ``2 n0``.
    """
    model.require_isotropic("the multiblade equations")
    c = 2.0 * model.n0 if c is None else float(c)
    nb, eps, w = model.nb, model.epsilon, float(omega)
    ws2 = float(model.omega_s2(w))
    m = np.array([[1.0, -1.0, 0.0], [-eps, 1.0, 0.0], [0.0, 0.0, 1.0]])
    d = np.array([[c, 0.0, 0.0], [0.0, 2 * nb, -2 * w], [0.0, 2 * w, 2 * nb]])
    k = np.array([[1.0, 0.0, 0.0], [0.0, ws2, -2 * w * nb], [0.0, 2 * w * nb, ws2]])
    return m, d, k


def speed_matrices(model: PaperForm, c: float | None = None):
    """``M, C0, C1, K0, K1, K2, K3`` with ``C = C0 + w C1``, ``K = K0 + w K1 + w^2 K2 + w' K3``.

    The speed dependence of Eqs. (7)-(9) (``mck(model, w) = (M, C0 + w C1, K0 + w K1 +
    w^2 K2)``) and, for a varying rotor speed ``w(tau)``, the term of its rate ``w'``
    that the multiblade transform adds: with ``psi = int w dtau`` the second
    derivative of ``xi_k = (2/n)(eta sin psi_k + phi cos psi_k)`` carries ``w'``, which
    puts ``-w' phi~`` into Eq. (8) and ``+w' eta~`` into Eq. (9).
    """
    model.require_isotropic("the multiblade equations")
    c = 2.0 * model.n0 if c is None else float(c)
    nb = model.nb
    m = np.array([[1.0, -1.0, 0.0], [-model.epsilon, 1.0, 0.0], [0.0, 0.0, 1.0]])
    skew = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    c0 = np.diag([c, 2.0 * nb, 2.0 * nb])
    k0 = np.diag([1.0, model.pb0 ** 2, model.pb0 ** 2])
    k2 = np.diag([0.0, model.nu0 ** 2 - 1.0, model.nu0 ** 2 - 1.0])
    return m, c0, 2.0 * skew, k0, 2.0 * nb * skew, k2, skew


def state_matrix(model: PaperForm, omega: float, c: float | None = None) -> np.ndarray:
    """First-order matrix A (6, 6) with ``y' = A y``, ``y = (q, q')``."""
    m, d, k = mck(model, omega, c)
    minv = np.linalg.inv(m)
    a = np.zeros((6, 6))
    a[:3, 3:] = np.eye(3)
    a[3:, :3] = -minv @ k
    a[3:, 3:] = -minv @ d
    return a


def affine_characteristic(model: PaperForm, omega: float):
    """The two real polynomials with ``Delta(s, c) = R0(s) + c R1(s)``.

    Returns
    -------
    r0, r1 : ndarray
        Coefficients in increasing powers of s (``numpy.polynomial`` order),
        lengths 7 and 6.
    """
    model.require_isotropic("the multiblade characteristic equation")
    nb, eps, w = model.nb, model.epsilon, float(omega)
    ws2 = float(model.omega_s2(w))
    d = np.array([ws2, 2 * nb, 1.0])              # s^2 + 2 nb s + ws2
    g = np.array([2 * w * nb, 2 * w])             # 2 w (s + nb)
    q = P.polyadd(P.polymul(d, d), P.polymul(g, g))
    r0 = P.polysub(P.polymul([1.0, 0.0, 1.0], q), eps * P.polymul([0, 0, 0, 0, 1.0], d))
    r1 = P.polymul([0.0, 1.0], q)
    return r0, r1


def characteristic_poly(model: PaperForm, omega: float, c: float | None = None) -> np.ndarray:
    """Coefficients of ``Delta(s, c)`` in increasing powers of s, length 7."""
    c = 2.0 * model.n0 if c is None else float(c)
    r0, r1 = affine_characteristic(model, omega)
    return P.polyadd(r0, c * r1)


def determinant(model: PaperForm, omega: float, a, c: float | None = None):
    """``Delta(i a, c)``: the determinant of Eqs. (10)-(12) / (22), (23), (27).

    ``a`` is the (possibly complex) nondimensional frequency; array_like.
    """
    return P.polyval(1j * np.asarray(a), characteristic_poly(model, omega, c))


class InverseColeman(NamedTuple):
    """The inverse multiblade transform at some azimuths (:func:`inverse_coleman`).

    ``matrix[..., k, c]`` is blade k's lag angle per unit of multiblade lag coordinate c,
    ``rate[..., k, c]`` its derivative in the azimuth psi (per rad).
    """

    matrix: np.ndarray
    rate: np.ndarray


def inverse_coleman(n_blades: int, psi) -> InverseColeman:
    """Individual blade lag angles from the multiblade lag coordinates of n >= 3 blades.

    The general inverse Coleman transform (whose cyclic pair inverts Eqs. 3-4): with blade k at azimuth ``psi_k = psi + 2 pi k / n`` (k = 0 .. n-1, ``psi`` that of
    the first blade),

        zeta_k = z_0 + sum_h (z_hc cos h psi_k + z_hs sin h psi_k) + z_d (-1)^k,

    h = 1 .. (n - 1) // 2, the differential ``z_d`` for even n only, the coordinates in
    the order of :func:`~groundres.model.ground.multiblade_coordinates`. The blade rates
    are ``zeta_k' = sum_c (matrix[k, c] z_c' + psi' rate[k, c] z_c)``.
    (:func:`~groundres.model.units.blade_lag_angles` is the paper's scaled form of the
    cyclic pair alone: ``xi_k = (2/n)(eta sin psi_k + phi cos psi_k)``, i.e.
    ``z_1c = (2/n) phi``, ``z_1s = (2/n) eta``.)

    Parameters
    ----------
    n_blades : int
        n >= 3.
    psi : array_like, any shape
        Azimuth of the first blade, rad.

    Returns
    -------
    InverseColeman
        ``matrix`` and ``rate``, each of shape ``psi.shape + (n, n)``: (blade, coordinate).
    """
    names = multiblade_coordinates(n_blades)
    n = len(names)
    az = np.asarray(psi, dtype=float)[..., None] + 2.0 * np.pi * np.arange(n) / n
    b = np.zeros(az.shape + (n,))
    db = np.zeros_like(b)
    for c, name in enumerate(names):
        tag = name[4:]
        if tag == "0":
            b[..., c] = 1.0
        elif tag == "d":
            b[..., c] = (-1.0) ** np.arange(n)
        else:
            h = int(tag[:-1])
            if tag.endswith("c"):
                b[..., c], db[..., c] = np.cos(h * az), -h * np.sin(h * az)
            else:
                b[..., c], db[..., c] = np.sin(h * az), h * np.cos(h * az)
    return InverseColeman(b, db)
