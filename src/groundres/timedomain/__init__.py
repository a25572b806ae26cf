"""The exact nonlinear equations in time: the compiled kernel, simulation, periodic orbits,
DF-vs-exact checks, the basin threshold."""

from ..exports import lazy_exports

_EXPORTS = {
    'dfcheck': (
        'DFComparison', 'df_comparison', 'compare_df', 'settled_first_harmonic', 'SettledHarmonic',
        'blade_state',
    ),
    'elcheck': ('ELRow', 'ELComparison', 'el_vs_exact',),
    'end_cycle': ('FinalCycle', 'final_cycle',),
    'envelope': ('EnvelopeJump', 'envelope_jumps',),
    'equations': (
        'KINEMATICS', 'damper_element', 'mbc_params', 'blades_params', 'ground_params',
        'ground_multiblade_params', 'forced_params', 'quasilinear_amplitude', 'state_size',
    ),
    'final_state': ('FINAL_STATES',),
    'ground_orbit_branches': ('GroundOrbitBranch', 'ground_orbit_branch',),
    'ground_orbits': (
        'GroundOrbit', 'GroundOrbits', 'ground_periodic_orbits', 'ground_orbit_from_seed',
        'multiblade_vector_field', 'equivalent_seed',
    ),
    'ground_threshold': ('GroundThreshold', 'ground_threshold', 'start_outcome',
                         'cyclic_lag_direction',),
    'harmonics': (
        'ForcedComparison', 'forced_comparison', 'HarmonicContent', 'harmonic_content',
    ),
    'kernel': (
        'kernel_for', 'integrate', 'integrate_batch', 'LINEAR', 'EXACT', 'SECOND_ORDER',
        'LAWS', 'ELEMENT_WIDTH', 'pack', 'law_force', 'elastomer_force',
    ),
    'motion': ('GroundSimulation', 'simulate_ground', 'ground_initial_state',
               'multiblade_applies',),
    'orbit_branches': (
        'PeriodicBranch', 'periodic_branch', 'nearest_df_cycle', 'branches_joined',
    ),
    'orbit_junction': ('ExactJunction', 'exact_junction',),
    'orbits': (
        'PeriodicOrbit', 'periodic_orbit', 'orbit_from_seed', 'df_seed', 'ShootingSeed',
        'mbc_vector_field', 'orbit_harmonics', 'STABILITY_MARGIN',
    ),
    'passage': (
        'PassageStudy', 'passage_study', 'RateBound', 'rate_for_peak', 'JumpPair',
        'JumpComparison', 'jump_comparison',
    ),
    'ramp': ('SpinUp',),
    'simulate': (
        'EQUATIONS', 'OUTCOMES', 'DimensionalHistory', 'Simulation', 'SimulationResult',
        'initial_state', 'to_multiblade',
    ),
    'speed_profile': ('speed_history',),
    'states': ('lag_degrees',),
    'threshold': (
        'BasinThreshold', 'ThresholdResult', 'basin_threshold', 'classify_starts',
        'coexisting_pair',
    ),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
