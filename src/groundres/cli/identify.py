"""``groundres identify``: the modes of measured records, and the model that fits them.

Reads one or more records (CSV or netCDF, docs/identification.md), finds the modes of
each by the multi-channel route (ERA and its stabilisation diagram, refined by least
squares) and by moving-block analysis, cross-checked, and prints for each mode the
damped frequency (rad/s and Hz), damping ratio and decay rate with 95 % intervals. With
``--model`` the modes are matched to the model's predictions at the records' speeds
(measured against predicted); where the model has a nonlinear gear damper on a fuselage
coordinate the record holds, the damping along the record is set against the amplitude,
with the describing function's prediction (``amplitude_damping`` of each record); with
``--fit`` the named model-file keys are fitted to them and, with ``--out``, the updated
model file is written.

Examples::

    groundres identify --data run250.csv --json
    groundres identify --data lags.csv --rpm 250 --plot modes.png
    groundres identify --data r200.csv r250.csv r300.csv --model heli.toml --plot sweep.png
    groundres identify --data run.csv --model heli.toml --fit lag_damper_N_m_s_per_rad \\
        --out heli_fitted.toml --json
"""

from __future__ import annotations

import math
import os
import time

import numpy as np

from ..errors import ModelError
from ..model.units import coordinate_unit
from ..validation import (MAX_RPM, MAX_SEED, MAX_SPEED, check_distinct, check_int,
                          check_real, split_items)
from ._model import int_option, parse_float, source_model
from ._output import check_plot_path, emit_json, exit_status, save_figure

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("identify", help="frequencies and damping of the modes of measured "
                                        "records (moving block, ERA), model updating")
    p.add_argument("--data", nargs="+", required=True, metavar="FILE",
                   help="records, .csv or .nc (columns: time_s, x_m, y_m, roll_deg, "
                        "pitch_deg, ax_m_s2, ay_m_s2, lag1_deg .. lagN_deg, azimuth_deg, "
                        "rpm; docs/identification.md)")
    speed = p.add_mutually_exclusive_group()
    speed.add_argument("--rpm", metavar="R", help=f"rotor speed in rpm, in (0, {MAX_RPM}], "
                                                   f"for records without an rpm column")
    speed.add_argument("--rad-s", dest="rad_s", metavar="W",
                       help=f"rotor speed in rad/s, in (0, {MAX_SPEED:g}]")
    speed.add_argument("--omega", metavar="W", help=f"nondimensional rotor speed omega~ = "
                                                     f"Omega/p0 > 0, up to {MAX_SPEED:g} "
                                                     f"rad/s (needs --model)")
    p.add_argument("--model", metavar="FILE.toml", help="model file: match the modes to its "
                                                          "predictions, and fit it (--fit)")
    p.add_argument("--example", metavar="NAME", help="built-in model instead of --model")
    p.add_argument("--fit", metavar="KEY1,KEY2", help="model-file keys to fit to the "
                                                        "measured modes (needs --model)")
    p.add_argument("--out", metavar="FILE.toml", help="write the fitted model file (with --fit)")
    p.add_argument("--overwrite", action="store_true",
                   help="with --out: replace an existing file")
    p.add_argument("--max-order", default="40", metavar="N",
                   help="largest model order of the stabilisation diagram, even, in "
                        "[4, 200] (default 40)")
    p.add_argument("--bootstrap", default="200", metavar="B",
                   help="bootstrap repeats of the moving-block analysis, in [0, 10000] "
                        "(default 200; 0: no moving block)")
    p.add_argument("--seed", default="0", metavar="S",
                   help=f"bootstrap seed, an integer in [0, {MAX_SEED}] (default 0)")
    p.add_argument("--start", metavar="S", help="where the free decay starts, s of record "
                                                "time (default: where the response peaks)")
    p.add_argument("--no-windows", action="store_true",
                   help="do not cut a record whose rpm varies into constant-speed windows")
    p.add_argument("--plot", metavar="FILE.png", help="stabilisation diagram and moving-block "
                                                       "fits; with --model, measured against "
                                                       "predicted damping")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _model(args):
    example = source_model(args)
    if example is None:
        return None
    from ..identify.model_link import helicopter_of

    if helicopter_of(example) is None:
        raise ModelError(f"{args.model or args.example}: identify needs a dimensional model "
                         f"(kind = 'helicopter'): records are in SI units, speeds in rad/s")
    return example


