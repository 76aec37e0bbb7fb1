"""The values a SPEC varies: keys checked against the field spec, lists and ranges expanded,
quasi-random samples drawn (scipy.stats.qmc); the limits on what a SPEC may ask for."""

from __future__ import annotations

import difflib
import math
import warnings
from typing import Any

from ..errors import InputError
from ..params import spec as fspec
from ..params.spec import Field
from .keys import _is_selector, _selection  # noqa: F401

#: The most designs one SPEC may expand to (a typo such as ``step = 0.0001`` is refused
#: instead of queueing millions of designs).
MAX_DESIGNS = 100_000
#: Significant digits of range and sample values (``0.30000000000000004`` -> ``0.3``).
VALUE_DIGITS = 12
SAMPLE_METHODS = ("lhs", "sobol")
_TOP_KEYS = ("base", "set", "vary", "sample", "collect")
_RANGE_KEYS = ("start", "stop", "step", "num")


def flatten_keys(table: Any, where: str, *, ranges: bool = False) -> dict[str, Any]:
    """``{TOML key path: value}`` of a SPEC table: quoted keys (``"cup.cup_length_mm"``) or
    nested tables (``[vary.cup]``), stopping at design parameters."""
    if not isinstance(table, dict):
        raise InputError(where, f"must be a table, got {type(table).__name__} {table!r}")
    out: dict[str, Any] = {}
    known = {f.key for f in fspec.fields()}

    def walk(node: dict[str, Any], prefix: str) -> None:
        for k, v in node.items():
            path = f"{prefix}{k}"
            is_range = ranges and isinstance(v, dict) and set(v) <= set(_RANGE_KEYS) and v
            if path in known or not isinstance(v, dict) or is_range:
                out[path] = v
            else:
                walk(v, f"{path}.")

    walk(table, "")
    return out


def check_key(
    key: str, where: str, selection: dict[str, str], *, allow_any_kind: bool = False
) -> Field:
    """The field of a SPEC key: a design parameter the base design uses (did-you-mean)."""
    try:
        f = fspec.field(key)
    except KeyError:
        keys = [g.key for g in fspec.fields()]
        close = difflib.get_close_matches(key, keys, n=1, cutoff=0.6)
        hint = f"; did you mean {close[0]!r}?" if close else " (see strainwave examples --show)"
        raise InputError(f'{where} "{key}"', f"not a design parameter{hint}") from None
    unmet = f.unmet(selection)
    if unmet is not None:
        selector, allowed = unmet
        want = " or ".join(f'"{a}"' for a in allowed)
        raise InputError(
            f'{where} "{key}"',
            f"the base design does not use this key: it applies only with {selector} = {want}, "
            f'the base has "{selection[selector]}"',
        )
    if not allow_any_kind and f.kind in ("pairs", "measured", "file", "str_list"):
        raise InputError(f'{where} "{key}"', f"a {f.kind} key cannot be varied; set it in base")
    return f


def check_value(f: Field, value: Any, where: str) -> Any:
    """One value of key ``f`` (TOML units): its type and static range; returns it (a float
    for float keys, so that ``80`` and ``80.0`` are one column type)."""
    label = f'{where} "{f.key}"'
    if f.kind in ("int", "float"):
        try:
            fspec.check_range(f, value)
        except InputError as exc:
            raise InputError(label, exc.message) from None
        return float(value) if f.kind == "float" else value
    if f.kind == "bool":
        if not isinstance(value, bool):
            raise InputError(label, f"must be true or false, got {value!r}")
        return value
    if not isinstance(value, str):
        raise InputError(label, f"must be a string, got {type(value).__name__} {value!r}")
    if f.kind == "enum":
        try:
            fspec.check_field(f, value)
        except InputError as exc:
            raise InputError(label, exc.message) from None
    return value


def _sig(x: float) -> float:
    return float(f"{x:.{VALUE_DIGITS}g}")


