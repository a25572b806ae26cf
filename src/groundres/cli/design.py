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
  blade's damper degraded together, with the worst case named;
* ``margin``: the least damping ratio of any mode and where (multiblade
  eigenvalues for identical blades, Floquet exponents otherwise).

With ``--json`` one object with the keys ``lag_damping``, ``gear_damping``,
``failed_dampers`` and ``stability_margin`` (those asked for by ``--only``); speeds
in rpm and rad/s for a dimensional model, omega~ otherwise.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ModelError
from ._common import add_model_options, add_omega_option, emit_json, target_from_args, \
    target_speeds

__all__ = ["register", "run", "PARTS"]

#: the answers, in the order printed
PARTS = ("lag", "gear", "failed", "margin")


def register(sub) -> None:
    p = sub.add_parser("design", help="design answers: the lag and gear damping needed, "
                                      "failed dampers, the stability margin")
    add_model_options(p)
    add_omega_option(p, help_extra="; default: the model's range")
    p.add_argument("--only", metavar="PART,...",
                   help=f"compute only these, comma-separated from {', '.join(PARTS)} "
                        "(default: all)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _parts(text) -> tuple:
    if text is None:
        return PARTS
    parts = tuple(p.strip() for p in text.split(",") if p.strip())
    bad = [p for p in parts if p not in PARTS]
    if bad or not parts:
        raise ModelError(f"--only must list parts from {', '.join(PARTS)}, got {text!r}")
    return parts


class _Speeds:
    """The ground model's speeds as the output shows them (rpm and rad/s, or omega~)."""

    def __init__(self, target):
        self.si = target.dimensional

    def __call__(self, key: str, value) -> dict:
        from ..model.units import rad_s_to_rpm

        value = np.asarray(value, dtype=float)
        if not self.si:
            return {key: value.tolist()}
        return {f"{key}_rpm": rad_s_to_rpm(value).tolist(), f"{key}_rad_s": value.tolist()}

    def bands(self, bands) -> dict:
        return self("bands", np.reshape(bands.as_lists(), (-1, 2)))

    def text(self, value) -> str:
        from ..model.units import rad_s_to_rpm

        return f"{rad_s_to_rpm(value):.6g} rpm" if self.si else f"omega~ {value:.6g}"


def _lag(model, lo, hi, speeds, si):
    from ..linear.design import stabilising_damping

    r = stabilising_damping(model, "lag", lo, hi)
    unit = "N_m_s_per_rad" if si else "scaled"
    out = {f"least_{unit}": r.value, f"current_{unit}": r.current, "margin": r.margin,
           "success": r.success, "message": r.message} | speeds("peak_speed", r.peak_speed)
    if math.isfinite(r.nondimensional):
        out["nb"] = r.nondimensional
    return out


def _gear(model, lo, hi, speeds, si):
    from ..linear.design import stabilising_damping

    r = stabilising_damping(model, "gear", lo, hi)
    key = "gear_damping_N_s_per_m" if si else "gear_damping_scaled"
    out = {"least_scale": r.value, "margin": r.margin, key: list(r.gear_damping),
           "success": r.success, "message": r.message} | speeds("peak_speed", r.peak_speed)
    if math.isfinite(r.nondimensional):
        out["n0"] = r.nondimensional
    return out


def _failed(ground, lo, hi, speeds):
    from ..linear.design import failed_damper_study

    study = failed_damper_study(ground, lo, hi, all_blades=True)

    def case(c):
        peak = c["peak_growth"]
        return {"blade": c["blade"], "fraction": c["fraction"],
                "peak_growth": peak if math.isfinite(peak) else None} | speeds.bands(c["bands"])

    def worst(cases):
        c = max(cases, key=lambda c: (c["peak_growth"], c["width"]))
        return case(c) if math.isfinite(c["peak_growth"]) else None

    return {"symmetric": study.symmetric, "fractions": list(study.fractions),
            "one_blade": [case(c) for c in study.cases],
            "all_blades": [case(c) for c in study.all_cases],
            "worst": worst(study.cases + study.all_cases), "worst_one_blade": worst(study.cases)}


def _margin(ground, grid, speeds):
    from ..linear.design import stability_margin

    m = stability_margin(ground, grid)
    return {"damping_ratio": m.damping_ratio, "mode": m.mode, "growth_rate": m.growth_rate,
            "route": m.route} | speeds("speed", m.speed)


def run(args) -> int:
    parts = _parts(args.only)
    target = target_from_args(args)
    grid = np.sort(target_speeds(args, target))
    if grid.size < 2:
        raise ModelError("design needs a speed range (--rpm LO:HI[:N], --rad-s LO:HI[:N] or "
                         "--omega lo:hi[:count]), got a single speed")
    lo, hi = float(grid[0]), float(grid[-1])
    ground, si = target.ground, target.dimensional
    # a paper model's answers are also given as nb~ and n0~
    model = target.rotorcraft if (target.rotorcraft is not None and not si) else ground
    speeds = _Speeds(target)
    name = target.example.name if target.example is not None else ground.name
    out = {"model": name, "units": ground.units} | speeds("speed_range", [lo, hi])
    if "lag" in parts:
        out["lag_damping"] = _lag(model, lo, hi, speeds, si)
    if "gear" in parts:
        out["gear_damping"] = _gear(model, lo, hi, speeds, si)
    if "failed" in parts:
        out["failed_dampers"] = _failed(ground, lo, hi, speeds)
    if "margin" in parts:
        out["stability_margin"] = _margin(ground, grid, speeds)
    if args.json:
        emit_json(out)
    else:
        _summary(out, speeds, si, lo, hi)
    return 0


def _summary(out, speeds, si, lo, hi):
    print(f"groundres design: {out['model']}, {speeds.text(lo)} to {speeds.text(hi)}")
    lag, gear = out.get("lag_damping"), out.get("gear_damping")
    unit = " N m s/rad" if si else " (scaled units)"
    if lag:
        value = lag[f"least_{'N_m_s_per_rad' if si else 'scaled'}"]
        print(f"least lag damping (every blade): {value:.6g}{unit}" if lag["success"] else
              f"least lag damping: none found ({lag['message']})")
        if lag["success"]:
            print(f"  the model has {lag['margin']:.4g} times that")
    if gear:
        values = gear.get("gear_damping_N_s_per_m", gear.get("gear_damping_scaled"))
        dampers = ", ".join(f"{v:.6g}" for v in values)
        print(f"least gear damping: {gear['least_scale']:.6g} times the model's "
              f"({dampers}{' N s/m' if si else ''})" if gear["success"] else
              f"least gear damping: none found ({gear['message']})")
    failed = out.get("failed_dampers")
    if failed:
        _failed_summary(failed, speeds, si)
    margin = out.get("stability_margin")
    if margin:
        where = margin.get("speed_rpm", margin.get("speed"))
        print(f"stability margin: least damping ratio {margin['damping_ratio']:.6g} "
              f"({margin['mode']}, {margin['route']}) at "
              f"{where:.6g} {'rpm' if si else 'omega~'}")


def _failed_summary(failed, speeds, si):
    key = "bands_rpm" if si else "bands"
    print("failed and degraded lag dampers (unstable bands, "
          f"{'rpm' if si else 'omega~'}):")
    for c in failed["one_blade"] + failed["all_blades"]:
        who = ("every blade" if c["blade"] == "all" else
               "any one blade" if failed["symmetric"] else f"blade {c['blade']}")
        spans = "; ".join(f"{a:.6g}-{b:.6g}" for a, b in c[key]) or "stable"
        print(f"  {who} at {100 * c['fraction']:.0f} %: {spans}")
    for label, worst in (("worst", failed["worst"]),
                         ("worst with one blade", failed["worst_one_blade"])):
        if worst is None:
            print(f"  {label}: stable in every case")
            continue
        who = ("every blade" if worst["blade"] == "all" else
               "any one blade" if failed["symmetric"] else f"blade {worst['blade']}")
        print(f"  {label}: {who} at {100 * worst['fraction']:.0f} % "
              f"(peak growth {worst['peak_growth']:.4g}{' 1/s' if si else ''})")
