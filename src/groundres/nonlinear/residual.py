"""The paper's route to a limit cycle: f1 = f2 = 0 by Newton-Raphson from a start.

With ``x~ = X~ e^{i a~ tau}`` substituted in Eqs. (22), (23), (27) the
characteristic equation after Eq. (27) is ``Delta(i a, c) = 0`` with
``c = 2 n0~ + c_eq(a~ X~)`` (``8 a X / (3 pi)`` for the paper's damper, Eq. 24).
Its real and imaginary parts are f1 and f2. (The printed equation is
``-Re Delta + i (-Im Delta) / (2 a)``, see ``tests/nonlinear/test_printed_polynomial.py``:
the same zero set for a > 0.) The Jacobian of the Newton step after Eq. (27),

    J = [[df1/dX, df1/da], [df2/dX, df2/da]],
    dDelta/dX = c_eq'(V) a R1(i a),
    dDelta/da = i (R0'(i a) + c R1'(i a)) + c_eq'(V) X R1(i a),     V = a X,

is analytic here (``R0``, ``R1`` of :func:`groundres.model.multiblade.affine_characteristic`,
evaluated in their factored closed form).
:func:`newton_lco` is the paper's iteration; :func:`groundres.nonlinear.polynomial.polynomial_cycles`
needs no start and finds every solution.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as P

from ..validation import check_int, check_real
from ..errors import ModelError
from ..numerics.newton import newton
from ..status import Status
from ..model.paper_form import PaperForm
from ..model.multiblade import affine_characteristic

__all__ = ["lco_residual", "lco_jacobian", "residual_scale", "newton_lco", "NewtonLco"]


def _parts(model: PaperForm, omega: float, amplitude: float, frequency: float):
    """``R0, R1, R0', R1'`` at ``s = i a`` in closed form, and ``c``, ``V``.

    ``R1 = s Q``, ``R0 = (s^2 + 1) Q - eps s^4 D``, ``Q = D^2 + G^2``,
    ``D = s^2 + 2 nb s + ws2``, ``G = 2 w (s + nb)`` (see :mod:`groundres.model.multiblade`).
    """
    model.require_isotropic("the limit-cycle equations f1, f2")
    if model.n_blades < 3:
        raise ModelError(f"n_blades must be >= 3 for f1, f2 (multiblade Eqs. 22-23), "
                         f"got {model.n_blades}")
    w, x, a = float(omega), float(amplitude), float(frequency)
    s = 1j * a
    ws2 = model.pb0 ** 2 + w * w * (model.nu0 ** 2 - 1.0)
    d = s * s + 2.0 * model.nb * s + ws2
    g = 2.0 * w * (s + model.nb)
    q = d * d + g * g
    dq = 2.0 * d * (2.0 * s + 2.0 * model.nb) + 4.0 * w * g
    s4 = s ** 4
    r0 = (s * s + 1.0) * q - model.epsilon * s4 * d
    dr0 = 2.0 * s * q + (s * s + 1.0) * dq - model.epsilon * (
        4.0 * s ** 3 * d + s4 * (2.0 * s + 2.0 * model.nb))
    v = abs(a * x)
    # at V = 0 the describing function is its limit V -> 0+ (0 for v|v|)
    ceq = float(model.damper.equivalent_damping(max(v, 1e-300)))
    return r0, s * q, dr0, q + s * dq, 2.0 * model.n0 + ceq, v


def lco_residual(model: PaperForm, omega: float, amplitude: float, frequency: float):
    """``(f1, f2) = (Re, Im) Delta(i a~, 2 n0~ + c_eq(a~ X~))`` (after Eq. 27).

    Parameters
    ----------
    model : PaperForm
        Identical blades, any damper law.
    omega, amplitude, frequency : float
        Rotor speed omega~, fuselage amplitude X~ (the damper sees ``|a X|``)
        and frequency a~, nondimensional.
    """
    r0, r1, _, _, c, _ = _parts(model, omega, amplitude, frequency)
    d = r0 + c * r1
    return float(d.real), float(d.imag)


def residual_scale(model: PaperForm, omega: float, amplitude: float, frequency: float):
    """``sum_k |r0_k| a^k + |c| sum_k |r1_k| a^k``: the size of the terms that cancel.

    A residual below ~1e-15 of this is at the rounding level of evaluating
    Delta (``r0_k``, ``r1_k``: coefficients of R0, R1 in powers of s).
    """
    _, _, _, _, c, _ = _parts(model, omega, amplitude, frequency)
    r0, r1 = affine_characteristic(model, float(omega))
    a = abs(float(frequency))
    return float(P.polyval(a, np.abs(r0)) + abs(c) * P.polyval(a, np.abs(r1)))


def lco_jacobian(model: PaperForm, omega: float, amplitude: float, frequency: float):
    """Analytic ``J = d(f1, f2) / d(X~, a~)``, shape (2, 2) (the paper's J after Eq. 27).

    Needs ``a X > 0`` (the damper's describing function is not smooth at V = 0).
    """
    r0, r1, dr0, dr1, c, v = _parts(model, omega, amplitude, frequency)
    x, a = float(amplitude), float(frequency)
    dceq = float(model.damper.equivalent_damping_derivative(v)) * np.sign(a * x)
    d_x = dceq * a * r1
    d_a = 1j * (dr0 + c * dr1) + dceq * x * r1
    return np.array([[d_x.real, d_a.real], [d_x.imag, d_a.imag]])


@dataclass(frozen=True)
class NewtonLco:
    """Outcome of the Newton-Raphson solve of f1 = f2 = 0 (:func:`newton_lco`).

    ``residual`` is ``|f| / residual_scale`` at the last iterate; ``status`` a
    :class:`~groundres.status.Status` (``CONVERGED``, ``MAX_ITERATIONS``,
    ``SINGULAR``, ``OUT_OF_DOMAIN`` when a step could not keep X~, a~ > 0, or
    ``STALLED`` when the steps stopped with a large residual: drifting to the
    boundary X~ = 0).
    """

    omega: float
    amplitude: float
    frequency: float
    success: bool
    status: Status
    message: str
    iterations: int
    residual: float

    def to_dict(self) -> dict:
        out = dict(self.__dict__)
        out["status"] = self.status.code
        return out


#: The former name of :class:`NewtonLco`.


def newton_lco(model: PaperForm, omega: float, X0: float, a0: float, *,
               xtol: float = 1e-13, maxiter: int = 50) -> NewtonLco:
    """Solve f1 = f2 = 0 for (X~, a~) at ``omega`` from the start (X0, a0).

    The iteration after Eq. (27): ``J (dX, da) = -(f1, f2)``. A step that
    would leave ``X~ > 0, a~ > 0`` is halved. Which solution is reached
    depends on the start (the paper's difficulty with the middle branch);
    :func:`groundres.nonlinear.polynomial.polynomial_cycles` needs none.
    """
    omega = check_real("omega", omega, 0.0, low_open=True)
    x0 = check_real("X0", X0, 0.0, low_open=True)
    a0 = check_real("a0", a0, 0.0, low_open=True)
    maxiter = check_int("maxiter", maxiter, 1)

    def fun(z):
        return lco_residual(model, omega, z[0], z[1])

    def jac(z):
        return lco_jacobian(model, omega, z[0], z[1])

    sol = newton(fun, [x0, a0], jac, admissible=lambda z: bool(np.all(z > 0)), xtol=xtol,
                 maxiter=maxiter)
    z, status = sol.x, sol.status
    res = float(np.hypot(*fun(z)) / residual_scale(model, omega, z[0], z[1]))
    if status is Status.CONVERGED and not res < 1e-8:
        status = Status.STALLED
    message = status.message if status is not Status.STALLED else (
        "steps stalled with a large residual (drifting to the boundary X~ = 0?)")
    return NewtonLco(omega=omega, amplitude=float(z[0]), frequency=float(z[1]),
                     success=status.success, status=status, message=message,
                     iterations=sol.iterations, residual=res)
