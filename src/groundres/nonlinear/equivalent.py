"""What are every limit cycle of any model's equivalent linearisation at one speed (and at
many speeds)?

Equivalent linearisation of any set of nonlinear elements: limit cycles of any model.

Every element of a :class:`~groundres.model.GroundModel` (gear dampers on fuselage
coordinates, lag dampers on one blade or on every blade; any law of
:mod:`groundres.model.dampers`) is replaced by an equivalent stiffness ``k_e`` and
damping ``c_e`` at its own motion; a limit cycle is a self-consistent neutral
mode of the resulting linear model.

**The motion an element sees.** A neutral mode of the equivalent linear model
is, in general, ``y(t) = Re[p(W t) e^{i a t}]`` with ``p`` periodic in the rotor
azimuth ``phi = W t``: a function on the torus ``(theta, phi) = (a t, W t)``.

* Identical blades (n >= 3): in multiblade coordinates the model has constant
  coefficients, the mode is ``z e^{i a t}`` and a fuselage coordinate sees one
  frequency (``p`` constant). Blade k sees
  ``zeta_k = Re[P_k(phi) e^{i a t}]``, ``P_k = z_0 + sum_h (z_hc cos h psi_k +
  z_hs sin h psi_k) + z_d (-1)^k``, ``psi_k = phi + 2 pi k / n``: for the whirl
  modes (only the h = 1 pair) two frequencies ``a - W`` and ``a + W`` with the
  amplitudes ``|z_1c +- i z_1s| / 2`` of the regressive and progressive parts
  of the hub whirl. An isotropic hub whirls circularly and each blade sees one
  frequency; an anisotropic one (x only, or x and y different) elliptically,
  and the blade motion is quasi-periodic.
* Dissimilar blades or two blades: ``p`` is the periodic factor of the critical
  Floquet mode of the individual-blade equations, ``e^{-lambda t} Phi(t) v``.

**The approximation** (statistical linearisation on the torus): ``k_e``, ``c_e``
minimise the mean square of ``F(x, v) - k_e x - c_e v`` over the torus (uniform
in both angles, i.e. the long-time average of a quasi-periodic motion). Since
``<x v> = 0`` there::

    k_e = <F x> / <x^2>,      c_e = <F v> / <v^2>,

and for a velocity law, writing ``v = Re[Q(phi) e^{i theta}]``::

    c_e = sum_phi |Q|^2 c_DF(|Q|) / sum_phi |Q|^2

with the one-input describing function ``c_DF`` of the law itself
(``law.equivalent_damping``, :mod:`groundres.model.dampers`; closed forms, e.g. ``8 V / (3 pi)`` for
the quadratic damper, Eq. 24). This is exact in the energy the element
dissipates over the torus; it is the ordinary describing function when the
element sees one frequency (every fuselage element, and the paper's model
exactly: ``tests/nonlinear/test_equivalent.py``). Each frequency component of a
two-frequency input would in truth see its own gain (the dual-input describing
function); the error of using one gain is measured against time simulation
(``docs/nonlinear_elements.md``).

**The solutions.** Unknowns: the equivalent coefficients ``u`` (scaled by a
reference damping) and ``s = log r``, the scale of the mode (``r`` the RMS
displacement of the element group that moves most in it, so that one element
needs no inner iteration); equations ``c_e - c_eq,e(r p) = 0`` per
element group and ``Re lambda = 0``. At one speed every solution is found by a
scan in ``r`` (log grid of 40 points; an SI model up to 1 m RMS of fuselage motion or 1
rad of lag, :func:`_scan_bounds`) on every oscillatory mode, the element coefficients
solved self-consistently (Newton) at each ``r`` and the mode followed by its
shape; each sign change of ``Re lambda`` is refined by Newton on the whole
system, and an extremum of ``Re lambda`` short of zero is scanned again at a quarter of
the step (a fold pair of cycles closer than one step lies beyond such an extremum).
Branches are continued in speed by pseudo-arclength through folds in
:mod:`groundres.nonlinear.equivalent_continuation`. Stability is Loeb's criterion as in
:mod:`groundres.nonlinear.polynomial`: growing the amplitude at fixed mode shape
must make the mode decay (``d Re lambda / d r < 0``), and every other root of
the equivalent model must be stable.

**Where.** This module: the scan and the solve. The equivalent model, its element
groups and phasors: :mod:`~groundres.nonlinear.equivalent_model` (Floquet form:
:mod:`~groundres.nonlinear.equivalent_floquet`); following a mode and the cycle with
its stability from a solution: :mod:`~groundres.nonlinear.equivalent_track`; the
result types: :mod:`~groundres.nonlinear.equivalent_results`. Their public names are
importable from here too.
"""

from __future__ import annotations

import math

import numpy as np

