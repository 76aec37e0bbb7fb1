"""Design dicts by TOML key: read and set a key, apply values to the base design, drop the keys
the chosen tooth form / shape / coning law no longer uses, validate, load the base design."""

from __future__ import annotations

import copy
from typing import Any

from ..errors import InputError
from ..params import spec as fspec


def _selection(d: dict[str, Any]) -> dict[str, str]:
    out = {}
    for key in ("gear.tooth_profile", "wave_generator.shape", "cup.coning"):
        v = get_key(d, key)
        out[key] = v if isinstance(v, str) else str(fspec.field(key).default)
    return out


def get_key(d: dict[str, Any], key: str) -> Any:
    """The value at TOML key path ``key`` of a design dict (None if absent)."""
    f = fspec.field(key)
    node: Any = d
    for part in f.table.split(".") if f.table else []:
        node = node.get(part) if isinstance(node, dict) else None
    return node.get(f.name) if isinstance(node, dict) else None


def set_key(d: dict[str, Any], key: str, value: Any) -> None:
    """Set TOML key path ``key`` of a design dict (creating its tables)."""
    f = fspec.field(key)
    node = d
    for part in f.table.split(".") if f.table else []:
        node = node.setdefault(part, {})
    node[f.name] = value


def _drop_unused(d: dict[str, Any], keep: set[str]) -> None:
    """Remove the keys the design's tooth form / shape / coning law no longer uses (a changed
    selector), except those in ``keep`` (given explicitly: the loader then names them)."""
    sel = _selection(d)
    for f in fspec.fields():
        if f.key in keep or f.used_with(sel):
            continue
        node: Any = d
        for part in f.table.split(".") if f.table else []:
            node = node.get(part) if isinstance(node, dict) else None
        if isinstance(node, dict):
            node.pop(f.name, None)
    gear = d.get("gear")
    if isinstance(gear, dict) and gear.get("dcta") == {}:
        del gear["dcta"]


def with_values(base: dict[str, Any], values: dict[str, Any]) -> dict[str, Any]:
    """A copy of the design dict ``base`` with ``values`` (TOML key -> TOML value) set."""
    d = copy.deepcopy(base)
    for k, v in values.items():
        set_key(d, k, v)
    _drop_unused(d, set(values))
    return d


def _is_selector(key: str) -> bool:
    return key in ("gear.tooth_profile", "wave_generator.shape", "cup.coning")


def _validate(d: dict[str, Any], where: str) -> None:
    from ..io.config import params_from_dict

    try:
        params_from_dict(d)
    except InputError as exc:
        raise InputError(where, f"the base design is not valid: {exc}") from None


# --- keys and values ------------------------------------------------------------------------
