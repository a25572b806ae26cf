"""Options shared by the commands: the model, the rotor speeds, JSON output.

One place to import them from; each lives in the module of its question:
:mod:`._model` (which model), :mod:`._speeds` (which rotor speeds), :mod:`._output`
(output paths, JSON, figures).
"""

from __future__ import annotations

from ._model import (Target, add_model_options, add_source_options, example_helicopter,
                     example_names, int_option, model_from_args, parse_float,
                     parse_lag_dampers, source_example, target_from_args)
from ._output import (check_out_folder, check_out_path, check_plot_path, emit_json, jsonable,
                      save_figure)
from ._speeds import (MAX_SPEEDS, add_omega_option, example_omega_tilde, parse_omega,
                      speeds_from_args, target_speeds)

__all__ = [
    "int_option",
    "example_names",
    "Target",
    "target_from_args",
    "target_speeds",
    "example_omega_tilde",
    "add_model_options",
    "model_from_args",
    "add_omega_option",
    "parse_omega",
    "parse_float",
    "emit_json",
    "jsonable",
    "speeds_from_args",
    "source_example",
    "parse_lag_dampers",
    "example_helicopter",
    "check_plot_path",
    "check_out_path",
    "check_out_folder",
    "MAX_SPEEDS",
    "save_figure",
    "add_source_options",
]
