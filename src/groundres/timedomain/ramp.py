"""The motion along a speed ramp: a spin-up or run-down through the unstable band and what
it did (:class:`SpinUp`, :func:`spinup`).

:func:`spinup` integrates the equations of motion with a prescribed rotor speed
``W(t)`` (a linear ramp at ``rate`` or a piecewise-linear table,
:mod:`~groundres.timedomain.speed_profile`), the azimuth ``psi = int W dt`` and
the ``W'`` terms included (the kernel's speed modes,
:func:`groundres.timedomain.kernel.pack`):

* the paper's :class:`~groundres.model.rotorcraft.PaperForm`: the multiblade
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
of the envelope and its linear changes
(:func:`~groundres.timedomain.envelope.envelope_jumps`) and the **final state**,
decided by holding the final speed
(:func:`~groundres.timedomain.final_state.hold_final_speed`), with the
fixed-speed cycle it is on (:func:`~groundres.timedomain.end_cycle.final_cycle`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel
from ..model.paper_form import PaperForm
from ..model.units import blade_lag_angles, rad_s_to_rpm
from ..numerics.integrate import output_grid, storable_end
from ..numerics.spectra import cycles
from ..status import Status
from ..validation import check_int, check_real
from .end_cycle import FinalCycle, final_cycle
from .envelope import envelope_jumps
from .final_state import hold_final_speed
from .kernel import integrate
from .speed_profile import ramp_profile, speed_history

__all__ = ["SpinUp", "spinup"]


@dataclass(frozen=True)
class SpinUp:
    """A spin-up or run-down and what it did (module docstring).

    Attributes
    ----------
    model : PaperForm or GroundModel
    speed : tuple
        The kernel's speed profile ``(mode, values)``; ``t_ramp`` the end of the
        prescribed profile, after which the final speed is held.
    t, speeds, states : ndarray (m,), (m,), (m, n)
        Times, rotor speed W(t) and states (model units; nondimensional tau and
        omega~ for a PaperForm).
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
        One of :data:`~groundres.timedomain.final_state.FINAL_STATES`; ``final_amplitude`` the half peak-to-peak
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
        if isinstance(model, PaperForm):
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
    model : PaperForm or GroundModel
    speed_from, speed_to, rate : float
        A linear ramp from ``speed_from`` to ``speed_to`` (a run-down if lower) at
        ``|rate|``: omega~ and omega~ per unit tau for a PaperForm, the model's units
        (rad/s, rad/s per s) for a GroundModel.
    profile : (times, speeds), optional
        A piecewise-linear table instead (times from 0, increasing; speeds > 0).
    init : str, optional
        Start: a PaperForm as :func:`~groundres.timedomain.simulate.simulate`
        (``"x0=0.1"`` default, ``"lco:upper"``) at the first speed; a GroundModel as
        :func:`~groundres.timedomain.motion.simulate_ground` (default ``"x=0.001,y=0.001"``,
        1 mm: a small disturbance, below the limit cycles it can grow into).
    equations : {"mbc", "blades", "blades2"}
        A PaperForm's equations (Eqs. 21-23, A1, A2).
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
    spd, t_ramp, w0, w1 = ramp_profile(speed_from, speed_to, rate, profile)
    if isinstance(model, PaperForm):
        p, y0, init, m, high, names = _paper_route(model, spd, w0, init, equations)
        route = "mbc" if equations == "mbc" else f"rotorcraft_{equations}"
        lag_of = _paper_lags(model, equations)
    elif isinstance(model, GroundModel):
        p, y0, init, m, high, names = _ground_route(model, spd, init, kinematics)
        route = f"ground_{kinematics}"
        n_b = model.n_blades
        lag_of = lambda t, s, psi: s[:, m:m + n_b]  # noqa: E731
    else:
        raise ModelError(f"spinup needs a PaperForm or a GroundModel, got "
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
    held = hold_final_speed(p, t, states, j, _peak(t, states[:, j])[0], dt, hold, hold_max,
                            floor, settle_tol, ceiling, _linear_rate(model, w1), opts)
    t, states, final, amp, status, nfev2 = held
    res = _result(model, spd, init, route, t_ramp, t, states, j, names, lag_of, final, amp,
                  status, status.message, nfev + nfev2, jump_window)
    if identify and final == "limit_cycle":
        res = replace(res, final_cycle=final_cycle(model, w1, res.coordinate, amp))
    return res


def _paper_lags(model, equations):
    n = model.n_blades
    if equations != "mbc":
        return lambda t, s, psi: s[:, 1:n + 1]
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
        lags = lag_of(t[ok], states[ok], psi[ok])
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
