"""The sections of the HTML report: each computes its results and returns HTML.

Every ``*_section(ctx)`` returns ``(html, summary)``; ``summary`` is a small
dict of the key numbers (for ``Report.to_dict`` and the tests). Dimensional
columns (rpm, Hz, metres, degrees, N m s/rad) appear when the model has a
helicopter (:class:`Units`).
"""

from __future__ import annotations

import html
import math

import numpy as np

from .common import Context, Units, fig as _fig, figure, require_identical_blades, table

__all__ = ["Context", "Units", "model_section", "linear_section", "lco_section",
           "junction_section", "df_section"]


def model_section(ctx: Context):
    m, u = ctx.model, ctx.units
    rows = [("epsilon", "hinged mass ratio n S^2/(2 I M)", m.epsilon),
            ("nu0", "lag frequency parameter, nu0^2 = l_vh S / I", m.nu0),
            ("n0~", "linear fuselage damping", m.n0), ("nb~", "blade lag damping", m.nb),
            ("pb0~", "nonrotating lag frequency / p0", m.pb0), ("n", "blades", m.n_blades),
            ("kappa", "gamma S / M (blade-angle scale)", m.kappa),
            ("damper", "gear damper law F(x~')", m.damper.name)]
    out = [table(["group", "meaning", "value"], rows)]
    lo, hi = ctx.omega_range
    speed = f"omega~ from {lo:.4g} to {hi:.4g}"
    if u.on:
        h = u.heli
        dim = [("blades", h.n_blades, ""), ("blade mass", h.blade_mass, "kg"),
               ("first moment S", h.first_moment, "kg m"), ("lag inertia I", h.lag_inertia,
                                                             "kg m^2"),
               ("hinge offset", h.hinge_offset, "m"), ("fuselage mass", h.fuselage_mass, "kg"),
               ("gear stiffness", h.gear_stiffness, "N/m"), ("gear damping", h.gear_damping,
                                                              "N s/m"),
               ("hydraulic coefficient c_h", h.hydraulic_coefficient, "N s^2/m^2"),
               ("lag damper", h.lag_damper, "N m s/rad"), ("lag spring", h.lag_spring,
                                                            "N m/rad"),
               ("p0 = sqrt(K0/M)", h.p0, "rad/s"), ("gamma = c_h/M (x~ = gamma x)", h.gamma,
                                                    "1/m")]
        out.append(table(["helicopter", "value", "unit"], dim))
        speed += f" ({u.rpm(lo):.4g} to {u.rpm(hi):.4g} rpm)"
    else:
        out.append('<p class="note">This model is nondimensional (no helicopter data), so '
                   "the results are given in the paper's scaled units only: amplitudes X~ = "
                   "gamma x, speeds omega~ = Omega/p0. Give a dimensional TOML model for "
                   "metres, degrees and rpm.</p>")
    out.append(f"<p>Rotor-speed range studied: {speed}.</p>")
    return "".join(out), {"dimensional": u.on}


def linear_section(ctx: Context):
    from ..linear.eigen import linear_response, unstable_bands
    from .floquet import band_rows, degradation_table, floquet_linear_section

    m, u = ctx.model, ctx.units
    if not m.is_isotropic:
        return floquet_linear_section(ctx)
    resp = linear_response(m, ctx.grid(400))
    bands = unstable_bands(m, *ctx.omega_range)
    head, rows = band_rows(bands, u)
    out = ["<p>Eigenvalues of the multiblade equations (7)-(9) with the nonlinear damper "
           "absent (small motion). A band is a rotor-speed interval where the zero solution "
           "is unstable; its edges are root-found to 1e-12.</p>"]
    out.append(table(head, rows) if bands else
               '<p class="ok">No unstable band: the zero solution is linearly stable over the '
               "whole range.</p>")
    margin_html, nb_need, n0_need = _margins(m, u, ctx.grid(400))
    out.append(margin_html)
    out.append(figure(ctx, lambda: _fig("linear_figure", resp, bands, u.heli),
                      "Coleman diagram and growth rates (Eqs. 7-9); unstable bands shaded."))
    if m.n_blades >= 3:
        out.append(degradation_table(ctx))
    return "".join(out), {"bands": [b.as_list() for b in bands], "nb_needed": nb_need,
                          "n0_needed": n0_need, "method": "multiblade"}


