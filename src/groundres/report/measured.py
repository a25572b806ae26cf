"""The report's "measured against predicted" section: identified ground-run modes on the
model's predicted damping diagram.

:func:`measured_section` takes an identified speed sweep
(:func:`groundres.identify.sweep.identify_sweep`) and the model, matches each measured mode to
the predicted one nearest it at its speed (:func:`groundres.identify.sweep.compare_sweep`), and
returns the section's HTML: the damping and frequency diagram (predicted lines, measured
points with 95 % intervals), a table of every measured mode beside its prediction, and
what the identification warned of. Layout only; the numbers come from
:mod:`groundres.identify`.
"""

from __future__ import annotations

import html
import math

from .common import table

__all__ = ["measured_section"]


def _row(ident, mode, name, pole):
    z, f = mode.damping_ratio, mode.frequency
    pz = None if pole is None else -pole.real / abs(pole)
    pf = None if pole is None else pole.imag
    inside = None if pz is None else bool(z.ci95[0] <= pz <= z.ci95[1])
    mb = mode.moving_block
    mbz = None if mb is None or mb.damping_ratio is None else mb.damping_ratio.value
    return [html.escape(ident.source),
            None if ident.speed is None else ident.speed * 30.0 / math.pi,
            name or "unmatched", f.value, pf, z.value, f"{z.ci95[0]:.4g} to {z.ci95[1]:.4g}",
            pz, "yes" if inside else ("no" if inside is False else "-"), mbz]


def measured_section(sweep, model, *, figures: bool = True) -> str:
    """HTML of the "measured against predicted" section.

    Parameters
    ----------
    sweep : groundres.identify.sweep.Sweep
        The identified records.
    model : GroundModel
        The model whose prediction they are set against.
    figures : bool
        Embed the diagram (a base64 PNG).
    """
    from ..identify.sweep import compare_sweep

    comparison = compare_sweep(sweep, model)
    parts = ['<section id="measured"><h2>Measured against predicted</h2>',
             f"<p>{len(sweep.identifications)} record(s) identified (ERA with a "
             "stabilisation diagram, refined by least squares; moving-block analysis as a "
             f"cross-check), set against the predicted modes of "
             f"{html.escape(comparison.model_name)}. Intervals are 95 %.</p>"]
    if figures:
        from ..plots.identify import sweep_figure
        from ..plots.report_figs import png_base64

        data = png_base64(sweep_figure(comparison))
        parts.append(f'<figure><img alt="measured against predicted damping" '
                     f'src="data:image/png;base64,{data}"><figcaption>Damping ratio and '
                     f"damped frequency against rotor speed: predicted (lines) and measured "
                     f"(points, 95 % intervals).</figcaption></figure>")
    headers = ["record", "rpm", "mode", "frequency rad/s", "predicted", "damping ratio",
               "95 % interval", "predicted", "prediction inside", "moving block"]
    parts.append(table(headers, [_row(*m) for m in comparison.matched]))
    warnings = [w for i in sweep.identifications for w in i.warnings] + [
        f"{i.source}, {m.frequency.value:.4g} rad/s: {w}"
        for i in sweep.identifications for m in i.modes for w in m.warnings]
    if warnings:
        parts.append("<ul>" + "".join(f"<li>{html.escape(w)}</li>" for w in warnings)
                     + "</ul>")
    parts.append("</section>")
    return "\n".join(parts)
