"""The equivalent linearisation checked against the exact response, speed by speed.

At each rotor speed two answers are put side by side:

* the equivalent linearisation (EL) of every nonlinear element
  (:func:`groundres.nonlinear.equivalent.equivalent_cycles`): its limit cycles,
  of which the largest stable one is the prediction (none: EL predicts rest,
  or growth if the machine is unstable at rest and no stable cycle bounds it);
* the exact response: a time simulation of the individual-blade equations
  (:func:`groundres.timedomain.motion.simulate_ground`) started at the
  fuselage amplitudes of that cycle (or from ``init``, or the simulation's
  default start when EL has no stable cycle), classified as periodic,
  quasi-periodic, decayed, diverged or not settled.

The errors are ``(EL - exact) / exact`` in per cent of the x and y amplitudes
(half peak-to-peak of the settled motion; the EL amplitude is the peak of its
mode over the torus, i.e. also half peak-to-peak), of the largest blade lag
amplitude and of the dominant fuselage frequency. An error is ``None`` where
one side has no cycle (the verdict then says which) or the coordinate does not
exist; a simulation still drifting at its time cap (``NOT_SETTLED``, as a
small cycle near the edge of an unstable band) is compared over its last
window and the row is not a success. Where the simulated motion is quasi-periodic its half peak-to-peak is
the envelope of a modulated motion, which the single-gain approximation of a
two-frequency input (module docstring of
:mod:`groundres.nonlinear.equivalent`) need not reproduce: the measured
errors along the speed range of each shipped example are in
``docs/nonlinear_elements.md`` (``benchmarks/el_vs_exact_table.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import GroundResError
from ..model.ground import GroundModel, as_model
from ..model.units import rad_s_to_rpm
from ..nonlinear.equivalent import EquivalentCycle, EquivalentModel, equivalent_cycles
from ..status import Status
from ..validation import check_speeds
from .motion import GroundSimulation, simulate_ground

__all__ = ["ELRow", "ELComparison", "el_vs_exact"]

#: simulation outcomes with an oscillation to compare with (NOT_SETTLED: its last window,
#: a cycle still drifting slowly, as near the edges of an unstable band)
_OSCILLATING = (Status.PERIODIC, Status.QUASI_PERIODIC, Status.NOT_SETTLED)
_ERROR_KEYS = ("x", "y", "lag", "frequency")


@dataclass(frozen=True)
class ELRow:
    """EL and the exact response at one speed (module docstring).

    Attributes
    ----------
    speed : float
        Rotor speed (rad/s for an SI model, omega~ for a scaled one).
    el : EquivalentCycle or None
        The largest stable EL cycle; None when EL has no stable cycle.
    el_cycles : tuple of EquivalentCycle
        Every EL cycle at this speed (stable and unstable), ascending in scale.
    simulation : GroundSimulation or None
        None only when the simulation raised (``status`` FAILED, ``message`` why).
    errors : dict
        ``"x"``, ``"y"``, ``"lag"``, ``"frequency"`` -> ``(EL - exact) / exact`` in
        per cent, or None.
    verdict : str
        What the two say, e.g. ``"EL predicts rest, simulation periodic"``.
    status : Status
        SUCCESS, or the failure (the simulation NOT_SETTLED, or FAILED).
    message : str
    """

    speed: float
    el: EquivalentCycle | None
    simulation: GroundSimulation | None
    errors: dict
    verdict: str
    el_cycles: tuple = field(repr=False, default=())
    status: Status = Status.SUCCESS
    message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def el_state(self) -> str:
        """``"cycle"`` (a stable EL cycle), ``"rest"`` or ``"unstable cycles only"``."""
        if self.el is not None:
            return "cycle"
        return "unstable cycles only" if self.el_cycles else "rest"

    def to_dict(self) -> dict:
        units = self.simulation.model.units if self.simulation is not None else "SI"
        return {"speed": self.speed, "el_state": self.el_state,
                "el": None if self.el is None else self.el.to_dict(units),
                "el_cycles": [c.to_dict(units) for c in self.el_cycles],
                "simulation": None if self.simulation is None else self.simulation.to_dict(),
                "errors_percent": dict(self.errors), "verdict": self.verdict,
                "status": self.status.code, "success": self.success,
                "message": self.message}


@dataclass(frozen=True)
class ELComparison:
    """:func:`el_vs_exact` at every speed: one :class:`ELRow` per speed."""

    model: GroundModel = field(repr=False)
    speeds: tuple
    init: object
    kinematics: str
    rows: tuple

    @property
    def success(self) -> bool:
        return all(r.success for r in self.rows)

    @property
    def status(self) -> Status:
        return Status.SUCCESS if self.success else Status.FAILED

    @property
    def message(self) -> str:
        bad = [r for r in self.rows if not r.success]
        if not bad:
            return f"{len(self.rows)} speed(s) compared"
        return "; ".join(f"{_speed_label(self.model, r.speed)}: {r.message}" for r in bad)

    def max_abs_error(self, key: str) -> float:
        """Largest ``|error|`` (per cent) of ``key`` over the rows where it exists (nan if none)."""
        values = [abs(r.errors[key]) for r in self.rows if r.errors.get(key) is not None]
        return max(values) if values else math.nan

    def to_dict(self) -> dict:
        return {"model": self.model.name, "units": self.model.units,
                "speeds": list(self.speeds), "init": self.init,
                "kinematics": self.kinematics, "success": self.success,
                "message": self.message, "rows": [r.to_dict() for r in self.rows]}

    def table_rows(self) -> list[dict]:
        """One flat dict per speed for a table: SI in m, deg, rad/s; errors in per cent."""
        return [_table_row(self.model, r) for r in self.rows]


def el_vs_exact(model, speeds, *, init=None, kinematics: str = "linear") -> ELComparison:
    """Equivalent linearisation against time simulation at each speed (module docstring).

    Parameters
    ----------
    model : GroundModel or PaperForm
        With one or more nonlinear elements.
    speeds : float or array_like
        Rotor speeds (rad/s for an SI model, omega~ for a scaled one), each > 0.
    init : str or dict, optional
        Start of every simulation (:func:`~groundres.timedomain.motion.ground_initial_state`);
        default: the fuselage amplitudes of the largest stable EL cycle, or the
        simulation's default start when there is none.
    kinematics : {"linear", "exact", "second_order"}
        Blade kinematics of the simulation.
    """
    g = as_model(model)
    ws = check_speeds("speeds", speeds)
    em = EquivalentModel(g)
    rows = tuple(_row(em, g, float(w), init, kinematics) for w in ws)
    return ELComparison(model=g, speeds=tuple(float(w) for w in ws), init=init,
                        kinematics=kinematics, rows=rows)


def _row(em, g, w, init, kinematics) -> ELRow:
    try:
        cycles = tuple(equivalent_cycles(em, w).cycles)
    except (GroundResError, ArithmeticError, ValueError) as exc:
        return ELRow(speed=w, el=None, simulation=None, errors=dict.fromkeys(_ERROR_KEYS),
                     verdict="EL failed", status=Status.FAILED,
                     message=f"equivalent linearisation failed: {exc}")
    stable = [c for c in cycles if c.stable]
    el = max(stable, key=lambda c: c.scale) if stable else None
    start = init
    if start is None and el is not None:
        try:
            start = _start(em, g, el)
        except (GroundResError, ArithmeticError, ValueError, np.linalg.LinAlgError):
            start = _amplitude_start(el)
    try:
        sim = simulate_ground(g, w, init=start, kinematics=kinematics)
    except (GroundResError, ArithmeticError, ValueError) as exc:
        return ELRow(speed=w, el=el, simulation=None, errors=dict.fromkeys(_ERROR_KEYS),
                     verdict="simulation failed", el_cycles=cycles, status=Status.FAILED,
                     message=f"simulation failed: {exc}")
    errors = _errors(el, sim)
    verdict = _verdict(el, cycles, sim)
    status = Status.SUCCESS if sim.success else sim.status
    message = verdict if sim.success else f"{verdict}: {sim.message}"
    return ELRow(speed=w, el=el, simulation=sim, errors=errors, verdict=verdict,
                 el_cycles=cycles, status=status, message=message)


def _start(em, g, el) -> dict:
    """The state of cycle ``el`` at t = 0 (azimuth 0), as a simulation start.

    The mode is ``y(t) = Re[r p(W t) e^{i a t}]`` (module docstring of
    :mod:`groundres.nonlinear.equivalent`), so ``y(0) = Re[r p(0)]`` and
    ``y'(0) = Re[r (i a p(0) + W dp/dphi(0))]``, the azimuth derivative spectral
    over the phasor's samples. A start on the cycle's own shape matters where rest is
    stable too: a start of the right size in the wrong shape can fall inside the
    basin of rest.
    """
    lam, vec = em.eigen(el.speed, el.unknowns)
    ref = np.asarray(el.vector)
    j = int(np.argmax([abs(np.vdot(ref, vec[:, k])) / (np.linalg.norm(vec[:, k]) or 1.0)
                       for k in range(lam.size)]))
    _, body, zeta = em.phasors(el.speed, lam[j], vec[:, j], all_blades=True,
                               ref=el.reference)
    shape = el.scale * np.vstack([body if body.shape[1] == zeta.shape[1]
                                  else np.repeat(body, zeta.shape[1], axis=1), zeta])
    k = np.fft.fftfreq(shape.shape[1], 1.0 / shape.shape[1])
    dphi = np.fft.ifft(1j * k * np.fft.fft(shape, axis=1), axis=1)[:, 0]
    disp = shape[:, 0].real
    rate = (1j * float(lam[j].imag) * shape[:, 0] + el.speed * dphi).real
    names = list(g.fuselage.names) + [f"lag{b + 1}" for b in range(g.n_blades)]
    mb = g.n_body
    out = {}
    for i, name in enumerate(names):
        conv = math.degrees if i >= mb else float
        out[name], out[f"{name}_dot"] = conv(float(disp[i])), conv(float(rate[i]))
    return out


def _amplitude_start(el) -> dict | None:
    """Fallback start: the cycle's fuselage amplitudes in x and y (or every coordinate)."""
    amps = el.body_amplitudes
    picked = {k: v for k, v in amps.items() if k in ("x", "y")} or dict(amps)
    return {k: float(v) for k, v in picked.items() if v > 0} or None


