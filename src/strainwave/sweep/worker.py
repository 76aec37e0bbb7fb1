"""What a worker runs: a design dict in, one flat row dict out (both plain, picklable data).

:func:`evaluate` validates the dict (:func:`strainwave.io.config.params_from_dict`), designs
it, turns the result into the results.json dict and picks the collected fields, flattened by
dotted paths with sections by their index (``sections.9.min_backlash_um``).  A design that
fails is a row too: ``status`` is the error class (``DesignError``, ``InputError`` ...),
``error`` its one-line message, every figure ``None``.

Flattening rules (``docs/sweep.md``): a table becomes ``path.key``; the sections list becomes
``path.<index>``; an interval (a key ending ``interval_deg``: ``[start, end]`` or ``null``)
becomes ``path.0`` / ``path.1``; any other list is kept as JSON text in one column.

Derived figures, always in the row: ``meshing_zone_ratio`` (spatial / planar),
``min_backlash_um`` (every section, both flanks), ``narrowest_mesh_interval_deg`` (the
shortest meshing interval of any section, 0 where a section does not mesh),
``max_fit_deviation_um``, ``min_radial_clearance_mm``, ``interference`` (an interference
interval in any section on either flank), ``checks_failed`` (checks with status ``error``) and
``feasible`` (designed, no interference, no check in error).
"""

from __future__ import annotations

import json
import math
from typing import Any

__all__ = ["evaluate", "flatten", "pick", "DEFAULT_FIELDS", "DERIVED"]

#: The result fields a sweep collects unless its ``[collect]`` says otherwise.
DEFAULT_FIELDS: tuple[str, ...] = (
    "meshing_zone_deg.spatial",
    "meshing_zone_deg.planar",
    "engaged_pairs",
    "sections.*.theta2_deg",
    "sections.*.x2",
    "sections.*.fit_max_deviation_um",
    "sections.*.min_backlash_um",
    "sections.*.left_flank.min_backlash_um",
    "sections.*.mesh_interval_deg",
    "sections.*.interference_intervals_deg",
)

#: Derived columns (see the module docstring), in row order.
DERIVED: tuple[str, ...] = (
    "meshing_zone_ratio",
    "min_backlash_um",
    "narrowest_mesh_interval_deg",
    "max_fit_deviation_um",
    "min_radial_clearance_mm",
    "interference",
    "checks_failed",
    "feasible",
)


def _leaf(path: str, value: Any, out: dict[str, Any]) -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _leaf(f"{path}.{k}", v, out)
    elif path.endswith("interval_deg") and (value is None or len(value) == 2):
        a, b = (None, None) if value is None else value
        out[f"{path}.0"], out[f"{path}.1"] = a, b
    elif isinstance(value, list):
        if value and all(isinstance(v, dict) and "index" in v for v in value):
            for v in value:
                _leaf(f"{path}.{v['index']}", {k: x for k, x in v.items() if k != "index"}, out)
        else:
            out[path] = json.dumps(value, separators=(",", ":"))
    else:
        out[path] = value


def flatten(value: Any, path: str) -> dict[str, Any]:
    """The columns of ``value`` found at ``path`` of results.json (see the module rules)."""
    out: dict[str, Any] = {}
    _leaf(path, value, out)
    return out


def pick(rd: dict[str, Any], pattern: str) -> dict[str, Any]:
    """The columns of results.json dict ``rd`` at ``pattern`` (``*``: every section)."""
    out: dict[str, Any] = {}

    def walk(node: Any, parts: list[str], path: str) -> None:
        if not parts:
            out.update(flatten(node, path))
            return
        head, rest = parts[0], parts[1:]
        sub = f"{path}.{head}" if path else head
        if isinstance(node, list):
            for item in node:
                if not isinstance(item, dict) or "index" not in item:
                    continue
                if head == "*" or head == str(item["index"]):
                    walk(item, rest, f"{path}.{item['index']}")
            return
        if isinstance(node, dict) and head in node:
            walk(node[head], rest, sub)
        else:
            out[sub + ("." + ".".join(rest) if rest else "")] = None

    walk(rd, pattern.split("."), "")
    return out


def _derived(rd: dict[str, Any], checks: list[Any] | None) -> dict[str, Any]:
    secs = rd["sections"]
    zone = rd["meshing_zone_deg"]
    backlash = [
        b
        for s in secs
        for b in (s["min_backlash_um"], s["left_flank"]["min_backlash_um"])
        if b is not None
    ]
    widths = [
        0.0
        if s["mesh_interval_deg"] is None
        else s["mesh_interval_deg"][1] - s["mesh_interval_deg"][0]
        for s in secs
    ]
    fits = [s["fit_max_deviation_um"] for s in secs if s["fit_max_deviation_um"] is not None]
    clear = [v for s in secs for v in s["radial_clearance_mm"].values()]
    interference = any(
        s["interference_intervals_deg"] or s["left_flank"]["interference_intervals_deg"]
        for s in secs
    )
    failed = sum(c.status == "error" for c in checks) if checks is not None else 0
    return {
        "meshing_zone_ratio": zone["spatial"] / zone["planar"] if zone["planar"] > 0 else None,
        "min_backlash_um": min(backlash) if backlash else None,
        "narrowest_mesh_interval_deg": round(min(widths), 6),
        "max_fit_deviation_um": max(fits) if fits else None,
        "min_radial_clearance_mm": min(clear) if clear else None,
        "interference": interference,
        "checks_failed": failed,
        "feasible": not interference and failed == 0,
    }


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


def evaluate(
    design_dict: dict[str, Any] | None, fields: tuple[str, ...], checks: bool = True
) -> dict[str, Any]:
    """Design ``design_dict`` and return its row (``status``, ``error`` and the figures).

    Parameters
    ----------
    design_dict : dict
        A design in file keys and units (:func:`strainwave.io.canonical.params_to_dict`).
    fields : tuple of str
        Result paths to collect (``sections.*.theta2_deg`` ...).
    checks : bool
        Add ``checks.<code>`` = the status of every coded check.

    Returns
    -------
    dict
        Plain JSON-able values only (what the journal stores and the tables hold).
    """
    from ..design import design
    from ..errors import StrainwaveError
    from ..io.config import params_from_dict
    from ..io.results import result_to_dict

    try:
        params = params_from_dict(design_dict or {})
        # the FS-shift variant only when a collected field reads it (its secant and its own
        # backlash maps are about 40 % of a design); every other figure is the same bit for bit
        result = design(params, variants=any(f.startswith("variants") for f in fields))
        rd = result_to_dict(result)
        chk = None
        if checks:
            from ..report.checks import design_checks

            chk = design_checks(result)
    except StrainwaveError as exc:
        return {"status": type(exc).__name__, "error": _one_line(exc)}
    except Exception as exc:  # noqa: BLE001 - a bug of ours, still one row: the sweep goes on
        return {"status": type(exc).__name__, "error": f"internal error: {_one_line(exc)}"}
    row: dict[str, Any] = {"status": "ok", "error": None}
    row.update(_derived(rd, chk))
    for pattern in fields:
        row.update(pick(rd, pattern))
    if chk is not None:
        for c in chk:
            row[f"checks.{c.code}"] = c.status
    for k, v in row.items():
        if isinstance(v, float) and not math.isfinite(v):
            row[k] = None
    return row
