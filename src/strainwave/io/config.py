"""TOML design files and presets -> :class:`~strainwave.params.DesignParams`.

The loader is generated from the field spec (:mod:`strainwave.params.spec`): every key it
accepts, its type, unit conversion (degrees -> radians, micrometres -> millimetres, the only
place this happens), which tooth form / shape / coning law it belongs to, and what is required.
Strict: unknown keys (with a did-you-mean), keys the chosen tooth form / shape / coning law
does not use, wrong types (``81.0`` where an integer is required is refused: write ``81``),
strings or nested arrays in number arrays, NaN / inf anywhere, and missing required keys are
all :class:`~strainwave.errors.InputError` naming the TOML key.
"""

from __future__ import annotations

import csv
import difflib
import io
import json
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..params import (
    AnalysisParams,
    CupParams,
    DctaParams,
    DesignParams,
    GearParams,
    WaveGeneratorParams,
    spec,
)
from ..params.spec import Field, fmt

__all__ = [
    "load_config",
    "loads_config",
    "load_preset",
    "preset_names",
    "preset_text",
    "preset_dir",
    "params_from_dict",
    "params_to_dict",
    "annotated_toml",
    "read_measured_csv",
]

#: selector keys: the choices that decide which other keys a design uses
SELECTORS = ("gear.tooth_profile", "wave_generator.shape", "cup.coning")
_EXAMPLE_HINT = "start from a preset: strainwave examples --show seed-L80 > my.toml"


def _children(table: str) -> list[str]:
    """Names of the sub-tables of ``table`` that hold fields of their own."""
    out = []
    for t in spec.tables():
        parent, _, name = t.rpartition(".")
        if t and parent == table and name not in out:
            out.append(name)
    return out


def _unknown(key: str, valid: list[str]) -> InputError:
    name = key.rpartition(".")[2]
    close = difflib.get_close_matches(name, valid, n=1, cutoff=0.6)
    hint = f"; did you mean {close[0]!r}?" if close else f"; valid keys are {', '.join(valid)}"
    return InputError(key, f"unknown key{hint}")


def _walk(data: dict[str, Any], table: str, given: dict[str, Any]) -> None:
    """Collect ``key path -> raw TOML value`` of every field given, rejecting unknown keys."""
    own = {f.name: f for f in spec.fields() if f.table == table}
    subs = _children(table)
    prefix = f"{table}." if table else ""
    for key, value in data.items():
        path = prefix + key
        if key in own:
            given[path] = value
        elif key in subs:
            if not isinstance(value, dict):
                raise InputError(
                    path, f"must be a table ([{path}]), got {type(value).__name__} {value!r}"
                )
            _walk(value, path, given)
        else:
            raise _unknown(path, sorted([*own, *subs]))


def _number(key: str, value: Any, integer: bool = False) -> float:
    if isinstance(value, list):
        raise InputError(key, "must be a number, got a nested array")
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(key, f"must be a number, got {type(value).__name__} {value!r}")
    try:
        v = float(value)
    except OverflowError:
        raise InputError(key, f"got an integer with {len(str(value))} digits; too large") from None
    if not math.isfinite(v):
        raise InputError(key, f"must be finite, got {fmt(v)}")
    return v


def _pairs(f: Field, value: Any) -> tuple[tuple[float, ...], tuple[float, ...]]:
    assert f.columns is not None
    a_name, b_name = f.columns
    if not isinstance(value, dict):
        raise InputError(f, f"must be a table with arrays {a_name!r} and {b_name!r}")
    for k in value:
        if k not in f.columns:
            raise _unknown(f"{f.key}.{k}", list(f.columns))
    out = []
    for name in f.columns:
        arr = value.get(name)
        if not isinstance(arr, list):
            raise InputError(
                f"{f.key}.{name}",
                f"is required: an array of numbers ({a_name!r} and {b_name!r} of equal length)",
            )
        out.append(tuple(_number(f"{f.key}.{name}[{i}]", v) for i, v in enumerate(arr)))
    return out[0], out[1]


def _convert(f: Field, value: Any) -> Any:
    """Type check a raw TOML value and convert it to internal units."""
    if f.kind in ("int", "float"):
        spec.check_number(f, value)
        return f.to_internal(value)
    if f.kind == "bool":
        if not isinstance(value, bool):
            raise InputError(f, f"must be true or false, got {value!r}")
        return value
    if f.kind in ("enum", "str", "file"):
        if not isinstance(value, str):
            raise InputError(f, f"must be a string, got {type(value).__name__} {value!r}")
        return spec.check_field(f, value) if f.kind == "enum" else value
    if f.kind == "str_list":
        if not isinstance(value, list) or not all(isinstance(n, str) for n in value):
            raise InputError(f, "must be an array of strings")
        return tuple(value)
    return value  # pairs: handled by the caller


