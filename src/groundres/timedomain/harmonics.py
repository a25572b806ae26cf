"""How much the motion departs from one harmonic: the data of Figs. 6 and A1.

``forced_comparison``
    Eq. (25), ``x'' + b x'|x'| + wn^2 x = F sin(w t)``, against its quasilinear
    counterpart Eq. (26) with damping ``8 w A b / (3 pi)`` and the
    self-consistent amplitude A: the steady phase-plane orbits (Fig. 6). The
    quasilinear orbit is an ellipse (a circle in ``(x, x'/w)``); the
    noncircularity of the nonlinear one is the higher harmonics the damper
    generates.
``harmonic_content``
    The amplitude spectrum of the settled fuselage motion of the individual-blade
    equations (A2) (or A1, or the multiblade Eqs. 21-23) against the limit cycle's single
    line at (a~, X~) (Fig. A1).
    The spectrum uses a Hann window over an integer number of periods and is
    scaled so that a sinusoid of amplitude A shows a peak of height A.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.ground import as_model
from ..numerics.spectra import spectrum
from ..status import Outcome, Status
from ..validation import check_int, check_real
from .equations import forced_params, quasilinear_amplitude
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
    """Amplitude spectrum of the settled fuselage motion and the limit cycle's line (Fig. A1)."""

    speed: float
    kinematics: str
    frequency: np.ndarray = field(repr=False)
    amplitude: np.ndarray = field(repr=False)
    cycle_frequency: float
    cycle_amplitude: float
    status: Status

    @property
    def peak(self) -> tuple[float, float]:
        """(frequency, amplitude) of the largest spectral line (NaN if the run failed)."""
        if self.amplitude.size == 0:
            return float("nan"), float("nan")
        k = int(np.argmax(self.amplitude))
        return float(self.frequency[k]), float(self.amplitude[k])

    def to_dict(self) -> dict:
        return {"speed": self.speed, "kinematics": self.kinematics,
                "frequency": self.frequency.tolist(), "amplitude": self.amplitude.tolist(),
                "cycle_frequency": self.cycle_frequency, "cycle_amplitude": self.cycle_amplitude,
                "peak": list(self.peak), "status": self.status.code}


def harmonic_content(model, speed: float, *, kinematics: str = "second_order",
                     which: int = -1, settle: float = 2000.0,
                     window_periods: int = 64) -> HarmonicContent:
    """Spectrum of the first fuselage coordinate after ``settle`` (model time), started on
    limit cycle ``which`` (ascending amplitude) of
    :func:`~groundres.nonlinear.limit_cycles.limit_cycles`.

    ``kinematics``: ``"second_order"`` (Eq. A2), ``"exact"`` (A1; both need the paper's
    kappa) or ``"linear"`` (the multiblade Eqs. 21-23 for the paper's model). The window
    spans ``window_periods`` periods of the cycle, sampled 32 times a period.
    """
    from ..nonlinear.limit_cycles import limit_cycles
    from .forms import form_for
    from .starts import cycle_state

    g = as_model(model)
    w = check_real("speed", speed, 0.0, low_open=True)
    cycles = sorted((c for c in limit_cycles(g, w).cycles if c.mode is not None),
                    key=lambda c: c.amplitude)
    if not cycles:
        raise ModelError(f"speed {w:g}: no limit cycle to start from")
    cyc = cycles[which]
    y0 = cycle_state(g, cyc)
    form = form_for(g, w, kinematics=kinematics, start=y0)
    period = 2.0 * np.pi / cyc.frequency
    n = 32 * check_int("window_periods", window_periods, 1)
    t = settle + period * window_periods * np.arange(n) / n
    c = form.clock
    res = integrate(form.params, form.start(y0, w), (0.0, c * float(t[-1])), rtol=1e-10,
                    atol=1e-12, t_eval=c * t)
    if not res.success:
        return HarmonicContent(speed=w, kinematics=kinematics, frequency=np.empty(0),
                               amplitude=np.empty(0), cycle_frequency=cyc.frequency,
                               cycle_amplitude=cyc.amplitude, status=res.status)
    x = form.blades(res.y.T, w * t, np.full(t.size, w))[:, 0]
    freq, spec = spectrum(t, x)
    return HarmonicContent(speed=w, kinematics=kinematics, frequency=freq, amplitude=spec,
                           cycle_frequency=cyc.frequency, cycle_amplitude=cyc.amplitude,
                           status=Status.PERIODIC)
