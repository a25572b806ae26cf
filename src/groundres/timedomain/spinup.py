"""Rotor spin-up and run-down through the unstable band: the motion along a speed ramp.

:func:`spinup` integrates the equations of motion with a prescribed rotor speed
``W(t)`` (a linear ramp at ``rate`` or a piecewise-linear table), the azimuth
``psi = int W dt`` and the ``W'`` terms included (the kernel's speed modes,
:func:`groundres.timedomain.kernel.pack`):

* the paper's :class:`~groundres.model.rotorcraft.Rotorcraft`: the multiblade
  Eqs. (21)-(23) with the ``W'`` stiffness ``K3`` of the lag equations
  (:func:`groundres.model.multiblade.speed_matrices`), or the blade Eqs. (A1),
  (A2); nondimensional time tau, speed omega~, rate in omega~ per unit tau;
* any :class:`~groundres.model.ground.GroundModel`: its individual-blade
  equations (:func:`~groundres.timedomain.equations.ground_params`, linear blade
  kinematics by default as in :func:`~groundres.timedomain.motion.simulate_ground`),
  in the model's units (SI: s, rad/s, rad/s per s, m, rad).

The result carries the history, the **envelope** (the half peak-to-peak of
each cycle of the fuselage coordinate, against the speed at the cycle's peak),
the peak amplitude (the largest cycle, or the start's disturbance before the first
whole cycle: :func:`_peak`) and where it occurs, the peak blade lag angle (all of it,
and the ground-resonance part without the drive torque's collective lag), the **jumps**
of the envelope (:func:`envelope_jumps`; the level changes at the linear growth rate
apart, :func:`_follows_linear`) and the **final state**, decided by
holding the final speed (:func:`_hold`), with the fixed-speed cycle it is on
(:func:`final_cycle`): ``rest`` (the cycle amplitude falls below ``floor`` times the
run's peak, or, below a tenth of the peak with the zero solution stable, decays at
its linear rate or at one rate over two blocks of 10 cycles, not levelling off onto
a cycle), ``limit_cycle`` (the mean amplitude of the last two blocks of 10 cycles
agrees to ``settle_tol``) or ``growing`` (the zero solution is unstable and the
motion grows at its linear rate, or leaves ``ceiling`` while not decaying at a
stable final speed: a linear model is scale-free).
The passage studies: :func:`passage_study` (peak against rate),
:func:`rate_for_peak` (the rate at which the peak meets a bound, by bisection),
:func:`jump_comparison` (the jump speeds of a slow ramp against the describing
function's, :func:`groundres.nonlinear.jumps.hysteresis`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel
from ..model.rotorcraft import Rotorcraft
from ..model.units import blade_lag_angles, rad_s_to_rpm
from ..numerics.spectra import cycles, half_range
from ..status import Status
from ..validation import check_int, check_real
from ..numerics.integrate import output_grid, storable_end
from .kernel import integrate

__all__ = ["SpinUp", "EnvelopeJump", "FinalCycle", "final_cycle", "spinup", "envelope_jumps",
           "speed_history",
           "FINAL_STATES", "PassageStudy", "passage_study", "RateBound", "rate_for_peak",
           "JumpPair", "JumpComparison", "jump_comparison"]

#: the final states a spin-up reports
FINAL_STATES = ("rest", "limit_cycle", "growing")
_BLOCK = 10


@dataclass(frozen=True)
class EnvelopeJump:
    """A sudden change of the envelope level (:func:`envelope_jumps`).

    ``speed``, ``time``: where the envelope crosses halfway between the levels
    before and after; ``kind`` ``"up"`` or ``"down"``; ``direction`` of the speed
    there (``"increasing"`` or ``"decreasing"``); ``linear``: the level before the
    change moved at the linear growth rate (:func:`_follows_linear`): a delayed onset
    (growth from rest into the band) or a decay at the linear rate, no jump.
    """

    speed: float
    time: float
    kind: str
    direction: str
    level_before: float
    level_after: float
    linear: bool = False

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


@dataclass(frozen=True)
class FinalCycle:
    """The fixed-speed limit cycle a run ends on (:func:`final_cycle`).

    The stable cycle at the final speed whose amplitude (of the envelope coordinate)
    is nearest the held ``final_amplitude``: describing-function cycles
    (:func:`groundres.nonlinear.limit_cycles`) for the paper's model, equivalent-
    linearisation cycles (:func:`groundres.nonlinear.equivalent_cycles`) for a
    GroundModel. ``index`` is its place among all ``n_cycles`` cycles at that speed
    (ascending in amplitude; -1: none stable, ``status`` ``NOT_FOUND`` or ``FAILED``
    and ``message`` say why), ``branch`` among the stable ones (``"only"``,
    ``"lower"``, ``"upper"``, ``"middle"``).
    """

    method: str
    speed: float
    index: int
    n_cycles: int
    branch: str
    amplitude: float
    frequency: float
    held_amplitude: float
    status: Status = Status.SUCCESS
    message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self, si: bool = False) -> dict:
        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        out |= {"status": self.status.code, "success": self.success}
        out["relative_difference"] = (self.held_amplitude / self.amplitude - 1.0
                                      if self.amplitude > 0 else math.nan)
        if si:
            out |= {"speed": float(rad_s_to_rpm(self.speed)), "speed_rad_s": self.speed,
                    "amplitude_m": self.amplitude,
                    "frequency_hz": self.frequency / (2.0 * math.pi)}
        return out


def final_cycle(model, speed: float, coordinate: str, held: float) -> FinalCycle:
    """The stable fixed-speed cycle at ``speed`` nearest the held amplitude ``held``
    (:class:`FinalCycle`)."""
    from ..nonlinear import equivalent_cycles, limit_cycles

    paper = isinstance(model, Rotorcraft)
    method = "describing_function" if paper else "equivalent_linearisation"
    try:
        found = limit_cycles(model, speed) if paper else equivalent_cycles(model, speed)
    except ModelError as exc:
        return FinalCycle(method, float(speed), -1, 0, "", math.nan, math.nan, held,
                          Status.FAILED, str(exc))
    amp = [c.amplitude if paper else c.body_amplitudes.get(coordinate, math.nan)
           for c in found]
    stable = [k for k, c in enumerate(found) if c.stable and np.isfinite(amp[k])]
    if not stable:
        return FinalCycle(method, float(speed), -1, len(amp), "", math.nan, math.nan, held,
                          Status.NOT_FOUND,
                          f"no stable {method.replace('_', ' ')} cycle at speed {speed:g}")
    k = min(stable, key=lambda i: abs(amp[i] - held))
    branch = ("only" if len(stable) == 1 else "lower" if k == stable[0] else
              "upper" if k == stable[-1] else "middle")
    return FinalCycle(method, float(speed), k, len(amp), branch, float(amp[k]),
                      float(found[k].frequency), held)


@dataclass(frozen=True)
class SpinUp:
    """A spin-up or run-down and what it did (module docstring).

    Attributes
    ----------
    model : Rotorcraft or GroundModel
    speed : tuple
        The kernel's speed profile ``(mode, values)``; ``t_ramp`` the end of the
        prescribed profile, after which the final speed is held.
    t, speeds, states : ndarray (m,), (m,), (m, n)
        Times, rotor speed W(t) and states (model units; nondimensional tau and
        omega~ for a Rotorcraft).
    coordinate : str
        The fuselage coordinate whose envelope is reported.
    env_t, env_speed, env_amplitude : ndarray (k,)
        The envelope over the profile: cycle peak times, speeds and amplitudes.
    peak_amplitude, peak_speed, peak_time : float
        The largest cycle amplitude of the whole run and where it occurs.
    peak_lag, peak_lag_dynamic : float
        Largest blade lag angle (rad; nan without kappa for the paper's multiblade
        form); ``peak_lag`` all of it, ``peak_lag_dynamic`` the ground-resonance part,
        the lags less their mean over the blades: an individual-blade model also
        carries the collective lag the drive torque ``I W'`` bends the blades to
        (quasi-static, no hub motion; 13 deg of hammond1974's 100->300 rpm in 10 s),
        which the multiblade Eqs. (21)-(23) do not have.
    final_state : str
        One of :data:`FINAL_STATES`; ``final_amplitude`` the half peak-to-peak
        over the last 10 cycles held at the final speed; ``final_cycle`` (a
        :class:`FinalCycle`, or None) which fixed-speed cycle a ``limit_cycle`` is.
    jumps : tuple of EnvelopeJump
        Sudden level changes (nonlinear: a fold of the cycles).
    linear_changes : tuple of EnvelopeJump
        Level changes at the linear growth rate (``linear``): a delayed onset from
        rest inside the band, a decay at the linear rate after it; no jumps.
    status : Status
        ``SUCCESS``; ``DIVERGED`` (left ``ceiling``: an answer); ``NOT_SETTLED``
        (the hold ended before a verdict; ``final_state`` is the trend's); ``FAILED``.
    """

    model: object = field(repr=False)
    speed: tuple = field(repr=False)
    init: str
    route: str
    t_ramp: float
    t: np.ndarray = field(repr=False)
    speeds: np.ndarray = field(repr=False)
    states: np.ndarray = field(repr=False)
    coordinate: str
    env_t: np.ndarray = field(repr=False)
    env_speed: np.ndarray = field(repr=False)
    env_amplitude: np.ndarray = field(repr=False)
    peak_amplitude: float
    peak_speed: float
    peak_time: float
    peak_lag: float
    final_state: str
    final_amplitude: float
    jumps: tuple
    linear_changes: tuple
    status: Status
    message: str
    nfev: int
    final_cycle: FinalCycle | None = None
    peak_lag_dynamic: float = math.nan

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def si(self) -> bool:
        return isinstance(self.model, GroundModel) and self.model.units == "SI"

    @property
    def speed_from(self) -> float:
        return float(self.speeds[0])

    @property
    def speed_to(self) -> float:
        return float(self.speeds[-1])

    def to_dict(self) -> dict:
        """Scalars for JSON; SI models add metres, degrees and rpm (every speed in rpm,
        also in ``jump_details``, with ``*_rad_s`` twins)."""
        out = {"route": self.route, "init": self.init, "coordinate": self.coordinate,
               "peak_amplitude": self.peak_amplitude, "peak_at": self.peak_speed,
               "peak_time": self.peak_time, "peak_lag_rad": self.peak_lag,
               "peak_lag_dynamic_rad": self.peak_lag_dynamic,
               "final_state": self.final_state, "final_amplitude": self.final_amplitude,
               "jumps": [j.speed for j in self.jumps],
               "jump_details": [j.to_dict() for j in self.jumps],
               "linear_changes": [j.speed for j in self.linear_changes],
               "linear_change_details": [j.to_dict() for j in self.linear_changes],
               "speed_from": self.speed_from, "speed_to": self.speed_to,
               "final_cycle": None if self.final_cycle is None else
               self.final_cycle.to_dict(self.si),
               "duration": float(self.t_ramp), "status": self.status.code,
               "success": self.success, "message": self.message, "nfev": self.nfev}
        if self.si:
            rpm = lambda w: float(rad_s_to_rpm(w))  # noqa: E731
            out |= {"peak_amplitude_m": self.peak_amplitude, "peak_at": rpm(self.peak_speed),
                    "peak_at_rad_s": self.peak_speed, "peak_time_s": self.peak_time,
                    "peak_lag_deg": math.degrees(self.peak_lag),
                    "peak_lag_dynamic_deg": math.degrees(self.peak_lag_dynamic),
                    "final_amplitude_m": self.final_amplitude,
                    "jumps": [rpm(j.speed) for j in self.jumps],
                    "jump_details": [_rpm_details(j) for j in self.jumps],
                    "linear_changes": [rpm(j.speed) for j in self.linear_changes],
                    "linear_change_details": [_rpm_details(j) for j in self.linear_changes],
                    "rpm_from": rpm(self.speed_from), "rpm_to": rpm(self.speed_to)}
        return out


def _rpm_details(jump):
    """An SI jump's dict with ``speed`` in rpm (as ``jumps`` and ``peak_at``) and
    ``speed_rad_s``."""
    return jump.to_dict() | {"speed": float(rad_s_to_rpm(jump.speed)),
                             "speed_rad_s": jump.speed}


# -- the speed profile ---------------------------------------------------------------------

def _profile(speed_from, speed_to, rate, profile):
    """``(kernel speed tuple, ramp end time, first speed, last speed)``."""
    if profile is not None:
        times, speeds = (np.asarray(v, dtype=float).ravel() for v in profile)
        if times.size < 2 or times.size != speeds.size:
            raise ModelError(f"profile needs >= 2 (time, speed) pairs of equal length, got "
                             f"{times.size} times and {speeds.size} speeds")
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(speeds))):
            raise ModelError("profile times and speeds must be finite")
        if abs(times[0]) > 0 or not np.all(np.diff(times) > 0):
            raise ModelError(f"profile times must start at 0 and increase, got "
                             f"{times[0]:g} .. {times[-1]:g}")
        if not np.all(speeds > 0):
            raise ModelError(f"profile speeds must be > 0, got min {speeds.min():g}")
        return (2, (times, speeds)), float(times[-1]), float(speeds[0]), float(speeds[-1])
    w0 = check_real("speed_from", speed_from, 0.0, 1e5, low_open=True)
    w1 = check_real("speed_to", speed_to, 0.0, 1e5, low_open=True)
    r = check_real("rate", rate, 0.0, 1e6, low_open=True)
    if w0 == w1:
        raise ModelError(f"speed_to must differ from speed_from, got {w1:g} for both")
    signed = r if w1 > w0 else -r
    t_b = abs(w1 - w0) / r
    return (1, (w0, signed, 0.0, t_b)), t_b, w0, w1


def speed_history(t, speed) -> tuple[np.ndarray, np.ndarray]:
    """Rotor speed ``W(t)`` and azimuth ``psi(t) = int W dt`` of a kernel speed profile
    (the numpy twin of the kernel's ``_speed``)."""
    t = np.asarray(t, dtype=float)
    mode, values = speed
    if mode == 0:
        return np.full_like(t, values[0]), values[0] * t
    if mode == 1:
        w0, rate, ta, tb = values
        tau = np.clip(t - ta, 0.0, tb - ta)
        w = w0 + rate * tau
        return w, w0 * np.minimum(t, tb) + 0.5 * rate * tau ** 2 + w * np.maximum(t - tb, 0)
    times, speeds = (np.asarray(v, dtype=float) for v in values)
    psi_nodes = np.concatenate([[0.0], np.cumsum(0.5 * (speeds[1:] + speeds[:-1])
                                                 * np.diff(times))]) + speeds[0] * times[0]
    w = np.interp(t, times, speeds)
    j = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 1)
    dt = t - times[j]
    inside = (t > times[0]) & (t < times[-1])
    rate = np.where(inside, (speeds[np.minimum(j + 1, times.size - 1)] - speeds[j])
                    / np.where(j + 1 < times.size, times[np.minimum(j + 1, times.size - 1)]
                               - times[j], 1.0), 0.0)
    psi = psi_nodes[j] + speeds[j] * dt + 0.5 * rate * dt * dt
    return w, psi


# -- the model routes --------------------------------------------------------------------

def _paper_route(model, speed, w0, init, equations):
    from .equations import blades_params, mbc_params
    from .simulate import EQUATIONS
    from .states import initial_state

    if equations not in ("mbc", "blades", "blades2"):
        raise ModelError(f"equations must be one of ['blades', 'blades2', 'mbc'], got "
                         f"{equations!r}")
    init = "x0=0.1" if init is None else init
    y0 = initial_state(model, w0, init, equations)
    p = (mbc_params(model, w0, speed=speed) if equations == "mbc" else
         blades_params(model, w0, EQUATIONS[equations], speed=speed))
    return p, y0, init, 0, 1.0, ("x",)


def _ground_route(model, speed, init, kinematics):
    from .equations import ground_params
    from .motion import ground_initial_state

    names = model.fuselage.names
    if init is None:
        # a small disturbance: below the limit cycles the band can grow it into (Hammond's
        # are millimetres to centimetres), so that the peak measures the passage and not
        # the start (the peak counts the start: the fast-ramp limit)
        scale = 0.1 if model.units == "scaled" else 0.001
        init = ",".join(f"{c}={scale}" for c in names if c in ("x", "y")) or \
            f"{names[0]}={scale}"
    y0, _ = ground_initial_state(model, init)
    w2 = np.linalg.eigvals(np.linalg.solve(model.body_mass, model.fuselage.stiffness)).real
    high = float(np.sqrt(max(np.max(w2), 0.0)))
    p = ground_params(model, speed[1][0] if speed[0] != 2 else speed[1][1][0], kinematics,
                      profile=speed)
    return p, y0, init if isinstance(init, str) else "state", model.n_body, high, names


def _linear_rate(model, w):
    """Largest real part of the linearised eigenvalues at speed ``w`` (None if unknown)."""
    try:
        if isinstance(model, Rotorcraft):
            from ..linear.eigen import max_real_part

            return max_real_part(model, w)
        if model.has_multiblade_form:
            from ..linear.modes import growth_rate

            return growth_rate(model, w)
    except ModelError:
        pass
    return None


# -- the spin-up --------------------------------------------------------------------------

def spinup(model, speed_from: float | None = None, speed_to: float | None = None,
           rate: float | None = None, *, profile=None, init=None, equations: str = "mbc",
           kinematics: str = "linear", rtol: float = 1e-8, atol: float = 1e-11,
           samples_per_period: int = 32, hold: float | None = None,
           hold_max: float | None = None, floor: float = 1e-3, settle_tol: float = 1e-3,
           ceiling: float | None = None, jump_window: float | None = None,
           identify: bool = False) -> SpinUp:
    """Spin the rotor up (or run it down) and follow the motion (module docstring).

    Parameters
    ----------
    model : Rotorcraft or GroundModel
    speed_from, speed_to, rate : float
        A linear ramp from ``speed_from`` to ``speed_to`` (a run-down if lower) at
        ``|rate|``: omega~ and omega~ per unit tau for a Rotorcraft, the model's units
        (rad/s, rad/s per s) for a GroundModel.
    profile : (times, speeds), optional
        A piecewise-linear table instead (times from 0, increasing; speeds > 0).
    init : str, optional
        Start: a Rotorcraft as :func:`~groundres.timedomain.simulate.simulate`
        (``"x0=0.1"`` default, ``"lco:upper"``) at the first speed; a GroundModel as
        :func:`~groundres.timedomain.motion.simulate_ground` (default ``"x=0.001,y=0.001"``,
        1 mm: a small disturbance, below the limit cycles it can grow into).
    equations : {"mbc", "blades", "blades2"}
        A Rotorcraft's equations (Eqs. 21-23, A1, A2).
    kinematics : {"linear", "exact", "second_order"}
        A GroundModel's blade kinematics.
    hold, hold_max : float, optional
        Time held at the final speed per chunk and in all (default 20 and 2000
        periods of the fuselage mode) while deciding the final state.
    floor, settle_tol, ceiling : float
        ``rest`` below ``floor`` times the peak; ``limit_cycle`` when the mean
        amplitude of two blocks of 10 cycles agree to ``settle_tol``; divergence
        above ``ceiling`` (default 1e3 model units).
    jump_window : float, optional
        The speed interval of :func:`envelope_jumps` (default 4% of the speed path).
    identify : bool
        Name the fixed-speed cycle a ``limit_cycle`` ends on (``final_cycle``, by
        :func:`final_cycle`; about 1 s for a GroundModel's equivalent cycles, so opt-in:
        ``groundres spinup`` asks for it).
    """
    spd, t_ramp, w0, w1 = _profile(speed_from, speed_to, rate, profile)
    if isinstance(model, Rotorcraft):
        p, y0, init, m, high, names = _paper_route(model, spd, w0, init, equations)
        route = "mbc" if equations == "mbc" else f"rotorcraft_{equations}"
        lag_of = _paper_lags(model, equations)
    elif isinstance(model, GroundModel):
        p, y0, init, m, high, names = _ground_route(model, spd, init, kinematics)
        route = f"ground_{kinematics}"
        n_b = model.n_blades
        lag_of = lambda t, s: s[:, m:m + n_b]  # noqa: E731
    else:
        raise ModelError(f"spinup needs a Rotorcraft or a GroundModel, got "
                         f"{type(model).__name__}")
    spp = check_int("samples_per_period", samples_per_period, 8, 4096)
    w_max = max(w0, w1, float(np.max(spd[1][1])) if spd[0] == 2 else 0.0)
    dt = 2.0 * math.pi / (spp * (max(1.0, w_max) if m == 0 else high + w_max))
    period = 2.0 * math.pi / (1.0 if m == 0 else high)
    hold = 20.0 * period if hold is None else check_real("hold", hold, 0.0, 1e8, low_open=True)
    hold_max = 2000.0 * period if hold_max is None else check_real("hold_max", hold_max, hold)
    ceiling = 1e3 if ceiling is None else check_real("ceiling", ceiling, 0.0, 1e300,
                                                                 low_open=True)
    opts = dict(rtol=rtol, atol=atol)
    output_grid(0.0, t_ramp + hold, dt, what=f"a ramp of {t_ramp:g} time units (and "
                f"{hold:g} held at the end)",
                hint="raise the rate (--rate), or narrow the speed range")
    hold_max = max(storable_end(t_ramp + hold_max, dt) - t_ramp, hold)
    n_ramp = max(int(math.ceil(t_ramp / dt)), 8)
    grid = np.linspace(0.0, t_ramp, n_ramp + 1)
    res = integrate(p, y0, (0.0, t_ramp), t_eval=grid[1:], **opts)
    t, states, nfev = np.concatenate([[0.0], res.t]), np.vstack([y0, res.y.T]), res.nfev
    j = _envelope_coordinate(states, m, names)
    if not res.success:
        status = Status.DIVERGED if res.status is Status.NONFINITE else Status.FAILED
        return _result(model, spd, init, route, t_ramp, t, states, j, names, lag_of, "growing",
                       math.nan, status, res.message, nfev, jump_window)
    held = _hold(p, t, states, j, dt, hold, hold_max, floor, settle_tol, ceiling,
                 _linear_rate(model, w1), opts)
    t, states, final, amp, status, nfev2 = held
    res = _result(model, spd, init, route, t_ramp, t, states, j, names, lag_of, final, amp,
                  status, status.message, nfev + nfev2, jump_window)
    if identify and final == "limit_cycle":
        res = replace(res, final_cycle=final_cycle(model, w1, res.coordinate, amp))
    return res


def _paper_lags(model, equations):
    n = model.n_blades
    if equations != "mbc":
        return lambda t, s: s[:, 1:n + 1]
    if model.kappa is None:
        return None
    kappa = float(model.kappa)
    return lambda t, s, psi: blade_lag_angles(s[:, 1] / kappa, s[:, 2] / kappa, psi, n)


def _envelope_coordinate(states, m, names):
    """The fuselage coordinate that moves most after the start (translations x, y
    preferred): the largest motion over the last 80 % of the run, so that the initial
    disturbance does not pick it."""
    if m == 0:
        return 0
    trans = [k for k, c in enumerate(names) if c in ("x", "y")] or list(range(m))
    late = states[states.shape[0] // 5:] if states.shape[0] >= 10 else states
    return max(trans, key=lambda k: float(np.max(np.abs(late[:, k]))))


def _hold(p, t, states, j, dt, hold, hold_max, floor, settle_tol, ceiling, sigma, opts):
    """Hold the final speed in chunks until the final state is clear (module docstring)."""
    t_ramp, peak = float(t[-1]), _peak(t, states[:, j])[0]
    ts, ys, nfev, y = [t], [states], 0, states[-1]
    t0, final, status = t_ramp, None, None
    while final is None:
        t1 = t0 + hold
        grid = t0 + dt * np.arange(1, int(round(hold / dt)) + 1)
        res = integrate(p, y, (t0, float(grid[-1])), t_eval=grid, **opts)
        nfev += res.nfev
        ts.append(res.t)
        ys.append(res.y.T)
        if not res.success:
            final, status = "growing", Status.DIVERGED if res.status is Status.NONFINITE \
                else Status.FAILED
            break
        t0, y = float(res.t[-1]), res.y_final
        th, xh = np.concatenate(ts)[t.size - 1:], np.concatenate([s[:, j] for s in ys])[
            t.size - 1:]
        final, status = _verdict(th, xh, peak, floor, settle_tol, ceiling, sigma)
        if final is None and t1 >= t_ramp + hold_max:
            a = cycles(th, xh, level=0.0).amplitude
            trend = a[-1] / a[a.size // 2] if a.size >= 2 and a[a.size // 2] > 0 else 1.0
            final = "rest" if trend < 0.9 else ("growing" if trend > 1.1 else "limit_cycle")
            status = Status.NOT_SETTLED
    t_all, s_all = np.concatenate(ts), np.vstack(ys)
    cyc = cycles(t_all[t.size - 1:], s_all[t.size - 1:, j], level=0.0)
    start = cyc.t_start[-min(_BLOCK, len(cyc))] if len(cyc) else t_ramp
    tail = t_all >= start
    amp = float(half_range(t_all[tail], s_all[tail, j])) if np.count_nonzero(tail) > 2 \
        else math.nan
    return t_all, s_all, final, amp, status, nfev


def _verdict(t, x, peak, floor, settle_tol, ceiling, sigma):
    """``(final state, status)`` of the held motion, or ``(None, None)``: not yet clear."""
    if not np.all(np.isfinite(x)):
        return "growing", Status.DIVERGED
    cyc = cycles(t, x, level=0.0)
    if np.max(np.abs(x)) > ceiling and not _decaying(cyc, sigma):
        return "growing", Status.DIVERGED
    if len(cyc) < 2 * _BLOCK:
        return None, None
    a = cyc.amplitude
    if a[-1] < floor * peak:
        return "rest", Status.SUCCESS
    rate = np.polyfit(cyc.t_peak[-_BLOCK:], np.log(np.maximum(a[-_BLOCK:], 1e-300)), 1)[0]
    if sigma is not None and abs(sigma) > 1e-9 and abs(rate - sigma) < 0.1 * abs(sigma) \
            and (sigma > 0 or a[-1] < 0.1 * peak):
        return ("growing" if sigma > 0 else "rest"), Status.SUCCESS
    # a steady exponential decay (two blocks at one rate, no levelling off onto a
    # cycle) of a small motion with the zero solution stable: rest
    older = np.polyfit(cyc.t_peak[-2 * _BLOCK:-_BLOCK],
                       np.log(np.maximum(a[-2 * _BLOCK:-_BLOCK], 1e-300)), 1)[0]
    if sigma is not None and sigma < 0 and a[-1] < 0.1 * peak and rate < 0 and older < 0 \
            and abs(rate - older) < 0.2 * abs(older):
        return "rest", Status.SUCCESS
    m0, m1 = a[-2 * _BLOCK:-_BLOCK].mean(), a[-_BLOCK:].mean()
    if abs(m1 - m0) <= settle_tol * m1:
        return "limit_cycle", Status.SUCCESS
    return None, None


def _decaying(cyc, sigma):
    """The held motion dies away with the zero solution stable: then ``ceiling`` does not
    apply (a linear model is scale-free; a large but decaying motion is no divergence)."""
    if (sigma is not None and sigma > 0) or len(cyc) < 4:
        return False
    a = cyc.amplitude
    rate = np.polyfit(cyc.t_peak[-4:], np.log(np.maximum(a[-4:], 1e-300)), 1)[0]
    return bool(a[-1] < a[0] and rate < 0)


def _peak(t, x, cyc=None):
    """``(amplitude, time)`` of the largest motion: the largest cycle amplitude, or the
    largest ``|x|`` before the first whole cycle (the start's disturbance, which the
    zero-crossing cycles miss when it decays within a cycle: a fast ramp)."""
    cyc = cycles(t, x, level=0.0) if cyc is None else cyc
    first = t < cyc.t_start[0] if len(cyc) else np.ones(t.size, dtype=bool)
    k = int(np.argmax(np.abs(np.where(first, x, 0.0))))
    peak, t_pk = float(abs(x[k])), float(t[k])
    if len(cyc) and np.max(cyc.amplitude) >= peak:
        i = int(np.argmax(cyc.amplitude))
        peak, t_pk = float(cyc.amplitude[i]), float(cyc.t_peak[i])
    return peak, t_pk


def _result(model, spd, init, route, t_ramp, t, states, j, names, lag_of, final, amp, status,
            message, nfev, jump_window):
    w, psi = speed_history(t, spd)
    ok = np.all(np.isfinite(states), axis=1)
    cyc = cycles(t[ok], states[ok, j], level=0.0)
    peak, t_pk = _peak(t[ok], states[ok, j], cyc)
    ramp = cyc.t_peak <= t_ramp
    env_t, env_a = cyc.t_peak[ramp], cyc.amplitude[ramp]
    env_w = speed_history(env_t, spd)[0]
    peak_lag = dynamic = math.nan
    if lag_of is not None:
        lags = lag_of(t[ok], states[ok], psi[ok]) if route == "mbc" else lag_of(t[ok],
                                                                               states[ok])
        peak_lag = float(np.max(np.abs(lags))) if lags.size else 0.0
        dynamic = float(np.max(np.abs(lags - lags.mean(axis=1, keepdims=True)))) \
            if lags.size else 0.0
    growth = lambda ws: [_linear_rate(model, float(w)) for w in ws]
    found = envelope_jumps(env_t, env_w, env_a, window=jump_window, growth=growth)
    jumps = [j for j in found if not j.linear]
    linear = tuple(j for j in found if j.linear)
    return SpinUp(model=model, speed=spd, init=init if isinstance(init, str) else "state",
                  route=route, t_ramp=float(t_ramp), t=t, speeds=w, states=states,
                  coordinate=names[j] if j < len(names) else "x", env_t=env_t,
                  env_speed=env_w, env_amplitude=env_a, peak_amplitude=peak,
                  peak_speed=float(speed_history(np.array([t_pk]), spd)[0][0]),
                  peak_time=t_pk, peak_lag=peak_lag, final_state=final, final_amplitude=amp,
                  jumps=tuple(jumps), linear_changes=linear, status=status,
                  message=message, nfev=int(nfev), peak_lag_dynamic=dynamic)


def envelope_jumps(t, speed, amplitude, *, window: float | None = None,
                   ratio: float = 0.5, share: float = 0.2, growth=None) -> list:
    """The jumps of an envelope: sudden changes of its level along the speed path.

    With ``u`` the distance travelled in speed and ``w`` the ``window`` (default
    4% of the whole path), the levels before and after cycle i are the medians of
    the envelope over ``[u_i - w, u_i)`` and ``(u_i, u_i + w]`` (both inside the
    path: the last window is no jump). A jump is a run of cycles where the two
    levels differ by at least ``ratio`` times the larger and ``share`` times the
    envelope's peak, where the higher side is a steady level (its spread within
    the window at most ``ratio`` times it: the decay of the start's disturbance is
    no jump), and where the middle half of the change
    (its 1/4 to 3/4 crossings) takes at most half a window of speed: a steady level
    that moves with speed, even steeply as next to a Hopf point, changes more
    slowly. Its speed is where the envelope crosses halfway between the two levels
    of the run's largest difference.

    ``growth`` (optional): a callable giving the linear growth rate at an array of
    speeds; a change whose preceding level moved at that rate is flagged ``linear``
    (:func:`_follows_linear`).
    """
    t, speed, a = (np.asarray(v, dtype=float) for v in (t, speed, amplitude))
    if a.size < 12:
        return []
    u = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(speed)))])
    w = 0.04 * u[-1] if window is None else float(window)
    if not w > 0:
        return []
    lo = np.searchsorted(u, u - w, side="left")
    hi = np.searchsorted(u, u + w, side="right")
    diff, before, after = np.zeros(a.size), np.zeros(a.size), np.zeros(a.size)
    top = float(np.max(a))
    for i in range(a.size):
        inside = u[i] - w >= u[0] and u[i] + w <= u[-1]     # both levels seen in full
        if not (inside and i - lo[i] >= 5 and hi[i] - i - 1 >= 5):    # >= 5 cycles each
            continue
        b_win, a_win = a[lo[i]:i], a[i + 1:hi[i]]
        if max(b_win.max() - a_win.min(), a_win.max() - b_win.min()) < share * top:
            continue                                    # no level change can be large
        before[i], after[i] = np.median(b_win), np.median(a_win)
        high = b_win if before[i] > after[i] else a_win
        if np.ptp(high) <= ratio * max(before[i], after[i]):       # a steady upper level
            diff[i] = after[i] - before[i]
    big = (np.abs(diff) >= ratio * np.maximum(before, after)) & \
        (np.abs(diff) >= share * top) & (diff != 0)
    out, i = [], 0
    while i < a.size:
        if not big[i]:
            i += 1
            continue
        k = i
        while k + 1 < a.size and big[k + 1] and np.sign(diff[k + 1]) == np.sign(diff[i]):
            k += 1
        c = i + int(np.argmax(np.abs(diff[i:k + 1])))
        q1, mid, q3 = _crossing(t, speed, a, c, before[c], after[c], lo[c], hi[c])
        # sudden: the middle half of the change within half a window of speed
        if mid is not None and q1 is not None and q3 is not None and \
                abs(q3[0] - q1[0]) <= 0.5 * w:
            d = speed[min(c + 1, a.size - 1)] - speed[max(c - 1, 0)]
            out.append(EnvelopeJump(
                speed=float(mid[0]), time=float(mid[1]),
                kind="up" if diff[c] > 0 else "down",
                direction="increasing" if d >= 0 else "decreasing",
                level_before=float(before[c]), level_after=float(after[c]),
                linear=growth is not None and _follows_linear(t, speed, a, lo[c], c,
                                                              growth)))
        i = k + 1
    return out


