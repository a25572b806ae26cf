"""Damper laws: the force (or moment) of a nonlinear element against its motion.

A law is a frozen object with a vectorised :meth:`DamperLaw.force` of the
velocity ``v`` (and :meth:`DamperLaw.force_xv` of displacement and velocity,
which only the elastomer uses). The coefficients are in the units of the model
the law sits in: SI for a helicopter (N s/m, N s^2/m^2, N m s/rad, ...), the
paper's scaled variables otherwise, where the hydraulic damper of Eqs.
(21)-(23) is ``F(x~') = x~' |x~'|`` (coefficient 1: gamma has been scaled out).

Laws: :class:`Linear`, :class:`Quadratic`, :class:`LinearQuadratic`,
:class:`PowerLaw`, :class:`Coulomb`, :class:`SmoothFriction`,
:class:`ReliefValve`, :class:`Elastomer` (amplitude-dependent stiffness and
loss from a table of test data) and :class:`Sum` of any of them.
:meth:`DamperLaw.kernel_terms` gives the rows of the compiled kernel's element
table (:mod:`groundres.timedomain.kernel`); describing functions and equivalent
linearisation live in :mod:`groundres.nonlinear.describing` and
:mod:`groundres.nonlinear.equivalent`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..validation import check_real

__all__ = [
    "DamperLaw",
    "Linear",
    "Quadratic",
    "LinearQuadratic",
    "Coulomb",
    "SmoothFriction",
    "PowerLaw",
    "ReliefValve",
    "Elastomer",
    "Sum",
    "damper_from_dict",
]


@dataclass(frozen=True)
class DamperLaw:
    """Base class: an odd force-velocity law ``F(v)``."""

    #: the force depends on the velocity only (False: the elastomer)
    velocity_only = True

    def force(self, v):
        """Damper force for velocity ``v`` (array_like), same shape as ``v``."""
        raise NotImplementedError

    def force_xv(self, x, v):
        """Force at displacement ``x`` and velocity ``v`` (the velocity laws ignore x)."""
        return self.force(v)

    def kernel_terms(self) -> list:
        """Rows ``(law name, params, table)`` of the compiled kernel's element table."""
        raise NotImplementedError

    def small_amplitude(self) -> tuple[float, float]:
        """``(stiffness, damping)`` of the law linearised at vanishing motion.

        The linear analyses add these to the model (a relief valve's ``c1``, the
        linear part of :class:`LinearQuadratic`); ``inf`` damping (Coulomb, a
        power law below 1) means the element sticks: the linear analyses leave
        it out.
        """
        raise NotImplementedError

    @property
    def name(self) -> str:
        return type(self).__name__.lower()

    def to_dict(self) -> dict:
        data = {"law": self.name}
        data.update({k: getattr(self, k) for k in self.__dataclass_fields__})
        return data


@dataclass(frozen=True)
class Linear(DamperLaw):
    """``F = c v`` (adds ``c / 2`` to n0~)."""

    c: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "c", check_real("c", self.c, 0.0))

    def force(self, v):
        return self.c * np.asarray(v, dtype=float)

    def kernel_terms(self):
        return [("linear", (self.c,), None)]

    def small_amplitude(self):
        return 0.0, self.c


@dataclass(frozen=True)
class Quadratic(DamperLaw):
    """The paper's hydraulic damper ``F = g v |v|`` (Eq. 21 has g = 1)."""

    g: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "g", check_real("g", self.g, 0.0, low_open=True))

    def force(self, v):
        v = np.asarray(v, dtype=float)
        return self.g * v * np.abs(v)

    def kernel_terms(self):
        return [("quadratic", (self.g,), None)]

    def small_amplitude(self):
        return 0.0, 0.0


@dataclass(frozen=True)
class LinearQuadratic(DamperLaw):
    """``F = c v + g v |v|``: a hydraulic damper with its laminar part."""

    c: float = 1.0
    g: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "c", check_real("c", self.c, 0.0))
        object.__setattr__(self, "g", check_real("g", self.g, 0.0))

    @property
    def name(self) -> str:
        return "linear_quadratic"

    def force(self, v):
        v = np.asarray(v, dtype=float)
        return self.c * v + self.g * v * np.abs(v)

    def kernel_terms(self):
        return [("linear_quadratic", (self.c, self.g), None)]

    def small_amplitude(self):
        return 0.0, self.c


