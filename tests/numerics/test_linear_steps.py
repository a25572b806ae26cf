"""The fundamental matrix of ``y' = A(t) y`` by Runge-Kutta step matrices
(:mod:`groundres.numerics.linear_steps`).

Oracles:
- the classical RK4 loop written here, stepping the identity (the torus stability's former
  scheme): the same numbers to round-off;
- for a constant ``A``, the matrix exponential (scipy ``expm``), approached at each
  method's order (the error ratio at halved steps near ``2^4`` for RK4 and ``2^8`` for
  DOP853);
- a batch of systems is each system's own product (leading indices apart).
"""

import numpy as np
from scipy.linalg import expm

from groundres.numerics.linear_steps import RK4, STAGE_NODES, fundamental, step_matrices


def _rows(n, times, seed=0):
    """Lower rows ``[K(t), C(t)]`` (P, n, 2n) of a smooth periodic second-order system."""
    rng = np.random.default_rng(seed)
    k0, k1, c0 = rng.normal(size=(3, n, n))
    t = np.asarray(times)[:, None, None]
    stiff = -(np.eye(n) * 4.0 + 0.3 * k0 + 0.2 * np.cos(t) * k1)
    damp = -(0.1 * np.eye(n) + 0.05 * np.sin(2.0 * t) * c0)
    return np.concatenate([stiff, damp], axis=2)


def _first_order(rows):
    n = rows.shape[1]
    a = np.zeros((rows.shape[0], 2 * n, 2 * n))
    a[:, :n, n:] = np.eye(n)
    a[:, n:] = rows
    return a


def test_rk4_step_matrices_are_the_classical_loop():
    n, steps, period = 3, 40, 2.0 * np.pi
    h = period / steps
    half = _rows(n, np.arange(2 * steps + 1) * 0.5 * h)                   # half steps
    a = _first_order(half)
    phi = np.eye(2 * n)
    for s in range(steps):
        a0, a1, a2 = a[2 * s], a[2 * s + 1], a[2 * s + 2]
        k1 = a0 @ phi
        k2 = a1 @ (phi + 0.5 * h * k1)
        k3 = a1 @ (phi + 0.5 * h * k2)
        k4 = a2 @ (phi + h * k3)
        phi = phi + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    stages = np.stack([half[:-1:2], half[1::2], half[1::2], half[2::2]], axis=1)
    got = fundamental(step_matrices(stages, h, RK4))
    np.testing.assert_allclose(got, phi, rtol=0, atol=1e-13 * np.max(np.abs(phi)))


def test_constant_system_converges_to_the_exponential_at_each_order():
    n, t_end = 2, 3.0
    rows = _rows(n, [0.0])[0]
    exact = expm(t_end * _first_order(rows[None])[0])
    for method, nodes, order, counts in ((RK4, np.array([0.0, 0.5, 0.5, 1.0]), 4, (40, 80)),
                                         (None, STAGE_NODES, 8, (6, 12))):
        errors = []
        for steps in counts:
            stage_rows = np.broadcast_to(rows, (steps, nodes.size) + rows.shape)
            phi = fundamental(step_matrices(np.ascontiguousarray(stage_rows), t_end / steps,
                                            method))
            errors.append(np.max(np.abs(phi - exact)))
        rate = np.log2(errors[0] / errors[1])
        assert order - 0.5 < rate < order + 1.0, (order, errors, rate)


def test_a_batch_is_each_systems_own_product():
    rng = np.random.default_rng(3)
    steps = rng.normal(scale=0.3, size=(3, 7, 4, 4)) + np.eye(4)
    batch = fundamental(steps)
    for b in range(3):
        want = np.eye(4)
        for j in range(7):
            want = steps[b, j] @ want
        np.testing.assert_allclose(batch[b], want, rtol=1e-14, atol=1e-14)
    phi, history = fundamental(steps[0], history=True)
    np.testing.assert_allclose(history[0], np.eye(4))
    np.testing.assert_allclose(steps[0, -1] @ history[-1], phi, rtol=1e-14, atol=1e-14)