def _follows_linear(t, speed, a, lo, c, growth, band=(0.45, 1.5), least=0.3):
    """Did the envelope over the window before cycle ``c`` change at the linear rate?

    The log change ``log(a_c / a_lo)`` against ``int sigma dt`` over the same cycles
    (sigma the linear growth rate, trapezoids on 9 speeds): within ``band`` of it and
    ``int sigma dt`` at least ``least``. A level change so explained is a delayed
    onset (the motion grows from rest at sigma > 0 and saturates on the cycle) or the
    decay after the band, not a jump: on a slow ramp over a fold the level before the
    jump is a cycle, steady while sigma < 0 (measured ratio 0.01-0.15 on tongue1984's
    folds; 0.72-0.81 on hammond1974_hydraulic's delayed onset, 0.53-1.08 for a linear
    damper).
    """
    idx = np.unique(np.linspace(lo, c, 9).astype(int))
    if idx.size < 3 or not (a[lo] > 0 and a[c] > 0):
        return False
    sig = np.array([np.nan if g is None else g for g in growth(speed[idx])], dtype=float)
    if not np.all(np.isfinite(sig)):
        return False
    integral = float(np.sum(0.5 * (sig[1:] + sig[:-1]) * np.diff(t[idx])))
    if abs(integral) < least:
        return False
    return band[0] <= math.log(a[c] / a[lo]) / integral <= band[1]


