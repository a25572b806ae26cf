"""How studies are written as netCDF: sweeps and reliability studies, statuses by name.

:func:`sweep_dataset` lays the flat arrays of a sweep's chunks out as an
:class:`xarray.Dataset` (one dimension per swept parameter, then ``speed`` in the
model's unit with ``omega`` and, for an SI model, ``rpm`` beside it, then ``solution``);
:func:`reliability_dataset` does the same for a
:class:`~groundres.studies.reliability.ReliabilityResult` (the limit-cycle variables
from :meth:`~groundres.studies.cycle_risk.LimitCycleRisk.variables`). Statuses are
:class:`~groundres.status.Status` members in memory and their names (``Status.code``) in
files and chunk stores (:func:`statuses` reads them), so that a file tells ``singular``
from ``max_iterations``. :func:`write_netcdf` (the package's one atomic netCDF writer,
from :mod:`.store`) writes a dataset with the names. docs/studies.md and
docs/reliability.md list the variables.
"""

from __future__ import annotations

import json

import numpy as np

from ..model.units import rad_s_to_rpm
from ..status import Status
from ..version import __version__
from . import store

__all__ = ["sweep_dataset", "reliability_dataset", "write_netcdf", "variable",
           "estimate_variables", "interval_names", "key_units", "FLAGS", "statuses",
           "NOT_COMPUTED"]

#: the status of a point or sample not (yet) computed
NOT_COMPUTED = Status.INTERRUPTED
_MEMBERS = {s.code: s for s in Status}


def statuses(codes) -> np.ndarray:
    """Status members (object array) of an array of status names."""
    codes = np.asarray(codes)
    if codes.dtype.kind not in "UO":
        raise TypeError(f"statuses are stored by name; got {codes.dtype} codes (a file "
                        f"of groundres < 0.2)")
    names, inverse = np.unique(codes.astype(str), return_inverse=True)
    members = np.empty(names.size, dtype=object)
    members[:] = [Status.from_code(n) for n in names]
    return members[inverse].reshape(codes.shape)


def _status_attrs(what: str) -> dict:
    return {"long_name": f"status of the {what} (groundres.status.Status, by name)",
            "status_names": " ".join(_MEMBERS)}


def write_netcdf(dataset, path) -> str:
    """Write ``dataset`` atomically (:func:`groundres.studies.store.write_netcdf`), with
    every variable of Status members written as their names."""
    out = dataset.copy()
    for name, var in dataset.variables.items():
        if var.dtype == object and var.size and isinstance(var.values.flat[0], Status):
            out[name] = var.copy(data=np.vectorize(lambda s: s.code, otypes=[object])(
                var.values))
    return store.write_netcdf(out, path)


def sweep_dataset(layout, chunk_size: int, chunks: dict, attrs: dict):
    """The labelled Dataset of a sweep from ``{chunk: arrays}``; the points of missing
    chunks have status :data:`NOT_COMPUTED`.

    ``layout`` is a :class:`~groundres.studies.spec.Layout`; ``attrs`` the dataset's
    attributes.
    """
    import xarray as xr

    from .analyses import get_analysis
    from .spec import chunk_bounds, empty_arrays

    analysis = get_analysis(layout.analysis)
    full = empty_arrays(analysis, layout.n_points, NOT_COMPUTED)
    full["message"] = np.full(layout.n_points, "not computed", dtype=object)
    for chunk, arrays in chunks.items():
        start, stop = chunk_bounds(layout, chunk, chunk_size)
        for name, arr in arrays.items():
            full[name][start:stop] = arr
    dims = tuple(name for name, _ in layout.grid) + (("speed",) if layout.uses_speed else ())
    coords = {name: list(values) for name, values in layout.grid}
    if layout.uses_speed:
        coords |= _speed_coords(layout)
    if analysis.n_solutions:
        coords["solution"] = np.arange(analysis.n_solutions)
    data = {}
    for var in analysis.variables:
        extra = ("solution",) if var.per_solution else ()
        shape = layout.shape + ((analysis.n_solutions,) if var.per_solution else ())
        data[var.name] = (dims + extra, full[var.name].reshape(shape),
                          {"units": var.unit(layout.units), "long_name": var.long_name})
    data["status"] = (dims, statuses(full["status"]).reshape(layout.shape),
                      _status_attrs("point"))
    data["message"] = (dims, full["message"].astype(object).reshape(layout.shape))
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _speed_coords(layout) -> dict:
    """``speed`` in the model's unit; ``omega`` beside it where p0 is the same at every grid
    point; ``rpm`` for an SI model."""
    speed = np.asarray(layout.speeds)
    si = layout.units == "SI"
    out = {"speed": ("speed", speed, {"units": "rad/s" if si else "omega~",
                                      "long_name": "rotor speed"})}
    if layout.speed_scale is not None:
        out["omega"] = ("speed", speed / layout.speed_scale,
                        {"units": "1", "long_name": "rotor speed omega~ = Omega / p0"})
    if si:
        out["rpm"] = ("speed", rad_s_to_rpm(speed), {"units": "rev/min",
                                                     "long_name": "rotor speed"})
    return out


def variable(dims, values, units, long_name, **attrs):
    """An xarray variable tuple with its ``units`` (None: text, no units) and ``long_name``."""
    meta = {"long_name": long_name} | ({} if units is None else {"units": units}) | attrs
    return (dims, values, meta)