def _selection(given: dict[str, Any]) -> dict[str, str]:
    sel = {}
    for key in SELECTORS:
        f = spec.field(key)
        value = given.get(key, f.default)
        sel[key] = spec.check_field(f, _convert(f, value)).value
    return sel


def params_from_dict(data: dict[str, Any], base_dir: Path | None = None) -> DesignParams:
    """Validate a parsed design file (see ``strainwave examples --show seed-L80``).

    ``base_dir`` resolves relative file names (``wave_generator.measured_file``).
    """
    if not isinstance(data, dict):
        raise InputError("design file", "must be a TOML document")
    given: dict[str, Any] = {}
    _walk(data, "", given)
    missing = [f.key for f in spec.fields() if f.required and f.key not in given]
    if missing:
        where = "no [gear] table" if "gear" not in data else "the [gear] table is incomplete"
        raise InputError(
            "gear",
            f"{where}: missing required keys {', '.join(missing)}; {_EXAMPLE_HINT}",
        )
    sel = _selection(given)
    for key in given:
        f = spec.field(key)
        unmet = f.unmet(sel)
        if unmet is not None:
            selector, allowed = unmet
            want = " or ".join(f'"{a}"' for a in allowed)
            raise InputError(
                f,
                f"is used only with {selector} = {want}, but the design has "
                f'{selector.rpartition(".")[2]} = "{sel[selector]}"; remove the key or change '
                f"{selector}",
            )
    kw: dict[str, dict[str, Any]] = {
        o: {} for o in ("", "gear", "gear.dcta", "wave_generator", "cup", "analysis")
    }
    for key, value in given.items():
        f = spec.field(key)
        if f.kind == "pairs":
            continue
        kw[f.owner][f.attr] = value if f.kind == "measured" else _convert(f, value)
    wg, cup = kw["wave_generator"], kw["cup"]
    if "wave_generator.table" in given:
        ang, val = _pairs(spec.field("wave_generator.table"), given["wave_generator.table"])
        wg["table_angles"] = tuple(math.radians(a) for a in ang)
        wg["table_values"] = val
    if "cup.coning_table" in given:
        pos, w0 = _pairs(spec.field("cup.coning_table"), given["cup.coning_table"])
        cup["table_positions"], cup["table_w0"] = pos, w0
    if sel["wave_generator.shape"] == "measured":
        f = spec.field("wave_generator.measured_file")
        name, inline = wg.pop("measured_file", None), wg.pop("measured_data", None)
        waves = int(kw["gear"].get("wave_count", spec.field("gear.wave_count").default))
        if name is not None and inline is not None:
            raise InputError(f, "give either measured_file or measured_data, not both")
        if inline is not None:
            wg.update(_measured_inline(inline, waves))
        elif name is None:
            raise InputError(
                f, 'is required with shape = "measured" (a CSV file name, or measured_data)'
            )
        else:
            wg.update(read_measured_csv(Path(base_dir or ".") / name, waves))
    if sel["wave_generator.shape"] == "table" and "wave_generator.table" not in given:
        raise InputError(
            "wave_generator.table", 'is required with shape = "table" ([wave_generator.table])'
        )
    if sel["cup.coning"] == "table" and "cup.coning_table" not in given:
        raise InputError("cup.coning_table", 'is required with coning = "table"')
    gear = kw["gear"]
    if kw["gear.dcta"] or sel["gear.tooth_profile"] == "dcta":
        gear["dcta"] = DctaParams(**kw["gear.dcta"])
    return DesignParams(
        gear=GearParams(**gear),
        wave_generator=WaveGeneratorParams(**wg),
        cup=CupParams(**cup),
        analysis=AnalysisParams(**kw["analysis"]),
        **kw[""],
    )


def loads_config(text: str, source: str = "<string>", base_dir: Path | None = None) -> DesignParams:
    """Parse and validate TOML text (``base_dir`` resolves relative file names)."""
    if not isinstance(text, str):
        raise InputError(source, f"must be text, got {type(text).__name__}")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(source, f"not valid TOML: {exc}") from None
    return params_from_dict(data, base_dir)