def _crossing(t, speed, a, c, before, after, lo, hi):
    """The crossing of the level ``before + f (after - before)`` nearest cycle ``c``
    within its windows, as ``(speed, time)``, for ``f`` = 1/4, 1/2, 3/4 (None: no crossing)."""
    out = []
    for f in (0.25, 0.5, 0.75):
        level = before + f * (after - before)
        s = np.sign(a - level)
        idx = [i for i in range(max(lo, 0), min(hi, a.size) - 1) if s[i] != s[i + 1]
               and np.sign(after - before) == s[i + 1]]
        if not idx:
            out.append(None)
            continue
        i = min(idx, key=lambda i: abs(i - c))
        g = (level - a[i]) / (a[i + 1] - a[i])
        out.append((speed[i] + g * (speed[i + 1] - speed[i]), t[i] + g * (t[i + 1] - t[i])))
    return out


# -- passage studies ---------------------------------------------------------------------

@dataclass(frozen=True)
class PassageStudy:
    """Peak amplitude against ramp rate for one passage (:func:`passage_study`).

    Arrays have one entry per rate; a rate whose spin-up failed is recorded with
    its status and message (``peak_amplitude`` nan).
    """

    speed_from: float
    speed_to: float
    rates: np.ndarray
    peak_amplitude: np.ndarray
    peak_speed: np.ndarray
    final_state: tuple
    statuses: tuple
    messages: tuple

    @property
    def status(self) -> Status:
        """``SUCCESS`` when the spin-up at every rate succeeded, else ``FAILED``."""
        return Status.SUCCESS if all(s.success for s in self.statuses) else Status.FAILED

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def message(self) -> str:
        """The failed rates and why, or the status's message."""
        failed = [f"rate {r:g}: {m}" for r, s, m in zip(self.rates, self.statuses,
                                                         self.messages) if not s.success]
        return "; ".join(failed) if failed else self.status.message

    def to_dict(self, si: bool = False) -> dict:
        """Lists for JSON; ``si``: speeds in rpm and rates in rpm/s (``*_rad_s`` twins)."""
        out = {"speed_from": self.speed_from, "speed_to": self.speed_to,
               "rates": self.rates.tolist(), "peak_amplitude": self.peak_amplitude.tolist(),
               "peak_at": self.peak_speed.tolist(), "final_state": list(self.final_state),
               "status": self.status.code, "success": self.success, "message": self.message,
               "statuses": [s.code for s in self.statuses], "messages": list(self.messages)}
        if si:
            rpm = lambda w: np.asarray(rad_s_to_rpm(w), dtype=float).tolist()  # noqa: E731
            out |= {"rates": rpm(self.rates), "rates_rad_s2": self.rates.tolist(),
                    "peak_at": rpm(self.peak_speed), "peak_at_rad_s": out["peak_at"],
                    "peak_amplitude_m": out["peak_amplitude"],
                    "rpm_from": rpm(self.speed_from), "rpm_to": rpm(self.speed_to)}
        return out


