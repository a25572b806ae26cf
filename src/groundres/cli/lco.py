"""``groundres lco``: every limit cycle at the given speeds, stable and unstable.

One command for every model (:func:`groundres.nonlinear.limit_cycles.limit_cycles`):
the method comes from the model (``--method auto``: the paper's polynomial enumeration
for a model of the paper's form, equivalent linearisation otherwise), never from the
unit typed. ``--omega``/``--rpm``/``--rad-s`` is a value or a range ``lo:hi[:count]``
(default: the model's range). With ``--json`` one object (schema:
``docs/schemas/lco.json``): ``command``, ``model``, ``method``, ``units``, ``speeds``
(the unit typed) with ``speeds_omega`` (and ``speeds_rpm``, ``speeds_rad_s`` for an SI
model), ``counts``, ``solutions`` and ``messages``. Each solution has ``speed``,
``omega`` (``rpm``, ``rad_s``), ``frequency`` (``frequency_rad_s``,
``frequency_hz``), ``amplitude`` and ``amplitudes`` (model units; ``amplitude_x_m``,
``amplitude_y_m``, ``hub_amplitude_*_m`` for an SI model), ``lag_amplitude_deg``,
``lag_amplitudes_deg`` (null where unknown), ``stable``, ``method``,
``quasi_periodic`` and the method's own numbers (``c_total``, ``growth_slope`` ...).
"""

from __future__ import annotations

import time

from ..errors import ModelError
from ..io.units import Units, model_summary
from ._model import add_model_options, model_from_args
from ._output import check_plot_path, emit_json, exit_status, save_figure
from ._speeds import add_speed_options, speeds_from_args, typed_unit

__all__ = ["register", "run", "solution_row"]

#: speeds by default, and at most, for a method that costs seconds a speed
_SLOW_DEFAULT, _SLOW_MAX = 12, 400


def register(sub) -> None:
    p = sub.add_parser("lco", help="every limit cycle and its stability")
    add_model_options(p)
    add_speed_options(p, help_extra=f"; default: the model's range; at most {_SLOW_MAX} "
                                    f"speeds by hb or el")
    p.add_argument("--method", default="auto", choices=("auto", "polynomial", "hb", "el"),
                   help="auto (default: the paper's polynomial where the model has the "
                        "paper's form, else harmonic balance), polynomial, hb (harmonic "
                        "balance of the exact equations), el (equivalent linearisation)")
    p.add_argument("--harmonics", metavar="N",
                   help="harmonic balance: the harmonic count, an odd integer in [1, 41] (on "
                        "a torus in [1, 15]: N in the self-excited angle and N - 2 in the "
                        "azimuth); "
                        "default: raised until the amplitudes change by less than 1e-3")
    p.add_argument("--plot", metavar="FILE.png",
                   help="write amplitude and frequency of every cycle against speed to this PNG")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def solution_row(units: Units, cycle) -> dict:
    """One limit cycle as printed (module docstring)."""
    row = units.speed_keys(cycle.speed)
    row |= units.frequency_keys(cycle.frequency)
    row |= units.amplitude_keys(cycle.amplitudes, cycle.hub_amplitudes)
    row |= units.lag_keys(cycle.lag_amplitudes)
    row |= {"stable": bool(cycle.stable), "method": cycle.method,
            "quasi_periodic": bool(cycle.quasi_periodic)}
    row |= {k: v for k, v in cycle.details.items() if k not in row}
    return row


