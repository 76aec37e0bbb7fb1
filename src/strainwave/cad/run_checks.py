"""The checks ``strainwave cad`` runs on the solids of the assembly (``--no-check`` skips them).

* **interference**: the full deformed FS against the CS of the assembly (and, for the spatial
  design, the planar CS beside it) by the mesh route on the STL meshes already written
  (:data:`~strainwave.cad.export.STL_TOLERANCE`): trimesh reads the binary STL, manifold3d
  intersects.  A spurious overlap where two faces nearly touch is of order deflection x contact
  area; :data:`INTERFERENCE_RESOLUTION` is the bound below which the volume means "none".
  Above it the exact OCC common of 11-tooth sector solids decides (:func:`sector_common`, run
  only then): a design in
  contact over most of its teeth (the S tooth: 84 of 100 pairs) overlaps its 5 um meshes by
  ~3 mm^3 while the exact common of its sectors is 0.
* **section clearance**: sector solids (:data:`CLEARANCE_TEETH` teeth/spaces around the WG
  major axis) sliced in sections 1, the middle one and N; the exact FS-CS edge distance per
  tooth and flank (:func:`strainwave.cad.checks.section_clearance`) against the design
  engine's backlash of the same tooth at its material angle
  (:func:`strainwave.cad.checks.core_backlash`), ``max(j, 0)``, for an involute CS, and
  against the exact distance of the design's curves
  (:func:`strainwave.cad.checks.design_distance`) for a non-involute one (see
  :func:`clearance_check`); agreement within :data:`CLEARANCE_AGREEMENT`.
"""

from __future__ import annotations

import math
import pathlib
from typing import Any

import numpy as np

from ..analysis.backlash import CircularSplineProfile
from ..design import DesignResult
from ..enums import Compensation
from . import CadError
from .checks import core_backlash, design_distance, exact_interference, section_clearance
from .solids import build_circular_spline, build_flexspline

__all__ = [
    "INTERFERENCE_RESOLUTION",
    "CLEARANCE_AGREEMENT",
    "CLEARANCE_TEETH",
    "stl_interference",
    "clearance_check",
    "sector_common",
    "check_sections",
]

#: mm^3: interference volumes below this on the full 5 um STL meshes are mesh resolution
#: (deflection x near-contact area): measured 9.2e-4 for seed-L80 and 1.07e-2 for
#: seed-L80-flexspline-shift (in contact along every section; its exact OCC common on the
#: 11-tooth sectors is 0.0), while the interferences to find are >= 0.1 mm^3 (planar CS of
#: seed-L50: 0.35 mm^3 on 11 teeth; the FS turned by 0.02 deg: 0.75 mm^3).
INTERFERENCE_RESOLUTION = 2e-2
#: mm: solids' section clearance vs the engine's backlash (B-spline flanks, sampled edges).
CLEARANCE_AGREEMENT = 5e-4
#: teeth of the sector solids of the clearance check.
CLEARANCE_TEETH = 11


def _manifold(path: pathlib.Path, shift: np.ndarray):
    import manifold3d
    import trimesh

    tm: Any = trimesh.load(str(path), file_type="stl", process=True)
    m = manifold3d.Manifold(
        manifold3d.Mesh64(
            np.ascontiguousarray(tm.vertices - shift, dtype=np.float64),
            np.ascontiguousarray(tm.faces, dtype=np.uint32),
        )
    )
    if m.status() != manifold3d.Error.NoError:
        raise CadError(f"the STL mesh {path.name} is not a closed manifold ({m.status()})")
    return m


def stl_interference(fs_stl: pathlib.Path, cs_stls: dict[str, pathlib.Path]) -> dict[str, float]:
    """Interference volume (mm^3) of the FS mesh with each CS mesh (name -> STL path)."""
    shift = np.zeros(3)  # the parts are centred on the axis: coordinates are already small
    fs = _manifold(fs_stl, shift)
    return {name: float((fs ^ _manifold(p, shift)).volume()) for name, p in cs_stls.items()}


