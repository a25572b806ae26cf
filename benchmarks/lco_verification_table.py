"""Verification numbers of docs/describing_function.md (regenerate: run this script).

Prints, for the describing functions and the limit-cycle enumeration:
numeric vs closed-form c_eq (the quadrature of the base class ``DamperLaw`` against each
law's own ``equivalent_damping``; worst relative error over a grid of parameters),
frequencies vs a 40-digit mpmath solve, residuals f1, f2 of every cycle,
Newton-from-a-grid solutions not in the enumeration, the quasi-linear growth
slope vs a finite difference of state-matrix eigenvalues, and the tongue1984
triple-valued region with its stability labels.

Run: ``python benchmarks/lco_verification_table.py``.
"""

from __future__ import annotations

import mpmath as mp
import numpy as np

from groundres import Coulomb, DamperLaw, Linear, PaperForm, PowerLaw, Quadratic, ReliefValve, example
from groundres.model.multiblade import state_matrix
from groundres.nonlinear.polynomial import polynomial_cycles, polynomial_response
from groundres.nonlinear.residual import lco_residual, newton_lco, residual_scale

SETS = [dict(epsilon=0.2, nu0=0.3, n0=0.02, nb=0.04),
        dict(epsilon=0.1, nu0=0.2, n0=0.02, nb=0.1),
        dict(epsilon=0.3, nu0=0.5, n0=0.0, nb=0.02),
        dict(epsilon=0.15, nu0=0.4, n0=0.05, nb=0.01, pb0=0.3)]


def describing_errors():
    v = np.geomspace(1e-3, 1e3, 61)
    laws = ([Linear(c) for c in (0.1, 3.0)] + [Quadratic(g) for g in (0.2, 5.0)]
            + [Coulomb(f) for f in (0.1, 2.0)]
            + [PowerLaw(1.0, p) for p in (0.3, 0.5, 1.5, 2.5, 3.7)]
            + [ReliefValve(c1, vr, c2) for c1, vr, c2 in ((1, 0.5, 0.1), (0.2, 3, 2.0))])
    rows = {}
    for law in laws:
        numeric = DamperLaw.equivalent_damping(law, v)      # the quadrature at its kinks
        err = np.max(np.abs(numeric / law.equivalent_damping(v) - 1))
        rows[type(law).__name__] = max(rows.get(type(law).__name__, 0.0), float(err))
    return rows


def _mp_parts(model, w, x):
    s = 1j * x
    eps, nb, ww = mp.mpf(model.epsilon), mp.mpf(model.nb), mp.mpf(w)
    ws2 = mp.mpf(model.pb0) ** 2 + ww ** 2 * (mp.mpf(model.nu0) ** 2 - 1)
    lag = s ** 2 + 2 * nb * s + ws2

    def det(c):
        return mp.det(mp.matrix([[s ** 2 + c * s + 1, -s ** 2, 0],
                                 [-eps * s ** 2, lag, -2 * ww * (s + nb)],
                                 [0, 2 * ww * (s + nb), lag]]))
    r0 = det(0)
    return r0, det(1) - r0


def _mp_h(model, w, x):
    r0, r1 = _mp_parts(model, w, x)
    return mp.im(r0 * mp.conj(r1)) / x


def _mp_amplitude(model, w, a):
    r0, r1 = _mp_parts(model, w, a)
    c = -mp.re(r0 / r1)
    return 3 * mp.pi * (c - 2 * mp.mpf(model.n0)) / (8 * a)


def enumeration_checks():
    mp.mp.dps = 40
    worst_freq = worst_res = worst_amp = 0.0
    n = 0
    for params in SETS:
        model = PaperForm(**params)
        r = polynomial_response(model, np.linspace(0.5, 8.0, 31))
        for w, x, a in zip(r.omega, r.amplitude, r.frequency):
            exact = mp.findroot(lambda z: _mp_h(model, w, z), mp.mpf(a))
            worst_freq = max(worst_freq, abs(float((exact - a) / exact)))
            amp = _mp_amplitude(model, w, exact)
            worst_amp = max(worst_amp, abs(float((amp - x) / amp)))
            res = np.hypot(*lco_residual(model, w, x, a)) / residual_scale(model, w, x, a)
            worst_res = max(worst_res, float(res))
            n += 1
    return n, worst_freq, worst_amp, worst_res


def newton_grid():
    solves = converged = missing = 0
    for params in SETS:
        model = PaperForm(**params)
        for w in (0.9, 1.6, 2.5, 4.0, 6.0):
            known = polynomial_cycles(model, w)
            for x0 in np.geomspace(0.005, 20.0, 8):
                for a0 in np.linspace(0.3, 0.9 * w + 1.0, 8):
                    res = newton_lco(model, w, x0, a0)
                    solves += 1
                    if res.success:
                        converged += 1
                        missing += not any(abs(c.frequency / res.frequency - 1) < 1e-8
                                           for c in known)
    return solves, converged, missing


def slope_check():
    worst = 0.0
    for params in SETS[:3]:
        model = PaperForm(**params)
        r = polynomial_response(model, np.linspace(0.6, 6.0, 12))
        for w, a, x, slope in zip(r.omega, r.frequency, r.amplitude, r.growth_slope):
            def crit(xx):
                lam = np.linalg.eigvals(state_matrix(
                    model, w, 2 * model.n0 + float(model.damper.equivalent_damping(a * xx))))
                return lam[np.argmin(np.abs(lam - 1j * a))].real
            dx = 1e-5 * x
            fd = (crit(x + dx) - crit(x - dx)) / (2 * dx)
            worst = max(worst, abs(slope - fd) / max(abs(fd), 1e-12))
    return worst


def triple_region():
    model = example("tongue1984").paper.with_(nb=0.04)
    r = polynomial_response(model, np.linspace(1.63, 1.65, 2001))
    idx = np.nonzero(r.count == 3)[0]
    if idx.size == 0:
        return None
    mid = r.at(idx[idx.size // 2])
    return (float(r.speeds[idx[0]]), float(r.speeds[idx[-1]]),
            [(round(c.amplitude, 5), round(c.frequency, 5), c.stable) for c in mid])


def main():
    print("numeric vs closed-form c_eq, worst relative error on V in [1e-3, 1e3]:")
    for name, err in describing_errors().items():
        print(f"  {name:12s} {err:.1e}")
    n, freq, amp, res = enumeration_checks()
    print(f"enumeration, {n} cycles on 4 parameter sets x 31 speeds:")
    print(f"  worst relative frequency error vs 40-digit mpmath: {freq:.1e}")
    print(f"  worst relative amplitude error vs mpmath:          {amp:.1e}")
    print(f"  worst residual |f1 + i f2| / residual_scale:          {res:.1e}")
    solves, conv, miss = newton_grid()
    print(f"Newton from an 8x8 grid of starts: {solves} solves, {conv} converged, "
          f"{miss} not in the enumeration")
    print(f"growth slope vs finite-difference eigenvalue: worst relative diff {slope_check():.1e}")
    tri = triple_region()
    print("tongue1984 nb=0.04 triple-valued region:",
          "none" if tri is None else f"omega~ {tri[0]:.5f} to {tri[1]:.5f}; (X~, a~, stable) "
                                     f"at its middle: {tri[2]}")


if __name__ == "__main__":
    main()
