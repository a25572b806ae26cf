"""Least-squares fit of damped exponentials shared by many channels, with the poles' covariance.

A linear free decay with measurement noise is, in every channel c,

    y_c(t) = b_c + sum_j e^(-sigma_j t) (a_cj cos w_j t + a'_cj sin w_j t) + e_c(t),

the poles ``s_j = -sigma_j + i w_j`` shared by all channels, the amplitudes and the
offset ``b_c`` (a sensor's zero: it must be fitted, not subtracted, since a decay has
a mean of its own) per channel. The amplitudes enter linearly, so they are eliminated
by linear least squares at each trial of the poles: the **variable projection** of
Golub & Pereyra (SIAM J. Numer. Anal. 10, 1973), minimised by
:func:`scipy.optimize.least_squares`. With Gaussian noise this is the maximum
likelihood estimate, and its covariance is the inverse Gauss-Newton matrix of the
projected problem (the marginal covariance of the poles, amplitudes integrated out).

The noise need not be white, of constant variance, nor independent between channels: the
covariance is the **sandwich** (Huber / White) form ``(J^T J)^-1 M (J^T J)^-1``, the
residuals clustered by sample time: ``M`` from the scores ``s_t = sum_c J_tc e_tc`` of all
channels at one time (the noise of channels made from the same sensors is correlated, and
its variance may vary: multiblade coordinates of blade lag angles with unequal noise) and
their autocovariance to a lag chosen from the data, Bartlett-weighted (Newey & West,
Econometrica 55, 1987). Each channel is weighted by the inverse of its own residual
standard deviation (one refit). On records of a rotor with blade 1's damper failed (the
noise of blade 1's large lag angle in every multiblade coordinate) the per-channel form
left the regressive lag decay rate's error at 1.5 of its standard error (sd of z over 12
records, the exponents' true model), the clustered form at 0.98.

That covariance is the curvature of the likelihood at its peak; for a weakly excited,
heavily damped mode the likelihood is far from quadratic over its interval, and the
interval ``value +- 1.96 s.e.`` covered the truth in 15-16 of 20 records where it should
in 19. :func:`profile_intervals` gives the likelihood-ratio interval instead: the values of
a pole's damping ratio (or damped frequency) whose best fit, every other parameter
refitted, raises the noise-weighted residual sum of squares by less than
``chi^2_1(0.95) = 1.96^2`` (white residuals; Venzon & Moolgavkar, Appl. Stat. 37, 1988).

**Tied poles.** ``ties`` holds poles to others: pole j with pole i's decay rate at the
frequency ``sign w_i + shift`` (the images of one Floquet mode of a periodic system,
``e^{s t} p(t)`` with p of period ``2 pi / W``, lie at ``+-w + k W`` with one decay rate).
The free parameters are then those of the untied poles, ``P = T q + c`` maps them to every
pole's, the Jacobian is ``J T`` and the covariance of every pole ``T C_q T^T``.

Generic: nothing about rotors; times in any unit, poles in rad per that unit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from ..status import Outcome, Status

#: two-sided 95 % normal quantile and its square (chi^2 with one degree of freedom)
Z95 = 1.959963984540054
Z95_SQUARED = Z95 * Z95

__all__ = ["DecayFit", "fit_decay", "damped_basis", "modal_quantities", "profile_intervals"]


def damped_basis(t: np.ndarray, sigma, omega, offset: bool = True) -> np.ndarray:
    """Columns ``e^(-sigma_j t) cos w_j t``, then the sines, then a constant: (N, 2m [+1])."""
    sigma = np.atleast_1d(np.asarray(sigma, dtype=float))
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    e = np.exp(-np.outer(t, sigma))
    ph = np.outer(t, omega)
    cols = [e * np.cos(ph), e * np.sin(ph)]
    if offset:
        cols.append(np.ones((t.size, 1)))
    return np.hstack(cols)


def _projected(p, t, y, offset):
    with np.errstate(over="ignore", invalid="ignore"):
        phi = damped_basis(t, p[0::2], p[1::2], offset)
    if not np.all(np.isfinite(phi)):
        # a trial step to a fast-growing exponential: a large residual turns it back
        return np.full_like(y, 1e6 * (1.0 + float(np.max(np.abs(y))))), None
    try:
        coef, *_ = np.linalg.lstsq(phi, y, rcond=None)
    except np.linalg.LinAlgError:
        return np.full_like(y, 1e6 * (1.0 + float(np.max(np.abs(y))))), None
    return y - phi @ coef, coef


def _projected_jacobian(p, t, y, offset):
    """Jacobian of the projected residual, Kaufman's form (BIT 15, 1975) of Golub &
    Pereyra's: ``-P (dPhi/dp_k) c`` with ``P`` the projection off the basis (the term in
    the derivative of the pseudo-inverse dropped, which vanishes at a zero residual)."""
    m = p.size // 2
    with np.errstate(over="ignore", invalid="ignore"):
        phi = damped_basis(t, p[0::2], p[1::2], offset)
    if not np.all(np.isfinite(phi)):
        return np.zeros((y.size, p.size))
    q, r = np.linalg.qr(phi)
    # the amplitudes from the same factorisation: the small triangular system R c = Q^T y
    # (by least squares, for a basis of nearly dependent columns)
    coef, *_ = np.linalg.lstsq(r, q.T @ y, rcond=None)
    cos, sin = phi[:, :m], phi[:, m:2 * m]
    cols = []
    for j in range(m):
        a, b = coef[j][None, :], coef[m + j][None, :]
        c, s_ = cos[:, j:j + 1], sin[:, j:j + 1]
        for d in (-t[:, None] * (c * a + s_ * b), t[:, None] * (c * b - s_ * a)):
            cols.append(-(d - q @ (q.T @ d)).ravel())
    return np.column_stack(cols)


def modal_quantities(sigma: float, omega: float, cov: np.ndarray) -> dict:
    """Value and standard error of the damped frequency, decay rate, natural frequency and
    damping ratio of the pole ``-sigma + i omega`` whose (sigma, omega) covariance is
    ``cov`` (2, 2) (delta method)."""
    wn = math.hypot(sigma, omega)
    grads = {"frequency": (0.0, 1.0), "decay_rate": (1.0, 0.0),
             "natural_frequency": (sigma / wn, omega / wn),
             "damping_ratio": (omega ** 2 / wn ** 3, -sigma * omega / wn ** 3)}
    values = {"frequency": omega, "decay_rate": sigma, "natural_frequency": wn,
              "damping_ratio": sigma / wn}
    out = {}
    for key, g in grads.items():
        g = np.array(g)
        out[key] = (values[key], float(math.sqrt(max(g @ cov @ g, 0.0))))
    return out


@dataclass(frozen=True)
class DecayFit(Outcome):
    """Damped exponentials fitted to a multi-channel record (:func:`fit_decay`).

    Attributes
    ----------
    poles : ndarray of complex, shape (m,)
        ``-sigma_j + i w_j``, rad per time unit.
    covariance : ndarray, shape (2m, 2m)
        Of ``(sigma_1, w_1, sigma_2, w_2, ...)``.
    amplitudes : ndarray of complex, shape (l, m)
        ``a_cj - i a'_cj``: channel c's complex amplitude of mode j at the first sample
        (in the channel's unit), so that ``y_c = Re(sum_j A_cj e^(s_j t))``.
    offsets : ndarray, shape (l,)
    noise_std : ndarray, shape (l,)
        Residual standard deviation of each channel.
    lag : int
        Lags of the residual autocovariance used in the covariance (0: white).
    ties : tuple of (j, i, sign, shift)
        The tied poles (:func:`fit_decay`); empty when every pole was free.
    start_poles : ndarray of complex
    nfev : int
    status : Status
    """

    poles: np.ndarray
    covariance: np.ndarray = field(repr=False)
    amplitudes: np.ndarray = field(repr=False)
    offsets: np.ndarray = field(repr=False)
    noise_std: np.ndarray = field(repr=False)
    lag: int = 0
    ties: tuple = ()
    start_poles: np.ndarray = field(repr=False, default=None)
    nfev: int = 0
    status: Status = Status.CONVERGED

    def pole_covariance(self, j: int) -> np.ndarray:
        """(sigma_j, w_j) covariance, (2, 2)."""
        return self.covariance[2 * j:2 * j + 2, 2 * j:2 * j + 2]

    def quantities(self, j: int) -> dict:
        """:func:`modal_quantities` of pole j."""
        s = self.poles[j]
        return modal_quantities(-s.real, s.imag, self.pole_covariance(j))


def _lag_count(res: np.ndarray, cap: int) -> int:
    """Lags of significant residual autocorrelation, doubled (0 for white residuals)."""
    n, l = res.shape
    r = res - res.mean(axis=0)
    spec = np.fft.rfft(r, 2 * n, axis=0)
    acf = np.fft.irfft(np.abs(spec) ** 2, axis=0)[:cap + 1]
    rho = (acf / np.maximum(acf[0], 1e-300)).mean(axis=1)
    limit = 3.0 / math.sqrt(n * l)
    small = np.flatnonzero(np.abs(rho[1:]) < limit)
    first = int(small[0]) if small.size else cap
    return min(2 * first, cap)


def _covariance(jac: np.ndarray, res: np.ndarray, dof_scale: float, lag: int) -> np.ndarray:
    """Sandwich covariance, the residuals clustered by sample time (module docstring): the
    meat from the scores ``s_t = sum_c J_tc e_tc`` of all channels at one time and their
    Bartlett-weighted autocovariance to ``lag``; ``jac`` (N l, p) in the row order of ``res``
    (N, l) raveled."""
    n, l = res.shape
    p = jac.shape[1]
    bread = np.linalg.pinv(jac.T @ jac)
    score = np.einsum("tcp,tc->tp", jac.reshape(n, l, p), res)
    meat = score.T @ score
    for k in range(1, lag + 1):
        cross = score[:-k].T @ score[k:]
        meat += (1.0 - k / (lag + 1.0)) * (cross + cross.T)
    return dof_scale * bread @ meat @ bread


def _tie_map(m: int, ties) -> tuple:
    """``(T, c, free)``: every pole's parameters ``(sigma_1, w_1, ...) = T q + c`` from those
    ``q`` of the untied poles ``free`` (module docstring)."""
    tied = {}
    for j, i, sign, shift in ties:
        j, i = int(j), int(i)
        if not (0 <= i < m and 0 <= j < m) or i == j or j in tied or sign not in (1, -1):
            raise ValueError(f"a tie must hold one pole j to another pole i with sign +-1, "
                             f"got {(j, i, sign, shift)} for {m} poles")
        tied[j] = (i, float(sign), float(shift))
    if any(i in tied for i, _, _ in tied.values()):
        raise ValueError("a pole is tied to a pole that is itself tied")
    free = [k for k in range(m) if k not in tied]
    col = {k: a for a, k in enumerate(free)}
    t_map, c = np.zeros((2 * m, 2 * len(free))), np.zeros(2 * m)
    for k in range(m):
        i, sign, shift = tied.get(k, (k, 1.0, 0.0))
        t_map[2 * k, 2 * col[i]] = 1.0
        t_map[2 * k + 1, 2 * col[i] + 1] = sign
        c[2 * k + 1] = shift
    return t_map, c, free


def fit_decay(t, y, poles, *, offset: bool = True, max_lag: int | None = None,
              refine: bool = True, max_nfev: int | None = None, ties=()) -> DecayFit:
    """Fit damped exponentials with the starting poles ``poles`` to the record ``y``.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times (uniform or not), any unit.
    y : array_like, shape (N, l)
        The channels.
    poles : array_like of complex, shape (m,)
        Starting poles, ``Im s > 0`` (from :func:`groundres.numerics.era.era_poles`).
    offset : bool
        Fit a constant per channel (default).
    max_lag : int, optional
        Largest lag of the residual autocovariance in the covariance (default N / 20, at
        most 200); 0 assumes white noise.
    refine : bool
        Minimise (default); False keeps the starting poles and gives their covariance
        (amplitudes and weights are still fitted).
    max_nfev : int, optional
        Residual evaluations of each of the two minimisations (default 200 per
        parameter); a fit not converged by then has status MAX_ITERATIONS.
    ties : sequence of (j, i, sign, shift)
        Pole j held at pole i's decay rate and at the frequency ``sign w_i + shift``
        (module docstring); its start is pole i's so placed.

    Returns
    -------
    DecayFit
        ``status`` CONVERGED, or MAX_ITERATIONS / FAILED (the poles then are the last
        iterate; a pole that went to zero frequency or negative decay gives FAILED).
    """
    t = np.asarray(t, dtype=float)
    t = t - t[0]
    y = np.asarray(y, dtype=float)
    y = y[:, None] if y.ndim == 1 else y
    n, l = y.shape
    s0 = np.atleast_1d(np.asarray(poles, dtype=complex))
    m = s0.size
    t_map, c_map, free = _tie_map(m, ties)
    q = np.ravel(np.column_stack([-s0.real[free], s0.imag[free]]))
    scale = 1.0 / np.maximum(np.std(y, axis=0), 1e-300)
    nfev, converged = 0, True
    for _ in range(2):
        yw = y * scale
        if refine:
            sol = least_squares(
                lambda v: _projected(t_map @ v + c_map, t, yw, offset)[0].ravel(), q,
                jac=lambda v: _projected_jacobian(t_map @ v + c_map, t, yw, offset) @ t_map,
                x_scale="jac", method="trf", max_nfev=max_nfev or 200 * (q.size + 1))
            nfev += sol.nfev
            q, converged = sol.x, sol.status > 0
        res, _ = _projected(t_map @ q + c_map, t, yw, offset)
        scale = scale / np.maximum(res.std(axis=0), 1e-300)
    yw = y * scale
    p = t_map @ q + c_map
    res, coef = _projected(p, t, yw, offset)
    jac = _central_jacobian(lambda v: _projected(t_map @ v + c_map, t, yw, offset)[0].ravel(),
                            q)
    n_lin = l * (2 * m + int(offset))
    dof = n * l - q.size - n_lin
    cap = min(max(int(n // 20), 1), 200) if max_lag is None else int(max_lag)
    lag = _lag_count(res, cap) if cap > 0 else 0
    cov = t_map @ _covariance(jac, res, n * l / max(dof, 1), lag) @ t_map.T
    sig, om = p[0::2], p[1::2]
    amps = (coef[:m] - 1j * coef[m:2 * m]).T / scale[:, None]
    offs = coef[2 * m] / scale if offset else np.zeros(l)
    status = Status.CONVERGED if converged else Status.MAX_ITERATIONS
    if np.any(om <= 0) or not np.all(np.isfinite(cov)):
        status = Status.FAILED
    return DecayFit(poles=-sig + 1j * om, covariance=cov, amplitudes=amps, offsets=offs,
                    noise_std=res.std(axis=0) / scale, lag=int(lag),
                    ties=tuple((int(j), int(i), int(g), float(h)) for j, i, g, h in ties),
                    start_poles=s0,
                    nfev=int(nfev), status=status)


def _central_jacobian(fun, p: np.ndarray) -> np.ndarray:
    """Central differences (the covariance needs a more accurate Jacobian than the
    minimiser's forward differences)."""
    cols = []
    for k in range(p.size):
        h = 1e-6 * max(abs(p[k]), 1e-3)
        up, dn = p.copy(), p.copy()
        up[k] += h
        dn[k] -= h
        cols.append((fun(up) - fun(dn)) / (2.0 * h))
    return np.column_stack(cols)


def profile_intervals(t, y, fit: DecayFit, j: int,
                      quantities=("damping_ratio", "frequency"), *,
                      max_evals: int = 10) -> dict:
    """95 % likelihood-ratio intervals ``{quantity: (low, high)}`` of pole ``j``'s
    ``"damping_ratio"`` (``sigma / |s|``) and ``"frequency"`` (``Im s``) (module docstring).

    ``t``, ``y`` as fitted (from the same first sample); the channels are weighted by
    ``fit.noise_std``. Each bound is bracketed outwards from the normal one (steps of 1.96,
    3.9, 7.8 ... standard errors) and refined by regula falsi, each trial a fit with the
    quantity held. Empty when the residuals are correlated (``fit.lag > 0``: the sum of
    squares is not the likelihood there; the sandwich interval stands) or where the fit
    tied poles (``fit.ties``); a quantity is left out whose bound cannot be bracketed
    within ``max_evals`` fits.
    """
    bad = [q for q in quantities if q not in ("damping_ratio", "frequency")]
    if bad:
        raise ValueError(f"quantities must be 'damping_ratio' or 'frequency', got {bad}")
    if fit.lag > 0 or fit.ties:
        return {}
    t = np.asarray(t, dtype=float)
    t = t - t[0]
    y = np.asarray(y, dtype=float)
    y = y[:, None] if y.ndim == 1 else y
    yw = y / np.maximum(fit.noise_std, 1e-300)
    p_hat = np.ravel(np.column_stack([-fit.poles.real, fit.poles.imag]))
    best = least_squares(lambda q: _projected(q, t, yw, True)[0].ravel(), p_hat,
                         jac=lambda q: _projected_jacobian(q, t, yw, True), x_scale="jac",
                         method="lm")
    out = {}
    for quantity in quantities:
        value, se = fit.quantities(j)[quantity]
        if math.isfinite(se) and se > 0:
            iv = _profile(t, yw, best.x, 2.0 * best.cost, j, quantity, value, se, max_evals)
            if iv is not None:
                out[quantity] = iv
    return out


def _profile(t, yw, p_best, c0, j, quantity, value, se, max_evals):
    """One likelihood-ratio interval (:func:`profile_intervals`) about the unheld optimum
    ``p_best`` of residual sum ``c0``, or None."""
    held = 2 * j + (quantity == "frequency")          # sigma_j or omega_j
    free = [i for i in range(p_best.size) if i != held]
    omega_col = free.index(2 * j + 1) if quantity == "damping_ratio" else None

    def full(v, x):
        p = np.empty(p_best.size)
        p[free] = x
        p[held] = v if quantity == "frequency" else v / math.sqrt(1.0 - v * v) * p[2 * j + 1]
        return p

    def jac(v, x):
        full_jac = _projected_jacobian(full(v, x), t, yw, True)
        out = full_jac[:, free]
        if omega_col is not None:       # sigma_j = r omega_j moves with omega_j
            out[:, omega_col] += v / math.sqrt(1.0 - v * v) * full_jac[:, held]
        return out

    def chi2(v, x0):
        sol = least_squares(lambda x: _projected(full(v, x), t, yw, True)[0].ravel(), x0,
                            jac=lambda x: jac(v, x), x_scale="jac", method="lm",
                            max_nfev=100 * (x0.size + 1))
        return 2.0 * sol.cost, sol.x

    # a growing mode has a negative damping ratio; a frequency stays above zero
    lo_lim, hi_lim = (-0.999, 0.999) if quantity == "damping_ratio" else (1e-9, math.inf)
    limit = Z95_SQUARED
    bounds = []
    for sign in (-1.0, 1.0):
        x0 = p_best[free]
        inside, g_in = value, -limit
        step, outside, g_out, evals = Z95 * se, None, None, 0
        while evals < max_evals:
            v = min(max(value + sign * step, lo_lim), hi_lim)
            g, x = chi2(v, x0)
            g -= c0 + limit
            evals += 1
            if not math.isfinite(g):
                break
            if g >= 0:
                outside, g_out = v, g
                break
            inside, g_in, x0 = v, g, x
            if v in (lo_lim, hi_lim):
                break                       # the whole range to the limit is inside
            step *= 2.0
        if outside is None:
            if inside in (lo_lim, hi_lim):
                bounds.append(inside)
                continue
            return None
        for _ in range(max(max_evals - evals, 0)):      # regula falsi (Illinois)
            if abs(outside - inside) <= 0.05 * se:
                break
            v = outside - g_out * (outside - inside) / (g_out - g_in)
            g, x = chi2(v, x0)
            g -= c0 + limit
            if not math.isfinite(g):
                break
            if g >= 0:
                outside, g_out = v, g
                g_in *= 0.5
            else:
                inside, g_in, x0 = v, g, x
                g_out *= 0.5
        bounds.append(0.5 * (inside + outside))
    return min(bounds), max(bounds)
