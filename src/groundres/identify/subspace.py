"""The multi-channel route: every channel of a record, one set of poles.

1. The channels: the fixed-frame signals as recorded, the blade lag angles turned into
   multiblade coordinates (:mod:`groundres.identify.multiblade`); each scaled to unit
   standard deviation so that no unit outweighs another.
2. The release: the analysis starts where the record's overall envelope peaks (a record
   that begins before the excitation stops would otherwise mix forced and free motion).
3. ERA (:func:`groundres.numerics.era.era_poles`, of the correlations; where the record
   grows, its growing poles from ERA of the samples, :func:`_grows`) at model orders
   2 .. ``max_order`` on a copy low-passed and decimated to about 20 samples per cycle of
   the fastest mode with energy (shift invariance is ill-conditioned when poles crowd
   near z = 1), the
   stabilisation diagram, and its clusters of stable poles: the modes. A cluster that
   holds at least ``min_contribution`` of the response and is stable at three orders or
   more is a mode; an undamped one at a multiple of the rotor speed is a rotor harmonic
   (imbalance, not a mode) and is set aside.
4. The least-squares fit (:func:`groundres.numerics.decay_fit.fit_decay`) of those poles
   to every channel at the full rate, from the release: the estimates and their covariance;
   the poles the diagram's criteria missed but the data need join first, one at a time, by
   the Bayesian information criterion (:func:`_augment`), and the ones the data do not
   need leave after (:func:`_significant`); then each damped pole is tried as two
   (:func:`_split`: two heavily damped modes that ERA merged), kept by a likelihood-ratio
   test (:func:`_penalty`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..status import Status
from ..numerics.decay_fit import damped_basis, fit_decay
from ..numerics.era import PoleCluster, era_poles, stabilisation_diagram, stable_clusters
from .multiblade import rotor_azimuth, to_multiblade
from .records import Record

__all__ = ["Channels", "channel_matrix", "release_index", "subspace_modes", "SubspaceModes",
           "lowest_frequency"]

#: samples per cycle of the fastest energetic mode that ERA is given
_SAMPLES_PER_CYCLE = 20


@dataclass(frozen=True)
class Channels:
    """The channels of a record as analysed (:func:`channel_matrix`).

    ``names`` (fixed-frame signals, then multiblade coordinates ``"lag 0"``, ``"lag 1c"``
    ...), ``values`` (N, l) in SI units, ``frame``, the azimuth's source and the blade-1
    azimuth (rad) when the record has lag angles.
    """

    time: np.ndarray = field(repr=False)
    names: tuple
    values: np.ndarray = field(repr=False)
    frame: str
    azimuth_source: str | None = None
    azimuth: np.ndarray | None = field(default=None, repr=False)


def channel_matrix(rec: Record, speed: float | None = None) -> Channels:
    """The record's channels, lag angles as multiblade coordinates (module docstring)."""
    names = list(rec.fixed_names)
    cols = [rec.channels[k] for k in names]
    frame, source, psi = "fixed", None, None
    if rec.lag_names:
        psi, source = rotor_azimuth(rec, speed)
        mb_names, z = to_multiblade(rec, psi)
        names += list(mb_names)
        cols += list(z.T)
        frame = "fixed+multiblade" if rec.fixed_names else "multiblade"
    values = np.column_stack(cols)
    moving = np.std(values, axis=0) > 0
    if not np.any(moving):
        raise ModelError(f"{rec.source}: every channel is constant; there is no decay to "
                         f"identify")
    return Channels(time=rec.time, names=tuple(n for n, k in zip(names, moving) if k),
                    values=values[:, moving], frame=frame, azimuth_source=source,
                    azimuth=psi)


