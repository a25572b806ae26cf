"""The paper's fast path to every describing-function limit cycle: a polynomial in the frequency.

For a model of the paper's form (:attr:`groundres.model.ground.GroundModel.paper`) this
enumerates every cycle at thousands of speeds at once; :func:`groundres.nonlinear.limit_cycles.limit_cycles`
uses it as its ``"polynomial"`` method.

With the damper replaced by its describing function the fuselage damping is
``c = 2 n0~ + c_eq(a~ X~)`` (Eq. 27) and a harmonic solution ``s = i a`` of the
quasi-linear system, Eqs. (22), (23), (27), needs

    Delta(i a, c) = R0(i a) + c R1(i a) = 0,      f1 = Re Delta,  f2 = Im Delta

(:mod:`groundres.model.multiblade`; f1, f2 and their Newton solve live in
:mod:`groundres.nonlinear.residual`). Because Delta is affine in c, c is eliminated:

    c(a) = -R0(i a) / R1(i a)       must be real, i.e.
    h(a) = Im[R0(i a) conj(R1(i a))] / a = 0,

a real polynomial of degree 10 in a, and of degree 5 in ``b = a^2`` (only even
powers occur). Every positive root a with ``c(a) - 2 n0~`` in the range of the
damper's ``c_eq`` gives the amplitude(s) by inverting ``c_eq(V) = c(a) - 2 n0~``
(:meth:`DamperLaw.velocity_amplitudes <groundres.model.damper_law.DamperLaw.velocity_amplitudes>`), ``X~ = V / a``. No starting
guess, no missed branch; many speeds are solved at once (stacked companion
matrices) in :func:`polynomial_response`.

Stability is the quasi-linear criterion (Loeb's criterion for describing
functions): perturbing the amplitude by dX changes c by ``c_eq'(V) a dX``; the
critical root ``s = i a`` of Delta moves by ``ds = -R1(s) / Delta_s(s) dc``. The
cycle is stable when ``Re(ds/dX) < 0`` and the other four roots of
``Delta(s, c) / (s^2 + a^2)`` lie in the open left half plane.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial import polynomial as P

from ..numerics import polynomials as K
from ..validation import check_speeds
from ..errors import ModelError
from ..status import Status
from ..model.paper_form import PaperForm
from ..model.units import peak_lag_angle
from ..model.multiblade import affine_characteristic

__all__ = ["PolynomialCycle", "PolynomialCycles", "PolynomialResponse", "polynomial_cycles",
           "polynomial_response", "frequency_polynomial", "FrequencyPolynomial", "lag_amplitude"]


@dataclass(frozen=True)
class PolynomialCycle:
    """One describing-function limit cycle at rotor speed ``omega``.

    Attributes
    ----------
    omega : float
        Nondimensional rotor speed omega~.
    frequency : float
        Oscillation frequency a~ (nondimensional, fixed frame).
    amplitude : float
        Fuselage amplitude X~ (scaled, ``x~ = X~ cos(a~ tau)``).
    c_total : float
        Total equivalent fuselage damping ``2 n0~ + c_eq``.
    mode : ndarray of complex, shape (3,)
        Complex amplitudes of ``(x~, eta~, phi~)``; ``q(tau) = Re(mode e^{i a tau})``,
        the x~ entry real and equal to ``amplitude``.
    stable : bool
        Stability by the quasi-linear criterion (module docstring).
    growth_slope : float
        ``d Re(s_crit) / d X~``: negative means a larger amplitude decays back.
    other_max_real : float
        Largest real part of the four other roots of Delta at ``c_total``.
    """

    omega: float
    frequency: float
    amplitude: float
    c_total: float
    mode: np.ndarray = field(repr=False)
    stable: bool
    growth_slope: float
    other_max_real: float

    def to_dict(self) -> dict:
        return {"omega": self.omega, "frequency": self.frequency,
                "amplitude": self.amplitude, "stable": self.stable,
                "c_total": self.c_total, "growth_slope": self.growth_slope,
                "other_max_real": self.other_max_real}


@dataclass(frozen=True)
class PolynomialCycles:
    """All limit cycles at one speed, ascending in amplitude.

    ``message`` is empty, or says why solutions cannot be isolated (a damper
    whose ``c_eq`` is constant on the relevant range); ``status`` is then
    ``NOT_ISOLATED``, else ``SUCCESS`` (also when there is no cycle: an answer).
    """

    omega: float
    cycles: tuple[PolynomialCycle, ...]
    message: str = ""

    @property
    def status(self) -> Status:
        return Status.NOT_ISOLATED if self.message else Status.SUCCESS

    @property
    def success(self) -> bool:
        return self.status.success

    def __len__(self):
        return len(self.cycles)

    def __iter__(self):
        return iter(self.cycles)

    def __getitem__(self, i):
        return self.cycles[i]

    def to_dict(self) -> dict:
        return {"omega": self.omega, "solutions": [c.to_dict() for c in self.cycles],
                "message": self.message, "status": self.status.code,
                "success": self.success}


@dataclass(frozen=True)
class PolynomialResponse:
    """Every limit cycle at every speed of a sweep (flat arrays, one entry per cycle).

    Entries are sorted by speed, then amplitude. ``speed_index[k]`` points into
    ``speeds``; ``count[i]`` is the number of cycles at ``speeds[i]``.
    ``stable = (growth_slope < 0) & others_stable``, the second by the
    Routh-Hurwitz test of ``Delta(s, c) / (s^2 + a^2)``; ``other_max_real``
    (computed on access) is that quartic's largest real part.
    ``messages`` lists speeds where solutions could not be isolated; ``status``
    is then ``NOT_ISOLATED`` (``message`` joins them), else ``SUCCESS``.
    """

    model: PaperForm
    speeds: np.ndarray
    speed_index: np.ndarray
    omega: np.ndarray
    frequency: np.ndarray
    amplitude: np.ndarray
    c_total: np.ndarray
    stable: np.ndarray
    growth_slope: np.ndarray
    others_stable: np.ndarray
    mode: np.ndarray = field(repr=False)
    messages: tuple[str, ...] = ()
    other_roots_poly: np.ndarray = field(default=None, repr=False)

    @property
    def status(self) -> Status:
        return Status.NOT_ISOLATED if self.messages else Status.SUCCESS

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def message(self) -> str:
        return "; ".join(self.messages) if self.messages else self.status.message

    @property
    def other_max_real(self) -> np.ndarray:
        """Largest real part of the four other roots of Delta at each cycle's c."""
        return K.max_real_root(self.other_roots_poly)

    @property
    def count(self) -> np.ndarray:
        return np.bincount(self.speed_index, minlength=self.speeds.size)

    def at(self, i: int) -> PolynomialCycles:
        """The cycles at ``speeds[i]`` as a :class:`PolynomialCycles`."""
        sel = np.nonzero(self.speed_index == i)[0]
        other = K.max_real_root(self.other_roots_poly[sel])
        cycles = tuple(PolynomialCycle(
            omega=float(self.omega[k]), frequency=float(self.frequency[k]),
            amplitude=float(self.amplitude[k]), c_total=float(self.c_total[k]),
            mode=self.mode[k].copy(), stable=bool(self.stable[k]),
            growth_slope=float(self.growth_slope[k]),
            other_max_real=float(o)) for k, o in zip(sel, other))
        tag = f"omega = {self.speeds[i]:.17g}:"
        msg = "; ".join(m for m in self.messages
                        if m.startswith(tag) or not m.startswith("omega = "))
        return PolynomialCycles(omega=float(self.speeds[i]), cycles=cycles, message=msg)

    def to_dataframe(self):
        """One row per cycle (pandas DataFrame): omega, frequency, amplitude, stable, ..."""
        import pandas as pd

        return pd.DataFrame({"omega": self.omega, "frequency": self.frequency,
                             "amplitude": self.amplitude, "stable": self.stable,
                             "c_total": self.c_total, "growth_slope": self.growth_slope,
                             "speed_index": self.speed_index})

    def to_dict(self) -> dict:
        return {"model": self.model.to_dict(), "messages": list(self.messages),
                "status": self.status.code, "success": self.success,
                "solutions": [{"omega": float(self.omega[k]),
                               "frequency": float(self.frequency[k]),
                               "amplitude": float(self.amplitude[k]),
                               "stable": bool(self.stable[k]),
                               "c_total": float(self.c_total[k]),
                               "growth_slope": float(self.growth_slope[k])}
                              for k in range(self.omega.size)]}