def passage_study(model, speed_from: float, speed_to: float, rates, **options) -> PassageStudy:
    """:func:`spinup` from ``speed_from`` to ``speed_to`` at each of ``rates``.

    ``options`` go to :func:`spinup` (``init``, tolerances, ...). In the fast-ramp
    limit the peak tends to the start's amplitude; in the slow limit to the
    largest stable limit cycle met on the way.
    """
    rates = np.atleast_1d(np.asarray(rates, dtype=float))
    rows = []
    for r in rates:
        try:
            s = spinup(model, speed_from, speed_to, float(r), **options)
            rows.append((s.peak_amplitude, s.peak_speed, s.final_state, s.status, s.message))
        except ModelError as exc:                   # a bad point is recorded, not raised
            rows.append((math.nan, math.nan, "", Status.FAILED, str(exc)))
    peak, at, final, st, msg = zip(*rows) if rows else ((),) * 5
    return PassageStudy(speed_from=float(speed_from), speed_to=float(speed_to), rates=rates,
                        peak_amplitude=np.array(peak, dtype=float),
                        peak_speed=np.array(at, dtype=float), final_state=tuple(final),
                        statuses=tuple(st), messages=tuple(msg))


@dataclass(frozen=True)
class RateBound:
    """The ramp rate at which the peak amplitude equals ``bound`` (:func:`rate_for_peak`).

    ``safe`` says which rates keep the peak below the bound: ``"faster"`` (the
    usual case: less time in the band, less growth; ``rate`` is then the slowest
    admissible ramp) or ``"slower"``.
    """

    bound: float
    rate: float
    peak_amplitude: float
    bracket: tuple
    safe: str
    iterations: int
    status: Status
    message: str

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self, si: bool = False) -> dict:
        """Scalars for JSON; ``si``: rates in rpm/s (``*_rad_s2`` twins)."""
        out = {"bound": self.bound, "rate": self.rate, "peak_amplitude": self.peak_amplitude,
               "bracket": list(self.bracket), "safe": self.safe,
               "iterations": self.iterations, "status": self.status.code,
               "success": self.success, "message": self.message}
        if si:
            out |= {"rate": float(rad_s_to_rpm(self.rate)), "rate_rad_s2": self.rate,
                    "bracket": [float(rad_s_to_rpm(r)) for r in self.bracket],
                    "bracket_rad_s2": list(self.bracket), "bound_m": self.bound}
        return out


