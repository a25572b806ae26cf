"""The rotorcraft: nondimensional and SI models, damper laws, the multiblade equations, built-in examples."""

from ..exports import lazy_exports

_EXPORTS = {
    'dampers': (
        'DamperLaw', 'Linear', 'Quadratic', 'LinearQuadratic', 'Coulomb', 'SmoothFriction',
        'PowerLaw', 'ReliefValve', 'Elastomer', 'Sum', 'damper_from_dict',
    ),
    'elements': ('Element', 'Target', 'element_from_dict', 'targets', 'linearised',),
    'examples': (
        'Example', 'get_example', 'EXAMPLES', 'HAMMOND_HYDRAULIC', 'HAMMOND_Y', 'TONGUE1984',
        'hammond1974_helicopter',
    ),
    'components': ('Blade', 'Rotor', 'Fuselage',),
    'ground': ('GroundModel', 'from_rotorcraft', 'as_ground', 'multiblade_coordinates',),
    'multiblade': (
        'InverseColeman', 'inverse_coleman', 'mck', 'speed_matrices', 'state_matrix',
        'affine_characteristic', 'characteristic_poly', 'determinant',
    ),
    'nondimensional': ('Rotorcraft',),
    'helicopter': ('Helicopter',),
    'rotorcraft': ('blade_lag_angles', 'rpm_to_rad_s', 'rad_s_to_rpm',),
    'units': ('peak_lag_angle', 'rad_s_to_hz',),
}
__all__, __getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
