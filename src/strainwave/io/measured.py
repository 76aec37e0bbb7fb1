"""Measured wave-generator data: the CSV file and the inline table of a design file.

Both give w (mm) per material angle (one wave period) per axial station; every value finite,
stations and angles each once.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..params import spec
from ..params.spec import fmt

__all__ = ["read_measured_csv"]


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
