"""``groundres spinup``: spin the rotor up (or run it down) through the unstable band.

One route for every model (:func:`groundres.timedomain.ramp.spinup`): the paper's Eqs.
(21)-(23) with the W' terms for the paper's nondimensional model, the individual-blade
equations otherwise (they carry the drive torque's collective lag). The ramp is
``--rpm-from``/``--rpm-to`` with ``--rate`` in rpm/s (a model in SI units), or
``--omega-from``/``--omega-to`` with ``--rate`` in omega~ per unit tau (any model: ``W =
p0 omega~``, ``t = tau / p0``); ``--profile FILE.csv`` replaces it: two columns, time and
speed, whose header names their units (``time_s`` or ``tau``; ``rpm``, ``rad_s`` or
``omega``; the SI ones for a model in SI units only), ``time_s,rpm`` without a header
(``tau,omega`` for a model in scaled units).

With ``--json`` one object: ``command``, ``model``, ``method``, ``units``, ``speed_from``,
``speed_to`` (the unit typed; ``*_omega``, ``*_rpm``, ``*_rad_s``), ``rate``,
``kinematics``, ``init``, ``coordinate``, ``duration`` (``duration_s``), ``peak_amplitude``
(model units; ``peak_amplitude_m``), ``peak_at`` (the speed of the peak, unit typed;
``peak_at_omega``, ``peak_at_rpm``, ``peak_at_rad_s``), ``peak_time`` (``peak_time_s``),
``peak_lag_deg`` and ``peak_lag_dynamic_deg`` (all the blade lag, and its ground-resonance
part without the collective lag), ``final_state`` (``rest``, ``limit_cycle``, ``growing``),
``final_amplitude`` (``final_amplitude_m``), ``final_cycle`` (which fixed-speed limit cycle a
``limit_cycle`` is), ``jumps`` (speeds where the envelope jumps, unit typed),
``jump_details``, ``linear_changes`` (level changes at the linear growth rate: a delayed
onset from rest, a decay after the band; no jumps), ``linear_change_details``, ``status``,
``nfev``, ``elapsed_s``.

``--rates R1,R2,...`` (peak against rate) and ``--peak-bound B`` (the rate at which the
peak meets B) replace ``--rate`` with a passage study (JSON ``command``, ``model``,
``units``, ``passage``, ``rate_bound``, ``status``, ``success``, ``message``,
``elapsed_s``; every speed in the unit typed, with its ``_omega`` and SI twins).

Examples::

    groundres spinup --example tongue1984 --omega-from 0.8 --omega-to 2.2 --rate 1e-3 --json
    groundres spinup --example hammond1974_x --nb 0.02 --n0 0.02 --rpm-from 100 \\
        --rpm-to 300 --rate 5 --plot spin.png
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..errors import ModelError
from ..io.units import Units, model_summary
from ..model.units import rad_s_to_rpm, rpm_to_rad_s
from ..validation import check_distinct, check_real, check_speeds, split_items
from ._model import add_model_options, model_from_args, parse_float
from ._output import check_plot_path, emit_json, exit_status, save_figure

__all__ = ["register", "run", "read_profile"]

_KINEMATICS = {"mbc": "linear", "blades": "exact", "blades2": "second_order"}


def register(sub) -> None:
    p = sub.add_parser("spinup", help="spin the rotor up or run it down through the band")
    add_model_options(p)
    p.add_argument("--rpm-from", dest="rpm_from", metavar="A", help="start speed, rpm, in "
                                                                     "(0, 1e5]")
    p.add_argument("--rpm-to", dest="rpm_to", metavar="B", help="end speed, rpm, in (0, "
                                                                  "1e5] (below --rpm-from: a "
                                                                  "run-down)")
    p.add_argument("--omega-from", dest="omega_from", metavar="A",
                   help="start speed omega~ = W / p0 (any model), in (0, 1e3]")
    p.add_argument("--omega-to", dest="omega_to", metavar="B", help="end speed omega~, in "
                                                                      "(0, 1e3]")
    p.add_argument("--rate", metavar="R", help="ramp rate > 0, at most 1e6: rpm/s, or omega~ "
                                               "per unit tau (the sign follows from and to)")
    p.add_argument("--rates", metavar="R1,R2,...",
                   help="passage study instead of one ramp: the peak at each rate (units "
                        "of --rate); with --peak-bound the bracket searched (lowest, "
                        "highest)")
    p.add_argument("--peak-bound", dest="peak_bound", metavar="B",
                   help="the ramp rate at which the peak meets B (m, or x~), by bisection "
                        "in log rate over --rates (default 1e-4..1 per tau, 0.1..1000 "
                        "rpm/s): faster ramps are usually the safe side")
    p.add_argument("--profile", metavar="FILE.csv",
                   help="speed table instead of a ramp: time_s,rpm (tau,omega for a "
                        "nondimensional model), times from 0 increasing")
    p.add_argument("--init", metavar="SPEC",
                   help="start, as in simulate: NAME=VALUE,... (model units; lag1.. deg; x0 "
                        "the first coordinate) or lco:upper (default 1 mm in x and y, 0.1 in "
                        "scaled units: a small disturbance)")
    p.add_argument("--equations", default="mbc", choices=tuple(_KINEMATICS),
                   help="as in simulate: mbc (default) = the model's equations, blades = "
                        "exact blade kinematics, blades2 = second order")
    p.add_argument("--method", default="auto", choices=("auto", "multiblade", "blades"),
                   help="auto (default: Eqs. 21-23 for the paper's scaled model, the "
                        "individual blades otherwise), multiblade, blades")
    p.add_argument("--rtol", default="1e-8", metavar="R", help="integrator relative tolerance in "
                                                                 "[1e-14, 1e-3] (default "
                                                                 "1e-8)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="write the envelope over the limit-cycle diagram (the model's "
                        "branches by lco's method: seconds on a model without the paper's "
                        "form) and the history to this PNG")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


#: the largest --profile read (a row of a profile is ~20 bytes: a million rows)
_PROFILE_BYTES = 16 * 2 ** 20


#: a profile's column names: time (seconds or tau = p0 t) and speed (rpm, rad/s or omega~)
_TIME_COLUMNS, _SPEED_COLUMNS = ("time_s", "tau"), ("rpm", "rad_s", "omega")


def read_profile(path: str, model):
    """``(times, speeds)`` in the model's units from a two-column CSV: a header naming
    the columns' units (``time_s`` or ``tau``; ``rpm``, ``rad_s`` or ``omega``, the SI
    ones for a model in SI units only), or none for ``time_s,rpm`` (an SI model) or
    ``tau,omega`` (a scaled one)."""
    from ..io.files import read_regular_text

    si = model.units == "SI"
    try:
        text = read_regular_text(path, what="speed profile", kind="CSV",
                                 max_bytes=_PROFILE_BYTES)
    except ModelError as exc:
        raise ModelError(f"--profile {exc}") from None
    lines = [(n, ln.strip()) for n, ln in enumerate(text.splitlines(), 1)
             if ln.strip() and not ln.strip().startswith("#")]
    unit = ("time_s", "rpm") if si else ("tau", "omega")
    rows, numbers = [], []
    for k, (n, line) in enumerate(lines):
        cells = [c.strip() for c in line.split(",")]
        try:
            values = [float(c) for c in cells]
        except ValueError:
            if k == 0:
                unit = _profile_header(path, n, cells, si)
                continue
            raise ModelError(f"--profile {path!r} line {n}: expected two numbers "
                             f"{','.join(unit)}, got {line!r}") from None
        if len(values) != 2:
            raise ModelError(f"--profile {path!r} line {n}: expected two columns "
                             f"{','.join(unit)}, got {len(values)}: {line!r}")
        rows.append(values)
        numbers.append(n)
    if len(rows) < 2:
        raise ModelError(f"--profile {path!r} needs at least 2 rows, got {len(rows)}")
    data = np.array(rows)
    check_real(f"--profile {path!r} first {unit[0]}", data[0, 0], 0.0, 0.0)
    for k in range(1, len(rows)):
        check_real(f"--profile {path!r} line {numbers[k]} {unit[0]}", data[k, 0],
                   data[k - 1, 0], 1e7, low_open=True)
    check_speeds(f"--profile {path!r} {unit[1]}", data[:, 1])
    p0 = model.reference_frequency if si else 1.0
    per_model = {"rpm": float(rpm_to_rad_s(1.0)), "rad_s": 1.0, "omega": p0}[unit[1]]
    top = 1e5 if si else 1e3                      # rad/s, or omega~
    check_real(f"--profile {path!r} largest {unit[1]}", float(data[:, 1].max()), 0.0,
               top / per_model)
    times = data[:, 0] / p0 if unit[0] == "tau" else data[:, 0]
    return times, data[:, 1] * per_model


def _profile_header(path, line, cells, si) -> tuple:
    """The units a profile's header names (ModelError for a column no model of this kind
    reads: rpm on a scaled model would be taken for omega~)."""
    allowed = ((_TIME_COLUMNS, _SPEED_COLUMNS) if si else (("tau",), ("omega",)))
    names = [c.lower() for c in cells]
    if len(names) != 2 or names[0] not in allowed[0] or names[1] not in allowed[1]:
        kind = "a model in SI units" if si else "a model in scaled units (no SI scale)"
        raise ModelError(f"--profile {path!r} line {line}: the header must name the time "
                         f"({' or '.join(allowed[0])}) and the speed "
                         f"({' or '.join(allowed[1])}) for {kind}, got {','.join(cells)!r}")
    return names[0], names[1]


def _typed(args, model) -> str:
    """``"rpm"`` or ``"omega"``: the unit of the ramp typed (the model's own by default)."""
    rpm = any(getattr(args, k) is not None for k in ("rpm_from", "rpm_to"))
    omega = any(getattr(args, k) is not None for k in ("omega_from", "omega_to"))
    if rpm and omega:
        raise ModelError("give --rpm-from/--rpm-to or --omega-from/--omega-to, not both")
    if rpm and model.units != "SI":
        raise ModelError(f"--rpm-from/--rpm-to need a model in SI units; {model.name!r} is in "
                         f"the paper's scaled units: give --omega-from/--omega-to")
    if omega or model.units != "SI":
        return "omega"
    return "rpm"


def _to_model(model, unit: str):
    """``(speed, rate)`` converters from the typed unit to the model's."""
    if unit == "rpm":
        return (lambda v: float(rpm_to_rad_s(v))), (lambda r: float(rpm_to_rad_s(r)))
    p0 = model.reference_frequency
    return (lambda v: float(v) * p0), (lambda r: float(r) * p0 * p0)


def _ramp(args, unit: str, model):
    names = ("--rpm-from", "--rpm-to") if unit == "rpm" else ("--omega-from", "--omega-to")
    values = [getattr(args, n[2:].replace("-", "_")) for n in names]
    study = args.rates is not None or args.peak_bound is not None
    if study and (args.profile is not None or args.rate is not None):
        raise ModelError("--rates/--peak-bound take the place of --rate (and of --profile): "
                         "give from, to and the rates")
    if args.profile is not None:
        if any(v is not None for v in values) or args.rate is not None:
            raise ModelError("give --profile or a ramp (from, to, --rate), not both")
        return None
    for n, v in zip(names + ("--rate",), values + ["study" if study else args.rate]):
        if v is None:
            raise ModelError(f"{n} is required (or give --profile FILE.csv)")
    hi = 1e5 if unit == "rpm" else 1e3
    a, b = (check_real(n, parse_float(n, v), 0.0, hi, low_open=True)
            for n, v in zip(names, values))
    if a == b:
        raise ModelError(f"{names[1]} must differ from {names[0]}, got {b:g} for both")
    rate = None if study else _rate("--rate", args.rate)
    speed, per = _to_model(model, unit)
    if rate is not None:
        _check_slowest("--rate", [per(rate)], model, speed(a), speed(b), unit)
    return speed(a), speed(b), None if rate is None else per(rate)


def _check_slowest(name, rates, model, w0, w1, unit):
    """:func:`~groundres.timedomain.ramp.check_rates` of the rates ``rates`` and speeds
    (model units), said in the unit typed."""
    from ..timedomain.ramp import check_rates

    speed, per = _to_model(model, unit)
    check_rates(name, rates, model, w0, w1, per=per(1.0), speed=speed(1.0),
                rate_unit="rpm/s" if unit == "rpm" else "omega~ per unit tau",
                speed_unit="rpm" if unit == "rpm" else "omega~")


def _rate(name, text):
    return check_real(name, parse_float(name, text), 0.0, 1e6, low_open=True)


def _rates(args, unit: str, model):
    """``(rates or None, bracket)`` of a passage study, in model units."""
    rates = None
    if args.rates is not None:
        rates = [_rate("--rates", v) for v in split_items("--rates", args.rates)] \
            if args.rates.strip() else []
        if not rates:
            raise ModelError(f"--rates must be a list R1,R2,... of rates > 0, got "
                             f"{args.rates!r}")
        check_distinct("--rates", rates, args.rates, "gives a rate")
    bracket = (min(rates), max(rates)) if rates else \
        ((0.1, 1000.0) if unit == "rpm" else (1e-4, 1.0))
    if args.peak_bound is not None and not bracket[1] > bracket[0]:
        raise ModelError(f"--peak-bound needs --rates LOW,HIGH with LOW < HIGH (the rates "
                         f"searched), got {args.rates!r}")
    _, per = _to_model(model, unit)
    return (None if rates is None else np.array([per(r) for r in rates])), \
        tuple(per(v) for v in bracket)


def _options(args, rtol):
    return dict(init=args.init, rtol=rtol, atol=rtol * 1e-3,
                kinematics=_KINEMATICS[args.equations], method=args.method)


def run(args) -> int:
    from ..timedomain.ramp import spinup

    model = model_from_args(args)
    unit = _typed(args, model)
    units = Units(model, unit)
    ramp = _ramp(args, unit, model)
    rtol = check_real("--rtol", parse_float("--rtol", args.rtol), 1e-14, 1e-3)
    check_plot_path(args.plot)
    if args.rates is not None or args.peak_bound is not None:
        return _study(args, model, units, ramp[:2], rtol)
    profile = None if ramp is not None else read_profile(args.profile, model)
    ramp = ramp or (None, None, None)
    start = time.perf_counter()
    res = spinup(model, *ramp, profile=profile, identify=True, **_options(args, rtol))
    out = {"command": "spinup", "model": model_summary(model), "method": res.method,
           "units": _block(units)}
    out |= spinup_json(res, units, ramp[2])
    out["elapsed_s"] = time.perf_counter() - start
    if args.plot:
        from ..plots.spinup import spinup_figure

        save_figure(spinup_figure(res, units=units), args.plot, dpi=110)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        _print(out, units)
    return exit_status(res.success, f"{res.status.code}: {res.message}", "spinup")


def _block(units: Units) -> dict:
    """The units block with the unit of ``rate`` (and ``rates``), which follows the speed
    option typed: rpm/s, omega~ per tau, rad/s^2."""
    rate = {"rpm": "rpm/s", "omega": "omega~ per tau"}.get(units.typed, "rad/s^2")
    return units.block() | {"rate": rate}


def _per_time(units: Units, rate):
    """A rate of speed (model units per model time) in the typed unit: rpm/s, omega~/tau."""
    if rate is None:
        return None
    if units.typed == "rpm":     # rpm/s as typed: 10 came back as 9.999999999999998
        return float(rad_s_to_rpm(rate))
    p0 = units.model.reference_frequency
    return float(rate) / (p0 * p0) if units.typed == "omega" else float(rate)


def _jump(units: Units, jump) -> dict:
    d = jump.to_dict()
    return units.speed_keys(jump.speed) | {k: d[k] for k in (
        "time", "kind", "direction", "level_before", "level_after", "linear")}


def spinup_json(res, units: Units, rate=None) -> dict:
    """The keys of one spin-up (module docstring), after ``command``/``model``/``units``."""
    si = units.si
    d = res.to_dict()
    deg = lambda v: None if v is None else math.degrees(v)        # noqa: E731
    out = units.speed_keys(res.speed_from, key="speed_from")
    out |= units.speed_keys(res.speed_to, key="speed_to")
    out |= {"rate": _per_time(units, rate), "kinematics": res.kinematics,
            "init": dict(res.init), "coordinate": res.coordinate, "duration": d["duration"]}
    if si:
        out["duration_s"] = d["duration"]
    out["peak_amplitude"] = d["peak_amplitude"]
    if si:
        out["peak_amplitude_m"] = d["peak_amplitude"]
    out |= units.speed_keys(res.peak_speed, key="peak_at")
    out["peak_time"] = d["peak_time"]
    if si:
        out["peak_time_s"] = d["peak_time"]
    out |= {"peak_lag_deg": deg(d["peak_lag_rad"]),
            "peak_lag_dynamic_deg": deg(d["peak_lag_dynamic_rad"]),
            "final_state": d["final_state"], "final_amplitude": d["final_amplitude"]}
    if si:
        out["final_amplitude_m"] = d["final_amplitude"]
    fc = res.final_cycle
    out["final_cycle"] = None if fc is None else (
        fc.to_dict() | units.speed_keys(fc.speed) | units.frequency_keys(fc.frequency))
    out |= {"jumps": [float(units.speed(j.speed)) for j in res.jumps],
            "jump_details": [_jump(units, j) for j in res.jumps],
            "linear_changes": [float(units.speed(j.speed)) for j in res.linear_changes],
            "linear_change_details": [_jump(units, j) for j in res.linear_changes],
            "status": d["status"], "success": d["success"], "message": d["message"],
            "nfev": d["nfev"]}
    return out


def _study(args, model, units, ramp, rtol) -> int:
    """``--rates`` (peak against rate) and ``--peak-bound`` (the rate meeting a bound)."""
    from ..timedomain.passage import passage_study, rate_for_peak

    si = units.si
    if args.plot:
        raise ModelError("--plot draws one ramp; not with --rates/--peak-bound")
    rates, bracket = _rates(args, units.typed, model)
    if rates is not None:
        _check_slowest("--rates", rates, model, *ramp, units.typed)
    bound = None if args.peak_bound is None else check_real(
        "--peak-bound", parse_float("--peak-bound", args.peak_bound), 0.0, 1e6,
        low_open=True)
    opts = _options(args, rtol)
    start = time.perf_counter()
    out, ok = {"command": "spinup", "model": model_summary(model), "units": _block(units)}, True
    if rates is not None:
        study = passage_study(model, *ramp, rates, **opts)
        d = study.to_dict()
        del d["peak_speed"]                         # model units: peak_at in the unit typed
        d |= units.speed_keys(study.speed_from, key="speed_from")
        d |= units.speed_keys(study.speed_to, key="speed_to")
        d |= {"rates": [_per_time(units, r) for r in study.rates]}
        d |= units.speed_keys(study.peak_speed, key="peak_at")
        if si:
            d |= {"rates_rad_s2": study.rates.tolist(), "peak_amplitude_m": d["peak_amplitude"]}
        out["passage"], ok = d, study.success
    if bound is not None:
        rb = rate_for_peak(model, *ramp, bound, rate_range=bracket, **opts)
        d = rb.to_dict() | {"rate": _per_time(units, rb.rate),
                            "bracket": [_per_time(units, r) for r in rb.bracket]}
        if si:
            d |= {"rate_rad_s2": rb.rate, "bracket_rad_s2": list(rb.bracket), "bound_m": bound}
        out["rate_bound"], ok = d, ok and rb.success
    parts = [out[k] for k in ("passage", "rate_bound") if k in out]
    failed = [p for p in parts if not p["success"]]
    out |= {"status": failed[0]["status"] if failed else "success", "success": ok,
            "message": failed[0]["message"] if failed else ""}
    out["elapsed_s"] = time.perf_counter() - start
    if args.json:
        emit_json(out)
    else:
        _print_study(out, si)
    return exit_status(ok, failed[0]["message"] if failed else "", "spinup")


def _print_study(out, si):
    per = "rpm/s" if si else "per tau"
    if "passage" in out:
        ps = out["passage"]
        print(f"{'rate, ' + per:>16} {'peak':>12} {'at':>10}  final")
        for r, a, w, f in zip(ps["rates"], ps["peak_amplitude"], ps["peak_at"],
                              ps["final_state"]):
            a, w = ("-" if v is None else f"{v:.6g}" for v in (a, w))
            print(f"{r:16.6g} {a:>12} {w:>10}  {f}")
    if "rate_bound" in out:
        rb = out["rate_bound"]
        if rb["success"]:
            side = "faster" if rb["safe"] == "faster" else "slower"
            print(f"peak {rb['bound']:g}{' m' if si else ''} at rate {rb['rate']:.5g} {per}: "
                  f"{side} ramps keep the peak below it (peak {rb['peak_amplitude']:.5g})")
        else:
            print(f"peak bound: {rb['message']}")


def _print(out, units: Units):
    si, unit = units.si, f" {units.speed_unit}"
    print(f"status         {out['status']}: {out['message']}")
    peak = f"{out['peak_amplitude']:.6g}" + (" m" if si else " (x~)")
    print(f"peak           {peak} at {out['peak_at']:.6g}{unit}")
    if out["peak_lag_deg"] is not None:
        print(f"peak lag       {out['peak_lag_deg']:.4g} deg (with the drive torque's "
              f"collective lag), ground resonance {out['peak_lag_dynamic_deg']:.4g} deg")
    print(f"final state    {out['final_state']}, amplitude {out['final_amplitude']:.4g}")
    fc = out.get("final_cycle")
    if fc is not None:
        what = (f"{fc['branch']} stable cycle (#{fc['index']} of {fc['n_cycles']}), "
                f"amplitude {fc['amplitude']:.4g}" if fc["index"] >= 0 else fc["message"])
        print(f"final cycle    {fc['method']}: {what}")
    jumps = ", ".join(f"{j:.5g}" for j in out["jumps"]) or "none"
    print(f"jumps at       {jumps}{unit if out['jumps'] else ''}")
    if out["linear_changes"]:
        onsets = ", ".join(f"{j:.5g}" for j in out["linear_changes"])
        print(f"linear changes {onsets}{unit} (delayed onset or decay at the linear rate)")