def _speed(args, example):
    if args.rpm is not None:
        return check_real("--rpm", parse_float("--rpm", args.rpm), 0.0, MAX_RPM,
                          low_open=True) * 2.0 * math.pi / 60.0
    if args.rad_s is not None:
        return check_real("--rad-s", parse_float("--rad-s", args.rad_s), 0.0, MAX_SPEED,
                          low_open=True)
    if args.omega is not None:
        w = check_real("--omega", parse_float("--omega", args.omega), 0.0, low_open=True)
        if example is None:
            raise ModelError("--omega is nondimensional (Omega/p0): it needs a dimensional "
                             "--model or --example for p0; or give --rpm or --rad-s")
        top = float(example.to_omega(MAX_SPEED))        # the speed limit, as omega~
        return float(example.from_omega(check_real("--omega", w, 0.0, top, low_open=True)))
    return None


def _options(args):
    order = check_int("--max-order", _int("--max-order", args.max_order), 4, 200)
    if order % 2:
        raise ModelError(f"--max-order must be even, got {order}")
    boot = check_int("--bootstrap", _int("--bootstrap", args.bootstrap), 0, 10000)
    seed = int_option("seed", args.seed, 0, MAX_SEED)
    start = None if args.start is None else check_real(
        "--start", parse_float("--start", args.start), 0.0, 1e7)
    return dict(max_order=order, n_boot=boot if boot > 0 else None, seed=seed,
                start_s=start)


def _int(name, text):
    try:
        return int(text)
    except (TypeError, ValueError):
        raise ModelError(f"{name} must be an integer, got {text!r}") from None


def _fit_keys(args, example):
    if args.overwrite and args.out is None:
        raise ModelError("--overwrite replaces the file of --out FILE.toml: it needs --out")
    if args.fit is None:
        if args.out is not None:
            raise ModelError("--out writes the fitted model: it needs --fit KEY1,KEY2")
        return None
    if example is None:
        raise ModelError("--fit needs the model to fit: give --model FILE.toml")
    from ..identify.model_link import fit_keys

    keys = split_items("--fit", args.fit) if args.fit.strip() else []
    allowed = fit_keys(example)
    if not keys:
        raise ModelError(f"--fit must name at least one model-file key, got {args.fit!r}; "
                         f"allowed: {', '.join(allowed)}")
    for k in keys:
        if k not in allowed:
            raise ModelError(f"--fit key {k!r} is not a numeric [helicopter] key of "
                             f"{example.name}; allowed: {', '.join(allowed)}")
    check_distinct("--fit", keys, args.fit, "names a key")
    return keys


def _mode_rows(sweep) -> list:
    rows = []
    for ident, mode in sweep.modes():
        rows.append({"source": ident.source, "rotor_speed_rad_s": ident.speed,
                     "rpm": None if ident.speed is None else ident.speed * 30.0 / math.pi}
                    | mode.to_dict())
    return rows


#: the tables of a model file that describe no model, which the fitted file keeps (it lost
#: them: ``reliability --model fitted.toml`` then said "[uncertainty]: table is missing")
KEPT_TABLES = ("uncertainty", "report")


def _kept_tables(path) -> dict:
    """The ``[uncertainty]`` and ``[report]`` tables of the model file at ``path`` (none for
    an example)."""
    if path is None:
        return {}
    from ..io.files import read_toml

    data = read_toml(path)
    return {name: data[name] for name in KEPT_TABLES if isinstance(data.get(name), dict)}


