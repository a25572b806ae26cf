"""Floquet theory of the individual-blade equations (Eqs. 1-2 in general): any rotor.

The linear individual-blade equations of a :class:`~groundres.model.GroundModel`
(:meth:`~groundres.model.GroundModel.periodic_matrices`; a paper
:class:`~groundres.model.PaperForm` is converted) have coefficients periodic in
time with the rotor period ``T = 2 pi / W``. Written ``y' = A(t) y`` with
``y = (q, zeta, q', zeta')`` (fuselage coordinates, lag angles in rad), the
monodromy matrix ``Phi(T)`` is integrated by a fixed-step explicit Runge-Kutta
method of order 8 (the Dormand-Prince 8(5,3) tableau, :mod:`groundres.numerics.tableau`)
on the matrix ODE; the number of steps follows from the spectral radius of A so
that ``h |lambda| <= h_lambda``. Its eigenvalues are the Floquet multipliers
``mu = exp(lambda T)``; the characteristic exponents' real parts ``log|mu| / T``
are unique (the imaginary parts only modulo W). For identical blades the cyclic
symmetry ``A(t + T/n) = Q A(t) Q^T`` (Q moves blade k to k+1) gives
``Phi(T) = (Q^T Phi(T/n))^n``: only 1/n of the period is integrated.

For the paper's model the exponents are the multiblade roots of Eqs. (7)-(9)
plus the decoupled collective and differential lag roots (``tests/linear``).
"""

from __future__ import annotations

import math
import numpy as np

from ..errors import speed_error
from ..model.ground import GroundModel, as_model
from ..numerics.linear_steps import STAGE_NODES, step_matrices
from ..validation import check_int, check_real

__all__ = [
    "state_matrix_periodic",
    "monodromy",
    "fundamental_samples",
    "step_count",
    "floquet_max_real",
    "multipliers",
    "trace_integral",
]


def _ground(model) -> GroundModel:
    return as_model(model, linear=True)


def state_matrix_periodic(model, omega: float, tau) -> np.ndarray:
    """``A(t)`` of the individual-blade equations, shape (k, 2N, 2N), ``N = m + n``.

    Parameters
    ----------
    model : GroundModel or PaperForm
        Any n >= 2, dissimilar blades allowed.
    omega : float
        Rotor speed (rad/s; omega~ for a scaled model).
    tau : array_like, shape (k,)
        Times (blade 1 at azimuth ``omega tau``).
    """
    ground = _ground(model)
    w = float(omega)
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    mass, damp, stiff = ground.periodic_matrices(w, w * tau)
    size = mass.shape[1]
    minv = np.linalg.inv(mass)
    a = np.zeros((tau.size, 2 * size, 2 * size))
    a[:, :size, size:] = np.eye(size)
    a[:, size:, :size] = -minv @ stiff
    a[:, size:, size:] = -minv @ damp
    return a


#: Most RK8 steps per rotor period (at very low speeds a rotor period spans thousands
#: of fuselage cycles; the steps' matrices would take gigabytes).
MAX_PERIOD_STEPS = 100_000


def step_count(model, omega: float, h_lambda: float = 0.15) -> int:
    """RK8 steps per rotor period so that ``h * (spectral radius of A) <= h_lambda``."""
    ground = _ground(model)
    period = 2.0 * np.pi / omega
    # 64 probes: with eps near its limit (two blades) A(t) peaks sharply twice a period
    probe = state_matrix_periodic(ground, omega, np.linspace(0.0, period, 64, endpoint=False))
    radius = float(np.abs(np.linalg.eigvals(probe)).max())
    steps = period * max(radius, 1e-3) / h_lambda
    if not steps <= MAX_PERIOD_STEPS:
        lowest = 2.0 * np.pi * max(radius, 1e-3) / (h_lambda * MAX_PERIOD_STEPS)
        rate = "1/s" if ground.units == "SI" else "1/tau"
        cost = (f"one rotor period would take {steps:.3g} integration steps of the Floquet "
                f"analysis (limit {MAX_PERIOD_STEPS:g}) for the model's fastest rate "
                f"{radius:.3g} {rate}")
        # a lowest speed far above the model's own scale p0 (omega~ ~1-8) is no speed to
        # analyse at: the model is stiff, whatever the speed asked
        if lowest > 100.0 * max(omega, ground.reference_frequency):
            raise speed_error(
                "rotor speed {speed:.6g} {unit}: " + cost + "; the model is too stiff for it "
                "at any practical speed: check its smallest inertias and largest dampers and "
                "springs (a damper on a nearly massless blade decays at such a rate)",
                ground, speed=omega)
        raise speed_error("rotor speed {speed:.6g} {unit} is below the lowest the Floquet "
                          "analysis takes for this model, about {lowest:.3g} {unit}: " + cost,
                          ground, speed=omega, lowest=lowest)
    return max(16, int(math.ceil(steps)))


