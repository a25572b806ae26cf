"""``groundres linear``: linear ground-resonance stability of any rotorcraft against rotor speed.

Examples::

    groundres linear --model helicopter.toml --json          # the file's [speeds] rpm
    groundres linear --example hammond1974 --rpm 50:400:351 --plot coleman.png
    groundres linear --epsilon 0.04 --nu0 0.25 --n0 0.025 --nb 0.04 --omega 0.2:6

Identical blades (n >= 3) use the multiblade eigenvalues with modes tracked by
their shapes (MAC); a dissimilar rotor, a two-bladed one or ``--floquet`` the
Floquet exponents of the individual-blade equations. With ``--json`` one object
is printed: ``unstable_bands`` (``[low, high]`` in omega~ = Omega/p0),
``unstable_bands_rpm`` and ``unstable_bands_rad_s`` for a dimensional model,
``bands`` (open-end flags, peak growth), ``growth_rate`` per speed and ``eigen``
(per mode: growth, frequency in the model's unit, and Hz and rad/s for a
dimensional model; on the multiblade route ``critical_mode``, the name of the
least-damped tracked branch at each speed, ``critical_branch``, its index in
``modes``, and ``shape``/``critical_shape``, what each branch's eigenvector is at
that speed by its energy share; the text output says where the least-damped
branch changes). For a single speed ``unstable_bands`` is ``[[w, w]]`` if that
speed is unstable, else ``[]``.
"""

from __future__ import annotations

import numpy as np

from ._common import (add_model_options, add_omega_option, check_plot_path, emit_json,
                      save_figure, target_from_args, target_speeds)

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("linear", help="linear stability: eigenvalues, unstable speed bands")
    add_model_options(p)
    add_omega_option(p, help_extra="; default: the example's range")
    p.add_argument("--floquet", action="store_true",
                   help="use the individual-blade Floquet analysis even for identical blades")
    p.add_argument("--plot", metavar="FILE.png", help="write a Coleman diagram and growth rates to this PNG (the folder must exist)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _analyse(ground, speeds, use_floquet):
    from ..linear import floquet_bands, floquet_response, unstable_bands
    from ..linear.modes import modal_response

    lo, hi = float(speeds[0]), float(speeds[-1])
    if use_floquet:
        response = floquet_response(ground, speeds)
        growth = response.max_real
        bands = floquet_bands(ground, lo, hi, n_grid=min(max(speeds.size, 20), 80),
                              xtol=1e-12 * hi) if speeds.size > 1 else None
    else:
        response = modal_response(ground, speeds)
        growth = response.critical.real
        bands = unstable_bands(ground, lo, hi, n_grid=max(400, speeds.size)) \
            if speeds.size > 1 else None
    return response, np.asarray(growth), bands


def _eigen_dict(response, target):
    from ..model.units import rad_s_to_hz

    data = response.to_dict()
    data.pop("model", None)
    if target.dimensional and "frequency" in data:
        freq = np.asarray(data["frequency"], dtype=float)
        data["frequency_rad_s"] = freq.tolist()
        data["frequency_hz"] = rad_s_to_hz(freq).tolist()
    return data


def run(args) -> int:
    from ..model.units import rad_s_to_rpm

    target = target_from_args(args)
    speeds = np.sort(target_speeds(args, target))
    check_plot_path(args.plot)
    ground = target.ground
    use_floquet = bool(args.floquet or not ground.has_multiblade_form)
    response, growth, bands = _analyse(ground, speeds, use_floquet)
    if bands is None:                        # a single speed
        pairs = [[float(speeds[0])] * 2] if growth[0] > 0 else []
        details = []
    else:
        pairs, details = bands.as_lists(), [b.to_dict() for b in bands]
    out = {"route": "floquet" if use_floquet else "multiblade",
           "model": (target.rotorcraft.to_dict() if target.rotorcraft is not None
                     and not target.dimensional else ground.to_dict()),
           "units": ground.units, "speeds": speeds.tolist(),
           "omega_range": [float(speeds[0]), float(speeds[-1])]}
    if target.dimensional:
        out["unstable_bands_rad_s"] = pairs
        out["unstable_bands_rpm"] = [rad_s_to_rpm(p).tolist() for p in pairs]
        if target.helicopter is not None:
            out["omega_range"] = target.to_omega_tilde(out["omega_range"]).tolist()
            out["unstable_bands"] = [target.to_omega_tilde(p).tolist() for p in pairs]
        out["rpm"] = rad_s_to_rpm(speeds).tolist()
    else:
        out["unstable_bands"] = pairs
    out.update(bands=details, growth_rate=growth.tolist(), unstable=(growth > 0).tolist(),
               eigen=_eigen_dict(response, target))
    if args.plot:
        _plot(response, args.plot, use_floquet, target)
        out["plot"] = args.plot
    if args.json:
        emit_json(out)
    else:
        _summary(out, speeds, growth, target)
    return 0


def _plot(response, path, use_floquet, target):
    from ..plots.linear import coleman_figure, floquet_figure

    save_figure(floquet_figure(response, rpm=target.dimensional) if use_floquet else
                coleman_figure(response, rpm=target.dimensional), path)


def _critical_branches(eigen, show, unit):
    """One line per stretch of speeds on which one tracked branch is the least damped
    (a change is another mode becoming the least damped, not a label jumping)."""
    branch = eigen.get("critical_branch")
    if not branch:
        return
    cuts = [0] + [i for i in range(1, len(branch)) if branch[i] != branch[i - 1]]
    if len(cuts) > 1:
        print("least-damped branch changes along speed:")
    for a, b in zip(cuts, cuts[1:] + [len(branch)]):
        print(f"{'  ' if len(cuts) > 1 else ''}least damped: {eigen['modes'][branch[a]]} "
              f"(branch {branch[a]}), {unit} {show[a]:.6g} to {show[b - 1]:.6g}")


def _model_line(m: dict) -> str:
    """The model in one line: the paper's groups, or the coordinates and the dampers."""
    if "epsilon" in m:
        return (f"epsilon={m['epsilon']:g} nu0={m['nu0']:g} n0~={m['n0']:g} nb~={m['nb']:g} "
                f"pb0~={m['pb0']:g} n={m['n_blades']}"
                + ("" if m.get("blade_damping") is None else
                   " nb~ per blade " + ",".join(f"{b:g}" for b in m["blade_damping"])))
    blades = m["rotor"]["blades"]
    unit = " N m s/rad" if m.get("units") == "SI" else ""
    dampers = ",".join(f"{b['lag_damper']:g}" for b in blades)
    return (f"{m.get('name') or 'model'}: fuselage {'+'.join(m['fuselage']['names'])}, "
            f"{len(blades)} blades, lag dampers {dampers}{unit}")


def _summary(out, speeds, growth, target):
    unit = "rpm" if target.dimensional else "omega~"
    show = np.asarray(out["rpm"]) if target.dimensional else speeds
    print(f"groundres linear ({out['route']}): {len(speeds)} speeds, {unit} "
          f"{show[0]:.6g}..{show[-1]:.6g}")
    print(f"model: {_model_line(out['model'])}")
    k = int(np.argmax(growth))
    print(f"largest growth rate {growth[k]:.6g} at {unit} {show[k]:.6g}")
    bands = out.get("unstable_bands_rpm") if target.dimensional else out["unstable_bands"]
    if not bands:
        print("no unstable speed")
    for pair in bands:
        print(f"unstable: {unit} {pair[0]:.10g} to {pair[1]:.10g}")
    _critical_branches(out["eigen"], show, unit)
    if out.get("plot"):
        print(f"plot: {out['plot']}")
