"""Which limit cycles does a model have at a rotor speed, how large are they, are they stable?

One question for every model, :func:`limit_cycles`, answered by one of three methods,
chosen from the model (``method="auto"``) and recorded in the result:

``"polynomial"``
    The paper's describing function (Tongue 1984, Eqs. 22-28) with every cycle found at
    once as the positive roots of a polynomial in the frequency
    (:mod:`groundres.nonlinear.polynomial`): thousands of speeds in milliseconds. It
    needs the paper's form (:attr:`GroundModel.paper <groundres.model.ground.GroundModel.paper>`,
    identical blades, n >= 3). The default there.
``"el"``
    Equivalent linearisation of every nonlinear element (:mod:`groundres.nonlinear.equivalent`):
    any model, one harmonic of one mode; seconds a speed.
``"hb"``
    Harmonic balance of the exact equations (:mod:`groundres.nonlinear.harmonic`):
    periodic and quasi-periodic steady states, exact to the harmonic count (raised until
    the amplitudes settle), each seeded by an equivalent-linearisation cycle, with its
    stability (the monodromy's multipliers, or the torus's invariant curve's); where the
    rest state's critical Floquet multiplier is real and no stable cycle was found, the
    rotor-locked periodic steady state (:mod:`groundres.nonlinear.harmonic_locked`, route
    ``"locked"``). The default for a model without the paper's form.

Every method gives :class:`LimitCycle` objects with the same fields, in the model's
units: speed and frequency (rad/s, or omega~ and a~ in the paper's scaled units), the
half peak-to-peak amplitude of each fuselage coordinate and of the hub (m, rad; x~ in
scaled units), each blade's lag amplitude (rad) and the stability. Where the paper's
method agrees with equivalent linearisation (the paper's model, where the element sees
one frequency) both give the same cycles (``tests/nonlinear/test_limit_cycles.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from numbers import Integral

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel, as_model, model_speeds
from ..status import Items, Status, at_speed
from ..validation import check_options, check_text

__all__ = ["SteadyAmplitudes", "LimitCycle", "LimitCycles", "limit_cycles", "METHODS",
           "methods_for", "polynomial_mode", "from_harmonic", "given_cycles", "linear_note",
           "speed_index"]

#: the methods, in the order ``"auto"`` prefers them
METHODS = ("polynomial", "hb", "el")


class SteadyAmplitudes:
    """Mixin for a steady motion (a limit cycle, a periodic orbit, a simulation's settled
    state) whose dataclass declares ``amplitudes`` (fuselage coordinate -> amplitude) and
    ``lag_amplitudes`` (per blade, rad): the two amplitudes every report quotes."""

    __slots__ = ()

    @property
    def amplitude(self) -> float:
        """The amplitude of the first fuselage coordinate (x): the paper's X~ in scaled
        units, metres for a helicopter."""
        return float(next(iter(self.amplitudes.values())))

    @property
    def lag_amplitude(self) -> float:
        """The largest blade lag amplitude, rad (NaN when unknown)."""
        lag = np.asarray(self.lag_amplitudes, dtype=float)
        return float(np.max(lag)) if lag.size and np.all(np.isfinite(lag)) else math.nan


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class LimitCycle(SteadyAmplitudes):
    """One limit cycle (a periodic or quasi-periodic steady state) at one rotor speed.

    Attributes
    ----------
    speed, frequency : float
        Rotor speed and the fixed-frame fundamental frequency of the motion, in the
        model's unit (rad/s; omega~ and a~ in the paper's scaled units).
    amplitudes : dict
        Fuselage coordinate -> half peak-to-peak amplitude (m or rad; scaled x~).
    hub_amplitudes : (float, float)
        Of the hub's x and y motion.
    lag_amplitudes : ndarray (n,)
        Each blade's lag amplitude, rad (NaN when the model cannot tell: the paper's
        scaled model without its blade scale kappa).
    stable : bool
    method : str
        ``"polynomial"``, ``"el"`` or ``"hb"``.
    quasi_periodic : bool
        The motion is quasi-periodic (a torus with the rotor speed), not periodic.
    mode : ndarray of complex or None
        For a periodic cycle, the complex amplitudes of the multiblade coordinates
        (:attr:`~groundres.model.ground.GroundModel.coordinate_names`): ``q(t) =
        Re(mode e^{i frequency t})`` to first harmonic; None otherwise.
    state : ndarray or None
        The individual-blade state ``(q, zeta, q', zeta')`` at t = 0 (blade 1 at azimuth 0),
        a start of :func:`~groundres.timedomain.simulate.simulate`: harmonic balance's on
        the cycle itself; equivalent linearisation's, for blades that differ, its Floquet
        mode's (on or just outside the approximate cycle); None otherwise.
    details : dict
        The method's own numbers (the polynomial method's ``c_total`` and
        ``growth_slope``, equivalent linearisation's coefficients, ...).
    """

    speed: float
    frequency: float
    amplitudes: dict
    hub_amplitudes: tuple
    lag_amplitudes: np.ndarray = field(repr=False)
    stable: bool
    method: str
    quasi_periodic: bool = False
    mode: np.ndarray | None = field(default=None, repr=False)
    state: np.ndarray | None = field(default=None, repr=False)
    details: dict = field(default_factory=dict, repr=False)

    def to_dict(self) -> dict:
        return {"speed": self.speed, "frequency": self.frequency,
                "amplitudes": dict(self.amplitudes), "hub_amplitudes": list(self.hub_amplitudes),
                "lag_amplitudes_rad": _floats(self.lag_amplitudes),
                "lag_amplitude_rad": _float(self.lag_amplitude), "stable": bool(self.stable),
                "method": self.method, "quasi_periodic": bool(self.quasi_periodic),
                "details": {k: v for k, v in self.details.items() if _plain(v)}}


def speed_index(speeds, i) -> int:
    """``i`` as the index of a speed of ``speeds`` (0 .. N-1), the argument of a result's
    ``at``: ModelError otherwise (a bool, a float, one out of range)."""
    n = np.size(speeds)
    if isinstance(i, bool) or not isinstance(i, Integral) or not 0 <= i < n:
        raise ModelError(f"at takes the index of a speed in .speeds, 0..{n - 1}, got "
                         f"{i!r}"[:200])
    return int(i)


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class LimitCycles(Items):
    """Every limit cycle found at one or more rotor speeds, by speed then amplitude.

    ``cycles`` holds them all (each with its ``speed``); :meth:`at` gives those at one
    speed, by its index in ``speeds``; ``counts`` how many there are at each. ``status``
    is ``SUCCESS`` (also when there is no cycle: an answer), ``NOT_ISOLATED`` where the
    cycles cannot be isolated (a law whose equivalent damping is constant makes the model
    linear) and ``FAILED`` where a solve failed; ``messages`` say where.
    """

    items = "cycles"                # the parts (status.Items)

    model: GroundModel = field(repr=False)
    speeds: np.ndarray
    cycles: tuple
    method: str
    messages: tuple = ()
    status: Status = Status.SUCCESS


    @property
    def speed(self) -> float:
        """The speed, when there is one (ModelError otherwise)."""
        if self.speeds.size != 1:
            raise ModelError(f"these limit cycles are at {self.speeds.size} speeds; use "
                             f"speeds, or at(i) for one of them")
        return float(self.speeds[0])

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def message(self) -> str:
        return "; ".join(self.messages) if self.messages else self.status.message

    @property
    def counts(self) -> np.ndarray:
        index = {float(w): i for i, w in enumerate(self.speeds)}
        out = np.zeros(self.speeds.size, dtype=int)
        for c in self.cycles:
            out[index[c.speed]] += 1
        return out

    def at(self, i: int) -> "LimitCycles":
        """The cycles at ``speeds[i]``, ``i`` the index of a speed (0 .. N-1)."""
        i = speed_index(self.speeds, i)
        w = float(self.speeds[i])
        # the notes of this speed and those of none (at(1) of speeds 1.2, 2.0 said "at 1.2
        # omega~: 1 cycle(s) swing a blade by up to 32.1 deg" of the cycles at 2.0)
        notes = tuple(m for m in self.messages if _note_speed(m) in (None, w))
        return LimitCycles(model=self.model, speeds=self.speeds[i:i + 1],
                           cycles=tuple(c for c in self.cycles if c.speed == w),
                           method=self.method, messages=notes, status=self.status)

    def to_dict(self) -> dict:
        return {"model": self.model.name, "method": self.method, "speeds": self.speeds.tolist(),
                "counts": self.counts.tolist(), "cycles": [c.to_dict() for c in self.cycles],
                "status": self.status.code, "success": self.success, "messages": list(self.messages)}


def _note_speed(message) -> float | None:
    """The speed a message is about (a :class:`~groundres.status.SpeedMessage` of
    :func:`~groundres.status.at_speed`), or None for a message of no one speed."""
    speed = getattr(message, "speeds", {}).get("at")
    return None if speed is None else float(speed)


def given_cycles(cycles, model: GroundModel, speeds) -> LimitCycles:
    """``cycles``, a caller's precomputed :class:`LimitCycles` (the ``cycles=`` of compare and
    periodic_orbits), checked to be of ``model`` (the same object, or one of the same
    parameters) at ``speeds`` (each to 1e-9 relative): ModelError otherwise, as cycles of
    another model or speed would be answered as this one's."""
    if not isinstance(cycles, LimitCycles):
        raise ModelError(f"cycles must be a LimitCycles (the result of limit_cycles), got "
                         f"{type(cycles).__name__} {cycles!r}"[:200])
    if cycles.model is not model and cycles.model.to_dict() != model.to_dict():
        raise ModelError(f"cycles are of another model, {cycles.model.name!r} (not "
                         f"{model.name!r}, or with other parameters): compute them with "
                         f"limit_cycles on this model")
    w = np.asarray(speeds, dtype=float)
    if cycles.speeds.shape != w.shape or not np.allclose(cycles.speeds, w, rtol=1e-9, atol=0):
        have, want = (", ".join(f"{x:.6g}" for x in v[:5]) for v in (cycles.speeds, w))
        raise ModelError(f"cycles are at {have} {model.speed_unit}, not at the speeds asked "
                         f"({want} {model.speed_unit}): compute them at these speeds")
    return cycles


