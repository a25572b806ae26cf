"""The report's nonlinear sections for a general model, and the ``[report]`` table.

A model not of the paper's form (fuselage in x and y, modal, roll or pitch) has
its limit cycles from the equivalent linearisation of every nonlinear element
(:mod:`groundres.nonlinear.equivalent`), checked against simulation of its
individual-blade equations (:mod:`groundres.timedomain.elcheck`), and where a
stable rest state and a stable cycle coexist the basin threshold between them
(:mod:`groundres.timedomain.ground_threshold`). The ``lco``, ``junction`` and
``df`` entries of the page dispatch here (:func:`lco_any`, ...) for such a
model and to :mod:`groundres.report.sections` for the paper's.

A model file may ask for more in a ``[report]`` table (read here from the raw
file; :func:`groundres.io.load_model` accepts and ignores it)::

    [report]
    spinup = {rpm_from = 150.0, rpm_to = 350.0, rate_rpm_s = 2.0}
    reliability = {samples = 2000}     # needs the file's [uncertainty] table

(a nondimensional file: ``spinup = {omega_from, omega_to, rate}``). Layout
only: the numbers come from the engines named above and from
:func:`groundres.timedomain.spinup.spinup` and
:func:`groundres.studies.reliability.reliability`.
"""

from __future__ import annotations

import html
import math
import tomllib
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.units import rad_s_to_hz, rad_s_to_rpm, rpm_to_rad_s
from ..validation import check_int, check_real
from .common import Context, NotApplicable, figure, table

__all__ = ["ReportContext", "read_report_options", "lco_any", "junction_any", "df_any",
           "spinup_section", "reliability_section", "general_lco_section",
           "el_check_section", "REPORT_KEYS"]

#: ``[report]`` keys -> the keys of their inline tables (required, optional)
REPORT_KEYS = {"spinup": ({"rpm_from", "rpm_to", "rate_rpm_s"}, {"omega_from", "omega_to",
                                                                  "rate"}),
               "reliability": (set(), {"samples", "seed"})}
_N_LCO, _N_LCO_FLOQUET = 15, 10      # EL speeds: ~1-3 s each, ~7 s each (Floquet)


@dataclass(frozen=True)
class ReportContext(Context):
    """:class:`~groundres.report.common.Context` with the model file and its ``[report]``."""

    model_file: str | None = None
    options: dict = field(default_factory=dict)


def read_report_options(path, example=None) -> dict:
    """The ``[report]`` table of the model file ``path`` (``{}`` if none), validated.

    Keys, types and values are checked here, before anything is computed: the
    ramp's speeds and rate in the ranges of ``groundres spinup`` (speeds in
    ``(0, 1e5]`` rpm or ``(0, 1e3]`` omega~, rate in ``(0, 1e6]``, the two speeds
    different), ``samples`` an integer >= 1 and ``seed`` >= 0 as
    :func:`~groundres.studies.reliability.reliability` takes them. With
    ``example`` (the file's model) the ramp's units must be the model's, and
    ``reliability`` needs the file's ``[uncertainty]`` table
    (:func:`~groundres.studies.uncertainty.read_uncertainty`, read here; the
    section uses it from :attr:`ReportContext.options`).

    Raises
    ------
    ModelError
        One line naming the file, the key, the value and the allowed range.
    """
    if path is None:
        return {}
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ModelError(f"{path}: cannot read the [report] table: {exc}") from None
    rep = data.get("report", {})
    if not isinstance(rep, dict):
        raise ModelError(f"{path}: [report]: must be a table, got {rep!r}")
    out = {}
    for key, value in rep.items():
        if key not in REPORT_KEYS:
            raise ModelError(f"{path}: [report] {key}: unknown key; allowed keys: "
                             f"{', '.join(sorted(REPORT_KEYS))}")
        if not isinstance(value, dict):
            raise ModelError(f"{path}: [report] {key}: must be a table, got {value!r}")
        si, other = REPORT_KEYS[key]
        keys = set(value)
        if key == "spinup" and keys not in (si, other):
            raise ModelError(f"{path}: [report] spinup: give {', '.join(sorted(si))} (a "
                             f"helicopter) or {', '.join(sorted(other))}, got "
                             f"{', '.join(sorted(keys)) or 'nothing'}")
        if key == "reliability" and not keys <= other:
            raise ModelError(f"{path}: [report] reliability: allowed keys: "
                             f"{', '.join(sorted(other))}")
        for k, v in value.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ModelError(f"{path}: [report] {key} {k}: must be a number, got {v!r}")
        out[key] = (_check_ramp(path, value) if key == "spinup" else
                    _check_sampling(path, value))
    if example is not None:
        _check_against_model(path, out, example)
    return out


