"""How a passage through the unstable band depends on the ramp rate, and where a slow ramp
jumps against the describing function.

:func:`passage_study` (peak against rate), :func:`rate_for_peak` (the rate at
which the peak meets a bound, by bisection), :func:`jump_comparison` (the jump
speeds of a slow ramp against those of the limit-cycle branches,
:func:`groundres.nonlinear.branches.branches`); each runs
:func:`~groundres.timedomain.ramp.spinup`. Speeds and rates in the model's units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..status import RowsOutcome, Status
from ..validation import check_real
from .ramp import SpinUp, spinup

__all__ = ["PassageStudy", "passage_study", "RateBound", "rate_for_peak", "JumpPair",
           "JumpComparison", "jump_comparison"]


@dataclass(frozen=True, eq=False)
class PassageStudy(RowsOutcome):
    """Peak amplitude against ramp rate for one passage (:func:`passage_study`).

    Arrays have one entry per rate; a rate whose spin-up failed is recorded with
    its status and message (``peak_amplitude`` nan).
    """

    speed_from: float
    speed_to: float
    rates: np.ndarray
    peak_amplitude: np.ndarray
    peak_speed: np.ndarray
    final_state: tuple
    statuses: tuple
    messages: tuple

    def row_label(self, i: int) -> str:
        return f"rate {self.rates[i]:g}"

    def to_dict(self) -> dict:
        """Lists for JSON, in the model's units."""
        return {"speed_from": self.speed_from, "speed_to": self.speed_to,
                "rates": self.rates.tolist(), "peak_amplitude": self.peak_amplitude.tolist(),
                "peak_speed": self.peak_speed.tolist(), "final_state": list(self.final_state),
                "status": self.status.code, "success": self.success, "message": self.message,
                "statuses": [s.code for s in self.statuses], "messages": list(self.messages)}


def passage_study(model, speed_from: float, speed_to: float, rates, **options) -> PassageStudy:
    """:func:`spinup` from ``speed_from`` to ``speed_to`` at each of ``rates``.

    ``options`` go to :func:`spinup` (``init``, tolerances, ...). In the fast-ramp
    limit the peak tends to the start's amplitude; in the slow limit to the
    largest stable limit cycle met on the way.
    """
    rates = np.atleast_1d(np.asarray(rates, dtype=float))
    rows = []
    for r in rates:
        try:
            s = spinup(model, speed_from, speed_to, float(r), **options)
            rows.append((s.peak_amplitude, s.peak_speed, s.final_state.value, s.status,
                         s.message))
        except ModelError as exc:                   # a bad point is recorded, not raised
            rows.append((math.nan, math.nan, "", Status.FAILED, str(exc)))
    peak, at, final, st, msg = zip(*rows) if rows else ((),) * 5
    return PassageStudy(speed_from=float(speed_from), speed_to=float(speed_to), rates=rates,
                        peak_amplitude=np.array(peak, dtype=float),
                        peak_speed=np.array(at, dtype=float), final_state=tuple(final),
                        statuses=tuple(st), messages=tuple(msg))


@dataclass(frozen=True)
class RateBound:
    """The ramp rate at which the peak amplitude equals ``bound`` (:func:`rate_for_peak`).

    ``safe`` says which rates keep the peak below the bound: ``"faster"`` (the
    usual case: less time in the band, less growth; ``rate`` is then the slowest
    admissible ramp) or ``"slower"``.
    """

    bound: float
    rate: float
    peak_amplitude: float
    bracket: tuple
    safe: str
    iterations: int
    status: Status
    message: str

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        """Scalars for JSON, in the model's units."""
        return {"bound": self.bound, "rate": self.rate, "peak_amplitude": self.peak_amplitude,
                "bracket": list(self.bracket), "safe": self.safe,
                "iterations": self.iterations, "status": self.status.code,
                "success": self.success, "message": self.message}


