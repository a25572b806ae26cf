"""Floquet exponents with a frequency: the dominant fixed-frame harmonic of each mode.

A characteristic exponent ``lambda = log(mu) / T`` of the periodic individual-blade
equations is defined only modulo ``i W`` (W the rotor speed): the Floquet solution
``y(t) = exp(lambda t) p(t)``, ``p`` T-periodic, can trade any harmonic
``exp(i k W t)`` of ``p`` into the exponent. A damping ratio ``-Re lambda / |lambda|``
needs one choice. Following the usual rotorcraft practice (Peters and Hohenemser,
J. AHS 16, 1971; Bauchau and Nikishkov, J. AHS 46, 2001) the frequency is that of
the harmonic carrying most of the mode's kinetic energy, here seen in the **fixed
frame**: the fuselage coordinates as they are and the blade lags through their
multiblade (Coleman) combinations, collective ``(1/n) sum zeta_k``, cyclic
``(2/n) sum zeta_k (cos, sin)(h psi_k)`` and, for even n, differential
``(1/n) sum (-1)^k zeta_k``. For identical blades (n >= 3) the periodic part in
these coordinates is a single harmonic, so the exponents are exactly the
multiblade eigenvalues (the test's oracle). For a two-bladed rotor the cyclic
pair is not independent of the collective and differential; the choice is then
the same rule applied to a redundant set of signals.
"""

from __future__ import annotations

import numpy as np

from ..model.ground import GroundModel, as_model
from ..validation import check_real, check_speeds
from .floquet import fundamental_samples, multipliers
from .modes import LinearResponse

__all__ = ["fixed_frame_exponents", "fixed_frame_modes", "floquet_response"]


