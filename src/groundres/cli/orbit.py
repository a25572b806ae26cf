"""``groundres orbit``: exact periodic orbits against the describing function.

At each speed every describing-function limit cycle (Eqs. 22, 23, 27) seeds a
shooting solve of the exact nonlinear equations (21)-(23)
(:func:`groundres.timedomain.orbits.periodic_orbit`); the orbit's Floquet multipliers
give its true stability. With ``--json`` one JSON object is printed:
``{"model": ..., "cycles": [{"omega", "df": {"frequency", "amplitude",
"stable"}, "exact": {"frequency", "amplitude" (= "first_harmonic_amplitude"),
"half_peak_to_peak" (what ``simulate`` calls the amplitude), "max_abs_x", "stable",
"max_multiplier", "success", "message"}, "amplitude_error", "labels_agree"}, ...]}``;
the amplitude error is ``(X_DF - X_exact) / X_exact`` (first harmonics). Where the
describing function predicts a cycle the exact equations do not have, the
shooting fails and says so (``success: false``).

**The general route.** A model not of the paper's form (a fuselage moving in x
and y, several gear dampers), or any dimensional model at ``--rpm``/``--rad-s``,
is shot on its own multiblade equations
(:func:`groundres.timedomain.ground_orbits.ground_periodic_orbits`, identical
blades n >= 3, elements on fuselage coordinates; otherwise exit 2 pointing to
``simulate``), each equivalent-linearisation cycle a seed. ``--json`` prints
``{"model", "route", "speeds_rpm", "counts", "solutions": [{"rpm", "rad_s",
"frequency_rad_s", "frequency_hz", "period_s", "amplitude_x_m", "amplitude_y_m",
"hub_amplitude_x_m", "hub_amplitude_y_m", "lag_amplitude_deg", "stable",
"max_multiplier", "success", "message", "el": {"amplitude_x_m", "amplitude_y_m",
"frequency_rad_s", "stable"}, "amplitude_error_percent"}, ...]}`` (amplitudes half
peak-to-peak; ``amplitude_error_percent`` is ``100 (A_EL - A) / A`` of the larger
hub amplitude; nondimensional keys ``omega``, ``frequency``, ``period``,
``amplitude_x``, ``lag_amplitude_rad``, ``speeds`` for a scaled model). A failed
shooting is a row with ``success: false`` and null values; the command exits 3
when cycles were predicted and no orbit at all converged.
"""

from __future__ import annotations

import numpy as np

import math

from ._model import add_model_options, model_from_args
from ._output import emit_json
from ._speeds import add_speed_options, speeds_from_args

__all__ = ["register", "run"]

_MAX_SPEEDS = 50
_DEFAULT_SPEEDS = 12
_GENERAL_COUNT = 8        # speeds of the example's range when none is given (general route)


