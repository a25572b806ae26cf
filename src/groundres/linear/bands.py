"""Where is a model linearly unstable: the unstable rotor-speed bands, by one function for every model.

:func:`unstable_bands` takes any model and chooses its method from it (``method="auto"``):
the eigenvalues of the multiblade equations for identical blades (n >= 3), the Floquet
exponents of the individual-blade equations otherwise (dissimilar blades, a failed
damper, two blades); the paper's characteristic polynomial (Eqs. 7-9) is a third,
equivalent method for a model of the paper's form. Each band edge is a root of the
growth rate found by Brent's method after a grid brackets it
(:func:`groundres.numerics.intervals.bands_of`); the three methods agree to ~1e-11
(``tests/linear``). :func:`growth_rate` is the largest real part at one speed, by the
same choice.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model.ground import as_model, model_range, model_speeds
from ..numerics.intervals import bands_of
from ..status import Items, Outcome, Status
from ..validation import MAX_GRID, check_count, check_real, check_text
from .modes import NOISE

__all__ = ["UnstableBands", "unstable_bands", "growth_rate", "linear_response", "METHODS",
           "method_for"]

#: the linear methods
METHODS = ("multiblade", "floquet", "polynomial")


@dataclass(frozen=True)
class UnstableBands(Items, Outcome):
    """The unstable rotor-speed bands of a model over ``speed_range``.

    ``bands`` is a sequence of :class:`~groundres.numerics.intervals.Band`, each the pair
    ``(low, high)`` in the model's speed unit (rad/s, or omega~), ascending, with its
    open-end flags and peak growth rate; iterating, indexing and ``len`` act on it.
    ``method`` is ``"multiblade"``, ``"floquet"`` or ``"polynomial"``.
    """

    items = "bands"                # the parts (status.Items)

    model: object
    speed_range: tuple
    bands: tuple
    method: str = "multiblade"
    status: Status = Status.SUCCESS


    def __eq__(self, other):
        if isinstance(other, (list, tuple)):        # reads like the list of its bands
            return list(self.bands) == list(other)
        if not isinstance(other, UnstableBands):
            return NotImplemented
        return (self.speed_range, self.bands, self.method) == (other.speed_range,
                                                              other.bands, other.method)

    __hash__ = None

    def as_lists(self) -> list:
        """``[[low, high], ...]``."""
        return [b.as_list() for b in self.bands]

    def to_dict(self) -> dict:
        return {"speed_range": list(self.speed_range), "method": self.method,
                "bands": [b.to_dict() for b in self.bands], "success": self.success,
                "status": self.status.code, "message": self.message}


def method_for(model, method: str = "auto") -> str:
    """The linear method ``method`` resolves to for ``model`` (ModelError if it cannot apply)."""
    g = as_model(model)
    check_text("method", method)
    if method == "auto":
        return "multiblade" if g.has_multiblade_form else "floquet"
    if method not in METHODS:
        raise ModelError(f"method must be 'auto' or one of {', '.join(METHODS)}, got "
                         f"{method!r}")
    if method == "multiblade" and not g.has_multiblade_form:
        raise ModelError(f"the multiblade method needs n >= 3 identical blades; "
                         f"{g.name!r} has {g.n_blades} "
                         f"{'identical' if g.is_identical else 'dissimilar'} blades (use "
                         f"method='floquet')")
    if method == "polynomial":
        p = g.paper
        if p is None or not p.is_isotropic or p.n_blades < 3:
            raise ModelError(f"the polynomial method needs the paper's form with identical "
                             f"blades (n >= 3); {g.name!r} has none (use 'auto')")
    return method


def growth_rate(model, speed: float, *, method: str = "auto") -> float:
    """The largest real part of the model's linear roots at one speed (1/s, or 1/tau).


    For the Floquet method, the largest real part of the characteristic exponents.
    """
    g = as_model(model)
    method = method_for(g, method)
    w = check_real("speed", speed, 0.0, low_open=True)
    if method == "multiblade":
        from .modes import growth_rate as multiblade_growth

        return multiblade_growth(g, w)
    if method == "floquet":
        from .floquet import floquet_max_real

        return floquet_max_real(g, w)
    from .eigen import max_real_part

    return max_real_part(g.paper, w / g.scales.speed) * g.scales.speed


def unstable_bands(model, lo: float | None = None, hi: float | None = None, *, rpm=None,
                   method: str = "auto", n_grid: int | None = None, xtol: float | None = None,
                   noise: float | None = None) -> UnstableBands:
    """The unstable rotor-speed bands of ``model`` on ``[lo, hi]`` (module docstring).

    Parameters
    ----------
    model : GroundModel
        Any model (its nonlinear elements enter by their small-motion damping).
    lo, hi : float, optional
        Speed range in the model's unit; default ``model.speed_range``.
    rpm : (float, float), optional
        Instead of ``lo, hi``, the range in rpm (a model in SI units).
    method : {"auto", "multiblade", "floquet", "polynomial"}
    n_grid : int, optional
        Grid speeds that bracket the edges (400 multiblade or polynomial, 60 Floquet).
    xtol : float, optional
        Edge tolerance (1e-12; 1e-12 relative to ``hi`` for Floquet).
    noise : float, optional
        Growth rates below ``noise / 2`` count as neutral (an undamped rotor has
        roots on the imaginary axis to round-off).

    Returns
    -------
    UnstableBands
        Ascending; empty when the model is stable on the whole range.
    """
    g = as_model(model)
    lo, hi = model_range(g, lo, hi, rpm)
    method = method_for(g, method)
    n_grid = None if n_grid is None else check_count("n_grid", n_grid, 3, MAX_GRID)
    xtol = None if xtol is None else check_real("xtol", xtol, 0.0, low_open=True)
    noise = None if noise is None else check_real("noise", noise, 0.0)
    if method == "floquet":
        from .floquet import floquet_max_real

        bands = bands_of(lambda w: floquet_max_real(g, w), lo, hi, n_grid=n_grid or 60,
                         xtol=xtol or 1e-12 * hi, noise=NOISE[method] if noise is None else noise)
    elif method == "multiblade":
        from .modes import growth_rate as multiblade_growth

        bands = bands_of(lambda w: multiblade_growth(g, w), lo, hi, n_grid=n_grid or 400,
                         xtol=xtol or 1e-12, noise=NOISE[method] if noise is None else noise)
    else:
        from .eigen import paper_bands

        bands = paper_bands(g.paper, lo / g.scales.speed, hi / g.scales.speed,
                            n_grid=n_grid, xtol=xtol, noise=noise, scale=g.scales.speed)
    return UnstableBands(model=g, speed_range=(lo, hi), bands=tuple(bands), method=method)


def linear_response(model, speeds=None, *, rpm=None, method: str = "auto"):
    """The linear roots of ``model`` against rotor speed (a Coleman diagram), any model.

    ``"multiblade"`` (identical blades, n >= 3): the eigenvalues of the multiblade
    equations, each mode tracked by its shape (:func:`groundres.linear.modes.modal_response`);
    ``"floquet"``: the characteristic exponents of the individual-blade equations
    (:func:`groundres.linear.floquet_modes.floquet_response`). ``speeds`` ascending, in the
    model's unit (or ``rpm`` for an SI model). Returns a
    :class:`~groundres.linear.modes.LinearResponse`.
    """
    g = as_model(model)
    given = speeds if rpm is None else rpm
    speeds = model_speeds(g, speeds, rpm, name="speeds")
    if np.any(np.diff(speeds) <= 0):
        raise ModelError(f"{'speeds' if rpm is None else 'rpm'} must be strictly ascending "
                         f"(the modes are followed from one speed to the next), got "
                         f"{np.asarray(given, dtype=float).tolist()}"[:300])
    method = method_for(g, method)
    if method == "floquet":
        from .floquet_modes import floquet_response

        return floquet_response(g, speeds)
    from .modes import modal_response

    return modal_response(g, speeds)