#: The ramp's ranges, those of ``groundres spinup`` (cli/spinup.py): (largest speed,
#: largest rate), per unit of the ``[report] spinup`` keys.
_RAMP_LIMITS = {"rpm_from": 1e5, "rpm_to": 1e5, "rate_rpm_s": 1e6,
                "omega_from": 1e3, "omega_to": 1e3, "rate": 1e6}


def _check_ramp(path, value) -> dict:
    where = f"{path}: [report] spinup"
    out = {k: check_real(f"{where} {k}", v, 0.0, _RAMP_LIMITS[k], low_open=True)
           for k, v in value.items()}
    a, b = ("rpm_from", "rpm_to") if "rpm_from" in out else ("omega_from", "omega_to")
    if out[a] == out[b]:
        raise ModelError(f"{where}: {b} must differ from {a}, got {out[b]:g} for both")
    return out


def _check_sampling(path, value) -> dict:
    where = f"{path}: [report] reliability"
    out = dict(value)
    if "samples" in out:
        out["samples"] = check_int(f"{where} samples", out["samples"], 1)
    if "seed" in out:
        out["seed"] = check_int(f"{where} seed", out["seed"], 0)
    return out


def _check_against_model(path, options, example) -> None:
    """The ramp in the model's units; the ``[uncertainty]`` table read (into ``options``)."""
    from ..studies.uncertainty import read_uncertainty

    ramp = options.get("spinup")
    if ramp is not None:
        si = example.ground.units == "SI"
        if si != ("rpm_from" in ramp):
            given = ", ".join(sorted(ramp))
            want = ("rpm_from, rpm_to, rate_rpm_s (a helicopter file)" if si else
                    "omega_from, omega_to, rate (a nondimensional file)")
            raise ModelError(f"{path}: [report] spinup: {given} do not fit this model; "
                             f"give {want}")
    if "reliability" in options:
        try:
            unc = read_uncertainty(path, example)
        except ModelError as exc:
            reason = str(exc).removeprefix(f"{path}: ")
            raise ModelError(f"{path}: [report] reliability needs a valid [uncertainty] "
                             f"table: {reason}") from None
        options["reliability"] = options["reliability"] | {"uncertainty": unc}


def _general(ctx) -> bool:
    return ctx.model is None


def _si(ctx) -> bool:
    return ctx.ground.units == "SI"


def _speed(ctx, w) -> float:
    return float(rad_s_to_rpm(w)) if _si(ctx) else float(w)


def _unit(ctx) -> str:
    return "rpm" if _si(ctx) else "omega~"


# -- dispatch ---------------------------------------------------------------------------

def lco_any(ctx):
    """The paper's limit-cycle section, or the general model's."""
    from .sections import lco_section

    return general_lco_section(ctx) if _general(ctx) else lco_section(ctx)


def junction_any(ctx):
    from .sections import junction_section

    if _general(ctx):
        raise NotApplicable(
            "The branch junction (Fig. 13) is a result of the paper's model: a fuselage "
            "moving in x only with identical blades, whose left and right branches join at "
            "one blade damping. This model's fuselage moves in other directions too; its "
            "limit cycles are in the section above.")
    return junction_section(ctx)


def df_any(ctx):
    from .sections import df_section

    return el_check_section(ctx) if _general(ctx) else df_section(ctx)


# -- limit cycles ------------------------------------------------------------------------

def _require_elements(ctx):
    if not ctx.ground.elements:
        raise NotApplicable("This model has no nonlinear element (every damper and spring "
                            "is linear): the motion grows or decays as the linear section "
                            "says, with no limit cycle.")


def _response(ctx, bands):
    """EL cycles at the report's speeds; a speed that fails is recorded, not fatal."""
    from ..nonlinear.equivalent import EquivalentModel, EquivalentResponse, equivalent_cycles
    from ..nonlinear.speed_choice import cycle_speeds

    g = ctx.ground
    em = EquivalentModel(g)
    n = _N_LCO if g.has_multiblade_form else _N_LCO_FLOQUET
    speeds, at, failed = [], [], []
    for w in cycle_speeds(g, *ctx.speed_range, n, bands=bands):
        try:
            at.append(equivalent_cycles(em, float(w)))
            speeds.append(float(w))
        except Exception as exc:  # noqa: BLE001 - a sweep survives a bad point
            failed.append((float(w), f"{type(exc).__name__}: {exc}"))
    return EquivalentResponse(model=g, speeds=np.array(speeds), at_speed=tuple(at)), failed


