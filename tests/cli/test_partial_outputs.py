"""An output file interrupted while it is written: none left, or the old one whole.

Oracle: the command-line contract (README.md, ``groundres --help``): Ctrl-C ends a run
with exit status 130, one line, and no partial output file. ``simulate --time 200 --save
rec.csv`` interrupted while numpy wrote its 2.4 MB left the first 75 s of the record,
a file ``identify`` would read as a whole record. The writers of the command line's
files (``--save`` .csv and .nc records, ``--plot`` and ``figures`` PNGs, a fitted model
file) are made to raise KeyboardInterrupt half-way here, deterministically, in place of
the signal; the report and the netCDF stores already wrote through a temporary file.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from groundres.identify import records
from groundres.identify.records import Record, write_record


def _record() -> Record:
    t = np.linspace(0.0, 10.0, 2001)
    return Record(source="test", time=t, channels={"x": 1e-3 * np.sin(7.0 * t)},
                  rpm=np.full(t.size, 250.0))


def _interrupting(real):
    """``np.savetxt`` that writes the first half of its rows, then raises."""
    def write(target, table, *args, **kwargs):
        real(target, table[: len(table) // 2], *args, **kwargs)
        target.flush()
        raise KeyboardInterrupt
    return write


@pytest.mark.parametrize("suffix", [".csv", ".nc"])
def test_an_interrupted_record_leaves_no_file(tmp_path, monkeypatch, suffix):
    path = tmp_path / f"rec{suffix}"
    if suffix == ".csv":
        monkeypatch.setattr(records.np, "savetxt", _interrupting(np.savetxt))
    else:
        import xarray as xr

        def to_netcdf(self, target, *args, **kwargs):
            with open(target, "wb") as fh:
                fh.write(b"CDF\x01")           # the start of a netCDF file, no more
            raise KeyboardInterrupt

        monkeypatch.setattr(xr.Dataset, "to_netcdf", to_netcdf)
    with pytest.raises(KeyboardInterrupt):
        write_record(_record(), path)
    assert sorted(os.listdir(tmp_path)) == []


def test_an_interrupted_record_keeps_the_old_one(tmp_path, monkeypatch):
    path = tmp_path / "rec.csv"
    write_record(_record(), path)
    old = path.read_bytes()
    monkeypatch.setattr(records.np, "savetxt", _interrupting(np.savetxt))
    with pytest.raises(KeyboardInterrupt):
        write_record(_record(), path)
    assert path.read_bytes() == old and sorted(os.listdir(tmp_path)) == ["rec.csv"]


def test_an_interrupted_figure_leaves_no_file(tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.figure
    import matplotlib.pyplot as plt

    from groundres.cli._output import save_figure

    real = matplotlib.figure.Figure.savefig

    def savefig(self, target, *args, **kwargs):
        real(self, target, *args, **kwargs)
        raise KeyboardInterrupt

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    fig = plt.figure()
    with pytest.raises(KeyboardInterrupt):
        save_figure(fig, str(tmp_path / "plot.png"), dpi=30)
    assert sorted(os.listdir(tmp_path)) == []
    assert not plt.fignum_exists(fig.number)


def test_an_interrupted_model_file_leaves_no_file(tmp_path, monkeypatch):
    import builtins

    import groundres as gr
    from groundres.io.writer import save_model

    real_open = builtins.open

    class Half:
        def __init__(self, fh):
            self.fh = fh

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.fh.close()
            return False

        def write(self, text):
            self.fh.write(text[: len(text) // 2])
            self.fh.flush()
            raise KeyboardInterrupt

    def opening(file, mode="r", *args, **kwargs):
        fh = real_open(file, mode, *args, **kwargs)
        return Half(fh) if "w" in mode and str(tmp_path) in str(file) else fh

    monkeypatch.setattr(builtins, "open", opening)
    with pytest.raises(KeyboardInterrupt):
        save_model(gr.example("hammond1974"), tmp_path / "fitted.toml")
    monkeypatch.undo()
    assert sorted(os.listdir(tmp_path)) == []
