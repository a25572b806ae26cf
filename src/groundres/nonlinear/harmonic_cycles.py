"""What are every harmonic-balance steady state of a GroundModel at one rotor speed?

Seeded by equivalent linearisation (:func:`~groundres.nonlinear.equivalent.equivalent_cycles`),
one solve per seed (:func:`~groundres.nonlinear.harmonic.harmonic_cycle`); where the
approximation has a near miss (its fold just beyond the speed, the exact fold possibly past
it), the pair of the exact fold: one steady state from the near miss, the other by
continuing it through its fold (:func:`~groundres.nonlinear.harmonic_branch.harmonic_branch`).
"""

from __future__ import annotations

from ..numerics.threads import single_blas_thread
from ..status import at_speed
from ..validation import MAX_SPEED, check_real
from .harmonic import START, HarmonicSolver, harmonic_counts, harmonic_cycle, solver_for
from .harmonic_branch import harmonic_branch
from .harmonic_model import LOCKED
from .harmonic_results import HarmonicCycle, HarmonicCycles, same_cycle

__all__ = ["harmonic_cycles"]


#: how far (relative speed) a steady state is continued for its fold's partner: an
#: approximation's fold lies within this of the exact one where it matters (equivalent
#: linearisation's on hammond1974_failed: 32.76 against 32.82 rad/s, 0.2 %)
_PARTNER_WINDOW = 5e-3


def _fold_partner(solver, cycle, harmonics):
    """The other steady state of a fold pair at ``cycle``'s speed: ``cycle`` continued at
    the first harmonic count (no stability: a few tens of steps) through a fold within
    :data:`_PARTNER_WINDOW` of its speed and back to it; the branch point nearest that
    speed on the return, as a seed, or None where the continuation does not return."""
    w = cycle.speed
    h = harmonic_counts(harmonics) if harmonics is not None else START[solver.route]
    first = harmonic_cycle(solver.model, w, cycle, harmonics=h, tol=None, stability=False,
                           solver=solver)
    if not first.success:
        return None
    branch = harmonic_branch(solver.model, first, w * (1.0 - _PARTNER_WINDOW),
                             w * (1.0 + _PARTNER_WINDOW), stability=False, ds_max=0.05,
                             max_steps=60)
    v = branch.values
    if not branch.folds or v.size < 3:
        return None
    big = max(max(first.body_amplitudes.values()), 1e-300)
    far = [i for i in range(v.size) if abs(max(branch.cycles[i].body_amplitudes.values()) -
                                          big) > 0.05 * big]
    if not far:
        return None
    return branch.cycles[min(far, key=lambda i: abs(v[i] - w))]


#: starts of a retried solve, times the approximation's cycle: near a band edge its
#: amplitude is far below the exact one's, and Newton stalls from it (hammond1974_failed
#: at 210.45 rpm: equivalent linearisation 0.227 mm in x, the torus 0.401 mm; from 1.5
#: times the seed 40 iterations without convergence, from twice it 12 to converge)
RETRY_SCALES = (2.0, 3.0, 1.5)


@single_blas_thread
def harmonic_cycles(model, speed: float, *, harmonics=None, tol: float | None = 1e-3,
                    seeds=None, route: str | None = None, stability: bool = True,
                    cycles=None, solver: HarmonicSolver | None = None) -> HarmonicCycles:
    """Every harmonic-balance steady state of ``model`` at rotor speed ``speed``.

    Each seed (default: every cycle of
    :func:`~groundres.nonlinear.equivalent.equivalent_cycles` at this speed, or the
    precomputed ``cycles``) gives one solve (:func:`harmonic_cycle`); duplicates are
    merged. Where the approximation has a near miss instead (its fold just beyond this
    speed: :class:`~groundres.nonlinear.equivalent_results.EquivalentCycles`), the exact
    pair of that fold may reach this speed: the near miss seeds one solve, and the steady
    state it reaches is continued through its fold back to this speed for the other
    (:func:`_fold_partner`). Returns the distinct converged steady states by ascending
    amplitude and the failed solves. A ``solver`` of this model (and route) carries its
    equations and its equivalent model from one speed to the next. On the locked route
    (``route="locked"``), the rotor-locked steady states seeded by the rest state
    (:func:`~groundres.nonlinear.harmonic_locked.locked_cycles`; ``seeds`` and ``cycles``
    unused).
    """
    s = solver_for(model, route, solver)
    if s.route == LOCKED:           # seeded by the rest state, not by the approximation
        from .harmonic_locked import locked_cycles

        return locked_cycles(s.model, speed, harmonics=harmonics, tol=tol,
                             stability=stability, solver=s)
    w = check_real("speed", speed, 0.0, MAX_SPEED, low_open=True)
    if harmonics is not None:
        harmonics = harmonic_counts(harmonics, s.route)
    messages, near = (), ()
    if seeds is None:
        if cycles is None:
            from .equivalent import equivalent_cycles

            cycles = equivalent_cycles(s.equivalent_model, w)
        seeds, messages = tuple(cycles), tuple(getattr(cycles, "messages", ()))
        near = tuple(getattr(cycles, "near_misses", ()))
    found, failed = [], []

    def solve(seed, scale=1.0):
        return harmonic_cycle(s.model, w, seed, harmonics=harmonics, tol=tol,
                              stability=stability, solver=s, seed_scale=scale)

    def retried(seed):
        """The solve from ``seed``; where it fails from an approximation's cycle, again
        from larger starts (:data:`RETRY_SCALES`), the first that converges."""
        c = solve(seed)
        if c.success or isinstance(seed, HarmonicCycle):
            return c
        for scale in RETRY_SCALES:
            again = solve(seed, scale)
            if again.success:
                return again
        return c

    def new(c) -> bool:
        return c.success and not any(same_cycle(c, d) for d in found)

    for seed in seeds:
        c = retried(seed)
        if not c.success:
            failed.append(c)
        elif new(c):
            found.append(c)
    for seed in near:
        # no cycle of the approximation, its fold just beyond this speed: the exact fold
        # may lie past it, a pair of steady states here (a failure says nothing: these
        # are not cycles); the seed reaches one, the fold's continuation the other
        c = solve(seed)
        if new(c):
            found.append(c)
            partner = _fold_partner(s, c, harmonics)
            if partner is not None:
                c = solve(partner)
                if new(c):
                    found.append(c)
    found.sort(key=lambda c: max(c.body_amplitudes.values()))
    pair = {getattr(c, "stable", None) for c in seeds}
    if failed and not found and len(seeds) == 2 and pair == {False, True}:
        # the approximation's two cycles of one fold, neither reached: tongue1984 at omega~
        # 3.1 (its fold 3.06, the exact one 3.23)
        messages += (at_speed(s.model, w, "neither of the approximation's fold pair (its "
                              "stable and unstable cycle here) converged: the exact fold may "
                              "lie past this speed, leaving no cycle here (branches with "
                              "method 'hb' follows the exact one)"),)
    return HarmonicCycles(model=s.model, speed=w, cycles=tuple(found), failed=tuple(failed),
                          messages=messages)
