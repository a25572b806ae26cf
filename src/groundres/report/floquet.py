"""Report pieces from the individual-blade linear equations (1)-(2) (Floquet theory).

Used where the multiblade transform does not hold (dissimilar blades: a
degraded or failed lag damper) and, for a rotor with identical blades, to show
what one degraded lag damper does to the unstable bands.
"""

from __future__ import annotations

import math

from .common import Context, fig, figure, table

__all__ = ["floquet_linear_section", "degradation_table", "band_rows"]

#: remaining fraction of one blade's lag damping in the degradation table
FRACTIONS = (1.0, 0.5, 0.25, 0.1, 0.0)


def band_rows(bands, u):
    """Table head and rows of unstable bands, with rpm and amplitude doubling time."""
    head = ["omega~1", "omega~2", "peak growth Re s", "at omega~"]
    rows = [[b.low, b.high, b.peak_growth, b.peak_omega] for b in bands]
    if u.on:
        head += ["rpm 1", "rpm 2", "peak growth, 1/s", "doubling time, s"]
        rows = [r + [u.rpm(b.low), u.rpm(b.high), b.peak_growth * u.heli.p0,
                     math.log(2.0) / (b.peak_growth * u.heli.p0)]
                for r, b in zip(rows, bands)]
    return head, rows


def floquet_linear_section(ctx: Context):
    """Linear stability of a dissimilar rotor by Floquet multipliers of Eqs. (1)-(2)."""
    from ..linear.floquet import floquet_bands, floquet_response

    m, u = ctx.model, ctx.units
    resp = floquet_response(m, ctx.grid(120))
    bands = floquet_bands(m, *ctx.omega_range)
    damp = ", ".join(f"{b:.4g}" for b in m.blade_dampings)
    out = [f"<p>The blades differ (nb~ = {damp}), so the multiblade transform does not hold: "
           "stability from the Floquet multipliers of the individual-blade equations (1)-(2) "
           "(periodic coefficients, monodromy matrix over one revolution). Band edges "
           "root-found to 1e-9.</p>"]
    head, rows = band_rows(bands, u)
    out.append(table(head, rows) if bands else
               '<p class="ok">No unstable band on the range.</p>')
    out.append(figure(ctx, lambda: fig("floquet_figure", resp),
                      "Real parts of the Floquet exponents against rotor speed (Eqs. 1-2)."))
    return "".join(out), {"bands": [b.as_list() for b in bands], "method": "floquet"}


def degradation_table(ctx: Context) -> str:
    """Unstable bands as one blade's lag damper degrades (Eqs. 1-2; n >= 3 blades)."""
    from ..linear.floquet import damper_degradation

    m, u = ctx.model, ctx.units
    deg = damper_degradation(m, FRACTIONS, *ctx.omega_range)
    head = ["blade 1 lag damping", "unstable bands omega~", "peak growth Re s"]
    if u.on:
        head += ["bands, rpm", "doubling time, s"]
    rows = []
    for f, bands in zip(deg.fractions, deg.bands):
        spans = "; ".join(f"{b.low:.4g}-{b.high:.4g}" for b in bands) or "stable"
        peak = max((b.peak_growth for b in bands), default=math.nan)
        row = [f"{100 * f:.0f} %", spans, peak]
        if u.on:
            row += ["; ".join(f"{u.rpm(b.low):.4g}-{u.rpm(b.high):.4g}" for b in bands) or
                    "stable", math.log(2.0) / (peak * u.heli.p0) if bands else math.nan]
        rows.append(row)
    return ("<h3>One lag damper degraded</h3><p>The other blades intact, blade 1's lag damper "
            "at a fraction of its nominal value (a certification case); individual-blade "
            "equations (1)-(2), Floquet multipliers.</p>" + table(head, rows))
