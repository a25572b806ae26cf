"""Review s39: robustness of the edges (records, model files, netCDF, written files).

Oracle: the project's input contract (README.md, docs/index.md): bad input is a
``groundres.ModelError`` naming the parameter (the file and its key or column), its value
and the allowed range, refused where it enters, never another exception nor a wrong
answer given as success; a written file replaces what the path names (through a
symbolic link, the file it points at) or is refused when that is no regular file.
"""

from __future__ import annotations

import numpy as np
import pytest

import groundres as g
from groundres.identify.checks import check_record
from groundres.identify.records import Record, read_record, write_record


def _decay(dt=0.01, n=400, rpm=260.0):
    k = np.arange(n)
    t = k * dt
    x = 0.01 * np.exp(-0.003 * k) * np.cos(0.12 * k)        # the same samples at any dt
    return Record(time=t, channels={"x": x}, source="rec.csv", columns={"time": "time_s"},
                  rpm=np.full(n, rpm))


# -- records: times and rotor speeds out of any range ---------------------------------------

@pytest.mark.parametrize("dt", [1e298, 1e-300, 20.0, 1e-9])
def test_a_record_whose_sample_interval_is_absurd_is_refused(dt):
    # times scaled by 1e300 gave eight modes at 1e-299 rad/s, exit status 0
    with pytest.raises(g.ModelError, match=r"rec\.csv: column 'time_s': a sample interval "
                       r"of .* s .*must be in \[1e-07, 10\] s"):
        check_record(_decay(dt=dt))


def test_a_record_at_the_edges_of_the_sample_intervals_is_taken():
    for dt in (1e-7, 10.0):
        assert check_record(_decay(dt=dt)).n_samples == 400


def test_a_record_written_then_its_times_scaled_by_1e300_is_refused_when_read(tmp_path):
    path = write_record(_decay(), tmp_path / "r.csv")
    lines = open(path).read().splitlines()
    head = [k for k, line in enumerate(lines) if line.startswith("time_s")][0]
    for k in range(head + 1, len(lines)):
        t, rest = lines[k].split(",", 1)
        lines[k] = f"{float(t) * 1e300!r},{rest}"
    open(path, "w").write("\n".join(lines) + "\n")
    with pytest.raises(g.ModelError, match=r"r\.csv: column 'time_s': a sample interval of "
                       r"1e\+298 s"):
        check_record(read_record(path))


@pytest.mark.parametrize("rpm", [2.6e302, 1e6])
def test_a_record_whose_rpm_column_is_beyond_any_rotor_speed_is_refused(rpm):
    # 2.6e302 rpm was analysed and echoed ("at 2.6e+302 rpm"), exit status 0
    with pytest.raises(g.ModelError, match=r"rec\.csv: column 'rpm': rotor speed .* "
                       r"must be in \(0, 954929\]"):
        check_record(_decay(rpm=rpm))
