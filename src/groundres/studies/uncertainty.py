"""Uncertain model parameters: the ``[uncertainty]`` table of a model file, and sampled models.

A TOML model file (:mod:`groundres.io`) may carry a table that
:func:`groundres.load_model` ignores and :func:`read_uncertainty` reads::

    [uncertainty]
    samples = 1024            # optional: default sample count of a study
    method = "qmc"            # optional: "qmc" (scrambled Sobol', default) or "mc"
    seed = 1                  # optional: integer in [0, 2**63 - 1] (default: fresh entropy)

    [uncertainty.parameters]  # any numeric key of [helicopter] ([model] in a nondimensional file)
    gear_damping_N_s_per_m = {distribution = "normal", mean = 51078.7, std = 5000.0}
    lag_damper_N_m_s_per_rad = {distribution = "lognormal", median = 4067.5, log_std = 0.2}
    fuselage_mass_kg = {distribution = "uniform", low = 7500.0, high = 8500.0}
    gear_stiffness_N_per_m = {distribution = "truncated_normal", mean = 1.24e6, std = 1e5,
                              low = 1.0e6, high = 1.5e6}

    [uncertainty.lag_damper_failure]
    probability = 0.01        # each blade's lag damper fails (is zero) independently

The keys are the file's: a helicopter file's ``[helicopter]`` keys with units, a
nondimensional file's groups; each sets one of the model's parameters
(:func:`~groundres.studies.spec.sweep_parameters`). ``distribution`` (or ``dist``) is
one of :data:`groundres.numerics.distributions.DISTRIBUTIONS` (``truncated_normal``,
``truncated`` and ``truncnormal`` are accepted for ``truncnorm``). A lognormal is given
by ``median`` and ``log_std`` (of ln X) or by the ``mean`` and ``std`` of the parameter
itself, not a mix. A parameter's support *as sampled* (the ppf of the extreme uniforms a
sampler can draw, about 8.2 standard deviations for a normal) must lie in the
parameter's allowed range: a normal gear damping that could come out negative is
refused, with the advice to truncate it. A failed lag damper is modelled as zero linear
lag damping on that blade (``Rotor.with_blade(k, lag_damper=0)``, applied to the
linearised model); the failures enter the sample as one Bernoulli input per blade,
``lag_damper_failed_1 .. _n``.

:class:`SampledModels` turns sampled values into models: one model by
``model.with_parameters`` (the file's :class:`~groundres.io.helicopter.Helicopter` or
:class:`~groundres.model.paper_form.PaperForm` changed) and ``as_model(linear=True)``;
many at once, for identical blades, as stacked multiblade matrices. Building a model
validates it (about 2 ms), so for many samples the matrices are interpolated instead:
the entries of ``M, C0, C1, K0, K1, K2`` are multilinear in the Helicopter's scalar
fields (masses, springs and dampers enter linearly, the centrifugal term as hinge offset
times first moment), so multilinear interpolation on the 2**d corners of a box of
parameter values is exact. This is checked at two further points; where it does not hold
(e.g. a nondimensional model, whose inertia goes as 1/epsilon) every sample is built and
validated one by one.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..io.keys import HELICOPTER_KEYS, MODEL_KEYS
from ..io.reader import load_model
from ..model.ground import PER_BLADE, GroundModel, as_model
from ..model.paper_form import PaperForm
from ..numerics.distributions import Bernoulli, Distribution, distribution_from_dict
from ..numerics.sampling import U_MAX, U_MIN
from ..validation import MAX_SEED, check_int

__all__ = ["Uncertainty", "read_uncertainty", "SampledModels", "FAILURE_PREFIX"]

#: sample names of the per-blade failure indicators: ``lag_damper_failed_1`` ...
FAILURE_PREFIX = "lag_damper_failed_"
#: extreme uniform numbers a sampler can draw (numerics.sampling clips to these)
_U_EXTREMES = (U_MIN, U_MAX)
#: allowed ranges (low, high, low_open) of the scalar fields, by field name
_POSITIVE = (0.0, math.inf, True)
_NONNEGATIVE = (0.0, math.inf, False)
_HELI_RANGES = {name: _POSITIVE for name in (
    "blade_mass", "first_moment", "lag_inertia", "fuselage_mass", "gear_stiffness",
    "fuselage_mass_y", "gear_stiffness_y")} | {name: _NONNEGATIVE for name in (
        "hinge_offset", "gear_damping", "hydraulic_coefficient", "lag_damper", "lag_spring",
        "gear_damping_y", "hub_height", "hydraulic_coefficient_y", "lag_damper_quadratic")}
_MODEL_RANGES = {"epsilon": (0.0, 1.0, True), "nu0": _NONNEGATIVE, "n0": _NONNEGATIVE,
                 "nb": _NONNEGATIVE, "pb0": _NONNEGATIVE, "kappa": _POSITIVE}


@dataclass(frozen=True, eq=False)
class Uncertainty:
    """The uncertain inputs of a study (the ``[uncertainty]`` table).

    Attributes
    ----------
    parameters : dict[str, Distribution]
        File key (``gear_damping_N_s_per_m``, or ``nb`` in a nondimensional file)
        -> its distribution, in file order.
    fields : dict[str, str]
        File key -> the model's parameter it sets (a Helicopter or PaperForm field).
    failure_probability : float
        Probability that each blade's lag damper fails, independently (0: none).
    n_blades : int
    samples : int or None
        Default sample count.
    method : str
        ``"qmc"`` or ``"mc"``.
    seed : int or None
    source : str
        The file.
    """

    parameters: dict
    fields: dict
    failure_probability: float = 0.0
    n_blades: int = 4
    samples: int | None = None
    method: str = "qmc"
    seed: int | None = None
    source: str = ""

    @property
    def medians(self) -> dict:
        """Each uncertain parameter's median (file key -> value); a new dict each call."""
        return dict(self._medians)

    @functools.cached_property
    def _medians(self) -> dict:
        # computed once: a distribution's ppf costs ~1 ms, and the limit-cycle risk asks
        # for the medians once per sample
        return {k: d.ppf(0.5) for k, d in self.parameters.items()}

    @property
    def failure_names(self) -> tuple:
        """Sample names of the failure indicators (empty without failures)."""
        if self.failure_probability <= 0.0:
            return ()
        return tuple(f"{FAILURE_PREFIX}{k + 1}" for k in range(self.n_blades))

    def distributions(self, failures: bool = True) -> dict:
        """Every input as ``name -> Distribution``: the parameters, then the failures."""
        out = dict(self.parameters)
        if failures:
            out.update({name: Bernoulli(self.failure_probability)
                        for name in self.failure_names})
        return out

    def to_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)} | {
            "parameters": {k: d.to_dict() for k, d in self.parameters.items()}}


