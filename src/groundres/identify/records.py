"""Measured records: what one is, and how it is read from and written to CSV and netCDF.

A :class:`Record` holds uniformly or not uniformly sampled signals in SI units (m, rad,
m/s^2, s) under the names of :mod:`groundres.identify.columns` (``x``, ``lag2``, ...),
with the rotor's azimuth, speed or once-per-revolution pulse when the record has them.

CSV: one header row naming each column with its unit (:mod:`~groundres.identify.columns`),
comma-separated numbers below, lines starting with ``#`` before the header are comments
(``# key = value`` lines are kept as metadata). netCDF (read and written with xarray):
one dimension ``time``, its coordinate ``time`` in s (or a variable ``time_s``), and one
variable per signal named like the CSV column (``x_m``) or by the signal with a
``units`` attribute (``x`` with ``units = "m"``).

Reading only parses; :func:`groundres.identify.checks.check_record` says what is wrong
with the data (NaN, gaps, clipping, ...).
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ModelError
from ..io.files import is_netcdf, replacing
from .columns import Column, column_name, parse_column

__all__ = ["Record", "read_record", "write_record", "add_noise", "write_simulation_record",
           "record_from_simulation", "simulated_record", "RECORD_SUFFIXES"]

#: file name endings read and written
RECORD_SUFFIXES = (".csv", ".nc")


@dataclass(frozen=True, eq=False)
class Record:
    """One measured (or simulated) record.

    Attributes
    ----------
    time : ndarray, shape (N,)
        Sample times, s.
    channels : dict
        Signal name (``"x"``, ``"y"``, ``"roll"``, ``"pitch"``, ``"ax"``, ``"ay"``,
        ``"lag1"`` ...) -> values in SI units (m, rad, m/s^2), each shape (N,).
    source : str
        The file (or a description), named in every message.
    columns : dict
        Signal name -> the column's name in the file (for messages).
    azimuth : ndarray or None
        Blade 1's azimuth, rad, as given (not yet unwrapped).
    rpm : ndarray or None
        Rotor speed, rpm.
    pulse : ndarray or None
        Once-per-revolution pulse train.
    metadata : dict
        ``# key = value`` comments of a CSV file, attributes of a netCDF file.
    warnings : tuple of str
    """

    time: np.ndarray = field(repr=False)
    channels: dict = field(repr=False)
    source: str = "record"
    columns: dict = field(default_factory=dict, repr=False)
    azimuth: np.ndarray | None = field(default=None, repr=False)
    rpm: np.ndarray | None = field(default=None, repr=False)
    pulse: np.ndarray | None = field(default=None, repr=False)
    metadata: dict = field(default_factory=dict)
    warnings: tuple = ()

    def __post_init__(self):
        # the shapes every analysis assumes, checked where the record is made (channels=5
        # and time='abc' reached a TypeError inside identify_modes; a channel shorter
        # than the time was read as a record of its own length)
        if not isinstance(self.source, str):
            raise ModelError(f"source must be a string, got {self.source!r}"[:200])
        time = _samples("time", self.time, self.source)
        if not isinstance(self.channels, dict):
            raise ModelError(f"{self.source}: channels must be a dict signal -> values, got "
                             f"{type(self.channels).__name__} {self.channels!r}"[:200])
        channels = {}
        for name, values in self.channels.items():
            channels[name] = _samples(f"channel {name!r}", values, self.source)
            if channels[name].size != time.size:
                raise ModelError(f"{self.source}: channel {name!r} has "
                                 f"{channels[name].size} samples, the time {time.size}")
        object.__setattr__(self, "time", time)
        object.__setattr__(self, "channels", channels)

    @property
    def n_samples(self) -> int:
        return int(self.time.size)

    @property
    def duration(self) -> float:
        """Last minus first sample time, s."""
        return float(self.time[-1] - self.time[0]) if self.time.size > 1 else 0.0

    @property
    def dt(self) -> float:
        """Median sample interval, s."""
        return float(np.median(np.diff(self.time))) if self.time.size > 1 else math.nan

    @property
    def sample_rate(self) -> float:
        """1 / dt, Hz."""
        return 1.0 / self.dt

    @property
    def lag_names(self) -> tuple:
        """The blade lag signals, ``lag1 .. lagN`` in blade order."""
        return tuple(sorted((k for k in self.channels if k.startswith("lag")),
                            key=lambda k: int(k[3:])))

    @property
    def fixed_names(self) -> tuple:
        """The fixed-frame signals, in column order."""
        return tuple(k for k in self.channels if not k.startswith("lag"))

    def column(self, signal: str) -> str:
        """The column's name in the file (``x`` -> ``x_m``)."""
        return self.columns.get(signal, signal)

    def with_warning(self, text: str) -> "Record":
        return replace(self, warnings=self.warnings + (text,))

    def select(self, index) -> "Record":
        """The samples ``index`` (a slice or boolean/integer array) of every signal."""
        def cut(a):
            return None if a is None else np.asarray(a)[index]
        return replace(self, time=self.time[index],
                       channels={k: v[index] for k, v in self.channels.items()},
                       azimuth=cut(self.azimuth), rpm=cut(self.rpm), pulse=cut(self.pulse))

    def without(self, signals) -> "Record":
        """The record without the signals ``signals``."""
        drop = set(signals)
        return replace(self, channels={k: v for k, v in self.channels.items()
                                       if k not in drop})


