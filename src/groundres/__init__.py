"""groundres: helicopter ground resonance with nonlinear dampers.

Implements and extends B. H. Tongue, "Limit Cycle Oscillations of a Nonlinear
Rotorcraft Model", AIAA Journal 22 (1984). The public API is what this module
re-exports (``__all__``). The model, damper laws and multiblade equations load
at once; the analyses load on first use (PEP 562), so ``import groundres`` and
the command line stay fast and numba, xarray or dask load only when needed.
"""

from ._version import __version__
from .model.dampers import Coulomb, DamperLaw, Linear, PowerLaw, Quadratic, ReliefValve
from .exports import lazy_exports
from .errors import ConvergenceError, GroundResError, ModelError
from .status import Status
from .model.examples import Example, get_example
from .model.rotorcraft import Helicopter, Rotorcraft, blade_lag_angles, rad_s_to_rpm, rpm_to_rad_s
from .model.multiblade import affine_characteristic, characteristic_poly, determinant, mck, state_matrix

#: public name -> submodule that defines it (loaded on first access)
_LAZY = {
    # linear stability (issue 2)
    "linear.eigen": ("LinearResponse", "linear_response", "Band", "unstable_bands", "StabilityMap",
               "stability_map", "eigenvalues", "max_real_part", "MODE_LABELS"),
    "linear.neutral": ("ab_coefficients", "NeutralCurve", "neutral_curve", "neutral_nb",
                    "neutral_speeds", "required_blade_damping"),
    "linear.floquet": ("FloquetResponse", "floquet_response", "floquet_bands", "monodromy",
                "DamperDegradation", "damper_degradation"),
    "linear.deutsch": ("resonance_speed", "deutsch_product", "deutsch_nb", "deutsch_band",
                "DeutschComparison", "deutsch_comparison"),
    # describing-function limit cycles (issue 3)
    "nonlinear.describing": ("equivalent_damping", "equivalent_damping_derivative",
                   "numeric_equivalent_damping", "velocity_amplitudes"),
    "nonlinear.cycles": ("LimitCycle", "LimitCycleSet", "LcoResponse", "limit_cycles", "lco_response",
            "frequency_polynomial", "lag_amplitude", "lco_residual", "lco_jacobian",
            "newton_lco", "NewtonResult"),
    "numerics.continuation": ("pseudo_arclength", "ContinuationResult", "Fold"),
    "nonlinear.branches": ("trace_branches", "BranchDiagram", "Branch", "BranchFold", "hysteresis",
                 "Hysteresis", "Jump"),
    "nonlinear.junction": ("branch_junction", "Junction", "junction_curve", "JunctionCurve"),
    "nonlinear.asymptotics": ("large_speed_asymptotics", "Asymptotics"),
    "paper.parameters": ("TONGUE1984", "fit_paper_parameters", "statement_rows", "PaperFit",
                 "StatementRow"),
    "paper.scales": ("infer_scales", "DimensionalScales"),
    # time domain (issue 4)
    "numerics.integrate": ("solve", "solve_batch", "OdeResult", "BatchResult", "RHS_SIGNATURE"),
    "timedomain.simulate": ("simulate", "SimulationResult", "DimensionalHistory", "initial_state",
                            "to_multiblade"),
    "numerics.spectra": ("spectrum", "envelope", "Envelope", "cycles", "Cycles"),
    "timedomain.equations": ("mbc_params", "blades_params", "forced_params",
                             "quasilinear_amplitude"),
    "timedomain.orbits": ("PeriodicOrbit", "periodic_orbit"),
    "timedomain.orbit_branches": ("PeriodicBranch", "periodic_branch", "exact_junction",
                          "ExactJunction"),
    "timedomain.dfcheck": ("DFComparison", "compare_df"),
    "timedomain.threshold": ("ThresholdResult", "basin_threshold"),
    "timedomain.harmonics": ("forced_comparison", "ForcedComparison"),
    # studies (issue 5)
    "io": ("load_model", "save_model"),
    "studies.spec": ("SweepSpec", "make_spec"),
    # (the convenience function sweep_run.sweep is not re-exported: the name is the module's)
    "studies.run": ("run_sweep", "load_sweep", "SweepResult"),
    "studies.cluster": ("dask_client",),
    "report.page": ("Report", "build_report", "write_report"),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _LAZY, eager=(
    "__version__", "GroundResError", "ModelError", "ConvergenceError", "Status",
    "Rotorcraft", "Helicopter", "blade_lag_angles", "rpm_to_rad_s", "rad_s_to_rpm",
    "DamperLaw", "Linear", "Quadratic", "Coulomb", "PowerLaw", "ReliefValve",
    "Example", "get_example",
    "mck", "state_matrix", "affine_characteristic", "characteristic_poly", "determinant"))
