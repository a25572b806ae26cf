"""Model updating: the model-file keys that make the predicted modes the measured ones.

The measured modes (frequency ``w_d`` and decay rate ``sigma`` of each, with their
standard errors, at each record's rotor speed) are matched to the model's predicted
modes at the same speed (the assignment that minimises the summed relative pole
distances ``|s_measured - s_predicted| / |s_measured|``, Hungarian algorithm, redone at
every trial model so a mode is always compared with its nearest prediction; a
measured mode further than 30 % from every prediction is left out). The keys (each
positive, varied as ``ln`` of its value) minimise

    sum_modes ((w_pred - w_meas) / se_w)^2 + ((sigma_pred - sigma_meas) / se_sigma)^2

by :func:`scipy.optimize.least_squares`. The covariance of the keys is ``(J^T J)^-1``
of the normalised residuals, scaled by the Birge ratio ``chi^2 / dof`` when that exceeds 1
(the model cannot fit the data to within their errors: the errors are then taken as
understated by that factor); the standard errors and the correlations between the keys
follow.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from ..errors import ModelError
from ..model.paper_form import PaperForm
from ..numerics.threads import single_blas_thread
from ..status import Status
from .model_link import assign_poles, helicopter_of, key_value, model_with, predicted_modes

__all__ = ["ModelFit", "fit_model", "measured_modes", "match_modes"]

#: a measured mode further than this from every prediction (relative) is not used
_MATCH = 0.3


def measured_modes(identifications) -> list:
    """``(speed, pole, se_frequency, se_decay_rate, source)`` of every identified mode of
    the identifications that have a rotor speed."""
    out = []
    for ident in identifications:
        if ident.speed is None:
            continue
        for m in ident.modes:
            out.append((float(ident.speed), m.pole, m.frequency.std_error,
                        m.decay_rate.std_error, ident.source))
    return out


def match_modes(poles, predicted) -> list:
    """``[(i, j)]``: measured pole i matched to predicted pole j (module docstring)."""
    poles = np.asarray(poles, dtype=complex)
    predicted = np.asarray(predicted, dtype=complex)
    if poles.size == 0 or predicted.size == 0:
        return []
    rows, cols, cost = assign_poles(poles, predicted)
    return [(int(i), int(j)) for i, j in zip(rows, cols) if cost[i, j] <= _MATCH]


# eq=False: its arrays compare elementwise, not to one bool (== raised numpy's
# 'truth value of an array is ambiguous'); a result equals itself only, as a model does
@dataclass(frozen=True, eq=False)
class ModelFit:
    """Fitted model-file keys (:func:`fit_model`).

    Attributes
    ----------
    keys : tuple of str
    initial, values, std_errors : ndarray, shape (k,)
        In the keys' units.
    correlation : ndarray, shape (k, k)
    chi2 : float
        Sum of squared normalised residuals at the solution; ``dof`` residuals less keys.
    birge : float
        ``sqrt(chi2 / dof)``; the standard errors were multiplied by it when > 1.
    residuals : tuple of dict
        Per matched mode: speed, label, measured and predicted frequency and decay rate.
    model : GroundModel
        The updated model (to write with :func:`groundres.io.save_model`).
    status : Status
    message : str
    """

    keys: tuple
    initial: np.ndarray
    values: np.ndarray
    std_errors: np.ndarray
    correlation: np.ndarray = field(repr=False)
    chi2: float = math.nan
    dof: int = 0
    birge: float = math.nan
    residuals: tuple = field(default=(), repr=False)
    model: object = field(default=None, repr=False)
    nfev: int = 0
    status: Status = Status.CONVERGED
    message: str = ""

    @property
    def success(self) -> bool:
        return self.status.success

    def to_dict(self) -> dict:
        return {"fitted": {k: {"value": float(v), "std_error": float(s),
                               "initial": float(i)}
                           for k, v, s, i in zip(self.keys, self.values, self.std_errors,
                                                 self.initial)},
                "correlation": {"keys": list(self.keys),
                                "matrix": self.correlation.tolist()},
                "fit": {"status": self.status.code, "success": self.success,
                        "message": self.message or self.status.message,
                        "chi2": self.chi2, "dof": self.dof, "birge_ratio": self.birge,
                        "nfev": self.nfev, "modes": [dict(r) for r in self.residuals]}}


def _predicted(model, values: dict, speeds):
    pm = predicted_modes(model_with(model, values), speeds)
    return pm


@single_blas_thread
def fit_model(identifications, model, keys, *, max_nfev: int = 200) -> ModelFit:
    """Fit the model-file ``keys`` to the identified modes (module docstring).

    Parameters
    ----------
    identifications : sequence of Identification
        Each with its rotor speed.
    model : GroundModel or str
        A GroundModel, a model file (``.toml``) or an example name; a helicopter in SI
        units (``kind = "helicopter"``): a nondimensional model has no ``[helicopter]``
        keys to fit.
    keys : sequence of str
        Numeric ``[helicopter]`` keys (:func:`groundres.identify.model_link.fit_keys`),
        each positive in the model, each once.
    max_nfev : int
        Residual evaluations of the least-squares fit at most, 1 to 100000.
    """
    from ..validation import check_distinct, check_int
    from .results import Identification

    if isinstance(keys, (str, bytes)):          # not its letters, one key each
        raise ModelError(f"keys must be a sequence of [helicopter] key names, got {keys!r}; "
                         f"one key is [{keys!r}]")
    from ..validation import sequence_items

    given_keys, keys = keys, sequence_items(keys)
    if not keys and not isinstance(given_keys, (tuple, list)) or \
            not all(isinstance(k, str) for k in keys):      # 5, [5]: TypeError from re
        raise ModelError(f"keys must be a sequence of [helicopter] key names (strings), got "
                         f"{given_keys!r}"[:200])
    if not keys:
        raise ModelError("keys must name at least one [helicopter] key to fit, got none")
    check_distinct("keys", keys, list(keys), "names a key")
    max_nfev = check_int("max_nfev", max_nfev, 1, 100_000)
    given = identifications
    try:        # a list (a generator is read once), each an Identification
        identifications = list(given) \
            if not isinstance(given, (str, bytes, Identification)) else None
    except TypeError:
        identifications = None
    bad = [given] if identifications is None else \
        [i for i in identifications if not isinstance(i, Identification)]
    if bad:
        raise ModelError(f"identifications must be a sequence of Identification (from "
                         f"identify_modes), got {type(bad[0]).__name__} {bad[0]!r}"[:200])
    if helicopter_of(model) is None:
        g = model_with(model)
        what = ("is a nondimensional model (the paper's groups)"
                if isinstance(g.parameters, PaperForm) else "has no helicopter description")
        raise ModelError(f"{g.name!r} {what}, which cannot be fitted to a record: only a "
                         f"helicopter in SI units (kind = 'helicopter') has keys to fit")
    data = measured_modes(identifications)
    if not data:
        raise ModelError("model updating needs identified modes with a rotor speed (give "
                         "identify_modes speed or rpm, --rpm on the command line, or "
                         "records with an rpm column)")
    speeds = np.array(sorted({d[0] for d in data}))
    v0 = np.array([key_value(model, k) for k in keys])
    bad = [k for k, v in zip(keys, v0) if not v > 0]
    if bad:
        raise ModelError(f"key {bad[0]!r} is {v0[keys.index(bad[0])]:g} in the model; a fitted "
                         f"key must start from a value > 0")
    poles = np.array([d[1] for d in data])
    se = np.array([[d[2], d[3]] for d in data])
    se = np.where(np.isfinite(se) & (se > 0), se, np.inf)

    def residual(p, detail=False):
        pm = _predicted(model, dict(zip(keys, v0 * np.exp(p))), speeds)
        out = np.zeros(2 * len(data))
        rows = []
        for w in speeds:
            idx = [i for i, d in enumerate(data) if d[0] == w]
            pred, cols = pm.candidates(w)
            for i, j in match_modes(poles[idx], pred):
                k = idx[i]
                out[2 * k] = (pred[j].imag - poles[k].imag) / se[k, 0]
                out[2 * k + 1] = (-pred[j].real + poles[k].real) / se[k, 1]
                rows.append({"rotor_speed_rad_s": w, "label": pm.names[cols[j]],
                             "source": data[k][4],
                             "measured": {"frequency_rad_s": poles[k].imag,
                                          "decay_rate_per_s": -poles[k].real},
                             "predicted": {"frequency_rad_s": pred[j].imag,
                                           "decay_rate_per_s": -pred[j].real}})
        return (out, rows) if detail else out

    r0, rows0 = residual(np.zeros(len(keys)), detail=True)
    used = len(rows0)
    if used == 0:
        raise ModelError("no identified mode is within 30 % of a predicted one: the model "
                         "does not describe these records")
    sol = least_squares(residual, np.zeros(len(keys)), method="trf", diff_step=1e-5,
                        max_nfev=max_nfev)
    res, rows = residual(sol.x, detail=True)
    values = v0 * np.exp(sol.x)
    chi2 = float(res @ res)
    dof = max(2 * len(rows) - len(keys), 1)
    birge = math.sqrt(chi2 / dof)
    jac = sol.jac
    try:
        cov_log = np.linalg.inv(jac.T @ jac) * max(birge, 1.0) ** 2
    except np.linalg.LinAlgError:
        cov_log = np.full((len(keys), len(keys)), np.nan)
    se_log = np.sqrt(np.abs(np.diag(cov_log)))
    corr = cov_log / np.outer(se_log, se_log) if np.all(se_log > 0) else cov_log * np.nan
    status = Status.CONVERGED if sol.status > 0 else Status.MAX_ITERATIONS
    message = ""
    loose = [(k, v, s) for k, v, s in zip(keys, values, values * se_log) if not s < v]
    if loose:                   # converged, but the records do not pin the value down
        k, v, s = loose[0]
        message = (f"{k} is not determined by these records: {v:.4g} +- {s:.3g} (a standard "
                   f"error as large as the value; the records may not follow the model, "
                   f"e.g. a growing or nonlinear motion)")
    if 2 * len(rows) <= len(keys):
        status, message = Status.FAILED, (f"{len(rows)} matched mode(s) give {2 * len(rows)} "
                                          f"residuals for {len(keys)} keys: not determined")
    return ModelFit(keys=keys, initial=v0, values=values, std_errors=values * se_log,
                    correlation=corr, chi2=chi2, dof=dof, birge=birge, residuals=tuple(rows),
                    model=model_with(model, dict(zip(keys, values))), nfev=int(sol.nfev),
                    status=status, message=message)
