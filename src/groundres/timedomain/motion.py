"""Time simulation of any GroundModel: the steady state of its individual-blade equations.

:func:`simulate_ground` integrates the individual-blade equations of a
:class:`~groundres.model.ground.GroundModel` (any fuselage, any rotor, any
nonlinear elements; :func:`groundres.timedomain.equations.ground_params`) with
the one compiled kernel, in chunks until the motion settles, and classifies the
steady state as :class:`~groundres.status.Status` ``PERIODIC``,
``QUASI_PERIODIC`` (statistically steady modulated motion: nonlinear lag dampers
on an anisotropic fuselage see two frequencies), ``DECAYED``, ``DIVERGED``
(with its growth rate: an answer, not a failure) or ``NOT_SETTLED``.

Gear dampers (velocity laws on fuselage coordinates) on identical blades (n >= 3)
with linear kinematics: the multiblade (Coleman) equations hold the same motion
with constant coefficients; they are integrated instead (by the constant-matrix
kernel, faster and already compiled by the paper's route) and the blade angles
recovered by the inverse transform (tests/timedomain/test_motion.py: the two
routes agree to 1e-6 from the same start).

Amplitudes are half the peak-to-peak of each coordinate over a final window of
at least ``n_window`` periods and a quarter of the run (the envelope of a
modulated motion); the frequency is that of the fuselage coordinate that moves
most (the mean period of its cycles for a periodic motion, the peak of its
spectrum otherwise). Units are the model's: SI (s, m, rad) for a helicopter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel, as_model
from ..model.units import amplitude_keys, rad_s_to_rpm
from ..numerics.spectra import cycles, spectrum
from ..status import Status
from ..validation import check_int, check_real
from ..model.elements import targets
from ..model.multiblade import inverse_coleman
from .equations import ground_multiblade_params, ground_params
from ..numerics.integrate import output_grid, storable_end
from .kernel import integrate
from .simulate import _growth, _verdict

__all__ = ["GroundSimulation", "simulate_ground", "ground_initial_state",
           "dominant_coordinate", "multiblade_applies"]


@dataclass(frozen=True)
class GroundSimulation:
    """One simulation of a GroundModel and its steady state (module docstring).

    Attributes
    ----------
    model : GroundModel
    speed : float
        Rotor speed (rad/s for an SI model).
    kinematics : str
    init : dict
        The start: coordinate name -> value (lag angles ``lag1..`` in degrees).
    t, states : ndarray
        Sample times and states ``(q, zeta, q', zeta')``.
    amplitudes : dict
        Half peak-to-peak of each fuselage coordinate over the final window.
    hub_amplitudes : tuple
        Of the hub's x and y displacement.
    lag_amplitudes : ndarray (n,)
        Of each blade's lag angle (rad).
    frequency : float
        Dominant angular frequency of the fuselage motion (nan if decayed).
    growth_rate : float
        Envelope exponent of the transient (1/s): the divergence rate when diverged.
    status : Status
    """

    model: GroundModel = field(repr=False)
    speed: float
    kinematics: str
    init: dict
    t: np.ndarray = field(repr=False)
    states: np.ndarray = field(repr=False)
    amplitudes: dict
    hub_amplitudes: tuple
    lag_amplitudes: np.ndarray
    frequency: float
    growth_rate: float
    status: Status
    message: str
    nfev: int
    window: tuple = field(repr=False, default=())

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def lag_amplitude(self) -> float:
        """The largest blade lag amplitude (rad)."""
        return float(np.max(self.lag_amplitudes)) if self.lag_amplitudes.size else 0.0

    def to_dict(self) -> dict:
        si = self.model.units == "SI"
        out = {"status": self.status.code, "success": self.success, "message": self.message,
               "kinematics": self.kinematics, "init": dict(self.init),
               "frequency_rad_s" if si else "frequency": self.frequency,
               "growth_rate_per_s" if si else "growth_rate": self.growth_rate,
               "time_s" if si else "time": float(self.t[-1]) if self.t.size else 0.0,
               "nfev": self.nfev}
        if si:
            out = {"rpm": float(rad_s_to_rpm(self.speed)), "rad_s": self.speed} | out
            out["frequency_hz"] = self.frequency / (2.0 * math.pi)
            out |= amplitude_keys(self.amplitudes, self.hub_amplitudes)
            out["lag_amplitude_deg"] = math.degrees(self.lag_amplitude)
            out["lag_amplitudes_deg"] = np.degrees(self.lag_amplitudes).tolist()
        else:
            out = {"omega": self.speed} | out
            out |= amplitude_keys(self.amplitudes, self.hub_amplitudes, si=False)
            out["lag_amplitude_rad"] = self.lag_amplitude
        return out


def ground_initial_state(model: GroundModel, init) -> tuple[np.ndarray, dict]:
    """The start state from ``"x=0.05,y=0.02,lag2=3"`` or a dict (lag angles in deg,
    ``<name>_dot`` a rate); returns ``(state, parsed)``."""
    names = model.fuselage.names
    m, n = model.n_body, model.n_blades
    if isinstance(init, str):
        items = {}
        for part in filter(None, (p.strip() for p in init.split(","))):
            key, sep, value = part.partition("=")
            if not sep:
                raise ModelError(f"init: expected NAME=VALUE, got {part!r}")
            if key.strip() in items:
                raise ModelError(f"init {key.strip()}: given twice in {init!r}")
            try:
                items[key.strip()] = float(value)
            except ValueError:
                raise ModelError(f"init {key.strip()}: not a number: {value.strip()!r}") from None
    elif isinstance(init, dict):
        items = dict(init)
    else:
        raise ModelError(f"init must be 'NAME=VALUE,...' or a dict, got {init!r}")
    y = np.zeros(2 * (m + n))
    allowed = list(names) + [f"lag{k + 1}" for k in range(n)]
    for key, value in items.items():
        rate = key.endswith("_dot")
        base = key[:-4] if rate else key
        if base not in allowed:
            raise ModelError(f"init: unknown coordinate {key!r}; allowed: "
                             f"{', '.join(allowed)} (and NAME_dot for a rate)")
        v = check_real(f"init {key}", value, -1e6, 1e6)
        if base in names:
            j = names.index(base)
        else:
            j = m + int(base[3:]) - 1
            v = math.radians(v)
        y[j + (m + n if rate else 0)] = v
    return y, items


def _default_init(model: GroundModel) -> str:
    scale = 0.1 if model.units == "scaled" else 0.05
    return ",".join(f"{c}={scale}" for c in model.fuselage.names if c in ("x", "y")) or \
        f"{model.fuselage.names[0]}={scale}"


def _fuselage_frequencies(model: GroundModel) -> np.ndarray:
    fus = model.fuselage
    w2 = np.linalg.eigvals(np.linalg.solve(model.body_mass, fus.stiffness)).real
    return np.sqrt(np.maximum(w2, 0.0))


def simulate_ground(model, speed: float, *, init=None, kinematics: str = "linear",
                    t_end: float | None = None, t_max: float | None = None,
                    rtol: float = 1e-9, atol: float = 1e-12, settle_tol: float = 1e-4,
                    n_window: int = 20, samples_per_period: int = 32,
                    floor: float = 1e-6, ceiling: float | None = None,
                    multiblade: bool | None = None) -> GroundSimulation:
    """Simulate a GroundModel at a constant rotor speed and classify its steady state.

    Parameters
    ----------
    model : GroundModel or PaperForm
    speed : float
        Rotor speed (rad/s for an SI model, omega~ for a scaled one).
    init : str or dict, optional
        Start (:func:`ground_initial_state`); default 0.05 m (0.1 scaled) in x and y.
    kinematics : {"linear", "exact", "second_order"}
        The blade kinematics (:func:`~groundres.timedomain.equations.ground_params`).
    t_end, t_max : float, optional
        Least simulated time and the cap while waiting for a steady state
        (default 300 and 1200 periods of the slowest fuselage mode).
    settle_tol, n_window, floor, ceiling
        As in :func:`groundres.timedomain.simulate.simulate`; ``ceiling`` (default
        10 model units, 1e6 scaled) bounds every coordinate.
    multiblade : bool, optional
        Integrate the multiblade equations (constant coefficients; the same motion,
        faster) or the individual-blade ones; default: the multiblade ones where
        they hold (:func:`multiblade_applies`). True where they do not: ModelError.
    """
    g = as_model(model)
    w = check_real("speed", speed, 0.0, 1e5, low_open=True)
    init = _default_init(g) if init is None else init
    y0, parsed = ground_initial_state(g, init)
    freqs = _fuselage_frequencies(g)
    low, high = float(np.min(freqs)), float(np.max(freqs))
    if not low > 0:
        raise ModelError("the fuselage needs a stiffness in every coordinate to simulate "
                         "(a zero-frequency mode cannot settle)")
    period = 2.0 * math.pi / low
    t_end = 300.0 * period if t_end is None else check_real("t_end", t_end, 0.0, 1e7,
                                                            low_open=True)
    t_max = 4.0 * t_end if t_max is None else check_real("t_max", t_max, t_end, 1e8)
    n_window = check_int("n_window", n_window, 2, 10000)
    ceiling = (1e6 if g.units == "scaled" else 10.0) if ceiling is None else ceiling
    multiblade = _route(g, kinematics, multiblade)
    if multiblade:          # the same motion, constant coefficients (module docstring)
        p = ground_multiblade_params(g, w)
        y0 = _blades_to_multiblade(g, w, y0)
    else:
        p = ground_params(g, w, kinematics)
    dt = 2.0 * math.pi / (check_int("samples_per_period", samples_per_period, 8, 4096)
                          * (high + w))
    output_grid(0.0, t_end, dt, what=f"t_end (--time) = {t_end:g} at speed {w:g}",
                hint="shorten t_end (--time), or lower the speed")
    t_max = max(storable_end(t_max, dt), t_end)
    m, n = g.n_body, g.n_blades
    ts, ys, nfev, t0, y, status, message = [np.zeros(1)], [y0[None, :]], 0, 0.0, y0, None, ""
    t1 = t_end
    peak = 0.0
    while status is None:
        grid = output_grid(t0, t1, dt)
        res = integrate(p, y, (t0, float(grid[-1])), rtol=rtol, atol=atol, t_eval=grid)
        nfev += res.nfev
        ts.append(res.t)
        ys.append(res.y.T)
        if not res.success:
            status = Status.DIVERGED if res.status is Status.NONFINITE else Status.FAILED
            message = res.message
            break
        t0, y = float(res.t[-1]), res.y_final
        t_all, s_all = np.concatenate(ts), np.vstack(ys)
        if not np.all(np.isfinite(s_all)) or np.max(np.abs(s_all[:, :m + n])) > ceiling:
            status = Status.DIVERGED
            break
        recent = t_all >= 0.5 * t0
        j = dominant_coordinate(t_all, s_all, m)
        peak = max(peak, float(np.max(np.abs(s_all[:, j]))))
        status = _verdict(t_all[recent], s_all[recent, j], n_window, settle_tol, floor,
                          math.inf, peak)
        if status is None and t0 >= t_max - dt:
            status = Status.NOT_SETTLED
        t1 = min(t0 + 0.5 * t_end, t_max)
    t, states = np.concatenate(ts), np.vstack(ys)
    message = message or status.message
    j = dominant_coordinate(t, states, m) if np.all(np.isfinite(states)) else 0
    growth = float(_growth(t[np.all(np.isfinite(states), axis=1)],
                           states[np.all(np.isfinite(states), axis=1), j]))
    window = ()
    if status in (Status.PERIODIC, Status.QUASI_PERIODIC, Status.NOT_SETTLED):
        span = max(n_window * period, 0.25 * t[-1])
        grid = output_grid(t[-1], t[-1] + span, dt)
        res = integrate(p, states[-1], (t[-1], float(grid[-1])), rtol=rtol, atol=atol,
                        t_eval=grid)
        nfev += res.nfev
        if res.success:
            window = (t.size, t.size + res.t.size)
            t, states = np.concatenate([t, res.t]), np.vstack([states, res.y.T])
    if multiblade:
        states = _multiblade_to_blades(g, w, t, states)
    amps, hub, lag, freq = _steady(g, t, states, window, status, j)
    return GroundSimulation(model=g, speed=w, kinematics=kinematics, init=parsed, t=t,
                            states=states, amplitudes=amps, hub_amplitudes=hub,
                            lag_amplitudes=lag, frequency=freq, growth_rate=growth,
                            status=status, message=message, nfev=int(nfev), window=window)


def dominant_coordinate(t, states, m: int) -> int:
    """The body coordinate (of the first ``m`` states) that moves most over the second
    half of the samples: the one a steady state is judged on."""
    recent = t >= 0.5 * t[-1]
    return int(np.argmax(np.std(states[recent, :m], axis=0)))


def multiblade_applies(model, kinematics: str = "linear") -> bool:
    """Whether the multiblade equations hold the motion of ``model`` with constant coefficients.

    Identical blades (n >= 3), linear kinematics, velocity laws on the fuselage only:
    then :func:`simulate_ground` runs them by the constant-matrix kernel (faster, and
    the one kernel the paper's route compiles).
    """
    g = as_model(model)
    if kinematics != "linear" or not g.has_multiblade_form:
        return False
    return all(t.vector is not None and t.law.velocity_only for t in targets(g))


def _route(g, kinematics, multiblade) -> bool:
    applies = multiblade_applies(g, kinematics)
    if multiblade is None:
        return applies
    if multiblade and not applies:
        raise ModelError("multiblade=True needs identical blades (n >= 3), linear "
                         "kinematics and velocity laws on the fuselage only")
    return bool(multiblade)


def _blades_to_multiblade(g, w, y):
    m, n = g.n_body, g.n_blades
    b, db = inverse_coleman(n, 0.0)
    z = np.linalg.solve(b, y[m:m + n])
    zd = np.linalg.solve(b, y[2 * m + n:] - w * db @ z)
    return np.concatenate([y[:m], z, y[m + n:2 * m + n], zd])


def _multiblade_to_blades(g, w, t, states):
    m, n = g.n_body, g.n_blades
    b, db = inverse_coleman(n, w * np.asarray(t, dtype=float))    # (T, n, n)
    z, zd = states[:, m:m + n], states[:, 2 * m + n:]
    out = states.copy()
    out[:, m:m + n] = np.einsum("tkc,tc->tk", b, z)
    out[:, 2 * m + n:] = np.einsum("tkc,tc->tk", b, zd) + w * np.einsum("tkc,tc->tk", db, z)
    return out


def _steady(g, t, states, window, status, j):
    m, n = g.n_body, g.n_blades
    names = g.fuselage.names
    if status is Status.DECAYED or not window:
        zero = {c: 0.0 for c in names}
        return zero, (0.0, 0.0), np.zeros(n), math.nan
    tail = slice(window[0], window[1])
    q = states[tail, :m]
    half = 0.5 * np.ptp(q, axis=0)
    hub_xy = q @ g.fuselage.hub.T
    hub = tuple(float(v) for v in 0.5 * np.ptp(hub_xy, axis=0))
    lag = 0.5 * np.ptp(states[tail, m:m + n], axis=0)
    x = states[tail, j]
    cyc = cycles(t[tail], x)
    if status is Status.PERIODIC and len(cyc) >= 2:
        freq = 2.0 * math.pi / float(np.mean(cyc.period))
    else:
        f, power = spectrum(t[tail], x - np.mean(x))
        k = int(np.argmax(power[1:])) + 1
        if 1 <= k < power.size - 1:         # parabolic peak interpolation
            a, b, c = np.log(power[k - 1:k + 2] + 1e-300)
            shift = 0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c != 0 else 0.0
            freq = f[k] + shift * (f[1] - f[0])
        else:
            freq = f[k]
    return {c: float(v) for c, v in zip(names, half)}, hub, lag, float(freq)
