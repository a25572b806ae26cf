"""The sections of the HTML report that describe the model and its limit cycles, for any model.

Every ``*_section(ctx)`` returns ``(html, summary)``; ``summary`` is a small dict of the
key numbers (for ``Report.to_dict`` and the tests). The numbers come from the one
function per question (:func:`groundres.nonlinear.branches.branches`,
:func:`groundres.nonlinear.limit_cycles.limit_cycles`,
:func:`groundres.nonlinear.junction.branch_junction`); units as
:class:`~groundres.report.common.Context` states them.
"""

from __future__ import annotations

import html
import math

import numpy as np

from .common import Context, NotApplicable, figure, nothing, table

__all__ = ["model_section", "cycles_section", "junction_section"]

#: speeds of the limit-cycle scan where a model has no fast continuation
_SCAN = 15


def model_section(ctx: Context):
    g, out = ctx.model, []
    paper = g.paper
    if paper is not None:
        rows = [("epsilon", "hinged mass ratio n S^2/(2 I M)", paper.epsilon),
                ("nu0", "lag frequency parameter, nu0^2 = l_vh S / I", paper.nu0),
                ("n0~", "linear fuselage damping", paper.n0),
                ("nb~", "blade lag damping", paper.nb),
                ("pb0~", "nonrotating lag frequency / p0", paper.pb0),
                ("n", "blades", paper.n_blades),
                ("kappa", "gamma S / M (blade-angle scale)", paper.kappa),
                ("damper", "gear damper law F(x~')", paper.damper.name)]
        out.append("<p>The paper's nondimensional groups (fuselage in x only):</p>"
                   + table(["group", "meaning", "value"], rows))
    out.extend(_parts_tables(g, ctx.si))
    if ctx.si:
        sc = g.scales
        scales = [("p0 = sqrt(K/M) of the first coordinate", sc.speed, "rad/s")]
        if sc.length is not None:
            scales.append(("gamma = c_h/M (x~ = gamma x)", sc.length, "1/m"))
        out.append(table(["scale", "value", "unit"], scales))
    else:
        out.append(nothing("This model is nondimensional (no helicopter data): the results are "
                           "in the paper's scaled units (amplitudes x~ = gamma x, speeds "
                           "omega~ = Omega/p0); a model file in SI units gives metres, degrees "
                           "and rpm."))
    if g.elements:
        rows = [[e.label, e.law.name, ", ".join(f"{k} {v:g}" for k, v in e.law.to_dict().items()
                                                if k != "law" and isinstance(v, (int, float)))]
                for e in g.elements]
        out.append("<p>Nonlinear elements:</p>" + table(["where", "law", "parameters"], rows))
    lo, hi = ctx.speed_range
    unit = "rpm" if ctx.si else "omega~"
    out.append(f"<p>Rotor-speed range studied: {ctx.speed(lo):.4g} to {ctx.speed(hi):.4g} "
               f"{unit}.</p>")
    return "".join(out), {"dimensional": ctx.si, "coordinates": list(g.fuselage.names),
                          "paper_form": paper is not None}


def _parts_tables(g, si):
    """The fuselage coordinates and the blades (any fuselage)."""
    fus, mass = g.fuselage, g.body_mass
    rows = []
    for j, name in enumerate(fus.names):
        m, k, c = mass[j, j], fus.stiffness[j, j], fus.damping[j, j]
        w = math.sqrt(k / m) if k > 0 else 0.0
        zeta = c / (2.0 * math.sqrt(k * m)) if k > 0 else math.nan
        rows.append([name, m, k, c, w, zeta])
    u = ((", kg or kg m^2", ", N/m or N m/rad", ", N s/m or N m s/rad", ", rad/s") if si
         else ("", "", "", ""))
    out = [table(["fuselage coordinate", "mass with blades" + u[0], "gear stiffness" + u[1],
                  "gear damping" + u[2], "natural frequency" + u[3], "damping ratio"], rows)]
    r = g.rotor
    brows = []
    for k in range(1) if r.is_identical else range(r.n_blades):
        b = r.blades[k]
        nu0 = math.sqrt(b.hinge_offset * b.first_moment / b.inertia)
        brows.append(["every blade" if r.is_identical else str(k + 1), b.mass, b.first_moment,
                      b.inertia, b.hinge_offset, b.lag_spring, b.lag_damper, nu0])
    bu = ((", kg", ", kg m", ", kg m^2", ", m", ", N m/rad", ", N m s/rad") if si else ("",) * 6)
    out.append(f"<p>{r.n_blades} blades, equally spaced"
               f"{'' if r.is_identical else ', not identical'}:</p>"
               + table(["blade", "mass" + bu[0], "first moment S" + bu[1],
                        "lag inertia I" + bu[2], "hinge offset e" + bu[3],
                        "lag spring" + bu[4], "lag damper" + bu[5], "nu0 = sqrt(e S / I)"],
                       brows))
    return out


