"""Shared pieces of the report: its context (the model and how numbers are stated), tables, figures.

Numbers are stated as :class:`groundres.io.units.Units` says (rpm, metres and degrees
for a model in SI units, the paper's scaled units otherwise), tables have headers in
words with their units, and every table sits in a scrolling box so that the page fits
a 1280 px screen and reflows on a 480 px one.
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass, field

import numpy as np

from ..io.units import Units

__all__ = ["Context", "table", "figure", "NotApplicable", "nothing", "glance", "CSS"]

CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:980px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em;margin-bottom:.2em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;
margin-top:1.8em}h3{font-size:1.05em;margin-top:1.2em}
.scroll{overflow-x:auto;max-width:100%}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:left}
th{background:#f3f3f3;font-weight:600;max-width:11em}
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
figure{margin:1em 0}img{max-width:100%;height:auto}figcaption{font-size:.85em;color:#555}
.note{background:#f6f8fa;padding:.5em .8em;border-left:4px solid #8aa}
.failed{background:#fff4e5;padding:.6em .9em;border-left:4px solid #e69a00}
.glance li{margin:.2em 0}.ok{color:#1a6e1a}.warn{color:#a15c00}.meta{color:#666;font-size:.85em}
nav ul{columns:2;font-size:.9em}
@media (max-width:600px){body{margin:1em auto;padding:0 .5em}nav ul{columns:1}
table{font-size:.8em}th,td{padding:.2em .35em}}
"""


@dataclass(frozen=True)
class Context:
    """What every section needs: the model, its speed range, how numbers are stated."""

    model: object
    speed_range: tuple
    n_speeds: int = 600
    check_speeds: int = 6
    figures: bool = True
    options: dict = field(default_factory=dict)
    model_file: str | None = None
    #: results one section computes and a later one reuses (the limit cycles of the scan)
    cache: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def units(self) -> Units:
        return Units(self.model)

    @property
    def si(self) -> bool:
        return self.model.units == "SI"

    def grid(self, n=None):
        return np.linspace(*self.speed_range, n or self.n_speeds)

    def speed(self, w) -> float:
        """A speed (model unit) as shown: rpm for an SI model, omega~ otherwise."""
        return float(self.units.speed(w))

    @property
    def speed_label(self) -> str:
        return "rotor speed, rpm" if self.si else "rotor speed, omega~"

    @property
    def length_label(self) -> str:
        return "m" if self.si else "x~ (scaled)"


def _fmt(x, digits=4):
    if isinstance(x, str):
        return html.escape(x)
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "&ndash;"
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    return f"{float(x):.{digits}g}"


def table(headers, rows, cls="data") -> str:
    """An HTML table in a scrolling box; cells are formatted numbers or escaped strings."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)

    def cell(c):
        num = not isinstance(c, str) or c.endswith("%")
        return f'<td class="num">{_fmt(c)}</td>' if num else f"<td>{_fmt(c)}</td>"
    body = "".join("<tr>" + "".join(cell(c) for c in r) + "</tr>" for r in rows)
    return (f'<div class="scroll"><table class="{cls}"><thead><tr>{head}</tr></thead>'
            f"<tbody>{body}</tbody></table></div>")


def figure(ctx: Context, build, caption: str) -> str:
    """An embedded PNG (base64 data URI) with its caption."""
    if not ctx.figures:
        return ""
    from ..plots.report_figs import png_base64

    data = png_base64(build())
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


class NotApplicable(Exception):
    """A section that does not apply to this model; the message says why (shown as a note)."""


def nothing(sentence: str) -> str:
    """A section (or part) with nothing to show: one sentence saying so and why."""
    return f'<p class="note">{html.escape(sentence)}</p>'


def glance(summary: dict, labels: dict, ctx: Context) -> str:
    """The findings in a few lines, for the top of the page (``labels``: per section key,
    its status as worded on the page, ``"ok"`` or else)."""
    unit = "rpm" if ctx.si else "omega~"
    items = []
    lin = summary.get("linear") or {}
    if "bands" in lin:
        spans = [f"{ctx.speed(lo):.4g}-{ctx.speed(hi):.4g} {unit}" for lo, hi in lin["bands"]]
        items.append("Linearly unstable: " + "; ".join(spans) if spans else
                     "No linear instability on the range.")
    cyc = summary.get("lco") or {}
    top = cyc.get("largest_stable")
    if top:
        items.append(f"Largest stable limit cycle: {top['amplitude']:.4g} {ctx.length_label} "
                     f"({top['coordinate']}) at {ctx.speed(top['speed']):.4g} {unit}"
                     + (f", largest blade lag {top['lag_deg']:.3g} deg"
                        if top.get("lag_deg") is not None else "") + ".")
    elif "n_cycles" in cyc:
        items.append("No stable limit cycle on the range.")
    for j in cyc.get("jumps", []):
        way = "increasing" if j["direction"] == "increasing" else "decreasing"
        to = ("a motion that grows (no stable state known)" if j["to_amplitude"] is None
              else f"{j['to_amplitude']:.3g} {ctx.length_label}")
        items.append(f"Jump with speed {way} at {ctx.speed(j['speed']):.4g} {unit}: "
                     f"{j['from_amplitude']:.3g} {ctx.length_label} to {to}.")
    jun = summary.get("junction") or {}
    if jun.get("nb_critical"):
        items.append(f"Branches join at blade damping nb~ = {jun['nb_critical']:.5g}.")
    chk = summary.get("check") or {}
    if chk.get("max_error_percent") is not None:
        lag = chk.get("max_lag_error_percent")
        items.append(f"Approximation against the exact answer: fuselage amplitude error up "
                     f"to {chk['max_error_percent']:.1f} %"
                     + (f" (largest blade lag: {lag:.1f} %)" if lag is not None else "")
                     + f", {chk['n_compared']} cycles at {chk['n_speeds']} speeds checked"
                     + (f" ({chk['n_unsettled']} whose exact answer did not settle not "
                        f"counted)" if chk.get("n_unsettled") else "") + ".")
    elif chk.get("n_unsettled"):
        # every exact answer was still drifting: no error counted, and none may be implied
        items.append(f"Approximation against the exact answer: not measured, the exact "
                     f"answer did not settle at any of the {chk['n_unsettled']} cycles "
                     f"checked; see the check section.")
    if chk.get("no_exact_cycle"):
        where = ", ".join(f"{ctx.speed(w):.4g}" for w in chk["no_exact_cycle"])
        items.append(f"The approximation's stable cycle at {where} {unit} has no counterpart in "
                     f"the exact equations (started on it, they do not settle on a cycle): "
                     f"it fails there, near its fold; see the check section.")
    items += [f"Section {k}: {v}." for k, v in labels.items() if v != "ok"]
    return "<ul class=\"glance\">" + "".join(f"<li>{html.escape(t)}</li>" for t in items) + \
        "</ul>"
