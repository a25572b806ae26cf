"""A file that is not netCDF, given where a netCDF file is read or resumed from Python.

Before, ``sweep(out=...)``, ``load_sweep`` and ``read_record`` passed xarray's message on: it
tells the user to install IO backends (netcdf4 and scipy are installed; the file is simply
not netCDF). Property: one ModelError naming the file and saying it is not netCDF, with none
of xarray's advice; a real netCDF file of the same call is still read (the check does not
refuse what it should accept).
"""

import pytest

import groundres as gr


@pytest.fixture
def text_nc(tmp_path):
    p = tmp_path / "notes.nc"
    p.write_text("these are my notes, not a netCDF file\n")
    return p


def _refused(call, path):
    with pytest.raises(gr.ModelError) as err:
        call()
    text = str(err.value)
    assert str(path) in text and "not a netCDF file" in text
    assert "backends" not in text and "install" not in text
    return text


def test_sweep_into_a_file_that_is_not_netcdf(text_nc, tmp_path):
    m = gr.example("tongue1984")
    text = _refused(lambda: gr.sweep(m, "linear", speeds=[1.0, 1.2], out=text_nc), text_nc)
    assert "overwrite=True" in text
    assert text_nc.read_text().startswith("these are my notes")      # left as it was
    ok = tmp_path / "ok.nc"
    gr.sweep(m, "linear", speeds=[1.0, 1.2], out=ok)
    assert gr.load_sweep(ok).sizes["speed"] == 2


def test_load_sweep_of_a_file_that_is_not_netcdf(text_nc):
    _refused(lambda: gr.load_sweep(text_nc), text_nc)


def test_read_record_of_a_file_that_is_not_netcdf(text_nc):
    _refused(lambda: gr.read_record(text_nc), text_nc)
