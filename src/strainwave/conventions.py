"""Conventions of strainwave, written down once.  Docstrings elsewhere cite this module.

Units
-----
* Lengths in millimetres, angles in **radians** inside the library.  Degrees appear only at the
  edges: config keys and result fields spelled ``..._deg`` (converted in :mod:`strainwave.io`).
* Backlash and fit deviations are stored in mm and reported in micrometres (``..._um``).

Angles and frames (the seed paper's convention)
-----------------------------------------------
* A direction at angle ``a`` is the unit vector ``(sin a, cos a)``: angles are measured **from the
  +y axis towards +x** (clockwise in a plot with x to the right and y up).  Every rotation in the
  library turns in this sense: ``R(a) @ (x, y) = (x cos a + y sin a, -x sin a + y cos a)``.
* **CS frame S2** (fixed): origin on the gear axis, +y along the symmetry line of the reference
  circular-spline tooth *space* (space 0).  CS space ``j`` has its symmetry line at ``2 pi j / z2``.
* **WG frame**: turns with the wave generator; +y along the WG major axis.  The WG angle
  ``phi_H`` is the angle of the major axis in the CS frame.
* **Material angle phi**: the angular position of an FS tooth's symmetry line on the
  *undeformed* neutral circle, measured in the WG frame from the major axis.  phi is the x-axis of
  every backlash plot and every interval reported (docs/method.md).
* **Tooth frame S1**: origin on the deformed neutral curve, y1 along the outward normal of the
  neutral curve (the tooth symmetry line), x1 = y1 turned by -90 deg.  A flexspline tooth profile
  is given in S1; its y is measured from the neutral curve (the FS centre is at (0, -r_m)).
* The **right flank** of a tooth or of a space is the one on the +x side of its symmetry line;
  the left flank is its mirror image x -> -x.

Kinematics with the circular spline fixed (docs/method.md)
--------------------------------------------------------------
* Gear ratio WG -> FS: ``i = -z1 / (z2 - z1)``.
* The FS tooth with material angle phi (tooth 0, which sits in space 0 at phi = 0) is reached
  when the WG angle is ``phi_H = -(z1 / z2) phi``.
* Its position in the CS frame is ``X = R(phi_H) (P(phi) + R(nu(phi)) p1)`` where ``P`` is the
  deformed neutral-curve point, ``nu`` the angle of its outward normal (both in the WG frame) and
  ``p1`` the point in S1.  The seed writes ``Phi = phi_H + nu`` and ``phi_c = phi_H + psi``.
* Tooth ``i`` reaches the same relative position in space ``i``; so the backlash of every tooth
  pair is one function of phi.

Axial position
--------------
* ``l`` is the distance from the diaphragm (cup bottom) towards the open end; the cup length L is
  the distance from the diaphragm to the open end.  Section 1 lies at the open end (l = L) and
  section N at l = L - b (face width b): ``l_k = L - b (k - 1) / (N - 1)``.

Signs of clearances
-------------------
* Backlash / clearance > 0: a gap.  < 0: the FS tooth overlaps the CS material (interference).

Arrays
------
* Points are rows: ``(n, 2)`` float arrays of (x, y) in mm.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["rotate", "angle_of", "FloatArray"]

FloatArray = NDArray[np.float64]


def rotate(x: FloatArray, y: FloatArray, a: FloatArray | float) -> tuple[FloatArray, FloatArray]:
    """Turn points (x, y) by angle ``a`` in the library's sense (from +y towards +x).

    Examples
    --------
    >>> rotate(np.array(0.0), np.array(1.0), np.pi / 2)
    (array(1.), array(6.123...e-17))
    """
    c = np.cos(a)
    s = np.sin(a)
    return x * c + y * s, -x * s + y * c


def angle_of(x: FloatArray, y: FloatArray) -> FloatArray:
    """Angle of the point (x, y) measured from +y towards +x, in (-pi, pi]."""
    return np.arctan2(x, y)


def radii_increase_by_bound(
    x: FloatArray, y: FloatArray, ux: FloatArray, uy: FloatArray, margin: float = 1e-9
) -> bool:
    """Whether a bound proves that the points ``(x[k] + ux[i], y[k] + uy[i])`` lie at strictly
    increasing distances from the origin along ``k``, for every offset ``i`` at once.

    ``|p_(k+1) + u|^2 - |p_k + u|^2`` is linear in ``u``, so its least value over the box
    holding every offset is a lower bound for all of them (a few operations per point, not per
    point and offset).  True where that bound exceeds ``margin`` of the largest squared radius
    (the rounding of a computed squared radius is ~1e-16 of it): then every offset's computed
    radii increase strictly.  False says nothing (the exact test has to decide).
    """
    if x.size < 2 or ux.size == 0:
        return True
    dx, dy = np.diff(x), np.diff(y)
    base = dx * (x[1:] + x[:-1]) + dy * (y[1:] + y[:-1])
    ux_lo, ux_hi, uy_lo, uy_hi = float(ux.min()), float(ux.max()), float(uy.min()), float(uy.max())
    low = base + 2.0 * np.minimum(dx * ux_lo, dx * ux_hi) + 2.0 * np.minimum(dy * uy_lo, dy * uy_hi)
    reach = float(np.max(np.hypot(x, y))) + math.hypot(
        max(abs(ux_lo), abs(ux_hi)), max(abs(uy_lo), abs(uy_hi))
    )
    return bool(np.min(low) > margin * reach * reach)
