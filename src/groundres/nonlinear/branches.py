"""How do a model's limit cycles change with rotor speed: branches through their folds, and the jumps.

:func:`branches` traces every limit-cycle branch of any model over a speed range by the
method :func:`~groundres.nonlinear.limit_cycles.limit_cycles` would use there
(``method="auto"``): the paper's curve ``H(a~, omega~) = 0`` continued through its folds
(:mod:`groundres.nonlinear.polynomial_branches`) for a model of the paper's form,
equivalent linearisation continued in speed
(:mod:`groundres.nonlinear.equivalent_continuation`) otherwise. Every method gives the
same :class:`Branch` (arrays along the branch in arclength order, in the model's units)
and its :class:`Fold`\\ s; the jumps of the response (:mod:`groundres.nonlinear.jumps`,
Tongue 1984, Fig. 10) are found from them by one rule for every method.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel, as_model, model_range
from ..status import Items, Outcome, SpeedMessage, Status
from ..validation import check_bool, check_count, check_options, check_real, check_text
from .limit_cycles import METHODS, linear_note, methods_for

__all__ = ["Fold", "Branch", "Branches", "branches"]


@dataclass(frozen=True)
class Fold(Outcome):
    """A turning point in speed of a branch; ``index`` is its row in the branch.

    ``status``: ``CONVERGED`` when the fold was located, else ``FAILED``.
    """

    speed: float
    frequency: float
    amplitude: float
    index: int
    status: Status = Status.CONVERGED

    def to_dict(self) -> dict:
        return {"speed": self.speed, "frequency": self.frequency,
                "amplitude": self.amplitude, "index": self.index, "status": self.status.code}


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class Branch:
    """A connected run of limit cycles in arclength order, folds included.

    Attributes
    ----------
    speed, frequency : ndarray (k,)
        In the model's unit (rad/s, or omega~ and a~).
    amplitudes : dict
        Fuselage coordinate -> amplitude array (half peak-to-peak, m or rad; x~ scaled).
    lag_amplitude : ndarray (k,)
        The largest blade lag amplitude, rad (NaN where unknown).
    stable : ndarray of bool (k,)
    folds : tuple of Fold
    edges : tuple of float
        Speeds where the branch meets rest (zero amplitude: a linear neutral point).
    status, message
        Of the continuation.
    """

    speed: np.ndarray = field(repr=False)
    frequency: np.ndarray = field(repr=False)
    amplitudes: dict = field(repr=False)
    lag_amplitude: np.ndarray = field(repr=False)
    stable: np.ndarray = field(repr=False)
    folds: tuple = ()
    edges: tuple = ()
    status: Status = Status.SUCCESS
    message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def amplitude(self) -> np.ndarray:
        """The first fuselage coordinate's amplitude (x; the paper's X~ in scaled units)."""
        return next(iter(self.amplitudes.values()))

    @property
    def speed_span(self) -> tuple[float, float]:
        return float(self.speed.min()), float(self.speed.max())

    def to_dict(self) -> dict:
        return {"speed": self.speed.tolist(), "frequency": self.frequency.tolist(),
                "amplitudes": {k: v.tolist() for k, v in self.amplitudes.items()},
                "lag_amplitude_rad": [None if not np.isfinite(v) else float(v)
                                      for v in self.lag_amplitude],
                "stable": self.stable.tolist(), "folds": [f.to_dict() for f in self.folds],
                "edges": list(self.edges), "status": self.status.code,
                "message": self.message}


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class Branches(Items):
    """Every limit-cycle branch over ``speed_range`` and the jumps between them.

    ``jumps`` (:class:`~groundres.nonlinear.jumps.Jump`) lists every jump of the
    response: off a fold where stability changes, and up from rest at a subcritical
    band edge; ``jump_down`` and ``jump_up`` are Fig. 10's A -> B and C -> D (``jump_up``
    from rest where the band's upper edge is subcritical).
    ``status`` is ``FAILED`` when a continuation stopped early (``message`` says where).
    """

    items = "branches"                # the parts (status.Items)

    model: GroundModel = field(repr=False)
    speed_range: tuple
    method: str
    branches: tuple
    jumps: tuple = ()
    status: Status = Status.SUCCESS
    message: str = ""
    raw: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        # one convention for every method: the status's own message where nothing more is
        # said (the polynomial and harmonic-balance routes gave '', equivalent
        # linearisation 'success')
        if not self.message:
            object.__setattr__(self, "message", self.status.message)

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def folds(self) -> list:
        """Every fold, by speed."""
        return sorted((f for b in self.branches for f in b.folds), key=lambda f: f.speed)

    @property
    def jump_down(self):
        """The largest-amplitude jump down met with increasing speed (Fig. 10, A -> B)."""
        down = [j for j in self.jumps if j.kind == "down" and j.direction == "increasing"
                and j.from_amplitude > 0]
        return max(down, key=lambda j: j.from_amplitude) if down else None

    @property
    def jump_up(self):
        """The smallest-amplitude jump up met with decreasing speed: off a fold (Fig. 10,
        C -> D), or from rest at a subcritical band edge (``from_amplitude`` 0)."""
        up = [j for j in self.jumps if j.kind == "up" and j.direction == "decreasing"]
        return min(up, key=lambda j: j.from_amplitude) if up else None

    def to_dict(self) -> dict:
        return {"model": self.model.name, "method": self.method,
                "speed_range": list(self.speed_range),
                "branches": [b.to_dict() for b in self.branches],
                "jumps": [j.to_dict() for j in self.jumps], "status": self.status.code,
                "success": self.success, "message": self.message}


def branches(model, lo: float | None = None, hi: float | None = None, *, rpm=None,
             method: str = "auto",
             jumps: bool = True, **options) -> Branches:
    """Every limit-cycle branch of ``model`` on ``[lo, hi]``, through its folds, and the jumps.

    Parameters
    ----------
    model : GroundModel
        With one or more nonlinear elements.
    lo, hi : float, optional
        Speed range in the model's unit (default: ``model.speed_range``).
    rpm : (float, float), optional
        Instead of ``lo, hi``, the range in rpm (a model in SI units).
    method : {"auto", "polynomial", "hb", "el"}
        As :func:`~groundres.nonlinear.limit_cycles.limit_cycles`.
    jumps : bool
        Also find the jumps (:func:`groundres.nonlinear.jumps.find_jumps`; they cost a
        limit-cycle solve at each fold).
    **options
        Passed to the method's continuation (``n_seeds``, an integer >= 2; the arclength
        steps ``ds``, ``ds_max`` > 0; ...).
    """
    g = as_model(model)
    lo, hi = model_range(g, lo, hi, rpm)
    jumps = check_bool("jumps", jumps)
    options = _checked_steps(options)
    if not g.elements:
        raise ModelError(f"{g.name!r} has no nonlinear element: it has no limit-cycle branch")
    available = methods_for(g)
    check_text("method", method)
    method = available[0] if method == "auto" else method
    if method in METHODS and method not in available:     # limit_cycles' words for it
        raise ModelError(f"method {method!r} does not apply to {g.name!r}: the polynomial "
                         f"method needs the paper's form (fuselage in x only, identical "
                         f"blades, one gear damper in x); use one of {', '.join(available)}")
    if method not in available:
        raise ModelError(f"method must be 'auto' or one of {', '.join(available)} for "
                         f"{g.name!r}, got {method!r}")
    linear = linear_note(g)
    if linear is not None:          # a linear law: no isolated cycle, no branch (any method)
        return Branches(model=g, speed_range=(lo, hi), method=method, branches=(),
                        status=Status.NOT_ISOLATED, message=linear)
    build = {"polynomial": _polynomial, "hb": _harmonic, "el": _equivalent}[method]
    out = build(g, lo, hi, **options)
    if jumps:
        from .jumps import find_jumps

        out = Branches(model=g, speed_range=out.speed_range, method=out.method,
                       branches=out.branches, jumps=find_jumps(out), status=out.status,
                       message=out.message, raw=out.raw)
    return out


#: most seeding speeds of a branch diagram: each is a limit-cycle solve (about 0.5 s by
#: harmonic balance, so 1000 take minutes; the default is 3 to 12); n_seeds=1e9 hung
MAX_SEEDS = 1000


def _checked_steps(options: dict) -> dict:
    """The options every method's continuation takes, checked once whatever the method:
    ``n_seeds`` an integer in [2, :data:`MAX_SEEDS`] (seeding speeds over the range), the
    arclength steps ``ds`` and ``ds_max`` > 0 (a step <= 0 ran the continuation to a long
    FAILED message); None for a step is the method's own default (harmonic balance's and
    equivalent linearisation's took None on to a TypeError)."""
    out = dict(options)
    if "n_seeds" in out:
        out["n_seeds"] = check_count("n_seeds", out["n_seeds"], 2, MAX_SEEDS)
    for name in ("ds", "ds_max"):
        if name in out and out[name] is None:
            del out[name]
        elif name in out:
            out[name] = check_real(name, out[name], 0.0, low_open=True)
    return out


