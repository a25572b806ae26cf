"""``groundres design``: the damping a rotorcraft needs, failed dampers, its stability margin.

Examples::

    groundres design --example hammond1974                 # the file's [speeds] rpm
    groundres design --model helicopter.toml --rpm 150:350 --json
    groundres design --example hammond1974 --only lag,margin --json

Over the speed range (``--rpm LO:HI[:N]``, ``--rad-s`` or ``--omega``; default the
model's own range, N = 200 speeds for the margin's grid):

* ``lag``: the least lag damper on every blade with no unstable speed
  (:func:`groundres.linear.design.stabilising_damping`), N m s/rad;
* ``gear``: the least factor on the gear (fuselage) damping, and the gear dampers
  it gives, N s/m;
* ``failed``: each blade's lag damper failed in turn (its damper at 50, 25, 10 and
  0 %, the others intact; one blade when the blades are identical) and every
  blade's damper degraded together, with the worst case named; a blade whose damper is
  already zero has nothing to degrade: no rows, one line (``undamped_blades``);
* ``margin``: the least damping ratio of any mode and where (multiblade
  eigenvalues for identical blades, Floquet exponents otherwise).

With ``--json`` one object with the keys ``lag_damping``, ``gear_damping``,
``failed_dampers`` and ``stability_margin`` (those asked for by ``--only``), ``status``,
``success`` and ``elapsed_s``; speeds in rpm and rad/s for a dimensional model, omega~
otherwise.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..errors import ModelError
from ..io.units import Units, model_summary
from ..linear.design import PARTS
from ..validation import check_distinct, split_items
from ._model import add_model_options, model_from_args
from ._output import emit_json, exit_status
from ._speeds import add_speed_options, speeds_from_args, typed_unit

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("design", help="design answers: the lag and gear damping needed, "
                                      "failed dampers, the stability margin")
    add_model_options(p)
    add_speed_options(p, help_extra="; default: the model's range")
    p.add_argument("--only", metavar="PART,...",
                   help=f"compute only these, comma-separated from {', '.join(PARTS)} "
                        "(default: all)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _parts(text) -> tuple:
    if text is None:
        return PARTS
    parts = tuple(split_items("--only", text))
    bad = [p for p in parts if p not in PARTS]
    if bad or not parts:
        raise ModelError(f"--only must list parts from {', '.join(PARTS)}, got {text!r}")
    check_distinct("--only", parts, text, "names a part")
    return parts


class _Speeds:
    """Speeds as the output shows them: the unit typed, and rpm and rad/s for an SI model."""

    def __init__(self, units: Units):
        self.units = units
        self.si = units.si

    def __call__(self, key: str, value) -> dict:
        return self.units.speed_keys(value, key=key)

    def bands(self, bands) -> dict:
        return self("bands", np.reshape(bands.as_lists() if hasattr(bands, "as_lists") else
                                        [list(b) for b in bands], (-1, 2)))

    def text(self, value) -> str:
        return f"{float(self.units.speed(value)):.6g} {self.units.speed_unit}"


def _lag(r, speeds, si):
    unit = "N_m_s_per_rad" if si else "scaled"
    out = {f"least_{unit}": r.value if r.found else None, f"current_{unit}": r.current,
           "margin": r.margin if r.found else None, "found": r.found,
           "unstable_again": r.unstable_again, "status": r.status.code, "success": r.success,
           "message": speeds.units.restated(r.message)} | speeds("peak_speed", r.peak_speed)
    out["nb"] = r.nondimensional if math.isfinite(r.nondimensional) else None
    out["weakest_blade"] = None if r.weakest is None else r.weakest + 1
    return out


def _gear(r, speeds, si):
    key = "gear_damping_N_s_per_m" if si else "gear_damping_scaled"
    out = {"least_scale": r.value if r.found else None, "margin": r.margin if r.found
           else None, key: list(r.gear_damping), "found": r.found,
           "unstable_again": r.unstable_again, "status": r.status.code,
           "success": r.success, "message": speeds.units.restated(r.message)} | \
        speeds("peak_speed", r.peak_speed)
    out["n0"] = r.nondimensional if math.isfinite(r.nondimensional) else None
    return out


def _failed(study, speeds):
    def case(c):
        peak = c["peak_growth"]
        return {"blade": c["blade"], "fraction": c["fraction"],
                "peak_growth": peak if math.isfinite(peak) else None} | speeds.bands(c["bands"])

    def worst(cases):
        c = max(cases, key=lambda c: (c["peak_growth"], c["width"]), default=None)
        return case(c) if c is not None and math.isfinite(c["peak_growth"]) else None

    return {"symmetric": study.symmetric, "fractions": list(study.fractions),
            "undamped_blades": list(study.undamped),
            "one_blade": [case(c) for c in study.cases],
            "all_blades": [case(c) for c in study.all_cases],
            "worst": worst(study.cases + study.all_cases), "worst_one_blade": worst(study.cases)}


def _margin(m, speeds):
    return {"damping_ratio": m.damping_ratio, "mode": m.mode, "growth_rate": m.growth_rate,
            "method": m.method} | speeds("speed", m.speed)


def run(args) -> int:
    from ..linear.design import design

    start = time.perf_counter()
    parts = _parts(args.only)
    model = model_from_args(args)
    units = Units(model, typed_unit(args, model))
    grid = np.sort(speeds_from_args(args, model))
    if grid.size < 2:
        raise ModelError("design needs a speed range (--rpm LO:HI[:N], --rad-s LO:HI[:N] or "
                         "--omega lo:hi[:count]), got a single speed")
    lo, hi = float(grid[0]), float(grid[-1])
    result = design(model, lo, hi, parts=parts, n_speeds=grid.size)
    si = units.si
    speeds = _Speeds(units)
    out = {"command": "design", "model": model_summary(model),
           "method": result.method,
           "units": units.block()}
    out |= speeds("speed_range", [lo, hi])
    out |= {"lag_damping": _lag(result.lag, speeds, si) if result.lag else None,
            "gear_damping": _gear(result.gear, speeds, si) if result.gear else None,
            "failed_dampers": _failed(result.failed, speeds) if result.failed else None,
            "stability_margin": _margin(result.margin, speeds) if result.margin else None,
            "status": result.status.code, "success": result.success,
            "elapsed_s": time.perf_counter() - start}
    if args.json:
        emit_json(out)
    else:
        _summary(out, speeds, si, lo, hi)
    bad = [f"{name}: {speeds.units.restated(part.message)}" for name, part in
           (("lag", result.lag), ("gear", result.gear)) if part is not None and not part.success]
    return exit_status(result.success, "; ".join(bad) or result.message, "design")


def _again(part):
    if part["unstable_again"]:
        print("  more is not always safer: twice that is unstable again (the peak growth "
              "is not monotone in the damping)")


def _summary(out, speeds, si, lo, hi):
    print(f"groundres design: {out['model']['name']}, {speeds.text(lo)} to {speeds.text(hi)}")
    lag, gear = out.get("lag_damping"), out.get("gear_damping")
    unit = " N m s/rad" if si else " (scaled units)"
    if lag:
        value = lag[f"least_{'N_m_s_per_rad' if si else 'scaled'}"]
        print(f"least lag damping (every blade): {value:.6g}{unit}" if lag["found"] else
              f"least lag damping: none suffices ({lag['message']})")
        if lag["found"]:
            who = "the model" if lag.get("weakest_blade") is None else \
                f"its weakest blade (blade {lag['weakest_blade']})"
            print(f"  {who} has {lag['margin']:.4g} times that")
        _again(lag)
    if gear:
        values = gear.get("gear_damping_N_s_per_m", gear.get("gear_damping_scaled"))
        dampers = ", ".join(f"{v:.6g}" for v in values)
        print(f"least gear damping: {gear['least_scale']:.6g} times the model's "
              f"({dampers}{' N s/m' if si else ''})" if gear["found"] else
              f"least gear damping: none suffices ({gear['message']})")
        _again(gear)
    failed = out.get("failed_dampers")
    if failed:
        _failed_summary(failed, speeds, si)
    margin = out.get("stability_margin")
    if margin:
        print(f"stability margin: least damping ratio {margin['damping_ratio']:.6g} "
              f"({margin['mode']}, {margin['method']}) at "
              f"{margin['speed']:.6g} {speeds.units.speed_unit}")


def _failed_summary(failed, speeds, si):
    key = "bands"
    print("failed and degraded lag dampers (unstable bands, "
          f"{speeds.units.speed_unit}):")
    for c in failed["one_blade"] + failed["all_blades"]:
        who = ("every blade" if c["blade"] == "all" else
               "any one blade" if failed["symmetric"] else f"blade {c['blade']}")
        spans = "; ".join(f"{a:.6g}-{b:.6g}" for a, b in c[key]) or "stable"
        print(f"  {who} at {100 * c['fraction']:.0f} %: {spans}")
    if failed["undamped_blades"]:
        blades = ", ".join(str(b) for b in failed["undamped_blades"])
        print(f"  no lag damper to degrade on blade(s) {blades} (zero already)")
    if not failed["one_blade"] + failed["all_blades"]:
        return
    for label, worst in (("worst", failed["worst"]),
                         ("worst with one blade", failed["worst_one_blade"])):
        if worst is None:
            print(f"  {label}: stable in every case")
            continue
        who = ("every blade" if worst["blade"] == "all" else
               "any one blade" if failed["symmetric"] else f"blade {worst['blade']}")
        print(f"  {label}: {who} at {100 * worst['fraction']:.0f} % "
              f"(peak growth {worst['peak_growth']:.4g}{' 1/s' if si else ''})")