def _fixed_frame(ground: GroundModel, psi, q):
    """Fixed-frame signals and their kinetic weights from displacements ``q`` (k, N, c)
    at blade-1 azimuths ``psi`` (k,): ``(signals (k, S, c), weights (S,))``."""
    n, m = ground.n_blades, ground.n_body
    inertia = float(np.mean(ground.rotor.column("inertia")))
    az = psi[:, None] + 2.0 * np.pi * np.arange(n) / n                 # (k, n)
    lag = q[:, m:, :]
    rows = [q[:, :m, :], lag.mean(axis=1, keepdims=True)]
    weights = [np.diag(ground.body_mass), [n * inertia]]
    for h in range(1, max(1, (n - 1) // 2) + 1):
        for trig in (np.cos, np.sin):
            rows.append((2.0 / n) * np.einsum("kb,kbc->kc", trig(h * az), lag)[:, None, :])
            weights.append([0.5 * n * inertia])
    if n % 2 == 0:
        rows.append((lag * ((-1.0) ** np.arange(n))[None, :, None]).mean(axis=1,
                                                                       keepdims=True))
        weights.append([n * inertia])
    return np.concatenate(rows, axis=1), np.concatenate([np.ravel(w) for w in weights])


def fixed_frame_exponents(model, omega: float, *, h_lambda: float = 0.15) -> np.ndarray:
    """Characteristic exponents at rotor speed ``omega``, each with the imaginary part of
    its dominant fixed-frame harmonic (module docstring), by decreasing real part.

    Parameters
    ----------
    model : GroundModel or PaperForm
        Any n >= 2; dissimilar blades allowed.
    omega : float
        Rotor speed (rad/s; omega~ for a scaled model).

    Returns
    -------
    ndarray of complex, shape (2N,)
    """
    lam = _dominant(model, omega, h_lambda)[2]
    return lam[np.argsort(-lam.real, kind="stable")]


def fixed_frame_modes(model, omega: float, *, h_lambda: float = 0.15) -> tuple:
    """:func:`fixed_frame_exponents` and the name of each mode, ``(lam, names)``.

    A mode is named as the multiblade modes are (:func:`groundres.linear.modes.modal_response`:
    the fixed-frame group with the largest kinetic-energy share, a cyclic lag pair
    regressive or progressive by its whirl, one name per oscillatory mode), from its
    fixed-frame signals' amplitudes at its dominant harmonic; for identical blades these
    are the multiblade eigenvectors, and the names are the multiblade modes'.
    """
    from .modes import _distinct, _label

    ground, w, lam, shapes, weights = _dominant(model, omega, h_lambda)
    names = _signal_names(ground)
    m = ground.n_body
    labels = tuple(_label(shapes[:, j], lam[j], names, m, w, m == 1, weights)[0]
                   for j in range(lam.size))
    labels = _distinct(labels, lam, shapes, names, m, w, m == 1, weights)
    order = np.argsort(-lam.real, kind="stable")
    return lam[order], tuple(labels[j] for j in order)


def _dominant(model, omega, h_lambda):
    """``(ground, w, lam, shapes, weights)``: the exponents at their dominant fixed-frame
    harmonic (unsorted), the fixed-frame signals' amplitudes there (S, 2N) and the signals'
    kinetic weights."""
    ground = as_model(model, linear=True)
    w = float(omega)
    size = ground.n_body + ground.n_blades
    # enough samples for the harmonics of the fastest mode (|s| / W) with a margin
    mass, damp, stiff = ground.periodic_matrices(w, np.zeros(1))
    fastest = np.sqrt(np.abs(np.linalg.eigvals(np.linalg.solve(mass[0], stiff[0]))).max())
    n_samples = int(max(32, 2 ** np.ceil(np.log2(4.0 * fastest / w + 8.0))))
    tau, phi = fundamental_samples(ground, w, n_samples, h_lambda=h_lambda)
    mu, vecs = np.linalg.eig(phi[-1])
    lam0 = np.log(mu.astype(complex)) * w / (2.0 * np.pi)
    states = phi[:-1] @ vecs                                            # (k, 2N, 2N)
    periodic = states[:, :size, :] * np.exp(-lam0[None, None, :] * tau[:, None, None])
    signals, weights = _fixed_frame(ground, w * tau, periodic)
    spectrum = np.fft.fft(signals, axis=0) / n_samples                  # (k, S, 2N)
    energy = np.einsum("s,ksc->kc", weights, np.abs(spectrum) ** 2)
    top = np.argmax(energy, axis=0)
    harmonic = np.fft.fftfreq(n_samples, d=1.0 / n_samples)[top]
    lam = lam0 + 1j * harmonic * w
    return ground, w, lam, spectrum[top, :, np.arange(lam.size)].T, weights


def _signal_names(ground: GroundModel) -> tuple:
    """Names of :func:`_fixed_frame`'s signals, as the multiblade coordinates are named."""
    n = ground.n_blades
    names = list(ground.fuselage.names) + ["lag 0"]
    for h in range(1, max(1, (n - 1) // 2) + 1):
        names += [f"lag {h}c", f"lag {h}s"]
    if n % 2 == 0:
        names.append("lag d")
    return tuple(names)


def floquet_response(model, omegas, *, h_lambda: float = 0.15) -> LinearResponse:
    """Floquet multipliers of the individual-blade equations against speed.

    Parameters
    ----------
    model : GroundModel or PaperForm
        Any n >= 2; dissimilar blades allowed.
    omegas : array_like, shape (m,) or scalar
        Rotor speeds > 0.
    h_lambda : float
        Step-size control (see :func:`~groundres.linear.floquet.monodromy`); 0.15 gives multipliers to
        about 1e-12 relative.
    """
    ground = as_model(model, linear=True)
    omega = check_speeds("omega", omegas)
    h_lambda = check_real("h_lambda", h_lambda, 0.0, 1.0, low_open=True)
    mus, steps = zip(*(multipliers(ground, float(w), h_lambda) for w in omega))
    mus = np.array(mus)
    exponents = np.log(mus.astype(complex)) / (2.0 * np.pi / omega)[:, None]
    k = int(np.argmax(exponents.real.max(axis=1)))
    return LinearResponse(model=ground, speeds=omega, eigenvalues=exponents, method="floquet",
                          labels=_names(ground, float(omega[k]), exponents[k], h_lambda),
                          label_speed=float(omega[k]), multipliers=mus, steps=np.array(steps))


def _names(ground, w: float, exponents, h_lambda) -> tuple:
    """The name of each exponent at speed ``w``: that of the same exponent (equal real
    part, the imaginary part equal modulo ``w``) among
    :func:`groundres.linear.floquet_modes.fixed_frame_modes`, which names a mode from its
    fixed-frame shape at its dominant harmonic as the multiblade modes are named."""
    from scipy.optimize import linear_sum_assignment

    lam, names = fixed_frame_modes(ground, w, h_lambda=h_lambda)

    def wrapped(x):                                 # distance of x to a multiple of w
        return np.abs((x + 0.5 * w) % w - 0.5 * w)

    cost = (np.abs(exponents.real[:, None] - lam.real[None, :])
            + wrapped(exponents.imag[:, None] - lam.imag[None, :]))
    rows, cols = linear_sum_assignment(cost)
    out = [f"exponent {j + 1}" for j in range(exponents.size)]
    for r, c in zip(rows, cols):
        out[r] = names[c]
    return tuple(out)
