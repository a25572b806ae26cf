"""Which equations of motion a time integration runs, and how their states map to the blades.

A model's motion is integrated by the compiled kernel in one of three forms, all giving the
same motion where they apply (``tests/timedomain/test_simulate.py``):

``"blades"``
    The individual-blade equations (:func:`~groundres.timedomain.equations.ground_params`):
    any model, any blade kinematics (``"linear"``, ``"exact"``: Tongue's Eq. A1,
    ``"second_order"``: Eq. A2). State ``(q, zeta, q', zeta')``, the fuselage coordinates
    and each blade's lag angle (rad), in the model's units.
``"multiblade"``
    The multiblade (Coleman) equations
    (:func:`~groundres.timedomain.equations.ground_multiblade_params`): identical blades
    (n >= 3), linear kinematics and velocity laws on fuselage coordinates only
    (:attr:`GroundModel.is_autonomous <groundres.model.ground.GroundModel.is_autonomous>`):
    constant coefficients, the same motion as the blade equations.
``"paper"``
    For a model of the paper's form, its multiblade equations in the paper's coordinates
    ``(x~, eta~, phi~)`` and time ``tau = p0 t``: Tongue's Eqs. (21)-(23)
    (:func:`~groundres.timedomain.equations.mbc_params`). The collective, differential and
    higher cyclic lag coordinates do not couple to a hub that moves in x only; starting at
    rest they stay at rest, and the three coordinates carry the whole motion, 1.6x faster
    than the 1 + n of the multiblade form (tongue1984, 3000 tau: 0.25 s against 0.39 s).
    The fast path of ``"multiblade"`` wherever it applies.

:func:`form_for` picks the form; :class:`Form` converts a start to the kernel's state and the
kernel's states back to the individual blades (``q = P u``, ``q' = p0 P u'`` with ``P`` of
:func:`paper_coordinates` for the paper's form; the inverse Coleman transform
:func:`~groundres.model.multiblade.inverse_coleman` for the lag coordinates).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel
from ..model.multiblade import inverse_coleman
from .equations import KINEMATICS, ground_multiblade_params, ground_params, mbc_params

__all__ = ["Form", "form_for", "multiblade_applies", "paper_applies", "paper_coordinates",
           "lags_known", "check_kinematics", "METHODS"]

#: the methods of a time integration (``"paper"`` is the fast path of ``"multiblade"``)
METHODS = ("multiblade", "blades")


def multiblade_applies(model: GroundModel, kinematics: str = "linear") -> bool:
    """Whether the multiblade equations hold the motion with constant coefficients."""
    return kinematics == "linear" and model.is_autonomous


def paper_applies(model: GroundModel, kinematics: str = "linear") -> bool:
    """Whether the paper's Eqs. (21)-(23) hold the motion (its form, identical blades)."""
    paper = model.paper
    return (multiblade_applies(model, kinematics) and paper is not None
            and paper.is_isotropic and paper.n_blades >= 3)


def lags_known(model: GroundModel) -> bool:
    """False for the paper's scaled model without kappa: its blades' lag angles are then
    in an arbitrary scale (S = 1), and their amplitudes unknown (NaN)."""
    return getattr(model.parameters, "kappa", 1.0) is not None


def paper_coordinates(model: GroundModel) -> np.ndarray:
    """``P`` (1 + n, 3): the model's multiblade coordinates ``q = P (x~, eta~, phi~)``.

    ``x = x~ / gamma``, ``zeta_1c = 2 phi~ / (n kappa)``, ``zeta_1s = 2 eta~ / (n kappa)``
    (:meth:`GroundModel.from_paper <groundres.model.ground.GroundModel.from_paper>`; kappa 1
    when the paper's form does not know it, as the model's blades then have S = 1).
    """
    paper = model.paper
    kappa = 1.0 if paper.kappa is None else float(paper.kappa)
    n = model.n_blades
    p = np.zeros((1 + n, 3))
    p[0, 0] = 1.0 / model.scales.length
    p[2, 2] = p[3, 1] = 2.0 / (n * kappa)
    return p


