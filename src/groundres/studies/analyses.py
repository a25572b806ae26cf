"""The analyses a sweep can run, one per question: ``point(model, speed) -> dict`` by name.

Each :class:`Analysis` wraps one function of the package as a function of one sweep
point (a model, a rotor speed in the model's unit) and declares the variables it
returns, in the model's units (:data:`UNITS`), so that the sweep lays out its arrays
before anything runs:

``linear``
    The critical root: multiblade eigenvalues (:func:`groundres.linear.modes.modal_response`,
    Eqs. 7-9 in general) with its frequency, damping ratio and mode; Floquet exponents
    for dissimilar or two blades (:func:`groundres.linear.bands.growth_rate`).
``lco``
    Every limit cycle, along a ``solution`` dimension
    (:func:`groundres.nonlinear.limit_cycles.limit_cycles`: the paper's polynomial
    enumeration, Eqs. 22-28, vectorised over the speeds, or equivalent linearisation).
``junction``
    The branch-junction blade damping (:func:`groundres.nonlinear.junction.branch_junction`,
    Figs. 12-13): the paper's form only; no speed dimension.
``simulation``
    The steady state by time integration (``groundres.timedomain.simulate.simulate``)
    and its class as the point's status (``periodic``, ``quasi_periodic``,
    ``decayed``, ``diverged``, ``not_settled``), started on the largest stable limit
    cycle where the paper's enumeration finds one at once (Fig. A1), else from the
    simulation's default disturbance.

A point's ``"status"`` (a :class:`~groundres.status.Status`, stored by name) and
``"message"`` report a solver that ran but did not succeed; an exception marks the
point ``"failed"`` with its reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..errors import ModelError
from ..linear.bands import growth_rate, method_for
from ..linear.modes import MODE_VOCABULARY, growing, modal_response
from ..model.multiblade import inverse_coleman
from ..nonlinear.junction import branch_junction, junction_problem
from ..nonlinear.limit_cycles import limit_cycles, methods_for
from ..timedomain.forms import multiblade_applies

__all__ = ["Variable", "Analysis", "ANALYSES", "get_analysis", "UNITS"]

#: units of a variable by kind: (a model in SI units, one in the paper's scaled units)
UNITS = {"speed": ("rad/s", "omega~"), "length": ("m", "x~"), "rate": ("1/s", "1/tau"),
         "rad": ("rad", "rad"), "1": ("1", "1")}


@dataclass(frozen=True)
class Variable:
    """One output of an analysis: netCDF dtype, fill value, unit kind (:data:`UNITS`),
    meaning."""

    name: str
    dtype: str
    fill: float
    units: str
    long_name: str
    per_solution: bool = False

    def unit(self, model_units: str) -> str:
        """The unit for a model in ``"SI"`` or ``"scaled"`` units."""
        return UNITS[self.units][model_units != "SI"]


@dataclass(frozen=True)
class Analysis:
    """A sweep analysis: ``point(model, speed)`` returns ``{variable: value}``.

    Per-solution variables are returned as sequences (ascending amplitude), the others
    as scalars, with an optional ``"status"`` (:class:`~groundres.status.Status`) and
    ``"message"``. ``batch(model, speeds) -> dict``, in place of ``point``, gives the
    same for many speeds of one model at once as columns (a value per speed;
    per-solution variables an array (speeds, solutions) padded with NaN; ``status``
    and ``message`` lists). ``requires(model)`` raises ModelError (one sentence why)
    where the analysis does not apply, so that a sweep is refused before it starts;
    ``method(model)`` names the method used on ``model``. ``cost``: seconds per point
    on a 2-core machine, a number or one per method, to size the chunks without a
    timing run. ``solves_for``: the grid parameters the analysis solves for, whose
    given value it ignores (the junction's blade damping), so that a grid over them is
    refused. A spec names its analysis (a key of :data:`ANALYSES`), so that it pickles
    to Dask workers.
    """

    name: str
    variables: tuple[Variable, ...]
    point: Callable | None = None
    batch: Callable | None = None
    requires: Callable | None = None
    method: Callable = lambda model: None
    uses_speed: bool = True
    solves_for: tuple = ()
    n_solutions: int = 0
    cost: float | dict = 1e-3

    def check(self, model) -> None:
        if self.requires is not None:
            self.requires(model)

    def cost_for(self, model) -> float:
        return self.cost[self.method(model)] if isinstance(self.cost, dict) else self.cost


# -- linear ------------------------------------------------------------------------

def linear_point(model, speed: float) -> dict:
    """The critical root at ``speed`` (module docstring); growth rate and frequency in the
    model's unit (1/s, rad/s for SI). Floquet: the largest exponent's real part only
    (frequency, damping ratio and mode undefined: NaN, -1)."""
    if method_for(model) == "floquet":
        g = growth_rate(model, speed)
        return {"growth_rate": g, "unstable": int(growing(g, "floquet"))}
    resp = modal_response(model, [speed])
    root, label = complex(resp.critical[0]), resp.critical_label[0]
    mag = abs(root)
    return {"growth_rate": root.real, "frequency": abs(root.imag),
            "damping_ratio": -root.real / mag if mag > 0 else np.nan,
            "unstable": int(growing(root.real, "multiblade")),
            "critical_mode": MODE_VOCABULARY.index(label) if label in MODE_VOCABULARY else -1}


# -- limit cycles --------------------------------------------------------------------

def lco_check(model) -> None:
    if not model.elements:
        raise ModelError(f"the lco analysis needs a nonlinear element; {model.name!r} is "
                         f"linear (no limit cycle to find)")


def lco_batch(model, speeds) -> dict:
    """Every limit cycle at each of ``speeds`` as columns (one call of ``limit_cycles``:
    the paper's enumeration is vectorised). Its status is that of the whole call, so where
    it is not a success (or a speed repeats) the speeds are redone one by one."""
    speeds = np.asarray(speeds, dtype=float)
    res = limit_cycles(model, speeds)
    if speeds.size > 1 and (not res.success or np.unique(speeds).size != speeds.size):
        raise ArithmeticError("the batch's status is not one speed's")
    cyc, counts = res.cycles, res.counts        # the cycles in the order of the speeds
    lag = np.array([c.lag_amplitudes for c in cyc], dtype=float).reshape(len(cyc),
                                                                          model.n_blades)
    values = {"frequency": [c.frequency for c in cyc], "amplitude": [c.amplitude for c in cyc],
              "hub_amplitude_x": [c.hub_amplitudes[0] for c in cyc],
              "hub_amplitude_y": [c.hub_amplitudes[1] for c in cyc],
              "lag_amplitude": np.where(np.isfinite(lag).all(axis=1), lag.max(axis=1,
                                        initial=-np.inf), np.nan),
              "stable": [c.stable for c in cyc],
              "growth_slope": [c.details.get("growth_slope", math.nan) for c in cyc]}
    slot = np.arange(len(cyc)) - np.repeat(np.cumsum(counts) - counts, counts)
    out = {"n_solutions": counts, "status": [res.status] * speeds.size,
           "message": ["" if res.success else res.message] * speeds.size}
    for name, v in values.items():
        column = np.full((speeds.size, max(counts.max(initial=0), 1)), np.nan)
        column[np.repeat(np.arange(speeds.size), counts), slot] = v
        out[name] = np.where(np.isnan(column), -1, column) if name == "stable" else column
    return out


# -- the branch junction ----------------------------------------------------------------

def junction_check(model):
    """The model's paper form (identical blades), or ModelError."""
    paper = model.paper
    if paper is None or not paper.is_isotropic:
        raise ModelError(f"the junction analysis needs the paper's form with identical blades "
                         f"(fuselage in x only, one gear damper in x); {model.name!r} has "
                         f"none: sweep it with the lco analysis instead")
    why = junction_problem(paper)
    if why is not None:                     # every point failed with branch_junction's
        raise ModelError(f"the junction analysis of {model.name!r} does not apply: {why}; "
                         f"sweep it with the lco analysis instead")
    return paper


def junction_point(model, speed: float) -> dict:
    """Junction blade damping of the limit-cycle branches; independent of the speed (and of
    n0~); the model's nb is ignored. The paper's scaled numbers (nb~, omega~, a~, X~)."""
    res = branch_junction(junction_check(model))
    return {"nb_critical": res.nb, "omega_junction": res.omega,
            "frequency_junction": res.frequency, "amplitude_junction": res.amplitude,
            "status": res.status, "message": res.message}


# -- simulation -------------------------------------------------------------------------

def simulation_point(model, speed: float) -> dict:
    """The steady state at ``speed`` by time integration (module docstring).

    Half peak-to-peak amplitudes over the settled window (0 when the motion decayed),
    the dominant frequency, the envelope exponent and the simulation's class as the
    point's status; ``start`` 1 and the cycle's amplitude and frequency when it started
    on a limit cycle, 0 and NaN otherwise.
    """
    cycle = _start_cycle(model, speed)
    res = _simulate(model, speed, None if cycle is None else _cycle_state(model, cycle))
    lag = np.asarray(res.lag_amplitudes, dtype=float)
    return {"amplitude": res.amplitudes[model.fuselage.names[0]],
            "hub_amplitude_x": res.hub_amplitudes[0], "hub_amplitude_y": res.hub_amplitudes[1],
            "lag_amplitude": float(lag.max()) if lag.size else math.nan,
            "frequency": res.frequency, "growth_rate": res.growth_rate,
            "modulation": getattr(res, "modulation", math.nan), "start": int(cycle is not None),
            "cycle_amplitude": math.nan if cycle is None else cycle.amplitude,
            "cycle_frequency": math.nan if cycle is None else cycle.frequency,
            "status": res.status, "message": res.message}


def _start_cycle(model, speed):
    """The largest stable limit cycle, where the paper's enumeration finds it at once (an
    equivalent linearisation costs as much as the simulation), else None."""
    if "polynomial" not in methods_for(model):
        return None
    stable = [c for c in limit_cycles(model, speed, method="polynomial").cycles
              if c.stable and c.mode is not None]
    return stable[-1] if stable else None


def _cycle_state(model, cycle) -> dict:
    """The cycle's state at t = 0 as a start: q = Re(mode), q' = Re(i f mode) in
    multiblade coordinates, the blade angles by the inverse Coleman transform at azimuth
    0 (:func:`~groundres.model.multiblade.inverse_coleman`; lag angles in degrees)."""
    m, names = model.n_body, model.fuselage.names
    q, rate = cycle.mode.real, (1j * cycle.frequency * cycle.mode).real
    ic = inverse_coleman(model.n_blades, 0.0)
    zeta = ic.matrix @ q[m:]
    zeta_dot = ic.matrix @ rate[m:] + cycle.speed * ic.rate @ q[m:]
    out = {}
    for j, name in enumerate(names):
        out[name], out[f"{name}_dot"] = float(q[j]), float(rate[j])
    for k in range(model.n_blades):
        out[f"lag{k + 1}"] = math.degrees(zeta[k])
        out[f"lag{k + 1}_dot"] = math.degrees(zeta_dot[k])
    return out


#: Least simulated time, in the paper's time unit tau = p0 t (the paper's Fig. A1 runs;
#: the simulation goes on, up to 4 times longer, until the motion settles)
SIMULATION_TAU = 1000.0


def _simulate(model, speed, init):
    """:func:`groundres.timedomain.simulate.simulate` for :data:`SIMULATION_TAU` in the
    model's time unit."""
    from ..timedomain.simulate import simulate

    kwargs = {"t_end": SIMULATION_TAU / model.reference_frequency}
    if init is not None:
        kwargs["init"] = init
    return simulate(model, speed, **kwargs)


_I8, _F8 = "int8", "float64"
ANALYSES = {
    "linear": Analysis("linear", (
        Variable("growth_rate", _F8, np.nan, "rate", "real part of the critical root"),
        Variable("frequency", _F8, np.nan, "speed", "frequency of the critical root"),
        Variable("damping_ratio", _F8, np.nan, "1", "damping ratio of the critical root"),
        Variable("unstable", _I8, -1, "1", "1 if linearly unstable"),
        Variable("critical_mode", _I8, -1, "1",
                 "critical mode, index into groundres.linear.modes.MODE_VOCABULARY: "
                 + ", ".join(f"{k} {n}" for k, n in enumerate(MODE_VOCABULARY))),
    ), linear_point, method=method_for, cost={"multiblade": 3e-4, "floquet": 0.05}),
    "lco": Analysis("lco", (
        Variable("n_solutions", "int16", -1, "1", "number of limit cycles"),
        Variable("frequency", _F8, np.nan, "speed", "limit-cycle frequency", True),
        Variable("amplitude", _F8, np.nan, "length",
                 "amplitude of the first fuselage coordinate (half peak-to-peak)", True),
        Variable("hub_amplitude_x", _F8, np.nan, "length", "hub amplitude in x", True),
        Variable("hub_amplitude_y", _F8, np.nan, "length", "hub amplitude in y", True),
        Variable("lag_amplitude", _F8, np.nan, "rad", "largest blade lag amplitude", True),
        Variable("stable", _I8, -1, "1", "1 stable, 0 unstable", True),
        Variable("growth_slope", _F8, np.nan, "1",
                 "d Re(s) / d amplitude of the method (its own units)", True),
    ), batch=lco_batch, requires=lco_check, method=lambda model: methods_for(model)[0],
        n_solutions=10, cost={"polynomial": 5e-5, "hb": 2.0, "el": 1.0}),
    "junction": Analysis("junction", (
        Variable("nb_critical", _F8, np.nan, "1", "junction blade damping nb~"),
        Variable("omega_junction", _F8, np.nan, "1", "rotor speed omega~ at the junction"),
        Variable("frequency_junction", _F8, np.nan, "1", "frequency a~ at the junction"),
        Variable("amplitude_junction", _F8, np.nan, "1", "X~ at the junction (model's n0~)"),
    ), junction_point, requires=junction_check, uses_speed=False, cost=5e-3,
        solves_for=("nb", "lag_damper"), method=lambda model: "polynomial"),
    "simulation": Analysis("simulation", (
        Variable("amplitude", _F8, np.nan, "length",
                 "settled amplitude of the first fuselage coordinate (half peak-to-peak)"),
        Variable("hub_amplitude_x", _F8, np.nan, "length", "settled hub amplitude in x"),
        Variable("hub_amplitude_y", _F8, np.nan, "length", "settled hub amplitude in y"),
        Variable("lag_amplitude", _F8, np.nan, "rad", "largest settled blade lag amplitude"),
        Variable("frequency", _F8, np.nan, "speed", "dominant frequency"),
        Variable("growth_rate", _F8, np.nan, "rate", "envelope exponent of the transient"),
        Variable("modulation", _F8, np.nan, "1", "amplitude modulation of the settled motion"),
        Variable("start", _I8, -1, "1", "1 from the largest stable limit cycle, 0 from the "
                                         "default disturbance"),
        Variable("cycle_amplitude", _F8, np.nan, "length", "amplitude of the start cycle"),
        Variable("cycle_frequency", _F8, np.nan, "speed", "frequency of the start cycle"),
    ), simulation_point, cost=0.1,
        method=lambda model: "multiblade" if multiblade_applies(model) else "blades"),
}


def get_analysis(name: str) -> Analysis:
    """The analysis ``name``; ModelError listing the names if it is unknown."""
    if name not in ANALYSES:
        raise ModelError(f"analysis must be one of {sorted(ANALYSES)}, got {name!r}")
    return ANALYSES[name]
