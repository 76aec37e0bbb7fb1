"""Error and warning types of strainwave.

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
    "GeometryWarning",
]


class StrainwaveError(Exception):
    """Base class of every error raised by strainwave."""


class InputError(StrainwaveError, ValueError):
    """A parameter is missing, of the wrong type, or outside its valid range."""

    def __init__(self, parameter: str, message: str) -> None:
        self.parameter = parameter
        super().__init__(f"{parameter}: {message}")


class ConvergenceError(StrainwaveError, RuntimeError):
    """An iterative method did not reach its tolerance."""


class GeometryError(StrainwaveError, RuntimeError):
    """A geometric construction is impossible (e.g. a curve that does not exist)."""


class DesignError(StrainwaveError):
    """The design cannot work: no conjugate contact, interference everywhere, ...

    Raised instead of returning NaN or a silently wrong number.
    """


class GeometryWarning(UserWarning):
    """A design works but a check failed (e.g. a small radial clearance)."""
