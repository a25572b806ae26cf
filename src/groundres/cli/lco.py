"""``groundres lco``: every describing-function limit cycle at the given speeds.

A model not of the paper's form (a fuselage moving in x and y, nonlinear lag
dampers, several elements), or any dimensional model at ``--rpm``/``--rad-s``,
takes the general route: the equivalent linearisation of every element
(:func:`groundres.nonlinear.equivalent.equivalent_cycles`), whose JSON has
``{"model", "speeds_rpm", "counts", "solutions": [{"rpm", "rad_s",
"frequency_rad_s", "frequency_hz", "amplitude_x_m", "amplitude_y_m",
"hub_amplitude_x_m", "hub_amplitude_y_m", "lag_amplitude_deg", "stable", ...}]}``
(amplitudes half peak-to-peak; nondimensional keys for a scaled model).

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

from ..errors import ModelError
from ._common import (add_model_options, add_omega_option, check_plot_path, emit_json,
                      example_helicopter, save_figure, speeds_from_args, target_from_args,
                      target_speeds)

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("lco", help="every describing-function limit cycle and its stability")
    add_model_options(p)
    add_omega_option(p, help_extra="; default: the example's range")
    p.add_argument("--plot", metavar="FILE.png",
                   help="write amplitude and frequency of every cycle against speed to this PNG")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)








def _solutions(response, heli):
    from ..nonlinear.polynomial import lag_amplitude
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


_GENERAL_COUNT = 12


def _general_row(cycle, si: bool) -> dict:
    import math

    from ..model.units import amplitude_keys, rad_s_to_hz, rad_s_to_rpm

    row = {"rad_s" if si else "omega": cycle.speed}
    if si:
        row = {"rpm": float(rad_s_to_rpm(cycle.speed))} | row
        row["frequency_rad_s"] = cycle.frequency
        row["frequency_hz"] = float(rad_s_to_hz(cycle.frequency))
        row |= amplitude_keys(cycle.body_amplitudes, cycle.hub_amplitudes)
        row["lag_amplitude_deg"] = math.degrees(cycle.lag_amplitude)
        row["lag_amplitudes_deg"] = [math.degrees(v) for v in cycle.lag_amplitudes]
    else:
        row["frequency"] = cycle.frequency
        row |= amplitude_keys(cycle.body_amplitudes, cycle.hub_amplitudes, si=False)
        row["lag_amplitude_rad"] = cycle.lag_amplitude
    row.update({"stable": bool(cycle.stable), "growth_slope": cycle.growth_slope,
                "others_stable": bool(cycle.others_stable), "status": cycle.status.code,
                "coefficients": [{"element": lab, "stiffness": k, "damping": c}
                                 for lab, k, c in cycle.coefficients]})
    return row


def _general(args, target) -> int:
    from ..model.units import rad_s_to_rpm
    from ..nonlinear.equivalent import EquivalentModel, equivalent_cycles

    g = target.ground
    if not g.elements:
        raise ModelError(f"{g.name!r} has no nonlinear element: no limit cycle to find (add "
                         f"e.g. hydraulic_coefficient_N_s2_per_m2 or an [[element]] table)")
    speeds = target_speeds(args, target, default_count=_GENERAL_COUNT)
    if speeds.size > _MAX_GENERAL:
        raise ModelError(f"the general route takes at most {_MAX_GENERAL} speeds (about a "
                         f"second or more each), got {speeds.size}")
    check_plot_path(args.plot)
    em = EquivalentModel(g)
    si = g.units == "SI"
    rows, counts, messages = [], [], []
    for w in speeds:
        res = equivalent_cycles(em, float(w))
        counts.append(len(res.cycles))
        rows += [_general_row(c, si) for c in res.cycles]
        messages += list(res.messages)
    out = {"model": g.name, "route": "equivalent linearisation",
           "speeds_rpm" if si else "speeds": (rad_s_to_rpm(speeds) if si else speeds).tolist(),
           "counts": counts, "solutions": rows, "messages": messages}
    if args.plot:
        _plot_general(out, args.plot, si)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        _summary_general(out, si)
    return 0


def _plot_general(out, path, si):
    from ..plots.lco_points import equivalent_points_figure

    save_figure(equivalent_points_figure(out["solutions"], si), path)


def _summary_general(out, si):
    print(f"groundres lco: {out['model']}, equivalent linearisation; "
          f"{len(out['counts'])} speed(s), {len(out['solutions'])} limit cycle(s)")
    for s in out["solutions"]:
        amps = ", ".join(f"{k[10:]} {v:.4g}" for k, v in s.items()
                         if k.startswith("amplitude_"))
        speed = f"{s['rpm']:8.2f} rpm" if si else f"omega~ {s['omega']:.5g}"
        lag = (f"lag {s['lag_amplitude_deg']:.3g} deg" if si else
               f"lag {s['lag_amplitude_rad']:.3g} rad")
        freq = s["frequency_rad_s" if si else "frequency"]
        print(f"{speed}  {amps}, {lag}, {freq:.5g} {'rad/s' if si else ''}  "
              f"{'stable' if s['stable'] else 'unstable'}")
    for msg in out["messages"]:
        print(f"note: {msg}")


_MAX_GENERAL = 400


def run(args) -> int:
    from ..nonlinear.polynomial import polynomial_response

    target = target_from_args(args)
    if target.rotorcraft is None or getattr(args, "rpm", None) is not None or \
            getattr(args, "rad_s", None) is not None:
        return _general(args, target)
    model = target.rotorcraft
    omega = speeds_from_args(args)
    check_plot_path(args.plot)
    response = polynomial_response(model, omega)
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
