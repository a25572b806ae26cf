"""Time simulation of the nonlinear rotorcraft: steady state, amplitude, frequency, harmonics.

:func:`simulate` integrates one of three equation sets with the compiled DOP853
of :mod:`groundres.numerics.integrate`:

``"mbc"``
    the multiblade Eqs. (21)-(23) with the exact damper law (``x~'|x~'|``);
``"blades"``
    the full nonlinear individual-blade equations (A1) (needs ``model.kappa``);
``"blades2"``
    their second-order form (A2) (needs ``model.kappa``).

It runs at least ``tau`` time units, then continues in chunks until the
cycle amplitude and period of the fuselage motion x~ settle (or the motion
decays to rest), up to ``tau_max``; the status says which. The amplitude is half
the peak-to-peak x~ and the harmonics are the FFT of a final window of an
integer number of periods (:mod:`groundres.numerics.spectra`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..status import Status
from ..io.helicopter import Helicopter
from ..model.paper_form import PaperForm
from .equations import blades_params, mbc_params
from ..numerics.integrate import output_grid, storable_end
from .kernel import integrate
from .states import blade_state, initial_state, lag_degrees, to_multiblade
from ..numerics.spectra import (cycles, envelope, half_range, harmonic_content,
                                significant_trend)

__all__ = [
    "EQUATIONS",
    "OUTCOMES",
    "DimensionalHistory",
    "Simulation",
    "SimulationResult",
    "blade_state",
    "initial_state",
    "simulate",
    "to_multiblade",
]

#: equation set -> kinematics of the individual-blade kernel (None: multiblade)
EQUATIONS = {"mbc": None, "blades": "exact", "blades2": "second_order", "blades1": "linear"}

#: the steady-state outcomes of a simulation
OUTCOMES = (Status.PERIODIC, Status.QUASI_PERIODIC, Status.DECAYED, Status.DIVERGED,
            Status.NOT_SETTLED, Status.FAILED)


@dataclass(frozen=True)
class Simulation:
    """One simulation and its steady-state analysis (nondimensional, scaled).

    Attributes
    ----------
    t : ndarray (m,)
        Sample times tau (uniform within each chunk).
    states : ndarray (m, n)
        States: ``(x~, eta~, phi~, x~', eta~', phi~')`` for ``"mbc"``;
        ``(x~, xi_1..xi_n, x~', xi_1'..xi_n')`` (xi in rad) for the blade equations.
    amplitude : float
        Steady fuselage amplitude X~ (half peak-to-peak of x~), 0 if decayed.
    frequency : float
        Steady angular frequency a~ of x~ (nan if decayed).
    harmonics : ndarray (h,)
        Amplitudes of the harmonics k a~ (k = 1..h) of x~ over the final window.
    status : Status
        One of :data:`OUTCOMES`: ``PERIODIC``, ``QUASI_PERIODIC``, ``DECAYED`` and
        ``DIVERGED`` are answers (``success``); ``NOT_SETTLED`` (the time cap came
        first) and ``FAILED`` (the integrator failed) are not.
    message : str
    growth_rate : float
        Fitted exponent of the cycle-amplitude envelope of the initial transient.
    """

    model: PaperForm = field(repr=False)
    omega: float
    equations: str
    init: str
    t: np.ndarray = field(repr=False)
    states: np.ndarray = field(repr=False)
    amplitude: float
    frequency: float
    harmonics: np.ndarray
    status: Status
    message: str
    growth_rate: float
    nfev: int
    window: tuple = field(repr=False, default=())
    spectrum: tuple = field(repr=False, default=())

    @property
    def success(self) -> bool:
        return self.status.success

    @property
    def x(self) -> np.ndarray:
        """Fuselage history x~ (scaled, ``x~ = gamma x``)."""
        return self.states[:, 0]

    @property
    def xdot(self) -> np.ndarray:
        """Fuselage velocity history x~'."""
        return self.states[:, self.states.shape[1] // 2]

    def to_dict(self) -> dict:
        return {"omega": self.omega, "equations": self.equations, "init": self.init,
                "amplitude": self.amplitude, "half_peak_to_peak": self.amplitude,
                "first_harmonic_amplitude": (float(self.harmonics[0]) if self.harmonics.size
                                             else 0.0),
                "frequency": self.frequency,
                "harmonics": self.harmonics.tolist(), "status": self.status.code,
                "success": self.success, "message": self.message,
                "growth_rate": self.growth_rate, "nfev": self.nfev,
                "tau": float(self.t[-1]) if self.t.size else 0.0}

    def multiblade(self) -> np.ndarray:
        """``(x~, eta~, phi~)`` histories, shape (m, 3), whatever the equations."""
        return to_multiblade(self.model, self.omega, self.equations, self.t, self.states)

    def dimensional(self, helicopter: Helicopter) -> DimensionalHistory:
        """Fuselage motion in metres and blade lag angles in degrees."""
        return _dimensional(self, helicopter)


#: The former name of :class:`Simulation`.
SimulationResult = Simulation


@dataclass(frozen=True)
class DimensionalHistory:
    """A simulation in SI units: time s, fuselage m, blade lag angles deg."""

    t_s: np.ndarray = field(repr=False)
    x_m: np.ndarray = field(repr=False)
    lag_deg: np.ndarray = field(repr=False)
    amplitude_m: float
    lag_amplitude_deg: float

    def to_dict(self) -> dict:
        return {"amplitude_m": self.amplitude_m, "lag_amplitude_deg": self.lag_amplitude_deg}


def _kind_params(model: PaperForm, omega: float, equations: str):
    if equations not in EQUATIONS:
        raise ModelError(f"equations must be one of {sorted(EQUATIONS)}, got {equations!r}")
    if equations == "mbc":
        return equations, mbc_params(model, omega)
    return equations, blades_params(model, omega, EQUATIONS[equations])


def _dimensional(res: Simulation, heli: Helicopter) -> DimensionalHistory:
    lag = lag_degrees(res.model, res.omega, res.equations, res.t, res.states, heli.kappa)
    x_m = heli.fuselage_m(res.x)
    tail = slice(res.window[0], None) if res.window else slice(None)
    amp_m = 0.5 * float(np.ptp(x_m[tail])) if x_m.size else 0.0
    amp_deg = float(np.max(np.abs(lag[tail]))) if lag.size else 0.0
    return DimensionalHistory(t_s=res.t / heli.p0, x_m=x_m, lag_deg=lag,
                              amplitude_m=amp_m if res.status is not Status.DECAYED else 0.0,
                              lag_amplitude_deg=amp_deg if res.status is not Status.DECAYED else 0.0)


def _verdict(t, x, n_cycles, settle_tol, floor, ceiling, peak):
    """Steady-state test on the recent history: a Status or None (keep going).

    ``settled``: the mean cycle amplitude and period of the last ``n_cycles``
    cycles differ from the block before by less than ``settle_tol`` (relative).
    ``quasi_periodic``: cycle amplitudes fluctuate (spread > 10 settle_tol, e.g. the
    sidebands the blade nonlinearities of Eq. A1 add) but the means of the last
    three blocks agree within three standard errors: statistically steady.
    """
    if not np.all(np.isfinite(x)) or np.max(np.abs(x)) > ceiling:
        return Status.DIVERGED
    if np.max(np.abs(x[-max(8, x.size // 10):])) < floor * max(peak, 1e-300):
        return Status.DECAYED
    cyc = cycles(t, x)
    if len(cyc) < 2 * n_cycles:
        return None
    amp, per = (v[-3 * n_cycles:][::-1] for v in (cyc.amplitude, cyc.period))
    blocks = [slice(k * n_cycles, (k + 1) * n_cycles) for k in range(len(amp) // n_cycles)]
    a, p = [amp[b].mean() for b in blocks], [per[b].mean() for b in blocks]
    if abs(a[0] - a[1]) <= settle_tol * a[0] and abs(p[0] - p[1]) <= settle_tol * p[0]:
        return Status.PERIODIC
    if len(blocks) < 3 or np.std(amp[blocks[0]]) <= 10 * settle_tol * a[0]:
        return None
    se_a = 3.0 * np.sqrt(2.0 / n_cycles) * max(np.std(amp[b]) for b in blocks)
    se_p = 3.0 * np.sqrt(2.0 / n_cycles) * max(np.std(per[b]) for b in blocks)
    steady = all(abs(a[k] - a[k + 1]) <= se_a and abs(p[k] - p[k + 1]) <= se_p + settle_tol * p[0]
                 for k in range(2))
    if steady and significant_trend(cyc.t_start, cyc.amplitude, settle_tol):
        return None             # a slow decay (or growth) under the modulation: not steady
    return Status.QUASI_PERIODIC if steady else None


def _run(kind, p, y0, t0, t1, dt, rtol, atol):
    grid = output_grid(t0, t1, dt)
    return integrate(p, y0, (t0, float(grid[-1])), rtol=rtol, atol=atol, t_eval=grid)


def _integrate_until_settled(kind, p, y0, tau, tau_max, opts):
    """Chunks of integration until the verdict; returns (t, states, status, nfev).

    Sampling: ``samples_per_period`` per 2 pi / max(1, omega~) (the fuselage
    frequency a~ lies below max(1, omega~) on every branch of Eqs. 21-23).
    """
    dt = 2.0 * np.pi / (opts["samples_per_period"] * max(1.0, opts["omega"]))
    output_grid(0.0, tau, dt, what=f"tau (--tau) = {tau:g} at omega~ = {opts['omega']:g} "
                f"({opts['samples_per_period']} samples per period)",
                hint="shorten tau (--tau), or lower omega~")
    tau_max = storable_end(tau_max, dt)
    ts, ys, nfev, t0, y, status = [np.zeros(1)], [y0[None, :]], 0, 0.0, y0, None
    t1 = tau
    while status is None:
        res = _run(kind, p, y, t0, t1, dt, opts["rtol"], opts["atol"])
        nfev += res.nfev
        ts.append(res.t)
        ys.append(res.y.T)
        if not res.success:
            hint = ("" if kind != "blades2" else " The second-order Eqs. (A2) hold for "
                    "small lag angles only; their mass matrix can become singular.")
            status = Status.DIVERGED if res.status is Status.NONFINITE else Status.FAILED
            return np.concatenate(ts), np.vstack(ys), status, nfev, res.message + hint
        t0, y = float(res.t[-1]), res.y_final
        t_all, x_all = np.concatenate(ts), np.concatenate([s[:, 0] for s in ys])
        recent = t_all >= 0.5 * t0                 # the second half of the run so far
        status = _verdict(t_all[recent], x_all[recent], opts["n_window"], opts["settle_tol"],
                          opts["floor"], opts["ceiling"], np.max(np.abs(x_all)))
        if status is None and t0 >= tau_max - dt:
            status = Status.NOT_SETTLED
        t1 = min(t0 + max(0.5 * tau, 200.0), tau_max)
    return np.concatenate(ts), np.vstack(ys), status, nfev, status.message


def _growth(t, x):
    """Envelope exponent of the transient (``numerics.spectra.envelope``).

    Fitted over the cycles before x~ first reaches half its final level (a
    growing start), or over the cycles above 1e-4 of the largest (a decay:
    cycles near round-off carry no information).
    """
    cyc = cycles(t, x, level=0.0)
    if len(cyc) < 3:
        return np.nan
    amp = cyc.amplitude
    if amp[-1] > amp[0]:
        big = np.nonzero(amp > 0.5 * amp[-1])[0]
        t_max = cyc.t_start[big[0]] if big[0] >= 3 else None
    else:
        small = np.nonzero(amp < 1e-4 * amp.max())[0]
        t_max = cyc.t_start[small[0]] if small.size and small[0] >= 3 else None
    return envelope(t, x, t_max=t_max).rate


def _final_window(kind, p, t, states, opts):
    """Integrate ``n_window`` more periods on an exact grid; harmonics of x~ there."""
    cyc = cycles(t[t >= 0.5 * t[-1]], states[t >= 0.5 * t[-1], 0])
    m = min(opts["n_window"], len(cyc))
    if m < 1:
        return None
    period = float(cyc.period[-m:].mean())
    spp = opts["samples_per_period"]
    grid = t[-1] + period * np.arange(1, m * spp + 1) / spp
    res = integrate(p, states[-1], (t[-1], grid[-1]), rtol=opts["rtol"], atol=opts["atol"],
                t_eval=grid)
    if not res.success:
        return None
    # samples t[-1] .. grid[-2]: exactly m periods, end point excluded
    x = np.concatenate([[states[-1, 0]], res.y[0, :-1]])
    hc = harmonic_content(x, period, m, opts["n_harmonics"])
    return res, hc, period


def simulate(model: PaperForm, omega: float, tau: float = 3000.0, init="x0=0.1",
             equations: str = "mbc", *, rtol: float = 1e-9, atol: float = 1e-12,
             tau_max: float | None = None, settle_tol: float = 1e-4, n_harmonics: int = 5,
             samples_per_period: int = 64, n_window: int = 20, floor: float = 1e-6,
             ceiling: float = 1e6) -> Simulation:
    """Simulate Eqs. (21)-(23), (A1) or (A2) and extract the steady state.

    Parameters
    ----------
    model : PaperForm
        Nondimensional model (``kappa`` needed for the blade equations).
    omega : float
        Rotor speed omega~ > 0.
    tau : float
        Minimum simulated time (nondimensional, ``tau = p_0 t``).
    init : str or array_like
        Start, see :func:`initial_state`.
    equations : {"mbc", "blades", "blades2"}
        Eqs. (21)-(23), (A1) or (A2).
    rtol, atol : float
        Integrator tolerances.
    tau_max : float, optional
        Cap on the simulated time while waiting for a steady state (default 4 tau).
    settle_tol : float
        Relative change of the mean amplitude and period between the last two
        blocks of ``n_window`` cycles that counts as settled.
    n_harmonics, samples_per_period, n_window : int
        Harmonics reported; samples per 2 pi / max(1, omega~) (per period in the
        final window);
        cycles per block and periods in the final window.
    floor, ceiling : float
        Decay is declared below ``floor`` times the run's peak ``|x~|``; divergence
        above ``ceiling``.

    Returns
    -------
    Simulation
    """
    from ..validation import check_int, check_real

    omega = check_real("omega", omega, 0.0, low_open=True)
    tau = check_real("tau", tau, 1.0, 1e7)
    tau_max = 4.0 * tau if tau_max is None else check_real("tau_max", tau_max, tau, 1e8)
    opts = {"omega": omega, "rtol": rtol, "atol": atol, "settle_tol": check_real("settle_tol", settle_tol, 0.0,
                                                                 low_open=True),
            "n_harmonics": check_int("n_harmonics", n_harmonics, 1, 100),
            "samples_per_period": check_int("samples_per_period", samples_per_period, 16,
                                            4096),
            "n_window": check_int("n_window", n_window, 2, 10000),
            "floor": floor, "ceiling": ceiling}
    kind, p = _kind_params(model, omega, equations)
    y0 = initial_state(model, omega, init, equations)
    t, states, status, nfev, message = _integrate_until_settled(kind, p, y0, tau, tau_max,
                                                                opts)
    growth = _growth(t, states[:, 0])
    amplitude, frequency, harmonics, window = 0.0, np.nan, np.zeros(0), ()
    spec = ()
    if status in (Status.PERIODIC, Status.QUASI_PERIODIC, Status.NOT_SETTLED):
        final = _final_window(kind, p, t, states, opts)
        if final is not None:
            res, hc, period = final
            window = (t.size, t.size + res.t.size)
            t, states, nfev = np.concatenate([t, res.t]), np.vstack([states, res.y.T]), \
                nfev + res.nfev
            amplitude = float(half_range(t[window[0] - 1:], states[window[0] - 1:, 0]))
            frequency, harmonics, spec = 2.0 * np.pi / period, hc.amplitudes, (hc.freqs,
                                                                              hc.spectrum)
    if status is Status.DECAYED:
        harmonics = np.zeros(opts["n_harmonics"])
    return Simulation(
        model=model, omega=omega, equations=equations,
        init=init if isinstance(init, str) else "state", t=t, states=states,
        amplitude=amplitude, frequency=float(frequency), harmonics=np.asarray(harmonics),
        status=status, message=message, growth_rate=float(growth), nfev=int(nfev),
        window=window, spectrum=spec)