def rate_for_peak(model, speed_from: float, speed_to: float, bound: float, *,
                  rate_range=(1e-4, 1.0), rtol: float = 0.01, max_iter: int = 40,
                  **options) -> RateBound:
    """Bisection in ``log(rate)`` for the rate whose passage peaks at ``bound``.

    Within ``rate_range`` the peak must lie above the bound at one end and below
    it at the other (else status ``NOT_FOUND``: every rate, or none, keeps the
    peak below the bound); the rate is found to ``rtol`` (relative).
    """
    bound = check_real("bound", bound, 0.0, low_open=True)
    lo, hi = (check_real("rate_range", r, 0.0, low_open=True) for r in rate_range)
    if not hi > lo:
        raise ModelError(f"rate_range must be (low, high) with low < high, got {rate_range!r}")
    peak = lambda r: spinup(model, speed_from, speed_to, r, **options).peak_amplitude  # noqa
    p_lo, p_hi = peak(lo), peak(hi)
    if (p_lo > bound) == (p_hi > bound):
        side = "every" if p_lo <= bound else "no"
        return RateBound(bound=bound, rate=math.nan, peak_amplitude=math.nan,
                         bracket=(lo, hi), safe="", iterations=0, status=Status.NOT_FOUND,
                         message=f"{side} rate in [{lo:g}, {hi:g}] keeps the peak below "
                                 f"{bound:g} (peaks {p_lo:.4g} and {p_hi:.4g})")
    safe = "faster" if p_hi <= bound else "slower"
    above, below = (lo, hi) if safe == "faster" else (hi, lo)
    k = 0
    for k in range(1, max_iter + 1):
        mid = math.sqrt(above * below)
        if peak(mid) > bound:
            above = mid
        else:
            below = mid
        if abs(math.log(above / below)) <= rtol:
            break
    status = Status.CONVERGED if abs(math.log(above / below)) <= rtol else \
        Status.MAX_ITERATIONS
    return RateBound(bound=bound, rate=below, peak_amplitude=peak(below),
                     bracket=tuple(sorted((above, below))), safe=safe, iterations=k,
                     status=status, message=status.message)


