"""What does a harmonic-balance steady state of a GroundModel look like: its amplitudes
over the whole torus, its time history, every one found at a speed?

The results of :func:`~groundres.nonlinear.harmonic_cycles.harmonic_cycles`. Amplitudes are half
the peak-to-peak of each coordinate over the whole steady state (the extremes of the
Fourier series over the torus, :meth:`~groundres.numerics.fourier.TorusBasis.extremes`): what
:func:`~groundres.timedomain.simulate.simulate` measures over its final window, which
approaches them from below as the window meets more of the torus.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..model.ground import GroundModel
from ..model.multiblade import inverse_coleman
from ..model.units import rad_s_to_rpm
from ..numerics.fourier import TorusBasis
from ..status import Items, Status
from .harmonic_model import LOCKED, MULTIBLADE

__all__ = ["HarmonicCycle", "HarmonicCycles", "cycle_amplitudes", "same_cycle"]


def _half(basis, x):
    lo, hi = basis.extremes(x)
    return 0.5 * (hi - lo)


def _blade_torus(model, basis, z):
    """Each blade's lag angle on the 2-torus (orbit phase, azimuth) of a multiblade
    solution, as coefficients of a torus basis: ``(torus basis, (n, nc))``."""
    n = model.n_blades
    h1 = int(np.max(basis.harmonics[:, 0]))
    odd = not basis.mean
    tb = TorusBasis.torus(h1, max(1, (n - 1) // 2), odd=odd)
    th1, psi = tb.angles()
    zc = basis.synthesis(z, grid=(tb.grid[0],))                 # (n coords, N1)
    b = inverse_coleman(n, psi).matrix                           # (N2, blade, coord)
    vals = np.einsum("ct,pkc->ktp", zc, b)                       # (blade, N1, N2)
    return tb, tb.analysis(vals)


def cycle_amplitudes(model: GroundModel, route: str, solution, modulation: int | None = None):
    """``(body dict, hub (x, y), lag (n,), quasi_periodic)`` of a harmonic-balance solution.

    ``quasi_periodic``: the fuselage moves in a harmonic ``k2 != 0`` (a multiple of
    ``modulation`` where it is given: :func:`~groundres.nonlinear.harmonic_model.
    modulation_order`; the others are then aliasing)."""
    b, x = solution.basis, solution.coefficients
    m = model.n_body
    # the fuselage, the hub (and on the torus the blades) in one search: each row's
    # extremes are its own (TorusBasis.extremes), one call instead of three
    rows = [x[:m], model.fuselage.hub @ x[:m]] + ([x[m:]] if route != MULTIBLADE else [])
    half = _half(b, np.concatenate(rows))
    body, hub = half[:m], half[m:m + 2]
    if route == MULTIBLADE:
        tb, blades = _blade_torus(model, b, x[m:])
        lag = _half(tb, blades)
        quasi = False
    elif route == LOCKED:           # periodic in the azimuth alone
        lag, quasi = half[m + 2:], False
    else:
        lag = half[m + 2:]
        k2 = b.harmonics[:, 1]
        off = np.flatnonzero((k2 != 0) & (k2 % (modulation or 1) == 0))
        pos = np.concatenate([b.positions(off, mean=False)])
        energy = float(np.sum(x[:m] ** 2))
        quasi = bool(energy > 0 and np.sum(x[:m][:, pos] ** 2) > 1e-12 * energy)
    return ({c: float(v) for c, v in zip(model.fuselage.names, body)},
            (float(hub[0]), float(hub[1])), lag, quasi)


@dataclass(frozen=True)
class HarmonicCycle:
    """One harmonic-balance steady state of a GroundModel at one rotor speed.

    Attributes
    ----------
    speed : float
        Rotor speed W (rad/s for an SI model, omega~ for a scaled one).
    frequency : float
        Fixed-frame fundamental ``a`` of the fuselage motion (same unit).
    frequencies : ndarray
        Base frequencies: ``(a,)`` (multiblade route), ``(a, W)`` (torus) or ``(W / s,)``
        (locked).
    body_amplitudes : dict
        Fuselage coordinate -> half peak-to-peak over the whole steady state (m or rad).
    hub_amplitudes : (float, float)
    lag_amplitudes : ndarray (n,)
        Each blade's lag angle, half peak-to-peak, rad.
    stable : bool
        Every non-trivial multiplier inside the unit circle (``max_multiplier < 1``).
    max_multiplier : float
        The stability number: largest non-trivial Floquet multiplier modulus over
        ``stability_period`` (the monodromy, periodic) or normal multiplier of the torus's
        invariant curve over one rotor revolution (quasi-periodic); nan if not computed.
    stability_period : float
    multipliers : ndarray of complex
    quasi_periodic : bool
    harmonics : tuple
        ``(H,)`` or ``(H1, H2)``: the truncation of the answer.
    harmonics_converged : bool
        The amplitudes changed by less than the tolerance at the last raise.
    harmonic_change : float
        That relative change (nan: the count was not raised).
    history : tuple
        ``(harmonics, largest body amplitude, largest lag amplitude)`` per count tried.
    route : str
        ``"multiblade"`` (Coleman coordinates, periodic), ``"torus"`` or ``"locked"``
        (individual-blade coordinates, periodic in the azimuth: the rotor-locked steady
        state, ``frequencies`` ``(W / s,)`` for a period of s revolutions).
    coordinates : tuple
        Names of the signals of ``coefficients``.
    coefficients : ndarray (signals, nc)
        Fourier coefficients in ``basis`` (:class:`~groundres.numerics.fourier.TorusBasis`).
    status : Status
        Newton's outcome at the final harmonic count.
    message : str
    residual : float
        Relative residual of the projected equations.
    iterations : int
    """

    model: GroundModel = field(repr=False)
    speed: float
    frequency: float
    frequencies: np.ndarray
    body_amplitudes: dict
    hub_amplitudes: tuple
    lag_amplitudes: np.ndarray
    stable: bool
    max_multiplier: float
    stability_period: float
    multipliers: np.ndarray = field(repr=False)
    quasi_periodic: bool = False
    harmonics: tuple = ()
    harmonics_converged: bool = False
    harmonic_change: float = math.nan
    history: tuple = field(repr=False, default=())
    route: str = MULTIBLADE
    coordinates: tuple = field(repr=False, default=())
    coefficients: np.ndarray = field(repr=False, default=None)
    basis: TorusBasis = field(repr=False, default=None)
    status: Status = Status.CONVERGED
    message: str = ""
    residual: float = math.nan
    iterations: int = 0
    seed: object = field(repr=False, default=None)

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def truncation(self) -> float:
        """The fraction of the fuselage's motion in the outermost harmonics of this count
        (:meth:`TorusBasis.outer_fraction <groundres.numerics.fourier.TorusBasis.
        outer_fraction>`): below 1.5e-5 on every shipped example's branch at the branches'
        counts, 6.7e-3 where a 2-bladed rotor's torus meets a resonance of its two
        frequencies (its (7, 5) amplitude 6 % off the converged count's)."""
        return self.basis.outer_fraction(self.coefficients[:self.model.n_body])

    @property
    def lag_amplitude(self) -> float:
        """The largest blade lag amplitude (rad)."""
        return float(np.max(self.lag_amplitudes)) if self.lag_amplitudes.size else 0.0

    def time_history(self, t) -> np.ndarray:
        """States ``(q, zeta, q', zeta')`` at times ``t`` (shape (len(t), 2 (m + n))), the
        individual-blade coordinates of :func:`~groundres.timedomain.simulate.simulate`
        (blade 1 at azimuth ``W t``; the orbit's phase is that of the coefficients)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        b, w = self.basis, self.frequencies
        th = np.outer(t, w)
        u = b.evaluate(self.coefficients, th).T
        v = b.evaluate(b.differentiate(self.coefficients, w), th).T
        if self.route != MULTIBLADE:
            return np.hstack([u, v])
        m, n = self.model.n_body, self.model.n_blades
        c = inverse_coleman(n, self.speed * t)
        zeta = np.einsum("tkc,tc->tk", c.matrix, u[:, m:])
        rate = np.einsum("tkc,tc->tk", c.matrix, v[:, m:]) + self.speed * np.einsum(
            "tkc,tc->tk", c.rate, u[:, m:])
        return np.hstack([u[:, :m], zeta, v[:, :m], rate])

    def to_dict(self) -> dict:
        si = self.model.units == "SI"
        out = {"speed": self.speed, "frequency": self.frequency,
               "body_amplitudes": dict(self.body_amplitudes),
               "hub_amplitudes": list(self.hub_amplitudes),
               "lag_amplitudes_rad": self.lag_amplitudes.tolist(),
               "lag_amplitude_rad": self.lag_amplitude, "stable": self.stable,
               "max_multiplier": self.max_multiplier, "quasi_periodic": self.quasi_periodic,
               "harmonics": list(self.harmonics),
               "harmonics_converged": self.harmonics_converged,
               "harmonic_change": self.harmonic_change, "route": self.route,
               "status": self.status.code, "success": self.success, "message": self.message,
               "residual": self.residual}
        if si:
            out["rpm"] = float(rad_s_to_rpm(self.speed))
            out["lag_amplitude_deg"] = math.degrees(self.lag_amplitude)
        return out


@dataclass(frozen=True)
class HarmonicCycles(Items):
    """Every distinct harmonic-balance steady state found at one speed, ascending in
    amplitude, and the seeds that failed (``failed``: their cycles with the status).

    ``status``: ``SUCCESS`` when every seed converged (or there was none), ``FAILED`` when
    some did, ``NOT_FOUND`` when seeds were given and none converged.
    """

    items = "cycles"                # the parts (status.Items)

    model: GroundModel = field(repr=False)
    speed: float
    cycles: tuple
    failed: tuple = ()
    messages: tuple = ()


    @property
    def status(self) -> Status:
        if not self.failed:
            return Status.SUCCESS
        return Status.FAILED if self.cycles else Status.NOT_FOUND

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def message(self) -> str:
        if not self.failed:
            return "; ".join(self.messages) if self.messages else self.status.message
        return "; ".join([c.message for c in self.failed] + list(self.messages))

    def to_dict(self) -> dict:
        return {"speed": self.speed, "status": self.status.code, "success": self.success,
                "message": self.message, "cycles": [c.to_dict() for c in self.cycles],
                "failed": [c.to_dict() for c in self.failed]}


def same_cycle(a: HarmonicCycle, b: HarmonicCycle, rtol: float = 1e-4) -> bool:
    """One steady state twice: the same frequency and fuselage amplitudes to ``rtol`` (of
    the largest amplitude)."""
    if abs(a.frequency - b.frequency) > rtol * max(a.frequency, 1e-300):
        return False
    big = max(max(a.body_amplitudes.values()), 1e-300)
    return all(abs(a.body_amplitudes[c] - b.body_amplitudes[c]) <= rtol * big
               for c in a.body_amplitudes)
