"""Everything identification asks of the rest of groundres, one function per question.

The identification of measured records (:mod:`groundres.identify`) knows the model only
through these functions, so that a change of the model's API is a change here:

(a) :func:`model_with` -- a model file (or example) with some of its keys set: the model
    that model updating varies;
(b) :func:`predicted_modes` -- the model's modes at some rotor speeds: frequency, damping
    ratio, decay rate and name of each (:func:`groundres.linear.bands.linear_response`);
(c) :func:`simulate_motion` and :func:`simulation_signals` -- the model's motion from a
    start (:func:`groundres.timedomain.simulate.simulate`) and what a rig would record
    of it (:func:`groundres.identify.records.simulated_record` makes the record);
(d) :func:`describing_function_poles` -- the poles of the model with its nonlinear gear
    elements replaced by their describing-function damping at given amplitudes.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ModelError

__all__ = ["assign_poles", "model_with", "helicopter_of", "fit_keys", "key_value",
           "PredictedModes", "predicted_modes", "simulate_motion", "simulation_signals",
           "describing_function_poles"]


# -- (a) a model file with keys set ----------------------------------------------------

def _model(model):
    """A GroundModel from a GroundModel, a model file (``.toml``) or an example name."""
    from ..io.reader import example, load_model
    from ..model.ground import GroundModel

    if isinstance(model, GroundModel):
        return model
    if not isinstance(model, (str, os.PathLike)):     # 5 was looked up as example '5'
        raise ModelError(f"model must be a GroundModel, a model file (.toml) or an example "
                         f"name, got {type(model).__name__} {model!r}"[:200])
    text = os.fspath(model)
    if text.lower().endswith(".toml"):
        return load_model(text)
    return example(text)


def helicopter_of(model):
    """The :class:`~groundres.io.helicopter.Helicopter` a model was built from, or None
    (a model in the paper's scaled units, or one built from its parts)."""
    from ..io.helicopter import Helicopter

    p = _model(model).parameters
    return p if isinstance(p, Helicopter) else None


def fit_keys(model) -> tuple:
    """The numeric ``[helicopter]`` keys of a dimensional model file that model updating
    can set (``lag_damper_N_m_s_per_rad``, ``gear_damping_N_s_per_m`` ...)."""
    from ..io.keys import HELICOPTER_KEYS, LIST_FIELDS

    g = _model(model)
    heli = helicopter_of(g)
    if heli is None:
        raise ModelError(f"{g.name}: model updating needs a dimensional model "
                         f"(kind = 'helicopter')")
    idle = heli.idle_fields()           # keys with no effect on this model: not offered
    out = []
    for key, (name, _) in HELICOPTER_KEYS.items():
        value = getattr(heli, name)
        if name in idle:
            continue
        if name in LIST_FIELDS:
            if value is not None:
                out += [f"{key}[{k + 1}]" for k in range(len(value))]
        elif isinstance(value, float) and name != "n_blades":
            out.append(key)
    return tuple(out)


def model_with(model, values: dict | None = None):
    """The GroundModel of a model file or example name with the ``[helicopter]`` keys
    ``values`` set (``{"lag_damper_N_m_s_per_rad": 3000.0}``; a per-blade list entry as
    ``"lag_dampers_N_m_s_per_rad[2]"``, 1-based).

    ModelError names the key when it is unknown, not numeric, or its value is out of range.
    """
    from ..io.keys import HELICOPTER_KEYS, LIST_FIELDS

    g = _model(model)
    if not values:
        return g
    heli = helicopter_of(g)
    if heli is None:
        raise ModelError(f"{g.name}: setting keys needs a dimensional model "
                         f"(kind = 'helicopter')")
    allowed = fit_keys(g)
    changes = {}
    for key, value in values.items():
        m = re.fullmatch(r"(\w+)\[(\d+)\]", key)
        base = m.group(1) if m else key
        if base not in HELICOPTER_KEYS or key not in allowed:
            raise ModelError(f"{g.name}: key {key!r} is not a numeric [helicopter] key of "
                             f"this model; allowed: {', '.join(allowed)}")
        name = HELICOPTER_KEYS[base][0]
        if name in LIST_FIELDS:
            entries = list(changes.get(name, getattr(heli, name)))
            entries[int(m.group(2)) - 1] = float(value)
            changes[name] = tuple(entries)
        else:
            changes[name] = float(value)
    try:
        return g.with_parameters(**changes)
    except ModelError as exc:
        raise ModelError(f"{g.name}: {', '.join(values)}: {exc}") from None


def key_value(model, key: str) -> float:
    """The value of ``[helicopter]`` key ``key`` (as :func:`model_with` reads it)."""
    from ..io.keys import HELICOPTER_KEYS

    g = _model(model)
    heli = helicopter_of(g)
    m = re.fullmatch(r"(\w+)\[(\d+)\]", key)
    base = m.group(1) if m else key
    if heli is None or base not in HELICOPTER_KEYS or key not in fit_keys(g):
        raise ModelError(f"{g.name}: key {key!r} is not a numeric [helicopter] key of this "
                         f"model")
    value = getattr(heli, HELICOPTER_KEYS[base][0])
    return float(value[int(m.group(2)) - 1] if m else value)


# -- (b) predicted modes ---------------------------------------------------------------

# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class PredictedModes:
    """The model's modes at rotor speeds (:func:`predicted_modes`).

    Attributes
    ----------
    speeds : ndarray, shape (k,)
        Rotor speeds in the model's unit (rad/s for SI), ascending.
    names : tuple of str, length p
        Mode names (``"regressive lag"``, ``"body x"`` ...).
    poles : ndarray of complex, shape (k, p)
        ``-sigma + i w_d`` with ``w_d > 0``, fixed frame (NaN where a Floquet mode is
        not oscillatory at that speed).
    floquet : bool
        Floquet modes (a rotor with dissimilar or two blades): each is seen at its
        frequency plus any multiple of the rotor speed, with the same decay rate
        (:meth:`candidates`).
    """

    speeds: np.ndarray
    names: tuple
    poles: np.ndarray = field(repr=False)
    floquet: bool = False

    @property
    def frequency(self) -> np.ndarray:
        """Damped frequency, rad/s, (k, p)."""
        return self.poles.imag

    @property
    def decay_rate(self) -> np.ndarray:
        return -self.poles.real

    @property
    def damping_ratio(self) -> np.ndarray:
        return -self.poles.real / np.abs(self.poles)

    def at(self, speed: float) -> np.ndarray:
        """Poles at ``speed`` (the nearest computed speed), (p,)."""
        return self.poles[int(np.argmin(np.abs(self.speeds - speed)))]

    def candidates(self, speed: float, sidebands: int = 2) -> tuple:
        """``(poles, columns)``: what a record at ``speed`` can show of each mode, and the
        mode (index into ``names``) of each. Multiblade modes: their poles. Floquet
        modes: also the sidebands ``-sigma + i |w + j W|``, ``0 < |j| <= sidebands``
        (the periodic factor of a Floquet mode carries every harmonic of the rotor
        speed W; a fixed-frame signal shows the mode at each with the same decay)."""
        k = int(np.argmin(np.abs(self.speeds - speed)))
        p = self.poles[k]
        cols = np.arange(p.size)
        if not self.floquet:
            return p, cols
        j = np.arange(-sidebands, sidebands + 1)[:, None]
        ext = p.real[None, :] + 1j * np.abs(p.imag[None, :] + j * self.speeds[k])
        keep = np.abs(ext.imag) > 0
        return ext[keep], np.broadcast_to(cols, ext.shape)[keep]


def predicted_modes(model, speeds) -> PredictedModes:
    """The linear(ised) model's modes at ``speeds`` (rad/s for SI) as a record shows them
    in the fixed frame: identical blades (n >= 3), the multiblade eigenvalues, tracked and
    named (:func:`groundres.linear.bands.linear_response`); otherwise (a failed damper,
    dissimilar or two blades) the Floquet modes of :func:`_floquet_poles`."""
    from ..linear.bands import linear_response

    ground = _model(model)
    speeds = np.unique(np.asarray(speeds, dtype=float))
    if not ground.has_multiblade_form:
        rows = [_floquet_poles(ground, float(w)) for w in speeds]
        table, labels = _tracked([r[0] for r in rows], [r[1] for r in rows])
        return PredictedModes(speeds=speeds, names=_column_names(labels), poles=table,
                              floquet=True)
    res = linear_response(ground, speeds, method="multiblade")
    names = res.modes
    poles = np.column_stack([res.mode_root(n) for n in names])
    return PredictedModes(speeds=res.speeds, names=tuple(names), poles=poles)


def assign_poles(poles, reference):
    """``(rows, cols, cost)``: the one-to-one assignment of ``poles`` to ``reference`` of
    least total relative distance ``|p - r| / |p|`` (a non-finite distance, a pole the
    other side lacks, costs 1e300)."""
    from scipy.optimize import linear_sum_assignment

    cost = np.abs(poles[:, None] - reference[None, :]) / np.abs(poles)[:, None]
    cost[~np.isfinite(cost)] = 1e300
    rows, cols = linear_sum_assignment(cost)
    return rows, cols, cost


def _tracked(rows, labels) -> tuple:
    """The poles of consecutive speeds as columns that follow each mode (the assignment of
    least total relative pole distance from one speed to the next; NaN where a mode is
    not oscillatory), numbered by frequency at the first speed, and each entry's name
    (``labels``, per row, None where the table is NaN)."""
    width = max((len(r) for r in rows), default=0)
    table = np.full((len(rows), width), np.nan + 1j * np.nan)
    names = np.full((len(rows), width), None, dtype=object)
    last = np.full(width, np.nan + 1j * np.nan)
    for k, (r, lab) in enumerate(zip(rows, labels)):
        if k == 0 or not np.isfinite(last).any():
            i, j = np.arange(len(r)), np.arange(len(r))
        else:
            i, j, _ = assign_poles(r, last)
        table[k, j] = r[i]
        names[k, j] = [lab[q] for q in i]
        last = np.where(np.isfinite(table[k]), table[k], last)
    return table, names


def _column_names(labels) -> tuple:
    """One name per column of :func:`_tracked`: the one its entries carry at the most
    speeds; a column whose names are all taken by columns that carry them more often is
    ``"Floquet mode k"``."""
    from collections import Counter

    counts = [Counter(n for n in labels[:, j] if n is not None)
              for j in range(labels.shape[1])]
    out, taken = [None] * len(counts), set()
    for _, name, j in sorted(((c, n, j) for j, cc in enumerate(counts)
                              for n, c in cc.items()), key=lambda x: (-x[0], x[2])):
        if out[j] is None and name not in taken:
            out[j] = name
            taken.add(name)
    return tuple(n if n is not None else f"Floquet mode {j + 1}" for j, n in enumerate(out))


def _floquet_poles(ground, speed: float, n_samples: int = 64) -> tuple:
    """``(poles, names)``: the fixed-frame poles ``-sigma + i w`` (w > 0, ascending) of the
    oscillatory Floquet modes of the individual-blade equations at ``speed``, and their
    names (:func:`_floquet_names`).

    A Floquet mode is ``e^{lambda t} p(t)`` with ``p`` periodic in the rotor period, so its
    exponent's imaginary part is defined only up to multiples of the rotor speed W. A
    record sees the mode at the frequency where its signals carry it: ``Im lambda + j W``
    for the harmonic ``j`` of ``p`` in which the fuselage moves most (the multiblade lag
    coordinates where the fuselage does not move). For identical blades these are the
    multiblade eigenvalues (``tests/identify``).
    """
    from ..linear.floquet import fundamental_samples
    from ..model.multiblade import inverse_coleman

    tau, phi = fundamental_samples(ground, speed, n_samples)
    period = 2.0 * np.pi / speed
    mu, vec = np.linalg.eig(phi[-1])
    keep = mu.imag > 1e-12 * np.abs(mu)                 # one of each oscillatory pair
    mu, vec = mu[keep], vec[:, keep]
    lam = np.log(mu) / period
    m, n = ground.n_body, ground.n_blades
    p = (phi[:-1] @ vec) * np.exp(-np.outer(tau, lam))[:, None, :]       # (t, state, mode)
    harmonic = np.fft.fftfreq(n_samples, 1.0 / n_samples)

    def dominant(q):                    # per mode: the harmonic of p where q moves most
        energy = np.sum(np.abs(np.fft.fft(q, axis=0)) ** 2, axis=1)    # (harmonic, mode)
        return harmonic[np.argmax(energy, axis=0)]

    body = p[:, :m]
    shift = dominant(body)
    if n >= 3:
        rests = np.max(np.abs(body), axis=(0, 1)) < 1e-6 * np.max(np.abs(p), axis=(0, 1))
        lags = np.linalg.solve(inverse_coleman(n, speed * tau).matrix, p[:, m:m + n])
        shift = np.where(rests, dominant(lags), shift)
    frequency = np.abs(lam.imag + shift * speed)
    order = np.argsort(frequency)
    poles = (lam.real + 1j * frequency)[order]
    poles = poles[frequency[order] > 0]
    return poles, _floquet_names(ground, speed, poles)


def _floquet_names(ground, speed, poles) -> list:
    """The name of each Floquet pole: that of the same exponent (the same decay rate, the
    frequency the same modulo the rotor speed, either sign) among
    :func:`groundres.linear.floquet_modes.fixed_frame_modes`, which names each mode from
    its fixed-frame shape at the harmonic of most kinetic energy as the multiblade modes
    are named. (That harmonic, the fuselage's or the lag coordinates' as above, can differ:
    the failed blade's own mode carries its energy at two; the poles keep the record's
    rule, which follows the modes smoothly in speed.)"""
    from scipy.optimize import linear_sum_assignment

    from ..linear.floquet_modes import fixed_frame_modes

    lam, labels = fixed_frame_modes(ground, speed)
    ref, names = [], []
    for s, name in zip(lam, labels):
        if abs(s.imag) > 1e-9 * abs(s) and name not in names:
            ref.append(s)
            names.append(name)
    if not ref:
        return [f"Floquet mode {j + 1}" for j in range(len(poles))]
    ref = np.array(ref)

    def wrapped(x):                                 # distance of x to a multiple of W
        return np.abs((x + 0.5 * speed) % speed - 0.5 * speed)

    cost = np.abs(poles.real[:, None] - ref.real[None, :]) + np.minimum(
        wrapped(poles.imag[:, None] - ref.imag[None, :]),
        wrapped(poles.imag[:, None] + ref.imag[None, :]))
    rows, cols = linear_sum_assignment(cost)
    out = [f"Floquet mode {j + 1}" for j in range(len(poles))]
    for r, c in zip(rows, cols):
        out[r] = names[c]
    return out


# -- (c) a simulated record ------------------------------------------------------------

def simulate_motion(model, speed: float, *, init, duration: float,
                    kinematics: str = "linear"):
    """The motion of ``model`` released from ``init`` at rotor ``speed`` (rad/s for SI)
    for at least ``duration`` s (:func:`groundres.timedomain.simulate.simulate`)."""
    from ..timedomain.simulate import simulate

    return simulate(_model(model), float(speed), init=init, kinematics=kinematics,
                    t_end=float(duration), t_max=float(duration))


def simulation_signals(sim, *, duration=None) -> dict:
    """What a test rig would record of a :class:`~groundres.timedomain.simulate.Simulation`,
    as the fields of a :class:`~groundres.identify.records.Record`:
    fuselage coordinates named x, y, roll, pitch, the hub accelerations ``ax``, ``ay``,
    every blade's lag angle, blade 1's azimuth and the rotor speed (SI, no noise), up to
    ``duration`` s."""
    from scipy.interpolate import CubicSpline

    from ..model.units import rad_s_to_rpm

    g = sim.model
    m, n = g.n_body, g.n_blades
    t, states = np.asarray(sim.t), np.asarray(sim.states)
    _, first = np.unique(t, return_index=True)          # chunk joins repeat a sample
    t, states = t[first], states[first]
    spline = CubicSpline(t, states)
    # a rig samples at one rate: the simulation's own step (the median; chunk ends and the
    # final window's grid lie off it), the states at the grid's nodes are the samples
    # themselves (the spline passes through them)
    end = t[-1] if duration is None else min(float(duration), t[-1])
    dt = float(np.median(np.diff(t)))
    grid = t[0] + dt * np.arange(int(math.floor((end - t[0]) / dt + 1e-9)) + 1)
    states = spline(grid)
    acc = spline.derivative()(grid)[:, m + n:2 * m + n] @ g.fuselage.hub.T
    t = grid
    channels = {name: states[:, j] for j, name in enumerate(g.fuselage.names)
                if name in ("x", "y", "roll", "pitch")}
    channels["ax"], channels["ay"] = acc[:, 0], acc[:, 1]
    for k in range(n):
        channels[f"lag{k + 1}"] = states[:, m + k]
    w = float(sim.speed)
    rpm = float(rad_s_to_rpm(w))
    meta = {"model": g.name, "n_blades": str(n), "rotor_speed_rad_s": f"{w:.12g}",
            "rpm": f"{rpm:.12g}",
            "init": ",".join(f"{k}={v:g}" for k, v in sim.init.items()),
            "kinematics": sim.kinematics}
    return {"time": t - t[0], "channels": channels, "azimuth": w * (t - t[0]),
            "rpm": np.full(t.size, rpm), "metadata": meta}


# -- (d) describing-function poles -----------------------------------------------------

def describing_function_poles(model, speed: float, coordinate: str, amplitudes,
                              frequency: float) -> np.ndarray:
    """Poles of the model whose gear elements see the motion ``X sin(w t)`` of fuselage
    coordinate ``coordinate``, for each amplitude X in ``amplitudes`` (m or rad).

    Each element on that coordinate is replaced by its describing-function damping
    ``c_eq(w X)`` (the law's :meth:`~groundres.model.damper_law.DamperLaw.equivalent_damping`), the others
    by their small-motion coefficients. Returns the poles (upper half plane) of the
    resulting linear multiblade equations, shape (len(amplitudes), 2N / 2 ...) sorted by
    frequency.
    """
    from ..linear.modes import state_matrix_of
    from ..model.elements import linearised, targets
    ground = _model(model)
    names = ground.fuselage.names
    if coordinate not in names:
        raise ModelError(f"coordinate must be one of {', '.join(names)}, got {coordinate!r}")
    j = names.index(coordinate)
    on = [t for t in targets(ground) if t.vector is not None and abs(t.vector[j]) > 0
          and np.count_nonzero(t.vector) == 1]
    if not on:
        raise ModelError(f"{ground.name}: no nonlinear element on {coordinate!r}")
    rest = replace(ground, elements=tuple(e for i, e in enumerate(ground.elements)
                                          if i not in {t.element for t in on}))
    base = linearised(rest)
    mass, damp, stiff = base.multiblade_mck(float(speed))
    out = []
    for amp in np.atleast_1d(np.asarray(amplitudes, dtype=float)):
        v = max(float(frequency) * amp, 1e-300)
        extra = sum(float(np.atleast_1d(t.law.equivalent_damping(np.array([v])))[0])
                    for t in on)
        d = damp.copy()
        d[j, j] += extra
        s = np.linalg.eigvals(state_matrix_of(mass, d, stiff))
        out.append(np.sort_complex(s[s.imag > 0]))
    return np.array(out)

