"""Linear stability: eigenvalues and bands, the paper's neutral curves (Eqs. 13-14), Floquet
theory, Deutsch's criterion, design answers."""

from ..exports import lazy_exports

_EXPORTS = {
    'design': (
        'StabilisingDamping', 'stabilising_damping', 'FailedDamperStudy',
        'failed_damper_study', 'StabilityMargin', 'stability_margin', 'peak_growth',
        'DEGRADATION',
    ),
    'deutsch': (
        'ResonanceSpeed', 'resonance_speed', 'deutsch_product', 'deutsch_nb', 'deutsch_band',
        'DeutschBand', 'DeutschComparison', 'deutsch_comparison',
    ),
    'bands': ('UnstableBands',),
    'eigen': (
        'LinearResponse', 'MODE_LABELS', 'Band', 'bands_of', 'StabilityMap',
        'eigenvalues', 'max_real_part', 'linear_response', 'unstable_bands', 'stability_map',
    ),
    'floquet': (
        'FloquetResponse', 'state_matrix_periodic', 'monodromy', 'step_count',
        'floquet_response', 'floquet_bands', 'floquet_max_real', 'trace_integral',
        'DamperDegradation', 'damper_degradation', 'fundamental_samples',
    ),
    'floquet_modes': ('fixed_frame_exponents',),
    'modes': (
        'ModalResponse', 'modal_response', 'state_matrix_of', 'growth_rate', 'mode_names_of',
        'MODE_VOCABULARY',
    ),
    'neutral': (
        'ABCoefficients', 'NeutralPoints', 'ab_coefficients', 'eq13_residuals', 'NeutralCurve',
        'neutral_curve', 'neutral_nb', 'neutral_speeds', 'required_blade_damping',
        'RequiredBladeDamping',
    ),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
