"""What the sections a model file asks for show: a spin-up along its ramp, and reliability.

The ``[report] spinup`` and ``[report] reliability`` tables
(:func:`groundres.report.options.read_report_options`) ask for them. Layout only: the
numbers come from :func:`groundres.timedomain.ramp.spinup` and
:func:`groundres.studies.reliability.reliability`, imported inside the functions.
"""

from __future__ import annotations

import html
import math
import warnings

import numpy as np

from ..model.units import rpm_to_rad_s
from .common import NotApplicable, figure, table
from .options import RELIABILITY_SPEEDS

__all__ = ["spinup_section", "reliability_section"]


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
    res = spinup(ctx.model, w0, w1, rate)
    d = res.to_dict()
    si = ctx.si
    unit = "rpm" if si else "omega~"
    amp = "m" if si else "(model units)"
    way = "spin-up" if w1 > w0 else "run-down"
    jumps = ", ".join(f"{ctx.speed(j.speed):.4g}" for j in res.jumps) or "none"
    out = [f"<p>A {way} from {ctx.speed(w0):.4g} to {ctx.speed(w1):.4g} "
           f"{unit} at {ctx.speed(rate):.4g} {unit}"
           f"{'/s' if si else ' per unit time'}, the "
           "individual-blade equations with the rotor speed prescribed (the W' terms "
           "included), from a small fuselage displacement; then the final speed held until "
           "the final state is decided.</p>",
           table(["peak amplitude, " + amp, f"at, {unit}", "peak blade lag" +
                  (", deg" if si else ", rad"), "final state", "final amplitude, " + amp,
                  f"envelope jumps at, {unit}", "status"],
                 [[res.peak_amplitude, ctx.speed(res.peak_speed),
                   math.degrees(res.peak_lag) if si else res.peak_lag,
                   res.final_state.value.replace("_", " "), res.final_amplitude, jumps,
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
        unc = read_uncertainty(ctx.model_file, ctx.model)
    lo, hi = ctx.speed_range
    unit = "rpm" if ctx.si else "omega~"
    speeds = np.linspace(lo, hi, RELIABILITY_SPEEDS)
    samples = int(opts.get("samples", unc.samples or 1024))
    seed = opts.get("seed", unc.seed if unc.seed is not None else 0)
    with warnings.catch_warnings(record=True) as caught:    # a note on the page instead
        warnings.simplefilter("always", UserWarning)
        res = reliability(ctx.model, unc, speeds, samples=samples, seed=int(seed),
                          sobol_samples=0)
    notes = list(dict.fromkeys(str(w.message) for w in caught
                               if issubclass(w.category, UserWarning)))
    any_ = res.anywhere
    k = int(np.argmax(res.probability))
    pick = np.unique(np.linspace(0, speeds.size - 1, 9).round().astype(int))
    rows = [[ctx.speed(speeds[i]), res.probability[i], res.lower[i], res.upper[i]]
            for i in pick]
    out = [f"<p>{res.n} samples ({res.method}) of the uncertain parameters of the file's "
           "[uncertainty] table; each sample's linear stability at 36 speeds (multiblade "
           "eigenvalues; Floquet for a failed damper). Probability of instability somewhere "
           f"on the range: <b>{any_.estimate:.4g}</b> ({100 * res.confidence:.0f} % "
           f"interval {any_.low:.4g} to {any_.high:.4g}); largest at one speed "
           f"{res.probability[k]:.4g} at {ctx.speed(speeds[k]):.4g} "
           f"{unit}.</p>",
           table([f"rotor speed, {unit}", "probability of instability",
                  "interval, lower", "interval, upper"], rows)]
    out += [f'<p class="note">Note: {html.escape(n.rstrip("."))}.</p>' for n in notes]
    if not res.success:
        out.append(f'<p class="warn">{html.escape(res.message)}</p>')
    return "".join(out), {"samples": res.n, "anywhere": any_.estimate,
                          "anywhere_interval": [any_.low, any_.high],
                          "peak_probability": float(res.probability[k]),
                          "peak_at": ctx.speed(speeds[k]), "status": res.status.code,
                          "speeds": [ctx.speed(w) for w in speeds],
                          "probability": res.probability.tolist()}
