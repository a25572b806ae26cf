"""Where does the response jump: at folds and band edges (Tongue 1984, Fig. 10), one rule for every method.

A jump happens where the state the machine is in ceases to exist as the rotor speed
moves: at a fold of a limit-cycle branch where stability changes (A, C of Fig. 10: the
response leaves the branch and lands on the nearest stable state at the same speed),
and at a subcritical band edge, where the zero solution loses stability with no small
stable cycle growing from it (the response jumps up from rest). The states at the
speed just past a fold are the stable limit cycles there, by the branches' own method
(:func:`~groundres.nonlinear.limit_cycles.limit_cycles`), and rest where the linear
model is stable (:func:`~groundres.linear.bands.growth_rate`); amplitudes are the first
fuselage coordinate's. ``tests/nonlinear/test_jumps.py`` checks the jumps against an
independent walk of the speed grid over the enumerated states.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..linear.bands import growth_rate, unstable_bands
from .limit_cycles import limit_cycles

__all__ = ["Jump", "find_jumps"]


@dataclass(frozen=True)
class Jump:
    """A jump of the response: off a fold (A or C) to the stable state beyond it (B or D),
    or up from rest at a band edge (``from_amplitude`` 0).

    ``to_frequency`` is NaN and ``to_amplitude`` 0 when the response lands on the
    (stable) zero solution; ``to_amplitude`` is inf when no stable state is known
    (the motion grows). ``direction`` says which way the speed must move. Speeds and
    frequencies in the model's unit, amplitudes of the first fuselage coordinate.
    """

    kind: str
    direction: str
    speed: float
    from_frequency: float
    from_amplitude: float
    to_frequency: float
    to_amplitude: float

    def to_dict(self) -> dict:
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                for k, v in ((k, getattr(self, k)) for k in self.__dataclass_fields__)}


def find_jumps(diagram) -> tuple:
    """Every jump of the response over a :class:`~groundres.nonlinear.branches.Branches`."""
    jumps = []
    for j in (j for b in diagram.branches for f in b.folds
              for j in [_fold_jump(diagram, b, f)] if j is not None):
        # a fold reached by two pieces of one branch (two seeds) is one jump
        if not any(k.kind == j.kind and k.direction == j.direction and
                   abs(k.speed - j.speed) <= 1e-6 * (1.0 + abs(j.speed)) for k in jumps):
            jumps.append(j)
    return tuple(jumps + _edge_jumps(diagram))


def _stable_states(diagram, w) -> list:
    """``(amplitude, frequency)`` of every stable state at speed ``w``, rest included: the
    paper's enumeration there (cheap, exact), or the stable crossings of the branches
    themselves (a method whose solve at one speed costs seconds), interpolated."""
    if diagram.method == "polynomial":
        found = limit_cycles(diagram.model, w, method=diagram.method)
        states = [(c.amplitude, c.frequency) for c in found.cycles if c.stable]
    else:
        states = _crossings(diagram, w)
    if growth_rate(diagram.model, w) < 0:
        states.append((0.0, math.nan))
    return states


def _crossings(diagram, w) -> list:
    out = []
    for b in diagram.branches:
        sp = b.speed
        for k in np.flatnonzero((sp[:-1] - w) * (sp[1:] - w) <= 0):
            if not (b.stable[k] and b.stable[k + 1]):
                continue
            t = 0.0 if sp[k + 1] == sp[k] else (w - sp[k]) / (sp[k + 1] - sp[k])
            out.append((float(b.amplitude[k] + t * (b.amplitude[k + 1] - b.amplitude[k])),
                        float(b.frequency[k] + t * (b.frequency[k + 1] - b.frequency[k]))))
    return out


def _fold_jump(diagram, branch, fold):
    m = branch.speed.size
    i_b, i_a = max(fold.index - 2, 0), min(fold.index + 2, m - 1)
    if branch.stable[i_b] == branch.stable[i_a]:
        # a continuation's points crowd at a fold, and the multipliers' verdict may flip a
        # few points off it: the majority over up to 20 points on each side, the two next
        # to the fold left out
        before = np.arange(max(fold.index - 21, 0), max(fold.index - 1, 0))
        after = np.arange(min(fold.index + 3, m), min(fold.index + 23, m))
        if not before.size or not after.size:
            return None
        stable_before = bool(branch.stable[before].mean() > 0.5)
        if stable_before == bool(branch.stable[after].mean() > 0.5):
            return None
        i_b, i_a = int(before[before.size // 2]), int(after[after.size // 2])
        if branch.stable[i_b] != stable_before or branch.stable[i_a] == stable_before:
            return None
    s, u = (i_b, i_a) if branch.stable[i_b] else (i_a, i_b)
    amp = branch.amplitude
    leaves = +1.0 if branch.speed[s] < fold.speed else -1.0      # the speed moving this way
    down = amp[s] > amp[u]
    w = fold.speed + leaves * 1e-7 * (1.0 + fold.speed)
    x_f = fold.amplitude
    states = _stable_states(diagram, w)
    cands = [st for st in states if (st[0] < x_f if down else st[0] > x_f)]
    if not cands:
        if states:
            return None
        # no stable state at all beyond the fold (rest unstable, no other stable cycle):
        # the motion grows from the fold on
        x_to, a_to, down = math.inf, math.nan, False
    else:
        x_to, a_to = (max if down else min)(cands, key=lambda st: st[0])
    return Jump(kind="down" if down else "up",
                direction="increasing" if leaves > 0 else "decreasing", speed=fold.speed,
                from_frequency=fold.frequency, from_amplitude=x_f,
                to_frequency=float(a_to), to_amplitude=float(x_to))


def _supercritical(diagram, edge, into) -> bool:
    """A branch grows out of rest at this band edge (one of its ``edges``: exact for the
    paper's curve, where a continuation stopped at the Hopf point otherwise) into the band
    (``into``: +1 the band lies above the edge, -1 below).

    The side decides, not the cycles' multipliers: at a Hopf point the small cycles exist
    where rest is unstable (supercritical: they are stable) or where it is stable
    (subcritical: unstable), and their multipliers tend to 1 there, so a verdict on the
    smallest ones is the eigenproblem's round-off (hammond1974_failed's torus continued to
    1e-6 m at the 32.157 rad/s edge: 'stable', and the jump up from rest was lost)."""
    lo, hi = diagram.speed_range
    tol = (1e-6 * (1.0 + abs(edge)) if diagram.method == "polynomial" else
           2e-3 * (hi - lo))
    for b in diagram.branches:
        for e in b.edges:
            if abs(e - edge) <= tol and b.speed.size > 1:
                near = b.speed if abs(b.speed[0] - e) <= abs(b.speed[-1] - e) else \
                    b.speed[::-1]
                off = near[np.abs(near - edge) > 1e-9 * (1.0 + abs(edge))]
                if off.size and (off[0] - edge) * into > 0:
                    return True
    return False


def _edge_jumps(diagram) -> list:
    """Jumps up from rest at the band edges where no stable cycle grows out of rest."""
    lo, hi = diagram.speed_range
    out = []
    for band in unstable_bands(diagram.model, lo, hi):
        for edge, into, is_open in ((band.low, +1.0, band.open_low),
                                    (band.high, -1.0, band.open_high)):
            if is_open or _supercritical(diagram, edge, into):
                continue
            w = edge + into * 1e-7 * (1.0 + edge)
            stable = sorted(st for st in _stable_states(diagram, w) if st[0] > 0)
            x_to, a_to = stable[0] if stable else (np.inf, np.nan)
            out.append(Jump(kind="up", direction="increasing" if into > 0 else "decreasing",
                            speed=float(edge), from_frequency=math.nan, from_amplitude=0.0,
                            to_frequency=float(a_to), to_amplitude=float(x_to)))
    return out