def methods_for(model) -> tuple:
    """The methods of :func:`limit_cycles` that apply to ``model``, preferred first."""
    g = as_model(model)
    out = []
    paper = g.paper
    # the paper's describing function takes a velocity law (an elastomer's force, of
    # displacement too, stopped every speed with "use force_xv(x, v)")
    if paper is not None and paper.is_isotropic and paper.n_blades >= 3 and \
            paper.damper.velocity_only:
        out.append("polynomial")
    if g.elements:
        out += ["hb", "el"]
    return tuple(out)


def limit_cycles(model, speed=None, *, rpm=None, method: str = "auto", **options) -> LimitCycles:
    """Every limit cycle of ``model`` at rotor speed ``speed``, stable and unstable.

    Parameters
    ----------
    model : GroundModel
        Any model with at least one nonlinear element (a PaperForm is accepted too).
    speed : float or array_like
        Rotor speed(s) in the model's unit (rad/s; omega~ for the paper's scaled units).
    rpm : float or array_like, optional
        Instead of ``speed``, for a model in SI units.
    method : {"auto", "polynomial", "hb", "el"}
        ``"auto"``: the paper's polynomial enumeration where the model has the paper's
        form, else harmonic balance (module docstring).
    **options
        Passed to the method (``n_scan`` for ``"el"``; ``harmonics``, ``tol``, ``route`` and
        ``solver``, a :class:`~groundres.nonlinear.harmonic.HarmonicSolver` of this model
        that keeps its equations from one call to the next, for ``"hb"``).

    Returns
    -------
    LimitCycles
    """
    g = as_model(model)
    if not g.elements:
        raise ModelError(f"{g.name!r} has no nonlinear element: it has no limit cycle to find "
                         f"(add a nonlinear damper, e.g. hydraulic_coefficient_N_s2_per_m2 or "
                         f"an [[element]] table)")
    available = methods_for(g)
    check_text("method", method)
    if method == "auto":
        method = available[0]
    if method not in METHODS:
        raise ModelError(f"method must be 'auto' or one of {', '.join(METHODS)}, got {method!r}")
    if method not in available:
        raise ModelError(f"method {method!r} does not apply to {g.name!r}: the polynomial "
                         f"method needs the paper's form (fuselage in x only, identical "
                         f"blades, one gear damper in x); use one of {', '.join(available)}")
    _check_method_options(method, options)       # a misspelt speed= too, before the speed
    speeds = model_speeds(g, speed, rpm, distinct=True)
    if method == "polynomial":
        return _polynomial(g, speeds)
    linear = linear_note(g)
    if linear is not None:          # every method: no isolated cycle to find
        return LimitCycles(model=g, speeds=speeds, cycles=(), method=method,
                           messages=(linear,), status=Status.NOT_ISOLATED)
    if method == "hb":
        return _harmonic(g, speeds, **options)
    return _equivalent(g, speeds, **options)


