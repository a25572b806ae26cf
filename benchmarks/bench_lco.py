"""Benchmark: the whole Fig. 12 diagram, every limit cycle at every speed.

Ours: :func:`groundres.nonlinear.polynomial.polynomial_response` (the paper's fast path:
the degree-5 polynomial in a^2, stacked companion matrices, polished roots, quasi-linear
stability) for nb~ in {0.2, 0.1, 0.04, 0.037, 0.036} on 2,000 speeds in [0.5, 8].

Baseline, in the same process: what a user would write from the paper, scipy
``fsolve`` on f1 = f2 = 0 from a grid of starts at each speed, converged
roots deduplicated. Its residual is a lean closed form of the determinant of
Eqs. (22), (23), (27) (about 2 us a call, checked against
``groundres.nonlinear.residual.lco_residual``), so the baseline is not slowed by our API. The baseline is run on
every ``--stride``-th speed and its time scaled to all speeds (its cost per
speed is uniform); ``--stride 1`` runs it in full. It is then checked against
the enumeration on the same speeds: how many cycles it missed.

Run: ``python benchmarks/bench_lco.py [--stride 20] [--starts 4]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.optimize import fsolve

from groundres import example
from groundres.nonlinear.polynomial import polynomial_response
from groundres.nonlinear.residual import lco_residual, residual_scale

NB = (0.2, 0.1, 0.04, 0.037, 0.036)


def ours(models, speeds, repeat=7):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = [polynomial_response(m, speeds) for m in models]
        best = min(best, time.perf_counter() - t0)
    return best, out


def user_residual(model, w):
    """f1, f2 as a user transcribes them: Delta(i a) with c = 2 n0 + 8 a X/(3 pi)."""
    eps, nb, n0 = model.epsilon, model.nb, model.n0
    ws2 = w * w * (model.nu0 ** 2 - 1.0) + model.pb0 ** 2

    def f(z):
        x, a = z
        s = 1j * a
        c = 2 * n0 + 8 * a * abs(x) / (3 * np.pi)
        d = s * s + 2 * nb * s + ws2
        g = 2 * w * (s + nb)
        delta = (s * s + c * s + 1) * (d * d + g * g) - eps * s ** 4 * d
        return [delta.real, delta.imag]
    return f


def _fsolve_all(model, w, starts):
    found = []
    fun = user_residual(model, w)
    for x0, a0 in starts(w):
        sol, info, ier, _ = fsolve(fun, [x0, a0], full_output=True, xtol=1e-12)
        x, a = sol
        if ier != 1 or x <= 1e-9 or a <= 0:
            continue
        if np.hypot(*info["fvec"]) > 1e-9 * residual_scale(model, w, x, a):
            continue
        if not any(abs(a - fa) < 1e-7 * a and abs(x - fx) < 1e-6 * x for fx, fa in found):
            found.append((x, a))
    return found


def baseline(models, speeds, n_starts):
    def starts(w):
        xs = np.geomspace(0.01, 30.0, n_starts)
        as_ = np.linspace(0.3, 0.75 * w + 0.5, n_starts)
        return [(x, a) for x in xs for a in as_]

    t0 = time.perf_counter()
    out = [[_fsolve_all(m, w, starts) for w in speeds] for m in models]
    return time.perf_counter() - t0, out


def missed(reference, found, stride):
    total = lost = 0
    speeds_with_loss = 0
    for resp, per_speed in zip(reference, found):
        for j, sols in enumerate(per_speed):
            i = j * stride
            sel = resp.speed_index == i
            ref = list(zip(resp.amplitude[sel], resp.frequency[sel]))
            total += len(ref)
            miss = sum(not any(abs(a - fa) < 1e-6 * a and abs(x - fx) < 1e-5 * x
                               for fx, fa in sols) for x, a in ref)
            lost += miss
            speeds_with_loss += miss > 0
    return total, lost, speeds_with_loss


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--stride", type=int, default=20, help="baseline on every k-th speed")
    p.add_argument("--starts", type=int, default=4, help="starts per axis (grid k x k)")
    p.add_argument("--count", type=int, default=2000, help="number of speeds")
    args = p.parse_args()
    base = example("tongue1984").paper
    models = [base.with_(nb=nb) for nb in NB]
    speeds = np.linspace(0.5, 8.0, args.count)
    polynomial_response(models[0], speeds[:10])                       # warm-up (imports)
    check = user_residual(models[2], 3.0)([0.7, 2.1])
    assert np.allclose(check, lco_residual(models[2], 3.0, 0.7, 2.1), rtol=1e-13)
    t_ours, ref = ours(models, speeds)
    n_cycles = sum(r.omega.size for r in ref)
    print(f"model: tongue1984 {base.to_dict()} with nb~ in {NB}")
    print(f"ours     : {t_ours * 1e3:8.1f} ms for {len(NB)} x {speeds.size} speeds, "
          f"{n_cycles} limit cycles (best of 7)")
    sub = speeds[::args.stride]
    t_base, found = baseline(models, sub, args.starts)
    scaled = t_base * speeds.size / sub.size
    total, lost, bad_speeds = missed(ref, found, args.stride)
    print(f"baseline : {t_base:8.2f} s for {len(NB)} x {sub.size} speeds "
          f"({args.starts}x{args.starts} fsolve starts each); scaled to {speeds.size} "
          f"speeds: {scaled:.1f} s")
    print(f"ratio    : {scaled / t_ours:8.0f}x  (baseline time / ours, same speeds)")
    print(f"baseline found all branches: {'yes' if lost == 0 else 'no'} "
          f"({total - lost}/{total} cycles found; missed {lost} at {bad_speeds} speeds)")
    print(f"target <= 0.2 s for the diagram: {'met' if t_ours <= 0.2 else 'NOT met'}")


if __name__ == "__main__":
    main()
