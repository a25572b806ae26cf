"""Linear ground-resonance stability against rotor speed: roots, bands, the (omega~, nb~) map.

* :func:`eigenvalues`, :func:`max_real_part`: the six roots of the paper's
  characteristic polynomial ``Delta(s, 2 n0~)`` (Eqs. 7-9), equivalently the
  eigenvalues of :func:`groundres.model.state_matrix`;
* :func:`linear_response`: the Coleman diagram of any model with modes tracked
  by their shapes (:mod:`groundres.linear.modes`);
* :func:`unstable_bands`: the unstable rotor-speed bands ``[omega1, omega2]`` of
  Figs. 4 and 7 for any model: a grid only brackets the sign changes of the
  critical real part, Brent's method then finds each edge to ``xtol``;
* the stability map in the (omega~, nb~) plane of Fig. 7 (:func:`stability_map`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..validation import check_real, check_speeds
from ..numerics.intervals import Band, bands_of
from ..model.nondimensional import Rotorcraft
from ..model.multiblade import characteristic_poly
from .bands import UnstableBands
from .modes import ModalResponse, modal_response

#: The former name of :class:`~groundres.linear.modes.ModalResponse`.
LinearResponse = ModalResponse

__all__ = [
    "LinearResponse",
    "MODE_LABELS",
    "Band",
    "bands_of",
    "StabilityMap",
    "eigenvalues",
    "max_real_part",
    "linear_response",
    "unstable_bands",
    "stability_map",
]

#: The modes of the paper's coupled system (Eqs. 7-9): fuselage, regressive and
#: progressive lag (the general assembly adds the collective and differential lag).
MODE_LABELS = ("body", "regressive lag", "progressive lag")


def eigenvalues(model: Rotorcraft, omega: float) -> np.ndarray:
    """The six roots of ``Delta(s, 2 n0~)`` (Eqs. 7-9) at one speed, shape (6,).

    The roots of the characteristic polynomial are the eigenvalues of
    :func:`~groundres.model.multiblade.state_matrix` (``det M = 1 - epsilon``).
    """
    coeffs = characteristic_poly(model, omega)
    return np.roots(coeffs[::-1])


def max_real_part(model: Rotorcraft, omega: float) -> float:
    """Largest real part of the six roots at ``omega`` (the growth rate, 1/tau)."""
    return float(eigenvalues(model, omega).real.max())


def linear_response(model, omegas):
    """Eigenvalues against rotor speed with tracked modes (a Coleman diagram), any model.

    The multiblade eigenvalues of ``model`` (a Rotorcraft: Eqs. 7-9 in the general
    assembly, with the decoupled collective and differential lag modes; a
    GroundModel with n >= 3 identical blades), each column one mode followed by
    eigenvector continuity: :func:`groundres.linear.modes.modal_response`.
    ``omegas`` ascending.
    """
    if isinstance(model, Rotorcraft):
        model.require_isotropic("linear_response (multiblade Eqs. 7-9)")
    return modal_response(model, omegas)


def unstable_bands(model, lo: float, hi: float, *, n_grid: int | None = None,
                   xtol: float | None = None, noise: float | None = None) -> UnstableBands:
    """Unstable rotor-speed bands ``[omega1, omega2]`` in ``[lo, hi]``, of any model.

    A paper :class:`Rotorcraft` (identical blades) uses the roots of its
    characteristic polynomial (Eqs. 7-9); a :class:`~groundres.model.GroundModel`
    with n >= 3 identical blades the eigenvalues of its multiblade equations
    (defaults: 400 grid speeds, edges to 1e-12); a dissimilar or two-bladed one the
    Floquet exponents of its individual-blade equations (60 grid speeds, edges to
    1e-12 relative to the range). Speeds in the model's units (omega~, or rad/s).

    The edges are roots of the critical real part ``max Re s(omega~)`` found by
    Brent's method to ``xtol`` (default 1e-12) after a grid of ``n_grid`` speeds
    brackets them. A band touching ``lo`` or ``hi`` is flagged open there.
    Growth rates below ``noise / 2`` count as neutral (an undamped rotor has
    eigenvalues exactly on the imaginary axis, computed to round-off).

    Returns
    -------
    UnstableBands
        Ascending in omega~; empty if the rotor is stable on the whole range.
    """
    from ..model.ground import GroundModel

    if isinstance(model, GroundModel):
        if not model.has_multiblade_form:
            from .floquet import floquet_bands

            return floquet_bands(model, lo, hi, n_grid=n_grid or 60,
                                 xtol=xtol or 1e-12 * float(hi), noise=noise or 1e-11)
        from .modes import growth_rate

        def growth(w):
            return growth_rate(model, w)
    else:
        model.require_isotropic("unstable_bands (multiblade Eqs. 7-9)")

        def growth(w):
            return max_real_part(model, w)
    bands = bands_of(growth, lo, hi, n_grid=n_grid or 400, xtol=xtol or 1e-12,
                     noise=1e-12 if noise is None else noise)
    return UnstableBands(model=model, omega_range=(float(lo), float(hi)), bands=tuple(bands))


@dataclass(frozen=True)
class StabilityMap:
    """Critical real part on a grid of (omega~, nb~) (Fig. 7).

    ``growth[i, j]`` is ``max Re s`` at ``nb[i]``, ``omega[j]``; ``unstable`` is
    ``growth > 0``.
    """

    model: Rotorcraft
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


def stability_map(model: Rotorcraft, omegas, nbs) -> StabilityMap:
    """``max Re s`` of Eqs. (7)-(9) over the (omega~, nb~) plane (Fig. 7).

    Parameters
    ----------
    model : Rotorcraft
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
