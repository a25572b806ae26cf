"""What are the Floquet exponents and modes of the equivalent linear model when its blades
differ (or are two), and the periodic factor of a mode the elements see?

The individual-blade equations of :class:`~groundres.nonlinear.equivalent_model.EquivalentModel`
have periodic coefficients; a mode is ``e^{lambda t} p(t)`` with ``p`` periodic. The
monodromy matrix is the product of the Runge-Kutta step matrices of the linear system
over one revolution (:mod:`groundres.numerics.linear_steps`), its eigenvalues
``mu`` give the characteristic exponents ``log(mu)/T``, and the fundamental matrix at
the steps gives the periodic factor (``e^{-lambda t} Phi(t) v``).
"""

from __future__ import annotations

import math

import numpy as np

from ..numerics.linear_steps import STAGE_NODES, fundamental, step_matrices

__all__ = ["floquet_setup", "unit_list", "floquet_eigen", "floquet_phasors"]


def floquet_setup(base, rest_model, groups, omega) -> dict:
    """Everything of the monodromy at rotor speed ``omega`` that the coefficients leave alone.

    ``base``: the GroundModel without its elements; ``rest_model``: the equivalent linear
    model at rest (it sets the step count); ``groups``: the element groups
    (:class:`~groundres.nonlinear.equivalent_model.ElementGroup`).
    """
    from ..linear.floquet import step_count

    n_steps = max(48, step_count(rest_model, omega))
    period = 2.0 * np.pi / omega
    h = period / n_steps
    times = (np.arange(n_steps)[:, None] + STAGE_NODES[None, :]) * h
    mass, damp, stiff = base.periodic_matrices(omega, omega * times.ravel())
    size = mass.shape[1]
    minv = np.linalg.inv(mass)
    # the state matrices [[0, I], [-M^-1 K, -M^-1 C]] at every stage time with the
    # coefficients at zero, only their lower rows, and what one unit of each coefficient
    # adds to them (the coefficients enter linearly)
    lower = np.concatenate([-minv @ stiff, -minv @ damp], axis=2)
    units = [(kind, -minv @ unit) for kind, unit in unit_list(groups, base.n_body, size)]
    return dict(n_steps=n_steps, h=h, period=period, lower=lower, units=units, size=size)


def unit_list(groups, n_body, size):
    """Per unknown: ("c" | "k", unit matrix scaled by its reference)."""
    mb = n_body
    out = []
    for g in groups:
        unit = np.zeros((size, size))
        if g.vector is not None:
            unit[:mb, :mb] = np.outer(g.vector, g.vector)
        for b in g.blades:
            unit[mb + b, mb + b] = 1.0
        out.append(("c", g.c_ref * unit))
        if g.stiffness:
            out.append(("k", g.k_ref * unit))
    return out


def floquet_eigen(s: dict, u):
    """``(lam, vec, history)``: characteristic exponents, monodromy eigenvectors and the
    fundamental matrix at the steps (n_steps, 2N, 2N) for scaled coefficients ``u``.

    Coefficients too stiff for the steps (a non-finite monodromy): NaN exponents and
    vectors, history None. Call under ``np.errstate(all="ignore")``.
    """
    size, n_steps, h = s["size"], s["n_steps"], s["h"]
    lower = s["lower"].copy()
    for val, (kind, unit) in zip(np.asarray(u, float), s["units"]):
        block = lower[:, :, size:] if kind == "c" else lower[:, :, :size]
        block += val * unit
    lower = lower.reshape(n_steps, STAGE_NODES.size, size, 2 * size)
    phi, history = fundamental(step_matrices(lower, h), history=True)
    if not np.all(np.isfinite(phi)):        # coefficients too stiff for the steps:
        nan = np.full(2 * size, np.nan)      # no answer here (the caller backs off)
        return nan.astype(complex), np.full((2 * size, 2 * size), np.nan, complex), None
    mu, vec = np.linalg.eig(phi)
    lam = np.log(mu.astype(complex)) / s["period"]
    return lam, vec, history


def floquet_phasors(history, period, n_steps, lam, vec, n_body, n_blades, weights):
    """The periodic factor of mode ``(lam, vec)`` at the steps: ``(body, dbody, zeta,
    dzeta, norm)``, displacement and velocity phasors of the fuselage (m, steps) and the
    blades (n, steps), and the RMS mass-weighted fuselage displacement."""
    mb, n = n_body, n_blades
    t = np.arange(n_steps) * (period / n_steps)
    y = history @ vec                                  # (steps, 2N)
    # the periodic factor; for a mode damped by more than e^-700 per revolution
    # it is not representable (exp overflows where the history underflowed): its
    # phasors come out non-finite, as before, without a warning per scan point
    with np.errstate(over="ignore", invalid="ignore"):
        y = y * np.exp(-lam * t)[:, None]
        size = mb + n
        body, dbody = y[:, :mb].T, y[:, size:size + mb].T
        zeta, dzeta = y[:, mb:size].T, y[:, size + mb:].T
        norm = math.sqrt(float(np.sum(weights[:, None] * np.abs(body) ** 2)
                               / (weights.sum() * body.shape[1])))
    return body, dbody, zeta, dzeta, norm
