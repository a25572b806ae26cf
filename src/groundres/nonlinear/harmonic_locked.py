"""Where the rest state's critical Floquet multiplier is real, what is the steady state the
motion settles on? The rotor-locked periodic steady state, by harmonic balance.

A rotor whose individual-blade equations have coefficients periodic in the azimuth
``psi = W t`` (fewer than 3 blades, or blades that differ) can lose stability at rest through
a real Floquet multiplier ``mu`` a revolution (a 2-blade rotor: 1.166 at 175 rpm). The
instability is locked to the rotor: the steady state the nonlinear laws bound it on is
periodic in psi alone, of period one revolution (``mu > 0``) or two (``mu < 0``: period-
doubled), not a torus with a frequency of its own. It is the solution of the locked route
(:mod:`groundres.nonlinear.harmonic_model`): a Fourier series in ``theta = W t / s``,
s = 1 or 2, with every frequency known, so no phase condition, and isolated (the
equations are not autonomous in psi) but for the sign of the motion (``u -> -u`` of odd
laws, one amplitude).

**Seeds.** The rest state's mode of that period (:func:`rest_seed`: the least singular
vector of the rest state's linear operator, its critical Floquet mode) scaled to each
fuselage amplitude of :data:`SEED_AMPLITUDES`: ``u = 0`` solves the equations too, and
Newton from a small start falls onto it (the rest state's operator is regular); every
start that converges onto a nonzero steady state (largest fuselage amplitude above
:data:`TRIVIAL` of the start's) gives one, merged when the same.

**Harmonics** are raised (by 4 from :data:`~groundres.nonlinear.harmonic.START`) until the
amplitudes change by less than ``tol``, as on the other routes; **stability** is the
monodromy of the variational equations over the period (eighth-order Runge-Kutta steps,
:func:`~groundres.numerics.hill.monodromy_multipliers`), every multiplier non-trivial.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ModelError
from ..status import at_speed
from ..validation import MAX_SPEED, check_count, check_real
from .harmonic import START, HarmonicSolver, harmonic_counts, revolutions, solver_for
from .harmonic_model import LOCKED
from .harmonic_results import HarmonicCycles, same_cycle

__all__ = ["SEED_AMPLITUDES", "TRIVIAL", "rest_multiplier", "rest_seed", "locked_cycles",
           "locked_branch"]

#: largest fuselage amplitudes of the starts, in the model's units (m or rad; scaled x~):
#: half-decades from 1e-6 to 10 (2-blade hammond1974_hydraulic at 175 rpm: starts below
#: 1e-3 m fall onto u = 0, every one from 1e-3 to 3e-2 m reaches the 2.53 mm cycle)
SEED_AMPLITUDES = 10.0 ** np.arange(-6.0, 1.25, 0.5)
#: a steady state whose largest fuselage amplitude is below this of its start's is the
#: trivial one (harmonic balance itself says so below 1e-8 of every coefficient)
TRIVIAL = 1e-6


def rest_multiplier(em, speed: float) -> tuple:
    """``(growth, mu)`` of the rest state of ``em`` (an
    :class:`~groundres.nonlinear.equivalent_model.EquivalentModel`) at ``speed``: its largest
    growth rate (Re of its exponents, every law at its small-amplitude limit) and, in the
    Floquet form (periodic coefficients), where that exponent's multiplier is real, the
    multiplier over one revolution with its sign; else None."""
    lam, _ = em.eigen(speed, em.at_rest())
    j = int(np.argmax(np.real(lam)))
    growth = float(np.real(lam[j]))
    if em.multiblade:
        return growth, None
    # the exponents are log(mu) / T over one revolution T = 2 pi / W: a real multiplier
    # has Im 0 (positive) or pi / T (negative)
    phase = abs(float(np.imag(lam[j]))) * 2.0 * math.pi / speed
    if min(phase, abs(math.pi - phase)) >= 1e-6:
        return growth, None
    return growth, math.exp(growth * 2.0 * math.pi / speed) * (1.0 if phase < 1.0 else -1.0)


def rest_seed(solver: HarmonicSolver, speed: float, revs: int, harmonics) -> tuple:
    """``(coefficients, frequencies)`` on the locked route at ``speed``: the rest state's
    mode of period ``revs`` revolutions, the least singular vector of the linear operator at
    the base frequency ``speed / revs`` with every law at its small-amplitude limit (a null
    vector were the critical multiplier +-1, the Floquet mode's shape near it), scaled to a
    largest fuselage amplitude (half peak-to-peak) of 1."""
    om = solver.omega(speed / revs, speed)
    eq = solver.equations(harmonics, revolutions=revs)
    rest = solver.equivalent_terms(solver.equivalent_model.at_rest())
    x, _ = eq.linear_null_vector(om, om[0], 0, extra=rest)
    lo, hi = eq.system.basis.extremes(x[:solver.model.n_body])
    return x * (2.0 / max(float(np.max(hi - lo)), 1e-300)), om


def locked_cycles(model, speed: float, *, harmonics=None, tol: float | None = 1e-3,
                  stability: bool = True, solver: HarmonicSolver | None = None,
                  multiplier: float | None = None) -> HarmonicCycles:
    """Every rotor-locked steady state of ``model`` at rotor speed ``speed`` (module
    docstring).

    Parameters
    ----------
    model : GroundModel
    speed : float
        Rotor speed (rad/s for an SI model, omega~ for a scaled one).
    harmonics : int, optional
        The first harmonic count (default :data:`~groundres.nonlinear.harmonic.START`).
    tol : float or None
        Relative amplitude tolerance of the raising; None: solve at ``harmonics`` only.
    stability : bool
        Compute the multipliers.
    solver : HarmonicSolver, optional
        Of this model on the locked route (keeps its equations from one speed to the next).
    multiplier : float, optional
        The rest state's real critical multiplier a revolution (:func:`rest_multiplier`),
        when known: its sign sets the period.

    Returns
    -------
    HarmonicCycles
        The distinct steady states by ascending amplitude; where none is found, no cycle,
        the last start's failure in ``failed`` and a message saying why.
    """
    s = solver_for(model, LOCKED, solver)
    if s.route != LOCKED:
        raise ModelError(f"solver must be a HarmonicSolver on the locked route, got one on "
                         f"the {s.route} route")
    w = check_real("speed", speed, 0.0, MAX_SPEED, low_open=True)
    if tol is not None:
        tol = check_real("tol", tol, 0.0, 1.0, low_open=True)
    if multiplier is None:
        multiplier = rest_multiplier(s.equivalent_model, w)[1]
    else:                   # nan went on as period-doubled, 'a' a TypeError from abs
        multiplier = check_real("multiplier", multiplier)
    if multiplier is None or abs(multiplier) <= 1.0:
        return HarmonicCycles(model=s.model, speed=w, cycles=(), messages=(at_speed(
            s.model, w, "the rest state has no growing real Floquet multiplier: no "
            "rotor-locked steady state branches from it here"),))
    revs = 1 if multiplier > 0 else 2
    h = START[LOCKED] if harmonics is None else harmonic_counts(harmonics, LOCKED)
    x, om = rest_seed(s, w, revs, h)
    starts, last = [], None
    for a in SEED_AMPLITUDES:
        sol = s.solve(w, h, a * x, om)
        if sol.success and _largest(s, sol) > TRIVIAL * a:
            c = s.cycle(w, sol, h, math.nan, [], None, stability=False)
            if not any(same_cycle(c, d) for _, d in starts):
                starts.append((sol, c))
        else:
            last = sol
    found = []
    for sol, _ in starts:
        sol, hh, change, history = s.converge(w, h, sol.coefficients, sol.frequencies, tol)
        c = s.cycle(w, sol, hh, change, history, tol, stability)
        if not c.success:
            last = sol
        elif not any(same_cycle(c, d) for d in found):
            found.append(c)
    found.sort(key=lambda c: max(c.body_amplitudes.values()))
    if found:
        return HarmonicCycles(model=s.model, speed=w, cycles=tuple(found))
    failed = s.cycle(w, last, h, math.nan, [], None, stability=False)
    lo, hi = SEED_AMPLITUDES[0], SEED_AMPLITUDES[-1]
    return HarmonicCycles(model=s.model, speed=w, cycles=(), failed=(failed,), messages=(
        at_speed(s.model, w, f"no rotor-locked steady state (a period of {revs} "
                 f"revolution{'s' if revs > 1 else ''}) from the rest state's mode at "
                 f"fuselage amplitudes {lo:.0e} to {hi:.0e}: every start fell onto the "
                 f"rest state or did not converge"),))


def _largest(solver, solution) -> float:
    """The largest fuselage half peak-to-peak of ``solution``."""
    lo, hi = solution.basis.extremes(solution.coefficients[:solver.model.n_body])
    return float(np.max(hi - lo)) / 2.0


#: speeds a locked branch is sampled at across its band (clustered at the edges, where the
#: amplitude grows as the square root of the distance to the neutral point)
BRANCH_POINTS = 24


def locked_branch(model, lo: float, hi: float, *, harmonics=None, n_points: int = BRANCH_POINTS,
                  solver: HarmonicSolver | None = None,
                  multiplier: float | None = None) -> tuple:
    """The rotor-locked steady states across an unstable band ``lo``-``hi`` whose rest
    state's critical multiplier is real: ``(cycles by speed, message)``.

    Each steady state found at the band's centre (:func:`locked_cycles`, ``harmonics``
    fixed) is followed to either edge over ``n_points`` speeds clustered at the edges, each
    solve started from its neighbour's coefficients (natural continuation: the locked
    steady state has no fold inside such a band; one that fails or shrinks onto rest ends
    that side, said in ``message``), each with its multipliers. The branch a sweep draws
    where harmonic balance's torus has none. ``multiplier``: the rest state's real critical
    multiplier at the band's centre, when known (:func:`locked_cycles`)."""
    s = solver_for(model, LOCKED, solver)
    # float() took 'x' as a ValueError and hi < lo as a band, 2.5 points as 2
    lo = check_real("lo", lo, 0.0, MAX_SPEED, low_open=True)
    hi = check_real("hi", hi, 0.0, MAX_SPEED, low_open=True)
    if not hi > lo:
        raise ModelError(f"hi must be greater than lo, got [{lo:g}, {hi:g}]")
    n_points = check_count("n_points", n_points, 1, 10_000)
    h = START[LOCKED] if harmonics is None else harmonic_counts(harmonics, LOCKED)
    centre = 0.5 * (lo + hi)
    first = locked_cycles(s.model, centre, harmonics=h, tol=None, solver=s,
                          multiplier=multiplier)
    if not first.cycles:
        return (), " ".join(first.messages)
    t = 0.5 * (1.0 - np.cos(np.pi * np.linspace(0.0, 1.0, n_points + 2)[1:-1]))
    grid = lo + (hi - lo) * t
    out, notes = [], []
    for start in first.cycles:
        out.append(start)
        for side in (grid[grid < centre][::-1], grid[grid > centre]):
            prev = start
            for w in side:
                w = float(w)
                revs = revolutions(prev.speed, prev.frequencies)
                sol = s.solve(w, h, prev.coefficients, s.omega(w / revs, w))
                if not sol.success or _largest(s, sol) <= TRIVIAL * _largest(s, prev):
                    notes.append(f"the locked steady state from {centre:.6g} ended short of "
                                 f"{w:.6g} ({'fell onto rest' if sol.success else sol.message})")
                    break
                prev = s.cycle(w, sol, h, math.nan, [], None, stability=True)
                out.append(prev)
    out.sort(key=lambda c: c.speed)
    return tuple(out), "; ".join(notes)
