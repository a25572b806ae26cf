"""Rotor spin-up and run-down through the unstable band: the motion along a speed ramp.

The names live by question, re-exported here:

* :mod:`~groundres.timedomain.ramp`: the run and its result (:class:`SpinUp`,
  :func:`spinup`);
* :mod:`~groundres.timedomain.speed_profile`: the speed along it
  (:func:`speed_history`);
* :mod:`~groundres.timedomain.envelope`: the envelope's jumps and linear changes
  (:class:`EnvelopeJump`, :func:`envelope_jumps`);
* :mod:`~groundres.timedomain.final_state`: how the run ends
  (:data:`FINAL_STATES`: ``rest``, ``limit_cycle``, ``growing``);
* :mod:`~groundres.timedomain.end_cycle`: the fixed-speed cycle it ends on
  (:class:`FinalCycle`, :func:`final_cycle`);
* :mod:`~groundres.timedomain.passage`: the passage studies (:func:`passage_study`,
  :func:`rate_for_peak`, :func:`jump_comparison`).
"""

from __future__ import annotations

from .end_cycle import FinalCycle, final_cycle
from .envelope import EnvelopeJump, envelope_jumps
from .final_state import FINAL_STATES
from .passage import (JumpComparison, JumpPair, PassageStudy, RateBound, jump_comparison,
                      passage_study, rate_for_peak)
from .ramp import SpinUp, spinup
from .speed_profile import speed_history

__all__ = ["SpinUp", "EnvelopeJump", "FinalCycle", "final_cycle", "spinup", "envelope_jumps",
           "speed_history",
           "FINAL_STATES", "PassageStudy", "passage_study", "RateBound", "rate_for_peak",
           "JumpPair", "JumpComparison", "jump_comparison"]
