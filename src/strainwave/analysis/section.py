"""One section's analysis: the backlash of both flanks against the spatial and the planar CS
profile, meshing and interference intervals, the conjugate interval, engaged pairs and the
radial clearances; and the meshing zones over all sections."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..conventions import FloatArray
from ..geometry.gear import GearGeometry
from ..kinematics.neutral_curve import NeutralCurve
from ..results import FlankAnalysis
from .backlash import CSProfile, backlash_curves, engaged_pairs
from .meshing import flank_analysis, meshing_mask, meshing_measure

__all__ = [
    "SectionMeshing",
    "analyse_section",
    "analyse_flanks",
    "radial_clearance",
    "meshing_zones",
]


@dataclass(frozen=True)
class SectionMeshing:
    """What :func:`analyse_section` finds in one section (mm, rad).

    flanks, planar_flanks : {side: FlankAnalysis} against the spatial / planar CS profile.
    masks : {"spatial" | "planar": {side: (n,) bool}} meshing positions over ``phi``.
    conjugate_interval : {side: (lo, hi) or None}, phi range of the envelope between the CS
        tip and root circles.
    pairs_spatial, pairs_planar : (m,) engaged tooth pairs over one FS pitch of WG angle.
    """

    flanks: dict[int, FlankAnalysis]
    planar_flanks: dict[int, FlankAnalysis]
    masks: dict[str, dict[int, np.ndarray]]
    conjugate_interval: dict[int, tuple[float, float] | None]
    pairs_spatial: np.ndarray
    pairs_planar: np.ndarray


def analyse_section(
    curve: NeutralCurve,
    full: dict[int, Any],
    env: dict[int, Any],
    profile: CSProfile,
    planar_profile: CSProfile,
    geom: GearGeometry,
    phi: FloatArray,
    offsets: FloatArray,
    n_backlash: int,
    threshold: float,
) -> SectionMeshing:
    """Backlash maps of both flanks against ``profile`` and ``planar_profile`` and what they
    imply (:mod:`strainwave.analysis.backlash`, :mod:`strainwave.analysis.meshing`)."""
    flanks: dict[int, FlankAnalysis] = {}
    pflanks: dict[int, FlankAnalysis] = {}
    conj: dict[int, tuple[float, float] | None] = {}
    masks: dict[str, dict[int, np.ndarray]] = {"spatial": {}, "planar": {}}
    frame = curve.frame(phi)  # both flanks' positions
    for side in (1, -1):
        profs = [profile, planar_profile]
        j = backlash_curves(curve, full[side], phi, geom.z1, geom.z2, profs, n_backlash, frame)
        flanks[side] = flank_analysis(side, j[0], phi, threshold)
        pflanks[side] = flank_analysis(side, j[1], phi, threshold)
        masks["spatial"][side] = meshing_mask(j[0], threshold)
        masks["planar"][side] = meshing_mask(j[1], threshold)
        e = env[side]
        band = (e.radius >= profile.tip_radius) & (e.radius <= profile.root_radius)
        conj[side] = (float(e.phi[band].min()), float(e.phi[band].max())) if band.any() else None
    waves = geom.wave_count
    mesh_sp = masks["spatial"][1] | masks["spatial"][-1]
    mesh_pl = masks["planar"][1] | masks["planar"][-1]
    return SectionMeshing(
        flanks,
        pflanks,
        masks,
        conj,
        engaged_pairs(mesh_sp, phi, geom.z1, waves, offsets),
        engaged_pairs(mesh_pl, phi, geom.z1, waves, offsets),
    )


def radial_clearance(profile: CSProfile, geom: GearGeometry, wmin: float, wmax: float) -> dict:
    """Radial clearances of a section (mm) for the FS deflected by ``wmin`` / ``wmax``: FS tip to
    CS root and FS root to CS tip on the major axis, FS tip to CS tip on the minor axis."""
    return {
        "tip_to_root_major_mm": profile.root_radius - (geom.ra1 + wmax),
        "root_to_tip_major_mm": profile.tip_radius - (geom.rf1 + wmax),
        "tip_to_tip_minor_mm": profile.tip_radius - (geom.ra1 + wmin),
    }


def meshing_zones(meshing: list[SectionMeshing], step: float, side: int) -> dict[str, float]:
    """Meshing zone (rad) of one flank side: the measure of the union over the sections of the
    meshing positions, for the spatial and the planar CS."""
    return {
        kind: meshing_measure([m.masks[kind][side] for m in meshing], step)
        for kind in ("spatial", "planar")
    }


def analyse_flanks(
    curve: NeutralCurve,
    full: dict[int, Any],
    profile: CSProfile,
    geom: GearGeometry,
    phi: FloatArray,
    n_backlash: int,
    threshold: float,
) -> tuple[dict[int, FlankAnalysis], dict[int, np.ndarray]]:
    """Backlash of both flanks ``full`` against one CS ``profile``: {side: FlankAnalysis} and
    {side: meshing mask over phi} (a compensation variant's section)."""
    flanks: dict[int, FlankAnalysis] = {}
    masks: dict[int, np.ndarray] = {}
    for side in (1, -1):
        j = backlash_curves(curve, full[side], phi, geom.z1, geom.z2, [profile], n_backlash)[0]
        flanks[side] = flank_analysis(side, j, phi, threshold)
        masks[side] = meshing_mask(j, threshold)
    return flanks, masks
