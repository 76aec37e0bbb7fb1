"""Validation helpers shared by the ``...Params`` classes (all driven by the field spec)."""

from __future__ import annotations

from typing import Any

from ..errors import InputError
from . import spec

__all__ = ["_d", "_validate", "_range", "_err"]


def _d(key: str) -> Any:
    """The internal-unit default of a parameter, from the spec."""
    f = spec.field(key)
    return f.to_internal(f.default)


def _validate(obj: object, owner: str) -> None:
    """Type, finiteness, static range and choices of every spec field held by ``obj``."""
    for f in spec.fields():
        if f.owner != owner or f.kind not in ("int", "float", "bool", "enum"):
            continue
        value = spec.check_field(f, getattr(obj, f.attr))
        if f.kind == "enum":
            object.__setattr__(obj, f.attr, value)


def _range(
    owner: str, attr: str, value: float, lo: float | None, hi: float | None, **kw: Any
) -> None:
    """A range check whose bounds depend on other parameters (all in internal units)."""
    f = spec.field_of(owner, attr)
    conv = f.to_toml
    spec.check_range(
        f,
        conv(value),
        None if lo is None else conv(lo),
        None if hi is None else conv(hi),
        **kw,
    )


def _err(owner: str, attr: str, message: str) -> InputError:
    return InputError(spec.field_of(owner, attr), message)