def monodromy(model, omega: float, *, h_lambda: float = 0.15,
              steps: int | None = None, symmetry: bool = True) -> np.ndarray:
    """Monodromy matrix ``Phi(2 pi / omega)`` of the individual-blade equations, (2N, 2N).

    ``steps`` fixes the number of RK8 steps per period; otherwise it is chosen
    so that ``h * (spectral radius of A) <= h_lambda``. For identical blades (and
    ``symmetry``) only 1/n of the period is integrated (module docstring).
    """
    ground = _ground(model)
    w = check_real("omega", omega, 0.0, low_open=True)
    n_steps = step_count(ground, w, h_lambda) if steps is None else int(steps)
    n, m = ground.n_blades, ground.n_body
    period = 2.0 * np.pi / w
    if not (symmetry and ground.is_identical):
        return _propagate(ground, w, period, n_steps)
    phi = _propagate(ground, w, period / n, max(1, -(-n_steps // n)))
    k = np.arange(n)
    size = m + n
    perm = np.concatenate([np.arange(m), m + (k + 1) % n])
    perm = np.concatenate([perm, size + perm])
    q = np.eye(2 * size)[perm]
    return np.linalg.matrix_power(q.T @ phi, n)


def fundamental_samples(model, omega: float, n_samples: int, *, h_lambda: float = 0.15):
    """``(tau, Phi)``: the fundamental matrix at ``n_samples`` equally spaced times of one
    rotor period, ``tau = 0, T/n_samples, ...`` (shape (n_samples,)), and ``Phi`` of
    shape (n_samples + 1, 2N, 2N), the last the monodromy matrix ``Phi(T)``."""
    ground = _ground(model)
    w = check_real("omega", omega, 0.0, low_open=True)
    n = check_int("n_samples", n_samples, 1)
    every = -(-step_count(ground, w, h_lambda) // n)
    saved = []
    phi = _propagate(ground, w, 2.0 * np.pi / w, every * n, record=(every, saved))
    return np.arange(n) * (2.0 * np.pi / w / n), np.array(saved + [phi])


def _propagate(ground, w: float, t_end: float, n_steps: int, record=None) -> np.ndarray:
    """Fundamental matrix at ``t_end`` by ``n_steps`` fixed RK8 steps
    (:mod:`groundres.numerics.linear_steps`, the steps of a block formed at once);
    ``record = (every, list)`` appends the matrix before every ``every``-th step."""
    h = t_end / n_steps
    size = ground.n_body + ground.n_blades
    phi = np.eye(2 * size)
    for first in range(0, n_steps, _BLOCK):
        m = min(_BLOCK, n_steps - first)
        stages = (first + np.arange(m)[:, None] + STAGE_NODES[None, :]) * h
        amat = state_matrix_periodic(ground, w, stages.ravel())
        steps = step_matrices(amat[:, size:].reshape(m, STAGE_NODES.size, size, 2 * size), h)
        for j in range(m):
            if record is not None and (first + j) % record[0] == 0:
                record[1].append(phi)
            phi = steps[j] @ phi
    return phi


#: steps whose stage matrices are formed at once (bounds the memory: 12 stages of (2N)^2)
_BLOCK = 2048


def trace_integral(model, omega: float, n_points: int = 4096) -> float:
    """``int_0^T tr A(t) dt`` (Liouville: ``log det Phi(T)``), by the trapezoidal rule.

    The integrand is smooth and periodic, so the rule is spectrally accurate.
    """
    w = float(omega)
    tau = np.arange(n_points) * (2.0 * np.pi / w / n_points)
    tr = np.trace(state_matrix_periodic(model, w, tau), axis1=1, axis2=2)
    return float(tr.mean() * 2.0 * np.pi / w)


def multipliers(model, w, h_lambda):
    """The monodromy's eigenvalues at speed ``w``, by decreasing modulus, and its step count."""
    steps = step_count(model, w, h_lambda)
    mu = np.linalg.eigvals(monodromy(model, w, steps=steps))
    return mu[np.argsort(-np.abs(mu))], steps


def floquet_max_real(model, omega: float, *, h_lambda: float = 0.15) -> float:
    """Largest characteristic-exponent real part at one speed."""
    mu, _ = multipliers(_ground(model), float(omega), h_lambda)
    return float(np.log(np.abs(mu[0])) * omega / (2.0 * np.pi))
