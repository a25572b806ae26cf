"""``groundres orbit``: exact periodic orbits against the limit cycles that seed them.

At each speed every limit cycle of the model (``groundres lco``'s, any method) seeds a
shooting solve of the exact multiblade equations
(:func:`groundres.timedomain.orbits.periodic_orbits`: the paper's Eqs. 21-23 for a model of
its form); the orbit's Floquet multipliers give its true stability. Models whose steady
state is a torus (dissimilar or failed blades, nonlinear lag dampers) have no periodic
orbit: their exact steady states are harmonic balance's tori of the individual-blade
equations (:func:`groundres.nonlinear.harmonic_cycles.harmonic_cycles`, the harmonic count raised
until the amplitudes change by less than 1e-3; stability from the torus's multipliers),
``method`` ``"hb"`` and each row ``quasi_periodic``.

With ``--json`` one object: ``command``, ``model``, ``method``, ``units``, ``speeds`` (the
unit typed; ``speeds_omega``, ``speeds_rpm``, ``speeds_rad_s``), ``counts`` (converged
orbits per speed), ``solutions`` and ``messages``. Each solution has ``speed`` (``omega``,
``rpm``, ``rad_s``), ``frequency`` (``frequency_rad_s``, ``frequency_hz``), ``period``
(model time; ``period_s``), ``amplitude``, ``amplitudes`` (half peak-to-peak, what
``simulate`` reports; ``amplitude_x_m`` ...), ``harmonics`` (1..5, of the coordinate that
moves most: the describing function's X~ is the first), ``lag_amplitude_deg``,
``lag_amplitudes_deg``, ``stable``, ``max_multiplier``, ``multipliers_abs``, ``status``,
``success``, ``message``, ``seed`` (the limit cycle: ``method``, ``frequency``,
``amplitudes``, ``stable``) and ``approximation_error`` (``(A_seed - A) / A`` in the
coordinate that moves most). A failed shooting is a row with ``success: false`` and null
values; the command exits 3 when cycles were predicted and no orbit at all converged.
"""

from __future__ import annotations

import time

from ..errors import ModelError
from ..io.units import Units, model_summary
from ._model import add_model_options, model_from_args
from ._output import emit_json, exit_status
from ._speeds import add_speed_options, speeds_from_args, typed_unit

__all__ = ["register", "run"]

_MAX_SPEEDS = 50
#: speeds of the model's range by default: the paper's polynomial seeds cost nothing,
#: equivalent linearisation seconds a speed
_DEFAULT_SPEEDS = {"paper": 12, "multiblade": 8, "hb": 8}
_MEASURED = ("frequency", "period", "amplitude", "hub_amplitude", "lag_amplitude", "harmonics",
             "stable", "max_multiplier", "multipliers_abs")