def _polynomial(g: GroundModel, lo, hi, **options) -> Branches:
    from .curve import curve_damping
    from .polynomial import _modes, lag_amplitude
    from .polynomial_branches import branch_diagram

    paper, sc = g.paper, g.scales
    check_options(options, branch_diagram, "branches (polynomial)",
                  skip=("model", "omega_range"))
    d = branch_diagram(paper, (lo / sc.speed, hi / sc.speed), **options)
    name = g.fuselage.names[0]
    out = []
    for b in d.branches:
        if paper.kappa is None:
            lag = np.full(b.omega.size, np.nan)
        else:
            c = curve_damping(b.frequency, b.omega, paper.nb, paper.epsilon, paper.nu0,
                              paper.pb0)
            lag = lag_amplitude(paper, _modes(paper, b.omega, b.frequency, b.amplitude, c))
        folds = tuple(Fold(speed=f.omega * sc.speed, frequency=f.frequency * sc.speed,
                           amplitude=f.amplitude / sc.length, index=f.index) for f in b.folds)
        # an end on X~ = 0 (a neutral point of the linear model) to round-off
        small = 1e-9 * max(float(np.max(b.amplitude)), 1e-300)
        edges = tuple(float(b.omega[k]) * sc.speed for k in (0, -1) if b.amplitude[k] <= small)
        out.append(Branch(speed=b.omega * sc.speed, frequency=b.frequency * sc.speed,
                          amplitudes={name: b.amplitude / sc.length}, lag_amplitude=lag,
                          stable=b.stable.copy(), folds=folds, edges=edges))
    return Branches(model=g, speed_range=(lo, hi), method="polynomial", branches=tuple(out),
                    status=d.status, message=d.message, raw=d)


