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
The model, damper laws and errors load at once; the analyses load on first use (PEP
562), so ``import groundres`` and the command line stay fast.
"""

from .errors import ConvergenceError, GroundResError, ModelError
from .exports import lazy_exports
from .model.components import Blade, Fuselage, Rotor
from .model.damper_law import DamperLaw
from .model.dampers import (Coulomb, Elastomer, Linear, LinearQuadratic, PowerLaw, Quadratic,
                            ReliefValve, SmoothFriction, Sum)
from .model.elements import Element
from .model.ground import GroundModel
from .model.paper_form import PaperForm
from .status import Status
from .version import __version__

#: public name -> submodule that defines it (loaded on first access)
_LAZY = {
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
    "__version__", "GroundResError", "ModelError", "ConvergenceError", "Status",
    "GroundModel", "Fuselage", "Rotor", "Blade", "Element", "PaperForm",
    "DamperLaw", "Linear", "Quadratic", "LinearQuadratic", "Coulomb", "SmoothFriction",
    "PowerLaw", "ReliefValve", "Elastomer", "Sum"))
