"""The characteristic equation printed after Eq. (27) of Tongue (1984), checked symbolically.

Oracle: the determinant of the 3x3 algebraic system obtained by substituting
``x~ = X e^{i a tau}``, ``eta~ = H e^{i a tau}``, ``phi~ = Phi e^{i a tau}`` into
Eqs. (22), (23) and (27), derived here with sympy from the equations of motion
(not from the package), compared term by term (each power of a, real and
imaginary part) with the polynomial transcribed from the paper's text. Exact
symbolic equality: tolerance zero.

What the comparison shows (table in docs/describing_function.md):

- overall sign: the printed real part ``a^6 (1 - eps) - ...`` is ``-Re Delta``;
- imaginary part: the printed ``-i [a^5 (4X/3pi) + ...]`` is ``-i Im(Delta) / (2a)``,
  i.e. the common factor 2a of ``Im Delta`` is divided out (an unstated
  normalisation; same zero set for a > 0), so the printed equation is not a
  constant multiple of the determinant;
- real part, terms a^6, a^5, a^4, a^3, a^2, a^0: all six agree;
- imaginary part, terms a^5 ... a^0: all six agree;
- blade coupling: Eq. (11) prints ``2 w (2 nb + i a)``; the printed polynomial
  only follows with ``2 w (nb + i a)`` (from Eqs. 8, 9, 22, 23); with the
  printed (11) six of the twelve terms differ (real a^0, a^2, a^3; imaginary
  a^0, a^1, a^2; the constant becomes ``-ws2^2 - 16 w^2 nb^2``): every term
  that contains nb together with omega.

So, contrary to the expectation in ``PAPER_NOTES.md``, no individual term of the
printed characteristic equation is wrong once the sign and the factor 2a of its
imaginary part are known; the slip is in Eq. (11), and the printed polynomial is
the evidence that the author computed with the correct coupling. The package's
``Delta(s, c) = R0(s) + c R1(s)`` is checked against the same derivation.
"""

import numpy as np
import pytest
import sympy as sp

from groundres import PaperForm
from groundres.nonlinear.residual import lco_residual
from groundres.model.multiblade import affine_characteristic

a, X, nb, n0, w, ws2, eps = sp.symbols("a X n_b n_0 omega omega_s2 epsilon", real=True)
PI = sp.pi


def _system(coupling):
    """Matrix of Eqs. (27), (23), (22) for ``q = (X, H, Phi) e^{i a tau}``."""
    s = sp.I * a
    c = 2 * n0 + 8 * a * X / (3 * PI)                       # Eq. (27)
    lag = s ** 2 + 2 * nb * s + ws2
    return sp.Matrix([
        [s ** 2 + c * s + 1, -s ** 2, 0],                    # Eq. (27)
        [-eps * s ** 2, lag, -coupling(s)],                  # Eq. (23)
        [0, coupling(s), lag],                               # Eq. (22)
    ])


def _derived(coupling=lambda s: 2 * w * (s + nb)):
    det = sp.expand(_system(coupling).det())
    return sp.expand(sp.re(det)), sp.expand(sp.im(det))


# Transcribed from the text after Eq. (27): printed = REAL - i * BRACKET.
PRINTED_REAL = (
    a ** 6 * (1 - eps) - a ** 5 * (32 * nb * X / (3 * PI))
    - a ** 4 * (4 * w ** 2 + 4 * nb * (2 * n0 + nb) + 1 + ws2 * (2 - eps))
    + a ** 3 * (ws2 + 2 * w ** 2) * (32 * X * nb / (3 * PI))
    + a ** 2 * (ws2 * (2 + ws2 + 8 * n0 * nb) + 4 * nb ** 2
                + 4 * w ** 2 * (1 + nb ** 2 + 4 * nb * n0))
    - ws2 ** 2 - 4 * w ** 2 * nb ** 2)
