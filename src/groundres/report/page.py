"""A self-contained HTML report of one model: every analysis on one page.

:func:`build_report` runs the analyses on any model (linear bands, limit-cycle
branches and their stability, the jumps, the branch junction, the approximation
against the exact answer; :mod:`groundres.report.sections`,
:mod:`groundres.report.linear`, :mod:`groundres.report.check`) and returns a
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
from ..model.ground import as_model
from ..status import Status
from ..version import __version__
from .check import check_section
from .common import CSS, Context, NotApplicable, glance
from .linear import linear_section
from .options import read_report_options
from .requested import reliability_section, spinup_section
from .sections import cycles_section, junction_section, model_section

__all__ = ["Report", "build_report", "write_report", "SECTIONS", "OPTIONAL_SECTIONS",
           "SECTION_LABELS"]

#: (key, title, builder), in page order: each section answers its question for any model
#: by the method the model allows (the paper's fast paths where it has the paper's form).
SECTIONS = (
    ("model", "Model", model_section),
    ("linear", "Linear stability: unstable bands", linear_section),
    ("lco", "Limit cycles, stability and jumps", cycles_section),
    ("junction", "Branch junction damping", junction_section),
    ("check", "The approximation against the exact answer", check_section),
)

#: (key, title, builder): on the page only when the model file's ``[report]`` table asks.
OPTIONAL_SECTIONS = (
    ("spinup", "Spin-up through the band", spinup_section),
    ("reliability", "Reliability: probability of instability", reliability_section),
)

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


def build_report(model, *, n_speeds: int = 600, check_speeds: int = 6, figures: bool = True,
                 sections=None, model_file=None, speed_range=None, progress=None) -> Report:
    """Run every analysis on ``model`` and render the page.

    Parameters
    ----------
    model : GroundModel
        Any model (a PaperForm is accepted too).
    n_speeds : int
        Speeds of the linear and limit-cycle grids, 10 to 20000.
    check_speeds : int
        Speeds at which the approximation is checked against the exact answer, 1 to 100.
    figures : bool
        Embed the figures (False: tables only, faster).
    sections : sequence of str, optional
        Subset of :data:`SECTIONS` and :data:`OPTIONAL_SECTIONS` keys.
    model_file : str or os.PathLike, optional
        The TOML file ``model`` was read from: its ``[report]`` table adds the
        :data:`OPTIONAL_SECTIONS` it names (read before anything is computed).
    speed_range : (float, float), optional
        In the model's unit; default ``model.speed_range``.
    progress : callable, optional
        ``progress(key)`` before each section runs (the command line's progress line).
    """
    from ..model.ground import model_range
    from ..validation import check_bool, check_int

    model = as_model(model)
    rng = model.speed_range if speed_range is None else _pair(speed_range)
    if rng is None:
        raise ModelError(f"model {model.name!r} has no speed_range: give speed_range")
    rng = model_range(model, *rng)      # finite, in (0, MAX_SPEED], lo < hi
    n_speeds = check_int("n_speeds", n_speeds, 10, 20000)
    check_speeds = check_int("check_speeds", check_speeds, 1, 100)
    figures = check_bool("figures", figures)
    if progress is not None and not callable(progress):     # 5 raised TypeError mid-report
        raise ModelError(f"progress must be a function progress(key) or None, got "
                         f"{progress!r}"[:200])
    if sections is not None:
        keys = [s[0] for s in SECTIONS + OPTIONAL_SECTIONS]
        given = [sections] if isinstance(sections, str) else list(sections)
        unknown = [k for k in given if k not in keys]
        if isinstance(sections, str) or unknown or not given:
            raise ModelError(f"sections must be a sequence of section keys from "
                             f"{', '.join(keys)}, got {sections!r}"[:300])
        if len(set(given)) != len(given):
            raise ModelError(f"sections names a section twice: {sections!r}"[:200])
    options = read_report_options(model_file, model)
    ctx = Context(model=model, speed_range=tuple(float(w) for w in rng), n_speeds=n_speeds,
                  check_speeds=check_speeds, figures=figures, options=options,
                  model_file=None if model_file is None else os.fspath(model_file))
    title = f"Ground resonance report: {model.name}"
    status, messages, summary, parts, nav = {}, {}, {}, [], []
    asked = tuple(s for s in OPTIONAL_SECTIONS if s[0] in options)
    for key, heading, builder in SECTIONS + asked:
        if sections is not None and key not in sections:
            continue
        if progress is not None:
            progress(key)
        body, summ, state, reason = _run_section(ctx, builder)
        status[key], summary[key] = state, summ
        if reason:
            messages[key] = reason
        nav.append(f'<li><a href="#{key}">{html.escape(heading)}</a></li>')
        parts.append(f'<section id="{key}"><h2>{html.escape(heading)}</h2>{body}</section>')
    labels = {k: SECTION_LABELS[s] for k, s in status.items()}
    head = f'<section id="glance"><h2>At a glance</h2>{glance(summary, labels, ctx)}' \
           f"</section>"
    page = _page(title, model, "".join(nav), head + "".join(parts))
    overall, message = _overall(status, messages)
    return Report(html=page, title=title, sections=status, messages=messages,
                  summary=summary, status=overall, message=message)


#: the keywords of :func:`build_report`, which :func:`write_report` passes on
BUILD_OPTIONS = ("n_speeds", "check_speeds", "figures", "sections", "model_file",
                 "speed_range", "progress")


def _page(title, model, nav, body) -> str:
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    meta = (f"Model: {html.escape(model.name)} &mdash; {html.escape(model.source)}. "
            f"groundres {__version__}, {stamp}. Method: B. H. Tongue, Limit Cycle "
            f"Oscillations of a Nonlinear Rotorcraft Model, AIAA J. 22 (1984), extended to "
            f"any helicopter; equation numbers refer to that paper.")
    return (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f'{GENERATOR} {__version__}">'
            f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body>"
            f"<h1>{html.escape(title)}</h1><p class=\"meta\">{meta}</p>"
            f"<nav><ul>{nav}</ul></nav>{body}</body></html>")


#: the mark of a page groundres wrote (the report replaces only its own pages)
GENERATOR = '<meta name="generator" content="groundres'


def is_report(path) -> bool:
    """Whether the file at ``path`` is a report groundres wrote."""
    from ..io.files import read_regular_file

    try:
        head = read_regular_file(path, what="report", max_bytes=1 << 28)[:2048]
    except ModelError:
        return False
    return GENERATOR.encode() in head


def _pair(speed_range) -> tuple:
    """``speed_range`` as a pair ``(lo, hi)``: ModelError for anything else."""
    from ..validation import sequence_items

    pair = sequence_items(speed_range)
    if len(pair) != 2:
        raise ModelError(f"speed_range must be a pair (lo, hi) in the model's unit, got "
                         f"{speed_range!r}"[:200])
    return pair


def write_report(model, out, *, overwrite: bool = False, names=("out", "overwrite=True"),
                 **options) -> Report:
    """Build the report and write it to ``out`` (UTF-8); returns the :class:`Report`.

    ``out`` is checked before anything is computed and again before it is replaced
    (:func:`groundres.io.files.check_output`: a report groundres wrote is replaced, any
    other existing file only with ``overwrite``, never anything but a regular file); the
    page goes through a temporary file, so an interrupted run leaves no partial page.
    ``names`` is how a refusal names ``out`` and ``overwrite`` (the command line passes
    ``("--out", "--overwrite")``).
    """
    from ..io.files import check_output, file_path, replacing
    from ..validation import check_bool, sequence_items

    # build_report's keywords, by write_report's name (a misspelt one was a TypeError
    # naming build_report, an internal function)
    unknown = sorted(set(options) - set(BUILD_OPTIONS))
    if unknown:
        raise ModelError(f"{', '.join(unknown)}: not an option of write_report (its options: "
                         f"overwrite, names, {', '.join(BUILD_OPTIONS)})")
    out = file_path(out, "report")
    overwrite = check_bool("overwrite", overwrite)
    pair = sequence_items(names)
    if len(pair) != 2 or not all(isinstance(n, str) for n in pair):
        raise ModelError(f"names must be a pair of names (for out and overwrite), got "
                         f"{names!r}"[:200])
    option, switch = pair
    check = dict(own=is_report, overwrite=overwrite, overwrite_option=switch)
    check_output(option, out, (".html", ".htm"), **check)
    report = build_report(model, **options)
    check_output(option, out, (".html", ".htm"), **check)
    with replacing(out) as tmp, open(tmp, "w", encoding="utf-8") as fh:
        fh.write(report.html)
    return report
