"""The report's check of the approximation against the exact answer, and the basin threshold.

Layout only: the numbers come from :func:`groundres.timedomain.compare.compare` (each
approximate cycle at a few speeds against the exact periodic orbit and a simulation of the
exact equations) and :func:`groundres.timedomain.threshold.basin_threshold` (where rest and a
stable cycle coexist, the smallest disturbance that leaves rest).
"""

from __future__ import annotations

import math

import numpy as np

from .common import Context, NotApplicable, figure, nothing, table

__all__ = ["check_section"]

#: speeds of the search for coexisting states when the limit-cycle section did not run
_COARSE = 6

_APPROXIMATION = {"polynomial": "the describing function (the paper's polynomial)",
                  "el": "equivalent linearisation", "hb": "harmonic balance"}


def _speeds(ctx: Context, method: str):
    """Up to ``check_speeds`` speeds spread over those with a stable cycle (the limit-cycle
    section's, else ``method``'s on a coarse grid), else a few over the range."""
    from ..nonlinear.limit_cycles import limit_cycles

    found, diagram = ctx.cache.get("cycles"), ctx.cache.get("branches")
    if found is None and diagram is None:
        grid = ctx.grid(400 if method == "polynomial" else _COARSE)
        found = ctx.cache["cycles"] = limit_cycles(ctx.model, grid, method=method)
    names = ctx.model.fuselage.translations
    if found is not None:
        pts = [(c.speed, max(c.amplitudes.get(n, 0.0) for n in names))
               for c in found.cycles if c.stable]
    else:
        pts = [(w, max(b.amplitudes[n][k] for n in names)) for b in diagram.branches
               for k, w in enumerate(b.speed) if b.stable[k]]
    pts = [(float(w), float(a)) for w, a in pts if np.isfinite(a)]
    if not pts:
        return ctx.grid(min(ctx.check_speeds, 3))
    # the cycles worth checking: not the vanishing ones at a band edge (1e-9 m at
    # hydraulic's 310.1 rpm filled two of six checks), and the largest among them
    top = max(a for _, a in pts)
    big = np.array(sorted({w for w, a in pts if a >= 0.05 * top}))
    peaks = [max(pts, key=lambda p: p[1])[0]]
    if found is None:               # and each branch's own peak (hydraulic's first band)
        for b in diagram.branches:
            sizes = np.max([np.where(b.stable, b.amplitudes[n], -np.inf) for n in names],
                           axis=0)
            if np.isfinite(sizes).any() and np.max(sizes) >= 0.05 * top:
                peaks.append(float(b.speed[int(np.argmax(sizes))]))
    spread = max(ctx.check_speeds - len(peaks), 1)
    targets = np.concatenate([np.linspace(big.min(), big.max(), spread), peaks])
    return np.unique(big[np.abs(big[None, :] - targets[:, None]).argmin(axis=1)])


def _known_cycles(ctx: Context, speeds):
    """The limit-cycle section's harmonic-balance branch points at ``speeds`` (branch
    points themselves, so nothing is solved again), or None."""
    from ..nonlinear.limit_cycles import LimitCycles, from_harmonic

    diagram = ctx.cache.get("branches")
    if diagram is None or diagram.method != "hb":
        return None
    wanted = set(float(w) for w in speeds)
    cycles = [from_harmonic(c, float(c.speed)) for hb in diagram.raw for c in hb.cycles
              if float(c.speed) in wanted]
    unique = []
    for c in sorted(cycles, key=lambda c: (c.speed, c.amplitude)):
        if not any(u.speed == c.speed and abs(u.amplitude - c.amplitude)
                   <= 1e-6 * max(u.amplitude, 1e-300) for u in unique):
            unique.append(c)
    return LimitCycles(model=ctx.model, speeds=np.asarray(sorted(wanted)),
                       cycles=tuple(unique), method="hb")


