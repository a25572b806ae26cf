"""Large-speed behaviour of the right solution branches (Fig. 12: X~ ~ 1/omega~).

Leading-order expansion of the curve of :mod:`groundres.nonlinear.polynomial_branches`,
``1 - a^2 = eps a^4 Re(D/Q)`` and ``c = eps a^3 Im(D/Q)`` (eliminated Eq. 27),
for omega~ -> infinity. With ``D/Q = (1/P + 1/M)/2``, ``P = D - iG`` (the
regressive lag operator, ``P = nu0^2 w^2 - (w - a)^2 + 2 i nb (a - w)`` at
``s = i a``, pb0 = 0) and ``M = D + iG``:

*Unstable (lower) branch.* ``a = k w`` with ``k`` fixed: ``Q ~ w^4 q(k)``,
``q = ((1+k)^2 - nu0^2)((1-k)^2 - nu0^2)``, ``D ~ w^2 d``, ``d = nu0^2 - 1 - k^2``.
The balance of the ``w^10`` terms gives

    q(k) + eps k^2 d(k) = 0,        k in (0, 1 - nu0),

and the ``w^5`` terms of ``Im(D conj Q)`` give a finite damping

    c_inf = -2 nb (eps k^2 + 2 d + 4) / (eps d),

so ``X~ = 3 pi (c - 2 n0) / (8 g a) ~ C / w`` with ``C = 3 pi (c_inf - 2 n0) / (8 g k)``:
the paper's ``X~ ~ 1/omega~``.

*Stable (upper) branch.* It hugs the regressive lag mode, ``Re P = O(1)``,
``a / w -> 1 - nu0``; then ``Im(1/P) ~ 1 / (2 nb nu0 w)`` so ``c ~ eps a^3 / (4 nb nu0 w)``
grows like w^2 and

    dX~/domega~ -> S = 3 pi eps (1 - nu0)^2 / (32 g nb nu0).

The lag spring pb0 enters only at higher order. ``g`` is the quadratic damper's
coefficient (1 in the paper).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..model.dampers import Quadratic
from ..errors import ModelError
from ..model.paper_form import PaperForm

__all__ = ["LargeSpeedAsymptotics", "large_speed_asymptotics"]


@dataclass(frozen=True)
class LargeSpeedAsymptotics:
    """Leading-order large-omega~ laws of the two right branches (module docstring).

    Attributes
    ----------
    unstable_ratio : float
        k = a~/omega~ on the unstable branch.
    unstable_damping : float
        Limit of the total equivalent damping c on it.
    unstable_constant : float
        C in X~ ~ C / omega~ (NaN if ``c_inf <= 2 n0``: no such branch).
    stable_ratio : float
        a~/omega~ on the stable branch, 1 - nu0.
    stable_slope : float
        S = lim dX~/domega~ on the stable branch.
    """

    unstable_ratio: float
    unstable_damping: float
    unstable_constant: float
    stable_ratio: float
    stable_slope: float

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


#: The former name of :class:`LargeSpeedAsymptotics`.


def _balance(k, eps, nu0):
    q = ((1 + k) ** 2 - nu0 ** 2) * ((1 - k) ** 2 - nu0 ** 2)
    return q + eps * k * k * (nu0 ** 2 - 1 - k * k)


def large_speed_asymptotics(model: PaperForm) -> LargeSpeedAsymptotics:
    """X~ ~ C/omega~ (unstable branch) and dX~/domega~ -> S (stable branch), Fig. 12.

    Requires the quadratic damper and 0 < nu0 < 1, nb > 0.
    """
    if not isinstance(model.damper, Quadratic):
        raise ModelError(f"damper must be the quadratic law for these asymptotics, "
                         f"got {model.damper.name}")
    eps, nu0, nb, g = model.epsilon, model.nu0, model.nb, model.damper.g
    if not 0 < nu0 < 1:
        raise ModelError(f"nu0 must be in (0, 1) for the asymptotics, got {nu0:g}")
    if nb <= 0:
        raise ModelError(f"nb must be in (0, inf) for the asymptotics, got {nb:g}")
    # _balance(0) = (1 - nu0^2)^2 > 0 and _balance(1 - nu0) = eps k^2 d < 0: one root
    k = brentq(_balance, 0.0, 1.0 - nu0, args=(eps, nu0), xtol=1e-15)
    d = nu0 ** 2 - 1 - k * k
    c_inf = -2 * nb * (eps * k * k + 2 * d + 4) / (eps * d)
    const = 3 * np.pi * (c_inf - 2 * model.n0) / (8 * g * k)
    slope = 3 * np.pi * eps * (1 - nu0) ** 2 / (32 * g * nb * nu0)
    return LargeSpeedAsymptotics(unstable_ratio=float(k), unstable_damping=float(c_inf),
                       unstable_constant=float(const) if const > 0 else float("nan"),
                       stable_ratio=1.0 - nu0, stable_slope=float(slope))
