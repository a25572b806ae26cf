"""``groundres linear``: linear ground-resonance stability against rotor speed.

Identical blades (n >= 3) use the multiblade eigenvalues (Eqs. 7-9); a
dissimilar rotor (``--blade-damping``), a two-bladed rotor (``--n-blades 2``) or
``--floquet`` use the individual-blade Floquet analysis (Eqs. 1-2). With
``--json`` one JSON object is printed: ``unstable_bands`` (a list of
``[low, high]`` in omega~), ``bands`` (the same with open-end flags and peak
growth), and the per-speed eigen data. For a single ``--omega`` value the
``unstable_bands`` entry is ``[[w, w]]`` if that speed is unstable, else ``[]``.
"""

from __future__ import annotations


import numpy as np

from ._common import (add_model_options, add_omega_option, check_plot_path, emit_json,
                      example_helicopter, model_from_args, save_figure, speeds_from_args)

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("linear", help="linear stability: eigenvalues, unstable speed bands")
    add_model_options(p)
    add_omega_option(p, help_extra="; default: the example's range")
    p.add_argument("--floquet", action="store_true",
                   help="use the individual-blade Floquet analysis (Eqs. 1-2) even for "
                        "identical blades")
    p.add_argument("--plot", metavar="FILE.png", help="write a Coleman diagram and growth rates")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)






def _analyse(model, omega, use_floquet):
    from ..linear.floquet import floquet_bands, floquet_response
    from ..linear.eigen import linear_response, max_real_part, unstable_bands

    lo, hi = float(omega[0]), float(omega[-1])
    if use_floquet:
        response = floquet_response(model, omega)
        growth = response.max_real
        bands = (floquet_bands(model, lo, hi, n_grid=min(max(omega.size, 20), 80))
                 if omega.size > 1 else [])
    else:
        response = linear_response(model, omega)
        growth = np.array([max_real_part(model, float(w)) for w in omega])
        bands = unstable_bands(model, lo, hi, n_grid=max(400, omega.size)) \
            if omega.size > 1 else []
    if omega.size == 1:
        bands = None
    return response, growth, bands


def _band_lists(bands, omega, growth):
    if bands is None:                       # a single speed
        return [[float(omega[0]), float(omega[0])]] if growth[0] > 0 else [], []
    return [b.as_list() for b in bands], [b.to_dict() for b in bands]


def _rpm(args, values):
    from ..model.rotorcraft import rad_s_to_rpm

    heli = example_helicopter(args)
    if heli is None:
        return None
    return [[float(rad_s_to_rpm(heli.omega_rad_s(w))) for w in pair] for pair in values]


def run(args) -> int:
    model = model_from_args(args)
    omega = speeds_from_args(args)
    check_plot_path(args.plot)
    use_floquet = bool(args.floquet or not model.is_isotropic or model.n_blades == 2)
    response, growth, bands = _analyse(model, omega, use_floquet)
    pairs, details = _band_lists(bands, omega, growth)
    out = {
        "route": "floquet" if use_floquet else "multiblade",
        "model": model.to_dict(),
        "omega_range": [float(omega[0]), float(omega[-1])],
        "unstable_bands": pairs,
        "bands": details,
        "growth_rate": growth.tolist(),
        "unstable": (growth > 0).tolist(),
        "eigen": response.to_dict(),
    }
    rpm = _rpm(args, pairs)
    if rpm is not None:
        out["unstable_bands_rpm"] = rpm
    if args.plot:
        _plot(response, args.plot, use_floquet)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        _summary(out, omega, growth)
    return 0


def _plot(response, path, use_floquet):
    from ..plots.linear import coleman_figure, floquet_figure

    save_figure(floquet_figure(response) if use_floquet else coleman_figure(response), path)


def _summary(out, omega, growth):
    m = out["model"]
    print(f"groundres linear ({out['route']}): epsilon={m['epsilon']:g} nu0={m['nu0']:g} "
          f"n0~={m['n0']:g} nb~={m['nb']:g} pb0~={m['pb0']:g} n={m['n_blades']}")
    k = int(np.argmax(growth))
    print(f"speeds {omega[0]:g}..{omega[-1]:g} ({omega.size}); largest growth rate "
          f"{growth[k]:.6g} at omega~={omega[k]:.6g}")
    if not out["unstable_bands"]:
        print("no unstable speed")
    rpm = out.get("unstable_bands_rpm") or [None] * len(out["unstable_bands"])
    for pair, r in zip(out["unstable_bands"], rpm):
        extra = f"  ({r[0]:.2f} to {r[1]:.2f} rpm)" if r else ""
        print(f"unstable: omega~ {pair[0]:.10g} to {pair[1]:.10g}{extra}")
    if out.get("plot"):
        print(f"plot: {out['plot']}")
