"""Unstable intervals of a scalar growth function: grid brackets, Brent refines.

Generic (knows nothing of rotors): :func:`bands_of` takes any continuous
``growth(omega)`` (the largest real part of eigenvalues or of Floquet
exponents) and returns the intervals where it is positive, each edge a root
found by :func:`scipy.optimize.brentq`. Used by
:func:`groundres.linear.unstable_bands` (multiblade, Eqs. 7-9) and
:func:`groundres.linear.floquet.floquet_bands` (individual blades, Eqs. 1-2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ..validation import check_int, check_real
from ..errors import ModelError

__all__ = ["Band", "bands_of"]


@dataclass(frozen=True)
class Band:
    """One unstable rotor-speed interval ``[low, high]`` (nondimensional omega~).

    ``open_low``/``open_high`` say the band was cut by the end of the searched
    range (the true edge lies beyond it). ``peak_growth`` is the largest real
    part found inside, at ``peak_omega``.
    """

    low: float
    high: float
    open_low: bool = False
    open_high: bool = False
    peak_growth: float = float("nan")
    peak_omega: float = float("nan")

    def as_list(self) -> list[float]:
        return [self.low, self.high]

    # a Band unpacks and indexes like the pair [omega1, omega2]
    def __iter__(self):
        return iter((self.low, self.high))

    def __getitem__(self, k):
        return (self.low, self.high)[k]

    def __len__(self):
        return 2

    def to_dict(self) -> dict:
        return {"low": self.low, "high": self.high, "open_low": self.open_low,
                "open_high": self.open_high, "peak_growth": self.peak_growth,
                "peak_omega": self.peak_omega}


def _check_range(lo, hi) -> tuple[float, float]:
    lo = check_real("omega lower end", lo, 0.0, low_open=True)
    hi = check_real("omega upper end", hi, 0.0, low_open=True)
    if not hi > lo:
        raise ModelError(f"omega range must have lo < hi, got [{lo:g}, {hi:g}]")
    return lo, hi


def bands_of(growth, lo: float, hi: float, *, n_grid: int = 400, xtol: float = 1e-12,
             noise: float = 0.0) -> list[Band]:
    """Unstable intervals of a scalar growth function on ``[lo, hi]`` (generic).

    ``growth(omega)`` is the largest real part (Floquet or eigenvalue). The grid
    of ``n_grid`` speeds only brackets: every sign change is refined by
    :func:`scipy.optimize.brentq` to ``xtol``; a negative local maximum on the
    grid is polished by a bounded search so a band narrower than the grid
    spacing is not missed. Grid values below ``noise / 2`` count as stable.
    """
    lo, hi = _check_range(lo, hi)
    n_grid = check_int("n_grid", n_grid, 3)
    grid = np.linspace(lo, hi, n_grid)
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
                          peak_omega=peak_w))
        i = j + 1
    return bands


def _peak(growth, grid, g, k, low, high):
    """Polish the grid maximum ``g[k]`` inside ``[low, high]`` by a bounded search."""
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


