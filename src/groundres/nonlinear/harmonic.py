"""What are the exact steady states of a GroundModel at one rotor speed, periodic or
quasi-periodic, and are they stable? Harmonic balance.

The equations are those the time simulation integrates (linear blade kinematics, every
element's exact law: :mod:`groundres.nonlinear.harmonic_model`); their steady states are
truncated Fourier series, periodic in multiblade coordinates where
the simulation's multiblade route applies (identical blades n >= 3, velocity laws on the
fuselage), otherwise on the 2-torus ``(a t, W t)`` of the self-excited frequency a and the
rotor speed W, solved by harmonic balance with the alternating frequency-time method
(:mod:`groundres.numerics.harmonic_balance`; Krack & Gross 2019, Ch. 2-3).

**Seeds.** Each equivalent-linearisation cycle
(:func:`~groundres.nonlinear.equivalent.equivalent_cycles`) seeds one solve: its equivalent
linear model (the elements replaced by their equivalent coefficients) is neutral at its
frequency a, so its harmonic-balance operator at a has a null vector (the neutral mode with
all its azimuthal harmonics, :meth:`~groundres.numerics.harmonic_equations.HarmonicEquations.
linear_null_vector`), scaled to the cycle's fuselage amplitude. A previous
:class:`~groundres.nonlinear.harmonic_results.HarmonicCycle` (another speed, another
truncation) seeds by its coefficients.

**Harmonics.** Without ``harmonics`` the count starts at :data:`START` and is raised (by 4,
or by 2 in each angle on the torus) until every fuselage and blade amplitude changes by less
than ``tol`` relative (default 1e-3), each solve seeded by the last; the count, the last
change and the history are in the result.

**Rotor-locked steady states** (route ``"locked"``,
:mod:`groundres.nonlinear.harmonic_locked`): where the rest state's critical Floquet
multiplier is real, periodic in the azimuth alone, seeded by the rest state's mode.

**Stability.** Periodic (the multiblade and locked routes): the monodromy of the
variational equations over one period (eighth-order Runge-Kutta steps); quasi-periodic:
the normal multipliers of the torus's invariant curve of the once-per-revolution map (Jorba
2001), :mod:`groundres.numerics.hill`.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ModelError
from ..model.ground import as_model
from ..numerics.harmonic_balance import harmonic_balance
from ..numerics.harmonic_equations import HarmonicEquations
from ..numerics.hill import monodromy_multipliers, torus_multipliers
from ..validation import MAX_SPEED, check_real
from .harmonic_model import LOCKED, MULTIBLADE, TORUS, basis_for, ground_system, half_turn, \
    harmonic_route, modulation_order, signal_names
from .harmonic_results import HarmonicCycle, cycle_amplitudes
from ..numerics.threads import single_blas_thread

__all__ = ["START", "LARGEST", "HarmonicSolver", "harmonic_cycle", "solver_for"]

#: first harmonic count of each route, and the largest one the raising goes to
START = {MULTIBLADE: (7,), TORUS: (5, 3), LOCKED: (7,)}
LARGEST = {MULTIBLADE: (41,), TORUS: (15, 13), LOCKED: (41,)}


def harmonic_counts(harmonics, route: str | None = None) -> tuple:
    """``harmonics`` (an int, or a pair for a torus) as a tuple of ints, each at least 1
    (ModelError otherwise); with ``route``, of that route's length (one count on the
    multiblade route; two on the torus, or one, ``h``, for ``(h, h - 2)``) and at most its
    :data:`LARGEST` (``harmonics=10**6`` built a basis until memory ran out)."""
    try:
        values = np.atleast_1d(np.asarray(harmonics))
        h = tuple(int(x) for x in values)
    except (TypeError, ValueError, OverflowError):
        h = None
    if h is None or values.ndim != 1 or not 1 <= len(h) <= 2 or values.dtype == bool or \
            any(float(x) != v for x, v in zip(values, h)):
        raise ModelError(f"harmonics must be an integer count, or a pair (h1, h2) for a "
                         f"torus, got {harmonics!r}")
    if min(h) < 1:
        raise ModelError(f"harmonics must be at least 1, got {harmonics!r}")
    if route is None:
        return h
    if route == TORUS and len(h) == 1:      # the second two fewer, as START (the CLI's N)
        h = (h[0], max(h[0] - 2, 1))
    top = LARGEST[route]
    if route != TORUS and len(h) != 1:
        raise ModelError(f"harmonics must be one count on the {route} route (a periodic "
                         f"steady state), got {harmonics!r}")
    if any(v > t for v, t in zip(h, top)):         # h has the route's length here
        raise ModelError(f"harmonics must be at most {top if len(top) > 1 else top[0]} on "
                         f"the {route} route, got {harmonics!r}")
    return h


def _raised(route, h):
    return (h[0] + 2, h[1] + 2) if route == TORUS else (h[0] + 4,)


def revolutions(speed, omega) -> int:
    """The period in revolutions of a locked-route solution at rotor speed ``speed`` of base
    frequency ``omega[0]`` (= ``speed / s``)."""
    return max(1, int(round(float(speed) / float(np.atleast_1d(omega)[0]))))


class HarmonicSolver:
    """The harmonic-balance equations of one model on one route, kept per harmonic count
    (a sweep or a branch reuses them at every speed: they are polynomial in W)."""

    def __init__(self, model, route: str | None = None, *,
                 template: "HarmonicSolver | None" = None):
        """``template``: the solver of a model of the same form with other parameter
        values (a sample of an uncertainty study): its equations' structure is reused,
        only their matrices are computed for this model (bit-identical results)."""
        self.model = as_model(model)
        if not self.model.elements:
            raise ModelError("the model has no nonlinear element: no isolated steady state "
                             "(add a gear or lag damper law)")
        self.route = harmonic_route(self.model, route)
        self.names = signal_names(self.model, self.route)
        self._eqs, self._bases = {}, {}
        self._template = None
        if template is not None and template.route == self.route:
            self._template, self._bases = template, template._bases
        self._equivalent = None
        self._half_turn = half_turn(self.model, self.route)
        #: the fuselage's lowest modulation harmonic on a cyclic-symmetric rotor's torus
        #: (:func:`~groundres.nonlinear.harmonic_model.modulation_order`), or None
        self.modulation = modulation_order(self.model, self.route)

    def equations(self, harmonics, coefficients=None, revolutions: int = 1) -> HarmonicEquations:
        """The equations of ``harmonics``; on the half-turn's invariant subspace
        (:func:`~groundres.nonlinear.harmonic_model.half_turn`) when the start
        ``coefficients`` (every signal, this basis) lie in it; on the locked route, of a
        period of ``revolutions`` revolutions."""
        h = harmonic_counts(harmonics)
        basis = self.basis(h)
        sym = self._half_turn is not None and coefficients is not None and \
            self._half_turn.contains(basis, coefficients)
        key = (h, sym) if self.route != LOCKED else (h, sym, int(revolutions))
        if key not in self._eqs:
            system = ground_system(self.model, basis, self.route, sym, *key[2:])
            shared = self._template._eqs.get(key) if self._template else None
            self._eqs[key] = HarmonicEquations(system) if shared is None else \
                shared.rebound(system)
        return self._eqs[key]

    def basis(self, harmonics):
        """The route's basis of ``harmonics`` (kept: the equations of one count share it)."""
        h = harmonic_counts(harmonics)
        if h not in self._bases:
            self._bases[h] = basis_for(self.model, self.route, h)
        return self._bases[h]

    def omega(self, a, speed):
        """The base frequencies of a self-excited frequency ``a`` (on the locked route, ``a``
        is the known ``speed / s``)."""
        return np.array([a, speed]) if self.route == TORUS else np.array([a])

    # -- seeds -------------------------------------------------------------------
    def seed(self, source, speed, harmonics):
        """``(coefficients, frequencies)`` in the basis of ``harmonics`` from an
        equivalent-linearisation cycle or a HarmonicCycle (module docstring)."""
        basis = self.basis(harmonics)
        if isinstance(source, HarmonicCycle):
            if tuple(source.coordinates) != tuple(self.names):
                raise ModelError(f"a HarmonicCycle seed must have this route's coordinates "
                                 f"({', '.join(self.names)}), got ({', '.join(source.coordinates)}"
                                 f"): route {source.route!r} against {self.route!r}")
            if (source.route == LOCKED) != (self.route == LOCKED):
                # the torus and the locked route share their coordinates, not their bases:
                # a locked seed went onto the torus as zeros (a singular Jacobian at once)
                raise ModelError(
                    f"a HarmonicCycle of route {source.route!r} does not seed the "
                    f"{self.route!r} route: a rotor-locked steady state has no frequency of "
                    f"its own beside the rotor's, a torus has one"
                    + ("; give route='locked' to follow it" if source.route == LOCKED else
                       "; the locked route is seeded by a locked cycle or by the rest "
                       "state's mode (harmonic_locked.locked_cycles)"))
            a = source.frequencies[0] if self.route != LOCKED else \
                speed / revolutions(source.speed, source.frequencies)
            return source.basis.transfer(source.coefficients, basis), self.omega(a, speed)
        if self.route == LOCKED:
            raise ModelError("the locked route is seeded by the rest state's real Floquet "
                             "mode (harmonic_locked.locked_cycles) or by a locked "
                             f"HarmonicCycle, not by {type(source).__name__}")
        if getattr(source, "unknowns", None) is None:
            raise ModelError(f"seed must be an EquivalentCycle or a HarmonicCycle, got "
                             f"{type(source).__name__}")
        unit = (1, 0) if self.route == TORUS else (1,)
        h = int(np.flatnonzero(np.all(basis.harmonics == unit, axis=1))[0])
        x, _ = self.equations(harmonics).linear_null_vector(
            self.omega(source.frequency, speed), speed, h,
            extra=self.equivalent_terms(source.unknowns))
        m = self.model.n_body
        lo, hi = basis.extremes(x[:m])
        j = int(np.argmax(hi - lo))
        target = source.body_amplitudes[self.model.fuselage.names[j]]
        return x * (2.0 * target / max(hi[j] - lo[j], 1e-300)), \
            self.omega(source.frequency, speed)

    @property
    def equivalent_model(self):
        """The model's equivalent linearisation (the seeds' source), built once."""
        from .equivalent_model import EquivalentModel

        if self._equivalent is None:
            self._equivalent = EquivalentModel(self.model)
        return self._equivalent

    def equivalent_terms(self, unknowns):
        """Each element group's equivalent stiffness and damping (the equivalent model's
        ``unknowns``) as (n, n) matrices on the route's signals (added to ``P_0`` and
        ``P_1``: the equivalent linear model)."""
        em = self.equivalent_model
        n, m = len(self.names), self.model.n_body
        extra = [np.zeros((n, n)), np.zeros((n, n))]          # stiffness, damping
        for grp, (k, c) in zip(em.groups, em.split_unknowns(np.asarray(unknowns))):
            if grp.vector is not None:
                b = np.zeros(n)
                b[:m] = grp.vector
                extra[0] += k * np.outer(b, b)
                extra[1] += c * np.outer(b, b)
            for blade in grp.blades:
                extra[0][m + blade, m + blade] += k
                extra[1][m + blade, m + blade] += c
        return extra

    # -- one solve, the raising, the result ------------------------------------------
    def solve(self, speed, harmonics, x0, omega0, tol=1e-8):
        """Newton from ``x0``, ``omega0``: the self-excited frequency free with its phase
        condition, or on the locked route every frequency known (the parameter is the base
        frequency ``speed / s``, :func:`~groundres.nonlinear.harmonic_model.ground_system`)."""
        if self.route == LOCKED:
            eq = self.equations(harmonics, x0, revolutions(speed, omega0))
            return harmonic_balance(eq.system, x0, omega0, free=(), parameter=omega0[0],
                                    tol=tol, equations=eq)
        eq = self.equations(harmonics, x0)
        return harmonic_balance(eq.system, x0, omega0, free=(0,), parameter=speed, tol=tol,
                                equations=eq)

    def converge(self, speed, start, x0, omega0, tol):
        """Solve at ``start`` and raise the count until the amplitudes settle, and on a
        cyclic-symmetric rotor's torus at least until the basis holds the fuselage's
        modulation (:attr:`modulation`): below it the amplitudes cannot show it missing."""
        h = harmonic_counts(start)
        sol = self.solve(speed, h, x0, omega0)
        history = [(h, self.amplitudes(sol))] if sol.success else []
        change = math.nan
        reach = self.modulation is not None and self.modulation <= LARGEST[self.route][1]
        while sol.success and tol is not None and (_change_above(change, tol) or
                                                   (reach and self.short_of_modulation(h))):
            nxt = _raised(self.route, h)
            if any(a > b for a, b in zip(nxt, LARGEST[self.route])):
                break
            x1 = sol.basis.transfer(sol.coefficients, self.basis(nxt))
            new = self.solve(speed, nxt, x1, sol.frequencies)
            if not new.success:
                break
            amps = self.amplitudes(new)
            change = _relative_change(history[-1][1], amps)
            history.append((nxt, amps))
            h, sol = nxt, new
        return sol, h, change, history

    def amplitudes(self, solution):
        """:func:`~groundres.nonlinear.harmonic_results.cycle_amplitudes` of ``solution``."""
        return cycle_amplitudes(self.model, self.route, solution, self.modulation)

    def short_of_modulation(self, harmonics) -> bool:
        """The basis of ``harmonics`` cannot hold the fuselage's modulation."""
        return self.modulation is not None and harmonic_counts(harmonics)[1] < self.modulation

    def modulation_note(self, harmonics) -> str:
        """What a solution at ``harmonics`` short of the modulation cannot tell."""
        return (f"the fuselage's modulation (rotor harmonic {self.modulation} of this "
                f"{self.model.n_blades}-bladed rotor) is beyond harmonics {tuple(harmonics)}: "
                f"quasi_periodic cannot be told, the amplitudes are those of the fuselage's "
                f"periodic part")

    def cycle(self, speed, solution, harmonics, change, history, tol, stability=True,
              seed=None, amplitudes=None) -> HarmonicCycle:
        """The HarmonicCycle of ``solution``; its amplitudes from the last ``history`` entry
        of these ``harmonics``, or ``amplitudes`` (:func:`cycle_amplitudes`), when known."""
        if amplitudes is None:
            amplitudes = history[-1][1] if history and \
                tuple(history[-1][0]) == tuple(harmonics) else \
                self.amplitudes(solution)
        body, hub, lag, quasi = amplitudes
        stable, top, period, mult = False, math.nan, math.nan, np.zeros(0, complex)
        if stability and solution.success:
            res = _multipliers(self.route, solution, harmonics)
            stable, top, period, mult = res.stable, res.max_modulus, res.period, \
                res.multipliers
        converged = bool(tol is not None and math.isfinite(change) and change < tol)
        message = solution.message
        if solution.success and tol is not None and not converged:
            message = (f"the amplitudes still changed by {change:.2g} (relative) at "
                       f"harmonics {harmonics}" if math.isfinite(change) else
                       f"the harmonic count was not raised past {harmonics}")
        if solution.success and tol is not None and self.short_of_modulation(harmonics):
            message = f"{message}; {self.modulation_note(harmonics)}"
        return HarmonicCycle(
            model=self.model, speed=float(speed), frequency=self._frequency(solution),
            frequencies=solution.frequencies.copy(), body_amplitudes=body, hub_amplitudes=hub,
            lag_amplitudes=lag, stable=bool(stable), max_multiplier=float(top),
            stability_period=float(period), multipliers=mult, quasi_periodic=quasi,
            harmonics=tuple(harmonics), harmonics_converged=converged,
            harmonic_change=float(change),
            history=tuple((hh, max(a[0].values()), float(np.max(a[2]))) for hh, a in history),
            route=self.route, coordinates=self.names, coefficients=solution.coefficients,
            basis=solution.basis, status=solution.status, message=message,
            residual=solution.residual, iterations=solution.iterations, seed=seed)

    def _frequency(self, solution) -> float:
        """Fixed-frame fundamental: ``|a + j W|`` for the fuselage's strongest (1, j)."""
        a = float(solution.frequencies[0])
        if self.route != TORUS:
            return abs(a)
        b, x = solution.basis, solution.coefficients[:self.model.n_body]
        m, kk = int(b.mean), b.n_harmonics
        first = np.flatnonzero(b.harmonics[:, 0] == 1)
        energy = (x[:, m + first] ** 2 + x[:, m + kk + first] ** 2).sum(axis=0)
        j = int(b.harmonics[first[int(np.argmax(energy))], 1])
        return abs(a + j * float(solution.frequencies[1]))