def run(args) -> int:
    began = time.perf_counter()
    from ..identify.results import METHOD
    from ..identify.sweep import compare_sweep, identify_sweep

    example = _model(args)
    speed = _speed(args, example)
    options = _options(args)
    keys = _fit_keys(args, example)
    # one record given twice would be identified twice and weigh twice in a --fit
    check_distinct("--data", [os.path.realpath(p) for p in args.data], " ".join(args.data),
                   "names a record")
    check_plot_path(args.plot)
    from ..io.files import check_output

    check_output("--out", args.out, (".toml",), overwrite=args.overwrite)
    if example is not None:
        options["n_blades"] = example.n_blades
    try:
        sweep = identify_sweep(args.data, speed=speed, windows=not args.no_windows, **options)
    except ModelError as exc:       # the analysis names its parameter: "lower max_order"
        text = str(exc)
        if not text.endswith(": lower max_order"):
            raise
        raise ModelError(f"{text[:-len('max_order')]}--max-order (given "
                         f"{options['max_order']})") from None
    # the records are in SI units, so are the numbers whatever speed option is typed
    out = {"command": "identify", "method": METHOD,
           "units": {"speed": "rad/s", "frequency": "rad/s", "length": "m", "angle": "deg",
                     "time": "s", "model": "SI"},
           "modes": _mode_rows(sweep), "records": [i.to_dict() for i in sweep.identifications]}
    found = any(i.modes for i in sweep.identifications)
    out["status"] = "success" if found else "not_found"
    out["success"] = found
    out["message"] = "success" if found else "no mode stabilised in any record"
    out["warnings"] = [w for i in sweep.identifications for w in i.warnings] + [
        f"{i.source}: {m.frequency.value:.5g} rad/s: {w}"
        for i in sweep.identifications for m in i.modes for w in m.warnings]
    comparison = fit = None
    amplitude = []
    if example is not None and found:
        out["warnings"] += _nyquist_warnings(sweep, example)
        notes, amplitude = _amplitude(sweep, example, out["records"])
        out["warnings"] += notes
        comparison = compare_sweep(sweep, example)
        constant = [i.source for i in sweep.identifications
                    if i.modes and all(m.method == METHOD for m in i.modes)]
        if comparison.predicted.floquet and constant:
            out["warnings"].append(
                f"{getattr(example, 'name', 'the model')}: its blades differ, so its modes "
                f"are Floquet modes, each seen at its frequency and at sidebands a multiple "
                f"of the rotor speed away (matched as such); in {', '.join(constant)} no "
                f"images of one mode were found, and the identification fits "
                f"constant-coefficient modes, biased by up to a few per cent and beyond "
                f"their intervals where images go unfitted (docs/identification.md)")
        out["measured_vs_predicted"] = comparison.to_dict()
        for row, (_, _, name, pole) in zip(out["modes"], comparison.matched):
            row["label"] = name
            row["predicted"] = None if pole is None else {
                "frequency_rad_s": pole.imag, "decay_rate_per_s": -pole.real,
                "damping_ratio": -pole.real / abs(pole)}
    if keys:
        from ..identify.updating import fit_model

        fit = fit_model(sweep.identifications, example, keys)
        out |= fit.to_dict()
        if fit.success and fit.message:
            out["warnings"].append(fit.message)
        if args.out is not None:
            from ..io.writer import save_model

            save_model(fit.model, args.out, tables=_kept_tables(args.model))
            out["out"] = args.out
    if args.plot is not None:
        _plot(args.plot, sweep, comparison, amplitude)
        out["plot"] = args.plot
    out["elapsed_s"] = time.perf_counter() - began
    if args.json:
        emit_json(out)
    else:
        _print(out, sweep, fit, _speed_text(args, example))
    if not found:
        return exit_status(False, out["message"], "identify")
    return exit_status(fit is None or fit.success, fit.message if fit is not None else "",
                       "identify")


def _nyquist_warnings(sweep, example) -> list:
    """The model's modes that a record's sampling cannot see."""
    from ..identify.model_link import predicted_modes

    out = []
    for ident in sweep.identifications:
        if ident.speed is None:
            continue
        nyq = math.pi * ident.sample_rate_hz
        pm = predicted_modes(example, [ident.speed])
        for name, pole in zip(pm.names, pm.poles[0]):
            if pole.imag >= nyq:
                out.append(f"{ident.source}: the predicted {name} mode ({pole.imag:.4g} "
                           f"rad/s) is above the Nyquist frequency ({nyq:.4g} rad/s): it "
                           f"cannot be identified and aliases into the record")
    return out


#: the describing function's damping ratio changing by more than this share of its largest
#: value over a record's amplitudes: a warning that the mode's damping depends on amplitude
NONLINEAR_CHANGE = 0.2


