"""The paper's linear route: the roots of its characteristic polynomial, its bands, the (omega~, nb~) map.

* :func:`eigenvalues`, :func:`max_real_part`: the six roots of the paper's
  characteristic polynomial ``Delta(s, 2 n0~)`` (Eqs. 7-9), equivalently the
  eigenvalues of :func:`groundres.model.state_matrix`;
* :func:`paper_bands`: the unstable rotor-speed bands ``[omega1, omega2]`` of
  Figs. 4 and 7 from those roots (the ``"polynomial"`` method of
  :func:`groundres.linear.bands.unstable_bands`);
* the stability map in the (omega~, nb~) plane of Fig. 7 (:func:`stability_map`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..validation import check_real, check_speeds
from ..numerics.intervals import Band, bands_of
from ..model.paper_form import PaperForm
from ..model.multiblade import characteristic_poly

__all__ = ["MODE_LABELS", "StabilityMap", "eigenvalues", "max_real_part", "paper_bands",
           "stability_map"]

#: The modes of the paper's coupled system (Eqs. 7-9): fuselage, regressive and
#: progressive lag (the general assembly adds the collective and differential lag).
MODE_LABELS = ("body", "regressive lag", "progressive lag")


def eigenvalues(model: PaperForm, omega: float) -> np.ndarray:
    """The six roots of ``Delta(s, 2 n0~)`` (Eqs. 7-9) at one speed, shape (6,).

    The roots of the characteristic polynomial are the eigenvalues of
    :func:`~groundres.model.multiblade.state_matrix` (``det M = 1 - epsilon``).
    """
    coeffs = characteristic_poly(model, omega)
    return np.roots(coeffs[::-1])


def max_real_part(model: PaperForm, omega: float) -> float:
    """Largest real part of the six roots at ``omega`` (the growth rate, 1/tau)."""
    return float(eigenvalues(model, omega).real.max())


def paper_bands(model: PaperForm, lo: float, hi: float, *, n_grid: int | None = None,
                xtol: float | None = None, noise: float | None = None,
                scale: float = 1.0) -> list:
    """Unstable bands ``[omega1, omega2]`` of the paper's Eqs. (7)-(9) in ``[lo, hi]`` (omega~).

    The edges are roots of ``max Re s(omega~)`` of the characteristic polynomial found
    by Brent's method to ``xtol`` (default 1e-12) after ``n_grid`` speeds (400) bracket
    them; ``scale`` (p0) turns the bands into the model's speed unit.
    """
    model.require_isotropic("unstable_bands (multiblade Eqs. 7-9)")
    bands = bands_of(lambda w: max_real_part(model, w), lo, hi, n_grid=n_grid or 400,
                     xtol=xtol or 1e-12, noise=1e-12 if noise is None else noise)
    if scale == 1.0:
        return bands
    return [Band(b.low * scale, b.high * scale, b.open_low, b.open_high,
                 b.peak_growth * scale, b.peak_speed * scale) for b in bands]


@dataclass(frozen=True)
class StabilityMap:
    """Critical real part on a grid of (omega~, nb~) (Fig. 7).

    ``growth[i, j]`` is ``max Re s`` at ``nb[i]``, ``omega[j]``; ``unstable`` is
    ``growth > 0``.
    """

    model: PaperForm
    omega: np.ndarray
    nb: np.ndarray
    growth: np.ndarray = field(repr=False)

    @property
    def unstable(self) -> np.ndarray:
        return self.growth > 0

    def to_dict(self) -> dict:
        return {"model": self.model.to_dict(), "omega": self.omega.tolist(),
                "nb": self.nb.tolist(), "growth": self.growth.tolist(),
                "unstable": self.unstable.tolist()}

    def to_dataarray(self):
        """The map as an ``xarray.DataArray`` with dims ("nb", "omega")."""
        import xarray as xr

        return xr.DataArray(self.growth, dims=("nb", "omega"),
                            coords={"nb": self.nb, "omega": self.omega},
                            name="growth_rate", attrs={"model": str(self.model.to_dict())})


def stability_map(model: PaperForm, omegas, nbs) -> StabilityMap:
    """``max Re s`` of Eqs. (7)-(9) over the (omega~, nb~) plane (Fig. 7).

    Parameters
    ----------
    model : PaperForm
        Everything but ``nb`` is taken from it.
    omegas : array_like, shape (m,)
        Rotor speeds omega~ > 0.
    nbs : array_like, shape (k,)
        Blade dampings nb~ >= 0.
    """
    model.require_isotropic("stability_map (multiblade Eqs. 7-9)")
    omega = check_speeds("omega", omegas)
    nb = np.atleast_1d(np.asarray(nbs, dtype=float))
    for k, v in enumerate(nb):
        check_real(f"nb[{k}]", v, 0.0)
    growth = np.empty((nb.size, omega.size))
    for i, b in enumerate(nb):
        m = model.with_(nb=float(b), blade_damping=None)
        growth[i] = [max_real_part(m, float(w)) for w in omega]
    return StabilityMap(model=model, omega=omega, nb=nb, growth=growth)
