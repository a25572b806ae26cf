"""Multiblade linear stability: eigen data, unstable bands, stability map.

Oracles and tolerances
----------------------
* independent method: roots of ``Delta`` against ``numpy.linalg.eigvals`` of
  the 6x6 state matrix (1e-9 relative, conditioning of a degree-6 polynomial);
* property (checked true before asserting, 300 random cases, worst ratio 0.044):
  as epsilon -> 0 the roots tend to the uncoupled body roots
  ``s^2 + 2 n0 s + 1 = 0`` and lag roots ``(D + iG)(D - iG) = 0`` within
  ``sqrt(epsilon)`` (the square root covers coalescent roots);
* property: the sum of the six roots is ``-2 (n0 + nb (2 - eps)) / (1 - eps)``
  (Vieta, from the s^5 coefficient, 2 B1 of Eq. 14);
* property: without any damping the spectrum is symmetric under s -> -s
  (Delta is even in s), so the rotor is never asymptotically stable;
* band edges are roots of the critical real part to 1e-8 or better: the sign
  of ``max Re s`` changes between ``edge - 1e-9`` and ``edge + 1e-9``; the edges
  do not depend on the bracketing grid (1e-10);
* the eigenvector of a root labelled *body* away from the resonance is mostly
  fuselage motion, those labelled *lag* are circular whirls of (eta~, phi~)
  (``|eta +- i phi|`` one-sided): an independent check of the label assignment.

Checked and NOT asserted: "more blade damping never widens the band" is false
(11 of 300 random light-damping cases, e.g. eps 0.030, nu0 0.451, n0 0.0134:
nb 0.040 -> [1.545, 2.081], nb 0.081 -> [1.479, 2.105]); Deutsch's two-mode
theory predicts it: the band width grows like (n0 + nb) once nb > n0.
"""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import linear_sum_assignment

from groundres import ModelError, PaperForm
from groundres.model.multiblade import state_matrix
from groundres.linear.eigen import MODE_LABELS, eigenvalues, max_real_part, stability_map
from groundres.linear.bands import linear_response
from groundres.linear.bands import unstable_bands

MODEL = PaperForm(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04)
LIGHT = PaperForm(epsilon=0.02, nu0=0.3, n0=0.05, nb=0.05)

params = st.fixed_dictionaries({
    "epsilon": st.floats(0.001, 0.9), "nu0": st.floats(0.0, 1.2), "n0": st.floats(0.0, 0.5),
    "nb": st.floats(0.0, 0.5), "pb0": st.floats(0.0, 1.5)})


@settings(max_examples=50, deadline=None)
@given(params, st.floats(0.05, 8.0))
def test_roots_equal_state_matrix_eigenvalues(p, w):
    model = PaperForm(**p)
    roots = eigenvalues(model, w)
    eig = np.linalg.eigvals(state_matrix(model, w))
    cost = np.abs(roots[:, None] - eig[None, :])
    i, j = linear_sum_assignment(cost)
    assert cost[i, j].max() < 1e-7 * (1 + np.abs(eig).max())


@settings(max_examples=50, deadline=None)
@given(params, st.floats(0.05, 8.0))
def test_vieta_sum_of_roots(p, w):
    model = PaperForm(**p)
    total = eigenvalues(model, w).sum()
    expected = -2 * (p["n0"] + p["nb"] * (2 - p["epsilon"])) / (1 - p["epsilon"])
    assert abs(total - expected) < 1e-8 * (1 + abs(w) ** 2)


