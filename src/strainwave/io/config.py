"""TOML design files and presets -> :class:`~strainwave.params.DesignParams`.

This is the one place where degrees become radians and micrometres become millimetres.
Unknown keys are errors with a did-you-mean suggestion.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from collections.abc import Callable
from dataclasses import fields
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
)

__all__ = [
    "load_config",
    "loads_config",
    "load_preset",
    "preset_names",
    "preset_text",
    "params_from_dict",
]

Conv = Callable[[Any], Any]


def _deg(v: Any) -> Any:
    return math.radians(v) if isinstance(v, int | float) and not isinstance(v, bool) else v


def _um(v: Any) -> Any:
    return v * 1e-3 if isinstance(v, int | float) and not isinstance(v, bool) else v


def _same(v: Any) -> Any:
    return v


# TOML key -> (params field, converter)
_GEAR: dict[str, tuple[str, Conv]] = {
    "tooth_count_flexspline": ("tooth_count_flexspline", _same),
    "tooth_count_circular_spline": ("tooth_count_circular_spline", _same),
    "module_mm": ("module", _same),
    "pressure_angle_deg": ("pressure_angle", _deg),
    "profile_shift_flexspline": ("profile_shift_flexspline", _same),
    "addendum_coefficient": ("addendum_coefficient", _same),
    "dedendum_clearance_coefficient": ("dedendum_clearance_coefficient", _same),
    "flexspline_tip_radius_mm": ("flexspline_tip_radius", _same),
    "tip_reduction_coefficient": ("tip_reduction_coefficient", _same),
    "neutral_radius_mm": ("neutral_radius", _same),
    "rim_thickness_mm": ("rim_thickness", _same),
    "flexspline_form_radius_mm": ("flexspline_form_radius", _same),
    "circular_spline_tip_radius_mm": ("circular_spline_tip_radius", _same),
    "circular_spline_root_radius_mm": ("circular_spline_root_radius", _same),
    "circular_spline_radii_follow_shift": ("circular_spline_radii_follow_shift", _same),
    "wave_count": ("wave_count", _same),
    "tooth_profile": ("tooth_profile", _same),
    "dcta": ("dcta", _same),
}
_DCTA: dict[str, tuple[str, Conv]] = {
    "pressure_angle_deg": ("pressure_angle", _deg),
    "addendum_coefficient": ("addendum_coefficient", _same),
    "dedendum_coefficient": ("dedendum_coefficient", _same),
    "addendum_arc_radius_coefficient": ("addendum_arc_radius_coefficient", _same),
    "dedendum_arc_radius_coefficient": ("dedendum_arc_radius_coefficient", _same),
    "tangent_length_coefficient": ("tangent_length_coefficient", _same),
    "thickness_ratio": ("thickness_ratio", _same),
}
_WG: dict[str, tuple[str, Conv]] = {
    "shape": ("shape", _same),
    "deformation_coefficient": ("deformation_coefficient", _same),
    "installation_angle_deg": ("installation_angle", _deg),
    "table": ("table", _same),
    "bearing_thickness_mm": ("bearing_thickness", _same),
    "wrap_angle_deg": ("wrap_angle", _deg),
    "measured_file": ("measured_file", _same),
}
_CUP: dict[str, tuple[str, Conv]] = {
    "cup_length_mm": ("cup_length", _same),
    "face_width_mm": ("face_width", _same),
    "section_count": ("section_count", _same),
    "reference_section": ("reference_section", _same),
    "coning": ("coning", _same),
    "coning_table": ("coning_table", _same),
    "coning_pivot_mm": ("coning_pivot", _same),
    "circular_spline_outer_radius_mm": ("circular_spline_outer_radius", _same),
}
_AN: dict[str, tuple[str, Conv]] = {
    "kinematics": ("kinematics", _same),
    "fit_method": ("fit_method", _same),
    "backlash_threshold_um": ("backlash_threshold", _um),
    "backlash_step_deg": ("backlash_step", _deg),
    "flank_samples": ("flank_samples", _same),
    "planar_reference_section": ("planar_reference_section", _same),
}
_TOP = {"name", "notes", "gear", "wave_generator", "cup", "analysis"}


def _unknown(path: str, key: str, valid: set[str] | dict) -> InputError:
    names = sorted(valid)
    close = difflib.get_close_matches(key, names, n=1, cutoff=0.6)
    hint = f"; did you mean {close[0]!r}?" if close else f"; valid keys are {', '.join(names)}"
    return InputError(f"{path}{key}", f"unknown key{hint}")


def _section(
    data: dict, name: str, spec: dict[str, tuple[str, Conv]], prefix: str = ""
) -> dict[str, Any]:
    raw = data.get(name, {})
    if not isinstance(raw, dict):
        raise InputError(
            prefix + name, f"must be a table ([{prefix}{name}]), got {type(raw).__name__}"
        )
    out: dict[str, Any] = {}
    for key, value in raw.items():
        if key not in spec:
            raise _unknown(f"{prefix}{name}.", key, spec)
        field_name, conv = spec[key]
        out[field_name] = conv(value)
    return out


def _pairs(path: str, table: Any, keys: tuple[str, str]) -> tuple[tuple, tuple]:
    if not isinstance(table, dict):
        raise InputError(path, f"must be a table with keys {keys[0]!r} and {keys[1]!r}")
    for k in table:
        if k not in keys:
            raise _unknown(path + ".", k, set(keys))
    a, b = table.get(keys[0]), table.get(keys[1])
    if not isinstance(a, list) or not isinstance(b, list):
        raise InputError(path, f"{keys[0]!r} and {keys[1]!r} must both be arrays of numbers")
    return tuple(a), tuple(b)


def params_from_dict(data: dict[str, Any], base_dir: Path | None = None) -> DesignParams:
    """Validate a parsed design file (see ``strainwave examples --show seed-L80``).

    ``base_dir`` resolves relative file names (``wave_generator.measured_file``).
    """
    for key in data:
        if key not in _TOP:
            raise _unknown("", key, _TOP)
    gear = _section(data, "gear", _GEAR)
    wg = _section(data, "wave_generator", _WG)
    cup = _section(data, "cup", _CUP)
    an = _section(data, "analysis", _AN)
    if "table" in wg:
        ang, val = _pairs("wave_generator.table", wg.pop("table"), ("phi_deg", "w_rel"))
        wg["table_angles"] = tuple(_deg(a) for a in ang)
        wg["table_values"] = val
    if "dcta" in gear:
        gear["dcta"] = DctaParams(**_section({"dcta": gear["dcta"]}, "dcta", _DCTA, prefix="gear."))
    if "measured_file" in wg:
        f = wg.pop("measured_file")
        if not isinstance(f, str):
            raise InputError("wave_generator.measured_file", "must be a file name (string)")
        wg.update(read_measured_csv(Path(base_dir or ".") / f))
    if "coning_table" in cup:
        pos, w0 = _pairs("cup.coning_table", cup.pop("coning_table"), ("position_mm", "w0_mm"))
        cup["table_positions"], cup["table_w0"] = pos, w0
    name = data.get("name", "design")
    if not isinstance(name, str):
        raise InputError("name", f"must be a string, got {type(name).__name__}")
    notes = data.get("notes", [])
    if not isinstance(notes, list) or not all(isinstance(n, str) for n in notes):
        raise InputError("notes", "must be an array of strings")
    for bool_key in ("circular_spline_radii_follow_shift",):
        if bool_key in gear and not isinstance(gear[bool_key], bool):
            raise InputError(f"gear.{bool_key}", f"must be true or false, got {gear[bool_key]!r}")
    _check_fields(GearParams, gear)
    return DesignParams(
        gear=GearParams(**gear),
        wave_generator=WaveGeneratorParams(**wg),
        cup=CupParams(**cup),
        analysis=AnalysisParams(**an),
        name=name,
        notes=tuple(notes),
    )


def _check_fields(cls: type, values: dict[str, Any]) -> None:
    names = {f.name for f in fields(cls)}
    for k in values:
        if k not in names:  # pragma: no cover - the spec tables map onto fields
            raise InputError(k, "internal: no such parameter")


def loads_config(text: str, source: str = "<string>", base_dir: Path | None = None) -> DesignParams:
    """Parse and validate TOML text (``base_dir`` resolves relative file names)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(source, f"not valid TOML: {exc}") from None
    return params_from_dict(data, base_dir)