def _margins(m, u, grid):
    """Damping needed for linear stability over the range, each damping alone."""
    from ..linear.design import stabilising_damping

    lo, hi = float(grid[0]), float(grid[-1])
    nb = stabilising_damping(m, "nb", lo, hi).nondimensional
    n0 = stabilising_damping(m, "n0", lo, hi).nondimensional
    items = []
    if math.isfinite(nb):
        text = f"blade damping nb~ &ge; {nb:.4g} (the model has {m.nb:.4g})"
        if u.on:
            text += f", i.e. a lag damper of {u.lag_damper(nb):.4g} N m s/rad " \
                    f"(has {u.heli.lag_damper:.4g})"
        items.append(text + ", with this n0~")
    else:
        items.append(f"no blade damping nb~ &le; 4 stabilises the rotor with n0~ = {m.n0:.4g}: "
                     "the fuselage damping must rise too (the product of the dampings matters, "
                     "Deutsch's criterion)")
    if math.isfinite(n0):
        text = f"fuselage damping n0~ &ge; {n0:.4g} (the model has {m.n0:.4g})"
        if u.on:
            text += f", i.e. a gear damper of {2 * n0 * u.heli.total_mass * u.heli.p0:.4g} " \
                    f"N s/m (has {u.heli.gear_damping:.4g})"
        items.append(text + ", with this nb~")
    else:
        items.append(f"no fuselage damping n0~ &le; 4 stabilises it with nb~ = {m.nb:.4g}")
    return ("<p>Linear stability over the whole range needs (bisection on the critical real "
            "part over 400 speeds):</p><ul>" + "".join(f"<li>{t}.</li>" for t in items) +
            "</ul>"), nb, n0


def lco_section(ctx: Context):
    from ..nonlinear.branches import branch_diagram
    from ..nonlinear.jumps import hysteresis
    from ..nonlinear.cycles import lco_response

    require_identical_blades(ctx, "The describing-function limit-cycle analysis")
    m, u = ctx.model, ctx.units
    diagram = branch_diagram(m, ctx.omega_range)
    lco = lco_response(m, ctx.grid(1500))
    hyst = hysteresis(m, ctx.omega_range, diagram=diagram)
    bands = _bands(ctx)
    jumps = [_jump_dict(j) for j in hyst.jumps]
    out = ["<p>Every describing-function limit cycle (Eqs. 22, 23, 27; the damper replaced "
           "by its equivalent damping, Eq. 24), stability from the quasi-linear system. "
           "Branches are traced by continuation through their folds.</p>"]
    if not diagram.branches:
        out.append('<p class="ok">No limit cycle in the range: with the nonlinear damper the '
                   "rotor has no self-sustained oscillation here.</p>")
    if not diagram.success:
        out.append(f'<p class="warn">{html.escape(diagram.message)}</p>')
    if diagram.branches:
        out.append(figure(ctx, lambda: _fig("branches_figure", diagram, jumps, bands, u.heli),
                          "Limit-cycle amplitude against rotor speed: stable solid, unstable "
                          "dashed; arrows are the jumps; red: zero solution unstable."))
    out.append(_folds_table(diagram, u))
    out.append("<h3>Jumps (hysteresis, Fig. 10)</h3><p>Where a stable branch ends at a fold "
               "the response jumps to the nearest stable state at the same speed (a limit "
               "cycle or rest) as the rotor speed moves past the fold; where the zero solution "
               "loses stability at a band edge with no small stable cycle to take over, it "
               "jumps up to a large one.</p>" + _jumps_table(jumps, u))
    out.append("<h3>Stable limit cycles at selected speeds</h3>" + _cycles_table(lco, u, m))
    st = np.flatnonzero(lco.stable)
    top = int(st[np.argmax(lco.amplitude[st])]) if st.size else None
    return "".join(out), {"n_branches": len(diagram.branches), "jumps": jumps,
                          "folds": [f.omega for f in diagram.folds],
                          "max_stable": None if top is None else
                          (float(lco.omega[top]), float(lco.amplitude[top]))}


def _bands(ctx):
    from ..linear.eigen import unstable_bands

    return unstable_bands(ctx.model, *ctx.omega_range)


