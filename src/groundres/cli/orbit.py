"""``groundres orbit``: exact periodic orbits against the describing function.

At each speed every describing-function limit cycle (Eqs. 22, 23, 27) seeds a
shooting solve of the exact nonlinear equations (21)-(23)
(:func:`groundres.periodic.periodic_orbit`); the orbit's Floquet multipliers
give its true stability. With ``--json`` one JSON object is printed:
``{"model": ..., "cycles": [{"omega", "df": {"frequency", "amplitude",
"stable"}, "exact": {"frequency", "amplitude", "stable", "max_multiplier",
"success", "message"}, "amplitude_error", "labels_agree"}, ...]}``; the
amplitude error is ``(X_DF - X_exact) / X_exact`` (first harmonics). Where the
describing function predicts a cycle the exact equations do not have, the
shooting fails and says so (``success: false``).
"""

from __future__ import annotations

from ._common import (add_model_options, add_omega_option, emit_json, model_from_args,
                      speeds_from_args)

__all__ = ["register", "run"]

_MAX_SPEEDS = 50


def register(sub) -> None:
    p = sub.add_parser("orbit", help="exact periodic orbits (shooting, Floquet) vs the "
                                     "describing function")
    add_model_options(p)
    add_omega_option(p, help_extra=f"; at most {_MAX_SPEEDS} speeds (shooting is per cycle)")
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
                  "stable": exact["stable"] if ok else None,
                  "max_multiplier": orbit.max_multiplier if ok else None,
                  "success": ok, "message": orbit.message},
        "amplitude_error": (cycle.amplitude - orbit.amplitude) / orbit.amplitude if ok else None,
        "labels_agree": (cycle.stable == orbit.stable) if ok else None,
    }


def run(args) -> int:
    from ..errors import ModelError
    from ..nonlinear.cycles import limit_cycles
    from ..timedomain.orbits import periodic_orbit

    model = model_from_args(args)
    omegas = speeds_from_args(args) if args.omega or args.example or args.model else None
    if omegas is None or omegas.size > _MAX_SPEEDS:
        got = "none" if omegas is None else f"{omegas.size} speeds"
        raise ModelError(f"--omega must give 1 to {_MAX_SPEEDS} speeds for orbit, got {got}")
    rows = []
    for w in omegas:
        cycles = limit_cycles(model, float(w)).cycles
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
    print(f"{'omega~':>8} {'X~ DF':>10} {'X~ exact':>10} {'error':>8} {'DF':>9} "
          f"{'Floquet':>9} {'max|mu|':>8}")
    for r in rows:
        df, ex = r["df"], r["exact"]
        verdict = "-" if ex["stable"] is None else ("stable" if ex["stable"] else "unstable")
        print(f"{r['omega']:8.4g} {df['amplitude']:10.5g} {_fmt(ex['amplitude'], '10.5g')} "
              f"{_fmt(r['amplitude_error'], '8.2%')} "
              f"{'stable' if df['stable'] else 'unstable':>9} {verdict:>9} "
              f"{_fmt(ex['max_multiplier'], '8.4f')}")
        if not ex["success"]:
            print(f"{'':8} no exact orbit: {ex['message']}")
    if not rows:
        print("no describing-function limit cycle at these speeds")