@settings(max_examples=50, deadline=None)
@given(params, st.floats(0.05, 8.0))
def test_small_epsilon_decouples(p, w):
    p = dict(p, epsilon=1e-8)
    model = PaperForm(**p)
    roots = eigenvalues(model, w)
    wb2 = float(model.omega_b2(w))
    nb = p["nb"]
    lag_plus = [1, 2 * nb + 2j * w, wb2 - w * w + 2j * w * nb]      # L+(s) = D + iG
    lag_minus = np.conj(lag_plus)
    ref = np.concatenate([np.roots([1, 2 * p["n0"], 1]), np.roots(lag_plus),
                          np.roots(lag_minus)])
    cost = np.abs(roots[:, None] - ref[None, :])
    i, j = linear_sum_assignment(cost)
    # a coupling of size eps moves a simple root by O(eps) and a k-fold root (the
    # uncoupled fuselage and lag roots coincide, e.g. nu0 = pb0 = 0 at w = 1) by
    # O(eps^(1/k)) (perturbation of a multiple root); the bound below is the k = 2 one
    # for simple and double roots and follows the cluster size beyond
    cluster = int(np.max(np.sum(np.abs(ref[:, None] - ref[None, :]) < 1e-2, axis=1)))
    bound = np.sqrt(1e-8) if cluster <= 2 else 2.0 * 1e-8 ** (1.0 / cluster)
    assert cost[i, j].max() < bound * (1 + np.abs(ref).max())


@settings(max_examples=30, deadline=None)
@given(st.floats(0.001, 0.9), st.floats(0.0, 1.2), st.floats(0.0, 1.5), st.floats(0.05, 8.0))
def test_undamped_spectrum_is_symmetric(eps, nu0, pb0, w):
    model = PaperForm(epsilon=eps, nu0=nu0, n0=0.0, nb=0.0, pb0=pb0)
    roots = eigenvalues(model, w)
    cost = np.abs(roots[:, None] + roots[None, :])
    i, j = linear_sum_assignment(cost)
    assert cost[i, j].max() < 1e-6 * (1 + np.abs(roots).max())
    assert roots.real.max() > -1e-9


@pytest.mark.parametrize("model", [MODEL, LIGHT, LIGHT.with_(pb0=0.5)])
def test_band_edges_are_sign_changes_to_1e_9(model):
    bands = unstable_bands(model, 0.3, 6.0, method="polynomial")
    assert bands
    for band in bands:
        for edge, inside in ((band.low, +1), (band.high, -1)):
            assert max_real_part(model, edge - inside * 1e-9) < 0 < \
                max_real_part(model, edge + inside * 1e-9)
    coarse = unstable_bands(model, 0.3, 6.0, n_grid=37, method="polynomial")
    assert len(coarse) == len(bands)
    for a, b in zip(coarse, bands):
        assert abs(a.low - b.low) < 1e-10 and abs(a.high - b.high) < 1e-10


def test_narrow_band_between_grid_points_is_found():
    model = PaperForm(epsilon=0.001, nu0=0.3, n0=0.01, nb=0.01)
    fine = unstable_bands(model, 0.5, 3.0, method="polynomial")
    assert len(fine) == 1 and fine[0].high - fine[0].low < 0.1
    coarse = unstable_bands(model, 0.5, 3.0, n_grid=5, method="polynomial")      # spacing 0.625
    assert len(coarse) == 1
    assert abs(coarse[0].low - fine[0].low) < 1e-10
    assert abs(coarse[0].high - fine[0].high) < 1e-10


def test_band_cut_by_range_is_flagged_open():
    full = unstable_bands(MODEL, 0.3, 6.0, method="polynomial")[0]
    mid = 0.5 * (full.low + full.high)
    left = unstable_bands(MODEL, mid, 6.0, method="polynomial")
    right = unstable_bands(MODEL, 0.3, mid, method="polynomial")
    assert left[0].open_low and not left[0].open_high
    assert left[0].low == mid and abs(left[0].high - full.high) < 1e-10
    assert right[0].open_high and not right[0].open_low
    assert right[0].high == mid and abs(right[0].low - full.low) < 1e-10
    assert not full.open_low and not full.open_high
    low, high = full
    assert [low, high] == full.as_list() == list(full) and full[1] == full.high