def _jump_dict(j) -> dict:
    return {"direction": "up" if j.direction == "increasing" else "down",
            "omega": j.omega, "where": "band edge" if j.from_amplitude == 0.0 else "fold",
            "from_amplitude": j.from_amplitude,
            "to_amplitude": j.to_amplitude, "from_frequency": j.from_frequency,
            "to_frequency": j.to_frequency}


def _folds_table(diagram, u):
    folds = diagram.folds
    if not folds:
        return "<p>No fold on any branch.</p>"
    head = ["fold omega~", "frequency a~", "amplitude X~"] + (["rpm", "m"] if u.on else [])
    rows = [[f.omega, f.frequency, f.amplitude] + ([u.rpm(f.omega), u.metres(f.amplitude)]
                                                    if u.on else []) for f in folds]
    return "<h3>Folds (turning points)</h3>" + table(head, rows)


def _jumps_table(jumps, u):
    if not jumps:
        return "<p>No jump: no fold where a branch changes stability.</p>"
    head = ["rotor speed", "omega~", "at", "X~ before", "X~ after", "a~ before", "a~ after"]
    if u.on:
        head += ["rpm", "m before", "m after"]
    rows = []
    for j in sorted(jumps, key=lambda j: (j["direction"], j["omega"])):
        row = ["increasing" if j["direction"] == "up" else "decreasing", j["omega"],
               j.get("where", "fold"), j["from_amplitude"], j["to_amplitude"],
               j["from_frequency"], j["to_frequency"]]
        if u.on:
            row += [u.rpm(j["omega"]), u.metres(j["from_amplitude"]),
                    u.metres(j["to_amplitude"])]
        rows.append(row)
    return table(head, rows)


def _cycles_table(lco, u, m, count=8):
    idx = np.flatnonzero(lco.stable)
    if idx.size == 0:
        return "<p>No stable limit cycle.</p>"
    pick = idx[np.unique(np.linspace(0, idx.size - 1, count).round().astype(int))]
    head = ["omega~", "frequency a~", "X~"]
    if u.on:
        head += ["rpm", "Hz", "fuselage, m", "peak blade lag, deg"]
    rows, big = [], False
    for k in pick:
        row = [lco.omega[k], lco.frequency[k], lco.amplitude[k]]
        if u.on:
            lag = u.lag_deg(lco.mode[k], m.n_blades)
            big |= lag > 30.0
            row += [u.rpm(lco.omega[k]), u.hz(lco.frequency[k]), u.metres(lco.amplitude[k]),
                    lag]
        rows.append(row)
    note = ('<p class="warn">Lag angles beyond about 30 deg are outside the small-angle '
            "multiblade model (Eqs. 3-9): read them as a violent resonance, not a "
            "prediction. The paper says the same of its own case (x up to 0.3 m, lag up to "
            "360 deg: 'the results may not always be physically meaningful').</p>"
            if big else "")
    return table(head, rows) + note


def junction_section(ctx: Context):
    from ..nonlinear.junction import branch_junction, junction_curve

    require_identical_blades(ctx, "The branch junction")
    m, u = ctx.model, ctx.units
    j = branch_junction(m)
    if not j.success:
        return f'<p class="warn">Junction not found: {html.escape(j.message)}</p>', {
            "nb_critical": None}
    side = "separate (where they exist)" if m.nb > j.nb else \
        "joined into one (no gap of zero-only response between them)"
    out = [f"<p>The left and right limit-cycle branches join at blade damping "
           f"<b>nb~ = {j.nb:.6f}</b> (the paper's 'bifurcation'), at omega~ = {j.omega:.4f}, "
           f"frequency a~ = {j.frequency:.4f}; it does not depend on n0~. With the model's "
           f"nb~ = {m.nb:g} the branches are {side}.</p>"]
    if u.on:
        out.append(f"<p>Dimensional: lag damper {u.lag_damper(j.nb):.5g} N m s/rad at "
                   f"{u.rpm(j.omega):.4g} rpm, {u.hz(j.frequency):.4g} Hz.</p>")
    eps = np.linspace(max(0.2 * m.epsilon, 1e-3), min(2.0 * m.epsilon, 0.9), 9)
    curve = junction_curve(m, eps, [m.n0, 0.0, 2.0 * m.n0 + 0.05])
    out.append(f"<p>Junction against epsilon (Fig. 13): nb~_crit = {curve.slope:.4f} eps + "
               f"{curve.intercept:.5f}, largest residual of the line {curve.max_residual:.2g}; "
               f"the n0~ rows coincide.</p>")
    out.append(figure(ctx, lambda: _fig("junction_figure", curve, m.epsilon, j),
                      "Junction blade damping against epsilon for three n0~ (Fig. 13)."))
    return "".join(out), {"nb_critical": j.nb, "omega": j.omega, "frequency": j.frequency}


