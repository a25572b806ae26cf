"""The modes of one record: both methods, cross-checked, with what to beware of.

:func:`identify_modes` checks the record (:func:`~groundres.identify.checks.check_record`),
takes its channels (blade lag angles as multiblade coordinates), finds the modes by the
multi-channel route (:mod:`~groundres.identify.subspace`: ERA and its stabilisation
diagram, then a least-squares fit whose covariance gives the intervals) and analyses each
again by moving-block analysis of its best channel (:mod:`~groundres.identify.moving_block`).
The two are cross-checked: they agree when their frequencies and damping ratios differ
by less than 1.96 combined standard errors (independent errors assumed; both use the
same data, so this is conservative).

**Intervals.** The 95 % interval of a damping ratio and a frequency is value +- 1.96
standard errors where the mode is well determined, and the likelihood-ratio interval
(:func:`~groundres.numerics.decay_fit.profile_intervals`, every other parameter refitted)
where the damping ratio's standard error exceeds :data:`PROFILE_ABOVE` of it: there the
likelihood is not quadratic over the interval (weak, heavily damped modes; on 20 records
of blade lag angles only, Hammond's body modes' damping intervals covered the truth in 16
and 15 by the normal form, 20 and 18 by the likelihood ratio). The standard errors stay
the covariance's; the decay rate's interval stays normal.

Warnings, not errors, where the answer is still usable: a mode with fewer than
:data:`MIN_CYCLES` cycles in the record, a mode near the Nyquist frequency, energy near
the Nyquist frequency (a mode above it would alias into the record), a poorly determined
mode, the two methods disagreeing.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..errors import ModelError
from ..numerics.decay_fit import profile_intervals
from ..numerics.threads import single_blas_thread
from ..status import Status
from .checks import check_record
from .floquet_fit import IMAGE_FREQUENCY, IMAGES, floquet_fit, has_images, image_pairs
from .moving_block import moving_block_mode
from .records import Record, read_record
from .results import FLOQUET_METHOD, METHOD, Z95, Estimate, IdentifiedMode, Identification
from .subspace import channel_matrix, lowest_frequency, subspace_modes

__all__ = ["identify_modes", "record_speed", "MIN_CYCLES", "PROFILE_ABOVE"]

#: fewer damped cycles than this in the record: the damping is poorly determined
MIN_CYCLES = 3.0


def record_speed(rec: Record, speed: float | None = None) -> tuple:
    """``(rad/s or None, source, warning or None)``: the mean of the record's rpm column,
    else ``speed``; a warning when both are given and differ by more than 1 %."""
    if rec.rpm is not None:
        w = float(np.mean(rec.rpm)) * 2.0 * math.pi / 60.0
        warn = None
        if speed is not None and abs(speed - w) > 0.01 * w:
            warn = (f"{rec.source}: the record's rpm column says {w:.5g} rad/s, the speed "
                    f"given is {speed:.5g} rad/s: the record's is used")
        return w, "rpm", warn
    if speed is not None:
        return float(speed), "given", None
    return None, "none", None


def _whirl(shape: dict, pole: complex, speed):
    """Whirl of the cyclic lag pair and the frequency the blades see (the convention of
    :mod:`groundres.linear.modes`: centre of mass at (-z_1s, z_1c))."""
    if "lag 1c" not in shape or "lag 1s" not in shape:
        return None, None
    a, b = shape["lag 1c"], shape["lag 1s"]
    f, g = abs(1j * a - b), abs(1j * a + b)
    whirl = (f - g) / max(f + g, 1e-300)
    if speed is None or abs(whirl) < 0.5:
        return float(whirl), None
    nu = math.copysign(pole.imag, whirl)
    return float(whirl), float(abs(nu - speed))


def _estimates(q: dict):
    e = {k: Estimate(float(v), float(s)) for k, (v, s) in q.items()}
    return e["frequency"], e["damping_ratio"], e["decay_rate"], e["natural_frequency"]


def _cross_check(freq, zeta, mb) -> dict:
    if mb is None or mb.frequency is None:
        return {"consistent": None, "note": "moving block not applicable" if mb else
                "moving block not run"}
    out = {}
    ok = True
    for key, a, b in (("frequency_rad_s", freq, mb.frequency),
                      ("damping_ratio", zeta, mb.damping_ratio)):
        diff = b.value - a.value
        tol = Z95 * math.hypot(a.std_error, b.std_error)
        agree = bool(abs(diff) <= tol) if math.isfinite(tol) else None
        out[f"{key}_difference"] = diff
        out[f"{key}_tolerance"] = tol
        ok = ok and bool(agree)
    out["consistent"] = ok
    return out


#: relative standard error of the damping ratio above which a mode's damping-ratio and
#: frequency intervals are the likelihood-ratio ones (module docstring)
PROFILE_ABOVE = 0.05


def _profiled(sub, j, freq, zeta):
    """``(freq, zeta)`` with their likelihood-ratio intervals when the mode is not well
    determined (module docstring)."""
    if not (sub.refined and zeta.std_error > PROFILE_ABOVE * abs(zeta.value)):
        return freq, zeta
    ch = sub.channels
    iv = profile_intervals(ch.time[sub.start:], ch.values[sub.start:], sub.fit, j)

    def with_interval(est, quantity):
        lo_hi = iv.get(quantity)
        return est if lo_hi is None else replace(est, interval=tuple(map(float, lo_hi)))

    return with_interval(freq, "frequency"), with_interval(zeta, "damping_ratio")


def _mode(sub, j, speed, duration, nyquist, n_boot, seed, fit_note, *, count=None,
          images=(), method=METHOD) -> IdentifiedMode:
    """The mode of pole ``j`` of ``sub.fit``; ``images``: the poles tied to it (a Floquet
    fit), ``count`` its stable orders (default its cluster's)."""
    fit = sub.fit
    ch = sub.channels
    freq, zeta, sigma, wn = _estimates(fit.quantities(j))
    freq, zeta = _profiled(sub, j, freq, zeta)
    pole = fit.poles[j]
    amps = fit.amplitudes[:, j]
    snr = np.abs(amps) / np.maximum(fit.noise_std, 1e-300)
    best = int(np.argmax(snr))
    shape = {name: complex(a) for name, a in zip(ch.names, amps)}
    whirl, rot = _whirl(shape, pole, speed)
    cycles = pole.imag * duration / (2.0 * math.pi)
    warnings = []
    if cycles < MIN_CYCLES:
        warnings.append(f"only {cycles:.2g} cycles of this mode in the record (fewer than "
                        f"{MIN_CYCLES:g}): its damping is poorly determined")
    if pole.imag > 0.8 * nyquist:
        warnings.append(f"the mode is near the Nyquist frequency ({nyquist:.4g} rad/s)")
    if zeta.std_error > 0.25 * abs(zeta.value) or freq.std_error > 0.02 * freq.value:
        warnings.append("poorly determined: the interval is wide (weakly excited, or "
                        "heavily damped)")
    if fit_note:
        warnings.append(fit_note)
    others = [(p, fit.amplitudes[best, i]) for i, p in enumerate(fit.poles) if i != j]
    t = ch.time[sub.start:]
    mb = None
    if n_boot is not None:
        mb = moving_block_mode(t, ch.values[sub.start:, best], pole, amps[best], others,
                               float(fit.noise_std[best]), ch.names[best], n_boot=n_boot,
                               seed=None if seed is None else seed + j)
    check = _cross_check(freq, zeta, mb)
    if check.get("consistent") is False:
        warnings.append("the moving-block and least-squares estimates differ by more than "
                        "their combined 95 % interval")
    count = sub.clusters[j].count if count is None else count
    return IdentifiedMode(frequency=freq, damping_ratio=zeta, decay_rate=sigma,
                          natural_frequency=wn, channel=ch.names[best], shape=shape,
                          cycles=float(cycles), stable_orders=int(count), whirl=whirl,
                          method=method,
                          images=tuple(float(fit.poles[i].imag) for i in images),
                          rotating_frequency=rot, moving_block=mb, cross_check=check,
                          warnings=tuple(warnings))


def _nyquist_energy(values, dt) -> float:
    """Share of the channels' variance above 0.8 of the Nyquist frequency."""
    y = (values - values.mean(axis=0)) / values.std(axis=0)
    spec = np.sum(np.abs(np.fft.rfft(y, axis=0)) ** 2, axis=1)
    spec[0] = 0.0
    f = np.arange(spec.size) / (spec.size - 1)
    return float(spec[f > 0.8].sum() / max(spec.sum(), 1e-300))


def _speed_arg(speed, rpm):
    """The rotor speed in rad/s from ``speed`` (rad/s) or ``rpm``, None if neither."""
    from ..model.units import rpm_to_rad_s
    from ..validation import MAX_RPM, MAX_SPEED, check_real

    if speed is not None and rpm is not None:
        raise ModelError("give speed (rad/s) or rpm, not both")
    if rpm is not None:
        return float(rpm_to_rad_s(check_real("rpm", rpm, 0.0, MAX_RPM, low_open=True)))
    return None if speed is None else check_real("speed", speed, 0.0, MAX_SPEED, low_open=True)


#: most bootstrap repeats of the moving-block analysis (200 by default; each a fit) and
#: the largest model order: the command line's bounds (--bootstrap, --max-order)
MAX_BOOT, MAX_ORDER = 10_000, 200


def _checked_options(max_order, n_boot, seed, start_s, n_blades) -> tuple:
    """identify_modes' numbers checked at its edge (ModelError naming the one out of range):
    max_order=0 reached an IndexError in the ERA, n_boot=2.5 numpy's TypeError, n_blades=3.5
    or True was taken as 3 or 1 blades, n_boot=-1, seed=-1 and start_s=-1 were taken."""
    from ..validation import MAX_BLADES, check_int, check_real, check_seed

    max_order = check_int("max_order", max_order, 2, MAX_ORDER)
    if max_order % 2:
        raise ModelError(f"max_order must be even (model orders are pairs of poles), got "
                         f"{max_order}")
    return (max_order, None if n_boot is None else check_int("n_boot", n_boot, 0, MAX_BOOT),
            None if seed is None else check_seed("seed", seed),
            None if start_s is None else check_real("start_s", start_s, 0.0, 1e7),
            None if n_blades is None else check_int("n_blades", n_blades, 2, MAX_BLADES))


@single_blas_thread
def identify_modes(record, *, speed: float | None = None, rpm: float | None = None,
                   max_order: int = 40, n_boot: int | None = 200, seed: int | None = 0,
                   start_s: float | None = None, n_blades: int | None = None
                   ) -> Identification:
    """The modes of a record, with 95 % intervals, by both methods (module docstring).

    Parameters
    ----------
    record : Record or path
        A :class:`~groundres.identify.records.Record` or a CSV / netCDF file.
    speed : float, optional
        Rotor speed, rad/s, when the record has no rpm column (needed for lag angles
        without an azimuth column or pulse; tells rotor harmonics).
    rpm : float, optional
        The same in rpm (give one of the two).
    max_order : int
        Largest model order of the stabilisation diagram (even, 2 to :data:`MAX_ORDER`).
    n_boot : int or None
        Bootstrap repeats of the moving-block analysis, 0 to :data:`MAX_BOOT` (0: its
        estimate without intervals; None: no moving block).
    seed : int or None
        Of the bootstrap, >= 0.
    start_s : float, optional
        Where the free decay starts (s after the record's first sample, >= 0); default
        where the envelope peaks.
    n_blades : int, optional
        The rotor's blade count (the model's): the lag columns must be lag1 .. lagN of
        these blades (without it, N is their count).

    Returns
    -------
    Identification
        ``status`` SUCCESS, or NOT_FOUND when no mode stabilised.
    """
    speed = _speed_arg(speed, rpm)
    max_order, n_boot, seed, start_s, n_blades = _checked_options(max_order, n_boot, seed,
                                                                  start_s, n_blades)
    rec = read_record(record) if not isinstance(record, Record) else record
    rec = check_record(rec, n_blades)
    w, source, warn = record_speed(rec, speed)
    warnings = list(rec.warnings) + ([warn] if warn else [])
    ch = channel_matrix(rec, w)
    if w is None and ch.azimuth is not None and ch.azimuth_source in ("azimuth",
                                                                       "once_per_rev"):
        # the mean speed of blade 1's azimuth (rotor harmonics, Floquet images)
        w = float(np.polyfit(ch.time - ch.time[0], ch.azimuth, 1)[0])
        source = ch.azimuth_source
    start = None
    if start_s is not None:
        start = int(np.searchsorted(rec.time, rec.time[0] + float(start_s)))
        if start > rec.n_samples - 64:
            raise ModelError(f"{rec.source}: start {start_s:g} s leaves fewer than 64 samples")
    sub = subspace_modes(ch, speed=w, max_order=max_order, start=start)
    dt = rec.dt
    t0 = float(rec.time[sub.start] - rec.time[0])
    duration = float(rec.time[-1] - rec.time[sub.start])
    nyquist = math.pi / dt
    if sub.start > 0 and start_s is None:
        warnings.append(f"{rec.source}: the free response is taken to start at t = "
                        f"{rec.time[sub.start]:.4g} s, where it is largest in the first 30 % "
                        f"of the record")
    share = _nyquist_energy(ch.values[sub.start:], dt)
    if share > 0.05:
        warnings.append(f"{rec.source}: {100 * share:.0f} % of the signal lies above 0.8 of "
                        f"the Nyquist frequency ({nyquist / (2 * math.pi):.4g} Hz): a mode "
                        f"above it would alias into the record (sample faster or low-pass "
                        f"before sampling)")
    for c in sub.harmonics:
        warnings.append(f"an undamped pole at {c.pole.imag:.5g} rad/s, a multiple of the "
                        f"rotor speed, is a rotor harmonic, not a mode: left out")
    common = dict(source=rec.source, speed=w, speed_source=source, channels=ch.names,
                  frame=ch.frame, azimuth_source=ch.azimuth_source, start_s=t0,
                  duration_s=duration, sample_rate_hz=rec.sample_rate, diagram=sub.diagram)
    if sub.fit is None:
        return Identification(modes=(), status=Status.NOT_FOUND, message=sub.message,
                              warnings=tuple(warnings), **common)
    if sub.message:
        warnings.append(f"{rec.source}: {sub.message}")
    note = "" if sub.refined else "an ERA pole, not refined by least squares"
    floquet = _floquet(sub, w, nyquist)
    if floquet is None:
        modes = tuple(_mode(sub, j, w, duration, nyquist, n_boot, seed, note)
                      for j in range(sub.fit.poles.size))
        warnings += sidebands(modes, w, rec.source)
    else:
        fsub = replace(sub, fit=floquet.fit)
        modes = tuple(_mode(fsub, idx[0], w, duration, nyquist, n_boot, seed, note,
                            count=_orders(sub, floquet.fit.poles[list(idx)], w),
                            images=idx[1:], method=FLOQUET_METHOD)
                      for idx in floquet.modes)
        warnings.append(f"{rec.source}: the record's poles include images one rotor speed "
                        f"apart (blades that differ: a periodic system): its modes are "
                        f"fitted as Floquet exponents, each with its images |f + k W| "
                        f"(|k| <= {IMAGES}, W = {w:.5g} rad/s) tied to one decay rate, "
                        f"reported at its strongest image (images_rad_s: the others)")
        sub = fsub
    return Identification(modes=modes, fit=sub.fit, warnings=tuple(warnings),
                          method=METHOD if floquet is None else FLOQUET_METHOD, **common)


def _floquet(sub, speed, nyquist):
    """The Floquet form of ``sub``'s fit where its poles include images (None otherwise, or
    where the constant form is the better; :mod:`~groundres.identify.floquet_fit`)."""
    if speed is None or sub.fit is None or not sub.refined or \
            not has_images(sub.fit.poles, speed):
        return None
    ch = sub.channels
    t, y = ch.time[sub.start:], ch.values[sub.start:]
    return floquet_fit(t, y, sub.fit, speed, lowest_frequency(t), nyquist)


def _orders(sub, poles, speed) -> int:
    """Stable orders of an exponent: the most of the diagram's clusters at its images."""
    counts = [c.count for c in sub.clusters
              if np.min(np.abs(np.asarray(poles) - c.pole)) < 0.03 * abs(c.pole)]
    return int(max(counts, default=0))


def sidebands(modes, speed, source) -> list:
    """Notes on the modes that lie one rotor speed from another (``f_j = +-f_i + W``) with
    about the same decay rate (:func:`~groundres.identify.floquet_fit.image_pairs`): where
    the blades differ, one Floquet mode of the periodic system shows in the fixed frame at
    ``f + k W`` for every k, each with the exponent's decay rate, and a constant-coefficient
    fit finds its strongest images as separate poles (where the Floquet form of the fit is
    not the better one: :mod:`~groundres.identify.floquet_fit`).

    Measured on a record of Hammond's x-y helicopter with blade 1's damper failed (180 rpm,
    15 s, 20 dB): the regressive lag exponent (decay 0.160 1/s, monodromy) came out as three
    poles at 5.38, 13.44 = -5.38 + W - 0.03 and 24.23 = 5.38 + W rad/s with decay rates
    0.170, 0.144 and 0.182 1/s.
    """
    if speed is None or len(modes) < 2:
        return []
    w = float(speed)
    f = [m.frequency.value for m in modes]
    d = [m.decay_rate.value for m in modes]
    images = {}
    for i, j, sign in image_pairs(f, d, w):
        images.setdefault(i, []).append((j, sign))
    notes = []
    seen = set()
    for i in sorted(images, key=lambda k: f[k]):
        if i in seen:
            continue
        members = [(j, sg) for j, sg in images[i] if j not in seen]
        if not members:
            continue
        seen |= {i} | {j for j, _ in members}
        where = " and ".join(f"{f[j]:.5g}" for j, _ in members)
        how = " and ".join(f"{'' if sg > 0 else '-'}{f[i]:.5g} + W" for _, sg in members)
        rates = [d[i]] + [d[j] for j, _ in members]
        notes.append(f"{source}: the modes at {where} rad/s lie at {how} (W = {w:.5g} rad/s, "
                     f"the rotor speed, within {100 * IMAGE_FREQUENCY:g} % of W) with decay "
                     f"rates {min(rates):.3g}-{max(rates):.3g} 1/s: where the blades differ "
                     f"(a failed or mistuned damper) they and the mode at {f[i]:.5g} rad/s are "
                     f"one Floquet mode of the periodic system seen at several frequencies, "
                     f"their decay rates estimates of one exponent")
    return notes
