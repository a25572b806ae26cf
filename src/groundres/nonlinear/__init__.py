"""Describing-function limit cycles: describing functions, every cycle at a speed, branches,
jumps, the junction, asymptotics."""

from ..exports import lazy_exports

_EXPORTS = {
    'asymptotics': ('LargeSpeedAsymptotics', 'Asymptotics', 'large_speed_asymptotics',),
    'branches': (
        'curve_value', 'curve_damping', 'curve_scale', 'Branch', 'BranchFold', 'BranchDiagram',
        'branch_diagram', 'trace_branches', 'amplitude_on_curve',
    ),
    'curve': ('curve_residual',),
    'cycles': (
        'LimitCycle', 'LimitCycles', 'LimitCycleSet', 'LcoResponse', 'limit_cycles',
        'lco_response', 'frequency_polynomial', 'FrequencyPolynomial', 'lag_amplitude',
        'lco_residual', 'lco_jacobian', 'residual_scale', 'newton_lco', 'NewtonLco',
        'NewtonResult',
    ),
    'describing': (
        'equivalent_damping', 'equivalent_damping_derivative', 'numeric_equivalent_damping',
        'velocity_amplitudes',
    ),
    'equivalent': ('equivalent_cycles', 'equivalent_response',),
    'equivalent_model': ('equivalent_coefficients', 'EquivalentModel',),
    'equivalent_results': ('EquivalentCycle', 'EquivalentCycles', 'EquivalentResponse',),
    'equivalent_continuation': ('EquivalentFold', 'EquivalentBranch', 'EquivalentDiagram',
                                'equivalent_branches',),
    'jumps': ('Jump', 'Hysteresis', 'hysteresis',),
    'speed_choice': ('cycle_speeds', 'stable_cycle_speeds',),
    'junction': (
        'BranchJunction', 'Junction', 'JunctionCurve', 'branch_junction', 'junction_curve',
        'junction_system',
    ),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
