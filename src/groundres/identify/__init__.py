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
