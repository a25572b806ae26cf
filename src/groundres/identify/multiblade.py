"""Rotating-frame blade lag angles to multiblade coordinates, so that modes show at their
fixed-frame frequencies.

A blade sees a fixed-frame whirl of frequency ``nu`` (positive with the rotor) at
``|nu - Omega|``: the regressive lag mode of Hammond's helicopter at 250 rpm, 18.5 rad/s
in the fixed frame, is at 7.6 rad/s on each blade, beside the collective and
differential lag modes at 7.2 rad/s. The multiblade (Coleman) transform undoes this:
with blade k (k = 1 .. n, numbered in the direction of rotation) at azimuth
``psi_k = psi + 2 pi (k - 1) / n``,

    zeta_k = z_0 + sum_h (z_hc cos h psi_k + z_hs sin h psi_k) + z_d (-1)^(k-1),

the convention of :func:`groundres.model.multiblade.inverse_coleman` (the package's
multiblade equations), solved for z at every sample. The cyclic pair ``(z_1c, z_1s)``
carries the fuselage-coupled modes at their fixed-frame frequencies, the collective
``z_0`` and differential ``z_d`` the reactionless ones. The blade-1 azimuth ``psi``
comes from the record's ``azimuth`` column, else from its once-per-revolution pulse,
else from its ``rpm`` integrated (or a given constant speed): an unknown constant in
``psi`` only rotates the cyclic pair, which moves no pole.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ModelError
from .records import Record

__all__ = ["rotor_azimuth", "to_multiblade", "multiblade_names", "blade_columns_problem"]


def multiblade_names(n_blades: int) -> tuple:
    """``("lag 0", "lag 1c", "lag 1s", ..., ["lag d"])`` for n >= 3 blades."""
    from ..model.ground import multiblade_coordinates

    return multiblade_coordinates(n_blades)


def _from_pulse(rec: Record) -> np.ndarray:
    p = np.asarray(rec.pulse, dtype=float)
    mid = 0.5 * (np.nanmin(p) + np.nanmax(p))
    up = np.flatnonzero((p[:-1] < mid) & (p[1:] >= mid))
    if up.size < 2:
        raise ModelError(f"{rec.source}: column {rec.column('once_per_rev')!r}: fewer than two "
                         f"rising edges; the azimuth needs at least one whole revolution")
    t = rec.time
    frac = (mid - p[up]) / (p[up + 1] - p[up])
    edges = t[up] + frac * (t[up + 1] - t[up])
    revs = 2.0 * math.pi * np.arange(edges.size)
    # linear between edges (np.interp holds the end values outside them), extrapolated
    # with the first and last revolution's rate
    psi = np.interp(t, edges, revs)
    lo, hi = t < edges[0], t > edges[-1]
    psi[lo] += (t[lo] - edges[0]) * 2.0 * math.pi / (edges[1] - edges[0])
    psi[hi] += (t[hi] - edges[-1]) * 2.0 * math.pi / (edges[-1] - edges[-2])
    return psi


def rotor_azimuth(rec: Record, speed: float | None = None) -> tuple:
    """Blade 1's azimuth at every sample (rad, unwrapped) and where it came from.

    Parameters
    ----------
    rec : Record
    speed : float, optional
        Rotor speed in rad/s, used only when the record has no azimuth, pulse or rpm.

    Returns
    -------
    (psi, source)
        ``psi`` shape (N,); ``source`` one of ``"azimuth"``, ``"once_per_rev"``,
        ``"rpm"``, ``"speed"``.
    """
    if rec.azimuth is not None:
        return np.unwrap(np.asarray(rec.azimuth, dtype=float)), "azimuth"
    if rec.pulse is not None:
        return _from_pulse(rec), "once_per_rev"
    if rec.rpm is not None:
        w = np.asarray(rec.rpm, dtype=float) * 2.0 * math.pi / 60.0
        t = rec.time
        psi = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
        return psi, "rpm"
    if speed is not None:
        return float(speed) * (rec.time - rec.time[0]), "speed"
    raise ModelError(f"{rec.source}: the lag columns need the rotor azimuth: add an "
                     f"azimuth_deg, once_per_rev or rpm column, or give the speed (--rpm R)")


def blade_columns_problem(lags, n_blades: int | None = None) -> str | None:
    """Why the lag columns ``lags`` (``("lag1", ...)``) give no multiblade coordinates of a
    rotor of ``n_blades`` (default: as many as the columns), or None: they must be every
    blade's, lag1 .. lagN, N >= 3."""
    n = len(lags) if n_blades is None else int(n_blades)
    expected = tuple(f"lag{k + 1}" for k in range(n))
    if tuple(lags) != expected:
        missing = sorted(set(expected) - set(lags), key=lambda k: int(k[3:]))
        extra = sorted(set(lags) - set(expected), key=lambda k: int(k[3:]))
        return (f"lag columns {', '.join(f'{k}_deg' for k in lags)} for a rotor of {n} "
                f"blades: " + (f"{missing[0]}_deg is missing" if missing else
                               f"{extra[0]}_deg is beyond its blades") +
                " (the multiblade transform needs every blade's lag angle, lag1 .. lagN)")
    if n < 3:
        return (f"{n} lag column(s): the multiblade transform needs every blade of a rotor "
                f"of 3 or more (a two-bladed rotor has periodic coefficients in any frame)")
    return None


def to_multiblade(rec: Record, psi: np.ndarray) -> tuple:
    """The multiblade lag coordinates of the record's blade lag angles (module docstring).

    Returns ``(names, z)``: the coordinate names and their values, rad, shape (N, n).
    """
    from ..model.multiblade import inverse_coleman

    lags = rec.lag_names
    n = len(lags)
    why = blade_columns_problem(lags)
    if why is not None:
        raise ModelError(f"{rec.source}: {why}")
    zeta = np.column_stack([rec.channels[k] for k in lags])
    b = inverse_coleman(n, np.asarray(psi, dtype=float)).matrix      # (N, blade, coord)
    z = np.linalg.solve(b, zeta[..., None])[..., 0]
    return multiblade_names(n), z
