"""Exact periodic orbits of a GroundModel's multiblade equations, by shooting.

With identical linear blades (n >= 3) and the nonlinear elements on fuselage
coordinates only (gear dampers), the multiblade equations of
:meth:`~groundres.model.ground.GroundModel.multiblade_matrices` are autonomous at a
constant rotor speed W: in first-order form, ``y = (q, q')`` with ``q`` the
fuselage and multiblade lag coordinates,

    y' = A(W) y + sum_e g_e F_e(b_e . q, b_e . q'),     g_e = -(0, M^-1 b_e),

``A`` the state matrix of ``M q'' + (C0 + W C1) q' + (K0 + W K1 + W^2 K2) q = 0``.
A limit cycle is then a periodic orbit of an autonomous ODE: it is found by
single shooting (:func:`groundres.numerics.shooting.solve_orbit`, Newton on
``y(T; y0) - y0 = 0`` with the phase condition ``q_j'(0) = 0``, ``j`` the fuselage
coordinate that moves most), seeded from each equivalent-linearisation cycle
(:func:`groundres.nonlinear.equivalent.equivalent_cycles`: the state
``Re(s v)`` of its eigenvector ``v`` scaled to the cycle's amplitudes, started at
that coordinate's extreme), and its stability is read from the Floquet
multipliers of the monodromy matrix (the trivial multiplier 1 excluded).

**Jacobian.** The linear part is exact (``A``; ``dA/dW`` from ``C1``, ``K1``,
``K2``). The element laws have no derivatives in their API, so their slopes
``dF/dv`` (and ``dF/dx`` for a displacement-dependent law) are central
differences of the scalar law, step ``1e-7 (1 + |v|)`` (exact to rounding for
the quadratic damper); the monodromy then comes from the variational equations
integrated with the orbit (scipy DOP853, rtol 1e-11), as in
:mod:`groundres.timedomain.orbits` for the paper's model. The compiled kernel
(:func:`~groundres.timedomain.equations.ground_multiblade_params`) integrates
the same equations but has no Jacobian; it is the test's route to the same motion.

**Outside this form** (dissimilar or two blades, a nonlinear lag damper) the
individual-blade equations are periodic in time with the rotor period and the
response to a whirl of another frequency is quasi-periodic: there is no
isolated periodic orbit to shoot for, and :func:`groundres.timedomain.motion.
simulate_ground` is the tool.

Amplitudes are half the peak-to-peak over one period (as in
:func:`~groundres.timedomain.motion.simulate_ground`). Blade k's lag angle is
``zeta_0 + sum_h (zeta_hc cos h psi_k + zeta_hs sin h psi_k) + (-1)^k zeta_d`` with
``psi_k = W t + 2 pi k / n`` (:func:`~groundres.model.ground.multiblade_coordinates`);
over a long time the blade meets the orbit at every azimuth, so its amplitude is
taken over the torus (orbit phase x azimuth).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import ModelError
from ..model.elements import targets
from ..model.ground import GroundModel, as_model
from ..model.multiblade import inverse_coleman
from ..model.units import amplitude_keys, rad_s_to_rpm
from ..numerics.shooting import floquet_split, solve_orbit, variational_flow
from ..status import Status
from ..validation import check_real
from .orbits import STABILITY_MARGIN

__all__ = ["GroundOrbit", "GroundOrbits", "ground_periodic_orbits", "ground_orbit_from_seed",
           "multiblade_vector_field", "equivalent_seed"]

_SAMPLES = 1024          # samples of one period for the amplitudes
_AZIMUTHS = 128          # azimuth samples of the blades' torus


@dataclass(frozen=True)
class GroundOrbit:
    """One periodic orbit of the multiblade equations at one rotor speed.

    Attributes
    ----------
    speed : float
        Rotor speed W (rad/s for an SI model, omega~ for a scaled one).
    period, frequency : float
        Period (s, or scaled time) and ``2 pi / period``.
    amplitudes : dict
        Fuselage coordinate -> half peak-to-peak over the orbit (m or rad).
    hub_amplitudes : (float, float)
        Of the hub's x and y displacement.
    lag_amplitude : float
        Largest blade lag amplitude over the blades and azimuths, rad.
    y0 : ndarray (2N,)
        Multiblade state ``(q, q')`` at t = 0.
    multipliers : ndarray of complex (2N - 1,)
        Non-trivial Floquet multipliers, by decreasing modulus.
    trivial_multiplier : complex
    stable : bool
        Every non-trivial ``|mu| < 1 + STABILITY_MARGIN`` (meaningful when ``success``).
    success, status, message
        Newton's outcome on the shooting equations.
    seed : EquivalentCycle or None
        The equivalent-linearisation cycle the shooting started from.
    """

    speed: float
    period: float
    frequency: float
    amplitudes: dict
    hub_amplitudes: tuple
    lag_amplitude: float
    y0: np.ndarray = field(repr=False)
    multipliers: np.ndarray = field(repr=False)
    trivial_multiplier: complex
    stable: bool
    success: bool
    status: Status
    message: str
    residual_norm: float = 0.0
    iterations: int = 0
    seed: object = field(repr=False, default=None)

    @property
    def max_multiplier(self) -> float:
        """Largest modulus of the non-trivial multipliers."""
        return float(np.abs(self.multipliers).max()) if self.multipliers.size else 0.0

    def to_dict(self, units: str = "SI") -> dict:
        out = {"status": self.status.code, "success": self.success, "message": self.message,
               "stable": self.stable, "max_multiplier": self.max_multiplier,
               "multipliers_abs": np.abs(self.multipliers).tolist(),
               "residual_norm": self.residual_norm, "iterations": self.iterations}
        if units == "SI":
            out = {"rpm": float(rad_s_to_rpm(self.speed)), "rad_s": self.speed,
                   "frequency_rad_s": self.frequency,
                   "frequency_hz": self.frequency / (2.0 * math.pi),
                   "period_s": self.period} | out
            out |= amplitude_keys(self.amplitudes, self.hub_amplitudes)
            out["lag_amplitude_deg"] = math.degrees(self.lag_amplitude)
        else:
            out = {"omega": self.speed, "frequency": self.frequency,
                   "period": self.period} | out
            out |= amplitude_keys(self.amplitudes, self.hub_amplitudes, si=False)
            out["hub_amplitude_x"], out["hub_amplitude_y"] = self.hub_amplitudes
            out["lag_amplitude_rad"] = self.lag_amplitude
        return out


@dataclass(frozen=True)
class GroundOrbits:
    """Every distinct periodic orbit found at one speed (and the failed seeds).

    ``success``: every seed converged (True when there was none); ``status``
    ``NOT_FOUND`` when seeds were given and none converged.
    """

    model: GroundModel = field(repr=False)
    speed: float
    orbits: tuple
    seeds: tuple = field(repr=False, default=())
    messages: tuple = ()

    def __len__(self):
        return len(self.orbits)

    def __iter__(self):
        return iter(self.orbits)

    def __getitem__(self, k):
        return self.orbits[k]

    @property
    def converged(self) -> tuple:
        return tuple(o for o in self.orbits if o.success)

    @property
    def success(self) -> bool:
        return all(o.success for o in self.orbits)

    @property
    def status(self) -> Status:
        if not self.orbits or self.success:
            return Status.SUCCESS
        return Status.FAILED if self.converged else Status.NOT_FOUND

    @property
    def message(self) -> str:
        failed = [o.message for o in self.orbits if not o.success]
        return self.status.message if not failed else "; ".join(failed)

    def to_dict(self) -> dict:
        units = self.model.units
        return {"speed": self.speed, "status": self.status.code, "success": self.success,
                "message": self.message, "orbits": [o.to_dict(units) for o in self.orbits],
                "messages": list(self.messages)}


# -- the vector field ----------------------------------------------------------------------
def _check_form(model) -> GroundModel:
    g = as_model(model)
    if not g.has_multiblade_form:
        raise ModelError(
            f"periodic orbits need n >= 3 identical blades (autonomous multiblade equations); "
            f"this rotor has {g.n_blades} {'identical' if g.is_identical else 'dissimilar'} "
            f"blades: its steady state is quasi-periodic, use simulate (simulate_ground)")
    if not g.elements:
        raise ModelError("the model has no nonlinear element: no isolated periodic orbit "
                         "(add a gear damper law)")
    for t in targets(g):
        if t.on_blade:
            raise ModelError(
                f"periodic orbits are supported with elements on fuselage coordinates only; "
                f"element {t.element + 1} ({g.elements[t.element].label}) acts on a blade, "
                f"which makes the steady state quasi-periodic: use simulate (simulate_ground)")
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


class _Field:
    """``f(y, W)``, ``df/dy`` and ``df/dW`` of the multiblade equations (module docstring)."""

    def __init__(self, g: GroundModel):
        mass, c0, c1, k0, k1, k2, _ = g.multiblade_matrices()
        self.size = size = mass.shape[0]
        minv = np.linalg.inv(mass)
        self._mats = (minv, c0, c1, k0, k1, k2)
        tg = targets(g)
        self.b = np.zeros((len(tg), size))
        for i, t in enumerate(tg):
            self.b[i, :g.n_body] = t.vector
        self.g = -(minv @ self.b.T)                     # (size, n_el): M^-1 b_e, negated
        self.laws = [t.law for t in tg]
        self.slopes = [_slopes(t.law) for t in tg]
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


def multiblade_vector_field(model):
    """``(fun, jac, dfdp)`` of the multiblade equations in first-order form, ``p`` = W."""
    fld = _Field(_check_form(model))
    return fld.fun, fld.jac, fld.dfdp


# -- amplitudes over one period --------------------------------------------------------------
def _amplitudes(g, fun, w, y0, period):
    """Fuselage, hub and largest blade amplitudes (half peak-to-peak) over one period."""
    t = np.linspace(0.0, period, _SAMPLES, endpoint=False)
    sol = solve_ivp(lambda _t, y: fun(y, w), (0.0, period), np.asarray(y0, float),
                    method="DOP853", rtol=1e-11, atol=1e-14 * (1.0 + np.max(np.abs(y0))),
                    t_eval=t)
    m = g.n_body
    if not sol.success or sol.y.shape[1] != _SAMPLES:
        nan = math.nan
        return {c: nan for c in g.fuselage.names}, (nan, nan), nan
    q = sol.y[:m]
    half = 0.5 * np.ptp(q, axis=1)
    hub = 0.5 * np.ptp(g.fuselage.hub @ q, axis=1)
    lag = sol.y[m:g.n_body + g.n_blades]                       # multiblade lag coordinates
    phi = 2.0 * np.pi * np.arange(_AZIMUTHS) / _AZIMUTHS
    factors = np.moveaxis(inverse_coleman(g.n_blades, phi).matrix, 0, -1)  # (blade, coord, az.)
    zeta = np.einsum("kjp,jt->ktp", np.ascontiguousarray(factors), lag)  # (blade, time, az.)
    lag_amp = float(np.max(0.5 * (zeta.max(axis=(1, 2)) - zeta.min(axis=(1, 2)))))
    return ({c: float(v) for c, v in zip(g.fuselage.names, half)},
            (float(hub[0]), float(hub[1])), lag_amp)


# -- shooting ----------------------------------------------------------------------------
def equivalent_seed(model, cycle):
    """Shooting guess ``(y0, period)`` from an equivalent-linearisation cycle.

    ``y0 = Re(s v e^{i theta})``: the cycle's state eigenvector ``v`` scaled so that the
    fuselage coordinate that moves most has the cycle's amplitude, at its extreme.
    """
    g = as_model(model)
    m = g.n_body
    vec = np.asarray(cycle.vector, dtype=complex)
    names = g.fuselage.names
    j = int(np.argmax(np.abs(vec[:m])))
    scale = cycle.body_amplitudes[names[j]] / abs(vec[j])
    y0 = (scale * vec * np.exp(-1j * np.angle(vec[j]))).real
    y0[vec.size // 2 + j] = 0.0
    return y0, 2.0 * np.pi / cycle.frequency


def _phase_index(fld: _Field, y0, w, m) -> int:
    """The velocity of the fuselage coordinate whose acceleration is largest at ``y0``."""
    acc = fld.fun(np.asarray(y0, float), w)[fld.size + np.arange(m)]
    return fld.size + int(np.argmax(np.abs(acc)))


def ground_orbit_from_seed(model, speed: float, y0, period: float, *, tol: float = 1e-9,
                           seed=None, _field=None) -> GroundOrbit:
    """Newton's method on the shooting equations from the guess ``(y0, period)``.

    ``y0`` is a multiblade state ``(q, q')`` (shape (2N,)); ``tol`` the residual
    tolerance relative to the state's size.
    """
    g = _check_form(model)
    w = check_real("speed", speed, 0.0, low_open=True)
    fld = _Field(g) if _field is None else _field
    y0 = np.asarray(y0, dtype=float)
    if y0.shape != (2 * fld.size,):
        raise ModelError(f"seed state must have {2 * fld.size} entries (q, q' in "
                         f"{', '.join(g.coordinate_names)}), got shape {y0.shape}")
    period = check_real("period", period, 0.0, low_open=True)
    size = float(np.max(np.abs(y0)))
    flow = variational_flow(fld.fun, fld.jac, fld.dfdp, rtol=1e-11,
                            atol=1e-13 * max(size, 1e-300))
    k = _phase_index(fld, y0, w, g.n_body)
    res = solve_orbit(flow, y0, period, w, phase_index=k,
                      tol=tol * size / (1.0 + max(size, period)))
    success, status, message = res.success, res.status, res.message
    if success and float(np.max(np.abs(res.y0))) < 1e-6 * size:
        success, status = False, Status.FAILED
        message = "the shooting converged onto the equilibrium (no orbit from this seed)"
    trivial, others = floquet_split(res.monodromy, fld.fun(res.y0, w))
    amps, hub, lag = _amplitudes(g, fld.fun, w, res.y0, res.period)
    return GroundOrbit(speed=w, period=res.period, frequency=2.0 * math.pi / res.period,
                       amplitudes=amps, hub_amplitudes=hub, lag_amplitude=lag, y0=res.y0,
                       multipliers=others, trivial_multiplier=trivial,
                       stable=bool(np.all(np.abs(others) < 1.0 + STABILITY_MARGIN)),
                       success=bool(success), status=status, message=message,
                       residual_norm=res.residual_norm, iterations=res.iterations, seed=seed)


def _same(a: GroundOrbit, b: GroundOrbit, rtol: float = 1e-5) -> bool:
    if abs(a.period - b.period) > rtol * a.period:
        return False
    big = max(max(a.amplitudes.values()), 1e-300)
    return all(abs(a.amplitudes[c] - b.amplitudes[c]) <= rtol * big for c in a.amplitudes)


def ground_periodic_orbits(model, speed: float, *, seeds=None, tol: float = 1e-9,
                           cycles=None) -> GroundOrbits:
    """Exact periodic orbits of a GroundModel at rotor speed ``speed`` (module docstring).

    Parameters
    ----------
    model : GroundModel or PaperForm
        Identical blades, n >= 3, elements on fuselage coordinates (else ModelError).
    speed : float
        Rotor speed (rad/s for an SI model, omega~ for a scaled one).
    seeds : iterable, optional
        ``(y0, period)`` pairs (multiblade states) or equivalent-linearisation cycles;
        default every cycle of :func:`~groundres.nonlinear.equivalent.equivalent_cycles`.
    cycles : EquivalentCycles, optional
        Precomputed equivalent-linearisation cycles at this speed (the default seeds).

    Returns
    -------
    GroundOrbits
        Distinct converged orbits (ascending amplitude) then the failed seeds.
    """
    g = _check_form(model)
    w = check_real("speed", speed, 0.0, low_open=True)
    messages = ()
    if seeds is None:
        if cycles is None:
            from ..nonlinear.equivalent import equivalent_cycles

            cycles = equivalent_cycles(g, w)
        seeds, messages = tuple(cycles), tuple(getattr(cycles, "messages", ()))
    fld = _Field(g)
    found, failed = [], []
    for s in seeds:
        y0, period = (s if isinstance(s, tuple) else equivalent_seed(g, s))
        orbit = ground_orbit_from_seed(g, w, y0, period, tol=tol, _field=fld,
                                       seed=None if isinstance(s, tuple) else s)
        if not orbit.success:
            failed.append(orbit)
        elif not any(_same(orbit, o) for o in found):
            found.append(orbit)
    found.sort(key=lambda o: max(o.amplitudes.values()))
    return GroundOrbits(model=g, speed=w, orbits=tuple(found + failed), seeds=tuple(seeds),
                        messages=messages)
