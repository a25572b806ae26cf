"""The parameter set of Tongue (1984), Figs. 9-13, inferred from the text.

The paper does not print epsilon, nu0 or n0~ behind Figs. 9-13 (pb0 = 0: "in
this analysis the spring is absent"). They are fitted here to its sharp
quantitative statements, with nb~ = 0.04 (the Fig. 12 case):

1. the branches join for nb~ between 0.036 and 0.037 (root solve: junction
   nb~ = 0.0365; the junction does not depend on n0~, see :mod:`groundres.nonlinear.junction`);
2. for nb~ = 0.04 "zero is the only solution from about omega~ = 1.8 up to 3.1":
   the left branch's last fold (A) and the right branch's first fold;
3. "the zero solution is stable for all omega~ above about 1.6": the linear
   upper stability limit omega~_2.

With (1) solved exactly for epsilon given nu0, the three "about" values (read
off the figures, so each is taken as +-0.05) are fitted in least squares over
(nu0, n0~). Items 2 do not depend on n0~ either, so they fix nu0 and item 3
fixes n0~. Reproduce the fit with::

    python -c "from groundres.paper.parameters import fit_paper_parameters as f; print(f())"

Statement table (regenerate with :func:`statement_rows`; see also
``docs/polynomial_cycles.md``):

======================================================  ============  ==========
statement                                               paper         reproduced
======================================================  ============  ==========
junction nb~ (Figs. 9, 12)                              0.036-0.037   0.03650
nb~ = 0.04: left branch ends (zero-only gap from)       ~1.8          1.874
nb~ = 0.04: right branch starts (gap up to)             ~3.1          3.055
zero solution stable above (omega~_2, nb~ = 0.04)       ~1.6          1.641
nu0^2 of order 0.1                                      ~0.1          0.0609
======================================================  ============  ==========

Fitted values: epsilon = 0.03974191, nu0 = 0.24673004, n0~ = 0.02477575 (the
centre of the admissible n0~ interval [0.01829, 0.03126]), nb~ = 0.04, pb0 = 0.

The remaining qualitative statements (single hump at nb~ = 0.2, gradual end
at 0.10, triple-valued at 0.04, abrupt end at 0.037, joined at 0.036, the
right branch starting lower at 0.037, X~ ~ 1/omega~ on the unstable branch,
Fig. 13 independent of n0~ and nearly linear) are checked by
:func:`statement_rows` and ``tests/paper/test_parameters.py``. The dimensional
statements (1.3 cm and 2 deg at nb~ = 0.2) fix the two scales gamma and kappa
(:mod:`groundres.paper.scales`; kappa = 0.46 is shipped); the nb~ = 0.02 ranges
then check them: 0.32 m against 0.3 m, but 762 deg against 360 deg.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ..numerics.newton import newton
from ..model.paper_form import PaperForm
from ..linear.eigen import paper_bands
from ..status import Status

__all__ = ["TONGUE1984", "PaperFit", "fit_paper_parameters", "paper_features", "StatementRow",
           "statement_rows", "omega2", "linear_band_edges",
           "NB_JUNCTION_TARGET", "TARGETS"]

#: Mid-point of the paper's "between 0.036 and 0.037".
NB_JUNCTION_TARGET = 0.0365
#: The "about" values fitted in least squares: (name, value, precision).
TARGETS = (("omega_left_end", 1.8, 0.05), ("omega_right_start", 3.1, 0.05),
           ("omega2", 1.6, 0.05))

#: The Tongue (1984) set: epsilon, nu0 and n0~ as printed by :func:`fit_paper_parameters`
#: (tests/paper re-fits them and fails if the fit and these constants drift apart);
#: nb~ = 0.04 is the Fig. 12 case and kappa = gamma S / M = 0.46 comes from the paper's
#: dimensional ranges (:func:`groundres.paper.infer_scales`). The built-in example
#: ``tongue1984`` (``groundres/data/tongue1984.toml``) holds the same values
#: (tests/test_io.py).
TONGUE1984 = PaperForm(epsilon=0.03974191, nu0=0.24673004, n0=0.02477575, nb=0.04, pb0=0.0,
                       n_blades=4, kappa=0.46)


@dataclass(frozen=True)
class PaperFit:
    """Result of :func:`fit_paper_parameters`.

    ``status``: ``CONVERGED``, or ``FAILED`` when the nu0 fit did not converge or
    the admissible n0 interval is empty (``message`` says which).
    """

    epsilon: float
    nu0: float
    n0: float
    features: dict
    residuals: tuple
    status: Status
    message: str
    nfev: int

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        return {"epsilon": self.epsilon, "nu0": self.nu0, "n0": self.n0,
                "features": dict(self.features), "residuals": list(self.residuals),
                "success": self.success, "message": self.message, "nfev": self.nfev,
                "status": self.status.code}


def linear_band_edges(model: PaperForm, omega_range=(0.2, 8.0), count=200) -> list:
    """Speeds where the zero solution changes stability (Eqs. 7-9), ascending.

    The interior edges of :func:`groundres.linear.unstable_bands` on a grid of
    ``count`` speeds (edges root-found to 1e-12).
    """
    bands = paper_bands(model, *omega_range, n_grid=count)
    return sorted([b.low for b in bands if not b.open_low]
                  + [b.high for b in bands if not b.open_high])


def omega2(model: PaperForm) -> float:
    """The linear upper stability limit: the first speed where the zero solution
    becomes stable again (upper edge of the first band), NaN if none."""
    for band in paper_bands(model, 0.2, 8.0, n_grid=200):
        if not band.open_high:
            return band.high
    return float("nan")


def _fold_newton(model, seed):
    """Fold in omega~ of the curve at fixed nb: H = H_a = 0 in (a, w) (Newton)."""
    from ..nonlinear.junction import junction_system

    fun, jac = junction_system(model.epsilon, model.nu0, model.pb0)
    nb = model.nb
    res = newton(lambda z: fun(np.array([z[0], z[1], nb]))[:2], seed,
                 lambda z: jac(np.array([z[0], z[1], nb]))[:2, :2], xtol=1e-13, maxiter=50)
    return res.x if res.success else np.array([np.nan, np.nan])


def _gap_folds(model):
    """(a, w) of fold A (left branch's largest-omega fold) and the right branch's first fold."""
    from ..nonlinear.polynomial_branches import branch_diagram

    d = branch_diagram(model, (0.5, 8.0), n_seeds=16)
    spans = sorted(((b.omega_span, b) for b in d.branches), key=lambda t: t[0][0])
    left, right = spans[0][1], spans[1][1] if len(spans) > 1 else None
    fa = max(left.folds, key=lambda f: f.omega) if left.folds else None
    fr = min(right.folds, key=lambda f: f.omega) if right is not None and right.folds else None
    return (None if fa is None else (fa.frequency, fa.omega),
            None if fr is None else (fr.frequency, fr.omega))


def _folds_from(model, seeds):
    return tuple(np.array([np.nan, np.nan]) if sd is None else _fold_newton(model, sd)
                 for sd in seeds)


def paper_features(model: PaperForm, seeds=None) -> dict:
    """The fitted quantities at ``model`` (nb taken from the model)."""
    from ..nonlinear.junction import branch_junction

    fa, fr = _folds_from(model, _gap_folds(model) if seeds is None else seeds)
    if seeds is not None and not np.all(np.isfinite(np.r_[fa, fr])):
        fa, fr = _folds_from(model, _gap_folds(model))       # the seeds were too far
    edges = linear_band_edges(model)
    return {"nb_junction": branch_junction(model).nb,
            "omega_left_end": float(fa[1]), "left_end_frequency": float(fa[0]),
            "omega_right_start": float(fr[1]), "right_start_frequency": float(fr[0]),
            "omega1": edges[0] if edges else np.nan, "omega2": omega2(model),
            "seeds": (tuple(fa), tuple(fr))}


def _epsilon_for(nu0, target=NB_JUNCTION_TARGET):
    from ..nonlinear.junction import branch_junction

    def f(e):
        return branch_junction(PaperForm(epsilon=e, nu0=nu0, n0=0.0, nb=0.0)).nb - target
    return brentq(f, 1e-3, 0.9, xtol=1e-13)


def _fit_nu0(bracket=(0.18, 0.32)):
    """Stage 1: nu0 (epsilon slaved to the junction) from the two gap ends (1-D least squares)."""
    mid = 0.5 * (bracket[0] + bracket[1])
    model0 = PaperForm(epsilon=_epsilon_for(mid), nu0=mid, n0=0.0, nb=0.04)
    state = {"seeds": _gap_folds(model0)}

    def cost(nu0):
        model = PaperForm(epsilon=_epsilon_for(nu0), nu0=nu0, n0=0.0, nb=0.04)
        feats = paper_features(model, state["seeds"])
        state["seeds"] = feats["seeds"]
        return float(sum(((feats[k] - v) / tol) ** 2 for k, v, tol in TARGETS[:2]))

    return minimize_scalar(cost, bounds=bracket, method="bounded",
                           options={"xatol": 1e-10})


def _n0_interval(model):
    """Stage 2: the n0 range where omega2 is within 0.05 of 1.6 AND the bottom branch
    of the triple-valued response exists (fold C at X > 0, i.e. n0 < c(C) / 2)."""
    from ..nonlinear.curve import curve_damping
    from ..nonlinear.polynomial_branches import branch_diagram

    d = branch_diagram(model.with_(n0=0.0), (0.5, 8.0), n_seeds=16)
    left = min(d.branches, key=lambda b: b.omega_span[0])
    fc = min(left.folds, key=lambda f: f.omega)
    n0_max = 0.5 * float(curve_damping(fc.frequency, fc.omega, model.nb, model.epsilon,
                                       model.nu0, model.pb0))
    name, value, tol = TARGETS[2]

    def excess(n0):
        return omega2(model.with_(n0=n0)) - (value + tol)
    floor = 0.002                          # n0 -> 0 leaves the fuselage mode undamped
    n0_lo = floor if excess(floor) <= 0 else (
        brentq(excess, floor, n0_max, xtol=1e-12) if excess(n0_max) < 0 else n0_max)
    return n0_lo, n0_max


def fit_paper_parameters(nu0_bracket=(0.18, 0.32)) -> PaperFit:
    """Fit (epsilon, nu0, n0~) to the paper's statements (module docstring).

    Stage 1: nu0 by least squares on the gap ends (weights 1/0.05), epsilon
    by a root solve of junction nb = 0.0365. Stage 2: n0 is not pinned by
    omega2 = 1.6 alone (omega2 >= the speed of fold C, 1.632, whatever n0):
    every n0 in an interval meets "omega2 ~ 1.6" within 0.05 and keeps the
    bottom branch (triple-valued response); the centre of the interval is taken.
    """
    sol = _fit_nu0(nu0_bracket)
    nu0 = float(sol.x)
    eps = _epsilon_for(nu0)
    n0_lo, n0_max = _n0_interval(PaperForm(epsilon=eps, nu0=nu0, n0=0.0, nb=0.04))
    n0 = 0.5 * (n0_lo + n0_max)
    feats = paper_features(PaperForm(epsilon=eps, nu0=nu0, n0=n0, nb=0.04))
    feats.pop("seeds")
    feats["n0_interval"] = (n0_lo, n0_max)
    res = tuple(float((feats[k] - v) / tol) for k, v, tol in TARGETS)
    message = str(getattr(sol, "message", ""))
    if not n0_lo < n0_max:
        message = f"empty n0 interval [{n0_lo:g}, {n0_max:g}]; {message}"
    ok = bool(sol.success) and n0_lo < n0_max
    return PaperFit(epsilon=eps, nu0=nu0, n0=n0, features=feats, residuals=res,
                    status=Status.CONVERGED if ok else Status.FAILED, message=message,
                    nfev=int(sol.nfev))


# -- the statement table ---------------------------------------------------------------
@dataclass(frozen=True)
class StatementRow:
    """One quantitative or qualitative statement of the paper and what is reproduced."""

    statement: str
    paper: str
    reproduced: str
    holds: bool | None          # None: not checkable without data the paper omits

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def statement_rows(model: PaperForm = TONGUE1984) -> tuple:
    """Each statement of the paper (PAPER_NOTES "Quantitative statements") checked at ``model``.

    Tolerances: the "about" values +-0.1 (read off figures), the junction
    interval exactly, the asymptotic exponent -1 +- 0.02.
    """
    from ..nonlinear.polynomial_branches import branch_diagram
    from ..nonlinear.junction import branch_junction

    rows = []
    jn = branch_junction(model)
    rows.append(StatementRow("branches join for nb~ between 0.036 and 0.037 (Figs. 9, 12)",
                             "0.036-0.037", f"{jn.nb:.5f}", 0.036 < jn.nb < 0.037))
    diagrams = {nb: branch_diagram(model.with_(nb=nb), (0.5, 8.0)) for nb in
                (0.2, 0.1, 0.04, 0.037, 0.036)}
    rows += _gap_rows(model, diagrams[0.04])
    rows += _shape_rows(model, diagrams)
    rows += _asymptotic_rows(model)
    rows.append(StatementRow("nu0^2 of order 0.1 (modern helicopters)", "~0.1",
                             f"{model.nu0 ** 2:.4f}", 0.03 <= model.nu0 ** 2 <= 0.3))
    rows += _dimensional_rows(model)
    return tuple(rows)


def _dimensional_rows(model):
    """The ranges at nb~ = 0.2 fix gamma and kappa; those at nb~ = 0.02 check them."""
    from .scales import infer_scales

    sc = infer_scales(model)
    return [
        StatementRow("nb~ = 0.20: 0-1.3 cm, 0-2 deg (fixes gamma, kappa)", "1.3 cm / 2 deg",
                     f"gamma = {sc.gamma:.2f} 1/m, kappa = {sc.kappa:.3f}", None),
        StatementRow("nb~ = 0.02: fuselage 0 to 0.3 m (check)", "0.3 m",
                     f"{sc.check_x_m:.3f} m", abs(sc.check_x_m / 0.3 - 1) < 0.15),
        StatementRow("nb~ = 0.02: blade lag 0 to 360 deg (check)", "360 deg",
                     f"{sc.check_lag_deg:.0f} deg (factor {sc.check_lag_deg / 360:.1f})",
                     False),
    ]


def _spans(diagram):
    return sorted(b.omega_span for b in diagram.branches)


def _gap_rows(model, d04):
    spans = _spans(d04)
    lo, hi = spans[0][1], spans[1][0] if len(spans) > 1 else np.nan
    w2 = omega2(model.with_(nb=0.04))
    ws = np.linspace(hi + 0.05, 8.0, 12)
    coexist = all(_kinds(model.with_(nb=0.04), w) == (True, False) for w in ws)
    return [
        StatementRow("nb~ = 0.04: zero the only solution from about", "1.8", f"{lo:.3f}",
                     abs(lo - 1.8) <= 0.1),
        StatementRow("... up to about", "3.1", f"{hi:.3f}", abs(hi - 3.1) <= 0.1),
        StatementRow("above it a stable and an unstable cycle coexist", "yes",
                     "yes" if coexist else "no", coexist),
        StatementRow("zero solution stable for all omega~ above about (nb~ = 0.04)", "1.6",
                     f"{w2:.3f}", abs(w2 - 1.6) <= 0.1
                     and len(linear_band_edges(model.with_(nb=0.04))) == 2),
    ]


def _kinds(model, w):
    from ..nonlinear.polynomial import polynomial_cycles

    return tuple(sorted((c.stable for c in polynomial_cycles(model, w)), reverse=True))


def _left(d):
    return min(d.branches, key=lambda b: b.omega_span[0])


def _shape_rows(model, ds):
    b20, b10, b04, b037, b036 = (_left(ds[nb]) for nb in (0.2, 0.1, 0.04, 0.037, 0.036))
    band20 = linear_band_edges(model.with_(nb=0.2))
    right20 = min((b.omega_span[0] for b in ds[0.2].branches if b is not b20), default=np.inf)
    hump = (not b20.folds and abs(b20.omega_span[0] - band20[0]) < 1e-6
            and abs(b20.omega_span[1] - band20[1]) < 1e-6)
    w2_04 = omega2(model.with_(nb=0.04))
    fold_a = max(f.omega for f in b04.folds) if b04.folds else np.nan
    w2_037 = omega2(model.with_(nb=0.037))
    r04, r037 = (min((b.omega_span[0] for b in ds[nb].branches
                      if b.omega_span[0] > 2.0), default=np.nan) for nb in (0.04, 0.037))
    return [
        StatementRow("nb~ = 0.20: single hump inside the linear band (Fig. 9)",
                     "hump on [w1, w2]",
                     f"hump on [{b20.omega_span[0]:.3f}, {b20.omega_span[1]:.3f}], no fold; "
                     + ("no other branch up to omega 8" if np.isinf(right20)
                        else f"next branch from omega {right20:.2f}"), hump),
        StatementRow("nb~ = 0.10: larger, gradual end at w2", "no fold",
                     f"max X {b10.amplitude.max():.3f} > {b20.amplitude.max():.3f}, "
                     f"{len(b10.folds)} folds",
                     b10.amplitude.max() > b20.amplitude.max() and not b10.folds),
        StatementRow("nb~ = 0.04: triple valued, beyond w2", "fold A > w2",
                     f"folds at {sorted(round(f.omega, 3) for f in b04.folds)}, "
                     f"w2 = {w2_04:.3f}", len(b04.folds) == 2 and fold_a > w2_04),
        StatementRow("nb~ = 0.037: abrupt end beyond w2", "fold > w2",
                     f"ends at fold {b037.omega_span[1]:.3f} > w2 = {w2_037:.3f}",
                     bool(b037.folds) and b037.omega_span[1] > w2_037),
        StatementRow("lowering nb~ 0.04 -> 0.037 lowers the right branch start (A -> B)",
                     "lower", f"{r04:.3f} -> {r037:.3f}", r037 < r04),
        StatementRow("nb~ = 0.036: branches joined (persist for all larger omega~)",
                     "joined", f"branch on [{b036.omega_span[0]:.3f}, "
                     f"{b036.omega_span[1]:.3f}]", b036.omega_span[1] >= 8.0 - 1e-9),
    ]


def _asymptotic_rows(model):
    from ..nonlinear.polynomial import polynomial_cycles

    ws = np.array([20.0, 200.0])
    xs = [min(c.amplitude for c in polynomial_cycles(model, w) if not c.stable) for w in ws]
    slope = float(np.diff(np.log(xs))[0] / np.diff(np.log(ws))[0])
    return [StatementRow("unstable branch X~ ~ 1/omega~ as omega~ -> infinity (Fig. 12)",
                         "exponent -1", f"exponent {slope:.4f} (omega 20 -> 200)",
                         abs(slope + 1) <= 0.02)]
