"""What the model file's ``[report]`` table asks of the report, read and validated.

A model file may ask for more in a ``[report]`` table (read here from the raw
file; :func:`groundres.load_model` accepts and ignores it)::

    [report]
    spinup = {rpm_from = 150.0, rpm_to = 350.0, rate_rpm_s = 2.0}
    reliability = {samples = 2000}     # needs the file's [uncertainty] table

(a nondimensional file: ``spinup = {omega_from, omega_to, rate}``). Every value is
checked before anything is computed; the sections themselves are in
:mod:`groundres.report.requested`.
"""

from __future__ import annotations

import math

from ..errors import ModelError
from ..validation import check_count, check_real, check_seed

__all__ = ["read_report_options", "REPORT_KEYS"]

#: ``[report]`` keys -> the keys of their inline tables (required, optional)
REPORT_KEYS = {"spinup": ({"rpm_from", "rpm_to", "rate_rpm_s"}, {"omega_from", "omega_to",
                                                                  "rate"}),
               "reliability": (set(), {"samples", "seed"})}


def read_report_options(path, model=None) -> dict:
    """The ``[report]`` table of the model file ``path`` (``{}`` if none), validated.

    Keys, types and values are checked here, before anything is computed: the
    ramp's speeds and rate in the ranges of ``groundres spinup`` (speeds in
    ``(0, 1e5]`` rpm or ``(0, 1e3]`` omega~, rate in ``(0, 1e6]``, the two speeds
    different), ``samples`` an integer >= 1 and ``seed`` in [0, 2**63 - 1] as
    :func:`~groundres.studies.reliability.reliability` takes them. With
    ``model`` (the file's) the ramp's units must be the model's, its rate at least
    :func:`~groundres.timedomain.ramp.least_rate` (as ``groundres spinup --rate``), and
    ``reliability`` needs the file's ``[uncertainty]`` table
    (:func:`~groundres.studies.uncertainty.read_uncertainty`, read here; the
    section uses it from the context's ``options``).

    Raises
    ------
    ModelError
        One line naming the file, the key, the value and the allowed range.
    """
    if path is None:
        return {}
    from ..io.files import read_toml

    data = read_toml(path)
    rep = data.get("report", {})
    if not isinstance(rep, dict):
        raise ModelError(f"{path}: [report]: must be a table, got {rep!r}")
    out = {}
    for key, value in rep.items():
        if key not in REPORT_KEYS:
            raise ModelError(f"{path}: [report] {key}: unknown key; allowed keys: "
                             f"{', '.join(sorted(REPORT_KEYS))}")
        if not isinstance(value, dict):
            raise ModelError(f"{path}: [report] {key}: must be a table, got {value!r}")
        si, other = REPORT_KEYS[key]
        keys = set(value)
        if key == "spinup" and keys not in (si, other):
            raise ModelError(f"{path}: [report] spinup: give {', '.join(sorted(si))} (a "
                             f"helicopter) or {', '.join(sorted(other))}, got "
                             f"{', '.join(sorted(keys)) or 'nothing'}")
        if key == "reliability" and not keys <= other:
            raise ModelError(f"{path}: [report] reliability: allowed keys: "
                             f"{', '.join(sorted(other))}")
        for k, v in value.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ModelError(f"{path}: [report] {key} {k}: must be a number, got {v!r}")
        out[key] = (_check_ramp(path, value) if key == "spinup" else
                    _check_sampling(path, value))
    if model is not None:
        _check_against_model(path, out, model)
    return out


#: The ramp's ranges, those of ``groundres spinup`` (cli/spinup.py): (largest speed,
#: largest rate), per unit of the ``[report] spinup`` keys.
_RAMP_LIMITS = {"rpm_from": 1e5, "rpm_to": 1e5, "rate_rpm_s": 1e6,
                "omega_from": 1e3, "omega_to": 1e3, "rate": 1e6}


def _check_ramp(path, value) -> dict:
    where = f"{path}: [report] spinup"
    out = {k: check_real(f"{where} {k}", v, 0.0, _RAMP_LIMITS[k], low_open=True)
           for k, v in value.items()}
    a, b = ("rpm_from", "rpm_to") if "rpm_from" in out else ("omega_from", "omega_to")
    if out[a] == out[b]:
        raise ModelError(f"{where}: {b} must differ from {a}, got {out[b]:g} for both")
    return out


#: speeds of the report's reliability section (:mod:`groundres.report.requested`)
RELIABILITY_SPEEDS = 36


def _most_samples() -> int:
    """The most samples the reliability section takes: its samples x speeds within
    reliability's MAX_VALUES (1e8 samples were read here and refused only when the report
    reached the section, after computing the others)."""
    from ..studies.reliability import MAX_VALUES

    return MAX_VALUES // RELIABILITY_SPEEDS


def _check_sampling(path, value) -> dict:
    where = f"{path}: [report] reliability"
    out = dict(value)
    if "samples" in out:
        out["samples"] = check_count(f"{where} samples", out["samples"], 1, _most_samples())
    if "seed" in out:
        out["seed"] = check_seed(f"{where} seed", out["seed"])     # 2**64 failed late
    return out


def _check_ramp_rate(path, ramp, model) -> None:
    """The ramp's rate at least the least :func:`~groundres.timedomain.ramp.spinup` takes
    from its first to its last speed (``groundres spinup``'s ``--rate`` check, the same
    function): 1e-300 rpm/s failed only when the report reached its spin-up section,
    after computing the others."""
    from ..model.units import rpm_to_rad_s
    from ..timedomain.ramp import check_rates

    si = "rpm_from" in ramp
    a, b, key = ("rpm_from", "rpm_to", "rate_rpm_s") if si else ("omega_from", "omega_to",
                                                                 "rate")
    per = float(rpm_to_rad_s(1.0)) if si else 1.0
    check_rates(f"{path}: [report] spinup {key}", [ramp[key] * per], model, ramp[a] * per,
                ramp[b] * per, per=per, speed=per, rate_unit="rpm/s" if si else
                "omega~ per unit tau", speed_unit="rpm" if si else "omega~")


def _check_against_model(path, options, model) -> None:
    """The ramp in the model's units; the ``[uncertainty]`` table read (into ``options``)."""
    from ..studies.uncertainty import read_uncertainty

    ramp = options.get("spinup")
    if ramp is not None:
        si = model.units == "SI"
        if si != ("rpm_from" in ramp):
            given = ", ".join(sorted(ramp))
            want = ("rpm_from, rpm_to, rate_rpm_s (a helicopter file)" if si else
                    "omega_from, omega_to, rate (a nondimensional file)")
            raise ModelError(f"{path}: [report] spinup: {given} do not fit this model; "
                             f"give {want}")
        _check_ramp_rate(path, ramp, model)
    if "reliability" in options:
        try:
            unc = read_uncertainty(path, model)
        except ModelError as exc:
            reason = str(exc).removeprefix(f"{path}: ")
            raise ModelError(f"{path}: [report] reliability needs a valid [uncertainty] "
                             f"table: {reason}") from None
        if "samples" not in options["reliability"] and (unc.samples or 0) > _most_samples():
            raise ModelError(f"{path}: [uncertainty] samples must be at most "
                             f"{_most_samples()} for the report's reliability section "
                             f"({RELIABILITY_SPEEDS} speeds), got {unc.samples:.3g}; give "
                             f"[report] reliability samples")
        options["reliability"] = options["reliability"] | {"uncertainty": unc}
