"""Limit-cycle branches by continuation, checked against the enumeration.

Oracles:
* independent methods: every continued branch crossing of a speed is an
  enumerated cycle of :func:`groundres.nonlinear.polynomial.polynomial_cycles` (polynomial roots of
  the product-built h of lco, not the closed-form H continued here) and vice
  versa, on a grid of speeds that are not seeding speeds; tolerance 1e-9 in
  a~ after one Newton correction on lco's polynomial (the continuation points
  are 1e-13 accurate; the interpolation between them is not);
* folds: a double root of lco's h(a; omega) (h = h' = 0, relative 1e-8) and
  a change of two in the enumerated count across the fold;
* the closed form: H = -h exactly (relative 1e-12);
* the paper: top branch stable, middle unstable (Fig. 10), jump A lands on
  the zero solution which is stable by the eigenvalues of the state matrix (the jumps
  of :func:`groundres.nonlinear.branches.branches`, found by the one rule of
  :mod:`groundres.nonlinear.jumps`, on the paper's model in scaled units);
* asymptotics: the derived constants against the enumeration at omega~ up to
  1e4 (relative 1e-6), with the error falling as omega~ grows.
"""

import numpy as np
import pytest
from numpy.polynomial import polynomial as P

from groundres.nonlinear.asymptotics import large_speed_asymptotics
from groundres.nonlinear.curve import curve_value
from groundres.model.ground import GroundModel
from groundres.nonlinear.branches import branches
from groundres.nonlinear.polynomial_branches import branch_diagram
from groundres.errors import ModelError
from groundres.nonlinear.polynomial import frequency_polynomial, polynomial_cycles
from groundres.model.paper_form import PaperForm
from groundres.model.multiblade import state_matrix
from groundres.paper.parameters import TONGUE1984

MODELS = {"nb0.2": TONGUE1984.with_(nb=0.2), "nb0.04": TONGUE1984,
          "nb0.036": TONGUE1984.with_(nb=0.036),
          "other": PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.1)}


@pytest.fixture(scope="module")
def diagrams():
    return {k: branch_diagram(m, (0.5, 8.0)) for k, m in MODELS.items()}


def _crossings(model, diagram, w):
    """Branch crossings of speed w, corrected by Newton on lco's polynomial."""
    h = frequency_polynomial(model, w)[0]
    dh = P.polyder(h)
    found = []
    for b in diagram.branches:
        dw = b.omega - w
        for k in np.nonzero(dw[:-1] * dw[1:] < 0)[0]:
            t = dw[k] / (dw[k] - dw[k + 1])
            a = b.frequency[k] + t * (b.frequency[k + 1] - b.frequency[k])
            for _ in range(30):
                a -= P.polyval(a, h) / P.polyval(a, dh)
            found.append(a)
    return np.sort(found)


@pytest.mark.parametrize("name", list(MODELS))
def test_continuation_equals_enumeration(diagrams, name):
    model, d = MODELS[name], diagrams[name]
    assert d.success, d.message
    for w in np.linspace(0.517, 7.93, 57):
        enum = np.sort([c.frequency for c in polynomial_cycles(model, w)])
        cont = _crossings(model, d, w)
        assert cont.size == enum.size, (w, cont, enum)
        assert np.allclose(cont, enum, rtol=1e-9, atol=0), (w, cont, enum)


def test_closed_form_curve_is_minus_lco_polynomial():
    m = MODELS["other"]
    for w in (0.7, 2.3, 6.1):
        h = frequency_polynomial(m, w)[0]
        a = np.linspace(0.1, 5, 9)
        H = curve_value(a, w, m.nb, m.epsilon, m.nu0, m.pb0)
        assert np.allclose(H, -P.polyval(a, h), rtol=1e-12, atol=0)


@pytest.mark.parametrize("name", ["nb0.04", "other"])
def test_folds_are_double_roots(diagrams, name):
    model, d = MODELS[name], diagrams[name]
    assert d.folds
    for b in d.branches:
        for f in b.folds:               # the fold is a point of its branch
            assert b.omega[f.index] == f.omega and b.frequency[f.index] == f.frequency
    for f in d.folds:
        h = frequency_polynomial(model, f.omega)[0]
        scale = np.abs(h).max() * (1 + f.frequency) ** 10
        assert abs(P.polyval(f.frequency, h)) < 1e-8 * scale
        assert abs(P.polyval(f.frequency, P.polyder(h))) < 1e-8 * scale
        delta = 1e-4
        counts = [len(polynomial_cycles(model, f.omega + s * delta)) for s in (-1, 1)]
        assert abs(counts[0] - counts[1]) == 2


def test_triple_valued_stability_pattern(diagrams):
    """nb = 0.04 left branch: stable top, unstable middle between C and A (Fig. 10)."""
    left = min(diagrams["nb0.04"].branches, key=lambda b: b.omega_span[0])
    assert len(left.folds) == 2
    c_fold, a_fold = sorted(left.folds, key=lambda f: f.omega)
    i_lo, i_hi = sorted((c_fold.index, a_fold.index))
    middle = left.stable[i_lo + 2:i_hi - 1]
    assert middle.size > 3 and not middle.any()
    assert left.stable[:i_lo - 1].all()     # the top branch, coming up from omega1