def linear_note(model) -> str | None:
    """Why ``model``'s limit cycles are not isolated, where every nonlinear element's law has
    an equivalent damping that does not depend on the amplitude (a linear law: the model is
    linear, its neutral modes of any size), else None."""
    laws = [e.law for e in as_model(model).elements]
    if not laws or any(law.constant_damping is None for law in laws):
        return None
    what = "a damper with constant c_eq makes" if len(laws) == 1 else \
        "dampers with constant c_eq make"
    return f"{what} the system linear: no isolated limit cycles (neutral modes only)"


def _check_method_options(method: str, options: dict) -> None:
    """The ``**options`` of :func:`limit_cycles` must be the method's (a ModelError naming
    the unknown ones and the method's own)."""
    if method == "polynomial":
        check_options(options, _polynomial, "limit_cycles (polynomial)", skip=("g", "speeds"))
    elif method == "hb":
        from .harmonic_cycles import harmonic_cycles

        check_options(options, harmonic_cycles, "limit_cycles (hb)", skip=("model", "speed"))
    else:
        from .equivalent import equivalent_cycles

        check_options(options, equivalent_cycles, "limit_cycles (el)", skip=("model", "speed"))


# -- the paper's polynomial ---------------------------------------------------------------
def polynomial_mode(model: GroundModel, paper_mode) -> np.ndarray:
    """The paper's complex amplitudes ``(x~, eta~, phi~)`` as the model's multiblade
    coordinates (``x = x~ / gamma``, ``zeta_1c = 2 phi~ / (n kappa)``, ``zeta_1s = 2 eta~ /
    (n kappa)``, :meth:`GroundModel.from_paper <groundres.model.ground.GroundModel.from_paper>`),
    shape ``paper_mode.shape[:-1] + (1 + n,)``."""
    paper = model.paper
    n = model.n_blades
    kappa = 1.0 if paper.kappa is None else paper.kappa
    m = np.asarray(paper_mode, dtype=complex)
    out = np.zeros(m.shape[:-1] + (1 + n,), dtype=complex)
    out[..., 0] = m[..., 0] / model.scales.length
    out[..., 2] = m[..., 2] * 2.0 / (n * kappa)
    out[..., 3] = m[..., 1] * 2.0 / (n * kappa)
    return out