#: a torus's trivial multiplier farther than this from the unit circle: the central
#: selection missed it (an eigenproblem error is ~1e-3 at most on the shipped branches); on
#: the return branch past the 240.16 rpm fold of a failed blade with quadratic lag dampers on
#: the others (54 and 56 deg of lag) H = 7 took two heavily damped eigenpairs for central
#: and left out the pair near 1, trivial 0.42 and a verdict 'stable' between 'unstable'
#: neighbours; H = 5 keeps the pair (trivial 1.0008, unstable)
_TRIVIAL_ERROR = 1e-2


def _multipliers(route, solution, harmonics):
    """The multipliers of ``solution``: the monodromy's (periodic; within 1e-4 of shooting's
    on the shipped examples, tests/nonlinear/test_harmonic.py; Hill's method with 7
    harmonics was within 5e-4 and cost 2.5 times as much) or the invariant curve's with up to
    7 harmonics (torus).

    An unstable torus, or one whose trivial multiplier lies off the unit circle by more than
    :data:`_TRIVIAL_ERROR`, is checked with two harmonics fewer, and the truncation whose
    trivial multiplier lies nearer the unit circle (the eigenproblem's own error: it is 1
    exactly) is kept. A truncated curve eigenproblem can put a spurious pair among the central
    eigenvalues: on hammond1974_failed's branch at 309.93 rpm, H = 7 gave 1.0035 and 1.0029
    (trivial 1.00071) between neighbours of 0.9944 and 0.9951, H = 5 gave 0.9955 (trivial
    0.99996)."""
    if route != TORUS:
        return monodromy_multipliers(solution)
    n = min(int(harmonics[0]), 7)

    def error(r):
        return abs(abs(r.trivial) - 1.0) if np.isfinite(r.trivial) else math.inf

    res = torus_multipliers(solution, n_harmonics=n)
    if n < 3 or (res.stable and error(res) < _TRIVIAL_ERROR):
        return res
    alt = torus_multipliers(solution, n_harmonics=n - 2)
    return alt if error(alt) < error(res) else res