def check_sections(n: int) -> list[int]:
    """Sections of the clearance check: 1, the middle one and N (1-based, distinct)."""
    return sorted({1, (n + 1) // 2, n})


def clearance_check(
    result: DesignResult,
    wg_angle: float = 0.0,
    outer_radius: float | None = None,
    sections: list[int] | None = None,
    teeth: int = CLEARANCE_TEETH,
) -> dict[str, Any]:
    """Section clearance of the sector solids against the design.

    Returns ``{"sections", "teeth", "max_difference_mm", "min_clearance_mm", "compared",
    "ok", "per_section"}``: the largest ``|clearance - reference|`` over the compared tooth
    flanks (those the engine finds engaged, finite backlash ``j``), the smallest solid
    clearance, and whether the largest difference is within :data:`CLEARANCE_AGREEMENT`.

    The reference is ``max(j, 0)``, the engine's backlash, for an involute CS: there it is the
    exact normal distance of the flanks (involutes of one base circle are parallel).  For a
    non-involute CS (the conjugate) the engine's backlash is a first-order normal distance
    (the angular gap at the FS point's radius times the CS flank's normal factor), which is not
    the distance where the CS flank turns sharply: next to the major axis of
    ``s-tooth-100-102`` the FS tip lies 5.85 um from the top corner of the CS flank, the
    engine says 7.67 um.  The reference is then the exact distance of the design's own curves
    (:func:`strainwave.cad.checks.design_distance`), and the result also holds
    ``"reference": "design_distance"``, per flank ``design_distance_mm`` and
    ``core_backlash_vs_design_distance_mm``, the largest ``|max(j, 0) - distance|`` (reported,
    not part of ``ok``: it is the engine's, not the solids')."""
    secs = sections if sections is not None else check_sections(len(result.sections))
    # the designed CS: the spatial one, or the planar CS of the other compensations
    spatial = result.params.cup.compensation is Compensation.CIRCULAR_SPLINE
    model = "spatial" if spatial else "planar"
    cs = build_circular_spline(
        result, model, teeth=teeth, wg_angle=wg_angle, outer_radius=outer_radius
    ).shape
    fs = build_flexspline(result, wg_angle=wg_angle, teeth=teeth)
    idx = fs.meta["teeth"]
    worst, low, compared = 0.0, math.inf, 0
    core_gap: float | None = None  # non-involute CS: the engine's backlash vs the exact distance
    per: dict[str, Any] = {}
    for k in secs:
        sc = section_clearance(result, fs.shape, cs, k, idx, wg_angle)
        exact = not isinstance(result.sections[k - 1].profile, CircularSplineProfile)
        rows = {}
        for side in (1, -1):
            core = core_backlash(result, k, sc.phi, side)
            fin = np.isfinite(core)
            if exact:
                ref = design_distance(result, k, idx, side, wg_angle)
                gap = np.abs(np.maximum(core[fin], 0.0) - ref[fin])
                if gap.size:
                    core_gap = max(core_gap or 0.0, float(gap.max()))
                diff = np.abs(sc.clearance[side][fin] - ref[fin])
            else:
                diff = np.abs(sc.clearance[side][fin] - np.maximum(core[fin], 0.0))
            if diff.size:
                worst = max(worst, float(diff.max()))
            compared += int(fin.sum())
            low = min(low, float(sc.clearance[side].min()))
            rows[str(side)] = {
                "clearance_mm": sc.clearance[side].tolist(),
                "core_backlash_mm": [
                    None if not f else float(c) for c, f in zip(core, fin, strict=True)
                ],
            }
            if exact:
                rows[str(side)]["design_distance_mm"] = ref.tolist()
        per[str(k)] = rows
    out = {
        "sections": secs,
        "teeth": list(idx),
        "max_difference_mm": worst,
        "min_clearance_mm": low,
        "compared": compared,
        "ok": compared > 0 and worst <= CLEARANCE_AGREEMENT,
        "per_section": per,
    }
    if core_gap is not None:
        out["reference"] = "design_distance"
        out["core_backlash_vs_design_distance_mm"] = core_gap
    return out


def sector_common(
    result: DesignResult,
    wg_angle: float = 0.0,
    outer_radius: float | None = None,
    teeth: int = CLEARANCE_TEETH,
) -> float:
    """Exact OCC common (mm^3) of the FS and the designed CS as ``teeth``-tooth sectors around
    the WG major axis: decides when the full-mesh screen is above its resolution only because
    the design is in contact over a large area (the S tooth).  Run only then (11-14 s)."""
    spatial = result.params.cup.compensation is Compensation.CIRCULAR_SPLINE
    cs = build_circular_spline(
        result,
        "spatial" if spatial else "planar",
        teeth=teeth,
        wg_angle=wg_angle,
        outer_radius=outer_radius,
    ).shape
    fs = build_flexspline(result, wg_angle=wg_angle, teeth=teeth)
    return exact_interference(fs.shape, cs)
