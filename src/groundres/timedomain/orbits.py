"""Exact periodic orbits of a model's multiblade equations, by shooting, and their stability.

With identical linear blades (n >= 3) and the nonlinear elements on fuselage coordinates
(gear dampers), the multiblade equations are autonomous at a constant rotor speed W: in
first-order form, ``y = (q, q')``,

    y' = A(W) y + sum_e g_e F_e(b_e . q, b_e . q'),     g_e = -(0, M^-1 b_e),

``A`` the state matrix of ``M q'' + (C0 + W C1) q' + (K0 + W K1 + W^2 K2) q = 0``. A limit
cycle is a periodic orbit of this autonomous ODE, found by single shooting
(:func:`groundres.numerics.shooting.solve_orbit`: Newton on ``y(T; y0) - y0 = 0`` with a
phase condition on the velocity of the fuselage coordinate that moves most), seeded by each
cycle of :func:`~groundres.nonlinear.limit_cycles.limit_cycles` (any method: the state
``Re(mode e^{i a t})`` at t = 0, where that coordinate is at its extreme); its stability is
read from the Floquet multipliers of the monodromy (the trivial multiplier 1 excluded).

Two coordinate systems (``method``), one vector field:

``"paper"``
    For a model of the paper's form, Tongue's Eqs. (21)-(23) in ``(x~, eta~, phi~)`` and
    ``tau = p0 t`` (:func:`~groundres.timedomain.forms.paper_coordinates`): 6 states
    instead of 2 (1 + n), and the paper's scaling, which the continuation of the orbit
    branches and the exact junction (:mod:`~groundres.timedomain.orbit_branches`,
    :mod:`~groundres.timedomain.orbit_junction`) are tuned in. The default there.
``"multiblade"``
    The model's multiblade coordinates (:meth:`GroundModel.multiblade_matrices
    <groundres.model.ground.GroundModel.multiblade_matrices>`), its units.

The vector field, its Jacobians and the coordinate maps are
:class:`~groundres.timedomain.field.OrbitField`; the monodromy comes from the variational
equations (scipy DOP853, rtol 1e-11).

**Outside this form** (dissimilar or two blades, a nonlinear lag damper) the motion is a
torus, with no isolated periodic orbit to shoot for: ModelError, pointing to ``simulate``.

Amplitudes are half the peak-to-peak over one period (as ``simulate`` reports them), the
blades' over the torus of orbit phase and azimuth (a blade meets the orbit at every azimuth);
``harmonics`` are those of the fuselage coordinate that moves most (the describing
function's X~ is the first).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import ModelError
from ..model.ground import GroundModel, as_model, model_speeds
from ..model.multiblade import inverse_coleman
from ..nonlinear.limit_cycles import LimitCycle, SteadyAmplitudes, given_cycles, speed_index
from ..numerics.shooting import floquet_split, solve_orbit
from ..status import Items, Status
from ..validation import check_real
from .field import OrbitField, check_form
from .forms import lags_known, paper_applies

__all__ = ["PeriodicOrbit", "PeriodicOrbits", "periodic_orbits", "orbit_from_seed",
           "make_orbit", "choose_method", "STABILITY_MARGIN", "MAX_SEED_AMPLITUDE",
           "MAX_SEED_SI", "MAX_TOL"]

#: A non-trivial multiplier counts as unstable when ``|mu| > 1 + STABILITY_MARGIN``
#: (the multipliers are computed to about 1e-8 from an rtol 1e-11 monodromy).
STABILITY_MARGIN = 1e-7
#: seeds larger than this (x~, the paper's scaled units) are not shot: far outside the
#: small-motion model, and the stiff orbit would take the integrator minutes
MAX_SEED_AMPLITUDE = 1e4
#: the same for a model in SI units (m of fuselage motion, rad of lag, in the model's
#: multiblade coordinates): the top of the approximation's amplitude scan; a seed 1e5 times
#: hammond1974_hydraulic's orbit ran for minutes
MAX_SEED_SI = 10.0
#: the loosest residual tolerance of the shooting: tol 1.0 answered tongue1984's orbit at
#: omega~ 1.3 CONVERGED with x~ 0.8383 (0.8313 at 1e-9) and a trivial multiplier 0.9963
MAX_TOL = 1e-4
_SAMPLES = 1024          # samples of one period for the amplitudes
_AZIMUTHS = 128          # azimuth samples of the blades' torus
_HARMONICS = 5


@dataclass(frozen=True, eq=False)
class PeriodicOrbit(SteadyAmplitudes):
    """One periodic orbit at one rotor speed, in the model's units (module docstring).

    ``amplitudes`` (fuselage coordinate -> half peak-to-peak), ``hub_amplitudes``,
    ``lag_amplitudes`` (rad, per blade; NaN where the model cannot tell), ``harmonics``
    (harmonics 1..5 of the fuselage coordinate that moves most), ``y0`` the multiblade
    state ``(q, q')`` at t = 0, ``multipliers`` the non-trivial Floquet multipliers by
    decreasing modulus; ``stable`` (meaningful when ``success``); ``seed`` the limit cycle
    it was shot from (None for a given state) and ``approximation_error`` the seed's
    relative amplitude error against the orbit, ``(A_seed - A) / A`` in the coordinate that
    moves most; ``status`` Newton's (``CONVERGED``, or the failure; ``NOT_APPLICABLE`` for a
    seed too large to shoot).
    """

    speed: float
    period: float
    frequency: float
    amplitudes: dict
    hub_amplitudes: tuple
    lag_amplitudes: np.ndarray = field(repr=False)
    harmonics: np.ndarray = field(repr=False)
    y0: np.ndarray = field(repr=False)
    multipliers: np.ndarray = field(repr=False)
    trivial_multiplier: complex
    stable: bool
    status: Status
    message: str
    method: str = "multiblade"
    seed: object = field(repr=False, default=None)
    approximation_error: float = math.nan
    residual_norm: float = 0.0
    iterations: int = 0

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def max_multiplier(self) -> float:
        """Largest modulus of the non-trivial multipliers."""
        return float(np.abs(self.multipliers).max()) if self.multipliers.size else math.nan

    def to_dict(self) -> dict:
        def num(v):
            return float(v) if math.isfinite(v) else None
        return {"speed": self.speed, "period": self.period, "frequency": self.frequency,
                "amplitudes": {k: num(v) for k, v in self.amplitudes.items()},
                "hub_amplitudes": [num(v) for v in self.hub_amplitudes],
                "lag_amplitudes_rad": [num(v) for v in self.lag_amplitudes],
                "harmonics": [num(v) for v in self.harmonics],
                "multipliers_abs": np.abs(self.multipliers).tolist(),
                "max_multiplier": num(self.max_multiplier), "stable": self.stable,
                "approximation_error": num(self.approximation_error), "method": self.method,
                "status": self.status.code, "success": self.success, "message": self.message,
                "residual_norm": self.residual_norm, "iterations": self.iterations}


@dataclass(frozen=True, eq=False)
class PeriodicOrbits(Items):
    """Every distinct periodic orbit found at the speeds (converged by amplitude, then the
    failed seeds). ``status``: the seeding limit cycles' own where they failed
    (``seed_status``: ``NOT_ISOLATED`` for a linear damper, as ``limit_cycles`` says), else
    ``SUCCESS`` when every seed converged (also when there was none), ``NOT_FOUND`` when
    none did, ``FAILED`` otherwise; ``messages`` those of the limit cycles that seeded
    them."""

    items = "orbits"                # the parts (status.Items)

    model: GroundModel = field(repr=False)
    speeds: np.ndarray
    orbits: tuple
    method: str
    messages: tuple = ()
    seed_status: Status = Status.SUCCESS

    @property
    def converged(self) -> tuple:
        return tuple(o for o in self.orbits if o.success)

    @property
    def counts(self) -> np.ndarray:
        """Converged orbits at each speed."""
        return np.array([sum(o.success and o.speed == w for o in self.orbits)
                         for w in self.speeds], dtype=int)

    def at(self, i: int) -> "PeriodicOrbits":
        """The orbits at ``speeds[i]``, ``i`` the index of a speed (0 .. N-1)."""
        w = float(self.speeds[speed_index(self.speeds, i)])
        return PeriodicOrbits(self.model, self.speeds[i:i + 1],
                              tuple(o for o in self.orbits if o.speed == w), self.method,
                              self.messages, self.seed_status)

    @property
    def status(self) -> Status:
        if not self.seed_status.success:
            return self.seed_status
        if all(o.success for o in self.orbits):
            return Status.SUCCESS
        return Status.FAILED if self.converged else Status.NOT_FOUND

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def message(self) -> str:
        failed = [o.message for o in self.orbits if not o.success]
        if not self.seed_status.success:
            failed = list(self.messages or (self.seed_status.message,)) + failed
        return "; ".join(failed) if failed else self.status.message

    def to_dict(self) -> dict:
        return {"model": self.model.name, "method": self.method, "speeds": self.speeds.tolist(),
                "counts": self.counts.tolist(), "orbits": [o.to_dict() for o in self.orbits],
                "status": self.status.code, "success": self.success, "message": self.message,
                "messages": list(self.messages)}


def choose_method(g, method: str) -> str:
    """``"paper"`` or ``"multiblade"`` for ``method`` (``"auto"``: the paper's where it applies)."""
    if method == "auto":
        return "paper" if paper_applies(g) else "multiblade"
    if method not in ("paper", "multiblade"):
        raise ModelError(f"method must be 'auto', 'paper' or 'multiblade', got {method!r}")
    if method == "paper" and not paper_applies(g):
        raise ModelError(f"method 'paper' needs the paper's form (fuselage in x, identical "
                         f"blades, one gear damper in x); {g.name!r} has none: use "
                         f"'multiblade'")
    return method


# -- one orbit -----------------------------------------------------------------------------
def _measure(fld: OrbitField, y0, period, w):
    """Amplitudes, hub, lag, harmonics over one period (field time), model units."""
    g = fld.model
    m, n = g.n_body, g.n_blades
    t = np.linspace(0.0, period, _SAMPLES, endpoint=False)
    size = float(np.max(np.abs(y0)))
    atol = 1e-12 if fld.method == "paper" else 1e-14 * (1.0 + size)
    sol = solve_ivp(lambda _t, y: fld.fun(y, w), (0.0, period), np.asarray(y0, float),
                    method="DOP853", rtol=1e-11, atol=atol, t_eval=t)
    nan = math.nan
    if not sol.success or sol.y.shape[1] != _SAMPLES:
        return ({c: nan for c in g.fuselage.names}, (nan, nan), np.full(n, nan),
                np.full(_HARMONICS, nan))
    q = fld.to_model(sol.y.T)[:, :m + n].T                  # (m + n, samples)
    fus = q[:m]
    amps = {c: _half_range(x) for c, x in zip(g.fuselage.names, fus)}
    hub = tuple(_half_range(x) for x in g.fuselage.hub @ fus)
    phi = 2.0 * np.pi * np.arange(_AZIMUTHS) / _AZIMUTHS
    factors = np.moveaxis(inverse_coleman(n, phi).matrix, 0, -1)     # (blade, coord, az.)
    zeta = np.einsum("kjp,jt->ktp", np.ascontiguousarray(factors), q[m:])
    lag = float(np.max(0.5 * (zeta.max(axis=(1, 2)) - zeta.min(axis=(1, 2)))))
    lag = np.full(n, lag if lags_known(g) else nan)
    j = int(np.argmax([amps[c] for c in g.fuselage.names]))
    spec = 2.0 * np.abs(np.fft.rfft(fus[j])) / _SAMPLES
    return amps, hub, lag, spec[1:_HARMONICS + 1]


def _half_range(x) -> float:
    """Half peak-to-peak of one period sampled uniformly, extremes refined by parabolas
    through the neighbouring samples (periodic)."""
    out = []
    for k in (int(np.argmax(x)), int(np.argmin(x))):
        y0, y1, y2 = x[k - 1], x[k], x[(k + 1) % x.size]
        den = y0 - 2.0 * y1 + y2
        out.append(y1 - (0.125 * (y0 - y2) ** 2 / den if den != 0.0 else 0.0))
    return 0.5 * float(out[0] - out[1])


def orbit_from_seed(model, speed: float, y0, period: float, *, method: str = "auto",
                    tol: float = 1e-9, seed=None, orbit_field=None,
                    phase_index: int | None = None) -> PeriodicOrbit:
    """Newton's method on the shooting equations from the guess ``(y0, period)``.

    ``y0`` the model's multiblade state ``(q, q')`` and ``period`` in model time (or, with
    ``orbit_field``, the field's own state and time); ``tol`` the residual tolerance
    (relative to the state's size outside the paper's scaled units).
    """
    fld = orbit_field or OrbitField(as_model(model), choose_method(as_model(model), method))
    w = float(speed) / fld.clock
    if orbit_field is None:
        y0 = _seed_state(fld, y0)
        period = check_real("seed period", period, 0.0, low_open=True)
        y0, period = fld.from_model(y0), period * fld.clock
    y0 = np.asarray(y0, dtype=float)
    if _seed_size(fld, y0) > _seed_limit(fld):
        return _not_shot(fld, speed, y0, period, seed)
    size = float(np.max(np.abs(y0)))
    k = fld.phase_index(y0, w) if phase_index is None else phase_index
    ftol = tol if fld.method == "paper" else tol * size / (1.0 + max(size, period))
    res = solve_orbit(fld.flow(size), y0, period, w, phase_index=k, tol=ftol)
    status, message = res.status, res.message
    if res.success and float(np.max(np.abs(res.y0))) < 1e-6 * size:
        status = Status.FAILED
        message = "the shooting converged onto the equilibrium (no orbit from this seed)"
    return make_orbit(fld, w, res.y0, res.period, res.monodromy, status, message, seed,
                      res.residual_norm, res.iterations)


def make_orbit(fld: OrbitField, w, y0, period, monodromy, status, message, seed=None,
               residual=0.0, iterations=0) -> PeriodicOrbit:
    """The orbit of the converged field state ``y0`` at field speed ``w`` (field time)."""
    trivial, others = floquet_split(monodromy, fld.fun(np.asarray(y0, float), w))
    amps, hub, lag, harmonics = _measure(fld, y0, period, w)
    error = math.nan
    if seed is not None and hasattr(seed, "amplitudes"):
        c = max(amps, key=lambda k: amps[k] if math.isfinite(amps[k]) else -1.0)
        error = (seed.amplitudes[c] - amps[c]) / amps[c] if amps[c] > 0 else math.nan
    t_model = float(period) / fld.clock
    return PeriodicOrbit(
        speed=float(w * fld.clock), period=t_model, frequency=2.0 * math.pi / t_model,
        amplitudes=amps, hub_amplitudes=hub, lag_amplitudes=lag, harmonics=harmonics,
        y0=fld.to_model(y0), multipliers=others, trivial_multiplier=trivial,
        stable=bool(np.all(np.abs(others) < 1.0 + STABILITY_MARGIN)), status=status,
        message=message, method=fld.method, seed=seed, approximation_error=float(error),
        residual_norm=float(residual), iterations=int(iterations))


def _seed_state(fld, y0) -> np.ndarray:
    """A caller's seed state ``y0`` (the model's multiblade ``(q, q')``) as a float array:
    ModelError unless it is ``2 * (coordinates)`` finite numbers, not all zero (the rest
    state, the equilibrium, which Newton's shooting "converged" on as an orbit)."""
    size = 2 * fld.basis.shape[0]
    what = (f"seed state must have {size} entries (q, q' in "
            f"{', '.join(fld.model.coordinate_names)})")
    try:
        arr = np.asarray(y0, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{what}, numbers, got {y0!r}"[:200]) from None
    if arr.shape != (size,):
        raise ModelError(f"{what}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ModelError(f"{what}, each finite, got {arr[~np.isfinite(arr)][0]}")
    if not np.any(arr):
        raise ModelError("seed state is the rest state, the equilibrium: no orbit to shoot "
                         "for (give a state on or near the cycle)")
    return arr


def _seed_size(fld, y0) -> float:
    """The largest displacement of the field state ``y0``: x~ in the paper's form, else of
    the model's multiblade coordinates."""
    if fld.method == "paper":
        return float(np.max(np.abs(y0[:fld.size])))
    return float(np.max(np.abs(fld.to_model(y0)[:fld.basis.shape[0]])))


def _seed_limit(fld) -> float:
    if fld.method == "paper":
        return MAX_SEED_AMPLITUDE
    return MAX_SEED_SI if fld.model.units == "SI" else math.inf


def _not_shot(fld, speed, y0, period, seed) -> PeriodicOrbit:
    """The orbit not shot from the field state ``y0`` (period in field time) at the model
    speed ``speed``: its size is beyond :data:`MAX_SEED_AMPLITUDE` (:data:`MAX_SEED_SI`)."""
    what = "x~" if fld.method == "paper" else "largest displacement (m or rad)"
    nan = math.nan
    g = fld.model
    return PeriodicOrbit(
        speed=float(speed), period=period / fld.clock,
        frequency=2.0 * math.pi * fld.clock / period,
        amplitudes={c: nan for c in g.fuselage.names}, hub_amplitudes=(nan, nan),
        lag_amplitudes=np.full(g.n_blades, nan), harmonics=np.full(_HARMONICS, nan),
        y0=fld.to_model(y0), multipliers=np.zeros(0, complex), trivial_multiplier=complex(nan),
        stable=False, status=Status.NOT_APPLICABLE, method=fld.method, seed=seed,
        message=(f"not shot: the seed's {what} = {_seed_size(fld, y0):.3g} is beyond "
                 f"{_seed_limit(fld):g}, outside the small-motion model"))


def _shoot(fld, speed, cycle, tol) -> PeriodicOrbit:
    y0, period, k = fld.seed(cycle)
    return orbit_from_seed(fld.model, speed, y0, period, tol=tol, seed=cycle, orbit_field=fld,
                           phase_index=k)


def _same(a: PeriodicOrbit, b: PeriodicOrbit, rtol: float = 1e-5) -> bool:
    if abs(a.period - b.period) > rtol * a.period:
        return False
    big = max(max(a.amplitudes.values()), 1e-300)
    return all(abs(a.amplitudes[c] - b.amplitudes[c]) <= rtol * big for c in a.amplitudes)


def _checked_seeds(seeds, g) -> list:
    """``seeds`` as a list, each a limit cycle of model ``g`` (its coordinates and blades)
    with a mode or state to start from or a ``(y0, period)`` pair: ModelError naming what a
    seed is otherwise."""
    what = "seeds must be limit cycles (from limit_cycles) or (y0, period) pairs"
    if isinstance(seeds, (str, bytes)) or not isinstance(seeds, Iterable):
        raise ModelError(f"{what}, got {seeds!r}"[:200])
    out = list(seeds)
    if not out:
        raise ModelError(f"{what}; got none (leave seeds out for the limit cycles at the "
                         f"speed)")
    for s in out:
        if isinstance(s, LimitCycle):
            if s.mode is None and s.state is None:
                raise ModelError(f"seeds: the limit cycle at {s.speed:.6g} has neither a mode "
                                 f"nor a state to start the shooting from")
            if tuple(s.amplitudes) != tuple(g.fuselage.names) or \
                    np.size(s.lag_amplitudes) != g.n_blades:
                raise ModelError(f"seeds: the limit cycle at {s.speed:.6g} is of another "
                                 f"model (fuselage in {', '.join(s.amplitudes)}, "
                                 f"{np.size(s.lag_amplitudes)} blades; {g.name!r} has "
                                 f"{', '.join(g.fuselage.names)} and {g.n_blades}): compute "
                                 f"it with limit_cycles on this model")
        elif not (isinstance(s, tuple) and len(s) == 2):
            raise ModelError(f"{what}, got {type(s).__name__} {s!r} among them"[:200])
    return out


def periodic_orbits(model, speed=None, *, rpm=None, seeds=None, method: str = "auto",
                    tol: float = 1e-9, cycles=None) -> PeriodicOrbits:
    """Exact periodic orbits of ``model`` at rotor speed(s) ``speed`` (module docstring).

    Parameters
    ----------
    model : GroundModel
        Identical blades (n >= 3), elements on fuselage coordinates (else ModelError).
    speed : float or array_like
        Rotor speed(s) in the model's unit; or ``rpm`` for an SI model.
    seeds : iterable, optional
        Limit cycles, or ``(y0, period)`` pairs (model multiblade states, model time; one
        speed only); default every cycle of
        :func:`~groundres.nonlinear.limit_cycles.limit_cycles` at each speed (or of
        ``cycles``, a precomputed :class:`~groundres.nonlinear.limit_cycles.LimitCycles`
        of this model at these speeds).
    method : {"auto", "paper", "multiblade"}
        The coordinates shot in (module docstring); ``"auto"``: the paper's where it applies.
    tol : float
        Newton's residual tolerance, in (0, :data:`MAX_TOL`].
    """
    g = check_form(model)
    speeds = model_speeds(g, speed, rpm, distinct=True)
    tol = check_real("tol", tol, 0.0, MAX_TOL, low_open=True)
    fld = OrbitField(g, choose_method(g, method))
    messages, seed_status = (), Status.SUCCESS
    if seeds is None:
        if cycles is None:
            from ..nonlinear.limit_cycles import limit_cycles

            cycles = limit_cycles(g, speeds)
        cycles = given_cycles(cycles, g, speeds)
        messages, seed_status = cycles.messages, cycles.status
        # each cycle at the speed asked (its own agrees to 1e-9)
        pairs = [(float(w), c) for i, w in enumerate(speeds) for c in cycles.at(i).cycles
                 if c.mode is not None or c.state is not None]
    elif speeds.size != 1:
        raise ModelError("seeds are for one speed; give one speed with them")
    else:
        pairs = [(float(speeds[0]), s) for s in _checked_seeds(seeds, g)]
    found, failed = [], []
    for w in speeds:
        here = []
        for s_w, s in pairs:
            if s_w != float(w):
                continue
            if isinstance(s, tuple):
                orbit = orbit_from_seed(g, float(w), s[0], s[1], method=fld.method, tol=tol)
            else:
                orbit = _shoot(fld, float(w), s, tol)
            if not orbit.success:
                failed.append(orbit)
            elif not any(_same(orbit, o) for o in here):
                here.append(orbit)
        found += sorted(here, key=lambda o: max(o.amplitudes.values()))
    return PeriodicOrbits(model=g, speeds=speeds, orbits=tuple(found + failed),
                          method=fld.method, messages=tuple(messages),
                          seed_status=seed_status)