def _cycle_rows(ctx, resp):
    si = _si(ctx)
    names = list(ctx.ground.fuselage.names)
    rows = []
    for cs in resp.at_speed:
        for c in cs:
            amps = [c.body_amplitudes[k] for k in names]
            rows.append([_speed(ctx, c.speed), float(rad_s_to_hz(c.frequency)) if si else
                         c.frequency] + amps + [math.degrees(c.lag_amplitude) if si else
                                                c.lag_amplitude,
                                                "stable" if c.stable else "unstable"])
    unit = " (m or rad)" if si else ""
    head = [_unit(ctx), "frequency, Hz" if si else "frequency"] + \
        [f"{k}{unit}" for k in names] + ["largest lag" + (", deg" if si else ", rad"),
                                         "cycle"]
    return head, rows


def general_lco_section(ctx):
    """Limit cycles by equivalent linearisation, and the basin threshold where bistable."""
    from ..linear import unstable_bands
    from ..plots.general_lco import general_lco_figure

    _require_elements(ctx)
    g = ctx.ground
    lo, hi = ctx.speed_range
    bands = unstable_bands(g, lo, hi)
    resp, failed = _response(ctx, bands)
    route = ("multiblade equations (constant coefficients)" if g.has_multiblade_form else
             "Floquet modes of the individual-blade equations (dissimilar blades)")
    out = [f"<p>Every limit cycle at {resp.speeds.size} speeds by equivalent linearisation: "
           "each nonlinear element replaced by the stiffness and damping that match, on "
           "average over the motion it sees, the force of its law (the paper's describing "
           "function, Eq. 24, generalised to a two-frequency motion); a cycle is a neutral "
           f"mode of the resulting linear model ({route}). Stability by Loeb's criterion "
           "(a growing amplitude must decay) with every other mode stable. Shaded: the "
           "rest state is linearly unstable.</p>"]
    for w, why in failed:
        out.append(f'<p class="warn">At {_speed(ctx, w):.4g} {_unit(ctx)} the equivalent '
                   f"linearisation failed: {html.escape(why)}</p>")
    if resp.speeds.size:
        out.append(figure(ctx, lambda: general_lco_figure(resp, bands),
                          "Limit-cycle amplitudes against rotor speed (equivalent "
                          "linearisation): stable filled and solid, unstable open and "
                          "dashed; shaded where rest is linearly unstable."))
    head, rows = _cycle_rows(ctx, resp)
    out.append(table(head, rows) if rows else
               '<p class="ok">No limit cycle at any speed of the scan.</p>')
    thr_html, thresholds = _threshold_part(ctx, resp, bands)
    out.append(thr_html)
    stable = [c for c in resp.cycles if c.stable]
    top = max(stable, key=lambda c: c.lag_amplitude, default=None)
    summary = {"n_speeds": int(resp.speeds.size), "n_cycles": len(resp.cycles),
               "n_stable": len(stable), "failed_speeds": [w for w, _ in failed],
               "cycles": [c.to_dict(g.units) for c in resp.cycles],
               "bands": [b.as_list() for b in bands], "thresholds": thresholds,
               "largest_stable": None if top is None else top.to_dict(g.units)}
    return "".join(out), summary


# -- the basin threshold -------------------------------------------------------------------

def _bistable(resp, bands):
    """Speeds where rest is linearly stable and an unstable cycle lies below a stable one:
    ``(cycles_at_speed, unstable, stable)``.

    Not :func:`groundres.timedomain.threshold.coexisting_pair`: that one enumerates the
    paper model's describing-function cycles (a Rotorcraft), these are the equivalent
    linearisation's of a GroundModel. The rule is the same (the nearest stable cycle
    above, ``above[0]``): with rest stable the basin boundary of rest is the lowest
    unstable cycle, and a start just beyond it ends on the next stable cycle up, not on
    a larger one behind a further unstable cycle. That nearest cycle sets the upper
    bracket of the bisection
    (:func:`~groundres.timedomain.ground_threshold.ground_threshold`)."""
    found = []
    for cs in resp.at_speed:
        if any(b.low <= cs.speed <= b.high for b in bands):
            continue
        for k, c in enumerate(cs.cycles):
            above = [d for d in cs.cycles[k + 1:] if d.stable]
            if not c.stable and above:
                found.append((cs, c, above[0]))
                break
    return found


