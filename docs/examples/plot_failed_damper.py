"""
A failed lag damper on Hammond's helicopter
===========================================

With all four lag dampers working, Hammond's helicopter is stable at every
rotor speed. :func:`groundres.linear.design.failed_damper_study` degrades one
blade's damper in turn to a fraction of its value (the others intact) and finds
the unstable rotor-speed bands by Floquet theory: with dissimilar blades the
multiblade equations are periodic. Identical blades give the same bands for
every blade, so only blade 1 is computed.
"""

import groundres as gr
from groundres.linear.design import failed_damper_study
from groundres.model.units import rad_s_to_rpm

model = gr.example("hammond1974")          # speeds in rad/s (an SI model)
study = failed_damper_study(model, *model.speed_range)

print(f"rotor speeds {rad_s_to_rpm(model.speed_range[0]):.0f}-"
      f"{rad_s_to_rpm(model.speed_range[1]):.0f} rpm")
print(f"{'blade':>5}  {'damper':>6}  {'unstable bands, rpm':<24}  {'peak growth, 1/s':>16}")
for case in study.cases:
    bands = ", ".join(f"{rad_s_to_rpm(b.low):.0f}-{rad_s_to_rpm(b.high):.0f}"
                      for b in case["bands"].bands) or "none"
    growth = f"{case['peak_growth']:.4f}" if bands != "none" else "stable"
    print(f"{case['blade']:>5}  {case['fraction']:>6.0%}  {bands:<24}  {growth:>16}")

worst = study.worst
print(f"worst: blade {worst['blade']} at {worst['fraction']:.0%} of its damper")
