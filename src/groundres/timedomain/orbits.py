"""Exact periodic orbits of the nonlinear multiblade equations (21)-(23), by shooting.

The describing function (Eqs. 24, 27; :mod:`groundres.nonlinear.polynomial`) replaces ``x~'|x~'|``
by ``(8 / 3 pi) a~ X~ x~'``. Here the limit cycle of the *unapproximated*
equations (21)-(23) is solved instead: in first-order form, with
``y = (x~, eta~, phi~, x~', eta~', phi~')``,

    y' = A(omega~) y + g F(x~'),      g = -(0, 0, 0, M^-1 e_1),

where ``A`` is the linear state matrix of Eqs. (7)-(9) (fuselage damping 2 n0~)
and ``F`` the damper law (``v|v|`` for Eq. 21). The orbit is found by single
shooting (:mod:`groundres.numerics.shooting`) seeded from the describing-function cycle
(phase condition ``x~'(0) = 0``: the cycle starts at a fuselage extreme, as the
DF shape ``Re(mode e^{i a tau})`` does), continued in omega~ with
:func:`groundres.numerics.continuation.pseudo_arclength`, and its true stability comes
from the Floquet multipliers of the monodromy matrix (the trivial multiplier 1
excluded).

Only the multiblade equations are shot. The individual-blade equations (A1)
are periodic in time with the rotor period; their response to a whirling limit
cycle of frequency a~ is quasi-periodic unless ``a~ / omega~`` is rational, so
it has no isolated periodic orbit to shoot for (see ``docs/periodic_orbits.md``).
With the blade equations linearised, the multiblade transform is exact for
n >= 3 blades, so the orbits here are also those of the individual blades.
"""

from __future__ import annotations

import math

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from scipy.integrate import solve_ivp

from ..validation import check_real
from ..model.dampers import Quadratic
from ..errors import ModelError
from ..nonlinear.polynomial import PolynomialCycle, polynomial_cycles
from ..model.paper_form import PaperForm
from ..model.multiblade import mck, state_matrix
from ..numerics.shooting import floquet_split, solve_orbit, variational_flow
from ..status import Status

__all__ = ["PeriodicOrbit", "periodic_orbit", "orbit_from_seed", "df_seed", "ShootingSeed",
           "mbc_vector_field", "orbit_harmonics", "STABILITY_MARGIN"]

#: A non-trivial multiplier counts as unstable when ``|mu| > 1 + STABILITY_MARGIN``
#: (the multipliers are computed to about 1e-8 from an rtol 1e-11 monodromy).
STABILITY_MARGIN = 1e-7

_PHASE_INDEX = 3          # x~'(0) = 0


@dataclass(frozen=True)
class PeriodicOrbit:
    """A periodic orbit of Eqs. (21)-(23) at one rotor speed.

    Attributes
    ----------
    omega : float
        Nondimensional rotor speed omega~.
    period : float
        Period in nondimensional time tau.
    frequency : float
        ``2 pi / period`` (comparable with the DF frequency a~).
    amplitude : float
        First-harmonic amplitude of x~ (the DF's X~ is this quantity).
    max_abs_x : float
        ``max |x~(tau)|`` over the orbit.
    half_peak_to_peak : float
        ``(max x~ - min x~) / 2`` over the orbit: what ``simulate`` reports as
        the amplitude (the first harmonic differs by the higher harmonics).
    harmonics : ndarray, shape (6,)
        Amplitudes of harmonics 0 (mean) .. 5 of x~.
    y0 : ndarray, shape (6,)
        State at tau = 0 (where x~' = 0).
    multipliers : ndarray of complex, shape (5,)
        Non-trivial Floquet multipliers, by decreasing modulus.
    trivial_multiplier : complex
        The multiplier identified as the phase shift (1 in exact arithmetic).
    stable : bool
        All non-trivial ``|mu| < 1 + STABILITY_MARGIN``; meaningful only when
        ``success`` (otherwise it describes the last Newton iterate).
    status : Status
        Newton's outcome on the shooting equations (``CONVERGED``, or the failure:
        ``STALLED``, ``MAX_ITERATIONS``, ... ; ``NOT_APPLICABLE`` for a seed too
        large to shoot).
    success : bool
        ``status.success``: Newton converged (residual below tolerance). False,
        with the reason in ``message``, e.g. where the DF predicts a cycle the
        exact equations do not have (tongue1984 at omega~ = 3.1).
    message : str
        Solver message (more specific than ``status.message``).
    """

    omega: float
    period: float
    frequency: float
    amplitude: float
    max_abs_x: float
    harmonics: np.ndarray = field(repr=False)
    y0: np.ndarray = field(repr=False)
    multipliers: np.ndarray = field(repr=False)
    trivial_multiplier: complex
    stable: bool
    status: Status
    message: str
    residual_norm: float = 0.0
    half_peak_to_peak: float = math.nan

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def max_multiplier(self) -> float:
        """Largest modulus of the non-trivial multipliers."""
        return float(np.abs(self.multipliers).max())

    def to_dict(self) -> dict:
        return {"omega": self.omega, "period": self.period, "frequency": self.frequency,
                "amplitude": self.amplitude, "max_abs_x": self.max_abs_x,
                "half_peak_to_peak": self.half_peak_to_peak,
                "harmonics": self.harmonics.tolist(), "y0": self.y0.tolist(),
                "multipliers_abs": np.abs(self.multipliers).tolist(),
                "trivial_multiplier": abs(self.trivial_multiplier), "stable": self.stable,
                "success": self.success, "message": self.message,
                "residual_norm": self.residual_norm, "status": self.status.code}


