"""What the paper's nondimensional rotorcraft is: Tongue's (1984) groups and gear damper law, validated.

:class:`PaperForm` holds the groups of Eqs. (7)-(9) and (21)-(23) (eps, nu0,
n0~, nb~, pb0~, n, kappa) and the landing-gear damper in scaled variables; the
groups' definitions from the dimensional helicopter and the damping convention
are in :mod:`groundres.model.helicopter`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ModelError
from ..validation import check_blades, check_real, sequence_items
from .damper_law import DamperLaw
from .dampers import Quadratic

__all__ = ["PaperForm", "Scales"]


@dataclass(frozen=True)
class Scales:
    """The paper's scales of a model: ``omega~ = Omega / speed`` and ``x~ = length * x``.

    ``speed`` is p0 (rad/s for an SI model, 1 in the paper's scaled units);
    ``length`` is gamma = c_h / M (1/m for an SI model with the hydraulic gear
    damper, 1 in scaled units, None where the model has no paper form).
    """

    speed: float
    length: float | None = None


@dataclass(frozen=True)
class PaperForm:
    """The nondimensional model of Tongue (1984), Eqs. (7)-(9) and (21)-(23).

    Every parameter is a nondimensional group; :class:`~groundres.model.helicopter.Helicopter`
    converts to and from SI (``to_paper``, ``from_paper``); a model is built from it by
    :meth:`GroundModel.from_paper <groundres.model.ground.GroundModel.from_paper>`.

    Parameters
    ----------
    epsilon : float
        Hinged mass ratio ``n S^2 / (2 I M)``, in (0, 1).
    nu0 : float
        Centrifugal lag-stiffness parameter, ``nu0^2 = l_vh S / I``; >= 0.
    n0 : float
        Nondimensional linear fuselage damping ``n0~``; >= 0.
    nb : float
        Nondimensional blade lag damping ``nb~`` (nominal, all blades); >= 0.
    pb0 : float, optional
        Nondimensional nonrotating lag frequency ``p_b0 / p_0`` (lag spring); >= 0.
        The paper's analysis has no lag spring (0).
    n_blades : int, optional
        Number of blades n >= 2. Enters the multiblade equations only through
        ``epsilon``; the individual-blade equations need it.
    blade_damping : tuple of float, optional
        Per-blade ``nb~`` for a dissimilar rotor (one entry per blade). ``None``
        means every blade has ``nb``.
    kappa : float, optional
        ``gamma S / M`` (> 0): the scale of blade angles, ``xi = xi~ / kappa``.
        Needed only by the nonlinear individual-blade equations and for blade
        angles in degrees; ``None`` if unknown.
    damper : DamperLaw, optional
        The nonlinear landing-gear damper in scaled variables; the paper's
        hydraulic damper ``x~'|x~'|`` by default.
    """

    epsilon: float
    nu0: float
    n0: float
    nb: float
    pb0: float = 0.0
    n_blades: int = 4
    blade_damping: tuple[float, ...] | None = None
    kappa: float | None = None
    damper: DamperLaw = field(default_factory=Quadratic)

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "epsilon", check_real("epsilon", self.epsilon, 0.0, 1.0,
                                         low_open=True, high_open=True))
        set_(self, "nu0", check_real("nu0", self.nu0, 0.0))
        set_(self, "n0", check_real("n0", self.n0, 0.0))
        set_(self, "nb", check_real("nb", self.nb, 0.0))
        set_(self, "pb0", check_real("pb0", self.pb0, 0.0))
        set_(self, "n_blades", check_blades("n_blades", self.n_blades))
        if self.blade_damping is not None:
            values = sequence_items(self.blade_damping)    # 0.05 raised TypeError from tuple()
            if not values:
                raise ModelError(f"blade_damping must be a sequence of one nb~ per blade "
                                 f"(n_blades = {self.n_blades}), got "
                                 f"{self.blade_damping!r}"[:200])
            if len(values) != self.n_blades:
                raise ModelError(
                    f"blade_damping must have one entry per blade (n_blades = "
                    f"{self.n_blades}), got {len(values)} entries")
            set_(self, "blade_damping", tuple(
                check_real(f"blade_damping of blade {k + 1}", v, 0.0) for k, v in enumerate(values)))
        if self.kappa is not None:
            set_(self, "kappa", check_real("kappa", self.kappa, 0.0, low_open=True))
        if not isinstance(self.damper, DamperLaw):
            raise ModelError(f"damper must be a groundres DamperLaw, got {self.damper!r}")

    # -- derived quantities -------------------------------------------------
    @property
    def blade_dampings(self) -> np.ndarray:
        """Per-blade ``nb~`` as an array of shape (n_blades,)."""
        if self.blade_damping is None:
            return np.full(self.n_blades, self.nb)
        return np.asarray(self.blade_damping, dtype=float)

    @property
    def is_isotropic(self) -> bool:
        """True when all blades are identical (the multiblade transform holds exactly)."""
        return self.blade_damping is None or bool(np.all(self.blade_dampings == self.nb))

    def omega_s2(self, omega):
        """``omega_s~^2 = pb0~^2 + omega~^2 (nu0^2 - 1)`` (after Eq. 9)."""
        omega = np.asarray(omega, dtype=float)
        return self.pb0 ** 2 + omega ** 2 * (self.nu0 ** 2 - 1.0)

    def omega_b2(self, omega):
        """Rotating lag frequency squared, ``pb0~^2 + nu0^2 omega~^2``."""
        omega = np.asarray(omega, dtype=float)
        return self.pb0 ** 2 + self.nu0 ** 2 * omega ** 2

    def require_isotropic(self, what: str) -> None:
        """Raise ModelError if the blades differ: ``what`` needs the multiblade transform."""
        if not self.is_isotropic:
            raise ModelError(
                f"blade_damping differs between blades ({', '.join(f'{float(v):g}' for v in self.blade_dampings)}): "
                f"{what} needs identical blades; use the individual-blade (Floquet) analysis")

    def require_kappa(self, what: str) -> float:
        """Return ``kappa`` or raise ModelError naming ``what`` needs it."""
        if self.kappa is None:
            raise ModelError(f"kappa (= gamma S / M) must be given (> 0) for {what}, got None")
        return self.kappa

    def with_(self, **changes) -> "PaperForm":
        """A copy with some parameters changed (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict:
        """Plain-JSON representation (the damper as its name and parameters)."""
        return {
            "epsilon": self.epsilon, "nu0": self.nu0, "n0": self.n0, "nb": self.nb,
            "pb0": self.pb0, "n_blades": self.n_blades,
            "blade_damping": None if self.blade_damping is None else list(self.blade_damping),
            "kappa": self.kappa, "damper": self.damper.to_dict(),
        }
