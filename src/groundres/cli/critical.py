"""``groundres critical``: the blade damping at which the LCO branches join.

Solves the singular point of the limit-cycle curve directly
(:func:`groundres.junction.branch_junction`). The fuselage damping ``--n0`` is
accepted but does not change nb~_crit (Fig. 13 of Tongue 1984); it only sets
the amplitude reported at the junction. ``--nb`` is ignored. With ``--json``
one object is printed: ``{"nb_critical", "omega", "frequency", "amplitude",
"epsilon", "nu0", "n0", "success", "message"}``. Exit status 3 if Newton
fails (the JSON is still printed, with ``success: false``).
"""

from __future__ import annotations

from ._common import add_model_options, emit_json, model_from_args

__all__ = ["register", "run"]


def register(sub) -> None:
    p = sub.add_parser("critical", help="blade damping nb~ at which the LCO branches join")
    add_model_options(p, nb_required=False)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _fill_n0(args):
    """``--n0`` is irrelevant to nb_crit: default it to 0 when no example supplies it."""
    if args.n0 is None and not args.example and not args.model:
        args.n0 = "0"


def run(args) -> int:
    from ..nonlinear.junction import branch_junction

    _fill_n0(args)
    model = model_from_args(args)
    jn = branch_junction(model)
    out = {"nb_critical": jn.nb, "omega": jn.omega, "frequency": jn.frequency,
           "amplitude": jn.amplitude, "epsilon": jn.epsilon, "nu0": jn.nu0, "n0": jn.n0,
           "success": jn.success, "message": jn.message}
    if args.json:
        emit_json(out)
    elif jn.success:
        print(f"nb_critical = {jn.nb:.10g} at omega~ = {jn.omega:.8g}, "
              f"frequency a~ = {jn.frequency:.8g} (X~ = {jn.amplitude:.6g} for n0~ = "
              f"{jn.n0:g}); {jn.message}")
    else:
        print(f"no junction found: {jn.message}")
    return 0 if jn.success else 3