def _measured_inline(value: Any, waves: int) -> dict[str, Any]:
    """``wave_generator.measured_data``: the measured table inline (the form params_to_dict
    writes, so a design with measured data is one self-contained document)."""
    key = "wave_generator.measured_data"
    if not isinstance(value, dict) or set(value) != {"position_mm", "phi_deg", "w_mm"}:
        raise InputError(key, "must be a table with the arrays position_mm, phi_deg and w_mm")
    pos = [
        _number(f"{key}.position_mm[{i}]", v)
        for i, v in enumerate(_array(key, value, "position_mm"))
    ]
    ang = [_number(f"{key}.phi_deg[{i}]", v) for i, v in enumerate(_array(key, value, "phi_deg"))]
    rows = _array(key, value, "w_mm")
    period = 360.0 / waves
    if any(b <= a for a, b in zip(pos, pos[1:], strict=False)):
        raise InputError(f"{key}.position_mm", "stations must increase strictly")
    if any(b <= a for a, b in zip(ang, ang[1:], strict=False)):
        raise InputError(f"{key}.phi_deg", "angles must increase strictly")
    if ang and not (0.0 <= ang[0] and ang[-1] < period):
        raise InputError(
            f"{key}.phi_deg", f"angles must lie in one wave period [0, {fmt(period)}) deg"
        )
    if len(rows) != len(pos):
        raise InputError(f"{key}.w_mm", f"needs one row per station ({len(pos)}), got {len(rows)}")
    w = []
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != len(ang):
            raise InputError(f"{key}.w_mm[{i}]", f"must be an array of {len(ang)} numbers")
        w.append(tuple(_number(f"{key}.w_mm[{i}][{j}]", v) for j, v in enumerate(row)))
    return {
        "measured_positions": tuple(pos),
        "measured_angles": tuple(math.radians(a) for a in ang),
        "measured_w": tuple(w),
    }


def _array(key: str, table: dict[str, Any], name: str) -> list[Any]:
    arr = table[name]
    if not isinstance(arr, list):
        raise InputError(f"{key}.{name}", "must be an array")
    return arr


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


def read_measured_csv(path: Path, waves: int = 2) -> dict[str, Any]:
    """Measured WG data: CSV with a header ``position_mm,phi_deg,w_mm`` (any row order).

    Every axial station must list the same angles, one wave period ``[0, 360/waves)`` deg, each
    (station, angle) once; every value finite.
    """
    f = spec.field("wave_generator.measured_file")
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise InputError(f, f"cannot read {str(path)!r}: {exc.strerror}") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(f, f"{Path(path).name}: not UTF-8 text") from None
    rows = list(csv.DictReader(io.StringIO(text, newline="")))
    need = {"position_mm", "phi_deg", "w_mm"}
    if not rows or not need <= set(rows[0]):
        raise InputError(f, f"{Path(path).name}: needs the columns {sorted(need)}")
    table: dict[float, dict[float, float]] = {}
    period = 360.0 / waves
    for i, row in enumerate(rows, start=2):
        where = f"{Path(path).name} line {i}"
        try:
            p, a, w = (float(row[c]) for c in ("position_mm", "phi_deg", "w_mm"))
        except (TypeError, ValueError):
            raise InputError(f, f"{where}: not a number") from None
        if not all(math.isfinite(v) for v in (p, a, w)):
            raise InputError(f, f"{where}: values must be finite, got {p}, {a}, {w}")
        if not 0.0 <= a < period:
            raise InputError(
                f, f"{where}: phi_deg = {fmt(a)} is outside one wave period [0, {fmt(period)})"
            )
        if a in table.setdefault(p, {}):
            raise InputError(f, f"{where}: station {fmt(p)} mm lists phi_deg = {fmt(a)} twice")
        table[p][a] = w
    positions = sorted(table)
    angles = sorted(table[positions[0]])
    for p in positions:
        if sorted(table[p]) != angles:
            raise InputError(
                f,
                f"{Path(path).name}: station {fmt(p)} mm has other angles than station "
                f"{fmt(positions[0])} mm",
            )
    return {
        "measured_positions": tuple(positions),
        "measured_angles": tuple(math.radians(a) for a in angles),
        "measured_w": tuple(tuple(table[p][a] for a in angles) for p in positions),
    }


def load_config(path: str | Path) -> DesignParams:
    """Read and validate a TOML design file."""
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise InputError(str(p), f"cannot read: {exc.strerror}") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(str(p), "not UTF-8 text") from None
    return loads_config(text, str(p), p.parent)


def preset_dir() -> Path:
    """The folder of the built-in presets (their data files resolve against it)."""
    return Path(str(resources.files("strainwave") / "presets"))


def preset_names() -> list[str]:
    """Names of the built-in presets."""
    files = resources.files("strainwave") / "presets"
    return sorted(f.name[:-5] for f in files.iterdir() if f.name.endswith(".toml"))


def preset_text(name: str) -> str:
    """TOML text of a preset file, as shipped."""
    names = preset_names()
    if name not in names:
        close = difflib.get_close_matches(name, names, n=1, cutoff=0.5)
        hint = f"did you mean {close[0]!r}?" if close else f"valid presets: {', '.join(names)}"
        raise InputError("preset", f"unknown preset {name!r}; {hint}")
    return (resources.files("strainwave") / "presets" / f"{name}.toml").read_text(encoding="utf-8")


def load_preset(name: str) -> DesignParams:
    """DesignParams of a built-in preset."""
    return loads_config(preset_text(name), f"preset {name}", preset_dir())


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