def _error(path, where: str, reason: str) -> ModelError:
    return ModelError(f"{path}: [uncertainty{where}]: {reason}")


def read_uncertainty(path, model=None) -> Uncertainty:
    """Read the ``[uncertainty]`` table of a model file (module docstring for the format).

    Parameters
    ----------
    path : str or os.PathLike
        The TOML model file.
    model : GroundModel, optional
        The file's model as :func:`groundres.load_model` reads it (read here if
        not given).

    Raises
    ------
    ModelError
        One line naming the file, the key, the value and the allowed range.
    """
    from ..io.files import read_toml

    model = load_model(path) if model is None else model
    if not isinstance(model, GroundModel):      # 5 raised AttributeError on .parameters
        raise ModelError(f"model must be the file's GroundModel (as load_model reads it) or "
                         f"None, got {type(model).__name__} {model!r}"[:200])
    table = read_toml(path).get("uncertainty")      # the file's checks, as load_model's
    if not isinstance(table, dict):
        raise ModelError(f"{path}: [uncertainty]: table is missing (a reliability study "
                         f"needs [uncertainty.parameters] or [uncertainty.lag_damper_failure]"
                         f"; docs/reliability.md)")
    allowed = ("samples", "method", "seed", "parameters", "lag_damper_failure")
    for key in table:
        if key not in allowed:
            raise _error(path, "", f"unknown key {key!r}; allowed keys: {', '.join(allowed)}")
    samples = _int(path, table, "samples", 1)
    seed = _int(path, table, "seed", 0, MAX_SEED)     # --seed's range (2**64 was taken)
    method = table.get("method", "qmc")
    if method not in ("qmc", "mc"):
        raise _error(path, "", f"method must be 'qmc' or 'mc', got {method!r}")
    parameters, fields = _parameters(path, model, table.get("parameters", {}))
    failure = _failure(path, table.get("lag_damper_failure"))
    if not parameters and failure == 0.0:
        raise _error(path, "", "nothing is uncertain: give [uncertainty.parameters] or a "
                               "[uncertainty.lag_damper_failure] probability > 0")
    out = Uncertainty(parameters=parameters, fields=fields, failure_probability=failure,
                      n_blades=model.n_blades, samples=samples, method=method, seed=seed,
                      source=str(path))
    models = SampledModels(model, out)
    try:
        models.model(out.medians)
    except ModelError as exc:
        raise _error(path, ".parameters", f"the model at the medians is invalid: {exc}") \
            from None
    return out


