"""Interval coverage of ``groundres identify`` over many noise seeds (docs/identification.md).

Records of Hammond's helicopter (linear gear) at 250 rpm made from the linear model's
state matrix (their poles are its eigenvalues exactly), 10 s at 100 Hz, 20 dB noise in
every channel; for each seed the regressive lag mode (and the others found) is compared
with the truth. Prints, per channel set: the largest and the RMS relative error of the
damping ratio and frequency, and the share of records whose 95 % intervals cover the
truth (binomial standard error sqrt(0.95 * 0.05 / n), 1.5 % for 200 records).

    PYTHONPATH=src python benchmarks/identify_coverage.py [SEEDS] [--moving-block] [--all-modes]
        [--mode W] [--set hub|blades|all] [--first SEED] [--failed RPM]

``--moving-block`` runs the hub record only, with the moving-block analysis (100
bootstrap repeats) and its coverage and agreement with the least-squares estimate.
``--all-modes``: every true mode against the identified mode nearest to it, per channel
set: how often its damping-ratio and frequency intervals both cover the truth, and the
median relative damping error (a mode a channel set cannot see, such as the collective
and differential lag modes in hub records, is matched to a neighbour: ignore its row).
``--mode W``: the true mode nearest W rad/s instead of the regressive lag mode (36.21:
the progressive lag mode); ``--set``: one channel set; ``--first``: the first seed
(default 1000). ``--failed RPM``: records of Hammond's helicopter with blade 1's damper
failed (linear gear, 15 s, 20 dB, individual-blade simulation, seeds from 0) at RPM: the
regressive lag exponent's decay rate (the monodromy's) against every mode within 30 % of
it, its form (Floquet or constant-coefficient) and coverage.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from groundres.identify.analysis import identify_modes
from groundres.identify.model_link import model_with
from groundres.identify.records import Record, add_noise
from groundres.linear.modes import state_matrix_of
from groundres.model.multiblade import inverse_coleman

SPEED = 250.0 * np.pi / 30.0
SETS = {"hub and blades": None, "hub x, y": ("x", "y"),
        "blade lag angles": ("lag1", "lag2", "lag3", "lag4")}


def linear_record(example, speed, seed, duration=10.0, rate=100.0, snr_db=20.0,
                  channels=None):
    g = example
    m, n = g.n_body, g.n_blades
    a = state_matrix_of(*g.multiblade_mck(speed))
    lam, vec = np.linalg.eig(a)
    y0 = np.zeros(a.shape[0])
    names = g.coordinate_names
    for k, v in {"x": 0.05, "y": 0.03, "lag 1c": 0.02, "lag 0": 0.01, "lag d": -0.01}.items():
        y0[names.index(k)] = v
    c = np.linalg.solve(vec, y0)
    t = np.arange(0.0, duration, 1.0 / rate)
    q = np.real((vec[None, :m + n, :] * (c * np.exp(np.outer(t, lam)))[:, None, :]).sum(2))
    blades = np.einsum("tkc,tc->tk", inverse_coleman(n, speed * t).matrix, q[:, m:])
    chans = {name: q[:, j] for j, name in enumerate(g.fuselage.names)}
    chans |= {f"lag{k + 1}": blades[:, k] for k in range(n)}
    if channels:
        chans = {k: v for k, v in chans.items() if k in channels}
    rec = Record(time=t, channels=chans, source=f"seed {seed}", azimuth=speed * t,
                 rpm=np.full(t.size, speed * 30 / np.pi))
    return add_noise(rec, snr_db, seed=seed), np.sort_complex(lam[lam.imag > 0])


def main(seeds: int, moving_block: bool, mode: float | None = None, only: str | None = None,
         first: int = 1000) -> None:
    ex = model_with("hammond1974", {"hydraulic_coefficient_N_s2_per_m2": 0.0})
    sets = {"hub x, y": SETS["hub x, y"]} if moving_block else SETS
    if only is not None:
        sets = {k: v for k, v in SETS.items() if k.startswith({"hub": "hub x", "blades":
                                                              "blade", "all": "hub and"}[only])}
    target = -0.33 + 18.54j if mode is None else 1j * mode
    for name, chans in sets.items():
        start = time.perf_counter()
        rows = []
        for seed in range(seeds):
            rec, poles = linear_record(ex, SPEED, first + seed, channels=chans)
            truth = poles[np.argmin(np.abs(poles - target))]
            ident = identify_modes(rec, n_boot=100 if moving_block else None, seed=seed)
            m = min(ident.modes, key=lambda m: abs(m.pole - truth))
            zeta = -truth.real / abs(truth)
            row = [(m.damping_ratio.value - zeta) / zeta,
                   (m.frequency.value - truth.imag) / truth.imag,
                   m.damping_ratio.covers(zeta), m.frequency.covers(truth.imag)]
            mb = m.moving_block
            if moving_block and mb is not None and mb.damping_ratio is not None:
                row += [(mb.damping_ratio.value - zeta) / zeta, mb.damping_ratio.covers(zeta),
                        mb.frequency.covers(truth.imag), bool(m.cross_check["consistent"])]
            rows.append(row)
        r = np.array([x[:4] for x in rows], dtype=float)
        print(f"{name:17s} n={seeds}: zeta err max {100 * np.abs(r[:, 0]).max():.2f} % "
              f"rms {100 * np.sqrt(np.mean(r[:, 0] ** 2)):.2f} %; freq err max "
              f"{100 * np.abs(r[:, 1]).max():.3f} % rms {100 * np.sqrt(np.mean(r[:, 1] ** 2)):.3f} %;"
              f" coverage zeta {100 * r[:, 2].mean():.1f} % freq {100 * r[:, 3].mean():.1f} % "
              f"({time.perf_counter() - start:.0f} s)")
        mbr = np.array([x[4:] for x in rows if len(x) > 4], dtype=float)
        if mbr.size:
            print(f"{'':17s} moving block (n={len(mbr)}): zeta err rms "
                  f"{100 * np.sqrt(np.mean(mbr[:, 0] ** 2)):.2f} %, coverage zeta "
                  f"{100 * mbr[:, 1].mean():.1f} % freq {100 * mbr[:, 2].mean():.1f} %, "
                  f"consistent with least squares {100 * mbr[:, 3].mean():.1f} %")


def all_modes(seeds: int) -> None:
    ex = model_with("hammond1974", {"hydraulic_coefficient_N_s2_per_m2": 0.0})
    for name, chans in SETS.items():
        start, stats = time.perf_counter(), {}
        for seed in range(seeds):
            rec, poles = linear_record(ex, SPEED, 1000 + seed, channels=chans)
            ident = identify_modes(rec, seed=seed)
            for p in np.unique(np.round(poles, 9)):
                if not ident.modes:
                    continue
                m = min(ident.modes, key=lambda m: abs(m.pole - p))
                z = -p.real / abs(p)
                row = stats.setdefault(round(p.imag, 2), [z, 0, 0, []])
                row[1] += 1
                row[2] += bool(m.damping_ratio.covers(z) and m.frequency.covers(p.imag))
                row[3].append(abs(m.damping_ratio.value - z) / z)
        print(f"{name} ({time.perf_counter() - start:.0f} s)")
        for f, (z, n, ok, err) in sorted(stats.items()):
            print(f"   mode {f:7.2f} rad/s, zeta {z:.3f}: intervals cover in {ok}/{n}; "
                  f"median |dzeta| {100 * np.median(err):.1f} %")


def failed(seeds: int, rpm: float) -> None:
    from groundres.identify.records import simulated_record
    from groundres.linear.floquet import monodromy

    model = model_with("hammond1974_failed", {"hydraulic_coefficient_N_s2_per_m2": 0.0,
                                              "hydraulic_coefficient_y_N_s2_per_m2": 0.0})
    w = rpm * np.pi / 30.0
    mu = np.linalg.eigvals(monodromy(model, w))
    top = mu[np.argmax(np.abs(mu))]
    decay = -np.log(abs(top)) / (2.0 * np.pi / w)
    z, floquet, start = [], 0, time.perf_counter()
    for seed in range(seeds):
        rec = simulated_record(model, w, init={"x": 0.05, "y": 0.03, "lag1": 2.0},
                               duration=15.0, noise_snr_db=20, seed=seed)
        for m in identify_modes(rec, n_boot=None).modes:
            if abs(m.decay_rate.value - decay) < 0.3 * abs(decay):
                z.append((m.decay_rate.value - decay) / m.decay_rate.std_error)
                floquet += m.method == "era+floquet_least_squares"
    z = np.array(z)
    print(f"failed damper at {rpm:g} rpm, {seeds} records ({time.perf_counter() - start:.0f} s): "
          f"monodromy decay {decay:.5f} 1/s; {z.size} modes within 30 % ({floquet} in Floquet "
          f"form): z mean {z.mean():.2f} sd {z.std():.2f}, intervals cover in "
          f"{int(np.sum(np.abs(z) < 1.96))} of {z.size}")


def _option(name, kind, default):
    if name not in sys.argv:
        return default
    return kind(sys.argv[sys.argv.index(name) + 1])


if __name__ == "__main__":
    valued = {"--mode", "--set", "--first", "--failed"}
    args = [a for i, a in enumerate(sys.argv[1:], 1)
            if not a.startswith("--") and sys.argv[i - 1] not in valued]
    if "--failed" in sys.argv:
        failed(int(args[0]) if args else 12, _option("--failed", float, 180.0))
    elif "--all-modes" in sys.argv:
        all_modes(int(args[0]) if args else 20)
    else:
        main(int(args[0]) if args else 200, "--moving-block" in sys.argv,
             _option("--mode", float, None), _option("--set", str, None),
             _option("--first", int, 1000))
