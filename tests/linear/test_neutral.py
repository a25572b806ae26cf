"""A/B coefficients of Eqs. (13)-(14) and the neutral curve of Fig. 4.

Oracles
-------
* sympy: the determinant of ``-a^2 M + i a C + K`` built here symbolically from
  Eqs. (7)-(9) as printed in the paper (coupling from Eq. 8), split into real and
  imaginary parts, against the closed forms coded in ``linear_poly``; compared
  at random parameter points (relative tolerance 1e-11, round-off of sums of
  terms up to ~1e3).
* the paper's printed characteristic equation after Eq. (27) at X~ = 0,
  transcribed from the OCR text, must equal Eqs. (13)-(14) (same tolerance).
* the eigenvalue route: at every neutral point found by the polynomial route a
  root of ``Delta`` lies on the imaginary axis (|Re s| < 1e-9) at the neutral
  frequency, and the number of unstable roots changes across it.
* the band edges omega~1, omega~2 by the paper's route (omega~ altered until
  Eqs. 13 and 14 hold) against the eigenvalue band finder, 1e-9;
* the required damping (peak of the neutral curve) against the band finder.
"""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from groundres import PaperForm
from groundres.linear.eigen import eigenvalues
from groundres.linear.bands import unstable_bands
from groundres.linear.neutral import ab_coefficients, eq13_residuals, neutral_curve, neutral_nb, neutral_speeds, required_blade_damping

A_, W_, NB_, N0_, EPS_, WS2_ = sp.symbols("a w nb n0 eps ws2", real=True)


def _sympy_ab():
    """Real and imaginary parts of det(-a^2 M + i a C + K), Eqs. (10)-(12) re-derived."""
    s = sp.I * A_
    mass = sp.Matrix([[1, -1, 0], [-EPS_, 1, 0], [0, 0, 1]])
    damp = sp.Matrix([[2 * N0_, 0, 0], [0, 2 * NB_, -2 * W_], [0, 2 * W_, 2 * NB_]])
    stiff = sp.Matrix([[1, 0, 0], [0, WS2_, -2 * W_ * NB_], [0, 2 * W_ * NB_, WS2_]])
    det = sp.expand((s ** 2 * mass + s * damp + stiff).det())
    re, im = sp.expand(sp.re(det)), sp.expand(sp.im(det))
    a_coef = sp.Poly(-re, A_).all_coeffs()[::-2]           # a^0, a^2, a^4, a^6
    b_coef = sp.Poly(sp.expand(im / (2 * A_)), A_).all_coeffs()[::-2]
    args = (W_, NB_, N0_, EPS_, WS2_)
    return (sp.lambdify(args, a_coef[::-1]), sp.lambdify(args, b_coef[::-1]))


SYMPY_A, SYMPY_B = _sympy_ab()


def _paper_printed(w, nb, n0, eps, ws2):
    """Coefficients of the printed equation after Eq. (27) with X~ = 0 (OCR text)."""
    a = (1 - eps,
         -(4 * w ** 2 + 4 * nb * (2 * n0 + nb) + 1 + ws2 * (2 - eps)),
         ws2 * (2 + ws2 + 8 * n0 * nb) + 4 * nb ** 2 + 4 * w ** 2 * (1 + nb ** 2 + 4 * nb * n0),
         -ws2 ** 2 - 4 * w ** 2 * nb ** 2)
    b = (nb * (2 - eps) + n0,
         -2 * (ws2 * (n0 + nb) + nb * (1 + 2 * n0 * nb) + 2 * w ** 2 * (nb + n0)),
         ws2 * (ws2 * n0 + 2 * nb) + 4 * nb * w ** 2 * (1 + nb * n0))
    return a, b


params = st.fixed_dictionaries({
    "epsilon": st.floats(0.001, 0.9), "nu0": st.floats(0.0, 1.5), "n0": st.floats(0.0, 1.0),
    "nb": st.floats(0.0, 1.0), "pb0": st.floats(0.0, 2.0)})


