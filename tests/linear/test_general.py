"""Linear analyses of the general model: any fuselage, any rotor.

Oracles and tolerances:
- independent method: for identical blades the Floquet exponents of the individual-blade
  equations (periodic coefficients, RK8 monodromy) have the real parts of the multiblade
  eigenvalues (constant coefficients), on Hammond's x-y helicopter and on a fuselage with
  roll and a modal fuselage; 1e-8 relative to the largest;
- Liouville's formula on a dissimilar x-y rotor (log det of the monodromy equals the
  integral of the trace), 1e-9;
- the paper's model through the general one (special case): the bands of
  Eqs. (7)-(9) found from the characteristic polynomial equal those of the general
  multiblade assembly to 1e-10; the x-only Hammond helicopter in SI units and in its
  nondimensional form give the same Floquet band to 1e-8 (the multipliers are good to
  ~1e-12, the edges move by that over the growth's slope);
- independent integration: the failed-damper band of Hammond's x-y helicopter, from an
  individual-blade right-hand side written here (numpy.linalg.solve of the coupled
  inertia) and scipy's DOP853: the largest multiplier is 1 at each band edge (1e-6);
- mode labels: tracked by shape continuity (smallest MAC between neighbouring speeds
  > 0.9), one name per tracked mode along the whole range, and on the weakly damped
  Hammond helicopter the unstable root keeps one name through its band;
- Deutsch's light-damping form: the least blade damping found by the exact analysis
  tends to eps / (8 omega_b n0) for the x-only fuselage and eps / (4 omega_b n0) for an
  isotropic x-y hub as eps and the dampings go to zero (error shrinking with them);
- design answers: the least lag damping is a stability threshold (a band exists 1 %
  below it, none 1 % above).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from groundres import PaperForm
from groundres import example
from groundres.errors import ModelError
from groundres.linear.deutsch import deutsch_product, resonance_speed
from groundres.linear.floquet import monodromy, trace_integral
from groundres.linear.floquet_modes import floquet_response
from groundres.linear.bands import linear_response, unstable_bands
from groundres.linear.design import (failed_damper_study, stabilising_damping,
                                     stability_margin)
from groundres.linear.modes import modal_response
from groundres.model.components import Fuselage
from groundres.model.ground import GroundModel
from groundres.model.units import rad_s_to_rpm

HAMMOND = example("hammond1974")


def _roll_model():
    fus = Fuselage.physical(mass_x=8000.0, stiffness_x=1.2e6, damping_x=3e4, mass_y=3300.0,
                            stiffness_y=1.1e6, damping_y=2e4, roll=(9000.0, 3e6, 2e4),
                            pitch=(20000.0, 6e6, 3e4), hub_height=1.8)
    return GroundModel(fuselage=fus, rotor=HAMMOND.rotor)


@pytest.mark.parametrize("model", [HAMMOND, _roll_model(), HAMMOND.with_elements(()).with_fuselage(
    HAMMOND.fuselage.to_modal())], ids=["hammond_xy", "roll_pitch", "modal"])
def test_floquet_equals_multiblade_for_identical_blades(model):
    for w in (8.0, 24.0, 40.0):
        mb = np.sort(np.linalg.eigvals(_state(model, w)).real)
        fl = np.sort(floquet_response(model, [w]).growth_rate[0])
        assert np.abs(mb - fl).max() < 1e-8 * np.abs(mb).max()


def _state(model, w):
    from groundres.linear.modes import state_matrix_of

    return state_matrix_of(*model.multiblade_mck(w))


def test_liouville_on_a_dissimilar_xy_rotor():
    model = HAMMOND.with_rotor(HAMMOND.rotor.with_blade(2, lag_damper=500.0)
                               .with_blade(0, lag_spring=3e4))
    for w in (10.0, 27.0):
        _, logdet = np.linalg.slogdet(monodromy(model, w))
        ref = trace_integral(model, w)
        assert abs(logdet - ref) < 1e-9 * (1 + abs(ref))


def test_paper_model_through_the_general_one():
    """Special case: every band of the paper's model equal through the general assembly."""
    for model in (example("tongue1984").paper,
                  PaperForm(epsilon=0.02, nu0=0.3, n0=0.05, nb=0.05, pb0=0.5)):
        paper = unstable_bands(model, 0.3, 6.0)
        general = unstable_bands(GroundModel.from_paper(model), 0.3, 6.0)
        assert len(paper) == len(general) > 0
        for a, b in zip(paper, general):
            assert abs(a.low - b.low) < 1e-10 and abs(a.high - b.high) < 1e-10
    ex = example("hammond1974_x")
    heli = ex.parameters
    failed = ex.paper.with_(blade_damping=(0.0,) + (ex.paper.nb,) * 3)
    nondim = unstable_bands(failed, *ex.to_omega(ex.speed_range), xtol=1e-12, method="floquet")
    si = ex.with_rotor(ex.rotor.with_blade(0, lag_damper=0.0))
    dim = unstable_bands(si, *ex.speed_range, xtol=1e-12, method="floquet")
    assert len(nondim) == len(dim) == 1
    np.testing.assert_allclose(heli.omega_rad_s(np.array(nondim[0].as_list())),
                               dim[0].as_list(), rtol=1e-8)


