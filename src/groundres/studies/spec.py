"""Parameter sweeps: any model parameters times rotor speed, to xarray/netCDF.

A sweep is a :class:`SweepSpec` (what to compute: the base model, the analysis
of :mod:`groundres.studies.analyses`, the grid, the speeds) run by
:func:`run_sweep` (how: serially or on Dask, in chunks, resumable). The result
is an :class:`xarray.Dataset` with one dimension per swept parameter (in the
order given), then ``omega`` (unless the analysis does not depend on the rotor
speed), then ``solution`` for per-solution variables (limit cycles); a
``status`` variable (0 ok, 1 failed with an exception, 2 the solver reported no
success, -1 not computed) and a ``message`` with the reason; the inputs and the
package version as attributes.

With an output file the completed chunks are stored as they finish
(:mod:`groundres.studies.store`) and a rerun with the same output and inputs
computes only the missing chunks.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import time
from dataclasses import dataclass

import numpy as np

from ..version import __version__
from ..errors import ModelError
from ..model.examples import Example
from ..model.helicopter import Helicopter
from ..model.paper_form import PaperForm
from ..model.units import rad_s_to_rpm
from .analyses import get_analysis

__all__ = ["SweepSpec", "PointModel", "make_spec", "compute_chunk", "warm_up", "STATUS",
           "model_parameters"]

#: status codes of a sweep point and their meaning.
STATUS = {0: "ok", 1: "failed", 2: "unsuccessful", -1: "not computed"}
_ROTOR_PARAMS = ("epsilon", "nu0", "n0", "nb", "pb0", "kappa", "n_blades")
_HELI_PARAMS = tuple(f.name for f in dataclasses.fields(Helicopter)
                     if f.name not in ("lag_dampers", "roll", "pitch", "modes"))


def model_parameters(example: Example) -> list[str]:
    """Names a sweep grid may use for ``example``.

    The nondimensional groups and the damper law's parameters as ``damper.NAME``
    (for a model with the paper's x-only form) and, for a dimensional example, the
    scalar :class:`~groundres.model.Helicopter` fields (SI units).
    """
    names = []
    if example.model is not None:
        names += list(_ROTOR_PARAMS)
        names += [f"damper.{k}" for k in example.model.damper.to_dict() if k != "law"]
    if example.helicopter is not None:
        names += list(_HELI_PARAMS)
    return names


@dataclass(frozen=True)
class SweepSpec:
    """What a sweep computes.

    Attributes
    ----------
    example : Example
        The base model (and helicopter, if dimensional).
    analysis : str
        A name of :data:`groundres.studies.analyses.ANALYSES`.
    grid : tuple of (str, tuple of float)
        Swept parameters and their values, outermost first.
    omega : tuple of float
        Nondimensional rotor speeds (empty for an analysis without omega).
    """

    example: Example
    analysis: str
    grid: tuple
    omega: tuple

    @property
    def uses_omega(self) -> bool:
        return get_analysis(self.analysis).uses_omega

    @property
    def grid_shape(self) -> tuple[int, ...]:
        return tuple(len(v) for _, v in self.grid)

    @property
    def shape(self) -> tuple[int, ...]:
        return self.grid_shape + ((len(self.omega),) if self.uses_omega else ())

    @property
    def n_points(self) -> int:
        return math.prod(self.shape)

    @property
    def n_speeds(self) -> int:
        return len(self.omega) if self.uses_omega else 1

    def grid_values(self, combo: int) -> dict:
        """Parameter values of grid combination ``combo`` (C order)."""
        idx = np.unravel_index(combo, self.grid_shape) if self.grid else ()
        return {name: values[i] for (name, values), i in zip(self.grid, idx)}

    def model(self, combo: int) -> "PointModel":
        """The validated model of grid combination ``combo``."""
        return apply_parameters(self.example, self.grid_values(combo))

    def to_dict(self) -> dict:
        heli, paper = self.example.helicopter, self.example.model
        return {"analysis": self.analysis,
                "model": None if paper is None else paper.to_dict(),
                "helicopter": None if heli is None else heli.to_dict(),
                "example": self.example.name,
                "grid": [[name, list(values)] for name, values in self.grid],
                "omega": list(self.omega)}

    @property
    def fingerprint(self) -> str:
        """SHA-256 of the inputs: a resumed sweep must have the same one."""
        text = json.dumps(self.to_dict(), sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()


@dataclass(frozen=True, eq=False)
class PointModel:
    """The model of one grid point: its general form, and the paper's when it exists.

    ``rotorcraft`` is the paper's nondimensional PaperForm (None when the fuselage
    is not x-only); ``ground`` the general model; ``helicopter`` the SI data (None
    for a nondimensional example). Speeds of a sweep are omega~ = Omega/p0;
    :meth:`ground_speed` converts them to the general model's unit.
    """

    rotorcraft: PaperForm | None
    ground: object
    helicopter: Helicopter | None

    def ground_speed(self, omega_tilde):
        if self.ground.units == "SI":
            return self.helicopter.omega_rad_s(omega_tilde)
        return np.asarray(omega_tilde, dtype=float)

    def require_rotorcraft(self, what: str) -> PaperForm:
        if self.rotorcraft is None:
            raise ModelError(f"{what} needs the paper's x-only fuselage; this model moves in "
                             f"more than x")
        return self.rotorcraft


def apply_parameters(example: Example, values: dict) -> PointModel:
    """``example`` with the swept ``values`` applied (helicopter fields first)."""
    heli = example.helicopter
    heli_changes = {k: v for k, v in values.items() if heli is not None and k in _HELI_PARAMS}
    model = example.model
    if heli_changes:        # n_blades of a helicopter changes its epsilon too
        heli = dataclasses.replace(heli, **_ints(heli_changes))
        model = (dataclasses.replace(heli.to_rotorcraft(), damper=model.damper)
                 if heli.is_paper_form else None)
    rotor = {k: v for k, v in values.items() if k in _ROTOR_PARAMS and k not in heli_changes}
    damper = {k[7:]: v for k, v in values.items() if k.startswith("damper.")}
    if (rotor or damper) and model is None:
        raise ModelError(f"grid parameters {sorted(rotor) + sorted(damper)} are groups of the "
                         f"paper's x-only model; {example.name!r} is general: sweep its "
                         f"helicopter fields instead ({', '.join(_HELI_PARAMS)})")
    if damper:
        rotor["damper"] = dataclasses.replace(model.damper, **damper)
    if "n_blades" in rotor and model.blade_damping is not None:
        rotor["blade_damping"] = None
    if rotor:
        model = dataclasses.replace(model, **_ints(rotor))
    if heli is not None and not rotor:
        ground = heli.to_ground(example.name) if (heli_changes or example.general is None) \
            else example.ground
    elif heli is not None:
        ground = _with_dampings(heli.to_ground(example.name), heli, model)
    else:
        from ..model.ground import from_rotorcraft

        ground = GroundModel.from_paper(model)
    return PointModel(rotorcraft=model, ground=ground, helicopter=heli if (
        heli is not None and not any(k in rotor for k in ("epsilon", "nu0", "pb0", "kappa",
                                                           "n_blades"))) else None)


def _with_dampings(ground, heli, model):
    """The SI model with the paper model's dampings (n0~, nb~ per blade): damping sweeps."""
    from ..model.components import Fuselage

    rotor = ground.rotor
    for k, nb in enumerate(model.blade_dampings):
        rotor = rotor.with_blade(k, lag_damper=heli.lag_damper_for(nb))
    fus = ground.fuselage
    damping = fus.damping.copy()
    damping[0, 0] = 2.0 * model.n0 * heli.total_mass * heli.p0
    fus = Fuselage(mass=fus.mass, damping=damping, stiffness=fus.stiffness, hub=fus.hub,
                   names=fus.names)
    return ground.with_rotor(rotor).with_fuselage(fus)


