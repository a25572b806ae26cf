"""Regenerate the tables of docs/periodic_orbits.md (prints Markdown; ~3-5 minutes).

    python docs/periodic_orbits_tables.py > /tmp/tables.md
"""

import time

import numpy as np

from groundres import example
from groundres.nonlinear.polynomial_branches import branch_diagram
from groundres.timedomain import compare_df
from groundres.nonlinear import polynomial_cycles
from groundres.timedomain import periodic_orbit
from groundres.timedomain import periodic_branch
from groundres.timedomain import basin_threshold

EX = example("tongue1984")
MODEL = EX.model
GRID = [1.0, 1.25, 1.5, 1.75, 1.8, 1.84, 3.0, 3.1, 3.25, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0]


def yn(b):
    return "S" if b else "U"


def df_table():
    c = compare_df(MODEL, GRID, tau=3000.0)
    print("| omega~ | DF X~ | DF a~ | DF | exact X~ | max abs x~ | exact a~ | Floquet | "
          "max abs mu | sim X~ | DF X err | DF a err |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for i in range(c.omega.size):
        ok = c.orbit_success[i]
        ex = (f"{c.orbit_amplitude[i]:.4f} | {c.orbit_max_abs_x[i]:.4f} | "
              f"{c.orbit_frequency[i]:.4f} | {yn(c.floquet_stable[i])} | "
              f"{c.max_multiplier[i]:.4f}") if ok else "no orbit | - | - | - | -"
        sim = f"{c.sim_amplitude[i]:.4f}" if np.isfinite(c.sim_amplitude[i]) else "-"
        err = (f"{100 * c.df_amplitude_error[i]:+.2f}% | {100 * c.df_frequency_error[i]:+.3f}%"
               if ok else "- | -")
        print(f"| {c.omega[i]:g} | {c.df_amplitude[i]:.4f} | {c.df_frequency[i]:.4f} | "
              f"{yn(c.df_stable[i])} | {ex} | {sim} | {err} |")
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
        seed = polynomial_cycles(MODEL, w).cycles[idx]
        b = periodic_branch(MODEL, seed, bounds, direction=d, ds=0.1, ds_max=0.8,
                            max_steps=400)
        dt = time.perf_counter() - t
        wrong = runs(~b.labels_agree, b.omega)
        err = np.abs(b.amplitude_error)
        es = np.nanmax(err[b.stable]) if b.stable.any() else np.nan
        eu = np.nanmax(err[~b.stable]) if (~b.stable).any() else np.nan
        folds = ", ".join(f"{f:.4f}" for f in b.fold_omegas) or "-"
        wr = ", ".join(f"[{lo:.4f}, {hi:.4f}]" for lo, hi in wrong) or "nowhere"
        print(f"| {name} | {b.omega.size} | {b.omega.min():.4f}-{b.omega.max():.4f} | "
              f"{b.status} | {folds} | {wr} | {100 * es:.1f}% / {100 * eu:.1f}% | {dt:.0f} |")
    diagram = branch_diagram(MODEL, EX.omega_range)
    print()
    print("DF folds (groundres.nonlinear.polynomial_branches.branch_diagram): "
          + ", ".join(f"{f.omega:.4f} (X~ {f.amplitude:.4f})" for f in diagram.folds))


def threshold_table():
    ws = [3.5, 4.0, 5.0, 6.0, 7.0, 8.0]
    res = {s: basin_threshold(MODEL, ws, shape=s) for s in ("lco", "eta0", "x0")}
    print("| omega~ | DF X~_u | exact X~_u | critical s* (lco) | s* X~_u | omega~ s* X~_u | "
          "critical eta~0 | critical x~0 |")
    print("|---|---|---|---|---|---|---|---|")
    for i, w in enumerate(ws):
        orb = periodic_orbit(MODEL, w, "lower")
        lco, eta = res["lco"], res["eta0"]
        x0 = res["x0"]
        x0s = f"{x0.critical_scale[i]:.4f}" if x0.row_success[i] else f"none ({x0.messages[i]})"
        print(f"| {w:g} | {lco.unstable_amplitude[i]:.4f} | {orb.amplitude:.4f} | "
              f"{lco.critical_scale[i]:.4f} | {lco.critical_amplitude[i]:.4f} | "
              f"{w * lco.critical_amplitude[i]:.3f} | {eta.critical_scale[i]:.4f} | {x0s} |")


if __name__ == "__main__":
    print(f"model: {MODEL}\n")
    df_table()
    print()
    branch_table()
    print()
    threshold_table()
