"""``groundres lco``: every describing-function limit cycle at the given speeds.

``--omega`` is a value or a range ``lo:hi[:count]`` (default: the example's
range). With ``--json`` one JSON object is printed:
``{"model": ..., "speeds": [...], "counts": [...], "solutions": [{"omega",
"frequency", "amplitude", "stable", "c_total", "growth_slope"}, ...],
"messages": [...]}`` with the nondimensional X~ and a~ (Eqs. 22, 23, 27). For
an ``--example`` that has a dimensional helicopter each solution also carries
``amplitude_m`` (fuselage amplitude, metres, ``x = x~ / gamma``), ``rpm`` (rotor
speed) and ``frequency_hz``; a model with ``kappa`` (``--kappa`` or such an
example) adds ``lag_deg``, the largest blade lag angle in degrees.
"""

from __future__ import annotations


import numpy as np

from ._common import (add_model_options, add_omega_option, check_plot_path, emit_json,
                      example_helicopter, model_from_args, save_figure, speeds_from_args)

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("lco", help="every describing-function limit cycle and its stability")
    add_model_options(p)
    add_omega_option(p, help_extra="; default: the example's range")
    p.add_argument("--plot", metavar="FILE.png",
                   help="write amplitude and frequency of every cycle against speed")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)








def _solutions(response, heli):
    from ..nonlinear.cycles import lag_amplitude
    from ..model.units import rad_s_to_hz, rad_s_to_rpm

    lag = (np.degrees(lag_amplitude(response.model, response.mode))
           if response.model.kappa is not None and response.model.n_blades >= 3 else None)
    out = []
    for k in range(response.omega.size):
        row = {"omega": float(response.omega[k]), "frequency": float(response.frequency[k]),
               "amplitude": float(response.amplitude[k]), "stable": bool(response.stable[k]),
               "c_total": float(response.c_total[k]),
               "growth_slope": float(response.growth_slope[k])}
        if heli is not None:
            row["amplitude_m"] = float(heli.fuselage_m(response.amplitude[k]))
            row["rpm"] = float(rad_s_to_rpm(heli.omega_rad_s(response.omega[k])))
            row["frequency_hz"] = float(rad_s_to_hz(heli.omega_rad_s(response.frequency[k])))
        if lag is not None:
            row["lag_deg"] = float(lag[k])
        out.append(row)
    return out


def run(args) -> int:
    from ..nonlinear.cycles import lco_response

    model = model_from_args(args)
    omega = speeds_from_args(args)
    check_plot_path(args.plot)
    response = lco_response(model, omega)
    heli = example_helicopter(args)
    out = {"model": model.to_dict(), "speeds": omega.tolist(),
           "counts": response.count.tolist(), "solutions": _solutions(response, heli),
           "messages": list(response.messages)}
    if heli is not None:
        out["helicopter"] = heli.to_dict()
    if args.plot:
        _plot(response, args.plot)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        _summary(out)
    return 0


def _plot(response, path):
    from ..plots.lco_points import lco_points_figure

    save_figure(lco_points_figure(response), path)


def _summary(out):
    m = out["model"]
    print(f"groundres lco: epsilon={m['epsilon']:g} nu0={m['nu0']:g} n0~={m['n0']:g} "
          f"nb~={m['nb']:g} pb0~={m['pb0']:g}; {len(out['speeds'])} speed(s), "
          f"{len(out['solutions'])} limit cycle(s)")
    print(f"{'omega~':>12} {'a~':>12} {'X~':>14}  stability" + (
        f" {'X (m)':>12} {'rpm':>9} {'lag (deg)':>10}" if out.get("helicopter") else ""))
    for s in out["solutions"]:
        extra = (f" {s['amplitude_m']:12.5g} {s['rpm']:9.2f} {s.get('lag_deg', 0):10.4g}"
                 if "rpm" in s else "")
        print(f"{s['omega']:12.6g} {s['frequency']:12.8g} {s['amplitude']:14.8g}  "
              f"{'stable' if s['stable'] else 'unstable':9}{extra}")
    for msg in out["messages"]:
        print(f"note: {msg}")
    if out.get("plot"):
        print(f"plot: {out['plot']}")