# -- the vector field of Eqs. (21)-(23) ------------------------------------------------
class _MbcField:
    """``f(y, omega) = A(omega) y + g F(y[3])``, its Jacobian and ``df/domega``."""

    def __init__(self, model: PaperForm):
        model.require_isotropic("periodic orbits of the multiblade equations")
        self.model = model
        m, _, _ = mck(model, 1.0)
        self.g = np.concatenate([np.zeros(3), -np.linalg.inv(m)[:, 0]])
        self._omega = None
        law = model.damper
        self.force = law.force
        self.slope = ((lambda v: 2.0 * law.g * abs(v)) if isinstance(law, Quadratic)
                      else _numeric_slope(law))

    def _matrices(self, omega):
        if omega != self._omega:
            a = state_matrix(self.model, omega)
            # A is quadratic in omega: the central difference is exact up to rounding.
            h = 1e-3
            self._da = (state_matrix(self.model, omega + h)
                        - state_matrix(self.model, omega - h)) / (2 * h)
            self._a, self._omega = a, omega
        return self._a, self._da

    def fun(self, y, omega):
        a, _ = self._matrices(omega)
        return a @ y + self.g * float(self.force(y[3]))

    def jac(self, y, omega):
        a, _ = self._matrices(omega)
        jm = a.copy()
        jm[:, 3] += self.g * self.slope(y[3])
        return jm

    def dfdp(self, y, omega):
        _, da = self._matrices(omega)
        return da @ y


def _numeric_slope(law):
    def slope(v):
        h = 1e-7 * (1.0 + abs(v))
        return float((law.force(v + h) - law.force(v - h)) / (2 * h))
    return slope


def mbc_vector_field(model: PaperForm):
    """``(fun, jac, dfdp)`` of Eqs. (21)-(23) in first-order form (see module doc)."""
    fld = _MbcField(model)
    return fld.fun, fld.jac, fld.dfdp


def _flow(model: PaperForm):
    return variational_flow(*mbc_vector_field(model))


# -- harmonics of an orbit ---------------------------------------------------------------
def orbit_harmonics(model: PaperForm, omega: float, y0, period: float, *,
                    samples: int = 256):
    """Sample one period of Eqs. (21)-(23) from ``y0``.

    Returns
    -------
    harmonics : ndarray, shape (6,)
        Amplitudes of harmonics 0..5 of x~ (0: the mean).
    max_abs_x : float
        ``max |x~|`` over the samples.
    half_peak_to_peak : float
        ``(max x~ - min x~) / 2`` over the samples (``simulate``'s amplitude).
        All NaN if the integration fails.
    """
    fun, _, _ = mbc_vector_field(model)
    t = np.linspace(0.0, period, samples, endpoint=False)
    sol = solve_ivp(lambda _t, y: fun(y, omega), (0.0, period), np.asarray(y0, float),
                    method="DOP853", rtol=1e-11, atol=1e-12, t_eval=t)
    if not sol.success or sol.y.shape[1] != samples:
        return np.full(6, np.nan), float("nan"), float("nan")
    x = sol.y[0]
    spec = np.fft.rfft(x) / samples
    amps = np.abs(spec[:6]) * 2.0
    amps[0] /= 2.0
    return amps, float(np.abs(x).max()), float(0.5 * np.ptp(x))