def _equivalent(g: GroundModel, lo, hi, **options) -> Branches:
    from .equivalent_continuation import equivalent_branches

    check_options(options, equivalent_branches, "branches (el)", skip=("model", "lo", "hi"))
    d = equivalent_branches(g, lo, hi, **options)
    out = []
    for b in d.branches:
        first = next(iter(b.amplitudes))
        folds = tuple(Fold(speed=f.speed, frequency=f.frequency,
                           amplitude=float(b.amplitudes[first][f.index]), index=f.index,
                           status=f.status) for f in b.folds)
        out.append(Branch(speed=b.speed, frequency=b.frequency, amplitudes=dict(b.amplitudes),
                          lag_amplitude=b.lag_amplitude, stable=b.stable, folds=folds,
                          edges=b.edges, status=b.status, message=b.message))
    return Branches(model=g, speed_range=(lo, hi), method="el", branches=tuple(out),
                    status=d.status, message=d.message, raw=d)


#: harmonic counts of a branch (fixed along it): x and lag within 0.4 % of the converged
#: answer on hammond1974_failed (docs/nonlinear_elements.md)
BRANCH_HARMONICS = {"multiblade": (11,), "torus": (7, 5), "locked": (11,)}


#: lag amplitude (rad) at which a branch of a model in SI units ends (harmonic_branch's
#: ``max_lag``; the paper's scaled model keeps its branches through radians, as the paper)
MAX_LAG = math.pi / 2