def _threshold_part(ctx, resp, bands, count: int = 2):
    from ..timedomain.ground_threshold import cyclic_lag_direction, ground_threshold

    g = ctx.ground
    found = _bistable(resp, bands)
    out = ["<h3>Basin threshold</h3>"]
    if not found:
        out.append("<p>At no speed of the scan does a stable rest state coexist with a "
                   "stable limit cycle above an unstable one, so no disturbance size "
                   "separates rest from a cycle here: outside the shaded bands every "
                   "motion comes to rest, inside them every motion ends on the cycle.</p>")
        return "".join(out), []
    pick = [found[i] for i in np.unique(np.linspace(0, len(found) - 1, count).round()
                                        .astype(int))]
    si = _si(ctx)
    deg = math.degrees if si else (lambda v: v)
    rows, results = [], []
    for cs, unstable, stable in pick:
        lag_u, lag_s = deg(unstable.lag_amplitude), deg(stable.lag_amplitude)
        res = ground_threshold(g, cs.speed, low=0.25 * lag_u, high=max(lag_s, 2.0 * lag_u),
                               direction=cyclic_lag_direction(g.n_blades))
        results.append(res.to_dict())
        rows.append([_speed(ctx, cs.speed), lag_u, res.threshold if res.success else
                     res.status.code, lag_s, res.message])
    unit = "deg" if si else "rad"
    out.append(f"<p>Where the rest state is linearly stable but an unstable cycle lies below "
               "a stable one, a small disturbance dies out and a large one ends on the "
               "stable cycle. The threshold: the smallest start with the blades displaced in "
               "a cyclic pattern (blade k at A cos(2 pi (k-1)/n), fuselage at rest) whose "
               "simulated motion (individual-blade equations) reaches the cycle, by "
               f"bisection on A. Found at {len(found)} speed(s) of the scan; shown at "
               f"{len(pick)}.</p>")
    out.append(table([_unit(ctx), f"unstable cycle, largest lag, {unit}",
                      f"threshold A, {unit}", f"stable cycle, largest lag, {unit}",
                      "bisection"], rows))
    return "".join(out), results


# -- equivalent linearisation against simulation ------------------------------------------

def el_check_section(ctx):
    """The EL cycles against simulation of the individual-blade equations."""
    from ..nonlinear.speed_choice import stable_cycle_speeds

    try:
        from ..timedomain.elcheck import el_vs_exact
    except ImportError:
        raise NotApplicable("The check of the equivalent linearisation against simulation "
                            "(groundres.timedomain.elcheck) is not in this installation.") \
            from None
    _require_elements(ctx)
    speeds = stable_cycle_speeds(ctx.ground, *ctx.speed_range, ctx.df_speeds)
    cmp = el_vs_exact(ctx.ground, speeds)
    rows = cmp.table_rows()
    out = ["<p>The equivalent-linearisation (EL) cycle at a few speeds against a time "
           "simulation of the nonlinear individual-blade equations (compiled integrator, "
           "linear blade kinematics), started on the EL cycle. Errors are of the EL "
           "amplitudes and frequency relative to the simulated steady state.</p>"]
    if rows:
        head = list(rows[0])
        out.append(table(head, [[_cell(r.get(k)) for k in head] for r in rows]))
    verdicts = [r.verdict for r in cmp.rows]
    errors = [abs(e) for r in cmp.rows for e in r.errors.values() if e is not None]
    return "".join(out), {"n_compared": len(cmp.rows), "verdicts": verdicts,
                          "max_error_percent": max(errors) if errors else None}


def _cell(v):
    if v is None or isinstance(v, (str, bool, int, float, np.floating, np.integer, np.bool_)):
        return v
    return str(v)


# -- sections the model file asks for -------------------------------------------------------

def _ramp(opts):
    """``(from, to, rate)`` in the model's units (checked by :func:`read_report_options`)."""
    if "rpm_from" in opts:
        return tuple(float(rpm_to_rad_s(opts[k])) for k in ("rpm_from", "rpm_to",
                                                            "rate_rpm_s"))
    return float(opts["omega_from"]), float(opts["omega_to"]), float(opts["rate"])