def _polynomial(g: GroundModel, speeds) -> LimitCycles:
    from .polynomial import lag_amplitude, polynomial_response

    paper, sc = g.paper, g.scales
    resp = polynomial_response(paper, speeds / sc.speed)
    n = g.n_blades
    if paper.kappa is None:
        lag = np.full(resp.omega.size, math.nan)
    else:
        lag = lag_amplitude(paper, resp.mode)
    modes = polynomial_mode(g, resp.mode)
    name = g.fuselage.names[0]
    cycles = []
    for k in range(resp.omega.size):
        x = float(resp.amplitude[k]) / sc.length
        cycles.append(LimitCycle(
            speed=float(speeds[resp.speed_index[k]]), frequency=float(resp.frequency[k]) * sc.speed,
            amplitudes={name: x}, hub_amplitudes=(x, 0.0), lag_amplitudes=np.full(n, lag[k]),
            stable=bool(resp.stable[k]), method="polynomial", mode=modes[k],
            details={"omega": float(resp.omega[k]), "frequency_scaled": float(resp.frequency[k]),
                     "amplitude_scaled": float(resp.amplitude[k]),
                     "c_total": float(resp.c_total[k]),
                     "growth_slope": float(resp.growth_slope[k])}))
    notes = [m for w in speeds for m in _large_lag(
        g, float(w), [c for c in cycles if c.speed == float(w)])]
    return LimitCycles(model=g, speeds=speeds, cycles=tuple(cycles), method="polynomial",
                       messages=tuple(resp.messages) + tuple(notes), status=resp.status)


