"""``groundres spinup``: spin the rotor up (or run it down) through the unstable band.

Two routes, as ``groundres simulate``. A dimensional model (``--model FILE``,
``--example NAME`` of a helicopter): its GroundModel in SI units
(:func:`groundres.timedomain.spinup.spinup`), speeds ``--rpm-from``, ``--rpm-to``
and ``--rate`` in rpm/s, output in m, deg and rpm. The paper's nondimensional model
(``--example tongue1984`` or ``--epsilon ... --nb``): Eqs. (21)-(23) with the W'
terms, ``--omega-from``, ``--omega-to`` and ``--rate`` in omega~ per unit tau.
``--profile FILE.csv`` (columns ``time_s,rpm``, or ``tau,omega`` for the paper's
model; a header line is skipped) replaces the ramp.

JSON keys: ``peak_amplitude`` (x~, or metres), ``peak_amplitude_m``, ``peak_lag_deg``
and ``peak_lag_dynamic_deg`` (dimensional: all the blade lag, and its ground-resonance
part without the collective lag the drive torque bends the blades to), ``peak_at``
(omega~ or rpm), ``final_state`` (``rest``, ``limit_cycle``, ``growing``),
``final_amplitude``, ``final_cycle`` (which fixed-speed cycle a ``limit_cycle`` is:
describing-function or equivalent-linearisation cycles at the final speed), ``jumps``
(speeds where the envelope jumps), ``linear_changes`` (level changes at the linear growth
rate: a delayed onset from rest, a decay after the band; no jumps), ``status``.

``--rates R1,R2,...`` (peak against rate) and ``--peak-bound B`` (the rate at which the
peak meets B) replace ``--rate`` with a passage study (JSON ``passage``, ``rate_bound``).

Examples::

    groundres spinup --example tongue1984 --omega-from 0.8 --omega-to 2.2 --rate 1e-3 --json
    groundres spinup --example hammond1974_x --nb 0.02 --n0 0.02 --rpm-from 100 \\
        --rpm-to 300 --rate 5 --plot spin.png
"""

from __future__ import annotations

import time

import numpy as np

from ..errors import ModelError
from ..validation import check_real, check_speeds
from ._model import add_model_options, model_from_args, parse_float
from ._output import check_plot_path, emit_json, save_figure

__all__ = ["register", "run", "read_profile"]


def register(sub) -> None:
    p = sub.add_parser("spinup", help="spin the rotor up or run it down through the band")
    add_model_options(p)
    p.add_argument("--rpm-from", dest="rpm_from", metavar="A", help="start speed, rpm, in "
                                                                     "(0, 1e5]")
    p.add_argument("--rpm-to", dest="rpm_to", metavar="B", help="end speed, rpm, in (0, "
                                                                  "1e5] (below --rpm-from: a "
                                                                  "run-down)")
    p.add_argument("--omega-from", dest="omega_from", metavar="A",
                   help="start speed omega~ (nondimensional model), in (0, 1e3]")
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
                   help="start, as in simulate: x0=VALUE or lco:upper (paper's model, default "
                        "x0=0.1); NAME=VALUE,... (m, rad; lag1.. deg) for a dimensional model "
                        "(default x=0.001,y=0.001: 1 mm, a small disturbance)")
    p.add_argument("--equations", default="mbc", choices=("mbc", "blades", "blades2"),
                   help="as in simulate: mbc (default) = the model's equations, blades = "
                        "exact blade kinematics, blades2 = second order")
    p.add_argument("--rtol", default="1e-8", metavar="R", help="integrator relative tolerance in "
                                                                 "[1e-14, 1e-3] (default "
                                                                 "1e-8)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="write the envelope over the limit-cycle diagram and the history "
                        "to this PNG")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def read_profile(path: str, dimensional: bool):
    """``(times, speeds)`` from a two-column CSV (rpm -> rad/s when ``dimensional``)."""
    from ..model.units import rpm_to_rad_s

    try:
        with open(path, encoding="utf-8") as fh:
            lines = [(n, ln.strip()) for n, ln in enumerate(fh, 1)
                     if ln.strip() and not ln.startswith("#")]
    except UnicodeDecodeError:
        raise ModelError(f"--profile {path!r}: not a text file (CSV is UTF-8)") from None
    except OSError as exc:
        raise ModelError(f"--profile: cannot read {path!r}: {exc.strerror}") from None
    unit = ("time_s", "rpm") if dimensional else ("tau", "omega")
    form = ",".join(unit)
    rows, numbers = [], []
    for k, (n, line) in enumerate(lines):
        cells = [c.strip() for c in line.split(",")]
        try:
            values = [float(c) for c in cells]
        except ValueError:
            if k == 0:
                continue                     # the header
            raise ModelError(f"--profile {path!r} line {n}: expected two numbers "
                             f"{form}, got {line!r}") from None
        if len(values) != 2:
            raise ModelError(f"--profile {path!r} line {n}: expected two columns "
                             f"{form}, got {len(values)}: {line!r}")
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
    check_real(f"--profile {path!r} largest {unit[1]}", float(data[:, 1].max()), 0.0,
               1e5 if dimensional else 1e3)
    speeds = rpm_to_rad_s(data[:, 1]) if dimensional else data[:, 1]
    return data[:, 0], np.asarray(speeds)


