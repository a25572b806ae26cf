"""Speeds and ranges at the API's edge: rpm wherever the model is SI (issue 16: ``rpm=`` in
place of the speed), and values of the wrong type refused by name.

Oracle: the same range typed in rad/s by hand (rpm * 2 pi / 60), which must give the same
bands, branches and design answers; and the refusals named in one sentence.
"""

import math

import pytest

from groundres import ModelError, branches, design, example, unstable_bands


HYD = example("hammond1974_hydraulic")
LO, HI = 150.0 * math.pi / 30.0, 350.0 * math.pi / 30.0


def test_rpm_range_equals_the_range_in_rad_s():
    by_rpm, by_rad_s = unstable_bands(HYD, rpm=(150, 350)), unstable_bands(HYD, LO, HI)
    assert len(by_rpm.bands) == len(by_rad_s.bands) == 2
    for a, b in zip(by_rpm.bands, by_rad_s.bands):      # root-found edges: to 1e-12
        assert (a.low, a.high) == pytest.approx((b.low, b.high), rel=1e-12)
    a = design(HYD, rpm=(150, 350), parts=("margin",))
    b = design(HYD, LO, HI, parts=("margin",))
    assert a.speed_range == pytest.approx(b.speed_range, rel=1e-15)
    assert a.margin.damping_ratio == pytest.approx(b.margin.damping_ratio, rel=1e-12)
    lo2, hi2 = 240.0 * math.pi / 30.0, 280.0 * math.pi / 30.0
    br, bs = branches(HYD, rpm=(240, 280)), branches(HYD, lo2, hi2)
    assert br.speed_range == pytest.approx(bs.speed_range, rel=1e-15)
    assert [b.amplitude.max() for b in br.branches] == pytest.approx(
        [b.amplitude.max() for b in bs.branches], rel=1e-9)


@pytest.mark.parametrize("call, match", [
    (lambda: unstable_bands(HYD, 10.0, 20.0, rpm=(150, 350)), "not both"),
    (lambda: unstable_bands(example("tongue1984"), rpm=(150, 350)), "needs a model in SI"),
    (lambda: unstable_bands(HYD, rpm=200), "pair"),
    (lambda: branches(HYD, rpm=(300, 200)), "lo < hi"),
    (lambda: design(HYD, rpm=(-5, 200)), "rpm must be"),
])
def test_bad_rpm_ranges_are_refused_in_one_sentence(call, match):
    with pytest.raises(ModelError, match=match):
        call()


@pytest.mark.parametrize("value", ["abc", [1.0, "x"], {}, [True, 2.0]])
def test_a_speed_that_is_not_a_number_is_refused_by_name(value):
    """Speeds of the wrong type reached float() (ValueError / TypeError tracebacks)."""
    import groundres as gr

    for call in (lambda: gr.limit_cycles(example("tongue1984"), value),
                 lambda: gr.simulate(HYD, rpm=value)):
        with pytest.raises(ModelError, match="must be a speed or a sequence of speeds"):
            call()


@pytest.mark.parametrize("method", [3, None, ["hb"]])
def test_a_method_that_is_not_a_name_is_refused(method):
    import groundres as gr

    for call in (lambda: gr.limit_cycles(HYD, rpm=260, method=method),
                 lambda: gr.unstable_bands(HYD, method=method),
                 lambda: gr.branches(HYD, method=method)):
        with pytest.raises(ModelError, match="method must be a name"):
            call()


TONGUE = example("tongue1984")


@pytest.mark.parametrize("call, limit", [
    (lambda gr: gr.limit_cycles(TONGUE, 1e6), "100000"),
    (lambda gr: gr.unstable_bands(TONGUE, 0.5, 1e7), "100000"),
    (lambda gr: gr.periodic_orbits(TONGUE, 1e6), "100000"),
    (lambda gr: gr.compare(TONGUE, 1e6), "100000"),
    (lambda gr: gr.basin_threshold(TONGUE, 1e6), "100000"),
    (lambda gr: gr.branches(TONGUE, 0.5, 2e5), "100000"),
    (lambda gr: gr.linear_response(TONGUE, [1.0, 2e5]), "100000"),
    (lambda gr: gr.simulate(HYD, 2e5), "100000"),
    (lambda gr: gr.limit_cycles(HYD, rpm=1e6), "954929"),
    (lambda gr: gr.unstable_bands(HYD, rpm=(100, 2e6)), "954929"),
    (lambda gr: gr.identify_modes("unused.csv", rpm=2e6), "954929"),
])
def test_one_speed_limit_for_every_function_and_model(call, limit):
    """One limit, 1e5 rad/s or omega~ (954,929 rpm), as the CHANGELOG states, for every
    function and both kinds of model: the paper's model answered 1e6 (limit_cycles: a lag of
    1,400 deg; basin_threshold ran 52 s to FAILED) while the SI models were refused at 1e5,
    and the refusals quoted a limit of 1e12 that was not the one applied."""
    import groundres as gr

    with pytest.raises(ModelError, match=rf"\(0, {limit}\]"):
        call(gr)


def test_an_rpm_typed_comes_back_as_typed(capsys):
    """Oracle: the value typed. ``design --rpm 150:350`` stated its range and a band edge as
    350.00000000000006 rpm (350 rpm to rad/s and back); every rpm of 0.1 to 10,000 in steps
    of 0.1 now returns exactly, and no other value moves by more than 4 ulp."""
    import numpy as np

    from groundres.model.units import rad_s_to_rpm, rpm_to_rad_s

    typed = np.arange(1, 100_001) / 10.0
    assert np.array_equal(rad_s_to_rpm(rpm_to_rad_s(typed)), typed)
    w = np.random.default_rng(0).uniform(0.1, 1000.0, 10_000)
    plain = w * (60.0 / (2.0 * np.pi))
    assert np.all(np.abs(rad_s_to_rpm(w) - plain) <= 4.0 * np.spacing(plain))
    import json

    from groundres.cli import main

    assert main(["linear", "--example", "hammond1974_hydraulic", "--rpm", "150:350:5",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["speed_range_rpm"] == [150.0, 350.0]
    assert out["speeds_rpm"] == [150.0, 200.0, 250.0, 300.0, 350.0]