@dataclass(frozen=True)
class FrequencyPolynomial:
    """``h(a)`` whose positive roots are the limit-cycle frequencies, and ``R0, R1`` in a.

    ``h``: real coefficients (increasing powers of a) of the degree-10 polynomial
    ``Im[R0(i a) conj(R1(i a))] / a`` (odd coefficients are zero); ``r0a``,
    ``r1a``: ``R0(i a)`` and ``R1(i a)`` as complex polynomials in a. Unpacks as
    ``(h, r0a, r1a)``.
    """

    omega: float
    h: np.ndarray = field(repr=False)
    r0a: np.ndarray = field(repr=False)
    r1a: np.ndarray = field(repr=False)

    def __iter__(self):
        return iter((self.h, self.r0a, self.r1a))

    def __getitem__(self, k):
        return (self.h, self.r0a, self.r1a)[k]

    def to_dict(self) -> dict:
        return {"omega": self.omega, "h": self.h.tolist()}


def frequency_polynomial(model: PaperForm, omega: float) -> FrequencyPolynomial:
    """``h(a)`` and the pieces to evaluate ``c(a)`` (:class:`FrequencyPolynomial`)."""
    r0, r1 = affine_characteristic(model, omega)
    r0a = r0 * (1j ** np.arange(r0.size))
    r1a = r1 * (1j ** np.arange(r1.size))
    prod = P.polymul(r0a, np.conj(r1a))
    h = prod.imag[1:]              # divide by a: prod has no constant term (R1(0) = 0)
    return FrequencyPolynomial(omega=float(omega), h=h, r0a=r0a, r1a=r1a)