# -- equivalent linearisation --------------------------------------------------------------
def _equivalent(g: GroundModel, speeds, **options) -> LimitCycles:
    from .equivalent import equivalent_cycles
    from .equivalent_model import EquivalentModel

    em = EquivalentModel(g)
    cycles, messages, ok = [], [], True
    for w in speeds:
        res = equivalent_cycles(em, float(w), **options)
        found = [_from_equivalent(g, c, float(w)) for c in res.cycles]
        cycles += found
        notes, locked = _unbounded(em, float(w), found)
        messages += list(res.messages) + notes + _large_lag(g, float(w), found)
        bad = [c.status.code for c in res.cycles if not c.status.success]
        if bad:                     # FAILED says where
            messages.append(at_speed(g, float(w), f"{len(bad)} cycle(s) did not converge "
                                             f"({', '.join(bad)})"))
        ok = ok and res.success and locked is None
    return LimitCycles(model=g, speeds=speeds, cycles=tuple(cycles), method="el",
                       messages=tuple(messages),
                       status=Status.SUCCESS if ok else Status.FAILED)


def _from_equivalent(g: GroundModel, c, speed: float) -> LimitCycle:
    """The LimitCycle of an equivalent-linearisation cycle. Its mode vector, scaled so that
    its largest fuselage coordinate has the cycle's amplitude (and zero phase), is the
    first-harmonic ``mode`` in multiblade coordinates; in the Floquet form (blades that
    differ) it is the monodromy's eigenvector, the individual-blade state at t = 0: its real
    part is the cycle's ``state`` (on or just outside the cycle, the periodic factor peaking
    elsewhere in the revolution), a start with the blades' motion, not the fuselage's alone."""
    mode = state = None
    if c.vector is not None:
        m, size = g.n_body, g.n_body + g.n_blades
        multiblade = g.has_multiblade_form
        vec = np.asarray(c.vector, dtype=complex)[:size] if multiblade else \
            np.asarray(c.vector, dtype=complex)
        j = int(np.argmax(np.abs(vec[:m])))
        amp = c.body_amplitudes[g.fuselage.names[j]]
        scaled = vec * (amp / abs(vec[j])) * np.exp(-1j * np.angle(vec[j]))
        if multiblade:
            mode = scaled
        elif vec.size == 2 * size:
            state = scaled.real
    return LimitCycle(
        speed=speed, frequency=float(c.frequency), amplitudes=dict(c.body_amplitudes),
        hub_amplitudes=tuple(float(v) for v in c.hub_amplitudes),
        lag_amplitudes=np.asarray(c.lag_amplitudes, dtype=float), stable=bool(c.stable),
        method="el", quasi_periodic=not g.is_autonomous, mode=mode, state=state,
        details={"growth_slope": float(c.growth_slope), "others_stable": bool(c.others_stable),
                 "scale": float(c.scale), "status": c.status.code,
                 "coefficients": [{"element": lab, "stiffness": k, "damping": d}
                                  for lab, k, d in c.coefficients]})