PRINTED_BRACKET = (
    a ** 5 * (4 * X / (3 * PI)) + a ** 4 * (nb * (2 - eps) + n0)
    - a ** 3 * (2 * nb ** 2 + ws2 + 2 * w ** 2) * (8 * X / (3 * PI))
    - 2 * a ** 2 * (ws2 * (n0 + nb) + nb * (1 + 2 * n0 * nb) + 2 * w ** 2 * (nb + n0))
    + a * (ws2 ** 2 + 4 * nb ** 2 * w ** 2) * (4 * X / (3 * PI))
    + ws2 * (ws2 * n0 + 2 * nb) + 4 * nb * w ** 2 * (1 + nb * n0))


def _coeff(expr, k):
    return sp.expand(expr).coeff(a, k)


@pytest.fixture(scope="module")
def derived():
    return _derived()


@pytest.mark.parametrize("power", [6, 5, 4, 3, 2, 1, 0])
def test_real_part_terms_agree(derived, power):
    re, _ = derived
    assert sp.simplify(_coeff(PRINTED_REAL, power) - _coeff(-re, power)) == 0


@pytest.mark.parametrize("power", [5, 4, 3, 2, 1, 0])
def test_imaginary_part_terms_agree_after_dividing_by_2a(derived, power):
    """Printed bracket = Im(Delta) / (2 a): the a-power shifts by one."""
    _, im = derived
    assert _coeff(im, 0) == 0                     # the factor a is really common
    assert sp.simplify(_coeff(PRINTED_BRACKET, power) - _coeff(im, power + 1) / 2) == 0


def test_printed_equation_is_not_a_constant_multiple_of_the_determinant(derived):
    """The 1/(2a) is on the imaginary part only: the ratio printed/Delta varies."""
    re, im = derived
    printed = PRINTED_REAL - sp.I * PRINTED_BRACKET
    ratio = printed / (re + sp.I * im)
    point = {X: 0.7, nb: 0.05, n0: 0.02, w: 1.5, eps: 0.2, ws2: -2.0}
    r1 = complex(ratio.subs({**point, a: 0.9}))
    r2 = complex(ratio.subs({**point, a: 1.3}))
    assert abs(r1 - r2) > 1e-3 * abs(r1)


def test_printed_eq11_coupling_is_inconsistent_with_the_printed_polynomial():
    """With Eq. (11) as printed, 2 w (2 nb + i a), the terms no longer match."""
    re, im = _derived(lambda s: 2 * w * (s + 2 * nb))
    wrong_real = [k for k in range(7)
                  if sp.simplify(_coeff(PRINTED_REAL, k) + _coeff(re, k)) != 0]
    wrong_imag = [k for k in range(6)
                  if sp.simplify(_coeff(PRINTED_BRACKET, k) - _coeff(im, k + 1) / 2) != 0]
    assert wrong_real == [0, 2, 3] and wrong_imag == [0, 1, 2]
    assert sp.expand(-_coeff(re, 0)) == sp.expand(-ws2 ** 2 - 16 * w ** 2 * nb ** 2)


def test_package_determinant_equals_the_derivation(derived):
    """``affine_characteristic`` and ``lco_residual`` against the sympy determinant."""
    re, im = derived
    model = PaperForm(epsilon=0.23, nu0=0.37, n0=0.031, nb=0.057, pb0=0.2)
    omega, amp, freq = 1.7, 0.83, 1.13
    subs = {a: freq, X: amp, nb: model.nb, n0: model.n0, w: omega, eps: model.epsilon,
            ws2: float(model.omega_s2(omega))}
    want = complex(sp.N(re.subs(subs), 30)) + 1j * complex(sp.N(im.subs(subs), 30))
    f1, f2 = lco_residual(model, omega, amp, freq)
    assert f1 + 1j * f2 == pytest.approx(want, rel=1e-13)
    r0, r1 = affine_characteristic(model, omega)
    c = 2 * model.n0 + 8 * freq * amp / (3 * np.pi)
    s = 1j * freq
    got = np.polyval(r0[::-1], s) + c * np.polyval(r1[::-1], s)
    assert got == pytest.approx(want, rel=1e-13)
