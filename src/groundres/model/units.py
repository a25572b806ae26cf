"""Units and one formula each: rotor speed in rpm, rad/s and Hz; blade lag angles; the
lag damper in SI against the nondimensional blade damping nb~.

Every conversion of rotor speed or frequency, every blade-lag-angle formula and the
lag-damper scaling of the package are here, so the command line, the report and the plots print
the same number for the same quantity.
"""

from __future__ import annotations

import math

import numpy as np

from ..validation import check_int

__all__ = ["blade_lag_angles", "peak_lag_angle", "rpm_to_rad_s", "rad_s_to_rpm",
           "rad_s_to_hz", "amplitude_keys", "coordinate_unit", "lag_damper_si",
           "blade_damping_nd"]


def blade_lag_angles(eta, phi, psi, n_blades: int):
    """Individual lag angles from the multiblade coordinates (inverse of Eqs. 3-4).

    For n >= 3 identical blades in the cyclic (whirling) motion that Eqs. (7)-(9)
    describe, ``xi_k = (2 / n) (eta sin psi_k + phi cos psi_k)``.

    Parameters
    ----------
    eta, phi : array_like, shape (m,)
        Unscaled multiblade coordinates (rad), i.e. ``eta~ / kappa``.
    psi : array_like, shape (m,) or (m, n)
        Blade azimuths ``psi_k = omega t + 2 pi (k - 1) / n``; if 1-D it is the
        azimuth of blade 1 and the others are offset.
    n_blades : int
        n >= 3.

    Returns
    -------
    ndarray, shape (m, n)
        Lag angle of each blade, rad.
    """
    n = check_int("n_blades", n_blades, 3)
    eta = np.asarray(eta, dtype=float)[..., None]
    phi = np.asarray(phi, dtype=float)[..., None]
    psi = np.asarray(psi, dtype=float)
    if psi.ndim == eta.ndim - 1:
        psi = psi[..., None] + 2.0 * np.pi * np.arange(n) / n
    return (2.0 / n) * (eta * np.sin(psi) + phi * np.cos(psi))


def rpm_to_rad_s(rpm):
    """Rotor speed in rad/s from rev/min."""
    return np.asarray(rpm, dtype=float) * (2.0 * np.pi / 60.0)


def rad_s_to_rpm(omega):
    """Rotor speed in rev/min from rad/s.

    A result within 4 units in the last place of a number of at most 9 decimals is that
    number: the rpm a user typed comes back as typed (``350`` rpm went to rad/s and back
    as 350.00000000000006; the snap moves no value by more than 4 ulp)."""
    rpm = np.asarray(omega, dtype=float) * (60.0 / (2.0 * np.pi))
    with np.errstate(invalid="ignore", over="ignore"):
        near = np.round(rpm, 9)
        return np.where(np.abs(near - rpm) <= 4.0 * np.spacing(np.abs(rpm)), near, rpm)[()]



def rad_s_to_hz(omega):
    """Frequency in Hz from rad/s."""
    return np.asarray(omega, dtype=float) / (2.0 * np.pi)


def lag_damper_si(nb, lag_inertia: float, p0: float):
    """Lag damper ``C_b = 2 nb~ I p_0`` (N m s/rad) of the blade damping ``nb~``.

    ``I`` is the blade's lag inertia about its hinge (kg m^2), ``p_0`` the fuselage's
    natural frequency (rad/s): the convention ``nb~ = C_b / (2 I p_0)`` of the paper's
    nondimensional groups (:class:`groundres.model.rotorcraft.Helicopter`)."""
    return 2.0 * nb * lag_inertia * p0


def blade_damping_nd(lag_damper, lag_inertia: float, p0: float):
    """Blade damping ``nb~ = C_b / (2 I p_0)`` of the lag damper ``C_b`` (N m s/rad); the
    inverse of :func:`lag_damper_si`."""
    return lag_damper / (2.0 * lag_inertia * p0)


def peak_lag_angle(eta, phi, n_blades: int):
    """Largest lag angle of a blade in a whirl with cyclic amplitudes ``eta``, ``phi``.

    With ``eta(t) = Re(H e^{i a t})``, ``phi(t) = Re(Phi e^{i a t})`` (complex
    amplitudes of the unscaled multiblade coordinates of Eqs. 3-4, rad) and
    ``xi_k = (2/n)(eta sin psi_k + phi cos psi_k)`` (:func:`blade_lag_angles`),
    each blade moves at the two frequencies ``a +- Omega`` with complex amplitudes
    ``(Phi -+ i H) / n``, so its largest excursion (reached over time when the two
    are incommensurate) is ``(|Phi - i H| + |Phi + i H|) / n``.

    Parameters
    ----------
    eta, phi : array_like of complex
        Complex amplitudes (broadcast together), rad.
    n_blades : int
        n >= 3.
    """
    h, f = np.asarray(eta), np.asarray(phi)
    return (np.abs(f - 1j * h) + np.abs(f + 1j * h)) / check_int("n_blades", n_blades, 3)


def coordinate_unit(coordinate: str, si: bool = True) -> str:
    """The unit of a fuselage coordinate's amplitude: m, rad, or "1" (scaled)."""
    return ("rad" if coordinate in ("roll", "pitch") else "m") if si else "1"


def amplitude_keys(amplitudes: dict, hub, si: bool = True) -> dict:
    """Output keys of fuselage amplitudes (coordinate -> amplitude) and the hub's (x, y).

    SI: ``amplitude_<coordinate>_m`` (translations, modes) or ``_deg`` (roll, pitch),
    ``hub_amplitude_x_m``, ``hub_amplitude_y_m``, and ``amplitude_x_m``,
    ``amplitude_y_m`` taken from the hub where the fuselage has no such coordinate
    (a modal fuselage). Nondimensional: ``amplitude_<coordinate>``.
    """
    if not si:
        return {f"amplitude_{name}": a for name, a in amplitudes.items()}
    out = {}
    for name, a in amplitudes.items():
        if name in ("roll", "pitch"):
            out[f"amplitude_{name}_deg"] = math.degrees(a)
        else:
            out[f"amplitude_{name}_m"] = a
    out["hub_amplitude_x_m"], out["hub_amplitude_y_m"] = hub
    out.setdefault("amplitude_x_m", hub[0])
    out.setdefault("amplitude_y_m", hub[1])
    return out
