"""SPEC files: which base design, which parameters to vary, what to collect.

A SPEC is TOML (``docs/sweep.md``)::

    base = "seed-L80"          # a preset name, or a design file (relative to the SPEC)

    [set]                      # optional: fixed changes to the base, by TOML key
    "analysis.backlash_step_deg" = 0.1

    [vary]                     # the full grid over every key (first key slowest)
    "wave_generator.deformation_coefficient" = [0.95, 1.0, 1.05]
    "cup.cup_length_mm" = { start = 50.0, stop = 80.0, step = 10.0 }

    [sample]                   # quasi-random points (crossed with the [vary] grid)
    method = "lhs"             # "lhs" (Latin hypercube) or "sobol"
    n = 16
    seed = 0
    "gear.circular_spline_tip_radius_mm" = [51.65, 51.80]

    [collect]                  # optional, see strainwave.sweep.worker.DEFAULT_FIELDS
    fields = ["sections.*.theta2_deg", "meshing_zone_deg"]
    checks = true

Everything is checked before any design is computed: every key must be a design parameter of
the field spec (with a did-you-mean) that the base design uses; values must have the key's
type and lie in its static range; lists must not be empty; ranges need a non-zero step that
moves from start towards stop; ``n`` must be positive.  A combination of values that only
fails the cross-field checks of the ``...Params`` classes is not a SPEC error: it becomes a
row with status ``InputError`` (grid corners can be invalid).
"""

from __future__ import annotations

import difflib
import hashlib
import itertools
import json
import math
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from ..errors import InputError, StrainwaveError
from .keys import (  # noqa: F401
    _drop_unused,
    _is_selector,
    _selection,
    _validate,
    get_key,
    set_key,
    with_values,
)
from .values import (  # noqa: F401
    _RANGE_KEYS,
    _TOP_KEYS,
    MAX_DESIGNS,
    SAMPLE_METHODS,
    VALUE_DIGITS,
    _sample,
    _sig,
    check_key,
    check_value,
    expand_values,
    flatten_keys,
)

__all__ = [
    "SweepSpec",
    "Point",
    "Collect",
    "load_spec",
    "parse_spec",
    "read_spec_source",
    "example_names",
    "example_text",
    "MAX_DESIGNS",
]


