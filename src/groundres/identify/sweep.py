"""Speed sweeps: the measured modes against rotor speed, against the model's prediction.

Records come one per speed, or as one long run-up record whose ``rpm`` column says where
the rotor dwelt: :func:`rpm_windows` cuts it into the stretches where the speed stays
within +-1 % (trimmed to +-0.2 % at its ends; at least :data:`MIN_WINDOW_S` long), each
identified as its own record. :func:`compare_sweep` matches every measured mode to the model's predicted mode
nearest it at its speed (:func:`groundres.identify.updating.match_modes`) and gives the
predicted curves over the speed range: the "measured against predicted" diagram.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..numerics.threads import single_blas_thread
from .analysis import _speed_arg, identify_modes
from .checks import check_record
from .model_link import predicted_modes
from .records import Record, read_record
from .updating import match_modes

__all__ = ["rpm_windows", "identify_sweep", "Sweep", "compare_sweep", "SweepComparison",
           "MIN_WINDOW_S"]

#: shortest dwell of a run-up record that is identified, s
MIN_WINDOW_S = 4.0


def rpm_windows(rec: Record, *, tolerance: float = 0.01, min_duration: float = MIN_WINDOW_S):
    """The record's stretches of nearly constant rotor speed (module docstring), as
    records; the whole record when its speed never varies by more than ``tolerance``."""
    if rec.rpm is None:
        return [rec]
    rpm = np.asarray(rec.rpm, dtype=float)
    if np.ptp(rpm) <= 2.0 * tolerance * np.mean(rpm):
        return [rec]
    out, i, n = [], 0, rpm.size
    while i < n:
        j, lo, hi = i + 1, rpm[i], rpm[i]
        while j < n:
            lo, hi = min(lo, rpm[j]), max(hi, rpm[j])
            if hi - lo > 2.0 * tolerance * 0.5 * (hi + lo):
                break
            j += 1
        # the window's ends may still be on a ramp within the tolerance: trim them to
        # where the speed is within a fifth of it of the window's median
        a, b = i, j
        mid = float(np.median(rpm[i:j]))
        while a < b - 1 and abs(rpm[a] - mid) > 0.2 * tolerance * mid:
            a += 1
        while b - 1 > a and abs(rpm[b - 1] - mid) > 0.2 * tolerance * mid:
            b -= 1
        if rec.time[b - 1] - rec.time[a] >= min_duration:
            part = rec.select(slice(a, b))
            out.append(Record(time=part.time, channels=part.channels,
                              source=f"{rec.source}[{rec.time[a]:.4g}-{rec.time[b - 1]:.4g} s]",
                              columns=part.columns, azimuth=part.azimuth, rpm=part.rpm,
                              pulse=part.pulse, metadata=part.metadata,
                              warnings=part.warnings))
        i = j
    if not out:
        raise ModelError(f"{rec.source}: column {rec.column('rpm')!r}: the speed never stays "
                         f"within +-{100 * tolerance:g} % for {min_duration:g} s; no window to "
                         f"identify")
    return out


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class Sweep:
    """Identified records of a speed sweep (:func:`identify_sweep`), by speed; ``records``
    the records (rpm windows) themselves, in the same order."""

    identifications: tuple
    records: tuple = field(default=(), repr=False)

    @property
    def speeds(self) -> np.ndarray:
        return np.array([np.nan if i.speed is None else i.speed for i in self.identifications])

    def modes(self) -> list:
        """``(identification, mode)`` of every mode of every record."""
        return [(i, m) for i in self.identifications for m in i.modes]


@single_blas_thread
def identify_sweep(records, *, speed=None, rpm=None, windows: bool = True,
                   **options) -> Sweep:
    """Identify each record (cut into rpm windows when ``windows``), sorted by speed.

    ``records``: paths or :class:`Record`s; ``speed`` (rad/s) or ``rpm`` for records
    without an rpm column; ``options`` go to
    :func:`groundres.identify.analysis.identify_modes`.
    """
    from ..validation import check_bool, check_options

    speed = _speed_arg(speed, rpm)
    windows = check_bool("windows", windows)
    check_options(options, identify_modes, "identify_sweep (passed to identify_modes)",
                  skip=("record", "speed", "rpm"))
    if isinstance(records, (str, bytes, Record)) or not hasattr(records, "__iter__"):
        raise ModelError(f"records must be a sequence of records (paths or Records), got "
                         f"{type(records).__name__} {records!r}; one record is "
                         f"[record]"[:200])
    records = list(records)
    if not records:             # answered an empty Sweep, as if a sweep had been identified
        raise ModelError("records must name at least one record (a path or a Record), got "
                         "none")
    parts = []
    for r in records:
        rec = read_record(r) if not isinstance(r, Record) else r
        if windows and rec.rpm is not None:
            rec = check_record(rec, options.get("n_blades"))
            parts += rpm_windows(rec)
        else:
            parts.append(rec)
    idents = [identify_modes(p, speed=speed, **options) for p in parts]
    order = sorted(range(len(idents)),
                   key=lambda k: np.inf if idents[k].speed is None else idents[k].speed)
    return Sweep(identifications=tuple(idents[k] for k in order),
                 records=tuple(parts[k] for k in order))


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class SweepComparison:
    """Measured modes against the model's prediction (:func:`compare_sweep`).

    Attributes
    ----------
    sweep : Sweep
    speeds : ndarray, shape (k,)
        Speeds of the predicted curves, rad/s.
    predicted : PredictedModes
        Along ``speeds``.
    matched : tuple of (Identification, IdentifiedMode, str or None, complex or None)
        Each measured mode with the name and pole of the predicted mode matched at its
        speed (None: none within 30 %).
    model_name : str
    """

    sweep: Sweep
    speeds: np.ndarray = field(repr=False)
    predicted: object = field(repr=False)
    matched: tuple = field(repr=False)
    model_name: str = ""

    def to_dict(self) -> dict:
        rows = []
        for ident, mode, name, pole in self.matched:
            rows.append({"source": ident.source, "rotor_speed_rad_s": ident.speed,
                         "label": name,
                         "measured": {"frequency_rad_s": mode.frequency.value,
                                      "damping_ratio": mode.damping_ratio.value,
                                      "damping_ratio_ci95": list(mode.damping_ratio.ci95)},
                         "predicted": None if pole is None else {
                             "frequency_rad_s": pole.imag,
                             "damping_ratio": -pole.real / abs(pole)}})
        return {"model": self.model_name, "modes": rows}


def compare_sweep(sweep: Sweep, model, *, count: int = 200) -> SweepComparison:
    """Match the sweep's modes to ``model``'s at their speeds; the predicted curves over
    the sweep's speed range (+-10 %), ``count`` speeds."""
    speeds = sweep.speeds[np.isfinite(sweep.speeds)]
    if speeds.size == 0:
        raise ModelError("measured against predicted needs the rotor speed of the records "
                         "(an rpm column, or --rpm)")
    lo, hi = 0.9 * speeds.min(), 1.1 * speeds.max()
    grid = np.unique(np.concatenate([np.linspace(lo, hi, count), speeds]))
    pm = predicted_modes(model, grid)
    matched = []
    for ident in sweep.identifications:
        if ident.speed is None:
            matched += [(ident, m, None, None) for m in ident.modes]
            continue
        pred, cols = pm.candidates(ident.speed)
        pairs = dict(match_modes([m.pole for m in ident.modes], pred))
        for i, m in enumerate(ident.modes):
            j = pairs.get(i)
            matched.append((ident, m, None if j is None else pm.names[cols[j]],
                            None if j is None else complex(pred[j])))
    name = getattr(model, "name", str(model))
    return SweepComparison(sweep=sweep, speeds=grid, predicted=pm, matched=tuple(matched),
                           model_name=name)