# -- harmonic balance ------------------------------------------------------------------------
def _harmonic(g: GroundModel, speeds, **options) -> LimitCycles:
    from .harmonic import HarmonicSolver
    from .harmonic_cycles import harmonic_cycles
    from .harmonic_model import LOCKED

    # None is the default, not every falsy value: solver=0 or [] was taken for it (harmonic
    # cycles checks whatever else is given to be a solver of this model)
    solver = options.pop("solver", None)
    if solver is None:
        solver = HarmonicSolver(g, options.pop("route", None))
    cycles, messages, ok, locked_solver = [], [], True, [None]
    for w in speeds:
        res = harmonic_cycles(g, float(w), solver=solver, **options)
        found = [from_harmonic(c, float(w)) for c in res.cycles]
        messages += [at_speed(g, float(w), c.message) for c in res.failed] + \
            list(res.messages)
        short = sorted({tuple(c.harmonics) for c in res.cycles
                        if solver.short_of_modulation(c.harmonics)})
        messages += [at_speed(g, float(w), solver.modulation_note(h)) for h in short]
        locked = None
        if not res.failed:
            notes, locked = _unbounded(solver.equivalent_model, float(w), found)
            if locked is not None and solver.route != LOCKED:
                more, extra = _locked(g, float(w), locked, locked_solver, options)
                found += more
                # the rest state's note stands unless a locked cycle bounds the motion
                notes, locked = ([], None) if _bounds(more) else (extra + notes, locked)
            messages += notes
        cycles += found
        messages += _large_lag(g, float(w), found)
        ok = ok and res.success and locked is None
    return LimitCycles(model=g, speeds=speeds, cycles=tuple(cycles), method="hb",
                       messages=tuple(messages),
                       status=Status.SUCCESS if ok else Status.FAILED)


def _locked(g: GroundModel, speed: float, multiplier: float, cache: list, options) -> tuple:
    """``(cycles, notes)``: the rotor-locked steady states where the rest state's critical
    multiplier is real (:func:`~groundres.nonlinear.harmonic_locked.locked_cycles`, its
    first harmonic count that of ``options``, its solver kept in ``cache[0]``), and the
    notes of a search that found none."""
    from .harmonic import HarmonicSolver
    from .harmonic_locked import locked_cycles
    from .harmonic_model import LOCKED

    if cache[0] is None:
        cache[0] = HarmonicSolver(g, LOCKED)
    h = options.get("harmonics")
    res = locked_cycles(g, speed, harmonics=None if h is None else np.atleast_1d(h)[0],
                        tol=options.get("tol", 1e-3),
                        stability=options.get("stability", True), solver=cache[0],
                        multiplier=multiplier)
    return [from_harmonic(c, speed) for c in res.cycles], \
        [] if res.cycles else list(res.messages)


def _bounds(found) -> bool:
    """One of the cycles ``found`` may bound the motion: a stable one, or one whose
    stability was not computed (stability=False: no multipliers; limit_cycles(...,
    stability=False) in a locked band said "no stable cycle of that period was found",
    FAILED, beside the one it found)."""
    return any(c.stable or (c.method == "hb" and c.details.get("max_multiplier") is None)
               for c in found)


