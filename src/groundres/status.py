"""One status type for every solver and analysis of groundres.

Each member carries the message users read (its ``value``) and whether it is a
success: a result object has ``status`` (a :class:`Status`), ``success``
(``status.success`` unless the result says otherwise for a reason it states)
and ``message`` (usually ``status.message``, sometimes more specific). A sweep,
the report and the command line read every status the same way: by
``Status.success`` and by the member's ``code`` (its name in lower case, as in
JSON output and netCDF attributes); a member compares equal to its code.
"""

from __future__ import annotations

import enum
import math
from numbers import Integral

import numpy as np

__all__ = ["Items", "Status", "Outcome", "RowsOutcome", "json_number", "SpeedMessage",
           "at_speed", "literal"]


class Status(enum.Enum):
    """Outcome of a solver or an analysis (diffrax's ``RESULTS``: the value is the message)."""

    # -- generic ---------------------------------------------------------------------
    SUCCESS = ("success", True)
    FAILED = ("the computation failed; see the message", False)
    INTERRUPTED = ("interrupted by the user before it finished", False)
    # -- integrators -------------------------------------------------------------------
    END_REACHED = ("The solver successfully reached the end of the integration interval.",
                   True)
    STEP_UNDERFLOW = ("Required step size is less than spacing between numbers.", False)
    MAX_STEPS = ("Maximum number of steps reached before the end of the interval.", False)
    NONFINITE = ("The state became non-finite (the solution diverged).", False)
    # -- Newton and other root finders ---------------------------------------------------
    CONVERGED = ("converged", True)
    MAX_ITERATIONS = ("iteration limit reached without convergence", False)
    SINGULAR = ("the Jacobian is singular (no unique Newton step)", False)
    OUT_OF_DOMAIN = ("the step could not keep the iterate in the admissible domain", False)
    STALLED = ("the steps stalled with a large residual", False)
    NOT_FOUND = ("no solution found from any start", False)
    NONE_SUFFICES = ("no value in the searched range meets the requirement: an answer (the "
                     "search covered the range), not a failure", True)
    # -- continuation ---------------------------------------------------------------------
    BOUNDS = ("the curve left the parameter bounds", True)
    CLOSED = ("the curve closed on itself (returned to the start point)", True)
    STEP_BUDGET = ("the requested number of continuation steps was taken", True)
    STEP_TOO_SMALL = ("the corrector failed with the step size at its minimum", False)
    START_FAILED = ("Newton failed to bring the start point onto the curve", False)
    SMALL_AMPLITUDE = ("the orbit shrank onto the equilibrium (a Hopf point)", True)
    # -- steady states of a simulation ------------------------------------------------
    PERIODIC = ("Amplitude and period settled: a periodic steady state (limit cycle).", True)
    QUASI_PERIODIC = ("Statistically steady, modulated motion: cycle amplitudes fluctuate "
                      "(sidebands) but their block means no longer drift.", True)
    DECAYED = ("The motion decayed to rest (amplitude below the floor).", True)
    DIVERGED = ("The motion grew without bound (amplitude above the ceiling): an answer, "
                "the machine is unstable at this amplitude.", True)
    NOT_SETTLED = ("Amplitude or period still drifting at the time cap; values are from the "
                   "last window.", False)
    # -- describing functions --------------------------------------------------------------
    NOT_ISOLATED = ("the solutions are not isolated (an element with constant equivalent "
                    "damping makes the system linear)", False)
    NOT_APPLICABLE = ("the analysis does not apply to this model", False)

    def __init__(self, message: str, success: bool):
        self.message = message
        self.success = success

    @property
    def code(self) -> str:
        """Lower-case name, as written in JSON and netCDF (``"periodic"``, ``"converged"``)."""
        return self.name.lower()

    @classmethod
    def from_code(cls, code: str) -> "Status":
        """The member whose :attr:`code` is ``code``."""
        # a ValueError naming the codes (not ModelError: errors imports this module), and
        # 5 is not looked up as "5"
        member = cls.__members__.get(code.upper()) if isinstance(code, str) else None
        if member is None:
            raise ValueError(f"code must be a status code, one of "
                             f"{', '.join(m.code for m in cls)}, got {code!r}"[:400])
        return member

    def __str__(self) -> str:
        return self.code

    # a status equals its code, the word the JSON, netCDF and the docs show
    # (``sim.status == "periodic"``); hashed by it, so that the two agree in sets and dicts
    def __eq__(self, other):
        if isinstance(other, Status):
            return self is other
        if isinstance(other, str):
            return other == self.code
        return NotImplemented

    def __hash__(self) -> int:
        return self._hash               # hash(code), kept on the member (below the class)


for _member in Status:
    _member._hash = hash(_member.name.lower())
del _member


