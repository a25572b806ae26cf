"""The report's linear section, for any model: bands, Coleman diagram, damping needed, failed dampers.

Layout only: the numbers come from :mod:`groundres.linear` (tracked modes,
unstable bands, :mod:`groundres.linear.design`). Speeds are in the model's unit
(omega~ for a nondimensional model, rad/s for a helicopter, shown in rpm).
"""

from __future__ import annotations

import html
import math

import numpy as np

from ..status import json_number
from .common import Context, figure, table

__all__ = ["linear_section"]


def _speed(ctx, w) -> float:
    return ctx.speed(w)


def _band_rows(ctx, bands):
    si = ctx.si
    head = (["band starts, rpm", "band ends, rpm", "peak growth rate, 1/s", "at, rpm",
             "amplitude doubles in, s"] if si else
            ["band starts, omega~", "band ends, omega~", "peak growth rate, 1/tau",
             "at, omega~"])
    rows = []
    for b in bands:
        row = [_speed(ctx, b.low), _speed(ctx, b.high), b.peak_growth, _speed(ctx, b.peak_speed)]
        if si:
            row.append(math.log(2.0) / b.peak_growth if b.peak_growth > 0 else math.nan)
        rows.append(row)
    return head, rows


def _skipped(problem: str) -> str:
    """The note a design paragraph leaves where its answer is not computed (the rotor has
    more blades than its Floquet analysis takes): the section keeps its bands."""
    return f'<p class="note">Not computed: {html.escape(problem)}.</p>'


def _damping_needed(ctx, lo, hi):
    from ..linear.design import design_method, floquet_problem, stabilising_damping

    problem = floquet_problem(ctx.model, "the least lag and gear damping by the Floquet "
                                         "analysis") \
        if design_method(ctx.model) == "floquet" else None
    if problem is not None:
        return _skipped(problem), {"lag_needed": None, "gear_needed": None,
                                   "nb_needed": None, "n0_needed": None}
    paper = ctx.model.paper if ctx.model.units == "scaled" else None
    lag = stabilising_damping(ctx.model, "lag", lo, hi)
    gear = stabilising_damping(ctx.model, "gear", lo, hi)
    items = []
    if lag.found:
        text = (f"blade damping nb~ &ge; {lag.nondimensional:.4g} (the model has "
                f"{paper.nb:.4g})" if paper else
                f"a lag damper on every blade of at least {lag.value:.4g} N m s/rad ("
                + ("each has" if lag.weakest is None else
                   f"the weakest, blade {lag.weakest + 1}, has")
                + f" {lag.current:.4g}: margin {lag.margin:.3g})"
                if ctx.si else f"lag damper &ge; {lag.value:.4g}")
        items.append(text + ", with the gear as it is")
    else:
        items.append(f"no lag damping stabilises every speed with the gear as it is "
                     f"({ctx.units.restated(lag.message)})")
    if gear.found:
        if paper:
            text = f"fuselage damping n0~ &ge; {gear.nondimensional:.4g} (the model has " \
                   f"{paper.n0:.4g})"
        else:
            names = ctx.model.fuselage.names
            unit = {"x": " N s/m", "y": " N s/m", "roll": " N m s/rad",
                    "pitch": " N m s/rad"}
            parts = ", ".join(f"{n} {c:.4g}{unit.get(n, '') if ctx.si else ''}"
                              for n, c in zip(names, gear.gear_damping))
            text = f"the gear damping times {gear.value:.3g} ({parts})"
        items.append(text + ", with the lag dampers as they are")
    else:
        items.append(f"no gear damping stabilises every speed with the lag dampers as they "
                     f"are ({ctx.units.restated(gear.message)})")
    html = ("<p>Linear stability over the whole range needs (each damping alone; the least "
            "value solved by Brent's method on the peak growth rate):</p><ul>"
            + "".join(f"<li>{t}.</li>" for t in items) + "</ul>")
    return html, {"lag_needed": lag.to_dict(), "gear_needed": gear.to_dict(),
                  "nb_needed": json_number(lag.nondimensional) if paper else None,
                  "n0_needed": json_number(gear.nondimensional) if paper else None}


