"""The load rating in the web app: its form (the ``[load]`` fields of the field spec), form
values -> :class:`~strainwave.load.params.LoadParams`, the job that runs
:func:`strainwave.load.rating.rate` (the library, not the CLI) with progress and cancel, and
what the page shows of the result (the catalogue card, the cases, the wind-up curves, the
published values a preset imitates).

The load form sends flat values like the design form (``{"load.torque_Nm": "20, 50"}``); a
list field takes numbers separated by commas.  A bad value is the loader's
:class:`~strainwave.errors.InputError`, shown next to its field.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..params import spec
from .form import field_json

__all__ = [
    "load_form_spec",
    "load_table",
    "load_params",
    "load_work",
    "load_view",
    "form_from_query",
    "form_from_table",
    "load_file_text",
]


def load_form_spec() -> dict[str, Any]:
    """The load form: the ``[load]`` fields grouped by their table."""
    groups: list[dict[str, Any]] = []
    for f in spec.fields("load"):
        if not groups or groups[-1]["table"] != f.table:
            groups.append({"table": f.table, "title": f.table, "fields": []})
        groups[-1]["fields"].append(field_json(f))
    return {"groups": groups}


def _literal(key: str, text: str, kind: str) -> Any:
    t = text.strip()
    if "\n" in t or "\r" in t:
        return text
    if kind == "float_list" and not t.startswith("["):
        t = f"[{t}]"
    try:
        return tomllib.loads(f"v = {t}")["v"]
    except tomllib.TOMLDecodeError:
        return t if kind == "enum" else text  # the loader names the bad value


def load_table(values: Any) -> dict[str, Any]:
    """Flat load form values -> the nested ``[load]`` table (empty text: not given)."""
    if not isinstance(values, dict):
        raise InputError("load", "load values must be an object of key paths")
    out: dict[str, Any] = {}
    for key, value in values.items():
        try:
            f = spec.field(key)
        except KeyError:
            raise InputError(key, "unknown key of the [load] table") from None
        if f.scope != "load":
            raise InputError(key, "not a key of the [load] table")
        if isinstance(value, str):
            if value.strip() == "":
                continue
            value = _literal(key, value, f.kind)
        node = out
        for part in f.table.split(".")[1:]:
            node = node.setdefault(part, {})
        node[f.name] = value
    return out


#: characters of one load value accepted from a page URL
MAX_LOAD_TEXT = 1000


def form_from_query(query: Mapping[str, str]) -> dict[str, str]:
    """The load form values a page URL carries (``load.KEY=TEXT`` query parameters, as typed);
    other parameters are not the load form's.

    Raises
    ------
    InputError
        An unknown ``load.*`` key, or a value longer than :data:`MAX_LOAD_TEXT`.
    """
    out: dict[str, str] = {}
    for key, value in query.items():
        if not key.startswith("load."):
            continue
        try:
            known = spec.field(key).scope == "load"
        except KeyError:
            known = False
        if not known:
            raise InputError(key, "unknown key of the [load] table")
        if len(value) > MAX_LOAD_TEXT:
            raise InputError(key, f"{len(value)} characters; at most {MAX_LOAD_TEXT}")
        out[key] = value
    return out


def form_from_table(table: dict[str, Any] | None) -> dict[str, str]:
    """The load form values of a design file's ``[load]`` table (checked already): the text a
    field shows (``20, 50`` for a list, the option of a choice)."""
    from ..io.canonical import _toml_value, load_leaves

    def text(v: Any) -> str:
        if isinstance(v, str):
            return v
        if isinstance(v, list):
            return ", ".join(_toml_value(x) for x in v)
        return _toml_value(v)

    return {key: text(v) for key, v in load_leaves(table or {}).items()}


def load_file_text(values: dict[str, str]) -> str:
    """The ``[load]`` table of the page's load form values for a downloaded design file: the
    annotated table when ``strainwave load`` would accept it, else a comment saying which value
    keeps it out (the design part of the file stays usable); ``""`` without values."""
    from ..io.canonical import load_table_toml
    from ..load.params import check_load_table

    if not values:
        return ""
    try:
        table = load_table(values)
        check_load_table(table)
    except InputError as exc:
        one_line = " ".join(str(exc).split())
        return f"# the page's load inputs are not written ([load]): {one_line}\n"
    return load_table_toml(table)


def load_params(values: Any) -> Any:
    """LoadParams from the load form values (InputError naming the key)."""
    from ..load.params import load_params_from_dict

    return load_params_from_dict(load_table(values))


def _num(x: Any) -> float | None:
    return None if x is None or (isinstance(x, float) and not math.isfinite(x)) else x


def load_view(block: dict[str, Any], name: str | None) -> dict[str, Any]:
    """What the page shows of a load block (JSON-ready)."""
    from ..load.catalogue import comparison_rows, reference_for
    from ..load.report import card_rows

    def curve(v: dict[str, Any]) -> dict[str, Any]:
        w = v["wind_up_curve"]
        return {
            "torque_Nm": [0.0, *w["torque_Nm"]],
            "wind_up_arcmin": [0.0, *(math.degrees(x) * 60 for x in w["wind_up_rad"])],
        }

    cases = []
    for label, v in (("spatial", block), ("planar", block["planar"])):
        for c in v["cases"]:
            cases.append(
                {
                    "design": label,
                    **{
                        k: _num(c[k])
                        for k in (
                            "torque_Nm",
                            "wind_up_arcmin",
                            "loaded_teeth",
                            "max_tooth_force_N",
                            "max_line_load_N_per_mm",
                            "max_contact_pressure_MPa",
                            "root_stress_MPa",
                            "fatigue_safety_factor",
                        )
                    },
                    "sections": c["sections"],
                }
            )
    ref = reference_for(name)
    return {
        "card": card_rows(block),
        "cases": cases,
        "curves": {"spatial": curve(block), "planar": curve(block["planar"])},
        "comparison": comparison_rows(block, ref) if ref is not None else None,
    }


def load_work(designer: Any, params: Any, lp: Any) -> Any:
    """The job: design (the page's memo), rate with progress, the view and load.html."""

    def work(job: Any) -> tuple[Path, str]:
        from ..load.rating import rate
        from ..load.report import write_load_html
        from ..load.results import load_block

        job.progress(0, 1, "designing")
        result, _, _ = designer(params, extras=False)
        rating = rate(result, lp, progress=job.progress)
        block = load_block(rating)
        job.params["load"] = load_view(block, params.name)
        path = write_load_html(job.dir, block, params.name)
        return path, f"{params.name}-load.html"

    return work
