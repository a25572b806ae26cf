"""The report's nonlinear sections for a general model.

A model not of the paper's form (fuselage in x and y, modal, roll or pitch) has
its limit cycles from the equivalent linearisation of every nonlinear element
(:mod:`groundres.nonlinear.equivalent`), checked against simulation of its
individual-blade equations (:mod:`groundres.timedomain.elcheck`), and where a
stable rest state and a stable cycle coexist the basin threshold between them
(:mod:`groundres.timedomain.ground_threshold`). The ``lco``, ``junction`` and
``df`` entries of the page dispatch here (:func:`lco_any`, ...) for such a
model and to :mod:`groundres.report.sections` for the paper's.

The ``[report]`` table of a model file is read in :mod:`groundres.report.options`
and its sections (spin-up, reliability) are in :mod:`groundres.report.requested`;
both are re-exported here.
"""

from __future__ import annotations

import html
import math

import numpy as np

from ..model.units import rad_s_to_hz
from .common import NotApplicable, figure, table
from .options import REPORT_KEYS, ReportContext, read_report_options
from .requested import reliability_section, spinup_section
from .speed_units import is_si, shown_speed, speed_unit

__all__ = ["ReportContext", "read_report_options", "lco_any", "junction_any", "df_any",
           "spinup_section", "reliability_section", "general_lco_section",
           "el_check_section", "REPORT_KEYS"]

_N_LCO, _N_LCO_FLOQUET = 15, 10      # EL speeds: ~1-3 s each, ~7 s each (Floquet)


def _general(ctx) -> bool:
    return ctx.model is None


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
    si = is_si(ctx)
    names = list(ctx.ground.fuselage.names)
    rows = []
    for cs in resp.at_speed:
        for c in cs:
            amps = [c.body_amplitudes[k] for k in names]
            rows.append([shown_speed(ctx, c.speed), float(rad_s_to_hz(c.frequency)) if si else
                         c.frequency] + amps + [math.degrees(c.lag_amplitude) if si else
                                                c.lag_amplitude,
                                                "stable" if c.stable else "unstable"])
    unit = " (m or rad)" if si else ""
    head = [speed_unit(ctx), "frequency, Hz" if si else "frequency"] + \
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
        out.append(f'<p class="warn">At {shown_speed(ctx, w):.4g} {speed_unit(ctx)} the '
                   f"equivalent linearisation failed: {html.escape(why)}</p>")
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
    paper model's describing-function cycles (a PaperForm), these are the equivalent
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
    si = is_si(ctx)
    deg = math.degrees if si else (lambda v: v)
    rows, results = [], []
    for cs, unstable, stable in pick:
        lag_u, lag_s = deg(unstable.lag_amplitude), deg(stable.lag_amplitude)
        res = ground_threshold(g, cs.speed, low=0.25 * lag_u, high=max(lag_s, 2.0 * lag_u),
                               direction=cyclic_lag_direction(g.n_blades))
        results.append(res.to_dict())
        rows.append([shown_speed(ctx, cs.speed), lag_u, res.threshold if res.success else
                     res.status.code, lag_s, res.message])
    unit = "deg" if si else "rad"
    out.append(f"<p>Where the rest state is linearly stable but an unstable cycle lies below "
               "a stable one, a small disturbance dies out and a large one ends on the "
               "stable cycle. The threshold: the smallest start with the blades displaced in "
               "a cyclic pattern (blade k at A cos(2 pi (k-1)/n), fuselage at rest) whose "
               "simulated motion (individual-blade equations) reaches the cycle, by "
               f"bisection on A. Found at {len(found)} speed(s) of the scan; shown at "
               f"{len(pick)}.</p>")
    out.append(table([speed_unit(ctx), f"unstable cycle, largest lag, {unit}",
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
