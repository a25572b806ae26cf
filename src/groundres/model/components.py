"""What the rotorcraft on its gear is made of: the fuselage's matrices and hub participation, the blades, the rotor.

A :class:`Fuselage` is m coordinates q with mass, damping and stiffness
matrices and the hub's in-plane participation T (``(x_h, y_h) = T q``), built
physically (:meth:`Fuselage.physical`: x, y, roll, pitch) or from modes
(:meth:`Fuselage.modal`); a :class:`Rotor` is n >= 2 equally spaced, possibly
dissimilar :class:`Blade`\\ s. :class:`~groundres.model.ground.GroundModel`
assembles them into the equations of motion.

Units are consistent but free: SI for a helicopter, the paper's scaled units
for a nondimensional model.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import ModelError
from ..validation import MAX_BLADES, check_blades, check_int, check_real, sequence_items

#: element targets that are not fuselage coordinates (groundres.model.elements)
RESERVED_TARGETS = ("lag", "hub x", "hub y")

__all__ = ["Blade", "Rotor", "Fuselage", "frozen_array"]


def _matrix(name: str, value) -> np.ndarray:
    """``value`` as a 2-D float array (a scalar as 1 x 1); ModelError naming the fuselage's
    ``name`` for what is no array of numbers (a string raised numpy's ValueError)."""
    try:
        a = np.atleast_2d(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        a = None
    if a is None or a.ndim != 2 or isinstance(value, (str, bytes)):
        raise ModelError(f"fuselage {name} must be a matrix of numbers, got {value!r}"[:200])
    return a


def frozen_array(a) -> np.ndarray:
    """A read-only float copy of ``a`` (the arrays of the frozen models)."""
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a


@dataclass(frozen=True)
class Blade:
    """One lag-hinged blade (SI, or the model's consistent units).

    Parameters
    ----------
    mass : float
        Blade mass m (kg), >= 0.
    first_moment : float
        ``S = int r dm`` about the lag hinge (kg m), > 0.
    inertia : float
        ``I = int r^2 dm`` about the lag hinge (kg m^2), > 0; ``S^2 <= m I``
        when ``mass`` > 0 (a real mass distribution).
    hinge_offset : float
        Lag-hinge distance e from the rotor axis (m), >= 0.
    lag_spring : float
        Lag spring K (N m/rad), >= 0.
    lag_damper : float
        Linear lag damper C (N m s/rad), moment ``C zeta'``, >= 0.
    """

    mass: float
    first_moment: float
    inertia: float
    hinge_offset: float
    lag_spring: float = 0.0
    lag_damper: float = 0.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "mass", check_real("blade mass", self.mass, 0.0))
        set_(self, "first_moment", check_real("blade first_moment", self.first_moment, 0.0,
                                              low_open=True))
        set_(self, "inertia", check_real("blade inertia", self.inertia, 0.0, low_open=True))
        set_(self, "hinge_offset", check_real("blade hinge_offset", self.hinge_offset, 0.0))
        set_(self, "lag_spring", check_real("blade lag_spring", self.lag_spring, 0.0))
        set_(self, "lag_damper", check_real("blade lag_damper", self.lag_damper, 0.0))
        if self.mass > 0 and self.first_moment ** 2 > self.mass * self.inertia * (1 + 1e-12):
            raise ModelError(f"blade first_moment^2 must be <= mass * inertia (S^2 <= m I for a "
                             f"real mass distribution), got S^2 = {self.first_moment ** 2:g} > "
                             f"m I = {self.mass * self.inertia:g}")

    def with_(self, **changes) -> "Blade":
        return replace(self, **changes)

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


@dataclass(frozen=True)
class Rotor:
    """n >= 2 equally spaced blades (blade k at azimuth ``psi + 2 pi k / n``)."""

    blades: tuple

    def __post_init__(self):
        blades = sequence_items(self.blades)        # Rotor(5) raised TypeError
        if not isinstance(self.blades, (tuple, list)):
            raise ModelError(f"rotor blades must be a sequence of groundres Blade objects, "
                             f"got {self.blades!r}"[:200])
        if len(blades) < 2:
            raise ModelError(f"rotor must have at least 2 blades, got {len(blades)}")
        if len(blades) > MAX_BLADES:
            raise ModelError(f"rotor must have at most {MAX_BLADES} blades, got {len(blades)}")
        if not all(isinstance(b, Blade) for b in blades):
            raise ModelError("rotor blades must be groundres Blade objects")
        object.__setattr__(self, "blades", blades)

    @classmethod
    def identical(cls, n_blades: int, blade: Blade) -> "Rotor":
        """``n_blades`` copies of ``blade``."""
        return cls((blade,) * check_blades("n_blades", n_blades))

    @property
    def n_blades(self) -> int:
        return len(self.blades)

    @property
    def is_identical(self) -> bool:
        return all(b == self.blades[0] for b in self.blades[1:])

    @property
    def mass(self) -> float:
        """Total blade mass, kg (carried by the hub)."""
        return float(sum(b.mass for b in self.blades))

    def column(self, name: str) -> np.ndarray:
        """Per-blade values of a :class:`Blade` field, shape (n,)."""
        return np.array([getattr(b, name) for b in self.blades], dtype=float)

    def with_blade(self, k: int, **changes) -> "Rotor":
        """A copy with blade ``k`` changed (e.g. ``lag_damper=0``: a failed damper)."""
        k = check_int("blade", k, 0, self.n_blades - 1)
        blades = list(self.blades)
        blades[k] = blades[k].with_(**changes)
        return Rotor(tuple(blades))

    def with_all(self, **changes) -> "Rotor":
        """A copy with every blade changed."""
        return Rotor(tuple(b.with_(**changes) for b in self.blades))

    def to_dict(self) -> dict:
        return {"blades": [b.to_dict() for b in self.blades]}


@dataclass(frozen=True, eq=False)
class Fuselage:
    """The fuselage on its gear: m coordinates q with ``M q'' + C q' + K q = forces``.

    ``mass``, ``damping``, ``stiffness`` are (m, m) (symmetric; M positive
    definite, C and K semi-definite), without the blades (the assembly adds
    them at the hub); ``hub`` (2, m) maps q to the hub's in-plane displacement
    ``(x_h, y_h) = hub @ q``; ``names`` labels the coordinates. Build it with
    :meth:`physical` (translations x, y, roll, pitch) or :meth:`modal`.
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    hub: np.ndarray
    names: tuple = ()

    def __post_init__(self):
        set_ = object.__setattr__
        m = _matrix("mass", self.mass).shape[0]
        for name in ("mass", "damping", "stiffness"):
            a = _matrix(name, getattr(self, name))
            if a.shape != (m, m):
                raise ModelError(f"fuselage {name} must be a finite ({m}, {m}) matrix, got "
                                 f"shape {a.shape}")
            if not np.all(np.isfinite(a)):      # the shape is right: name what is wrong
                raise ModelError(f"fuselage {name} must be a finite ({m}, {m}) matrix, got "
                                 f"{np.count_nonzero(~np.isfinite(a))} non-finite entries "
                                 f"(the first {a[~np.isfinite(a)][0]})")
            if not np.allclose(a, a.T, rtol=1e-12, atol=0.0):
                raise ModelError(f"fuselage {name} matrix must be symmetric")
            set_(self, name, frozen_array(a))
        hub = _matrix("hub participation", self.hub)
        if hub.size == 2 * m:           # a flat (x row, y row) is taken in that order
            hub = hub.reshape(2, m)
        if hub.shape != (2, m) or not np.all(np.isfinite(hub)):
            raise ModelError(f"fuselage hub participation must be a finite (2, {m}) matrix")
        set_(self, "hub", frozen_array(hub))
        if np.min(np.linalg.eigvalsh(self.mass)) <= 0:
            raise ModelError("fuselage mass matrix must be positive definite")
        for name in ("damping", "stiffness"):
            low = np.min(np.linalg.eigvalsh(getattr(self, name)))
            scale = max(np.max(np.abs(getattr(self, name))), 1e-300)
            if low < -1e-12 * scale:
                raise ModelError(f"fuselage {name} matrix must be positive semi-definite, its "
                                 f"smallest eigenvalue is {low:g}")
        # None or () for q1 .. qm; the items as given otherwise (a number raised TypeError,
        # an array numpy's ambiguous truth, 0 was taken for "no names")
        given = () if self.names is None else self.names
        names = sequence_items(given) or tuple(f"q{j + 1}" for j in range(m))
        if not isinstance(given, (tuple, list)) or len(names) != m or \
                not all(isinstance(n, str) and n for n in names) or len(set(names)) != m:
            raise ModelError(f"fuselage names must be {m} distinct coordinate names "
                             f"(strings), got {self.names!r}"[:200])
        taken = [n for n in names if n in RESERVED_TARGETS]
        if taken:
            # an Element(at="lag") goes to the blades, at="hub x" to the hub's motion: a
            # coordinate of that name could never take an element
            raise ModelError(f"fuselage names must not be {', '.join(map(repr, RESERVED_TARGETS))} "
                             f"(an element's other targets), got {taken[0]!r}")
        set_(self, "names", names)

    @property
    def n_coordinates(self) -> int:
        return self.mass.shape[0]

    @property
    def translations(self) -> tuple:
        """The coordinates whose amplitudes a summary, a table or a figure shows: x and y
        where the fuselage has them (in that order), else its first coordinate."""
        return tuple(c for c in ("x", "y") if c in self.names) or self.names[:1]

    @classmethod
    def physical(cls, *, mass_x: float, stiffness_x: float, damping_x: float = 0.0,
                 mass_y: float | None = None, stiffness_y: float | None = None,
                 damping_y: float = 0.0, roll=None, pitch=None,
                 hub_height: float = 0.0) -> "Fuselage":
        """Translations x (and y) on the gear, optionally roll and pitch about the gear.

        Parameters
        ----------
        mass_x, stiffness_x, damping_x : float
            Fuselage mass moving in x without the blades (kg), gear spring (N/m)
            and linear gear damper (N s/m) in x.
        mass_y, stiffness_y, damping_y : float, optional
            The same in y; without ``mass_y`` the fuselage moves in x only (the
            paper's idealisation).
        roll, pitch : (inertia, stiffness, damping), optional
            Roll (about x) and pitch (about y) inertia (kg m^2), gear rotational
            stiffness (N m/rad) and damping (N m s/rad).
        hub_height : float
            Height h of the hub above the roll/pitch axis (m): roll phi moves the
            hub by ``-h phi`` in y, pitch theta by ``+h theta`` in x.
        """
        def pos(name, v, open_low=True):
            return check_real(name, v, 0.0, low_open=open_low)
        diag_m = [pos("mass_x", mass_x)]
        diag_k = [pos("stiffness_x", stiffness_x, False)]
        diag_c = [pos("damping_x", damping_x, False)]
        names, hub_x, hub_y = ["x"], [1.0], [0.0]
        if mass_y is not None:
            diag_m.append(pos("mass_y", mass_y))
            diag_k.append(pos("stiffness_y", stiffness_x if stiffness_y is None else stiffness_y,
                              False))
            diag_c.append(pos("damping_y", damping_y, False))
            names.append("y")
            hub_x.append(0.0)
            hub_y.append(1.0)
        h = check_real("hub_height", hub_height, 0.0)
        for label, spec, hx, hy in (("roll", roll, 0.0, -h), ("pitch", pitch, h, 0.0)):
            if spec is None:
                continue
            items = sequence_items(spec)         # a number raised TypeError from tuple()
            if len(items) not in (2, 3):
                raise ModelError(f"{label} must be (inertia, stiffness[, damping]), got "
                                 f"{spec!r}"[:200])
            inertia, stiff, damp = (items + (0.0,))[:3]
            diag_m.append(pos(f"{label} inertia", inertia))
            diag_k.append(pos(f"{label} stiffness", stiff, False))
            diag_c.append(pos(f"{label} damping", damp, False))
            names.append(label)
            hub_x.append(hx)
            hub_y.append(hy)
        return cls(mass=np.diag(diag_m), damping=np.diag(diag_c), stiffness=np.diag(diag_k),
                   hub=np.array([hub_x, hub_y]), names=tuple(names))

    @classmethod
    def modal(cls, *, masses, stiffnesses, dampings, hub_x, hub_y, names=None) -> "Fuselage":
        """Fuselage modes (shake test, finite elements): modal masses (kg), stiffnesses
        (N/m), dampings (N s/m) and each mode's hub displacement per unit modal
        coordinate in x and y (``hub_x``, ``hub_y``, m/m)."""
        m = np.atleast_1d(np.asarray(masses, dtype=float))
        names = names or tuple(f"mode {j + 1}" for j in range(m.size))
        return cls(mass=np.diag(m), damping=np.diag(np.asarray(dampings, dtype=float)),
                   stiffness=np.diag(np.asarray(stiffnesses, dtype=float)),
                   hub=np.array([np.asarray(hub_x, float), np.asarray(hub_y, float)]),
                   names=tuple(names))

    def to_modal(self) -> "Fuselage":
        """The same fuselage in its modes: ``q = Phi eta`` with ``Phi^T K Phi``, ``Phi^T M Phi``
        diagonal (unit modal mass scaled back to the physical masses' order). The
        damping ``Phi^T C Phi`` is kept whole (it is diagonal only for proportional
        damping)."""
        m, k = self.mass, self.stiffness
        lm = np.linalg.cholesky(m)
        inv = np.linalg.inv(lm)
        w2, v = np.linalg.eigh(inv @ k @ inv.T)
        phi = inv.T @ v                                  # M-orthonormal modes
        scale = np.sqrt(np.diag(m).max())
        phi = phi * scale                                # modal masses of the size of M
        sym = (lambda a: 0.5 * (a + a.T))
        return Fuselage(mass=sym(phi.T @ m @ phi), damping=sym(phi.T @ self.damping @ phi),
                        stiffness=sym(phi.T @ k @ phi), hub=self.hub @ phi,
                        names=tuple(f"mode {j + 1}" for j in range(w2.size)))

    def to_dict(self) -> dict:
        return {"mass": self.mass.tolist(), "damping": self.damping.tolist(),
                "stiffness": self.stiffness.tolist(), "hub": self.hub.tolist(),
                "names": list(self.names)}
