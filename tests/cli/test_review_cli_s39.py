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


def test_identify_refuses_a_record_whose_times_are_scaled_by_1e300(tmp_path, capsys,
                                                                   scale_record_times):
    """Times scaled by 1e300 (a record of simulate --save, corrupted) gave eight modes of
    0.0000 rad/s ("8.1544e-300 rad/s: an ERA pole"), exit status 0."""
    k = np.arange(2000)
    rec = Record(time=k * 0.002, channels={"x": 0.01 * np.exp(-0.002 * k) * np.cos(0.07 * k),
                                           "y": 0.01 * np.exp(-0.003 * k) * np.sin(0.05 * k)},
                 rpm=np.full(k.size, 260.0))
    path = write_record(rec, tmp_path / "r.csv")
    scale_record_times(path, 1e300)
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


def _uncertain_model(tmp_path):
    from groundres.io.reader import shipped_model_path

    from .conftest import uncertainty_table

    path = tmp_path / "unc.toml"
    path.write_text(open(shipped_model_path("hammond1974")).read() + uncertainty_table(8))
    return path


def test_seed_options_outside_numpys_range_are_one_line_naming_the_range(tmp_path, capsys):
    """``reliability --seed 99999999999999999999999`` said "seed must be at most
    9223372036854775807, got 1e+23" (not the option, not the value typed), and ``--seed
    9223372036854775808`` "got 9.22e+18"; ``--seed 1e23`` did not say the range;
    ``identify --seed`` stopped at 2**32 - 1 where the bootstrap takes 2**63 - 1."""
    path = _uncertain_model(tmp_path)
    allowed = "--seed must be an integer in [0, 9223372036854775807], got "
    for seed, shown in (("1e23", "'1e23'"), ("99999999999999999999999",
                                            "99999999999999999999999"),
                        ("9223372036854775808", "9223372036854775808"), ("-1", "-1")):
        err = one_line_error(capsys, ["reliability", "--model", path, "--seed", seed])
        assert err == f"groundres: error: {allowed}{shown}\n", err
        err = one_line_error(capsys, ["identify", "--data", tmp_path / "none.csv",
                                      "--seed", seed])
        assert err == f"groundres: error: {allowed}{shown}\n", err


def test_a_number_of_blades_of_400_digits_is_bad_input_not_a_solver_failure(capsys):
    """``linear --n-blades 10**400``: "solver failed: OverflowError: int too large to
    convert to float", exit 3."""
    err = one_line_error(capsys, ["linear", "--example", "tongue1984", "--n-blades",
                                  str(10 ** 400)])
    assert "--n-blades must be an integer in [2, 100], got an integer of about 401 digits" \
        in err, err


def test_spinup_rates_far_below_any_use_are_refused_naming_the_least(capsys):
    """``spinup --rate 1e-300``: "a ramp of 2e+302 time units ... would store 4.97e+304
    output samples", no range; ``--rates 1e-300,5`` the same, from inside the study."""
    base = ["spinup", "--example", "hammond1974_x", "--rpm-from", "150", "--rpm-to", "350"]
    for option in (["--rate", "1e-300"], ["--rates", "1e-300,5"]):
        err = one_line_error(capsys, base + option)
        assert f"{option[0]} must be in [0.000995, 1e+06] rpm/s for this model from 150 " \
               "to 350 rpm" in err and err.endswith("got 1e-300\n"), err


def test_report_refuses_a_spinup_rate_of_1e_300_before_computing(tmp_path, capsys,
                                                                 monkeypatch):
    """The report computed its model, linear, lco and check sections (14 s), then said
    "section spinup failed: ModelError: a ramp of 2e+302 time units ..."."""
    from groundres.io.reader import shipped_model_path
    import groundres.report.page as page

    def boom(*a, **k):
        raise AssertionError("a section computed before the [report] table was checked")
    monkeypatch.setattr(page, "_run_section", boom)
    path = tmp_path / "m.toml"
    path.write_text(open(shipped_model_path("hammond1974_hydraulic")).read() + "\n[report]\n"
                    "spinup = {rpm_from = 150.0, rpm_to = 350.0, rate_rpm_s = 1e-300}\n")
    err = one_line_error(capsys, ["report", "--model", path, "--out", tmp_path / "r.html"])
    assert "m.toml: [report] spinup rate_rpm_s must be in [" in err and \
        "got 1e-300" in err, err


def test_design_of_32_blades_is_refused_in_one_line_before_computing(capsys, monkeypatch):
    """``design --example tongue1984 --n-blades 32`` took 43 s (its failed-damper study by
    the Floquet analysis, as n^3) and 100 blades more than 900 s; ``--only lag,margin``
    (the multiblade answers) still takes them."""
    import groundres.linear.bands as bands
    import groundres.linear.design as design

    def computed(*a, **k):
        raise AssertionError("computed before the blade count was checked")
    monkeypatch.setattr(design, "peak_growth", computed)
    monkeypatch.setattr(bands, "unstable_bands", computed)
    err = one_line_error(capsys, ["design", "--example", "tongue1984", "--n-blades", "32"])
    assert err.startswith("groundres: error: n_blades must be in [2, 16] for the "
                          "failed-damper study, got 32") and \
        err.endswith("(--only lag,gear,margin)\n"), err


def test_workers_beyond_a_local_cluster_are_refused_before_starting_one(tmp_path, capsys,
                                                                        monkeypatch):
    """``--workers 99999999999999999999`` was taken by sweep and reliability, and the
    local cluster's start hung."""
    import groundres.studies.cluster as cluster

    def started(*a, **k):
        raise AssertionError("a cluster was started before --workers was checked")
    monkeypatch.setattr(cluster, "dask_client", started)
    path = _uncertain_model(tmp_path)
    for workers in ("99999999999999999999", "257"):
        for argv in (["reliability", "--model", path, "--samples", "8"],
                     ["sweep", "--example", "tongue1984", "--analysis", "linear", "--grid",
                      "nb=0.02:0.04:2", "--out", tmp_path / "s.nc"]):
            err = one_line_error(capsys, argv + ["--workers", workers])
            assert err == ("groundres: error: --workers must be an integer in [1, 256], "
                           f"got {workers}\n"), err