def _amplitude(sweep, example, rows):
    """``(warnings, results)``: the damping against amplitude (identify.amplitude) of every
    record with a speed and a channel carrying a nonlinear element of the model, added to
    its JSON row as ``amplitude_damping``; a warning where the describing function's damping
    changes along the record."""
    from ..identify.amplitude import amplitude_damping, nonlinear_coordinates

    notes, results = [], []
    for ident, rec, row in zip(sweep.identifications, sweep.records, rows):
        if ident.speed is None or ident.fit is None:
            continue
        for c in nonlinear_coordinates(example, ident.channels):
            try:
                res = amplitude_damping(rec, example, coordinate=c, speed=ident.speed,
                                        identification=ident)
            except ModelError as e:
                notes.append(f"{ident.source}: no damping against the amplitude of {c}: {e}")
                continue
            if res.amplitude.size < 2:
                notes.append(f"{ident.source}: the {c} mode at {res.pole.imag:.5g} rad/s "
                             f"holds its band above the noise in {res.amplitude.size} "
                             f"moving-block window(s) (a heavily damped mode dies out first, "
                             f"and its neighbours leak through): no damping against "
                             f"amplitude")
                continue
            row.setdefault("amplitude_damping", []).append(res.to_dict())
            results.append(res)
            pred = res.predicted_damping_ratio
            top = float(np.nanmax(np.abs(pred)))
            if not np.nanmax(pred) - np.nanmin(pred) > NONLINEAR_CHANGE * top:
                continue
            hi, lo = int(np.argmax(res.amplitude)), int(np.argmin(res.amplitude))
            unit = coordinate_unit(c)
            notes.append(
                f"{ident.source}: the model's nonlinear damper on {c} makes the damping of the "
                f"{c} mode at {res.pole.imag:.5g} rad/s depend on its amplitude: the describing "
                f"function gives a damping ratio of {pred[hi]:.3g} at {res.amplitude[hi]:.3g} "
                f"{unit} and {pred[lo]:.3g} at {res.amplitude[lo]:.3g} {unit}, moving blocks "
                f"along the record measure {res.damping_ratio[hi]:.3g} and "
                f"{res.damping_ratio[lo]:.3g} (amplitude_damping of the record); the record's "
                f"constant-coefficient modes near {res.pole.imag:.5g} rad/s only approximate "
                f"such a motion")
    return notes, results


def _plot(path, sweep, comparison, amplitude=()) -> None:
    from ..plots.identify import identification_figure, sweep_figure

    if comparison is not None and len(sweep.identifications) > 1:
        fig = sweep_figure(comparison, amplitude)
    else:
        fig = identification_figure(sweep.identifications[0], comparison, amplitude)
    save_figure(fig, path, dpi=110)


def _speed_text(args, example):
    """A record's rotor speed (rad/s) as the text shows it: in the unit of the speed option
    typed (rpm without one: a record's own speed column is in rpm)."""
    if args.rad_s is not None:
        return lambda w: f"{w:.5g} rad/s"
    if args.omega is not None:
        return lambda w: f"omega~ {float(example.to_omega(w)):.5g}"
    return lambda w: f"{w * 30 / math.pi:.5g} rpm"


def _print(out, sweep, fit, speed_text) -> None:
    for ident in sweep.identifications:
        speed = "" if ident.speed is None else f" at {speed_text(ident.speed)}"
        print(f"{ident.source}{speed}: {ident.frame} channels {', '.join(ident.channels)}")
        print(f"  {'f rad/s':>9} {'95% interval':>21} {'zeta':>8} {'95% interval':>19} "
              f"{'sigma 1/s':>9}  moving block (zeta)")
        for m in ident.modes:
            f, z, s = m.frequency, m.damping_ratio, m.decay_rate
            mb = m.moving_block
            mbt = ("-" if mb is None or mb.damping_ratio is None else
                   f"{mb.damping_ratio.value:.4f} [{mb.damping_ratio.ci95[0]:.4f}, "
                   f"{mb.damping_ratio.ci95[1]:.4f}]")
            images = "" if not m.images else \
                f"  images at {', '.join(f'{x:.4g}' for x in sorted(m.images))}"
            print(f"  {f.value:9.4f} [{f.ci95[0]:9.4f}, {f.ci95[1]:9.4f}] {z.value:8.4f} "
                  f"[{z.ci95[0]:8.4f}, {z.ci95[1]:8.4f}] {s.value:9.4f}  {mbt}{images}")
    for row in out["records"]:
        for a in row.get("amplitude_damping", ()):
            print(f"{row.get('source', '')}: damping against the amplitude of "
                  f"{a['coordinate']} (mode at {a['mode_frequency_rad_s']:.5g} rad/s)")
            print(f"  {'amplitude ' + coordinate_unit(a['coordinate']):>13} {'zeta':>8} "
                  f"{'predicted':>9}")
            for amp, z, p in zip(a["amplitude"], a["damping_ratio"],
                                 a["predicted_damping_ratio"]):
                print(f"  {amp:13.4g} {z:8.4f} {p:9.4f}")
    if fit is not None:
        for k, v in out["fitted"].items():
            print(f"fitted {k} = {v['value']:.6g} +- {v['std_error']:.3g} (from "
                  f"{v['initial']:.6g})")
        if len(fit.keys) > 1:
            print("correlation " + np.array2string(fit.correlation, precision=3))
    for w in out["warnings"]:
        print(f"warning: {w}")