def _int(path, table, key, low, high=None):
    """``table[key]``, an integer in ``[low, high]`` (validation.check_int's rule and
    message, the file and table named), or None when the table has no such key."""
    if key not in table:
        return None
    try:
        return check_int(key, table[key], low, high)
    except ModelError as exc:
        raise _error(path, "", str(exc)) from None


def _failure(path, table) -> float:
    if table is None:
        return 0.0
    if not isinstance(table, dict) or set(table) != {"probability"}:
        raise _error(path, ".lag_damper_failure", f"must be a table with the one key "
                                                  f"'probability', got {table!r}")
    p = table["probability"]
    if isinstance(p, bool) or not isinstance(p, (int, float)) or not 0.0 <= p <= 1.0:
        raise _error(path, ".lag_damper_failure", f"probability must be in [0, 1], got {p!r}")
    return float(p)


def _parameters(path, model, table) -> tuple[dict, dict]:
    from .spec import sweep_parameters

    if not isinstance(table, dict):
        raise _error(path, ".parameters", f"must be a table, got {table!r}")
    if table and model.parameters is None:
        raise _error(path, ".parameters", "the model has no parameters to sample (built "
                                          "from its parts)")
    keys, ranges = _file_keys(model.parameters)
    free = sweep_parameters(model) if table else ()
    parameters, fields = {}, {}
    for key, spec in table.items():
        where = f".parameters] [{key}"
        if key not in keys:
            raise _error(path, where, f"not an uncertain parameter of this file; allowed: "
                                      f"{', '.join(keys)}")
        if keys[key] not in free:
            raise _error(path, where, "the file gives per-blade values, which override it"
                         if keys[key] in PER_BLADE else "the model has no such part to vary")
        dist = _distribution(path, where, spec)
        _check_support(path, where, dist, ranges[keys[key]])
        parameters[key], fields[key] = dist, keys[key]
    return parameters, fields


def _file_keys(description) -> tuple[dict, dict]:
    """The uncertain file keys of a model described by ``description`` (file key ->
    field) and the allowed ranges by field: a nondimensional model's groups, or a
    helicopter's [helicopter] keys with units."""
    if isinstance(description, PaperForm):
        return {k: k for k in MODEL_KEYS if k in _MODEL_RANGES}, _MODEL_RANGES
    return ({k: f for k, (f, _) in HELICOPTER_KEYS.items() if f in _HELI_RANGES},
            _HELI_RANGES)


def _not_varied(model, key: str, name: str, free) -> str:
    """Why the uncertain file key ``key`` (setting field ``name``) cannot vary ``model``."""
    desc = model.parameters
    keys, _ = _file_keys(desc)
    accepted = ", ".join(k for k, f in keys.items() if f in free) or "none"
    per_blade = PER_BLADE.get(name)
    if per_blade and getattr(desc, per_blade, None) is not None:
        return (f"uncertain parameter {key} ({name}) cannot be varied: {model.name!r} sets "
                f"it blade by blade ({per_blade}), which overrides it; the keys it can "
                f"vary: {accepted}")
    if key not in keys:
        # an uncertainty read from a file of the other kind (SI helicopter or groups)
        theirs, ours = (("a nondimensional (the paper's groups)", "an SI (helicopter)")
                        if isinstance(desc, PaperForm) else
                        ("an SI (helicopter)", "a nondimensional (the paper's groups)"))
        return (f"uncertain parameter {key} is a key of {ours} model file, but "
                f"{model.name!r} is {theirs} model; the keys it accepts: {accepted}")
    return (f"uncertain parameter {key} ({name}) cannot be varied: {model.name!r} has no "
            f"such part to vary; the keys it can vary: {accepted}")


