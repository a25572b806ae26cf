"""A self-contained HTML report of one model: every analysis on one page.

:func:`build_report` runs the analyses (linear bands, limit-cycle branches and
their stability, the jumps, the branch junction, the describing function
against simulation; :mod:`groundres.report.sections`, :mod:`groundres.report.linear`) and returns a
:class:`Report` whose ``html`` embeds every figure as a base64 PNG, so the file
can be mailed and opened anywhere without Python or network. A section that
fails shows the reason; the rest of the page is unaffected.
"""

from __future__ import annotations

import datetime
import html
import os
from dataclasses import dataclass, field

from ..errors import ModelError
from ..status import Status
from ..version import __version__
from ..model.examples import Example
from ..model.paper_form import PaperForm
from .common import NotApplicable, glance
from .linear import linear_section
from .nonlinear_general import (ReportContext, df_any, junction_any, lco_any,
                                read_report_options, reliability_section, spinup_section)
from .sections import model_section

__all__ = ["Report", "build_report", "write_report", "SECTIONS", "OPTIONAL_SECTIONS",
           "SECTION_LABELS"]

#: (key, title, builder), in page order. ``lco``, ``junction`` and ``df`` run the paper's
#: analyses on a model of its form and the general ones otherwise
#: (:mod:`groundres.report.nonlinear_general`).
SECTIONS = (
    ("model", "Model", model_section),
    ("linear", "Linear stability: unstable bands", linear_section),
    ("lco", "Limit cycles, stability and jumps", lco_any),
    ("junction", "Branch junction damping", junction_any),
    ("df", "Describing function against simulation", df_any),
)

#: Titles of a general model (not of the paper's form), where they differ.
_GENERAL_TITLES = {"df": "Equivalent linearisation against simulation"}

#: (key, title, builder): on the page only when the model file's ``[report]`` table asks.
OPTIONAL_SECTIONS = (
    ("spinup", "Spin-up through the band", spinup_section),
    ("reliability", "Reliability: probability of instability", reliability_section),
)