def register(sub) -> None:
    p = sub.add_parser("orbit", help="exact periodic orbits (shooting, Floquet) vs the "
                                     "limit cycles")
    add_model_options(p)
    add_speed_options(p, help_extra=f"; at most {_MAX_SPEEDS} speeds (shooting is per cycle)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _row(units: Units, orbit) -> dict:
    row = units.speed_keys(orbit.speed)
    row |= units.frequency_keys(orbit.frequency)
    row["period"] = orbit.period
    if units.si:
        row["period_s"] = orbit.period
    row |= units.amplitude_keys(orbit.amplitudes, orbit.hub_amplitudes)
    row |= units.lag_keys(orbit.lag_amplitudes)
    d = orbit.to_dict()
    row |= {"harmonics": d["harmonics"], "stable": orbit.stable,
            "max_multiplier": d["max_multiplier"], "multipliers_abs": d["multipliers_abs"],
            "status": orbit.status.code, "success": orbit.success, "message": orbit.message,
            "residual_norm": orbit.residual_norm, "iterations": orbit.iterations,
            "quasi_periodic": False}
    if not orbit.success:                     # the last Newton iterate is not an orbit
        row = {k: (None if k.startswith(_MEASURED) else v) for k, v in row.items()}
    seed = orbit.seed
    row["seed"] = None if seed is None or not hasattr(seed, "amplitudes") else (
        {"method": seed.method} | units.frequency_keys(seed.frequency)
        | units.amplitude_keys(seed.amplitudes, seed.hub_amplitudes)
        | units.lag_keys(seed.lag_amplitudes) | {"stable": bool(seed.stable)})
    row["approximation_error"] = d["approximation_error"] if orbit.success else None
    return row


def run(args) -> int:
    from ..timedomain.field import check_form
    from ..timedomain.orbits import choose_method, periodic_orbits

    model = model_from_args(args)
    try:
        check_form(model)
        method = choose_method(model, "auto")
    except ModelError:
        # no element, or a law that jumps at v = 0 (no shooting, and no torus either)
        if not model.elements or not all(e.law.continuous for e in model.elements):
            raise
        method = "hb"                    # no periodic orbit: the torus
    units = Units(model, typed_unit(args, model))
    speeds = speeds_from_args(args, model, default_count=_DEFAULT_SPEEDS[method])
    if speeds.size > _MAX_SPEEDS:
        raise ModelError(f"--{units.typed.replace('_', '-')} must give 1 to {_MAX_SPEEDS} "
                         f"speeds for orbit (shooting is per cycle), got {speeds.size} speeds")
    start = time.perf_counter()
    if method == "hb":
        return _tori(args, model, units, speeds, start)
    res = periodic_orbits(model, speeds, method=method)
    _emit(args, model, units, speeds, res, res.method, res.counts.tolist(),
          [_row(units, o) for o in res], start)
    # the seeding limit cycles failed (a linear damper: lco exits 3 too), or no shooting
    # converged
    failed = not res.seed_status.success or (bool(res.orbits) and not res.converged)
    return exit_status(not failed, "; ".join(res.messages) or "a shooting did not converge",
                       "orbit")


def _torus_row(units: Units, c) -> dict:
    row = units.speed_keys(c.speed) | units.frequency_keys(c.frequency)
    row["period"] = None
    if units.si:
        row["period_s"] = None
    row |= units.amplitude_keys(c.amplitudes, c.hub_amplitudes)
    row |= units.lag_keys(c.lag_amplitudes)
    d = c.details
    row |= {"harmonics": None, "stable": c.stable, "max_multiplier": d["max_multiplier"],
            "multipliers_abs": None, "status": d["status"], "success": True,
            "message": "converged", "residual_norm": d["residual"], "iterations": None,
            "quasi_periodic": c.quasi_periodic, "harmonic_count": d["harmonics"],
            "harmonics_converged": d["harmonics_converged"], "seed": None,
            "approximation_error": None}
    return row


def _tori(args, model, units: Units, speeds, start) -> int:
    """The steady states of a model without periodic orbits: harmonic balance's tori."""
    from ..nonlinear.limit_cycles import limit_cycles

    res = limit_cycles(model, speeds, method="hb")
    counts = [sum(1 for c in res.cycles if c.speed == float(w)) for w in res.speeds]
    _emit(args, model, units, speeds, res, "hb", counts,
          [_torus_row(units, c) for c in res.cycles], start)
    return exit_status(res.success, "; ".join(res.messages) or res.message, "orbit")


def _emit(args, model, units: Units, speeds, res, method: str, counts, solutions,
          start) -> None:
    """Print the JSON object (``--json``) or the table of the orbits or tori ``solutions``."""
    out = {"command": "orbit", "model": model_summary(model), "method": method,
           "units": units.block()}
    out |= units.speed_keys(speeds, key="speeds")
    out |= {"counts": counts, "solutions": solutions,
            "messages": list(res.messages), "status": res.status.code,
            "success": res.success, "elapsed_s": time.perf_counter() - start}
    if args.json:
        emit_json(out)
    else:
        _summary(out, units)


def _fmt(value, spec):
    return "-" if value is None else format(value, spec)


def _summary(out, units: Units) -> None:
    print(f"groundres orbit: {out['model']['name']} ({out['method']}); "
          f"{len(out['counts'])} speed(s), {sum(out['counts'])} orbit(s)")
    length = "m" if units.si else "x~"
    print(f"{units.speed_unit:>10} {'frequency':>12} {'amplitude (' + length + ')':>28} "
          f"{'lag deg':>8} {'seed error':>10}  stability")
    for r in out["solutions"]:
        if not r["success"]:
            print(f"{r['speed']:10.5g}  no orbit: {r['message']}")
            continue
        amps = ", ".join(f"{k} {v:.5g}" for k, v in r["amplitudes"].items())
        verdict = "stable" if r["stable"] else "unstable"
        print(f"{r['speed']:10.5g} {r['frequency']:12.8g} {amps:>28} "
              f"{_fmt(r['lag_amplitude_deg'], '8.4g')} {_fmt(r['approximation_error'], '10.2%')}"
              f"  {verdict} (max|mu| {r['max_multiplier']:.4f})")
    for msg in out["messages"]:
        print(f"note: {msg}")
    if not out["solutions"]:
        print("no limit cycle at these speeds to seed from")
