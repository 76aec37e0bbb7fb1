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

import difflib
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
    SToothParams,
    WaveGeneratorParams,
    spec,
)
from ..params.spec import Field
from .measured import _measured_inline, _number, read_measured_csv

__all__ = [
    "load_config",
    "loads_config",
    "load_preset",
    "preset_names",
    "preset_text",
    "preset_dir",
    "params_from_dict",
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
    if "load" in data:  # the load rating's inputs: checked here, used by `strainwave load` only
        from ..load.params import check_load_table

        check_load_table(data["load"])
        data = {k: v for k, v in data.items() if k != "load"}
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
        o: {}
        for o in ("", "gear", "gear.dcta", "gear.s_tooth", "wave_generator", "cup", "analysis")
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
    if kw["gear.s_tooth"] or sel["gear.tooth_profile"] == "s_tooth":
        gear["s_tooth"] = SToothParams(**kw["gear.s_tooth"])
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


def load_config(path: str | Path) -> DesignParams:
    """Read and validate a TOML design file."""
    from .source import read_source  # the one reader: bytes once, strict UTF-8

    src = read_source(str(path))
    return loads_config(src.text, src.name, src.base_dir)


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
