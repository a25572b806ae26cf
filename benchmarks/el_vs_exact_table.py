"""Tables of docs/nonlinear_elements.md: equivalent linearisation against time simulation.

For each shipped example with nonlinear elements, :func:`groundres.timedomain.compare.compare` (equivalent linearisation)
along its speed range (including speeds where the machine is stable at rest):
the largest stable EL cycle, a simulation started at its fuselage amplitudes,
and the errors ``(EL - exact) / exact`` in per cent of the x and y amplitudes,
the largest lag amplitude and the frequency. The markdown tables are printed
and written into docs/nonlinear_elements.md between the marker comments
``<!-- el-vs-exact:begin -->`` and ``<!-- el-vs-exact:end -->``.

Run: ``python benchmarks/el_vs_exact_table.py`` (about 3 minutes; ``--no-write``
only prints, ``--examples a,b`` picks examples).
"""

from __future__ import annotations

import argparse
import math
import pathlib
import time

import numpy as np

from groundres.io.reader import example
from groundres.model.units import rpm_to_rad_s
from groundres.timedomain.compare import compare

DOC = pathlib.Path(__file__).resolve().parents[1] / "docs" / "nonlinear_elements.md"
BEGIN, END = "<!-- el-vs-exact:begin -->", "<!-- el-vs-exact:end -->"

#: example -> speeds (rpm for the SI examples, omega~ for the scaled tongue1984)
SPEEDS = {
    "hammond1974_hydraulic": np.linspace(150.0, 350.0, 11),
    "hammond1974_lagdampers": np.linspace(150.0, 350.0, 11),
    "hammond1974_failed": np.linspace(150.0, 350.0, 11),
    "hammond1974_x": np.linspace(50.0, 400.0, 8),
    "tongue1984": np.linspace(1.0, 5.0, 9),
}


def _num(v, scale=1.0, digits=3):
    return "-" if v is None or not math.isfinite(v) else f"{v * scale:.{digits}g}"


def _err(v):
    return "-" if v is None else f"{v:+.1f}"


def table(name: str, comparison) -> str:
    """One markdown table (amplitudes in mm and deg for an SI model)."""
    rows = comparison.table_rows()
    si = comparison.model.units == "SI"
    coords = [c for c in ("x", "y") if any(k.startswith(f"{c}_approx") for k in rows[0])]
    sfx, lag_sfx, f_sfx = ("_m", "_deg", "_rad_s") if si else ("", "_rad", "")
    scale, unit = (1e3, " (mm)") if si else (1.0, "")
    head = ["rpm" if si else "omega~"]
    for c in coords:
        head += [f"{c} EL{unit}", f"{c} exact{unit}", f"{c} err %"]
    head += ["lag EL" + (" (deg)" if si else " (rad)"), "lag exact", "lag err %",
             "freq EL" + (" (rad/s)" if si else ""), "freq exact", "freq err %", "exact",
             "simulation", "verdict"]
    lines = [f"**{name}**", "", "| " + " | ".join(head) + " |",
             "|" + "---|" * len(head)]
    for r in rows:
        cells = [f"{r['rpm']:.0f}" if si else f"{r['omega']:.3g}"]
        for c in coords:
            cells += [_num(r[f"{c}_approx{sfx}"], scale), _num(r[f"{c}_exact{sfx}"], scale),
                      _err(r[f"error_{c}_pct"])]
        cells += [_num(r[f"lag_approx{lag_sfx}"]), _num(r[f"lag_exact{lag_sfx}"]),
                  _err(r["error_lag_pct"]), _num(r[f"frequency_approx{f_sfx}"], digits=4),
                  _num(r[f"frequency_exact{f_sfx}"], digits=4), _err(r["error_frequency_pct"]),
                  r["reference"] or "-", (r["sim_status"] or "-").replace("_", "-"),
                  r["verdict"]]
        lines.append("| " + " | ".join(cells) + " |")
    worst = {k: 100.0 * comparison.max_abs_error(k) for k in coords + ["lag", "frequency"]}
    lines += ["", "Largest |error|: " + ", ".join(
        f"{k} {v:.1f} %" if math.isfinite(v) else f"{k} -" for k, v in worst.items()) + "."]
    return "\n".join(lines)


def run(names) -> str:
    parts = []
    for name in names:
        g = example(name)
        speeds = SPEEDS[name]
        ws = rpm_to_rad_s(speeds) if g.units == "SI" else speeds
        start = time.perf_counter()
        comparison = compare(g, ws, method="el")
        elapsed = time.perf_counter() - start
        text = table(name, comparison)
        print(text, f"\n({elapsed:.0f} s)\n", flush=True)
        parts.append(text)
    return "\n\n".join(parts)


def write(text: str) -> None:
    doc = DOC.read_text()
    if BEGIN not in doc or END not in doc:
        raise SystemExit(f"{DOC}: the markers {BEGIN} and {END} are missing")
    head, rest = doc.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    DOC.write_text(f"{head}{BEGIN}\n\n{text}\n\n{END}{tail}")
    print(f"wrote {DOC}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--examples", default=",".join(SPEEDS))
    p.add_argument("--no-write", action="store_true")
    args = p.parse_args()
    names = [n.strip() for n in args.examples.split(",") if n.strip()]
    text = run(names)
    if not args.no_write and set(names) == set(SPEEDS):
        write(text)
    elif not args.no_write:
        print("(a subset of the examples: docs not written)")


if __name__ == "__main__":
    main()
