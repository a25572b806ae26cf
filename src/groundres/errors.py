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
    """A ModelError whose message states rotor speeds of ``model``: a
    :class:`~groundres.status.SpeedMessage` of ``template`` (fields ``{unit}`` and
    ``{name:spec}`` for each of ``speeds``, in the model's unit, rad/s or omega~), so that
    the command line states them in the unit typed (rpm) where the library knows only the
    model's."""
    from .status import SpeedMessage

    return ModelError(SpeedMessage(template, model, **speeds))