def _ints(changes: dict) -> dict:
    return {k: (int(v) if k == "n_blades" else v) for k, v in changes.items()}


def make_spec(example: Example, analysis: str, omega=None, grid=None) -> SweepSpec:
    """Build and check a :class:`SweepSpec`; every grid model is validated now.

    Parameters
    ----------
    example : Example or PaperForm
        The base model.
    analysis : str
        Analysis name (``"linear"``, ``"lco"``, ``"junction"``, ``"simulation"``).
    omega : array_like, optional
        Nondimensional speeds, finite and > 0; default 200 speeds over the
        example's range. Ignored by analyses without omega.
    grid : dict or sequence of (name, values), optional
        Swept parameters (see :func:`model_parameters`), outermost first.
    """
    if isinstance(example, PaperForm):
        example = Example(name="model", model=example, omega_range=(0.5, 8.0), source="user")
    spec_analysis = get_analysis(analysis)
    grid = _check_grid(example, grid)
    speeds = ()
    if spec_analysis.uses_omega:
        from ..validation import check_speeds
        if omega is None:
            omega = np.linspace(*example.omega_range, 200)
        speeds = tuple(float(w) for w in check_speeds("omega", omega))
    spec = SweepSpec(example=example, analysis=analysis, grid=grid, omega=speeds)
    for combo in range(math.prod(spec.grid_shape)):
        try:
            point = spec.model(combo)
        except (ModelError, TypeError) as exc:
            raise ModelError(f"grid point {spec.grid_values(combo)}: {exc}") from None
        if spec_analysis.paper_only and point.rotorcraft is None:
            at = f" at grid point {spec.grid_values(combo)}" if spec.grid else ""
            raise ModelError(
                f"analysis {analysis!r} needs the paper's form of the model (x-only "
                f"fuselage, identical blades); {example.name}{at} is not: sweep it with "
                f"--analysis linear, equivalent (its limit cycles) or motion (its "
                f"simulated steady state)")
    return spec


