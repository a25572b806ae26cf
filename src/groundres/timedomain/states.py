"""Initial states and coordinate conversions for :mod:`groundres.timedomain.simulate`.

Multiblade coordinates (Eqs. 3-4, scaled as in Eqs. 21-23) to and from the
individual lag angles of Eqs. (A1), (A2): ``eta~ = kappa sum_k xi_k sin psi_k``,
``phi~ = kappa sum_k xi_k cos psi_k``, inverted by ``blade_lag_angles``.
"""

from __future__ import annotations

import numpy as np

from ..errors import ModelError
from ..validation import check_real
from ..model.paper_form import PaperForm
from ..model.units import blade_lag_angles

__all__ = ["blade_state", "initial_state", "lag_degrees", "to_multiblade"]


def _lco_state(model: PaperForm, omega: float, spec: str) -> np.ndarray:
    """``lco:upper|lower[:scale]`` -> (q, q') at tau = 0 of ``Re(mode e^{i a tau})``."""
    from ..nonlinear.polynomial import polynomial_cycles

    parts = spec.split(":")
    if len(parts) not in (2, 3) or parts[1] not in ("upper", "lower"):
        raise ModelError(f"init must be x0=VALUE or lco:upper|lower[:scale], got {spec!r}")
    scale = 1.0
    if len(parts) == 3:
        try:
            scale = float(parts[2])
        except ValueError:
            raise ModelError(f"init scale must be a number > 0, got {parts[2]!r}") from None
        check_real("init scale", scale, 0.0, 1e3, low_open=True)
    found = polynomial_cycles(model, omega).cycles
    if not found:
        raise ModelError(f"init {spec!r}: no describing-function limit cycle at omega = "
                         f"{omega:g}; use x0=VALUE")
    cyc = found[-1] if parts[1] == "upper" else found[0]
    mode = scale * np.asarray(cyc.mode)
    return np.concatenate([mode.real, (1j * cyc.frequency * mode).real])


def _x0_state(spec: str) -> float:
    try:
        value = float(spec.split("=", 1)[1])
    except (IndexError, ValueError):
        raise ModelError(f"init must be x0=VALUE or lco:upper|lower[:scale], got {spec!r}")
    # the bound of the general route's starts (motion.ground_initial_state)
    return check_real("init x0", value, -1e3, 1e3)


def initial_state(model: PaperForm, omega: float, init, equations: str = "mbc") -> np.ndarray:
    """The initial state vector for ``init`` (a spec string, or a state array).

    ``"x0=VALUE"``: fuselage displacement x~ = VALUE, all else at rest.
    ``"lco:upper"``, ``"lco:lower"``, ``"lco:lower:1.1"``: the describing-function
    cycle's shape at tau = 0 (optionally scaled); for the blade equations the
    multiblade shape is converted to lag angles with ``blade_lag_angles`` and kappa.
    """
    if equations not in ("mbc", "blades", "blades2"):
        raise ModelError(f"equations must be one of ['blades', 'blades2', 'mbc'], got "
                         f"{equations!r}")
    mbc = equations == "mbc"
    n = 6 if mbc else 2 * (model.n_blades + 1)
    if not isinstance(init, str):
        y0 = np.asarray(init, dtype=float).ravel()
        if y0.size != n or not np.all(np.isfinite(y0)):
            raise ModelError(f"init state must have {n} finite entries, got {y0.size}")
        return y0
    if init.startswith("x0="):
        y0 = np.zeros(n)
        y0[0] = _x0_state(init)
        return y0
    if not init.startswith("lco:"):
        raise ModelError(f"init must be x0=VALUE or lco:upper|lower[:scale], got {init!r}")
    q = _lco_state(model, omega, init)
    if mbc:
        return q
    return blade_state(model, omega, q)


def blade_state(model, omega, q):
    """Multiblade state (q, q') at tau = 0 -> blade state (x~, xi, x~', xi')."""
    kappa = model.require_kappa("the individual-blade equations")
    n = model.n_blades
    eta, phi, deta, dphi = q[1] / kappa, q[2] / kappa, q[4] / kappa, q[5] / kappa
    psi = np.zeros(1)
    xi = blade_lag_angles([eta], [phi], psi, n)[0]
    # d/dtau of (2/n)(eta sin psi + phi cos psi): rates plus the rotation w dpsi
    dxi = (blade_lag_angles([deta], [dphi], psi, n)[0]
           + omega * blade_lag_angles([eta], [phi], psi + np.pi / 2, n)[0])
    return np.concatenate([[q[0]], xi, [q[3]], dxi])


def to_multiblade(model: PaperForm, omega: float, equations: str, t, states) -> np.ndarray:
    """``(x~, eta~, phi~)`` histories (m, 3): ``eta~ = kappa sum_k xi_k sin psi_k`` etc."""
    states = np.asarray(states)
    if equations == "mbc":
        return states[:, :3]
    n, kappa = model.n_blades, model.require_kappa("blade-to-multiblade conversion")
    psi = omega * np.asarray(t)[:, None] + 2.0 * np.pi * np.arange(n) / n
    xi = states[:, 1:n + 1]
    return np.column_stack([states[:, 0], kappa * np.sum(xi * np.sin(psi), axis=1),
                            kappa * np.sum(xi * np.cos(psi), axis=1)])


def lag_degrees(model, omega, equations, t, states, kappa):
    """Blade lag angles in degrees (m, n) from any equation set's states."""
    if equations != "mbc":
        return np.degrees(states[:, 1:model.n_blades + 1])
    q = states[:, :3]
    return np.degrees(blade_lag_angles(q[:, 1] / kappa, q[:, 2] / kappa, omega * t,
                                       model.n_blades))
