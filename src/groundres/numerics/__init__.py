"""Generic numerics that know nothing of rotors: Newton, continuation, shooting, intervals,
polynomials, spectra, the ODE integrator, interrupts, distributions, sampling, probabilities
and Sobol' indices."""

from ..exports import lazy_exports

_EXPORTS = {
    'continuation': ('pseudo_arclength', 'ContinuationResult', 'Fold', 'newton_corrector',),
    'integrate': (
        'RHS_SIGNATURE', 'RHS_TYPE', 'OdeResult', 'BatchResult', 'solve', 'solve_batch',
    ),
    'interrupt': (
        'STOP', 'request_stop', 'clear_stop', 'stop_requested', 'check_stop',
        'call_interruptible',
    ),
    'intervals': ('Band', 'bands_of', 'OutcomeBisection', 'bisect_outcome',),
    'newton': ('NewtonResult', 'fd_jacobian',),
    'polynomials': (
        'affine_rows', 'even_odd', 'frequency_rows', 'damping_rows', 'polyval_rows',
        'positive_roots', 'deflate_pair', 'hurwitz_quartic', 'max_real_root',
    ),
    'distributions': (
        'Distribution', 'Normal', 'Uniform', 'LogNormal', 'TruncatedNormal', 'Bernoulli',
        'DISTRIBUTIONS', 'distribution_from_dict',
    ),
    'sampling': ('Sample', 'sample',),
    'probability': (
        'ProbabilityEstimate', 'RQMCEstimate', 'probability_rqmc', 'Convergence', 'convergence',
    ),
    'sobol': ('SobolIndices', 'sobol_indices',),
    'shooting': (
        'FlowResult', 'variational_flow', 'shooting_residual', 'solve_orbit', 'ShootingResult',
        'floquet_split', 'FloquetSplit',
    ),
    'singular': ('SingularPointResult', 'singular_point', 'left_null_vector', 'extended_system',),
    'spectra': (
        'Cycles', 'Envelope', 'HarmonicContent', 'cycles', 'envelope', 'half_range',
        'harmonic_content', 'spectrum', 'Spectrum', 'log_linear_fit',
        'LogLinearFit', 'significant_trend',
    ),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
