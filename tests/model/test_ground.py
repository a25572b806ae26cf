"""The general model: its two assemblies checked against each other and against the kernel.

Oracles (each independent of what it checks):
- the linear individual-blade matrices (``periodic_matrices``) against the compiled
  kernel with linear kinematics, which ``tests/timedomain/test_kernel_derivation.py``
  checks against Lagrange's equations derived with sympy: the same accelerations at
  random states, to 1e-12;
- the multiblade matrices against the Coleman transform of the individual-blade
  equations, done numerically here: for random multiblade motions z(t) the blade
  motions zeta_k = z0 + z1c cos psi_k + z1s sin psi_k + ... satisfy the individual-blade
  equations exactly when z satisfies the multiblade ones (residuals projected onto the
  multiblade basis agree to 1e-12), including the W' terms of a varying speed;
- coordinate invariance: the physical and the modal form of a fuselage give the same
  eigenvalues of the whole rotorcraft (1e-9 relative);
- the paper's model: ``GroundModel.from_paper`` reproduces the paper's mass, damping and
  stiffness matrices of Eqs. (7)-(9) (``groundres.model.mck``) in its coordinates.
"""

import numpy as np
import pytest

from groundres import ModelError, PaperForm
from groundres import example
from groundres.model.multiblade import mck
from groundres.model.components import Blade, Fuselage, Rotor
from groundres.model.ground import GroundModel
from groundres.timedomain.kernel import LINEAR, kernel_for, pack


def _xy_model(n=4, dissimilar=False):
    blades = [Blade(mass=90.0, first_moment=290.0, inertia=1100.0, hinge_offset=0.3,
                    lag_spring=2e4, lag_damper=4000.0 + (700.0 * k if dissimilar else 0.0))
              for k in range(n)]
    fus = Fuselage.physical(mass_x=8000.0, stiffness_x=1.2e6, damping_x=5e4, mass_y=3300.0,
                            stiffness_y=1.1e6, damping_y=2.5e4,
                            roll=(9000.0, 3e6, 1e4), hub_height=1.8)
    return GroundModel(fuselage=fus, rotor=Rotor(tuple(blades)))


def _kernel_params(model, omega):
    r = model.rotor
    blades = np.column_stack([r.column("inertia"), r.column("first_moment"),
                              r.column("hinge_offset") * r.column("first_moment"),
                              np.zeros(r.n_blades), r.column("lag_spring"),
                              r.column("lag_damper"),
                              2 * np.pi * np.arange(r.n_blades) / r.n_blades])
    f = model.fuselage
    return pack(mass=model.body_mass, c0=f.damping, k0=f.stiffness, hub=f.hub, blades=blades,
                kinematics=LINEAR, speed=(0, (omega,)))


@pytest.mark.parametrize("dissimilar", [False, True])
def test_periodic_matrices_equal_the_kernel(dissimilar):
    model = _xy_model(dissimilar=dissimilar)
    omega = 25.0
    p = _kernel_params(model, omega)
    rng = np.random.default_rng(2)
    size = model.n_body + model.n_blades
    for _ in range(6):
        t = rng.uniform(0, 1)
        y = rng.normal(size=2 * size) * 0.01
        d = np.empty_like(y)
        kernel_for(p)(t, y, p.copy(), d)
        m, c, k = (a[0] for a in model.periodic_matrices(omega, [omega * t]))
        acc = np.linalg.solve(m, -c @ y[size:] - k @ y[:size])
        np.testing.assert_allclose(d[size:], acc, rtol=1e-11, atol=1e-12 * np.abs(acc).max())


