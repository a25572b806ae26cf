"""Equivalent linearisation of any set of elements (groundres.nonlinear.equivalent).

Oracles: the paper's describing-function limit cycles (an independent code path,
the frequency polynomial of Eqs. 27-28) for the paper's model; the closed-form
describing function of the quadratic damper (Eq. 24); direct quadrature
(scipy.integrate.quad) for a displacement-dependent law; the long-time average
of a two-frequency (quasi-periodic) motion for the torus average.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from groundres.io.reader import load_model, shipped_model_path
from groundres.model.dampers import Elastomer, Quadratic, ReliefValve
from groundres.nonlinear.polynomial import polynomial_cycles
from groundres.nonlinear.equivalent import equivalent_cycles
from groundres.nonlinear.equivalent_model import equivalent_coefficients


@pytest.fixture(scope="module")
def tongue():
    return load_model(shipped_model_path("tongue1984")).paper


@pytest.mark.parametrize("omega", [1.2, 5.0])
def test_paper_model_equals_describing_function(tongue, omega):
    el = equivalent_cycles(tongue, omega)
    df = polynomial_cycles(tongue, omega)
    assert len(el.cycles) == len(df.cycles) >= 1
    for a, b in zip(el.cycles, df.cycles):
        assert a.scale == pytest.approx(b.amplitude, rel=1e-10)
        assert a.frequency == pytest.approx(b.frequency, rel=1e-9)
        assert a.stable == b.stable


def test_paper_model_no_cycle_where_none(tongue):
    assert equivalent_cycles(tongue, 3.0).cycles == ()
    assert polynomial_cycles(tongue, 3.0).cycles == ()


def test_one_frequency_is_the_closed_form_describing_function():
    g = 2.5
    for v in (1e-3, 0.4, 7.0):
        k, c = equivalent_coefficients(Quadratic(g), [0.3], [v])
        assert k == 0.0
        assert c == pytest.approx(8.0 * g * v / (3.0 * math.pi), rel=1e-12)


def test_displacement_law_against_quadrature():
    law = Elastomer(amplitudes=(0.01, 0.05, 0.2), storage=(5e4, 3e4, 2e4),
                    loss=(2e3, 1.5e3, 1e3), frequency=10.0)
    amp, w = 0.08, 10.0
    p, q = amp + 0j, 1j * w * amp                   # x = A cos t, v = -A w sin t
    k, c = equivalent_coefficients(law, [p], [q])

    def force(t):
        return float(law.force_xv(np.array([amp * math.cos(t)]),
                                  np.array([-amp * w * math.sin(t)]))[0])

    k_ref = quad(lambda t: force(t) * amp * math.cos(t), 0, 2 * math.pi, limit=200)[0] / (
        math.pi * amp ** 2)
    c_ref = quad(lambda t: -force(t) * amp * w * math.sin(t), 0, 2 * math.pi, limit=200)[0] / (
        math.pi * (amp * w) ** 2)
    assert k == pytest.approx(k_ref, rel=1e-6)
    assert c == pytest.approx(c_ref, rel=1e-6)


@pytest.mark.parametrize("law", [Quadratic(3.0), ReliefValve(c1=2.0, v_relief=0.5, c2=0.2)])
def test_two_frequency_torus_average_is_the_long_time_average(law):
    # v(t) = A cos((a - W) t) + B cos((a + W) t): Q(phi) = A e^{-i phi} + B e^{i phi}
    a_amp, b_amp, a, w = 0.9, 0.35, 1.0, math.sqrt(2.0) / 3.0
    phi = 2.0 * np.pi * np.arange(256) / 256
    q = a_amp * np.exp(-1j * phi) + b_amp * np.exp(1j * phi)
    _, c = equivalent_coefficients(law, q / 1j, q)
    t = np.linspace(0.0, 20000.0, 4_000_001)
    v = a_amp * np.cos((a - w) * t) + b_amp * np.cos((a + w) * t)
    f = law.force(v)
    c_time = float(np.mean(f * v) / np.mean(v * v))
    assert c == pytest.approx(c_time, rel=2e-3)


@pytest.mark.parametrize("s", [0.002, 10.0])
def test_cycles_do_not_depend_on_the_modal_normalisation(s):
    """Oracle (a change of coordinates): the x-y machine with hydraulic gear dampers
    written in modal coordinates ``x = s q`` (modal masses, stiffnesses and dampings times
    s^2, the quadratic laws' coefficients times s^3, hub motion s per unit q) has the same
    cycles, their amplitudes divided by s; at s = 0.002 they are 0.7 and 4.2 units of q,
    beyond the 1 m / 1 rad where the scan of a physical coordinate stops."""
    import dataclasses

    from groundres.io.reader import example
    from groundres.model.components import Fuselage
    from groundres.model.elements import Element
    from groundres.model.ground import as_model

    g = as_model(example("hammond1974_hydraulic"), linear=False)
    f = g.fuselage
    modal = Fuselage.modal(masses=np.diag(f.mass) * s * s,
                           stiffnesses=np.diag(f.stiffness) * s * s,
                           dampings=np.diag(f.damping) * s * s, hub_x=f.hub[0] * s,
                           hub_y=f.hub[1] * s, names=("mode 1", "mode 2"))
    laws = tuple(Element(law=Quadratic(g=e.law.g * s ** 3),
                         at={"x": "mode 1", "y": "mode 2"}[e.at]) for e in g.elements)
    gm = dataclasses.replace(g, fuselage=modal, elements=laws, parameters=None)
    w = 260.0 * np.pi / 30.0
    phys, mod = equivalent_cycles(g, w), equivalent_cycles(gm, w)
    assert len(phys) == len(mod) >= 1
    for a, b in zip(phys, mod):
        assert b.body_amplitudes["mode 1"] * s == pytest.approx(a.body_amplitudes["x"], rel=1e-6)
        assert b.body_amplitudes["mode 2"] * s == pytest.approx(a.body_amplitudes["y"], rel=1e-6)
        assert b.frequency == pytest.approx(a.frequency, rel=1e-8)


def test_a_fold_pair_closer_than_a_scan_step_is_found():
    """Oracle (a scan three times finer): at 312.5 rpm the failed-damper machine has a
    stable and an unstable cycle 0.38 apart in log scale, closer than the default grid
    step (0.53); the scan finds both, the same to 1e-8 as a scan of 160 points."""
    from groundres.io.reader import example
    from groundres.nonlinear.equivalent_model import EquivalentModel

    em = EquivalentModel(example("hammond1974_failed"))
    w = 312.5 * np.pi / 30.0
    fine, default = equivalent_cycles(em, w, n_scan=160), equivalent_cycles(em, w)
    assert len(fine) == 2 and sorted(c.stable for c in fine) == [False, True]
    assert math.log(fine[1].scale / fine[0].scale) < math.log(1e9) / 39
    assert len(default) == 2
    for a, b in zip(fine, default):
        assert b.scale == pytest.approx(a.scale, rel=1e-8)
        assert b.stable == a.stable


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_default_scan_finds_what_a_scan_three_times_finer_finds(seed):
    """Oracle (a 120-point scan, the default before it was cut to 40): on a shipped machine
    with its dampers, masses and stiffness scattered by a factor e^N(0, 0.5), the same
    cycles at two speeds, their scale to 1e-8 and their stability. (Measured on 30 such
    variants at 6 speeds against the 120-point code: the same 180 answers to 6e-12.)"""
    import dataclasses

    from groundres.io.reader import example
    from groundres.nonlinear.equivalent_model import EquivalentModel

    rng = np.random.default_rng(seed)
    name = ("hammond1974_hydraulic", "hammond1974_lagdampers", "hammond1974_failed")[seed]
    ex = example(name)
    h = ex.parameters
    fields = ("gear_damping", "gear_damping_y", "lag_damper", "hydraulic_coefficient",
              "hydraulic_coefficient_y", "lag_damper_quadratic", "fuselage_mass")
    changes = {f: float(getattr(h, f) * np.exp(rng.normal(0.0, 0.5))) for f in fields
               if getattr(h, f)}
    em = EquivalentModel(dataclasses.replace(h, **changes).build(name + "_variant"))
    found = 0
    for rpm in (240.0, 300.0):
        w = rpm * np.pi / 30.0
        fine, default = equivalent_cycles(em, w, n_scan=120), equivalent_cycles(em, w)
        assert len(default) == len(fine)
        found += len(fine)
        for a, b in zip(fine, default):
            assert b.scale == pytest.approx(a.scale, rel=1e-8) and b.stable == a.stable
    assert found >= 2                   # a cycle at each speed: the comparison is not empty


@pytest.mark.parametrize("n_scan", [0, -5, 3, 9, 2.5, "40"])
def test_a_scan_too_coarse_to_find_a_cycle_is_refused(n_scan):
    """n_scan points of a log grid over 9-11 decades of amplitude: n_scan=0 gave
    hammond1974_hydraulic at 27 rad/s no cycle and the note "the motion grows" (its cycle
    at x = 1.5 mm is found from 4 points up), n_scan=-5 a numpy ValueError (a review).
    Oracle: the grid's span, at least a point a decade (MIN_SCAN = 10), for limit_cycles
    and the branches' seeds alike."""
    from groundres import branches, example, limit_cycles
    from groundres.errors import ModelError

    g = example("hammond1974_hydraulic")
    with pytest.raises(ModelError, match="n_scan must be an integer in"):
        limit_cycles(g, 27.0, method="el", n_scan=n_scan)
    with pytest.raises(ModelError, match="n_scan must be an integer in"):
        branches(g, 20.0, 30.0, method="el", n_scan=n_scan)
    assert len(limit_cycles(g, 27.0, method="el", n_scan=10).cycles) == 1