def _pct(a, b):
    if a is None or b is None or not (math.isfinite(a) and math.isfinite(b)) or b == 0:
        return None
    return 100.0 * (a - b) / b


def _errors(el, sim) -> dict:
    if el is None or sim.status not in _OSCILLATING:
        return dict.fromkeys(_ERROR_KEYS)
    out = {k: _pct(el.body_amplitudes.get(k), sim.amplitudes.get(k)) for k in ("x", "y")}
    out["lag"] = _pct(el.lag_amplitude, sim.lag_amplitude) if sim.lag_amplitudes.size else None
    out["frequency"] = _pct(el.frequency, sim.frequency)
    return out


def _verdict(el, cycles, sim) -> str:
    s = sim.status.code.replace("_", "-")
    if el is not None:
        if sim.status is Status.NOT_SETTLED:
            return "EL cycle, simulation not settled (its last window)"
        if sim.status in _OSCILLATING:
            return f"EL cycle, simulation {s}"
        if sim.status is Status.DECAYED:
            return "EL predicts a cycle, simulation decayed to rest"
        return f"EL predicts a cycle, simulation {s}"
    if not cycles:
        if sim.status is Status.DECAYED:
            return "both at rest: EL has no cycle, simulation decayed"
        return f"EL predicts rest, simulation {s}"
    if sim.status is Status.DECAYED:
        return "EL has only unstable cycles, simulation decayed to rest"
    return f"EL has only unstable cycles, simulation {s}"


