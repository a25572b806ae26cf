"""``groundres simulate``: time simulation to a steady state, for every model.

One route (:func:`groundres.timedomain.simulate.simulate`): the method comes from the model
(the multiblade equations where they hold, the paper's Eqs. 21-23 for a model of its form;
the individual-blade equations otherwise), never from the unit typed. ``--time`` and
``--time-max`` are in the model's time unit (s, or tau), ``--tau`` and ``--tau-max`` in the
paper's nondimensional time ``p0 t`` for any model (``t = tau / p0``); the two pairs are
exclusive. ``--equations`` chooses the blade kinematics: ``mbc`` (linear, the model's own
equations; default), ``blades`` (exact, Eq. A1), ``blades2`` (second order, Eq. A2).

With ``--json`` one object: ``command``, ``model``, ``method``, ``units``, the speed
(``speed`` in the unit typed, ``omega``; ``rpm``, ``rad_s`` for an SI model),
``kinematics``, ``init``, ``status`` (``periodic``, ``quasi_periodic``, ``decayed``,
``diverged``, ``not_settled``, ``failed``), ``message``, ``frequency``
(``frequency_rad_s``, ``frequency_hz``), ``amplitude``, ``amplitudes`` (half peak-to-peak
of the settled motion; ``amplitude_x_m``, ``amplitude_y_m``, ``hub_amplitude_*_m``),
``lag_amplitude_deg``, ``lag_amplitudes_deg``, ``harmonics`` (of the coordinate that moves
most, model units; empty unless periodic), ``modulation``, ``growth_rate`` (per the units
block's time, as ``linear``'s; ``growth_rate_per_s``), ``time`` (``time_s``), ``tau``,
``nfev``, ``elapsed_s``. A value that was not measured (a diverged motion's amplitudes) is null. ``--save`` writes the motion
as a record that ``groundres identify`` reads (docs/identification.md). Exit status 3 (one
line on stderr, the JSON printed all the same) when the simulation failed or did not
settle.

Examples::

    groundres simulate --example tongue1984 --omega 1.5 --init lco:upper --tau 3000 --json
    groundres simulate --example hammond1974_hydraulic --rpm 260 --json
"""

from __future__ import annotations

import math
import time

from ..errors import ModelError
from ..io.units import Units, model_summary
from ..status import json_number
from ..validation import check_real
from ._model import add_model_options, int_option, model_from_args, parse_float
from ._output import check_plot_path, emit_json, exit_status, save_figure
from ._speeds import add_speed_options, speeds_from_args, typed_unit

__all__ = ["register", "run", "simulation_json"]

_KINEMATICS = {"mbc": "linear", "blades": "exact", "blades2": "second_order"}


