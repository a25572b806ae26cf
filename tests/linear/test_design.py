"""Design answers: the stability margin (refined) and its Floquet form.

Oracles
-------
* the margin's refinement against a brute-force scan of the multiblade
  eigenvalues on a fine grid (3001 speeds round the minimum): equal to 1e-9;
* the Floquet exponents with their dominant fixed-frame harmonic against the
  multiblade eigenvalues of identical rotors (n = 3 and 4, where the periodic part
  in multiblade coordinates is one harmonic): every exponent to 1e-9 relative;
* every ``to_dict()`` of the design results is strict JSON (``json.dumps(...,
  allow_nan=False)``), a value that is not finite None, as CHANGELOG 0.2 states for
  "none suffices" (the least value, margin and nb~ null);
* the Floquet margin of a nearly identical rotor (blade 1's damper 1e-6 smaller, so
  that the Floquet route is taken) against the multiblade margin (1e-6),
  and a failed damper (unstable band, independent bands) giving a negative one.
"""

import json

import numpy as np
import pytest

from groundres import example
from groundres.linear.bands import unstable_bands
from groundres.linear.design import stability_margin
from groundres.linear.floquet_modes import fixed_frame_exponents
from groundres.linear.modes import state_matrix_of

EX = example("hammond1974")
G = EX
LO, HI = EX.speed_range


def _multiblade_roots(ground, w):
    return np.linalg.eigvals(state_matrix_of(*ground.multiblade_mck(w)))


def test_margin_refined_to_the_true_minimum():
    m = stability_margin(G, np.linspace(LO, HI, 200))
    fine = np.linspace(m.speed - 0.05, m.speed + 0.05, 3001)
    ratios = []
    for w in fine:
        s = _multiblade_roots(G, w)
        s = s[np.abs(s.imag) > 1e-12]
        ratios.append((-s.real / np.abs(s)).min())
    k = int(np.argmin(ratios))
    assert 0 < k < fine.size - 1                   # an interior minimum
    assert m.damping_ratio == pytest.approx(ratios[k], abs=1e-9)
    assert m.speed == pytest.approx(fine[k], abs=1e-4)
    assert m.mode == "regressive lag" and m.method == "multiblade"


@pytest.mark.parametrize("n_blades, w", [(3, 20.0), (4, 7.0), (4, 30.0)])
def test_fixed_frame_exponents_are_the_multiblade_roots(n_blades, w):
    blade = G.rotor.blades[0]
    from groundres.model.components import Rotor
    ground = G.with_rotor(Rotor.identical(n_blades, blade))
    lam = fixed_frame_exponents(ground, w)
    ref = _multiblade_roots(ground, w)
    for value in ref:
        assert np.min(np.abs(lam - value)) <= 1e-9 * np.abs(value).max() + 1e-9, value


def test_floquet_margin():
    grid = np.linspace(20.0, 32.0, 7)
    mb = stability_margin(G, grid)
    floq = stability_margin(G.with_rotor(G.rotor.with_blade(0, lag_damper=4067.5 * 0.999999)),
                            grid)
    assert floq.method == "floquet"
    assert floq.damping_ratio == pytest.approx(mb.damping_ratio, abs=1e-6)
    assert floq.mode == mb.mode == "regressive lag"         # named as the multiblade mode
    failed = G.with_rotor(G.rotor.with_blade(0, lag_damper=0.0))
    band = unstable_bands(failed, 20.0, 32.5)
    m = stability_margin(failed, grid)
    assert m.damping_ratio < 0 and m.growth_rate > 0
    assert band[0].low < m.speed < band[0].high
    assert m.mode == "regressive lag"          # the ground resonance (was "floquet 1")


@pytest.mark.parametrize("rpm", [150.0, 200.0, 250.0])
def test_floquet_modes_are_named_as_the_multiblade_modes(rpm):
    """Identical blades: each Floquet mode (monodromy of the individual-blade equations,
    its fixed-frame shape at its dominant harmonic) carries the name of the multiblade
    root it equals (the eigen-decomposition of the multiblade state matrix, another
    route); blade 1's damper 1e-6 smaller changes no name."""
    from groundres.linear.floquet_modes import fixed_frame_modes
    from groundres.linear.modes import modal_response

    w = rpm * np.pi / 30.0
    ref = modal_response(G, [w])
    for model in (G, G.with_rotor(G.rotor.with_blade(0, lag_damper=4067.5 * 0.999999))):
        lam, names = fixed_frame_modes(model, w)
        for value, name in zip(ref.eigenvalues[0], ref.labels):
            if name in ("collective lag", "differential lag"):
                continue                # one repeated root: either name fits either vector
            k = int(np.argmin(np.abs(lam - value)))
            assert abs(lam[k] - value) < 1e-6 * abs(value)
            assert names[k] == name, (rpm, value, names[k], name)


