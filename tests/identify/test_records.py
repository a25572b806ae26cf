"""Record files and bad data.

Oracles: a record written and read back is the same record (CSV and netCDF, units
converted both ways: mm, g, rad against m, m/s^2, deg); the blade angles made from known
multiblade coordinates by the model's inverse Coleman transform
(:func:`groundres.model.multiblade.inverse_coleman`) give those coordinates back, whether
the azimuth comes from its column, a once-per-rev pulse or the rpm integrated (up to the
constant rotation an unknown azimuth origin makes); each defect of issue 18 (NaN, gaps,
uneven steps, a short record, clipping, a missing unit) gives one message naming the
file and the column, or a warning where the record is still usable.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from groundres.errors import ModelError
from groundres.identify.checks import check_record
from groundres.identify.columns import STANDARD_GRAVITY
from groundres.identify.multiblade import rotor_azimuth, to_multiblade
from groundres.identify.records import Record, read_record, write_record
from groundres.model.multiblade import inverse_coleman


def _write(path, header, rows, comments=()):
    with open(path, "w") as fh:
        for c in comments:
            fh.write(f"# {c}\n")
        fh.write(",".join(header) + "\n")
        for r in rows:
            fh.write(",".join("" if v is None else str(v) for v in r) + "\n")
    return str(path)


def _rows(n=200, dt=0.01):
    t = np.arange(n) * dt
    return t, np.exp(-0.3 * t) * np.cos(12.0 * t)


@pytest.mark.parametrize("suffix", [".csv", ".nc"])
def test_write_read_round_trip(tmp_path, suffix):
    t = np.arange(0.0, 2.0, 0.01)
    rec = Record(time=t, channels={"x": 0.01 * np.sin(t), "lag1": 0.02 * np.cos(t),
                                   "lag2": 0.0 * t + 0.01, "lag3": np.sin(2 * t)},
                 source="mem", azimuth=(26.0 * t) % (2 * np.pi), rpm=np.full(t.size, 248.3),
                 metadata={"model": "test"})
    back = read_record(write_record(rec, tmp_path / f"r{suffix}"))
    assert np.allclose(back.time, t, rtol=1e-9, atol=1e-12)
    for k, v in rec.channels.items():
        assert np.allclose(back.channels[k], v, rtol=1e-8, atol=1e-12), k
    assert np.allclose(np.unwrap(back.azimuth), np.unwrap(rec.azimuth), atol=1e-8)
    assert np.allclose(back.rpm, 248.3)
    assert back.metadata["model"] == "test"


def test_units_other_than_si_are_converted(tmp_path):
    t, y = _rows()
    path = _write(tmp_path / "u.csv", ["time_s", "x_mm", "ax_g", "roll_rad"],
                  [(a, 1000 * b, b / STANDARD_GRAVITY, b) for a, b in zip(t, y)])
    rec = read_record(path)
    assert np.allclose(rec.channels["x"], y) and np.allclose(rec.channels["ax"], y)
    assert np.allclose(rec.channels["roll"], y)


@pytest.mark.parametrize("header, words", [
    (["time_s", "x"], ["'x'", "no unit", "x_m"]),
    (["time_s", "lag1"], ["'lag1'", "no unit", "lag1_deg"]),
    (["time", "x_m"], ["'time'", "no unit", "time_s"]),
    (["time_s", "x_ft"], ["'x_ft'", "'ft'", "m, mm"]),
    (["time_s", "wobble"], ["'wobble'", "no unit"]),
])
def test_a_missing_or_unknown_unit_names_the_file_and_column(tmp_path, header, words):
    t, y = _rows()
    path = _write(tmp_path / "bad.csv", header, [(a, b) for a, b in zip(t, y)])
    with pytest.raises(ModelError) as err:
        read_record(path)
    text = str(err.value)
    assert "bad.csv" in text and "\n" not in text
    for w in words:
        assert w in text


def test_unknown_column_with_a_unit_is_ignored_with_a_warning(tmp_path):
    t, y = _rows()
    path = _write(tmp_path / "w.csv", ["time_s", "x_m", "temperature_degC"],
                  [(a, b, 20.0) for a, b in zip(t, y)])
    rec = read_record(path)
    assert list(rec.channels) == ["x"] and "temperature_degC" in rec.warnings[0]


def test_not_a_number_names_column_and_line(tmp_path):
    t, y = _rows()
    rows = [(a, b) for a, b in zip(t, y)]
    rows[5] = (rows[5][0], "abc")
    path = _write(tmp_path / "n.csv", ["time_s", "x_m"], rows, comments=["a comment"])
    with pytest.raises(ModelError, match=r"n.csv: column 'x_m', line 8: not a number"):
        read_record(path)


def test_nan_drops_the_channel_with_a_warning_or_refuses(tmp_path):
    t, y = _rows()
    rows = [(a, b, b) for a, b in zip(t, y)]
    rows[10] = (rows[10][0], None, rows[10][2])
    rec = check_record(read_record(_write(tmp_path / "nan.csv", ["time_s", "x_m", "y_m"],
                                          rows)))
    assert list(rec.channels) == ["y"] and "'x_m'" in rec.warnings[-1]
    assert "line 12" in rec.warnings[-1]
    only = [(a, b) for a, b in zip(t, y)]
    only[10] = (only[10][0], None)
    with pytest.raises(ModelError, match=r"nan1.csv: column 'x_m': 1 missing"):
        check_record(read_record(_write(tmp_path / "nan1.csv", ["time_s", "x_m"], only)))


def test_gaps_and_backward_time_are_errors(tmp_path):
    t, y = _rows()
    gap = np.where(t > 1.0, t + 0.5, t)
    with pytest.raises(ModelError, match=r"g.csv: column 'time_s': a gap of 0.51"):
        check_record(read_record(_write(tmp_path / "g.csv", ["time_s", "x_m"],
                                        list(zip(gap, y)))))
    back = t.copy()
    back[50] = back[48]
    with pytest.raises(ModelError, match=r"b.csv: column 'time_s': time does not increase"):
        check_record(read_record(_write(tmp_path / "b.csv", ["time_s", "x_m"],
                                        list(zip(back, y)))))


def test_uneven_steps_are_resampled_with_a_warning(tmp_path):
    rng = np.random.default_rng(1)
    t = np.arange(400) * 0.01 + rng.uniform(-0.002, 0.002, 400)
    y = np.exp(-0.3 * t) * np.cos(12.0 * t)
    rec = check_record(read_record(_write(tmp_path / "j.csv", ["time_s", "x_m"],
                                          list(zip(t, y)))))
    assert "uneven time steps" in rec.warnings[-1] and "'time_s'" in rec.warnings[-1]
    assert np.ptp(np.diff(rec.time)) < 1e-9
    truth = np.exp(-0.3 * rec.time) * np.cos(12.0 * rec.time)
    assert np.max(np.abs(rec.channels["x"] - truth)) < 5e-3


def test_a_short_record_is_refused(tmp_path):
    t, y = _rows(n=30)
    with pytest.raises(ModelError, match=r"s.csv: 30 samples; a record needs at least 64"):
        check_record(read_record(_write(tmp_path / "s.csv", ["time_s", "x_m"],
                                        list(zip(t, y)))))


def test_a_spike_drops_its_channel_like_a_missing_value(tmp_path):
    """A corrupt sample (1e308, a logger's stand-in for a missing value) is not a
    measurement: it was read as clipping of everything else at the minimum. Oracle: the
    rule for non-finite values (the channel dropped with a warning naming line and
    value, the other channel kept)."""
    t, y = _rows(n=400)
    x = y.copy()
    x[11] = 1e308
    rec = check_record(read_record(_write(tmp_path / "p.csv", ["time_s", "x_m", "y_m"],
                                          list(zip(t, x, y)))))
    assert list(rec.channels) == ["y"]
    assert "'x_m': 1 value(s) over 1000 times" in rec.warnings[-1]
    assert "1e+308" in rec.warnings[-1] and "line 13" in rec.warnings[-1]
    # an ordinary decay (its first peak 50 times its tail) is no spike
    assert list(check_record(read_record(_write(tmp_path / "q.csv", ["time_s", "x_m"],
                                                list(zip(t, y))))).channels) == ["x"]


def test_clipping_at_the_start_is_cut_with_a_warning(tmp_path):
    t, y = _rows(n=1000)
    clipped = np.clip(y, -0.6, 0.6)
    rec = check_record(read_record(_write(tmp_path / "c.csv", ["time_s", "x_m"],
                                          list(zip(t, clipped)))))
    assert "clipped at" in rec.warnings[-1] and "'x_m'" in rec.warnings[-1]
    assert np.max(np.abs(rec.channels["x"])) < 0.6
    assert rec.time[0] > 0.0
    heavy = np.clip(y, -0.05, 0.05)
    with pytest.raises(ModelError, match=r"c2.csv: column 'x_m': clipped"):
        check_record(read_record(_write(tmp_path / "c2.csv", ["time_s", "x_m"],
                                        list(zip(t, heavy)))))


def _blade_record(n=4, speed=27.0, psi0=0.0):
    t = np.arange(0.0, 3.0, 0.005)
    rng = np.random.default_rng(2)
    z = rng.standard_normal((t.size, n)).cumsum(axis=0) * 1e-3
    psi = psi0 + speed * t
    blades = np.einsum("tkc,tc->tk", inverse_coleman(n, psi).matrix, z)
    chans = {f"lag{k + 1}": blades[:, k] for k in range(n)}
    return t, z, psi, chans


@pytest.mark.parametrize("n", [3, 4, 5])
def test_multiblade_coordinates_come_back(n):
    t, z, psi, chans = _blade_record(n)
    rec = Record(time=t, channels=chans, azimuth=np.mod(psi, 2 * np.pi))
    az, source = rotor_azimuth(rec)
    assert source == "azimuth"
    names, back = to_multiblade(rec, az)
    assert len(names) == n and np.allclose(back, z, atol=1e-12)


def test_pulse_and_rpm_give_the_azimuth_up_to_its_origin():
    speed = 27.0
    t, z, psi, chans = _blade_record(speed=speed, psi0=0.0)
    pulse = (np.mod(psi, 2 * np.pi) < 0.3).astype(float)
    az, source = rotor_azimuth(Record(time=t, channels=chans, pulse=pulse))
    assert source == "once_per_rev"
    inside = (t > 0.3) & (t < 2.7)
    err = np.angle(np.exp(1j * (az[inside] - psi[inside])))     # whole turns do not count
    assert np.max(np.abs(err)) < 2 * speed * (t[1] - t[0])
    az, source = rotor_azimuth(Record(time=t, channels=chans,
                                      rpm=np.full(t.size, speed * 30 / math.pi)))
    assert source == "rpm" and np.allclose(az, psi - psi[0], atol=1e-9)


def test_lag_columns_without_azimuth_or_speed_are_refused():
    t, z, psi, chans = _blade_record()
    with pytest.raises(ModelError, match=r"azimuth_deg, once_per_rev or rpm column"):
        rotor_azimuth(Record(time=t, channels=chans, source="lags.csv"))
    del chans["lag3"]
    with pytest.raises(ModelError, match=r"lag3_deg is missing"):
        to_multiblade(Record(time=t, channels=chans, source="lags.csv"), psi)


def test_a_single_clipped_run_at_the_start_is_cut_with_a_warning(tmp_path):
    """Oracle: the construction. The decay's first samples (above 0.95 of its peak) set to
    0.95, one run at the very start, no later sample at that level: the record starts
    after it, with a warning naming the file and the column."""
    t, y = _rows(n=1000)
    clipped = np.minimum(y, 0.95)
    run = int(np.flatnonzero(y < 0.95)[0])
    assert run >= 3 and np.all(clipped[:run] == 0.95) and not np.any(clipped[run:] == 0.95)
    rec = check_record(read_record(_write(tmp_path / "s1.csv", ["time_s", "x_m"],
                                          list(zip(t, clipped)))))
    w = rec.warnings[-1]
    assert "s1.csv" in w and "'x_m'" in w and "clipped at 0.95" in w and "start" in w
    assert rec.time[0] == pytest.approx(t[run])
    # an unclipped decay is not flagged: its peak is one sample, not a run
    clean = check_record(read_record(_write(tmp_path / "s2.csv", ["time_s", "x_m"],
                                            list(zip(t, y)))))
    assert not any("clipped" in w for w in clean.warnings)


def test_a_field_over_the_csv_limit_is_refused_by_line(tmp_path):
    """A 300,000-character field (csv's limit is 131,072) is a bad file, said in one line
    naming the file and the line, not a csv.Error."""
    path = tmp_path / "huge.csv"
    path.write_text("time_s,x_m\n0," + "1" * 300_000 + "\n")
    with pytest.raises(ModelError, match=r"huge\.csv: line 2: not a CSV record"):
        read_record(path)


@pytest.mark.parametrize("bom,sep", [("\ufeff", ","), ("", ";"), ("", "\t"), ("\ufeff", ";")])
def test_a_spreadsheets_export_reads_as_the_plain_csv(tmp_path, bom, sep):
    """Oracle (the same numbers written plainly): a UTF-8 byte-order mark (a spreadsheet's
    "CSV UTF-8") and a semicolon or tab separator give the record of the comma file (they
    were "no time_s column" and "unit 's;x_m' is not one of s")."""
    t, y = _rows()
    plain = read_record(_write(tmp_path / "plain.csv", ["time_s", "x_m"], zip(t, y),
                               comments=["model = m"]))
    path = tmp_path / "sheet.csv"
    path.write_text(bom + "# model = m\n" + f"time_s{sep}x_m\n" +
                    "".join(f"{float(a)!r}{sep}{float(b)!r}\n" for a, b in zip(t, y)),
                    encoding="utf-8")
    rec = read_record(str(path))
    assert np.array_equal(rec.time, plain.time)
    assert np.array_equal(rec.channels["x"], plain.channels["x"])
    assert rec.metadata["model"] == "m"


def test_a_decimal_comma_is_named(tmp_path):
    """Bad input (issue 18, part 6): a record written with decimal commas is refused in one
    line naming the file, the column, the line and the likely cause."""
    path = tmp_path / "dec.csv"
    path.write_text("time_s;x_m\n" + "".join(f"{k / 100:.2f};{0.1 * k:.3f}\n".replace(".", ",")
                                             for k in range(100)))
    with pytest.raises(ModelError, match=r"line 2: not a number: '0,00' \(a decimal comma"):
        read_record(str(path))


def test_a_constant_channel_is_dropped_and_a_record_without_motion_refused(tmp_path):
    """A channel that does not move carries nothing to identify (ERA fitted round-off in
    one and reported two modes, at 88 and 217 rad/s, in a record of constants)."""
    t, y = _rows()
    rec = check_record(read_record(_write(tmp_path / "c.csv", ["time_s", "x_m", "y_m"],
                                          [(a, b, 0.002) for a, b in zip(t, y)])))
    assert list(rec.channels) == ["x"] and "'y_m' constant: dropped" in rec.warnings[-1]
    flat = _write(tmp_path / "flat.csv", ["time_s", "x_m", "y_m"], [(a, 1e-3, 0.0) for a in t])
    with pytest.raises(ModelError, match=r"flat.csv: no channel moves"):
        check_record(read_record(flat))
