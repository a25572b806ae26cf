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

__all__ = ["STAGE_NODES", "step_matrices", "fundamental"]

_ST = tableau.N_STAGES
_A, _B = tableau.A[:_ST, :_ST], tableau.B
#: the stage nodes ``c_i`` (fractions of a step) at which ``R`` is wanted
STAGE_NODES = tableau.C[:_ST]


def step_matrices(rows, h: float) -> np.ndarray:
    """The step matrices (steps, 2n, 2n) of ``rows`` (steps, stages, n, 2n): ``R`` at the
    times ``(j + STAGE_NODES) h`` of step j."""
    steps, st, n, size = rows.shape
    eye = np.eye(size)
    kk = np.empty((st, steps, size, size))
    flat = kk.reshape(st, -1)               # the stage sums as one matrix product each
    for i in range(st):
        y = eye + h * (_A[i, :i] @ flat[:i]).reshape(steps, size, size) if i else eye
        kk[i, :, :size - n] = y[..., n:, :]         # the upper rows [0, I] pick y's lower
        np.matmul(rows[:, i], y, out=kk[i, :, size - n:])
    return eye + h * (_B @ flat).reshape(steps, size, size)


def fundamental(steps, history: bool = False):
    """The product of the step matrices (steps, d, d) along the steps: ``Phi`` at the end,
    and with ``history`` also ``Phi`` before each step (steps, d, d)."""
    phi = np.eye(steps.shape[1])
    saved = np.empty_like(steps) if history else None
    for j in range(steps.shape[0]):
        if history:
            saved[j] = phi
        phi = steps[j] @ phi
    return (phi, saved) if history else phi
