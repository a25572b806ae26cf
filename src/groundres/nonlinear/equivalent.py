"""Equivalent linearisation of any set of nonlinear elements: limit cycles of any model.

Every element of a :class:`~groundres.model.GroundModel` (gear dampers on fuselage
coordinates, lag dampers on one blade or on every blade; any law of
:mod:`groundres.model.dampers`) is replaced by an equivalent stiffness ``k_e`` and
damping ``c_e`` at its own motion; a limit cycle is a self-consistent neutral
mode of the resulting linear model.

**The motion an element sees.** A neutral mode of the equivalent linear model
is, in general, ``y(t) = Re[p(W t) e^{i a t}]`` with ``p`` periodic in the rotor
azimuth ``phi = W t``: a function on the torus ``(theta, phi) = (a t, W t)``.

* Identical blades (n >= 3): in multiblade coordinates the model has constant
  coefficients, the mode is ``z e^{i a t}`` and a fuselage coordinate sees one
  frequency (``p`` constant). Blade k sees
  ``zeta_k = Re[P_k(phi) e^{i a t}]``, ``P_k = z_0 + sum_h (z_hc cos h psi_k +
  z_hs sin h psi_k) + z_d (-1)^k``, ``psi_k = phi + 2 pi k / n``: for the whirl
  modes (only the h = 1 pair) two frequencies ``a - W`` and ``a + W`` with the
  amplitudes ``|z_1c +- i z_1s| / 2`` of the regressive and progressive parts
  of the hub whirl. An isotropic hub whirls circularly and each blade sees one
  frequency; an anisotropic one (x only, or x and y different) elliptically,
  and the blade motion is quasi-periodic.
* Dissimilar blades or two blades: ``p`` is the periodic factor of the critical
  Floquet mode of the individual-blade equations, ``e^{-lambda t} Phi(t) v``.

**The approximation** (statistical linearisation on the torus): ``k_e``, ``c_e``
minimise the mean square of ``F(x, v) - k_e x - c_e v`` over the torus (uniform
in both angles, i.e. the long-time average of a quasi-periodic motion). Since
``<x v> = 0`` there,

    k_e = <F x> / <x^2>,      c_e = <F v> / <v^2>,

and for a velocity law, writing ``v = Re[Q(phi) e^{i theta}]``,

    c_e = sum_phi |Q|^2 c_DF(|Q|) / sum_phi |Q|^2

with the one-input describing function ``c_DF`` of
:mod:`groundres.nonlinear.describing` (closed forms, e.g. ``8 V / (3 pi)`` for
the quadratic damper, Eq. 24). This is exact in the energy the element
dissipates over the torus; it is the ordinary describing function when the
element sees one frequency (every fuselage element, and the paper's model
exactly: ``tests/nonlinear/test_equivalent.py``). Each frequency component of a
two-frequency input would in truth see its own gain (the dual-input describing
function); the error of using one gain is measured against time simulation
(``docs/nonlinear_elements.md``).

**The solutions.** Unknowns: the equivalent coefficients ``u`` (scaled by a
reference damping) and ``s = log r``, the scale of the mode (``r`` the RMS
displacement of the element group that moves most in it, so that one element
needs no inner iteration); equations ``c_e - c_eq,e(r p) = 0`` per
element group and ``Re lambda = 0``. At one speed every solution is found by a
scan in ``r`` (log grid) on every oscillatory mode, the element coefficients
solved self-consistently (Newton) at each ``r`` and the mode followed by its
shape; each sign change of ``Re lambda`` is refined by Newton on the whole
system. Branches are continued in speed by pseudo-arclength through folds in
:mod:`groundres.nonlinear.equivalent_continuation`. Stability is Loeb's criterion as in
:mod:`groundres.nonlinear.cycles`: growing the amplitude at fixed mode shape
must make the mode decay (``d Re lambda / d r < 0``), and every other root of
the equivalent model must be stable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.elements import targets
from ..model.ground import GroundModel, as_ground
from ..model.multiblade import inverse_coleman
from ..model.units import rad_s_to_rpm
from ..numerics.newton import fd_jacobian, newton
from ..status import Outcome, Status
from ..validation import check_real, check_speeds
from .describing import equivalent_damping

__all__ = ["equivalent_coefficients", "EquivalentModel", "EquivalentCycle",
           "EquivalentCycles", "EquivalentResponse", "equivalent_cycles",
           "equivalent_response"]

_N_THETA = 64            # fast angle samples for laws that need the 2-D torus average
_N_PHI = 64              # azimuth samples of a blade's phasor (multiblade form)


# -- the torus average ---------------------------------------------------------------

def equivalent_coefficients(law, p, q) -> tuple[float, float]:
    """``(k_e, c_e)`` of ``law`` for the motion ``x = Re[p e^{i theta}]``, ``v = Re[q e^{i theta}]``.

    ``p``, ``q`` (complex, shape (m,)) are the displacement and velocity phasors at
    m equally spaced azimuths (m = 1: one frequency). Module docstring.
    """
    p = np.atleast_1d(np.asarray(p, dtype=complex))
    q = np.atleast_1d(np.asarray(q, dtype=complex))
    if law.velocity_only:
        v = np.abs(q)
        w = v * v
        total = float(w.sum())
        if not total > 0:
            return _rest(law)
        keep = v > 1e-300
        c = float(np.sum(w[keep] * equivalent_damping(law, v[keep])) / total)
        return 0.0, c
    theta = 2.0 * np.pi * np.arange(_N_THETA) / _N_THETA
    e = np.exp(1j * theta)
    x = (p[:, None] * e[None, :]).real
    v = (q[:, None] * e[None, :]).real
    f = law.force_xv(x, v)
    xx, vv = float(np.sum(x * x)), float(np.sum(v * v))
    if not (xx > 0 and vv > 0):
        return _rest(law)
    return float(np.sum(f * x) / xx), float(np.sum(f * v) / vv)


def _rest(law):
    k, c = law.small_amplitude()
    return (k if math.isfinite(k) else 0.0), (c if math.isfinite(c) else 0.0)


# -- the equivalent linear model -------------------------------------------------------

@dataclass(frozen=True)
class _Group:
    """Targets sharing one pair of equivalent coefficients."""

    law: object
    label: str
    vector: np.ndarray | None       # body vector (gear), or None (blades)
    blades: tuple                   # blade indices
    stiffness: bool                 # has an equivalent stiffness unknown (elastomer)
    c_ref: float
    k_ref: float


class EquivalentModel:
    """A GroundModel's elements as unknown equivalent coefficients (module docstring).

    Built once per model; :meth:`mode` gives the tracked neutral-candidate mode of
    the equivalent linear model at a speed and coefficients, :meth:`residual` the
    self-consistency equations.
    """

    def __init__(self, model):
        ground = as_ground(model)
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

    # -- set up ---------------------------------------------------------------
    @staticmethod
    def _symmetric(ground, tg) -> bool:
        """Multiblade form: identical blades, n >= 3 and the same laws on every blade."""
        if not ground.has_multiblade_form:
            return False
        per_blade = [[t.law for t in tg if t.blade == k] for k in range(ground.n_blades)]
        return all(laws == per_blade[0] for laws in per_blade[1:])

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
                groups.append(_Group(t.law, label, None, blades, stiffness, c_ref, k_ref))
            else:
                mj = float(t.vector @ mass @ t.vector)
                kj = float(t.vector @ stiff @ t.vector)
                c_ref = 2.0 * math.sqrt(max(kj, mj * w_ref ** 2) * mj)
                name = ground.elements[t.element].at
                groups.append(_Group(t.law, f"gear {name}", t.vector, (), stiffness, c_ref,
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
    def _split(self, u):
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
        from ..model.ground import Fuselage

        base = self.base
        fus, rotor = base.fuselage, base.rotor
        damp, stiff = fus.damping.copy(), fus.stiffness.copy()
        for g, (k, c) in zip(self.groups, self._split(np.asarray(u, float))):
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
        """Multiblade M, C, K at ``omega`` and per unknown dC, dK (exact: affine)."""
        if self._omega == omega:
            return self._mats
        base = self.base
        mass, c_base, k_base = base.multiblade_mck(omega)
        d_c, d_k = [], []
        for g in self.groups:
            for kind in (("c", "k") if g.stiffness else ("c",)):
                if g.vector is not None:
                    unit = np.outer(g.vector, g.vector)
                    n = mass.shape[0]
                    pad = np.zeros((n, n))
                    m = unit.shape[0]
                    pad[:m, :m] = unit
                    dc, dk = (pad, np.zeros((n, n))) if kind == "c" else (np.zeros((n, n)), pad)
                else:
                    field_ = "lag_damper" if kind == "c" else "lag_spring"
                    b0 = base.rotor.blades[0]
                    up = base.with_rotor(base.rotor.with_all(
                        **{field_: getattr(b0, field_) + 1.0}))
                    _, c_up, k_up = up.multiblade_mck(omega)
                    dc, dk = c_up - c_base, k_up - k_base
                ref = g.c_ref if kind == "c" else g.k_ref
                d_c.append(ref * dc)
                d_k.append(ref * dk)
        self._omega = omega
        self._mats = (mass, c_base, k_base, np.array(d_c), np.array(d_k),
                      np.linalg.inv(mass))
        return self._mats

    # -- the mode -------------------------------------------------------------------
    def eigen(self, omega: float, u):
        """All eigenvalues and eigenvectors (displacement part) of the equivalent model.

        Multiblade form: the constant-coefficient state matrix. Floquet form:
        characteristic exponents ``log(mu)/T`` and monodromy eigenvectors.
        """
        if self.multiblade:
            mass, c0, k0, dc, dk, minv = self._matrices(omega)
            u = np.asarray(u, float)
            c = c0 + (u @ dc.reshape(u.size, -1)).reshape(c0.shape)
            k = k0 + (u @ dk.reshape(u.size, -1)).reshape(k0.shape)
            n = mass.shape[0]
            a = np.zeros((2 * n, 2 * n))
            a[:n, n:] = np.eye(n)
            a[n:, :n] = -minv @ k
            a[n:, n:] = -minv @ c
            lam, vec = np.linalg.eig(a)
            return lam, vec
        return self._floquet_eigen(omega, u)

    def _floquet_setup(self, omega):
        from ..linear.floquet import step_count
        from ..numerics import tableau

        if self._floquet_cache is not None and self._floquet_cache[0] == omega:
            return self._floquet_cache[1]
        st = tableau.N_STAGES
        rk = (tableau.A[:st, :st], tableau.B, tableau.C[:st])
        base = self.base
        n_steps = max(48, step_count(self.equivalent_linear_model(self.at_rest()), omega))
        period = 2.0 * np.pi / omega
        h = period / n_steps
        times = (np.arange(n_steps)[:, None] + rk[2][None, :]) * h
        mass, damp, stiff = base.periodic_matrices(omega, omega * times.ravel())
        size = mass.shape[1]
        setup = dict(n_steps=n_steps, h=h, period=period, minv=np.linalg.inv(mass),
                     damp=damp, stiff=stiff, units=self._unit_list(size), size=size, rk=rk)
        self._floquet_cache = (omega, setup)
        return setup

    def _unit_list(self, size):
        """Per unknown: ("c" | "k", unit matrix scaled by its reference)."""
        mb = self.base.n_body
        out = []
        for g in self.groups:
            unit = np.zeros((size, size))
            if g.vector is not None:
                unit[:mb, :mb] = np.outer(g.vector, g.vector)
            for b in g.blades:
                unit[mb + b, mb + b] = 1.0
            out.append(("c", g.c_ref * unit))
            if g.stiffness:
                out.append(("k", g.k_ref * unit))
        return out

    def _floquet_eigen(self, omega, u):
        with np.errstate(all="ignore"):         # overflow is detected and answered below
            return self._floquet_eigen_raw(omega, u)

    def _floquet_eigen_raw(self, omega, u):
        s = self._floquet_setup(omega)
        size, n_steps, h = s["size"], s["n_steps"], s["h"]
        damp, stiff = s["damp"].copy(), s["stiff"].copy()
        for val, (kind, unit) in zip(np.asarray(u, float), s["units"]):
            if kind == "c":
                damp += val * unit
            else:
                stiff += val * unit
        a_rk, b_rk, c_rk = s["rk"]
        st = c_rk.size
        amat = np.zeros((n_steps * st, 2 * size, 2 * size))
        amat[:, :size, size:] = np.eye(size)
        amat[:, size:, :size] = -s["minv"] @ stiff
        amat[:, size:, size:] = -s["minv"] @ damp
        amat = amat.reshape(n_steps, st, 2 * size, 2 * size)
        # a linear system's Runge-Kutta step is a matrix: k_i = K_i phi with
        # K_i = A_i (I + h sum_l a_il K_l), phi_{j+1} = (I + h sum_i b_i K_i) phi_j;
        # the K_i of every step at once, then the product along the period
        eye = np.eye(2 * size)
        kk = np.empty((st, n_steps, 2 * size, 2 * size))
        for i in range(st):
            y = eye + h * np.tensordot(a_rk[i, :i], kk[:i], axes=1) if i else eye
            kk[i] = amat[:, i] @ y
        steps = eye + h * np.tensordot(b_rk, kk, axes=1)
        phi = eye
        history = np.empty((n_steps, 2 * size, 2 * size))
        for j in range(n_steps):
            history[j] = phi
            phi = steps[j] @ phi
        if not np.all(np.isfinite(phi)):        # coefficients too stiff for the steps:
            nan = np.full(2 * size, np.nan)      # no answer here (the caller backs off)
            return nan.astype(complex), np.full((2 * size, 2 * size), np.nan, complex)
        mu, vec = np.linalg.eig(phi)
        lam = np.log(mu.astype(complex)) / s["period"]
        self._history = (omega, history, s["period"], n_steps)
        return lam, vec

    # -- phasors of a mode ---------------------------------------------------------
    def _trig(self):
        """Per blade and multiblade lag coordinate: the displacement and d/dphi factors."""
        if getattr(self, "_trig_cache", None) is None:
            phi = 2.0 * np.pi * np.arange(_N_PHI) / _N_PHI
            # (azimuth, blade, coordinate) -> (blade, coordinate, azimuth)
            self._trig_cache = tuple(np.ascontiguousarray(np.moveaxis(f, 0, -1)) for f in
                                     inverse_coleman(self.base.n_blades, phi))
        return self._trig_cache

    def phasors(self, omega, lam, vec, *, all_blades: bool = True, ref: int | None = None):
        """Per group: displacement and velocity phasors ``(p, q)`` over the azimuth, and
        the mode's normalisation (module docstring), for eigenpair ``(lam, vec)``.

        Returns ``(list of (p, q), body (m, k), blades (n, k))``: the body and blade
        displacement phasors at the azimuth samples, all scaled to unit RMS of the
        mass-weighted fuselage displacement, or with ``ref`` to unit RMS displacement
        of element group ``ref``. Without ``all_blades`` (multiblade form) only the
        blades the groups need are computed.
        """
        g = self.base
        mb, n = g.n_body, g.n_blades
        a = float(lam.imag)
        weights = np.diag(g.body_mass)
        if self.multiblade:
            z = vec[:mb + n]
            body = z[:mb, None]
            dbody = 1j * a * body
            disp, rate = self._trig()
            blades = range(n) if all_blades else sorted({grp.blades[0] for grp in self.groups
                                                        if grp.vector is None})
            zeta = np.zeros((n, _N_PHI), dtype=complex)
            dzeta = np.zeros((n, _N_PHI), dtype=complex)
            zl = z[mb:]
            for k in blades:
                zeta[k] = zl @ disp[k]
                dzeta[k] = 1j * a * zeta[k] + omega * (zl @ rate[k])
            norm = math.sqrt(float(np.sum(weights * np.abs(z[:mb]) ** 2) / weights.sum()))
        else:
            _, history, period, n_steps = self._history
            t = np.arange(n_steps) * (period / n_steps)
            y = history @ vec                                  # (steps, 2N)
            # the periodic factor; for a mode damped by more than e^-700 per revolution
            # it is not representable (exp overflows where the history underflowed): its
            # phasors come out non-finite, as before, without a warning per scan point
            with np.errstate(over="ignore", invalid="ignore"):
                y = y * np.exp(-lam * t)[:, None]
                size = mb + n
                body, dbody = y[:, :mb].T, y[:, size:size + mb].T
                zeta, dzeta = y[:, mb:size].T, y[:, size + mb:].T
                norm = math.sqrt(float(np.sum(weights[:, None] * np.abs(body) ** 2)
                                       / (weights.sum() * body.shape[1])))
        out = []
        for grp in self.groups:
            if grp.vector is not None:
                out.append((grp.vector @ body, grp.vector @ dbody))
            else:
                k = grp.blades[0]
                out.append((zeta[k], dzeta[k]))
        if ref is not None:
            norm = math.sqrt(float(np.mean(np.abs(out[ref][0]) ** 2)))
        if not norm > 0:
            norm = math.sqrt(float(np.mean(np.abs(zeta) ** 2))) or 1.0
        out = [(p / norm, q / norm) for p, q in out]
        return out, body / norm, zeta / norm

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
        out = []
        for grp in self.groups:
            k, c = _rest(grp.law)
            out.append(c / grp.c_ref)
            if grp.stiffness:
                out.append(k / grp.k_ref)
        return np.array(out)


# -- tracking a mode ---------------------------------------------------------------------

def _mac(a, b) -> float:
    den = np.vdot(a, a).real * np.vdot(b, b).real
    return float(abs(np.vdot(a, b)) ** 2 / den) if den > 0 else 0.0


class _Track:
    """One mode followed by its shape (MAC) through residual evaluations, its scale the
    amplitude of element group ``group``."""

    def __init__(self, em: EquivalentModel, ref_vec, ref_lam, group: int):
        self.em = em
        self.ref = np.asarray(ref_vec, complex)
        self.lam = complex(ref_lam)
        self.group = group          # the element group whose amplitude is the scale r
        self.chord = None           # a Jacobian of the inner solve, reused along the scan

    def phasors(self, omega, lam, vec, all_blades=False):
        return self.em.phasors(omega, lam, vec, all_blades=all_blades, ref=self.group)

    def pick(self, lam, vec):
        if not np.all(np.isfinite(lam)):
            return 0                    # no eigen-solution here: keep the reference
        best, score = 0, -1.0
        n = vec.shape[0] // (1 if not self.em.multiblade else 2)
        for j in range(lam.size):
            if self.em.multiblade and lam[j].imag <= 0:
                continue
            m = _mac(self.ref[:n], vec[:n, j])
            closeness = 1.0 / (1.0 + abs(lam[j] - self.lam) / (abs(self.lam) + 1e-12))
            val = m + 0.05 * closeness
            if val > score:
                best, score = j, val
        self.ref, self.lam = vec[:, best], lam[best]
        return best

    def mode(self, omega, u):
        lam, vec = self.em.eigen(omega, u)
        j = self.pick(lam, vec)
        return lam, vec, j

    def residual(self, u, s, omega):
        """Self-consistency (per unknown) and the neutral condition."""
        lam, vec, j = self.mode(omega, u)
        ph, _, _ = self.phasors(omega, lam[j], vec[:, j])
        target = self.em.coefficients_at(math.exp(s), ph)
        return np.concatenate([np.asarray(u) - target,
                               [lam[j].real / self.em.reference_frequency]])


# -- results ------------------------------------------------------------------------

@dataclass(frozen=True)
class EquivalentCycle(Outcome):
    """One limit cycle of the equivalent linearisation.

    Attributes
    ----------
    speed : float
        Rotor speed (rad/s for an SI model, omega~ for a scaled one).
    frequency : float
        Dominant fixed-frame frequency of the fuselage motion (same unit).
    scale : float
        ``r``, RMS displacement of the reference element group (``reference``, an
        index into the model's element groups) over the torus.
    body_amplitudes : dict
        Fuselage coordinate -> amplitude (half peak-to-peak), m or rad.
    hub_amplitudes : (float, float)
        Hub x and y amplitudes.
    lag_amplitudes : ndarray (n,)
        Peak lag angle of each blade, rad.
    coefficients : tuple of (label, stiffness, damping)
        Equivalent coefficients per element group.
    stable : bool
    growth_slope : float
        ``d Re lambda / d log r`` at fixed mode shape (Loeb; < 0 for a stable cycle).
    others_stable : bool
    status : Status
    """

    speed: float
    frequency: float
    scale: float
    body_amplitudes: dict
    hub_amplitudes: tuple
    lag_amplitudes: np.ndarray = field(repr=False)
    coefficients: tuple = field(repr=False)
    stable: bool = False
    growth_slope: float = math.nan
    others_stable: bool = False
    status: Status = Status.CONVERGED
    vector: np.ndarray = field(repr=False, default=None)
    unknowns: np.ndarray = field(repr=False, default=None)
    reference: int = 0

    @property
    def lag_amplitude(self) -> float:
        """Largest peak lag angle over the blades, rad."""
        return float(np.max(self.lag_amplitudes)) if self.lag_amplitudes.size else 0.0

    def to_dict(self, units: str = "SI") -> dict:
        out = {"speed": self.speed, "frequency": self.frequency, "scale": self.scale,
               "body_amplitudes": dict(self.body_amplitudes),
               "hub_amplitudes": list(self.hub_amplitudes),
               "lag_amplitude_rad": self.lag_amplitude,
               "lag_amplitudes_rad": self.lag_amplitudes.tolist(),
               "coefficients": [{"element": lab, "stiffness": k, "damping": c}
                                for lab, k, c in self.coefficients],
               "stable": self.stable, "growth_slope": self.growth_slope,
               "others_stable": self.others_stable, "status": self.status.code}
        if units == "SI":
            out["rpm"] = float(rad_s_to_rpm(self.speed))
            out["lag_amplitude_deg"] = math.degrees(self.lag_amplitude)
        return out


@dataclass(frozen=True)
class EquivalentCycles:
    """Every equivalent-linearisation limit cycle at one speed, ascending in scale.

    ``success``: every cycle's status is a success (True when there is none);
    ``status`` ``SUCCESS`` or ``FAILED``; ``message`` joins ``messages``.
    """

    model: GroundModel = field(repr=False)
    speed: float
    cycles: tuple
    messages: tuple = ()

    def __len__(self):
        return len(self.cycles)

    def __iter__(self):
        return iter(self.cycles)

    def __getitem__(self, k):
        return self.cycles[k]

    @property
    def success(self) -> bool:
        return all(c.status.success for c in self.cycles)

    @property
    def status(self) -> Status:
        return Status.SUCCESS if self.success else Status.FAILED

    @property
    def message(self) -> str:
        return "; ".join(self.messages) if self.messages else self.status.message


@dataclass(frozen=True)
class EquivalentResponse:
    """Equivalent-linearisation cycles at many speeds."""

    model: GroundModel = field(repr=False)
    speeds: np.ndarray
    at_speed: tuple = field(repr=False)

    @property
    def cycles(self) -> list:
        return [c for cs in self.at_speed for c in cs]

    @property
    def counts(self) -> np.ndarray:
        return np.array([len(c) for c in self.at_speed])

    @property
    def messages(self) -> tuple:
        return tuple(m for cs in self.at_speed for m in cs.messages)


# -- the cycle from a converged point ---------------------------------------------------------

def _cycle(em: EquivalentModel, track: _Track, u, s, omega, status) -> EquivalentCycle:
    lam, vec, j = track.mode(omega, u)
    ph, body, zeta = track.phasors(omega, lam[j], vec[:, j], all_blades=True)
    r = math.exp(s)
    g = em.base
    # Loeb: grow the amplitude at fixed shape; the mode must decay
    ds = 1e-5
    du = em.coefficients_at(r * math.exp(ds), ph) - em.coefficients_at(r, ph)
    probe = _Track(em, vec[:, j], lam[j], track.group)
    lam2, _, j2 = probe.mode(omega, np.asarray(u) + du)
    slope = (lam2[j2].real - lam[j].real) / ds
    others = np.delete(lam, [j] + ([int(np.argmin(np.abs(lam - np.conj(lam[j]))))]
                                   if em.multiblade else []))
    others_stable = bool(np.all(others.real < 1e-9 * em.reference_frequency))
    body_amp = {name: float(r * np.max(np.abs(body[i]))) for i, name in
                enumerate(g.fuselage.names)}
    hub = g.fuselage.hub @ body
    hub_amp = (float(r * np.max(np.abs(hub[0]))), float(r * np.max(np.abs(hub[1]))))
    lag = r * np.max(np.abs(zeta), axis=1)
    freq = _dominant_frequency(em, omega, lam[j], body, g)
    coeffs = [(grp.label, k, c) for grp, (k, c) in
              zip(em.groups, em._split(np.asarray(u, float)))]
    return EquivalentCycle(speed=float(omega), frequency=freq, scale=r, body_amplitudes=body_amp,
                           hub_amplitudes=hub_amp, lag_amplitudes=lag, coefficients=tuple(coeffs),
                           stable=bool(slope < 0 and others_stable), growth_slope=float(slope),
                           others_stable=others_stable, status=status,
                           vector=vec[:, j].copy(), unknowns=np.array(u, float),
                           reference=track.group)


def _dominant_frequency(em, omega, lam, body, g) -> float:
    a = abs(float(lam.imag))
    if em.multiblade:
        return a
    # the body phasor's strongest azimuthal harmonic h: frequency |a + h W|
    spec = np.abs(np.fft.fft(body, axis=1)).sum(axis=0)
    h = int(np.argmax(spec))
    m = spec.size
    h = h - m if h > m // 2 else h
    return abs(float(lam.imag) + h * omega)


# -- all cycles at one speed ----------------------------------------------------------------

def _start_modes(em: EquivalentModel, omega):
    """Oscillatory eigenpairs of the model at rest (Im > 0), as tracking seeds."""
    u0 = em.at_rest()
    lam, vec = em.eigen(omega, u0)
    seeds = []
    for j in range(lam.size):
        if em.multiblade and lam[j].imag <= 1e-9 * em.reference_frequency:
            continue
        seeds.append((lam[j], vec[:, j]))
    if not em.multiblade:            # Floquet: the least stable mode of each conjugate pair
        seeds.sort(key=lambda p: -p[0].real)
        picked = []
        for lam_j, v in seeds:
            if any(abs(lam_j.real - q[0].real) < 1e-9 * em.reference_frequency and
                   (_mac(v, np.conj(q[1])) > 0.99 or abs(lam_j - q[0]) < 1e-9 * abs(q[0]))
                   for q in picked):
                continue                # a conjugate, or a repeated multiplier's twin
            picked.append((lam_j, v))
        seeds = picked[:3]
    return u0, seeds


def _scan_bounds(em: EquivalentModel, omega):
    """``log r`` range of the scan: mode scales from negligible to saturating elements."""
    high = 1e3 if em.model.units == "scaled" else 10.0      # SI: 10 m or 10 rad
    return math.log(1e-8), math.log(high)


def equivalent_cycles(model, speed: float, *, n_scan: int = 120) -> EquivalentCycles:
    """Every limit cycle of the equivalent linearisation at rotor speed ``speed``.

    Parameters
    ----------
    model : GroundModel or Rotorcraft
        With one or more nonlinear elements.
    speed : float
        Rotor speed (rad/s for an SI model; omega~ for a scaled one).
    n_scan : int
        Points of the log-scale scan of the mode amplitude (module docstring).
    """
    em = model if isinstance(model, EquivalentModel) else EquivalentModel(model)
    w = check_real("speed", speed, 0.0, low_open=True)
    return _cycles_at(em, w, n_scan)


def _cycles_at(em, w, n_scan):
    lo, hi = _scan_bounds(em, w)
    grid = np.linspace(lo, hi, n_scan)
    u0, seeds = _start_modes(em, w)
    found, messages = [], []
    for lam0, vec0 in seeds:
        group = em.reference_group(w, lam0, vec0)
        if group is None:               # no element moves in this mode: nothing changes
            continue
        track = _Track(em, vec0, lam0, group)
        for a, b in _scan(em, track, u0, grid, w):
            if a[2] * b[2] < 0:
                sol = _refine(em, a, b, w, group)
                if sol is not None:
                    found.append(sol)
    cycles = _unique(found)
    cycles.sort(key=lambda c: c.scale)
    return EquivalentCycles(model=em.model, speed=w, cycles=tuple(cycles),
                            messages=tuple(messages))


def _scan(em, track, u0, grid, w, min_mac: float = 0.9, max_halvings: int = 4):
    """Consecutive scan points ``(s, u, Re lambda, vector, lambda)`` along ``grid``.

    A step whose mode shape turns too much (MAC below ``min_mac``: modes close to
    each other) is halved, so the track does not jump to a neighbouring mode; a
    mode whose eigenvalue does not move (untouched by the elements, possibly
    repeated, so that its shape is arbitrary) is not held back.
    """
    n = track.ref.size // 2 if em.multiblade else track.ref.size
    u, prev, before = np.asarray(u0, float), None, None
    for s_target in grid:
        s_from = prev[0] if prev is not None else s_target
        step = s_target - s_from
        s = s_target
        halvings = 0
        while True:
            saved = (track.ref.copy(), track.lam)
            u_new, ok = _inner(em, track, _predict(before, prev, u, s), s, w)
            if ok:
                lam, vec, j = track.mode(w, u_new)
                if prev is None or halvings >= max_halvings or \
                        abs(lam[j] - prev[4]) <= 1e-6 * abs(prev[4]) or \
                        _mac(prev[3][:n], vec[:n, j]) >= min_mac:
                    point = (s, u_new.copy(), lam[j].real, vec[:, j].copy(), lam[j])
                    if abs(lam[j].imag) < 1e-3 * abs(lam[j]):
                        return              # overdamped: no oscillation, no cycle beyond
                    if prev is not None:
                        yield prev, point
                    before, prev, u = prev, point, u_new
                    if s >= s_target:
                        break
                    if halvings:                # the shape turns less: lengthen again
                        halvings -= 1
                        step *= 2.0
                    s = min(s + step, s_target)
                    continue
            track.ref, track.lam = saved
            if prev is None or halvings >= max_halvings:
                prev = None if not ok else prev
                break
            halvings += 1
            step *= 0.5
            s = prev[0] + step


def _predict(before, prev, u, s):
    """Start for the coefficients at scale ``s``: extrapolated from the last two scan
    points (in log for positive coefficients, a power law in the scale)."""
    if before is None or prev is None or prev[0] == before[0]:
        return u
    t = (s - prev[0]) / (prev[0] - before[0])
    u1, u2 = before[1], prev[1]
    if np.all(u1 > 0) and np.all(u2 > 0):
        return np.exp(np.log(u2) + t * (np.log(u2) - np.log(u1)))
    return u2 + t * (u2 - u1)


def _inner(em, track, u, s, w):
    """Coefficients consistent with scale ``exp(s)`` on the tracked mode."""
    r = math.exp(s)

    def fun(x):
        if not np.all(np.isfinite(x)):
            return np.full(x.size, np.nan)
        lam, vec, j = track.mode(w, x)
        if not np.isfinite(lam[j]):
            return np.full(x.size, np.nan)
        ph, _, _ = track.phasors(w, lam[j], vec[:, j])
        return x - em.coefficients_at(r, ph)

    x = np.asarray(u, float)
    f = fun(x)
    tol = 1e-9                      # the scan brackets only; _refine polishes the roots
    if np.max(np.abs(f)) <= tol * (1.0 + np.max(np.abs(x))):
        return x, True
    for _ in range(12):             # fixed point: one step when the scale element is alone
        if not np.all(np.isfinite(f)):
            break
        x_new = x - f
        f_new = fun(x_new)
        if np.max(np.abs(f_new)) <= tol * (1.0 + np.max(np.abs(x_new))):
            return x_new, True
        if np.max(np.abs(f_new)) > 0.8 * np.max(np.abs(f)):
            break                   # not contracting: Newton
        x, f = x_new, f_new
    # chord Newton: the Jacobian of an earlier scan point (one evaluation per step), then
    # a fresh one at this point, then full Newton
    if x.size > 1 and em.multiblade:     # (measured slower in the Floquet form)
        for fresh in (False, True):
            if fresh or track.chord is None or track.chord.shape != (x.size, x.size):
                track.chord = fd_jacobian(fun)(x)
            chord = track.chord
            res = newton(fun, x, lambda _: chord, xtol=1e-8, maxiter=8)
            if res.success:
                return res.x, True
    res = newton(fun, x, None, xtol=1e-10, maxiter=20)
    return (res.x, True) if res.success else (u, False)


def _refine(em, a, b, w, group):
    """Newton on the whole system from the bracket ``a``-``b`` of the scan."""
    sa, ua, ga, va, la = a
    sb, ub, gb, vb, lb = b
    t = ga / (ga - gb)
    s0 = sa + t * (sb - sa)
    u0 = ua + t * (ub - ua)
    track = _Track(em, va if t < 0.5 else vb, la if t < 0.5 else lb, group)

    def fun(x):
        return track.residual(x[:-1], x[-1], w)

    res = newton(fun, np.concatenate([u0, [s0]]), None, xtol=1e-13, maxiter=40,
                 line_search=True)
    if not res.success:             # round-off floor below the step tolerance: accept
        if not (np.all(np.isfinite(res.x)) and np.max(np.abs(fun(res.x))) < 1e-10):
            return None
    u, s = res.x[:-1], res.x[-1]
    if not (min(sa, sb) - 1.0 <= s <= max(sa, sb) + 1.0):
        return None
    return _cycle(em, track, u, s, w, res.status)


def _unique(found):
    out = []
    for c in found:
        if any(abs(math.log(c.scale / d.scale)) < 1e-6 and
               abs(c.frequency - d.frequency) < 1e-6 * (1 + abs(d.frequency)) for d in out):
            continue
        out.append(c)
    return out


def equivalent_response(model, speeds, *, n_scan: int = 120) -> EquivalentResponse:
    """:func:`equivalent_cycles` at every speed of ``speeds``."""
    em = model if isinstance(model, EquivalentModel) else EquivalentModel(model)
    w = check_speeds("speeds", speeds)
    return EquivalentResponse(model=em.model, speeds=w,
                              at_speed=tuple(_cycles_at(em, float(x), n_scan) for x in w))