def check_section(ctx: Context):
    from ..nonlinear.limit_cycles import linear_note, methods_for
    from ..timedomain.compare import compare

    g = ctx.model
    if not g.elements:
        raise NotApplicable("This model has no nonlinear element: there is no approximate "
                            "limit cycle to check (the linear section is exact).")
    linear = linear_note(g)
    if linear is not None:
        raise NotApplicable(f"No limit cycle to check: {linear}.")
    jumps = [e for e in g.elements if not e.law.continuous]
    if jumps:
        # compare's shooting raised ModelError here: the section, and the report, failed
        raise NotApplicable(f"The exact periodic orbits (shooting) need continuous damper "
                            f"laws; element {jumps[0].label} "
                            f"({type(jumps[0].law).__name__.lower()}) jumps at zero "
                            f"velocity, where the orbit's variational equations do not "
                            f"exist: its motion is groundres simulate's.")
    method = methods_for(g)[0]          # the method of the limit-cycle section
    speeds = _speeds(ctx, method)
    cmp = compare(g, speeds, method=method, cycles=_known_cycles(ctx, speeds))
    names = g.fuselage.translations
    rows = [_row(ctx, r, names) for r in cmp.rows]
    length = ctx.length_label
    head = [ctx.speed_label] + [f"{c} approximate, {length}" for c in names] + \
        [f"{c} exact, {length}" for c in names] + \
        ["largest lag approximate, deg", "largest lag exact, deg"] + \
        [f"{c} error, %" for c in names] + ["exact answer from", "verdict"]
    # the fuselage amplitudes' errors apart from the blade lag's (a lag error is not an
    # amplitude error of the machine, and is the larger one on tongue1984: 12.3 % against 5.4 %)
    # and only against an exact answer that settled: a simulation still drifting at its
    # time cap is no reference (the 2-bladed hammond1974_hydraulic at 266 rpm: growth
    # -5.6e-6 1/s, 920 s, "error 6.0 %" in the summary where harmonic balance is within
    # 4e-5 of settled simulations on either side); such a row is counted and stated apart
    settled = [r for r in cmp.rows if r.success]
    errors = [abs(e) for r in settled for k, e in r.errors.items() if e is not None
              and k not in ("frequency", "lag")]
    lag_errors = [abs(r.errors["lag"]) for r in settled if r.errors.get("lag") is not None]
    unsettled = sum(1 for r in cmp.rows if not r.success and r.reference is not None)
    # a stable approximate cycle the exact equations do not have (no orbit, and the
    # simulation started on it does not settle on a cycle): no error to measure, a
    # disagreement to state (tongue1984 at omega~ 1.872, near the fold, decays to rest)
    absent = sorted({r.speed for r in cmp.rows if r.cycle is not None and r.cycle.stable
                     and r.reference is None})
    exact = ("the exact periodic orbit of the nonlinear equations (shooting, Floquet "
             "stability) where the motion is periodic, and a time simulation of the exact "
             "equations started on each stable cycle" if method != "hb" else
             "a time simulation of the exact equations (another integrator, no harmonic "
             "truncation) started on each stable cycle")
    out = [f"<p>Each cycle of {_APPROXIMATION[method]} at a few speeds against the exact "
           f"answer: {exact} (a speed without one: from a small disturbance). Errors are "
           "relative to the exact amplitude (half peak-to-peak).</p>", table(head, rows)]
    out += [f'<p class="warn">{r.message}</p>' for r in cmp.rows if not r.success]
    if cmp.rows:
        from ..plots.report_figs import check_figure

        out.append(figure(ctx, lambda: check_figure(cmp, ctx.cache.get("branches"), ctx.units),
                          f"Cycles of {_APPROXIMATION[method]} (dots; lines: the branches) "
                          "against the exact answers: periodic orbits (circles, where the "
                          "shooting converged), settled simulations (crosses) and simulations "
                          "that decayed to rest (triangles); a panel per translation."))
    thr, summary_thr = _threshold_part(ctx, method)
    out.append(thr)
    return "".join(out), {"method": method, "n_compared": len(cmp.rows),
                          "n_speeds": len({r.speed for r in cmp.rows}),
                          "max_error_percent": 100.0 * max(errors) if errors else None,
                          "max_lag_error_percent": 100.0 * max(lag_errors) if lag_errors
                          else None,
                          "n_unsettled": unsettled,
                          "verdicts": [r.verdict for r in cmp.rows],
                          "no_exact_cycle": absent,
                          "thresholds": summary_thr}


