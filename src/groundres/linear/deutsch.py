"""Deutsch's light-damping criterion against the exact damping requirement.

Derivation (verified in ``tests/test_deutsch.py``). With ``z = eta~ + i phi~``
Eqs. (8)-(9) become one complex equation whose fixed-frame operators are
``L+- (s) = (s +- i w)^2 + 2 nb (s +- i w) + omega_b^2 = D +- i G`` (the factors of
``D^2 + G^2`` in :mod:`groundres.model.multiblade`), so that

    Delta(s) = (s^2 + 2 n0 s + 1) L+ L- - (eps / 2) s^4 (L+ + L-).

Near the coalescence of the body mode (``s ~ i``) and the regressive lag mode
(``L- = 0`` at ``s = -nb + i (w - omega_bd)``) only ``L-`` and the body operator
are small. Dividing by ``L+`` and expanding both to first order about ``s = i a``
(a ~ 1 and ``a ~ w - omega_b``) leaves the two-mode equation

    ((a - 1) - i n0) ((a - (w - omega_b)) - i nb) = -eps / (8 omega_b),

with ``Re s = -Im a``. For real a (neutral stability) and detuning
``d = (w - omega_b) - 1`` the imaginary part fixes ``a - 1 = n0 d / (n0 + nb)`` and
the real part gives

    n0 nb (1 + d^2 / (n0 + nb)^2) = eps / (8 omega_b).

The requirement is largest at exact resonance ``d = 0``: the rotor is stable at
every speed when (Deutsch's criterion)

    n0~ nb~ >= eps / (8 omega_b,res),   omega_res - omega_b(omega_res) = 1,

``omega_b,res = nu0 / (1 - nu0)`` without a lag spring. The same relation gives
the approximate band: unstable where ``|d| < (n0 + nb) sqrt(P / (n0 nb) - 1)``,
``P = eps / (8 omega_b)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq

from ..validation import check_real
from ..errors import ModelError
from .neutral import required_blade_damping
from ..model.paper_form import PaperForm

__all__ = [
    "ResonanceSpeed",
    "resonance_speed",
    "deutsch_product",
    "deutsch_nb",
    "deutsch_band",
    "DeutschBand",
    "DeutschComparison",
    "deutsch_comparison",
]


class ResonanceSpeed(NamedTuple):
    """The speed of the regressive-lag resonance (unpacks as ``omega, omega_b``)."""

    omega: float
    """omega~ where the regressive lag frequency equals the body frequency."""
    omega_b: float
    """The lag frequency omega_b~ (rotating frame) there."""


def resonance_speed(model: PaperForm) -> ResonanceSpeed:
    """Speed where the regressive lag frequency equals the body frequency.

    Solves ``omega~ - omega_b~(omega~) = 1`` with ``omega_b~^2 = pb0~^2 + nu0^2
    omega~^2``, i.e. ``(1 - nu0^2) w^2 - 2 w + 1 - pb0^2 = 0`` on ``w > 1``.

    Returns
    -------
    omega_res, omega_b_res : float
        For ``pb0 = 0``: ``1 / (1 - nu0)`` and ``nu0 / (1 - nu0)``.
    """
    nu2, p2 = model.nu0 ** 2, model.pb0 ** 2
    if not model.nu0 < 1.0:
        raise ModelError(f"nu0 must be < 1 for a regressive-lag resonance, got {model.nu0:g}")
    disc = nu2 + p2 * (1.0 - nu2)          # = 1 - (1 - nu2)(1 - p2), no cancellation
    w = (1.0 + math.sqrt(disc)) / (1.0 - nu2)
    return ResonanceSpeed(w, w - 1.0)


def deutsch_product(model: PaperForm, *, directions: int = 1) -> float:
    """The damping product ``n0~ nb~`` needed by Deutsch's criterion.

    ``eps / (8 wb_res)`` for the paper's fuselage moving in one direction
    (``directions=1``) and the classical ``eps / (4 wb_res)`` for an isotropic hub
    moving in x and y alike (``directions=2``): a straight-line body mode is half a
    forward and half a backward whirl, so only half of it meets the regressive lag
    mode, and the coupling, hence the product needed, halves.
    """
    _, wb = resonance_speed(model)
    if wb <= 0:
        raise ModelError(f"pb0 must be < 1 (lag frequency below the body frequency at "
                         f"resonance), got {model.pb0:g}")
    if directions not in (1, 2):
        raise ModelError(f"directions must be 1 (x only) or 2 (isotropic x-y), got "
                         f"{directions!r}")
    return model.epsilon / ((8.0 if directions == 1 else 4.0) * wb)


def deutsch_nb(model: PaperForm) -> float:
    """Blade damping nb~ that Deutsch's criterion asks for at the model's n0~ > 0."""
    check_real("n0", model.n0, 0.0, low_open=True)
    return deutsch_product(model) / model.n0


@dataclass(frozen=True)
class DeutschBand:
    """The two-mode (Deutsch) approximation of the unstable band.

    ``unstable`` False (and ``low``, ``high`` NaN) when the two-mode model is
    stable at every speed; the object is then false in a boolean test. Unpacks
    as ``(low, high)``.
    """

    model: PaperForm
    low: float
    high: float
    unstable: bool

    def __bool__(self):
        return self.unstable

    def __iter__(self):
        return iter((self.low, self.high))

    def __getitem__(self, k):
        return (self.low, self.high)[k]

    def to_dict(self) -> dict:
        return {"low": self.low, "high": self.high, "unstable": self.unstable}


def deutsch_band(model: PaperForm) -> DeutschBand:
    """The two-mode approximation of the unstable band (:class:`DeutschBand`).

    Edges solve ``|d(w)| = (n0 + nb) sqrt(P(w) / (n0 nb) - 1)`` with
    ``d = w - omega_b(w) - 1`` and ``P = eps / (8 omega_b(w))``.
    """
    n0, nb = model.n0, model.nb
    w_res, _ = resonance_speed(model)

    def margin(w):
        wb = math.sqrt(float(model.omega_b2(w)))
        d = w - wb - 1.0
        if n0 * nb == 0:
            return 1.0
        return model.epsilon / (8.0 * wb) - n0 * nb * (1.0 + d * d / (n0 + nb) ** 2)

    if margin(w_res) <= 0:
        return DeutschBand(model=model, low=float("nan"), high=float("nan"), unstable=False)
    edges = []
    for far in (0.5 * w_res, 2.0 * w_res):         # the two-mode model's own range
        grid = np.linspace(w_res, far, 400)
        vals = np.array([margin(w) for w in grid])
        k = np.nonzero(vals <= 0)[0]
        edges.append(float(brentq(margin, grid[k[0] - 1], grid[k[0]], xtol=1e-13))
                     if k.size else float(far))
    lo, hi = edges
    return DeutschBand(model=model, low=float(lo), high=float(hi), unstable=True)


@dataclass(frozen=True)
class DeutschComparison:
    """Deutsch's closed form against the exact requirement over a parameter list.

    Attributes
    ----------
    epsilon, n0 : ndarray, shape (m,)
        The cases (the other parameters from ``base``).
    nb_deutsch : ndarray, shape (m,)
        ``eps / (8 wb_res n0)``.
    nb_exact : ndarray, shape (m,)
        Smallest nb~ with no unstable speed (peak of the neutral curve, Fig. 4);
        ``inf`` where no nb~ <= 2 stabilises (outside the light-damping regime).
    omega_exact : ndarray, shape (m,)
        Rotor speed of that peak.
    """

    base: PaperForm
    epsilon: np.ndarray
    n0: np.ndarray
    nb_deutsch: np.ndarray = field(repr=False)
    nb_exact: np.ndarray = field(repr=False)
    omega_exact: np.ndarray = field(repr=False)

    @property
    def relative_error(self) -> np.ndarray:
        """``(nb_deutsch - nb_exact) / nb_exact``."""
        return (self.nb_deutsch - self.nb_exact) / self.nb_exact

    def to_dict(self) -> dict:
        return {"base": self.base.to_dict(), "epsilon": self.epsilon.tolist(),
                "n0": self.n0.tolist(), "nb_deutsch": self.nb_deutsch.tolist(),
                "nb_exact": self.nb_exact.tolist(), "omega_exact": self.omega_exact.tolist(),
                "relative_error": self.relative_error.tolist()}


def deutsch_comparison(base: PaperForm, epsilons, n0s) -> DeutschComparison:
    """Tabulate Deutsch's nb~ against the exact requirement for pairs (eps, n0).

    The exact requirement is :func:`groundres.linear.neutral.required_blade_damping`
    on ``[omega_res / 2, 2 omega_res]`` (the neutral curve's peak, Eqs. 13-14).
    """
    eps = np.atleast_1d(np.asarray(epsilons, dtype=float))
    n0 = np.broadcast_to(np.atleast_1d(np.asarray(n0s, dtype=float)), eps.shape).copy()
    out = np.empty((3, eps.size))
    for k, (e, a) in enumerate(zip(eps, n0)):
        m = base.with_(epsilon=float(e), n0=float(a))
        w_res, _ = resonance_speed(m)
        out[0, k] = deutsch_nb(m)
        out[1, k], out[2, k] = required_blade_damping(m, 0.5 * w_res, 2.0 * w_res)
    return DeutschComparison(base=base, epsilon=eps, n0=n0, nb_deutsch=out[0],
                             nb_exact=out[1], omega_exact=out[2])
