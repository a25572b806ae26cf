"""The junction of the exact periodic-orbit branches (Tongue 1984, Figs. 9, 12), solved directly.

The describing function puts the junction of the left and right limit-cycle
branches at a singular point of its curve ``H(a~, omega~) = 0``
(:mod:`groundres.nonlinear.junction`). The exact orbits of Eqs. (21)-(23) solve
the shooting equations (:mod:`groundres.numerics.shooting`)

    F(u, omega~; nb~) = (y(T; y0) - y0, x~'(0)) = 0,     u = (y0 / s, T),

7 equations in the 8 unknowns ``(u, omega~)`` at fixed nb~: at each nb~ the
orbits form curves, the branches. As nb~ falls through the junction value the
left branch's fold and the right branch's fold meet and the arcs reconnect;
there the curves cross, and the 7 x 8 Jacobian ``[F_u F_omega]`` loses rank.
The junction is thus the singular point of the two-parameter problem
``F(u, omega~; nb~) = 0``, solved directly with
:func:`groundres.numerics.singular.singular_point` in ``(u, omega~, nb~, psi)``,
seeded from the describing-function junction (its cycle's state ``Re(mode)``, ``Re(i a
mode)`` seeds ``u``), the shooting in the paper's coordinates of
:class:`~groundres.timedomain.orbits.OrbitField`.

Since ``F_u`` is singular there, the monodromy has the multiplier 1 twice
(``det F_u`` is, up to a nonzero factor, the product of ``mu_i - 1`` over the
nontrivial multipliers; Seydel, *Practical Bifurcation and Stability
Analysis*, Sec. 7.4): the orbit at the junction is neutrally stable.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.dampers import Quadratic
from ..model.ground import GroundModel, as_model
from ..nonlinear.junction import BranchJunction, branch_junction
from ..nonlinear.polynomial import polynomial_cycles
from ..numerics.shooting import shooting_residual
from ..numerics.singular import singular_point
from ..status import Status
from .field import OrbitField
from .orbits import make_orbit

_PHASE_INDEX = 3          # x~'(0) = 0

__all__ = ["ExactJunction", "exact_junction"]


@dataclass(frozen=True)
class ExactJunction:
    """The singular point of the exact orbit branches where they join.

    Attributes
    ----------
    epsilon, nu0, n0, pb0 : float
        The model's inputs (its nb~ is not used).
    nb : float
        Critical blade damping nb~ of the exact equations (21)-(23).
    omega : float
        Rotor speed omega~ of the junction orbit.
    period, frequency : float
        Its period T (nondimensional time) and ``2 pi / T``.
    amplitude : float
        First-harmonic amplitude X~ of x~ (the DF's X~).
    max_abs_x : float
        ``max |x~|`` over the orbit (its half peak-to-peak: the orbit is odd).
    y0 : ndarray, shape (6,)
        State at tau = 0 (``x~'(0) = 0``).
    multipliers : ndarray of complex, shape (5,)
        Nontrivial Floquet multipliers, by decreasing modulus: one of them is ~1.
    trivial_multiplier : complex
    singular_values : ndarray, shape (7,)
        Of ``[F_u F_omega]`` (scaled unknowns) at the junction, descending.
    df_nb, df_omega, df_frequency, df_amplitude : float
        The describing-function junction that seeded the solve.
    success, status, message, iterations, residual
        Newton on the extended system (residual: its max norm).
    """

    epsilon: float
    nu0: float
    n0: float
    pb0: float
    nb: float
    omega: float
    period: float
    frequency: float
    amplitude: float
    max_abs_x: float
    y0: np.ndarray = field(repr=False)
    multipliers: np.ndarray = field(repr=False)
    trivial_multiplier: complex = field(repr=False)
    singular_values: np.ndarray = field(repr=False)
    df_nb: float = np.nan
    df_omega: float = np.nan
    df_frequency: float = np.nan
    df_amplitude: float = np.nan
    success: bool = False
    status: Status = Status.FAILED
    message: str = ""
    iterations: int = 0
    residual: float = np.nan

    @property
    def unit_multiplier_gap(self) -> float:
        """``min |mu - 1|`` over the nontrivial multipliers (0 at a singular point)."""
        return float(np.min(np.abs(self.multipliers - 1.0))) if self.multipliers.size \
            else np.nan

    def to_dict(self) -> dict:
        out = {k: getattr(self, k) for k in (
            "epsilon", "nu0", "n0", "pb0", "nb", "omega", "period", "frequency",
            "amplitude", "max_abs_x", "df_nb", "df_omega", "df_frequency", "df_amplitude",
            "success", "message", "iterations", "residual")}
        out.update(status=self.status.code, y0=self.y0.tolist(),
                   multipliers_abs=np.abs(self.multipliers).tolist(),
                   unit_multiplier_gap=self.unit_multiplier_gap,
                   singular_values=self.singular_values.tolist())
        return out


class _Problem:
    """``G(x, nb) = (F, F_x)`` with ``x = (y0 / s, T, omega~)``, scaled as in orbit_branches."""

    def __init__(self, paper, scale: float):
        self.paper, self.scale, self._fields = paper, scale, {}

    def field(self, nb: float) -> OrbitField:
        if nb not in self._fields:
            if len(self._fields) > 40:
                self._fields.clear()
            self._fields[nb] = OrbitField(GroundModel.from_paper(self.paper.with_(nb=nb)),
                                          "paper")
        return self._fields[nb]

    def __call__(self, x, nb):
        x = np.asarray(x, dtype=float)
        if not (nb > 0 and x[6] > 0 and x[7] > 0):
            return np.full(7, np.nan), np.full((7, 8), np.nan)
        u = x.copy()
        u[:6] *= self.scale
        r, jm, res = shooting_residual(self.field(float(nb)).flow(1.0), u, _PHASE_INDEX)
        if not res.success:
            return np.full(7, np.nan), np.full((7, 8), np.nan)
        jm[:, :6] *= self.scale
        return r / self.scale, jm / self.scale


def _df_state(cycle):
    """The paper's state ``(Re(mode), Re(i a mode))`` at tau = 0 and the period of a DF cycle."""
    mode = np.asarray(cycle.mode)
    return np.concatenate([mode.real, (1j * cycle.frequency * mode).real]), \
        2 * np.pi / cycle.frequency


def _seed_cycle(model, df: BranchJunction):
    """The DF cycle at the DF junction (the two that meet there coincide).

    At the junction itself the frequency polynomial has a double root, which
    rounding may turn into a complex pair (no cycle); then the cycles a relative
    1e-9 of nb~ to either side, one of which has the two nearly coincident ones.
    """
    cycles = ()
    for factor in (1.0, 1.0 - 1e-9, 1.0 + 1e-9):
        cycles = polynomial_cycles(model.with_(nb=df.nb * factor), df.omega).cycles
        if cycles:
            break
    if not cycles:
        return None
    dist = [abs(np.log(c.amplitude / df.amplitude)) + abs(c.frequency - df.frequency)
            for c in cycles]
    return cycles[int(np.argmin(dist))]


def _check_model(model):
    """The paper's form of ``model`` (a GroundModel or a PaperForm), checked."""
    paper = as_model(model).paper
    if paper is None:
        raise ModelError("the exact branch junction is a question of the paper's form (Tongue "
                         "1984, Figs. 9, 12, 13); this model has none")
    paper.require_isotropic("the exact branch junction")
    model = paper
    if not isinstance(model.damper, Quadratic):
        raise ModelError(f"the exact branch junction needs the quadratic gear damper of "
                         f"Eq. (21), got {model.damper.to_dict().get('law', model.damper)!r}")
    return paper


def exact_junction(model, *, seed: BranchJunction | None = None,
                   tol: float = 1e-11, maxiter: int = 30) -> ExactJunction:
    """The blade damping nb~ at which the exact left and right orbit branches join.

    Parameters
    ----------
    model : GroundModel or PaperForm
        A model of the paper's form with identical blades and the quadratic
        damper (Eq. 21), or that form itself; its nb~ is ignored.
    seed : BranchJunction, optional
        The describing-function junction to start from (by default
        :func:`groundres.nonlinear.junction.branch_junction` of ``model``).
    tol : float
        Residual tolerance (max norm) of the extended system, scaled unknowns.
    maxiter : int
        Newton iterations (each costs 19 integrations of the variational
        equations over one period, ~0.4 s).

    Returns
    -------
    ExactJunction
        ``success`` False, with the reason, if the DF junction is missing or
        has no cycle to seed from, or Newton fails.
    """
    model = _check_model(model)
    df = branch_junction(model) if seed is None else seed
    cycle = _seed_cycle(model, df) if df.success and np.isfinite(df.amplitude) else None
    if cycle is None:
        why = (df.message if not (df.success and np.isfinite(df.amplitude))
               else "no describing-function cycle there")
        return _failed(model, df, Status.NOT_FOUND, f"no seed from the DF junction: {why}")
    y0, period = _df_state(cycle)
    scale = float(np.abs(y0).max())
    problem = _Problem(model, scale)
    x0 = np.concatenate([y0 / scale, [period, df.omega]])
    sol = singular_point(problem, x0, df.nb, ftol=tol, maxiter=maxiter,
                         max_relative_step=0.2)
    if not sol.success:
        return _failed(model, df, sol.status, sol.message, sol.iterations, sol.residual)
    return _solved(model, df, problem, sol)


def _solved(model, df, problem, sol) -> ExactJunction:
    x, nb = sol.x, sol.lam
    _, jm = problem(x, nb)
    mono = jm[:6, :6] + np.eye(6)          # the scalings cancel in this block
    y0 = x[:6] * problem.scale
    orbit = make_orbit(problem.field(float(nb)), x[7], y0, x[6], mono, Status.CONVERGED,
                       "junction")
    return ExactJunction(
        epsilon=model.epsilon, nu0=model.nu0, n0=model.n0, pb0=model.pb0, nb=float(nb),
        omega=orbit.speed, period=orbit.period, frequency=float(orbit.frequency),
        amplitude=float(orbit.harmonics[0]), max_abs_x=orbit.amplitudes["x"], y0=y0,
        multipliers=orbit.multipliers, trivial_multiplier=orbit.trivial_multiplier,
        singular_values=sol.singular_values, df_nb=df.nb, df_omega=df.omega,
        df_frequency=df.frequency, df_amplitude=df.amplitude, success=True,
        status=sol.status, message="junction found", iterations=sol.iterations,
        residual=sol.residual)


def _failed(model, df, status, message, iterations=0, residual=np.nan) -> ExactJunction:
    nan = float("nan")
    return ExactJunction(
        epsilon=model.epsilon, nu0=model.nu0, n0=model.n0, pb0=model.pb0, nb=nan,
        omega=nan, period=nan, frequency=nan, amplitude=nan, max_abs_x=nan,
        y0=np.full(6, nan), multipliers=np.zeros(0, complex), trivial_multiplier=complex(nan),
        singular_values=np.full(7, nan), df_nb=df.nb, df_omega=df.omega,
        df_frequency=df.frequency, df_amplitude=df.amplitude, success=False, status=status,
        message=message, iterations=iterations, residual=residual)
