"""The inferred parameter set of Tongue (1984), Figs. 9-13.

Oracles: the paper's own statements (PAPER_NOTES "Quantitative statements"),
each checked at the shipped set with the tolerance stated in
:func:`groundres.paper.parameters.statement_rows` (junction interval exact; "about"
values +-0.1, which is the reading precision of a printed figure doubled;
asymptotic exponent -1 +- 0.02). The dimensional statements cannot be checked
(the paper prints no dimensional data) and are reported as such. The fit is
reproduced from scratch and must return the shipped constants (relative 1e-6:
they are stored to 8 significant digits).
"""

import pytest

from groundres.io.reader import example
from groundres.paper.parameters import TONGUE1984, fit_paper_parameters, omega2, paper_features, statement_rows


@pytest.fixture(scope="module")
def rows():
    return statement_rows(TONGUE1984)


def test_every_checkable_statement_holds(rows):
    assert len(rows) >= 12
    failed = [r.statement for r in rows if r.holds is False]
    # the one documented disagreement: blade lag at nb~ = 0.02 (762 deg vs 360 deg)
    assert failed == ["nb~ = 0.02: blade lag 0 to 360 deg (check)"], failed
    unknown = [r for r in rows if r.holds is None]
    assert len(unknown) == 1 and "fixes gamma, kappa" in unknown[0].statement
    assert all(set(r.to_dict()) == {"statement", "paper", "reproduced", "holds"} for r in rows)


def test_sharp_statements_numerically():
    f = paper_features(TONGUE1984)
    assert 0.036 < f["nb_junction"] < 0.037
    assert f["nb_junction"] == pytest.approx(0.0365, abs=1e-7)
    assert f["omega_left_end"] == pytest.approx(1.8, abs=0.1)
    assert f["omega_right_start"] == pytest.approx(3.1, abs=0.1)
    assert omega2(TONGUE1984) == pytest.approx(1.6, abs=0.05)
    assert f["omega1"] < f["omega2"] < f["omega_left_end"] < f["omega_right_start"]


def test_example_is_the_paper_set():
    ex = example("tongue1984")
    assert ex.paper == TONGUE1984
    assert TONGUE1984.pb0 == 0.0 and TONGUE1984.nb == 0.04


def test_fit_reproduces_the_shipped_constants():
    fit = fit_paper_parameters()
    assert fit.success, fit.message
    assert fit.epsilon == pytest.approx(TONGUE1984.epsilon, rel=1e-6)
    assert fit.nu0 == pytest.approx(TONGUE1984.nu0, rel=1e-6)
    assert fit.n0 == pytest.approx(TONGUE1984.n0, rel=1e-6)
    lo, hi = fit.features["n0_interval"]
    assert lo < TONGUE1984.n0 < hi
    assert all(abs(r) < 2.0 for r in fit.residuals)     # within 0.1 of each "about" value