def _change_above(change, tol) -> bool:
    """Still raising: no change measured yet, or the last one at or above ``tol``."""
    return not math.isfinite(change) or change >= tol


def _relative_change(old, new) -> float:
    """Largest relative change of the fuselage and blade amplitudes (each relative to
    itself, with a floor of 1e-3 of the largest of its kind)."""
    out = 0.0
    for a, b in ((np.array(list(old[0].values())), np.array(list(new[0].values()))),
                 (np.asarray(old[2]), np.asarray(new[2]))):
        floor = 1e-3 * max(float(np.max(np.abs(b), initial=0.0)), 1e-300)
        out = max(out, float(np.max(np.abs(b - a) / np.maximum(np.abs(b), floor),
                                    initial=0.0)))
    return out


def solver_for(model, route, solver) -> HarmonicSolver:
    """``solver`` checked to be a HarmonicSolver of ``model``, or a new one on ``route``."""
    if solver is None:
        return HarmonicSolver(model, route)
    if not isinstance(solver, HarmonicSolver):
        raise ModelError(f"solver must be a HarmonicSolver of this model (its equations are "
                         f"the model's), got {type(solver).__name__} {solver!r}"[:200])
    if solver.model is not as_model(model):
        raise ModelError(f"solver must be a HarmonicSolver of this model (its equations are "
                         f"the model's), got the solver of another model object "
                         f"({solver.model.name!r}): build it from this one")
    return solver


