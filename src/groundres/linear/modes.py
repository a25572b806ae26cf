"""Eigenvalues of any rotorcraft against rotor speed, with modes tracked by their shapes.

For n >= 3 identical blades the multiblade equations are constant-coefficient
(:meth:`groundres.model.GroundModel.multiblade_matrices`); their 2N eigenvalues
at each speed are those of the first-order state matrix. Each eigenvalue keeps
its mode from speed to speed by **eigenvector continuity**: the assignment that
maximises the modal assurance criterion::

    MAC(u, v) = |u^H v|^2 / (|u|^2 |v|^2)

between the mode shapes at neighbouring speeds (Hungarian algorithm; a small
eigenvalue-distance term breaks ties between a root and its conjugate), so a
label never jumps where two modes veer or cross. Each tracked mode gets one
name, from its shape at the **labelling speed**: the speed of the range where
the modes are most clearly told apart (the largest, over the speeds, of the
smallest clarity over the modes; clarity is the energy fraction of the
dominant coordinate group, times the circularity of the whirl for a cyclic lag
mode). The name is the dominant group (a fuselage coordinate, the cyclic lag
pair, the collective, a higher cyclic pair, the differential) and, for a cyclic
lag mode, its whirl seen from the rotor: with the rotor's centre of mass
whirling at the signed fixed-frame frequency ``nu`` (positive with the rotor),
the blades see ``nu - W``: regressive if negative, progressive if positive.
A mode keeps its name through a veering, where it may take on another's shape
(the name says where the branch is clearest, not what it is everywhere). What a
branch is at each speed is its **shape**: the same rule applied to its
eigenvector at that speed alone (the dominant group by kinetic-energy share).
For ``hammond1974`` the branch named "body x" (clearest at 400 rpm) is at 50 rpm
a cyclic lag motion near 1/rev (its lag energy share is 1.0): its shape there
says so. The critical (least-damped) root may also change branch along speed,
where another mode becomes the least damped; ``critical_branch`` gives the
branch, so that a change of ``critical_mode`` is seen to be a change of branch
and not a label jumping on one branch.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..model.ground import GroundModel, as_model
from ..status import Status, json_number
from ..validation import check_speeds

__all__ = ["LinearResponse", "modal_response", "state_matrix_of", "growth_rate",
           "mode_names_of", "MODE_VOCABULARY", "NOISE", "growing"]

#: Mode names by index, as a linear sweep stores them (netCDF ``critical_mode``).
MODE_VOCABULARY = ("body", "regressive lag", "progressive lag", "collective lag",
                   "differential lag", "body x", "body y", "body roll", "body pitch")


def state_matrix_of(mass, damping, stiffness) -> np.ndarray:
    """First-order matrix ``A`` with ``y' = A y``, ``y = (q, q')``, of ``M q'' + C q' + K q = 0``."""
    n = mass.shape[0]
    minv = np.linalg.inv(mass)
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -minv @ stiffness
    a[n:, n:] = -minv @ damping
    return a


def _as_ground(model) -> GroundModel:
    return as_model(model, linear=True)


def growth_rate(model, omega: float) -> float:
    """Largest real part of the multiblade eigenvalues at rotor speed ``omega`` (1/s).

    Only the fuselage and the cyclic pair ``lag 1c, lag 1s`` are coupled: the other
    multiblade coordinates (the collective, the higher cyclic pairs, the differential)
    are each one blade's own equation seen from the fixed frame, their roots those of
    ``I s^2 + c s + k + e S W^2 = 0`` shifted by multiples of ``i W``, with the same real
    parts. So the roots of that block of ``2 (m + 2)`` states and the blade's own give the
    whole matrix's largest real part at a cost that does not grow with the blade count
    (100 blades: design's least lag damping took 54 s by the whole matrix).
    """
    ground = _as_ground(model)
    mass, damp, stiff = ground.multiblade_mck(omega)
    m = ground.n_body
    keep = np.r_[np.arange(m), m + 1, m + 2]                # the fuselage, lag 1c, lag 1s
    block = np.ix_(keep, keep)
    coupled = np.linalg.eigvals(state_matrix_of(mass[block], damp[block], stiff[block]))
    own = np.roots([mass[m, m], damp[m, m], stiff[m, m]])   # lag 0: the blade's own roots
    return float(max(coupled.real.max(), own.real.max()))


