"""How much the motion departs from one harmonic: the data of Figs. 6 and A1 of Tongue (1984).

Oracles:
* Fig. 6 data: Eq. (26) settles exactly on the circle of its self-consistent radius A
  (1e-6); Eq. (25) in the worst case stays within 15 % of it but is visibly not a circle
  (the paper: "still quite good").
* Fig. A1 data: with the blade inertial nonlinearities (A2, kappa giving 0.3 rad of blade
  lag) the fundamental's frequency is the DF's to one FFT bin and its amplitude within 5 %,
  while the content below the fundamental exceeds that of the multiblade equations (which
  generate only odd harmonics) at least tenfold (the paper's Appendix statements).
"""

import numpy as np

from groundres.io.reader import example
from groundres.nonlinear.limit_cycles import limit_cycles
from groundres.timedomain.harmonics import forced_comparison, harmonic_content


def test_fig6_quasilinear_circle_and_nonlinear_close_to_it():
    fc = forced_comparison(b=1.0, wn=1.0, force=10.0, w=1.0)
    r_ql = np.hypot(fc.x_ql, fc.v_ql / fc.w) / fc.quasilinear_amplitude
    assert np.abs(r_ql - 1.0).max() < 1e-6          # Eq. (26) settles on radius A
    lo, hi = fc.radius_range
    assert 0.85 < lo < 0.97 and 1.03 < hi < 1.15     # "still quite good", but not a circle


def test_figA1_fundamental_unchanged_by_blade_nonlinearities():
    g = example("tongue1984")
    omega = 0.75 * g.speed_range[1]
    cyc = max(limit_cycles(g, omega).cycles, key=lambda c: c.amplitude)
    paper = g.paper
    # kappa such that the blade lag amplitude (2/n)|eta~|/kappa is 0.3 rad: the model's
    # lag amplitude scales as 1/kappa
    model = g.with_parameters(kappa=paper.kappa * cyc.lag_amplitude / 0.3)
    a2 = harmonic_content(model, omega, kinematics="second_order", settle=1500.0)
    mbc = harmonic_content(model, omega, kinematics="linear", settle=1500.0)
    assert a2.status.code == "periodic" and mbc.status.code == "periodic"
    bin_width = a2.frequency[1]
    for h in (a2, mbc):
        f, amp = h.peak
        assert abs(f - h.cycle_frequency) <= bin_width
        assert abs(amp - h.cycle_amplitude) < 0.05 * h.cycle_amplitude
    below = (a2.frequency > 0.1 * a2.cycle_frequency) & (a2.frequency < 0.8 * a2.cycle_frequency)
    assert a2.amplitude[below].max() > 10 * mbc.amplitude[below].max()
