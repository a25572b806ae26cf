"""``groundres simulate``: time simulation to a steady state.

Two routes. The paper's model (``--omega``, nondimensional): Eqs. (21)-(23), (A1)
or (A2) (:func:`groundres.timedomain.simulate.simulate`). Any model file or
example at a dimensional speed (``--rpm``/``--rad-s``), and every model that is
not of the paper's form (a fuselage moving in x and y, nonlinear lag dampers,
...): the individual-blade equations of the general model
(:func:`groundres.timedomain.motion.simulate_ground`), whose JSON has
``amplitude_x_m``, ``amplitude_y_m`` (half peak-to-peak of the settled motion),
``lag_amplitude_deg`` (largest over the blades), ``frequency_rad_s`` (dominant
fuselage frequency), ``status`` and, for a motion that grows without bound
(``diverged``), ``growth_rate_per_s``.

Examples::

    groundres simulate --epsilon 0.2 --nu0 0.3 --n0 0.02 --nb 0.04 --omega 2 \\
        --tau 3000 --init lco:upper --json
    groundres simulate --example hammond1974_hydraulic --rpm 260 --json
"""

from __future__ import annotations

import time

from ..validation import check_int, check_real
from ..errors import ModelError
from ._common import (
    add_model_options,
    check_plot_path,
    emit_json,
    example_helicopter,
    save_figure,
    parse_float,
    parse_omega,
    target_from_args,
    target_speeds,
)

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("simulate", help="simulate the nonlinear equations to a steady state")
    add_model_options(p)
    p.add_argument("--omega", metavar="W", help="nondimensional rotor speed omega~ > 0 (one "
                                                "value; the paper's route)")
    p.add_argument("--rpm", metavar="R", help="rotor speed in rpm > 0 (a dimensional model; "
                                              "one value)")
    p.add_argument("--rad-s", dest="rad_s", metavar="R",
                   help="rotor speed in rad/s > 0 (a dimensional model; one value)")
    p.add_argument("--time", metavar="S", help="general route: least simulated time (model "
                                               "units, s; default 300 periods of the slowest "
                                               "fuselage mode), extended up to --time-max "
                                               "(default 4x) until the motion settles")
    p.add_argument("--time-max", metavar="S", help="general route: cap on the simulated time, "
                                                   "in [--time, 1e7] s (default 4 --time)")
    p.add_argument("--tau", default="3000", metavar="T",
                   help="paper's route: simulated time (nondimensional, p0 t) in [1, 1e7], "
                        "default 3000; extended up to --tau-max until the amplitude and "
                        "period settle")
    p.add_argument("--tau-max", metavar="T", help="paper's route: cap on the simulated time, in "
                                                  "[--tau, 1e8] (default 4 tau)")
    p.add_argument("--init", metavar="SPEC",
                   help="start. Paper route: x0=VALUE (fuselage displacement x~, default "
                        "x0=0.1) or the describing-function cycle lco:upper, lco:lower, "
                        "lco:lower:1.1. General route: NAME=VALUE,... for fuselage "
                        "coordinates (m, rad), lag1..lagN (deg) and NAME_dot rates (default "
                        "x=0.05,y=0.05 m)")
    p.add_argument("--equations", default="mbc", choices=("mbc", "blades", "blades2"),
                   help="multiblade Eqs. 21-23 (default), full blades (A1), or second "
                        "order (A2); the blade equations need --kappa. General route: mbc = "
                        "the model's equations (linear in the small motions), blades = exact "
                        "blade kinematics, blades2 = second order")
    p.add_argument("--rtol", default="1e-9", metavar="R", help="integrator relative tolerance in [1e-14, "
                                                                 "1e-3] (default 1e-9)")
    p.add_argument("--harmonics", default="5", metavar="H",
                   help="paper's route: harmonics of the settled motion to report, an integer "
                        "in [1, 100] (default 5)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="write time history, phase plane and spectrum to FILE.png (the folder "
                        "must exist)")
    p.add_argument("--save", metavar="FILE.csv|.nc",
                   help="general route: write the motion as a record (x_m, y_m, ax_m_s2, "
                        "ay_m_s2, lag1_deg .., azimuth_deg, rpm) that groundres identify reads")
    p.add_argument("--noise", metavar="SNR_dB", help="with --save: white noise at this "
                                                     "signal-to-noise ratio in each channel, "
                                                     "dB in [-20, 200]")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _options(args):
    omega = parse_omega(args.omega)
    if omega.size != 1:
        raise ModelError(f"--omega must be one value for simulate, got {args.omega!r}")
    tau = check_real("--tau", parse_float("--tau", args.tau), 1.0, 1e7)
    tau_max = None
    if args.tau_max is not None:
        tau_max = check_real("--tau-max", parse_float("--tau-max", args.tau_max), tau, 1e8)
    rtol = check_real("--rtol", parse_float("--rtol", args.rtol), 1e-14, 1e-3)
    try:
        harmonics = int(args.harmonics)
    except ValueError:
        raise ModelError(f"--harmonics must be an integer in [1, 100], got "
                         f"{args.harmonics!r}") from None
    return float(omega[0]), tau, tau_max, rtol, check_int("--harmonics", harmonics, 1, 100)




_KINEMATICS = {"mbc": "linear", "blades": "exact", "blades2": "second_order"}


def _general(args, target) -> int:
    from ..timedomain.motion import simulate_ground

    if args.tau != "3000" or args.tau_max is not None:
        raise ModelError("--tau and --tau-max are nondimensional (the paper's route, --omega); "
                         "give --time and --time-max in seconds for this model")
    speeds = target_speeds(args, target, default_count=2)
    if speeds.size != 1 or not (args.omega or args.rpm or args.rad_s):
        raise ModelError("simulate needs one rotor speed: --rpm R or --rad-s R")
    t_end = None if args.time is None else check_real(
        "--time", parse_float("--time", args.time), 0.0, 1e6, low_open=True)
    t_max = None
    if args.time_max is not None:
        t_max = check_real("--time-max", parse_float("--time-max", args.time_max),
                           t_end or 0.0, 1e7, low_open=True)
    rtol = check_real("--rtol", parse_float("--rtol", args.rtol), 1e-14, 1e-3)
    check_plot_path(args.plot)
    noise = _check_save(args)
    start = time.perf_counter()
    res = simulate_ground(target.ground, float(speeds[0]), init=args.init,
                          kinematics=_KINEMATICS[args.equations], t_end=t_end, t_max=t_max,
                          rtol=rtol, atol=rtol * 1e-3)
    out = {"model": target.ground.name} | res.to_dict()
    out["elapsed_s"] = time.perf_counter() - start
    if args.plot is not None:
        from ..plots.sim_basic import ground_simulation_figure

        save_figure(ground_simulation_figure(res), args.plot, dpi=110)
        out["plot"] = args.plot
    if args.save is not None:
        from ..identify.records import write_simulation_record

        write_simulation_record(args.save, res, noise_snr_db=noise, duration=t_end)
        out["save"] = args.save
    if args.json:
        emit_json(out)
    else:
        _print_general(out)
    return 0 if res.success else 3


def _check_save(args):
    """``--noise`` in dB (None without it); ModelError for --noise without --save or a
    --save path that is not a new .csv/.nc file in an existing folder."""
    from ._common import check_out_path

    check_out_path("--save", args.save, (".csv", ".nc"))
    if args.noise is None:
        return None
    if args.save is None:
        raise ModelError("--noise adds noise to the record written by --save FILE")
    return check_real("--noise", parse_float("--noise", args.noise), -20.0, 200.0)


def _print_general(out):
    si = "rpm" in out
    print(f"status      {out['status']}: {out['message']}")
    for key, value in out.items():
        if key.startswith(("amplitude_", "hub_amplitude_")) or key == "lag_amplitude_deg":
            print(f"{key:20} {value:.6g}")
    freq = out["frequency_rad_s" if si else "frequency"]
    print(f"frequency            {freq:.6g}" + (" rad/s" if si else ""))
    rate = out["growth_rate_per_s" if si else "growth_rate"]
    print(f"growth rate          {rate:.4g}" + (" 1/s" if si else ""))


def run(args) -> int:
    from ..timedomain.simulate import simulate

    target = target_from_args(args)
    if target.rotorcraft is None or args.rpm is not None or args.rad_s is not None:
        return _general(args, target)
    if args.time is not None or args.time_max is not None:
        raise ModelError("--time and --time-max are for a dimensional speed (--rpm, --rad-s); "
                         "with --omega give --tau and --tau-max")
    if args.save is not None or args.noise is not None:
        raise ModelError("--save writes a record of the general route: give the speed as "
                         "--rpm or --rad-s")
    if args.init is None:
        args.init = "x0=0.1"
    model = target.rotorcraft
    omega, tau, tau_max, rtol, harmonics = _options(args)
    check_plot_path(args.plot)
    if args.equations != "mbc":
        model.require_kappa(f"--equations {args.equations}")
    start = time.perf_counter()
    res = simulate(model, omega, tau, args.init, args.equations, rtol=rtol, atol=rtol * 1e-3,
                   tau_max=tau_max, n_harmonics=harmonics)
    out = res.to_dict()
    out["elapsed_s"] = time.perf_counter() - start
    heli = example_helicopter(args)
    if heli is not None:
        out.update(res.dimensional(heli).to_dict())
    if args.plot is not None:
        _plot(res, args.plot)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        _print(out)
    return 0 if res.success else 3


def _plot(res, path):
    from ..plots.sim_basic import simulation_figure

    save_figure(simulation_figure(res), path, dpi=110)


def _print(out):
    print(f"status      {out['status']}: {out['message']}")
    print(f"amplitude   {out['amplitude']:.6g}  (x~, half peak-to-peak)")
    print(f"frequency   {out['frequency']:.6g}")
    print("harmonics   " + " ".join(f"{h:.4g}" for h in out["harmonics"]))
    print(f"growth rate {out['growth_rate']:.4g}   tau {out['tau']:.6g}   nfev {out['nfev']}")
    if "amplitude_m" in out:
        print(f"dimensional {out['amplitude_m']:.4g} m, lag {out['lag_amplitude_deg']:.4g} deg")