from ..numerics.newton import fd_jacobian, newton
from ..status import Status
from ..validation import check_int, check_real, check_speeds
from .equivalent_model import EquivalentModel
from ..numerics.threads import single_blas_thread
from .equivalent_results import EquivalentCycles, EquivalentResponse
from .equivalent_track import ModeTrack, cycle_from_point, mac

__all__ = ["equivalent_cycles", "equivalent_response"]


# -- all cycles at one speed ----------------------------------------------------------------

def _start_modes(em: EquivalentModel, omega):
    """Oscillatory eigenpairs of the model at rest (Im > 0), as tracking seeds."""
    u0 = em.at_rest()
    lam, vec = em.eigen(omega, u0)
    seeds = []
    for j in range(lam.size):
        if em.multiblade and lam[j].imag <= 1e-9 * em.reference_frequency:
            continue
        seeds.append((lam[j], vec[:, j]))
    if not em.multiblade:            # Floquet: the least stable mode of each conjugate pair
        seeds.sort(key=lambda p: -p[0].real)
        picked = []
        for lam_j, v in seeds:
            if any(abs(lam_j.real - q[0].real) < 1e-9 * em.reference_frequency and
                   (mac(v, np.conj(q[1])) > 0.99 or abs(lam_j - q[0]) < 1e-9 * abs(q[0]))
                   for q in picked):
                continue                # a conjugate, or a repeated multiplier's twin
            picked.append((lam_j, v))
        seeds = picked[:3]
    return u0, seeds


def _scan_bounds(em: EquivalentModel, omega):
    """``log r`` range of the scan's grid, and where the scan stops on it: mode scales from
    negligible to saturating elements. SI: the grid spans 1e-8 to 10 m (rad), the scan
    stops at 1 m RMS of fuselage motion or 1 rad RMS of lag (57 deg; the blade stops are
    at 10-15 deg, and the linear blade kinematics of the equations end well before), where
    each point costs most (the mode near overdamped, its tracking halving its steps). A
    group on a modal fuselage coordinate (whose unit is the modes' own normalisation) is
    scanned to 10."""
    if em.model.units == "scaled":
        return math.log(1e-8), math.log(1e3), math.log(1e3)
    physical = set(em.model.fuselage.names) <= {"x", "y", "roll", "pitch"}
    stop = 0.0 if all(g.vector is None or physical for g in em.groups) else math.log(10.0)
    return math.log(1e-8), math.log(10.0), stop


#: fewest and most points of the amplitude scan: its log grid spans 9 to 11 decades of r
#: (:func:`_scan_bounds`), so fewer than 10 points step by more than a decade, past the
#: cycles (hammond1974_hydraulic at 27 rad/s: none found below 4 points, "the motion grows")
MIN_SCAN, MAX_SCAN = 10, 100_000


@single_blas_thread
def equivalent_cycles(model, speed: float, *, n_scan: int = 40) -> EquivalentCycles:
    """Every limit cycle of the equivalent linearisation at rotor speed ``speed``.

    Parameters
    ----------
    model : GroundModel or PaperForm
        With one or more nonlinear elements.
    speed : float
        Rotor speed (rad/s for an SI model; omega~ for a scaled one).
    n_scan : int
        Points of the log-scale scan of the mode amplitude (module docstring), at least
        :data:`MIN_SCAN`.
    """
    em = model if isinstance(model, EquivalentModel) else EquivalentModel(model)
    w = check_real("speed", speed, 0.0, low_open=True)
    return _cycles_at(em, w, check_int("n_scan", n_scan, MIN_SCAN, MAX_SCAN))


def _cycles_at(em, w, n_scan):
    lo, hi, stop = _scan_bounds(em, w)
    grid = np.linspace(lo, hi, n_scan)
    grid = grid[grid <= stop + 1e-12]
    u0, seeds = _start_modes(em, w)
    found, messages, near = [], [], []
    for lam0, vec0 in seeds:
        group = em.reference_group(w, lam0, vec0)
        if group is None:               # no element moves in this mode: nothing changes
            continue
        for points in _scanned(em, ModeTrack(em, vec0, lam0, group), u0, grid, w):
            _roots(em, points, w, group, found)
            for a, b, c in zip(points, points[1:], points[2:]):
                if (b[2] - a[2]) * (c[2] - b[2]) < 0 < a[2] * b[2] and b[2] * c[2] > 0 and \
                        abs(b[2]) < 2.0 * max(abs(b[2] - a[2]), abs(c[2] - b[2])):
                    # an extremum of Re lambda short of zero by less than twice its change
                    # over a step: a fold pair closer than a grid step may lie beyond it
                    # (the peak between samples exceeds the sampled one by about the change
                    # over a step); scanned again at a quarter of the step
                    track = ModeTrack(em, a[3], a[4], group)
                    before, fine_points = len(found), []
                    for fine in _scanned(em, track, a[1], np.linspace(a[0], c[0], 9), w):
                        _roots(em, fine, w, group, found)
                        fine_points += fine
                    if len(found) == before and fine_points:      # a near miss
                        p = min(fine_points, key=lambda q: abs(q[2]))
                        near.append(cycle_from_point(em, ModeTrack(em, p[3], p[4], group),
                                                     p[1], p[0], w, Status.FAILED))
    cycles = _unique(found)
    cycles.sort(key=lambda c: c.scale)
    return EquivalentCycles(model=em.model, speed=w, cycles=tuple(cycles),
                            messages=tuple(messages), near_misses=tuple(near))


