"""The multiblade equations as a first-order vector field, for shooting and continuation.

With identical linear blades (n >= 3) and the nonlinear elements on fuselage coordinates
(gear dampers), the multiblade equations are autonomous at a constant rotor speed W: in
first-order form, ``y = (q, q')``,

    y' = A(W) y + sum_e g_e F_e(b_e . q, b_e . q'),     g_e = -(0, M^-1 b_e),

``A`` the state matrix of ``M q'' + (C0 + W C1) q' + (K0 + W K1 + W^2 K2) q = 0``, in the
paper's coordinates ``(x~, eta~, phi~)`` and time tau (Eqs. 21-23,
:func:`groundres.model.multiblade.speed_matrices`) or in the model's multiblade coordinates
(:meth:`GroundModel.multiblade_matrices <groundres.model.ground.GroundModel.multiblade_matrices>`).

**Jacobian.** The linear part is exact (``dA/dW`` from ``C1``, ``K1``, ``K2``); the element
slopes ``dF/dv`` (and ``dF/dx`` for a displacement-dependent law) are central differences of
the scalar law, step ``1e-7 (1 + |v|)`` (exact to rounding for the quadratic damper).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ModelError
from ..model.elements import targets
from ..model.ground import GroundModel, as_model
from ..model.multiblade import speed_matrices
from ..numerics.shooting import variational_flow
from .forms import Form, paper_coordinates

__all__ = ["OrbitField", "check_form"]


def check_form(model) -> GroundModel:
    """The model, if its multiblade equations are autonomous (module docstring)."""
    g = as_model(model)
    if not g.has_multiblade_form:
        raise ModelError(
            f"periodic orbits need n >= 3 identical blades (autonomous multiblade equations); "
            f"this rotor has {g.n_blades} {'identical' if g.is_identical else 'dissimilar'} "
            f"blades: its steady state is quasi-periodic, a torus; its exact tori are "
            f"limit_cycles(model, speed) by harmonic balance (what 'groundres orbit' prints), "
            f"its motion is simulate(model, speed)")
    if not g.elements:
        raise ModelError("the model has no nonlinear element: no isolated periodic orbit "
                         "(add a gear damper law)")
    for e in g.elements:
        if not e.law.continuous:
            raise ModelError(
                f"periodic orbits by shooting need continuous damper laws; element "
                f"{e.label} ({type(e.law).__name__.lower()}) jumps at zero velocity, where "
                f"the orbit's variational equations do not exist: its limit cycles are "
                f"limit_cycles(model, speed), its motion simulate(model, speed)")
    for t in targets(g):
        if t.on_blade:
            raise ModelError(
                f"periodic orbits are supported with elements on fuselage coordinates only; "
                f"element {t.element + 1} ({g.elements[t.element].label}) acts on a blade, "
                f"which makes the steady state quasi-periodic, a torus: its exact tori are "
                f"limit_cycles(model, speed) by harmonic balance, its motion simulate(model, "
                f"speed)")
    return g


def _slopes(law):
    """``(dF/dx, dF/dv)`` by central differences of the scalar law (module docstring)."""
    def slopes(x, v):
        hv = 1e-7 * (1.0 + abs(v))
        dv = float(law.force_xv(x, v + hv) - law.force_xv(x, v - hv)) / (2.0 * hv)
        if law.velocity_only:
            return 0.0, dv
        hx = 1e-7 * (1.0 + abs(x))
        return float(law.force_xv(x + hx, v) - law.force_xv(x - hx, v)) / (2.0 * hx), dv
    return slopes


class OrbitField:
    """``f(y, p)``, ``df/dy``, ``df/dp`` of the multiblade equations in one coordinate system.

    ``p`` is the rotor speed in the field's unit (omega~ for ``"paper"``, the model's
    otherwise); ``clock`` the field's time per model time (p0, or 1) and ``basis`` the
    model's multiblade coordinates per field coordinate.
    """

    def __init__(self, model: GroundModel, method: str):
        g = check_form(model)
        self.model, self.method = g, method
        if method == "paper":
            paper = g.paper
            mass, c0, c1, k0, k1, k2, _ = speed_matrices(paper)
            vectors, laws = np.array([[1.0, 0.0, 0.0]]), [paper.damper]
            self.clock, self.basis = g.reference_frequency, paper_coordinates(g)
        else:
            mass, c0, c1, k0, k1, k2, _ = g.multiblade_matrices()
            tg = targets(g)
            vectors = np.zeros((len(tg), mass.shape[0]))
            for i, t in enumerate(tg):
                vectors[i, :g.n_body] = t.vector
            laws = [t.law for t in tg]
            self.clock, self.basis = 1.0, np.eye(mass.shape[0])
        self.size = mass.shape[0]
        minv = np.linalg.inv(mass)
        self._mats = (minv, c0, c1, k0, k1, k2)
        self.b, self.g = vectors, -(minv @ vectors.T)
        self.laws, self.slopes = laws, [_slopes(law) for law in laws]
        self._w = None

    def _linear(self, w):
        if w != self._w:
            minv, c0, c1, k0, k1, k2 = self._mats
            n = self.size
            a = np.zeros((2 * n, 2 * n))
            a[:n, n:] = np.eye(n)
            a[n:, :n] = -minv @ (k0 + w * k1 + w * w * k2)
            a[n:, n:] = -minv @ (c0 + w * c1)
            da = np.zeros_like(a)
            da[n:, :n] = -minv @ (k1 + 2.0 * w * k2)
            da[n:, n:] = -minv @ c1
            self._a, self._da, self._w = a, da, w
        return self._a, self._da

    def fun(self, y, w):
        a, _ = self._linear(w)
        n = self.size
        out = a @ y
        x, v = self.b @ y[:n], self.b @ y[n:]
        for e, law in enumerate(self.laws):
            out[n:] += self.g[:, e] * float(law.force_xv(x[e], v[e]))
        return out

    def jac(self, y, w):
        a, _ = self._linear(w)
        n = self.size
        jm = a.copy()
        x, v = self.b @ y[:n], self.b @ y[n:]
        for e, slopes in enumerate(self.slopes):
            kx, kv = slopes(x[e], v[e])
            if kx:
                jm[n:, :n] += kx * np.outer(self.g[:, e], self.b[e])
            jm[n:, n:] += kv * np.outer(self.g[:, e], self.b[e])
        return jm

    def dfdp(self, y, w):
        _, da = self._linear(w)
        return da @ y

    def flow(self, size: float):
        """The variational flow; the paper's tolerances in its scaled units, else an
        absolute tolerance relative to the state's ``size``."""
        atol = 1e-12 if self.method == "paper" else 1e-13 * max(size, 1e-300)
        return variational_flow(self.fun, self.jac, self.dfdp, rtol=1e-11, atol=atol)

    # -- coordinates ----------------------------------------------------------------------
    def from_model(self, y):
        """Field state of a model multiblade state ``(q, q')`` (model time)."""
        n = self.basis.shape[0]
        pinv = np.linalg.pinv(self.basis)
        return np.concatenate([pinv @ y[:n], pinv @ y[n:] / self.clock])

    def to_model(self, u):
        """Model multiblade states ``(q, q')`` of field states ``u`` (..., 2 size)."""
        u = np.asarray(u, dtype=float)
        k = self.size
        return np.concatenate([u[..., :k] @ self.basis.T,
                               self.clock * (u[..., k:] @ self.basis.T)], axis=-1)

    def seed(self, cycle):
        """Field state and period of a limit cycle at t = 0, and the phase index: its own
        state where it has one (harmonic balance), else its mode."""
        a = cycle.frequency / self.clock
        state = getattr(cycle, "state", None)
        if state is not None:
            form = Form("multiblade", self.model, np.zeros(0), clock=self.clock,
                        basis=self.basis)
            y0 = form.start(np.asarray(state, dtype=float), cycle.speed)
            if y0 is not None:
                return y0, 2.0 * math.pi / a, self.phase_index(y0, cycle.speed / self.clock)
        mode = np.linalg.pinv(self.basis) @ np.asarray(cycle.mode, dtype=complex)
        m = self.model.n_body if self.method != "paper" else 1
        j = int(np.argmax(np.abs(mode[:m])))
        mode = mode * np.exp(-1j * np.angle(mode[j]))
        y0 = np.concatenate([mode.real, (1j * a * mode).real])
        y0[self.size + j] = 0.0
        return y0, 2.0 * math.pi / a, self.size + j

    def phase_index(self, y0, w) -> int:
        """The velocity of the fuselage coordinate whose acceleration is largest at ``y0``."""
        m = self.model.n_body if self.method != "paper" else 1
        acc = self.fun(np.asarray(y0, float), w)[self.size + np.arange(m)]
        return self.size + int(np.argmax(np.abs(acc)))