def release_index(values: np.ndarray, *, within: float = 0.3) -> int:
    """Sample where the normalised envelope of all channels peaks, within the first
    ``within`` of the record (0 for a record that starts at the release)."""
    n = values.shape[0]
    y = (values - np.median(values, axis=0)) / np.std(values, axis=0)
    power = np.sum(y * y, axis=1)
    width = max(n // 50, 1)
    smooth = np.convolve(power, np.ones(width) / width, mode="same")
    head = max(int(within * n), 1)
    k = int(np.argmax(smooth[:head]))
    return 0 if k <= width else k - width // 2


def _decimation(values: np.ndarray, dt: float) -> int:
    """Stride that leaves about 20 samples per cycle of the fastest energetic frequency
    (99.9 % of the variance below it), 1 if the record is not oversampled."""
    y = values - values.mean(axis=0)
    spec = np.sum(np.abs(np.fft.rfft(y, axis=0)) ** 2, axis=1)
    spec[0] = 0.0
    cum = np.cumsum(spec) / max(spec.sum(), 1e-300)
    f = np.fft.rfftfreq(values.shape[0], dt)
    top = f[min(int(np.searchsorted(cum, 0.999)), f.size - 1)]
    if not top > 0:
        return 1
    q = int(1.0 / (dt * top * _SAMPLES_PER_CYCLE))
    return q if q >= 3 else 1


@dataclass(frozen=True)
class SubspaceModes:
    """The poles of a record's channels (:func:`subspace_modes`).

    ``clusters`` are the stabilisation diagram's modes kept, ``harmonics`` those set
    aside as rotor harmonics, ``fit`` the least-squares fit (None if it failed, then
    ``message`` says why), ``start`` the release sample, ``decimation`` ERA's stride.
    """

    channels: Channels
    start: int
    diagram: object = field(repr=False)
    clusters: tuple = ()
    harmonics: tuple = ()
    fit: object = field(default=None, repr=False)
    decimation: int = 1
    message: str = ""
    refined: bool = True
    status: Status = Status.SUCCESS

    @property
    def success(self) -> bool:
        return self.status.success


def _is_harmonic(pole: complex, speed: float | None) -> bool:
    if speed is None or not speed > 0:
        return False
    ratio = pole.imag / speed
    k = round(ratio)
    return k >= 1 and abs(ratio - k) < 3e-3 * k and abs(pole.real) < 1e-3 * abs(pole)


def subspace_modes(ch: Channels, *, speed: float | None = None, max_order: int = 40,
                   min_contribution: float = 0.005, start: int | None = None) -> SubspaceModes:
    """Stabilisation diagram and least-squares fit of a record's channels (module
    docstring). ``speed`` (rad/s) only serves to tell rotor harmonics."""
    t = ch.time
    start = release_index(ch.values) if start is None else int(start)
    y = ch.values[start:]
    tt = t[start:]
    dt = float(np.median(np.diff(tt)))
    scaled = (y - y.mean(axis=0)) / y.std(axis=0)
    q = _decimation(scaled, dt)
    if q > 1:
        from scipy.signal import decimate

        scaled = decimate(scaled, q, ftype="fir", axis=0, zero_phase=True)
    orders = range(2, int(max_order) + 1, 2)
    diagram = _diagram(scaled, dt * q, orders, "covariance")
    clusters = stable_clusters(diagram)
    if _grows(scaled):
        grown = [c for c in stable_clusters(_diagram(scaled, dt * q, orders, "response"))
                 if c.pole.real > 0]
        clusters = [c for c in clusters if not any(
            abs(c.pole.imag - g.pole.imag) < 0.03 * g.pole.imag for g in grown)] + grown
    nyquist = math.pi / (dt * q)
    lowest = lowest_frequency(tt)
    keep, harmonics = [], []
    for c in clusters:
        zeta = -c.pole.real / abs(c.pole)
        if c.contribution < min_contribution or not lowest < c.pole.imag < 0.9 * nyquist \
                or not -0.3 < zeta < 0.9:
            continue
        (harmonics if _is_harmonic(c.pole, speed) else keep).append(c)
    if not keep:
        return SubspaceModes(channels=ch, start=start, diagram=diagram,
                             harmonics=tuple(harmonics), decimation=q,
                             message="no stable mode in the stabilisation diagram",
                             status=Status.NOT_FOUND)
    keep = _distinct(keep)
    keep, added = _augment(tt, y, keep, _candidates(diagram, lowest, nyquist, speed))
    fit, message, refined = _refined(tt, y, keep, added)
    keep = [c for c in keep if any(abs(c.pole - s0) < 1e-12 for s0 in fit.start_poles)]
    if refined:
        keep, fit = _significant(tt, y, keep, fit)
        keep, fit = _split(tt, y, keep, fit, lowest, nyquist)
    return SubspaceModes(channels=ch, start=start, diagram=diagram, clusters=tuple(keep),
                         harmonics=tuple(harmonics), fit=fit, decimation=q, message=message,
                         refined=refined)


def lowest_frequency(t) -> float:
    """The lowest frequency (rad per unit of ``t``) a mode may have in a record spanning
    ``t``: one and a half cycles over it."""
    return 2.0 * math.pi * 1.5 / max(float(t[-1] - t[0]), 1e-300)


def _diagram(y, dt, orders, data):
    try:
        poles = era_poles(y, dt, orders, data=data)
    except ValueError as exc:       # the record too short for the largest order asked
        raise ModelError(f"{exc}: lower max_order") from None
    return stabilisation_diagram(poles, frequency=0.02, damping=0.2, min_mac=0.9)


def _grows(y: np.ndarray) -> bool:
    """Whether the record grows: of its eighths, the last holds four times the power of the
    weakest (a decay of the others before it grows, as well as growth from the start;
    a decay to the noise or a stationary record stays near 1).

    The correlations of a free response are summed over the record: where it decays the
    early samples weigh most and ``R[k]`` falls as the response does, but where it grows the
    late ones do, and ``R[k]`` falls with the lag at the growth rate: the covariance-driven
    ERA reports growth as decay (on a record of Hammond's helicopter with a weak lag
    damper at 250 rpm, regressive lag growing at 0.908 1/s, it gave a decay of 0.78 1/s).
    ERA of the samples themselves has no such sum; its growing poles replace those of
    the correlations at their frequencies (within 3 %), whose decaying poles are kept (of
    the noisy start of a growing record the correlations give the decaying modes better:
    at 160 rpm, the body modes of ERA of the samples were off by up to 5 decay rates)."""
    n = y.shape[0] // 8
    if n < 1:
        return False
    power = np.sum(y[:8 * n].reshape(8, n, -1) ** 2, axis=(1, 2))
    return bool(power[-1] > 4.0 * power.min())


def _chi2(t, yw, poles) -> float:
    """Residual sum of squares of the (noise-weighted) channels with the poles fixed."""
    phi = damped_basis(t - t[0], -np.real(poles), np.imag(poles))
    coef, *_ = np.linalg.lstsq(phi, yw, rcond=None)
    r = yw - phi @ coef
    return float(np.sum(r * r))


def _penalty(n: int, l: int, alpha: float = 0.01) -> float:
    """The residual sum of squares (noise-weighted) that one more complex pole must remove:
    the likelihood-ratio test of its ``2 + 2 l`` parameters (two pole values and two
    amplitudes per channel, the noise variance known), chi^2 with ``2 + 2 l`` degrees of
    freedom, at level ``alpha`` divided by the ``N / 2`` frequency cells where a noise pole
    could sit (the look-elsewhere correction: the pole's place is not defined without it).

    The Bayesian information criterion, ``(2 + 2 l) ln(N l)``, charges each parameter as if
    every sample told about it; a heavily damped mode is gone within a second: on records
    of blade lag angles only (4 channels, 1000 samples) splitting the merged pole of
    Hammond's two body modes lowered the sum by 52-65 against the criterion's 83, while
    splits of a single mode lowered it by up to 37 in the seeds examined; this threshold
    is 39.6.
    """
    from scipy.stats import chi2

    return float(chi2.isf(alpha / max(n / 2.0, 1.0), 2 + 2 * l))


def _candidates(diagram, lowest, nyquist, speed) -> list:
    """Poles of the upper half of the orders that the stabilisation criteria missed,
    grouped within 8 % of each other: at least two orders, damping ratio in (0, 0.7)."""
    upper = diagram.orders >= np.median(np.unique(diagram.orders))
    s, w = diagram.poles[upper], diagram.contributions[upper]
    zeta = -s.real / np.abs(s)
    ok = (s.imag > lowest) & (s.imag < 0.9 * nyquist) & (zeta > 0) & (zeta < 0.7)
    s, w = s[ok], w[ok]
    # grouped by complex distance, not |s|: a heavily damped mode beside a lightly damped
    # one of about the same |s| (Hammond's body y and regressive lag modes) is another mode
    groups = []
    for i in np.argsort(-w):
        for g in groups:
            if abs(s[i] - s[g[0]]) < 0.08 * abs(s[g[0]]):
                g.append(i)
                break
        else:
            groups.append([i])
    out = []
    for g in groups:
        if len(g) < 2:
            continue
        pole = complex(np.median(s[g].real) + 1j * np.median(s[g].imag))
        if not _is_harmonic(pole, speed):
            out.append(PoleCluster(pole=pole, shape=np.zeros(0), count=len(g),
                                   contribution=float(np.max(w[g])), members=s[g]))
    return out


#: the finest resolution of a record, relative to each channel's standard deviation: the
#: information criteria weigh the channels by their residual noise, at least this (a 20-bit
#: converter; a simulated record at rtol 1e-9 is noise-free to round-off, and with its
#: residual as the noise every pole the fit could hold was "needed": hammond1974's linear
#: x, y record at 200 rpm gained two modes at 50.7 and 78.2 rad/s that it does not have)
RESOLUTION = 1e-6


def _noise(y, noise_std) -> np.ndarray:
    """Each channel's noise for the information criteria: the fit's residual, at least
    :data:`RESOLUTION` of the channel's standard deviation."""
    return np.maximum(noise_std, RESOLUTION * np.std(y, axis=0) + 1e-300)


def _augment(t, y, keep, candidates, rounds: int = 3) -> tuple:
    """The clusters with the modes the stabilisation diagram missed that the data need.

    A heavily damped mode (Hammond's body modes, zeta 0.25, gone within a second) often
    fails the diagram's damping criterion under noise; left out, its first second is put
    on its lightly damped neighbour, whose frequency moved by 3 standard errors in the
    benchmark. So a candidate (:func:`_candidates`) joins when it lowers the residual sum
    of squares of the noise-weighted channels (poles held at their starts, amplitudes
    fitted) by more than its parameters cost under the Bayesian information criterion,
    ``(2 + 2 l) ln(N l)`` (two pole values and two amplitudes per channel, the noise
    variance known). Returns the clusters and those added, in the order they joined.
    """
    poles = [c.pole for c in keep]
    added = []
    first = fit_decay(t, y, poles, refine=False)
    yw = y / _noise(y, first.noise_std)
    penalty = (2 + 2 * y.shape[1]) * math.log(yw.size)
    keep = list(keep)
    chi = _chi2(t, yw, poles)
    for _ in range(rounds):
        free = [c for c in candidates
                if all(abs(c.pole - k.pole) > 0.1 * abs(k.pole) for k in keep)]
        if not free:
            break
        gains = [chi - _chi2(t, yw, [k.pole for k in keep] + [c.pole]) for c in free]
        if max(gains) < penalty:
            break
        best = free[int(np.argmax(gains))]
        added.append(best)
        keep = sorted(keep + [best], key=lambda c: c.pole.imag)
        chi -= max(gains)
    return keep, added


def _distinct(clusters) -> list:
    """One cluster per mode: of two whose poles are within 10 % of each other (a mode whose
    stable poles the frequency tolerance split), the one stable at more orders. (Hammond's
    body y mode came as -4.80+16.69j and -4.15+17.53j, 6 % apart; fitted together, one
    ran off to +0.16+19.06j. Its regressive lag neighbour is 23 % away.)"""
    out = []
    for c in sorted(clusters, key=lambda c: -c.count):
        if all(abs(c.pole - o.pole) > 0.10 * abs(c.pole) for o in out):
            out.append(c)
    return sorted(out, key=lambda c: c.pole.imag)


def _refined(t, y, clusters, added=()):
    """The least-squares fit from the clusters' poles; while a pole drifts away from its
    start (or onto another), a cluster is left out and the fit redone: the last one
    :func:`_augment` added, else the one that drifted furthest (of two that merged, the
    weaker). If no set converges, the ERA poles with their covariance at those poles."""
    trial = list(clusters)
    added = list(added)
    while trial:
        fit = fit_decay(t, y, [c.pole for c in trial])
        if fit.success and _near(fit.poles, [c.pole for c in trial]):
            dropped = len(clusters) - len(trial)
            note = "" if not dropped else (f"{dropped} weak pole(s) of the stabilisation "
                                           f"diagram left out: the fit could not hold them")
            return fit, note, True
        if len(trial) == 1:
            break
        extra = [c for c in added if c in trial]
        trial.remove(extra[-1] if extra else _culprit(fit.poles, trial))
    fit = fit_decay(t, y, [c.pole for c in clusters], refine=False)
    return fit, ("the least-squares fit did not converge near the ERA poles; the estimates "
                  "and intervals are those of the ERA poles"), False


def _culprit(fitted, clusters):
    """The cluster whose pole drifted furthest from its start, or of the two nearest
    fitted poles the weaker."""
    start = np.array([c.pole for c in clusters])
    drift = np.abs(np.asarray(fitted) - start) / np.abs(start)
    if np.max(drift) > 0.2 or len(clusters) < 2:
        return clusters[int(np.argmax(drift))]
    gaps = np.abs(fitted[:, None] - fitted[None, :]) + np.eye(len(clusters)) * 1e300
    i, j = np.unravel_index(int(np.argmin(gaps)), gaps.shape)
    return min(clusters[i], clusters[j], key=lambda c: c.contribution)


def _near(fitted, start) -> bool:
    """Each fitted pole within 50 % of its start (a weak, heavily damped mode may move a
    long way from the ERA pole and be right), none growing out of a decaying start, and
    no two within 3 % of each other (two starts that merged)."""
    fitted, start = np.asarray(fitted), np.asarray(start)
    if np.any(np.abs(fitted - start) > 0.5 * np.abs(start)):
        return False
    if np.any((fitted.real > 0) & (start.real < 0) & (-start.real > 0.02 * np.abs(start))):
        return False
    gaps = np.abs(fitted[:, None] - fitted[None, :]) + np.eye(fitted.size) * 1e300
    return bool(np.all(gaps > 0.03 * np.abs(fitted)[:, None]))


def _significant(t, y, keep, fit):
    """Backward elimination: while some mode lowers the noise-weighted residual sum of
    squares by less than its parameters cost (the BIC penalty of :func:`_augment`), the
    least significant is left out and the fit redone (noise poles the diagram kept).

    The loss of a mode is first taken with the other poles held; a noise pole that a
    neighbour compensates (two poles of large, opposite amplitudes at one frequency) loses
    little only when the others move, so the poorly determined ones (:func:`_refit_drop`)
    are then tried with the fit redone. (Hub records at 20 dB kept pairs such as
    -0.57+15.04j and -0.03+14.79j, damping ratio standard errors 1.4 and 9.6 times their
    values.)"""
    penalty = (2 + 2 * y.shape[1]) * math.log(y.size)
    while len(keep) > 1:
        yw = y / _noise(y, fit.noise_std)
        full = _chi2(t, yw, fit.poles)
        loss = [_chi2(t, yw, np.delete(fit.poles, j)) - full for j in range(len(keep))]
        j = int(np.argmin(loss))
        if loss[j] < penalty:
            trial = keep[:j] + keep[j + 1:]
            new = fit_decay(t, y, [c.pole for c in trial])
            if new.success and _near(new.poles, [c.pole for c in trial]):
                keep, fit = trial, new
                continue
        dropped = _refit_drop(t, y, yw, keep, fit, full, penalty)
        if dropped is None:
            break
        keep, fit = dropped
    return keep, fit


def _refit_drop(t, y, yw, keep, fit, full, penalty):
    """The clusters and fit without the first poorly determined mode (damping ratio
    standard error over a quarter of its value, the warning of
    :mod:`~groundres.identify.analysis`), most poorly first, whose removal with the fit
    redone from the other poles costs less than ``penalty``; None if there is none."""
    rel = []
    for j in range(len(keep)):
        value, se = fit.quantities(j)["damping_ratio"]
        rel.append(se / max(abs(value), 1e-300))
    for j in np.argsort(rel)[::-1]:
        if rel[j] <= 0.25:
            break
        start = np.delete(fit.poles, j)
        new = _refit(t, y, start)
        if new.success and _near(new.poles, start) and _chi2(t, yw, new.poles) - full < penalty:
            return keep[:j] + keep[j + 1:], new
    return None


#: relative frequency offset of the two starts a pole is split into (:func:`_split`)
_SPLIT = 0.15
#: residual evaluations a split's refit may take, per fitted parameter: the splits that
#: converge in records of Hammond's blade lag angles take at most 154 in all (20 seeds,
#: 7 poles, 15 parameters); one that wanders took 3,000 (43 s) and failed anyway, in a
#: record of dissimilar blades whose Floquet sidebands ERA had found
_SPLIT_NFEV = 40


def _split(t, y, keep, fit, lowest, nyquist, rounds: int = 2):
    """Each damped pole tried as two (starts at ``1 -+ 0.15`` times its frequency), the
    fit refined; the best split joins when it removes more than :func:`_penalty`.

    Two heavily damped modes closer than their bandwidths make one pole in ERA and in the
    diagram, and no candidate of :func:`_augment` lies near either: in records of
    Hammond's blade lag angles only, the body modes -4.44+17.35j and -3.09+11.78j came out
    as one pole near -3.2+16.7j, which is neither, and the regressive lag mode's damping
    0.84 standard errors high on average. Poles with a damping ratio under 0.05 are not
    tried: two such modes beat for many cycles, and ERA tells them apart.
    """
    penalty = _penalty(*y.shape)
    for _ in range(rounds):
        yw = y / _noise(y, fit.noise_std)
        base = _chi2(t, yw, fit.poles)
        best = None
        for j, s in enumerate(fit.poles):
            if -s.real < 0.05 * abs(s):
                continue
            pair = [complex(s.real, s.imag * (1 - _SPLIT)), complex(s.real, s.imag * (1 + _SPLIT))]
            start = list(np.delete(fit.poles, j)) + pair
            new = _refit(t, y, start, max_nfev=_SPLIT_NFEV * (2 * len(start) + 1))
            if not (new.success and _admissible(new.poles, lowest, nyquist)):
                continue
            gain = base - _chi2(t, yw, new.poles)
            if gain > penalty and (best is None or gain > best[0]):
                best = (gain, j, pair, new)
        if best is None:
            break
        _, j, pair, fit = best
        c = keep[j]
        halves = [PoleCluster(pole=p, shape=c.shape, count=c.count,
                              contribution=c.contribution / 2, members=c.members) for p in pair]
        keep = keep[:j] + keep[j + 1:] + halves        # the order of the fit's poles
    return keep, fit


def _refit(t, y, start, max_nfev=None):
    """The refined fit from ``start``; one whose pole ran through zero frequency to -w (the
    same decay as +w, the fit failed there) is refitted from +w."""
    new = fit_decay(t, y, start, max_nfev=max_nfev)
    if not new.success and np.all(np.isfinite(new.poles)) and np.all(new.poles.imag != 0):
        new = fit_decay(t, y, new.poles.real + 1j * np.abs(new.poles.imag), max_nfev=max_nfev)
    return new


def _admissible(poles, lowest, nyquist) -> bool:
    """Every pole decaying, inside the band the diagram keeps (damping ratio under 0.9),
    and no two within 3 % of each other."""
    poles = np.asarray(poles)
    zeta = -poles.real / np.abs(poles)
    if np.any(zeta <= 0) or np.any(zeta >= 0.9):
        return False
    if np.any(poles.imag <= lowest) or np.any(poles.imag >= 0.9 * nyquist):
        return False
    gaps = np.abs(poles[:, None] - poles[None, :]) + np.eye(poles.size) * 1e300
    return bool(np.all(gaps > 0.03 * np.abs(poles)[:, None]))
