"""Nonlinear elements: a damper law acting on one coordinate of a GroundModel.

An :class:`Element` puts a law of :mod:`groundres.model.dampers` on

* a fuselage coordinate (``at = "x"``, ``"y"``, ``"roll"``, ``"pitch"`` or a mode
  name): the generalised force ``F(q_j')`` resists that coordinate's motion (the
  gear dampers), or the hub's motion (``at = "hub x"``, ``"hub y"``: the force
  ``F(x_h')`` at the hub, for a modal fuselage), or
* the lag hinge of one blade (``at = "lag"``, ``blade = k``, 0-based) or of every
  blade (``blade = None``): the moment ``F(zeta_k')`` (the lag dampers).

Laws hold the nonlinear part; the linear lag damper and gear damper of the
model stay in its :class:`~groundres.model.ground.Blade` and
:class:`~groundres.model.ground.Fuselage` (a law with a linear part at small
motion, such as a relief valve, adds it there for the linear analyses:
:func:`linearised`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import ModelError
from .damper_law import DamperLaw
from .dampers import damper_from_dict

__all__ = ["Element", "Target", "element_from_dict", "targets", "linearised",
           "same_laws_on_every_blade"]


@dataclass(frozen=True)
class Element:
    """A nonlinear law on a fuselage coordinate or on blade lag hinges (module docstring)."""

    law: DamperLaw
    at: str
    blade: int | None = None

    def __post_init__(self):
        if not isinstance(self.law, DamperLaw):
            raise ModelError(f"element law must be a damper law, got {self.law!r}")
        if not isinstance(self.at, str) or not self.at:
            raise ModelError(f"element 'at' must name a fuselage coordinate or 'lag', got "
                             f"{self.at!r}")
        if self.blade is not None:
            if self.at != "lag":
                raise ModelError(f"element blade is only for at = 'lag', got at = {self.at!r}")
            if isinstance(self.blade, bool) or not isinstance(self.blade, (int, np.integer)) \
                    or self.blade < 0:
                raise ModelError(f"element blade must be an integer >= 0 (0-based), got "
                                 f"{self.blade!r}")
            object.__setattr__(self, "blade", int(self.blade))

    @property
    def on_blades(self) -> bool:
        return self.at == "lag"

    @property
    def label(self) -> str:
        if self.at != "lag":
            return f"gear {self.at}"
        return "lag, every blade" if self.blade is None else f"lag, blade {self.blade + 1}"

    def to_dict(self) -> dict:
        out = {"at": self.at, "law": self.law.to_dict()}
        if self.blade is not None:
            out["blade"] = self.blade
        return out


@dataclass(frozen=True)
class Target:
    """One expanded element: the law on body vector ``vector`` or on blade ``blade``."""

    law: DamperLaw
    element: int
    vector: np.ndarray | None = None
    blade: int | None = None

    @property
    def on_blade(self) -> bool:
        return self.blade is not None


def element_from_dict(data: dict, where: str = "element") -> Element:
    """``{"at": "y", "law": {...}}`` or ``{"at": "lag", "blade": 2, "law": {...}}``."""
    if not isinstance(data, dict):
        raise ModelError(f"{where} must be a table, got {data!r}")
    data = dict(data)
    unknown = set(data) - {"at", "blade", "law"}
    if unknown:
        raise ModelError(f"{where}: unknown key {sorted(unknown)[0]!r}; allowed: at, blade, law")
    if "at" not in data or "law" not in data:
        raise ModelError(f"{where} needs 'at' (a fuselage coordinate or 'lag') and 'law'")
    try:
        law = damper_from_dict(data["law"]) if isinstance(data["law"], dict) else None
    except ModelError as exc:
        raise ModelError(f"{where} law: {exc}") from None
    if law is None:
        raise ModelError(f"{where} law must be a table such as {{law = 'quadratic', g = 1e5}}, "
                         f"got {data['law']!r}")
    try:
        return Element(law=law, at=data["at"], blade=data.get("blade"))
    except ModelError as exc:
        raise ModelError(f"{where}: {exc}") from None


def _element_error(index: int, where: str, reason: str) -> ModelError:
    """``where: reason``, carrying the element's index and the reason for callers that
    name the element their own way (a model file names its ``[[element]]`` table)."""
    exc = ModelError(f"{where}: {reason}")
    exc.element, exc.reason = index, reason
    return exc


def targets(model) -> tuple:
    """The elements of a GroundModel expanded to single targets, checked against it.

    A fuselage coordinate name gives the unit body vector of that coordinate;
    ``"lag"`` without a blade gives one target per blade.
    """
    names = model.fuselage.names
    n = model.n_blades
    out = []
    for i, e in enumerate(model.elements):
        if e.at == "lag":
            blades = range(n) if e.blade is None else [e.blade]
            for k in blades:
                if k >= n:
                    raise _element_error(i, f"element {i + 1} ({e.label})",
                                         f"blade {k + 1} (index {k}) does not exist on a "
                                         f"{n}-bladed rotor: blades 1..{n} in a model file, "
                                         f"indices 0..{n - 1} in Element(blade=...)")
                out.append(Target(law=e.law, element=i, blade=k))
            continue
        if e.at in ("hub x", "hub y"):
            vec = np.array(model.fuselage.hub[0 if e.at == "hub x" else 1], dtype=float)
            if not np.any(vec):
                # a force on a hub motion no coordinate has would do nothing; the paper's
                # form took such an element for the gear damper in x
                raise _element_error(i, f"element {i + 1}",
                                     f"at = {e.at!r}: no coordinate of this fuselage "
                                     f"({', '.join(names)}) moves the hub in {e.at[-1]}, so "
                                     f"the element would have no effect")
        elif e.at in names:
            vec = np.zeros(len(names))
            vec[names.index(e.at)] = 1.0
        else:
            raise _element_error(i, f"element {i + 1}",
                                 f"at must be 'lag', 'hub x', 'hub y' or a fuselage "
                                 f"coordinate ({', '.join(names)}), got {e.at!r}")
        out.append(Target(law=e.law, element=i, vector=vec))
    return tuple(out)


def _same_law(a, b) -> bool:
    try:
        return a is b or bool(a == b)
    except (TypeError, ValueError):         # a law holding arrays: the same object only
        return False


def same_laws_on_every_blade(model, expanded=None) -> bool:
    """Identical blades carrying the same laws, in the same order, on every blade: the rotor
    is cyclic-symmetric, its equations unchanged by turning it one blade spacing and
    renumbering the blades. ``expanded``: the model's :func:`targets`, when known."""
    if not model.is_identical:
        return False
    per_blade = [[] for _ in range(model.n_blades)]
    for t in (targets(model) if expanded is None else expanded):
        if t.on_blade:
            per_blade[t.blade].append(t.law)
    first = per_blade[0]
    return all(len(laws) == len(first) and all(map(_same_law, laws, first))
               for laws in per_blade[1:])