def _direct_monodromy(model, w):
    """Individual-blade equations assembled here from the physics, scipy DOP853."""
    r, f = model.rotor, model.fuselage
    n, m = r.n_blades, f.n_coordinates
    inertia, s1 = r.column("inertia"), r.column("first_moment")
    es, kz, cz = r.column("hinge_offset") * s1, r.column("lag_spring"), r.column("lag_damper")
    mtot = f.mass + r.mass * f.hub.T @ f.hub
    size = m + n

    def rhs(t, y):
        ys = y.reshape(2 * size, -1)
        q, qd = ys[:size], ys[size:]
        az = w * t + 2 * np.pi * np.arange(n) / n
        sk, ck = np.sin(az), np.cos(az)
        mass = np.zeros((size, size))
        mass[:m, :m] = mtot
        ax = f.hub.T @ np.vstack([s1 * sk, -s1 * ck])          # (m, n): hub force per zeta''
        mass[:m, m:] = -ax
        mass[m:, :m] = -ax.T
        mass[m:, m:] = np.diag(inertia)
        force = np.zeros_like(q)
        zeta, zd = q[m:], qd[m:]
        # T^T sum S [(-W^2 zeta)(s, -c) + 2 W zeta' (c, s)] - C q' - K q
        force[:m] = (-f.damping @ qd[:m] - f.stiffness @ q[:m]
                     + f.hub.T @ np.vstack([s1 * sk, -s1 * ck]) @ (-w * w * zeta)
                     + f.hub.T @ np.vstack([s1 * ck, s1 * sk]) @ (2 * w * zd))
        force[m:] = -(cz[:, None] * zd) - ((kz + es * w * w)[:, None] * zeta)
        return np.concatenate([qd, np.linalg.solve(mass, force)]).ravel()

    d = 2 * size
    sol = solve_ivp(rhs, (0, 2 * np.pi / w), np.eye(d).ravel(), method="DOP853", rtol=1e-12,
                    atol=1e-13)
    return sol.y[:, -1].reshape(d, d)


def test_failed_damper_band_edges_by_independent_integration():
    failed = HAMMOND.with_rotor(HAMMOND.rotor.with_blade(0, lag_damper=0.0))
    lo, hi = (float(x) for x in (rad_s_to_rpm(0) + 50 * np.pi / 30, 400 * np.pi / 30))
    (band,) = unstable_bands(failed, lo, hi, xtol=1e-10, method="floquet")
    assert 200 < float(rad_s_to_rpm(band.low)) < float(rad_s_to_rpm(band.high)) < 320
    for edge in (band.low, band.high):
        mu = np.abs(np.linalg.eigvals(_direct_monodromy(failed, edge))).max()
        assert abs(mu - 1.0) < 1e-6


