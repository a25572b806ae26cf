"""Design answers: the damping that makes the rotor stable, failed dampers, the margin.

* :func:`stabilising_damping`: the least lag damping (every blade's damper) or the
  least gear damping (the fuselage damping matrix scaled) with no unstable speed
  on a range. The peak growth ``G(c) = max over the range of the critical real
  part`` is found at each trial damping by a grid and a bounded search around its
  maximum; ``c*`` is the root of ``G(c) = 0``, bracketed from the model's own value
  (trials a factor sqrt 2 apart, up or down, and the bounded minimum of ``G`` where it
  dips between trials) and solved by Brent's method. ``G`` is continuous in ``c`` but
  need not be monotone (more lag damping can widen a band, ``docs/linear.md``; more gear
  damping destabilises tongue1984 again above 29.5 times its own): the root found is the
  one next to the bracket, and the result says when twice it is unstable again.
* :func:`failed_damper_study`: each blade's lag damper in turn at 50, 25, 10 and 0 %
  (Floquet theory of the individual-blade equations), with the worst case named.
* :func:`stability_margin`: the least damping ratio over the operating range, the
  grid minimum refined by a bounded scalar minimiser; multiblade eigenvalues for
  identical blades, Floquet exponents otherwise.

All work on a :class:`~groundres.model.GroundModel` (a paper PaperForm is
converted; the answer for it is also given as nb~ or n0~).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.components import Fuselage
from ..model.ground import GroundModel, as_model, model_range
from ..numerics.intervals import band_grid
from ..status import SpeedMessage, Status, json_number, literal
from ..validation import (MAX_GRID, check_count, check_distinct, check_int, check_real,
                          check_speeds, check_text)

__all__ = ["Design", "design", "design_method", "PARTS", "StabilisingDamping",
           "stabilising_damping", "FailedDamperStudy", "failed_damper_study",
           "StabilityMargin", "stability_margin", "peak_growth", "DEGRADATION",
           "MAX_FLOQUET_BLADES", "floquet_problem"]

#: remaining fractions of one lag damper in the failed-damper study
DEGRADATION = (0.5, 0.25, 0.1, 0.0)


def _ground(model) -> GroundModel:
    return as_model(model, linear=True)


#: the linear methods of the design answers (the paper's polynomial has no mode shapes for
#: the margin and no per-blade dampers: its roots are the multiblade ones)
METHODS = ("multiblade", "floquet")


def design_method(model, method: str = "auto") -> str:
    """The linear method ``method`` resolves to for ``model``: ``"multiblade"`` (identical
    blades, n >= 3) or ``"floquet"`` (ModelError for one that does not apply)."""
    from .bands import method_for

    check_text("method", method)
    if method not in ("auto",) + METHODS:
        raise ModelError(f"method must be 'auto' or one of {', '.join(METHODS)}, got "
                         f"{method!r}")
    return method_for(model, method)


#: Most blades of a rotor whose design answers integrate its individual-blade equations (a
#: Floquet analysis of 2 (m + n) states over each rotor period): the failed-damper study,
#: and a dissimilar rotor's lag, gear and margin answers. Each takes hundreds to thousands
#: of speeds, each speed's work growing as n^3 (the study of a dissimilar rotor, blade by
#: blade, as n^4): 16 blades, twice any helicopter's, take about 10 s for identical blades;
#: 32 took 43 s and 100 more than 15 minutes, with nothing to show meanwhile. The
#: multiblade answers (identical blades) take any rotor, up to MAX_BLADES.
MAX_FLOQUET_BLADES = 16


def floquet_problem(model, what: str) -> str | None:
    """Why ``what`` (a design answer by the individual-blade equations) is not computed
    for ``model``: None, or the reason (more than :data:`MAX_FLOQUET_BLADES` blades), the
    one statement that :func:`design`, the study's functions and the report's
    failed-damper paragraph give."""
    n = _ground(model).n_blades
    if n <= MAX_FLOQUET_BLADES:
        return None
    return (f"n_blades must be in [2, {MAX_FLOQUET_BLADES}] for {what}, got {n}: it "
            f"integrates the individual-blade equations of the whole rotor at each of "
            f"hundreds of speeds, work that grows as n^3 (32 blades took 43 s, 100 more "
            f"than 15 minutes)")


def _check_floquet(model, what: str) -> None:
    problem = floquet_problem(model, what)
    if problem is not None:
        raise ModelError(problem)


def _growth_function(ground, route: str):
    """``g(W)``: multiblade critical real part, or the largest Floquet exponent (``route``
    from :func:`design_method`)."""
    if route == "multiblade":
        from .modes import growth_rate
        return lambda w: growth_rate(ground, w)
    from .floquet import floquet_max_real
    return lambda w: floquet_max_real(ground, w)


def peak_growth(model, lo: float, hi: float, *, n_grid: int | None = None,
                method: str = "auto"):
    """``(G, W)``: the largest critical real part on ``[lo, hi]`` and where it is
    (``method``: :func:`design_method`)."""
    ground = _ground(model)
    route = design_method(ground, method)
    g = _growth_function(ground, route)
    n = n_grid or (120 if route == "multiblade" else 40)
    grid = band_grid(lo, hi, check_int("n_grid", n, 3))    # the bands' grid: no band missed
    vals = np.array([g(float(w)) for w in grid])
    k = int(np.argmax(vals))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
    from scipy.optimize import minimize_scalar    # here: scipy.optimize costs 0.3 s to load

    res = minimize_scalar(lambda w: -g(w), bounds=(a, b), method="bounded",
                          options={"xatol": 1e-9 * max(abs(hi), 1.0)})
    if -res.fun > vals[k]:
        return float(-res.fun), float(res.x)
    return float(vals[k]), float(grid[k])


def _with_damping(ground, parameter, value):
    if parameter == "lag":
        return ground.with_rotor(ground.rotor.with_all(lag_damper=float(value)))
    base = ground.fuselage
    return ground.with_fuselage(Fuselage(mass=base.mass, damping=base.damping * float(value),
                                         stiffness=base.stiffness, hub=base.hub,
                                         names=base.names))


@dataclass(frozen=True)
class StabilisingDamping:
    """The least ``parameter`` with no unstable speed on ``speed_range``.

    ``parameter`` is ``"lag"`` (``value``: every blade's lag damper, N m s/rad in
    SI) or ``"gear"`` (``value``: the factor on the fuselage damping matrix;
    ``gear_damping`` the resulting diagonal, N s/m). ``value`` is 0 when the model
    is stable without it and NaN (``status`` NONE_SUFFICES: an answer, ``found`` False)
    when none up to ``upper`` times the model's value is enough. For a paper model
    ``nondimensional`` is the same answer as nb~ (lag) or n0~ (gear). ``current`` is the
    model's own value: for the lag, its weakest blade's damper (every blade at ``value`` is
    stable; a rotor with a weaker blade is not shown to be, so that a failed damper gives
    the margin 0, not the mean's), ``weakest`` that blade (0-based; None for identical
    blades and for the gear). ``unstable_again``: twice ``value`` is unstable (the peak
    growth is not monotone in the damping; the message says where).
    """

    parameter: str
    speed_range: tuple
    value: float
    current: float
    peak_speed: float
    success: bool
    status: Status
    message: str
    gear_damping: tuple = ()
    nondimensional: float = float("nan")
    weakest: int | None = None
    unstable_again: bool = False

    @property
    def found(self) -> bool:
        """A least damping was found (``value`` finite)."""
        return self.success and math.isfinite(self.value)

    @property
    def margin(self) -> float:
        """``current / value``: above 1 the model has this much more than it needs."""
        return self.current / self.value if self.value > 0 else math.inf

    def to_dict(self) -> dict:
        """Strict JSON: a value that is not finite (none suffices: ``value``,
        ``nondimensional``, ``margin``; ``nondimensional`` of a model without the paper's
        form; the margin of a model stable without damping) is None. The weakest blade is
        ``weakest_blade``, 1-based as the failed-damper cases' ``blade`` and the CLI's
        JSON (``weakest`` is 0-based, as ``Rotor.with_blade``)."""
        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        out["message"] = str(self.message)
        out["status"] = self.status.code
        weakest = out.pop("weakest")
        out["weakest_blade"] = None if weakest is None else weakest + 1
        out["margin"] = self.margin
        out["found"] = self.found
        for k in ("speed_range", "value", "current", "peak_speed", "gear_damping",
                  "nondimensional", "margin"):
            out[k] = json_number(out[k])
        return out


def stabilising_damping(model, parameter: str, lo: float, hi: float, *, upper: float = 1e3,
                        xtol: float = 1e-9, n_grid: int | None = None,
                        method: str = "auto") -> StabilisingDamping:
    """Least lag (``"lag"``) or gear (``"gear"``) damping stable on ``[lo, hi]`` (module doc).

    Parameters
    ----------
    model : GroundModel or PaperForm
    parameter : {"lag", "gear"}
        Compatibility: ``"nb"`` and ``"n0"`` mean the same for a PaperForm.
    lo, hi : float
        Speed range (the model's units).
    upper : float
        Search up to ``upper`` times the model's own value (or, for lag dampers that
        are all zero, times ``2 I p0``, the blade's nb~ = 1). A model without gear
        damping has nothing to scale: ``NOT_APPLICABLE``.
    """
    parameter = {"nb": "lag", "n0": "gear"}.get(parameter, parameter)
    if parameter not in ("lag", "gear"):
        raise ModelError(f"parameter must be 'lag' or 'gear', got {parameter!r}")
    lo = check_real("speed range low", lo, 0.0, low_open=True)
    hi = check_real("speed range high", hi, lo, low_open=True)
    ground = _ground(model)
    if design_method(ground, method) == "floquet":
        _check_floquet(ground, f"the least {parameter} damping by the Floquet analysis")
    blades = np.asarray(ground.rotor.column("lag_damper"), dtype=float)
    current = float(blades.min()) if parameter == "lag" else 1.0
    weakest = int(np.argmin(blades)) if parameter == "lag" and np.ptp(blades) > 0 else None

    def peak(value):
        return peak_growth(_with_damping(ground, parameter, value), lo, hi, n_grid=n_grid,
                           method=method)

    def done(value, w, status, message, unstable_again=False):
        return _result(model, ground, parameter, (lo, hi), value, current, w, status, message,
                       weakest, unstable_again)

    g0, w0 = peak(0.0)
    if g0 <= 0:
        return done(0.0, w0, Status.CONVERGED, "stable at every speed without this damping")
    if parameter == "gear" and not np.any(ground.fuselage.damping):
        return done(math.nan, w0, Status.NOT_APPLICABLE,
                    "the model has no gear damping to scale (its fuselage damping is zero): "
                    "give the gear dampers a value first")
    scale = float(np.mean(blades)) if parameter == "lag" else 1.0
    if not scale > 0:               # no lag damper: the blade's own scale, nb~ = 1
        scale = 2.0 * float(np.mean(ground.rotor.column("inertia"))) * \
            ground.reference_frequency
    stable, low, g, w = _ladder(peak, scale, upper * scale)
    if stable is None:
        upto = _upper_text(parameter, upper, scale, blades, ground)
        return done(math.nan, w, Status.NONE_SUFFICES, SpeedMessage(
            f"no {parameter} damping up to {literal(upto)} stabilises every speed (peak "
            f"growth {g:.3g} {'1/s' if ground.units == 'SI' else '1/tau'} at "
            "{speed:.6g} {unit})", ground, speed=w))
    if low is None:                 # stable at the model's value: down to the edge
        low = stable / _RUNG
        while low > 1e-6 * scale and peak(low)[0] <= 0:
            stable, low = low, low / _RUNG
        low = low if low > 1e-6 * scale else 0.0
    from scipy.optimize import brentq

    root = brentq(lambda c: peak(c)[0], low, stable, xtol=xtol * stable, rtol=1e-12)
    message = "least damping with no unstable speed on the range (peak growth = 0)"
    again, w_again = peak(2.0 * root)
    if again > 0:                   # G is not monotone: more damping can destabilise
        message = SpeedMessage(message + f"; more is not always safer: twice this value is "
                               f"unstable again (peak growth {again:.3g} at "
                               "{again:.6g} {unit})", ground, again=w_again)
    return done(float(root), peak(root)[1], Status.CONVERGED, message,
                unstable_again=bool(again > 0))


def _upper_text(parameter, upper, scale, blades, ground) -> str:
    if parameter == "gear":
        return f"{upper:g} times the model's"
    unit = " N m s/rad" if ground.units == "SI" else " (scaled)"
    whose = "the model's" if np.any(blades) else "2 I p0 (nb~ = 1)"
    return f"{upper * scale:.6g}{unit} ({upper:g} times {whose})"


#: the ratio between trial dampings of the bracketing ladder
_RUNG = math.sqrt(2.0)


def _ladder(peak, start, top):
    """Trial dampings ``start * _RUNG^k`` up to ``top`` (the last at ``top`` itself) until
    the peak growth of ``peak(c) = (G, W)`` is <= 0: ``(stable, unstable below it or None,
    G, W)``. Where the growth has a local minimum among the rungs (``G`` fell and rises
    again), the bounded minimum between its neighbours is tried too: a stable window
    narrower than the rungs
    (tongue1984's gear damping is stable from 17.9 to 29.5 times the model's only, and
    again from 524: doubling from 1 tried 16 and 32 and answered 524)."""
    from scipy.optimize import minimize_scalar

    rungs, c = [], start
    while True:
        g, w = peak(c)
        if g <= 0:
            return c, (rungs[-1][0] if rungs else None), g, w
        rungs.append((c, g))
        if len(rungs) >= 3 and rungs[-3][1] > rungs[-2][1] < rungs[-1][1]:
            a, b = rungs[-3][0], rungs[-1][0]
            res = minimize_scalar(lambda x: peak(x)[0], bounds=(a, b), method="bounded",
                                  options={"xatol": 1e-3 * a})
            if res.fun <= 0:
                below = max((r for r in rungs if r[0] < res.x), key=lambda r: r[0])
                return float(res.x), below[0], *peak(float(res.x))
        if c >= top:
            return None, None, g, w
        c = min(_RUNG * c, top)


def _result(model, ground, parameter, rng, value, current, w, status, message, weakest=None,
            unstable_again=False):
    gear = tuple(np.diag(ground.fuselage.damping) * value) if parameter == "gear" and \
        math.isfinite(value) else ()
    nondim = math.nan
    full = as_model(model)
    paper = full.paper
    if paper is not None and math.isfinite(value):
        inertia = ground.rotor.blades[0].inertia
        nondim = (value / (2.0 * inertia * full.scales.speed) if parameter == "lag"
                  else value * paper.n0)
    return StabilisingDamping(parameter=parameter, speed_range=tuple(rng), value=float(value),
                              current=float(current), peak_speed=float(w),
                              success=status.success, status=status, message=message,
                              gear_damping=gear, nondimensional=float(nondim),
                              weakest=weakest, unstable_again=unstable_again)


@dataclass(frozen=True)
class FailedDamperStudy:
    """Unstable bands with each blade's lag damper degraded in turn (Floquet theory).

    ``cases`` is a tuple of dicts ``{"blade", "fraction", "bands" (UnstableBands),
    "peak_growth", "width"}``; ``all_cases`` the same with every blade's damper at the
    fraction (``"blade": "all"``; empty unless asked for). ``worst`` is the case of
    either kind with the largest peak growth (NaN-free: a stable case has peak growth
    ``-inf``). ``symmetric`` says the blades are identical, so that every blade gives
    the same bands (a cyclic relabelling is a shift of time) and only blade 1 was
    computed. ``undamped`` lists the blades (1-based) whose lag damper is already zero:
    they have nothing to degrade (every fraction of zero is the model as it is), so they
    have no cases, nor has the every-blade study when no blade has a damper; ``worst`` is
    then None when no case is left.
    """

    model: GroundModel
    speed_range: tuple
    fractions: tuple
    cases: tuple = field(repr=False)
    symmetric: bool
    all_cases: tuple = field(default=(), repr=False)
    undamped: tuple = ()

    @property
    def worst(self) -> dict | None:
        return max(self.cases + self.all_cases, key=lambda c: (c["peak_growth"], c["width"]),
                   default=None)

    @staticmethod
    def _case(c) -> dict:
        # a stable case's peak growth -inf is None (strict JSON)
        return {"blade": c["blade"], "fraction": c["fraction"],
                "bands": c["bands"].as_lists(),
                "peak_growth": json_number(c["peak_growth"]), "width": json_number(c["width"])}

    def to_dict(self) -> dict:
        worst = self.worst
        if worst is not None:
            worst = self._case(worst)
        out = {"speed_range": json_number(self.speed_range), "fractions": list(self.fractions),
               "symmetric": self.symmetric, "cases": [self._case(c) for c in self.cases],
               "worst": worst, "undamped": list(self.undamped)}
        if self.all_cases:
            out["all_blades"] = [self._case(c) for c in self.all_cases]
        return out


def _case(blade, fraction, bands) -> dict:
    peak = max((b.peak_growth for b in bands), default=-math.inf)
    return {"blade": blade, "fraction": fraction, "bands": bands, "peak_growth": float(peak),
            "width": float(sum(b.high - b.low for b in bands))}


def failed_damper_study(model, lo: float, hi: float, *, fractions=DEGRADATION,
                        n_grid: int = 40, all_blades: bool = False) -> FailedDamperStudy:
    """Each blade's lag damper at ``fractions`` of its value, the others intact; with
    ``all_blades`` also every blade's damper at each fraction together."""
    from .bands import unstable_bands

    ground = _ground(model)
    _check_floquet(ground, "the failed-damper study")
    fr = tuple(check_real(f"fractions[{k}]", f, 0.0, 1.0) for k, f in enumerate(fractions))
    symmetric = ground.is_identical
    dampers = [b.lag_damper for b in ground.rotor.blades]
    undamped = tuple(k + 1 for k, c in enumerate(dampers) if c == 0)
    blades = [0] if symmetric else list(range(ground.n_blades))
    cases = []
    for k in blades:
        nominal = dampers[k]
        if nominal == 0:            # nothing to degrade: every fraction is the model itself
            continue
        for f in fr:
            trial = ground.with_rotor(ground.rotor.with_blade(k, lag_damper=f * nominal))
            cases.append(_case(k + 1, f, unstable_bands(trial, lo, hi, method="floquet",
                                                        n_grid=n_grid, xtol=1e-12 * hi)))
    together = []
    for f in fr if all_blades and any(dampers) else ():
        rotor = ground.rotor
        for k in range(ground.n_blades):
            rotor = rotor.with_blade(k, lag_damper=f * ground.rotor.blades[k].lag_damper)
        # identical blades stay identical: the multiblade route (its own defaults)
        together.append(_case("all", f, unstable_bands(ground.with_rotor(rotor), lo, hi)))
    return FailedDamperStudy(model=ground, speed_range=(float(lo), float(hi)), fractions=fr,
                             cases=tuple(cases), symmetric=symmetric, all_cases=tuple(together),
                             undamped=undamped)


@dataclass(frozen=True)
class StabilityMargin:
    """The least damping ratio of any oscillatory mode over the speeds.

    ``damping_ratio`` ``-Re s / |s|`` of ``mode`` at ``speed``; negative: unstable.
    ``method`` is ``"multiblade"`` (eigenvalues of the multiblade equations) or
    ``"floquet"`` (characteristic exponents of the individual-blade equations, the
    frequency of each taken from its dominant fixed-frame harmonic,
    :func:`groundres.linear.floquet_modes.fixed_frame_exponents`; ``mode`` is then named
    from its fixed-frame shape as the multiblade modes are,
    :func:`~groundres.linear.floquet_modes.fixed_frame_modes`)."""

    damping_ratio: float
    speed: float
    mode: str
    growth_rate: float
    method: str = "multiblade"

    def to_dict(self) -> dict:
        """Strict JSON (no oscillatory mode: ``damping_ratio`` None)."""
        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        for k in ("damping_ratio", "speed", "growth_rate"):
            out[k] = json_number(out[k])
        return out


def _least_ratio(roots) -> tuple:
    """``(ratio, k)``: the least ``-Re s/|s|`` among the oscillatory roots, and which."""
    ratio = np.where(np.abs(roots.imag) > 1e-12, -roots.real / np.abs(roots), np.inf)
    k = int(np.argmin(ratio))
    return float(ratio[k]), k


def _refine(f, grid, i, ratio):
    """Bounded minimisation of ``f`` between the grid neighbours of the grid minimum
    ``grid[i]`` (value ``ratio``); ``(ratio, speed)``, never worse than the grid."""
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    if not b > a:
        return ratio, float(grid[i])
    from scipy.optimize import minimize_scalar

    res = minimize_scalar(f, bounds=(float(a), float(b)), method="bounded",
                          options={"xatol": 1e-10 * float(grid[-1])})
    return (float(res.fun), float(res.x)) if res.fun < ratio else (ratio, float(grid[i]))


def stability_margin(model, speeds, *, method: str = "auto") -> StabilityMargin:
    """Least damping ratio over the range of ``speeds`` (the grid minimum refined by a
    bounded scalar minimiser between its neighbours). Identical blades, n >= 3: the
    multiblade eigenvalues; otherwise the Floquet exponents (:class:`StabilityMargin`;
    ``method``: :func:`design_method`)."""
    ground = _ground(model)
    grid = check_speeds("speeds", speeds)
    if design_method(ground, method) == "floquet":
        _check_floquet(ground, "the stability margin by the Floquet analysis")
        return _floquet_margin(ground, grid)
    from .modes import modal_response, state_matrix_of

    resp = modal_response(ground, grid)
    ratio = resp.damping_ratio
    ratio = np.where(np.abs(resp.eigenvalues.imag) > 1e-12, ratio, np.inf)  # oscillatory
    i, j = np.unravel_index(int(np.argmin(ratio)), ratio.shape)

    def roots(w):
        return np.linalg.eigvals(state_matrix_of(*ground.multiblade_mck(float(w))))

    best, speed = _refine(lambda w: _least_ratio(roots(w))[0], resp.speeds, i, ratio[i, j])
    at = roots(speed)
    return StabilityMargin(damping_ratio=best, speed=speed, mode=resp.labels[j],
                           growth_rate=float(at[_least_ratio(at)[1]].real))


def _floquet_margin(ground, grid) -> StabilityMargin:
    from .floquet_modes import fixed_frame_exponents, fixed_frame_modes

    values = [_least_ratio(fixed_frame_exponents(ground, float(w))) for w in grid]
    i = int(np.argmin([v[0] for v in values]))
    best, speed = _refine(lambda w: _least_ratio(fixed_frame_exponents(ground, w))[0],
                          grid, i, values[i][0])
    lam, names = fixed_frame_modes(ground, speed)
    k = _least_ratio(lam)[1]
    return StabilityMargin(damping_ratio=best, speed=speed, mode=names[k],
                           growth_rate=float(lam[k].real), method="floquet")


#: the parts of :func:`design`, in the order printed
PARTS = ("lag", "gear", "failed", "margin")


@dataclass(frozen=True)
class Design:
    """How much damping the model needs on ``speed_range``, how failed dampers change it,
    and its stability margin: the parts asked for (None for the others).

    ``status`` is ``SUCCESS`` when every part asked for succeeded, else ``FAILED``
    (``message`` names the part).
    """

    model: GroundModel = field(repr=False)
    speed_range: tuple
    lag: StabilisingDamping | None = None
    gear: StabilisingDamping | None = None
    failed: FailedDamperStudy | None = None
    margin: StabilityMargin | None = None
    chosen: str | None = field(default=None, repr=False)   # the method design was given

    @property
    def method(self) -> str:
        """The route of the lag, gear and margin parts: ``"multiblade"`` (identical blades,
        n >= 3) or ``"floquet"`` (the failed-damper study is Floquet on either); the one
        :func:`design` was given, else the model's own."""
        return self.chosen or design_method(self.model)

    @property
    def status(self) -> Status:
        bad = [p for p in ("lag", "gear") if getattr(self, p) is not None
               and not getattr(self, p).success
               and getattr(self, p).status is not Status.NOT_APPLICABLE]
        return Status.FAILED if bad else Status.SUCCESS

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def message(self) -> str:
        bad = [f"{p}: {getattr(self, p).message}" for p in ("lag", "gear")
               if getattr(self, p) is not None and not getattr(self, p).success]
        return "; ".join(bad) if bad else self.status.message

    def to_dict(self) -> dict:
        return {"speed_range": json_number(self.speed_range), "method": self.method,
                "status": self.status.code, "success": self.success,
                "message": self.message} | {
            p: (None if getattr(self, p) is None else getattr(self, p).to_dict())
            for p in PARTS}


def design(model, lo: float | None = None, hi: float | None = None, *, rpm=None, parts=PARTS,
           n_speeds: int = 200, method: str = "auto") -> Design:
    """The design answers for ``model`` on ``[lo, hi]`` (default ``model.speed_range``).

    Parameters
    ----------
    model : GroundModel
    lo, hi : float, optional
        Speed range in the model's unit.
    rpm : (float, float), optional
        Instead of ``lo, hi``, the range in rpm (a model in SI units).
    parts : str or sequence of {"lag", "gear", "failed", "margin"}
        One part's name, or several.
        ``lag``: the least lag damper on every blade with no unstable speed
        (:func:`stabilising_damping`); ``gear``: the least factor on the gear damping;
        ``failed``: each blade's lag damper degraded to 50, 25, 10 and 0 % in turn and
        every blade's together (:func:`failed_damper_study`); ``margin``: the least
        damping ratio of any mode and where (:func:`stability_margin`, on ``n_speeds``
        speeds).
    method : {"auto", "multiblade", "floquet"}
        The linear method of the lag, gear and margin parts (:func:`design_method`; the
        failed-damper study is Floquet's, its blades differ); recorded as ``method``.
    """
    g = as_model(model)
    lo, hi = model_range(g, lo, hi, rpm)
    method = design_method(g, method)
    try:
        parts = (parts,) if isinstance(parts, str) else tuple(parts)   # "lag" is one part
    except TypeError:           # not a sequence (a number, None): no part named
        raise ModelError(f"parts must be one of {', '.join(PARTS)} or a sequence of them, "
                         f"got {parts!r}"[:200]) from None
    bad = [p for p in parts if not isinstance(p, str) or p not in PARTS]
    if bad or not parts:
        raise ModelError(f"parts must be from {', '.join(PARTS)}, got {list(parts)!r}")
    check_distinct("parts", parts, list(parts), "names a part")
    grid = np.linspace(lo, hi, check_count("n_speeds", n_speeds, 2, MAX_GRID))
    # refused before any part is computed (the study came third, after lag and gear)
    floquet = [p for p in parts if p == "failed" or method == "floquet"]
    problem = floquet_problem(g, "the " + ", ".join(
        {"failed": "failed-damper study", "lag": "least lag damping", "gear":
         "least gear damping", "margin": "stability margin"}[p] for p in floquet)) \
        if floquet else None
    if problem is not None:
        rest = [p for p in PARTS if p not in floquet and p in parts] or \
            ([p for p in PARTS if p != "failed"] if method == "multiblade" else [])
        raise ModelError(problem + (f"; the other parts take it: {', '.join(rest)} "
                                    f"(--only {','.join(rest)})" if rest else ""))
    return Design(model=g, speed_range=(lo, hi),
                  lag=stabilising_damping(g, "lag", lo, hi, method=method)
                  if "lag" in parts else None,
                  gear=stabilising_damping(g, "gear", lo, hi, method=method)
                  if "gear" in parts else None,
                  failed=(failed_damper_study(g, lo, hi, all_blades=True)
                          if "failed" in parts else None),
                  margin=stability_margin(g, grid, method=method) if "margin" in parts
                  else None, chosen=method)