def _failed_dampers(ctx, lo, hi, nominal_bands):
    from ..linear.design import DEGRADATION, failed_damper_study, floquet_problem

    problem = floquet_problem(ctx.model, "the failed-damper study")
    if problem is not None:
        return "<h3>Failed and degraded lag dampers</h3>" + _skipped(problem), None
    study = failed_damper_study(ctx.model, lo, hi)
    si = ctx.si
    unit = "rpm" if si else "omega~"

    def spans(bands):
        return "; ".join(f"{_speed(ctx, b.low):.4g}-{_speed(ctx, b.high):.4g}"
                         for b in bands) or "stable"

    head = ["blade", "its lag damper", f"unstable bands, {unit}",
            "peak growth rate" + (", 1/s" if si else ""), f"total width, {unit}"]
    rows = [["none (nominal)", "100 %", spans(nominal_bands),
             max((b.peak_growth for b in nominal_bands), default=math.nan),
             sum(_speed(ctx, b.high) - _speed(ctx, b.low) for b in nominal_bands)]]
    for c in study.cases:
        rows.append([("any one" if study.symmetric else str(c["blade"])),
                     f"{100 * c['fraction']:.0f} %", spans(c["bands"]),
                     c["peak_growth"] if math.isfinite(c["peak_growth"]) else math.nan,
                     sum(_speed(ctx, b.high) - _speed(ctx, b.low) for b in c["bands"])])
    worst = study.worst
    verdict = ("no lag damper to degrade (every one is zero)" if worst is None else
               "stable in every case" if not math.isfinite(worst["peak_growth"]) else
               f"worst: {'any one blade' if study.symmetric else 'blade ' + str(worst['blade'])}"
               f" at {100 * worst['fraction']:.0f} % (peak growth {worst['peak_growth']:.4g})")
    note = (" The blades are identical, so degrading any one of them gives the same bands "
            "(relabelling the blades is a shift of time)." if study.symmetric else "")
    fractions = ", ".join(f"{100 * f:.0f}" for f in DEGRADATION)
    text = (f"<h3>Failed and degraded lag dampers</h3><p>One blade's lag damper at {fractions} "
            "% of its value, the others intact: the rotor is then dissimilar and its stability "
            "comes from the Floquet multipliers of the individual-blade equations." + note +
            f" Result: {verdict}.</p>")
    return text + table(head, rows), study.to_dict()


def linear_section(ctx: Context):
    from ..linear.bands import linear_response, unstable_bands
    from ..linear.design import stability_margin

    g = ctx.model
    lo, hi = ctx.speed_range
    grid = np.linspace(lo, hi, 400)
    if g.has_multiblade_form:
        resp = linear_response(g, grid)
        bands = unstable_bands(g, lo, hi)
        out = ["<p>Eigenvalues of the multiblade equations (constant coefficients: the "
               "general form of Eqs. 7-9, with every fuselage coordinate and the collective "
               "and differential lag modes), the nonlinear dampers absent (small motion); "
               "modes followed from speed to speed by their shapes (MAC). A band is a "
               "rotor-speed interval where the zero solution is unstable; its edges are "
               "root-found to 1e-12.</p>"]
    else:
        resp = linear_response(g, np.linspace(lo, hi, 120))
        bands = unstable_bands(g, lo, hi)
        damp = ", ".join(f"{b:.4g}" for b in g.rotor.column("lag_damper"))
        out = [f"<p>The blades differ (lag dampers {damp}) or there are two, so the "
               "multiblade transform does not give constant coefficients: stability from "
               "the Floquet multipliers of the individual-blade equations (periodic "
               "coefficients, monodromy matrix over one revolution).</p>"]
    head, rows = _band_rows(ctx, bands)
    out.append(table(head, rows) if bands else
               '<p class="ok">No unstable band: rest is linearly stable over the whole '
               "range.</p>")
    margin_html, summary = _damping_needed(ctx, lo, hi)
    out.append(margin_html)
    if g.has_multiblade_form:
        m = stability_margin(g, grid)
        out.append(f"<p>Stability margin: the least damping ratio of any mode on the range "
                   f"is {m.damping_ratio:.4g} ({m.mode}, at {_speed(ctx, m.speed):.4g} "
                   f"{'rpm' if ctx.si else 'omega~'}).</p>")
        summary["margin"] = m.to_dict()
        from ..plots.linear import coleman_figure

        out.append(figure(ctx, lambda: coleman_figure(resp, rpm=ctx.si),
                          "Coleman diagram in the fixed and the rotating frame (solid: whirl "
                          "with the rotor, dashed: against it) and the growth rates."))
        fail_html, summary["failed_dampers"] = _failed_dampers(ctx, lo, hi, bands)
        out.append(fail_html)
    else:
        from ..plots.linear import floquet_figure

        out.append(figure(ctx, lambda: floquet_figure(resp),
                          "Real parts of the Floquet exponents against rotor speed."))
    summary.update(bands=[b.as_list() for b in bands],
                   bands_rpm=[[_speed(ctx, x) for x in b.as_list()] for b in bands]
                   if ctx.si else None,
                   method="multiblade" if g.has_multiblade_form else "floquet")
    return "".join(out), summary