def spinup_section(ctx):
    """A spin-up (or run-down) along the ramp of ``[report] spinup``."""
    from ..plots.spinup import spinup_figure
    from ..timedomain.ramp import spinup

    opts = ctx.options.get("spinup")
    if opts is None:
        raise NotApplicable("The model file has no [report] spinup table.")
    w0, w1, rate = _ramp(opts)
    res = spinup(ctx.ground, w0, w1, rate)
    d = res.to_dict()
    si = _si(ctx)
    amp = "m" if si else "(model units)"
    way = "spin-up" if w1 > w0 else "run-down"
    jumps = ", ".join(f"{_speed(ctx, j.speed):.4g}" for j in res.jumps) or "none"
    out = [f"<p>A {way} from {_speed(ctx, w0):.4g} to {_speed(ctx, w1):.4g} {_unit(ctx)} at "
           f"{_speed(ctx, rate):.4g} {_unit(ctx)}{'/s' if si else ' per unit time'}, the "
           "individual-blade equations with the rotor speed prescribed (the W' terms "
           "included), from a small fuselage displacement; then the final speed held until "
           "the final state is decided.</p>",
           table(["peak amplitude " + amp, f"at {_unit(ctx)}", "peak lag" +
                  (", deg" if si else ", rad"), "final state", "final amplitude " + amp,
                  f"envelope jumps at {_unit(ctx)}", "status"],
                 [[res.peak_amplitude, _speed(ctx, res.peak_speed),
                   math.degrees(res.peak_lag) if si else res.peak_lag,
                   res.final_state.replace("_", " "), res.final_amplitude, jumps,
                   res.status.code]])]
    if not res.success:
        out.append(f'<p class="warn">{html.escape(res.message)}</p>')
    out.append(figure(ctx, lambda: spinup_figure(res), f"The {way}: envelope of the fuselage "
                      "motion against rotor speed, and the history."))
    return "".join(out), d


def reliability_section(ctx):
    """The probability of linear instability with the file's ``[uncertainty]`` table."""
    from ..studies.reliability import reliability
    from ..studies.uncertainty import read_uncertainty

    opts = ctx.options.get("reliability")
    if opts is None:
        raise NotApplicable("The model file has no [report] reliability table.")
    unc = opts.get("uncertainty")
    if unc is None:                         # options read without the model
        unc = read_uncertainty(ctx.model_file, ctx.example)
    lo, hi = ctx.speed_range
    speeds = np.linspace(lo, hi, 36)
    samples = int(opts.get("samples", unc.samples or 1024))
    seed = opts.get("seed", unc.seed if unc.seed is not None else 0)
    with warnings.catch_warnings(record=True) as caught:    # a note on the page instead
        warnings.simplefilter("always", UserWarning)
        res = reliability(ctx.example, unc, speeds, samples=samples, seed=int(seed),
                          sobol_samples=0)
    notes = list(dict.fromkeys(str(w.message) for w in caught
                               if issubclass(w.category, UserWarning)))
    any_ = res.anywhere
    k = int(np.argmax(res.probability))
    pick = np.unique(np.linspace(0, speeds.size - 1, 9).round().astype(int))
    rows = [[_speed(ctx, speeds[i]), res.probability[i], res.lower[i], res.upper[i]]
            for i in pick]
    out = [f"<p>{res.n} samples ({res.method}) of the uncertain parameters of the file's "
           "[uncertainty] table; each sample's linear stability at 36 speeds (multiblade "
           "eigenvalues; Floquet for a failed damper). Probability of instability somewhere "
           f"on the range: <b>{any_.estimate:.4g}</b> ({100 * res.confidence:.0f} % "
           f"interval {any_.low:.4g} to {any_.high:.4g}); largest at one speed "
           f"{res.probability[k]:.4g} at {_speed(ctx, speeds[k]):.4g} {_unit(ctx)}.</p>",
           table([_unit(ctx), "P(unstable)", "lower", "upper"], rows)]
    out += [f'<p class="note">Note: {html.escape(n.rstrip("."))}.</p>' for n in notes]
    if not res.success:
        out.append(f'<p class="warn">{html.escape(res.message)}</p>')
    return "".join(out), {"samples": res.n, "anywhere": any_.estimate,
                          "anywhere_interval": [any_.low, any_.high],
                          "peak_probability": float(res.probability[k]),
                          "peak_at": _speed(ctx, speeds[k]), "status": res.status.code,
                          "speeds": [_speed(ctx, w) for w in speeds],
                          "probability": res.probability.tolist()}
