"""What a sweep computes: a model, an analysis, a grid of the model's parameters, rotor speeds.

A sweep is a :class:`SweepSpec` (what to compute: the model, an analysis of
:mod:`groundres.studies.analyses`, the grid, the speeds in the model's unit) run by
:func:`groundres.studies.run.run_sweep` (how: serially or on Dask, in chunks,
resumable). The grid's names are the model's parameters (:func:`sweep_parameters`):
the numeric fields of the description it was built from (a
:class:`~groundres.io.helicopter.Helicopter`'s SI fields, the
:class:`~groundres.model.paper_form.PaperForm`'s groups) and a damper law's
parameters as ``damper.g``; a grid point is ``model.with_parameters(...)`` of its
values (:func:`apply_values`), one mechanism for every model. A point is computed by
:func:`compute_chunk`, which records its :class:`~groundres.status.Status` by name
(``"converged"``, ``"periodic"``, ``"failed"`` with the exception, ...): a sweep
survives a bad point. The result's layout and netCDF form:
:mod:`groundres.studies.netcdf`.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.damper_law import DamperLaw
from ..model.ground import PER_BLADE, GroundModel, as_model
from ..status import Status
from ..validation import check_distinct, check_speeds
from .analyses import get_analysis

__all__ = ["Layout", "SweepSpec", "make_spec", "sweep_parameters", "apply_values",
           "model_inputs", "fingerprint", "compute_chunk", "warm_up", "MAX_POINTS"]

#: Most points of one sweep: 10^7 points of an ``lco`` sweep hold ~5 GB of results.
MAX_POINTS = 10_000_000
#: grid models make_spec keeps for the computation (each a few kB)
_KEEP = 1024


def _number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def sweep_parameters(model: GroundModel) -> tuple[str, ...]:
    """Names a sweep grid (or an uncertainty) may change on ``model``.

    The numeric fields of ``model.parameters`` (not those a per-blade field set on it
    overrides) and, for a field holding a damper law, its numeric parameters as
    ``FIELD.PARAMETER`` (``damper.g``). ModelError for a model without parameters.
    """
    desc = model.parameters
    if desc is None:
        raise ModelError(f"model {model.name!r} was built from its parts (or changed since), "
                         f"so it has no parameters to sweep or sample: build it from a "
                         f"helicopter description or the paper's groups (a model file, "
                         f"Helicopter.build, GroundModel.from_paper)")
    # the fields that act on nothing here (a modal fuselage's physical ones, ...): varying
    # one changed nothing, and a study reported on it
    idle = desc.idle_fields() if hasattr(desc, "idle_fields") else frozenset()
    names = []
    for f in dataclasses.fields(desc):
        value = getattr(desc, f.name)
        if f.name in idle:
            continue
        if _number(value) and getattr(desc, PER_BLADE.get(f.name, ""), None) is None:
            names.append(f.name)
        elif isinstance(value, DamperLaw):
            names += [f"{f.name}.{k}" for k, v in value.to_dict().items() if _number(v)]
    return tuple(names)


def apply_values(model: GroundModel, values: dict) -> GroundModel:
    """``model.with_parameters`` of ``values`` (:func:`sweep_parameters` names)."""
    if not values:
        return model
    changes = {}
    for name, value in values.items():
        head, _, key = name.partition(".")
        if key:                                         # a damper law's parameter
            law = changes.get(head, getattr(model.parameters, head))
            changes[head] = dataclasses.replace(law, **{key: value})
        else:
            changes[name] = value
    return model.with_parameters(**changes)


def fingerprint(inputs: dict) -> str:
    """SHA-256 of ``inputs`` as JSON (keys sorted): a resumed study must have the same one;
    the model in them as :func:`model_inputs`."""
    return hashlib.sha256(json.dumps(inputs, sort_keys=True, default=repr).encode()).hexdigest()


def model_inputs(model: GroundModel) -> dict:
    """What defines ``model`` for a fingerprint: its description and assembled form."""
    desc = model.parameters
    return {"description": None if desc is None else
            {"type": type(desc).__name__} | desc.to_dict(), "assembled": model.to_dict()}


@dataclass(frozen=True)
class Layout:
    """The shape of a sweep's results: what a stored sweep needs to be read back.

    ``analysis`` (a name of :data:`groundres.studies.analyses.ANALYSES`); ``grid``, the
    swept parameters and their values, outermost first; ``speeds`` in the model's unit
    (rad/s, or omega~; empty for an analysis without speed); the model's ``units``
    (``"SI"`` or ``"scaled"``), ``name`` and ``source``; ``speed_scale``, p0 (model speed
    unit per omega~) when it is the same at every grid point (then the results carry an
    ``omega`` coordinate), else None.
    """

    analysis: str
    grid: tuple
    speeds: tuple
    units: str
    speed_scale: float | None
    name: str = "model"
    source: str = ""

    @property
    def uses_speed(self) -> bool:
        return get_analysis(self.analysis).uses_speed

    @property
    def grid_shape(self) -> tuple[int, ...]:
        return tuple(len(v) for _, v in self.grid)

    @property
    def shape(self) -> tuple[int, ...]:
        return self.grid_shape + ((len(self.speeds),) if self.uses_speed else ())

    @property
    def n_points(self) -> int:
        return math.prod(self.shape)

    @property
    def n_speeds(self) -> int:
        return len(self.speeds) if self.uses_speed else 1

    def grid_values(self, combo: int) -> dict:
        """Parameter values of grid combination ``combo`` (C order)."""
        idx = np.unravel_index(combo, self.grid_shape) if self.grid else ()
        return {name: values[i] for (name, values), i in zip(self.grid, idx)}

    def layout_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(Layout)}

    @classmethod
    def from_dict(cls, data: dict) -> "Layout":
        """Inverse of :meth:`layout_dict` (as stored in a manifest)."""
        return cls(**(data | {"grid": tuple((n, tuple(v)) for n, v in data["grid"]),
                              "speeds": tuple(data["speeds"])}))


@dataclass(frozen=True, eq=False)
class SweepSpec(Layout):
    """What a sweep computes: :class:`Layout` and the model whose parameters it sweeps."""

    model: GroundModel = field(default=None, repr=False)
    #: models built by make_spec, by combination (kept in this process: not pickled)
    _built: dict = field(default_factory=dict, repr=False, compare=False)

    def __getstate__(self):
        return self.__dict__ | {"_built": {}}

    def model_at(self, combo: int) -> GroundModel:
        """The model of grid combination ``combo``."""
        if combo not in self._built:
            return apply_values(self.model, self.grid_values(combo))
        return self._built[combo]

    def to_dict(self) -> dict:
        return {"layout": self.layout_dict(), "model": model_inputs(self.model)}

    @property
    def fingerprint(self) -> str:
        return fingerprint(self.to_dict())


def make_spec(model, analysis: str, speeds=None, grid=None) -> SweepSpec:
    """Build and check a :class:`SweepSpec`; every grid point's model is built now.

    Parameters
    ----------
    model : GroundModel (or PaperForm)
    analysis : str
        ``"linear"``, ``"lco"``, ``"junction"`` or ``"simulation"``.
    speeds : array_like, optional
        Rotor speeds in the model's unit, finite and > 0; default 200 over the model's
        ``speed_range``. Ignored by an analysis without speed.
    grid : dict or sequence of (name, values), optional
        Swept parameters (:func:`sweep_parameters`), outermost first.
    """
    model = as_model(model)
    spec_analysis = get_analysis(analysis)
    grid = _check_grid(model, grid)
    values = ()
    if spec_analysis.uses_speed:
        if speeds is None:
            if model.speed_range is None:
                raise ModelError(f"speeds must be given: model {model.name!r} has no "
                                 f"speed_range")
            speeds = np.linspace(*model.speed_range, 200)
        values = tuple(float(w) for w in check_speeds("speeds", speeds))
        check_distinct("speeds", values, speeds)
    layout = Layout(analysis, grid, values, model.units, None)
    if layout.n_points > MAX_POINTS:
        raise ModelError(f"a sweep holds at most {MAX_POINTS} points, got {layout.n_points}; "
                         f"split the grid into several sweeps (several outputs)")
    scales, built = set(), {}
    for combo in range(math.prod(layout.grid_shape)):
        at = f"grid point {layout.grid_values(combo)}: " if grid else ""
        try:
            point = apply_values(model, layout.grid_values(combo))
            spec_analysis.check(point)
        except (ModelError, TypeError) as exc:
            raise ModelError(f"{at}{exc}") from None
        scales.add(point.reference_frequency)
        if combo < _KEEP:
            built[combo] = point
    return SweepSpec(analysis, grid, values, model.units,
                     scales.pop() if len(scales) == 1 else None, model.name, model.source,
                     model=model, _built=built)


def _check_grid(model: GroundModel, grid) -> tuple:
    what = "grid must be a dict {parameter: values} or a sequence of (parameter, values) pairs"
    try:
        items = list(grid.items()) if isinstance(grid, dict) else \
            None if isinstance(grid, (str, bytes)) else list(grid or ())
    except TypeError:
        items = None
    if items is None or not all(isinstance(i, (tuple, list)) and len(i) == 2 for i in items):
        raise ModelError(f"{what}, got {grid!r}"[:200])
    allowed = sweep_parameters(model) if items else ()
    seen, out = set(), []
    for name, values in items:
        if name not in allowed:
            per_blade = PER_BLADE.get(name)
            if per_blade and getattr(model.parameters, per_blade, None) is not None:
                raise ModelError(f"grid parameter {name!r} is set blade by blade on "
                                 f"{model.name!r} ({per_blade} = "
                                 f"{list(getattr(model.parameters, per_blade))}), which one "
                                 f"value would overwrite; the parameters a grid can change "
                                 f"here: {list(allowed)}")
            raise ModelError(f"grid parameter must be one of {list(allowed)}, got {name!r}")
        if name in seen:
            raise ModelError(f"grid parameter {name!r} is given twice")
        seen.add(name)
        raw = np.atleast_1d(np.asarray(values, dtype=object)).ravel()
        try:
            arr = np.atleast_1d(np.asarray(values, dtype=float))
        except (TypeError, ValueError):
            arr = np.array([np.nan])
        if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)) or \
                any(isinstance(v, (bool, np.bool_, str, bytes)) for v in raw):
            raise ModelError(f"grid {name} must be a non-empty list of finite numbers, "
                             f"got {values!r}")
        check_distinct(f"grid {name}", arr.tolist(), values)
        if isinstance(getattr(model.parameters, name, None), int):
            if not np.all(arr == np.round(arr)):
                raise ModelError(f"grid {name} must be integers, got {values!r}")
            out.append((name, tuple(int(v) for v in arr)))
        else:
            out.append((name, tuple(float(v) for v in arr)))
    return tuple(out)


# -- computing ------------------------------------------------------------------

def chunk_bounds(layout: Layout, chunk: int, chunk_size: int) -> tuple[int, int]:
    """Flat point indices ``[start, stop)`` of chunk ``chunk``."""
    start = chunk * chunk_size
    return start, min(start + chunk_size, layout.n_points)


def iter_chunks(layout: Layout, chunk_size: int):
    """Chunk indices of the sweep, in order."""
    return range(math.ceil(layout.n_points / chunk_size))


def compute_chunk(spec: SweepSpec, chunk: int, chunk_size: int) -> dict:
    """Every point of one chunk, as flat arrays (pure: used serially and on Dask).

    Runs of points sharing a model go through the analysis's batch function when it
    has one; if the batch raises, its points are redone one by one so that only the
    bad ones fail, recorded as ``"failed"`` with the exception: the chunk completes.
    """
    analysis = get_analysis(spec.analysis)
    start, stop = chunk_bounds(spec, chunk, chunk_size)
    out = empty_arrays(analysis, stop - start)
    flat = np.arange(start, stop)
    combos = flat // spec.n_speeds
    for combo in np.unique(combos):
        rows = np.flatnonzero(combos == combo)
        _compute_run(spec, analysis, int(combo), rows, flat[rows] % spec.n_speeds, out)
    out["message"] = np.asarray(out["message"], dtype=str)
    return out


def _compute_run(spec, analysis, combo, rows, speed_idx, out) -> None:
    """Points ``rows`` of the chunk, all of grid combination ``combo``."""
    speeds = (np.asarray(spec.speeds)[speed_idx] if spec.uses_speed else
              np.full(len(rows), math.nan))
    try:
        model = spec.model_at(combo)
    except Exception as exc:  # noqa: BLE001 - recorded, the sweep goes on
        for j in rows:
            _fail(out, j, exc)
        return
    batch = analysis.batch if spec.uses_speed else None
    if batch is not None and len(rows) > 1:
        try:
            _store(analysis, out, rows, batch(model, speeds))
            return
        except Exception:  # noqa: BLE001 - redo point by point to isolate the bad ones
            pass
    for j, speed in zip(rows, speeds):
        try:
            _store(analysis, out, [j], batch(model, [speed]) if batch is not None else
                   {k: [v] for k, v in analysis.point(model, speed).items()})
        except Exception as exc:  # noqa: BLE001 - a sweep survives any bad point (habit 3)
            _fail(out, j, exc)


def _fail(out, j, exc) -> None:
    out["status"][j] = Status.FAILED.code
    out["message"][j] = f"{type(exc).__name__}: {exc}"[:500]


def empty_arrays(analysis, n: int, status: Status = Status.SUCCESS) -> dict:
    """The flat arrays of ``n`` points, filled; ``status`` by name."""
    out = {}
    for var in analysis.variables:
        shape = (n, analysis.n_solutions) if var.per_solution else (n,)
        out[var.name] = np.full(shape, var.fill, dtype=var.dtype)
    out["status"] = np.full(n, status.code, dtype="U20")
    out["message"] = [""] * n
    return out


def _store(analysis, out: dict, rows, columns: dict) -> None:
    """Points ``rows`` from ``columns``: a value per row (an array of rows, per-solution
    variables (rows, solutions)), ``status`` and ``message`` a list per row."""
    for var in analysis.variables:
        value = np.asarray(columns.get(var.name, [var.fill] * len(rows)), dtype=var.dtype)
        if var.per_solution:
            value = value.reshape(len(rows), -1)[:, :analysis.n_solutions]
            out[var.name][rows, :value.shape[1]] = value
        else:
            out[var.name][rows] = value
    count = columns.get("n_solutions", [0] * len(rows))
    for j, status, message, n in zip(rows, columns.get("status", [Status.SUCCESS] * len(rows)),
                                     columns.get("message", [""] * len(rows)), count):
        out["status"][j] = status.code
        if not status.success:
            out["message"][j] = str(message or status.message)[:500]
        elif n > analysis.n_solutions:
            out["message"][j] = f"{n} solutions, the first {analysis.n_solutions} kept"


def warm_up(spec: SweepSpec) -> float:
    """Run the first point once (compiles or loads cached kernels); returns seconds."""
    t0 = time.perf_counter()
    compute_chunk(spec, 0, 1)
    return time.perf_counter() - t0


def auto_chunk_size(spec: SweepSpec, workers: int, target_s: float = 0.5) -> int:
    """Points per chunk: about ``target_s`` seconds of work, yet >= 8 chunks per worker.

    A Dask task costs 2-6 ms (``benchmarks/bench_sweep.py``): 0.5 s chunks keep that
    near 1%; 8 chunks per worker even out unequal chunks. The work per point is the
    analysis's estimate for the model's method (no timing run: the same layout on
    every run of the same spec).
    """
    by_time = math.ceil(target_s / get_analysis(spec.analysis).cost_for(spec.model))
    by_balance = math.ceil(spec.n_points / (8 * max(workers, 1)))
    return max(1, min(by_time, by_balance))