def register(sub) -> None:
    p = sub.add_parser("orbit", help="exact periodic orbits (shooting, Floquet) vs the "
                                     "describing function")
    add_model_options(p)
    add_speed_options(p, help_extra=f"; at most {_MAX_SPEEDS} speeds (shooting is per cycle)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _row(omega, cycle, orbit) -> dict:
    exact = orbit.to_dict()
    ok = bool(orbit.success)
    return {
        "omega": float(omega),
        "df": {"frequency": cycle.frequency, "amplitude": cycle.amplitude,
               "stable": cycle.stable},
        "exact": {"frequency": exact["frequency"] if ok else None,
                  "amplitude": exact["amplitude"] if ok else None,
                  "first_harmonic_amplitude": exact["amplitude"] if ok else None,
                  "half_peak_to_peak": exact["half_peak_to_peak"] if ok else None,
                  "max_abs_x": exact["max_abs_x"] if ok else None,
                  "stable": exact["stable"] if ok else None,
                  "max_multiplier": orbit.max_multiplier if ok else None,
                  "success": ok, "message": orbit.message},
        "amplitude_error": (cycle.amplitude - orbit.amplitude) / orbit.amplitude if ok else None,
        "labels_agree": (cycle.stable == orbit.stable) if ok else None,
    }


def run(args) -> int:
    from ..errors import ModelError
    from ..nonlinear.polynomial import polynomial_cycles
    from ..timedomain.orbits import periodic_orbit

    target = target_from_args(args)
    if target.rotorcraft is None or getattr(args, "rpm", None) is not None or \
            getattr(args, "rad_s", None) is not None:
        return _general(args, target)
    model = model_from_args(args)
    if args.omega is None and (args.example or args.model):
        lo, hi = target.example.omega_range          # the example's range, a few speeds
        omegas = np.linspace(lo, hi, _DEFAULT_SPEEDS)
    else:
        omegas = speeds_from_args(args) if args.omega else None
    if omegas is None or omegas.size > _MAX_SPEEDS:
        got = "none" if omegas is None else f"{omegas.size} speeds"
        raise ModelError(f"--omega must give 1 to {_MAX_SPEEDS} speeds for orbit, got {got}")
    rows = []
    for w in omegas:
        cycles = polynomial_cycles(model, float(w)).cycles
        orbits = periodic_orbit(model, float(w), "all")
        rows += [_row(w, c, o) for c, o in zip(cycles, orbits)]
    out = {"model": model.to_dict(), "speeds": omegas.tolist(), "cycles": rows}
    if args.json:
        emit_json(out)
    else:
        _summary(rows)
    return 0


def _fmt(value, spec):
    return "-" if value is None else format(value, spec)


def _summary(rows) -> None:
    print("X~: first-harmonic amplitudes (the DF's quantity); p-p/2: half peak-to-peak of "
          "the exact orbit (simulate's amplitude)")
    print(f"{'omega~':>8} {'X~ DF':>10} {'X~ exact':>10} {'p-p/2':>10} {'error':>8} {'DF':>9} "
          f"{'Floquet':>9} {'max|mu|':>8}")
    for r in rows:
        df, ex = r["df"], r["exact"]
        verdict = "-" if ex["stable"] is None else ("stable" if ex["stable"] else "unstable")
        print(f"{r['omega']:8.4g} {df['amplitude']:10.5g} {_fmt(ex['amplitude'], '10.5g')} "
              f"{_fmt(ex['half_peak_to_peak'], '10.5g')} "
              f"{_fmt(r['amplitude_error'], '8.2%')} "
              f"{'stable' if df['stable'] else 'unstable':>9} {verdict:>9} "
              f"{_fmt(ex['max_multiplier'], '8.4f')}")
        if not ex["success"]:
            print(f"{'':8} no exact orbit: {ex['message']}")
    if not rows:
        print("no describing-function limit cycle at these speeds")


# -- the general route ----------------------------------------------------------------
_MEASURED = ("frequency", "period", "amplitude", "hub_amplitude", "lag_amplitude", "stable",
             "max_multiplier", "multipliers_abs")


def _el_summary(cycle, si: bool) -> dict:
    if si:
        out = {f"amplitude_{k}_{'deg' if k in ('roll', 'pitch') else 'm'}":
               (math.degrees(v) if k in ("roll", "pitch") else v)
               for k, v in cycle.body_amplitudes.items()}
        out.setdefault("amplitude_x_m", cycle.hub_amplitudes[0])
        out.setdefault("amplitude_y_m", cycle.hub_amplitudes[1])
        out |= {"frequency_rad_s": cycle.frequency,
                "lag_amplitude_deg": math.degrees(cycle.lag_amplitude)}
    else:
        out = {f"amplitude_{k}": v for k, v in cycle.body_amplitudes.items()}
        out |= {"frequency": cycle.frequency, "lag_amplitude_rad": cycle.lag_amplitude}
    return out | {"stable": bool(cycle.stable)}


def _general_row(orbit, si: bool) -> dict:
    row = orbit.to_dict("SI" if si else "scaled")
    error = None
    if orbit.success and orbit.seed is not None:
        j = 0 if orbit.hub_amplitudes[0] >= orbit.hub_amplitudes[1] else 1
        exact = orbit.hub_amplitudes[j]
        error = 100.0 * (orbit.seed.hub_amplitudes[j] - exact) / exact if exact > 0 else None
    if not orbit.success:                   # the last Newton iterate is not an orbit
        row = {k: (None if k.startswith(_MEASURED) else v) for k, v in row.items()}
    row["el"] = None if orbit.seed is None else _el_summary(orbit.seed, si)
    row["amplitude_error_percent"] = error
    return row


def _general(args, target) -> int:
    from ..errors import ModelError
    from ..model.units import rad_s_to_rpm
    from ..nonlinear.equivalent import EquivalentModel, equivalent_cycles
    from ..timedomain.ground_orbits import ground_periodic_orbits

    g = target.ground
    speeds = target_speeds(args, target, default_count=_GENERAL_COUNT)
    if speeds.size > _MAX_SPEEDS:
        raise ModelError(f"orbit takes at most {_MAX_SPEEDS} speeds (shooting is per cycle), "
                         f"got {speeds.size}")
    ground_periodic_orbits(g, float(speeds[0]), seeds=())     # the form check, before EL
    em = EquivalentModel(g)
    si = g.units == "SI"
    rows, counts, messages, predicted = [], [], [], 0
    for w in speeds:
        cycles = equivalent_cycles(em, float(w))
        predicted += len(cycles)
        res = ground_periodic_orbits(g, float(w), cycles=cycles)
        counts.append(len(res.converged))
        rows += [_general_row(o, si) for o in res]
        messages += list(res.messages)
    out = {"model": g.name, "route": "shooting on the multiblade equations",
           "speeds_rpm" if si else "speeds": (rad_s_to_rpm(speeds) if si else speeds).tolist(),
           "counts": counts, "solutions": rows, "messages": messages}
    if args.json:
        emit_json(out)
    else:
        _summary_general(out, si)
    return 3 if predicted and not any(r["success"] for r in rows) else 0


def _summary_general(out, si) -> None:
    print(f"groundres orbit: {out['model']}, {out['route']}; {len(out['counts'])} speed(s), "
          f"{sum(out['counts'])} orbit(s)")
    for r in out["solutions"]:
        speed = f"{r['rpm']:8.2f} rpm" if si else f"omega~ {r['omega']:.5g}"
        if not r["success"]:
            print(f"{speed}  no orbit: {r['message']}")
            continue
        amps = ", ".join(f"{k[10:]} {v:.4g}" for k, v in r.items()
                         if k.startswith("amplitude_") and k != "amplitude_error_percent")
        lag = (f"lag {r['lag_amplitude_deg']:.3g} deg" if si else
               f"lag {r['lag_amplitude_rad']:.3g} rad")
        freq = r["frequency_rad_s" if si else "frequency"]
        err = r["amplitude_error_percent"]
        print(f"{speed}  {amps}, {lag}, {freq:.6g}{' rad/s' if si else ''}  "
              f"{'stable' if r['stable'] else 'unstable'} (max|mu| {r['max_multiplier']:.4f})"
              + ("" if err is None else f"  EL error {err:+.2f} %"))
    for msg in out["messages"]:
        print(f"note: {msg}")
