"""Command-line review (s39): absurd numbers in records, options and model files, and
outputs through symbolic links, one test each.

Oracle: the command-line contract of README.md and ``groundres --help`` ("exit
status"): bad input exits 2 with ONE line naming the file and key (or the option), its
value and the allowed range, before anything is computed (never exit 0 with an answer
the input made meaningless, nor a late failure after other work).
"""

from __future__ import annotations

import numpy as np

from groundres.identify.records import Record, write_record

from .conftest import one_line_error


def test_identify_refuses_a_record_whose_times_are_scaled_by_1e300(tmp_path, capsys):
    """Times scaled by 1e300 (a record of simulate --save, corrupted) gave eight modes of
    0.0000 rad/s ("8.1544e-300 rad/s: an ERA pole"), exit status 0."""
    k = np.arange(2000)
    rec = Record(time=k * 0.002, channels={"x": 0.01 * np.exp(-0.002 * k) * np.cos(0.07 * k),
                                           "y": 0.01 * np.exp(-0.003 * k) * np.sin(0.05 * k)},
                 rpm=np.full(k.size, 260.0))
    path = write_record(rec, tmp_path / "r.csv")
    lines = open(path).read().splitlines()
    head = [j for j, line in enumerate(lines) if line.startswith("time_s")][0]
    for j in range(head + 1, len(lines)):
        t, rest = lines[j].split(",", 1)
        lines[j] = f"{float(t) * 1e300!r},{rest}"
    open(path, "w").write("\n".join(lines) + "\n")
    err = one_line_error(capsys, ["identify", "--data", path, "--bootstrap", "0"])
    assert "r.csv: column 'time_s': a sample interval of 2e+297 s" in err, err
    assert "[1e-07, 10] s" in err, err


def test_simulate_save_through_a_symlink_writes_its_target_and_keeps_the_link(tmp_path,
                                                                               capsys):
    """``--save link.csv --overwrite`` with link.csv -> data/real.csv: the rename replaced
    the link by a regular file and data/real.csv kept its old content."""
    from groundres.cli import main

    (tmp_path / "data").mkdir()
    target = tmp_path / "data" / "real.csv"
    target.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    main(["simulate", "--example", "hammond1974_x", "--rpm", "200", "--time", "0.5",
          "--time-max", "0.5", "--save", str(link), "--overwrite"])
    capsys.readouterr()
    assert link.is_symlink() and link.resolve() == target.resolve()
    assert target.read_text().startswith("# groundres record")
    assert [p.name for p in (tmp_path / "data").iterdir()] == ["real.csv"]


def test_an_output_through_a_symlink_to_a_fifo_is_refused_and_the_fifo_kept(tmp_path,
                                                                            capsys):
    import os

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    link = tmp_path / "out.csv"
    link.symlink_to(fifo)
    err = one_line_error(capsys, ["simulate", "--example", "hammond1974_x", "--rpm", "200",
                                  "--save", link])
    assert "out.csv" in err and "FIFO" in err, err
    assert link.is_symlink() and fifo.is_fifo()
