"""Exception hierarchy of groundres (house style, habit 7)."""

__all__ = ["GroundResError", "ModelError", "ConvergenceError", "speed_error"]


class GroundResError(Exception):
    """Root of every error raised on purpose by groundres."""


class ModelError(GroundResError, ValueError):
    """Bad input: a parameter outside its allowed range, a malformed option or file.

    The message names the parameter, its value and the allowed range, so the
    command line can print it as one line and exit with status 2.
    """


class ConvergenceError(GroundResError, RuntimeError):
    """A solver failed where the caller asked it to raise instead of returning a status."""


def speed_error(template: str, model, **speeds) -> ModelError:
    """A ModelError whose message states rotor speeds of ``model``: ``template``'s fields
    ``{unit}`` and ``{name:spec}`` for each of ``speeds`` (in the model's unit, rad/s or
    omega~). It carries them (``template``, ``speeds``, ``model``) so that the command line
    states them in the unit typed (rpm) where the library knows only the model's."""
    error = ModelError(template.format(unit=model.speed_unit, **speeds))
    error.template, error.speeds, error.model = template, speeds, model
    return error