def estimate_variables(names, what, dims, estimate, low, high, confidence):
    """The variables ``names`` (estimate, lower end, upper end) of an estimate and its
    interval."""
    level = f"{100 * confidence:g} % confidence interval"
    return {names[0]: variable(dims, estimate, "1", what),
            names[1]: variable(dims, low, "1", f"{what}: lower end of the {level}"),
            names[2]: variable(dims, high, "1", f"{what}: upper end of the {level}")}


def interval_names(prefix):
    """``prefix`` and its ``_lower``, ``_upper``."""
    return prefix, f"{prefix}_lower", f"{prefix}_upper"


#: the int8 codes -1, 0, 1 of a flag variable (its ``flag_meanings`` given with it)
FLAGS = {"flag_values": np.array([-1, 0, 1], dtype="int8")}
#: units of the [helicopter] keys, by their ending (longest first)
_KEY_UNITS = (("_N_m_s2_per_rad2", "N m s2 rad-2"), ("_N_s2_per_m2", "N s2 m-2"),
              ("_N_m_s_per_rad", "N m s rad-1"), ("_N_m_per_rad", "N m rad-1"),
              ("_N_s_per_m", "N s m-1"), ("_N_per_m", "N m-1"), ("_kg_m2", "kg m2"),
              ("_kg_m", "kg m"), ("_kg", "kg"), ("_m", "m"))


def key_units(key: str, si: bool) -> str:
    """The unit of an uncertain parameter's file key (nondimensional keys: "1")."""
    return next((u for end, u in _KEY_UNITS if si and key.endswith(end)), "1")


def reliability_dataset(result):
    """A :class:`~groundres.studies.reliability.ReliabilityResult` as an
    :class:`xarray.Dataset` (dims ``sample``, ``speed``, ``size``, ``parameter``); every
    numeric variable has ``units`` and ``long_name``, the text variables ``long_name``
    (docs/reliability.md lists them)."""
    import xarray as xr

    si, conv, c = result.units == "SI", result.convergence, result.confidence
    coords = {"speed": variable("speed", result.speeds, "rad/s" if si else "1",
                                "rotor speed" if si else "rotor speed omega~ = Omega/p0"),
              "size": variable("size", conv.sizes, "1", "samples drawn (the first N) of a "
                                                        "convergence table")}
    if si:
        coords["rpm"] = variable("speed", rad_s_to_rpm(result.speeds), "rpm", "rotor speed")
    any_ = result.anywhere
    data = {"growth_rate": variable(("sample", "speed"), result.growth, "1/s" if si else "1",
                                    "largest real part of the eigenvalues (Floquet exponents "
                                    "with a failed damper); > 0 unstable, NaN not evaluated"),
            "sample_status": ("sample", result.sample_status, _status_attrs("sample")),
            "sample_message": variable("sample", result.sample_message.astype(object), None,
                                       "why the sample could not be evaluated (empty: it "
                                       "was)")}
    data |= estimate_variables(("probability_unstable", "ci_lower", "ci_upper"),
                               "probability of linear instability", "speed",
                               result.probability, result.lower, result.upper, c)
    data |= estimate_variables(("probability_unstable_anywhere", "anywhere_ci_lower",
                                "anywhere_ci_upper"), "probability of linear instability "
                               "somewhere on the speed range", (), any_.estimate, any_.low,
                               any_.high, c)
    data |= estimate_variables(("convergence_estimate", "convergence_lower",
                                "convergence_upper"), "probability of linear instability "
                               "somewhere on the speed range, over the first N samples",
                               "size", conv.estimates, conv.low, conv.high, c)
    per = result.convergence_per_speed
    data |= estimate_variables(interval_names("convergence_unstable"), "probability of linear "
                               "instability, over the first N samples", ("size", "speed"),
                               per.estimates, per.low, per.high, c)
    data |= _input_variables(result, si)
    if result.sobol is not None:
        coords["parameter"] = variable("parameter", list(result.sobol.names), None,
                                       "uncertain parameter (file key)")
        data |= _sobol_variables(result)
    if result.limit_cycle is not None:
        data |= result.limit_cycle.variables(si)
    attrs = {"title": "groundres reliability", "groundres_version": __version__,
             "fingerprint": result.fingerprint, "status": result.status.code,
             "message": result.message,
             "summary": json.dumps(result.to_dict() | {"convergence": None,
                                                       "convergence_per_speed": None},
                                   default=repr)}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _input_variables(result, si: bool) -> dict:
    out = {}
    for name, arr in result.inputs.items():
        fails = name in result.uncertainty.failure_names
        out[f"input_{name}"] = variable(
            "sample", np.asarray(arr, dtype=float), "1" if fails else key_units(name, si),
            "lag damper failed (1) or working (0)" if fails else f"sampled {name}")
    return out


def _sobol_variables(result) -> dict:
    out = {}
    for key, what in (("S1", "first-order"), ("ST", "total")):
        long = f"{what} Sobol' index of the peak growth rate"
        out[f"sobol_{key}"] = variable("parameter", getattr(result.sobol, key), "1", long)
        out[f"sobol_{key}_conf"] = variable("parameter", getattr(result.sobol, key + "_conf"),
                                            "1", f"{long}: bootstrap half-width at "
                                                 f"{100 * result.confidence:g} %")
    return out