def df_section(ctx: Context):
    from ..timedomain.dfcheck import compare_df
    from ..nonlinear.cycles import lco_response

    require_identical_blades(ctx, "The describing-function check")
    m, u = ctx.model, ctx.units
    lco = lco_response(m, ctx.grid(800))
    speeds = np.unique(lco.omega[lco.stable])
    if speeds.size == 0:
        return _decay_check(ctx)
    targets = np.linspace(speeds.min(), speeds.max(), ctx.df_speeds)
    pick = np.unique(speeds[np.abs(speeds[None, :] - targets[:, None]).argmin(axis=1)])
    cmp = compare_df(m, pick, tau=ctx.tau)
    head = ["omega~", "DF X~", "orbit X~", "simulated X~", "DF error", "DF a~", "orbit a~",
            "DF stable", "Floquet stable"]
    if u.on:
        head += ["rpm", "DF, m", "simulated, m"]
    rows = []
    for k in range(cmp.omega.size):
        row = [cmp.omega[k], cmp.df_amplitude[k], cmp.orbit_amplitude[k], cmp.sim_amplitude[k],
               f"{100 * cmp.df_amplitude_error[k]:+.2f} %", cmp.df_frequency[k],
               cmp.orbit_frequency[k], bool(cmp.df_stable[k]), bool(cmp.floquet_stable[k])]
        if u.on:
            row += [u.rpm(cmp.omega[k]), u.metres(cmp.df_amplitude[k]), u.metres(cmp.sim_amplitude[k])]
        rows.append(row)
    agree = int(np.sum(cmp.labels_agree))
    out = ["<p>Each describing-function (DF) cycle at a few speeds against the exact periodic "
           "orbit of the nonlinear equations (21)-(23) (shooting, Floquet stability) and, for "
           f"the Floquet-stable ones, a time simulation of {ctx.tau:g} time units started on "
           "the DF shape (compiled Dormand-Prince integrator). 'DF error' is the DF amplitude "
           f"relative to the exact orbit. Stability labels agree on {agree} of "
           f"{cmp.omega.size} cycles.</p>", table(head, rows),
           figure(ctx, lambda: _fig("df_simulation_figure", lco, cmp, u.heli),
                  "Describing function against exact orbits and simulations.")]
    err = np.abs(cmp.df_amplitude_error[cmp.orbit_success])
    return "".join(out), {"n_compared": int(cmp.omega.size), "labels_agree": agree,
                          "max_df_error": float(err.max()) if err.size else None}


def _decay_check(ctx: Context):
    """No stable DF cycle: simulate from x~(0) = 1 at a few speeds and report the decay."""
    from ..studies.analyses import simulation_point

    from ..timedomain.simulate import OUTCOMES

    rows = []
    for w in ctx.grid(ctx.df_speeds):
        r = simulation_point(ctx.model, w)
        outcome = OUTCOMES[r["sim_status"]].code.replace("_", " ")
        rows.append([w, r["amplitude"], outcome]
                    + ([ctx.units.rpm(w)] if ctx.units.on else []))
    head = ["omega~", "settled X~", "outcome"] + (["rpm"] if ctx.units.on else [])
    decayed = sum(r[2] == "decayed" for r in rows)
    verdict = ("the motion decays at every one, as predicted" if decayed == len(rows) else
               f"the motion decays at {decayed} of {len(rows)} speeds: where it settles the "
               f"describing function misses a cycle")
    return ("<p>The describing function predicts no stable limit cycle here. A time "
            "simulation of Eqs. (21)-(23) from x~(0) = 1 at rest, at a few speeds: "
            f"{verdict}.</p>" + table(head, rows)), {"n_compared": 0, "decayed": decayed,
                                                      "simulated": len(rows)}
