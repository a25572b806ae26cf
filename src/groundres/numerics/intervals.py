"""Intervals of a scalar function: unstable bands of a growth rate, the switch of an outcome.

Generic (knows nothing of rotors): :func:`bands_of` takes any continuous
``growth(omega)`` (the largest real part of eigenvalues or of Floquet
exponents) and returns the intervals where it is positive, each edge a root
found by :func:`scipy.optimize.brentq`. Used by
:func:`groundres.linear.unstable_bands` (multiblade, Eqs. 7-9) and
:func:`groundres.linear.floquet.floquet_bands` (individual blades, Eqs. 1-2).

:func:`bisect_outcome` bisects where a monotone two-outcome classifier switches (an
outcome has no sign to hand to brentq), several problems at once so that the caller
can run each step's classifications as one batch. Used by the basin threshold
(:func:`groundres.timedomain.threshold.basin_threshold`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..validation import check_int, check_real
from ..errors import ModelError
from ..status import RowsOutcome, Status

__all__ = ["Band", "band_grid", "bands_of", "OutcomeBisection", "bisect_outcome"]


class Band(tuple):
    """One unstable interval ``(low, high)``: a pair of floats, with what is known of it.

    It compares, unpacks and indexes as the pair. ``open_low``/``open_high`` say the band
    was cut by the end of the searched range (the true edge lies beyond it).
    ``peak_growth`` is the largest growth rate found inside, at ``peak_speed``.
    """

    def __new__(cls, low: float, high: float, open_low: bool = False, open_high: bool = False,
                peak_growth: float = float("nan"), peak_speed: float = float("nan")):
        self = super().__new__(cls, (float(low), float(high)))
        self.open_low, self.open_high = bool(open_low), bool(open_high)
        self.peak_growth, self.peak_speed = float(peak_growth), float(peak_speed)
        return self

    def __reduce__(self):
        return (Band, (self.low, self.high, self.open_low, self.open_high, self.peak_growth,
                       self.peak_speed))

    low = property(lambda self: self[0])
    high = property(lambda self: self[1])

    def as_list(self) -> list[float]:
        return [self.low, self.high]

    def __repr__(self):
        return (f"Band(low={self.low!r}, high={self.high!r}, open_low={self.open_low}, "
                f"open_high={self.open_high}, peak_growth={self.peak_growth!r})")

    def to_dict(self) -> dict:
        return {"low": self.low, "high": self.high, "open_low": self.open_low,
                "open_high": self.open_high, "peak_growth": self.peak_growth,
                "peak_speed": self.peak_speed}


def _check_range(lo, hi) -> tuple[float, float]:
    lo = check_real("omega lower end", lo, 0.0, low_open=True)
    hi = check_real("omega upper end", hi, 0.0, low_open=True)
    if not hi > lo:
        raise ModelError(f"omega range must have lo < hi, got [{lo:g}, {hi:g}]")
    return lo, hi


#: the largest step of :func:`bands_of`'s grid relative to the speed, and the most
#: speeds the geometric part of the grid adds (a range of many decades)
MAX_RELATIVE_STEP, MAX_ADDED = 0.05, 2000


def band_grid(lo: float, hi: float, n_grid: int) -> np.ndarray:
    """``n_grid`` equal steps on ``[lo, hi]``, and where such a step is more than
    :data:`MAX_RELATIVE_STEP` of the speed (a range of more than a decade or so), speeds in
    geometric progression at that ratio: the grid resolves an interval of a given relative
    width wherever it lies (an unstable band of 0.98-1.64 on 0.5-500 lay between two of 400
    equal steps). A range whose equal steps are fine enough keeps exactly them."""
    grid = np.linspace(lo, hi, n_grid)
    step = (hi - lo) / (n_grid - 1)
    top = min(hi, step / MAX_RELATIVE_STEP)         # below it the equal steps are too wide
    if top <= lo:
        return grid
    count = min(int(np.ceil(np.log(top / lo) / np.log1p(MAX_RELATIVE_STEP))) + 1, MAX_ADDED)
    return np.union1d(grid, np.geomspace(lo, top, count)[1:-1])


def bands_of(growth, lo: float, hi: float, *, n_grid: int = 400, xtol: float = 1e-12,
             noise: float = 0.0) -> list[Band]:
    """Unstable intervals of a scalar growth function on ``[lo, hi]`` (generic).

    ``growth(omega)`` is the largest real part (Floquet or eigenvalue). The grid
    (:func:`band_grid`: ``n_grid`` equal steps, refined geometrically where they are too
    wide for the speed) only brackets: every sign change is refined by
    :func:`scipy.optimize.brentq` to ``xtol``; a negative local maximum on the
    grid is polished by a bounded search so a band narrower than the grid
    spacing is not missed. Grid values below ``noise / 2`` count as stable.
    """
    # scipy.optimize is imported here, not with the module: it costs 0.5 s, and every CLI
    # command imports this module to build its parser
    from scipy.optimize import brentq

    lo, hi = _check_range(lo, hi)
    n_grid = check_int("n_grid", n_grid, 3)
    xtol = check_real("xtol", xtol, 0.0, low_open=True)
    noise = check_real("noise", noise, 0.0)
    grid = band_grid(lo, hi, n_grid)
    g = np.array([growth(float(w)) for w in grid])
    grid, g = _add_hidden_peaks(growth, grid, g, noise)
    # roots of g - noise/2, the same threshold classifying the grid, so every bracket
    # holds a sign change; an exactly neutral mode (round-off of either sign) never
    # brackets, and the edge moves by noise / (2 |g'|), far below xtol for noise ~ 1e-12
    thresh = 0.5 * noise
    pos = g > thresh
    f = (lambda w: growth(w) - thresh) if noise > 0 else growth
    bands = []
    i = 0
    while i < grid.size:
        if not pos[i]:
            i += 1
            continue
        j = i
        while j + 1 < grid.size and pos[j + 1]:
            j += 1
        low = lo if i == 0 else brentq(f, grid[i - 1], grid[i], xtol=xtol, rtol=1e-15)
        high = hi if j == grid.size - 1 else brentq(f, grid[j], grid[j + 1],
                                                    xtol=xtol, rtol=1e-15)
        peak_w, peak_g = _peak(growth, grid, g, i + int(np.argmax(g[i:j + 1])), low, high)
        bands.append(Band(low=float(low), high=float(high), open_low=i == 0,
                          open_high=j == grid.size - 1, peak_growth=peak_g,
                          peak_speed=peak_w))
        i = j + 1
    return bands


def _peak(growth, grid, g, k, low, high):
    """Polish the grid maximum ``g[k]`` inside ``[low, high]`` by a bounded search."""
    from scipy.optimize import minimize_scalar

    a, b = max(grid[max(k - 1, 0)], low), min(grid[min(k + 1, grid.size - 1)], high)
    if not b > a:
        return float(grid[k]), float(g[k])
    res = minimize_scalar(lambda w: -growth(w), bounds=(a, b), method="bounded",
                          options={"xatol": 1e-8})
    if -res.fun > g[k]:
        return float(res.x), float(-res.fun)
    return float(grid[k]), float(g[k])


def _add_hidden_peaks(growth, grid, g, noise):
    """Insert the extremiser of each interior local extremum that may hide a crossing.

    A negative local maximum may hide a narrow band and a positive local minimum
    a narrow stable gap between two bands; each is polished by a bounded search
    and inserted if it crosses the threshold ``noise / 2``.
    """
    from scipy.optimize import minimize_scalar

    extra = []
    thresh = 0.5 * noise
    for k in range(1, grid.size - 1):
        # a plateau within noise of zero is an exactly neutral mode, not a hidden band
        is_max = g[k] < -noise and g[k] >= g[k - 1] and g[k] >= g[k + 1]
        is_min = g[k] > noise and g[k] <= g[k - 1] and g[k] <= g[k + 1]
        if not (is_max or is_min):
            continue
        sign = -1.0 if is_max else 1.0
        res = minimize_scalar(lambda w: sign * growth(w), bounds=(grid[k - 1], grid[k + 1]),
                              method="bounded", options={"xatol": 1e-10})
        value = sign * res.fun
        if (value > thresh) if is_max else (value <= thresh):
            extra.append((float(res.x), float(value)))
    if not extra:
        return grid, g
    w_new, g_new = np.array(extra).T
    order = np.argsort(np.concatenate([grid, w_new]))
    return np.concatenate([grid, w_new])[order], np.concatenate([g, g_new])[order]


# -- the switch of a two-outcome classifier -------------------------------------------------

@dataclass(frozen=True)
class OutcomeBisection(RowsOutcome):
    """Final brackets of :func:`bisect_outcome`, one row per problem (arrays shape (m,)).

    Attributes
    ----------
    lower, upper : ndarray
        The final bracket: the largest point classified ``outcomes[0]`` and the smallest
        classified ``outcomes[1]`` (the given ends where no midpoint was).
    log : bool
        Whether the bisection was on ``log x``.
    statuses : tuple of Status
        Per row: ``CONVERGED`` (bracket narrower than ``rtol``), ``MAX_ITERATIONS``, or
        ``FAILED`` (a midpoint had neither outcome; the bracket is the one before it).
    stopped_at : ndarray
        That midpoint (nan on the other rows).
    stopped_on : tuple
        Its outcome (None on the other rows).
    iterations : int
        Steps taken (calls of the classifier).
    """

    lower: np.ndarray
    upper: np.ndarray
    log: bool
    statuses: tuple
    stopped_at: np.ndarray
    stopped_on: tuple
    iterations: int

    @property
    def estimate(self) -> np.ndarray:
        """Middle of the final bracket: geometric on a log scale, arithmetic otherwise."""
        return _middle(self.lower, self.upper, self.log)

    all_succeeded = Status.CONVERGED

    @property
    def status(self) -> Status:
        """``CONVERGED`` when every row did, else ``FAILED`` if a row stopped on another
        outcome, else ``MAX_ITERATIONS``."""
        if all(st.success for st in self.statuses):
            return self.all_succeeded
        return Status.FAILED if Status.FAILED in self.statuses else Status.MAX_ITERATIONS

    @property
    def message(self) -> str:
        bad = [f"row {i}: " + (f"outcome {o!r} at {x:.6g}" if st is Status.FAILED else
                               f"{st.message}, bracket [{lo:.6g}, {hi:.6g}]")
               for i, (st, o, x, lo, hi) in enumerate(zip(
                   self.statuses, self.stopped_on, self.stopped_at, self.lower, self.upper))
               if not st.success]
        return "; ".join(bad) if bad else self.status.message

    def to_dict(self) -> dict:
        return {"lower": self.lower.tolist(), "upper": self.upper.tolist(), "log": self.log,
                "estimate": self.estimate.tolist(), "stopped_at": self.stopped_at.tolist(),
                "stopped_on": list(self.stopped_on), "iterations": self.iterations,
                "status": self.status.code, "statuses": [st.code for st in self.statuses],
                "success": self.success, "message": self.message}


def _middle(lo, hi, log):
    return np.sqrt(lo * hi) if log else 0.5 * (lo + hi)


def _narrow(lo, hi, rtol, log):
    """Whether the bracket is narrower than ``rtol``: in the ratio, ``hi / lo - 1``, on a
    log scale; relative to the larger end's magnitude on a linear one."""
    if log:
        return hi / lo - 1.0 < rtol
    return ~(hi - lo > rtol * np.maximum(np.abs(lo), np.abs(hi)))


