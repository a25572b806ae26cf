"""``groundres linear``: linear ground-resonance stability of any rotorcraft against rotor speed.

Examples::

    groundres linear --model helicopter.toml --json          # the file's [speeds] rpm
    groundres linear --example hammond1974 --rpm 50:400:351 --plot coleman.png
    groundres linear --epsilon 0.04 --nu0 0.25 --n0 0.025 --nb 0.04 --omega 0.2:6

Identical blades (n >= 3) use the multiblade eigenvalues with modes tracked by
their shapes (MAC); a dissimilar rotor, a two-bladed one or ``--floquet`` the
Floquet exponents of the individual-blade equations. With ``--json`` one object
is printed (schema ``docs/schemas/linear.json``): ``unstable_bands`` (``[low,
high]`` in the unit typed), ``unstable_bands_omega`` (omega~ = Omega/p0),
``unstable_bands_rpm`` and ``unstable_bands_rad_s`` for an SI model,
``bands`` (edges and peak speed in the unit typed, open-end flags, peak growth in the
units block's time), ``growth_rate`` per speed and ``eigen``
(per mode: growth, frequency in the unit family typed, and Hz and rad/s for a
dimensional model; on the multiblade route ``critical_mode``, the name of the
least-damped tracked branch at each speed, ``critical_branch``, its index in
``modes``, and ``shape``/``critical_shape``, what each branch's eigenvector is at
that speed by its energy share; the text output says where the least-damped
branch changes). For a single speed ``unstable_bands`` is ``[[w, w]]`` if that
speed is unstable, else ``[]``. ``status``, ``success`` and ``elapsed_s`` (seconds) as
every command.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..model.units import rad_s_to_rpm

from ..io.units import Units, model_summary
from ..status import json_number
from ..numerics.intervals import Band
from ._model import add_model_options, model_from_args
from ._output import check_plot_path, emit_json, save_figure
from ._speeds import add_speed_options, speeds_from_args, typed_unit

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("linear", help="linear stability: eigenvalues, unstable speed bands")
    add_model_options(p)
    add_speed_options(p, help_extra="; default: the model's range")
    p.add_argument("--floquet", action="store_true",
                   help="use the individual-blade Floquet analysis even for identical blades")
    p.add_argument("--plot", metavar="FILE.png", help="write a Coleman diagram and growth rates to this PNG (the folder must exist)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _analyse(model, speeds, use_floquet):
    from ..linear.bands import unstable_bands
    from ..linear.floquet_modes import floquet_response
    from ..linear.modes import modal_response

    lo, hi = float(speeds[0]), float(speeds[-1])
    if use_floquet:
        response = floquet_response(model, speeds)
        growth = response.critical.real
        bands = unstable_bands(model, lo, hi, method="floquet",
                               n_grid=min(max(speeds.size, 20), 80)) if speeds.size > 1 else None
    else:
        response = modal_response(model, speeds)
        growth = response.critical.real
        bands = unstable_bands(model, lo, hi, method="multiblade",
                               n_grid=max(400, speeds.size)) if speeds.size > 1 else None
    return response, np.asarray(growth), bands


def _eigen_dict(response, units):
    """The roots in the units block's units: speeds and frequencies in the family typed
    (their rad/s and Hz twins for an SI model), growth rates in the block's time."""
    from ..model.units import rad_s_to_hz

    data = response.to_dict()
    data.pop("model", None)
    for key in ("speeds", "label_speed"):
        if key in data:
            data[key] = json_number(units.speed(data[key]))
    if units.si and "frequency" in data:
        freq = np.asarray(data["frequency"], dtype=float)
        data["frequency_rad_s"] = freq.tolist()
        data["frequency_hz"] = rad_s_to_hz(freq).tolist()
    for key in ("frequency", "critical_frequency"):
        if key in data:
            data[key] = json_number(units.frequency(data[key]))
    return data


def _band_dict(band, units) -> dict:
    """One band's details: its edges and peak speed in the unit typed (growth as is)."""
    return band.to_dict() | {k: float(units.speed(getattr(band, k)))
                             for k in ("low", "high", "peak_speed")}