@dataclass(frozen=True)
class Form:
    """One form of the equations of motion at one rotor speed (module docstring).

    Attributes
    ----------
    name : str
        ``"blades"``, ``"multiblade"`` or ``"paper"``.
    model : GroundModel
    params : ndarray
        The kernel's parameters.
    clock : float
        Kernel time per unit of model time (p0 for the paper's form, else 1).
    basis : ndarray (m + n, k) or None
        The model's multiblade coordinates per kernel coordinate (None: the kernel holds
        the individual blades).
    """

    name: str
    model: GroundModel
    params: np.ndarray
    clock: float = 1.0
    basis: np.ndarray | None = None

    @property
    def method(self) -> str:
        """The method it implements: ``"blades"`` or ``"multiblade"`` (the paper's form too)."""
        return "blades" if self.name == "blades" else "multiblade"

    def start(self, y: np.ndarray, speed: float) -> np.ndarray | None:
        """The kernel state of the individual-blade state ``y`` at azimuth 0 (None when
        the form cannot hold it: a paper-form start with collective or differential lag)."""
        if self.basis is None:
            return np.asarray(y, dtype=float)
        g = self.model
        m, n = g.n_body, g.n_blades
        b, db = inverse_coleman(n, 0.0)
        z = np.linalg.solve(b, y[m:m + n])
        zd = np.linalg.solve(b, y[2 * m + n:] - speed * db @ z)
        q = np.concatenate([y[:m], z])
        v = np.concatenate([y[m + n:2 * m + n], zd]) / self.clock
        u, res_q = _solve(self.basis, q)
        du, res_v = _solve(self.basis, v)
        if max(res_q, res_v) > 1e-12 * (1.0 + float(np.max(np.abs(y)))):
            return None
        return np.concatenate([u, du])

    def blades(self, y, psi, rate) -> np.ndarray:
        """Individual-blade states (T, 2 (m + n)) of kernel states ``y`` (T, 2k) at blade-1
        azimuths ``psi`` (T,) and rotor speeds ``rate`` (T,) (rad/s of model time)."""
        y = np.atleast_2d(np.asarray(y, dtype=float))
        if self.basis is None:
            return y
        g = self.model
        m, n = g.n_body, g.n_blades
        k = self.basis.shape[1]
        q = y[:, :k] @ self.basis.T
        v = self.clock * (y[:, k:] @ self.basis.T)
        b, db = inverse_coleman(n, np.asarray(psi, dtype=float))
        out = np.empty((y.shape[0], 2 * (m + n)))
        out[:, :m], out[:, m + n:2 * m + n] = q[:, :m], v[:, :m]
        out[:, m:m + n] = np.einsum("tkc,tc->tk", b, q[:, m:])
        out[:, 2 * m + n:] = (np.einsum("tkc,tc->tk", b, v[:, m:])
                              + np.asarray(rate, dtype=float)[:, None]
                              * np.einsum("tkc,tc->tk", db, q[:, m:]))
        return out


def _solve(basis, x):
    u = np.linalg.lstsq(basis, x, rcond=None)[0]
    return u, float(np.max(np.abs(basis @ u - x))) if x.size else 0.0


def check_kinematics(kinematics) -> str:
    """``kinematics`` if it names blade kinematics (:data:`KINEMATICS`), else ModelError."""
    if not isinstance(kinematics, str) or kinematics not in KINEMATICS:
        raise ModelError(f"kinematics must be one of {', '.join(KINEMATICS)}, got "
                         f"{kinematics!r}"[:200])
    return kinematics


def form_for(model: GroundModel, speed: float, *, kinematics: str = "linear",
             method: str = "auto", start=None, profile=None) -> Form:
    """The form that integrates ``model`` at ``speed`` (module docstring).

    ``method`` ``"auto"`` (the multiblade equations where they apply, the paper's form of
    them where it applies and can hold ``start``), ``"multiblade"`` (ModelError where
    they do not apply) or ``"blades"``; ``start`` an individual-blade state at t = 0;
    ``profile`` a kernel speed profile in model time (spin-up), ``speed`` its first speed.
    """
    check_kinematics(kinematics)
    if method not in ("auto", *METHODS):
        raise ModelError(f"method must be 'auto' or one of {', '.join(METHODS)}, got "
                         f"{method!r}")
    paper = model.parameters
    if kinematics != "linear" and getattr(paper, "kappa", 0.0) is None:
        raise ModelError(f"kappa (= gamma S / M) must be given (> 0) for the {kinematics} blade "
                         f"kinematics: it sets the blades' lag angles, got None")
    applies = multiblade_applies(model, kinematics)
    if method == "multiblade" and not applies:
        raise ModelError("method 'multiblade' needs identical blades (n >= 3), linear "
                         "kinematics and velocity laws on fuselage coordinates only; use "
                         "'blades'")
    if method == "blades" or not applies:
        return Form("blades", model, ground_params(model, speed, kinematics, profile=profile))
    if paper_applies(model, kinematics):
        p0 = model.reference_frequency
        form = Form("paper", model, mbc_params(model.paper, speed / p0,
                                               speed=_in_tau(profile, p0)),
                    clock=p0, basis=paper_coordinates(model))
        if start is None or form.start(start, speed) is not None:
            return form
    size = model.n_body + model.n_blades
    return Form("multiblade", model, ground_multiblade_params(model, speed, profile=profile),
                basis=np.eye(size))


def _in_tau(profile, p0: float):
    """A kernel speed profile in model time as one in tau = p0 t, omega~ = W / p0."""
    if profile is None:
        return None
    mode, values = profile
    if mode == 0:
        return mode, (values[0] / p0,)
    if mode == 1:
        w0, rate, ta, tb = values
        return mode, (w0 / p0, rate / p0 ** 2, ta * p0, tb * p0)
    times, speeds = values
    return mode, (np.asarray(times) * p0, np.asarray(speeds) / p0)
