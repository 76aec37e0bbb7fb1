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
  tooth and flank (:func:`strainwave.cad.checks.section_clearance`) against the exact
  distance of the design's curves (:func:`strainwave.cad.checks.design_distance`) of the same
  tooth at its material angle, for every CS; agreement within :data:`CLEARANCE_AGREEMENT`.
  The design engine's backlash of those flanks (:func:`strainwave.cad.checks.core_backlash`)
  is compared with that distance and reported (see :func:`clearance_check`).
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
from .checks import (
    DESIGN_DISTANCE_SAMPLES,
    core_backlash,
    design_distance,
    exact_interference,
    section_clearance,
)
from .solids import build_circular_spline, build_flexspline

__all__ = [
    "INTERFERENCE_RESOLUTION",
    "CLEARANCE_AGREEMENT",
    "CLEARANCE_TEETH",
    "INVOLUTE_DISTANCE_SAMPLES",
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
#: points per flank of the reference distance for an involute CS (smooth flanks: the
#: polylines' chords sag < 1e-8 um; 2001 instead of 8001 points moves the 66 values of
#: robot-ratio50 and seed-L80 by <= 1e-5 um and takes 0.4-0.5 s instead of 1.3 s).  A
#: non-involute CS keeps :data:`~strainwave.cad.checks.DESIGN_DISTANCE_SAMPLES` (its corner).
INVOLUTE_DISTANCE_SAMPLES = 2001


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
    "ok", "per_section", "reference", "core_backlash_vs_design_distance_mm"}``: the largest
    ``|clearance - reference|`` over the compared tooth flanks (those the engine finds engaged,
    finite backlash ``j``), the smallest solid clearance, and whether the largest difference is
    within :data:`CLEARANCE_AGREEMENT`.

    The reference is the exact distance of the design's own curves
    (:func:`strainwave.cad.checks.design_distance`, ``"reference": "design_distance"``, per
    flank ``design_distance_mm``), for an involute and a non-involute CS alike.  The engine's
    backlash ``max(j, 0)`` (per flank ``core_backlash_mm``) is not that distance everywhere:

    * involute CS: ``j`` is the normal distance to the CS involute of the FS flank points
      *within the CS radii* (``ra2 <= R <= rf2``).  Where its minimum sits on the CS tip circle
      (the teeth entering or leaving mesh), the FS flank continues below that circle towards
      the CS tip corner and comes closer to it than ``j`` says: robot-ratio50, section 9,
      tooth -5, right flank: ``j`` = 135.190 um, the distance (solids and a brute-force
      evaluation) 133.079 um; seed-L80 0.072 um at its tooth -5;
    * non-involute CS (the conjugate): ``j`` is a first-order normal distance (the angular gap
      at the FS point's radius times the CS flank's normal factor), which is not the distance
      where the CS flank turns sharply: next to the major axis of ``s-tooth-100-102`` the FS
      tip lies 5.85 um from the top corner of the CS flank, the engine says 7.67 um.

    ``core_backlash_vs_design_distance_mm`` is the largest ``|max(j, 0) - distance|``
    (reported, not part of ``ok``: it is the engine's, not the solids')."""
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
    core_gap = 0.0  # the engine's backlash vs the exact distance (reported)
    per: dict[str, Any] = {}
    for k in secs:
        sc = section_clearance(result, fs.shape, cs, k, idx, wg_angle)
        rows = {}
        involute = isinstance(result.sections[k - 1].profile, CircularSplineProfile)
        n = INVOLUTE_DISTANCE_SAMPLES if involute else DESIGN_DISTANCE_SAMPLES
        for side in (1, -1):
            core = core_backlash(result, k, sc.phi, side)
            fin = np.isfinite(core)
            ref = design_distance(result, k, idx, side, wg_angle, samples=n)
            gap = np.abs(np.maximum(core[fin], 0.0) - ref[fin])
            if gap.size:
                core_gap = max(core_gap, float(gap.max()))
            diff = np.abs(sc.clearance[side][fin] - ref[fin])
            if diff.size:
                worst = max(worst, float(diff.max()))
            compared += int(fin.sum())
            low = min(low, float(sc.clearance[side].min()))
            rows[str(side)] = {
                "clearance_mm": sc.clearance[side].tolist(),
                "core_backlash_mm": [
                    None if not f else float(c) for c, f in zip(core, fin, strict=True)
                ],
                "design_distance_mm": ref.tolist(),
            }
        per[str(k)] = rows
    out = {
        "sections": secs,
        "teeth": list(idx),
        "max_difference_mm": worst,
        "min_clearance_mm": low,
        "compared": compared,
        "ok": compared > 0 and worst <= CLEARANCE_AGREEMENT,
        "per_section": per,
        "reference": "design_distance",
        "core_backlash_vs_design_distance_mm": core_gap,
    }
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