def _speed_label(g, w) -> str:
    return f"{float(rad_s_to_rpm(w)):.0f} rpm" if g.units == "SI" else f"omega~ = {w:.4g}"


def _fmt_none(v):
    return None if v is None or not math.isfinite(v) else float(v)


def _table_row(g, r: ELRow) -> dict:
    si = g.units == "SI"
    out = {"rpm": float(rad_s_to_rpm(r.speed))} if si else {"omega": r.speed}
    names = [c for c in ("x", "y") if c in g.fuselage.names] or list(g.fuselage.names[:1])
    sim = r.simulation
    oscillating = sim is not None and sim.status in _OSCILLATING
    len_unit, lag_unit, f_unit = ("_m", "_deg", "_rad_s") if si else ("", "_rad", "")
    lag = math.degrees if si else float
    for c in names:
        out[f"{c}_el{len_unit}"] = None if r.el is None else float(r.el.body_amplitudes[c])
        out[f"{c}_sim{len_unit}"] = float(sim.amplitudes[c]) if oscillating else None
    out[f"lag_el{lag_unit}"] = None if r.el is None else lag(r.el.lag_amplitude)
    out[f"lag_sim{lag_unit}"] = lag(sim.lag_amplitude) if oscillating else None
    out[f"frequency_el{f_unit}"] = None if r.el is None else float(r.el.frequency)
    out[f"frequency_sim{f_unit}"] = _fmt_none(sim.frequency) if oscillating else None
    for k in names + ["lag", "frequency"]:
        out[f"error_{k}_pct"] = r.errors.get(k)
    out["el_state"] = r.el_state
    out["sim_status"] = sim.status.code if sim is not None else Status.FAILED.code
    out["verdict"] = r.verdict
    return out
