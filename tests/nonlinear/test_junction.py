"""The branch junction nb~_crit and the Fig. 13 curve.

Oracles:
* independent construction: at the junction lco's polynomial h(a; omega)
  (built from products of the multiblade polynomials) has a double root in a
  and dh/domega = 0 (central differences of lco's h in omega, relative 1e-6);
* topology by continuation (a different method): 1 % below nb~_crit a single
  limit-cycle branch runs from the left branch to the end of the range; 1 %
  above it no branch runs across the junction speed.
  Checked for two fuselage dampings n0~ (the paper: n0 does not move it);
* Newton from different starts agrees to 1e-12 (the 1e-6 requirement);
* Fig. 13: rows for several n0 equal; the straight line fits within 10 %
  of the nb range over eps in [0.01, 0.1] ("quite linear");
* published value: for the paper set nb~_crit lies in (0.036, 0.037).
"""

import numpy as np
import pytest
from numpy.polynomial import polynomial as P

from groundres.nonlinear.polynomial_branches import branch_diagram
from groundres.nonlinear.junction import branch_junction, junction_curve
from groundres.nonlinear.polynomial import frequency_polynomial
from groundres.model.paper_form import PaperForm
from groundres.paper.parameters import TONGUE1984

CASES = [TONGUE1984, PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04),
         PaperForm(epsilon=0.1, nu0=0.45, n0=0.05, nb=0.1),
         PaperForm(epsilon=0.05, nu0=0.3, n0=0.01, nb=0.04, pb0=0.3)]


@pytest.mark.parametrize("model", CASES)
def test_junction_is_a_singular_point_of_lcos_curve(model):
    jn = branch_junction(model)
    assert jn.success and jn.status.code == "converged", jn.message
    m = model.with_(nb=jn.nb)
    h = frequency_polynomial(m, jn.omega)[0]
    scale = np.abs(h).max() * (1 + jn.frequency) ** 10
    assert abs(P.polyval(jn.frequency, h)) < 1e-9 * scale
    assert abs(P.polyval(jn.frequency, P.polyder(h))) < 1e-9 * scale
    dw = 1e-5
    dh = (P.polyval(jn.frequency, frequency_polynomial(m, jn.omega + dw)[0])
          - P.polyval(jn.frequency, frequency_polynomial(m, jn.omega - dw)[0])) / (2 * dw)
    other = (P.polyval(jn.frequency, frequency_polynomial(m, jn.omega + 0.01)[0])
             - P.polyval(jn.frequency, frequency_polynomial(m, jn.omega - 0.01)[0])) / 0.02
    assert abs(dh) < 1e-6 * abs(other) + 1e-9 * scale


def test_newton_starts_agree_and_n0_is_irrelevant():
    base = branch_junction(TONGUE1984)
    seed = (base.frequency * 1.1, base.omega * 0.9, base.nb * 1.3)
    # n0 so large that c = 2 n0 + c_eq cannot be met at the junction (X would be < 0)
    again = branch_junction(TONGUE1984.with_(n0=base.c_total, nb=0.3), seed=seed)
    assert again.nb == pytest.approx(base.nb, rel=1e-12)
    assert again.omega == pytest.approx(base.omega, rel=1e-12)
    assert base.amplitude > 0 and np.isnan(again.amplitude)   # n0 only moves X
    assert "no limit cycle reaches it" in again.message


def _spans(model, nb):
    d = branch_diagram(model.with_(nb=nb), (0.5, 6.0), ds_max=0.02)
    return [b.omega_span for b in d.branches]


@pytest.mark.parametrize("n0", [0.01, 0.03])
def test_topology_changes_at_the_junction_for_any_n0(n0):
    model = TONGUE1984.with_(n0=n0)
    jn = branch_junction(model)
    below = _spans(model, jn.nb * 0.99)
    above = _spans(model, jn.nb * 1.01)
    assert any(lo < jn.omega - 0.3 and hi >= 6.0 - 1e-9 for lo, hi in below)
    assert not any(lo < jn.omega - 0.3 and hi > jn.omega + 0.1 for lo, hi in above)


def test_paper_value():
    jn = branch_junction(TONGUE1984)
    assert 0.036 < jn.nb < 0.037


def test_fig13_curve_linear_and_n0_free():
    eps = np.linspace(0.01, 0.1, 10)
    jc = junction_curve(TONGUE1984, eps, n0_values=[0.0, 0.03, 0.1])
    assert jc.success
    assert np.allclose(jc.nb, jc.nb[0], rtol=1e-10)
    assert np.all(np.diff(jc.nb[0]) > 0)
    assert jc.max_residual < 0.1 * (jc.nb[0].max() - jc.nb[0].min())
    at = jc.nb[0][np.argmin(abs(eps - TONGUE1984.epsilon))]
    single = branch_junction(TONGUE1984.with_(epsilon=float(eps[np.argmin(
        abs(eps - TONGUE1984.epsilon))]))).nb
    assert at == pytest.approx(single, rel=1e-10)
    assert jc.to_dict()["slope"] == jc.slope


def test_failure_is_reported():
    jn = branch_junction(TONGUE1984, seed=(0.01, 0.01, 0.0), max_iter=3)
    assert not jn.success and "did not converge" in jn.message


def test_the_junction_records_its_method():
    """CHANGELOG 0.2: every question records its method in its result; BranchJunction had
    none. junction() answers by the paper's polynomial route (the singular point of the
    describing function's curve, branch_junction), as `critical --json` says ("method":
    "polynomial"). Oracle: that route's own answer and the command's JSON."""
    import io
    import json
    from contextlib import redirect_stdout

    from groundres import example, junction
    from groundres.cli import main

    jn = junction(example("tongue1984"))
    assert jn.method == "polynomial" and jn.to_dict()["method"] == "polynomial"
    assert jn.nb == branch_junction(TONGUE1984).nb
    out = io.StringIO()
    with redirect_stdout(out):
        main(["critical", "--example", "tongue1984", "--json"])
    assert json.loads(out.getvalue())["method"] == jn.method


def test_the_junction_dict_is_strict_json_where_no_cycle_meets_it():
    """With c <= 2 n0~ the curves cross where no limit cycle exists: the amplitude is NaN
    (documented), and to_dict() wrote NaN, which strict JSON refuses; it is None there, as
    in every other result's dict."""
    import json
    import math

    from groundres.model.paper_form import PaperForm
    from groundres.nonlinear.junction import branch_junction

    j = branch_junction(PaperForm(epsilon=0.2, nu0=0.3, n0=0.7, nb=0.04))
    assert j.success and j.c_total <= 2 * 0.7 and math.isnan(j.amplitude)
    d = json.loads(json.dumps(j.to_dict(), allow_nan=False))
    assert d["amplitude"] is None and d["nb"] == j.nb


def test_an_unknown_option_is_named_with_the_options():
    """gr.junction(t, bogus=1) was a TypeError naming the internal branch_junction() (a
    review). Oracle: branch_junction's keyword parameters, listed as the other **options
    functions list theirs; a known option still reaches it."""
    from groundres import ModelError, example, junction

    t = example("tongue1984")
    with pytest.raises(ModelError, match=r"bogus: not an option of junction \(its options: "
                                         r"seed, tol, max_iter\)"):
        junction(t, bogus=1)
    assert junction(t, max_iter=60).nb == branch_junction(t.paper).nb
