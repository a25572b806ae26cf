"""How much the motion departs from one harmonic: the data of Figs. 6 and A1.

``forced_comparison``
    Eq. (25), ``x'' + b x'|x'| + wn^2 x = F sin(w t)``, against its quasilinear
    counterpart Eq. (26) with damping ``8 w A b / (3 pi)`` and the
    self-consistent amplitude A: the steady phase-plane orbits (Fig. 6). The
    quasilinear orbit is an ellipse (a circle in ``(x, x'/w)``); the
    noncircularity of the nonlinear one is the higher harmonics the damper
    generates.
``harmonic_content``
    The amplitude spectrum of the settled fuselage motion x~ of the
    individual-blade equations (A2) (or A1, or the multiblade Eqs. 21-23)
    against the describing-function cycle's single line at (a~, X~) (Fig. A1).
    The spectrum uses a Hann window over an integer number of periods and is
    scaled so that a sinusoid of amplitude A shows a peak of height A.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..validation import check_int, check_real
from .states import blade_state
from ..numerics.spectra import spectrum
from ..errors import ModelError
from ..nonlinear.polynomial import polynomial_cycles
from ..model.paper_form import PaperForm
from ..status import Outcome, Status
from .orbits import df_seed
from .equations import blades_params, forced_params, mbc_params, quasilinear_amplitude
from .kernel import integrate

__all__ = ["ForcedComparison", "forced_comparison", "HarmonicContent", "harmonic_content"]


@dataclass(frozen=True)
class ForcedComparison:
    """One steady forcing period of Eqs. (25) and (26), sampled (arrays shape (k,))."""

    b: float
    wn: float
    force: float
    w: float
    quasilinear_amplitude: float
    t: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    v: np.ndarray = field(repr=False)
    x_ql: np.ndarray = field(repr=False)
    v_ql: np.ndarray = field(repr=False)

    @property
    def radius_range(self) -> tuple[float, float]:
        """Min and max of ``hypot(x, x'/w) / A``: both 1 for a circle of radius A."""
        r = np.hypot(self.x, self.v / self.w) / self.quasilinear_amplitude
        return float(r.min()), float(r.max())

    def to_dict(self) -> dict:
        return {"b": self.b, "wn": self.wn, "force": self.force, "w": self.w,
                "quasilinear_amplitude": self.quasilinear_amplitude,
                "radius_range": list(self.radius_range)}


def forced_comparison(b: float, wn: float, force: float, w: float, *,
                      settle_periods: int = 200, samples: int = 1000) -> ForcedComparison:
    """Steady response of Eq. (25) and of Eq. (26) over one forcing period."""
    w = check_real("w", w, 0.0, low_open=True)
    settle_periods = check_int("settle_periods", settle_periods, 1)
    amp = quasilinear_amplitude(b, wn, force, w)
    period = 2 * np.pi / w
    t = np.linspace(settle_periods * period, (settle_periods + 1) * period, samples)
    span = (0.0, t[-1])
    nl = integrate(forced_params(b, wn, force, w), [0.0, 0.0], span, rtol=1e-10,
               t_eval=t)
    ql = integrate(forced_params(b, wn, force, w, amp), [0.0, 0.0], span,
               rtol=1e-10, t_eval=t)
    if not (nl.success and ql.success):
        raise ModelError(f"Eq. (25)/(26) integration failed: {nl.message}; {ql.message}")
    return ForcedComparison(b=float(b), wn=float(wn), force=float(force), w=w,
                            quasilinear_amplitude=amp, t=t, x=nl.y[0], v=nl.y[1],
                            x_ql=ql.y[0], v_ql=ql.y[1])


@dataclass(frozen=True)
class HarmonicContent(Outcome):
    """Amplitude spectrum of the settled x~ and the DF line (Fig. A1)."""

    omega: float
    equations: str
    frequency: np.ndarray = field(repr=False)
    amplitude: np.ndarray = field(repr=False)
    df_frequency: float
    df_amplitude: float
    status: Status

    @property
    def peak(self) -> tuple[float, float]:
        """(frequency, amplitude) of the largest spectral line (NaN if the run failed)."""
        if self.amplitude.size == 0:
            return float("nan"), float("nan")
        k = int(np.argmax(self.amplitude))
        return float(self.frequency[k]), float(self.amplitude[k])

    def to_dict(self) -> dict:
        return {"omega": self.omega, "equations": self.equations,
                "frequency": self.frequency.tolist(), "amplitude": self.amplitude.tolist(),
                "df_frequency": self.df_frequency, "df_amplitude": self.df_amplitude,
                "peak": list(self.peak), "status": self.status.code}


def harmonic_content(model: PaperForm, omega: float, *, equations: str = "blades2",
                     which: int = -1, settle: float = 2000.0,
                     window_periods: int = 64) -> HarmonicContent:
    """Spectrum of x~ after ``settle`` time units, started from DF cycle ``which``.

    ``equations``: ``"blades2"`` (A2), ``"blades"`` (A1; both need
    ``model.kappa``) or ``"mbc"`` (Eqs. 21-23). The window spans
    ``window_periods`` periods of the DF cycle, sampled 32 times a period.
    """
    if equations not in ("mbc", "blades", "blades2"):
        raise ModelError(f"equations must be 'mbc', 'blades' or 'blades2', got {equations!r}")
    cycles = polynomial_cycles(model, omega).cycles
    if not cycles:
        raise ModelError(f"omega = {omega:g}: no describing-function cycle to start from")
    cyc = cycles[which]
    y0, period = df_seed(cyc)
    params = mbc_params(model, omega)
    if equations != "mbc":
        kin = {"blades": "exact", "blades2": "second_order"}[equations]
        y0, params = blade_state(model, omega, y0), blades_params(model, omega, kin)
    n = 32 * window_periods
    t = settle + period * window_periods * np.arange(n) / n
    res = integrate(params, y0, (0.0, float(t[-1])), rtol=1e-10, atol=1e-12,
                t_eval=t)
    if not res.success:
        return HarmonicContent(omega=float(omega), equations=equations,
                               frequency=np.empty(0), amplitude=np.empty(0),
                               df_frequency=cyc.frequency, df_amplitude=cyc.amplitude,
                               status=res.status)
    freq, spec = spectrum(t, res.y[0])
    return HarmonicContent(omega=float(omega), equations=equations, frequency=freq,
                           amplitude=spec, df_frequency=cyc.frequency,
                           df_amplitude=cyc.amplitude,
                           status=Status.PERIODIC)