# -- one orbit ---------------------------------------------------------------------------
def orbit_from_seed(model: PaperForm, omega: float, y0, period: float, *,
                    tol: float = 1e-9, flow=None) -> PeriodicOrbit:
    """Newton's method on the shooting equations from the guess ``(y0, period)``."""
    omega = check_real("omega", omega, 0.0, low_open=True)
    flow = _flow(model) if flow is None else flow
    res = solve_orbit(flow, y0, period, omega, phase_index=_PHASE_INDEX, tol=tol)
    return _make_orbit(model, omega, res.y0, res.period, res.monodromy, res.status,
                       res.message, res.residual_norm)


def _make_orbit(model, omega, y0, period, monodromy, status, message, residual=0.0):
    fun, _, _ = mbc_vector_field(model)
    trivial, others = floquet_split(monodromy, fun(y0, omega))
    harmonics, xmax, half = orbit_harmonics(model, omega, y0, period)
    stable = bool(np.all(np.abs(others) < 1.0 + STABILITY_MARGIN))
    return PeriodicOrbit(omega=float(omega), period=float(period),
                         frequency=2 * np.pi / period, amplitude=float(harmonics[1]),
                         max_abs_x=xmax, harmonics=harmonics, y0=np.asarray(y0, float),
                         multipliers=others, trivial_multiplier=trivial, stable=stable,
                         status=status, message=message,
                         residual_norm=float(residual), half_peak_to_peak=half)


class ShootingSeed(NamedTuple):
    """A shooting guess; unpacks as ``(y0, period)``: state (6,) and period (tau)."""

    y0: np.ndarray
    period: float


def df_seed(cycle: PolynomialCycle) -> ShootingSeed:
    """Shooting guess ``(y0, period)`` from a DF cycle: ``q = Re(mode e^{i a tau})`` at 0."""
    mode = np.asarray(cycle.mode)
    y0 = np.concatenate([mode.real, (1j * cycle.frequency * mode).real])
    return ShootingSeed(y0, 2 * np.pi / cycle.frequency)


def periodic_orbit(model: PaperForm, omega: float, which: str | int = "all", *,
                   tol: float = 1e-9):
    """Exact periodic orbit(s) at ``omega``, each seeded from a DF limit cycle.

    Parameters
    ----------
    model : PaperForm
    omega : float
        Rotor speed omega~ (> 0).
    which : "all", "upper", "lower" or int
        Which DF cycle(s) to seed from: all (ascending amplitude), the largest,
        the smallest, or the index into :func:`groundres.nonlinear.polynomial.polynomial_cycles`.

    Returns
    -------
    PeriodicOrbit or list of PeriodicOrbit
        A list for ``which="all"`` (empty when the DF predicts no cycle).
    """
    cycles = polynomial_cycles(model, omega).cycles
    if which == "all":
        return [_shoot(model, omega, c, tol) for c in cycles]
    if not cycles:
        raise ModelError(f"omega = {omega:g}: the describing function predicts no limit "
                         f"cycle to seed from (which = {which!r})")
    index = {"upper": -1, "lower": 0}.get(which, which)
    if not isinstance(index, int) or not -len(cycles) <= index < len(cycles):
        raise ModelError(f"which must be 'all', 'upper', 'lower' or an index in "
                         f"[0, {len(cycles) - 1}], got {which!r}")
    return _shoot(model, omega, cycles[index], tol)


#: DF cycles larger than this (x~) are not shot: far outside the small-motion model
#: (x~ = gamma x, gamma ~ 10 1/m), and the stiff orbit would take the integrator minutes
MAX_SEED_AMPLITUDE = 1e4


def _shoot(model, omega, cycle, tol):
    y0, period = df_seed(cycle)
    if cycle.amplitude <= MAX_SEED_AMPLITUDE:
        return orbit_from_seed(model, omega, y0, period, tol=tol)
    return PeriodicOrbit(
        omega=float(omega), period=float(period), frequency=2 * np.pi / period,
        amplitude=math.nan, max_abs_x=math.nan, harmonics=np.full(6, math.nan),
        y0=np.asarray(y0, float), multipliers=np.zeros(0, complex),
        trivial_multiplier=complex(math.nan), stable=False, status=Status.NOT_APPLICABLE,
        message=(f"not shot: the describing-function cycle X~ = {cycle.amplitude:.3g} is "
                 f"beyond {MAX_SEED_AMPLITUDE:g}, outside the small-motion model"))
