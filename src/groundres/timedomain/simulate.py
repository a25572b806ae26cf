"""Time simulation of any model at a constant rotor speed, to its steady state.

:func:`simulate` integrates the model's equations of motion with the compiled kernel in one
of the forms of :mod:`groundres.timedomain.forms` (``method``): the multiblade equations
where they hold (identical blades, linear kinematics, velocity laws on fuselage coordinates;
for a model of the paper's form these are Tongue's Eqs. 21-23, the fast path), the
individual-blade equations otherwise (any model; ``kinematics`` ``"exact"`` is Eq. A1,
``"second_order"`` Eq. A2). It runs at least ``t_end``, checking the motion for runaway
growth every few periods (:func:`~groundres.timedomain.steady.runaway`, the ceiling), then
continues in chunks of ``t_end / 2`` until the verdict
(:func:`~groundres.timedomain.steady.verdict` on the fuselage coordinate that moves most)
or ``t_max``. A settled motion is measured over a final window of a whole number of
periods, at least ``n_window`` and a quarter of the run (the envelope of a modulated
motion), on a torus long enough to cover it (:func:`torus_revolutions`): half
peak-to-peak amplitudes, frequency, harmonics, modulation
(:func:`~groundres.timedomain.steady.measures`).

Everything is in the model's units: SI (s, m, rad, rad/s) for a helicopter, the paper's
scaled units (tau, x~, omega~) for the paper's model; the states are always the
individual-blade coordinates ``(q, zeta, q', zeta')``, whatever form was integrated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel, as_model, model_speeds
from ..nonlinear.limit_cycles import SteadyAmplitudes
from ..numerics.integrate import output_grid, storable_end
from ..numerics.spectra import cycles
from ..status import Status
from ..validation import MAX_SPEED, check_int, check_real
from .forms import form_for, lags_known
from .kernel import check_atol, check_rtol, integrate
from .starts import default_init, initial_state
from .steady import (dominant_coordinate, growth, measures, modulation_noise, runaway,
                     verdict)

__all__ = ["shortest_time", "Simulation", "simulate", "check_settings", "OUTCOMES",
           "torus_revolutions"]

#: the steady-state classes of a simulation (its ``status``)
OUTCOMES = (Status.PERIODIC, Status.QUASI_PERIODIC, Status.DECAYED, Status.DIVERGED,
            Status.NOT_SETTLED, Status.FAILED)
#: the shortest run: this many output samples (half a period of the fastest motion)
_MIN_SAMPLES = 16
_PROBE = 10          # periods of the slowest fuselage mode between runaway checks


@dataclass(frozen=True, eq=False)
class Simulation(SteadyAmplitudes):
    """One simulation and its steady state (module docstring), in the model's units.

    Attributes
    ----------
    model : GroundModel
    speed : float
        Rotor speed (rad/s, or omega~).
    method, kinematics : str
        ``"multiblade"`` or ``"blades"``; ``"linear"``, ``"exact"`` or ``"second_order"``.
    init : dict
        The start: coordinate -> value (fuselage in model units, ``lagK`` in degrees,
        ``NAME_dot`` rates), nonzero entries; passing it back as ``init`` repeats the run.
    t, states : ndarray (T,), (T, 2 (m + n))
        Sample times and individual-blade states ``(q, zeta, q', zeta')``.
    amplitudes : dict
        Fuselage coordinate -> half peak-to-peak over the final window; 0.0 when decayed
        (measured), NaN when not measured (diverged, failed).
    hub_amplitudes : (float, float)
        Of the hub's x and y motion.
    lag_amplitudes : ndarray (n,)
        Each blade's lag amplitude, rad.
    frequency : float
        Dominant angular frequency of the fuselage motion (NaN when decayed or not measured).
    harmonics : ndarray (h,)
        Amplitudes of harmonics 1..h of the dominant fuselage coordinate over the final
        window (a whole number of periods); empty unless periodic.
    modulation : float
        Spread of the cycle maxima of that coordinate over the final window,
        ``(max - min) / (max + min)`` (NaN when not measured).
    growth_rate : float
        Envelope exponent of the transient (per model time unit): the divergence rate
        when diverged.
    status : Status
        One of :data:`OUTCOMES`: ``PERIODIC``, ``QUASI_PERIODIC``, ``DECAYED`` and
        ``DIVERGED`` are answers; ``NOT_SETTLED`` (values from the last window) and
        ``FAILED`` are not.
    window : (int, int)
        Sample range of the final window (empty when none).
    """

    model: GroundModel = field(repr=False)
    speed: float
    method: str
    kinematics: str
    init: dict
    t: np.ndarray = field(repr=False)
    states: np.ndarray = field(repr=False)
    amplitudes: dict
    hub_amplitudes: tuple
    lag_amplitudes: np.ndarray
    frequency: float
    harmonics: np.ndarray
    modulation: float
    growth_rate: float
    status: Status
    message: str
    nfev: int
    window: tuple = field(repr=False, default=())

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        """Scalars in the model's units (NaN as None)."""
        return {"speed": self.speed, "method": self.method, "kinematics": self.kinematics,
                "init": dict(self.init), "status": self.status.code, "success": self.success,
                "message": self.message, "amplitudes": _clean(self.amplitudes),
                "hub_amplitudes": _clean(list(self.hub_amplitudes)),
                "lag_amplitudes_rad": _clean(self.lag_amplitudes.tolist()),
                "frequency": _clean(self.frequency), "harmonics": self.harmonics.tolist(),
                "modulation": _clean(self.modulation), "growth_rate": _clean(self.growth_rate),
                "time": float(self.t[-1]) if self.t.size else 0.0, "nfev": self.nfev}


