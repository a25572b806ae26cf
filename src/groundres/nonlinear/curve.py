"""The limit-cycle curve H(a~, omega~) = 0 in closed form (Eqs. 22, 23, 27 with Eq. 24).

Writing ``D = s^2 + 2 nb s + ws2`` and ``G = 2 w (s + nb)`` at ``s = i a``
(:mod:`groundres.model.multiblade`), ``Q = D^2 + G^2`` and eliminating the fuselage
damping ``c`` from ``Delta = (s^2 + c s + 1) Q - eps s^4 D = 0`` gives::

    H(a, w) = (1 - a^2) |Q|^2 - eps a^4 Re(D conj Q) = 0     (= -h of lco, exactly)
    c(a, w) = eps a^3 Im(D / Q),     X~ = 3 pi (c - 2 n0~) / (8 a~)   (Eq. 24)

``H`` depends on (eps, nu0, pb0, nb) but not on n0. It is evaluated in real
arithmetic so that complex-step derivatives (Squire and Trapp 1998) are exact.
"""

from __future__ import annotations

import numpy as np

from ..model.paper_form import PaperForm

__all__ = ["curve_value", "curve_scale", "curve_damping", "amplitude_on_curve",
           "curve_residual"]

_CS = 1e-30     # complex-step size


def curve_value(a, omega, nb, epsilon, nu0, pb0=0.0):
    """``H(a, omega)`` (module docstring); real arithmetic only, complex-step safe."""
    ws2 = pb0 * pb0 + omega * omega * (nu0 * nu0 - 1.0)
    dr, di = ws2 - a * a, 2.0 * nb * a
    gr, gi = 2.0 * omega * nb, 2.0 * omega * a
    qr = dr * dr - di * di + gr * gr - gi * gi
    qi = 2.0 * (dr * di + gr * gi)
    return (1.0 - a * a) * (qr * qr + qi * qi) - epsilon * a ** 4 * (dr * qr + di * qi)


def curve_scale(a, omega):
    """Positive weight ``(1 + a^2)(1 + a^2 + w^2)^4`` making ``H`` O(1) (same zero set)."""
    return (1.0 + a * a) * (1.0 + a * a + omega * omega) ** 4


def curve_damping(a, omega, nb, epsilon, nu0, pb0=0.0):
    """Total equivalent fuselage damping ``c = eps a^3 Im(D/Q)`` on the curve (Eq. 27)."""
    ws2 = pb0 * pb0 + omega * omega * (nu0 * nu0 - 1.0)
    dr, di = ws2 - a * a, 2.0 * nb * a
    gr, gi = 2.0 * omega * nb, 2.0 * omega * a
    qr = dr * dr - di * di + gr * gr - gi * gi
    qi = 2.0 * (dr * di + gr * gi)
    return epsilon * a ** 3 * (di * qr - dr * qi) / (qr * qr + qi * qi)


def _params(model: PaperForm):
    model.require_isotropic("the limit-cycle curve")
    return model.nb, model.epsilon, model.nu0, model.pb0


def amplitude_on_curve(model: PaperForm, a, omega):
    """``X~`` at curve points (NaN where ``c <= 2 n0~``: no limit cycle), Eq. (24)."""
    c = curve_damping(np.asarray(a, float), np.asarray(omega, float), *_params(model))
    out = np.full(np.shape(c), np.nan)
    flat_c, flat_a, flat = np.ravel(c), np.ravel(np.broadcast_to(a, np.shape(c))), out.ravel()
    for k, (ck, ak) in enumerate(zip(flat_c, flat_a)):
        v = model.damper.velocity_amplitudes(float(ck) - 2.0 * model.n0)
        if v.size == 1:
            flat[k] = v[0] / ak
    return out


def curve_residual(model):
    """``(residual, jacobian)`` of the scaled curve in ``u = (a~, omega~)`` for continuation."""
    nb, eps, nu0, pb0 = _params(model)

    def hn(a, w):
        return curve_value(a, w, nb, eps, nu0, pb0) / curve_scale(a, w)

    def residual(u):
        return np.array([hn(u[0], u[1])])

    def jacobian(u):
        return np.array([[hn(u[0] + 1j * _CS, u[1]).imag / _CS,
                          hn(u[0], u[1] + 1j * _CS).imag / _CS]])
    return residual, jacobian