def test_mode_labels_are_continuous_along_speed():
    w = np.linspace(5.0, 42.0, 300)
    weak = HAMMOND.with_rotor(HAMMOND.rotor.with_all(lag_damper=800.0))
    resp = modal_response(weak, w)
    assert resp.mac.min() > 0.9
    assert len(set(resp.labels)) == len(resp.labels) // 2      # one name per root pair
    crit = np.array(resp.critical_label)
    inside = resp.critical.real > 0
    assert inside.any()
    assert len(set(crit[inside])) == 1, set(crit[inside])
    assert crit[inside][0] == "regressive lag"


@pytest.mark.parametrize("rpm", [150.0, 200.0, 250.0])
def test_one_speed_names_every_mode_once(rpm):
    """At one speed every oscillatory mode gets its own name (at 150 rpm the body x mode has
    55 % of its energy in the cyclic lag and was named regressive lag too, and the body
    modes were lost from the JSON table). Oracles: the fuselage energy share of each root,
    computed here from the test's own eigen-decomposition of the multiblade state matrix
    (the root named body x has the largest x share, the one named body y the largest y
    share), and the name the same root carries when tracked from 50 to 400 rpm."""
    w = rpm * np.pi / 30.0
    one = modal_response(HAMMOND, [w])
    osc = [j for j in range(one.eigenvalues.shape[1]) if one.eigenvalues[0, j].imag > 0]
    assert len({one.labels[j] for j in osc}) == len(osc) == 6
    vals, vecs = np.linalg.eig(_state(HAMMOND, w))
    n = vecs.shape[0] // 2
    inertia = np.diag(HAMMOND.multiblade_matrices()[0])
    up = vals.imag > 0
    energy = inertia[:, None] * np.abs(vecs[:n, up]) ** 2
    share = energy / energy.sum(axis=0)
    for k, coord in enumerate(("x", "y")):
        root = vals[up][np.argmax(share[k])]
        named = one.mode_root(f"body {coord}")[0]
        assert abs(named - root) < 1e-9 * abs(root), (coord, named, root)
    tracked = modal_response(HAMMOND, np.linspace(50.0, 400.0, 141) * np.pi / 30.0)
    i = int(np.argmin(np.abs(tracked.speeds - w)))
    assert abs(tracked.speeds[i] - w) < 1e-12 * w
    crit = tracked.critical_column[i]
    assert one.critical_label[0] == tracked.labels[crit] == "regressive lag"
    assert abs(one.mode_root("regressive lag")[0] - tracked.critical[i]) < 1e-9 * w


def test_deutsch_light_damping_limits():
    """exact / Deutsch -> 1 as eps and the dampings shrink, for one and two directions."""
    errs = {1: [], 2: []}
    for t in (0.01, 0.0025):
        base = PaperForm(epsilon=t, nu0=0.3, n0=np.sqrt(t / 8), nb=0.05)
        g = GroundModel.from_paper(base)
        w_res, _ = resonance_speed(base)
        iso = GroundModel(fuselage=Fuselage(mass=np.eye(2), damping=2 * base.n0 * np.eye(2),
                                            stiffness=np.eye(2), hub=np.eye(2),
                                            names=("x", "y")), rotor=g.rotor, units="scaled")
        for directions, model in ((1, g), (2, iso)):
            need = stabilising_damping(model, "lag", 0.5 * w_res, 2 * w_res)
            nb = need.value / (2 * g.rotor.blades[0].inertia)
            errs[directions].append(nb * base.n0 / deutsch_product(base,
                                                                    directions=directions) - 1)
    for directions, e in errs.items():
        assert abs(e[1]) < abs(e[0]) and abs(e[1]) < 0.03, (directions, e)


def test_least_lag_damping_is_the_threshold():
    lo, hi = 50 * np.pi / 30, 400 * np.pi / 30
    need = stabilising_damping(HAMMOND, "lag", lo, hi)
    assert need.success and 0 < need.value < HAMMOND.rotor.blades[0].lag_damper
    below = HAMMOND.with_rotor(HAMMOND.rotor.with_all(lag_damper=need.value * 0.99))
    above = HAMMOND.with_rotor(HAMMOND.rotor.with_all(lag_damper=need.value * 1.01))
    assert len(unstable_bands(below, lo, hi)) == 1
    assert len(unstable_bands(above, lo, hi)) == 0
    gear = stabilising_damping(HAMMOND.with_rotor(HAMMOND.rotor.with_all(lag_damper=2000.0)),
                               "gear", lo, hi)
    assert gear.success and gear.value > 1.0 and len(gear.gear_damping) == 2


