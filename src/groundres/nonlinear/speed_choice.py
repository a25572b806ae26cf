"""At which rotor speeds should a model's limit cycles be sought, and at which checked?

A scan of every cycle at a speed (:func:`~groundres.nonlinear.equivalent.equivalent_cycles`,
about 1-7 s a speed) affords a dozen speeds; :func:`cycle_speeds` spends them where the
cycles are: over the linearly unstable bands of the rest state
(:func:`groundres.linear.unstable_bands`) and just outside each band edge, where a stable
cycle can coexist with stable rest above an unstable cycle (the basin threshold's
speeds). :func:`stable_cycle_speeds` picks a few speeds that have a stable cycle, for a
check against simulation.
"""

from __future__ import annotations

import numpy as np

from ..validation import check_int, check_real
from .equivalent import equivalent_cycles

__all__ = ["cycle_speeds", "stable_cycle_speeds"]


def cycle_speeds(model, lo: float, hi: float, n: int = 15, *, bands=None) -> np.ndarray:
    """About ``n`` speeds on ``[lo, hi]`` where the limit cycles of ``model`` are.

    A third of them (at least 3) spread over the range, the rest over the unstable
    bands and 5 % of the range either side, and one 0.5 % of the range outside each band
    edge (inside the range); all spread when nothing is unstable.

    Parameters
    ----------
    model : GroundModel or PaperForm
    lo, hi : float
        Speed range (rad/s for an SI model, omega~ for a scaled one), ``lo < hi``.
    n : int
        Speeds before the band edges are added (>= 3).
    bands : UnstableBands, optional
        The unstable bands of ``model`` on ``[lo, hi]``, when already computed (default:
        :func:`groundres.linear.unstable_bands`).

    Returns
    -------
    ndarray
        Ascending distinct speeds, same unit as ``lo``.
    """
    lo = check_real("lo", lo)
    hi = check_real("hi", hi, lo, low_open=True)
    n = check_int("n", n, 3)
    if bands is None:
        from ..linear.bands import unstable_bands

        bands = unstable_bands(model, lo, hi)
    found = tuple(getattr(bands, "bands", ()))
    if not found:
        return np.linspace(lo, hi, n)
    margin = 0.05 * (hi - lo)
    a = max(lo, min(band.low for band in found) - margin)
    b = min(hi, max(band.high for band in found) + margin)
    wide = max(3, n // 3)
    step = 0.005 * (hi - lo)
    edges = [x for band in found for x in (band.low - step, band.high + step) if lo <= x <= hi]
    return np.unique(np.concatenate([np.linspace(lo, hi, wide), np.linspace(a, b, n - wide),
                                     edges]))


def stable_cycle_speeds(model, lo: float, hi: float, count: int = 6) -> list:
    """Up to ``count`` speeds inside ``(lo, hi)`` with a stable equivalent-linearisation
    cycle, from ``max(count + 2, 5)`` equally spaced ones with the ends left out; the
    first ``count`` of those when none has one.

    ``model``: a GroundModel or PaperForm with nonlinear elements; ``lo``, ``hi`` in its
    speed unit (rad/s, or omega~).
    """
    lo = check_real("lo", lo)
    hi = check_real("hi", hi, lo, low_open=True)
    count = check_int("count", count, 1)
    grid = np.linspace(lo, hi, max(count + 2, 5))[1:-1]
    with_cycle = [w for w in grid if any(c.stable for c in equivalent_cycles(model, float(w)))]
    return (with_cycle or list(grid))[:count]