def _row(ctx, r, names):
    ref = r.orbit if r.reference == "orbit" else r.simulation if r.reference else None
    lag = (lambda v: math.degrees(v) if math.isfinite(v) else math.nan)
    approx = [r.cycle.amplitudes[c] if r.cycle is not None else math.nan for c in names]
    exact = [ref.amplitudes[c] if ref is not None else math.nan for c in names]
    errs = [100.0 * r.errors[c] if r.errors.get(c) is not None else math.nan for c in names]
    source = {"orbit": "periodic orbit", "simulation": "simulation"}.get(r.reference, "none")
    return ([ctx.speed(r.speed)] + approx + exact +
            [lag(r.cycle.lag_amplitude) if r.cycle is not None else math.nan,
             lag(ref.lag_amplitude) if ref is not None else math.nan] + errs +
            [source, r.verdict])


def _bistable(diagram, bands, grid) -> list:
    """Speeds of ``grid`` outside the bands where a branch crossing below another is
    unstable and the one above it stable (rest stable, an unstable cycle bounding its
    basin, a stable cycle beyond)."""
    out = []
    for w in grid:
        if any(lo <= w <= hi for lo, hi in bands):
            continue
        states = []
        for b in diagram.branches:
            for k in np.flatnonzero((b.speed[:-1] - w) * (b.speed[1:] - w) <= 0):
                states.append((float(b.amplitude[k]), bool(b.stable[k])))
        states.sort()
        if any(not s1 and s2 for (_, s1), (_, s2) in zip(states, states[1:])):
            out.append(float(w))
    return out


def _threshold_part(ctx, method, count: int | None = None):
    """The basin threshold at up to ``count`` speeds where rest and a stable cycle coexist
    (found on the limit-cycle section's results, or by ``method`` on a coarse grid when
    that section did not run)."""
    from ..linear.bands import unstable_bands
    from ..nonlinear.limit_cycles import limit_cycles
    from ..timedomain.threshold import basin_threshold, coexisting_pair

    g = ctx.model
    bands = unstable_bands(g, *ctx.speed_range)
    found, diagram = ctx.cache.get("cycles"), ctx.cache.get("branches")
    if found is None and diagram is None:
        found = ctx.cache["cycles"] = limit_cycles(g, ctx.grid(_COARSE), method=method)
    if found is not None:
        bistable = [float(w) for i, w in enumerate(found.speeds)
                    if not any(lo <= w <= hi for lo, hi in bands)
                    and coexisting_pair(found.at(i).cycles) is not None]
    else:
        bistable = _bistable(diagram, bands, ctx.grid(60))
    head = "<h3>Basin threshold</h3>"
    if not bistable:
        return head + nothing("At no speed of the range does a stable rest state coexist with "
                              "a stable limit cycle above an unstable one, so no disturbance "
                              "size separates rest from a cycle: outside the unstable bands "
                              "every motion comes to rest, inside them every motion ends on "
                              "the cycle."), []
    if count is None:               # a torus's bisection simulates the blades: one speed
        count = 2 if g.is_autonomous else 1
    pick = [bistable[i] for i in np.unique(np.linspace(0, len(bistable) - 1, count)
                                           .round().astype(int))]
    if g.is_autonomous:
        res = basin_threshold(g, np.array(pick))
        shape = ("along the unstable cycle's own shape (scale s of it)", "threshold scale s")
    else:                       # a torus has no periodic mode: the blades in a whirl
        from ..timedomain.threshold import cyclic_lag_direction

        res = basin_threshold(g, np.array(pick), direction=cyclic_lag_direction(g.n_blades))
        shape = ("with the blades displaced in a whirling pattern (blade k at A cos(2 pi "
                 "(k-1)/n), fuselage at rest)", "threshold A, deg")
    rows = [[ctx.speed(row.speed), row.critical_amplitude, row.threshold, row.status.code]
            for row in res.rows]
    text = ("<p>Where rest is linearly stable but an unstable cycle lies below a stable one, "
            "a small disturbance dies out and a large one ends on the stable cycle. The "
            f"threshold: the smallest start {shape[0]} whose simulated motion reaches the "
            "stable cycle, by bisection.</p>")
    return head + text + table([ctx.speed_label, f"critical amplitude, {ctx.length_label}",
                                shape[1], "bisection"], rows), [r.to_dict() for r in res.rows]