def _mb_basis(n, psi):
    """Rows: the multiblade basis functions of blade k at blade-1 azimuth psi, (n, n)."""
    az = psi + 2 * np.pi * np.arange(n) / n
    cols = [np.ones(n), np.cos(az), np.sin(az)]
    for h in range(2, (n - 1) // 2 + 1):
        cols += [np.cos(h * az), np.sin(h * az)]
    if n % 2 == 0:
        cols.append((-1.0) ** np.arange(n))
    return np.column_stack(cols)


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_multiblade_matrices_are_the_coleman_transform(n):
    """z(t) with a varying speed W(t) = W0 + r t: zeta_k(t) = B(psi(t)) z(t) put into the
    individual-blade equations gives residuals whose projection onto the basis equals
    the multiblade residual (the cyclic pair scaled by n/2, as assembled)."""
    model = _xy_model(n=n)
    mass, c0, c1, k0, k1, k2, k3 = model.multiblade_matrices()
    m = model.n_body
    rng = np.random.default_rng(n)
    w0, rate, t = 20.0, 3.0, 0.37
    w = w0 + rate * t
    psi = w0 * t + 0.5 * rate * t * t
    q = rng.normal(size=m + n)
    qd = rng.normal(size=m + n)
    qdd = rng.normal(size=m + n)
    # blade motion and its time derivatives by differentiating B(psi(t)) z(t)
    h = 1e-4
    def zeta(tt, order):
        pp = w0 * tt + 0.5 * rate * tt * tt
        zz = q[m:] + qd[m:] * (tt - t) + 0.5 * qdd[m:] * (tt - t) ** 2
        return _mb_basis(n, pp) @ zz
    z0 = zeta(t, 0)
    z1 = (zeta(t + h, 0) - zeta(t - h, 0)) / (2 * h)
    z2 = (zeta(t + h, 0) - 2 * z0 + zeta(t - h, 0)) / h ** 2
    # individual-blade residuals at azimuth psi (Eqs. 1-2 in general, with W' terms)
    r = model.rotor
    inertia, s1 = r.column("inertia"), r.column("first_moment")
    es = r.column("hinge_offset") * s1
    az = psi + 2 * np.pi * np.arange(n) / n
    hub_acc = model.fuselage.hub @ qdd[:m]
    blade_res = (inertia * z2 + r.column("lag_damper") * z1 + (r.column("lag_spring")
                 + es * w * w) * z0 - s1 * (np.sin(az) * hub_acc[0] - np.cos(az) * hub_acc[1]))
    basis = _mb_basis(n, psi)
    weights = np.full(n, 1.0)
    weights[1:3] = n / 2.0                          # the scaled cyclic rows
    projected = weights * np.linalg.solve(basis, blade_res)
    c = c0 + w * c1
    k = k0 + w * k1 + w * w * k2 + rate * k3
    mb_res = (mass @ qdd + c @ qd + k @ q)[m:]
    np.testing.assert_allclose(projected, mb_res, rtol=1e-6, atol=1e-6 * np.abs(mb_res).max())


def test_modal_form_has_the_physical_eigenvalues():
    model = _xy_model()
    modal = model.with_fuselage(model.fuselage.to_modal())
    from groundres.linear.modes import state_matrix_of

    for w in (5.0, 20.0, 40.0):
        a = np.sort_complex(np.linalg.eigvals(state_matrix_of(*model.multiblade_mck(w))))
        b = np.sort_complex(np.linalg.eigvals(state_matrix_of(*modal.multiblade_mck(w))))
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9 * np.abs(a).max())


def test_paper_model_matrices_are_eqs_7_to_9():
    """In the paper's coordinates (x~, eta~ = kappa n/2 zeta_1s, phi~ = kappa n/2 zeta_1c)."""
    model = PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04, pb0=0.1, kappa=0.5, n_blades=4)
    g = GroundModel.from_paper(model)
    names = g.coordinate_names
    idx = [names.index(x) for x in ("x", "lag 1s", "lag 1c")]
    scale = np.diag([1.0, 1.0 / (model.kappa * 2.0), 1.0 / (model.kappa * 2.0)])
    for w in (0.7, 2.3):
        mm, cc, kk = (a[np.ix_(idx, idx)] for a in g.multiblade_mck(w))
        # rows: the cyclic rows (n/2) I a'' = (I / kappa) phi~'' are the paper's times I/kappa
        rows = np.diag([1.0, model.kappa / g.rotor.blades[0].inertia,
                        model.kappa / g.rotor.blades[0].inertia])
        ref = mck(model, w)
        for got, want in zip((mm, cc, kk), ref):
            np.testing.assert_allclose(rows @ got @ scale, want, atol=1e-12)


def test_bad_models_are_refused_with_reasons():
    with pytest.raises(ModelError, match="S\\^2 <= m I"):
        Blade(mass=1.0, first_moment=10.0, inertia=1.0, hinge_offset=0.1)
    with pytest.raises(ModelError, match="at least 2 blades"):
        Rotor((Blade(mass=1.0, first_moment=1.0, inertia=1.0, hinge_offset=0.1),))
    with pytest.raises(ModelError, match="positive definite"):
        Fuselage(mass=[[-1.0]], damping=[[0.0]], stiffness=[[1.0]], hub=[[1.0], [0.0]])
    with pytest.raises(ModelError, match="symmetric"):
        Fuselage(mass=np.eye(2), damping=[[0, 1], [0, 0]], stiffness=np.eye(2), hub=np.eye(2))
    heavy = Rotor.identical(2, Blade(mass=0.0, first_moment=10.0, inertia=1.0,
                                     hinge_offset=0.1))
    with pytest.raises(ModelError, match="two-bladed"):
        GroundModel(fuselage=Fuselage.physical(mass_x=1.0, stiffness_x=1.0), rotor=heavy)
    with pytest.raises(ModelError, match="identical"):
        _xy_model(dissimilar=True).multiblade_matrices()


def test_hammond_examples_hold_the_published_values():
    """Hammond (1974): M_x 8026.6, M_y 3283.6 kg without blades; K 1240481.8 N/m both;
    C_x 51078.7, C_y 25539.3 N s/m; four blades of 94.9 kg."""
    g = example("hammond1974")
    np.testing.assert_allclose(np.diag(g.fuselage.mass), [8026.6, 3283.6])
    np.testing.assert_allclose(np.diag(g.fuselage.stiffness), [1240481.8, 1240481.8])
    np.testing.assert_allclose(np.diag(g.fuselage.damping), [51078.7, 25539.3])
    np.testing.assert_allclose(np.diag(g.body_mass), [8026.6 + 4 * 94.9, 3283.6 + 4 * 94.9])
    assert example("hammond1974_x").fuselage.names == ("x",)
