"""Linear ground-resonance stability of the multiblade equations (7)-(9).

For identical blades (n >= 3) the constant-coefficient system (7)-(9) has six
eigenvalues at each rotor speed omega~: the eigenvalues of
:func:`groundres.multiblade.state_matrix`, equivalently the roots of
``Delta(s, 2 n0~)``. This module turns them into

* a Coleman diagram (:func:`linear_response`): modal frequency ``|Im s|``,
  damping ratio ``-Re s / |s|`` and the critical (largest real part) root at
  every speed, each root labelled *body*, *regressive lag* or *progressive lag*;
* the unstable rotor-speed bands ``[omega1, omega2]`` of Figs. 4 and 7
  (:func:`unstable_bands`): a grid only brackets the sign changes of the
  critical real part, Brent's method then finds each edge to ``xtol``;
* the stability map in the (omega~, nb~) plane of Fig. 7 (:func:`stability_map`).

Mode labels follow the roots continuously from the uncoupled system
(``epsilon -> 0``): the body pair solves ``s^2 + 2 n0 s + 1 = 0`` and the lag
pairs solve ``(D + iG)(D - iG) = 0`` (see :mod:`groundres.multiblade`), whose
roots are ``-nb + i (+-omega~ +- omega_bd)`` with
``omega_bd^2 = omega_b~^2 - nb~^2``: progressive ``omega~ + omega_bd``,
regressive ``|omega~ - omega_bd|`` in the fixed frame. The coupled roots are
assigned to the uncoupled ones by minimum total distance.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..status import Status
from ..validation import check_real, check_speeds
from ..numerics.intervals import Band, bands_of
from ..model.rotorcraft import Rotorcraft
from ..model.multiblade import characteristic_poly

__all__ = [
    "UnstableBands",
    "MODE_LABELS",
    "LinearResponse",
    "Band",
    "bands_of",
    "StabilityMap",
    "eigenvalues",
    "max_real_part",
    "linear_response",
    "unstable_bands",
    "stability_map",
]

#: Labels of the six roots, in the column order of :attr:`LinearResponse.labels`.
MODE_LABELS = ("body", "regressive lag", "progressive lag")


def eigenvalues(model: Rotorcraft, omega: float) -> np.ndarray:
    """The six roots of ``Delta(s, 2 n0~)`` (Eqs. 7-9) at one speed, shape (6,).

    The roots of the characteristic polynomial are the eigenvalues of
    :func:`~groundres.multiblade.state_matrix` (``det M = 1 - epsilon``).
    """
    coeffs = characteristic_poly(model, omega)
    return np.roots(coeffs[::-1])


def max_real_part(model: Rotorcraft, omega: float) -> float:
    """Largest real part of the six roots at ``omega`` (the growth rate, 1/tau)."""
    return float(eigenvalues(model, omega).real.max())


def _uncoupled_roots(model: Rotorcraft, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """Roots of the epsilon = 0 system and their label index (0 body, 1 reg, 2 prog)."""
    body = np.roots([1.0, 2.0 * model.n0, 1.0])
    wbd = np.sqrt(complex(float(model.omega_b2(omega)) - model.nb ** 2))
    # -nb + i(w +- wbd) and conjugates; wbd may be imaginary (overdamped lag)
    prog = -model.nb + 1j * (omega + wbd)
    reg = -model.nb + 1j * (omega - wbd)
    refs = np.array([body[0], body[1], prog, np.conj(prog), reg, np.conj(reg)])
    return refs, np.array([0, 0, 2, 2, 1, 1])


def _labelled_roots(model: Rotorcraft, omega: float):
    roots = eigenvalues(model, omega)
    refs, kinds = _uncoupled_roots(model, omega)
    upper = roots[roots.imag > 1e-12 * (1.0 + np.abs(roots))]
    out = np.empty(6, dtype=complex)
    if upper.size == 3:
        # three oscillatory pairs: match the upper roots, their conjugates follow
        ref_up = np.where(refs[0::2].imag >= refs[1::2].imag, refs[0::2], refs[1::2])
        rows, cols = linear_sum_assignment(np.abs(upper[:, None] - ref_up[None, :]))
        out[2 * cols] = upper[rows]
        out[2 * cols + 1] = np.conj(upper[rows])
    else:                      # overdamped roots on the real axis: match all six
        rows, cols = linear_sum_assignment(np.abs(roots[:, None] - refs[None, :]))
        out[cols] = roots[rows]
        for j in (0, 2, 4):    # keep the upper-half-plane member first in each pair
            if out[j].imag < out[j + 1].imag:
                out[j], out[j + 1] = out[j + 1], out[j]
    return out, kinds.copy()


@dataclass(frozen=True)
class LinearResponse:
    """Eigen data of Eqs. (7)-(9) against rotor speed (a Coleman diagram).

    Attributes
    ----------
    model : Rotorcraft
        The model (identical blades).
    omega : ndarray, shape (m,)
        Nondimensional rotor speeds omega~.
    eigenvalues : ndarray of complex, shape (m, 6)
        Roots in pairs: columns (0, 1) body, (2, 3) progressive lag,
        (4, 5) regressive lag; in each pair the upper-half-plane root first.
    labels : ndarray of int, shape (m, 6)
        Index into :data:`MODE_LABELS` for each column.
    """

    model: Rotorcraft
    omega: np.ndarray
    eigenvalues: np.ndarray = field(repr=False)
    labels: np.ndarray = field(repr=False)

    @property
    def frequency(self) -> np.ndarray:
        """Modal frequency ``|Im s|`` in the fixed frame, shape (m, 6)."""
        return np.abs(self.eigenvalues.imag)

    @property
    def growth_rate(self) -> np.ndarray:
        """``Re s`` (positive: unstable), shape (m, 6)."""
        return self.eigenvalues.real

    @property
    def damping_ratio(self) -> np.ndarray:
        """``-Re s / |s|``, shape (m, 6)."""
        mag = np.abs(self.eigenvalues)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(mag > 0, -self.eigenvalues.real / mag, np.nan)

    @property
    def critical(self) -> np.ndarray:
        """Root with the largest real part at each speed, shape (m,) complex."""
        idx = np.argmax(self.eigenvalues.real + 1e-14 * self.eigenvalues.imag, axis=1)
        return self.eigenvalues[np.arange(self.omega.size), idx]

    @property
    def critical_label(self) -> list[str]:
        """Label of the critical root at each speed."""
        idx = np.argmax(self.eigenvalues.real + 1e-14 * self.eigenvalues.imag, axis=1)
        return [MODE_LABELS[self.labels[i, j]] for i, j in enumerate(idx)]

    @property
    def unstable(self) -> np.ndarray:
        """Boolean (m,): some root has a positive real part."""
        return self.critical.real > 0

    def to_dict(self) -> dict:
        """Plain-JSON data: per speed, the upper roots of each mode and the critical root."""
        upper = self.eigenvalues[:, [0, 4, 2]]
        crit = self.critical
        return {
            "model": self.model.to_dict(),
            "omega": self.omega.tolist(),
            "modes": list(MODE_LABELS),
            "real": upper.real.tolist(),
            "frequency": np.abs(upper.imag).tolist(),
            "damping_ratio": self.damping_ratio[:, [0, 4, 2]].tolist(),
            "critical_real": crit.real.tolist(),
            "critical_frequency": np.abs(crit.imag).tolist(),
            "critical_mode": self.critical_label,
        }

    def to_dataframe(self):
        """Long-form pandas DataFrame: one row per (speed, root)."""
        import pandas as pd

        m = self.omega.size
        return pd.DataFrame({
            "omega": np.repeat(self.omega, 6),
            "mode": [MODE_LABELS[k] for k in self.labels.ravel()],
            "real": self.eigenvalues.real.ravel(),
            "imag": self.eigenvalues.imag.ravel(),
            "frequency": self.frequency.ravel(),
            "damping_ratio": self.damping_ratio.ravel(),
            "root": np.tile(np.arange(6), m),
        })


def linear_response(model: Rotorcraft, omegas) -> LinearResponse:
    """Eigenvalues, modal frequencies and damping of Eqs. (7)-(9) against speed.

    Parameters
    ----------
    model : Rotorcraft
        Identical blades (the multiblade transform, Eqs. 3-4, needs them).
    omegas : array_like, shape (m,) or scalar
        Nondimensional rotor speeds omega~ > 0.

    Returns
    -------
    LinearResponse
    """
    model.require_isotropic("linear_response (multiblade Eqs. 7-9)")
    omega = check_speeds("omega", omegas)
    eig = np.empty((omega.size, 6), dtype=complex)
    lab = np.empty((omega.size, 6), dtype=int)
    for i, w in enumerate(omega):
        eig[i], lab[i] = _labelled_roots(model, float(w))
    return LinearResponse(model=model, omega=omega, eigenvalues=eig, labels=lab)


@dataclass(frozen=True)
class UnstableBands:
    """The unstable rotor-speed bands of a model over ``omega_range`` (a sequence of Band).

    Iterating, indexing and ``len`` act on ``bands`` (ascending in omega~), so the
    result reads like the list of bands it holds. ``method`` is ``"multiblade"``
    (eigenvalues of Eqs. 7-9) or ``"floquet"`` (Floquet exponents of Eqs. 1-2).
    """

    model: Rotorcraft
    omega_range: tuple
    bands: tuple
    method: str = "multiblade"
    success: bool = True
    status: Status = Status.SUCCESS
    message: str = ""

    def __iter__(self):
        return iter(self.bands)

    def __len__(self):
        return len(self.bands)

    def __getitem__(self, k):
        return self.bands[k]

    def __eq__(self, other):
        if isinstance(other, (list, tuple)):        # reads like the list of its bands
            return list(self.bands) == list(other)
        if not isinstance(other, UnstableBands):
            return NotImplemented
        return (self.omega_range, self.bands, self.method) == (other.omega_range, other.bands,
                                                              other.method)

    __hash__ = None

    def as_lists(self) -> list:
        """``[[low, high], ...]``."""
        return [b.as_list() for b in self.bands]

    def to_dict(self) -> dict:
        return {"omega_range": list(self.omega_range), "method": self.method,
                "bands": [b.to_dict() for b in self.bands], "success": self.success,
                "status": self.status.code, "message": self.message}


def unstable_bands(model: Rotorcraft, lo: float, hi: float, *, n_grid: int = 400,
                   xtol: float = 1e-12, noise: float = 1e-12) -> UnstableBands:
    """Unstable rotor-speed bands ``[omega1, omega2]`` of Eqs. (7)-(9) in ``[lo, hi]``.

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
    model.require_isotropic("unstable_bands (multiblade Eqs. 7-9)")
    bands = bands_of(lambda w: max_real_part(model, w), lo, hi, n_grid=n_grid, xtol=xtol,
                     noise=noise)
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