def test_failed_damper_study_and_margin():
    lo, hi = 50 * np.pi / 30, 400 * np.pi / 30
    study = failed_damper_study(HAMMOND, lo, hi)
    assert study.symmetric and study.worst["fraction"] == 0.0
    widths = [c["width"] for c in study.cases]
    assert widths == sorted(widths)               # less damper, wider band
    margin = stability_margin(HAMMOND, np.linspace(lo, hi, 200))
    assert 0 < margin.damping_ratio < 0.05 and margin.mode == "regressive lag"


@pytest.mark.parametrize("name,wide,unit", [
    ("tongue1984", (0.5, 500.0), "speed"),
    ("hammond1974_hydraulic", (100.0, 50000.0), "rpm"),
    ("hammond1974_failed", (100.0, 50000.0), "rpm"),
])
def test_a_wide_speed_range_keeps_every_band(name, wide, unit):
    """Oracle: the bands on the model's own range, where 400 (60 Floquet) equal steps are
    0.6-4 % of the speed. Over a range of two to three decades the same steps are wider
    than tongue1984's band (0.98-1.64 omega~ was lost between two grid speeds of 0.5-500)
    and than hydraulic's stable gap at 175-180 rpm (the two bands came out as one): the
    grid is refined geometrically where its steps exceed 5 % of the speed, and the bands
    (whose edges are Brent roots) are the same."""
    model = example(name)
    own = unstable_bands(model)
    kw = {"rpm": wide} if unit == "rpm" else {"lo": wide[0], "hi": wide[1]}
    far = unstable_bands(model, **kw)
    assert len(own) >= 1 and len(far) == len(own)
    for a, b in zip(own, far):
        assert b.low == pytest.approx(a.low, rel=1e-9)
        assert b.high == pytest.approx(a.high, rel=1e-9)


def test_linear_response_dict_has_one_set_of_keys_for_both_methods():
    """One result type per question (issue 16): the multiblade and Floquet routes of
    linear_response gave dicts with different keys (14 against 6) and neither had
    status, success or message. Oracle for the numbers: the two routes agree on identical
    blades (the critical root to 1e-9)."""
    import json

    model = example("hammond1974")
    a = linear_response(model, rpm=[200, 260], method="multiblade").to_dict()
    b = linear_response(model, rpm=[200, 260], method="floquet").to_dict()
    assert sorted(a) == sorted(b)
    assert {"status", "success", "message"} <= set(a) and a["status"] == b["status"] == "success"
    assert np.allclose(a["critical_real"], b["critical_real"], rtol=1e-9, atol=1e-12)
    json.dumps(a, allow_nan=False)
    json.dumps(b, allow_nan=False)


@pytest.mark.parametrize("method", ["polynomial", "multiblade", "floquet"])
@pytest.mark.parametrize("option, value, match", [
    ("noise", -1.0, r"noise must be in \[0, inf\)"),
    ("xtol", -1.0, r"xtol must be in \(0, inf\)"),
    ("xtol", 0.0, r"xtol must be in \(0, inf\)"),
    ("xtol", float("nan"), "xtol must be a finite number"),
    ("n_grid", 0, r"n_grid must be an integer >= 3, got 0"),
    ("n_grid", 1, r"n_grid must be an integer >= 3, got 1"),
])
def test_bad_grid_and_tolerances_are_refused_by_name(method, option, value, match):
    """A review: noise=-1 marked the whole range of tongue1984 unstable (every growth rate
    is above -1/2), xtol=-1 and nan reached scipy's ValueError and numpy's LinAlgError,
    and n_grid=0 (like xtol=0, noise=0 for Floquet) fell back to the default while n_grid=1
    was refused. Oracle: the docstring's meanings (a tolerance > 0, a threshold >= 0, a
    grid of >= 3 speeds), one check for every method, before any eigenvalue is computed."""
    tongue = example("tongue1984")
    with pytest.raises(ModelError, match=match):
        unstable_bands(tongue, 1.0, 2.0, method=method, **{option: value})
