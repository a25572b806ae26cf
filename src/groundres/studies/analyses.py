"""The analyses a sweep can run: ``point(model, omega) -> dict`` by name.

Each :class:`Analysis` wraps one engine of the package as a function of one
sweep point and declares the variables it returns, so the sweep can lay out
its labelled arrays before anything runs:

``linear``
    Multiblade eigenvalues, Eqs. (7)-(9): the critical (largest real part)
    eigenvalue's growth rate, frequency and damping ratio.
``lco``
    Every describing-function limit cycle, Eqs. (22), (23), (27)
    (:func:`groundres.nonlinear.polynomial.polynomial_cycles`), along a ``solution`` dimension.
``junction``
    The branch-junction blade damping (``groundres.nonlinear.junction``); independent of
    the rotor speed, so it has no ``omega`` dimension.
``simulation``
    Steady state of the nonlinear equations (21)-(23) by time integration
    (:func:`groundres.timedomain.simulate.simulate`), next to the describing function's
    prediction.
``equivalent``
    Any model with nonlinear elements: every equivalent-linearisation limit
    cycle (:func:`groundres.nonlinear.equivalent.equivalent_cycles`), with the
    hub's x and y amplitudes and the largest blade lag amplitude.
``motion``
    Any model: the steady state of the individual-blade (or multiblade)
    equations by time integration (:func:`groundres.timedomain.motion.simulate_ground`)
    and its classification.

The first four need the paper's form of the model (``paper_only``); the last
two take any model, in its own units (SI: m, rad, rad/s).

"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..errors import ModelError
from ..linear.modes import MODE_VOCABULARY

__all__ = ["Variable", "Analysis", "ANALYSES", "get_analysis"]


@dataclass(frozen=True)
class Variable:
    """One output of an analysis: netCDF dtype, fill value, units, meaning."""

    name: str
    dtype: str
    fill: float
    units: str
    long_name: str
    per_solution: bool = False


@dataclass(frozen=True)
class Analysis:
    """A sweep analysis: ``point(model, omega)`` returns ``{variable: value}``.

    Per-solution variables are returned as sequences (at most ``n_solutions``
    long, ascending amplitude); the others as scalars. An optional
    ``"success"`` (bool) and ``"message"`` (str) report a solver that ran but
    did not succeed; an exception marks the point failed with its reason.
    ``cost`` is a rough time per point (seconds, measured on a 2-core machine)
    used to size the chunks without a timing run. ``batch_function``, if set,
    names ``batch(model, omegas) -> list of dict``, the same results for many
    speeds of one model at once (vectorised). ``paper_only``: the analysis needs the
    paper's form of the model (x-only fuselage, identical blades) at every point; a
    sweep of another model is refused before it starts.
    """

    name: str
    variables: tuple[Variable, ...]
    module: str
    function: str
    uses_omega: bool = True
    n_solutions: int = 0
    doc: str = ""
    cost: float = 1e-3
    batch_function: str | None = None
    paper_only: bool = False

    @property
    def point(self) -> Callable:
        """The point function (imported on use, so a spec pickles to Dask workers)."""
        return getattr(importlib.import_module(self.module), self.function)

    @property
    def batch(self) -> Callable | None:
        """The vectorised point function, or None."""
        if self.batch_function is None:
            return None
        return getattr(importlib.import_module(self.module), self.batch_function)



# -- point functions -----------------------------------------------------------

def linear_point(model, omega: float) -> dict:
    """Critical root of the general model at omega~ ``omega`` (multiblade or Floquet).

    Multiblade (identical blades, n >= 3): the root of largest real part, its
    frequency and damping ratio and its mode, an index into
    :data:`groundres.linear.modes.MODE_VOCABULARY`. Floquet (dissimilar or two
    blades): the largest exponent real part; frequency and mode undefined (NaN, -1).
    Growth rate and frequency in the general model's unit (1/s for SI).
    """
    from ..linear.floquet import floquet_max_real
    from ..linear.modes import MODE_VOCABULARY, modal_response

    ground = model.ground
    w = float(model.ground_speed(omega))
    if not ground.has_multiblade_form:
        g = floquet_max_real(ground, w)
        return {"growth_rate": g, "frequency": np.nan, "damping_ratio": np.nan,
                "unstable": int(g > 0), "critical_mode": -1}
    resp = modal_response(ground, [w])
    crit = complex(resp.critical[0])
    label = resp.critical_label[0]
    mag = abs(crit)
    return {"growth_rate": crit.real, "frequency": abs(crit.imag),
            "damping_ratio": -crit.real / mag if mag > 0 else np.nan,
            "unstable": int(crit.real > 0),
            "critical_mode": MODE_VOCABULARY.index(label) if label in MODE_VOCABULARY else -1}


def lco_point(model, omega: float) -> dict:
    """Every describing-function limit cycle at ``omega`` (:func:`lco.polynomial_cycles`)."""
    return lco_batch(model, np.array([float(omega)]))[0]


def lco_batch(model, omegas) -> list[dict]:
    """:func:`lco_point` at many speeds of one model (:func:`lco.polynomial_response`, vectorised).

    A speed where the solutions could not be isolated is marked unsuccessful
    with the engine's message (its cycles are still stored).
    """
    from ..nonlinear.polynomial import polynomial_response

    resp = polynomial_response(_paper_model(model, "the lco analysis"), omegas)
    bounds = np.concatenate([[0], np.cumsum(resp.count)])   # entries sorted by speed
    out = []
    for i, w in enumerate(resp.speeds):
        k = slice(bounds[i], bounds[i + 1])
        tag = f"omega = {w:.17g}:"
        msg = "; ".join(m for m in resp.messages if m.startswith(tag))
        out.append({"n_solutions": int(resp.count[i]),
                    "frequency": resp.frequency[k].tolist(),
                    "amplitude": resp.amplitude[k].tolist(),
                    "stable": resp.stable[k].astype(int).tolist(),
                    "growth_slope": resp.growth_slope[k].tolist(),
                    "success": not msg, "message": msg})
    return out


def junction_point(model, omega: float) -> dict:
    """Junction blade damping of the LCO branches (:func:`junction.branch_junction`).

    Independent of ``omega`` (and of n0~); the model's nb is ignored.
    """
    from ..nonlinear.junction import branch_junction

    res = branch_junction(_paper_model(model, "the junction analysis"))
    out = {"nb_critical": res.nb, "omega_junction": res.omega,
           "frequency_junction": res.frequency, "amplitude_junction": res.amplitude}
    out.update(_success(res))
    return out


#: Simulation analysis: minimum integration length (nondimensional time; the
#: steady-state detection may run up to 4 times longer) and the fuselage start
#: x~(0) used where the describing function has no stable cycle.
SIMULATION_TAU = 1000.0
SIMULATION_X0 = 1.0


def simulation_point(model, omega: float) -> dict:
    """Steady state of Eqs. (21)-(23) by :func:`groundres.timedomain.simulate.simulate` (Fig. A1).

    Starts on the largest describing-function cycle (``lco:upper``, ``start``
    1) when a stable one exists, else from ``x~ = SIMULATION_X0`` at rest
    (``start`` 0), and records the settled amplitude (half peak-to-peak), its
    first harmonic (the describing function's quantity) and frequency next to
    the describing function's prediction. A motion still drifting at the time
    cap, diverging or failing is recorded as unsuccessful with the reason.
    """
    from ..nonlinear.polynomial import polynomial_cycles
    from ..timedomain.simulate import simulate

    omega = float(omega)
    model = _paper_model(model, "the simulation analysis")
    cycles = polynomial_cycles(model, omega).cycles
    stable = bool(cycles) and cycles[-1].stable
    init = "lco:upper" if stable else f"x0={SIMULATION_X0!r}"
    res = simulate(model, omega, tau=SIMULATION_TAU, init=init)
    from ..status import Status
    from ..timedomain.simulate import OUTCOMES

    ok = res.success
    return {"amplitude": res.amplitude, "harmonic1": float(res.harmonics[0]) if
            res.status is not Status.DECAYED else 0.0, "frequency": res.frequency,
            "growth_rate": res.growth_rate, "sim_status": OUTCOMES.index(res.status),
            "start": int(stable),
            "df_amplitude": cycles[-1].amplitude if stable else 0.0,
            "df_frequency": cycles[-1].frequency if stable else np.nan,
            "success": ok, "message": "" if ok else f"{res.status.code}: {res.message}"}


def equivalent_point(model, omega: float) -> dict:
    """Every equivalent-linearisation cycle of the general model at ``omega`` (any model).

    Amplitudes of the hub in x and y (m for an SI model), the largest blade lag
    amplitude (rad) and the frequency (rad/s) of each cycle, ascending in size,
    with its stability. A speed where a cycle's status is not a success is marked
    unsuccessful with the engine's messages.
    """
    from ..nonlinear.equivalent import equivalent_cycles

    # a model without nonlinear elements: equivalent_cycles raises ModelError (point failed)
    res = equivalent_cycles(model.ground, float(model.ground_speed(omega)))
    cyc = res.cycles
    return {"n_solutions": len(cyc), "frequency": [c.frequency for c in cyc],
            "hub_amplitude_x": [c.hub_amplitudes[0] for c in cyc],
            "hub_amplitude_y": [c.hub_amplitudes[1] for c in cyc],
            "lag_amplitude": [c.lag_amplitude for c in cyc],
            "stable": [int(c.stable) for c in cyc],
            "success": res.success, "message": "; ".join(res.messages)}


def motion_point(model, omega: float) -> dict:
    """Steady state of the general model at ``omega`` by time integration (any model).

    :func:`groundres.timedomain.motion.simulate_ground` from its default start:
    the classification (``sim_status``), half peak-to-peak amplitudes of the hub
    and the largest blade lag angle over the settled window, the dominant
    frequency and the envelope exponent. Decayed and diverged motions are answers
    (success); a motion still drifting at the time cap, or a failed integration,
    is unsuccessful.
    """
    from ..status import Status
    from ..timedomain.motion import simulate_ground
    from ..timedomain.simulate import OUTCOMES

    res = simulate_ground(model.ground, float(model.ground_speed(omega)))
    ok = res.success or res.status in (Status.DECAYED, Status.DIVERGED)
    return {"sim_status": OUTCOMES.index(res.status) if res.status in OUTCOMES
            else OUTCOMES.index(Status.FAILED),
            "hub_amplitude_x": res.hub_amplitudes[0], "hub_amplitude_y": res.hub_amplitudes[1],
            "lag_amplitude": res.lag_amplitude, "frequency": res.frequency,
            "growth_rate": res.growth_rate,
            "success": ok, "message": "" if ok else f"{res.status.code}: {res.message}"}


def _paper_model(model, what):
    """The paper's PaperForm of a sweep point (or the PaperForm itself)."""
    return model.require_rotorcraft(what) if hasattr(model, "require_rotorcraft") else model


def _success(res) -> dict:
    ok = bool(getattr(res, "success", True))
    return {"success": ok, "message": "" if ok else str(getattr(res, "message", ""))}


_I8, _F8 = "int8", "float64"
#: timedomain.simulate.OUTCOMES, by index (checked in tests/studies/test_run.py)
_SIM_STATUS = "0 periodic, 1 quasi-periodic, 2 decayed, 3 diverged, 4 not settled, 5 failed"
ANALYSES = {
    "linear": Analysis("linear", (
        Variable("growth_rate", _F8, np.nan, "1", "real part of the critical eigenvalue"),
        Variable("frequency", _F8, np.nan, "1", "frequency of the critical eigenvalue"),
        Variable("damping_ratio", _F8, np.nan, "1", "damping ratio of the critical mode"),
        Variable("unstable", _I8, -1, "1", "1 if linearly unstable"),
        Variable("critical_mode", _I8, -1, "1",
                 "critical mode, index into groundres.linear.modes.MODE_VOCABULARY: "
                 + ", ".join(f"{k} {n}" for k, n in enumerate(MODE_VOCABULARY))),
    ), __name__, "linear_point", doc="multiblade eigenvalues, Eqs. (7)-(9)", cost=3e-4),
    "lco": Analysis("lco", (
        Variable("n_solutions", "int16", -1, "1", "number of limit cycles"),
        Variable("frequency", _F8, np.nan, "1", "limit-cycle frequency a~", True),
        Variable("amplitude", _F8, np.nan, "1", "fuselage amplitude X~", True),
        Variable("stable", _I8, -1, "1", "1 stable, 0 unstable (quasi-linear)", True),
        Variable("growth_slope", _F8, np.nan, "1", "d Re(s) / d X~", True),
    ), __name__, "lco_point", n_solutions=10,
        doc="describing-function limit cycles, Eqs. (22), (23), (27)", cost=5e-5,
        batch_function="lco_batch", paper_only=True),
    "junction": Analysis("junction", (
        Variable("nb_critical", _F8, np.nan, "1", "junction blade damping nb~"),
        Variable("omega_junction", _F8, np.nan, "1", "rotor speed at the junction"),
        Variable("frequency_junction", _F8, np.nan, "1", "frequency at the junction"),
        Variable("amplitude_junction", _F8, np.nan, "1", "X~ at the junction (model's n0~)"),
    ), __name__, "junction_point", uses_omega=False, doc="branch junction (Fig. 13)",
        cost=5e-3, paper_only=True),
    "simulation": Analysis("simulation", (
        Variable("amplitude", _F8, np.nan, "1", "settled fuselage amplitude X~ (half p-p)"),
        Variable("harmonic1", _F8, np.nan, "1", "first-harmonic amplitude of x~"),
        Variable("frequency", _F8, np.nan, "1", "settled frequency a~"),
        Variable("growth_rate", _F8, np.nan, "1", "envelope exponent of the transient"),
        Variable("sim_status", _I8, -1, "1", _SIM_STATUS),
        Variable("start", _I8, -1, "1", "1 from the upper stable DF cycle, 0 from x~0"),
        Variable("df_amplitude", _F8, np.nan, "1", "describing-function amplitude X~"),
        Variable("df_frequency", _F8, np.nan, "1", "describing-function frequency a~"),
    ), __name__, "simulation_point", doc="time integration of Eqs. (21)-(23)", cost=0.03,
        paper_only=True),
    "equivalent": Analysis("equivalent", (
        Variable("n_solutions", "int16", -1, "1", "number of limit cycles"),
        Variable("frequency", _F8, np.nan, "rad/s (model units)", "limit-cycle frequency",
                 True),
        Variable("hub_amplitude_x", _F8, np.nan, "m (model units)", "hub amplitude in x",
                 True),
        Variable("hub_amplitude_y", _F8, np.nan, "m (model units)", "hub amplitude in y",
                 True),
        Variable("lag_amplitude", _F8, np.nan, "rad", "largest blade lag amplitude", True),
        Variable("stable", _I8, -1, "1", "1 stable, 0 unstable", True),
    ), __name__, "equivalent_point", n_solutions=10,
        doc="equivalent-linearisation limit cycles of any model", cost=1.0),
    "motion": Analysis("motion", (
        Variable("sim_status", _I8, -1, "1", _SIM_STATUS),
        Variable("hub_amplitude_x", _F8, np.nan, "m (model units)",
                 "settled hub amplitude in x (half peak-to-peak)"),
        Variable("hub_amplitude_y", _F8, np.nan, "m (model units)",
                 "settled hub amplitude in y (half peak-to-peak)"),
        Variable("lag_amplitude", _F8, np.nan, "rad", "largest settled blade lag amplitude"),
        Variable("frequency", _F8, np.nan, "rad/s (model units)", "dominant frequency"),
        Variable("growth_rate", _F8, np.nan, "1/s (model units)",
                 "envelope exponent of the transient"),
    ), __name__, "motion_point", doc="time integration of any model", cost=1.0),
}


def get_analysis(name: str) -> Analysis:
    """The analysis ``name``; ModelError listing the names if it is unknown."""
    if name not in ANALYSES:
        raise ModelError(f"analysis must be one of {sorted(ANALYSES)}, got {name!r}")
    return ANALYSES[name]