def _samples(name: str, values, source: str) -> np.ndarray:
    """``values`` as a 1-D float array (NaN kept: :func:`~groundres.identify.checks.check_record`
    says where values are missing); ModelError naming ``name`` otherwise."""
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.ndim != 1 or isinstance(values, (str, bytes)):
        raise ModelError(f"{source}: {name} must be a 1-D sequence of numbers, got "
                         f"{values!r}"[:200])
    return arr


#: the largest record read (a 60 s record of 20 channels at 10 kHz is ~200 MB of CSV)
MAX_RECORD_BYTES = 512 * 2 ** 20


def _check_path(path) -> str:
    import stat

    from ..io.files import kind_of

    path = str(path)
    if not path.lower().endswith(RECORD_SUFFIXES):
        raise ModelError(f"{path or repr(path)}: a record must be a .csv or .nc file")
    try:
        info = os.stat(path)
    except FileNotFoundError:
        parts = path.split(",")
        hint = "; several records are separated by spaces, not commas" if len(parts) > 1 \
            and all(os.path.isfile(p.strip()) for p in parts if p.strip()) else ""
        raise ModelError(f"{path}: record file not found{hint}") from None
    except OSError as exc:
        raise ModelError(f"{path}: cannot read the record: {exc.strerror}") from None
    if stat.S_ISDIR(info.st_mode):
        raise ModelError(f"{path}: is a folder, not a record file")
    if not stat.S_ISREG(info.st_mode):
        raise ModelError(f"{path}: is {kind_of(info.st_mode)}, not a record file (only "
                         f"regular files are read)")
    if info.st_size > MAX_RECORD_BYTES:
        raise ModelError(f"{path}: the record is {info.st_size} bytes, more than the "
                         f"{MAX_RECORD_BYTES} read")
    return path


def read_record(path) -> Record:
    """Read a CSV or netCDF record (module docstring); ModelError names the file and the
    column (and line) of whatever cannot be read."""
    path = _check_path(path)
    if path.lower().endswith(".nc"):
        return _read_netcdf(path)
    return _read_csv(path)


def _delimiter(text: str) -> str:
    """The field separator: a comma, or the semicolon or tab of a header row that has no
    comma (a spreadsheet's export in a locale whose decimal mark is the comma)."""
    for line in text.splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            if "," in line:
                return ","
            return ";" if ";" in line else "\t" if "\t" in line else ","
    return ","


def _read_csv(path: str) -> Record:
    meta, lines = {}, []
    from ..io.files import read_regular_text

    text = read_regular_text(path, what="record file", kind="CSV", max_bytes=MAX_RECORD_BYTES)
    delimiter = _delimiter(text)
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=delimiter)
    try:
        rows = list(enumerate(reader, start=1))
    except csv.Error as exc:       # a field over csv's limit (131072 characters), a NUL
        raise ModelError(f"{path}: line {reader.line_num}: not a CSV record ({exc})") from None
    header = None
    for number, row in rows:
        if not row or not "".join(row).strip():
            continue
        if row[0].lstrip().startswith("#"):
            key, sep, value = delimiter.join(row).lstrip()[1:].partition("=")
            if sep and header is None:
                meta[key.strip()] = value.strip()
            continue
        if header is None:
            header = (number, [c.strip() for c in row])
        else:
            lines.append((number, row))
    if header is None:
        raise ModelError(f"{path}: no header row (the first line that is not a # comment "
                         f"names the columns)")
    hline, names = header
    cols = [parse_column(n, source=path) for n in names]
    _no_duplicates(path, cols)
    data = np.full((len(lines), len(cols)), np.nan)
    for i, (number, row) in enumerate(lines):
        if len(row) != len(cols):
            raise ModelError(f"{path}: line {number}: {len(row)} fields, the header (line "
                             f"{hline}) names {len(cols)} columns")
        for j, cell in enumerate(row):
            text = cell.strip()
            if not text:
                continue                    # a missing value: NaN, reported by the checks
            try:
                data[i, j] = float(text)
            except ValueError:
                comma = " (a decimal comma? write numbers with a point)" if \
                    "," in text else ""
                raise ModelError(f"{path}: column {cols[j].name!r}, line {number}: not a "
                                 f"number: {text!r}{comma}") from None
    return _assemble(path, cols, data, meta, [n for n, _ in lines])


