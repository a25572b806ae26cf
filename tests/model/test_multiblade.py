"""The general inverse multiblade (Coleman) transform, groundres.model.multiblade.inverse_coleman.

Oracles: (i) the forward transform's definition (Johnson, Helicopter Theory, the
multiblade coordinates): ``z_0 = (1/n) sum_k zeta_k``, ``z_hc = (2/n) sum_k zeta_k cos h psi_k``,
``z_hs = (2/n) sum_k zeta_k sin h psi_k``, ``z_d = (1/n) sum_k zeta_k (-1)^k``, applied to
the blade angles the inverse gives, returns the coordinates (1e-12, round-off of n terms);
(ii) the azimuth derivative against a central difference (1e-7: the difference's
truncation ~h^2 and round-off ~1e-16/h, h = 1e-5); (iii) the paper's scaled cyclic form
``model.blade_lag_angles``, ``(2/n)(eta sin psi_k + phi cos psi_k)`` (1e-14).
"""

import numpy as np
import pytest

from groundres.model.units import blade_lag_angles
from groundres.model.ground import multiblade_coordinates
from groundres.model.multiblade import inverse_coleman


def _forward(names, psi, zeta):
    """Multiblade coordinates of blade angles ``zeta`` (..., n) at first-blade azimuths psi."""
    n = zeta.shape[-1]
    k = np.arange(n)
    az = psi[..., None] + 2.0 * np.pi * k / n
    out = []
    for name in names:
        tag = name[4:]
        if tag == "0":
            out.append(zeta.mean(-1))
        elif tag == "d":
            out.append((zeta * (-1.0) ** k).mean(-1))
        else:
            trig = np.cos if tag.endswith("c") else np.sin
            out.append(2.0 / n * (zeta * trig(int(tag[:-1]) * az)).sum(-1))
    return np.stack(out, -1)


@pytest.mark.parametrize("n", [3, 4, 5, 6, 7, 8])
def test_forward_transform_of_the_blade_angles_gives_back_the_coordinates(n):
    rng = np.random.default_rng(n)
    psi = rng.uniform(-7.0, 7.0, (4, 3))
    z = rng.standard_normal((4, 3, n))
    inv = inverse_coleman(n, psi)
    assert inv.matrix.shape == inv.rate.shape == (4, 3, n, n)
    zeta = np.einsum("...kc,...c->...k", inv.matrix, z)
    back = _forward(multiblade_coordinates(n), psi, zeta)
    assert np.max(np.abs(back - z)) < 1e-12


@pytest.mark.parametrize("n", [3, 4, 7])
def test_rate_is_the_azimuth_derivative(n):
    psi, h = np.linspace(0.0, 6.0, 9), 1e-5
    fd = (inverse_coleman(n, psi + h).matrix - inverse_coleman(n, psi - h).matrix) / (2 * h)
    assert np.max(np.abs(inverse_coleman(n, psi).rate - fd)) < 1e-7


@pytest.mark.parametrize("n", [3, 4, 5])
def test_cyclic_pair_is_the_papers_blade_lag_angles(n):
    psi = np.linspace(0.0, 7.0, 11)
    eta, phi = np.cos(0.3 * psi), np.sin(1.7 * psi)
    b = inverse_coleman(n, psi).matrix
    names = multiblade_coordinates(n)
    xi = (2.0 / n) * (b[..., names.index("lag 1c")] * phi[:, None]
                      + b[..., names.index("lag 1s")] * eta[:, None])
    assert np.max(np.abs(xi - blade_lag_angles(eta, phi, psi, n))) < 1e-14
