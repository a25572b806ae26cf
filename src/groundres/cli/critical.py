"""``groundres critical``: the blade damping at which the LCO branches join.

Solves the singular point of the limit-cycle curve directly
(:func:`groundres.nonlinear.junction.branch_junction`). The fuselage damping ``--n0`` is
accepted but does not change nb~_crit (Fig. 13 of Tongue 1984); it only sets
the amplitude reported at the junction. ``--nb`` is refused: nb~ is what is solved
for. With ``--json`` one object is printed: ``{"command", "model" (the block every
command prints), "method" ("polynomial": the route of these keys, also with
``--exact``), "units", "nb_critical", "omega", "frequency" (a~), "amplitude" (x~),
"epsilon", "nu0", "n0", "status", "success", "message", "elapsed_s"}``, and for a model
in SI units ``rpm``,
``rad_s``, ``frequency_rad_s``, ``frequency_hz`` and ``amplitude_x_m`` of the junction.
Exit status 3 if Newton fails (the JSON is still printed, with ``success: false``).

``--exact`` adds the junction of the exact periodic orbits of Eqs. (21)-(23)
(:func:`groundres.timedomain.exact_junction`: a singular point of the shooting
equations, seeded from the describing-function junction; a few seconds). It
depends slightly on n0~. The JSON gains ``exact_method`` ("shooting", the route of the
``exact_*`` keys, as ``method`` is that of ``nb_critical``), ``exact_nb_critical``,
``exact_omega``, ``exact_frequency``, ``exact_period``, ``exact_amplitude`` (first
harmonic X~), ``exact_max_abs_x``, ``exact_unit_multiplier_gap``, ``exact_success``,
``exact_message``; exit status 3 if either solver fails, and then ``status``,
``success`` and ``message`` are the failed one's.
"""

from __future__ import annotations

import math
import time

from ..errors import ModelError
from ..io.units import Units, model_summary
from ._model import add_model_options, model_from_args
from ._output import emit_json, exit_status

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("critical", help="blade damping nb~ at which the LCO branches join")
    add_model_options(p, nb_required=False)
    p.add_argument("--exact", action="store_true",
                   help="also solve the junction of the exact periodic orbits (shooting "
                        "on Eqs. 21-23, seeded from the describing function; depends "
                        "slightly on --n0; costs a few seconds, about 20 integrations "
                        "per Newton step)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _fill_n0(args):
    """``--n0`` is irrelevant to nb_crit: default it to 0 when no example supplies it."""
    if args.n0 is None and not args.example and not args.model:
        args.n0 = "0"


def _check_exact(model) -> None:
    from ..model.dampers import Quadratic

    if not isinstance(model.damper, Quadratic):
        raise ModelError(f"--exact needs the paper's quadratic gear damper (Eq. 21), got "
                         f"{model.damper.to_dict().get('law')!r}")


#: the route of the exact_* keys (``method`` names that of nb_critical, omega, ...)
EXACT_METHOD = "shooting"


def _exact_keys(ex) -> dict:
    return {"exact_method": EXACT_METHOD, "exact_nb_critical": ex.nb, "exact_omega": ex.omega,
            "exact_frequency": ex.frequency, "exact_period": ex.period,
            "exact_amplitude": ex.amplitude, "exact_max_abs_x": ex.max_abs_x,
            "exact_unit_multiplier_gap": ex.unit_multiplier_gap,
            "exact_success": ex.success, "exact_message": ex.message}


def _exact_line(ex) -> str:
    if not ex.success:
        return f"exact orbits: no junction found: {ex.message}"
    return (f"exact orbits: nb_critical = {ex.nb:.10g} at omega~ = {ex.omega:.8g}, "
            f"frequency = {ex.frequency:.8g} (X~ = {ex.amplitude:.6g}, max |x~| = "
            f"{ex.max_abs_x:.6g}); {ex.message}")


def run(args) -> int:
    from ..nonlinear.junction import branch_junction

    start = time.perf_counter()
    if args.nb is not None:
        raise ModelError(f"--nb: critical solves for the blade damping nb~ at which the "
                         f"branches join, so a given one would be ignored; drop --nb "
                         f"{args.nb}")
    _fill_n0(args)
    full = model_from_args(args)
    model = full.paper
    if model is None:
        raise ModelError(f"the branch junction is a question of the paper's form (Tongue "
                         f"1984, Figs. 9, 12, 13); {full.name!r} has none (its fuselage "
                         f"moves in more than x, or it has other nonlinear elements)")
    if args.exact:
        model.require_isotropic("--exact")
        _check_exact(model)
    jn = branch_junction(model)
    units = Units(full, "omega")                 # the junction is a nondimensional answer
    out = {"command": "critical", "model": model_summary(full), "method": "polynomial",
           "units": units.block(), "nb_critical": jn.nb, "omega": jn.omega,
           "frequency": jn.frequency, "amplitude": jn.amplitude}
    if units.si:                                 # its speed, frequency and x in SI too
        sc = full.scales
        out |= {k: v for k, v in units.speed_keys(jn.omega * sc.speed).items()
                if k in ("rpm", "rad_s")}
        out |= {k: v for k, v in units.frequency_keys(jn.frequency * sc.speed).items()
                if k != "frequency"}
        out["amplitude_x_m"] = jn.amplitude / sc.length
    out |= {"epsilon": jn.epsilon, "nu0": jn.nu0, "n0": jn.n0, "status": jn.status.code,
            "success": jn.success, "message": jn.message}
    ok = jn.success
    ex = None
    if args.exact:
        from ..timedomain.orbit_junction import exact_junction

        ex = exact_junction(model, seed=jn)
        out.update(_exact_keys(ex))
        if jn.success and not ex.success:       # the command's outcome, as its exit status
            out |= {"status": ex.status.code, "success": False,
                    "message": f"the exact junction: {ex.message}"}
        ok = ok and ex.success
    out["elapsed_s"] = time.perf_counter() - start
    if args.json:
        emit_json(out)
    else:
        if jn.success:
            amp = f"X~ = {jn.amplitude:.6g}" if math.isfinite(jn.amplitude) else \
                "no limit cycle there"
            print(f"nb_critical = {jn.nb:.10g} at omega~ = {jn.omega:.8g}, "
                  f"frequency a~ = {jn.frequency:.8g} ({amp} for n0~ = {jn.n0:g}); "
                  f"{jn.message}")
        else:
            print(f"no junction found: {jn.message}")
        if ex is not None:
            print(_exact_line(ex))
    why = jn.message if not jn.success else (ex.message if ex is not None else "")
    return exit_status(ok, why, "critical")
