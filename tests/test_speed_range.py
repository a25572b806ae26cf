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