def _no_duplicates(path, cols) -> None:
    seen = {}
    for c in cols:
        if c.signal is None:
            continue
        if c.signal in seen:
            raise ModelError(f"{path}: columns {seen[c.signal]!r} and {c.name!r} are the same "
                             f"signal; keep one")
        seen[c.signal] = c.name


def _assemble(path, cols: list, data: np.ndarray, meta: dict, line_numbers=None) -> Record:
    signals = {c.signal: j for j, c in enumerate(cols) if c.signal is not None}
    if "time" not in signals:
        raise ModelError(f"{path}: no time_s column")
    warnings = tuple(f"{path}: column {c.name!r} is not a signal groundres knows: ignored"
                     for c in cols if c.signal is None)
    def get(signal):
        j = signals.get(signal)
        return None if j is None else data[:, j] * cols[j].factor

    channels, columns = {}, {}
    for c in cols:
        if c.signal in (None, "time", "azimuth", "rpm", "rotor_rad_s", "once_per_rev"):
            continue
        channels[c.signal] = data[:, signals[c.signal]] * c.factor
        columns[c.signal] = c.name
    for s in ("time", "azimuth", "rpm", "rotor_rad_s", "once_per_rev"):
        if s in signals:
            columns[s] = cols[signals[s]].name
    rpm = get("rpm")
    if rpm is None and "rotor_rad_s" in signals:
        rpm = get("rotor_rad_s") * 60.0 / (2.0 * math.pi)
        columns["rpm"] = columns["rotor_rad_s"]
    if line_numbers is not None:
        meta = dict(meta) | {"_lines": np.asarray(line_numbers)}
    return Record(time=get("time"), channels=channels, source=path, columns=columns,
                  azimuth=get("azimuth"), rpm=rpm, pulse=get("once_per_rev"),
                  metadata=meta, warnings=warnings)


def _read_netcdf(path: str) -> Record:
    import xarray as xr

    if not is_netcdf(path):
        raise ModelError(f"{path}: not a netCDF file (it does not start as one does); a "
                         f"record is a CSV file or a netCDF file")
    try:
        ds = xr.open_dataset(path, decode_times=False)
    except Exception as exc:            # netCDF4/h5 raise many types for a bad file
        raise ModelError(f"{path}: not a readable netCDF file: {exc}") from None
    with ds:
        names, arrays = [], []
        time = None
        for name in list(ds.coords) + list(ds.data_vars):
            var = ds[name]
            if var.ndim != 1:
                continue
            col = _netcdf_column(path, name, var)
            if col is None:
                continue
            if col.signal == "time":
                time = (col, np.asarray(var.values, dtype=float))
                continue
            if col.name in names:
                continue
            names.append(col)
            arrays.append(np.asarray(var.values, dtype=float))
        meta = {k: str(v) for k, v in ds.attrs.items()}
    if time is None:
        raise ModelError(f"{path}: no time coordinate (time in s, or a variable time_s)")
    cols = [time[0]] + names
    bad = [c.name for c, a in zip(names, arrays) if a.size != time[1].size]
    if bad:
        raise ModelError(f"{path}: variable {bad[0]!r} is not along the time dimension")
    data = np.column_stack([time[1]] + arrays) if arrays else time[1][:, None]
    _no_duplicates(path, cols)
    return _assemble(path, cols, data, meta)


def _netcdf_column(path, name, var) -> Column | None:
    units = str(var.attrs.get("units", "")).strip()
    if name == "time" and units in ("s", "seconds", "second"):
        return Column("time", "time", "s", 1.0)
    try:
        return parse_column(name, source=path)
    except ModelError:
        if units:
            unit = {"m/s2": "m_s2", "m/s^2": "m_s2", "m s-2": "m_s2", "degrees": "deg",
                    "degree": "deg", "radians": "rad", "seconds": "s"}.get(units, units)
            return parse_column(f"{name}_{unit}" if name not in ("rpm",) else name,
                                source=path)
        raise


def _signal_order(rec: Record) -> list:
    fixed = [k for k in ("x", "y", "roll", "pitch", "ax", "ay") if k in rec.channels]
    return fixed + list(rec.lag_names)


def _table(rec: Record):
    names = ["time_s"]
    cols = [rec.time]
    for s in _signal_order(rec):
        names.append(column_name(s))
        cols.append(np.degrees(rec.channels[s]) if names[-1].endswith("_deg")
                    else rec.channels[s])
    if rec.azimuth is not None:
        names.append("azimuth_deg")
        cols.append(np.mod(np.degrees(rec.azimuth), 360.0))
    if rec.rpm is not None:
        names.append("rpm")
        cols.append(rec.rpm)
    if rec.pulse is not None:
        names.append("once_per_rev")
        cols.append(rec.pulse)
    return names, np.column_stack(cols)