def _ramp(args, dimensional):
    from ..model.units import rpm_to_rad_s

    names = ("--rpm-from", "--rpm-to") if dimensional else ("--omega-from", "--omega-to")
    other = ("omega_from", "omega_to") if dimensional else ("rpm_from", "rpm_to")
    if any(getattr(args, o) is not None for o in other):
        kind = "dimensional (give --rpm-from/--rpm-to)" if dimensional else \
            "nondimensional (give --omega-from/--omega-to)"
        raise ModelError(f"this model is {kind}")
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
    hi = 1e5 if dimensional else 1e3
    a, b = (check_real(n, parse_float(n, v), 0.0, hi, low_open=True)
            for n, v in zip(names, values))
    if a == b:
        raise ModelError(f"{names[1]} must differ from {names[0]}, got {b:g} for both")
    rate = None if study else _rate("--rate", args.rate)
    conv = (lambda v: float(rpm_to_rad_s(v))) if dimensional else float
    return conv(a), conv(b), None if rate is None else conv(rate)


def _rate(name, text):
    return check_real(name, parse_float(name, text), 0.0, 1e6, low_open=True)


def _rates(args, dimensional):
    """``(rates or None, bracket)`` of a passage study, in model units."""
    from ..model.units import rpm_to_rad_s

    rates = None
    if args.rates is not None:
        rates = [_rate("--rates", v.strip()) for v in args.rates.split(",") if v.strip()]
        if not rates:
            raise ModelError(f"--rates must be a list R1,R2,... of rates > 0, got "
                             f"{args.rates!r}")
    bracket = (min(rates), max(rates)) if rates else \
        ((0.1, 1000.0) if dimensional else (1e-4, 1.0))
    if args.peak_bound is not None and not bracket[1] > bracket[0]:
        raise ModelError(f"--peak-bound needs --rates LOW,HIGH with LOW < HIGH (the rates "
                         f"searched), got {args.rates!r}")
    conv = (lambda v: np.asarray(rpm_to_rad_s(v), dtype=float)) if dimensional else \
        np.asarray
    return (None if rates is None else conv(rates)), tuple(float(v) for v in conv(bracket))


_KINEMATICS = {"mbc": "linear", "blades": "exact", "blades2": "second_order"}


def _model(args, target, rtol):
    """``(model, spinup options)`` of the route (paper's PaperForm or a GroundModel)."""
    opts = dict(init=args.init, rtol=rtol, atol=rtol * 1e-3)
    if target.rotorcraft is not None and not target.dimensional:
        if args.equations != "mbc":
            target.rotorcraft.require_kappa(f"--equations {args.equations}")
        return target.rotorcraft, opts | {"equations": args.equations}
    if args.init is not None and args.init.startswith(("x0=", "lco:")):
        raise ModelError(f"--init {args.init!r} is for the nondimensional model; this "
                         f"one takes NAME=VALUE,... (e.g. x=0.05)")
    return target.ground, opts | {"kinematics": _KINEMATICS[args.equations]}