@dataclass(frozen=True)
class Coulomb(DamperLaw):
    """Dry friction ``F = f sign(v)``."""

    f: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "f", check_real("f", self.f, 0.0, low_open=True))

    def force(self, v):
        return self.f * np.sign(np.asarray(v, dtype=float))

    def kernel_terms(self):
        return [("coulomb", (self.f,), None)]

    def small_amplitude(self):
        return 0.0, math.inf


@dataclass(frozen=True)
class SmoothFriction(DamperLaw):
    """Friction smoothed over a velocity ``v0``: ``F = f tanh(v / v0)``."""

    f: float = 1.0
    v0: float = 0.01

    def __post_init__(self):
        object.__setattr__(self, "f", check_real("f", self.f, 0.0, low_open=True))
        object.__setattr__(self, "v0", check_real("v0", self.v0, 0.0, low_open=True))

    @property
    def name(self) -> str:
        return "smooth_friction"

    def force(self, v):
        return self.f * np.tanh(np.asarray(v, dtype=float) / self.v0)

    def kernel_terms(self):
        return [("smooth_friction", (self.f, self.v0), None)]

    def small_amplitude(self):
        return 0.0, self.f / self.v0


@dataclass(frozen=True)
class PowerLaw(DamperLaw):
    """``F = c |v|^p sign(v)``, p > 0 (p = 1 linear, p = 2 quadratic)."""

    c: float = 1.0
    p: float = 2.0

    def __post_init__(self):
        object.__setattr__(self, "c", check_real("c", self.c, 0.0, low_open=True))
        object.__setattr__(self, "p", check_real("p", self.p, 0.0, 10.0, low_open=True))

    def force(self, v):
        v = np.asarray(v, dtype=float)
        return self.c * np.sign(v) * np.abs(v) ** self.p

    def kernel_terms(self):
        return [("power", (self.c, self.p), None)]

    def small_amplitude(self):
        return 0.0, (self.c if self.p == 1.0 else (0.0 if self.p > 1.0 else math.inf))


@dataclass(frozen=True)
class ReliefValve(DamperLaw):
    """Hydraulic damper with a relief valve: bilinear force-velocity law.

    ``F = c1 v`` for ``|v| <= v_relief``, and beyond the valve's opening
    ``F = sign(v) (c1 v_relief + c2 (|v| - v_relief))``.
    """

    c1: float = 1.0
    v_relief: float = 1.0
    c2: float = 0.1

    def __post_init__(self):
        object.__setattr__(self, "c1", check_real("c1", self.c1, 0.0, low_open=True))
        object.__setattr__(self, "v_relief",
                           check_real("v_relief", self.v_relief, 0.0, low_open=True))
        object.__setattr__(self, "c2", check_real("c2", self.c2, 0.0))

    def force(self, v):
        v = np.asarray(v, dtype=float)
        a = np.abs(v)
        beyond = self.c1 * self.v_relief + self.c2 * (a - self.v_relief)
        return np.sign(v) * np.where(a <= self.v_relief, self.c1 * a, beyond)

    def kernel_terms(self):
        return [("relief_valve", (self.c1, self.v_relief, self.c2), None)]

    def small_amplitude(self):
        return 0.0, self.c1


@dataclass(frozen=True)
class Elastomer(DamperLaw):
    """An elastomeric damper from test data: ``F = K'(A) x + C(A) v``.

    ``amplitudes`` (ascending, > 0) are the displacement amplitudes A of the
    tests at the frequency ``frequency`` (rad/s, or the model's unit), with the
    measured storage stiffness ``K'`` and loss stiffness ``K''`` (so the damping
    is ``C = K'' / frequency``). In the time domain the amplitude is that of the
    local motion, ``A = sqrt(x^2 + (v / frequency)^2)`` (exact for a sinusoid at
    the test frequency); the values are interpolated linearly in A and held
    constant beyond the table.
    """

    amplitudes: tuple
    storage: tuple
    loss: tuple
    frequency: float

    velocity_only = False

    def __post_init__(self):
        set_ = object.__setattr__
        amp = np.atleast_1d(np.asarray(self.amplitudes, dtype=float))
        for name in ("amplitudes", "storage", "loss"):
            arr = np.atleast_1d(np.asarray(getattr(self, name), dtype=float))
            if arr.ndim != 1 or arr.size != amp.size or arr.size < 1:
                raise ModelError(f"elastomer {name} must be a list of {amp.size} numbers "
                                 f"(one per amplitude), got {getattr(self, name)!r}")
            if not np.all(np.isfinite(arr)) or np.any(arr < 0) or (
                    name == "amplitudes" and np.any(arr <= 0)):
                raise ModelError(f"elastomer {name} must be finite and "
                                 f"{'> 0' if name == 'amplitudes' else '>= 0'}, got "
                                 f"{arr.tolist()}")
            set_(self, name, tuple(float(v) for v in arr))
        if np.any(np.diff(amp) <= 0):
            raise ModelError(f"elastomer amplitudes must be strictly ascending, got "
                             f"{amp.tolist()}")
        set_(self, "frequency", check_real("elastomer frequency", self.frequency, 0.0,
                                           low_open=True))

    def coefficients(self, amplitude):
        """``(K'(A), C(A))`` interpolated at displacement amplitudes ``A``."""
        a = np.asarray(amplitude, dtype=float)
        k = np.interp(a, self.amplitudes, self.storage)
        c = np.interp(a, self.amplitudes, self.loss) / self.frequency
        return k, c

    def force(self, v):
        raise ModelError("an elastomer's force depends on displacement and velocity: use "
                         "force_xv(x, v)")

    def force_xv(self, x, v):
        x, v = np.asarray(x, dtype=float), np.asarray(v, dtype=float)
        k, c = self.coefficients(np.sqrt(x * x + (v / self.frequency) ** 2))
        return k * x + c * v

    def kernel_terms(self):
        table = np.array([self.amplitudes, self.storage,
                          np.asarray(self.loss) / self.frequency])
        return [("elastomer", (self.frequency,), table)]

    def small_amplitude(self):
        k, c = self.coefficients(self.amplitudes[0])
        return float(k), float(c)