def _whirl(vec, m: int):
    """``(F, G)``: the rotor centre-of-mass whirl ``F e^{i w t} + G e^{-i w t}``.

    The cyclic coordinates ``a = Re(A e^{st})``, ``b = Re(B e^{st})`` put the centre
    of mass at ``(-b, a)`` (times (n/2) S / m), so ``F = (iA - B)/2``, ``G = conj(iA + B)/2``.
    """
    a, b = vec[m + 1], vec[m + 2]
    return abs(1j * a - b), abs(1j * a + b)


def _groups(vec, names, m, inertia) -> dict:
    """Share of the kinetic energy, ``inertia_j |vec_j|^2`` (``inertia`` the diagonal of
    the mass matrix, so that the units of the coordinates, metres or radians, do not
    decide), of each coordinate group of one eigenvector: a fuselage coordinate, or a
    multiblade lag coordinate with its cosine and sine parts together."""
    weight = inertia * np.abs(vec) ** 2
    groups = {}
    for j, name in enumerate(names):
        key = name if j < m else name.rstrip("cs") if name[-1] in "cs" else name
        groups[key] = groups.get(key, 0.0) + weight[j]
    total = max(sum(groups.values()), 1e-300)
    return {key: w / total for key, w in groups.items()}


def _group_name(key, vec, value, names, m, omega, single_body):
    """``(name, circularity)`` of the mode a group ``key`` dominates; a cyclic lag pair is
    regressive or progressive by its whirl (circularity 1 for the others)."""
    if key in names[:m]:
        return ("body" if single_body else f"body {key}"), 1.0
    if key == "lag 0":
        return "collective lag", 1.0
    if key == "lag d":
        return "differential lag", 1.0
    f, g = _whirl(vec, m) if key == "lag 1" else _pair_whirl(vec, names, key)
    if value.imag < 0:                       # the conjugate root: the same motion
        f, g = g, f
    nu = abs(value.imag) * (1.0 if f >= g else -1.0)
    side = "regressive" if nu - omega < 0 else "progressive"
    circular = abs(f - g) / max(f + g, 1e-300)
    return (f"{side} lag" if key == "lag 1" else f"{side} lag {key[4:]}"), circular


def _label(vec, value, names, m, omega, single_body, inertia):
    """``(name, clarity)`` of one eigenvector (displacement part ``vec``) at ``omega``: the
    group with the largest energy share (:func:`_groups`), its share times its whirl's
    circularity the clarity."""
    groups = _groups(vec, names, m, inertia)
    key = max(groups, key=groups.get)
    name, circular = _group_name(key, vec, value, names, m, omega, single_body)
    return name, groups[key] * circular


def _distinct(labels, vals, vecs, names, m, omega, single_body, inertia):
    """``labels`` with one name per oscillatory mode: where modes share their dominant
    group (at 150 rpm on hammond1974 the body x mode has 55 % of its energy in the cyclic
    lag and was named regressive lag beside the regressive lag mode itself, and the
    body modes went unnamed), the names go to the modes by the largest total energy share
    (an assignment: each mode takes its own dominant name where they differ); a conjugate
    root (the one whose shape is the conjugate) takes its partner's name, an overdamped
    root keeps its own."""
    units = [j for j in range(vals.size) if vals[j].imag > 0]
    lower = [i for i in range(vals.size) if vals[i].imag < 0]
    out = list(labels)
    if len({labels[j] for j in units}) < len(units):                 # names repeat
        share = []
        for j in units:
            row = {}
            for key, w in _groups(vecs[:, j], names, m, inertia).items():
                name = _group_name(key, vecs[:, j], vals[j], names, m, omega, single_body)[0]
                row[name] = max(row.get(name, 0.0), w)
            share.append(row)
        pool = sorted({name for row in share for name in row} -
                      {labels[j] for j in range(vals.size) if vals[j].imag == 0})
        if len(units) <= len(pool):
            from scipy.optimize import linear_sum_assignment

            rows, cols = linear_sum_assignment(
                -np.array([[row.get(name, 0.0) for name in pool] for row in share]))
            for r, c in zip(rows, cols):
                out[units[r]] = pool[c]
    for j in units if lower else ():
        out[_conjugate(j, lower, vals, vecs)] = out[j]
    return tuple(out)