@settings(max_examples=60, deadline=None)
@given(params, st.floats(0.05, 8.0))
def test_ab_match_sympy_derivation_and_printed_equation(p, w):
    model = PaperForm(**p)
    a, b = ab_coefficients(model, w)
    ws2 = float(model.omega_s2(w))
    args = (w, p["nb"], p["n0"], p["epsilon"], ws2)
    pa, pb = _paper_printed(*args)
    for got, ref in ((a, SYMPY_A(*args)), (b, SYMPY_B(*args)), (a, pa), (b, pb)):
        ref = np.array(ref, dtype=float)
        assert np.allclose(got, ref, rtol=1e-11, atol=1e-11 * (1 + np.abs(ref).max()))


@settings(max_examples=30, deadline=None)
@given(params, st.floats(0.05, 8.0), st.floats(0.0, 3.0))
def test_ab_reproduce_delta_on_imaginary_axis(p, w, a):
    """-Re Delta(i a) = A(a^2), Im Delta(i a) = 2 a B(a^2) (Delta from multiblade)."""
    from groundres.model.multiblade import determinant

    model = PaperForm(**p)
    (a1, a2, a3, a4), (b1, b2, b3) = ab_coefficients(model, w)
    d = determinant(model, w, a)
    u = a * a
    scale = 1 + abs(a1) * u ** 3 + abs(a2) * u ** 2 + abs(a3) * u + abs(a4)
    assert abs(-d.real - (((a1 * u + a2) * u + a3) * u + a4)) < 1e-11 * scale
    assert abs(d.imag - 2 * a * ((b1 * u + b2) * u + b3)) < 1e-11 * scale * (1 + a)


LIGHT = PaperForm(epsilon=0.02, nu0=0.3, n0=0.05, nb=0.1)
STRONG = PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04)


@pytest.mark.parametrize("model", [LIGHT, STRONG, LIGHT.with_(pb0=0.4)])
def test_neutral_points_are_eigenvalues_on_the_imaginary_axis(model):
    curve = neutral_curve(model, np.linspace(0.4, 4.0, 37), nb_max=3.0)
    found = 0
    for w, nbs, freqs in zip(curve.omega, curve.nb, curve.frequency):
        for nb, a in zip(nbs, freqs):
            if not np.isfinite(nb):
                continue
            found += 1
            m = model.with_(nb=float(nb))
            roots = eigenvalues(m, float(w))
            k = np.argmin(np.abs(roots - 1j * a))
            assert abs(roots[k].real) < 1e-9 and abs(roots[k].imag - a) < 1e-7
            # the count of unstable roots changes across a neutral point
            below = (eigenvalues(model.with_(nb=nb * (1 - 1e-5)), float(w)).real > 0).sum()
            above = (eigenvalues(model.with_(nb=nb * (1 + 1e-5)), float(w)).real > 0).sum()
            assert below != above
    assert found >= 20


def test_eq13_residual_vanishes_at_neutral_point():
    nbs, freqs = neutral_nb(LIGHT, 1.43)
    assert nbs.size >= 1
    u, r = eq13_residuals(LIGHT, 1.43, nbs[-1])
    k = np.nanargmin(np.abs(u - freqs[-1] ** 2))
    assert abs(r[k]) < 1e-12


@pytest.mark.parametrize("model", [LIGHT, LIGHT.with_(n0=0.1, epsilon=0.05)])
def test_required_damping_is_the_stability_threshold(model):
    nb_req, w_peak = required_blade_damping(model, 0.7, 3.0)
    assert 1.0 < w_peak < 2.0
    assert unstable_bands(model.with_(nb=nb_req * (1 + 1e-6)), 0.7, 3.0) == []
    bands = unstable_bands(model.with_(nb=nb_req * (1 - 1e-4)), 0.7, 3.0)
    assert len(bands) == 1 and bands[0].low < w_peak < bands[0].high


@pytest.mark.parametrize("model", [LIGHT, LIGHT.with_(nb=0.05, pb0=0.3), STRONG,
                                   PaperForm(epsilon=0.04, nu0=0.25, n0=0.025, nb=0.04)])
def test_band_edges_by_the_papers_route(model):
    speeds, freqs = neutral_speeds(model, 0.3, 6.0)
    edges = [e for b in unstable_bands(model, 0.3, 6.0) for e in (b.low, b.high)]
    assert edges
    for e in edges:
        k = np.argmin(np.abs(speeds - e))
        assert abs(speeds[k] - e) < 1e-9
        roots = eigenvalues(model, e)
        assert np.abs(roots - 1j * freqs[k]).min() < 1e-7
