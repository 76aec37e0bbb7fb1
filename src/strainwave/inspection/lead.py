"""The CS as a manufacturer reads it: a base involute plus a lead modification (mm, rad).

**Base involute**: the CS profile of the reference section (``cup.reference_section``, the
planar comparison's profile): for an involute CS its base circle, pressure angle, x2 and θ2.

**Deviation** of a section's flank from the base flank at radius R: the signed normal distance
(in the transverse plane) from the section's flank point at R to the reference flank, **> 0 for
plus material** (the flank stands into the space, the space is narrower), ISO 21771 sign.  It
is computed numerically, as the distance to the nearest point of the reference flank curve, for
any profile; for two involutes of one base circle it is ``r_b2 (theta2_ref - theta2_k)`` at
every radius (tests compare the two).

**Lead (taper) modification** of each flank: the deviation at the mid-flank radius of the
reference section, against the face-width position ``f = L - l`` (0 at section 1, the open
end), with the least-squares straight line, its residual (largest ``|dev - line|`` and the
peak-to-valley of ``dev - line``, the ISO 1328 helix-form measure), the taper of the line over
the face width, and the largest distance from the chord through the end sections (what a
ruled surface, e.g. a 4-axis wire-EDM cut between the first and last sections, leaves out).

**Topography**: the deviation on a grid of ``profile_points`` radii from the tip to the root of
each section times the section planes, per flank.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..analysis.backlash import CircularSplineProfile, CSProfile
from ..conventions import FloatArray
from .balls import _cs_curves, _distance

__all__ = [
    "PROFILE_POINTS",
    "LeadFlank",
    "base_involute",
    "flank_deviation",
    "lead_modification",
    "topography",
]

PROFILE_POINTS = 11
"""Radii of the topography grid, tip to root (inclusive)."""


def base_involute(result: Any) -> dict[str, Any]:
    """The base CS flank (that of the reference section), in file units (mm, deg)."""
    p: CSProfile = result.planar.profile
    g = result.geometry
    out: dict[str, Any] = {
        "reference_section": int(result.planar.reference_section),
        "kind": "involute" if isinstance(p, CircularSplineProfile) else "conjugate (non-involute)",
        "tooth_count": g.z2,
        "module_mm": g.module,
        "pressure_angle_deg": math.degrees(p.pressure_angle),
        "pitch_radius_mm": g.r2,
        "base_radius_mm": p.base_radius if math.isfinite(p.base_radius) else None,
        "profile_shift_x2": float(result.planar.x2),
        "space_width_mm": float(result.planar.space_width),
        "theta2_right_deg": math.degrees(p.theta2_right),
        "theta2_left_deg": math.degrees(p.theta2_left),
        "theta2_radius_mm": float(getattr(p, "reference_radius", g.r2)),
        "tip_radius_mm": p.tip_radius,
        "root_radius_mm": p.root_radius,
    }
    return out


def flank_deviation(
    profile: CSProfile, reference: CSProfile, side: int, radii: FloatArray
) -> FloatArray:
    """Signed normal deviation (mm, > 0 plus material) of ``profile``'s flank ``side`` from the
    ``reference`` flank at ``radii``, measured to the nearest point of the reference curve."""
    radii = np.asarray(radii, dtype=float)
    right, left = _cs_curves(reference)
    curve = right if side > 0 else left
    h = reference.root_radius - reference.tip_radius
    lo, hi = reference.tip_radius - 0.5 * h, reference.root_radius + 0.5 * h
    eta = np.asarray(profile.half_angle(radii, side), dtype=float)
    eta_ref = np.asarray(reference.half_angle(radii, side), dtype=float)
    out = np.empty(radii.size)
    for i, (r, a) in enumerate(zip(radii, eta, strict=True)):
        p = np.array([side * r * math.sin(a), r * math.cos(a)])
        d, _u = _distance(curve, lo, hi, p)
        out[i] = math.copysign(d, eta_ref[i] - a) if eta_ref[i] != a else 0.0
    return out


@dataclass(frozen=True)
class LeadFlank:
    """Lead modification of one flank (mm; ``slope`` mm per mm of face width)."""

    side: int
    radius: float
    sections: list[int]
    axial_position: FloatArray
    face_position: FloatArray
    deviation: FloatArray
    slope: float
    intercept: float
    residual: FloatArray

    @property
    def line(self) -> FloatArray:
        """The fitted straight line at the section planes (mm)."""
        return self.intercept + self.slope * self.face_position

    @property
    def taper(self) -> float:
        """Change of the fitted line over the face width, first to last section (mm)."""
        return self.slope * float(self.face_position[-1] - self.face_position[0])

    @property
    def total(self) -> float:
        """Deviation of the last section minus that of the first (mm)."""
        return float(self.deviation[-1] - self.deviation[0])

    @property
    def residual_max(self) -> float:
        """Largest |deviation - line| (mm)."""
        return float(np.max(np.abs(self.residual)))

    @property
    def residual_pv(self) -> float:
        """Peak-to-valley of deviation - line (mm), the helix-form measure."""
        return float(np.max(self.residual) - np.min(self.residual))

    @property
    def chord_max(self) -> float:
        """Largest distance of the deviation from the chord through the end sections (mm)."""
        f, d = self.face_position, self.deviation
        chord = d[0] + (d[-1] - d[0]) * (f - f[0]) / (f[-1] - f[0])
        return float(np.max(np.abs(d - chord)))

    def summary(self) -> dict[str, Any]:
        """JSON form (um, mm, um per mm)."""
        return {
            "flank": "right" if self.side > 0 else "left",
            "evaluation_radius_mm": self.radius,
            "taper_um": self.taper * 1e3,
            "total_um": self.total * 1e3,
            "slope_um_per_mm": self.slope * 1e3,
            "line_at_first_section_um": float(self.line[0]) * 1e3,
            "residual_max_um": self.residual_max * 1e3,
            "residual_pv_um": self.residual_pv * 1e3,
            "chord_max_um": self.chord_max * 1e3,
        }


def _face_positions(result: Any) -> tuple[FloatArray, FloatArray]:
    l_ = np.array([s.axial_position for s in result.sections])
    return l_, float(result.params.cup.cup_length) - l_


def lead_modification(result: Any, side: int, radius: float | None = None) -> LeadFlank:
    """Lead modification of flank ``side`` at ``radius`` (default: mid-flank of the reference
    section) over the sections, with its least-squares straight line."""
    ref: CSProfile = result.planar.profile
    r = radius if radius is not None else 0.5 * (ref.tip_radius + ref.root_radius)
    l_, f = _face_positions(result)
    dev = np.array(
        [float(flank_deviation(s.profile, ref, side, np.array([r]))[0]) for s in result.sections]
    )
    if dev.size >= 2 and np.ptp(f) > 0:
        slope, intercept = np.polyfit(f, dev, 1)
    else:
        slope, intercept = 0.0, float(dev.mean())
    res = dev - (intercept + slope * f)
    return LeadFlank(
        side,
        float(r),
        [s.index for s in result.sections],
        l_,
        f,
        dev,
        float(slope),
        float(intercept),
        res,
    )


def topography(
    result: Any, side: int, profile_points: int = PROFILE_POINTS
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Deviation grid of flank ``side``: ``(face_position (N,), radius (N, P), dev (N, P))``.

    Row k holds section k's flank at ``profile_points`` radii from its tip to its root circle.
    """
    ref: CSProfile = result.planar.profile
    _l, f = _face_positions(result)
    radii = np.array(
        [np.linspace(s.profile.tip_radius, s.profile.root_radius, profile_points)
         for s in result.sections]
    )  # fmt: skip
    dev = np.array(
        [flank_deviation(s.profile, ref, side, radii[k]) for k, s in enumerate(result.sections)]
    )
    return f, radii, dev
