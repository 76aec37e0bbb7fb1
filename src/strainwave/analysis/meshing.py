"""Meshing analysis of backlash curves: meshing and interference intervals, the meshing zone,
engaged tooth-pair statistics, and the radial checks that make a section unworkable."""

from __future__ import annotations

import math

import numpy as np

from ..conventions import FloatArray
from ..errors import DesignError, parameter_error
from ..params.spec import fmt
from ..results import FlankAnalysis
from .backlash import intervals_where

__all__ = [
    "flank_analysis",
    "meshing_mask",
    "require_working",
    "meshing_measure",
    "pairs_stats",
    "require_blank_outside_roots",
]


def flank_analysis(side: int, j: FloatArray, phi: FloatArray, thr: float) -> FlankAnalysis:
    """Backlash ``j`` (mm over ``phi``) of one flank side reduced to its meshing and
    interference intervals and its minimum (threshold ``thr``, mm)."""
    engaged = np.isfinite(j)
    if engaged.any():
        jj = np.where(engaged, j, np.inf)
        i = int(np.argmin(jj))
        jmin, jphi = float(jj[i]), float(phi[i])
    else:
        jmin, jphi = math.inf, math.nan
    return FlankAnalysis(
        side,
        j,
        intervals_where(meshing_mask(j, thr), phi),
        intervals_where(j < -thr, phi),
        jmin,
        jphi,
    )


def meshing_mask(j: FloatArray, thr: float) -> np.ndarray:
    """Positions of conjugate meshing: ``|j| <= thr`` in runs that do not border on
    interference (``j < -thr``).  A near-zero run at the edge of an interference run is the
    entry into or exit from interference, and is reported as part of it, not as meshing."""
    near = np.abs(j) <= thr
    bad = j < -thr
    if not bad.any():
        return near
    d = np.diff(np.concatenate([[0], near.astype(np.int8), [0]]))
    starts, ends = np.nonzero(d == 1)[0], np.nonzero(d == -1)[0]
    out = near.copy()
    for a, b in zip(starts, ends, strict=True):
        if (a > 0 and bad[a - 1]) or (b < j.size and bad[b]):
            out[a:b] = False
    return out


def require_working(
    index: int, w0: float, rc: dict[str, float], conj: dict[int, tuple[float, float] | None]
) -> None:
    """Raise DesignError for a section that cannot work."""
    what = {
        "tip_to_tip_minor_mm": "the FS tip does not clear the CS tip on the minor axis (the teeth "
        "cannot disengage: interference all round); increase "
        "wave_generator.deformation_coefficient or the CS tip radius",
        "tip_to_root_major_mm": "the FS tip hits the CS root on the major axis; reduce the "
        "deformation or increase the CS root radius",
        "root_to_tip_major_mm": "the CS tip hits the FS root on the major axis; reduce the "
        "deformation or increase the CS tip radius",
    }
    for key, msg in what.items():
        if rc[key] <= 0:
            raise DesignError(
                f"section {index} (w0 = {w0:.4f} mm): radial clearance {key[:-3]} "
                f"= {rc[key] * 1e3:.1f} um <= 0: {msg}"
            )
    if conj[1] is None or conj[-1] is None:
        raise DesignError(
            f"section {index} (w0 = {w0:.4f} mm): no conjugate contact on the active "
            "CS flank (the envelope never reaches between the CS tip and root "
            "circles); increase wave_generator.deformation_coefficient"
        )


def meshing_measure(masks: list[np.ndarray], step: float) -> float:
    """Measure (rad) of the union of the meshing ``masks`` on a grid of ``step`` rad."""
    union = np.zeros_like(masks[0], dtype=bool)
    for m in masks:
        union |= m
    return float(union.sum() * step)


def pairs_stats(counts: np.ndarray) -> dict[str, float]:
    """Minimum, maximum and mean of the engaged tooth-pair counts."""
    return {"min": int(counts.min()), "max": int(counts.max()), "mean": float(counts.mean())}


def require_blank_outside_roots(outer_radius: float | None, root_radii: list[float]) -> None:
    """The CS ring blank (``cup.circular_spline_outer_radius_mm``) must enclose every CS root
    circle; raise :class:`~strainwave.errors.InputError` otherwise (None: derived, always fine)."""
    if outer_radius is None:
        return
    root = max(root_radii)
    if not outer_radius > root:
        k = int(np.argmax(root_radii)) + 1
        raise parameter_error(
            "cup",
            "circular_spline_outer_radius",
            f"got {fmt(outer_radius)} mm; it must exceed the largest CS root radius "
            f"{root:.4f} mm (section {k}); e.g. set it to {math.ceil(root + 1.0)}",
        )