def _clean(v):
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_clean(x) for x in v]
    return float(v) if math.isfinite(v) else None


# -- the run -------------------------------------------------------------------------------
def _fuselage_frequencies(g: GroundModel) -> np.ndarray:
    w2 = np.linalg.eigvals(np.linalg.solve(g.body_mass, g.fuselage.stiffness)).real
    return np.sqrt(np.maximum(w2, 0.0))


class _Run:
    """The history so far, in model time and individual-blade states."""

    def __init__(self, form, y0_kernel, y0, speed, opts):
        self.form, self.w, self.o = form, speed, opts
        self.ts, self.ys = [np.zeros(1)], [y0[None, :]]
        self.t0, self.y, self.nfev, self.steps = 0.0, y0_kernel, 0, 0
        self.peak, self.message = 0.0, ""

    def advance(self, t1: float) -> bool:
        """Integrate to ``t1`` (the grid's last point below it); False on a failure."""
        c, dt = self.form.clock, self.o["dt"]
        grid = output_grid(self.t0, t1, dt)
        budget = max(200_000, 50 * self.steps)       # a runaway stiffens: stop it early
        res = integrate(self.form.params, self.y, (c * self.t0, c * float(grid[-1])),
                        rtol=self.o["rtol"], atol=self.o["atol"], t_eval=c * grid,
                        max_steps=budget)
        self.nfev += res.nfev
        self.steps = self.steps or res.nfev // 12      # the first probe's: the normal cost
        t = res.t / c
        self.ts.append(t)
        self.ys.append(self.form.blades(res.y.T, self.w * t, np.full(t.size, self.w)))
        if res.success:
            self.t0, self.y = float(t[-1]), res.y_final
        else:
            self.status, self.message = res.status, res.message
        return res.success

    def history(self):
        return np.concatenate(self.ts), np.vstack(self.ys)

    def tail(self, pieces: int):
        """The last ``pieces`` integrations (no copy of the whole history)."""
        return np.concatenate(self.ts[-pieces:]), np.vstack(self.ys[-pieces:])