def polynomial_cycles(model: PaperForm, omega: float) -> PolynomialCycles:
    """Every describing-function limit cycle at rotor speed ``omega``.

    Parameters
    ----------
    model : PaperForm
        Identical blades; any damper law.
    omega : float
        Nondimensional rotor speed omega~ > 0.

    Returns
    -------
    PolynomialCycles
        Cycles ascending in amplitude, each with its quasi-linear stability.
    """
    return polynomial_response(model, np.array([float(omega)])).at(0)


def polynomial_response(model: PaperForm, omegas) -> PolynomialResponse:
    """Every limit cycle at every speed of ``omegas``, vectorised (module docstring).

    Parameters
    ----------
    model : PaperForm
        Identical blades; any damper law of :mod:`groundres.model.dampers`.
    omegas : array_like, shape (N,)
        Nondimensional rotor speeds, each > 0.
    """
    _require_multiblade(model)
    w = check_speeds("omega", omegas)
    r0, r1 = K.affine_rows(model, w)
    rows, b = K.positive_roots(K.frequency_rows(r0, r1))
    c = K.damping_rows(r0[rows], r1[rows], b)
    ok = np.isfinite(c)
    rows, b, c = rows[ok], b[ok], c[ok]
    idx, v, messages = _invert(model, w, rows, c - 2.0 * model.n0)
    rows, b, c = rows[idx], b[idx], c[idx]
    a = np.sqrt(b)
    amp = v / a
    slope, quartic = _stability(model, r0[rows], r1[rows], a, b, c, v)
    order = np.lexsort((amp, rows))
    rows, a, amp, c, slope, quartic = (x[order] for x in (rows, a, amp, c, slope, quartic))
    others = K.hurwitz_quartic(quartic)
    return PolynomialResponse(
        model=model, speeds=w, speed_index=rows, omega=w[rows], frequency=a,
        amplitude=amp, c_total=c, stable=(slope < 0) & others, growth_slope=slope,
        others_stable=others, mode=_modes(model, w[rows], a, amp, c),
        messages=tuple(messages), other_roots_poly=quartic)