def _scanned(em, track, u0, grid, w):
    """The scan points of :func:`_scan` as lists of consecutive points (a point the mode
    could not be followed to starts a new list)."""
    chains = []
    for a, b in _scan(em, track, u0, grid, w):
        if chains and chains[-1][-1] is a:
            chains[-1].append(b)
        else:
            chains.append([a, b])
    return chains


def _roots(em, points, w, group, found):
    """Refine every sign change of ``Re lambda`` between consecutive scan points."""
    for a, b in zip(points, points[1:]):
        if a[2] * b[2] < 0:
            sol = _refine(em, a, b, w, group)
            if sol is not None:
                found.append(sol)


def _scan(em, track, u0, grid, w, min_mac: float = 0.9, max_jump: float = 0.25,
          max_halvings: int = 4):
    """Consecutive scan points ``(s, u, Re lambda, vector, lambda)`` along ``grid``.

    A step whose mode shape turns too much (MAC below ``min_mac``: modes close to
    each other) or whose eigenvalue moves by more than ``max_jump`` of its modulus (two
    modes of similar shape) is halved, so the track does not jump to a neighbouring mode; a
    mode whose eigenvalue does not move (untouched by the elements, possibly
    repeated, so that its shape is arbitrary) is not held back.
    """
    n = track.ref.size // 2 if em.multiblade else track.ref.size
    u, prev, before = np.asarray(u0, float), None, None
    for s_target in grid:
        s_from = prev[0] if prev is not None else s_target
        step = s_target - s_from
        s = s_target
        halvings = 0
        while True:
            saved = (track.ref.copy(), track.lam)
            u_new, ok = _inner(em, track, _predict(before, prev, u, s), s, w)
            if ok:
                lam, vec, j = track.mode(w, u_new)
                jump = abs(lam[j] - prev[4]) if prev is not None else 0.0
                if prev is None or halvings >= max_halvings or \
                        jump <= 1e-6 * abs(prev[4]) or \
                        (mac(prev[3][:n], vec[:n, j]) >= min_mac and
                         jump <= max_jump * abs(prev[4])):
                    point = (s, u_new.copy(), lam[j].real, vec[:, j].copy(), lam[j])
                    if abs(lam[j].imag) < 1e-3 * abs(lam[j]):
                        return              # overdamped: no oscillation, no cycle beyond
                    if prev is not None:
                        yield prev, point
                    before, prev, u = prev, point, u_new
                    if s >= s_target:
                        break
                    if halvings:                # the shape turns less: lengthen again
                        halvings -= 1
                        step *= 2.0
                    s = min(s + step, s_target)
                    continue
            track.ref, track.lam = saved
            if prev is None or halvings >= max_halvings:
                prev = None if not ok else prev
                break
            halvings += 1
            step *= 0.5
            s = prev[0] + step


def _predict(before, prev, u, s):
    """Start for the coefficients at scale ``s``: extrapolated from the last two scan
    points (in log for positive coefficients, a power law in the scale)."""
    if before is None or prev is None or prev[0] == before[0]:
        return u
    t = (s - prev[0]) / (prev[0] - before[0])
    u1, u2 = before[1], prev[1]
    if np.all(u1 > 0) and np.all(u2 > 0):
        return np.exp(np.log(u2) + t * (np.log(u2) - np.log(u1)))
    return u2 + t * (u2 - u1)


#: |Re lambda| / |lambda| below which a scan point is near a band edge (:func:`_inner`):
#: a hundred times what a coefficient change within the scan's tolerance moves it by
_EDGE = 1e-2


