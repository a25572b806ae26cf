"""Regenerate the tables of docs/periodic_orbits.md (prints Markdown; ~3-5 minutes).

    python docs/periodic_orbits_tables.py > /tmp/tables.md
"""

import math
import time

import numpy as np

import groundres as gr
from groundres.nonlinear.polynomial_branches import branch_diagram
from groundres.timedomain.orbit_branches import orbit_branch

MODEL = gr.example("tongue1984")          # the paper's scaled units: speeds are omega~
GRID = [1.0, 1.25, 1.5, 1.75, 1.8, 1.84, 3.0, 3.1, 3.25, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0]


def yn(b):
    return "S" if b else "U"


def df_table():
    """Every DF cycle at each speed (``groundres.compare``: the exact orbit shot from it,
    a simulation of 3,000 tau from it where stable); errors against first harmonics."""
    c = gr.compare(MODEL, GRID, t_end=3000.0, rtol=1e-10)
    print("| omega~ | DF X~ | DF a~ | DF | exact X~ | max abs x~ | exact a~ | Floquet | "
          "max abs mu | sim X~ | DF X err | DF a err |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in c.rows:
        if r.cycle is None:               # no stable DF cycle: a row of its own, not shown
            continue
        cyc, orb, sim = r.cycle, r.orbit, r.simulation
        ok = orb is not None and orb.success
        ex = (f"{orb.harmonics[0]:.4f} | {orb.amplitude:.4f} | {orb.frequency:.4f} | "
              f"{yn(orb.stable)} | {float(np.max(np.abs(orb.multipliers))):.4f}") if ok \
            else "no orbit | - | - | - | -"
        simx = sim.harmonics[0] if sim is not None and sim.harmonics.size else math.nan
        simx = f"{simx:.4f}" if math.isfinite(simx) else "-"
        err = (f"{100 * (cyc.amplitude / orb.harmonics[0] - 1):+.2f}% | "
               f"{100 * (cyc.frequency / orb.frequency - 1):+.3f}%") if ok else "- | -"
        print(f"| {r.speed:g} | {cyc.amplitude:.4f} | {cyc.frequency:.4f} | "
              f"{yn(cyc.stable)} | {ex} | {simx} | {err} |")
    return c


def runs(mask, omega):
    """Omega intervals where ``mask`` is True."""
    out, start = [], None
    for k, m in enumerate(mask):
        if m and start is None:
            start = k
        if (not m or k == mask.size - 1) and start is not None:
            end = k if m else k - 1
            out.append((omega[start], omega[end]))
            start = None
    return out


def branch_table():
    cases = [("left, from the upper cycle at 1.25, down", 1.25, -1, -1.0, (0.5, 2.2)),
             ("left, from the upper cycle at 1.25, up", 1.25, -1, 1.0, (0.5, 2.2)),
             ("right, from the unstable cycle at 3.5, down", 3.5, 0, -1.0, (2.5, 8.0)),
             ("right, from the unstable cycle at 3.5, up", 3.5, 0, 1.0, (2.5, 8.0))]
    print("| branch | points | omega~ span | status | exact folds | DF label wrong on "
          "| max abs DF X err (S / U) | seconds |")
    print("|---|---|---|---|---|---|---|---|")
    for name, w, idx, d, bounds in cases:
        t = time.perf_counter()
        seed = gr.limit_cycles(MODEL, w).cycles[idx]
        b = orbit_branch(MODEL, seed, bounds, direction=d, ds=0.1, ds_max=0.8,
                         max_steps=400)
        dt = time.perf_counter() - t
        wrong = runs(~b.labels_agree, b.speed)
        # the DF's X~ against the orbit's first harmonic, as in the table above
        err = np.abs((b.approx_amplitude - b.harmonic) / b.harmonic)
        es = np.nanmax(err[b.stable]) if b.stable.any() else np.nan
        eu = np.nanmax(err[~b.stable]) if (~b.stable).any() else np.nan
        folds = ", ".join(f"{f:.4f}" for f in b.folds) or "-"
        wr = ", ".join(f"[{lo:.4f}, {hi:.4f}]" for lo, hi in wrong) or "nowhere"
        span = f"{b.speed.min():.4f}-{b.speed.max():.4f}"
        if b.speed[-1] not in (b.speed.min(), b.speed.max()):      # turned at a fold
            span += f", then to {b.speed[-1]:.4f}"
        print(f"| {name} | {b.speed.size} | {span} | "
              f"{b.status.code} | {folds} | {wr} | {100 * es:.1f}% / {100 * eu:.1f}% | "
              f"{dt:.0f} |")
    diagram = branch_diagram(MODEL.paper, MODEL.speed_range)
    print()
    print("DF folds (groundres.nonlinear.polynomial_branches.branch_diagram): "
          + ", ".join(f"{f.omega:.4f} (X~ {f.amplitude:.4f})" for f in diagram.folds))


def eta_direction(model, w):
    """A cyclic lag displacement eta~ = 1 with phi~ and every rate at rest (the other lag
    coordinates at rest too) as blade angles and rates in degrees (per tau) at speed
    ``w``: ``eta~ = kappa (n/2) zeta_1s`` (GroundModel.from_paper), so ``zeta_k =
    zeta_1s sin psi_k`` and ``zeta_k' = w zeta_1s cos psi_k`` (the blades move so that the
    fixed-frame lag vector stands still), blade k at azimuth ``2 pi (k - 1) / n`` at t = 0."""
    p = model.paper
    n = p.n_blades
    zeta_1s = 2.0 / (n * p.kappa)
    out = {}
    for k in range(n):
        psi = 2.0 * math.pi * k / n
        out[f"lag{k + 1}"] = math.degrees(zeta_1s * math.sin(psi))
        out[f"lag{k + 1}_dot"] = math.degrees(w * zeta_1s * math.cos(psi))
    return out


def threshold_table():
    ws = [3.5, 4.0, 5.0, 6.0, 7.0, 8.0]
    res = {"lco": gr.basin_threshold(MODEL, ws, direction="cycle"),
           "eta0": [gr.basin_threshold(MODEL, w, direction=eta_direction(MODEL, w)).rows[0]
                    for w in ws],
           "x0": gr.basin_threshold(MODEL, ws, direction={"x": 1.0})}
    print("| omega~ | DF X~_u | exact X~_u | critical s* (lco) | s* X~_u | omega~ s* X~_u | "
          "critical eta~0 | critical x~0 |")
    print("|---|---|---|---|---|---|---|---|")
    for i, w in enumerate(ws):
        lco, eta, x0 = res["lco"].rows[i], res["eta0"][i], res["x0"].rows[i]
        lower = min((c for c in gr.limit_cycles(MODEL, w).cycles if not c.stable),
                    key=lambda c: c.amplitude)
        (orb,) = gr.periodic_orbits(MODEL, w, seeds=[lower]).orbits
        x0s = f"{x0.threshold:.4f}" if x0.success else f"none ({x0.message})"
        print(f"| {w:g} | {lco.unstable_amplitude:.4f} | {orb.harmonics[0]:.4f} | "
              f"{lco.threshold:.4f} | {lco.critical_amplitude:.4f} | "
              f"{w * lco.critical_amplitude:.3f} | {eta.threshold:.4f} | {x0s} |")


if __name__ == "__main__":
    print(f"model: {MODEL.paper}\n")
    df_table()
    print()
    branch_table()
    print()
    threshold_table()
