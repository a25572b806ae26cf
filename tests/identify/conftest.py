"""Records synthesised from the linear model at known eigenvalues.

The free motion of the linear multiblade equations from a start ``y0`` is
``y(t) = V exp(Lambda t) V^-1 y0`` (``A = V Lambda V^-1`` the first-order state matrix of
:meth:`GroundModel.multiblade_mck`), so the record's poles are *exactly* the eigenvalues
of A: the oracle of the identification tests. The blade angles follow from the multiblade
coordinates by the inverse Coleman transform at ``psi = Omega t``, as a rig would record
them in the rotating frame.
"""

from __future__ import annotations

import numpy as np
import pytest

from groundres.identify.model_link import model_with
from groundres.identify.records import Record, add_noise
from groundres.linear.modes import state_matrix_of
from groundres.model.multiblade import inverse_coleman

#: Hammond's helicopter with a linear gear (the shipped file's hydraulic damper off)
LINEAR_KEYS = {"hydraulic_coefficient_N_s2_per_m2": 0.0}


def linear_example(**keys):
    return model_with("hammond1974", LINEAR_KEYS | keys)


def true_poles(example, speed):
    """Eigenvalues (upper half plane) of the multiblade state matrix, by frequency."""
    a = state_matrix_of(*example.multiblade_mck(speed))
    s = np.linalg.eigvals(a)
    return np.sort_complex(s[s.imag > 0])


def linear_record(example, speed, *, start=None, duration=15.0, rate=100.0, snr_db=20.0,
                  seed=0, channels=None):
    """A record of the linear model (module docstring), noise at ``snr_db`` per channel."""
    g = example
    m, n = g.n_body, g.n_blades
    a = state_matrix_of(*g.multiblade_mck(speed))
    lam, vec = np.linalg.eig(a)
    y0 = np.zeros(a.shape[0])
    start = start or {"x": 0.05, "y": 0.03, "lag 1c": 0.02, "lag 0": 0.01, "lag d": -0.01}
    names = g.coordinate_names
    for k, v in start.items():
        y0[names.index(k)] = v
    c = np.linalg.solve(vec, y0)
    t = np.arange(0.0, duration, 1.0 / rate)
    y = np.real((vec[None, :, :] * (c * np.exp(np.outer(t, lam)))[:, None, :]).sum(axis=2))
    q, qd = y[:, :m + n], y[:, m + n:]
    acc = np.real((vec[None, :, :] * (c * lam * np.exp(np.outer(t, lam)))[:, None, :])
                  .sum(axis=2))[:, m + n:m + n + m]
    psi = speed * t
    blades = np.einsum("tkc,tc->tk", inverse_coleman(n, psi).matrix, q[:, m:])
    chans = {name: q[:, j] for j, name in enumerate(g.fuselage.names)}
    hub = acc @ g.fuselage.hub.T
    chans["ax"], chans["ay"] = hub[:, 0], hub[:, 1]
    for k in range(n):
        chans[f"lag{k + 1}"] = blades[:, k]
    if channels is not None:
        chans = {k: v for k, v in chans.items() if k in channels}
    rec = Record(time=t, channels=chans, source="synthetic", azimuth=psi,
                 rpm=np.full(t.size, speed * 30.0 / np.pi))
    return rec if snr_db is None else add_noise(rec, snr_db, seed=seed)


SPEED = 250.0 * np.pi / 30.0


@pytest.fixture(scope="session")
def hammond():
    return linear_example()


@pytest.fixture(scope="session")
def hammond_poles(hammond):
    return true_poles(hammond, SPEED)


def nearest(poles, target):
    return poles[int(np.argmin(np.abs(np.asarray(poles) - target)))]
