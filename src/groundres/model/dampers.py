"""Odd, velocity-dependent damper laws F(v) for the landing gear.

In the scaled variables of Eqs. (21)-(23) the paper's hydraulic damper is
``F(x~') = x~' |x~'|`` (coefficient 1: gamma has been scaled out). Other laws are
written in the same scaled variables. Each law is a frozen object with a
vectorised :meth:`DamperLaw.force`, and a ``kind`` code plus a fixed-length
``params`` tuple so compiled kernels (time integration) can evaluate it without
Python objects. Describing functions live in :mod:`groundres.describing`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..validation import check_real

__all__ = [
    "DamperLaw",
    "Linear",
    "Quadratic",
    "Coulomb",
    "PowerLaw",
    "ReliefValve",
    "damper_from_dict",
    "KIND_LINEAR",
    "KIND_QUADRATIC",
    "KIND_COULOMB",
    "KIND_POWER",
    "KIND_RELIEF",
]

KIND_LINEAR, KIND_QUADRATIC, KIND_COULOMB, KIND_POWER, KIND_RELIEF = range(5)


@dataclass(frozen=True)
class DamperLaw:
    """Base class: an odd force-velocity law ``F(v)`` (nondimensional)."""

    kind = -1

    @property
    def params(self) -> tuple[float, float, float]:
        """Three floats read by compiled kernels; meaning depends on ``kind``."""
        raise NotImplementedError

    def force(self, v):
        """Damper force for velocity ``v`` (array_like), same shape as ``v``."""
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
    kind = KIND_LINEAR

    def __post_init__(self):
        object.__setattr__(self, "c", check_real("c", self.c, 0.0))

    @property
    def params(self):
        return (self.c, 0.0, 0.0)

    def force(self, v):
        return self.c * np.asarray(v, dtype=float)


@dataclass(frozen=True)
class Quadratic(DamperLaw):
    """The paper's hydraulic damper ``F = g v |v|`` (Eq. 21 has g = 1)."""

    g: float = 1.0
    kind = KIND_QUADRATIC

    def __post_init__(self):
        object.__setattr__(self, "g", check_real("g", self.g, 0.0, low_open=True))

    @property
    def params(self):
        return (self.g, 0.0, 0.0)

    def force(self, v):
        v = np.asarray(v, dtype=float)
        return self.g * v * np.abs(v)


@dataclass(frozen=True)
class Coulomb(DamperLaw):
    """Dry friction ``F = f sign(v)``."""

    f: float = 1.0
    kind = KIND_COULOMB

    def __post_init__(self):
        object.__setattr__(self, "f", check_real("f", self.f, 0.0, low_open=True))

    @property
    def params(self):
        return (self.f, 0.0, 0.0)

    def force(self, v):
        return self.f * np.sign(np.asarray(v, dtype=float))


@dataclass(frozen=True)
class PowerLaw(DamperLaw):
    """``F = c |v|^p sign(v)``, p > 0 (p = 1 linear, p = 2 quadratic)."""

    c: float = 1.0
    p: float = 2.0
    kind = KIND_POWER

    def __post_init__(self):
        object.__setattr__(self, "c", check_real("c", self.c, 0.0, low_open=True))
        object.__setattr__(self, "p", check_real("p", self.p, 0.0, 10.0, low_open=True))

    @property
    def params(self):
        return (self.c, self.p, 0.0)

    def force(self, v):
        v = np.asarray(v, dtype=float)
        return self.c * np.sign(v) * np.abs(v) ** self.p


@dataclass(frozen=True)
class ReliefValve(DamperLaw):
    """Hydraulic damper with a relief valve: bilinear force-velocity law.

    ``F = c1 v`` for ``|v| <= v_relief``, and beyond the valve's opening
    ``F = sign(v) (c1 v_relief + c2 (|v| - v_relief))``.
    """

    c1: float = 1.0
    v_relief: float = 1.0
    c2: float = 0.1
    kind = KIND_RELIEF

    def __post_init__(self):
        object.__setattr__(self, "c1", check_real("c1", self.c1, 0.0, low_open=True))
        object.__setattr__(self, "v_relief",
                           check_real("v_relief", self.v_relief, 0.0, low_open=True))
        object.__setattr__(self, "c2", check_real("c2", self.c2, 0.0))

    @property
    def params(self):
        return (self.c1, self.v_relief, self.c2)

    def force(self, v):
        v = np.asarray(v, dtype=float)
        a = np.abs(v)
        beyond = self.c1 * self.v_relief + self.c2 * (a - self.v_relief)
        return np.sign(v) * np.where(a <= self.v_relief, self.c1 * a, beyond)


_LAWS = {cls.__name__.lower(): cls for cls in (Linear, Quadratic, Coulomb, PowerLaw, ReliefValve)}


def damper_from_dict(data: dict) -> DamperLaw:
    """Inverse of :meth:`DamperLaw.to_dict` (``{"law": "quadratic", "g": 1.0}``)."""
    from ..errors import ModelError

    data = dict(data)
    law = data.pop("law", None)
    if law not in _LAWS:
        raise ModelError(f"damper law must be one of {sorted(_LAWS)}, got {law!r}")
    cls = _LAWS[law]
    unknown = set(data) - set(cls.__dataclass_fields__)
    if unknown:
        raise ModelError(f"damper law {law!r} has no parameter {sorted(unknown)[0]!r}; "
                         f"allowed: {sorted(cls.__dataclass_fields__)}")
    return cls(**data)
