"""Involute primitives (pure numpy).

The FS tooth flank is given in the tooth frame S1 (origin on the neutral curve, y1 along the
tooth axis, the FS centre at (0, -r_m)); see :mod:`strainwave.conventions`.  The involute is
parametrised by its roll angle ``t`` (``r = r_b sqrt(1 + t^2)``, ``inv a_r = t - arctan t``),
which is the seed's parameter shifted by ``tan a0`` (seed u = t - tan a0; test_geometry checks
the two agree).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..conventions import FloatArray
from ..errors import GeometryError

__all__ = ["inv", "roll_angle", "InvoluteFlank", "cs_space_half_angle", "seed_involute"]


def inv(alpha: FloatArray | float) -> FloatArray:
    """Involute function ``tan a - a``."""
    a = np.asarray(alpha, dtype=float)
    return np.tan(a) - a


def roll_angle(radius: FloatArray | float, base_radius: float) -> FloatArray:
    """Roll angle t of the involute point at ``radius``: ``t = sqrt((r / r_b)^2 - 1)``."""
    r = np.asarray(radius, dtype=float)
    if np.any(r < base_radius):
        raise GeometryError(
            f"radius {float(np.min(r)):.6f} mm lies inside the base circle "
            f"{base_radius:.6f} mm: no involute there"
        )
    return np.sqrt((r / base_radius) ** 2 - 1.0)


def cs_space_half_angle(
    radius: FloatArray, theta2: float, pressure_angle: float, base_radius: float
) -> FloatArray:
    """Half angle of an internal-involute tooth space at ``radius`` (docs/method.md).

    ``eta(r) = theta2 + inv a0 - inv a_r`` with ``a_r = arccos(r_b2 / r)``; theta2 is the half
    angle on the pitch circle (space width ``e2 = 2 r2 theta2``).
    """
    t = roll_angle(radius, base_radius)
    return theta2 + float(inv(pressure_angle)) - (t - np.arctan(t))


@dataclass(frozen=True)
class InvoluteFlank:
    """An external involute flank of the FS tooth in S1.

    Attributes
    ----------
    base_radius, half_angle : float
        r_b1 and the half tooth angle on the pitch circle theta1 (``s1 / (2 r1)``).
    pressure_angle : float, rad
    neutral_radius : float, mm
        Offset of S1 from the FS centre.
    t_min, t_max : float
        Roll-angle range of the flank (form radius to tip radius).
    side : +1 (right flank, x1 > 0) or -1 (left flank, the mirror image).
    """

    base_radius: float
    half_angle: float
    pressure_angle: float
    neutral_radius: float
    t_min: float
    t_max: float
    side: int = 1

    @classmethod
    def between_radii(
        cls,
        base_radius: float,
        half_angle: float,
        pressure_angle: float,
        neutral_radius: float,
        r_lo: float,
        r_hi: float,
        side: int = 1,
    ) -> InvoluteFlank:
        """The flank between radii ``r_lo`` and ``r_hi`` (mm) about the FS centre."""
        t = roll_angle(np.array([r_lo, r_hi]), base_radius)
        return cls(
            base_radius, half_angle, pressure_angle, neutral_radius, float(t[0]), float(t[1]), side
        )

    def mirrored(self) -> InvoluteFlank:
        """The same flank on the other side of the tooth axis."""
        return InvoluteFlank(
            self.base_radius,
            self.half_angle,
            self.pressure_angle,
            self.neutral_radius,
            self.t_min,
            self.t_max,
            -self.side,
        )

    def polar(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(radius about the FS centre, angle from the tooth axis towards the flank side)."""
        t = np.asarray(t, dtype=float)
        r = self.base_radius * np.sqrt(1.0 + t * t)
        a = self.half_angle + float(inv(self.pressure_angle)) - (t - np.arctan(t))
        return r, a

    def points(self, t: FloatArray) -> FloatArray:
        """Points ``(n, 2)`` in S1 (mm)."""
        r, a = self.polar(t)
        return np.stack([self.side * r * np.sin(a), r * np.cos(a) - self.neutral_radius], axis=-1)

    def tangents(self, t: FloatArray) -> FloatArray:
        """d(points)/dt ``(n, 2)``."""
        t = np.asarray(t, dtype=float)
        r, a = self.polar(t)
        dr = self.base_radius * t / np.sqrt(1.0 + t * t)
        da = -(t * t) / (1.0 + t * t)
        return np.stack(
            [
                self.side * (dr * np.sin(a) + r * np.cos(a) * da),
                dr * np.cos(a) - r * np.sin(a) * da,
            ],
            axis=-1,
        )

    def samples(self, n: int) -> FloatArray:
        """n flank parameters, denser near the tip (where the contact ends), as ``(n,)``."""
        s = np.linspace(0.0, 1.0, n)
        s = 0.5 - 0.5 * np.cos(math.pi * s)  # cosine spacing: dense at both ends
        return self.t_min + (self.t_max - self.t_min) * s


def seed_involute(
    u: FloatArray, r1: float, theta1: float, pressure_angle: float, neutral_radius: float
) -> FloatArray:
    """The seed's FS right-flank equations (docs/method.md), for cross-checking only::

    x = r1 [-sin(u - th1) + u cos a0 cos(u - th1 + a0)]
    y = r1 [ cos(u - th1) + u cos a0 sin(u - th1 + a0)] - r_m
    """
    u = np.asarray(u, dtype=float)
    ca = math.cos(pressure_angle)
    x = r1 * (-np.sin(u - theta1) + u * ca * np.cos(u - theta1 + pressure_angle))
    y = r1 * (np.cos(u - theta1) + u * ca * np.sin(u - theta1 + pressure_angle)) - neutral_radius
    return np.stack([x, y], axis=-1)
