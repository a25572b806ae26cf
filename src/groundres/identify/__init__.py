"""Identification of measured records: the modes of a ground run, and the model that fits.

Records (CSV, netCDF) of fuselage motion and rotating-frame blade lag angles
(:mod:`.records`, :mod:`.columns`, :mod:`.checks`), blade angles to multiblade coordinates
(:mod:`.multiblade`), the modes of a record by a multi-channel subspace method (ERA and
its stabilisation diagram, refined by least squares: :mod:`.subspace`) and by moving-block
analysis (:mod:`.moving_block`), cross-checked (:mod:`.analysis`); speed sweeps against
the predicted damping (:mod:`.sweep`), model updating (:mod:`.updating`), the
amplitude-dependent damping of a nonlinear record (:mod:`.amplitude`). What this
subpackage asks of the model is in :mod:`.model_link`.
"""

from ..exports import lazy_exports

_EXPORTS = {
    "records": ("Record", "read_record", "write_record", "add_noise",
                "write_simulation_record", "record_from_simulation", "simulated_record"),
    "checks": ("check_record",),
    "multiblade": ("rotor_azimuth", "to_multiblade"),
    "analysis": ("identify", "record_speed"),
    "results": ("Estimate", "IdentifiedMode", "Identification", "MovingBlockEstimate"),
    "model_link": ("model_with", "predicted_modes", "PredictedModes", "simulate_motion",
                   "describing_function_poles", "fit_keys"),
    "sweep": ("identify_sweep", "Sweep", "compare_sweep", "SweepComparison", "rpm_windows"),
    "updating": ("fit_model", "ModelFit"),
    "amplitude": ("amplitude_damping", "AmplitudeDamping"),
}

__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