def _start(solver, harmonics, seed):
    if harmonics is not None:
        return harmonic_counts(harmonics, solver.route)
    if isinstance(seed, HarmonicCycle) and seed.route == solver.route:
        return tuple(seed.harmonics)
    return START[solver.route]


@single_blas_thread
def harmonic_cycle(model, speed: float, seed, *, harmonics=None, tol: float | None = 1e-3,
                   route: str | None = None, stability: bool = True,
                   solver: HarmonicSolver | None = None,
                   seed_scale: float = 1.0) -> HarmonicCycle:
    """One harmonic-balance steady state from one seed.

    Parameters
    ----------
    model : GroundModel or Rotorcraft
    speed : float
        Rotor speed (rad/s for an SI model, omega~ for a scaled one).
    seed : EquivalentCycle or HarmonicCycle
    harmonics : int or (int, int), optional
        The (first) harmonic count; default :data:`START` (or the seed's own).
    tol : float or None
        Relative amplitude tolerance of the raising; None: solve at ``harmonics`` only.
    route : {"multiblade", "torus", "locked"}, optional
        Default: multiblade where it holds (module docstring).
    stability : bool
        Compute the multipliers (monodromy / invariant curve).
    seed_scale : float
        The start is the seed's motion times this (:func:`~groundres.nonlinear.
        harmonic_cycles.harmonic_cycles` retries a failed solve from larger starts).
    """
    s = solver_for(model, route, solver)
    w = check_real("speed", speed, 0.0, MAX_SPEED, low_open=True)
    if tol is not None:
        tol = check_real("tol", tol, 0.0, 1.0, low_open=True)
    h = _start(s, harmonics, seed)
    x0, om0 = s.seed(seed, w, h)
    x0 = x0 * check_real("seed_scale", seed_scale, 0.0, 1e6, low_open=True)
    sol, h, change, history = s.converge(w, h, x0, om0, tol)
    return s.cycle(w, sol, h, change, history, tol, stability, seed)