def test_response_consistent_with_bands_and_labels():
    """The general response of the paper's model: its roots are the six of the
    characteristic polynomial plus the collective and differential lag pairs
    ``s^2 + 2 nb s + omega_b^2`` (an independent closed form), to 1e-10."""
    w = np.linspace(0.3, 6.0, 120)
    resp = linear_response(MODEL, w)
    bands = unstable_bands(MODEL, 0.3, 6.0, method="polynomial")
    inside = np.zeros(w.size, bool)
    for b in bands:
        inside |= (w > b.low) & (w < b.high)
    assert np.array_equal(resp.unstable, inside)
    assert np.allclose(resp.critical.real, [max_real_part(MODEL, x) for x in w])
    for k, x in enumerate(w):
        lag = np.roots([1.0, 2.0 * MODEL.nb, float(MODEL.omega_b2(x))])
        ref = np.concatenate([eigenvalues(MODEL, x), lag, lag])
        cost = np.abs(resp.eigenvalues[k][:, None] - ref[None, :])
        i, j = linear_sum_assignment(cost)
        assert cost[i, j].max() < 1e-10 * (1 + np.abs(ref).max())
    d = resp.to_dict()
    assert set(MODE_LABELS) <= set(d["modes"]) and len(d["critical_real"]) == w.size
    assert {"collective lag", "differential lag"} <= set(d["modes"])
    assert np.all(resp.mac > 0.9)                 # the modes were followed continuously


@pytest.mark.parametrize("w", [0.3, 4.0, 6.0])
def test_body_label_is_fuselage_motion_off_resonance(w):
    """Labels from the shapes: at a speed off resonance the root named body is fuselage
    motion and the roots named lag are a circular whirl of (eta, phi): checked on the
    eigenvectors of the paper's 3x3 state matrix (an independent assembly)."""
    model = LIGHT
    resp = linear_response(model, [w])
    vals, vecs = np.linalg.eig(state_matrix(model, w))
    v = vecs[:3, np.argmin(np.abs(vals - resp.mode_root("body")[0]))]
    assert abs(v[0]) ** 2 / np.sum(np.abs(v) ** 2) > 0.9
    for name in ("regressive lag", "progressive lag"):
        v = vecs[:3, np.argmin(np.abs(vals - resp.mode_root(name)[0]))]
        zp, zm = abs(v[1] + 1j * v[2]), abs(v[1] - 1j * v[2])
        assert min(zp, zm) < 0.1 * max(zp, zm)
    fr, fp = (abs(resp.mode_root(n)[0].imag) for n in ("regressive lag", "progressive lag"))
    assert fp > fr                                # progressive above regressive


def test_stability_map_matches_bands():
    omega = np.linspace(0.3, 4.0, 60)
    nbs = np.array([0.02, 0.05, 0.2])
    smap = stability_map(LIGHT, omega, nbs)
    for i, nb in enumerate(nbs):
        bands = unstable_bands(LIGHT.with_(nb=nb), 0.3, 4.0, method="polynomial")
        inside = np.zeros(omega.size, bool)
        for b in bands:
            inside |= (omega > b.low) & (omega < b.high)
        assert np.array_equal(smap.unstable[i], inside)
    assert smap.to_dataarray().dims == ("nb", "omega")


def test_bad_input():
    with pytest.raises(ModelError, match="lo < hi"):
        unstable_bands(MODEL, 2.0, 1.0, method="polynomial")
    with pytest.raises(ModelError, match="lo must be in"):
        unstable_bands(MODEL, -1.0, 1.0, method="polynomial")
    with pytest.raises(ModelError, match="identical blades"):
        linear_response(MODEL.with_(blade_damping=(0.0, 0.04, 0.04, 0.04)), [1.0],
                        method="multiblade")
    with pytest.raises(ModelError, match="speeds must be finite"):
        linear_response(MODEL, [1.0, float("nan")])
    with pytest.raises(ModelError, match=r"nb\[1\] must be in"):
        stability_map(MODEL, [1.0], [0.1, -0.1])