def _inner(em, track, u, s, w):
    """Coefficients consistent with scale ``exp(s)`` on the tracked mode."""
    r = math.exp(s)

    def fun(x):
        if not np.all(np.isfinite(x)):
            return np.full(x.size, np.nan)
        lam, vec, j = track.mode(w, x)
        if not np.isfinite(lam[j]):
            return np.full(x.size, np.nan)
        ph, _, _ = track.phasors(w, lam[j], vec[:, j])
        return x - em.coefficients_at(r, ph)

    x = np.asarray(u, float)
    f = fun(x)
    tol = 1e-4                      # the scan brackets only; _refine polishes the roots
    if np.max(np.abs(f)) <= tol * (1.0 + np.max(np.abs(x))):
        # near a band edge (Re lambda small against |lambda|) the fixed-point step, untested
        # (exact for one element): a change below the tolerance still moves Re lambda by
        # more than the growth rate there (hammond1974_hydraulic 3e-3 rad/s above its Hopf
        # point: the coefficients stayed at rest's, Re lambda at 3.1e-4 1/s over the whole
        # scan, the 0.6 um cycle missed); elsewhere such a change (~1e-4 |lambda|) cannot
        # turn Re lambda's sign, and the point keeps the mode already solved for
        near_edge = abs(track.lam.real) < _EDGE * abs(track.lam)
        return (x - f if near_edge else x), True
    for _ in range(12):             # fixed point: one step when the scale element is alone
        if not np.all(np.isfinite(f)):
            break
        x_new = x - f
        f_new = fun(x_new)
        if np.max(np.abs(f_new)) <= tol * (1.0 + np.max(np.abs(x_new))):
            return x_new, True
        if np.max(np.abs(f_new)) > 0.25 * np.max(np.abs(f)):
            if np.max(np.abs(f_new)) < np.max(np.abs(f)):
                x, f = x_new, f_new
            break                   # contracting slowly or not at all: Newton
        x, f = x_new, f_new
    # Newton with forward differences: n + 1 evaluations a Jacobian instead of 2 n (each one
    # a Floquet solve in that form); their O(h) error only slows the last digits of a
    # bracket (a chord Newton on an earlier point's Jacobian, tried first here before,
    # failed on most points where the fixed point does: 0.35 -> 0.23 s a speed without it)
    res = newton(fun, x, fd_jacobian(fun, 1e-7, central=False), xtol=1e-10,
                 ftol=tol * (1.0 + np.max(np.abs(x))), maxiter=6, broyden=True)
    return (res.x, True) if res.success else (u, False)


def _refine(em, a, b, w, group):
    """Newton on the whole system from the bracket ``a``-``b`` of the scan: started where
    ``Re lambda`` interpolates to zero, then (if it lands outside the bracket, on a
    neighbouring root) from the bracket's middle and its quarters; a root outside is kept
    only if no start finds one inside."""
    lo, hi = sorted((a[0], b[0]))
    outside = None
    for t in (a[2] / (a[2] - b[2]), 0.5, 0.25, 0.75):
        sol = _refined(em, a, b, w, group, t)
        if sol is None:
            continue
        if lo - 0.01 * (hi - lo) <= sol[1] <= hi + 0.01 * (hi - lo):
            return sol[0]
        if outside is None and lo - 1.0 <= sol[1] <= hi + 1.0:
            outside = sol[0]
    return outside


def _refined(em, a, b, w, group, t):
    """One Newton solve from the point a fraction ``t`` along the bracket: the cycle and
    its log scale, or None."""
    sa, ua, _, va, la = a
    sb, ub, _, vb, lb = b
    s0 = sa + t * (sb - sa)
    u0 = ua + t * (ub - ua)
    track = ModeTrack(em, va if t < 0.5 else vb, la if t < 0.5 else lb, group)

    def fun(x):
        return track.residual(x[:-1], x[-1], w)

    res = newton(fun, np.concatenate([u0, [s0]]), None, xtol=1e-13, maxiter=40,
                 line_search=True)
    status = res.status
    if not res.success:             # round-off floor below the step tolerance: accept
        if not (np.all(np.isfinite(res.x)) and np.max(np.abs(fun(res.x))) < 1e-10):
            return None
        # the equations hold to 1e-10: converged on the residual (the step tolerance,
        # 1e-13, is below what round-off lets the steps reach); 'stalled' here made
        # limit_cycles FAILED with no message beside a cycle within 0.2 % of harmonic
        # balance (hammond1974_hydraulic at 250 and 310 rpm)
        status = Status.CONVERGED
    u, s = res.x[:-1], res.x[-1]
    return cycle_from_point(em, track, u, s, w, status), float(s)


def _unique(found):
    out = []
    for c in found:
        if any(abs(math.log(c.scale / d.scale)) < 1e-6 and
               abs(c.frequency - d.frequency) < 1e-6 * (1 + abs(d.frequency)) for d in out):
            continue
        out.append(c)
    return out


def equivalent_response(model, speeds, *, n_scan: int = 40) -> EquivalentResponse:
    """:func:`equivalent_cycles` at every speed of ``speeds``."""
    em = model if isinstance(model, EquivalentModel) else EquivalentModel(model)
    w = check_speeds("speeds", speeds)
    n_scan = check_int("n_scan", n_scan, MIN_SCAN, MAX_SCAN)
    return EquivalentResponse(model=em.model, speeds=w,
                              at_speed=tuple(_cycles_at(em, float(x), n_scan) for x in w))
