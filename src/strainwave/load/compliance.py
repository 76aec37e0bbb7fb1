"""The FE tooth compliances of a design: the FS tooth on its rim, the CS tooth on its body.

Computed once per geometry (cached in-process by :func:`~strainwave.load.fe_tooth.
tooth_compliance`).  Radii in mm about each gear's own centre; compliances in mm^2/N per unit
face width.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..geometry.flanks import fs_flanks
from .fe_tooth import ToothCompliance, tooth_compliance
from .params import Material

__all__ = ["DesignCompliance", "design_compliance", "element_size"]


def element_size(module: float, refinement: int) -> float:
    """Target element edge: m / (3 * 2**refinement) (refinement 1: m/6, 13 rows per tooth)."""
    return module / (3.0 * 2.0**refinement)


@dataclass(frozen=True)
class DesignCompliance:
    """FE compliance tables of the two teeth of a design."""

    flexspline: ToothCompliance
    circular_spline: ToothCompliance
    element_size: float


def _key(r: np.ndarray, h: np.ndarray) -> tuple[tuple[float, ...], tuple[float, ...]]:
    return tuple(float(x) for x in r), tuple(float(x) for x in h)


def fs_outline(geom: Any) -> tuple[np.ndarray, np.ndarray]:
    """(radii, half-thickness angles) of the FS tooth from the root circle to the tip."""
    flank = fs_flanks(geom, geom.rf1)[1]
    t = np.linspace(flank.t_min, flank.t_max, 161) if hasattr(flank, "t_min") else None
    if t is None:
        t = flank.samples(161)
    p = flank.points(t)
    x, y = p[:, 0], p[:, 1] + geom.neutral_radius
    return np.hypot(x, y), np.arctan2(np.abs(x), y)


def cs_outline(geom: Any, profile: Any) -> tuple[np.ndarray, np.ndarray]:
    """(radii, half-thickness angles) of the CS tooth from its tip ra2 to its root rf2."""
    r = np.linspace(profile.tip_radius, profile.root_radius, 161)
    return r, math.pi / geom.z2 - np.asarray(profile.half_angle(r, 1))


def design_compliance(
    result: Any,
    rim_thickness: float,
    cs_outer_radius: float,
    fs_material: Material,
    cs_material: Material,
    *,
    refinement: int = 1,
    plane_strain: bool = True,
    profile: Any = None,
) -> DesignCompliance:
    """FE compliances of the FS tooth on its rim and the CS tooth on its body.

    ``profile``: the CS profile to mesh (default: the planar reference section's, which the
    spatial sections differ from by micrometres of tooth thickness).
    """
    g = result.geometry
    size = element_size(g.module, refinement)
    r1, h1 = fs_outline(g)
    fs = tooth_compliance(
        g.rf1,
        float(r1.max()),
        g.rf1 - rim_thickness,
        _key(r1, h1),
        math.pi / g.z1,
        fs_material.youngs_modulus,
        fs_material.poissons_ratio,
        "radial",
        size,
        plane_strain,
    )
    prof = profile if profile is not None else result.planar.profile
    r2, h2 = cs_outline(g, prof)
    if np.any(h2 <= 0):
        raise ValueError("CS tooth with non-positive thickness")
    cs = tooth_compliance(
        prof.root_radius,
        prof.tip_radius,
        cs_outer_radius,
        _key(r2, h2),
        math.pi / g.z2,
        cs_material.youngs_modulus,
        cs_material.poissons_ratio,
        "clamped",
        size,
        plane_strain,
    )
    return DesignCompliance(fs, cs, size)