def rate_for_peak(model, speed_from: float, speed_to: float, bound: float, *,
                  rate_range=(1e-4, 1.0), rtol: float = 0.01, max_iter: int = 40,
                  **options) -> RateBound:
    """Bisection in ``log(rate)`` for the rate whose passage peaks at ``bound``.

    Within ``rate_range`` the peak must lie above the bound at one end and below
    it at the other (else status ``NOT_FOUND``: every rate, or none, keeps the
    peak below the bound); the rate is found to ``rtol`` (relative).
    """
    bound = check_real("bound", bound, 0.0, low_open=True)
    lo, hi = (check_real("rate_range", r, 0.0, low_open=True) for r in rate_range)
    if not hi > lo:
        raise ModelError(f"rate_range must be (low, high) with low < high, got {rate_range!r}")
    peak = lambda r: spinup(model, speed_from, speed_to, r, **options).peak_amplitude  # noqa
    p_lo, p_hi = peak(lo), peak(hi)
    if (p_lo > bound) == (p_hi > bound):
        side = "every" if p_lo <= bound else "no"
        return RateBound(bound=bound, rate=math.nan, peak_amplitude=math.nan,
                         bracket=(lo, hi), safe="", iterations=0, status=Status.NOT_FOUND,
                         message=f"{side} rate in [{lo:g}, {hi:g}] keeps the peak below "
                                 f"{bound:g} (peaks {p_lo:.4g} and {p_hi:.4g})")
    safe = "faster" if p_hi <= bound else "slower"
    above, below = (lo, hi) if safe == "faster" else (hi, lo)
    k = 0
    for k in range(1, max_iter + 1):
        mid = math.sqrt(above * below)
        if peak(mid) > bound:
            above = mid
        else:
            below = mid
        if abs(math.log(above / below)) <= rtol:
            break
    status = Status.CONVERGED if abs(math.log(above / below)) <= rtol else \
        Status.MAX_ITERATIONS
    return RateBound(bound=bound, rate=below, peak_amplitude=peak(below),
                     bracket=tuple(sorted((above, below))), safe=safe, iterations=k,
                     status=status, message=status.message)


@dataclass(frozen=True)
class JumpPair:
    """A jump of a slow ramp and the branches' jump of the same kind nearest it."""

    direction: str
    kind: str
    simulated: float
    predicted: float

    @property
    def difference(self) -> float:
        return self.simulated - self.predicted

    def to_dict(self) -> dict:
        return {"direction": self.direction, "kind": self.kind, "simulated": self.simulated,
                "predicted": self.predicted, "difference": self.difference}


@dataclass(frozen=True)
class JumpComparison:
    """Jumps of a slow spin-up and run-down against the branches' (:func:`jump_comparison`)."""

    rate: float
    speed_low: float
    speed_high: float
    spinup: SpinUp = field(repr=False)
    rundown: SpinUp = field(repr=False)
    predicted: tuple
    method: str
    pairs: tuple

    def to_dict(self) -> dict:
        return {"rate": self.rate, "speed_low": self.speed_low, "speed_high": self.speed_high,
                "spinup": self.spinup.to_dict(), "rundown": self.rundown.to_dict(),
                "predicted": [j.to_dict() for j in self.predicted], "method": self.method,
                "pairs": [p.to_dict() for p in self.pairs]}


def jump_comparison(model, speed_low: float, speed_high: float, rate: float, *,
                    init_up=None, init_down=None, pair_tol: float = 0.1,
                    **options) -> JumpComparison:
    """Where a slow spin-up and run-down jump, against the jumps of the limit-cycle branches
    (:func:`groundres.nonlinear.branches.branches`: the describing function's for the
    paper's model).

    Each ramp starts on the largest stable limit cycle at its first speed when one exists
    (the default of ``init_up``, ``init_down``), else from the spin-up's default start.
    Each simulated jump is paired with the predicted jump of the same kind and direction
    nearest in speed, if within ``pair_tol`` (relative; nan: none there). A slow ramp lags
    behind the steady picture: past a fold by ``~ rate^(2/3)`` (the slow passage through a
    saddle-node), and far past a band edge it enters from rest (a delayed instability, set
    by how small the motion has become), so a jump up from rest is not expected at the
    predicted speed.
    """
    from ..nonlinear.branches import branches
    from ..nonlinear.limit_cycles import limit_cycles

    def start(w, init):
        if init is not None:
            return init
        return "lco:upper" if any(c.stable for c in limit_cycles(model, w).cycles) else None

    init_up, init_down = start(speed_low, init_up), start(speed_high, init_down)
    up = spinup(model, speed_low, speed_high, rate, init=init_up, **options)
    down = spinup(model, speed_high, speed_low, rate, init=init_down, **options)
    diagram = branches(model, speed_low, speed_high)
    pairs = []
    for j in up.jumps + down.jumps:
        same = [d.speed for d in diagram.jumps if d.kind == j.kind and d.direction == j.direction]
        near = min(same, key=lambda w: abs(w - j.speed)) if same else math.nan
        near = near if abs(near - j.speed) <= pair_tol * j.speed else math.nan
        pairs.append(JumpPair(direction=j.direction, kind=j.kind, simulated=j.speed,
                              predicted=float(near)))
    return JumpComparison(rate=float(rate), speed_low=float(speed_low),
                          speed_high=float(speed_high), spinup=up, rundown=down,
                          predicted=tuple(diagram.jumps), method=diagram.method,
                          pairs=tuple(pairs))
