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

from ..model.units import rad_s_to_rpm
from .common import Context, Units, fig as _fig, figure, require_identical_blades, table

__all__ = ["Context", "Units", "model_section", "lco_section", "junction_section",
           "df_section"]


def _general_tables(ctx: Context) -> list:
    """The fuselage coordinates and the blades of the general model (any fuselage)."""
    g = ctx.ground
    si = g.units == "SI"
    fus = g.fuselage
    mass = g.body_mass
    rows = []
    for j, name in enumerate(fus.names):
        m, k, c = mass[j, j], fus.stiffness[j, j], fus.damping[j, j]
        w = math.sqrt(k / m) if k > 0 else 0.0
        zeta = c / (2.0 * math.sqrt(k * m)) if k > 0 else math.nan
        rows.append([name, m, k, c, w, zeta])
    unit = ((" (kg or kg m^2)", " (N/m or N m/rad)", " (N s/m or N m s/rad)", ", rad/s")
            if si else ("", "", "", ""))
    out = [table(["fuselage coordinate", "mass with blades" + unit[0],
                  "gear stiffness" + unit[1], "gear damping" + unit[2],
                  "frequency" + unit[3], "damping ratio"], rows)]
    r = g.rotor
    blades = range(1) if r.is_identical else range(r.n_blades)
    brows = []
    for k in blades:
        b = r.blades[k]
        nu0 = math.sqrt(b.hinge_offset * b.first_moment / b.inertia)
        brows.append(["every blade" if r.is_identical else str(k + 1), b.mass, b.first_moment,
                      b.inertia, b.hinge_offset, b.lag_spring, b.lag_damper, nu0])
    bu = ((" kg", " kg m", " kg m^2", " m", " N m/rad", " N m s/rad") if si else
          ("",) * 6)
    out.append(f"<p>{r.n_blades} blades, equally spaced{'' if r.is_identical else ', not identical'}"
               ":</p>" + table(["blade", "mass" + bu[0], "first moment S" + bu[1],
                                "lag inertia I" + bu[2], "hinge offset e" + bu[3],
                                "lag spring" + bu[4], "lag damper" + bu[5],
                                "nu0 = sqrt(e S / I)"], brows))
    return out


def model_section(ctx: Context):
    m, u = ctx.model, ctx.units
    out = []
    if m is not None:
        rows = [("epsilon", "hinged mass ratio n S^2/(2 I M)", m.epsilon),
                ("nu0", "lag frequency parameter, nu0^2 = l_vh S / I", m.nu0),
                ("n0~", "linear fuselage damping", m.n0), ("nb~", "blade lag damping", m.nb),
                ("pb0~", "nonrotating lag frequency / p0", m.pb0), ("n", "blades", m.n_blades),
                ("kappa", "gamma S / M (blade-angle scale)", m.kappa),
                ("damper", "gear damper law F(x~')", m.damper.name)]
        out.append("<p>The paper's nondimensional groups (fuselage in x only):</p>"
                   + table(["group", "meaning", "value"], rows))
    lo, hi = ctx.omega_range if m is not None else ctx.speed_range
    speed = f"omega~ from {lo:.4g} to {hi:.4g}" if m is not None else ""
    if u.on:
        h = u.heli
        out.extend(_general_tables(ctx))
        dim = [("hydraulic gear damper c_h (x)", h.hydraulic_coefficient, "N s^2/m^2"),
               ("p0 = sqrt(K0/M)", h.p0, "rad/s")]
        if m is not None:
            dim.append(("gamma = c_h/M (x~ = gamma x)", h.gamma, "1/m"))
        out.append(table(["nonlinear gear damper and scales", "value", "unit"], dim))
        rpm = (f"{u.rpm(lo):.4g} to {u.rpm(hi):.4g} rpm" if m is not None else
               f"{float(rad_s_to_rpm(lo)):.4g} to {float(rad_s_to_rpm(hi)):.4g} rpm")
        speed = f"{speed} ({rpm})" if speed else rpm
    else:
        out.append('<p class="note">This model is nondimensional (no helicopter data), so '
                   "the results are given in the paper's scaled units only: amplitudes X~ = "
                   "gamma x, speeds omega~ = Omega/p0. Give a dimensional TOML model for "
                   "metres, degrees and rpm.</p>")
    out.append(f"<p>Rotor-speed range studied: {speed}.</p>")
    return "".join(out), {"dimensional": u.on, "coordinates": list(ctx.ground.fuselage.names)}


def lco_section(ctx: Context):
    from ..nonlinear.polynomial_branches import branch_diagram
    from ..nonlinear.jumps import hysteresis
    from ..nonlinear.polynomial import polynomial_response

    require_identical_blades(ctx, "The describing-function limit-cycle analysis")
    m, u = ctx.model, ctx.units
    diagram = branch_diagram(m, ctx.omega_range)
    lco = polynomial_response(m, ctx.grid(1500))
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
    from ..nonlinear.polynomial import polynomial_response

    require_identical_blades(ctx, "The describing-function check")
    m, u = ctx.model, ctx.units
    lco = polynomial_response(m, ctx.grid(800))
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
        ok = bool(cmp.orbit_success[k])     # a failed shooting's last iterate is no orbit
        row = [cmp.omega[k], cmp.df_amplitude[k], cmp.orbit_amplitude[k] if ok else "–",
               cmp.sim_amplitude[k],
               f"{100 * cmp.df_amplitude_error[k]:+.2f} %" if ok else "no orbit",
               cmp.df_frequency[k], cmp.orbit_frequency[k] if ok else "–",
               bool(cmp.df_stable[k]), bool(cmp.floquet_stable[k]) if ok else "–"]
        if u.on:
            row += [u.rpm(cmp.omega[k]), u.metres(cmp.df_amplitude[k]), u.metres(cmp.sim_amplitude[k])]
        rows.append(row)
    found = np.asarray(cmp.orbit_success, bool)
    agree = int(np.sum(cmp.labels_agree & found))    # labels compare only where an orbit is
    missing = int(cmp.omega.size - found.sum())
    absent = (f" {missing} DF cycle{'s' * (missing != 1)} ha{'ve' if missing != 1 else 's'} "
              "no exact orbit: the shooting from the DF shape does not converge (near a fold "
              "the exact branch can end before the DF's does)." if missing else "")
    out = ["<p>Each describing-function (DF) cycle at a few speeds against the exact periodic "
           "orbit of the nonlinear equations (21)-(23) (shooting, Floquet stability) and, for "
           f"the Floquet-stable ones, a time simulation of {ctx.tau:g} time units started on "
           "the DF shape (compiled Dormand-Prince integrator). 'DF error' is the DF amplitude "
           f"relative to the exact orbit. Stability labels agree on {agree} of "
           f"{int(found.sum())} cycles with an exact orbit.{absent}</p>", table(head, rows),
           figure(ctx, lambda: _fig("df_simulation_figure", lco, cmp, u.heli),
                  "Describing function against exact orbits and simulations.")]
    err = np.abs(cmp.df_amplitude_error[cmp.orbit_success])
    return "".join(out), {"n_compared": int(found.sum()), "labels_agree": agree,
                          "no_orbit": missing,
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
