"""Deutsch's light-damping criterion against the exact requirement.

Oracles and tolerances
----------------------
* the resonance condition ``omega - omega_b(omega) = 1`` solved by Brent's
  method (1e-12) against the closed form, and ``nu0 / (1 - nu0)`` for pb0 = 0;
* the two-mode equation against the exact roots of Delta at resonance: the
  error of the approximate root shrinks faster than the root's distance from
  the uncoupled frequency (ratio -> 0 as parameters scale down);
* the exact requirement (peak of the neutral curve, Eqs. 13-14) against the
  closed form ``eps / (8 omega_b,res n0)`` in the light-damping limit
  ``eps = t``, ``n0 = sqrt(t / (8 omega_b,res))`` (so nb ~ n0): the relative
  error must fall with t and roughly halve when t halves (measured: -1.6e-2 at
  t = 0.08 down to -2.3e-4 at t = 0.00125, first order in t);
* the two-mode band against the exact band: edge errors fall with the damping.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import brentq

from groundres import ModelError, PaperForm
from groundres.linear.deutsch import deutsch_band, deutsch_comparison, deutsch_nb, deutsch_product, resonance_speed
from groundres.linear.eigen import eigenvalues
from groundres.linear.bands import unstable_bands


@settings(max_examples=40, deadline=None)
@given(st.floats(0.0, 0.9), st.floats(0.0, 0.95))
def test_resonance_speed_solves_the_coalescence(nu0, pb0):
    model = PaperForm(epsilon=0.05, nu0=nu0, n0=0.05, nb=0.05, pb0=pb0)
    w, wb = resonance_speed(model)
    f = lambda x: x - math.sqrt(pb0 ** 2 + nu0 ** 2 * x * x) - 1.0  # noqa: E731
    assert abs(w - brentq(f, 1.0, 1e3, xtol=1e-14)) < 1e-10 * w
    assert abs(wb - math.sqrt(float(model.omega_b2(w)))) < 1e-10 * (1 + wb)


def test_resonance_without_lag_spring():
    model = PaperForm(epsilon=0.05, nu0=0.3, n0=0.05, nb=0.05)
    w, wb = resonance_speed(model)
    assert w == pytest.approx(1 / 0.7, rel=1e-14) and wb == pytest.approx(0.3 / 0.7, rel=1e-14)
    assert deutsch_product(model) == pytest.approx(0.05 * 0.7 / (8 * 0.3), rel=1e-14)


def test_two_mode_equation_approaches_exact_roots():
    ratios = []
    for scale in (1.0, 0.25, 0.0625):
        model = PaperForm(epsilon=0.04 * scale, nu0=0.3, n0=0.05 * math.sqrt(scale),
                           nb=0.07 * math.sqrt(scale))
        w, wb = resonance_speed(model)
        # ((a - 1) - i n0)((a - 1) - i nb) = -eps / (8 wb) at exact resonance
        u = np.roots([1.0, -1j * (model.n0 + model.nb),
                      -model.n0 * model.nb + model.epsilon / (8 * wb)])
        approx = 1j * (1.0 + u)                      # s = i a
        exact = eigenvalues(model, w)
        err = max(np.abs(exact - s).min() for s in approx)
        ratios.append(err / np.abs(u).max())
    # relative error ~ sqrt(scale): halves each time the parameters scale by 1/4
    assert ratios[0] > ratios[1] > ratios[2] and ratios[2] < 0.35 * ratios[0]


def test_closed_form_error_vanishes_in_light_damping_limit():
    base = PaperForm(epsilon=0.02, nu0=0.3, n0=0.05, nb=0.1)
    _, wb = resonance_speed(base)
    t = np.array([0.04, 0.02, 0.01, 0.005])
    table = deutsch_comparison(base, t, np.sqrt(t / (8 * wb)))
    err = np.abs(table.relative_error)
    assert np.all(np.diff(err) < 0)
    assert np.all((err[:-1] / err[1:] > 1.6) & (err[:-1] / err[1:] < 2.5))
    assert err[-1] < 1e-3
    # the exact requirement really is the threshold (independent band finder)
    m = base.with_(epsilon=float(t[1]), n0=float(table.n0[1]))
    assert len(unstable_bands(m.with_(nb=float(table.nb_exact[1]) * (1 + 1e-6)), 0.7, 3.0)) == 0
    assert unstable_bands(m.with_(nb=float(table.nb_exact[1]) * (1 - 1e-3)), 0.7, 3.0)
    assert set(table.to_dict()) >= {"nb_deutsch", "nb_exact", "relative_error"}


def test_two_mode_band_converges_to_exact_band():
    errs = []
    for e, d in ((0.02, 0.05), (0.005, 0.02), (0.001, 0.01)):
        model = PaperForm(epsilon=e, nu0=0.3, n0=d, nb=d)
        lo, hi = deutsch_band(model)
        exact = unstable_bands(model, 0.5, 3.0)
        assert len(exact) == 1
        errs.append(max(abs(lo - exact[0].low), abs(hi - exact[0].high))
                    / (exact[0].high - exact[0].low))
    assert errs[0] > errs[1] > errs[2] and errs[2] < 0.02
    stable = PaperForm(epsilon=0.001, nu0=0.3, n0=0.05, nb=0.05)
    band = deutsch_band(stable)
    assert not band and not band.unstable and np.isnan(band.low)


def test_bad_input():
    with pytest.raises(ModelError, match="nu0 must be < 1"):
        resonance_speed(PaperForm(epsilon=0.1, nu0=1.2, n0=0.1, nb=0.1))
    with pytest.raises(ModelError, match="n0 must be in"):
        deutsch_nb(PaperForm(epsilon=0.1, nu0=0.3, n0=0.0, nb=0.1))