@dataclass(frozen=True)
class Collect:
    """What a worker returns besides the derived figures: result paths and the checks."""

    fields: tuple[str, ...]
    checks: bool = True

    def signature(self) -> str:
        """A short hash of what is collected (and the strainwave version): journal rows
        computed with another selection or another version are not reused."""
        from .. import __version__

        text = json.dumps([list(self.fields), self.checks, __version__])
        return hashlib.sha256(text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class Point:
    """One design of a sweep.

    ``values``: the varied keys and their values (TOML units) as they appear as columns;
    ``design``: the canonical design dict a worker receives (None if the combination is not a
    valid design, then ``error`` holds ``(class name, message)``); ``design_hash``: the
    SHA-256 of the canonical design (:func:`strainwave.io.canonical.design_key`).
    """

    values: dict[str, Any]
    design_hash: str
    design: dict[str, Any] | None
    error: tuple[str, str] | None = None


@dataclass
class SweepSpec:
    """A parsed and expanded SPEC."""

    source: str
    text: str
    base_label: str
    base: dict[str, Any]
    keys: list[str]
    points: list[Point]
    collect: Collect
    duplicates: int = 0
    grid_keys: list[str] = field(default_factory=list)
    sample_keys: list[str] = field(default_factory=list)


# --- reading --------------------------------------------------------------------------------


def example_names(kind: str = "sweep") -> list[str]:
    """Names of the built-in SPECs (``strainwave sweep --example NAME``) or studies
    (``kind="optimize"``)."""
    files = resources.files("strainwave.sweep") / "presets" / kind
    return sorted(f.name[:-5] for f in files.iterdir() if f.name.endswith(".toml"))


def example_text(name: str, kind: str = "sweep") -> str:
    """The text of a built-in SPEC or study."""
    names = example_names(kind)
    if name not in names:
        close = difflib.get_close_matches(name, names, n=1, cutoff=0.5)
        hint = f"did you mean {close[0]!r}?" if close else f"valid examples: {', '.join(names)}"
        raise InputError("--example", f"unknown example {name!r}; {hint}")
    path = resources.files("strainwave.sweep") / "presets" / kind / f"{name}.toml"
    return path.read_text(encoding="utf-8")


def read_spec_source(path: str | None, example: str | None) -> tuple[str, str, Path]:
    """``(text, source name, base_dir)`` of a SPEC file or a built-in example."""
    if path is not None and example:
        raise InputError("SPEC", f"give either SPEC ({path!r}) or --example {example}, not both")
    if example:
        return example_text(example), f"example {example}", Path(".")
    if not path:
        raise InputError("SPEC", "give a SPEC.toml file or --example NAME (see docs/sweep.md)")
    from ..io.source import read_source  # the one reader: bytes once, strict UTF-8

    src = read_source(path)
    return src.text, src.name, src.base_dir


def load_spec(path: str | None, example: str | None = None) -> SweepSpec:
    """Read, check and expand a SPEC file (or a built-in example)."""
    text, source, base_dir = read_spec_source(path, example)
    return parse_spec(text, source, base_dir)


def parse_toml(text: str, source: str) -> dict[str, Any]:
    """The TOML document of a SPEC (an InputError naming the file if it is not TOML)."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(source, f"not valid TOML: {exc}") from None


# --- the base design ------------------------------------------------------------------------


def load_base(data: dict[str, Any], source: str, base_dir: Path) -> tuple[str, dict[str, Any]]:
    """``(label, canonical design dict)`` of the SPEC's ``base`` with ``[set]`` applied."""
    from ..io.canonical import params_to_dict
    from ..io.config import load_config, load_preset, preset_names

    base = data.get("base")
    if base is None:
        raise InputError(
            f"{source}: base", 'is required: a preset name (base = "seed-L80") or a design file'
        )
    if not isinstance(base, str) or not base:
        raise InputError(f"{source}: base", f"must be a preset name or a file, got {base!r}")
    names = preset_names()
    if base in names:
        params = load_preset(base)
    else:
        path = Path(base) if Path(base).is_absolute() else base_dir / base
        if not path.is_file():
            close = difflib.get_close_matches(base, names, n=1, cutoff=0.5)
            hint = f"; did you mean the preset {close[0]!r}?" if close else ""
            raise InputError(
                f"{source}: base", f"{base!r} is neither a preset nor a design file{hint}"
            )
        params = load_config(path)
    d = params_to_dict(params)
    fixed = flatten_keys(data.get("set", {}), f"{source}: [set]")
    sel = _selection(with_values(d, {k: v for k, v in fixed.items() if _is_selector(k)}))
    for key, value in fixed.items():
        f = check_key(key, f"{source}: [set]", sel, allow_any_kind=True)
        if f.kind in ("int", "float"):
            check_value(f, value, f"{source}: [set]")
    if fixed:
        d = with_values(d, fixed)
        _validate(d, f"{source}: [set]")
    return base, d


def parse_collect(table: Any, where: str) -> Collect:
    """The ``[collect]`` table: ``fields`` (result paths, ``*`` for every section) and
    ``checks`` (the status of every coded check; default true)."""
    from .worker import DEFAULT_FIELDS

    if table is None:
        return Collect(DEFAULT_FIELDS)
    if not isinstance(table, dict):
        raise InputError(where, f"must be a table, got {type(table).__name__}")
    unknown = [k for k in table if k not in ("fields", "checks")]
    if unknown:
        raise InputError(f"{where} {unknown[0]}", "unknown key; use fields and checks")
    checks = table.get("checks", True)
    if not isinstance(checks, bool):
        raise InputError(f"{where} checks", f"must be true or false, got {checks!r}")
    paths = table.get("fields", list(DEFAULT_FIELDS))
    if not isinstance(paths, list) or not all(isinstance(p, str) for p in paths):
        raise InputError(f"{where} fields", "must be a list of result paths (strings)")
    if not paths:
        raise InputError(f"{where} fields", "empty list: give at least one result path")
    for p in paths:
        check_result_path(p, f"{where} fields")
    return Collect(tuple(paths), checks)


def check_result_path(path: str, where: str) -> None:
    """A dotted path into results.json (``sections.*.theta2_deg``), checked against the
    results schema as far as the schema names properties (did-you-mean)."""
    from ..io.results import results_schema
    from .worker import DERIVED

    if path in DERIVED or path.startswith("checks."):
        return
    node: dict[str, Any] = results_schema()
    parts = path.split(".")
    for i, part in enumerate(parts):
        if node.get("type") == "array" and "items" in node:
            if part != "*" and not (part.isdigit() and int(part) >= 1):
                raise InputError(
                    f'{where} "{path}"',
                    f"{'.'.join(parts[:i])} is a list of sections: use * or a section index",
                )
            node = node["items"]
            continue
        props = node.get("properties")
        if props is None:
            return  # the schema does not describe deeper levels
        if part not in props:
            valid = sorted(props) + (sorted(DERIVED) if i == 0 else [])
            close = difflib.get_close_matches(part, valid, n=1, cutoff=0.6)
            hint = f"; did you mean {close[0]!r}?" if close else f"; valid: {', '.join(valid)}"
            raise InputError(f'{where} "{path}"', f"no result field {part!r}{hint}")
        node = props[part]


# --- the SPEC -------------------------------------------------------------------------------


def check_top(data: dict[str, Any], source: str, allowed: tuple[str, ...] = _TOP_KEYS) -> None:
    """Refuse unknown top-level keys and tables of a SPEC (did-you-mean)."""
    for k in data:
        if k not in allowed:
            close = difflib.get_close_matches(k, allowed, n=1, cutoff=0.6)
            hint = f"; did you mean {close[0]!r}?" if close else f"; valid: {', '.join(allowed)}"
            raise InputError(f"{source}: {k}", f"unknown SPEC key{hint}")


def parse_spec(text: str, source: str = "<spec>", base_dir: Path | None = None) -> SweepSpec:
    """Check and expand a SPEC (see the module docstring); raises InputError before any work."""
    data = parse_toml(text, source)
    check_top(data, source)
    label, base = load_base(data, source, base_dir or Path("."))
    sel = _selection(base)
    fixed = set(flatten_keys(data.get("set", {}), f"{source}: [set]"))
    grid: dict[str, list[Any]] = {}
    vary = flatten_keys(data.get("vary", {}), f"{source}: [vary]", ranges=True)
    for key, raw in vary.items():
        f = check_key(key, f"{source}: [vary]", sel)
        grid[key] = expand_values(f, raw, f"{source}: [vary]")
    s_keys: list[str] = []
    s_points: list[list[Any]] = [[]]
    if "sample" in data:
        if not isinstance(data["sample"], dict):
            raise InputError(f"{source}: sample", "must be a table [sample]")
        s_keys, s_points = _sample(data["sample"], f"{source}: [sample]", sel)
    for key in s_keys:
        if key in grid:
            raise InputError(f'{source}: [sample] "{key}"', "is also in [vary]; give it once")
    for key in [*grid, *s_keys]:
        if key in fixed:
            raise InputError(f'{source}: [set] "{key}"', "is also varied; give it once")
    if not grid and not s_keys:
        raise InputError(source, "nothing to vary: give a [vary] or a [sample] table")
    total = math.prod(len(v) for v in grid.values()) * len(s_points)
    if total > MAX_DESIGNS:
        raise InputError(source, f"{total} designs; at most {MAX_DESIGNS} per sweep")
    collect = parse_collect(data.get("collect"), f"{source}: [collect]")
    keys = [*grid, *s_keys]
    points: list[Point] = []
    seen: set[str] = set()
    dup = 0
    for combo in itertools.product(*grid.values()):
        for sp in s_points:
            values = dict(zip(keys, [*combo, *sp], strict=True))
            pt = make_point(base, values)
            if pt.design_hash in seen:
                dup += 1
                continue
            seen.add(pt.design_hash)
            points.append(pt)
    return SweepSpec(
        source=source,
        text=text,
        base_label=label,
        base=base,
        keys=keys,
        points=points,
        collect=collect,
        duplicates=dup,
        grid_keys=list(grid),
        sample_keys=s_keys,
    )


def make_point(base: dict[str, Any], values: dict[str, Any]) -> Point:
    """The :class:`Point` of ``base`` with ``values``: canonical dict and hash, or the error of
    an invalid combination (hashed from the dict as given)."""
    from ..io.canonical import design_key, params_to_dict
    from ..io.config import params_from_dict

    d = with_values(base, values)
    try:
        params = params_from_dict(d)
    except StrainwaveError as exc:
        text = json.dumps(d, sort_keys=True, separators=(",", ":"))
        h = hashlib.sha256(text.encode("utf-8")).hexdigest()
        return Point(values, h, None, (type(exc).__name__, str(exc)))
    return Point(values, design_key(params), params_to_dict(params))