def expand_values(f: Field, raw: Any, where: str) -> list[Any]:
    """The values of one ``[vary]`` entry: a list, or ``{start, stop, step}`` /
    ``{start, stop, num}`` (stop included)."""
    label = f'{where} "{f.key}"'
    if isinstance(raw, list):
        if not raw:
            raise InputError(label, "empty list: give at least one value")
        return [check_value(f, v, where) for v in raw]
    if not isinstance(raw, dict):
        raise InputError(
            label, f"must be a list of values or {{start, stop, step}}, got {type(raw).__name__}"
        )
    if f.kind not in ("int", "float"):
        raise InputError(label, f"a range needs a numeric key; {f.key} is {f.kind}: give a list")
    unknown = [k for k in raw if k not in _RANGE_KEYS]
    if unknown:
        raise InputError(label, f"unknown range key {unknown[0]!r}; use start, stop, step (or num)")
    for k in ("start", "stop"):
        if k not in raw:
            raise InputError(label, f"a range needs start and stop (missing {k})")
    if ("step" in raw) == ("num" in raw):
        raise InputError(label, "a range needs exactly one of step or num")
    start, stop = (check_value(f, raw[k], where) for k in ("start", "stop"))
    if "num" in raw:
        num = raw["num"]
        if isinstance(num, bool) or not isinstance(num, int) or num < 1:
            raise InputError(label, f"num must be a positive integer, got {num!r}")
        if f.kind == "int":
            raise InputError(label, "an integer key takes step, not num")
        if num == 1:
            return [start]
        return [_sig(start + (stop - start) * i / (num - 1)) for i in range(num)]
    step = raw["step"]
    if isinstance(step, bool) or not isinstance(step, int | float) or not math.isfinite(step):
        raise InputError(label, f"step must be a number, got {step!r}")
    if f.kind == "int" and not isinstance(step, int):
        raise InputError(label, f"step of an integer key must be an integer, got {step!r}")
    if step == 0:
        raise InputError(label, "step must not be 0")
    if (stop - start) * step < 0:
        raise InputError(
            label,
            f"step {step:g} moves away from stop: from {start:g} to {stop:g} needs a "
            f"{'positive' if stop > start else 'negative'} step",
        )
    count = math.floor((stop - start) / step + 1e-9) + 1
    if count > MAX_DESIGNS:
        raise InputError(label, f"{count} values; at most {MAX_DESIGNS} designs per sweep")
    if f.kind == "int":
        return [start + i * step for i in range(count)]
    return [_sig(start + i * step) for i in range(count)]


def _sample(table: dict[str, Any], where: str, sel: dict[str, str]) -> tuple[list[str], list]:
    """Keys and points of a ``[sample]`` table (scipy.stats.qmc, scrambled, seeded)."""
    from scipy.stats import qmc

    method = table.get("method", "lhs")
    if method not in SAMPLE_METHODS:
        close = difflib.get_close_matches(str(method), SAMPLE_METHODS, n=1, cutoff=0.4)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise InputError(f"{where} method", f"got {method!r}; use 'lhs' or 'sobol'{hint}")
    n = table.get("n")
    if n is None:
        raise InputError(f"{where} n", "is required: the number of points (a positive integer)")
    if isinstance(n, bool) or not isinstance(n, int) or n <= 0:
        raise InputError(f"{where} n", f"must be a positive integer, got {n!r}")
    if n > MAX_DESIGNS:
        raise InputError(f"{where} n", f"got {n}; at most {MAX_DESIGNS} designs per sweep")
    seed = table.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"{where} seed", f"must be a non-negative integer, got {seed!r}")
    bounds = flatten_keys(
        {k: v for k, v in table.items() if k not in ("method", "n", "seed")}, where
    )
    if not bounds:
        raise InputError(where, 'give at least one key with [low, high], e.g. "x" = [0.9, 1.1]')
    keys, lows, highs, fields_ = [], [], [], []
    for key, b in bounds.items():
        f = check_key(key, where, sel)
        label = f'{where} "{key}"'
        if f.kind not in ("int", "float"):
            raise InputError(label, f"only numeric keys can be sampled ({key} is {f.kind})")
        if not isinstance(b, list) or len(b) != 2:
            raise InputError(label, f"must be [low, high], got {b!r}")
        lo, hi = (check_value(f, v, where) for v in b)
        if not lo < hi:
            raise InputError(label, f"low must be below high, got [{lo:g}, {hi:g}]")
        keys.append(key)
        lows.append(lo)
        highs.append(hi)
        fields_.append(f)
    if method == "lhs":
        engine: Any = qmc.LatinHypercube(d=len(keys), seed=seed)
    else:
        engine = qmc.Sobol(d=len(keys), scramble=True, seed=seed)
    with warnings.catch_warnings():  # Sobol balance warning for n not a power of 2
        warnings.simplefilter("ignore", UserWarning)
        u = engine.random(n)
    points = []
    for row in u:
        vals = []
        for f, lo, hi, x in zip(fields_, lows, highs, row, strict=True):
            if f.kind == "int":
                vals.append(min(hi, lo + math.floor(float(x) * (hi - lo + 1))))
            else:
                vals.append(_sig(lo + float(x) * (hi - lo)))
        points.append(vals)
    return keys, points


# --- collect --------------------------------------------------------------------------------
