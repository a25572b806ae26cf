"""How is one mode of the equivalent linear model followed through a solve, and what limit
cycle, stable or not, does a converged point on it give?

:class:`ModeTrack` picks, among the eigenpairs of the equivalent model at trial
coefficients, the one whose shape (MAC) and eigenvalue stay closest to the last; its
scale is the RMS displacement of one element group. :func:`cycle_from_point` turns a
solution of the self-consistency equations into an
:class:`~groundres.nonlinear.equivalent_results.EquivalentCycle`. Stability is Loeb's
criterion as in :mod:`groundres.nonlinear.polynomial`: growing the amplitude at fixed mode
shape must make the mode decay (``d Re lambda / d r < 0``), and every other root of the
equivalent model must be stable.
"""

from __future__ import annotations

import math

import numpy as np

from .equivalent_model import EquivalentModel
from .equivalent_results import EquivalentCycle

__all__ = ["mac", "ModeTrack", "cycle_from_point", "dominant_frequency"]


# -- tracking a mode ---------------------------------------------------------------------

def mac(a, b) -> float:
    """Modal assurance criterion of two complex vectors (0 when either is zero)."""
    den = np.vdot(a, a).real * np.vdot(b, b).real
    return float(abs(np.vdot(a, b)) ** 2 / den) if den > 0 else 0.0


class ModeTrack:
    """One mode followed by its shape (MAC) through residual evaluations, its scale the
    amplitude of element group ``group``."""

    def __init__(self, em: EquivalentModel, ref_vec, ref_lam, group: int):
        self.em = em
        self.ref = np.asarray(ref_vec, complex)
        self.lam = complex(ref_lam)
        self.group = group          # the element group whose amplitude is the scale r

    def phasors(self, omega, lam, vec, all_blades=False):
        return self.em.phasors(omega, lam, vec, all_blades=all_blades, ref=self.group)

    def pick(self, lam, vec):
        if not np.all(np.isfinite(lam)):
            return 0                    # no eigen-solution here: keep the reference
        n = vec.shape[0] // (1 if not self.em.multiblade else 2)
        # every column's MAC against the reference at once (:func:`mac`, 0 where a vector
        # is zero), plus a small preference for the nearest eigenvalue
        ref, cols = self.ref[:n], vec[:n]
        den = np.vdot(ref, ref).real * np.einsum("ij,ij->j", cols.conj(), cols).real
        num = np.abs(ref.conj() @ cols) ** 2
        m = np.divide(num, den, out=np.zeros(lam.size), where=den > 0)
        val = m + 0.05 / (1.0 + np.abs(lam - self.lam) / (abs(self.lam) + 1e-12))
        if self.em.multiblade:
            val[lam.imag <= 0] = -np.inf
        best = int(np.argmax(val))
        self.ref, self.lam = vec[:, best], lam[best]
        return best

    def mode(self, omega, u):
        lam, vec = self.em.eigen(omega, u)
        j = self.pick(lam, vec)
        return lam, vec, j

    def residual(self, u, s, omega):
        """Self-consistency (per unknown) and the neutral condition."""
        lam, vec, j = self.mode(omega, u)
        ph, _, _ = self.phasors(omega, lam[j], vec[:, j])
        target = self.em.coefficients_at(math.exp(s), ph)
        return np.concatenate([np.asarray(u) - target,
                               [lam[j].real / self.em.reference_frequency]])


# -- the cycle from a converged point ---------------------------------------------------------

def cycle_from_point(em: EquivalentModel, track: ModeTrack, u, s, omega,
                     status) -> EquivalentCycle:
    """The limit cycle at converged unknowns ``u``, log scale ``s``: amplitudes and Loeb's
    stability (module docstring)."""
    lam, vec, j = track.mode(omega, u)
    ph, body, zeta = track.phasors(omega, lam[j], vec[:, j], all_blades=True)
    r = math.exp(s)
    g = em.base
    # Loeb: grow the amplitude at fixed shape; the mode must decay
    ds = 1e-5
    du = em.coefficients_at(r * math.exp(ds), ph) - em.coefficients_at(r, ph)
    probe = ModeTrack(em, vec[:, j], lam[j], track.group)
    lam2, _, j2 = probe.mode(omega, np.asarray(u) + du)
    slope = (lam2[j2].real - lam[j].real) / ds
    others = np.delete(lam, [j] + ([int(np.argmin(np.abs(lam - np.conj(lam[j]))))]
                                   if em.multiblade else []))
    others_stable = bool(np.all(others.real < 1e-9 * em.reference_frequency))
    body_amp = {name: float(r * np.max(np.abs(body[i]))) for i, name in
                enumerate(g.fuselage.names)}
    hub = g.fuselage.hub @ body
    hub_amp = (float(r * np.max(np.abs(hub[0]))), float(r * np.max(np.abs(hub[1]))))
    lag = r * np.max(np.abs(zeta), axis=1)
    freq = dominant_frequency(em, omega, lam[j], body, g)
    coeffs = [(grp.label, k, c) for grp, (k, c) in
              zip(em.groups, em.split_unknowns(np.asarray(u, float)))]
    return EquivalentCycle(speed=float(omega), frequency=freq, scale=r, body_amplitudes=body_amp,
                           hub_amplitudes=hub_amp, lag_amplitudes=lag, coefficients=tuple(coeffs),
                           stable=bool(slope < 0 and others_stable), growth_slope=float(slope),
                           others_stable=others_stable, status=status,
                           vector=vec[:, j].copy(), unknowns=np.array(u, float),
                           reference=track.group)


def dominant_frequency(em, omega, lam, body, g) -> float:
    """Fixed-frame frequency of the fuselage motion of mode ``lam`` with phasors ``body``."""
    a = abs(float(lam.imag))
    if em.multiblade:
        return a
    # the body phasor's strongest azimuthal harmonic h: frequency |a + h W|
    spec = np.abs(np.fft.fft(body, axis=1)).sum(axis=0)
    h = int(np.argmax(spec))
    m = spec.size
    h = h - m if h > m // 2 else h
    return abs(float(lam.imag) + h * omega)