def linearised(model):
    """The GroundModel with each element's small-motion stiffness and damping added.

    This is the model the linear analyses see. Elements that stick at rest
    (infinite small-motion damping: Coulomb friction, a power law below 1) are
    left out, as are laws without a linear part (the quadratic damper): the
    zero solution's stability is then that of the rest of the model.
    """
    if not model.elements:
        return model
    fus = model.fuselage
    damp, stiff = fus.damping.copy(), fus.stiffness.copy()
    rotor = model.rotor
    changed = False
    for t in targets(model):
        k, c = t.law.small_amplitude()
        k = k if math.isfinite(k) else 0.0
        c = c if math.isfinite(c) else 0.0
        if k == 0.0 and c == 0.0:
            continue
        changed = True
        if t.on_blade:
            b = rotor.blades[t.blade]
            rotor = rotor.with_blade(t.blade, lag_damper=b.lag_damper + c,
                                     lag_spring=b.lag_spring + k)
        else:
            damp += c * np.outer(t.vector, t.vector)
            stiff += k * np.outer(t.vector, t.vector)
    if not changed:
        return model
    # replace, not Fuselage(...): this module knows the model only through its
    # attributes, so that model.ground imports it and not the other way round
    return model.with_fuselage(replace(fus, damping=damp, stiffness=stiff)).with_rotor(rotor)