def run(args) -> int:
    from ..linear.modes import growing

    start = time.perf_counter()
    model = model_from_args(args)
    units = Units(model, typed_unit(args, model))
    speeds = np.sort(speeds_from_args(args, model))
    check_plot_path(args.plot)
    use_floquet = bool(args.floquet or not model.has_multiblade_form)
    response, growth, bands = _analyse(model, speeds, use_floquet)
    unstable = growing(growth, "floquet" if use_floquet else "multiblade")
    if bands is None:                        # a single speed: its band is itself
        pairs = [[float(speeds[0])] * 2] if unstable[0] else []
        w = float(speeds[0])
        details = [_band_dict(Band(w, w, True, True, float(growth[0]), w), units)] \
            if unstable[0] else []
    else:
        pairs, details = bands.as_lists(), [_band_dict(b, units) for b in bands]
    out = {"command": "linear", "model": model_summary(model),
           "method": "floquet" if use_floquet else "multiblade", "units": units.block()}
    out |= units.speed_keys(speeds, key="speeds")
    out |= units.speed_keys([speeds[0], speeds[-1]], key="speed_range")
    out["unstable_bands"] = [units.speed(p).tolist() for p in pairs]
    out["unstable_bands_omega"] = [model.to_omega(p).tolist() for p in pairs]
    if units.si:
        out["unstable_bands_rad_s"] = pairs
        out["unstable_bands_rpm"] = [rad_s_to_rpm(p).tolist() for p in pairs]
    out.update(bands=details, growth_rate=growth.tolist(), unstable=unstable.tolist(),
               eigen=_eigen_dict(response, units), status="success", success=True)
    if args.plot:
        _plot(response, args.plot, use_floquet, units)
        out["plot"] = args.plot
    out["elapsed_s"] = time.perf_counter() - start
    if args.json:
        emit_json(out)
    else:
        _summary(out, _largest(speeds, growth, bands), units, model)
    return 0


def _largest(speeds, growth, bands):
    """``(speed, growth)`` of the largest growth rate, in the model's units: the highest of
    the bands' refined peaks (the JSON's ``bands``) where the range has a band, else the
    grid's largest (the grid alone would state another speed and rate than the JSON's)."""
    k = int(np.argmax(growth))
    best = (float(speeds[k]), float(growth[k]))
    for band in bands or ():
        if math.isfinite(band.peak_growth) and band.peak_growth > best[1]:
            best = (float(band.peak_speed), float(band.peak_growth))
    return best


def _plot(response, path, use_floquet, units):
    from ..plots.linear import coleman_figure, floquet_figure

    save_figure(floquet_figure(response, rpm=units.si) if use_floquet else
                coleman_figure(response, rpm=units.si), path)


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
    """The model in one line: the paper's groups, or the coordinates and the blades."""
    p = m.get("paper")
    if p is not None and m["units"] != "SI":
        return (f"epsilon={p['epsilon']:g} nu0={p['nu0']:g} n0~={p['n0']:g} nb~={p['nb']:g} "
                f"pb0~={p['pb0']:g} n={p['n_blades']}"
                + ("" if p.get("blade_damping") is None else
                   " nb~ per blade " + ",".join(f"{b:g}" for b in p["blade_damping"])))
    return (f"{m['name']}: fuselage {'+'.join(m['coordinates'])}, {m['n_blades']} blades, "
            f"{m['units']} units")


def _band_line(pair, band, unit) -> str:
    """One unstable band; an end the range cuts (``open_low``/``open_high``) is marked:
    the band goes on past it."""
    if not pair[1] > pair[0]:
        return f"unstable at {unit} {pair[0]:.10g}"
    low, high = band["open_low"], band["open_high"]
    cut = ("the whole range is inside the band" if low and high else
           "the range starts inside the band" if low else
           "the range ends inside the band" if high else "")
    return (f"unstable: {unit} {pair[0]:.10g}{' or below' if low else ''} to "
            f"{pair[1]:.10g}{' and beyond' if high else ''}" + (f" ({cut})" if cut else ""))


def _summary(out, largest, units, model):
    show = np.asarray(out["speeds"])
    unit = units.speed_unit
    print(f"groundres linear ({out['method']}): " + (
        f"{len(show)} speeds, {unit} {show[0]:.6g}..{show[-1]:.6g}" if len(show) > 1
        else f"1 speed, {unit} {show[0]:.6g}"))
    print(f"model: {_model_line(out['model'])}")
    at = float(units.speed(largest[0]))
    print(f"largest growth rate {largest[1]:.6g} at {unit} {at:.6g}")
    if not out["unstable_bands"]:
        print("no unstable speed")
    for pair, band in zip(out["unstable_bands"], out["bands"]):
        print(_band_line(pair, band, unit))
    _critical_branches(out["eigen"], show, unit)
    if out["method"] == "floquet":
        from ..linear.floquet_modes import fixed_frame_modes

        lam, names = fixed_frame_modes(model, largest[0])
        j = max(range(lam.size), key=lambda i: (lam[i].real, lam[i].imag))
        rate, freq = ("1/s", "rad/s") if units.si else ("/tau", "a~")  # the model's units
        print(f"least damped at {unit} {at:.6g}: {names[j]} (Floquet exponent "
              f"{lam[j].real:.6g} {rate} + {lam[j].imag:.6g}i {freq}, at its dominant "
              f"fixed-frame harmonic)")
    if out.get("plot"):
        print(f"plot: {out['plot']}")