def _unbounded(em, speed: float, found) -> tuple:
    """``(notes, locked)``: a note where the rest state is unstable and no stable cycle
    bounds the motion (the rest state's exponents with every law at its small-amplitude
    limit); ``locked``, the multiplier a revolution where its least stable Floquet
    multiplier is real (else None), a motion locked to the rotor's frequency that neither
    harmonic balance's torus nor equivalent linearisation's Floquet mode (a frequency of its
    own beside the rotor's) holds; harmonic balance answers it on its locked route
    (:mod:`~groundres.nonlinear.harmonic_locked`), where it finds no stable cycle the
    question is not answered (a 2-blade rotor at 175 rpm: multiplier 1.166 a revolution,
    'the motion grows' where a simulation settles on a 2.5 mm cycle)."""
    if _bounds(found):
        return [], None
    from ..linear.modes import growing
    from .harmonic_locked import rest_multiplier

    growth, mu = rest_multiplier(em, speed)
    # round-off is no growth: the bands' neutral threshold (7.7e-22 1/s at 1e-10 rpm was
    # "the rest state is unstable" beside linear's "stable")
    if not growing([growth], "multiblade" if em.multiblade else "floquet")[0]:
        return [], None
    g = em.model
    rate = f"growth rate {growth:.3g} {'1/s' if g.units == 'SI' else '1/tau'}"
    if mu is not None:
        period = "one revolution" if mu > 0 else "two revolutions"
        return [at_speed(g, speed, f"the rest state is unstable ({rate}) with a real "
                         f"Floquet multiplier ({mu:.4g} a revolution): the motion locks "
                         f"to the rotor (a period of {period}), and no stable cycle of that "
                         f"period was found (harmonic balance, method 'hb', searches them; "
                         f"equivalent linearisation does not: its cycles have a frequency of "
                         f"their own beside the rotor's); its limit cycles are not known "
                         f"here: simulate finds where the motion settles")], mu
    return [at_speed(g, speed, f"the rest state is unstable ({rate}) and no stable limit "
                     f"cycle was found: the motion grows (a simulation diverges, or settles "
                     f"beyond the amplitudes searched)")], None


#: lag amplitude (rad) above which a cycle is noted as beyond the equations' small angles
#: (linear blade kinematics: sin z for z is 4.5 % off at 30 deg)
LARGE_LAG = math.radians(30.0)
#: what a lag beyond :data:`LARGE_LAG` means, for a note of a cycle or a run
LARGE_LAG_NOTE = ("beyond the small lag angles of the equations (linear blade kinematics, "
                  "4.5 % off at 30 deg; lag stops are not modelled): simulate with "
                  "kinematics 'exact' (groundres simulate --equations blades) to check")


def _large_lag(g: GroundModel, speed: float, found) -> list:
    """A note for the cycles whose largest lag amplitude exceeds :data:`LARGE_LAG`."""
    big = [c.lag_amplitude for c in found if np.isfinite(c.lag_amplitude) and
           c.lag_amplitude > LARGE_LAG]
    if not big:
        return []
    return [at_speed(g, speed, f"{len(big)} cycle(s) swing a blade by up to "
                     f"{math.degrees(max(big)):.3g} deg, {LARGE_LAG_NOTE}")]


def from_harmonic(c, speed: float) -> LimitCycle:
    """A :class:`~groundres.nonlinear.harmonic_results.HarmonicCycle` as a LimitCycle."""
    return LimitCycle(
        speed=speed, frequency=float(c.frequency), amplitudes=dict(c.body_amplitudes),
        hub_amplitudes=tuple(float(v) for v in c.hub_amplitudes),
        lag_amplitudes=np.asarray(c.lag_amplitudes, dtype=float), stable=bool(c.stable),
        method="hb", quasi_periodic=bool(c.quasi_periodic),
        state=np.asarray(c.time_history([0.0])[0], dtype=float),
        details={"harmonics": list(c.harmonics), "harmonics_converged": c.harmonics_converged,
                 "harmonic_change": _float(c.harmonic_change),
                 "max_multiplier": _float(c.max_multiplier), "route": c.route,
                 "residual": _float(c.residual), "status": c.status.code})


def _float(v):
    return None if not math.isfinite(v) else float(v)


def _floats(values):
    return [_float(float(v)) for v in np.asarray(values, dtype=float)]


def _plain(v) -> bool:
    return isinstance(v, (bool, int, float, str, list, dict))