def read_measured_csv(path: Path) -> dict[str, Any]:
    """Measured WG data: CSV with a header ``position_mm,phi_deg,w_mm`` (any row order).

    Every axial station must list the same angles (one wave period, [0, 360/waves) deg).
    """
    import csv

    key = "wave_generator.measured_file"
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
    except OSError as exc:
        raise InputError(key, f"cannot read {str(path)!r}: {exc.strerror}") from None
    need = {"position_mm", "phi_deg", "w_mm"}
    if not rows or not need <= set(rows[0]):
        raise InputError(key, f"{path.name}: needs the columns {sorted(need)}")
    table: dict[float, dict[float, float]] = {}
    for i, row in enumerate(rows, start=2):
        try:
            p, a, w = (float(row[c]) for c in ("position_mm", "phi_deg", "w_mm"))
        except (TypeError, ValueError):
            raise InputError(key, f"{path.name} line {i}: not a number") from None
        table.setdefault(p, {})[a] = w
    positions = sorted(table)
    angles = sorted(table[positions[0]])
    for p in positions:
        if sorted(table[p]) != angles:
            raise InputError(
                key,
                f"{path.name}: station {p:g} mm has other angles than station {positions[0]:g} mm",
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
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError("CONFIG", f"cannot read {str(p)!r}: {exc.strerror}") from None
    return loads_config(text, str(p), p.parent)


def preset_names() -> list[str]:
    """Names of the built-in presets."""
    files = resources.files("strainwave") / "presets"
    return sorted(f.name[:-5] for f in files.iterdir() if f.name.endswith(".toml"))


def preset_text(name: str) -> str:
    """TOML text of a preset (what ``strainwave examples --show NAME`` prints)."""
    names = preset_names()
    if name not in names:
        close = difflib.get_close_matches(name, names, n=1, cutoff=0.5)
        hint = f"did you mean {close[0]!r}?" if close else f"valid presets: {', '.join(names)}"
        raise InputError("--example", f"unknown preset {name!r}; {hint}")
    return (resources.files("strainwave") / "presets" / f"{name}.toml").read_text(encoding="utf-8")


def load_preset(name: str) -> DesignParams:
    """DesignParams of a built-in preset."""
    base = Path(str(resources.files("strainwave") / "presets"))
    return loads_config(preset_text(name), f"preset {name}", base)