def _check_grid(example: Example, grid) -> tuple:
    items = list(grid.items()) if isinstance(grid, dict) else list(grid or ())
    allowed = model_parameters(example)
    seen = set()
    out = []
    for name, values in items:
        if name not in allowed:
            raise ModelError(f"grid parameter must be one of {allowed}, got {name!r}")
        if name in seen:
            raise ModelError(f"grid parameter {name!r} is given twice")
        seen.add(name)
        arr = np.atleast_1d(np.asarray(values, dtype=float))
        if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)):
            raise ModelError(f"grid {name} must be a non-empty list of finite numbers, "
                             f"got {values!r}")
        out.append((name, tuple(float(v) for v in arr)))
    return tuple(out)


# -- computing ------------------------------------------------------------------

def chunk_bounds(spec: SweepSpec, chunk: int, chunk_size: int) -> tuple[int, int]:
    """Flat point indices ``[start, stop)`` of chunk ``chunk``."""
    start = chunk * chunk_size
    return start, min(start + chunk_size, spec.n_points)


def compute_chunk(spec: SweepSpec, chunk: int, chunk_size: int) -> dict:
    """Every point of one chunk, as flat arrays (pure: used serially and on Dask).

    Runs of points sharing a model go through the analysis's vectorised batch
    function when it has one; if the batch raises, its points are redone one by
    one so that only the bad ones fail. A point whose analysis raises is
    recorded with status 1 and the exception as its message; the chunk always
    completes.
    """
    analysis = get_analysis(spec.analysis)
    start, stop = chunk_bounds(spec, chunk, chunk_size)
    out = _empty(analysis, stop - start)
    flat = np.arange(start, stop)
    combos = flat // spec.n_speeds
    for combo in np.unique(combos):
        rows = np.flatnonzero(combos == combo)
        _compute_run(spec, analysis, int(combo), rows, flat[rows] % spec.n_speeds, out)
    out["message"] = np.asarray(out["message"], dtype=str)
    return out


def _compute_run(spec, analysis, combo, rows, speed_idx, out) -> None:
    """Points ``rows`` of the chunk, all of grid combination ``combo``."""
    omegas = np.array([spec.omega[k] if spec.uses_omega else math.nan for k in speed_idx])
    try:
        model = spec.model(combo)
    except Exception as exc:  # noqa: BLE001 - recorded, the sweep goes on
        for j in rows:
            _fail(out, j, exc)
        return
    if analysis.batch is not None and spec.uses_omega:
        try:
            for j, values in zip(rows, analysis.batch(model, omegas)):
                _store(analysis, out, j, values)
            return
        except Exception:  # noqa: BLE001 - redo point by point to isolate the bad ones
            pass
    for j, omega in zip(rows, omegas):
        try:
            values = analysis.point(model, omega)
        except Exception as exc:  # noqa: BLE001 - a sweep survives any bad point (habit 3)
            _fail(out, j, exc)
            continue
        _store(analysis, out, j, values)


def _fail(out, j, exc) -> None:
    out["status"][j] = 1
    out["message"][j] = f"{type(exc).__name__}: {exc}"[:500]


def _empty(analysis, n: int) -> dict:
    out = {}
    for var in analysis.variables:
        shape = (n, analysis.n_solutions) if var.per_solution else (n,)
        out[var.name] = np.full(shape, var.fill, dtype=var.dtype)
    out["status"] = np.zeros(n, dtype="int8")
    out["message"] = [""] * n
    return out