class Items:
    """Mixin for a result that is a sequence of its parts (cycles, orbits, branches, bands):
    ``len``, iteration and indexing go to the tuple named by the class attribute ``items``."""

    __slots__ = ()

    #: the name of the field holding the parts
    items = ""

    def __len__(self):
        return len(getattr(self, self.items))

    def __iter__(self):
        return iter(getattr(self, self.items))

    def __getitem__(self, k):
        parts = getattr(self, self.items)
        n = len(parts)
        if isinstance(k, slice):
            return parts[k]
        # an index out of range or of another kind says what there is (lc[5] raised "tuple
        # index out of range", lc[True] gave the second part). The IndexError and
        # TypeError of a sequence, not ModelError: errors imports this module (speed_error),
        # so this one cannot import errors (tests/test_architecture.py: no import cycle)
        what = f"{type(self).__name__} has {n} {self.items} (index 0..{n - 1} or -{n}..-1)" \
            if n else f"{type(self).__name__} has no {self.items}"
        if isinstance(k, bool) or not isinstance(k, Integral):
            raise TypeError(f"{what}: index by an integer or a slice, got {k!r}"[:200])
        if not -n <= k < n:
            raise IndexError(f"{what}, got {k}")
        return parts[k]


class Outcome:
    """Mixin for a result whose ``success`` and ``message`` are its ``status``'s.

    The dataclass using it declares ``status: Status``; a result with a more
    specific message declares its own ``message`` field instead.
    """

    __slots__ = ()

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def message(self) -> str:
        return self.status.message


class RowsOutcome:
    """Mixin for a result of many runs (speeds, rates, initial states), each with its own
    ``Status`` in the tuple ``statuses``.

    The overall ``status`` is :attr:`all_succeeded` (``SUCCESS`` unless the class says
    otherwise) when every run succeeded, ``NOT_APPLICABLE`` when the question applies to no
    run, else ``FAILED``; ``message`` names each failed
    run by :meth:`row_label` with its message (``messages[i]`` when the class has
    per-run messages, else the status's); ``row_success`` is the per-run success.
    """

    __slots__ = ()

    #: the overall status when every run succeeded
    all_succeeded = Status.SUCCESS

    def row_label(self, i: int) -> str:
        """How the message names run ``i``."""
        return f"run {i}"

    @property
    def status(self) -> Status:
        if all(s.success for s in self.statuses):
            return self.all_succeeded
        if all(s is Status.NOT_APPLICABLE for s in self.statuses):
            return Status.NOT_APPLICABLE        # the question has no answer at any run
        return Status.FAILED

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def message(self) -> str:
        texts = getattr(self, "messages", None) or [s.message for s in self.statuses]
        failed = [f"{self.row_label(i)}: {m}" for i, (s, m) in
                  enumerate(zip(self.statuses, texts)) if not s.success]
        return "; ".join(failed) if failed else self.status.message

    @property
    def row_success(self) -> np.ndarray:
        """Per run, ``statuses[i].success`` (a bool array)."""
        return np.array([s.success for s in self.statuses], dtype=bool)


def json_number(v):
    """Floats (None for NaN/inf) from a number or an array: a JSON value.

    The one rule for a non-finite number in a result's ``to_dict()`` and in the command
    line's JSON (re-exported by :mod:`groundres.io.units`): strict JSON has no NaN or
    Infinity, so an unmeasured or unbounded value is null."""
    a = np.asarray(v, dtype=float)
    if a.ndim == 0:
        x = float(a)
        return x if math.isfinite(x) else None
    return [None if not math.isfinite(x) else float(x) for x in a.ravel().tolist()] \
        if a.ndim == 1 else [json_number(row) for row in a]


class SpeedMessage(str):
    """A message that states rotor speeds of one model.

    As a str it reads in the model's unit (rad/s, or omega~); :meth:`restated` words the
    same speeds in another unit (the command line's rpm, the report's page unit:
    ``groundres.io.units.Units.restated``). ``template`` holds a field ``{name:spec}`` per
    speed of ``speeds`` (model unit) and ``{unit}`` for the unit's name. The one mechanism
    for errors (:func:`groundres.errors.speed_error`) and for results' messages alike.
    """

    def __new__(cls, template: str, model, **speeds):
        self = super().__new__(cls, template.format(unit=model.speed_unit, **speeds))
        self.template, self.speeds, self.model = template, dict(speeds), model
        return self

    def __reduce__(self):                  # pickled with what it states (Dask, a store)
        return (_speed_message, (self.template, self.model, self.speeds))

    def restated(self, convert, unit: str) -> str:
        """The message with each speed ``convert(speed)`` in ``unit``."""
        return self.template.format(unit=unit, **{k: convert(v) for k, v in
                                                  self.speeds.items()})


def _speed_message(template, model, speeds):
    return SpeedMessage(template, model, **speeds)


def literal(text) -> str:
    """``text`` as literal text of a :class:`SpeedMessage` template (its braces doubled)."""
    return str(text).replace("{", "{{").replace("}", "}}")


def at_speed(model, speed: float, message) -> SpeedMessage:
    """The note ``"at W unit: message"`` of one speed (``message`` a str, or a
    SpeedMessage of the same model whose speeds it keeps)."""
    if isinstance(message, SpeedMessage) and "at" not in message.speeds:
        return SpeedMessage("at {at:.6g} {unit}: " + message.template, model, at=speed,
                            **message.speeds)
    return SpeedMessage("at {at:.6g} {unit}: " + literal(message), model, at=float(speed))