def test_lag_margin_of_dissimilar_blades_is_the_weakest_blades():
    """The least lag damping is a value for every blade; a rotor's margin against it is its
    weakest blade's (a failed damper's rotor is unstable, and its margin was the mean's,
    1.02). Oracles: the bands of the rotor itself (unstable with blade 1 failed), and the
    rotor with every blade at the weakest blade's value (stable exactly when that margin
    is at least 1)."""
    from groundres.linear.design import stabilising_damping

    lo, hi = 20.0, 34.0
    failed = G.with_rotor(G.rotor.with_blade(0, lag_damper=0.0))
    r = stabilising_damping(failed, "lag", lo, hi)
    assert r.found and r.current == 0.0 and r.margin == 0.0 and r.weakest == 0
    assert len(unstable_bands(failed, lo, hi)) == 1
    for weak in (2900.0, 3100.0):
        model = G.with_rotor(G.rotor.with_blade(1, lag_damper=weak))
        r = stabilising_damping(model, "lag", lo, hi)
        assert r.weakest == 1 and r.current == weak
        uniform = G.with_rotor(G.rotor.with_all(lag_damper=weak))
        assert (len(unstable_bands(uniform, lo, hi)) == 0) == (r.margin >= 1.0), weak
    same = stabilising_damping(G, "lag", lo, hi)
    assert same.weakest is None and same.current == 4067.5
    assert same.to_dict()["weakest_blade"] is None


def test_the_design_dict_numbers_blades_from_one():
    """hammond1974_failed's weakest blade is blade 1 (its lag_dampers [0, 4067.5, ...]):
    Design.to_dict() said weakest 0 beside the failed cases' "blade": 1 and the CLI's
    weakest_blade 1 (CHANGELOG: weakest_blade, 1-based). Oracle: the model's own
    lag_dampers and the CLI's JSON."""
    import io
    from contextlib import redirect_stdout

    from groundres.cli import main
    from groundres.linear.design import design

    model = example("hammond1974_failed")
    weak = int(np.argmin(model.rotor.column("lag_damper"))) + 1
    d = design(model, parts=["lag", "failed"]).to_dict()
    assert "weakest" not in d["lag"]
    assert d["lag"]["weakest_blade"] == weak == 1
    # the failed-damper study numbers blades from 1 too: blade 1's damper is zero, so it
    # is listed as undamped and has no degraded rows; the cases start at blade 2
    assert d["failed"]["undamped"] == [weak]
    assert sorted({c["blade"] for c in d["failed"]["cases"]}) == [2, 3, 4]
    out = io.StringIO()
    with redirect_stdout(out):
        main(["design", "--example", "hammond1974_failed", "--only", "lag", "--json"])
    assert json.loads(out.getvalue())["lag_damping"]["weakest_blade"] == weak


def test_least_gear_damping_where_more_destabilises_again():
    """tongue1984's peak growth on omega~ 0.5-8 is not monotone in the gear damping: stable
    from about 17.9 to 29.5 times the model's, unstable again up to about 524 (a band
    growing from omega~ 8 down). The least value is the first window's; doubling the
    trials from 1 had tried 16 and 32 and answered 524. Oracle: the paper model's own
    bands (the characteristic polynomial's roots, an independent route) just below and
    above the value, and at twice it."""
    from groundres.linear.design import stabilising_damping

    model = example("tongue1984")
    r = stabilising_damping(model, "gear", 0.5, 8.0)
    assert r.found and r.unstable_again and "not always safer" in r.message

    def bands(factor):
        paper = model.paper
        return unstable_bands(model.from_paper(paper.with_(n0=paper.n0 * factor)),
                              0.5, 8.0, method="polynomial")

    assert len(bands(0.999 * r.value)) == 1 and len(bands(1.001 * r.value)) == 0
    assert len(bands(2.0 * r.value)) == 1
    assert r.nondimensional == pytest.approx(r.value * model.paper.n0, rel=1e-12)


def test_the_least_damping_does_not_depend_on_the_models_own_value():
    """The least lag damper is a property of the rest of the model: with every damper at
    zero the search starts from the blade's own scale (2 I p0) and finds the value it finds
    from Hammond's 4067.5 N m s/rad (it searched 1..1000 N m s/rad and said "none
    suffices"). A model without gear damping has nothing for a gear factor to scale."""
    from groundres.linear.design import stabilising_damping
    from groundres.model.components import Fuselage
    from groundres.status import Status

    lo, hi = 20.0, 34.0
    ref = stabilising_damping(G, "lag", lo, hi)
    bare = G.with_rotor(G.rotor.with_all(lag_damper=0.0))
    r = stabilising_damping(bare, "lag", lo, hi)
    assert r.found and r.value == pytest.approx(ref.value, rel=1e-8) and r.margin == 0.0
    f = G.fuselage
    loose = G.with_fuselage(Fuselage(mass=f.mass, damping=0.0 * f.damping,
                                     stiffness=f.stiffness, hub=f.hub, names=f.names))
    r = stabilising_damping(loose, "gear", lo, hi)
    assert r.status is Status.NOT_APPLICABLE and "no gear damping to scale" in r.message


