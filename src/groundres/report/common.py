"""Shared pieces of the report: the context, dimensional units, tables, figures."""

from __future__ import annotations

import html
import math
from dataclasses import dataclass

import numpy as np

from ..model.units import peak_lag_angle, rad_s_to_hz, rad_s_to_rpm

__all__ = ["Context", "Units", "table", "figure", "fig", "NotApplicable",
           "require_identical_blades", "glance"]


@dataclass(frozen=True)
class Units:
    """Conversions of the nondimensional results for a helicopter (None: not available)."""

    heli: object = None

    @property
    def on(self) -> bool:
        return self.heli is not None

    def rpm(self, w):
        """Rotor speed in rpm from omega~."""
        return float(rad_s_to_rpm(self.heli.omega_rad_s(w)))

    def hz(self, a):
        """Frequency in Hz from the nondimensional a~."""
        return float(rad_s_to_hz(self.heli.omega_rad_s(a)))

    def metres(self, x):
        """Fuselage displacement, m, from the scaled ``x~ = gamma x``."""
        return float(x) / self.heli.gamma

    def lag_deg(self, mode, n_blades):
        """Peak blade lag angle, degrees, of a cycle with multiblade amplitudes ``mode``."""
        kappa = self.heli.kappa
        return math.degrees(float(peak_lag_angle(complex(mode[1]) / kappa,
                                                 complex(mode[2]) / kappa, n_blades)))

    def lag_damper(self, nb):
        """Lag damper C_b (N m s/rad) for nb~ (:meth:`~groundres.model.rotorcraft.Helicopter.lag_damper_for`)."""
        return self.heli.lag_damper_for(nb)


@dataclass(frozen=True)
class Context:
    example: object
    n_speeds: int = 600
    df_speeds: int = 6
    tau: float = 1500.0
    figures: bool = True

    @property
    def model(self):
        return self.example.model

    @property
    def units(self) -> Units:
        return Units(self.example.helicopter)

    @property
    def ground(self):
        """The general model (SI for a helicopter, the paper's units otherwise)."""
        return self.example.ground

    @property
    def speed_range(self):
        """The speed range in the general model's unit (rad/s, or omega~)."""
        return tuple(self.example.speed_range)

    @property
    def omega_range(self):
        return tuple(self.example.omega_range)

    def grid(self, n=None):
        return np.linspace(*self.omega_range, n or self.n_speeds)


def _fmt(x, digits=4):
    if isinstance(x, str):
        return html.escape(x)
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "&ndash;"
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    return f"{float(x):.{digits}g}"


def table(headers, rows, cls="data") -> str:
    """An HTML table; cells are formatted numbers or escaped strings."""
    head = "".join(f"<th>{h}</th>" for h in headers)
    def cell(c):
        num = not isinstance(c, str) or c.endswith("%")
        return f'<td class="num">{_fmt(c)}</td>' if num else f"<td>{_fmt(c)}</td>"
    body = "".join("<tr>" + "".join(cell(c) for c in r) + "</tr>" for r in rows)
    return f'<table class="{cls}"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def figure(ctx: Context, build, caption: str) -> str:
    """An embedded PNG (base64 data URI) with its caption."""
    if not ctx.figures:
        return ""
    from ..plots.report_figs import png_base64

    data = png_base64(build())
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{caption}</figcaption></figure>")


def fig(name, *args):
    from ..plots import report_figs

    return getattr(report_figs, name)(*args)


class NotApplicable(Exception):
    """A section that does not apply to this model; the message says why (shown as a note)."""


def require_identical_blades(ctx: Context, what: str) -> None:
    """Raise NotApplicable for a dissimilar rotor: ``what`` needs the multiblade equations."""
    m = ctx.model
    if m is None:
        raise NotApplicable(
            f"{what} uses the paper's model, whose fuselage moves in x only; this one also "
            f"moves in other directions (the general nonlinear analyses: groundres lco and "
            f"simulate on the model file).")
    if not m.is_isotropic:
        damp = ", ".join(f"{b:.4g}" for b in m.blade_dampings)
        raise NotApplicable(
            f"{what} uses the multiblade equations (Eqs. 3-9), which need identical blades; "
            f"this rotor's blade dampings differ (nb~ = {damp}). The linear section above uses "
            f"the individual-blade equations (1)-(2) instead; for the nonlinear motion "
            f"simulate the individual-blade equations (A1): groundres simulate --equations "
            f"blades.")


def _rpm(u, w):
    return f" ({u.rpm(w):.4g} rpm)" if u.on else ""


def glance(summary: dict, labels: dict, u: Units) -> str:
    """The findings in a few lines, for the top of the page (``labels``: per section key,
    its status as worded on the page, ``"ok"`` or else)."""
    items = []
    lin = summary.get("linear") or {}
    if lin.get("bands_rpm") is not None:
        spans = [f"{lo:.4g}-{hi:.4g} rpm" for lo, hi in lin["bands_rpm"]]
        items.append("Linearly unstable: " + "; ".join(spans) if spans else
                     "No linear instability on the range.")
    elif "bands" in lin:
        spans = [f"omega~ {lo:.4g}-{hi:.4g}" + (f" ({u.rpm(lo):.4g}-{u.rpm(hi):.4g} rpm)"
                                                 if u.on else "") for lo, hi in lin["bands"]]
        items.append("Linearly unstable: " + "; ".join(spans) if spans else
                     "No linear instability on the range.")
    lco = summary.get("lco") or {}
    if lco.get("max_stable"):
        w, x = lco["max_stable"]
        dim = f", {u.metres(x):.3g} m" if u.on else ""
        items.append(f"Largest stable limit cycle: X~ = {x:.4g}{dim} at omega~ = {w:.4g}"
                     f"{_rpm(u, w)}.")
    elif "n_branches" in lco:
        items.append("No stable limit cycle on the range.")
    for j in lco.get("jumps", []):
        way = "increasing" if j["direction"] == "up" else "decreasing"
        items.append(f"Jump with speed {way} at omega~ = {j['omega']:.4g}{_rpm(u, j['omega'])}"
                     f": X~ {j['from_amplitude']:.3g} to {j['to_amplitude']:.3g}.")
    jun = summary.get("junction") or {}
    if jun.get("nb_critical"):
        items.append(f"Branches join at blade damping nb~ = {jun['nb_critical']:.5g}"
                     + (f" (lag damper {u.lag_damper(jun['nb_critical']):.4g} N m s/rad)"
                        if u.on else "") + ".")
    df = summary.get("df") or {}
    if df.get("max_df_error") is not None:
        items.append(f"Describing function vs exact orbit: amplitude error up to "
                     f"{100 * df['max_df_error']:.1f} %; stability labels agree on "
                     f"{df['labels_agree']} of {df['n_compared']} cycles"
                     + (f"; {df['no_orbit']} DF cycle(s) with no exact orbit"
                        if df.get("no_orbit") else "") + ".")
    items += [f"Section {k}: {v}." for k, v in labels.items() if v != "ok"]
    return "<ul class=\"glance\">" + "".join(f"<li>{html.escape(t)}</li>" for t in items) + \
        "</ul>"
