"""The model's predicted modes for a rotor with dissimilar blades (a failed lag damper).

Oracles: (1) for identical blades the Floquet route (the monodromy of the individual-blade
equations, each exponent placed at the rotor harmonic where the fuselage or the multiblade
lag coordinates carry it) must give the multiblade eigenvalues, an independent
constant-coefficient eigenproblem, to round-off; (2) a record simulated from the
individual-blade equations of a machine with blade 1's damper failed (time integration,
not the monodromy) shows modes that are Floquet modes or their rotor-speed sidebands.
"""

from __future__ import annotations

import numpy as np
import pytest

from groundres.identify.analysis import identify_modes
from groundres.identify.model_link import _floquet_poles, predicted_modes
from groundres.identify.records import simulated_record
from groundres.model.ground import as_model

from .conftest import linear_example, true_poles


@pytest.mark.parametrize("rpm", [150.0, 250.0, 320.0])
def test_floquet_route_gives_the_multiblade_eigenvalues(rpm):
    g = as_model(linear_example())
    w = rpm * np.pi / 30.0
    floquet, names = _floquet_poles(g, w)
    exact = true_poles(g, w)
    assert floquet.size == exact.size
    for p in exact:
        assert np.min(np.abs(floquet - p)) < 1e-9 * abs(p)
    # and the names are the multiblade modes' (their eigenvectors, another computation)
    mb = predicted_modes(g, [w])
    assert not mb.floquet
    for p, name in zip(floquet, names):       # (collective and differential lag coincide)
        near = np.abs(mb.poles[0] - p) < 1e-9 * abs(p)
        assert name in {n for n, k in zip(mb.names, near) if k}


def test_failed_damper_record_shows_floquet_modes_and_sidebands():
    h = as_model(linear_example())
    g = h.with_rotor(h.rotor.with_blade(0, lag_damper=0.0))
    w = 330.0 * np.pi / 30.0                  # above the failed machine's unstable band
    pm = predicted_modes(g, [w])
    assert pm.floquet and not np.isnan(pm.poles).any()
    rec = simulated_record(g, w, init={"x": 0.05, "y": 0.03, "lag1": 0.02}, duration=15.0,
                           sample_rate=100.0, noise_snr_db=20.0, seed=0)
    ident = identify_modes(rec, speed=w)
    pred, cols = pm.candidates(w)
    assert len(ident.modes) >= 3
    seen = set()
    for m in ident.modes:
        d = np.abs(pred - m.pole) / abs(m.pole)
        j = int(np.argmin(d))
        # constant-coefficient fits of a periodic system: a few per cent (docs)
        assert d[j] < 0.05
        seen.add(pm.names[cols[j]])
    # the least damped Floquet mode (the regressive lag mode of the failed rotor) is seen
    least = pm.names[int(np.argmax(pm.poles[0].real))]
    assert least in seen


def test_floquet_modes_are_followed_in_speed():
    """Property: eigenvalues move continuously with the rotor speed, so each predicted
    column changes little from one speed of a fine grid to the next (numbering by
    frequency at each speed jumps where two modes cross)."""
    h = as_model(linear_example())
    g = h.with_rotor(h.rotor.with_blade(0, lag_damper=0.0))
    pm = predicted_modes(g, np.linspace(200.0, 330.0, 66) * np.pi / 30.0)
    step = np.abs(np.diff(pm.poles, axis=0)) / np.abs(pm.poles[1:])
    assert np.nanmax(step) < 0.05


def test_failed_rotor_modes_are_named():
    """The failed rotor's predicted Floquet modes carry the multiblade names (they were
    "Floquet mode 1" ...): inside the unstable band (210-307 rpm) the growing one is the
    regressive lag mode, near the intact rotor's regressive lag root; the body modes are
    near the intact rotor's body roots."""
    h = as_model(linear_example())
    g = h.with_rotor(h.rotor.with_blade(0, lag_damper=0.0))
    speeds = np.linspace(230.0, 290.0, 7) * np.pi / 30.0
    pm = predicted_modes(g, speeds)
    intact = predicted_modes(h, speeds)
    assert len(set(pm.names)) == len(pm.names)
    assert not any(n.startswith("Floquet mode") for n in pm.names)
    growing = pm.names[int(np.argmax(pm.poles[3].real))]
    assert growing == "regressive lag" and pm.poles[3, pm.names.index(growing)].real > 0
    for name in ("regressive lag", "body x", "body y"):
        a = pm.poles[:, pm.names.index(name)]
        b = intact.poles[:, intact.names.index(name)]
        assert np.all(np.abs(a.imag - b.imag) < 0.1 * b.imag)
