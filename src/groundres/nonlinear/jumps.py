"""Jumps of the response at folds and band edges (Tongue 1984, Fig. 10): the one jump finder.

A jump happens where the state the machine is in ceases to exist as the rotor
speed moves: at a fold of a limit-cycle branch where stability changes (A, C of
Fig. 10: the response leaves the branch and lands on the nearest stable state
at the same speed), and at a subcritical band edge, where the zero solution
loses stability with no small stable cycle to take over (the response jumps up
from rest). ``tests/nonlinear/test_jumps.py`` checks the jumps against an
independent walk of the speed grid over the enumerated states.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..linear.eigen import max_real_part, unstable_bands
from .branches import BranchDiagram, branch_diagram
from .cycles import limit_cycles
from ..model.nondimensional import Rotorcraft
from ..status import Status

__all__ = ["Jump", "Hysteresis", "hysteresis"]


@dataclass(frozen=True)
class Jump:
    """A jump off a fold: from the fold (A or C) to the stable state beyond it (B or D).

    ``to_frequency`` is NaN and ``to_amplitude`` 0 when the response lands on
    the (stable) zero solution. ``direction`` says which way omega~ must move.
    """

    kind: str
    direction: str
    omega: float
    from_frequency: float
    from_amplitude: float
    to_frequency: float
    to_amplitude: float

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


@dataclass(frozen=True)
class Hysteresis:
    """Jump-down (A -> B) and jump-up (C -> D) of the response (Fig. 10).

    ``jump_down`` is the largest-amplitude jump down met with increasing
    omega~ (A), ``jump_up`` the smallest-amplitude jump up met with decreasing
    omega~ (C), both off folds; ``jumps`` lists every jump, off any fold (e.g. the
    right branch's) and up from rest at subcritical band edges (``from_amplitude``
    0). ``status`` is the branch diagram's (``FAILED`` when a continuation
    stopped early); ``message`` also says when there is no hysteresis.
    """

    jump_down: Jump | None
    jump_up: Jump | None
    jumps: tuple
    diagram: BranchDiagram = field(repr=False)
    status: Status = Status.SUCCESS
    message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        return {"jump_down": None if self.jump_down is None else self.jump_down.to_dict(),
                "jump_up": None if self.jump_up is None else self.jump_up.to_dict(),
                "jumps": [j.to_dict() for j in self.jumps],
                "success": self.success, "message": self.message,
                "status": self.status.code}


def hysteresis(model: Rotorcraft, omega_range, *, diagram: BranchDiagram | None = None
               ) -> Hysteresis:
    """The jumps of the response at the folds where stability changes (Fig. 10).

    At each such fold the response leaves the branch when omega~ moves past the
    fold; it lands on the nearest stable state at the same speed below (jump
    down, from an upper fold A) or above (jump up, from a lower fold C): a
    stable limit cycle from the enumeration, or the zero solution if stable.
    A subcritical linear band edge is a jump too: spinning into the band, the zero
    solution loses stability with no small stable cycle to take over, and the
    response jumps up from rest to the smallest stable cycle (``to_amplitude``
    inf when there is none: the motion grows without a bound the model knows).
    """
    d = branch_diagram(model, omega_range) if diagram is None else diagram
    jumps = [j for b in d.branches for f in b.folds
             for j in [_jump(model, b, f)] if j is not None]
    # Fig. 10: A is left going *up* in speed, C going *down* in speed (folds only)
    down = [j for j in jumps if j.kind == "down" and j.direction == "increasing"]
    up = [j for j in jumps if j.kind == "up" and j.direction == "decreasing"]
    jumps += _edge_jumps(model, omega_range)
    pick_down = max(down, key=lambda j: j.from_amplitude) if down else None
    pick_up = min(up, key=lambda j: j.from_amplitude) if up else None
    msg = "" if jumps else "no fold with a change of stability: no hysteresis"
    return Hysteresis(jump_down=pick_down, jump_up=pick_up, jumps=tuple(jumps), diagram=d,
                      status=d.status, message=msg or d.message)


def _jump(model, branch, fold):
    m = branch.omega.size
    i_b, i_a = max(fold.index - 2, 0), min(fold.index + 2, m - 1)
    if branch.stable[i_b] == branch.stable[i_a]:
        return None
    s, u = (i_b, i_a) if branch.stable[i_b] else (i_a, i_b)
    leaves = +1.0 if branch.omega[s] < fold.omega else -1.0    # omega~ moving this way
    down = branch.amplitude[s] > branch.amplitude[u]
    w = fold.omega + leaves * 1e-7 * (1.0 + fold.omega)
    states = [(c.amplitude, c.frequency) for c in limit_cycles(model, w) if c.stable]
    if _zero_stable(model, w):
        states.append((0.0, np.nan))
    x_f = fold.amplitude
    cands = [st for st in states if (st[0] < x_f if down else st[0] > x_f)]
    if not cands:
        return None
    x_to, a_to = (max if down else min)(cands, key=lambda st: st[0])
    return Jump(kind="down" if down else "up",
                direction="increasing" if leaves > 0 else "decreasing", omega=fold.omega,
                from_frequency=fold.frequency, from_amplitude=x_f,
                to_frequency=float(a_to), to_amplitude=float(x_to))


def _edge_jumps(model, omega_range, small=1e-3):
    """Jumps up from rest at the band edges where no small stable cycle is born (Eqs. 7-9)."""
    lo, hi = omega_range
    out = []
    for band in unstable_bands(model, lo, hi):
        for edge, into, is_open in ((band.low, +1.0, band.open_low),
                                    (band.high, -1.0, band.open_high)):
            if is_open:
                continue
            w = edge + into * 1e-7 * (1.0 + edge)
            stable = sorted((c.amplitude, c.frequency) for c in limit_cycles(model, w)
                            if c.stable)
            if stable and stable[0][0] < small:       # supercritical: a cycle grows from 0
                continue
            x_to, a_to = stable[0] if stable else (np.inf, np.nan)
            out.append(Jump(kind="up", direction="increasing" if into > 0 else "decreasing",
                            omega=float(edge), from_frequency=np.nan, from_amplitude=0.0,
                            to_frequency=float(a_to), to_amplitude=float(x_to)))
    return out


def _zero_stable(model, omega):
    return max_real_part(model, omega) < 0
