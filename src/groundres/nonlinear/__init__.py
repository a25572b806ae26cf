"""Describing-function limit cycles: describing functions, every cycle at a speed, branches,
jumps, the junction, asymptotics."""

from ..exports import lazy_exports

_EXPORTS = {
    'asymptotics': ('Asymptotics', 'large_speed_asymptotics',),
    'branches': (
        'curve_value', 'curve_damping', 'curve_scale', 'Branch', 'BranchFold', 'BranchDiagram',
        'trace_branches', 'amplitude_on_curve', 'Jump', 'Hysteresis', 'hysteresis',
    ),
    'curve': ('curve_residual',),
    'cycles': (
        'LimitCycle', 'LimitCycleSet', 'LcoResponse', 'limit_cycles', 'lco_response',
        'frequency_polynomial', 'lag_amplitude', 'lco_residual', 'lco_jacobian',
        'residual_scale', 'newton_lco', 'NewtonResult',
    ),
    'describing': (
        'equivalent_damping', 'equivalent_damping_derivative', 'numeric_equivalent_damping',
        'velocity_amplitudes', 'has_closed_form',
    ),
    'jumps': ('find_jumps',),
    'junction': ('Junction', 'JunctionCurve', 'branch_junction', 'junction_curve',),
    'residual': ('newton',),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