def _distribution(path, where, spec) -> Distribution:
    if not isinstance(spec, dict):
        raise _error(path, where, f"must be an inline table {{distribution = ..., ...}}, "
                                  f"got {spec!r}")
    spec = dict(spec)
    if "distribution" in spec:
        if "dist" in spec:
            raise _error(path, where, "give 'distribution' or 'dist', not both")
        spec["dist"] = spec.pop("distribution")
    return distribution_from_dict(spec, where=f"{path}: [uncertainty{where}]")


def _check_support(path, where, dist, allowed) -> None:
    low, high, low_open = allowed
    lo, hi = (float(dist.ppf(u)) for u in _U_EXTREMES)
    bad_low = lo <= low if low_open else lo < low
    if bad_low or hi > high or (high < math.inf and hi >= high):
        interval = f"{'(' if low_open else '['}{low:g}, {high:g})"
        raise _error(path, where, f"{dist.kind} {dist.to_dict()} can sample values in "
                                  f"[{lo:.6g}, {hi:.6g}], outside the allowed range {interval}; "
                                  f"truncate it (truncated_normal with low/high) or use a "
                                  f"bounded or lognormal distribution")


@dataclass(frozen=True, eq=False)
class SampledModels:
    """The file's model at sampled parameter values (module docstring).

    Parameters
    ----------
    base : GroundModel
    uncertainty : Uncertainty
    """

    base: object
    uncertainty: Uncertainty
    _corners: dict = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self):
        """Each uncertain parameter must be one the model can vary (an uncertainty read
        for another model may name a key this one sets blade by blade, or lacks)."""
        from .spec import sweep_parameters

        if not self.uncertainty.fields:
            return
        base = as_model(self.base)
        free = sweep_parameters(base)
        for key, name in self.uncertainty.fields.items():
            if name not in free:
                raise ModelError(_not_varied(base, key, name, free))

    @property
    def units(self) -> str:
        """``"SI"`` (speeds in rad/s) or ``"scaled"`` (omega~)."""
        return self.base.units

    def _changes(self, values: dict) -> dict:
        return {self.uncertainty.fields[k]: float(v) for k, v in values.items()}

    def model(self, values: dict, failed=(), linear: bool = True):
        """The GroundModel at parameter ``values`` (file key -> float), with the lag
        dampers of the blades ``failed`` (0-based) at zero; linearised (the model of the
        linear analyses) unless ``linear`` is False."""
        ground = self.base.with_parameters(**self._changes(values)) if values else self.base
        ground = as_model(ground, linear=linear)
        rotor = ground.rotor
        for k in failed:
            rotor = rotor.with_blade(int(k), lag_damper=0.0)
        return ground.with_rotor(rotor) if len(failed) else ground

    def canonical_failures(self, failed) -> tuple:
        """A failure pattern with the same dynamics as ``failed`` (0-based blades),
        the same for every pattern that is a rotation of another.

        Renumbering identical blades by k places (blade j + k becomes blade j) is a shift
        of the azimuth by 2 pi k / n, i.e. of time: the fuselage motions, the growth rates
        and the limit cycles are those of the rotated pattern. Of every rotation this is
        the smallest; ``failed`` itself where the blades differ before the failures, or an
        element sits on one blade only.
        """
        failed = tuple(sorted(int(k) for k in failed))
        n = self.base.n_blades
        if not failed or not self.base.is_identical or \
                any(e.blade is not None for e in self.base.elements):
            return failed
        return min(tuple(sorted((k - j) % n for k in failed)) for j in failed)

    def multiblade(self, values: dict, interpolate: bool = True):
        """``M, C0, C1, K0, K1, K2`` of every sample's intact rotor, each (s, N, N).

        ``values`` maps each parameter's file key to an array (s,). The matrices are
        interpolated (module docstring) when that is exact, else built per sample.
        Raises ModelError if a sample's model is invalid (interpolation does not
        check: call :meth:`valid` for that).
        """
        keys = tuple(self.uncertainty.parameters)
        s = int(np.size(next(iter(values.values())))) if values else 1
        if not keys:
            return tuple(np.broadcast_to(m, (s,) + m.shape) for m in self._matrices({}))
        corners = self._interpolant(keys) if interpolate else None
        x = np.column_stack([np.asarray(values[k], dtype=float) for k in keys])
        if corners is None:
            rows = [self._matrices(dict(zip(keys, row))) for row in x]
            return tuple(np.array(m) for m in zip(*rows))
        lo, hi, table = corners
        t = (x - lo) / (hi - lo)                                  # (s, d)
        weights = np.ones((s, 1))
        for j in range(len(keys)):                                # corner order: itertools.product
            weights = np.einsum("si,sj->sij", weights, np.column_stack(
                [1.0 - t[:, j], t[:, j]])).reshape(s, -1)
        flat = weights @ table.reshape(table.shape[0], -1)
        return tuple(np.moveaxis(flat.reshape((s,) + table.shape[1:]), 1, 0))

    def _matrices(self, values: dict):
        return tuple(np.asarray(m) for m in self.model(values).multiblade_matrices()[:6])

    def _interpolant(self, keys):
        """``(lo, hi, corner matrices (2**d, 6, N, N))`` or None if not exact."""
        if keys in self._corners:
            return self._corners[keys]
        dists = [self.uncertainty.parameters[k] for k in keys]
        lo = np.array([d.ppf(0.25) for d in dists])
        hi = np.array([d.ppf(0.75) for d in dists])
        table = None
        try:
            if len(keys) <= 10 and np.all(hi > lo):
                table = self._corner_table(keys, dists, lo, hi)
        except ModelError:              # a corner or probe is no model (S^2 > m I): per sample
            table = None
        out = None if table is None else (lo, hi, table)
        self._corners[keys] = out
        return out

    def _corner_table(self, keys, dists, lo, hi):
        """The corner matrices, or None where interpolating them is not exact."""
        table = np.array([self._matrices(dict(zip(keys, np.where(c, hi, lo))))
                          for c in itertools.product((0, 1), repeat=len(keys))])
        probes = [np.array([d.ppf(u) for d in dists]) for u in (0.1, 0.9)]
        probes[1][::2] = [d.ppf(0.05) for d in dists[::2]]    # a point off the diagonal
        for p in probes:
            direct = np.array(self._matrices(dict(zip(keys, p))))
            t = (p - lo) / (hi - lo)
            w = np.array([np.prod(np.where(c, t, 1.0 - t))
                          for c in itertools.product((0, 1), repeat=len(keys))])
            approx = np.tensordot(w, table, axes=1)
            scale = np.abs(direct).max(axis=(1, 2), keepdims=True) + 1e-300
            if not np.all(np.abs(approx - direct) <= 1e-9 * scale):
                return None
        return table

    def valid(self, values: dict, count: int | None = None) -> tuple[np.ndarray, list]:
        """``(ok (s,), messages)``: whether each sample's parameters make a valid model.

        The model's description (:class:`~groundres.io.helicopter.Helicopter` or
        :class:`~groundres.model.paper_form.PaperForm`) is rebuilt per sample: its checks
        (e.g. epsilon < 1) are what interpolation skips, and a helicopter's blades (S^2 <= m
        I); about 0.1 ms a sample. ``count``:
        the number of samples, which ``values`` cannot tell when no continuous parameter is
        uncertain (only the lag-damper failures).
        """
        keys = tuple(self.uncertainty.parameters)
        s = int(count) if count is not None else \
            int(np.size(next(iter(values.values())))) if values else 1
        ok = np.ones(s, dtype=bool)
        messages = [""] * s
        for i in range(s if keys else 0):
            try:
                p = dataclasses.replace(self.base.parameters, **self._changes(
                    {k: values[k][i] for k in keys}))
                if hasattr(p, "rotor"):   # a Helicopter: its parts' checks (S^2 <= m I)
                    p.rotor()
                    p.fuselage()
            except ModelError as exc:
                ok[i], messages[i] = False, f"ModelError: {exc}"
        return ok, messages