def register(sub) -> None:
    p = sub.add_parser("simulate", help="simulate the nonlinear equations to a steady state")
    add_model_options(p)
    add_speed_options(p, single=True)
    p.add_argument("--time", metavar="T", help="least simulated time in the model's unit (s, "
                                               "or tau; default 300 periods of the slowest "
                                               "fuselage mode), extended up to --time-max "
                                               "until the motion settles")
    p.add_argument("--time-max", metavar="T", help="cap on the simulated time (default 4 "
                                                   "--time)")
    p.add_argument("--tau", metavar="T", help="least simulated time as tau = p0 t, any model "
                                              "(instead of --time)")
    p.add_argument("--tau-max", metavar="T", help="cap as tau = p0 t (instead of --time-max)")
    p.add_argument("--init", metavar="SPEC",
                   help="start: NAME=VALUE,... for fuselage coordinates (model units; x0 "
                        "names the first), lag1..lagN (deg) and NAME_dot rates (default "
                        "x=0.05,y=0.05 m, or 0.1 in scaled units); or a limit cycle "
                        "lco:upper, lco:lower, lco:lower:1.1 (its state, scaled)")
    p.add_argument("--equations", default="mbc", choices=tuple(_KINEMATICS),
                   help="blade kinematics: mbc = linear, the model's equations (default), "
                        "blades = exact (Eq. A1), blades2 = second order (Eq. A2)")
    p.add_argument("--method", default="auto", choices=("auto", "multiblade", "blades"),
                   help="equations integrated: auto (default: multiblade where they hold), "
                        "multiblade, blades")
    p.add_argument("--rtol", default="1e-9", metavar="R",
                   help="integrator relative tolerance in [1e-14, 1e-3] (default 1e-9)")
    p.add_argument("--harmonics", default="5", metavar="H",
                   help="harmonics of the settled motion to report, in [1, 100] (default 5)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="write time histories, the hub orbit and the spectrum to FILE.png")
    p.add_argument("--save", metavar="FILE.csv|.nc",
                   help="write the motion as a record (x_m, y_m, ax_m_s2, ay_m_s2, lag1_deg "
                        ".., azimuth_deg, rpm) that groundres identify reads (a model in SI "
                        "units)")
    p.add_argument("--noise", metavar="SNR_dB",
                   help="with --save: white noise at this signal-to-noise ratio in each "
                        "channel, dB in [-20, 200]")
    p.add_argument("--overwrite", action="store_true",
                   help="with --save: replace an existing file")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _times(args, model, speed):
    """``(t_end, t_max)`` in the model's time unit from --time/--time-max or --tau/--tau-max
    (the least run: :func:`~groundres.timedomain.simulate.shortest_time`, in the option's
    unit)."""
    from ..timedomain.simulate import shortest_time

    tau = args.tau is not None or args.tau_max is not None
    if tau and (args.time is not None or args.time_max is not None):
        raise ModelError("give --time/--time-max (model units) or --tau/--tau-max (p0 t), "
                         "not both")
    names = ("--tau", "--tau-max") if tau else ("--time", "--time-max")
    values = (args.tau, args.tau_max) if tau else (args.time, args.time_max)
    scale = model.reference_frequency if tau else 1.0
    least = _round_up(shortest_time(model, speed) * scale)
    t_end = None if values[0] is None else check_real(
        names[0], parse_float(names[0], values[0]), least, 1e7 * scale)
    t_max = None if values[1] is None else check_real(
        names[1], parse_float(names[1], values[1]), t_end or least, 1e8 * scale)
    return tuple(None if v is None else v / scale for v in (t_end, t_max))


def _round_up(x: float) -> float:
    """``x`` rounded up to 3 significant digits (a bound the message can state exactly)."""
    step = 10.0 ** (math.floor(math.log10(x)) - 2)
    return math.ceil(x / step * (1 - 1e-12)) * step


def simulation_json(res, units: Units) -> dict:
    """The keys of one simulation (module docstring), after ``command``/``model``/``units``."""
    si = units.si
    out = units.speed_keys(res.speed)
    out |= {"kinematics": res.kinematics, "init": dict(res.init), "status": res.status.code,
            "success": res.success, "message": res.message}
    out |= units.frequency_keys(res.frequency)
    out |= units.amplitude_keys(res.amplitudes, res.hub_amplitudes)
    out |= units.lag_keys(res.lag_amplitudes)
    t = float(res.t[-1]) if res.t.size else 0.0
    out |= {"harmonics": [float(h) for h in res.harmonics],
            "modulation": json_number(res.modulation),
            "growth_rate": json_number(res.growth_rate)}       # per the block's time, as linear's
    if si:
        out["growth_rate_per_s"] = json_number(res.growth_rate)
    out["time"] = t
    if si:
        out["time_s"] = t
    out |= {"tau": t * res.model.reference_frequency, "nfev": res.nfev}
    return out


def run(args) -> int:
    from ..timedomain.simulate import simulate

    model = model_from_args(args)
    units = Units(model, typed_unit(args, model))
    (speed,) = speeds_from_args(args, model, single=True)
    t_end, t_max = _times(args, model, float(speed))
    rtol = check_real("--rtol", parse_float("--rtol", args.rtol), 1e-14, 1e-3)
    harmonics = int_option("harmonics", args.harmonics, 1, 100)
    check_plot_path(args.plot)
    noise = _check_save(args, model)
    start = time.perf_counter()
    res = simulate(model, float(speed), init=args.init, t_end=t_end, t_max=t_max,
                   kinematics=_KINEMATICS[args.equations], method=args.method, rtol=rtol,
                   atol=rtol * 1e-3, n_harmonics=harmonics)
    out = {"command": "simulate", "model": model_summary(model), "method": res.method,
           "units": units.block()}
    out |= simulation_json(res, units)
    out["elapsed_s"] = time.perf_counter() - start
    if args.plot is not None:
        from ..plots.sim_basic import simulation_figure

        save_figure(simulation_figure(res, units), args.plot, dpi=110)
        out["plot"] = args.plot
    if args.save is not None:
        from ..identify.records import write_simulation_record

        write_simulation_record(args.save, res, noise_snr_db=noise, duration=t_end)
        out["save"] = args.save
    if args.json:
        emit_json(out)
    else:
        _print(out, units)
    return exit_status(res.success, f"{res.status.code}: {res.message}", "simulate")


def _check_save(args, model):
    """``--noise`` in dB (None without it), after checking ``--save`` names a new .csv or
    .nc file (or ``--overwrite``) in an existing folder and the model is in SI units (a
    record is)."""
    from ..io.files import check_output

    if args.save is None:
        if args.noise is not None:
            raise ModelError("--noise adds noise to the record written by --save FILE")
        if args.overwrite:
            raise ModelError("--overwrite replaces the file of --save FILE: it needs --save")
        return None
    if model.units != "SI":
        raise ModelError(f"--save writes a record in SI units: {model.name!r} is in the "
                         f"paper's scaled units")
    check_output("--save", args.save, (".csv", ".nc"), overwrite=args.overwrite)
    if args.noise is None:
        return None
    return check_real("--noise", parse_float("--noise", args.noise), -20.0, 200.0)


def _print(out, units: Units) -> None:
    print(f"groundres simulate: {out['model']['name']} at {out['speed']:.6g} "
          f"{units.speed_unit} ({out['method']}, {out['kinematics']} kinematics)")
    print(f"status      {out['status']}: {out['message']}")
    for name, value in out["amplitudes"].items():
        print(f"amplitude   {units.amplitude_text(name, value)}  (half peak-to-peak)")
    print(f"lag         {_fmt(out['lag_amplitude_deg'])} deg")
    print(f"frequency   {_fmt(out['frequency'])} {units.frequency_unit}"
          + (f" ({_fmt(out['frequency_rad_s'])} rad/s)"
             if units.si and units.frequency_unit != "rad/s" else ""))
    if out["harmonics"]:
        print("harmonics   " + " ".join(f"{h:.4g}" for h in out["harmonics"]))
    print(f"modulation  {_fmt(out['modulation'])}   growth rate {_fmt(out['growth_rate'])}   "
          f"time {out['time']:.6g}   nfev {out['nfev']}")
    if out.get("plot"):
        print(f"plot: {out['plot']}")


def _fmt(v) -> str:
    return "-" if v is None else f"{v:.6g}"
