"""groundres: helicopter ground resonance with nonlinear dampers.

Implements and extends B. H. Tongue, "Limit Cycle Oscillations of a Nonlinear
Rotorcraft Model", AIAA Journal 22 (1984). One model, :class:`GroundModel`, for every
rotorcraft (the paper's, or any helicopter in SI units), and one function per question,
each taking any model, choosing its method from the model (``method="auto"``) and
recording the method it used in its result::

    import groundres as gr

    model = gr.example("hammond1974_failed")        # or gr.load_model("heli.toml")
    gr.unstable_bands(model, *model.speed_range).bands
    gr.limit_cycles(model, rpm=260).cycles
    gr.simulate(model, rpm=260).status

Speeds are in the model's own unit (rad/s for an SI model, omega~ for the paper's
scaled units); ``rpm=`` is accepted in their place for an SI model. The public API is
what this module exports (``__all__``); everything else is reached by its module path.
The errors load at once; everything else, the model and its damper laws included, on
first use (PEP 562), so ``import groundres`` and the command line stay fast, and the
import loads no numpy: ``python -m groundres`` imports this package before its command
line can catch a Ctrl-C, which then landed in numpy's import as a traceback.
"""

from .errors import ConvergenceError, GroundResError, ModelError
from .exports import lazy_exports
from .version import __version__

#: public name -> submodule that defines it (loaded on first access)
_LAZY = {
    # the model, its parts, damper laws and elements, the result status (numpy)
    "model.ground": ("GroundModel",),
    "model.components": ("Fuselage", "Rotor", "Blade"),
    "model.elements": ("Element",),
    "model.paper_form": ("PaperForm",),
    "model.damper_law": ("DamperLaw",),
    "model.dampers": ("Linear", "Quadratic", "LinearQuadratic", "Coulomb", "SmoothFriction",
                      "PowerLaw", "ReliefValve", "Elastomer", "Sum"),
    "status": ("Status",),
    # files and examples
    "io.reader": ("example", "load_model"),
    "io.writer": ("save_model",),
    "io.helicopter": ("Helicopter",),
    # the questions, one function each
    "linear.bands": ("unstable_bands", "UnstableBands", "linear_response"),
    "linear.modes": ("LinearResponse",),
    "linear.design": ("design", "Design"),
    "nonlinear.limit_cycles": ("limit_cycles", "LimitCycles"),
    "nonlinear.branches": ("branches", "Branches"),
    "nonlinear.junction": ("junction", "BranchJunction"),
    "timedomain.simulate": ("simulate", "Simulation"),
    "timedomain.orbits": ("periodic_orbits", "PeriodicOrbits"),
    "timedomain.threshold": ("basin_threshold", "BasinThreshold"),
    "timedomain.compare": ("compare", "Comparison"),
    "timedomain.ramp": ("spinup", "SpinUp"),
    "studies.run": ("sweep", "SweepResult", "load_sweep"),
    "studies.reliability": ("reliability", "ReliabilityResult"),
    "studies.uncertainty": ("read_uncertainty", "Uncertainty"),
    "report.page": ("write_report", "Report"),
    # measured records: their modes, against the model, the model fitted to them
    "identify.records": ("read_record",),
    "identify.analysis": ("identify_modes",),
    "identify.sweep": ("identify_sweep",),
    "identify.updating": ("fit_model",),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _LAZY, eager=(
    "__version__", "GroundResError", "ModelError", "ConvergenceError"))