def write_record(rec: Record, path) -> str:
    """Write ``rec`` as CSV or netCDF (by the suffix; module docstring); returns the path."""
    path = str(path)
    names, table = _table(rec)
    meta = {k: v for k, v in rec.metadata.items() if not k.startswith("_")}
    if path.lower().endswith(".nc"):
        import xarray as xr

        data = {}
        for name, col in zip(names[1:], table[:, 1:].T):
            unit = name.rsplit("_", 1)[-1] if "_" in name else name
            unit = {"s2": "m/s2"}.get(unit, unit)
            data[name] = ("time", col, {"units": unit})
        ds = xr.Dataset(data, coords={"time": ("time", table[:, 0], {"units": "s"})},
                        attrs={str(k): str(v) for k, v in meta.items()})
        with replacing(path) as tmp:
            ds.to_netcdf(tmp)
        return path
    if not path.lower().endswith(".csv"):
        raise ModelError(f"{path}: a record must be written as .csv or .nc")
    with replacing(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
        fh.write("# groundres record\n")
        for key, value in meta.items():
            fh.write(f"# {key} = {value}\n")
        fh.write(",".join(names) + "\n")
        np.savetxt(fh, table, delimiter=",", fmt="%.10g")
    return path


def add_noise(rec: Record, snr_db: float, *, seed=None) -> Record:
    """``rec`` with white Gaussian noise added to every channel (not the time, azimuth,
    speed or pulse) at the signal-to-noise ratio ``snr_db``: noise standard deviation
    ``rms(channel - mean) / 10^(snr_db / 20)``."""
    rng = np.random.default_rng(seed)
    factor = 10.0 ** (-float(snr_db) / 20.0)
    noisy = {}
    for k, v in rec.channels.items():
        rms = float(np.std(v))
        noisy[k] = v + rng.standard_normal(v.size) * rms * factor
    meta = dict(rec.metadata) | {"noise_snr_db": f"{float(snr_db):g}"}
    return replace(rec, channels=noisy, metadata=meta)


def write_simulation_record(path, simulation, noise_snr_db=None, seed=None, *,
                            duration=None) -> str:
    """Write a :class:`~groundres.timedomain.simulate.Simulation` as a record.

    The fuselage coordinates named x, y, roll, pitch, the hub accelerations ``ax``,
    ``ay``, every blade's lag angle, blade 1's azimuth and the rotor speed, at the
    simulation's own samples up to ``duration`` (s; default all), with white noise at
    ``noise_snr_db`` (dB, each channel) if given. Returns the path.
    """
    rec = record_from_simulation(simulation, duration=duration, source=str(path))
    if noise_snr_db is not None:
        rec = add_noise(rec, noise_snr_db, seed=seed)
    return write_record(rec, path)


def record_from_simulation(simulation, *, duration=None, source: str = "simulation") -> Record:
    """The record a rig would give of a simulation (no noise).

    Its signals are those of :func:`groundres.identify.model_link.simulation_signals`.
    """
    from .model_link import simulation_signals

    return Record(source=source, **simulation_signals(simulation, duration=duration))


def simulated_record(model, speed: float, *, init, duration: float, sample_rate=None,
                     noise_snr_db=None, seed=None, channels=None,
                     kinematics: str = "linear") -> Record:
    """A record of ``model`` released from ``init`` at rotor ``speed`` (rad/s for SI).

    ``duration`` s long, resampled to ``sample_rate`` Hz (cubic spline; default the
    simulation's own samples), keeping only ``channels`` (signal names, default all), with
    white noise at ``noise_snr_db`` dB in each channel (:func:`add_noise`).
    """
    from scipy.interpolate import CubicSpline

    from .model_link import simulate_motion

    sim = simulate_motion(model, speed, init=init, duration=duration, kinematics=kinematics)
    rec = record_from_simulation(sim, duration=duration)
    if sample_rate is not None:
        grid = np.arange(0.0, rec.time[-1] + 1e-12, 1.0 / float(sample_rate))
        spl = {k: CubicSpline(rec.time, v)(grid) for k, v in rec.channels.items()}
        rec = replace(rec, time=grid, channels=spl, azimuth=float(speed) * grid,
                      rpm=np.full(grid.size, rec.rpm[0]))
    if channels is not None:
        rec = rec.without([k for k in rec.channels if k not in set(channels)])
    if noise_snr_db is not None:
        rec = add_noise(rec, noise_snr_db, seed=seed)
    return rec