def lag_amplitude(model: PaperForm, mode) -> np.ndarray:
    """Largest blade lag angle of a cycle, rad (needs ``model.kappa``).

    With ``eta~ = Re(H e^{i a tau})``, ``phi~ = Re(Phi e^{i a tau})`` and
    ``eta = eta~ / kappa``, the largest blade excursion is
    :func:`groundres.model.units.peak_lag_angle` (two frequencies ``a +- omega``).

    Parameters
    ----------
    model : PaperForm
        With ``kappa`` set (ModelError otherwise); n >= 3 identical blades.
    mode : array_like of complex, shape (..., 3)
        ``PolynomialCycle.mode`` or ``PolynomialResponse.mode``.
    """
    kappa = model.require_kappa("blade lag angles")
    m = np.asarray(mode)
    return peak_lag_angle(m[..., 1] / kappa, m[..., 2] / kappa, model.n_blades)


def _require_multiblade(model: PaperForm) -> None:
    """Eqs. (22), (23) hold for n >= 3 identical blades (constant coefficients)."""
    model.require_isotropic("the describing-function limit cycles")
    if model.n_blades < 3:
        raise ModelError(f"n_blades must be >= 3 for the describing-function limit cycles "
                         f"(multiblade Eqs. 22-23 have periodic coefficients for n = 2), "
                         f"got {model.n_blades}")


def _invert(model, w, rows, target):
    """Velocity amplitudes of the damper law for each target ``c_eq`` (the law's own
    inverse). Returns the index (into the roots) of each solution, its V, and messages."""
    law = model.damper
    messages = []
    try:
        idx, vs = law.invert_many(target)
    except ModelError:                   # a target every V solves: say where, keep the rest
        idx, vs = [], []
        for k, t in enumerate(target):
            try:
                found = law.velocity_amplitudes(t)
            except ModelError as exc:
                messages.append(f"omega = {w[rows[k]]:.17g}: {exc}")
                continue
            idx.extend([k] * found.size)
            vs.extend(found)
    if law.constant_damping is not None:
        messages.append("a damper with constant c_eq makes the system linear: "
                        "no isolated limit cycles (neutral modes only)")
    return np.asarray(idx, dtype=int), np.asarray(vs, dtype=float), messages


def _stability(model, r0, r1, a, b, c, v):
    """Growth slope ``Re(ds/dX)`` and the quartic ``Delta(s, c) / (s^2 + a^2)``."""
    if a.size == 0:
        return np.empty(0), np.empty((0, 5))
    s = 1j * a
    delta = r0.copy()
    delta[:, :6] += c[:, None] * r1
    k = np.arange(7)
    d_delta = delta[:, 1:] * k[1:]
    ds_dc = -K.polyval_rows(r1, s) / K.polyval_rows(d_delta, s)
    slope = (ds_dc.real * model.damper.equivalent_damping_derivative(v) * a)
    return slope, K.deflate_pair(delta, b)


def _modes(model, w, a, amp, c):
    """Null vectors of ``-a^2 M + i a C + K`` with x~ entry = amplitude (Eqs. 22, 23, 27).

    Rows 2 and 3 (Eqs. 23, 22) give (eta~, phi~) for the given x~ (Cramer's rule).
    """
    s = 1j * a
    ws2 = model.omega_s2(w)
    dd = s * s + 2 * model.nb * s + ws2
    gg = 2 * w * (s + model.nb)
    rhs = model.epsilon * s * s * amp               # eps x'' on the right of Eq. (23)
    det = dd * dd + gg * gg
    eta = rhs * dd / det
    phi = -gg * rhs / det
    return np.stack([amp + 0j, eta, phi], axis=1)
