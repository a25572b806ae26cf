"""What an identification gives: estimates with intervals, modes, records, sweeps, fits.

Conventions (the JSON of ``groundres identify`` and :meth:`to_dict`): a mode is the pole
``s = -sigma + i w_d`` of the fixed frame; ``frequency_rad_s`` is the **damped**
frequency ``w_d`` (rad/s) and ``frequency_hz`` the same in Hz, ``decay_rate_per_s`` is
``sigma`` (1/s, negative for a growing mode), ``damping_ratio`` is
``zeta = sigma / |s|`` (so ``sigma = zeta w_n`` with ``w_n = |s|``, given as
``natural_frequency_rad_s``). Each has a standard error and a 95 % interval
(``damping_ratio_ci95: [lo, hi]``, value +- 1.96 standard errors).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..numerics.decay_fit import Z95
from ..status import Status

__all__ = ["Estimate", "MovingBlockEstimate", "IdentifiedMode", "Identification", "Z95"]


@dataclass(frozen=True)
class Estimate:
    """A value with its standard error; ``ci95`` is the likelihood-ratio ``interval`` where
    one was computed (:func:`groundres.numerics.decay_fit.profile_intervals`), else value
    +- 1.96 standard errors."""

    value: float
    std_error: float
    interval: tuple | None = None

    @property
    def ci95(self) -> tuple:
        if self.interval is not None:
            return tuple(self.interval)
        return (self.value - Z95 * self.std_error, self.value + Z95 * self.std_error)

    def scaled(self, factor: float) -> "Estimate":
        iv = None if self.interval is None else tuple(sorted(v * factor for v in self.interval))
        return Estimate(self.value * factor, self.std_error * abs(factor), iv)

    def covers(self, truth: float) -> bool:
        lo, hi = self.ci95
        return lo <= truth <= hi


def _keys(prefix: str, est: Estimate | None) -> dict:
    if est is None:
        return {prefix: None, f"{prefix}_ci95": None, f"{prefix}_std_error": None}
    return {prefix: est.value, f"{prefix}_ci95": list(est.ci95),
            f"{prefix}_std_error": est.std_error}


def _modal_keys(frequency, damping_ratio, decay_rate) -> dict:
    hz = None if frequency is None else frequency.scaled(1.0 / (2.0 * math.pi))
    return (_keys("frequency_rad_s", frequency) | _keys("frequency_hz", hz)
            | _keys("damping_ratio", damping_ratio) | _keys("decay_rate_per_s", decay_rate))


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class MovingBlockEstimate:
    """One mode by moving-block analysis of one band-passed channel.

    Attributes
    ----------
    channel : str
    band : (float, float)
        Band-pass edges, rad/s.
    frequency, damping_ratio, decay_rate : Estimate or None
        (None when not applicable; ``message`` says why.)
    block_s, span_s, start_s : float
        Block length, span of block starts fitted, and where the analysis began
        (after the filter's transient), s.
    n_boot : int
        Bootstrap repeats behind the standard errors.
    status : Status
    message : str
    """

    channel: str
    band: tuple
    frequency: Estimate | None
    damping_ratio: Estimate | None
    decay_rate: Estimate | None
    block_s: float = math.nan
    span_s: float = math.nan
    start_s: float = 0.0
    n_boot: int = 0
    status: Status = Status.SUCCESS
    message: str = ""
    trace: object = field(default=None, repr=False, compare=False)

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        return {"method": "moving_block", "channel": self.channel,
                "band_rad_s": list(self.band), "block_s": self.block_s,
                "span_s": self.span_s, "start_s": self.start_s, "n_boot": self.n_boot,
                "status": self.status.code, "success": self.success,
                "message": self.message or self.status.message} | _modal_keys(
                    self.frequency, self.damping_ratio, self.decay_rate)


#: how the modes are found: ERA poles refined by the multi-channel least-squares fit; where
#: the blades differ, that fit in Floquet form (:mod:`groundres.identify.floquet_fit`)
METHOD = "era+least_squares"
FLOQUET_METHOD = "era+floquet_least_squares"


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class IdentifiedMode:
    """One mode of a record (fixed frame; module docstring for the conventions).

    Attributes
    ----------
    frequency, damping_ratio, decay_rate, natural_frequency : Estimate
    method : str
        ``"era+least_squares"``: ERA poles (stabilisation diagram) refined by the
        multi-channel least-squares fit, whose covariance gives the intervals;
        ``"era+floquet_least_squares"``: that fit with each Floquet exponent's images tied
        (blades that differ), the mode reported at its strongest image.
    images : tuple of float
        The frequencies (rad/s) of the exponent's other images (a Floquet fit; else empty).
    channel : str
        Where the mode is largest against the noise.
    shape : dict
        Channel -> complex amplitude at the release, in the channel's SI unit.
    cycles : float
        Damped cycles in the analysed record.
    stable_orders : int
        Orders of the stabilisation diagram where the pole was stable.
    whirl : float or None
        ``(F - G) / (F + G)`` of the cyclic lag pair (+1: with the rotor), when the record
        has one; ``rotating_frequency`` the frequency the blades see, ``|nu - Omega|``.
    moving_block : MovingBlockEstimate or None
    cross_check : dict
        The two methods' differences in frequency and damping ratio, each against
        1.96 times their combined standard error, and whether both agree.
    label : str or None
        The predicted mode matched (with a model), ``predicted`` its pole.
    warnings : tuple of str
    """

    frequency: Estimate
    damping_ratio: Estimate
    decay_rate: Estimate
    natural_frequency: Estimate
    method: str = METHOD
    images: tuple = ()
    channel: str = ""
    shape: dict = field(default_factory=dict, repr=False)
    cycles: float = math.nan
    stable_orders: int = 0
    whirl: float | None = None
    rotating_frequency: float | None = None
    moving_block: MovingBlockEstimate | None = None
    cross_check: dict = field(default_factory=dict)
    label: str | None = None
    predicted: complex | None = None
    warnings: tuple = ()

    @property
    def pole(self) -> complex:
        return complex(-self.decay_rate.value, self.frequency.value)

    def to_dict(self) -> dict:
        out = _modal_keys(self.frequency, self.damping_ratio, self.decay_rate)
        out |= _keys("natural_frequency_rad_s", self.natural_frequency)
        out |= {"method": self.method, "images_rad_s": list(self.images),
                "channel": self.channel, "cycles": self.cycles,
                "stable_orders": self.stable_orders, "whirl": self.whirl,
                "rotating_frequency_rad_s": self.rotating_frequency,
                "shape": {k: {"abs": abs(v), "phase_deg": math.degrees(math.atan2(v.imag,
                                                                                  v.real))}
                          for k, v in self.shape.items()}}
        if self.label is not None:
            p = self.predicted
            out["label"] = self.label
            out["predicted"] = None if p is None else {
                "frequency_rad_s": p.imag, "decay_rate_per_s": -p.real,
                "damping_ratio": -p.real / abs(p)}
        out["moving_block"] = None if self.moving_block is None else self.moving_block.to_dict()
        out["cross_check"] = dict(self.cross_check)
        out["warnings"] = list(self.warnings)
        return out


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class Identification:
    """The modes of one record (:func:`groundres.identify.analysis.identify_modes`).

    Attributes
    ----------
    source : str
    speed : float or None
        Rotor speed, rad/s (from the record's rpm, else as given).
    speed_source : str
        ``"rpm"`` (the record's column), ``"given"``, ``"azimuth"`` or ``"once_per_rev"``
        (the mean slope of blade 1's azimuth, from its column or the pulse), or ``"none"``.
    channels : tuple of str
        The channels analysed (fixed frame; multiblade lag coordinates from the blades).
    frame : str
        ``"fixed"``, ``"multiblade"`` (from rotating-frame lag angles) or
        ``"fixed+multiblade"``.
    azimuth_source : str or None
    start_s, duration_s, sample_rate_hz : float
        Where the analysis began (the release), how long it ran, the sampling.
    modes : tuple of IdentifiedMode
        By frequency.
    diagram : StabilisationDiagram
    fit : DecayFit or None
    method : str
        How the record's modes were fitted: ``"era+least_squares"``, or
        ``"era+floquet_least_squares"`` where its poles include images one rotor speed
        apart (every mode's ``method`` is then the same).
    status : Status
    message : str
    warnings : tuple of str
    """

    source: str
    speed: float | None
    speed_source: str
    channels: tuple
    frame: str
    azimuth_source: str | None
    start_s: float
    duration_s: float
    sample_rate_hz: float
    modes: tuple
    diagram: object = field(repr=False, default=None)
    fit: object = field(repr=False, default=None)
    method: str = METHOD
    status: Status = Status.SUCCESS
    message: str = ""
    warnings: tuple = ()

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        speed = self.speed
        out = {"source": self.source, "method": self.method,
               "status": self.status.code, "success": self.success,
               "message": self.message or self.status.message,
               "rotor_speed_rad_s": speed,
               "rpm": None if speed is None else speed * 60.0 / (2.0 * math.pi),
               "speed_source": self.speed_source, "frame": self.frame,
               "azimuth_source": self.azimuth_source, "channels": list(self.channels),
               "start_s": self.start_s, "duration_s": self.duration_s,
               "sample_rate_hz": self.sample_rate_hz,
               "frequency_convention": "damped frequency Im(s) of the fixed-frame pole "
                                       "s = -decay_rate + i frequency",
               "modes": [m.to_dict() for m in self.modes],
               "warnings": list(self.warnings)}
        if self.diagram is not None:
            out["stabilisation"] = self.diagram.to_dict()
        return out
