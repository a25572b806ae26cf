"""``groundres report``: the speed options take the forms of the other commands.

Oracles: the forms the other commands accept (``R`` and ``LO:HI[:N]``, the parser of
``groundres lco --rpm``), the documented count range of ``--speeds`` ([50, 20000]) and
independent conversions (``rpm * pi / 30`` by hand; ``omega~ p0`` for ``--omega``). The report
itself is not rendered: ``write_report`` is replaced by a recorder, so each case checks
what the command would compute with (``n_speeds``, the example's ranges). Bad input:
exit 2, one line, nothing computed.
"""

import pytest

import groundres.report.page as page
from groundres.cli import main
from groundres import example


@pytest.fixture
def recorded(monkeypatch, tmp_path):
    calls = []

    class Fake:
        success, message = True, "success"

        def labels(self):
            return {"model": "ok"}

    def record(model, out, **options):
        calls.append((model, options))
        return Fake()
    monkeypatch.setattr(page, "write_report", record)
    return calls, str(tmp_path / "r.html")


def test_lo_hi_n_sets_the_range_and_the_grid(recorded):
    calls, out = recorded
    assert main(["report", "--example", "hammond1974_x", "--rpm", "150:300:120",
                 "--out", out]) == 0
    (model, options), = calls
    assert model.name == "hammond1974_x" and options["n_speeds"] == 120
    assert options["speed_range"] == pytest.approx((150.0 * 3.141592653589793 / 30,
                                                    300.0 * 3.141592653589793 / 30), rel=1e-12)
    assert main(["report", "--example", "hammond1974_x", "--omega", "2:3", "--out", out]) == 0
    p0 = example("hammond1974_x").scales.speed
    assert calls[1][1]["speed_range"] == pytest.approx((2 * p0, 3 * p0), rel=1e-12)


def test_lo_hi_keeps_speeds_and_its_default(recorded):
    calls, out = recorded
    assert main(["report", "--example", "tongue1984", "--omega", "1:3", "--out", out]) == 0
    assert main(["report", "--example", "tongue1984", "--omega", "1:3", "--speeds", "80",
                 "--out", out]) == 0
    assert [c[1]["n_speeds"] for c in calls] == [600, 80]
    assert calls[0][1]["speed_range"] == (1.0, 3.0)


@pytest.mark.parametrize("argv, message", [
    (["--rpm", "200"], "--rpm must be a range LO:HI[:N] for the report"),
    (["--rpm", "150:300:10"], "--rpm count N must be an integer in [50, 20000], got 10"),
    (["--rpm", "150:300:100", "--speeds", "100"], "give the number of speeds once"),
    (["--rpm", "300:150"], "rpm range must have lo < hi"),
    (["--rad-s=-1:20"], "rad-s lower end must be in (0, inf)"),
    (["--speeds", "10"], "--speeds must be an integer in [50, 20000], got 10"),
    (["--speeds", "1e9"], "--speeds must be an integer in [50, 20000], got '1e9'"),
    (["--rpm", "150:300", "--omega", "1:2"], "give one of --rpm, --rad-s, --omega"),
    # the option as typed, and the report's count range (they said "rpm range ..." and
    # "rpm count must be an integer in [2, 20000], got 1": the other commands' range)
    (["--rpm", "300:150"], "--rpm range must have lo < hi, got '300:150'"),
    (["--omega", "2:abc"], "--omega must be a real number, got 'abc'"),
    (["--rpm", "150:300:1"], "--rpm count N must be an integer in [50, 20000], got 1"),
    (["--rpm", "150:300:x"], "--rpm count N must be an integer in [50, 20000], got 'x'"),
])
def test_bad_speed_options_exit_2_with_one_line(recorded, capsys, argv, message):
    calls, out = recorded
    assert main(["report", "--example", "hammond1974_x", *argv, "--out", out]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err, err
    assert calls == []
