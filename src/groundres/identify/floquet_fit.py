"""Where the blades differ: a record's modes as Floquet exponents, each with its images tied.

With dissimilar blades (a failed or mistuned lag damper) the equations have periodic
coefficients, and a mode is ``e^{s t} p(t)``, p of the rotor's period ``2 pi / W``: in the
fixed frame it shows at ``|Im s + k W|`` for every k, every image decaying at ``-Re s``. A
constant-coefficient fit gives each image it finds a pole of its own, and the images it
leaves out bias the others: on Hammond's helicopter with blade 1's damper failed (linear
gear, 180 rpm, 15 s at 20 dB) the regressive lag images at 5.385, 13.46 and 24.245 rad/s
came out at decay rates 0.151-0.164 1/s against the monodromy's 0.1597, their 95 %
intervals covering it in 13 of 36 (z -2.7 on average).

:func:`floquet_fit` fits the record with every exponent carrying its images ``k = -K..K``
inside the record's band, tied (:func:`groundres.numerics.decay_fit.fit_decay`'s ``ties``):
two parameters an exponent, each image with amplitudes of its own. The exponents start
from the constant-coefficient fit's poles, folded to ``(0, W/2]`` and grouped (folded
frequencies within 1 % of W, decay rates within 30 %); a group whose removal raises the
noise-weighted residual sum of squares by less than its parameters cost under Akaike's
criterion (2 each) is left out (as are exponents whose images leave the band or meet),
and the Floquet fit replaces the constant-coefficient one only when its criterion is lower
(identical blades: images carry nothing, their amplitudes cost, and the constant fit
stays). Akaike's, not the Bayesian criterion of the constant fit's own selection
(:mod:`~groundres.identify.subspace`): most of the Floquet form's parameters are its
images' amplitudes, linear and many (2 l an image), and at ``ln(N l)`` each the Bayesian
criterion refused the Floquet form outright on the failed-damper records (one: 20 images
in 4 exponents lowered the sum of squares by 700 for 184 parameters more, at 10 each).

Images that add less than their amplitudes cost (Akaike) are then left out and the fit
redone where that lowers the criterion (the far images of heavily damped exponents carry
nothing; at 150 rpm their cost had kept the constant form in 2 of 3 records).

On the records above the regressive lag decay rate is within 1.2 % of the monodromy's, z
(error / standard error) 0.22 on average with sd 1.02, its intervals covering it in 11 of
12 (8 of 8 at 220 rpm, where it grows; 14 of 15 at 150-330 rpm; with the covariance
clustered by sample time, :mod:`groundres.numerics.decay_fit`). Test:
tests/identify/test_sidebands.py; benchmark: ``benchmarks/identify_coverage.py --failed``.

Each exponent is reported at its strongest image, with the others' frequencies.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..numerics.decay_fit import fit_decay
from .subspace import _chi2

__all__ = ["FloquetFit", "floquet_fit", "has_images", "IMAGES"]

#: images ``k = -IMAGES..IMAGES`` of each exponent
IMAGES = 2

#: a pole lies at ``+-f + W`` of another when within this share of the rotor speed, with
#: decay rates within :data:`IMAGE_DECAY` (ratio) of each other
IMAGE_FREQUENCY = 0.0025
IMAGE_DECAY = 1.3


def image_pairs(frequencies, decays, speed: float) -> list:
    """``(i, j, sign)``: pole j lies at ``sign f_i + W`` of pole i (``f_i < f_j``) with about
    its decay (or growth) rate (module constants): the images of one Floquet mode a rotor
    speed apart. Only k = 1 is tried: the regressive and progressive lag modes of identical
    blades lie at ``W -+ nu`` (their sum is 2 W) and decay differently."""
    f, d, w = list(frequencies), list(decays), float(speed)
    out = []
    for i in range(len(f)):
        for j in range(len(f)):
            a, b = abs(d[i]), abs(d[j])
            if i == j or not (d[i] * d[j] > 0 and max(a, b) <= IMAGE_DECAY * min(a, b)):
                continue            # both decaying or both growing, at about one rate
            for sign in (1, -1):
                if abs(f[j] - (sign * f[i] + w)) <= IMAGE_FREQUENCY * w and f[i] < f[j]:
                    out.append((i, j, sign))
    return out


def has_images(poles, speed) -> bool:
    """Whether two of ``poles`` are images of one Floquet mode (:func:`image_pairs`)."""
    poles = np.asarray(poles)
    return speed is not None and bool(image_pairs(poles.imag, -poles.real, speed))


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class FloquetFit:
    """The Floquet form of a record's fit (:func:`floquet_fit`).

    ``fit`` the tied DecayFit (every image a pole); ``modes`` one tuple of pole indices per
    exponent, its strongest image first.
    """

    fit: object = field(repr=False)
    modes: tuple = ()


def _fold(frequency, speed):
    """The frequency folded into ``[0, W/2]`` (an exponent's ``Im s`` modulo W, up to sign)."""
    return abs(((frequency + 0.5 * speed) % speed) - 0.5 * speed)


def _groups(poles, weights, speed):
    """Exponents ``(decay, folded frequency, images left out)`` of the constant fit's
    poles, strongest first."""
    out = []
    for j in np.argsort(-np.asarray(weights)):
        d, f = float(-poles[j].real), _fold(float(poles[j].imag), speed)
        if not any(abs(f - g[1]) < 0.01 * speed and abs(d - g[0]) < 0.3 * abs(g[0])
                   for g in out):
            out.append((d, f, frozenset()))
    return out


def _layout(groups, speed, lowest, top, images):
    """Start poles, ties, each exponent's pole indices and images ``(sign, shift)``: the
    images ``|f + k W|`` of each exponent within ``(lowest, top)`` but those it leaves out
    (the first, k = 0 where it is in the band, always kept: it is free, the others are tied
    to it)."""
    poles, ties, members, kept = [], [], [], []
    for d, f, out in groups:
        # (sign, shift) of |f + k W|: k >= 0 gives f + k W, k < 0 gives -f + |k| W
        where = [(1, k * speed) for k in range(images + 1)] + \
                [(-1, k * speed) for k in range(1, images + 1)]
        here = []
        for g, h in where:      # in the band, and more than 1 % of W from the images
            x = g * f + h       # already taken (an exponent near W/2 or 0)
            if lowest < x < top and all(abs(x - (a * f + b)) > 0.01 * speed
                                        for a, b in here) and (not here or (g, h) not in out):
                here.append((g, h))
        if not here:
            continue
        base = len(poles)
        g0, h0 = here[0]
        idx = []
        for g, h in here:
            idx.append(len(poles))
            poles.append(complex(-d, g * f + h))
            if len(idx) > 1:        # frequency g f + h = (g g0) (g0 f + h0) + h - g g0 h0
                ties.append((idx[-1], base, g * g0, h - g * g0 * h0))
        members.append(idx)
        kept.append(here)
    return poles, ties, members, kept


def _aic(t, yw, fit, members, l) -> float:
    n_poles = sum(len(m) for m in members)
    return _chi2(t, yw, fit.poles) + 2.0 * (2 * len(members) + 2 * l * n_poles)


def _fewer_images(best, attempt, t, yw, l, speed, lowest, top, images):
    """``best`` refitted without the tied images that add less than they cost under
    Akaike's criterion (2 l amplitudes each: the far images of a heavily damped exponent
    carry nothing), where that lowers the criterion; else ``best``."""
    fit, members, groups = best
    full = _chi2(t, yw, fit.poles)
    _, _, _, kept = _layout(groups, speed, lowest, top, images)
    new, changed = [], False
    for grp, idx, here in zip(groups, members, kept):
        out = set(grp[2])
        for j, gh in zip(idx[1:], here[1:]):
            if _chi2(t, yw, np.delete(fit.poles, j)) - full < 4.0 * l:
                out.add(gh)
                changed = True
        new.append((grp[0], grp[1], frozenset(out)))
    if not changed:
        return best
    trial = attempt(new)
    if trial is None or not _aic(t, yw, trial[0], trial[1], l) < _aic(t, yw, fit, members, l):
        return best
    return trial


def _degenerate(poles, members, speed, lowest, top):
    """The first exponent whose fitted images left the band or met (its folded frequency
    at 0 or W/2: two images at one frequency), or None."""
    for g, idx in enumerate(members):
        p = np.asarray(poles)[idx]
        if np.any(p.imag <= lowest) or np.any(p.imag >= top):
            return g
        f = np.sort(p.imag)
        if f.size > 1 and np.min(np.diff(f)) < 0.01 * speed:
            return g
    return None


def _weights(fit):
    """Each pole's share of the noise-weighted record: ``sum_c |A_cj / s_c|^2 / (2 sigma_j)``."""
    a = np.abs(fit.amplitudes / np.maximum(fit.noise_std, 1e-300)[:, None]) ** 2
    return a.sum(axis=0) / np.maximum(-2.0 * fit.poles.real, 1e-9)


def floquet_fit(t, y, constant, speed: float, lowest: float, nyquist: float, *,
                images: int = IMAGES) -> FloquetFit | None:
    """The Floquet form of the fit of channels ``y`` (N, l) at times ``t`` (module
    docstring), started from the constant-coefficient DecayFit ``constant``; None when it
    does not converge or its information criterion is not lower than the constant fit's.
    ``lowest``, ``nyquist``: the band the images must lie in (below ``0.9 nyquist``)."""
    w = float(speed)
    top = 0.9 * nyquist
    n, l = y.shape
    yw = y / np.maximum(constant.noise_std, 1e-300)
    groups = _groups(constant.poles, _weights(constant), w)

    def attempt(groups):
        """The fit of ``groups`` (an exponent whose images left the band or met is laid out
        again where the fit took it, and leaves if it does so again), or None."""
        retried = set()
        while groups:
            poles, ties, members, _ = _layout(groups, w, lowest, top, images)
            if not poles:
                return None
            fit = fit_decay(t, y, poles, ties=ties)
            bad = _degenerate(fit.poles, members, w, lowest, top)
            if bad is None:
                return (fit, members, groups) if fit.success else None
            s = fit.poles[members[bad][0]]
            moved = (float(-s.real), _fold(float(s.imag), w), groups[bad][2])
            if bad in retried:          # twice: the exponent leaves
                groups = groups[:bad] + groups[bad + 1:]
                retried.clear()
            else:                       # laid out again where it went (fewer images)
                groups = groups[:bad] + [moved] + groups[bad + 1:]
                retried.add(bad)
        return None

    best = attempt(groups)
    while best is not None and len(best[2]) > 1:
        fit, members, groups = best
        full = _chi2(t, yw, fit.poles)
        loss = []
        for idx in members:             # each exponent with its images left out
            rest = np.delete(fit.poles, idx)
            loss.append(_chi2(t, yw, rest) - full - 2.0 * (2 + 2 * l * len(idx)))
        g = int(np.argmin(loss))
        if loss[g] >= 0.0:
            break
        trial = attempt(groups[:g] + groups[g + 1:])
        if trial is None:
            break
        best = trial
    if best is not None:
        best = _fewer_images(best, attempt, t, yw, l, w, lowest, top, images)
    if best is None:
        return None
    fit, members, _ = best
    aic = _aic(t, yw, fit, members, l)
    m0 = constant.poles.size
    aic0 = _chi2(t, yw, constant.poles) + 2.0 * (2 * m0 + 2 * l * m0)
    if not aic < aic0:
        return None
    weights = _weights(fit)
    modes = tuple(tuple(sorted(idx, key=lambda j: -weights[j])) for idx in members)
    return FloquetFit(fit=fit, modes=modes)
