"""The describing function checked against the true nonlinear equations (21)-(23).

For every describing-function cycle at each speed (Eqs. 24, 27;
:func:`groundres.nonlinear.polynomial.polynomial_cycles`) three answers are put side by side:

* the DF prediction: amplitude X~, frequency a~, quasi-linear stability label;
* the exact periodic orbit of Eqs. (21)-(23) by shooting
  (:mod:`groundres.timedomain.orbits`): first-harmonic amplitude, frequency, Floquet
  stability;
* for the cycles the Floquet multipliers call stable, a long time simulation
  from the DF shape with the compiled integrator (:mod:`groundres.timedomain.kernel`):
  the first harmonic and frequency of the settled motion, fitted over its last
  ``fit_periods`` periods. This is the check the paper made ("the amplitudes
  and frequencies found from numerical integrations agreed with the results of
  the harmonic balance procedure").

The simulation is an independent method for the shooting result (another
integrator, no Newton, no variational equations); the shooting result is the
reference for the DF error on unstable cycles, which no simulation can reach.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..validation import check_real, check_speeds
from ..nonlinear.polynomial import polynomial_cycles
from ..model.paper_form import PaperForm
from ..status import Status
from .orbits import df_seed, orbit_from_seed
from .equations import blades_params, mbc_params
from .kernel import integrate
from .states import blade_state

__all__ = ["DFComparison", "df_comparison", "compare_df", "settled_first_harmonic",
           "SettledHarmonic", "blade_state"]


@dataclass(frozen=True)
class DFComparison:
    """One row per DF cycle (arrays of shape (m,)); ``sim_*`` NaN where not simulated.

    ``status``: ``SUCCESS`` when every shooting converged (or there was no cycle),
    ``FAILED`` otherwise, with the failed speeds in ``message``; ``orbit_success``
    and ``sim_status`` are the per-row outcomes.
    """

    omega: np.ndarray
    df_amplitude: np.ndarray
    df_frequency: np.ndarray
    df_stable: np.ndarray
    orbit_amplitude: np.ndarray
    orbit_frequency: np.ndarray
    orbit_max_abs_x: np.ndarray
    floquet_stable: np.ndarray
    max_multiplier: np.ndarray
    orbit_success: np.ndarray
    sim_amplitude: np.ndarray = field(repr=False)
    sim_frequency: np.ndarray = field(repr=False)
    sim_status: tuple = field(repr=False)

    @property
    def status(self) -> Status:
        return Status.SUCCESS if bool(np.all(self.orbit_success)) else Status.FAILED

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def message(self) -> str:
        failed = self.omega[~np.asarray(self.orbit_success, bool)]
        if failed.size == 0:
            return self.status.message
        return "shooting failed at omega = " + ", ".join(f"{w:.6g}" for w in failed)

    @property
    def df_amplitude_error(self) -> np.ndarray:
        """``(X_DF - X_orbit) / X_orbit``."""
        return (self.df_amplitude - self.orbit_amplitude) / self.orbit_amplitude

    @property
    def df_frequency_error(self) -> np.ndarray:
        """``(a_DF - a_orbit) / a_orbit``."""
        return (self.df_frequency - self.orbit_frequency) / self.orbit_frequency

    @property
    def sim_amplitude_error(self) -> np.ndarray:
        """``(X_sim - X_orbit) / X_orbit`` (NaN where not simulated)."""
        return (self.sim_amplitude - self.orbit_amplitude) / self.orbit_amplitude

    @property
    def labels_agree(self) -> np.ndarray:
        return self.df_stable == self.floquet_stable

    def to_dict(self) -> dict:
        names = [f for f in self.__dataclass_fields__ if f != "sim_status"]
        out = {k: np.asarray(getattr(self, k)).tolist() for k in names}
        out.update(sim_status=[s.code for s in self.sim_status],
                   df_amplitude_error=self.df_amplitude_error.tolist(),
                   df_frequency_error=self.df_frequency_error.tolist(),
                   labels_agree=self.labels_agree.tolist(), status=self.status.code,
                   success=self.success, message=self.message)
        return out




class SettledHarmonic(NamedTuple):
    """First harmonic of a settled simulation; unpacks as ``(amplitude, frequency, status)``.

    ``amplitude`` of x~ and ``frequency`` (nondimensional; NaN if the run failed or
    decayed); ``status`` ``PERIODIC``, ``DECAYED`` or the integrator's failure.
    """

    amplitude: float
    frequency: float
    status: Status


def settled_first_harmonic(model: PaperForm, omega: float, y0, *, tau: float = 3000.0,
                           period_guess: float, fit_periods: int = 20,
                           equations: str = "mbc") -> SettledHarmonic:
    """Simulate Eqs. (21)-(23) (or (A1), (A2)) and fit the first harmonic of x~ at the end.

    ``equations`` is ``"mbc"`` (state of Eqs. 21-23), ``"blades"`` (A1) or
    ``"blades2"`` (A2) (state of :func:`blade_state`). The frequency comes from
    the upward zero crossings of ``x~ - mean`` over the
    last ``fit_periods`` periods; the amplitude from a least-squares fit of
    ``x~`` on harmonics 0..3 of that frequency.

    Returns
    -------
    SettledHarmonic
        ``amplitude``, ``frequency`` (float, NaN if the run failed or the motion
        has no zero crossings: it decayed) and ``status`` (``Status.PERIODIC``,
        ``Status.DECAYED`` or the integrator's failure status).
    """
    tau = check_real("tau", tau, 0.0, low_open=True)
    window = fit_periods * period_guess
    t = np.linspace(max(tau - window, 0.0), tau, 64 * fit_periods + 1)
    params = (mbc_params(model, omega) if equations == "mbc" else
              blades_params(model, omega, {"blades": "exact", "blades2": "second_order"}[equations]))
    res = integrate(params, y0, (0.0, tau), rtol=1e-10, atol=1e-12, t_eval=t)
    if not res.success:
        return SettledHarmonic(np.nan, np.nan, res.status)
    x = res.y[0] - res.y[0].mean()
    up = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    if up.size < 3 or np.abs(x).max() < 1e-9:
        return SettledHarmonic(np.nan, np.nan, Status.DECAYED)
    crossings = t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])
    freq = 2 * np.pi * (up.size - 1) / (crossings[-1] - crossings[0])
    cols = [np.ones_like(t)]
    for k in (1, 2, 3):
        cols += [np.cos(k * freq * t), np.sin(k * freq * t)]
    coef = np.linalg.lstsq(np.column_stack(cols), res.y[0], rcond=None)[0]
    return SettledHarmonic(float(np.hypot(coef[1], coef[2])), float(freq), Status.PERIODIC)


def df_comparison(model: PaperForm, omegas, *, tau: float = 3000.0,
               simulate: bool = True) -> DFComparison:
    """DF cycles, exact orbits and (for Floquet-stable cycles) simulations at ``omegas``."""
    rows = []
    for w in check_speeds("omegas", omegas):
        for cyc in polynomial_cycles(model, w).cycles:
            y0, period = df_seed(cyc)
            orb = orbit_from_seed(model, w, y0, period)
            sim = (np.nan, np.nan, Status.NOT_APPLICABLE)
            if simulate and orb.success and orb.stable:
                sim = settled_first_harmonic(model, w, y0, tau=tau, period_guess=period)
            rows.append((w, cyc.amplitude, cyc.frequency, cyc.stable, orb.amplitude,
                         orb.frequency, orb.max_abs_x, orb.stable, orb.max_multiplier,
                         orb.success, *sim))
    cols = list(zip(*rows)) if rows else [()] * 13
    arr = [np.array(c, dtype=float) for c in cols[:12]]
    return DFComparison(
        omega=arr[0], df_amplitude=arr[1], df_frequency=arr[2],
        df_stable=arr[3].astype(bool), orbit_amplitude=arr[4], orbit_frequency=arr[5],
        orbit_max_abs_x=arr[6], floquet_stable=arr[7].astype(bool), max_multiplier=arr[8],
        orbit_success=arr[9].astype(bool), sim_amplitude=arr[10], sim_frequency=arr[11],
        sim_status=tuple(cols[12]))


#: The former name of :func:`df_comparison`.
compare_df = df_comparison