def run(args) -> int:
    from ..nonlinear.limit_cycles import methods_for

    model = model_from_args(args)
    if not model.elements:
        raise ModelError(f"{model.name!r} has no nonlinear element: no limit cycle to find "
                         f"(add e.g. hydraulic_coefficient_N_s2_per_m2 or an [[element]] "
                         f"table)")
    units = Units(model, typed_unit(args, model))
    available = methods_for(model)
    method = available[0] if args.method == "auto" else args.method
    if method not in available:
        raise ModelError(f"--method {method} does not apply to {model.name!r}; use one of "
                         f"{', '.join(available)}")
    slow = method != "polynomial"
    speeds = speeds_from_args(args, model, default_count=_SLOW_DEFAULT if slow else 200,
                              max_count=_SLOW_MAX if slow else None,
                              max_why=f" for lco by {method} (seconds a speed; the "
                                      f"polynomial of the paper's form takes more)")
    options = _harmonic_options(args, model, method)
    check_plot_path(args.plot)
    start = time.perf_counter()
    result = _solve(model, speeds, method, options)
    out = {"command": "lco", "model": model_summary(model), "method": result.method,
           "units": units.block()}
    out |= units.speed_keys(speeds, key="speeds")
    out |= {"counts": result.counts.tolist(),
            "solutions": [solution_row(units, c) for c in result.cycles],
            "messages": [units.restated(m) for m in result.messages],
            "status": result.status.code, "success": result.success,
            "elapsed_s": time.perf_counter() - start}
    if args.plot:
        from ..plots.limit_cycles import limit_cycles_figure

        save_figure(limit_cycles_figure(result, units, bands=_bands(model, speeds)),
                    args.plot)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        _summary(out, units)
    return exit_status(result.success, "; ".join(out["messages"]) or result.message, "lco")


def _bands(model, speeds) -> tuple:
    """The linearly unstable bands over the plotted speeds (shaded), none for one speed."""
    from ..linear.bands import unstable_bands

    if speeds.size < 2:
        return ()
    return tuple(unstable_bands(model, float(speeds.min()), float(speeds.max())).bands)


def _harmonic_options(args, model, method) -> dict:
    if args.harmonics is None:
        return {}
    from ..nonlinear.harmonic_model import TORUS, harmonic_route
    from ._model import int_option

    if method != "hb":
        raise ModelError(f"--harmonics is for harmonic balance (--method hb); the method "
                         f"here is {method}")
    from ..nonlinear.harmonic import LARGEST

    route = harmonic_route(model)
    n = int_option("harmonics", args.harmonics, 1, LARGEST[route][0])
    if n % 2 == 0:
        raise ModelError(f"--harmonics must be odd (the laws are odd: even harmonics vanish), "
                         f"got {n}")
    return {"harmonics": (n, max(n - 2, 1)) if route == TORUS else (n,), "tol": None}


def _solve(model, speeds, method, options):
    """Every cycle at every speed: at once by the fast path, speed by speed (with a progress
    line on a terminal) by a method that costs seconds a speed."""
    from ..nonlinear.limit_cycles import LimitCycles, limit_cycles
    from ..status import Status
    from ._output import Progress

    if method == "polynomial" or speeds.size == 1:
        return limit_cycles(model, speeds, method=method, **options)
    if method == "hb":                  # its equations built once for every speed
        from ..nonlinear.harmonic import HarmonicSolver

        options = options | {"solver": HarmonicSolver(model)}
    cycles, messages, ok = [], [], True
    with Progress("lco", speeds.size) as bar:
        for w in speeds:
            one = limit_cycles(model, float(w), method=method, **options)
            cycles += list(one.cycles)
            messages += list(one.messages)
            ok = ok and one.success
            bar.step()
    return LimitCycles(model=model, speeds=speeds, cycles=tuple(cycles), method=method,
                       messages=tuple(messages), status=Status.SUCCESS if ok else Status.FAILED)


def _summary(out, units: Units) -> None:
    print(f"groundres lco: {out['model']['name']} ({out['method']}); "
          f"{len(out['speeds'])} speed(s), {len(out['solutions'])} limit cycle(s)")
    print(f"{units.speed_unit:>12} {'frequency (' + units.frequency_unit + ')':>16} "
          f"{'amplitude':>36} {'lag (deg)':>10}  stability")
    rows = iter(out["solutions"])
    for speed, count in zip(out["speeds"], out["counts"]):
        if not count:
            print(f"{speed:12.6g} {'-':>16} {'no limit cycle':>36}")
        for s in (next(rows) for _ in range(count)):
            amps = ", ".join(units.amplitude_text(k, v) for k, v in s["amplitudes"].items())
            lag = "-" if s["lag_amplitude_deg"] is None else f"{s['lag_amplitude_deg']:.4g}"
            print(f"{s['speed']:12.6g} {s['frequency']:16.8g} {amps:>36} {lag:>10}  "
                  f"{'stable' if s['stable'] else 'unstable'}"
                  f"{' (quasi-periodic)' if s['quasi_periodic'] else ''}")
    for msg in out["messages"]:
        print(f"note: {msg}")
    if out.get("plot"):
        print(f"plot: {out['plot']}")
