"""The basin threshold: how large a disturbance must be to reach the large limit cycle.

Where an unstable and a stable limit cycle coexist (Tongue 1984, Fig. 12, right
branch), the unstable cycle separates the basin of the stable zero solution
from that of the large stable cycle. The paper: "a progressively smaller
perturbation to the system is required to drive the oscillation amplitude from
zero, through the unstable locus and to the stable, high amplitude solution
locus", because the unstable locus falls like ``X~ ~ 1/omega~``.

A start ``y(0) = s * shape`` is simulated with the exact Eqs. (21)-(23)
(compiled integrator, :func:`groundres.numerics.integrate.solve_batch`); its outcome is
``"decays"`` when the fuselage motion over the last periods is below
``decay_fraction`` of the unstable DF amplitude, ``"grows"`` when it is above
the geometric mean of the unstable and stable DF amplitudes, otherwise
``"undecided"``. The critical scale is found by bisection
(:func:`groundres.numerics.intervals.bisect_outcome`, on the scale itself), one batch
over all speeds per bisection step. Two perturbation shapes:

``"lco"``
    the unstable DF cycle's own state ``(Re(mode), Re(i a mode))``: the
    critical scale is close to 1, the critical amplitude is ``s* X~_u``;
``"x0"``
    the fuselage displaced by ``s`` with everything else at rest (the
    ``--init x0=VALUE`` start of the CLI): the critical amplitude is ``s*``;
``"eta0"``
    the blade cyclic coordinate eta~ displaced by ``s``, everything else at rest.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..validation import check_real, check_speeds
from ..errors import ModelError
from ..nonlinear.polynomial import polynomial_cycles
from ..model.paper_form import PaperForm
from ..numerics.intervals import bisect_outcome
from ..status import RowsOutcome, Status
from .orbits import df_seed
from .equations import mbc_params
from .kernel import integrate_batch

__all__ = ["BasinThreshold", "ThresholdResult", "basin_threshold", "classify_starts", "coexisting_pair", "OUTCOMES"]

OUTCOMES = ("decays", "grows", "undecided", "failed")


@dataclass(frozen=True)
class BasinThreshold(RowsOutcome):
    """The smallest perturbation reaching the large cycle, per speed (arrays (m,)).

    Attributes
    ----------
    omega : ndarray
        Rotor speeds omega~.
    shape : str
        ``"lco"`` or ``"x0"``.
    critical_scale : ndarray
        Bisected scale s* (NaN where it failed); the bracket half-width is
        below ``rel_tol * s*``.
    critical_amplitude : ndarray
        Fuselage displacement of the critical start: ``s* X~_u`` for ``"lco"``,
        ``s*`` for ``"x0"``.
    unstable_amplitude, stable_amplitude : ndarray
        DF amplitudes of the unstable and the large stable cycle.
    statuses : tuple of Status
        Per speed: ``SUCCESS``, ``NOT_APPLICABLE`` (no unstable cycle below a
        stable one), ``FAILED`` (no bracket, or a start neither grew nor decayed) or
        ``MAX_ITERATIONS`` (bracket still wider than ``rel_tol`` after ``max_iter`` steps).
    messages : tuple of str
        Per speed: ``"ok"`` or the reason.
    status : Status
        ``SUCCESS`` when every speed succeeded, else ``FAILED``.
    success : bool
        ``status.success``; per speed, :attr:`row_success`.
    message : str
        ``status.message``, or the failed speeds and their reasons.
    """

    omega: np.ndarray
    shape: str
    critical_scale: np.ndarray
    critical_amplitude: np.ndarray
    unstable_amplitude: np.ndarray
    stable_amplitude: np.ndarray
    statuses: tuple
    messages: tuple

    def row_label(self, i: int) -> str:
        return f"omega = {self.omega[i]:.6g}"

    def to_dict(self) -> dict:
        return {"omega": self.omega.tolist(), "shape": self.shape,
                "critical_scale": self.critical_scale.tolist(),
                "critical_amplitude": self.critical_amplitude.tolist(),
                "unstable_amplitude": self.unstable_amplitude.tolist(),
                "stable_amplitude": self.stable_amplitude.tolist(),
                "success": self.row_success.tolist(), "message": list(self.messages),
                "status": self.status.code, "statuses": [s.code for s in self.statuses]}


#: The former name of :class:`BasinThreshold`.
ThresholdResult = BasinThreshold

_UNIT_SHAPES = {"x0": np.array([1.0, 0, 0, 0, 0, 0]), "eta0": np.array([0, 1.0, 0, 0, 0, 0])}


def coexisting_pair(model, omega):
    """(lowest unstable cycle, nearest stable cycle above it) at ``omega``, or None.

    The nearest, not the largest: the lowest unstable cycle bounds the basin of rest,
    and a start just beyond it ends on the next stable cycle up; a larger stable cycle
    lies behind a further unstable one. The bisection classifies a start against this
    pair (it "grows" above the geometric mean of their amplitudes), so the pair must be
    adjacent: with the largest, a start that settled on a nearer stable cycle below
    that mean would stay "undecided" and the speed fail. On the paper's model
    (tongue1984, 300 speeds over omega~ = 0.5 to 8) at most one stable cycle lies above
    the lowest unstable one, so both rules pick the same cycle and no number changes;
    the report's rule for a GroundModel (``report.nonlinear_general._bistable``) is the
    same.
    """
    cycles = polynomial_cycles(model, omega).cycles
    for i, c in enumerate(cycles):
        if not c.stable:
            above = [d for d in cycles[i + 1:] if d.stable]
            if above:
                return c, above[0]
    return None


def _shape_vector(pair, shape):
    if shape == "lco":
        return df_seed(pair[0])[0], pair[0].amplitude
    if shape in _UNIT_SHAPES:
        return _UNIT_SHAPES[shape], 1.0
    raise ModelError(f"shape must be one of {['lco', *_UNIT_SHAPES]}, got {shape!r}")


def classify_starts(model: PaperForm, omegas, starts, x_unstable, x_stable, *,
                    tau: float = 1500.0, decay_fraction: float = 0.5,
                    extensions: int = 3):
    """Outcome of each start (``starts`` shape (m, 6), one speed per row).

    A start near the basin boundary lingers by the unstable cycle for a time
    that grows like ``log(1 / distance) / log(mu)``, long where the unstable
    multiplier ``mu`` is near 1 (next to a fold). Undecided runs are therefore
    continued from where they stopped, by ``tau`` each time, up to
    ``extensions`` times.

    Returns
    -------
    list of str
        One of ``OUTCOMES`` per row.
    """
    omegas = np.atleast_1d(np.asarray(omegas, dtype=float))
    params = np.array([mbc_params(model, w) for w in omegas])
    xu, xs = np.asarray(x_unstable, dtype=float), np.asarray(x_stable, dtype=float)
    out = np.array(["undecided"] * omegas.size, dtype=object)
    state = np.array(starts, dtype=float)
    rows = np.arange(omegas.size)
    for _ in range(extensions + 1):
        # the last 30 time units: several periods of any cycle here (a~ > 0.6)
        res = integrate_batch(params[rows], state[rows], (0.0, tau), rtol=1e-9,
                          atol=1e-12, t_eval=np.linspace(tau - 30.0, tau, 601))
        level = np.abs(res.y[:, :, 0]).max(axis=1)
        out[rows] = np.where(~res.row_success, "failed", np.where(
            level < decay_fraction * xu[rows], "decays",
            np.where(level > np.sqrt(xu[rows] * xs[rows]), "grows", "undecided")))
        state[rows] = res.y_final
        rows = rows[out[rows] == "undecided"]
        if rows.size == 0:
            break
    return [str(o) for o in out]


def _expand(run, end, rows, want, factor, times=7):
    """Multiply ``end[rows]`` by ``factor`` until each start has outcome ``want``."""
    for _ in range(times):
        if not rows:
            break
        rows = [i for i, o in zip(rows, run(end[rows], rows)) if o != want]
        end[rows] *= factor
    return rows


def _bisect(run, lo, hi, idx, rel_tol, max_iter, statuses, msg):
    """Critical scales (NaN where not found) of the rows ``idx``, one batch of runs over
    the rows still open per step; ``statuses``, ``msg`` updated in place."""
    bis = bisect_outcome(lambda x, rows: run(x, idx[rows]), lo[idx], hi[idx], rtol=rel_tol,
                         max_iter=max_iter, outcomes=("decays", "grows"))
    crit = np.full(lo.size, np.nan)
    for i, st, lower, upper, x, o in zip(idx, bis.statuses, bis.lower, bis.upper,
                                         bis.stopped_at, bis.stopped_on):
        if st is Status.CONVERGED:
            crit[i] = 0.5 * (lower + upper)
        elif st is Status.FAILED:
            statuses[i], msg[i] = st, f"start at scale {x:.6g} {o}"
        else:
            statuses[i], msg[i] = st, (f"bracket [{lower:.6g}, {upper:.6g}] after "
                                       f"{max_iter} bisection steps")
    return crit


def basin_threshold(model: PaperForm, omegas, *, shape: str = "lco",
                    bracket=(0.5, 2.0), rel_tol: float = 1e-3, tau: float = 1500.0,
                    max_iter: int = 40) -> BasinThreshold:
    """Bisect the scale of ``shape`` between decay and growth at each speed.

    Parameters
    ----------
    model : PaperForm
    omegas : array_like
        Speeds where the DF predicts an unstable cycle below a stable one;
        others are recorded as failed.
    shape : "lco", "x0" or "eta0"
        Perturbation shape (module docstring).
    bracket : (float, float)
        Initial scales, expected to decay and grow; for ``"x0"`` they multiply
        the unstable DF amplitude. The upper end is doubled (the lower end
        halved), up to 7 times, until the start grows (decays).
    rel_tol : float
        Relative width at which bisection stops.
    tau : float
        Simulated time per start (nondimensional).
    """
    omegas = check_speeds("omegas", omegas)
    rel_tol = check_real("rel_tol", rel_tol, 0.0, 0.5, low_open=True)
    if shape not in ("lco", *_UNIT_SHAPES):
        raise ModelError(f"shape must be one of {['lco', *_UNIT_SHAPES]}, got {shape!r}")
    pairs = [coexisting_pair(model, w) for w in omegas]
    ok = np.array([p is not None for p in pairs])
    xu = np.array([p[0].amplitude if p else np.nan for p in pairs])
    xs = np.array([p[1].amplitude if p else np.nan for p in pairs])
    vec = [(_shape_vector(p, shape) if p else (np.zeros(6), np.nan)) for p in pairs]
    unit = np.array([1.0 if shape == "lco" else u for u in xu])
    lo, hi = float(bracket[0]) * unit, float(bracket[1]) * unit
    msg = ["ok" if p else "no unstable cycle below a stable one at this speed" for p in pairs]
    idx = np.nonzero(ok)[0]

    def run(scales, rows):
        starts = np.array([scales[k] * vec[i][0] for k, i in enumerate(rows)])
        return classify_starts(model, omegas[rows], starts, xu[rows], xs[rows], tau=tau)

    for end, want, factor in ((hi, "grows", 2.0), (lo, "decays", 0.5)):
        bad = _expand(run, end, list(idx), want, factor)
        for i in bad:
            ok[i], msg[i] = False, f"no start {want} within a factor 2^7 of the bracket"
        idx = np.nonzero(ok)[0]
    statuses = [Status.SUCCESS if good else Status.NOT_APPLICABLE if p is None
                else Status.FAILED for good, p in zip(ok, pairs)]
    crit = _bisect(run, lo, hi, idx, rel_tol, max_iter, statuses, msg)
    amp = crit * (xu if shape == "lco" else 1.0)
    statuses = tuple(statuses)
    return BasinThreshold(omega=omegas, shape=shape, critical_scale=crit,
                           critical_amplitude=amp, unstable_amplitude=xu,
                           stable_amplitude=xs, statuses=statuses, messages=tuple(msg))