# -- limit cycles -------------------------------------------------------------------------
def cycles_section(ctx: Context):
    """Every limit cycle over the range, its stability, the branches and the jumps."""
    from ..linear.bands import unstable_bands
    from ..nonlinear.limit_cycles import methods_for

    g = ctx.model
    if not g.elements:
        raise NotApplicable("This model has no nonlinear element (every damper and spring is "
                            "linear): the motion grows or decays as the linear section says, "
                            "with no limit cycle to show.")
    bands = unstable_bands(g, *ctx.speed_range)
    method = methods_for(g)[0]
    if method in ("polynomial", "hb"):
        return _branches_part(ctx, bands)
    return _scan_part(ctx, bands, method)


def _method_text(method: str, g) -> str:
    if method == "polynomial":
        return ("the paper's describing function (Eqs. 22-28; the damper replaced by its "
                "equivalent damping, Eq. 24), every cycle the positive root of a polynomial in "
                "the frequency; branches traced by continuation through their folds")
    if method == "hb":
        kind = ("periodic, in multiblade coordinates" if g.is_autonomous else
                "quasi-periodic, on the torus of the self-excited frequency and the rotor "
                "speed")
        return ("harmonic balance of the exact equations (every element's law evaluated in "
                f"time; the steady states {kind}), stability from Hill's method or the "
                "torus's multipliers, branches continued in speed through their folds from "
                "the steady states at the centre of each unstable band (where the centre has "
                "none, at speeds across the band: a branch born at an edge may end inside "
                "it)")
    route = ("multiblade equations (constant coefficients)" if g.has_multiblade_form else
             "Floquet modes of the individual-blade equations (dissimilar blades)")
    return ("equivalent linearisation: each nonlinear element replaced by the stiffness and "
            "damping that match, on average over the motion it sees, the force of its law; a "
            f"cycle is a neutral mode of the resulting linear model ({route}), stable by "
            "Loeb's criterion")


def _no_cycle(ctx, bands) -> str:
    if not bands:
        return ("No limit cycle on the range: rest is linearly stable at every speed and no "
                "cycle (stable or unstable) was found, so every small motion dies out.")
    return ("No limit cycle was found on the range although rest is unstable in a band: the "
            "motion there grows beyond the range of the nonlinear dampers (see the check "
            "against simulation below).")


def _largest(ctx, cycles):
    stable = [c for c in cycles if c.stable]
    if not stable:
        return None
    # over the translations (x and y: Hammond's y is 2-5 times its x in the second band)
    names = ctx.model.fuselage.translations
    amp, name, top = max(((c.amplitudes.get(n, math.nan), n, c) for c in stable
                          for n in names), key=lambda t: t[0] if math.isfinite(t[0]) else -1)
    lag = top.lag_amplitude
    return {"speed": top.speed, "amplitude": amp, "coordinate": name,
            "lag_deg": math.degrees(lag) if math.isfinite(lag) else None}