#: where in an unstable band the continuation also starts when its centre has no cycle
#: (fractions of the band from its low edge)
BAND_SEEDS = (0.375, 0.625, 0.25, 0.75, 0.125, 0.875)


def _seed_speeds(lo, hi, n_seeds, bands):
    """Where the continuation starts: per unstable band its centre (a branch born at one
    edge and ending at the other passes there), and, where the centre has no cycle, the
    speeds :data:`BAND_SEEDS` inside it (a branch born at an edge that ends inside the
    band, where no cycle bounds the motion, does not reach the centre); and ``n_seeds``
    speeds over the range, with or without a band (a branch pair born at a
    fold where rest is stable: tongue1984's from omega~ 3.2 to 8 was missed over 0.5-8,
    whose band 0.98-1.64 took every seed). A list of ``(first, fallbacks)``."""
    seeds = [(0.5 * (b.low + b.high), [b.low + f * (b.high - b.low) for f in BAND_SEEDS])
             for b in bands]
    return seeds + [(float(w), []) for w in (np.linspace(lo, hi, n_seeds) if n_seeds else [])]


def _on(branch, cycle) -> bool:
    """Is ``cycle`` a point of ``branch`` (its speed inside, its amplitude within 1 %)?"""
    w, x = cycle.speed, max(cycle.body_amplitudes.values())
    sizes = np.array([max(c.body_amplitudes.values()) for c in branch.cycles])
    sp = branch.values
    for k in range(sp.size - 1):
        a, b = sp[k], sp[k + 1]
        if min(a, b) - 1e-12 <= w <= max(a, b) + 1e-12:
            t = 0.0 if b == a else (w - a) / (b - a)
            if abs(sizes[k] + t * (sizes[k + 1] - sizes[k]) - x) <= 0.01 * x:
                return True
    return False


def _harmonic(g: GroundModel, lo, hi, *, n_seeds: int = 3, **options) -> Branches:
    from ..linear.bands import unstable_bands
    from .harmonic_cycles import harmonic_cycles
    from .harmonic_branch import harmonic_branch
    from .harmonic_model import harmonic_route

    # model_at and value continue in a model parameter, not in the speed range asked
    check_options(options, harmonic_branch, "branches (hb)",
                  skip=("model", "start", "lo", "hi", "model_at", "value"), extra=("n_seeds",))
    h = BRANCH_HARMONICS[harmonic_route(g)]
    options = {"max_lag": MAX_LAG if g.units == "SI" else None} | options
    if options["max_lag"] is not None:      # it sorts the seeds too, before harmonic_branch
        options["max_lag"] = check_real("max_lag", options["max_lag"], 0.0, low_open=True)
    limit = math.inf if options["max_lag"] is None else options["max_lag"]
    bands = unstable_bands(g, lo, hi)
    traced, out, bad, points = [], [], [], []
    raised = _Raised(g)
    for first, fallbacks in _seed_speeds(lo, hi, n_seeds, bands):
        for i, w in enumerate([first] + fallbacks):
            found = harmonic_cycles(g, float(w), harmonics=h, tol=None).cycles
            for start in found:
                if any(_on(b, start) for b in traced) or start.lag_amplitude > limit:
                    continue            # traced, or outside the small-angle equations
                hb = harmonic_branch(g, start, lo, hi, **options)
                traced.append(hb)
                branch, final = _from_harmonic_branch(g, hb, bands, raised)
                out.append(branch)
                points.append(final)
                if not hb.success:
                    bad.append(hb.message)
            if i == 0 and found:
                break                   # the centre has cycles: its branches pass there
    # a branch traced one way only (``direction``) from a seed past another's start covers
    # it: hammond1974_hydraulic 240-280 rpm upwards gave 25.13-29.32 and 27.23-29.32 rad/s
    # (of two that cover each other, the later is kept: the pair order is strict)
    keep = [k for k, hb in enumerate(traced) if not any(
        (len(other.cycles), j) > (len(hb.cycles), k) and all(_on(other, c) for c in hb.cycles)
        for j, other in enumerate(traced))]
    out, points = [out[k] for k in keep], [points[k] for k in keep]
    for branch, final in _locked(g, bands, bad):
        out.append(branch)
        points.append(final)
    status = Status.FAILED if bad else Status.SUCCESS
    # raw: each branch's HarmonicBranch with the cycles it draws (the raised points', the
    # locked branches' too), from which the report's tables and check take their cycles
    return Branches(model=g, speed_range=(lo, hi), method="hb", branches=tuple(out),
                    status=status, message="; ".join(bad), raw=tuple(points))


