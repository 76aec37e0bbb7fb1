"""Error types of strainwave.

Every error names the offending parameter, the value it got, the valid range and, where it
helps, what to change.  The CLI prints ``str(error)`` as one line and exits non-zero.
"""

from __future__ import annotations

__all__ = [
    "StrainwaveError",
    "InputError",
    "ConvergenceError",
    "GeometryError",
    "DesignError",
    "parameter_error",
]


class StrainwaveError(Exception):
    """Base class of every error raised by strainwave."""


class InputError(StrainwaveError, ValueError):
    """A parameter is missing, of the wrong type, or outside its valid range."""

    def __init__(self, parameter: object, message: str) -> None:
        #: the field spec entry (:class:`strainwave.params.spec.Field`) when the error is about a
        #: design parameter, else None; ``parameter`` is its TOML key or another name
        self.field = parameter if hasattr(parameter, "key") else None
        self.parameter: str = str(getattr(parameter, "key", parameter))
        self.message = message
        super().__init__(f"{self.parameter}: {message}")


class ConvergenceError(StrainwaveError, RuntimeError):
    """An iterative method did not reach its tolerance."""


class GeometryError(StrainwaveError, RuntimeError):
    """A geometric construction is impossible (e.g. a curve that does not exist)."""


class DesignError(StrainwaveError):
    """The design cannot work: no conjugate contact, interference everywhere, ...

    Raised instead of returning NaN or a silently wrong number.
    """


def parameter_error(owner: str, attr: str, message: str) -> InputError:
    """An :class:`InputError` about the parameter held by attribute ``attr`` of the Params at
    ``owner`` (``"gear"``, ``"gear.dcta"``, ``"wave_generator"``, ``"cup"``, ``"analysis"``).

    The numerical core names parameters by their Python attribute; the error carries the field
    spec entry, whose TOML key the message shows.
    """
    from .params.spec import field_of  # lazy: the spec sits above this module

    return InputError(field_of(owner, attr), message)