def _store(analysis, out: dict, j: int, values: dict) -> None:
    for var in analysis.variables:
        value = values.get(var.name, var.fill)
        if var.per_solution:
            seq = list(value)[: analysis.n_solutions]
            out[var.name][j, : len(seq)] = seq
        else:
            out[var.name][j] = value
    if not values.get("success", True):
        out["status"][j] = 2
        out["message"][j] = str(values.get("message", ""))[:500]
    elif "n_solutions" in values and values["n_solutions"] > analysis.n_solutions:
        out["message"][j] = (f"{values['n_solutions']} solutions, the first "
                             f"{analysis.n_solutions} kept")


def warm_up(spec: SweepSpec) -> float:
    """Run the first point once (compiles or loads cached kernels); returns seconds."""
    t0 = time.perf_counter()
    compute_chunk(spec, 0, 1)
    return time.perf_counter() - t0


def auto_chunk_size(spec: SweepSpec, workers: int, target_s: float = 0.5) -> int:
    """Points per chunk: about ``target_s`` seconds of work, yet >= 8 chunks per worker.

    A Dask task costs 2-6 ms here (measured by ``benchmarks/bench_sweep.py``);
    0.5 s chunks keep that near 1%, and 8 chunks per worker even out chunks of
    unequal cost. The work per point is the analysis's ``cost`` estimate (no
    timing run, so the layout is the same on every run of the same spec).
    """
    by_time = math.ceil(target_s / get_analysis(spec.analysis).cost)
    by_balance = math.ceil(spec.n_points / (8 * max(workers, 1)))
    return max(1, min(by_time, by_balance))


def assemble(spec: SweepSpec, chunk_size: int, chunks: dict):
    """The labelled Dataset from ``{chunk: arrays}``; missing chunks are status -1."""
    import xarray as xr

    analysis = get_analysis(spec.analysis)
    full = _empty(analysis, spec.n_points)
    full["status"][:] = -1
    full["message"] = np.full(spec.n_points, "not computed", dtype=object)
    for chunk, arrays in chunks.items():
        start, stop = chunk_bounds(spec, chunk, chunk_size)
        for name, arr in arrays.items():
            full[name][start:stop] = arr
    dims = tuple(name for name, _ in spec.grid) + (("omega",) if spec.uses_omega else ())
    coords = {name: list(values) for name, values in spec.grid}
    if spec.uses_omega:
        coords["omega"] = list(spec.omega)
    if analysis.n_solutions:
        coords["solution"] = np.arange(analysis.n_solutions)
    data = {}
    for var in analysis.variables:
        extra = ("solution",) if var.per_solution else ()
        shape = spec.shape + ((analysis.n_solutions,) if var.per_solution else ())
        attrs = {"units": var.units, "long_name": var.long_name}
        data[var.name] = (dims + extra, full[var.name].reshape(shape), attrs)
    data["status"] = (dims, full["status"].reshape(spec.shape),
                      {"flag_values": list(STATUS), "flag_meanings": " ".join(
                          s.replace(" ", "_") for s in STATUS.values())})
    data["message"] = (dims, full["message"].astype(object).reshape(spec.shape))
    ds = xr.Dataset(data, coords=coords, attrs=_attrs(spec, chunk_size))
    return _add_rpm(ds, spec)


def _attrs(spec: SweepSpec, chunk_size: int) -> dict:
    return {"title": f"groundres {spec.analysis} sweep", "groundres_version": __version__,
            "analysis": spec.analysis, "example": spec.example.name,
            "source": spec.example.source, "inputs": json.dumps(spec.to_dict(), default=repr),
            "fingerprint": spec.fingerprint, "chunk_size": int(chunk_size),
            "status_codes": json.dumps(STATUS)}


def _add_rpm(ds, spec: SweepSpec):
    """Rotor speed in rpm along omega when the helicopter's p0 is not swept."""
    heli = spec.example.helicopter
    if heli is None or not spec.uses_omega or any(n in _HELI_PARAMS for n, _ in spec.grid):
        return ds
    rpm = rad_s_to_rpm(heli.omega_rad_s(np.asarray(spec.omega)))
    return ds.assign_coords(rpm=("omega", rpm, {"units": "rev/min"}))


def iter_chunks(spec: SweepSpec, chunk_size: int):
    """Chunk indices of the sweep, in order."""
    return range(math.ceil(spec.n_points / chunk_size))