def test_hysteresis_jumps():
    model = TONGUE1984
    hy = branches(GroundModel.from_paper(model), 0.5, 8.0)
    a, c = hy.jump_down, hy.jump_up
    assert a is not None and c is not None
    left = min(hy.branches, key=lambda b: b.speed_span[0])
    assert a.speed == pytest.approx(left.speed_span[1], abs=1e-6)
    assert a.direction == "increasing" and c.direction == "decreasing"
    # A lies beyond omega2: the response lands on the zero solution, stable there
    assert a.to_amplitude == 0.0 and np.isnan(a.to_frequency)
    assert np.linalg.eigvals(state_matrix(model, a.speed)).real.max() < 0
    # C -> D: D is the stable top-branch cycle at the same speed (enumeration)
    top = max(polynomial_cycles(model, c.speed - 1e-6), key=lambda cy: cy.amplitude)
    assert top.stable
    assert c.to_amplitude == pytest.approx(top.amplitude, rel=1e-4)
    assert c.to_frequency > c.from_frequency and c.to_amplitude > c.from_amplitude
    assert hy.to_dict()["jumps"][[j.kind for j in hy.jumps].index("down")]["speed"] == a.speed


@pytest.mark.parametrize("model", [TONGUE1984, MODELS["other"],
                                   PaperForm(epsilon=0.1, nu0=0.4, n0=0.05, nb=0.02)])
def test_asymptotics_against_enumeration(model):
    asy = large_speed_asymptotics(model)
    errs_c, errs_s = [], []
    for w in (1e2, 1e3, 1e4):
        cyc = polynomial_cycles(model, w).cycles
        unstable = [c for c in cyc if not c.stable]
        stable = [c for c in cyc if c.stable]
        assert unstable and stable
        errs_c.append(abs(unstable[0].amplitude * w / asy.unstable_constant - 1))
        x2 = max(c.amplitude for c in polynomial_cycles(model, 2 * w) if c.stable)
        errs_s.append(abs((x2 - stable[-1].amplitude) / w / asy.stable_slope - 1))
        assert unstable[0].frequency / w == pytest.approx(asy.unstable_ratio, rel=1e-3)
        assert stable[-1].frequency / w == pytest.approx(asy.stable_ratio, rel=1e-3)
    assert errs_c[-1] < 1e-6 and errs_s[-1] < 1e-6
    assert errs_c[0] > errs_c[-1] and errs_s[0] > errs_s[-1]


def test_bad_input():
    with pytest.raises(ModelError, match="omega_range"):
        branch_diagram(TONGUE1984, (2.0, 1.0))
    with pytest.raises(ModelError, match="nu0 must be in"):
        large_speed_asymptotics(TONGUE1984.with_(nu0=1.2))


from hypothesis import example, given, settings, strategies as st  # noqa: E402


@settings(max_examples=8, deadline=None)
# a curve ending on the range bound to round-off was traced twice (found in CI)
@example(eps=0.4, nu0=0.6731371063755072, n0=0.0625, nb=0.006675563764147724, pb0=0.0)
@given(eps=st.floats(0.01, 0.4), nu0=st.floats(0.1, 0.7), n0=st.floats(0.0, 0.1),
       nb=st.floats(0.005, 0.3), pb0=st.sampled_from([0.0, 0.4]))
def test_no_branch_missed_property(eps, nu0, n0, nb, pb0):
    """Random models: crossings of the traced branches == enumerated count (hypothesis)."""
    model = PaperForm(epsilon=eps, nu0=nu0, n0=n0, nb=nb, pb0=pb0)
    d = branch_diagram(model, (0.3, 8.0))
    for w in np.linspace(0.31, 7.97, 41):
        n_enum = len(polynomial_cycles(model, w))
        n_cont = sum(int(np.sum((b.omega[:-1] - w) * (b.omega[1:] - w) < 0))
                     for b in d.branches)
        assert n_cont == n_enum, (w, n_cont, n_enum)


def test_hysteresis_landing_on_the_lower_branch():
    """A case with fold A inside the linear band: B is a stable lower-branch cycle of
    lower frequency (the paper's Fig. 10 description), D one of higher frequency."""
    model = PaperForm(epsilon=0.2, nu0=0.3, n0=0.005, nb=0.14)
    hy = branches(GroundModel.from_paper(model), 0.5, 8.0)
    a, c = hy.jump_down, hy.jump_up
    assert a.speed > c.speed
    assert 0 < a.to_amplitude < a.from_amplitude and a.to_frequency < a.from_frequency
    beyond = [cy for cy in polynomial_cycles(model, a.speed + 1e-6) if cy.stable]
    assert any(abs(cy.amplitude - a.to_amplitude) < 1e-4 for cy in beyond)
    assert c.to_amplitude > c.from_amplitude and c.to_frequency > c.from_frequency


