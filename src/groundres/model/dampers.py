"""The damper laws: the force (or moment) of a nonlinear element against its motion, each with
its describing function in closed form.

The coefficients are in the units of the model the law sits in: SI for a helicopter
(N s/m, N s^2/m^2, N m s/rad, ...), the paper's scaled variables otherwise, where the
hydraulic damper of Eqs. (21)-(23) is ``F(x~') = x~' |x~'|`` (coefficient 1: gamma has
been scaled out). Each law owns its mathematics (:class:`~groundres.model.damper_law.DamperLaw`:
the describing function ``c_eq(V)``, its derivative and inverse, the slope, the
small-motion linearisation, the kernel's rows); the closed forms:

=============  =====================================================================
law            c_eq(V)
=============  =====================================================================
Linear         ``c``
Quadratic      ``8 g V / (3 pi)``                                       (Eq. 24)
Coulomb        ``4 f / (pi V)``
PowerLaw       ``(2 c V^(p-1) / sqrt(pi)) Gamma(p/2 + 1) / Gamma(p/2 + 3/2)``
ReliefValve    ``c1`` for ``V <= v_r``; beyond, with ``r = v_r / V``,
               ``c2 + (c1 - c2) (2 / pi) (arcsin r + r sqrt(1 - r^2))``
=============  =====================================================================

(The power law from ``int_0^{pi/2} sin^{p+1} = (sqrt(pi)/2) Gamma(p/2+1)/Gamma(p/2+3/2)``;
the relief valve by splitting the quarter period where the valve opens.)
:class:`SmoothFriction` and :class:`Elastomer` (amplitude-dependent stiffness and loss
from test data) use the base class's quadrature; :class:`Sum` adds its parts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..validation import check_real, sequence_items
from .damper_law import DamperLaw, check_velocity_amplitude

__all__ = ["Linear", "Quadratic", "LinearQuadratic", "Coulomb", "SmoothFriction",
           "PowerLaw", "ReliefValve", "Elastomer", "Sum", "damper_from_dict"]

_QUAD = 8.0 / (3.0 * np.pi)          # c_eq of v|v| per unit V (Eq. 24)


def _power_factor(p: float) -> float:
    """``(4/pi) int_0^{pi/2} sin^{p+1}``, so ``c_eq = c V^(p-1) * factor``."""
    from scipy.special import gammaln      # imported here: scipy.special costs ~0.1 s

    return 2.0 / math.sqrt(math.pi) * math.exp(gammaln(p / 2 + 1) - gammaln(p / 2 + 1.5))


def _relief_shape(r):
    """``(2/pi)(arcsin r + r sqrt(1 - r^2))``: 0 at r = 0, 1 at r = 1."""
    return (2.0 / np.pi) * (np.arcsin(r) + r * np.sqrt(np.clip(1.0 - r * r, 0.0, None)))


def _one(value: float) -> np.ndarray:
    return np.array([value])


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

    def slope(self, v):
        return np.full_like(np.asarray(v, dtype=float), self.c)

    @property
    def constant_damping(self):
        return self.c

    def equivalent_damping(self, v_amplitude):
        return np.full_like(check_velocity_amplitude(v_amplitude), self.c)

    def equivalent_damping_derivative(self, v_amplitude):
        return np.zeros_like(check_velocity_amplitude(v_amplitude))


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

    def slope(self, v):
        return 2.0 * self.g * np.abs(np.asarray(v, dtype=float))

    def equivalent_damping(self, v_amplitude):
        return self.g * _QUAD * check_velocity_amplitude(v_amplitude)        # Eq. (24)

    def equivalent_damping_derivative(self, v_amplitude):
        return np.full_like(check_velocity_amplitude(v_amplitude), self.g * _QUAD)

    def velocity_amplitudes(self, c_eq, **_):
        return _one(c_eq / (self.g * _QUAD)) if c_eq > 0 else np.empty(0)

    def invert_many(self, targets):
        t = np.asarray(targets, dtype=float)
        keep = np.nonzero(t > 0)[0]
        return keep, t[keep] / (self.g * _QUAD)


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

    def slope(self, v):
        return self.c + 2.0 * self.g * np.abs(np.asarray(v, dtype=float))

    @property
    def constant_damping(self):
        return self.c if self.g == 0 else None

    def equivalent_damping(self, v_amplitude):
        return self.c + self.g * _QUAD * check_velocity_amplitude(v_amplitude)

    def equivalent_damping_derivative(self, v_amplitude):
        return np.full_like(check_velocity_amplitude(v_amplitude), self.g * _QUAD)

    def velocity_amplitudes(self, c_eq, **options):
        if self.g == 0:
            return super().velocity_amplitudes(c_eq, **options)
        extra = c_eq - self.c
        return _one(extra / (self.g * _QUAD)) if extra > 0 else np.empty(0)


@dataclass(frozen=True)
class Coulomb(DamperLaw):
    """Dry friction ``F = f sign(v)``."""

    f: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "f", check_real("f", self.f, 0.0, low_open=True))

    def force(self, v):
        return self.f * np.sign(np.asarray(v, dtype=float))

    @property
    def continuous(self) -> bool:
        return False                    # the jump of 2 f at v = 0

    def kernel_terms(self):
        return [("coulomb", (self.f,), None)]

    def small_amplitude(self):
        return 0.0, math.inf

    def slope(self, v):
        return np.zeros_like(np.asarray(v, dtype=float))

    def equivalent_damping(self, v_amplitude):
        return 4.0 * self.f / (np.pi * check_velocity_amplitude(v_amplitude))

    def equivalent_damping_derivative(self, v_amplitude):
        v = check_velocity_amplitude(v_amplitude)
        return -4.0 * self.f / (np.pi * v * v)

    def velocity_amplitudes(self, c_eq, **_):
        return _one(4.0 * self.f / (np.pi * c_eq)) if c_eq > 0 else np.empty(0)

    def invert_many(self, targets):
        t = np.asarray(targets, dtype=float)
        keep = np.nonzero(t > 0)[0]
        return keep, 4.0 * self.f / (np.pi * t[keep])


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

    def slope(self, v):
        return self.f / self.v0 / np.cosh(np.asarray(v, dtype=float) / self.v0) ** 2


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

    def slope(self, v):
        return self.c * self.p * np.abs(np.asarray(v, dtype=float)) ** (self.p - 1.0)

    @property
    def constant_damping(self):
        return self.c if self.p == 1.0 else None

    def equivalent_damping(self, v_amplitude):
        v = check_velocity_amplitude(v_amplitude)
        if self.p == 1.0:
            return np.full_like(v, self.c)
        return self.c * _power_factor(self.p) * v ** (self.p - 1.0)

    def equivalent_damping_derivative(self, v_amplitude):
        v = check_velocity_amplitude(v_amplitude)
        return (self.p - 1.0) * self.c * _power_factor(self.p) * v ** (self.p - 2.0)

    def velocity_amplitudes(self, c_eq, **options):
        if self.p == 1.0:
            return super().velocity_amplitudes(c_eq, **options)
        if c_eq <= 0:
            return np.empty(0)
        return _one((c_eq / (self.c * _power_factor(self.p))) ** (1.0 / (self.p - 1.0)))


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

    def slope(self, v):
        return np.where(np.abs(np.asarray(v, dtype=float)) <= self.v_relief, self.c1, self.c2)

    @property
    def kinks(self):
        return (self.v_relief,)

    @property
    def constant_damping(self):
        # equal slopes: F = c1 v at every velocity, the linear law (no isolated cycles)
        return self.c1 if self.c1 == self.c2 else None

    def equivalent_damping(self, v_amplitude):
        v = check_velocity_amplitude(v_amplitude)
        r = np.minimum(self.v_relief / v, 1.0)
        return np.where(r < 1.0, self.c2 + (self.c1 - self.c2) * _relief_shape(r), self.c1)

    def equivalent_damping_derivative(self, v_amplitude):
        v = check_velocity_amplitude(v_amplitude)
        r = np.minimum(self.v_relief / v, 1.0)
        return -(4.0 / np.pi) * (self.c1 - self.c2) * r * np.sqrt(1.0 - r * r) / v

    def velocity_amplitudes(self, c_eq, **_):
        """Invert ``c2 + (c1 - c2) shape(v_r / V)`` on the open-valve part V > v_r."""
        if self.constant_damping is not None:
            return super().velocity_amplitudes(c_eq)
        if c_eq == self.c1:
            raise ModelError(f"c_eq of a closed relief valve (V <= {self.v_relief:g}) is the "
                             f"constant {self.c1:g}: every velocity amplitude V solves "
                             f"c_eq(V) = {c_eq:g} (amplitude undetermined)")
        y = (c_eq - self.c2) / (self.c1 - self.c2)
        if not 0.0 < y < 1.0:
            return np.empty(0)
        from scipy.optimize import brentq     # here: scipy.optimize costs ~0.4 s to import

        r = brentq(lambda r: _relief_shape(r) - y, 0.0, 1.0, xtol=1e-17, rtol=1e-15)
        return _one(self.v_relief / r)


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
        try:
            amp = np.atleast_1d(np.asarray(self.amplitudes, dtype=float))
        except (TypeError, ValueError):
            raise ModelError(f"elastomer amplitudes must be a list of numbers, got "
                             f"{self.amplitudes!r}") from None
        for name in ("amplitudes", "storage", "loss"):
            try:
                arr = np.atleast_1d(np.asarray(getattr(self, name), dtype=float))
            except (TypeError, ValueError):
                raise ModelError(f"elastomer {name} must be a list of numbers, got "
                                 f"{getattr(self, name)!r}") from None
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
        parts = sequence_items(self.parts)     # Sum(5) raised TypeError from tuple()
        if not parts or not all(isinstance(p, DamperLaw) for p in parts):
            raise ModelError(f"parts of a Sum law must be a sequence of one or more damper "
                             f"laws, got {self.parts!r}"[:200])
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

    def slope(self, v):
        return sum(p.slope(v) for p in self.parts)

    @property
    def continuous(self) -> bool:
        return all(p.continuous for p in self.parts)

    @property
    def kinks(self):
        return tuple(sorted({k for p in self.parts for k in p.kinks}))

    @property
    def constant_damping(self):
        values = [p.constant_damping for p in self.parts]
        return None if any(c is None for c in values) else sum(values)

    def equivalent_damping(self, v_amplitude):
        if not self.velocity_only:
            return super().equivalent_damping(v_amplitude)
        return sum(p.equivalent_damping(v_amplitude) for p in self.parts)   # linear in F

    def equivalent_damping_derivative(self, v_amplitude):
        if not self.velocity_only:
            return super().equivalent_damping_derivative(v_amplitude)
        return sum(p.equivalent_damping_derivative(v_amplitude) for p in self.parts)

    def to_dict(self) -> dict:
        return {"law": "sum", "parts": [p.to_dict() for p in self.parts]}


_LAWS = {"linear": Linear, "quadratic": Quadratic, "linear_quadratic": LinearQuadratic,
         "coulomb": Coulomb, "smooth_friction": SmoothFriction, "powerlaw": PowerLaw,
         "reliefvalve": ReliefValve, "elastomer": Elastomer, "sum": Sum}
#: spellings accepted on input
_SPELLINGS = {"power": "powerlaw", "power_law": "powerlaw", "relief_valve": "reliefvalve",
              "linearquadratic": "linear_quadratic", "smoothfriction": "smooth_friction",
              "friction": "coulomb"}
#: how deep a ``sum`` law may nest other ``sum`` laws in a file
MAX_DEPTH = 8
_TABLES = ("amplitudes", "storage", "loss")


def _number(law: str, key: str, value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ModelError(f"damper law {law!r}: {key} must be a number, got {value!r}")
    return value


def damper_from_dict(data: dict, *, depth: int = 0) -> DamperLaw:
    """Inverse of :meth:`DamperLaw.to_dict` (``{"law": "quadratic", "g": 1.0}``).

    Every parameter of the law must be given (a file states its laws whole: no
    parameter takes a value the user did not write), each a number (an elastomer's
    ``amplitudes``, ``storage``, ``loss``: lists of numbers); a ``sum`` law's
    ``parts`` are law tables, nested at most :data:`MAX_DEPTH` deep.
    """
    if not isinstance(data, dict):
        raise ModelError(f"a damper law must be a table such as {{law = 'quadratic', g = 1.0}}, "
                         f"got {data!r}")
    data = dict(data)
    law = data.pop("law", None)
    law = _SPELLINGS.get(law, law) if isinstance(law, str) else law
    if law not in _LAWS:
        raise ModelError(f"damper law must be one of {sorted(_LAWS)}, got {law!r}")
    cls = _LAWS[law]
    if cls is Sum:
        return _sum_from_dict(data, depth)
    fields = cls.__dataclass_fields__
    unknown = set(data) - set(fields)
    if unknown:
        raise ModelError(f"damper law {law!r} has no parameter {sorted(unknown)[0]!r}; "
                         f"allowed: {sorted(fields)}")
    missing = [k for k in fields if k not in data]
    if missing:
        raise ModelError(f"damper law {law!r} needs {', '.join(repr(k) for k in missing)} "
                         f"(every parameter of a law is given; allowed: {sorted(fields)})")
    for key, value in data.items():
        if key in _TABLES:
            if not isinstance(value, (list, tuple)) or not value:
                raise ModelError(f"damper law {law!r}: {key} must be a list of numbers, got "
                                 f"{value!r}")
            data[key] = tuple(_number(law, f"{key}[{i}]", v) for i, v in enumerate(value))
        else:
            _number(law, key, value)
    return cls(**data)


def _sum_from_dict(data: dict, depth: int) -> Sum:
    parts = data.pop("parts", None)
    if data:
        raise ModelError(f"a 'sum' law has only 'parts', got also {sorted(data)[0]!r}")
    if not isinstance(parts, (list, tuple)) or not parts:
        raise ModelError(f"a 'sum' law needs 'parts', a list of law tables, got {parts!r}")
    if depth >= MAX_DEPTH:
        raise ModelError(f"'sum' laws nest at most {MAX_DEPTH} deep")
    for i, part in enumerate(parts):
        if not isinstance(part, dict):
            raise ModelError(f"a 'sum' law's parts[{i}] must be a law table such as "
                             f"{{law = 'linear', c = 1.0}}, got {part!r}")
    return Sum(tuple(damper_from_dict(p, depth=depth + 1) for p in parts))