def _integrate(run: _Run, m: int, o: dict):
    """Probes and chunks until the verdict: ``(status, message)``."""
    t_end, t_max, ceiling = o["t_end"], o["t_max"], o["ceiling"]
    next_check = t_end
    while True:
        t1 = min(next_check, run.t0 + o["probe"])
        if not run.advance(t1):
            t, s = run.history()
            ok = np.all(np.isfinite(s), axis=1)
            grows = run.status is Status.NONFINITE or _growing(t[ok], s[ok], m)
            return (Status.DIVERGED, f"The motion grew without bound: the integrator stopped "
                    f"on the growing motion at t = {run.t0:.6g} ({run.message})") if grows \
                else (Status.FAILED, run.message)
        last = run.ys[-1]
        if not np.all(np.isfinite(last)) or np.max(np.abs(last[:, :last.shape[1] // 2])) \
                > ceiling:
            return Status.DIVERGED, (f"{Status.DIVERGED.message} (a displacement beyond "
                                     f"{ceiling:g} by t = {run.t0:.6g})")
        run.peak = max(run.peak, float(np.max(np.abs(last[:, :m]))))
        if run.t0 < next_check - o["dt"]:
            t, s = run.tail(4)
            if t.size > 16 and runaway(t, s[:, dominant_coordinate(t, s, m)], ceiling):
                return Status.DIVERGED, ("The motion grew without bound: steady exponential "
                                         f"growth past a tenth of the ceiling by t = "
                                         f"{run.t0:.6g}")
            continue
        t, s = run.history()
        recent = t >= 0.5 * run.t0
        j = dominant_coordinate(t, s, m)
        status = verdict(t[recent], s[recent, j], o["n_window"], o["settle_tol"], o["floor"],
                         run.peak)
        if status is not None:
            return status, status.message
        if run.t0 >= t_max - o["dt"]:
            return Status.NOT_SETTLED, Status.NOT_SETTLED.message
        next_check = min(run.t0 + 0.5 * t_end, t_max)


def _growing(t, s, m) -> bool:
    if t.size < 16:
        return False
    x = s[:, dominant_coordinate(t, s, m)]
    a = cycles(t, x, level=0.0).amplitude
    return bool(a.size >= 3 and a[-1] > a[0])


def _final_window(run: _Run, m: int, o: dict, torus: bool = False):
    """Whole periods of the settled motion on an exact grid; ``(window, periods)`` or None.
    ``torus``: the motion lives on the torus of its frequency and the rotor's (a model that
    is not autonomous): the window covers it (:func:`torus_revolutions`), within ``t_max``."""
    t, s = run.history()
    recent = t >= 0.5 * t[-1]
    j = dominant_coordinate(t, s, m)
    cyc = cycles(t[recent], s[recent, j])
    k = min(o["n_window"], len(cyc))
    if k < 1:
        return None
    period = float(np.mean(cyc.period[-k:]))
    periods = max(o["n_window"], int(math.ceil(0.25 * t[-1] / period)))
    if torus:                       # the torus (a, W): long enough to cover it
        revolutions = torus_revolutions(2.0 * math.pi / (period * run.w),
                                        int(periods * period * run.w / (2.0 * math.pi)))
        span = min(revolutions * 2.0 * math.pi / run.w, o["t_max"])
        periods = max(periods, int(math.ceil(span / period)))
    per = max(4 * o["samples_per_period"], int(math.ceil(period / o["dt"])))
    start = t.size - 1
    grid = t[-1] + period * np.arange(1, periods * per + 1) / per
    c = run.form.clock
    res = integrate(run.form.params, run.y, (c * t[-1], c * float(grid[-1])),
                    rtol=o["rtol"], atol=o["atol"], t_eval=c * grid)
    run.nfev += res.nfev
    if not res.success:
        return None
    tt = res.t / c
    run.ts.append(tt)
    run.ys.append(run.form.blades(res.y.T, run.w * tt, np.full(tt.size, run.w)))
    return (start, start + 1 + tt.size), periods


#: the widest gap (turns of the self-excited angle) a torus's final window leaves between
#: its once-per-revolution samples: the maximum over the window is then within about
#: (pi gap)^2 / 2 = 3e-5 of the torus's for its first harmonic
TORUS_GAP = 1.0 / 400.0


def torus_revolutions(ratio: float, least: int, most: int = 1 << 20) -> int:
    """Revolutions (at least ``least``) whose once-per-revolution samples of an angle turning
    ``ratio`` turns a revolution leave no gap wider than :data:`TORUS_GAP` turns (at most
    ``most``). Near a low-order resonance (hammond1974_failed at 260 rpm: 0.70599, 12/17 +
    1.1e-4) the samples fill the circle only slowly: 17 points that drift by 0.0019 turns
    every 17 revolutions, over 500 revolutions (a quarter of the run's 48 s read x 0.7 %
    low against the torus, a 600 s window)."""
    frac = ratio % 1.0
    k = max(int(least), 1)
    while k < most:
        x = np.sort((np.arange(k) * frac) % 1.0)
        if x.size > 1 and max(float(np.max(np.diff(x))), 1.0 - x[-1] + x[0]) <= TORUS_GAP:
            return k
        k *= 2
    return most


def shortest_time(model, speed: float, samples_per_period: int = 32) -> float:
    """The least ``t_end`` :func:`simulate` takes at ``speed`` (model time): 16 output
    samples, half a period of the fastest motion (the fastest fuselage mode plus the
    rotor speed)."""
    g = as_model(model)
    high = float(np.max(_fuselage_frequencies(g)))
    return _MIN_SAMPLES * 2.0 * math.pi / (samples_per_period * (high + float(speed)))


#: simulate's settings that depend on neither the speed nor the start: name -> check
_SETTINGS = {
    "rtol": check_rtol,
    "atol": check_atol,
    "settle_tol": lambda v: check_real("settle_tol", v, 0.0, low_open=True),
    "n_window": lambda v: check_int("n_window", v, 2, 10000),
    "samples_per_period": lambda v: check_int("samples_per_period", v, 8, 4096),
    "n_harmonics": lambda v: check_int("n_harmonics", v, 1, 100),
    "floor": lambda v: check_real("floor", v, 0.0, 1.0, low_open=True, high_open=True),
    "ceiling": lambda v: None if v is None else check_real("ceiling", v, 0.0, low_open=True),
    # their lower ends depend on the speed (a few samples): checked again by simulate
    "t_end": lambda v: None if v is None else check_real("t_end", v, 0.0, 1e7, low_open=True),
    "t_max": lambda v: None if v is None else check_real("t_max", v, 0.0, 1e8, low_open=True),
}


def check_settings(options: dict) -> dict:
    """``options`` (keyword options of :func:`simulate`) with each setting that depends on
    neither the speed nor the start checked and converted (ModelError naming it), the others
    as given: simulate's own checks, made once by a caller that runs a simulation per speed
    (:func:`~groundres.timedomain.compare.compare`) before any runs, where a bad value
    would otherwise fail every one."""
    return {k: _SETTINGS[k](v) if k in _SETTINGS else v for k, v in options.items()}


def simulate(model, speed=None, *, rpm=None, init=None, t_end: float | None = None,
             t_max: float | None = None, kinematics: str = "linear", method: str = "auto",
             rtol: float = 1e-9, atol: float = 1e-12, settle_tol: float = 1e-4,
             n_window: int = 20, samples_per_period: int = 32, n_harmonics: int = 5,
             floor: float = 1e-6, ceiling: float | None = None) -> Simulation:
    """Simulate ``model`` at one rotor speed and classify its steady state (module docstring).

    Parameters
    ----------
    model : GroundModel
        Any model (a PaperForm is accepted too).
    speed : float
        Rotor speed in the model's unit (rad/s, or omega~); or ``rpm`` for an SI model.
    init : str, dict or array_like, optional
        The start (:func:`~groundres.timedomain.starts.initial_state`); default 0.05 m
        (0.1 in scaled units) in x and y.
    t_end, t_max : float, optional
        Least simulated time and the cap while waiting for a steady state, in the model's
        time unit (default 300 periods of the slowest fuselage mode, or ``t_max`` if
        that is shorter, and four times ``t_end``). The measurement window of a motion
        found settled (whole periods, at least ``n_window`` and a quarter of the run, on a
        torus long enough to cover it within ``t_max``) is
        integrated after the verdict: the record runs on past ``t_max`` by that window.
    kinematics : {"linear", "exact", "second_order"}
        The blade kinematics (Eqs. 1-2, A1, A2).
    method : {"auto", "multiblade", "blades"}
        The equations integrated (:mod:`groundres.timedomain.forms`); ``"auto"``: the
        multiblade ones where they hold.
    rtol, atol : float
        Integrator tolerances.
    settle_tol, n_window : float, int
        Relative change of the block means (``n_window`` cycles a block) that counts as
        settled; periods in the final window at least.
    samples_per_period, n_harmonics : int
        Samples per period of the fastest motion (the fastest fuselage mode plus the
        rotor speed) and per period in the final window; harmonics reported.
    floor, ceiling : float
        Decay below ``floor`` times the run's peak; divergence beyond ``ceiling`` in any
        displacement (default 1 model unit: 1 m, 1 rad; 1e6 in scaled units; or ten times
        the start's largest displacement where that is more: a start beyond the ceiling
        is no divergence).
    """
    g = as_model(model)
    speeds = model_speeds(g, speed, rpm)
    if speeds.size != 1:
        raise ModelError(f"simulate takes one rotor speed, got {speeds.size}")
    c = check_settings({"rtol": rtol, "atol": atol, "settle_tol": settle_tol,
                        "n_window": n_window, "samples_per_period": samples_per_period,
                        "n_harmonics": n_harmonics, "floor": floor, "ceiling": ceiling})
    w = float(check_real("speed", speeds[0], 0.0, MAX_SPEED, low_open=True))
    y0, parsed = initial_state(g, w, default_init(g, 0.05) if init is None else init)
    if not np.any(y0):
        raise ModelError(f"init {init!r} is the rest state, an equilibrium at a constant "
                         f"speed: nothing would move, stable or not (give a disturbance, "
                         f"e.g. x=0.01)")
    form = form_for(g, w, kinematics=kinematics, method=method, start=y0)
    freqs = _fuselage_frequencies(g)
    low, high = float(np.min(freqs)), float(np.max(freqs))
    if not low > 0:
        raise ModelError("the fuselage needs a stiffness in every coordinate to simulate "
                         "(a zero-frequency mode cannot settle)")
    period = 2.0 * math.pi / low
    spp = c["samples_per_period"]
    dt = 2.0 * math.pi / (spp * (high + w))
    if t_end is None:           # 300 periods of the slowest mode, within a cap given alone
        t_end = 300.0 * period if t_max is None else min(300.0 * period, check_real(
            "t_max", t_max, _MIN_SAMPLES * dt, 1e8))
    else:
        t_end = check_real("t_end", t_end, _MIN_SAMPLES * dt, 1e7)
    t_max = 4.0 * t_end if t_max is None else check_real("t_max", t_max, t_end, 1e8)
    output_grid(0.0, t_end, dt, what=f"t_end = {t_end:g} at speed {w:g}",
                hint="shorten t_end, or lower the speed")
    o = {"t_end": t_end, "t_max": max(storable_end(t_max, dt), t_end), "dt": dt,
         "probe": _PROBE * period, "rtol": c["rtol"], "atol": c["atol"],
         "settle_tol": c["settle_tol"], "n_window": c["n_window"], "floor": c["floor"],
         "ceiling": max(1e6 if g.units == "scaled" else 1.0,
                        10.0 * float(np.max(np.abs(y0[:y0.size // 2])))) if ceiling is None
         else c["ceiling"],
         "samples_per_period": spp}
    n_harmonics = c["n_harmonics"]
    run = _Run(form, form.start(y0, w), y0, w, o)
    status, message = _integrate(run, g.n_body, o)
    return _result(g, w, form, kinematics, parsed, run, status, message, o, n_harmonics)


def _result(g, w, form, kinematics, parsed, run, status, message, o, n_harmonics):
    m, n = g.n_body, g.n_blades
    t, s = run.history()
    ok = np.all(np.isfinite(s), axis=1)
    j = dominant_coordinate(t[ok], s[ok], m) if np.count_nonzero(ok) > 1 else 0
    rate = growth(t[ok], s[ok, j])              # the transient, before the final window
    window, periods = (), 0
    if status in (Status.PERIODIC, Status.QUASI_PERIODIC, Status.NOT_SETTLED):
        final = _final_window(run, m, o, torus=not (kinematics == "linear" and
                                                     g.is_autonomous))
        if final is not None:
            window, periods = final
            t, s = run.history()
    nan = math.nan
    amps, hub, lag = {c: nan for c in g.fuselage.names}, (nan, nan), np.full(n, nan)
    freq, harmonics, mod = nan, np.zeros(0), nan
    if status is Status.DECAYED:
        amps, hub, lag = {c: 0.0 for c in g.fuselage.names}, (0.0, 0.0), np.zeros(n)
    elif window:
        win = slice(*window)
        amps, hub, lag, freq, harmonics, mod = measures(
            g, t[win], s[win], j, status is Status.PERIODIC, periods, n_harmonics)
        if not lags_known(g):
            lag = np.full(n, nan)
        if status is Status.PERIODIC and not (kinematics == "linear" and g.is_autonomous) \
                and mod > modulation_noise(o["rtol"]):
            status, harmonics = Status.QUASI_PERIODIC, np.zeros(0)
            message = (f"{Status.QUASI_PERIODIC.message} The cycle means settled, but this "
                       f"model's motion is a torus: modulation {mod:.2g}")
    if status is Status.NOT_SETTLED and not any(np.isfinite(list(amps.values()))):
        # no window of whole cycles to measure (1e5 rad/s over 0.4 s): no values at all
        message = ("Amplitude or period still drifting at the time cap, and the run holds no "
                   "window of whole cycles to measure: no values (a longer run, t_max, "
                   "gives some)")
    return Simulation(model=g, speed=w, method=form.method, kinematics=kinematics,
                      init=parsed, t=t, states=s, amplitudes=amps, hub_amplitudes=hub,
                      lag_amplitudes=np.asarray(lag, dtype=float), frequency=float(freq),
                      harmonics=np.asarray(harmonics, dtype=float), modulation=float(mod),
                      growth_rate=float(rate), status=status, message=message,
                      nfev=int(run.nfev), window=window)