def test_design_dicts_are_strict_json():
    """tongue1984's lag damping alone stabilises no speed range (none suffices): its dict
    had value and nondimensional NaN and margin Infinity, which strict JSON refuses; an SI
    model's nondimensional (no paper form) was NaN and a stable failed-damper case's peak
    growth -Infinity. Oracle: json.dumps(allow_nan=False) and the CHANGELOG's nulls."""
    from groundres.linear.design import design

    d = design(example("tongue1984"), parts=["lag"]).to_dict()
    json.dumps(d, allow_nan=False)
    lag = d["lag"]
    assert lag["status"] == "none_suffices" and lag["found"] is False
    assert lag["value"] is None and lag["nondimensional"] is None and lag["margin"] is None
    assert lag["current"] > 0 and lag["peak_speed"] > 0
    r = design(G, parts=["lag", "failed", "margin"])
    d = r.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["lag"]["nondimensional"] is None and d["lag"]["value"] == r.lag.value > 0
    stable = [c for c in r.failed.cases if c["peak_growth"] == -np.inf]
    assert stable                                   # a case the test is about
    assert None in [c["peak_growth"] for c in d["failed"]["cases"]]
    assert d["margin"]["damping_ratio"] == r.margin.damping_ratio


def test_one_part_may_be_named_by_its_string():
    """design(model, parts="lag") split the string into letters and refused 'l', 'a', 'g'.
    Oracle: the same part asked for as a one-item list; a bad name is still refused."""
    from groundres.errors import ModelError
    from groundres.linear.design import design

    one = design(G, parts="margin")
    listed = design(G, parts=["margin"])
    assert one.to_dict() == listed.to_dict()
    assert one.lag is one.gear is one.failed is None and one.margin is not None
    with pytest.raises(ModelError, match=r"parts must be from lag, gear, failed, margin, "
                                         r"got \['lags'\]"):
        design(G, parts="lags")


def test_a_part_named_twice_is_refused():
    """design(t, 0.5, 8, parts=["margin", "margin"]) was accepted while the command line
    refuses a repeated --only part (a review). Oracle: the CLI's rule, the same for the API."""
    from groundres.errors import ModelError
    from groundres.linear.design import design

    with pytest.raises(ModelError, match=r"parts names a part twice: \['margin', 'margin'\]"):
        design(example("tongue1984"), 0.5, 8.0, parts=["margin", "margin"])


def test_design_takes_a_method_and_both_routes_agree_on_identical_blades():
    """design(method=) is overridable and recorded, as every question's function (issue
    16: design had no method=). Oracle: on identical blades the Floquet exponents are the
    multiblade roots, so both routes give the same least dampings and margin (to 1e-8)."""
    from groundres import ModelError, design, example

    model = example("hammond1974")
    a = design(model, rpm=(150, 350), method="multiblade", parts=("lag", "gear", "margin"))
    b = design(model, rpm=(150, 350), method="floquet", parts=("lag", "gear", "margin"))
    assert (a.method, b.method) == ("multiblade", "floquet")
    assert b.to_dict()["method"] == "floquet"
    assert b.lag.value == pytest.approx(a.lag.value, rel=1e-8)
    assert b.gear.value == pytest.approx(a.gear.value, rel=1e-8)
    assert b.margin.damping_ratio == pytest.approx(a.margin.damping_ratio, rel=1e-8)
    with pytest.raises(ModelError, match="identical blades"):
        design(example("hammond1974_failed"), method="multiblade")
    with pytest.raises(ModelError, match="method must be"):
        design(model, method="polynomial")


@pytest.mark.parametrize("parts", [3, None, ["lag", 3]])
def test_parts_that_are_not_part_names_are_a_model_error(parts):
    """design(model, parts=3) raised "TypeError: 'int' object is not iterable" from inside
    design (a new user's review). Oracle: the docstring, parts is "one part's name, or
    several", and the house rule that bad input is a ModelError naming the parameter."""
    from groundres.errors import ModelError
    from groundres.linear.design import design

    with pytest.raises(ModelError, match="parts must be"):
        design(G, parts=parts)