def _branches_part(ctx, bands):
    from ..nonlinear.branches import branches
    from ..nonlinear.limit_cycles import limit_cycles

    g = ctx.model
    d = branches(g, *ctx.speed_range)
    out = [f"<p>Every limit cycle by {_method_text(d.method, g)}.</p>"]
    if not d.branches:
        out.append(nothing(_no_cycle(ctx, bands)))
        return "".join(out), {"n_branches": 0, "n_cycles": 0, "jumps": [],
                              "largest_stable": None}
    if not d.success:
        out.append(f'<p class="warn">{html.escape(d.message)}</p>')
    jumps = [j.to_dict() for j in d.jumps]
    out.append(figure(ctx, lambda: _figure(ctx, "branches_figure", d, bands),
                      "Limit-cycle amplitude against rotor speed (a panel per translation of "
                      "the fuselage): stable solid, unstable dashed; the jumps as arrows, on "
                      "the first panel; shaded where rest is unstable."))
    out.append(_folds_table(ctx, d.folds))
    out.append("<h3>Jumps</h3><p>Where a stable branch ends at a fold the response jumps to "
               "the nearest stable state at the same speed (a limit cycle or rest) as the "
               "rotor speed moves past the fold; where rest loses stability at a band edge "
               "with no small stable cycle growing from it, it jumps up to a large one.</p>"
               + _jumps_table(ctx, d.jumps))
    ctx.cache["branches"] = d
    if d.method == "polynomial":
        found = limit_cycles(g, ctx.grid(400))
        ctx.cache["cycles"] = found
        cycles = found.cycles
    else:
        cycles = _branch_points(g, d)
    out.append("<h3>Stable limit cycles at selected speeds</h3>" + _cycles_table(ctx, cycles))
    return "".join(out), {"n_branches": len(d.branches), "n_cycles": len(cycles),
                          "jumps": jumps, "folds": [f.speed for f in d.folds],
                          "largest_stable": _largest(ctx, cycles), "method": d.method}


def _branch_points(g, d) -> list:
    """The points of the harmonic-balance branches as LimitCycles (for the table)."""
    from ..nonlinear.limit_cycles import from_harmonic

    return [from_harmonic(c, float(c.speed)) for hb in d.raw for c in hb.cycles]


def _scan_part(ctx, bands, method):
    from ..nonlinear.limit_cycles import limit_cycles
    from ..nonlinear.speed_choice import cycle_speeds
    from ..plots.limit_cycles import limit_cycles_figure

    g = ctx.model
    speeds = cycle_speeds(g, *ctx.speed_range, _SCAN, bands=bands)
    result = limit_cycles(g, speeds, method=method)
    ctx.cache["cycles"] = result
    out = [f"<p>Every limit cycle at {speeds.size} speeds by {_method_text(method, g)}.</p>"]
    out += [f'<p class="warn">{html.escape(m)}</p>' for m in result.messages]
    if not result.cycles:
        out.append(nothing(_no_cycle(ctx, bands)))
    else:
        out.append(figure(ctx, lambda: limit_cycles_figure(result, bands=tuple(bands)),
                          "Limit-cycle amplitudes against rotor speed: stable filled and "
                          "solid, unstable open and dashed; shaded where rest is unstable."))
        out.append(_cycles_table(ctx, result.cycles, every=True))
    return "".join(out), {"n_speeds": int(speeds.size), "n_cycles": len(result.cycles),
                          "n_stable": sum(c.stable for c in result.cycles), "jumps": [],
                          "largest_stable": _largest(ctx, result.cycles), "method": method}


def _figure(ctx, name, *args):
    from ..plots import report_figs

    return getattr(report_figs, name)(*args, ctx.units)


def _folds_table(ctx, folds):
    if not folds:
        return "<p>No fold on any branch.</p>"
    rows = [[ctx.speed(f.speed), float(ctx.units.frequency(f.frequency)), f.amplitude]
            for f in folds]
    return "<h3>Folds (turning points)</h3>" + table(
        [ctx.speed_label, "frequency, " + ctx.units.block()["frequency"],
         f"amplitude, {ctx.length_label}"], rows)


def _jumps_table(ctx, jumps):
    if not jumps:
        return "<p>No jump: no fold where a branch changes stability, and no band edge " \
               "without a small stable cycle.</p>"
    rows = [["increasing" if j.direction == "increasing" else "decreasing", ctx.speed(j.speed),
             "band edge" if j.from_amplitude == 0.0 else "fold", j.from_amplitude,
             j.to_amplitude if math.isfinite(j.to_amplitude) else "grows"]
            for j in sorted(jumps, key=lambda j: (j.direction, j.speed))]
    return table(["rotor speed", ctx.speed_label, "where", f"amplitude before, "
                  f"{ctx.length_label}", f"amplitude after, {ctx.length_label}"], rows)