_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:980px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em;margin-bottom:.2em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;
margin-top:1.8em}h3{font-size:1.05em;margin-top:1.2em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:left}th{background:#f3f3f3}
td.num{text-align:right;font-variant-numeric:tabular-nums}
figure{margin:1em 0}img{max-width:100%;height:auto}figcaption{font-size:.85em;color:#555}
.note{background:#f6f8fa;padding:.5em .8em;border-left:4px solid #8aa}
.failed{background:#fff4e5;padding:.6em .9em;border-left:4px solid #e69a00}
.glance li{margin:.2em 0}.ok{color:#1a6e1a}.warn{color:#a15c00}.meta{color:#666;font-size:.85em}
nav ul{columns:2;font-size:.9em}
"""


#: How a section's status reads on the page and on the line ``groundres report`` prints.
SECTION_LABELS = {Status.SUCCESS: "ok", Status.NOT_APPLICABLE: "not applicable",
                  Status.FAILED: "failed"}


@dataclass(frozen=True)
class Report:
    """A rendered report.

    Attributes
    ----------
    html : str
        The whole page.
    title : str
    sections : dict
        Per section key, a :class:`~groundres.status.Status`: ``SUCCESS``,
        ``NOT_APPLICABLE`` (e.g. a multiblade analysis of a dissimilar rotor; the
        reason in ``messages``) or ``FAILED`` (the reason in ``messages``).
    messages : dict
        Per section key that did not succeed, the reason.
    summary : dict
        Key numbers per section (bands, junction nb~, jumps, ...).
    status : Status
        ``SUCCESS`` when no section failed (a section that does not apply is no
        failure), else ``FAILED``.
    message : str
        ``status.message``, or which sections failed and why.
    """

    html: str = field(repr=False)
    title: str
    sections: dict
    messages: dict
    summary: dict
    status: Status
    message: str

    @property
    def success(self) -> bool:
        return self.status.success

    def labels(self) -> dict:
        """Per section key, its status as the page words it (``"ok"``, ``"failed"``, ...)."""
        return {k: SECTION_LABELS[s] for k, s in self.sections.items()}

    def to_dict(self) -> dict:
        return {"title": self.title, "status": self.status.code, "success": self.success,
                "message": self.message,
                "sections": {k: s.code for k, s in self.sections.items()},
                "messages": dict(self.messages), "summary": dict(self.summary)}


def _overall(sections: dict, messages: dict) -> tuple[Status, str]:
    failed = [k for k, s in sections.items() if s is Status.FAILED]
    if not failed:
        return Status.SUCCESS, Status.SUCCESS.message
    return Status.FAILED, "; ".join(f"section {k} failed: {messages[k]}" for k in failed)


def _run_section(ctx, builder):
    try:
        body, summary = builder(ctx)
        return body, summary, Status.SUCCESS, ""
    except NotApplicable as exc:
        return (f'<p class="note">{html.escape(str(exc))}</p>', {}, Status.NOT_APPLICABLE,
                str(exc))
    except Exception as exc:  # noqa: BLE001 - one failed section must not lose the page
        reason = f"{type(exc).__name__}: {exc}"
        return (f'<p class="failed">This section failed: {html.escape(reason)}</p>', {},
                Status.FAILED, reason)


def build_report(example, *, n_speeds: int = 600, df_speeds: int = 6, tau: float = 1500.0,
                 figures: bool = True, sections=None, model_file=None) -> Report:
    """Run every analysis on ``example`` and render the page.

    Parameters
    ----------
    example : Example or PaperForm
        The model (an Example with a helicopter adds dimensional units).
    n_speeds : int
        Speeds of the linear/limit-cycle grids.
    df_speeds : int
        Speeds at which the describing function is checked against simulation.
    tau : float
        Length of each check simulation (nondimensional time).
    figures : bool
        Embed the figures (False: tables only, faster).
    sections : sequence of str, optional
        Subset of :data:`SECTIONS` and :data:`OPTIONAL_SECTIONS` keys.
    model_file : str or os.PathLike, optional
        The TOML file ``example`` was read from: its ``[report]`` table adds the
        :data:`OPTIONAL_SECTIONS` it names (read before anything is computed).
    """
    if isinstance(example, PaperForm):
        example = Example(name="model", model=example, omega_range=(0.5, 8.0), source="user")
    options = read_report_options(model_file, example)
    ctx = ReportContext(example=example, n_speeds=n_speeds, df_speeds=df_speeds, tau=tau,
                        figures=figures,
                        model_file=None if model_file is None else os.fspath(model_file),
                        options=options)
    title = f"Ground resonance report: {example.name}"
    status, messages, summary, parts, nav = {}, {}, {}, [], []
    asked = tuple(s for s in OPTIONAL_SECTIONS if s[0] in options)
    for key, heading, builder in SECTIONS + asked:
        if sections is not None and key not in sections:
            continue
        if example.model is None:
            heading = _GENERAL_TITLES.get(key, heading)
        body, summ, state, reason = _run_section(ctx, builder)
        status[key], summary[key] = state, summ
        if reason:
            messages[key] = reason
        nav.append(f'<li><a href="#{key}">{html.escape(heading)}</a></li>')
        parts.append(f'<section id="{key}"><h2>{html.escape(heading)}</h2>{body}</section>')
    labels = {k: SECTION_LABELS[s] for k, s in status.items()}
    head = f'<section id="glance"><h2>At a glance</h2>{glance(summary, labels, ctx.units)}' \
           f"</section>"
    page = _page(title, example, "".join(nav), head + "".join(parts))
    overall, message = _overall(status, messages)
    return Report(html=page, title=title, sections=status, messages=messages,
                  summary=summary, status=overall, message=message)


def _page(title, example, nav, body) -> str:
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    meta = (f"Model: {html.escape(example.name)} &mdash; {html.escape(example.source)}. "
            f"groundres {__version__}, {stamp}. Method: B. H. Tongue, Limit Cycle "
            f"Oscillations of a Nonlinear PaperForm Model, AIAA J. 22 (1984); equation "
            f"numbers refer to that paper.")
    return (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>"
            f"<h1>{html.escape(title)}</h1><p class=\"meta\">{meta}</p>"
            f"<nav><ul>{nav}</ul></nav>{body}</body></html>")


def _check_out(out: str) -> None:
    """Fail before computing when ``out`` cannot be written (minutes of work not lost)."""
    folder = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(folder):
        raise ModelError(f"--out {out!r}: folder {folder!r} does not exist")
    if os.path.isdir(out):
        raise ModelError(f"--out {out!r} is a folder; give the .html file to write")
    if not os.access(folder, os.W_OK):
        raise ModelError(f"--out {out!r}: folder {folder!r} is not writable")


def write_report(example, out, **options) -> Report:
    """Build the report and write it to ``out`` (UTF-8); returns the :class:`Report`.

    ``out`` is checked before anything is computed; the page goes through a
    temporary file, so an interrupted run leaves no partial page.
    """
    out = os.fspath(out)
    _check_out(out)
    report = build_report(example, **options)
    tmp = f"{out}.tmp-{os.getpid()}"
    try:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(report.html)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return report
