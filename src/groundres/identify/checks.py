"""What is wrong with a record's data, said in one line that names the file and the column.

:func:`check_record` refuses (:class:`~groundres.errors.ModelError`, the command line's
exit status 2) what no answer can come from, and warns where the answer is still usable:

============================================  =========================================
defect                                        outcome
============================================  =========================================
NaN or inf in ``time_s``, the azimuth, rpm    error (line and time of the first)
NaN or inf in a channel, or a spike (a value  the channel is dropped with a warning (all
over 1000 times its 99th-percentile           lag channels, for a lag angle) while
distance from the median)                     another remains; else error
time not increasing                           error (the line)
a sample interval outside [1e-7, 10] s        error (the times' unit, or corrupt)
a gap (a step over 1.5 times the median)      error (where, how long)
uneven steps (jitter over 0.1 %, no gap)      resampled to the median step by cubic
                                              spline, with a warning
fewer than 64 samples                         error
a channel clipped (runs of samples at its     the record starts after the last clipped
extreme value: two runs, or one at the        sample, with a warning, if that keeps 60 %
start)                                        of it; else error
rotor speed in ``rpm`` not in (0, 954929]     error
a constant channel (no motion)                dropped with a warning; error if every
                                              channel is
============================================  =========================================

A record shorter than a few cycles of a mode, and a mode above the Nyquist frequency, are
judged where the modes are known (:mod:`groundres.identify.analysis`).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..errors import ModelError
from ..validation import MAX_BLADES, MAX_RPM
from .multiblade import blade_columns_problem
from .records import Record

__all__ = ["check_record", "MIN_SAMPLES", "STEP_RANGE", "clipped_span"]

#: fewest samples of a record
MIN_SAMPLES = 64
#: a step longer than this many median steps is a gap
_GAP = 1.5
#: relative spread of the steps above which the record is resampled
_JITTER = 1e-3
#: a clipped channel: at least this many runs of >= 3 samples at its extreme
_CLIP_RUN = 3
#: sample intervals taken, s: a ground-resonance record resolves modes of about 0.1 to
#: 100 Hz, which a step of 10 s (Nyquist 0.05 Hz) already cannot, and no recorder samples
#: faster than every 1e-7 s (10 MHz); a step outside is a time column in another unit, or
#: corrupt (times scaled by 1e300 gave eight modes at 1e-299 rad/s, exit status 0)
STEP_RANGE = (1e-7, 10.0)


def _where(rec: Record, i: int) -> str:
    lines = rec.metadata.get("_lines")
    at = f"line {int(lines[i])}" if lines is not None and i < len(lines) else f"sample {i}"
    t = rec.time[i] if np.isfinite(rec.time[i]) else None
    return at + (f" (t = {t:g} s)" if t is not None else "")


#: a sample this many times the channel's 99th-percentile distance from its median is
#: not a measurement (a corrupt value, 1e308 for a missing one)
_SPIKE = 1e3


def _unusable(x: np.ndarray) -> np.ndarray:
    """Non-finite samples and spikes (:data:`_SPIKE`) of one channel, a bool array."""
    bad = ~np.isfinite(x)
    good = x[~bad]
    if good.size:
        dev = np.abs(good - np.median(good))
        level = float(np.percentile(dev, 99))
        if level > 0:
            bad[~bad] = dev > _SPIKE * level
    return bad


def _finite(rec: Record) -> Record:
    for name, arr in (("time", rec.time), ("azimuth", rec.azimuth), ("rpm", rec.rpm)):
        if arr is not None and not np.all(np.isfinite(arr)):
            i = int(np.flatnonzero(~np.isfinite(arr))[0])
            bad = int(np.count_nonzero(~np.isfinite(arr)))
            raise ModelError(f"{rec.source}: column {rec.column(name)!r}: {bad} missing or "
                             f"non-finite value(s), the first at {_where(rec, i)}")
    bad = {k: _unusable(v) for k, v in rec.channels.items()}
    bad = {k: v for k, v in bad.items() if v.any()}
    if not bad:
        return rec
    first = next(iter(bad))
    i = int(np.flatnonzero(bad[first])[0])
    kind = ("missing or non-finite value(s)" if not np.isfinite(rec.channels[first][i]) else
            f"value(s) over {_SPIKE:g} times the channel's 99th-percentile amplitude (a "
            f"corrupt sample: {rec.channels[first][i]:.3g})")
    what = (f"column {rec.column(first)!r}: {np.count_nonzero(bad[first])} {kind}, the "
            f"first at {_where(rec, i)}")
    return _dropped(rec, bad, what, f"{what}; no complete channel is left")


def _dropped(rec: Record, bad, what: str, none_left: str) -> Record:
    """The record without the channels ``bad`` (every lag channel with a lag one: the
    multiblade transform needs every blade), with the warning ``what``; ModelError
    ``none_left`` when no channel is left."""
    lag = any(k.startswith("lag") for k in bad)
    drop = set(bad) | (set(rec.lag_names) if lag else set())
    if not [k for k in rec.channels if k not in drop]:
        raise ModelError(f"{rec.source}: {none_left}")
    lags = " (and the other lag columns: the multiblade transform needs every blade)" \
        if lag else ""
    return rec.without(drop).with_warning(f"{rec.source}: {what}: dropped{lags}")


def _header_blades(rec: Record) -> int:
    """The blade count of a record's ``# n_blades = N`` header line (CSV) or ``n_blades``
    attribute (netCDF), read as text: an integral number in any form (``4``, ``4.0``, a
    netCDF writer's float attribute) is that integer; anything else, or a count outside a
    model's range, ModelError naming the file, the line or attribute and the value
    (``4.0`` was refused as "not an integer", ``4.5`` would have been)."""
    text = str(rec.metadata["n_blades"]).strip()
    where = (f"attribute n_blades = {text!r}" if rec.source.lower().endswith(".nc") else
             f"header line 'n_blades = {text}'")
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not value.is_integer():
        raise ModelError(f"{rec.source}: {where}: the number of blades must be an integer "
                         f"in [2, {MAX_BLADES}]")
    if not 2 <= value <= MAX_BLADES:            # a model's range: its records read back
        raise ModelError(f"{rec.source}: {where}: a rotor has 2 to {MAX_BLADES} blades")
    return int(value)


def _rotor_columns(rec: Record, n_blades: int | None) -> Record:
    """The lag columns must be every blade's, lag1 .. lagN with N >= 3, for the multiblade
    transform (N is ``n_blades``, else the record's ``# n_blades = N`` header line, else
    their count). Lag angles of some blades give no multiblade coordinates (three blades
    of four were taken for a three-bladed rotor: spurious modes at the rotor speed's
    sidebands): beside fixed-frame channels they are left out with a warning; alone,
    ModelError."""
    lags = rec.lag_names
    if not lags:
        return rec
    if n_blades is None and "n_blades" in rec.metadata:
        n_blades = _header_blades(rec)
    why = blade_columns_problem(lags, n_blades)
    if why is None:
        return rec
    if len(rec.channels) == len(lags):
        raise ModelError(f"{rec.source}: {why}; record every blade, or the fuselage "
                         f"(x_m, y_m, ax_m_s2, ay_m_s2 ...)")
    return rec.without(set(lags)).with_warning(
        f"{rec.source}: {why}: the lag columns are left out, the fixed-frame ones analysed")


def _time_steps(rec: Record) -> Record:
    t = rec.time
    if t.size < MIN_SAMPLES:
        raise ModelError(f"{rec.source}: {t.size} samples; a record needs at least "
                         f"{MIN_SAMPLES}")
    step = np.diff(t)
    if np.any(step <= 0):
        i = int(np.flatnonzero(step <= 0)[0]) + 1
        raise ModelError(f"{rec.source}: column {rec.column('time')!r}: time does not "
                         f"increase at {_where(rec, i)}")
    med = float(np.median(step))
    low, high = STEP_RANGE
    if not low * (1 - 1e-9) <= med <= high * (1 + 1e-9):      # a step of 1e-7 has round-off
        raise ModelError(f"{rec.source}: column {rec.column('time')!r}: a sample interval "
                         f"of {med:.4g} s (the median step); it must be in "
                         f"[{low:g}, {high:g}] s: are the times in "
                         f"seconds?")
    if np.any(step > _GAP * med):
        i = int(np.flatnonzero(step > _GAP * med)[0])
        raise ModelError(f"{rec.source}: column {rec.column('time')!r}: a gap of "
                         f"{step[i]:.4g} s ({step[i] / med:.1f} sample steps) after "
                         f"{_where(rec, i)}; give the record in pieces without gaps")
    spread = float(np.max(np.abs(step - med)) / med)
    if spread <= _JITTER:
        return rec
    from scipy.interpolate import CubicSpline

    grid = t[0] + med * np.arange(int(np.floor((t[-1] - t[0]) / med + 1e-9)) + 1)
    def resample(a):
        return None if a is None else CubicSpline(t, a)(grid)
    azimuth = None if rec.azimuth is None else np.interp(grid, t, np.unwrap(rec.azimuth))
    meta = {k: v for k, v in rec.metadata.items() if k != "_lines"}
    out = replace(rec, time=grid, channels={k: resample(v) for k, v in rec.channels.items()},
                  azimuth=azimuth, rpm=None if rec.rpm is None else np.interp(grid, t, rec.rpm),
                  pulse=None if rec.pulse is None else np.interp(grid, t, rec.pulse),
                  metadata=meta)
    return out.with_warning(f"{rec.source}: column {rec.column('time')!r}: uneven time steps "
                            f"(up to {100 * spread:.2g} % off the median {med:.6g} s): "
                            f"resampled to a uniform step by cubic spline")


def clipped_span(x: np.ndarray) -> tuple:
    """``(level, count, last)`` of samples stuck at the channel's extreme value in runs of
    at least 3, or None when there are fewer than two such runs and none at the first
    sample (a record that starts clipped, its first peak cut, has one run only)."""
    x = np.asarray(x)
    scale = float(np.ptp(x))
    if not scale > 0:
        return None
    found = None
    for level in (np.max(x), np.min(x)):
        at = np.abs(x - level) <= 1e-9 * scale
        edges = np.diff(np.concatenate([[0], at.astype(int), [0]]))
        starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
        runs = [(s, e) for s, e in zip(starts, ends) if e - s >= _CLIP_RUN]
        if len(runs) >= 2 or (runs and runs[0][0] == 0):
            last = max(e for _, e in runs) - 1
            count = int(sum(e - s for s, e in runs))
            if found is None or last > found[2]:
                found = (float(level), count, int(last))
    return found


def _clipping(rec: Record) -> Record:
    worst, which = None, None
    for k, v in rec.channels.items():
        c = clipped_span(v)
        if c is not None and (worst is None or c[2] > worst[2]):
            worst, which = c, k
    if worst is None:
        return rec
    level, count, last = worst
    keep = rec.n_samples - (last + 1)
    what = (f"{rec.source}: column {rec.column(which)!r}: clipped at {level:g} ({count} "
            f"samples, the last at {_where(rec, last)})")
    if count == last + 1:
        what += ("; one run, at the start of the record (its first peak cut, or the "
                 "channel held there before the release)")
    if keep < 0.6 * rec.n_samples or keep < MIN_SAMPLES:
        raise ModelError(f"{what}; too much of the record is clipped to analyse it (the "
                         f"decay would start after {100 * (1 - keep / rec.n_samples):.0f} % "
                         f"of it)")
    return rec.select(slice(last + 1, None)).with_warning(
        f"{what}: the analysis starts after it")


def _constant(rec: Record) -> Record:
    """Drop a channel that does not move (its peak-to-peak at most 1e-12 of its largest
    value: nothing to identify but round-off); error if none moves."""
    still = [k for k, v in rec.channels.items()
             if np.ptp(v) <= 1e-12 * max(float(np.max(np.abs(v))), 1e-300)]
    if not still:
        return rec
    what = ", ".join(repr(rec.column(k)) for k in still)
    return _dropped(rec, still, f"column(s) {what} constant",
                    f"no channel moves (constant: {what}); a record needs the decay of a "
                    f"motion")


def check_record(rec: Record, n_blades: int | None = None) -> Record:
    """The record with its defects dealt with (module docstring), or ModelError.
    ``n_blades``: the rotor's blade count where known (the model's), which the lag columns
    must then match."""
    rec = _rotor_columns(rec, n_blades)
    rec = _finite(rec)
    rec = _time_steps(rec)
    # the range of --rpm and of a model's speeds (2.6e302 rpm was analysed and echoed)
    outside = None if rec.rpm is None else ~((rec.rpm > 0) & (rec.rpm <= MAX_RPM))
    if outside is not None and np.any(outside):
        i = int(np.flatnonzero(outside)[0])
        raise ModelError(f"{rec.source}: column {rec.column('rpm')!r}: rotor speed "
                         f"{rec.rpm[i]:g} at {_where(rec, i)}; it must be in (0, {MAX_RPM}]")
    rec = _clipping(rec)
    rec = _constant(rec)
    if not rec.channels:
        raise ModelError(f"{rec.source}: no signal to identify (give x_m, y_m, roll_deg, "
                         f"pitch_deg, ax_m_s2, ay_m_s2 or lag1_deg .. lagN_deg)")
    return rec
