"""Where the equivalent-linearisation deficit of a failed lag damper comes from.

``hammond1974_failed`` (blade 1's damper at 0, quadratic gear dampers in x and y):
the EL amplitudes are 13-21 % below ``simulate``'s half peak-to-peak of the settled
window (docs/nonlinear_elements.md). This script splits that number, per speed:

* the measure: the simulated motion is modulated (quasi-periodic); its half
  peak-to-peak over the whole window also counts the slow wander of the cycle
  centre, while EL's amplitude is the largest excursion of one Floquet mode over
  the rotor period. Compared: the largest and the mean per-cycle amplitude
  (half the range within each cycle, ``numerics.spectra.cycles``);
* the gain (the simulations start on the EL cycle, as in ``compare``): the equivalent damping of each gear damper measured on the simulated
  motion, ``c = g <|v|^3> / <v^2>`` (energy balance), against EL's coefficient
  scaled to the simulated amplitude (a quadratic damper's gain is proportional
  to amplitude).

    python benchmarks/el_failed_breakdown.py
"""

from __future__ import annotations

import numpy as np

from groundres.io.reader import example
from groundres.numerics.spectra import cycles
from groundres.timedomain.compare import compare


def main(speeds=(230, 250, 270, 290, 310)) -> None:
    g = example("hammond1974_failed")
    heli = g.parameters
    nq = g.n_body + g.n_blades
    rows = [r for r in compare(g, np.asarray(speeds, float) * np.pi / 30.0, method="el").rows
            if r.cycle is None or r.cycle.stable]
    print("| rpm | y EL (mm) | y sim half p-p | err % | y sim largest cycle | err % | "
          "y sim mean cycle | err % | gear x c sim/EL | gear y c sim/EL |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for rpm, row in zip(speeds, rows):      # the simulation starts on the EL cycle
        el, sim = row.cycle, row.simulation
        if el is None or sim is None or not sim.window:
            print(f"| {rpm} | {row.verdict} |")
            continue
        win = slice(*sim.window)
        t, s = sim.t[win], sim.states[win]
        cyc = cycles(t, s[:, 1]).amplitude
        ratio = np.array(sim.hub_amplitudes) / np.array(el.hub_amplitudes)
        gains = []
        for k, coef in enumerate((heli.hydraulic_coefficient, heli.hydraulic_coefficient_y)):
            v = s[:, nq + k]
            c_sim = coef * np.mean(np.abs(v) ** 3) / np.mean(v * v)
            gains.append(c_sim / (el.details["coefficients"][k]["damping"] * ratio[k]))
        y_el = el.hub_amplitudes[1]

        def err(ref):
            return f"{100 * (y_el - ref) / ref:+.1f}"

        print(f"| {rpm} | {1e3 * y_el:.3g} | {1e3 * sim.hub_amplitudes[1]:.3g} | "
              f"{err(sim.hub_amplitudes[1])} | {1e3 * cyc.max():.3g} | {err(cyc.max())} | "
              f"{1e3 * cyc.mean():.3g} | {err(cyc.mean())} | {gains[0]:.3f} | {gains[1]:.3f} |")


if __name__ == "__main__":
    main()