def run(args) -> int:
    from ..timedomain.ramp import spinup

    target = target_from_args(args)
    dimensional = target.dimensional
    ramp = _ramp(args, dimensional)
    rtol = check_real("--rtol", parse_float("--rtol", args.rtol), 1e-14, 1e-3)
    check_plot_path(args.plot)
    if args.rates is not None or args.peak_bound is not None:
        return _study(args, target, ramp[:2], rtol)
    profile = None if ramp is not None else read_profile(args.profile, dimensional)
    ramp = ramp or (None, None, None)
    start = time.perf_counter()
    model, opts = _model(args, target, rtol)
    res = spinup(model, *ramp, profile=profile, identify=True, **opts)
    out = {"model": target.ground.name} | res.to_dict()
    out["elapsed_s"] = time.perf_counter() - start
    if args.plot:
        from ..plots.spinup import spinup_figure

        save_figure(spinup_figure(res, equivalent=True), args.plot, dpi=110)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        _print(out, dimensional)
    return 0 if res.success else 3


def _study(args, target, ramp, rtol) -> int:
    """``--rates`` (peak against rate) and ``--peak-bound`` (the rate meeting a bound)."""
    from ..timedomain.passage import passage_study, rate_for_peak

    si = target.dimensional
    if args.plot:
        raise ModelError("--plot draws one ramp; not with --rates/--peak-bound")
    rates, bracket = _rates(args, si)
    bound = None if args.peak_bound is None else check_real(
        "--peak-bound", parse_float("--peak-bound", args.peak_bound), 0.0, 1e6,
        low_open=True)
    model, opts = _model(args, target, rtol)
    start = time.perf_counter()
    out, ok = {"model": target.ground.name}, True
    if rates is not None:
        study = passage_study(model, *ramp, rates, **opts)
        out["passage"], ok = study.to_dict(si), study.success
    if bound is not None:
        rb = rate_for_peak(model, *ramp, bound, rate_range=bracket, **opts)
        out["rate_bound"], ok = rb.to_dict(si), ok and rb.success
    out["elapsed_s"] = time.perf_counter() - start
    if args.json:
        emit_json(out)
    else:
        _print_study(out, si)
    return 0 if ok else 3


def _print_study(out, si):
    per = "rpm/s" if si else "per tau"
    if "passage" in out:
        ps = out["passage"]
        print(f"{'rate, ' + per:>16} {'peak':>12} {'at':>10}  final")
        for r, a, w, f in zip(ps["rates"], ps["peak_amplitude"], ps["peak_at"],
                              ps["final_state"]):
            print(f"{r:16.6g} {a:12.6g} {w:10.6g}  {f}")
    if "rate_bound" in out:
        rb = out["rate_bound"]
        if rb["success"]:
            side = "faster" if rb["safe"] == "faster" else "slower"
            print(f"peak {rb['bound']:g}{' m' if si else ''} at rate {rb['rate']:.5g} {per}: "
                  f"{side} ramps keep the peak below it (peak {rb['peak_amplitude']:.5g})")
        else:
            print(f"peak bound: {rb['message']}")


def _print(out, si):
    unit = " rpm" if si else ""
    print(f"status         {out['status']}: {out['message']}")
    peak = f"{out['peak_amplitude']:.6g}" + (" m" if si else " (x~)")
    print(f"peak           {peak} at {out['peak_at']:.6g}{unit}")
    if si:
        print(f"peak lag       {out['peak_lag_deg']:.4g} deg (with the drive torque's "
              f"collective lag), ground resonance {out['peak_lag_dynamic_deg']:.4g} deg")
    print(f"final state    {out['final_state']}, amplitude {out['final_amplitude']:.4g}")
    fc = out.get("final_cycle")
    if fc is not None:
        what = (f"{fc['branch']} stable cycle (#{fc['index']} of {fc['n_cycles']}), "
                f"amplitude {fc['amplitude']:.4g}" if fc["index"] >= 0 else fc["message"])
        print(f"final cycle    {fc['method'].replace('_', ' ')}: {what}")
    jumps = ", ".join(f"{j:.5g}" for j in out["jumps"]) or "none"
    print(f"jumps at       {jumps}{unit if out['jumps'] else ''}")
    if out["linear_changes"]:
        onsets = ", ".join(f"{j:.5g}" for j in out["linear_changes"])
        print(f"linear changes {onsets}{unit} (delayed onset or decay at the linear rate)")
