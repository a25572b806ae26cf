"""``groundres simulate``: time simulation of Eqs. (21)-(23), (A1) or (A2), steady state.

Example::

    groundres simulate --epsilon 0.2 --nu0 0.3 --n0 0.02 --nb 0.04 --omega 2 \\
        --tau 3000 --init lco:upper --json
"""

from __future__ import annotations

import time

from ..validation import check_int, check_real
from ..errors import ModelError
from ._common import (
    add_model_options,
    emit_json,
    example_helicopter,
    save_figure,
    model_from_args,
    parse_float,
    parse_omega,
)

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("simulate", help="simulate the nonlinear equations to a steady state")
    add_model_options(p)
    p.add_argument("--omega", metavar="W", help="nondimensional rotor speed omega~ (one value)")
    p.add_argument("--tau", default="3000", metavar="T",
                   help="simulated time (nondimensional, p0 t), default 3000; extended up to "
                        "--tau-max until the amplitude and period settle")
    p.add_argument("--tau-max", metavar="T", help="cap on the simulated time (default 4 tau)")
    p.add_argument("--init", default="x0=0.1", metavar="SPEC",
                   help="start: x0=VALUE (fuselage displacement, all else at rest) or the "
                        "describing-function cycle lco:upper, lco:lower, lco:lower:1.1")
    p.add_argument("--equations", default="mbc", choices=("mbc", "blades", "blades2"),
                   help="multiblade Eqs. 21-23 (default), full blades (A1), or second "
                        "order (A2); the blade equations need --kappa")
    p.add_argument("--rtol", default="1e-9", metavar="R", help="integrator rtol (default 1e-9)")
    p.add_argument("--harmonics", default="5", metavar="H", help="harmonics to report")
    p.add_argument("--plot", metavar="FILE.png",
                   help="write time history, phase plane and spectrum to FILE.png")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _options(args):
    omega = parse_omega(args.omega)
    if omega.size != 1:
        raise ModelError(f"--omega must be one value for simulate, got {args.omega!r}")
    tau = check_real("--tau", parse_float("--tau", args.tau), 0.0, 1e7, low_open=True)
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




def run(args) -> int:
    from ..timedomain.simulate import simulate

    model = model_from_args(args)
    omega, tau, tau_max, rtol, harmonics = _options(args)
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
    if args.plot:
        _plot(res, args.plot)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        _print(out)
    return 0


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
