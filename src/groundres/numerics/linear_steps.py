"""What is the fundamental matrix of a linear second-order system over fixed Runge-Kutta
steps?

For ``y' = A(t) y`` with ``y = (u, u')`` and ``A = [[0, I], [R(t)]]`` (``R`` the lower block
rows, ``-M^-1 [K, C]``), one explicit Runge-Kutta step is a matrix: each stage is
``k_i = K_i y`` with ``K_i = A(t + c_i h) (I + h sum_l a_il K_l)``, and the step is
``I + h sum_i b_i K_i``. The stage matrices of every step are formed at once (one matrix
product per stage, and only the lower rows: the upper ones pick ``y``'s lower half), then
multiplied along the steps. The tableau is DOP853's eighth-order one
(:mod:`groundres.numerics.tableau`). Generic: nothing here knows about rotors.
"""

from __future__ import annotations

import numpy as np

from . import tableau

__all__ = ["STAGE_NODES", "RK4", "step_matrices", "fundamental"]

_ST = tableau.N_STAGES
_A, _B = tableau.A[:_ST, :_ST], tableau.B
#: the stage nodes ``c_i`` (fractions of a step) at which ``R`` is wanted
STAGE_NODES = tableau.C[:_ST]
#: the classical fourth-order method's ``(A, B)``, nodes ``(0, 1/2, 1/2, 1)``
RK4 = (np.array([[0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0],
                 [0.0, 0.0, 1.0, 0.0]]), np.array([1.0, 2.0, 2.0, 1.0]) / 6.0)


def step_matrices(rows, h: float, method=None) -> np.ndarray:
    """The step matrices (steps, 2n, 2n) of ``rows`` (steps, stages, n, 2n): ``R`` at the
    times ``(j + c_i) h`` of step j. ``method``: an explicit Runge-Kutta method's ``(A, B)``
    (shapes ``(s, s)``, ``(s,)``; e.g. :data:`RK4`), default DOP853's (nodes
    :data:`STAGE_NODES`)."""
    a_mat, b_vec = (_A, _B) if method is None else (np.asarray(method[0], dtype=float),
                                                    np.asarray(method[1], dtype=float))
    steps, st, n, size = rows.shape
    eye = np.eye(size)
    kk = np.empty((st, steps, size, size))
    flat = kk.reshape(st, -1)               # the stage sums as one matrix product each
    for i in range(st):
        y = eye + h * (a_mat[i, :i] @ flat[:i]).reshape(steps, size, size) if i else eye
        kk[i, :, :size - n] = y[..., n:, :]         # the upper rows [0, I] pick y's lower
        np.matmul(rows[:, i], y, out=kk[i, :, size - n:])
    return eye + h * (b_vec @ flat).reshape(steps, size, size)


def fundamental(steps, history: bool = False):
    """The product of the step matrices (..., steps, d, d) along the steps (each leading
    index apart): ``Phi`` at the end, and with ``history`` also ``Phi`` before each step
    (..., steps, d, d)."""
    steps = np.asarray(steps)
    phi = np.broadcast_to(np.eye(steps.shape[-1]), steps.shape[:-3] + steps.shape[-2:])
    saved = np.empty_like(steps) if history else None
    for j in range(steps.shape[-3]):
        if history:
            saved[..., j, :, :] = phi
        phi = steps[..., j, :, :] @ phi
    return (phi, saved) if history else phi
