"""Amplitude-dependent damping of a nonlinear record, against the describing function.

A record of a machine with nonlinear dampers (the quadratic gear damper ``c_h x' |x'|``)
decays at a rate that depends on its amplitude, and moving-block analysis, done over
short windows along the record (:func:`groundres.numerics.moving_block.local_decay`),
sees that rate change as the motion dies out. The describing function predicts it: at
amplitude X of the damper's coordinate at frequency w, each element on that coordinate
acts as its equivalent viscous damper ``c_eq(w X)`` (Tongue 1984, Eq. 24; for the
quadratic law ``8 c_h w X / (3 pi)``), and the mode's damping is that of the linear
model so obtained (:func:`groundres.identify.model_link.describing_function_poles`).
:func:`amplitude_damping` gives both along the record.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.signal import butter, sosfiltfilt

from ..errors import ModelError
from ..numerics.moving_block import local_decay
from .analysis import identify_modes, record_speed
from .checks import check_record
from .model_link import describing_function_poles
from .moving_block import neighbour_wait, settling_time
from .records import Record, read_record

__all__ = ["AmplitudeDamping", "amplitude_damping", "nonlinear_coordinates"]


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class AmplitudeDamping:
    """Damping against amplitude along a record (:func:`amplitude_damping`).

    Attributes
    ----------
    coordinate : str
        The channel analysed (a fuselage coordinate carrying the nonlinear element).
    speed : float
        Rotor speed, rad/s.
    pole : complex
        The mode followed (its multi-channel estimate over the whole record).
    time, amplitude : ndarray, shape (k,)
        Window centres (s) and the mode's amplitude in ``coordinate`` there (m or rad).
    frequency, damping_ratio : ndarray, shape (k,)
        Measured, window by window (moving block).
    predicted_damping_ratio, predicted_frequency : ndarray, shape (k,)
        The describing function's at each amplitude.
    """

    coordinate: str
    speed: float
    pole: complex
    time: np.ndarray = field(repr=False)
    amplitude: np.ndarray = field(repr=False)
    frequency: np.ndarray = field(repr=False)
    damping_ratio: np.ndarray = field(repr=False)
    predicted_damping_ratio: np.ndarray = field(repr=False)
    predicted_frequency: np.ndarray = field(repr=False)

    def to_dict(self) -> dict:
        return {"coordinate": self.coordinate, "rotor_speed_rad_s": self.speed,
                "mode_frequency_rad_s": self.pole.imag, "time_s": self.time.tolist(),
                "amplitude": self.amplitude.tolist(), "frequency_rad_s": self.frequency.tolist(),
                "damping_ratio": self.damping_ratio.tolist(),
                "predicted_damping_ratio": self.predicted_damping_ratio.tolist(),
                "predicted_frequency_rad_s": self.predicted_frequency.tolist()}


def nonlinear_coordinates(model, channels=None) -> tuple:
    """The fuselage coordinates of ``model`` that carry a nonlinear element of their own (a
    gear damper on x, y, roll or pitch), among ``channels`` when given: those whose damping
    :func:`amplitude_damping` follows; none where the blades differ (the describing
    function's poles are those of the multiblade equations)."""
    from ..model.elements import targets
    from .model_link import _model

    ground = _model(model)
    if not ground.has_multiblade_form:
        return ()
    names = ground.fuselage.names
    out = []
    for t in targets(ground):
        if t.vector is None or np.count_nonzero(t.vector) != 1:
            continue
        name = names[int(np.flatnonzero(t.vector)[0])]
        if name not in out and (channels is None or name in channels):
            out.append(name)
    return tuple(out)


def amplitude_damping(record, model, *, coordinate: str = "x", speed: float | None = None,
                      frequency: float | None = None, cycles: float = 2.0,
                      window_cycles: float = 4.0, floor: float = 20.0,
                      identification=None) -> AmplitudeDamping:
    """Moving-block damping along the record against the describing function's.

    Parameters
    ----------
    record : Record or path
    model : GroundModel, or a model file / example name
        With a nonlinear element on ``coordinate``.
    coordinate : str
        Fuselage coordinate (a record channel) carrying the element.
    speed : float, optional
        Rotor speed, rad/s, if the record has no rpm column.
    frequency : float, optional
        Damped frequency of the mode to follow (rad/s); default the mode largest in
        ``coordinate`` by the multi-channel route.
    cycles, window_cycles : float
        Block length and fit window of :func:`~groundres.numerics.moving_block.local_decay`.
    floor : float
        Windows whose amplitude is below ``floor`` times the channel's noise amplitude in
        the band are left out.
    identification : Identification, optional
        The record's :func:`~groundres.identify.analysis.identify_modes` (with moving block
        or without), when already computed: the mode is taken from it.
    """
    from .model_link import model_with

    if isinstance(model, str):
        model = model_with(model)
    rec = check_record(read_record(record) if not isinstance(record, Record) else record)
    w, _, _ = record_speed(rec, speed)
    if w is None:
        raise ModelError(f"{rec.source}: the rotor speed is needed (an rpm column, or speed)")
    if coordinate not in rec.channels:
        raise ModelError(f"{rec.source}: no {coordinate!r} channel; it has "
                         f"{', '.join(rec.channels)}")
    ident = identification if identification is not None else \
        identify_modes(rec, speed=w, n_boot=None)
    if ident.fit is None or coordinate not in ident.channels:
        raise ModelError(f"{rec.source}: no mode identified in {coordinate!r}")
    j = list(ident.channels).index(coordinate)
    if frequency is None:
        amps = np.abs(ident.fit.amplitudes[j]) if ident.fit is not None else []
        if not len(amps):
            raise ModelError(f"{rec.source}: no mode identified in {coordinate!r}")
        # the mode with the most of the channel's motion over the record, |A| / sigma
        k = int(np.argmax(amps / np.maximum(np.abs(ident.fit.poles.real), 1e-12)))
        pole = complex(ident.fit.poles[k])
    else:
        pole = min((complex(p) for p in ident.fit.poles), key=lambda p: abs(p.imag - frequency))
    # neighbours as in groundres.identify.moving_block: those that decay faster are waited
    # out, the others bound the band; a nonlinear decay is no sum of exponentials and the
    # fit spends extra poles near the mode on it, which are the mode, not neighbours
    x = rec.channels[coordinate]
    amps = ident.fit.amplitudes[j]
    k = int(np.argmin(np.abs(ident.fit.poles - pole)))
    others = [(p, a) for p, a in zip(ident.fit.poles, amps)
              if abs(p.imag - pole.imag) > 0.15 * pole.imag]
    duration = float(rec.time[-1] - rec.time[0] - ident.start_s)
    wait, persistent = neighbour_wait(pole, amps[k], others, duration)
    half = min([0.5 * pole.imag] + [0.5 * abs(p.imag - pole.imag) for p in persistent])
    dt = rec.dt
    top = 0.95 * math.pi / dt                   # the band's upper edge below Nyquist
    if pole.imag >= top or pole.imag - half <= 0.0:
        raise ModelError(f"{rec.source}: the {coordinate} mode at {pole.imag:.5g} rad/s lies "
                         f"too near the Nyquist frequency ({math.pi / dt:.5g} rad/s) for a "
                         f"band-pass filter around it")
    sos = butter(4, [(pole.imag - half) / (2 * math.pi),
                     min(pole.imag + half, top) / (2 * math.pi)],
                 btype="bandpass", fs=1.0 / dt, output="sos")
    k0 = int(math.ceil(max(settling_time(sos, dt), wait) / dt))
    start = int(np.searchsorted(rec.time, rec.time[0] + ident.start_s))
    yf = sosfiltfilt(sos, x[start:])[k0:]
    loc = local_decay(yf, dt, pole.imag, cycles=cycles, window_cycles=window_cycles)
    # white noise from the second difference (the decay itself, sampled many times a
    # cycle, hardly moves it); the residual of the fit would count the nonlinear misfit
    raw = rec.channels[coordinate][start:]
    noise = float(np.std(np.diff(raw, 2)) / math.sqrt(6.0))
    keep = loc.amplitude > floor * noise * math.sqrt(2.0 * half * dt / math.pi)
    # a window whose frequency is far from the mode's (more than half the band's half
    # width) measures another mode leaking through the filter, not this one: once
    # hammond1974's heavily damped body x mode (zeta 0.35, 11.96 rad/s) had died out the
    # windows read 10.1 rad/s and zeta 0.06-0.11, tabulated as its damping
    keep &= np.abs(loc.frequency - pole.imag) <= 0.5 * half
    amp = loc.amplitude[keep]
    freq = loc.frequency[keep]
    zeta = loc.damping_ratio[keep]
    pred = describing_function_poles(model, w, coordinate, amp, pole.imag)
    near = np.array([row[int(np.argmin(np.abs(row - pole)))] if row.size else np.nan
                     for row in pred])
    return AmplitudeDamping(coordinate=coordinate, speed=w, pole=pole,
                            time=loc.time[keep] + rec.time[start] + k0 * dt, amplitude=amp,
                            frequency=freq, damping_ratio=zeta,
                            predicted_damping_ratio=-near.real / np.abs(near),
                            predicted_frequency=near.imag)