@dataclass(frozen=True)
class JumpPair:
    """A jump of a slow ramp and the describing-function jump of the same kind nearest it."""

    direction: str
    kind: str
    simulated: float
    describing_function: float

    @property
    def difference(self) -> float:
        return self.simulated - self.describing_function

    def to_dict(self) -> dict:
        return {"direction": self.direction, "kind": self.kind, "simulated": self.simulated,
                "describing_function": self.describing_function,
                "difference": self.difference}


@dataclass(frozen=True)
class JumpComparison:
    """Jumps of a slow spin-up and run-down against the DF's (:func:`jump_comparison`)."""

    rate: float
    speed_low: float
    speed_high: float
    spinup: SpinUp = field(repr=False)
    rundown: SpinUp = field(repr=False)
    describing_function: tuple
    pairs: tuple

    def to_dict(self) -> dict:
        return {"rate": self.rate, "speed_low": self.speed_low, "speed_high": self.speed_high,
                "spinup": self.spinup.to_dict(), "rundown": self.rundown.to_dict(),
                "describing_function": [j.to_dict() for j in self.describing_function],
                "pairs": [p.to_dict() for p in self.pairs]}


def jump_comparison(model: Rotorcraft, speed_low: float, speed_high: float, rate: float, *,
                    init_up: str | None = None, init_down: str | None = None,
                    pair_tol: float = 0.1, **options) -> JumpComparison:
    """Where a slow spin-up and run-down of the paper's model jump, against the
    describing-function jumps (:func:`groundres.nonlinear.jumps.hysteresis`).

    Each ramp starts on the largest stable DF cycle at its first speed when one
    exists (the default of ``init_up``, ``init_down``), else from ``x0=0.1``.
    Each simulated jump is paired with the DF jump of the same kind and direction
    nearest in speed, if within ``pair_tol`` (relative; nan: the DF has none there).
    A slow ramp lags behind the steady picture: past a fold by ``~ rate^(2/3)`` (the slow passage through a
    saddle-node), and far past a band edge it enters from rest (a delayed
    instability, set by how small the motion has become), so a jump up from rest
    is not expected at the DF's speed.
    """
    from ..nonlinear.cycles import limit_cycles
    from ..nonlinear.jumps import hysteresis

    if not isinstance(model, Rotorcraft):
        raise ModelError("jump_comparison needs the paper's Rotorcraft (the describing "
                         "function of Eqs. 21-23)")
    def start(w, init):
        if init is not None:
            return init
        return "lco:upper" if any(c.stable for c in limit_cycles(model, w)) else "x0=0.1"

    init_up, init_down = start(speed_low, init_up), start(speed_high, init_down)
    up = spinup(model, speed_low, speed_high, rate, init=init_up, **options)
    down = spinup(model, speed_high, speed_low, rate, init=init_down, **options)
    df = hysteresis(model, (speed_low, speed_high)).jumps
    pairs = []
    for j in up.jumps + down.jumps:
        same = [d.omega for d in df if d.kind == j.kind and d.direction == j.direction]
        near = min(same, key=lambda w: abs(w - j.speed)) if same else math.nan
        near = near if abs(near - j.speed) <= pair_tol * j.speed else math.nan
        pairs.append(JumpPair(direction=j.direction, kind=j.kind, simulated=j.speed,
                              describing_function=float(near)))
    return JumpComparison(rate=float(rate), speed_low=float(speed_low),
                          speed_high=float(speed_high), spinup=up, rundown=down,
                          describing_function=tuple(df), pairs=tuple(pairs))