def bisect_outcome(classify, low, high, *, rtol: float, max_iter: int = 40,
                   outcomes=(False, True), log: bool = False) -> OutcomeBisection:
    """Bisect where a monotone two-outcome classifier switches, for m problems at once.

    Each problem i has a point ``x*`` with outcome ``outcomes[0]`` below it and
    ``outcomes[1]`` above; ``[low[i], high[i]]`` must bracket it (not checked: the
    caller has classified the ends, or widened them until they differ). Each step
    halves every bracket still wider than ``rtol`` (arithmetic midpoint, or geometric
    with ``log``); a midpoint with any other outcome stops its problem (``FAILED``).

    Parameters
    ----------
    classify : callable
        ``classify(x, rows) -> sequence of outcomes``: ``x`` (k,) the midpoints of the
        problems ``rows`` (k,) (indices into ``low``), called once per step, so that the
        k classifications can run as one batch.
    low, high : float or array_like, shape (m,)
        The brackets, ``low < high`` (``0 < low`` with ``log``).
    rtol : float
        Stop a problem once ``hi / lo - 1 < rtol`` (``log``) or
        ``hi - lo <= rtol max(|lo|, |hi|)`` (linear).
    max_iter : int
        Steps at most (``MAX_ITERATIONS`` for a problem still wider).
    outcomes : (below, above)
        The classifier's two outcomes (compared with ``==``).
    log : bool
        Bisect ``log x``: for a switch whose scale is unknown within decades.
    """
    lo = np.array(low, dtype=float, ndmin=1)
    hi = np.array(high, dtype=float, ndmin=1)
    rtol = check_real("rtol", rtol, 0.0, low_open=True)
    max_iter = check_int("max_iter", max_iter, 1)
    if lo.shape != hi.shape or lo.ndim != 1:
        raise ModelError(f"low and high must have one shape (m,), got {lo.shape} and {hi.shape}")
    if not np.all(lo < hi) or (log and not np.all(lo > 0)):
        raise ModelError(f"every bracket must have {'0 < ' if log else ''}low < high")
    below, above = outcomes
    failed = np.zeros(lo.size, dtype=bool)
    stopped_at = np.full(lo.size, np.nan)
    stopped_on = [None] * lo.size
    steps = 0
    for _ in range(max_iter):
        rows = np.nonzero(~failed & ~_narrow(lo, hi, rtol, log))[0]
        if rows.size == 0:
            break
        mid = _middle(lo[rows], hi[rows], log)
        steps += 1
        for i, x, out in zip(rows, mid, classify(mid, rows)):
            if out == below:
                lo[i] = x
            elif out == above:
                hi[i] = x
            else:
                failed[i], stopped_at[i], stopped_on[i] = True, x, out
    narrow = _narrow(lo, hi, rtol, log)
    statuses = tuple(Status.FAILED if f else Status.CONVERGED if n else Status.MAX_ITERATIONS
                     for f, n in zip(failed, narrow))
    return OutcomeBisection(lower=lo, upper=hi, log=bool(log), statuses=statuses,
                            stopped_at=stopped_at, stopped_on=tuple(stopped_on),
                            iterations=steps)
