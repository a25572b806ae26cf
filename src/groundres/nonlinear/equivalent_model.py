"""Which linear model stands in for a GroundModel's nonlinear elements, and what motion
does each element see in one of its modes?

Every element is replaced by an equivalent stiffness ``k_e`` and damping ``c_e``
(:func:`equivalent_coefficients`: the statistical linearisation on the torus of
:mod:`groundres.nonlinear.equivalent`); :class:`EquivalentModel` groups the elements
that share one pair of coefficients, assembles the equivalent linear model for given
coefficients, gives its eigenpairs (multiblade state matrix, or Floquet modes by
:mod:`groundres.nonlinear.equivalent_floquet`) and the phasors each group sees in a
mode. The self-consistent solve is :mod:`groundres.nonlinear.equivalent`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model.elements import same_laws_on_every_blade, targets
from ..model.ground import GroundModel, as_model
from ..model.multiblade import inverse_coleman
from .equivalent_floquet import floquet_eigen, floquet_phasors, floquet_setup

__all__ = ["equivalent_coefficients", "rest_coefficients", "ElementGroup", "EquivalentModel"]

_N_THETA = 64            # fast angle samples for laws that need the 2-D torus average
_N_PHI = 64              # azimuth samples of a blade's phasor (multiblade form)


# -- the torus average ---------------------------------------------------------------

def equivalent_coefficients(law, p, q) -> tuple[float, float]:
    """``(k_e, c_e)`` of ``law`` for the motion ``x = Re[p e^{i theta}]``, ``v = Re[q e^{i theta}]``.

    ``p``, ``q`` (complex, shape (m,)) are the displacement and velocity phasors at
    m equally spaced azimuths (m = 1: one frequency). Module docstring of
    :mod:`groundres.nonlinear.equivalent`.
    """
    q = np.asarray(q, dtype=complex).reshape(-1)
    if law.velocity_only:
        v = np.abs(q)
        w = v * v
        total = float(w.sum())
        if not total > 0:
            return rest_coefficients(law)
        if not v.min() > 1e-300:
            keep = v > 1e-300
            v, w = v[keep], w[keep]
        return 0.0, float(w @ law.equivalent_damping(v)) / total
    p = np.atleast_1d(np.asarray(p, dtype=complex))
    theta = 2.0 * np.pi * np.arange(_N_THETA) / _N_THETA
    e = np.exp(1j * theta)
    x = (p[:, None] * e[None, :]).real
    v = (q[:, None] * e[None, :]).real
    f = law.force_xv(x, v)
    xx, vv = float(np.sum(x * x)), float(np.sum(v * v))
    if not (xx > 0 and vv > 0):
        return rest_coefficients(law)
    return float(np.sum(f * x) / xx), float(np.sum(f * v) / vv)


def rest_coefficients(law) -> tuple[float, float]:
    """``(k_e, c_e)`` of ``law`` at vanishing motion (its small-amplitude limits, 0 where
    infinite)."""
    k, c = law.small_amplitude()
    return (k if math.isfinite(k) else 0.0), (c if math.isfinite(c) else 0.0)


# -- the equivalent linear model -------------------------------------------------------

@dataclass(frozen=True)
class ElementGroup:
    """Targets sharing one pair of equivalent coefficients."""

    law: object
    label: str
    vector: np.ndarray | None       # body vector (gear), or None (blades)
    blades: tuple                   # blade indices
    stiffness: bool                 # has an equivalent stiffness unknown (elastomer)
    c_ref: float
    k_ref: float


class EquivalentModel:
    """A GroundModel's elements as unknown equivalent coefficients (:mod:`groundres.nonlinear.equivalent`).

    Built once per model; :meth:`mode` gives the tracked neutral-candidate mode of
    the equivalent linear model at a speed and coefficients, :meth:`residual` the
    self-consistency equations.
    """

    def __init__(self, model):
        ground = as_model(model)
        if not ground.elements:
            raise ModelError("the model has no nonlinear elements: its limit cycles are those "
                             "of a linear system (none isolated); add a gear or lag damper law")
        self.model = ground
        self.base = ground.with_elements(())
        tg = targets(ground)
        self.multiblade = self._symmetric(ground, tg)
        self.groups = self._groups(ground, tg)
        self.n_unknowns = sum(2 if g.stiffness else 1 for g in self.groups)
        self._omega = None
        self._floquet_cache = None
        self._last_floquet = None
        self._last_eigen = None

    # -- set up ---------------------------------------------------------------
    @staticmethod
    def _symmetric(ground, tg) -> bool:
        """Multiblade form: identical blades, n >= 3 and the same laws on every blade."""
        return ground.has_multiblade_form and same_laws_on_every_blade(ground, tg)

    def _groups(self, ground, tg):
        fus = ground.fuselage
        mass = ground.body_mass
        stiff = fus.stiffness
        w_ref = self.reference_frequency
        groups = []
        blade_done = set()
        for t in tg:
            stiffness = not t.law.velocity_only
            if t.on_blade:
                b = ground.rotor.blades[t.blade]
                c_ref, k_ref = 2.0 * b.inertia * w_ref, b.inertia * w_ref ** 2
                if self.multiblade:
                    key = (t.element, repr(t.law))
                    if key in blade_done:
                        continue
                    blade_done.add(key)
                    blades = tuple(u.blade for u in tg if u.element == t.element
                                   and u.law == t.law)
                    label = "lag, every blade"
                else:
                    blades, label = (t.blade,), f"lag, blade {t.blade + 1}"
                groups.append(ElementGroup(t.law, label, None, blades, stiffness, c_ref, k_ref))
            else:
                mj = float(t.vector @ mass @ t.vector)
                kj = float(t.vector @ stiff @ t.vector)
                c_ref = 2.0 * math.sqrt(max(kj, mj * w_ref ** 2) * mj)
                name = ground.elements[t.element].at
                groups.append(ElementGroup(t.law, f"gear {name}", t.vector, (), stiffness, c_ref,
                                     max(kj, mj * w_ref ** 2)))
        return tuple(groups)

    @property
    def reference_frequency(self) -> float:
        """Largest uncoupled fuselage frequency (rad/s, or the scaled unit)."""
        g = self.model
        k = np.diag(g.fuselage.stiffness)
        m = np.diag(g.body_mass)
        w = np.sqrt(np.maximum(k, 0.0) / m)
        return float(max(w.max(), 1e-6))

    # -- coefficients -> matrices ----------------------------------------------------
    def split_unknowns(self, u):
        """Unknown vector -> per group (k, c)."""
        out, j = [], 0
        for g in self.groups:
            c = u[j] * g.c_ref
            j += 1
            k = 0.0
            if g.stiffness:
                k = u[j] * g.k_ref
                j += 1
            out.append((k, c))
        return out

    def equivalent_linear_model(self, u) -> GroundModel:
        """The linear GroundModel with coefficients ``u`` in place of the elements."""
        from ..model.components import Fuselage

        base = self.base
        fus, rotor = base.fuselage, base.rotor
        damp, stiff = fus.damping.copy(), fus.stiffness.copy()
        for g, (k, c) in zip(self.groups, self.split_unknowns(np.asarray(u, float))):
            if g.vector is not None:
                damp += c * np.outer(g.vector, g.vector)
                stiff += k * np.outer(g.vector, g.vector)
            for b in g.blades:
                blade = rotor.blades[b]
                rotor = rotor.with_blade(b, lag_damper=blade.lag_damper + c,
                                         lag_spring=blade.lag_spring + k)
        fus = Fuselage(mass=fus.mass, damping=damp, stiffness=stiff, hub=fus.hub,
                       names=fus.names)
        return base.with_fuselage(fus).with_rotor(rotor)

    def _matrices(self, omega):
        """The multiblade state matrix at ``omega`` as ``A0 + sum_i u_i dA_i`` (exact: the
        model is affine in the unknowns): ``A0`` (2n, 2n) and the ``dA_i`` flattened, one row
        per unknown."""
        if self._omega == omega:
            return self._mats
        base = self.base
        mass, c_base, k_base = base.multiblade_mck(omega)
        n = mass.shape[0]
        minv = np.linalg.inv(mass)

        def state(c, k, a):
            a[n:, :n] = -minv @ k
            a[n:, n:] = -minv @ c
            return a

        a0 = np.zeros((2 * n, 2 * n))
        a0[:n, n:] = np.eye(n)
        state(c_base, k_base, a0)
        d_a = []
        for g in self.groups:
            for kind in (("c", "k") if g.stiffness else ("c",)):
                if g.vector is not None:
                    m = g.vector.size
                    pad = np.zeros((n, n))
                    pad[:m, :m] = np.outer(g.vector, g.vector)
                    dc, dk = (pad, 0.0 * pad) if kind == "c" else (0.0 * pad, pad)
                else:
                    field_ = "lag_damper" if kind == "c" else "lag_spring"
                    b0 = base.rotor.blades[0]
                    up = base.with_rotor(base.rotor.with_all(
                        **{field_: getattr(b0, field_) + 1.0}))
                    _, c_up, k_up = up.multiblade_mck(omega)
                    dc, dk = c_up - c_base, k_up - k_base
                ref = g.c_ref if kind == "c" else g.k_ref
                d_a.append(state(ref * dc, ref * dk, np.zeros((2 * n, 2 * n))).ravel())
        self._omega = omega
        self._mats = (a0, np.array(d_a))
        return self._mats

    # -- the mode -------------------------------------------------------------------
    def eigen(self, omega: float, u):
        """All eigenvalues and eigenvectors (displacement part) of the equivalent model.

        Multiblade form: the constant-coefficient state matrix. Floquet form:
        characteristic exponents ``log(mu)/T`` and monodromy eigenvectors.
        """
        if self.multiblade:
            u = np.asarray(u, float)
            key = (omega, u.tobytes())
            if self._last_eigen is not None and self._last_eigen[0] == key:
                # the same coefficients again (a scan point's mode after its inner solve
                # evaluated it): the same answer, one eigen-solve fewer
                lam, vec = self._last_eigen[1]
                return lam.copy(), vec.copy()
            a0, d_a = self._matrices(omega)
            lam, vec = np.linalg.eig(a0 + (u @ d_a).reshape(a0.shape))
            self._last_eigen = (key, (lam, vec))
            return lam.copy(), vec.copy()
        return self._floquet_eigen(omega, u)

    def _floquet_eigen(self, omega, u):
        """Floquet exponents and monodromy eigenvectors; keeps the fundamental matrix for
        :meth:`phasors` (:mod:`groundres.nonlinear.equivalent_floquet`)."""
        with np.errstate(all="ignore"):         # overflow is detected and answered below
            if self._floquet_cache is None or self._floquet_cache[0] != omega:
                setup = floquet_setup(self.base, self.equivalent_linear_model(self.at_rest()),
                                      self.groups, omega)
                self._floquet_cache = (omega, setup)
            setup = self._floquet_cache[1]
            key = (omega, np.asarray(u, dtype=float).tobytes())
            if self._last_floquet is not None and self._last_floquet[0] == key:
                # the same coefficients again (a scan point's mode after its inner solve
                # evaluated it): the same answer, one Floquet solve (0.5 ms) fewer
                lam, vec, history = self._last_floquet[1]
            else:
                lam, vec, history = floquet_eigen(setup, u)
                self._last_floquet = (key, (lam, vec, history))
        if history is not None:
            self._history = (omega, history, setup["period"], setup["n_steps"])
        return lam.copy(), vec.copy()

    # -- phasors of a mode ---------------------------------------------------------
    def _trig(self):
        """Per blade and multiblade lag coordinate: the displacement and d/dphi factors."""
        if getattr(self, "_trig_cache", None) is None:
            phi = 2.0 * np.pi * np.arange(_N_PHI) / _N_PHI
            # (azimuth, blade, coordinate) -> (blade, coordinate, azimuth)
            self._trig_cache = tuple(np.ascontiguousarray(np.moveaxis(f, 0, -1)) for f in
                                     inverse_coleman(self.base.n_blades, phi))
        return self._trig_cache

    def _group_rows(self):
        """Multiblade form: per group, the rows taking a mode's displacement vector (body,
        multiblade lag) to the group's displacement phasors at its azimuth samples, and those
        of their derivative in the azimuth; the groups' row slices."""
        if getattr(self, "_rows_cache", None) is None:
            g = self.base
            mb, n = g.n_body, g.n_blades
            disp, rate = self._trig()
            rows, rates, slices = [], [], []
            for grp in self.groups:
                if grp.vector is not None:
                    d = np.zeros((1, mb + n))
                    d[0, :mb] = grp.vector
                    r = np.zeros((1, mb + n))
                else:
                    k = grp.blades[0]
                    d = np.zeros((_N_PHI, mb + n))
                    d[:, mb:] = disp[k].T
                    r = np.zeros((_N_PHI, mb + n))
                    r[:, mb:] = rate[k].T
                start = sum(x.shape[0] for x in rows)
                slices.append(slice(start, start + d.shape[0]))
                rows.append(d)
                rates.append(r)
            self._rows_cache = (np.vstack(rows), np.vstack(rates), tuple(slices))
        return self._rows_cache

    def phasors(self, omega, lam, vec, *, all_blades: bool = True, ref: int | None = None):
        """Per group: displacement and velocity phasors ``(p, q)`` over the azimuth, and
        the mode's normalisation (:mod:`groundres.nonlinear.equivalent`), for eigenpair
        ``(lam, vec)``.

        Returns ``(list of (p, q), body (m, k), blades (n, k))``: the body and blade
        displacement phasors at the azimuth samples, all scaled to unit RMS of the
        mass-weighted fuselage displacement, or with ``ref`` to unit RMS displacement
        of element group ``ref``. Without ``all_blades`` (multiblade form, where a scan's
        self-consistency needs the groups' phasors alone) the blades are None.
        """
        g = self.base
        mb, n = g.n_body, g.n_blades
        weights = np.diag(g.body_mass)
        if self.multiblade:
            z = vec[:mb + n]
            rows, rates, slices = self._group_rows()
            p = rows @ z
            q = 1j * float(lam.imag) * p + omega * (rates @ z)
            out = [(p[sl], q[sl]) for sl in slices]
            body = z[:mb, None]
            zeta = None
            if all_blades:
                disp, rate = self._trig()
                zl = z[mb:]
                zeta = np.stack([zl @ disp[k] for k in range(n)])
            if ref is None:
                norm = math.sqrt(float(np.sum(weights * np.abs(z[:mb]) ** 2) / weights.sum()))
        else:
            _, history, period, n_steps = self._history
            body, dbody, zeta, dzeta, norm = floquet_phasors(history, period, n_steps, lam,
                                                             vec, mb, n, weights)
            out = []
            for grp in self.groups:
                if grp.vector is not None:
                    out.append((grp.vector @ body, grp.vector @ dbody))
                else:
                    k = grp.blades[0]
                    out.append((zeta[k], dzeta[k]))
        if ref is not None:
            p_ref = out[ref][0]
            norm = math.sqrt(np.vdot(p_ref, p_ref).real / p_ref.size)
        if not norm > 0:
            if zeta is None:
                return self.phasors(omega, lam, vec, all_blades=True, ref=ref)
            norm = math.sqrt(float(np.mean(np.abs(zeta) ** 2))) or 1.0
        out = [(p_ / norm, q_ / norm) for p_, q_ in out]
        return out, body / norm, (None if zeta is None else zeta / norm)

    def reference_group(self, omega, lam, vec) -> int | None:
        """The group that moves most in mode ``vec`` (energy ``k_ref <|p|^2>``), or None
        when no element moves (the mode is untouched by the elements)."""
        ph, body, zeta = self.phasors(omega, lam, vec)
        energy = [g.k_ref * float(np.mean(np.abs(p) ** 2)) for g, (p, _) in
                  zip(self.groups, ph)]
        j = int(np.argmax(energy))
        # untouched: the elements' motion is round-off next to the mode's own (e.g. the
        # collective and differential lag modes of identical blades, which leave the hub)
        size = max(float(np.max(np.abs(body), initial=0.0)),
                   float(np.max(np.abs(zeta), initial=0.0)))
        moving = max(float(np.sqrt(np.mean(np.abs(p) ** 2))) for p, _ in ph)
        return j if sum(energy) > 0 and moving > 1e-9 * size else None

    def coefficients_at(self, r, ph):
        """Equivalent coefficients (scaled unknowns) of every group at mode scale ``r``."""
        out = []
        for grp, (p, q) in zip(self.groups, ph):
            k, c = equivalent_coefficients(grp.law, r * p, r * q)
            out.append(c / grp.c_ref)
            if grp.stiffness:
                out.append(k / grp.k_ref)
        return np.array(out)

    def at_rest(self) -> np.ndarray:
        """The scaled coefficients of vanishing motion (small-amplitude limits)."""
        return self._scaled(rest_coefficients(grp.law) for grp in self.groups)

    def _scaled(self, coefficients) -> np.ndarray:
        """The unknowns ``c / c_ref`` (and ``k / k_ref`` where a group has stiffness) from
        each group's ``(k, c)``."""
        out = []
        for grp, (k, c) in zip(self.groups, coefficients):
            out.append(c / grp.c_ref)
            if grp.stiffness:
                out.append(k / grp.k_ref)
        return np.array(out)