def test_subcritical_band_edges_are_jumps_up_from_rest(tmp_path):
    """Hammond (1974) with weak dampers: at both band edges the zero solution loses
    stability with no small stable cycle (subcritical), so hysteresis() lists a jump up
    from rest there. Oracles: the linear eigenvalues change sign at the jump speed, and
    direct enumeration just inside the band finds no stable cycle below the landing one.
    The paper's set is supercritical at both edges (a stable cycle grows from zero), so it
    has no such jump."""
    from groundres.io.reader import load_model, shipped_model_path
    from groundres.linear.eigen import max_real_part

    text = open(shipped_model_path("hammond1974_x")).read()
    text = text.replace("gear_damping_N_s_per_m = 51078.7", "gear_damping_N_s_per_m = 4000.0")
    text = text.replace("lag_damper_N_m_s_per_rad = 4067.5", "lag_damper_N_m_s_per_rad = 300.0")
    (tmp_path / "weak.toml").write_text(text)
    weak = load_model(tmp_path / "weak.toml")
    # in the paper's scaled units, so that the enumeration below speaks the same units
    model = GroundModel.from_paper(weak.paper, speed_range=weak.to_omega(weak.speed_range))
    edges = [j for j in branches(model).jumps if j.from_amplitude == 0.0]
    assert [j.direction for j in edges] == ["increasing", "decreasing"]
    for j in edges:
        into = 1e-5 if j.direction == "increasing" else -1e-5
        w = j.speed
        assert max_real_part(weak.paper, w - into) < 0 < max_real_part(weak.paper, w + into)
        stable = sorted(c.amplitude for c in polynomial_cycles(weak.paper, w + into).cycles
                        if c.stable)
        assert stable and stable[0] > 0.1
        assert j.to_amplitude == pytest.approx(stable[0], rel=0.02)
    paper = branches(GroundModel.from_paper(TONGUE1984), 0.5, 8.0)
    assert not [j for j in paper.jumps if j.from_amplitude == 0.0]


def test_harmonic_branches_include_a_pair_born_where_rest_is_stable():
    """tongue1984 by harmonic balance over 0.5-8: its unstable band (0.98-1.64) took every
    seed of the continuation, and the branch pair born at the fold near omega~ 3.2, where
    rest is stable, was missing (it was there over 2-8, a range without a band). Oracles:
    the polynomial method's two branches over the same range, and harmonic balance's own
    two cycles at omega~ 4 (limit_cycles), which must lie on the traced branch."""
    from groundres import example, limit_cycles

    t = example("tongue1984")
    hb = branches(t, 0.5, 8.0, method="hb", jumps=False)
    poly = branches(t, 0.5, 8.0, method="polynomial", jumps=False)
    assert len(hb.branches) == len(poly.branches) == 2
    right = max(hb.branches, key=lambda b: b.speed.max())
    assert right.speed.min() < 4.0 < right.speed.max()
    for c in limit_cycles(t, 4.0, method="hb").cycles:
        k = np.argsort(np.abs(right.speed - 4.0))
        near = right.amplitude[k[:6]]
        assert np.min(np.abs(near - c.amplitudes["x"])) < 0.02 * c.amplitudes["x"]


@pytest.mark.parametrize("method", ["polynomial", "hb", "el"])
@pytest.mark.parametrize("options, match", [
    ({"jumps": "no"}, "jumps must be True or False, got 'no'"),
    ({"n_seeds": -1}, "n_seeds must be an integer >= 2, got -1"),
    ({"n_seeds": 0}, "n_seeds must be an integer >= 2, got 0"),
    ({"n_seeds": 2.5}, "n_seeds must be an integer >= 2, got 2.5"),
    ({"ds_max": -1}, r"ds_max must be in \(0, inf\), got -1"),
])
def test_bad_options_are_one_check_for_every_method(method, options, match):
    """A review: jumps="no" (a truthy string) was taken as True; n_seeds=-1 was accepted by
    harmonic balance (no seed is taken inside a band) while the polynomial route refused
    n_seeds=0; ds_max=-1 ran to a long FAILED message. Oracle: the docstring's types
    and ranges, the same for every method, before anything is traced."""
    g = GroundModel.from_paper(TONGUE1984)
    with pytest.raises(ModelError, match=match):
        branches(g, 1.0, 2.0, method=method, **options)


def test_a_branch_traced_one_way_is_not_listed_twice():
    """Oracle: the same range traced both ways (direction None), which finds one branch
    over 25.13-29.32 rad/s on hammond1974_hydraulic 240-280 rpm. Upwards only, the seed at
    the band centre and the one below it each traced it, and it was listed twice
    (25.13-29.32 and 27.23-29.32)."""
    from groundres import branches, example

    g = example("hammond1974_hydraulic")
    both = branches(g, rpm=(240, 280), method="hb")
    up = branches(g, rpm=(240, 280), method="hb", direction=1)
    assert len(both.branches) == 1 and len(up.branches) == 1
    assert up.branches[0].speed.min() == pytest.approx(both.branches[0].speed.min(), rel=1e-9)
    assert up.branches[0].speed.max() == pytest.approx(both.branches[0].speed.max(), rel=1e-9)