def _cycles_table(ctx, cycles, count: int = 8, every: bool = False):
    chosen = list(cycles) if every else [c for c in cycles if c.stable]
    if not chosen:
        return "<p>No stable limit cycle.</p>"
    if not every:
        chosen = [chosen[i] for i in np.unique(np.linspace(0, len(chosen) - 1, count)
                                               .round().astype(int))]
    names = list(ctx.model.fuselage.names)
    u = ctx.units
    rows, big = [], False
    for c in chosen:
        lag = math.degrees(c.lag_amplitude)
        big |= math.isfinite(lag) and lag > 30.0
        rows.append([ctx.speed(c.speed), float(u.frequency(c.frequency))]
                    + [c.amplitudes[k] for k in names] + [lag, "stable" if c.stable else
                                                          "unstable"])
    head = [ctx.speed_label, "frequency, " + u.block()["frequency"]] + \
        [f"{k} amplitude, {'rad' if k in ('roll', 'pitch') else ctx.length_label}"
         for k in names] + ["largest blade lag, deg", "cycle"]
    note = ('<p class="warn">Lag angles beyond about 30 deg are outside the small-angle '
            "model: read them as a violent resonance, not a prediction. The paper says the "
            "same of its own case (x up to 0.3 m, lag up to 360 deg: 'the results may not "
            "always be physically meaningful').</p>" if big else "")
    return table(head, rows) + note


# -- the junction -----------------------------------------------------------------------------
def junction_section(ctx: Context):
    from ..nonlinear.junction import branch_junction, junction_curve, junction_problem

    paper = ctx.model.paper
    if paper is None or not paper.is_isotropic:
        raise NotApplicable("The branch junction (the blade damping at which the left and "
                            "right limit-cycle branches join, Tongue 1984, Figs. 9, 12, 13) "
                            "is a question of the paper's form: a fuselage in x only with "
                            "identical blades and one gear damper; this model has none.")
    why = junction_problem(paper)
    if why is not None:
        # branch_junction's ModelError failed the report (exit 3): a two-bladed rotor, an
        # elastomer
        raise NotApplicable(f"{why[0].upper()}{why[1:]} (Tongue 1984, Figs. 9, 12, 13).")
    j = branch_junction(paper)
    if not j.success:
        return f'<p class="warn">Junction not found: {html.escape(j.message)}</p>', {
            "nb_critical": None}
    side = "separate (where they exist)" if paper.nb > j.nb else \
        "joined into one (no gap of zero-only response between them)"
    speed = ctx.speed(ctx.model.from_omega(j.omega))
    out = [f"<p>The left and right limit-cycle branches join at blade damping "
           f"<b>nb~ = {j.nb:.6f}</b> (the paper's 'bifurcation'), at "
           f"{speed:.4g} {'rpm' if ctx.si else 'omega~'}; it does not depend on n0~. With "
           f"the model's nb~ = {paper.nb:g} the branches are {side}.</p>"]
    if ctx.si:
        heli = ctx.model.parameters
        out.append(f"<p>As a lag damper: {heli.lag_damper_for(j.nb):.5g} N m s/rad.</p>")
    eps = np.linspace(max(0.2 * paper.epsilon, 1e-3), min(2.0 * paper.epsilon, 0.9), 9)
    curve = junction_curve(paper, eps, [paper.n0, 0.0, 2.0 * paper.n0 + 0.05])
    out.append(f"<p>Junction against epsilon (Fig. 13): nb~_crit = {curve.slope:.4f} eps + "
               f"{curve.intercept:.5f}, largest residual of the line {curve.max_residual:.2g}; "
               f"the n0~ rows coincide.</p>")
    out.append(figure(ctx, lambda: _figure(ctx, "junction_figure", curve, paper.epsilon, j),
                      "Junction blade damping against epsilon for three n0~ (Fig. 13)."))
    return "".join(out), {"nb_critical": j.nb, "omega": j.omega, "frequency": j.frequency}