@dataclass(frozen=True)
class Sum(DamperLaw):
    """The sum of several laws acting together (e.g. a friction damper with a linear one)."""

    parts: tuple

    def __post_init__(self):
        parts = tuple(self.parts)
        if not parts or not all(isinstance(p, DamperLaw) for p in parts):
            raise ModelError("a Sum law needs one or more damper laws")
        object.__setattr__(self, "parts", parts)

    @property
    def velocity_only(self) -> bool:
        return all(p.velocity_only for p in self.parts)

    def force(self, v):
        return sum(p.force(v) for p in self.parts)

    def force_xv(self, x, v):
        return sum(p.force_xv(x, v) for p in self.parts)

    def kernel_terms(self):
        return [row for p in self.parts for row in p.kernel_terms()]

    def small_amplitude(self):
        pairs = [p.small_amplitude() for p in self.parts]
        return sum(k for k, _ in pairs), sum(c for _, c in pairs)

    def to_dict(self) -> dict:
        return {"law": "sum", "parts": [p.to_dict() for p in self.parts]}


_LAWS = {"linear": Linear, "quadratic": Quadratic, "linear_quadratic": LinearQuadratic,
         "coulomb": Coulomb, "smooth_friction": SmoothFriction, "powerlaw": PowerLaw,
         "reliefvalve": ReliefValve, "elastomer": Elastomer, "sum": Sum}
#: spellings accepted on input
_ALIASES = {"power": "powerlaw", "power_law": "powerlaw", "relief_valve": "reliefvalve",
            "linearquadratic": "linear_quadratic", "smoothfriction": "smooth_friction",
            "friction": "coulomb"}


def damper_from_dict(data: dict) -> DamperLaw:
    """Inverse of :meth:`DamperLaw.to_dict` (``{"law": "quadratic", "g": 1.0}``)."""
    data = dict(data)
    law = data.pop("law", None)
    law = _ALIASES.get(law, law) if isinstance(law, str) else law
    if law not in _LAWS:
        raise ModelError(f"damper law must be one of {sorted(_LAWS)}, got {law!r}")
    cls = _LAWS[law]
    if cls is Sum:
        parts = data.pop("parts", None)
        if data or not isinstance(parts, list) or not parts:
            raise ModelError("a 'sum' law needs 'parts', a list of laws, and nothing else")
        return Sum(tuple(damper_from_dict(p) for p in parts))
    unknown = set(data) - set(cls.__dataclass_fields__)
    if unknown:
        raise ModelError(f"damper law {law!r} has no parameter {sorted(unknown)[0]!r}; "
                         f"allowed: {sorted(cls.__dataclass_fields__)}")
    missing = [k for k, f in cls.__dataclass_fields__.items()
               if f.default is dataclasses.MISSING and k not in data]
    if missing:
        raise ModelError(f"damper law {law!r} needs {', '.join(repr(k) for k in missing)}")
    for key, value in data.items():
        if isinstance(value, bool) or not isinstance(value, (int, float, list, tuple)):
            raise ModelError(f"damper law {law!r}: {key} must be a number (or a list of "
                             f"numbers for a table), got {value!r}")
    return cls(**data)
