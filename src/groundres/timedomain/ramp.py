"""The motion along a speed ramp: a spin-up or run-down through the unstable band and what
it did (:class:`SpinUp`, :func:`spinup`).

:func:`spinup` integrates the equations of motion with a prescribed rotor speed ``W(t)`` (a
linear ramp at ``rate`` or a piecewise-linear table,
:mod:`~groundres.timedomain.speed_profile`), the azimuth ``psi = int W dt`` and the ``W'``
terms included (the kernel's speed modes, :func:`groundres.timedomain.kernel.pack`), in the
model's units, in one of the forms of :mod:`groundres.timedomain.forms` (``method``):

``"multiblade"``
    For the paper's nondimensional model the paper's Eqs. (21)-(23) with the ``W'``
    stiffness ``K3`` of the lag equations (:func:`groundres.model.multiblade.speed_matrices`):
    the default there, as in the paper.
``"blades"``
    The individual-blade equations (any model, any kinematics): the default for every
    other model. They also carry the collective lag the drive torque ``(I + S e) W'`` bends the
    blades to (quasi-static, no hub motion; 13 deg of hammond1974's 100->300 rpm in 10 s),
    which the multiblade kernel does not have: at a constant speed the two agree
    (:func:`~groundres.timedomain.simulate.simulate` integrates the multiblade ones), along
    a ramp they differ by that lag.

The result carries the history (individual-blade states), the **envelope** (the half
peak-to-peak of each cycle of the fuselage coordinate, against the speed at the cycle's
peak), the peak amplitude (the largest cycle, or the start's disturbance before the first
whole cycle: :func:`_peak`) and where it occurs, the peak blade lag angle (all of it, and the
ground-resonance part without the collective lag), the **jumps** of the envelope and its
linear changes (:func:`~groundres.timedomain.envelope.envelope_jumps`) and the **final
state**, decided by holding the final speed
(:func:`~groundres.timedomain.final_state.hold_final_speed`), with the fixed-speed cycle it
is on (:func:`~groundres.timedomain.end_cycle.final_cycle`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel, as_model, rpm_pair
from ..model.units import rpm_to_rad_s
from ..numerics.integrate import output_grid, storable_end
from ..numerics.spectra import cycles
from ..status import Status
from ..validation import check_bool, check_int, check_real
from .end_cycle import FinalCycle, final_cycle
from .envelope import envelope_jumps
from .final_state import FinalState, hold_final_speed
from .forms import form_for, lags_known, paper_applies
from .kernel import check_atol, check_rtol, integrate
from .speed_profile import ramp_profile, speed_history
from .starts import default_init, initial_state

__all__ = ["SpinUp", "spinup", "least_rate", "check_rates"]


@dataclass(frozen=True, eq=False)
class SpinUp:
    """A spin-up or run-down and what it did (module docstring), in the model's units.

    Attributes
    ----------
    model : GroundModel
    speed : tuple
        The kernel's speed profile ``(mode, values)`` in model time; ``t_ramp`` the end of
        the prescribed profile, after which the final speed is held.
    method, kinematics : str
    t, speeds, states : ndarray (m,), (m,), (m, 2 (m + n))
        Times, rotor speed W(t) and individual-blade states ``(q, zeta, q', zeta')``.
    coordinate : str
        The fuselage coordinate whose envelope is reported.
    env_t, env_speed, env_amplitude : ndarray (k,)
        The envelope over the profile: cycle peak times, speeds and amplitudes.
    peak_amplitude, peak_speed, peak_time : float
        The largest cycle amplitude of the whole run, the hold at the final speed
        included (a final speed on a larger limit cycle than the passage met gives that
        cycle: ``peak_time`` beyond ``t_ramp``), and where it occurs.
    peak_lag, peak_lag_dynamic : float
        Largest blade lag angle (rad; NaN where the model cannot tell); ``peak_lag`` all
        of it, ``peak_lag_dynamic`` the ground-resonance part, the lags less their mean
        over the blades (without the drive torque's collective lag).
    final_state : FinalState
        ``final_amplitude`` the half peak-to-peak over the last 10 cycles held at the final
        speed; ``final_cycle`` (a :class:`FinalCycle`, or None) which fixed-speed cycle a
        ``LIMIT_CYCLE`` is.
    jumps : tuple of EnvelopeJump
        Sudden level changes (nonlinear: a fold of the cycles).
    linear_changes : tuple of EnvelopeJump
        Level changes at the linear growth rate (``linear``): a delayed onset from rest
        inside the band, a decay at the linear rate after it; no jumps.
    status : Status
        ``SUCCESS``; ``DIVERGED`` (left ``ceiling``: an answer); ``NOT_SETTLED`` (the hold
        ended before a verdict; ``final_state`` is the trend's); ``FAILED``.
    """

    model: GroundModel = field(repr=False)
    speed: tuple = field(repr=False)
    init: dict
    method: str
    kinematics: str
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
    final_state: FinalState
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
    def speed_from(self) -> float:
        return float(self.speeds[0])

    @property
    def speed_to(self) -> float:
        return float(self.speeds[-1])

    def to_dict(self) -> dict:
        """Scalars in the model's units (speeds too; NaN as None)."""
        num = lambda v: float(v) if math.isfinite(v) else None       # noqa: E731
        return {"method": self.method, "kinematics": self.kinematics, "init": dict(self.init),
                "coordinate": self.coordinate, "speed_from": self.speed_from,
                "speed_to": self.speed_to, "duration": float(self.t_ramp),
                "peak_amplitude": num(self.peak_amplitude), "peak_speed": num(self.peak_speed),
                "peak_time": num(self.peak_time), "peak_lag_rad": num(self.peak_lag),
                "peak_lag_dynamic_rad": num(self.peak_lag_dynamic),
                "final_state": self.final_state.value,
                "final_amplitude": num(self.final_amplitude),
                "final_cycle": None if self.final_cycle is None else self.final_cycle.to_dict(),
                "jumps": [j.to_dict() for j in self.jumps],
                "linear_changes": [j.to_dict() for j in self.linear_changes],
                "status": self.status.code, "success": self.success, "message": self.message,
                "nfev": self.nfev}


class _Ramp:
    """The history so far (model time, individual-blade states) and the kernel's state."""

    def __init__(self, form, spd, y0, opts):
        self.form, self.spd, self.opts = form, spd, opts
        self.y = form.start(y0, float(speed_history(np.zeros(1), spd)[0][0]))
        self.t0, self.ts, self.ys, self.nfev = 0.0, [np.zeros(1)], [y0[None, :]], 0

    def advance(self, grid):
        c = self.form.clock
        res = integrate(self.form.params, self.y, (c * self.t0, c * float(grid[-1])),
                        t_eval=c * np.asarray(grid), **self.opts)
        self.nfev += res.nfev
        t = res.t / c
        w, psi = speed_history(t, self.spd)
        y = self.form.blades(res.y.T, psi, w)
        self.ts.append(t)
        self.ys.append(y)
        if res.success:
            self.t0, self.y = float(t[-1]), res.y_final
        return t, y, res


def _linear_rate(model, w):
    """Largest real part of the linearised eigenvalues at speed ``w`` (None if unknown)."""
    from ..linear.bands import growth_rate

    try:
        return float(growth_rate(model, w))
    except ModelError:
        return None


# -- the spin-up --------------------------------------------------------------------------
def _output_step(g, spd, w0, w1, samples_per_period, hold) -> tuple:
    """``(dt, period, hold)``: the output step of a spin-up of ``g`` along the profile
    ``spd`` (``samples_per_period`` samples of its fastest motion), the fuselage mode's
    period, and the time held at the final speed (default 20 periods)."""
    w2 = np.linalg.eigvals(np.linalg.solve(g.body_mass, g.fuselage.stiffness)).real
    high = float(np.sqrt(max(np.max(w2), 0.0)))
    spp = check_int("samples_per_period", samples_per_period, 8, 4096)
    w_max = max(w0, w1, float(np.max(spd[1][1])) if spd[0] == 2 else 0.0)
    dt = 2.0 * math.pi / (spp * (high + w_max))
    period = 2.0 * math.pi / high
    hold = 20.0 * period if hold is None else check_real("hold", hold, 0.0, 1e8, low_open=True)
    return dt, period, hold


def _longest_ramp(dt: float, hold: float) -> float:
    """The longest ramp whose history (and ``hold``) can be stored at the step ``dt``."""
    return storable_end(math.inf, dt) - hold


def least_rate(model, speed_from: float, speed_to: float, *,
               samples_per_period: int = 32, hold: float | None = None) -> float:
    """The least ``|rate|`` (the model's units) of a :func:`spinup` from ``speed_from`` to
    ``speed_to``: a slower ramp's history, sampled at the output step, would not fit the
    output's :data:`~groundres.numerics.integrate.MAX_SAMPLES` (inf where the hold alone
    does not). The command line's ``--rate`` and a ``[report] spinup`` table's rate are
    refused below it where they are read, before anything is computed (a rate of 1e-300
    rpm/s failed only when the report reached its spin-up section)."""
    g = as_model(model)
    spd, _, w0, w1 = ramp_profile(speed_from, speed_to, 1.0, None)
    dt, _, hold = _output_step(g, spd, w0, w1, samples_per_period, hold)
    longest = _longest_ramp(dt, hold)
    return abs(w1 - w0) / longest if longest > 0 else math.inf


def check_rates(name: str, rates, model, speed_from: float, speed_to: float, *,
                per: float = 1.0, speed: float = 1.0, rate_unit: str = "",
                speed_unit: str = "") -> None:
    """ModelError unless every ramp rate of ``rates`` from ``speed_from`` to ``speed_to``
    (the model's units) is at least :func:`least_rate`, naming ``name`` and the range in
    the unit the rate was given in (``per``, ``speed``: model units per unit given)."""
    least, low = least_rate(model, speed_from, speed_to), min(rates)
    if not low >= least:
        shown = least / per
        shown = math.ceil(shown / 10 ** (math.floor(math.log10(shown)) - 2)) * \
            10 ** (math.floor(math.log10(shown)) - 2) if math.isfinite(shown) else shown
        raise ModelError(f"{name} must be in [{shown:.3g}, 1e+06] {rate_unit} for this model "
                         f"from {speed_from / speed:g} to {speed_to / speed:g} {speed_unit} "
                         f"(a slower ramp's history would not fit the output), got "
                         f"{low / per:g}")


def spinup(model, speed_from: float | None = None, speed_to: float | None = None,
           rate: float | None = None, *, rpm=None, profile=None, init=None,
           kinematics: str = "linear",
           method: str = "auto", rtol: float = 1e-8, atol: float = 1e-11,
           samples_per_period: int = 32, hold: float | None = None,
           hold_max: float | None = None, floor: float = 1e-3, settle_tol: float = 1e-3,
           ceiling: float | None = None, jump_window: float | None = None,
           identify: bool = False) -> SpinUp:
    """Spin the rotor up (or run it down) and follow the motion (module docstring).

    Parameters
    ----------
    model : GroundModel
    speed_from, speed_to, rate : float
        A linear ramp from ``speed_from`` to ``speed_to`` (a run-down if lower) at
        ``|rate|``, in the model's units (rad/s and rad/s per s, or omega~ and omega~ per
        unit tau).
    rpm : (float, float), optional
        Instead of ``speed_from`` and ``speed_to``, for a model in SI units: the ramp's
        first and last speed in rpm, and then ``rate`` in rpm per second.
    profile : (times, speeds), optional
        A piecewise-linear table instead (times from 0, increasing; speeds > 0).
    init : str, dict or array_like, optional
        Start at the first speed, as :func:`~groundres.timedomain.simulate.simulate`
        (``"lco:upper"`` too); default 1 mm (0.1 in scaled units) in x and y: a small
        disturbance, below the limit cycles it can grow into.
    kinematics : {"linear", "exact", "second_order"}
    method : {"auto", "multiblade", "blades"}
        ``"auto"``: the paper's Eqs. (21)-(23) for the paper's nondimensional model, the
        individual blades otherwise (module docstring).
    hold, hold_max : float, optional
        Time held at the final speed per chunk and in all (default 20 and 2000 periods of
        the fuselage mode) while deciding the final state.
    floor, settle_tol, ceiling : float
        ``rest`` below ``floor`` times the peak; ``limit_cycle`` when the mean amplitude of
        two blocks of 10 cycles agree to ``settle_tol``; divergence above ``ceiling``
        (default 1e3 model units).
    jump_window : float, optional
        The speed interval of :func:`envelope_jumps` (default 4% of the speed path).
    identify : bool
        Name the fixed-speed cycle a ``limit_cycle`` ends on (``final_cycle``; about 1 s for
        equivalent linearisation, so opt-in: ``groundres spinup`` asks for it).
    """
    g = as_model(model)
    rtol, atol = check_rtol(rtol), check_atol(atol)
    if rpm is not None:        # the pair in rpm, the rate in rpm/s
        speed_from, speed_to = rpm_pair(g, rpm, (speed_from, speed_to),
                                        ("speed_from", "speed_to"), ("first", "last"))
        if rate is not None:
            rate = float(rpm_to_rad_s(check_real("rate", rate, 0.0, 1e6, low_open=True)))
    spd, t_ramp, w0, w1 = ramp_profile(speed_from, speed_to, rate, profile)
    if method == "auto":
        method = "multiblade" if paper_applies(g, kinematics) and g.units == "scaled" \
            else "blades"
    # a small disturbance: below the limit cycles the band can grow it into (Hammond's are
    # millimetres to centimetres), so that the peak measures the passage and not the start
    y0, parsed = initial_state(g, w0, default_init(g, 0.001) if init is None else init)
    form = form_for(g, w0, kinematics=kinematics, method=method, start=y0, profile=spd)
    m = g.n_body
    dt, period, hold = _output_step(g, spd, w0, w1, samples_per_period, hold)
    hold_max = 2000.0 * period if hold_max is None else check_real("hold_max", hold_max, hold)
    floor = check_real("floor", floor, 0.0, 1.0, low_open=True, high_open=True)
    settle_tol = check_real("settle_tol", settle_tol, 0.0, low_open=True)
    if jump_window is not None:
        jump_window = check_real("jump_window", jump_window, 0.0, low_open=True)
    identify = check_bool("identify", identify)
    ceiling = 1e3 if ceiling is None else check_real("ceiling", ceiling, 0.0, 1e300,
                                                     low_open=True)
    least = abs(w1 - w0) / _longest_ramp(dt, hold) if spd[0] == 1 else math.nan
    output_grid(0.0, t_ramp + hold, dt, what=f"a ramp of {t_ramp:g} time units (and "
                f"{hold:g} held at the end)",
                hint="raise the rate (--rate" + (f"; at least {least:.3g} in the model's "
                                                 f"units" if least > 0 else "")
                + "), or narrow the speed range")
    hold_max = max(storable_end(t_ramp + hold_max, dt) - t_ramp, hold)
    n_ramp = max(int(math.ceil(t_ramp / dt)), 8)
    run = _Ramp(form, spd, y0, dict(rtol=rtol, atol=atol))
    _, _, res = run.advance(np.linspace(0.0, t_ramp, n_ramp + 1)[1:])
    t, states = np.concatenate(run.ts), np.vstack(run.ys)
    j = _envelope_coordinate(states, m, g.fuselage.names)
    info = (g, spd, parsed, form.method, kinematics, t_ramp, j, jump_window)
    if not res.success:
        status = Status.DIVERGED if res.status is Status.NONFINITE else Status.FAILED
        return _result(info, run, FinalState.GROWING, math.nan, status, res.message)
    final, amp, status = hold_final_speed(run, j, _peak(t, states[:, j])[0], dt, hold,
                                          hold_max, floor, settle_tol, ceiling,
                                          _linear_rate(g, w1))
    out = _result(info, run, final, amp, status, status.message)
    if identify and final is FinalState.LIMIT_CYCLE:
        out = replace(out, final_cycle=final_cycle(g, w1, out.coordinate, amp))
    return out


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


def _result(info, run, final, amp, status, message) -> SpinUp:
    g, spd, init, method, kinematics, t_ramp, j, jump_window = info
    t, states = np.concatenate(run.ts), np.vstack(run.ys)
    names = g.fuselage.names
    w, _ = speed_history(t, spd)
    ok = np.all(np.isfinite(states), axis=1)
    cyc = cycles(t[ok], states[ok, j], level=0.0)
    peak, t_pk = _peak(t[ok], states[ok, j], cyc)
    ramp = cyc.t_peak <= t_ramp
    env_t, env_a = cyc.t_peak[ramp], cyc.amplitude[ramp]
    env_w = speed_history(env_t, spd)[0]
    peak_lag = dynamic = math.nan
    lags = states[ok, g.n_body:g.n_body + g.n_blades]
    if lags.size and lags_known(g):
        peak_lag = float(np.max(np.abs(lags)))
        dynamic = float(np.max(np.abs(lags - lags.mean(axis=1, keepdims=True))))
    from ..nonlinear.limit_cycles import LARGE_LAG, LARGE_LAG_NOTE

    if peak_lag > LARGE_LAG:
        message += f"; the blades lag by up to {math.degrees(peak_lag):.3g} deg" + (
            f", {LARGE_LAG_NOTE}" if kinematics == "linear" else " (lag stops are not "
                                                                 "modelled)")
    growth = lambda ws: [_linear_rate(g, float(v)) for v in ws]     # noqa: E731
    found = envelope_jumps(env_t, env_w, env_a, window=jump_window, growth=growth)
    return SpinUp(model=g, speed=spd, init=init, method=method, kinematics=kinematics,
                  t_ramp=float(t_ramp), t=t, speeds=w, states=states, coordinate=names[j],
                  env_t=env_t, env_speed=env_w, env_amplitude=env_a, peak_amplitude=peak,
                  peak_speed=float(speed_history(np.array([t_pk]), spd)[0][0]),
                  peak_time=t_pk, peak_lag=peak_lag, final_state=final, final_amplitude=amp,
                  jumps=tuple(x for x in found if not x.linear),
                  linear_changes=tuple(x for x in found if x.linear), status=status,
                  message=message, nfev=int(run.nfev), peak_lag_dynamic=dynamic)
