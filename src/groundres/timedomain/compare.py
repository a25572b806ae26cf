"""The approximation checked against the exact answer, speed by speed.

For every limit cycle of the approximation at each speed
(:func:`~groundres.nonlinear.limit_cycles.limit_cycles`, any method: the paper's describing
function, equivalent linearisation, ...) up to three answers are put side by side:

* the approximation's cycle: amplitudes, frequency, stability label;
* where the multiblade equations are autonomous, the exact periodic orbit shot from it
  (:func:`~groundres.timedomain.orbits.periodic_orbits`): amplitudes, frequency, Floquet
  stability; the reference for unstable cycles, which no simulation reaches;
* for a cycle that is stable (the orbit's verdict, or the label where there is no orbit), a
  time simulation of the exact equations started on it
  (:func:`~groundres.timedomain.simulate.simulate`: the state of its mode at t = 0, or its
  fuselage amplitudes where it has no periodic mode, a torus), classified as periodic,
  quasi-periodic, decayed, diverged or not settled. This is the check the paper made ("the
  amplitudes and frequencies found from numerical integrations agreed with the results of
  the harmonic balance procedure"), and the independent method for the orbit (another
  integrator, no Newton, no variational equations).

A speed where the approximation has no stable cycle gets a row of its own: a simulation from
``init`` (default: the simulation's default start), which tells rest from a cycle the
approximation missed. The errors are ``(approximation - exact) / exact`` of each fuselage
coordinate's amplitude (half peak-to-peak), of the largest blade lag amplitude and of the
frequency, against the orbit where it converged, else the simulation when it oscillates
(its last window if not settled); None where there is nothing to compare. Where the motion is
quasi-periodic its half peak-to-peak is the envelope of a modulated motion, which a
single-harmonic approximation need not reproduce (the measured errors along each shipped
example: ``docs/nonlinear_elements.md``, ``benchmarks/el_vs_exact_table.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import GroundResError, ModelError
from ..model.ground import GroundModel, as_model, model_speeds
from ..model.units import rad_s_to_rpm
from ..status import Status
from ..validation import check_options

__all__ = ["Comparison", "ComparisonRow", "compare"]

#: simulation outcomes with an oscillation to compare with (NOT_SETTLED: its last window)
_OSCILLATING = (Status.PERIODIC, Status.QUASI_PERIODIC, Status.NOT_SETTLED)


@dataclass(frozen=True, eq=False)
class ComparisonRow:
    """One cycle of the approximation (or a speed without a stable one) and the exact answers.

    ``cycle`` None: the approximation has no stable cycle at ``speed``; ``orbit``,
    ``simulation`` None where not computed; ``errors`` coordinate / ``"lag"`` /
    ``"frequency"`` -> relative error or None; ``reference`` ``"orbit"``, ``"simulation"``
    or None; ``labels_agree`` the approximation's stability label against Floquet theory
    (None without an orbit); ``verdict`` what the answers say; ``status`` SUCCESS, or the
    failure (a shooting that did not converge, a simulation not settled or failed).
    """

    speed: float
    cycle: object
    orbit: object
    simulation: object
    errors: dict
    reference: str | None
    verdict: str
    status: Status = Status.SUCCESS
    message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def labels_agree(self) -> bool | None:
        if self.cycle is None or self.orbit is None or not self.orbit.success:
            return None
        return bool(self.cycle.stable == self.orbit.stable)

    def to_dict(self) -> dict:
        return {"speed": self.speed,
                "cycle": None if self.cycle is None else self.cycle.to_dict(),
                "orbit": None if self.orbit is None else self.orbit.to_dict(),
                "simulation": None if self.simulation is None else self.simulation.to_dict(),
                "errors": dict(self.errors), "reference": self.reference,
                "labels_agree": self.labels_agree, "verdict": self.verdict,
                "status": self.status.code, "success": self.success, "message": self.message}


@dataclass(frozen=True, eq=False)
class Comparison:
    """:func:`compare` at every speed: rows by speed, then cycle amplitude."""

    model: GroundModel = field(repr=False)
    speeds: np.ndarray
    method: str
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
            return f"{len(self.rows)} row(s) at {self.speeds.size} speed(s) compared"
        return "; ".join(f"{_label(self.model, r.speed)}: {r.message}" for r in bad)

    def error(self, key: str) -> np.ndarray:
        """The relative error ``key`` of every row (NaN where None)."""
        return np.array([np.nan if r.errors.get(key) is None else r.errors[key]
                         for r in self.rows])

    def max_abs_error(self, key: str) -> float:
        """Largest ``|error|`` of ``key`` over the rows where it exists (NaN if none)."""
        e = np.abs(self.error(key))
        return float(np.nanmax(e)) if np.any(np.isfinite(e)) else math.nan

    def to_dict(self) -> dict:
        return {"model": self.model.name, "method": self.method, "speeds": self.speeds.tolist(),
                "status": self.status.code, "success": self.success,
                "message": self.message, "rows": [r.to_dict() for r in self.rows]}

    def table_rows(self) -> list[dict]:
        """One flat dict per row for a table: model units (SI: m, deg, rad/s), errors in
        per cent."""
        return [_table_row(self.model, r) for r in self.rows]


def compare(model, speed=None, *, rpm=None, method: str = "auto", init=None,
            kinematics: str = "linear", cycles=None, **simulate_options) -> Comparison:
    """The approximation's limit cycles against the exact answers (module docstring).

    Parameters
    ----------
    model : GroundModel
        With one or more nonlinear elements.
    speed : float or array_like
        Rotor speed(s) in the model's unit; or ``rpm`` for an SI model.
    method : str
        The approximation (:func:`~groundres.nonlinear.limit_cycles.limit_cycles`);
        ``"auto"``: the paper's describing function where the model has the paper's form,
        else equivalent linearisation (harmonic balance, exact to its harmonic count, may be
        checked too with ``method="hb"``).
    init : str or dict, optional
        Start of the simulation where the approximation has no stable cycle.
    kinematics : str
        Blade kinematics of the simulations (no orbits but for ``"linear"``).
    cycles : LimitCycles, optional
        The approximation's cycles at these speeds, computed already (``method`` is then
        theirs).
    **simulate_options
        Passed to :func:`~groundres.timedomain.simulate.simulate` (``t_end``, ``rtol`` ...).
    """
    from ..nonlinear.limit_cycles import given_cycles, limit_cycles, methods_for
    from .forms import check_kinematics
    from .simulate import check_settings, simulate

    g = as_model(model)
    check_options(simulate_options, simulate, "compare (passed to simulate)",
                  skip=("model", "speed", "rpm", "init", "kinematics", "method"))
    # bad input, refused once (each simulation's own failure is its row's)
    simulate_options = check_settings(simulate_options)
    speeds = model_speeds(g, speed, rpm, distinct=True)
    check_kinematics(kinematics)
    if init is not None and not (isinstance(init, str) and init.strip().startswith("lco:")):
        # a misspelt start is bad input (ModelError now), not a failed simulation at each
        # speed; named coordinates and states do not depend on the speed ("lco:" ones do)
        from .starts import initial_state
        initial_state(g, float(speeds[0]), init)
    if cycles is not None:
        found = given_cycles(cycles, g, speeds)
    else:
        if method == "auto":
            method = next(m for m in methods_for(g) if m != "hb")
        found = limit_cycles(g, speeds, method=method)
    if found.status is Status.NOT_ISOLATED:     # a linear law: nothing to compare
        raise ModelError(f"compare: {found.message}; the simulation of a linear model "
                         f"decays or grows (groundres.unstable_bands says where)")
    shoot = kinematics == "linear" and g.is_autonomous
    opts = dict(simulate_options, kinematics=kinematics)
    rows = []
    for i, w in enumerate(speeds):
        cycles = sorted(found.at(i).cycles, key=lambda c: max(c.amplitudes.values()))
        here = [_cycle_row(g, float(w), c, shoot, opts) for c in cycles]
        if not any(c.stable for c in cycles):
            here.append(_rest_row(g, float(w), cycles, init, opts))
        rows += here
    return Comparison(model=g, speeds=speeds, method=found.method, rows=tuple(rows))


def _simulate(g, w, init, opts):
    from .simulate import simulate

    try:
        return simulate(g, w, init=init, **opts), ""
    except (GroundResError, ArithmeticError, ValueError) as exc:
        return None, f"simulation failed: {exc}"


def _cycle_row(g, w, cycle, shoot, opts) -> ComparisonRow:
    from .orbits import periodic_orbits
    from .starts import cycle_state

    orbit = None
    if shoot and cycle.mode is not None:
        orbit = periodic_orbits(g, w, seeds=[cycle]).orbits[0]
    stable = orbit.stable if orbit is not None and orbit.success else cycle.stable
    sim, why = None, ""
    if stable:
        start = (cycle_state(g, cycle) if cycle.mode is not None or cycle.state is not None
                 else _amplitude_start(cycle))
        sim, why = _simulate(g, w, start, opts)
    if orbit is not None and orbit.success:
        ref, reference = orbit, "orbit"
    elif sim is not None and sim.status in _OSCILLATING:
        ref, reference = sim, "simulation"
    else:
        ref, reference = None, None
    verdict = _verdict(cycle, orbit, sim)
    status, message = Status.SUCCESS, verdict
    if orbit is not None and not orbit.success:
        status, message = orbit.status, f"{verdict}: {orbit.message}"
    elif why:
        status, message = Status.FAILED, why
    elif sim is not None and not sim.success:
        status, message = sim.status, f"{verdict}: {sim.message}"
    return ComparisonRow(speed=w, cycle=cycle, orbit=orbit, simulation=sim,
                         errors=_errors(g, cycle, ref), reference=reference, verdict=verdict,
                         status=status, message=message)


def _rest_row(g, w, cycles, init, opts) -> ComparisonRow:
    sim, why = _simulate(g, w, init, opts)
    what = "only unstable cycles" if cycles else "rest"
    if sim is None:
        return ComparisonRow(speed=w, cycle=None, orbit=None, simulation=None,
                             errors=_errors(g, None, None), reference=None,
                             verdict="simulation failed", status=Status.FAILED, message=why)
    s = sim.status.code.replace("_", "-")
    verdict = (f"both at rest: the approximation has {what}, the simulation decayed"
               if sim.status is Status.DECAYED else
               f"the approximation has {what}, the simulation is {s}")
    ok = sim.success
    return ComparisonRow(speed=w, cycle=None, orbit=None, simulation=sim,
                         errors=_errors(g, None, None), reference=None, verdict=verdict,
                         status=Status.SUCCESS if ok else sim.status,
                         message=verdict if ok else f"{verdict}: {sim.message}")


def _amplitude_start(cycle) -> dict | None:
    """A torus has no periodic mode: start from its fuselage amplitudes in x and y (or every
    coordinate)."""
    amps = cycle.amplitudes
    picked = {k: v for k, v in amps.items() if k in ("x", "y")} or dict(amps)
    return {k: float(v) for k, v in picked.items() if v > 0} or None


def _rel(a, b):
    if a is None or b is None or not (math.isfinite(a) and math.isfinite(b)) or b == 0:
        return None
    return (a - b) / b


def _errors(g, cycle, ref) -> dict:
    keys = list(g.fuselage.names) + ["lag", "frequency"]
    if cycle is None or ref is None:
        return dict.fromkeys(keys)
    out = {c: _rel(cycle.amplitudes.get(c), ref.amplitudes.get(c)) for c in g.fuselage.names}
    out["lag"] = _rel(cycle.lag_amplitude, ref.lag_amplitude)
    out["frequency"] = _rel(cycle.frequency, ref.frequency)
    return out


def _verdict(cycle, orbit, sim) -> str:
    label = "stable" if cycle.stable else "unstable"
    parts = [f"{label} cycle"]
    if orbit is not None:
        parts.append("no exact orbit" if not orbit.success else
                     f"exact orbit {'stable' if orbit.stable else 'unstable'}")
    if sim is not None:
        parts.append("the simulation decayed to rest" if sim.status is Status.DECAYED else
                     f"the simulation is {sim.status.code.replace('_', '-')}")
    return ", ".join(parts)


def _label(g, w) -> str:
    return f"{float(rad_s_to_rpm(w)):.0f} rpm" if g.units == "SI" else f"omega~ = {w:.4g}"


def _table_row(g, r: ComparisonRow) -> dict:
    si = g.units == "SI"
    out = {"rpm": float(rad_s_to_rpm(r.speed))} if si else {"omega": r.speed}
    names = list(g.fuselage.translations)
    ref = r.orbit if r.reference == "orbit" else r.simulation if r.reference else None
    length, lag_unit, f_unit = ("_m", "_deg", "_rad_s") if si else ("", "_rad", "")
    lag = math.degrees if si else float
    num = lambda v: None if v is None or not math.isfinite(v) else float(v)   # noqa: E731
    for c in names:
        out[f"{c}_approx{length}"] = None if r.cycle is None else num(r.cycle.amplitudes[c])
        out[f"{c}_exact{length}"] = None if ref is None else num(ref.amplitudes[c])
    out[f"lag_approx{lag_unit}"] = None if r.cycle is None else num(lag(r.cycle.lag_amplitude))
    out[f"lag_exact{lag_unit}"] = None if ref is None else num(lag(ref.lag_amplitude))
    out[f"frequency_approx{f_unit}"] = None if r.cycle is None else num(r.cycle.frequency)
    out[f"frequency_exact{f_unit}"] = None if ref is None else num(ref.frequency)
    for k in names + ["lag", "frequency"]:
        e = r.errors.get(k)
        out[f"error_{k}_pct"] = None if e is None else 100.0 * e
    out["reference"] = r.reference
    out["sim_status"] = None if r.simulation is None else r.simulation.status.code
    out["verdict"] = r.verdict
    return out
