"""Benchmark of the linear analysis against the baselines a user would write.

Run: ``python benchmarks/bench_linear.py``. Prints ratios measured in this
process (no absolute timing is asserted anywhere):

1. unstable band edges: ``groundres.unstable_bands(..., method="polynomial")`` (the
   paper's characteristic polynomial, Eqs. 7-9, what 0.1 used for the paper's groups:
   grid bracket + Brent, edges to 1e-12) against a dense grid of ``numpy.linalg.eigvals`` of the state matrix
   (10^4 speeds, edges only to ~6e-4);
2. Floquet monodromy: the fixed-step RK8 matrix integration of
   ``groundres.linear.floquet.monodromy`` against scipy ``solve_ivp`` (DOP853,
   rtol 1e-11) on a plain right-hand side of Eqs. (1)-(2) (written out by hand: in 0.1
   it called ``state_matrix_periodic``, whose conversion of the paper's groups to the one
   model at every call would now be most of the baseline's time), with the difference
   of the two monodromy matrices.
"""

import time

import numpy as np
from scipy.integrate import solve_ivp

from groundres import GroundModel, PaperForm, unstable_bands
from groundres.linear.floquet import monodromy, state_matrix_periodic
from groundres.model.multiblade import state_matrix

MODEL = PaperForm(epsilon=0.0397419, nu0=0.24673, n0=0.0247757, nb=0.04)


def _timed(fn, repeat=3):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def bench_bands():
    model = GroundModel.from_paper(MODEL)
    unstable_bands(model, 0.5, 8.0, method="polynomial")      # warm-up (imports)
    t_ours, bands = _timed(lambda: unstable_bands(model, 0.5, 8.0, method="polynomial"))
    grid = np.linspace(0.5, 8.0, 10_000)

    def dense():
        g = np.array([np.linalg.eigvals(state_matrix(MODEL, w)).real.max() for w in grid])
        pos = g > 0
        edges = np.nonzero(np.diff(pos.astype(int)))[0]
        return grid[edges]

    t_grid, edges = _timed(dense, repeat=1)
    err = max(abs(edges[0] - bands[0].low), abs(edges[1] - bands[0].high))
    print(f"bands: ours {t_ours * 1e3:.1f} ms (edges {bands[0].low:.12f}, "
          f"{bands[0].high:.12f}); dense grid 10^4 {t_grid * 1e3:.1f} ms, edge error "
          f"{err:.1e}; ratio {t_grid / t_ours:.1f}x")


def plain_state_matrix(model, w, tau):
    """``A(tau)`` of Eqs. (1)-(2) written out by hand (blade k at ``w tau + 2 pi k / n``;
    the lag angles unscaled, kappa = 1): what a user transcribes from the paper. Checked
    against ``state_matrix_periodic`` below."""
    n, eps, n0 = model.n_blades, model.epsilon, model.n0
    nbs, wb2 = np.asarray(model.blade_dampings), float(model.omega_b2(w))
    psi = w * tau + 2 * np.pi * np.arange(n) / n
    s, c = np.sin(psi), np.cos(psi)
    m = np.eye(n + 1)
    m[0, 1:], m[1:, 0] = -s, -(2 * eps / n) * s
    damp = np.diag(np.concatenate([[2 * n0], 2 * nbs]))
    damp[0, 1:] = -2 * w * c
    stiff = np.diag(np.concatenate([[1.0], np.full(n, wb2)]))
    stiff[0, 1:] = w * w * s
    minv = np.linalg.inv(m)
    a = np.zeros((2 * n + 2, 2 * n + 2))
    a[:n + 1, n + 1:] = np.eye(n + 1)
    a[n + 1:, :n + 1], a[n + 1:, n + 1:] = -minv @ stiff, -minv @ damp
    return a


def bench_floquet():
    model = MODEL.with_(blade_damping=(0.0, 0.04, 0.04, 0.04))
    w = 1.3
    d = 2 * model.n_blades + 2
    check = np.abs(plain_state_matrix(model, w, 0.37)
                   - state_matrix_periodic(model, w, [0.37])[0]).max()
    assert check < 1e-13, check

    def rhs(tau, y):
        return (plain_state_matrix(model, w, tau) @ y.reshape(d, d)).ravel()

    monodromy(model, w)                                       # warm-up (imports)
    t_ours, phi = _timed(lambda: monodromy(model, w))
    t_ivp, sol = _timed(lambda: solve_ivp(rhs, (0, 2 * np.pi / w), np.eye(d).ravel(),
                                          method="DOP853", rtol=1e-11, atol=1e-12), repeat=1)
    diff = np.abs(sol.y[:, -1].reshape(d, d) - phi).max()
    print(f"monodromy (n=4, dissimilar): ours {t_ours * 1e3:.1f} ms; solve_ivp DOP853 "
          f"{t_ivp * 1e3:.1f} ms; max difference {diff:.1e}; ratio {t_ivp / t_ours:.1f}x")


if __name__ == "__main__":
    bench_bands()
    bench_floquet()
