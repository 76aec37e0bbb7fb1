"""CMM points: CS flank points with their unit normals, per section (mm, CS frame).

Space 0 of each section, both flanks, :data:`CMM_POINTS` points per flank at equal steps of the
flank fraction between :data:`CMM_MARGIN` and ``1 - CMM_MARGIN`` (clear of the tip and root
edges).  A point at angle ``a`` and radius ``R`` is ``(R sin a, R cos a, l)`` with ``l`` the
section's distance from the diaphragm.  The normal ``(nx, ny, 0)`` is the unit normal of the
flank in the transverse plane pointing **out of the material into the space** (the probe
approaches along ``-n``); for the involute CS its line is tangent to the base circle (tested).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

from ..analysis.backlash import CSProfile
from ..conventions import FloatArray
from .lead import flank_deviation

__all__ = [
    "CMM_POINTS",
    "CMM_MARGIN",
    "CMM_COLUMNS",
    "flank_points_normals",
    "base_tangency",
    "cmm_rows",
]

CMM_POINTS = 11
"""Points per flank and section."""
CMM_MARGIN = 0.05
"""Flank fraction left out at the tip and at the root."""
CMM_COLUMNS = (
    "section",
    "flank",
    "point",
    "radius_mm",
    "x_mm",
    "y_mm",
    "z_mm",
    "nx",
    "ny",
    "nz",
    "deviation_um",
)


def flank_points_normals(
    profile: CSProfile, side: int, radii: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Points ``(n, 2)`` of flank ``side`` of space 0 at ``radii`` and their unit normals into
    the space ``(n, 2)``."""
    r = np.asarray(radii, dtype=float)

    def pts(rr: FloatArray) -> FloatArray:
        a = side * np.asarray(profile.half_angle(rr, side), dtype=float)
        return np.stack([rr * np.sin(a), rr * np.cos(a)], axis=-1)

    h = 1e-4 * (profile.root_radius - profile.tip_radius)
    p = pts(r)
    t = (pts(r + h) - pts(r - h)) / (2 * h)
    n = np.stack([t[:, 1], -t[:, 0]], axis=-1)
    n /= np.hypot(n[:, 0], n[:, 1])[:, None]
    a = np.arctan2(p[:, 0], p[:, 1])
    towards_axis = -np.sign(side) * np.stack([np.cos(a), -np.sin(a)], axis=-1)
    flip = np.einsum("ij,ij->i", n, towards_axis) < 0
    n[flip] *= -1.0
    return p, n


def cmm_rows(result: Any, points: int = CMM_POINTS) -> Iterator[list[float | int | str]]:
    """Rows of ``cmm_points.csv`` (numbers unformatted)."""
    ref = result.planar.profile
    s = np.linspace(CMM_MARGIN, 1.0 - CMM_MARGIN, points)
    for sec in result.sections:
        p = sec.profile
        radii = p.tip_radius + (p.root_radius - p.tip_radius) * s
        for side, name in ((1, "right"), (-1, "left")):
            xy, n = flank_points_normals(p, side, radii)
            dev = flank_deviation(p, ref, side, radii)
            for i in range(points):
                yield [
                    sec.index,
                    name,
                    i,
                    float(radii[i]),
                    float(xy[i, 0]),
                    float(xy[i, 1]),
                    float(sec.axial_position),
                    float(n[i, 0]),
                    float(n[i, 1]),
                    0.0,
                    float(dev[i]) * 1e3,
                ]


def base_tangency(xy: FloatArray, n: FloatArray) -> FloatArray:
    """Distance (mm) of each normal line from the gear axis (the base radius for an involute)."""
    return np.abs(xy[:, 0] * n[:, 1] - xy[:, 1] * n[:, 0])
