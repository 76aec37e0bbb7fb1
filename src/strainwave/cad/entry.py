"""Entry of the CAD adapter for the command line: check the CAD inputs, then :func:`run_cad`.

Importing this module imports :mod:`strainwave.cad`, which raises
:class:`~strainwave.cad.CadExtraMissingError` (a :class:`~strainwave.errors.StrainwaveError`
naming the extra to install) when build123d / OCP / trimesh / manifold3d are missing.

Input errors are :class:`~strainwave.errors.InputError` naming the parameter (``teeth``,
``wg_angle_deg``, or the design key ``cup.circular_spline_outer_radius_mm``); the CLI turns them
into its own wording and exit code 2.
"""

from __future__ import annotations

import json
import math
import pathlib
from collections.abc import Callable
from typing import Any

from ..design import DesignResult
from ..errors import InputError
from ..params import DesignParams
from .command import run_cad
from .progress import StepProgress

__all__ = ["run_cad_checked", "check_cad_inputs", "summary_lines"]

#: The design key of the CS blank outer radius (named in its error).
OUTER_RADIUS_KEY = "cup.circular_spline_outer_radius_mm"


def check_cad_inputs(
    params: DesignParams,
    result: DesignResult,
    *,
    teeth: int | None = None,
    wg_angle_deg: float = 0.0,
) -> float | None:
    """Check the CAD inputs before anything is built; return the configured CS outer radius.

    Raises
    ------
    InputError
        ``teeth`` not an integer in ``[1, z1 - 1]`` (None = all teeth), ``wg_angle_deg`` not a
        finite number, or a CS outer radius that does not exceed the largest CS root radius.
    """
    z1 = result.geometry.z1
    if teeth is not None and (
        isinstance(teeth, bool) or not isinstance(teeth, int) or not 1 <= teeth < z1
    ):
        raise InputError(
            "teeth", f"got {teeth!r}; must be a whole number of teeth from 1 to {z1 - 1}"
        )
    if isinstance(wg_angle_deg, bool) or not isinstance(wg_angle_deg, int | float):
        raise InputError("wg_angle_deg", f"must be a number of degrees, got {wg_angle_deg!r}")
    if not math.isfinite(wg_angle_deg):
        raise InputError("wg_angle_deg", f"must be finite, got {wg_angle_deg!r}")
    outer = params.cup.circular_spline_outer_radius
    if outer is not None:
        root = max(s.profile.root_radius for s in result.sections)
        if not outer > root:
            raise InputError(
                OUTER_RADIUS_KEY,
                f"got {outer:g} mm; it must exceed the largest CS root radius {root:.4f} mm",
            )
    return outer


#: mm^3: an exact OCC common of the sector solids below this is "none": where the design
#: touches (zero backlash), solids whose flanks follow it to about 1 um overlap by a few
#: um^3 (S tooth, 11 teeth: 1.5e-5 mm^3; seed-L80-flexspline-shift: 0.0), while the
#: interferences to find are >= 0.1 mm^3 on 11 teeth (planar CS of seed-L50: 0.35 mm^3)
EXACT_NONE_MM3 = 1e-4


def summary_lines(report: dict[str, Any]) -> list[str]:
    """The lines ``strainwave cad`` prints from its ``cad_checks.json`` report: the volume check
    per part, then the interference and section-clearance checks when they ran."""
    lines = []
    for name, e in report["parts"].items():
        lines.append(
            f"{name:<24} volume {e['volume_mm3']:12.4f} mm^3  vs estimate "
            f"{e['relative_error']:+.1e}  valid"
        )
    checks = report.get("checks", {})
    inter = checks.get("interference")
    clear = checks.get("section_clearance")
    if inter is not None:
        res = inter["resolution_mm3"]
        exact = inter.get("sector_common_mm3")
        for cs, v in inter["volume_mm3"].items():
            if v < res:
                verdict = "none (below the mesh resolution)"
            elif exact is not None and exact < EXACT_NONE_MM3:
                verdict = (
                    f"none (mesh overlap over the contact area; exact common of the "
                    f"{inter['sector_teeth']}-tooth sectors {exact:.1e} mm^3)"
                )
            else:
                verdict = "INTERFERENCE"
            lines.append(
                f"interference flexspline x {cs}: {v:.2e} mm^3 (resolution {res:g} mm^3 at "
                f"{inter['deflection_mm'] * 1e3:g} um): {verdict}"
            )
    if clear is not None:
        verdict = "ok" if clear["ok"] else "FAIL"
        core_gap = clear.get("core_backlash_vs_design_distance_mm")
        what = "design backlash" if core_gap is None else "design distance"
        line = (
            f"section clearance, sections {', '.join(map(str, clear['sections']))}, "
            f"{len(clear['teeth'])} teeth, both flanks: "
            f"min {clear['min_clearance_mm'] * 1e3:.2f} um; "
            f"solids vs {what} max |diff| {clear['max_difference_mm'] * 1e3:.3f} um "
            f"over {clear['compared']} flanks (bound 0.5 um): {verdict}"
        )
        if core_gap is not None:  # the engine's backlash vs that distance (reported)
            line += f"; design backlash vs design distance max |diff| {core_gap * 1e3:.3f} um"
        lines.append(line)
    return lines


def run_cad_checked(
    params: object,
    result: object,
    out_dir: pathlib.Path,
    *,
    echo: Callable[[str], None] | None = print,
    **kw: Any,
) -> list[pathlib.Path]:
    """:func:`strainwave.cad.command.run_cad` after :func:`check_cad_inputs`; the configured
    CS outer radius is used unless ``outer_radius`` is given.  ``params`` / ``result`` are a
    :class:`~strainwave.params.DesignParams` and its :class:`~strainwave.design.DesignResult`
    (typed ``object`` for callers that hold them untyped; checked here).

    ``progress`` defaults to :class:`~strainwave.cad.progress.StepProgress` on stderr (a bar on
    a terminal, step lines otherwise); ``echo`` (default :func:`print`) receives the
    :func:`summary_lines` of the checks (None: silent)."""
    if not isinstance(params, DesignParams) or not isinstance(result, DesignResult):
        raise TypeError(
            f"run_cad_checked needs DesignParams and DesignResult, got "
            f"{type(params).__name__} and {type(result).__name__}"
        )
    outer = check_cad_inputs(
        params, result, teeth=kw.get("teeth"), wg_angle_deg=kw.get("wg_angle_deg", 0.0)
    )
    if outer is not None:
        kw.setdefault("outer_radius", outer)
    if kw.get("progress") is None:
        kw["progress"] = StepProgress("cad")
    files = list(run_cad(params, result, out_dir, **kw))
    if echo is not None:
        report = json.loads((pathlib.Path(out_dir) / "cad_checks.json").read_text("utf-8"))
        for line in summary_lines(report):
            echo(line)
    return files