#: how near (relative speed) a branch end that shrank onto rest must lie to a band edge to
#: be that edge: the continuation stops at a small amplitude short of the Hopf point
#: (hammond1974_hydraulic: 18.2906 against the edge 18.3211 rad/s, 0.17 %)
EDGE_SNAP = 0.01


def _locked(g: GroundModel, bands, bad) -> list:
    """The rotor-locked branch of each band whose rest state's critical Floquet multiplier
    is real at its centre (:func:`~groundres.nonlinear.harmonic_locked.locked_branch`:
    harmonic balance's torus has none there, and without it the band's edges read as jumps
    to a motion that grows where :func:`~groundres.nonlinear.limit_cycles.limit_cycles`
    finds a stable locked cycle); a band whose search finds none adds its reason to
    ``bad``. Each as ``(Branch, HarmonicBranch)``, the latter holding its cycles."""
    from .harmonic import HarmonicSolver
    from .harmonic_branch import HarmonicBranch
    from .harmonic_locked import locked_branch, rest_multiplier
    from .harmonic_model import LOCKED, TORUS, harmonic_route

    if harmonic_route(g) != TORUS:
        return []
    solver, out = None, []
    for b in bands:
        if solver is None:
            solver = HarmonicSolver(g, LOCKED)
        _, mu = rest_multiplier(solver.equivalent_model, 0.5 * (b.low + b.high))
        if mu is None or abs(mu) <= 1.0:
            continue
        cycles, message = locked_branch(g, b.low, b.high, solver=solver, multiplier=mu,
                                        harmonics=BRANCH_HARMONICS[LOCKED])
        if not cycles:
            bad.append(message)
            continue
        speed = np.array([c.speed for c in cycles])
        out.append((_branch_of(g, speed, cycles, [], bands, Status.SUCCESS, message,
                               edges=_locked_edges(b, speed, cycles)),
                    HarmonicBranch(model=g, parameter="speed", values=speed, cycles=cycles,
                                   status=Status.SUCCESS, message=message)))
    return out


def _locked_edges(band, speed, cycles) -> tuple:
    """The band edges a locked branch meets rest at: each end its continuation reached
    (the outermost of locked_branch's speeds, within 1 % of the band's width of the edge:
    0.4 % at 24 points) at an amplitude still falling towards it (below a quarter of the
    branch's largest; the square-root growth off the neutral point gives about 9 % there).
    The continuation's rule (an end below 5 % of the largest) missed one: tongue1984 with 2
    blades, its locked branch from 0.78145 omega~ (6 %) beside the band's 0.78058, read as
    a jump up to a motion that grows there."""
    size = np.array([max(c.body_amplitudes.values()) for c in cycles])
    reach = 0.01 * (band.high - band.low)
    return tuple(float(e) for e, k in ((band.low, 0), (band.high, -1))
                 if abs(speed[k] - e) <= reach and size[k] < 0.25 * size.max())


#: a branch point whose fixed count holds more than this of the fuselage's motion in its
#: outermost harmonics (:attr:`HarmonicCycle.truncation
#: <groundres.nonlinear.harmonic_results.HarmonicCycle.truncation>`) is solved again with
#: the count raised: every shipped example's branch stays below 1.5e-5; a 2-bladed rotor's
#: torus meeting a resonance of its two frequencies reached 6.7e-3, its (7, 5) amplitude a
#: 6 % spike in the report's branch
TRUNCATION = 1e-4


