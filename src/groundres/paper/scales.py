"""Dimensional scales of the paper's "typical" helicopter, inferred from its ranges.

Tongue (1984) gives no dimensional data, only ranges of the response "for
typical dimensional values": for nb~ = 0.20 the fuselage moves 0 to 1.3 cm and
the blades lag 0 to 2 deg; for nb~ = 0.02, 0 to 0.3 m and 0 to 360 deg. With the
scalings of Eqs. (21)-(23), ``x = x~ / gamma`` and ``xi = xi~ / kappa``
(``kappa = gamma S / M``), the nb~ = 0.20 pair fixes the two unknown scales:

    gamma = max X~(nb 0.20) / 1.3 cm,     kappa = max lag(kappa = 1)(nb 0.20) / 2 deg,

where the maxima run over the limit cycles of Fig. 9's speed range (taken as
omega~ <= 3, the range of the paper's Fig. 9 as reproduced here). The nb~ = 0.02
pair is then a check, not a fit. Measured with the shipped set
(:func:`infer_scales`): gamma = 11.5 1/m, kappa = 0.461, so S/M = kappa/gamma =
0.040 m; the check gives 0.32 m (paper 0.3 m, +8 %) and 762 deg (paper 360 deg,
a factor 2.1: the paper's figure, like ours, is far outside the small-angle
model there, and it may quote a different lag measure). Hammond's (1974)
helicopter has S/M = 0.034 m and, with the hydraulic coefficient shipped with it
(1e5 N s^2/m^2), gamma = 11.9 1/m and kappa = 0.409: the inferred scales are
those of a real helicopter. ``TONGUE1984.kappa`` is the inferred 0.46.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..nonlinear.polynomial import lag_amplitude, polynomial_response
from ..model.paper_form import PaperForm

__all__ = ["PAPER_RANGES", "DimensionalScales", "infer_scales", "peak_response"]

#: The paper's dimensional ranges: nb~ -> (fuselage metres, blade lag degrees).
PAPER_RANGES = {0.20: (0.013, 2.0), 0.02: (0.3, 360.0)}


@dataclass(frozen=True)
class DimensionalScales:
    """Inferred ``gamma`` (1/m) and ``kappa``, with the check on the nb~ = 0.02 ranges."""

    gamma: float
    kappa: float
    s_over_m: float
    omega_max: float
    check_x_m: float
    check_lag_deg: float

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def peak_response(model: PaperForm, nb: float, omega_max: float = 3.0,
                  count: int = 600) -> tuple[float, float]:
    """Largest X~ and largest blade lag (rad, at kappa = 1) over the limit cycles.

    Parameters
    ----------
    model : PaperForm
        The nondimensional set; ``nb`` replaces its blade damping.
    omega_max : float
        Upper end of the speed range (from omega~ = 0.5); ``count`` speeds.
    """
    m = model.with_(nb=nb, kappa=1.0)
    resp = polynomial_response(m, np.linspace(0.5, omega_max, count))
    if resp.amplitude.size == 0:
        return 0.0, 0.0
    lag = lag_amplitude(m, resp.mode)
    return float(resp.amplitude.max()), float(np.max(lag))


def infer_scales(model: PaperForm, omega_max: float = 3.0) -> DimensionalScales:
    """gamma and kappa from the nb~ = 0.20 ranges; the nb~ = 0.02 ranges as the check."""
    x_m, lag_deg = PAPER_RANGES[0.20]
    x20, lag20 = peak_response(model, 0.20, omega_max)
    gamma = x20 / x_m
    kappa = lag20 / np.radians(lag_deg)
    x02, lag02 = peak_response(model, 0.02, omega_max)
    return DimensionalScales(gamma=float(gamma), kappa=float(kappa),
                             s_over_m=float(kappa / gamma), omega_max=float(omega_max),
                             check_x_m=float(x02 / gamma),
                             check_lag_deg=float(np.degrees(lag02 / kappa)))
