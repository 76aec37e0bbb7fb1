"""The canonical form of a design: a complete dict in design-file keys and units, and the
annotated TOML that ``strainwave examples --show`` prints; both generated from the field spec.
"""

from __future__ import annotations

import json
import math
import tomllib
from typing import Any

from ..params import DesignParams, spec
from ..params.spec import Field
from .config import _selection, _walk, preset_text

__all__ = [
    "params_to_dict",
    "annotated_toml",
    "load_table_toml",
    "load_leaves",
    "preset_show",
    "design_key",
]


def params_to_dict(params: DesignParams) -> dict[str, Any]:
    """The design as a complete TOML-ready dict (TOML keys and units), generated from the spec.

    The inverse of :func:`params_from_dict`: every key the design uses is written, defaults
    included, measured data inline (``measured_data``), so the dict is a self-contained,
    canonical description of the design (a sweep hashes it; results.json records it).
    Degree and micrometre values are rounded to 15 significant digits, which converts back to
    the same radians / millimetres bit for bit for every preset (a test checks it).
    """
    owners: dict[str, Any] = {
        "": params,
        "gear": params.gear,
        "gear.dcta": params.gear.dcta,
        "gear.s_tooth": params.gear.s_tooth,
        "wave_generator": params.wave_generator,
        "cup": params.cup,
        "analysis": params.analysis,
    }
    sel = {
        "gear.tooth_profile": params.gear.tooth_profile.value,
        "wave_generator.shape": params.wave_generator.shape.value,
        "cup.coning": params.cup.coning.value,
    }
    out: dict[str, Any] = {}
    for f in spec.fields():
        obj = owners[f.owner]
        if obj is None or not f.used_with(sel) or f.kind == "file":
            continue
        if f.kind == "pairs":
            assert f.columns is not None
            a, b = (
                (obj.table_angles, obj.table_values)
                if f.key == "wave_generator.table"
                else (obj.table_positions, obj.table_w0)
            )
            value: Any = {
                f.columns[0]: [
                    _round(math.degrees(x)) if f.key == "wave_generator.table" else x for x in a
                ],
                f.columns[1]: list(b),
            }
        elif f.kind == "measured":
            value = {
                "position_mm": list(obj.measured_positions),
                "phi_deg": [_round(math.degrees(x)) for x in obj.measured_angles],
                "w_mm": [list(r) for r in obj.measured_w],
            }
        else:
            value = getattr(obj, f.attr)
            if value is None:
                continue
            if f.kind == "enum":
                value = value.value
            elif f.kind == "str_list":
                value = list(value)
            elif f.unit in ("deg", "um"):
                value = _round(f.to_toml(value))
        node = out
        for part in f.table.split(".") if f.table else []:
            node = node.setdefault(part, {})
        node[f.name] = value
    return out


def _round(x: float) -> float:
    return float(f"{x:.15g}")


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(type(value))  # pragma: no cover - the spec has no other kinds


def _comment(f: Field) -> str:
    parts = [f.unit] if f.unit else []
    rng = f.range_text()
    if rng:
        parts.append(rng.replace(f" {f.unit}", "") if f.unit else rng)
    head = ", ".join(parts)
    return f"# {head + ': ' if head else ''}{f.doc}"


def load_leaves(table: dict[str, Any]) -> dict[str, Any]:
    """``load.KEY`` path -> value of every leaf of a (nested, parsed) ``[load]`` table."""
    out: dict[str, Any] = {}

    def walk(node: dict[str, Any], path: str) -> None:
        for k, v in node.items():
            if isinstance(v, dict):
                walk(v, f"{path}.{k}")
            else:
                out[f"{path}.{k}"] = v

    walk(table, "load")
    return out


def load_table_toml(table: dict[str, Any]) -> str:
    """A design file's ``[load]`` table (nested, as parsed) as annotated TOML: every key given,
    in the field spec's order and grouped by sub-table, each with its unit, range and meaning;
    ``""`` for an empty table.  Parsing the text gives ``{"load": table}`` back."""
    given = load_leaves(table)
    by_table: dict[str, list[str]] = {}
    for f in spec.fields("load"):
        if f.key in given:
            line = f"{f.name} = {_toml_value(given[f.key])}  {_comment(f)}"
            by_table.setdefault(f.table, []).append(line)
    out: list[str] = []
    for name, lines in by_table.items():
        out += ["", f"[{name}]", *lines]
    return "\n".join(out).lstrip("\n") + "\n" if out else ""


def annotated_toml(data: dict[str, Any], header: str = "") -> str:
    """A design file in canonical form, generated from the field spec.

    Every key given in ``data`` (a parsed design file) is written with a comment stating its
    unit, valid range and meaning; keys the design does not give but could (they apply to its
    tooth form / shape / coning law) are listed commented out with their default.  Loading the
    text gives the same :class:`DesignParams` as ``data`` (a test checks every preset).
    """
    given: dict[str, Any] = {}
    _walk(data, "", given)
    sel = _selection(given)
    out = [header.rstrip()] if header.strip() else []
    for table in spec.tables():
        own = [f for f in spec.fields() if f.table == table and f.used_with(sel)]
        plain = [f for f in own if f.kind not in ("pairs", "measured")]
        if not own:
            continue
        if table:
            out += ["", f"[{table}]"]
        for f in plain:
            if f.key in given:
                value = given[f.key]
                if f.kind == "str_list":
                    lines = ",\n".join(f"  {_toml_value(v)}" for v in value)
                    out.append(f"{f.name} = [\n{lines},\n]" if value else f"{f.name} = []")
                    continue
                out.append(f"{f.name} = {_toml_value(value)}  {_comment(f)}")
            elif f.kind in ("int", "float", "bool", "enum") and f.default is not None:
                if not f.required:
                    out.append(f"# {f.name} = {_toml_value(f.default)}  {_comment(f)}")
            elif f.default is None and f.kind in ("int", "float"):
                out.append(f"# {f.name} = ...  {_comment(f)} (default: derived)")
        for f in own:
            if f.kind in ("pairs", "measured") and f.key in given:
                value = given[f.key]
                out += ["", f"[{f.key}]  {_comment(f)}"]
                for col, arr in value.items():
                    out.append(f"{col} = {_toml_value(arr)}")
    return "\n".join(out).lstrip("\n") + "\n"


def preset_show(name: str) -> str:
    """What ``strainwave examples --show NAME`` prints: the preset in annotated canonical form,
    after the preset's own leading comments."""
    text = preset_text(name)
    header = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        header.append(line)
    return annotated_toml(tomllib.loads(text), "\n".join(header))


def design_key(params: DesignParams) -> str:
    """SHA-256 (hex) of the canonical design dict: equal for equal designs, whatever the file
    they came from (key order, comments, defaults written or not)."""
    import hashlib

    text = json.dumps(params_to_dict(params), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