class _Raised:
    """Branch points solved again at raised harmonic counts where the branch's fixed one
    is short (:data:`TRUNCATION`), with one solver for the model."""

    def __init__(self, g):
        self.g, self.solver = g, None

    def __call__(self, cycles) -> tuple:
        """``(cycles, note)``: ``cycles`` with the short ones replaced by the raised count's
        answer from themselves (where it converges), and a note of the speeds."""
        from .harmonic import HarmonicSolver, harmonic_cycle

        out, redone, top = [], [], 0.0
        for c in cycles:
            short = c.truncation
            if short > TRUNCATION:
                if self.solver is None:
                    self.solver = HarmonicSolver(self.g, c.route)
                new = harmonic_cycle(self.g, c.speed, c, solver=self.solver)
                if new.success:
                    out.append(new)
                    redone.append(c.speed)
                    top = max(top, short)
                    continue
            out.append(c)
        if not redone:
            return tuple(out), ""
        note = SpeedMessage(
            f"{len(redone)} point(s) at {{lo:.6g}}-{{hi:.6g}} {{unit}} solved again with the "
            f"harmonic count raised: the branch's fixed {tuple(cycles[0].harmonics)} held up "
            f"to {100 * top:.2g} % of the fuselage's motion in its outermost harmonics there "
            f"(a resonance of the motion's frequencies)", self.g, lo=min(redone),
            hi=max(redone))
        return tuple(out), note


def _from_harmonic_branch(g, hb, bands=(), raised=None) -> tuple:
    """``(Branch, HarmonicBranch)`` of the continuation ``hb``: its short points solved
    again (``raised``), the second ``hb`` holding the cycles the first draws."""
    cycles, note = raised(hb.cycles) if raised is not None else (hb.cycles, "")
    message = "; ".join(m for m in (hb.message, note) if m)
    branch = _branch_of(g, np.asarray(hb.values, dtype=float), cycles, hb.folds, bands,
                        hb.status, message)
    return branch, dataclasses.replace(hb, cycles=tuple(cycles))


def _branch_of(g, speed, cyc, hb_folds, bands, status, message, edges=None) -> Branch:
    """A Branch of harmonic-balance cycles ``cyc`` at ``speed`` with the continuation's
    folds ``(value, cycle)``; ``edges`` where they are known (else the ends that shrank
    onto rest)."""
    names = g.fuselage.names
    amps = {n: np.array([c.body_amplitudes[n] for c in cyc]) for n in names}
    folds = []
    for value, c in hb_folds:
        k = int(np.argmin(np.abs(speed - value) + np.abs(np.array(
            [c2.frequency for c2 in cyc]) - c.frequency) / max(c.frequency, 1e-300)))
        folds.append(Fold(speed=float(value), frequency=float(c.frequency),
                          amplitude=float(c.body_amplitudes[names[0]]), index=k))
    size = np.array([max(c.body_amplitudes.values()) for c in cyc])
    # an end where the branch shrank onto rest: a Hopf point, the band edge it nears (the
    # linear neutral point, exact; the continuation stops at a small amplitude short of it)
    neutral = [e for b in bands for e in (b.low, b.high)]

    def edge(w):
        near = min(neutral, key=lambda e: abs(e - w), default=None)
        return float(near) if near is not None and abs(near - w) <= EDGE_SNAP * abs(w) \
            else float(w)

    if edges is None:
        edges = tuple(edge(speed[k]) for k in (0, -1) if size[k] < 0.05 * size.max())
    return Branch(speed=speed, frequency=np.array([c.frequency for c in cyc]), amplitudes=amps,
                  lag_amplitude=np.array([c.lag_amplitude for c in cyc]),
                  stable=np.array([c.stable for c in cyc]), folds=tuple(folds), edges=edges,
                  status=status, message=message)
