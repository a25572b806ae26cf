"""groundres: helicopter ground resonance with nonlinear dampers.

Implements and extends B. H. Tongue, "Limit Cycle Oscillations of a Nonlinear
Rotorcraft Model", AIAA Journal 22 (1984). The public API is what this module
re-exports (``__all__``). The model, damper laws and multiblade equations load
at once; the analyses load on first use (PEP 562), so ``import groundres`` and
the command line stay fast and numba, xarray or dask load only when needed.

Naming: an analysis function returns the result class named like it
(``linear_response`` -> ``LinearResponse``, ``unstable_bands`` ->
``UnstableBands``, ``simulate`` -> ``Simulation``); the generic solvers of
:mod:`groundres.numerics` return scipy-style ``*Result`` objects. Former names
stay as aliases.
"""

from .errors import ConvergenceError, GroundResError, ModelError
from .exports import lazy_exports
from .model.dampers import Coulomb, DamperLaw, Linear, PowerLaw, Quadratic, ReliefValve
from .model.examples import Example, get_example
from .model.multiblade import (affine_characteristic, characteristic_poly, determinant, mck,
                               state_matrix)
from .model.rotorcraft import Helicopter, Rotorcraft
from .model.units import blade_lag_angles, rad_s_to_hz, rad_s_to_rpm, rpm_to_rad_s
from .status import Status
from .version import __version__

#: public name -> submodule that defines it (loaded on first access)
_LAZY = {
    # the general model and its elements
    "model.ground": ("GroundModel", "from_rotorcraft", "as_ground"),
    "model.components": ("Fuselage", "Rotor", "Blade"),
    "model.elements": ("Element",),
    "model.dampers": ("LinearQuadratic", "SmoothFriction", "Elastomer", "Sum",
                      "damper_from_dict"),
    "linear.modes": ("modal_response", "ModalResponse", "growth_rate"),
    "linear.design": ("stabilising_damping", "StabilisingDamping", "failed_damper_study",
                      "FailedDamperStudy", "stability_margin", "StabilityMargin"),
    "nonlinear.equivalent": ("equivalent_cycles", "equivalent_response"),
    "nonlinear.equivalent_results": ("EquivalentCycles", "EquivalentCycle", "EquivalentResponse"),
    "nonlinear.equivalent_model": ("EquivalentModel",),
    "timedomain.motion": ("simulate_ground", "GroundSimulation"),
    "timedomain.ground_orbits": ("ground_periodic_orbits", "GroundOrbits", "GroundOrbit"),
    "timedomain.elcheck": ("el_vs_exact", "ELComparison"),
    "timedomain.ramp": ("spinup", "SpinUp"),
    "timedomain.passage": ("passage_study", "PassageStudy", "rate_for_peak", "RateBound"),
    "studies.reliability": ("reliability", "ReliabilityResult"),
    # linear stability
    "linear.eigen": ("LinearResponse", "linear_response", "Band", "UnstableBands",
                     "unstable_bands", "StabilityMap", "stability_map", "eigenvalues",
                     "max_real_part", "MODE_LABELS"),
    "linear.neutral": ("ab_coefficients", "NeutralCurve", "neutral_curve", "neutral_nb",
                       "neutral_speeds", "required_blade_damping", "RequiredBladeDamping"),
    "linear.floquet": ("FloquetResponse", "floquet_response", "floquet_bands", "monodromy",
                       "DamperDegradation", "damper_degradation"),
    "linear.deutsch": ("resonance_speed", "deutsch_product", "deutsch_nb", "deutsch_band",
                       "DeutschBand", "DeutschComparison", "deutsch_comparison"),
    # describing-function limit cycles
    "nonlinear.describing": ("equivalent_damping", "equivalent_damping_derivative",
                             "numeric_equivalent_damping", "velocity_amplitudes"),
    "nonlinear.cycles": ("LimitCycle", "LimitCycles", "LimitCycleSet", "LcoResponse",
                         "limit_cycles", "lco_response", "frequency_polynomial",
                         "FrequencyPolynomial", "lag_amplitude", "lco_residual", "lco_jacobian",
                         "newton_lco", "NewtonLco", "NewtonResult"),
    "nonlinear.branches": ("branch_diagram", "trace_branches", "BranchDiagram", "Branch",
                           "BranchFold"),
    "nonlinear.jumps": ("hysteresis", "Hysteresis", "Jump"),
    "nonlinear.junction": ("branch_junction", "BranchJunction", "Junction", "junction_curve",
                           "JunctionCurve"),
    "nonlinear.asymptotics": ("large_speed_asymptotics", "LargeSpeedAsymptotics",
                              "Asymptotics"),
    # the paper itself
    "paper.parameters": ("TONGUE1984", "fit_paper_parameters", "statement_rows", "PaperFit",
                         "StatementRow"),
    "paper.scales": ("infer_scales", "DimensionalScales"),
    # generic numerics
    "numerics.continuation": ("pseudo_arclength", "ContinuationResult", "Fold"),
    "numerics.integrate": ("solve", "solve_batch", "OdeResult", "BatchResult",
                           "RHS_SIGNATURE", "DenseSolution"),
    "numerics.spectra": ("spectrum", "Spectrum", "envelope", "Envelope", "cycles", "Cycles"),
    # time domain
    "timedomain.simulate": ("simulate", "Simulation", "SimulationResult",
                            "DimensionalHistory", "initial_state", "to_multiblade"),
    "timedomain.equations": ("mbc_params", "blades_params", "forced_params",
                             "quasilinear_amplitude"),
    "timedomain.orbits": ("PeriodicOrbit", "periodic_orbit"),
    "timedomain.orbit_branches": ("PeriodicBranch", "periodic_branch"),
    "timedomain.orbit_junction": ("exact_junction", "ExactJunction"),
    "timedomain.dfcheck": ("DFComparison", "df_comparison", "compare_df"),
    "timedomain.threshold": ("BasinThreshold", "ThresholdResult", "basin_threshold"),
    "timedomain.harmonics": ("forced_comparison", "ForcedComparison"),
    # studies
    "io": ("load_model", "save_model"),
    "studies.spec": ("SweepSpec", "make_spec"),
    "studies.run": ("run_sweep", "sweep", "load_sweep", "SweepResult"),
    "studies.cluster": ("dask_client",),
    "report.page": ("Report", "build_report", "write_report"),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _LAZY, eager=(
    "__version__", "GroundResError", "ModelError", "ConvergenceError", "Status",
    "Rotorcraft", "Helicopter", "blade_lag_angles", "rpm_to_rad_s", "rad_s_to_rpm",
    "rad_s_to_hz", "DamperLaw", "Linear", "Quadratic", "Coulomb", "PowerLaw", "ReliefValve",
    "Example", "get_example",
    "mck", "state_matrix", "affine_characteristic", "characteristic_poly", "determinant"))