def _conjugate(j, lower, vals, vecs) -> int:
    """The root among ``lower`` conjugate to root ``j``: the eigenvalue ``conj(vals[j])``
    (to 1e-6), of those the one whose shape is nearest ``conj(vecs[:, j])`` (a repeated
    root, the collective and differential lag, has two)."""
    near = [q for q in lower if abs(vals[q] - np.conj(vals[j])) <= 1e-6 * abs(vals[j])]
    return max(near or lower, key=lambda q: abs(np.vdot(vecs[:, q], np.conj(vecs[:, j]))))


def _pair_whirl(vec, names, key):
    j = names.index(key + "c")
    a, b = vec[j], vec[j + 1]
    return abs(1j * a - b), abs(1j * a + b)


def mode_names_of(ground: GroundModel) -> tuple:
    """Every mode name the labelling can give for this model (fuselage modes first)."""
    m = ground.n_body
    body = ("body",) if m == 1 else tuple(f"body {x}" for x in ground.fuselage.names)
    lags = ["regressive lag", "progressive lag", "collective lag"]
    for h in range(2, (ground.n_blades - 1) // 2 + 1):
        lags += [f"regressive lag {h}", f"progressive lag {h}"]
    if ground.n_blades % 2 == 0:
        lags.append("differential lag")
    return body + tuple(lags)


#: Growth rates below half of these count as neutral, per method (an undamped rotor has
#: roots on the imaginary axis to round-off; the Floquet exponents carry the integration's)
NOISE = {"floquet": 1e-11, "multiblade": 1e-12, "polynomial": 1e-12}


def growing(growth, method: str) -> np.ndarray:
    """Which growth rates count as unstable for ``method``: above ``NOISE[method] / 2``,
    the threshold the bands use."""
    return np.asarray(growth, dtype=float) > 0.5 * NOISE[method]


@dataclass(frozen=True, eq=False)
class LinearResponse:
    """The linear roots of a model against rotor speed: one result for every method.

    Attributes
    ----------
    model : GroundModel
    speeds : ndarray, shape (k,)
        Rotor speeds (the model's units: rad/s, or omega~ for a scaled model).
    eigenvalues : ndarray of complex, shape (k, 2N)
        ``"multiblade"``: the eigenvalues of the multiblade equations, column j one
        tracked root at every speed; ``"floquet"``: the characteristic exponents
        ``log(mu) / T`` of the individual-blade equations (principal branch: their
        imaginary parts are defined only modulo the rotor speed), by decreasing
        multiplier modulus.
    method : str
        ``"multiblade"`` or ``"floquet"``.
    labels : tuple of str, length 2N
        The mode of each column (both roots of a complex pair share it); Floquet: the
        name at ``label_speed`` of the column's exponent there, from its fixed-frame
        shape at its dominant harmonic
        (:func:`~groundres.linear.floquet_modes.fixed_frame_modes`, the multiblade rule);
        the columns go by multiplier modulus at each speed, not tracked, so a name is the
        column's at that speed.
    mac : ndarray, shape (k - 1,)
        Smallest MAC of the tracking step from each speed to the next (1: the
        shapes are continuous); empty for Floquet.
    label_speed : float
        The speed whose mode shapes gave the names (module docstring); Floquet: the
        speed of the largest growth.
    shapes : tuple of tuple of str, shape (k, 2N)
        What each root's eigenvector is at each speed by itself (its dominant group by
        kinetic-energy share, the naming rule at that speed alone).
    whirl : ndarray of float, shape (k, 2N)
        The mode's whirl in the fixed frame, ``(F - G) / (F + G)`` with F, G the
        amplitudes of the circular components with and against the rotor (of the
        hub for a fuselage mode, of the rotor's centre of mass for a cyclic lag
        mode): +1 circular with the rotor, -1 against, 0 a straight line (or no
        whirl at all: the collective and differential lag modes).
    multipliers : ndarray of complex, shape (k, 2N), or None
        Floquet: the eigenvalues of the monodromy matrix.
    steps : ndarray of int, shape (k,), or None
        Floquet: RK8 steps per period used.
    """

    model: GroundModel
    speeds: np.ndarray
    eigenvalues: np.ndarray = field(repr=False)
    method: str = "multiblade"
    labels: tuple = ()
    mac: np.ndarray = field(default=None, repr=False)
    whirl: np.ndarray = field(default=None, repr=False)
    label_speed: float = float("nan")
    shapes: tuple = field(default=(), repr=False)
    multipliers: np.ndarray = field(default=None, repr=False)
    steps: np.ndarray = field(default=None, repr=False)

    @property
    def status(self) -> Status:
        """SUCCESS, or FAILED where an eigenvalue is not finite (an eigensolver that could
        not answer at some speed)."""
        return Status.SUCCESS if np.all(np.isfinite(self.eigenvalues)) else Status.FAILED

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def message(self) -> str:
        if self.success:
            return self.status.message
        bad = self.speeds[~np.all(np.isfinite(self.eigenvalues), axis=1)]
        return f"eigenvalues not finite at {bad.size} speed(s), the first {bad[0]:g}"

    @property
    def frequency(self) -> np.ndarray:
        """``|Im s|``, fixed frame, shape (k, 2N)."""
        return np.abs(self.eigenvalues.imag)

    @property
    def growth_rate(self) -> np.ndarray:
        return self.eigenvalues.real

    @property
    def damping_ratio(self) -> np.ndarray:
        mag = np.abs(self.eigenvalues)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(mag > 0, -self.eigenvalues.real / mag, np.nan)

    @property
    def modes(self) -> tuple:
        """Distinct mode names in column order."""
        out = []
        for name in self.labels:
            if name not in out:
                out.append(name)
        return tuple(out)

    def mode_columns(self, name: str) -> np.ndarray:
        """Columns of mode ``name`` (two for a complex pair)."""
        cols = [j for j, lab in enumerate(self.labels) if lab == name]
        if not cols:
            raise ModelError(f"mode must be one of {list(self.modes)}, got {name!r}")
        return np.array(cols)

    def mode_root(self, name: str) -> np.ndarray:
        """The root of mode ``name`` with the larger imaginary part at each speed, (k,)."""
        cols = self.mode_columns(name)
        vals = self.eigenvalues[:, cols]
        pick = np.argmax(vals.imag, axis=1)
        return vals[np.arange(vals.shape[0]), pick]

    @property
    def critical(self) -> np.ndarray:
        """Root with the largest real part at each speed, (k,)."""
        idx = np.argmax(self.eigenvalues.real + 1e-14 * self.eigenvalues.imag, axis=1)
        return self.eigenvalues[np.arange(self.speeds.size), idx]

    @property
    def critical_column(self) -> np.ndarray:
        """Column (tracked root) of the critical root at each speed, (k,)."""
        return np.argmax(self.eigenvalues.real + 1e-14 * self.eigenvalues.imag, axis=1)

    @property
    def critical_label(self) -> list:
        return [self.labels[j] for j in self.critical_column]

    @property
    def critical_branch(self) -> list:
        """Index into :attr:`modes` of the critical root's tracked branch at each speed."""
        return [self.modes.index(self.labels[j]) for j in self.critical_column]

    @property
    def unstable(self) -> np.ndarray:
        """Per speed: the critical root grows (beyond the bands' neutral threshold)."""
        return growing(self.critical.real, "multiblade")

    def rotating_frequency(self, name: str) -> np.ndarray:
        """Frequency of mode ``name`` seen by the blades, ``|nu - W|``, shape (k,).

        ``nu`` is the signed fixed-frame whirl frequency (positive with the rotor,
        :attr:`whirl`); for the collective and differential lag modes, which have
        no whirl, it is the frequency itself; NaN where the whirl is less than
        half circular (``|whirl| < 0.5``: a nearly straight motion is seen by the
        blades at two frequencies, ``|Im s| -+ W``).
        """
        cols = self.mode_columns(name)
        vals = self.eigenvalues[:, cols]
        pick = np.argmax(vals.imag, axis=1)
        rows = np.arange(vals.shape[0])
        freq = np.abs(vals[rows, pick].imag)
        if name in ("collective lag", "differential lag"):
            return freq
        whirl = self.whirl[:, cols][rows, pick]
        nu = np.sign(whirl) * freq
        return np.where(np.abs(whirl) >= 0.5, np.abs(nu - self.speeds), np.nan)

    def to_dataframe(self):
        """Long-form pandas DataFrame: one row per (speed, root)."""
        import pandas as pd

        k = self.eigenvalues.shape[1]
        return pd.DataFrame({"speed": np.repeat(self.speeds, k),
                             "real": self.eigenvalues.real.ravel(),
                             "imag": self.eigenvalues.imag.ravel(),
                             "label": np.tile(np.array(self.labels, dtype=object),
                                              self.speeds.size),
                             "index": np.tile(np.arange(k), self.speeds.size)})

    def to_dict(self) -> dict:
        """The same keys for both methods (``multipliers_abs`` and ``steps`` None for the
        multiblade one; ``mac_min`` and the shapes empty where the route has none)."""
        crit = self.critical
        roots = np.column_stack([self.mode_root(name) for name in self.modes]) \
            if self.modes else np.zeros((self.speeds.size, 0), complex)
        mag = np.abs(roots)
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.where(mag > 0, -roots.real / mag, np.nan)
        floquet = self.method == "floquet"
        return {"method": self.method, "speeds": self.speeds.tolist(),
                "modes": list(self.modes),
                "real": json_number(roots.real), "frequency": json_number(np.abs(roots.imag)),
                "damping_ratio": json_number(ratio), "critical_real": json_number(crit.real),
                "critical_frequency": json_number(np.abs(crit.imag)),
                "critical_mode": self.critical_label if self.labels else [],
                "critical_branch": self.critical_branch if self.labels else [],
                "mac_min": [] if self.mac is None else json_number(self.mac),
                "label_speed": json_number(self.label_speed),
                "shape": [[row[self.labels.index(name)] for name in self.modes]
                          for row in self.shapes] if self.shapes else [],
                "critical_shape": [row[j] for row, j in zip(self.shapes, self.critical_column)]
                if self.shapes else [],
                "multipliers_abs": json_number(np.abs(self.multipliers))
                if floquet and self.multipliers is not None else None,
                "steps": self.steps.tolist() if floquet and self.steps is not None else None,
                "status": self.status.code, "success": self.success, "message": self.message}


def _blocks(ground):
    """Index blocks of the multiblade equations: the coupled one (fuselage + lag 1c, 1s)
    first, then each decoupled lag block (collective, higher cyclic pairs, differential)."""
    names = ground.coordinate_names
    m = ground.n_body
    blocks = [list(range(m)) + [m + 1, m + 2]]
    j = m
    for name in names[m:]:
        if name in ("lag 0", "lag d"):
            blocks.append([j])
        elif name.endswith("c") and name != "lag 1c":
            blocks.append([j, j + 1])
        j += 1
    return blocks


def _eig(ground, omega):
    """Roots and unit displacement shapes, block by block (the decoupled lag blocks alone,
    so that equal roots of different blocks never mix)."""
    mass, damp, stiff = ground.multiblade_mck(omega)
    n = mass.shape[0]
    vals, vecs = [], []
    for idx in _blocks(ground):
        sub = np.ix_(idx, idx)
        v, w = np.linalg.eig(state_matrix_of(mass[sub], damp[sub], stiff[sub]))
        full = np.zeros((n, v.size), dtype=complex)
        full[idx] = w[:len(idx)]
        vals.append(v)
        vecs.append(full)
    vals, disp = np.concatenate(vals), np.hstack(vecs)
    return vals, disp / np.linalg.norm(disp, axis=0, keepdims=True)


def _track(prev_vals, prev_vecs, vals, vecs):
    """Permutation of the new roots onto the old ones (max MAC), and the smallest MAC."""
    from scipy.optimize import linear_sum_assignment   # (scipy.optimize costs 0.2 s to load)

    mac = np.abs(prev_vecs.conj().T @ vecs) ** 2
    scale = np.abs(prev_vals)[:, None] + np.abs(vals)[None, :] + 1e-12
    cost = (1.0 - mac) + 0.5 * np.abs(prev_vals[:, None] - vals[None, :]) / scale
    rows, cols = linear_sum_assignment(cost)
    perm = np.empty(vals.size, dtype=int)
    perm[rows] = cols
    return perm, float(mac[rows, cols].min())


def modal_response(model, omegas, *, refine: float = 0.9) -> LinearResponse:
    """Eigenvalues of the multiblade equations with modes tracked along ``omegas`` (ascending).

    Parameters
    ----------
    model : GroundModel or PaperForm
        n >= 3 identical blades (a PaperForm is converted, scaled units).
    omegas : array_like
        Rotor speeds, ascending.
    refine : float
        Where the smallest MAC between neighbouring speeds falls below this, the
        step is subdivided (up to 6 halvings) so that the tracking does not jump.
    """
    ground = _as_ground(model)
    if not ground.has_multiblade_form:
        raise ModelError("modal_response needs n >= 3 identical blades (the multiblade "
                         "equations); a dissimilar or two-bladed rotor has periodic "
                         "coefficients: use linear_response(model, speeds, method='floquet')")
    omega = check_speeds("omega", omegas)
    if np.any(np.diff(omega) <= 0):
        raise ModelError("omega must be strictly ascending for mode tracking")
    names = ground.coordinate_names
    m = ground.n_body
    vals, vecs = _eig(ground, float(omega[0]))
    out = np.empty((omega.size, vals.size), dtype=complex)
    shapes = np.empty((omega.size,) + vecs.shape, dtype=complex)
    out[0], shapes[0] = vals, vecs
    macs = np.ones(max(omega.size - 1, 0))
    for i in range(1, omega.size):
        vals, vecs, macs[i - 1] = _step(ground, omega[i - 1], omega[i], vals, vecs, refine)
        out[i], shapes[i] = vals, vecs
    # name every tracked mode at the speed where the modes are most clearly told apart
    inertia = np.diag(ground.multiblade_matrices()[0])
    named = [[_label(shapes[i][:, j], out[i, j], names, m, float(omega[i]), m == 1, inertia)
              for j in range(out.shape[1])] for i in range(omega.size)]
    best = int(np.argmax([min(c for _, c in row) for row in named]))
    labels = _distinct(tuple(name for name, _ in named[best]), out[best], shapes[best], names,
                       m, float(omega[best]), m == 1, inertia)
    whirl = np.array([_whirl_signs(ground, out[i], shapes[i], labels)
                      for i in range(omega.size)])
    return LinearResponse(model=ground, speeds=omega, eigenvalues=out, labels=labels, mac=macs,
                         whirl=whirl, label_speed=float(omega[best]),
                         shapes=tuple(tuple(name for name, _ in row) for row in named))


def _whirl_signs(ground, vals, vecs, labels):
    """The whirl ``(F - G)/(F + G)`` of each root (hub for body modes, rotor CG for cyclic
    lag modes), 0 for the collective and differential lag modes."""
    m = ground.n_body
    hub = ground.fuselage.hub @ vecs[:m]                    # (2, 2N): x_h, y_h amplitudes
    fwd_hub, bwd_hub = np.abs(hub[0] + 1j * hub[1]), np.abs(hub[0] - 1j * hub[1])
    signs = np.zeros(len(labels))
    for j, lab in enumerate(labels):
        if lab in ("collective lag", "differential lag"):
            continue
        if lab.startswith("body"):
            f, g = fwd_hub[j], bwd_hub[j]
        elif lab.endswith("lag"):
            f, g = _whirl(vecs[:, j], m)
        else:
            f, g = _pair_whirl(vecs[:, j], ground.coordinate_names, "lag " + lab.split()[-1])
        if vals[j].imag < 0:                 # the conjugate root: the same motion
            f, g = g, f
        signs[j] = (f - g) / max(f + g, 1e-300)
    return signs


def _step(ground, w0, w1, vals, vecs, refine, depth=0):
    """Track from speed ``w0`` (roots ``vals``, shapes ``vecs``) to ``w1``."""
    new_vals, new_vecs = _eig(ground, float(w1))
    perm, mac = _track(vals, vecs, new_vals, new_vecs)
    if mac < refine and depth < 6:
        mid = 0.5 * (w0 + w1)
        v_mid, s_mid, mac_a = _step(ground, w0, mid, vals, vecs, refine, depth + 1)
        v_end, s_end, mac_b = _step(ground, mid, w1, v_mid, s_mid, refine, depth + 1)
        return v_end, s_end, min(mac_a, mac_b)
    return new_vals[perm], new_vecs[:, perm], mac
