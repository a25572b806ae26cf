"""Which keys a TOML model file may hold: its tables by kind, and each table's keys.

The tables of :mod:`groundres.io`'s file format (documented there and in docs/index.md),
each key mapped to the field it sets and whether it is required; shared by the reader
(:func:`groundres.load_model`), the writer (:func:`groundres.io.writer.dumps_model`)
and the ``[uncertainty]`` table (:mod:`groundres.studies.uncertainty`).
"""

__all__ = ["HELICOPTER_KEYS", "LIST_FIELDS", "ROTATION_KEYS", "MODE_KEYS", "PHYSICAL_FUSELAGE",
           "MODEL_KEYS", "TABLES"]

#: TOML key of the [helicopter] table -> (Helicopter field, required).
HELICOPTER_KEYS = {
    "n_blades": ("n_blades", True),
    "blade_mass_kg": ("blade_mass", True),
    "first_moment_kg_m": ("first_moment", True),
    "lag_inertia_kg_m2": ("lag_inertia", True),
    "hinge_offset_m": ("hinge_offset", True),
    "fuselage_mass_kg": ("fuselage_mass", True),
    "gear_stiffness_N_per_m": ("gear_stiffness", True),
    "gear_damping_N_s_per_m": ("gear_damping", True),
    "hydraulic_coefficient_N_s2_per_m2": ("hydraulic_coefficient", False),
    "lag_damper_N_m_s_per_rad": ("lag_damper", True),
    "lag_dampers_N_m_s_per_rad": ("lag_dampers", False),
    "lag_spring_N_m_per_rad": ("lag_spring", False),
    "fuselage_mass_y_kg": ("fuselage_mass_y", False),
    "gear_stiffness_y_N_per_m": ("gear_stiffness_y", False),
    "gear_damping_y_N_s_per_m": ("gear_damping_y", False),
    "hub_height_m": ("hub_height", False),
    "hydraulic_coefficient_y_N_s2_per_m2": ("hydraulic_coefficient_y", False),
    "lag_damper_quadratic_N_m_s2_per_rad2": ("lag_damper_quadratic", False),
    "lag_dampers_quadratic_N_m_s2_per_rad2": ("lag_dampers_quadratic", False),
}
#: per-blade list keys of the [helicopter] table
LIST_FIELDS = ("lag_dampers", "lag_dampers_quadratic")
#: keys of the optional [helicopter.roll] and [helicopter.pitch] tables
ROTATION_KEYS = ("inertia_kg_m2", "stiffness_N_m_per_rad", "damping_N_m_s_per_rad")
#: keys of each [[helicopter.mode]] table (a fuselage mode; the modal form)
MODE_KEYS = ("mass_kg", "stiffness_N_per_m", "damping_N_s_per_m", "hub_x", "hub_y")
#: [helicopter] keys a modal fuselage does not need (it replaces them)
PHYSICAL_FUSELAGE = ("fuselage_mass_kg", "gear_stiffness_N_per_m", "gear_damping_N_s_per_m",
                     "fuselage_mass_y_kg", "gear_stiffness_y_N_per_m",
                     "gear_damping_y_N_s_per_m", "hub_height_m")
#: TOML key of the [model] table -> required.
MODEL_KEYS = {"epsilon": True, "nu0": True, "n0": True, "nb": True, "pb0": False,
              "n_blades": False, "kappa": False, "blade_damping": False}
#: the tables a file of each ``kind`` may hold
TABLES = {"helicopter": {"groundres", "helicopter", "speeds", "element", "uncertainty", "report"},
          "nondimensional": {"groundres", "model", "damper", "speeds", "uncertainty", "report"}}
