"""Tooth placement with the circular spline fixed (docs/method.md).

The FS tooth with material angle phi is reached at WG angle ``phi_H = -(z1/z2) phi``; a point
``p`` of its profile (tooth frame S1) lies in the CS frame at::

    X(p, phi) = R(phi_H) P(phi) + R(phi_H + nu(phi)) p

and the equation of meshing is ``f = dX/dt x dX/dphi = 0`` (2-D cross product), which reduces to
(rotations preserve the cross product; ``D (x, y) = (y, -x)`` is the rotation generator)::

    f = p_t x R(-nu) (P' - k D P) - (nu' - k) (p_t . p),   k = z1 / z2.
"""

from __future__ import annotations

import numpy as np

from ..conventions import FloatArray, rotate
from .neutral_curve import CurveFrame

__all__ = ["gear_ratio", "wg_angle", "tooth_to_cs", "tooth_to_cs_xy", "meshing_function"]


def gear_ratio(z1: int, z2: int) -> float:
    """Ratio WG -> FS with the CS fixed: ``i = -z1 / (z2 - z1)``."""
    return -z1 / (z2 - z1)


def wg_angle(phi: FloatArray, z1: int, z2: int) -> FloatArray:
    """WG angle at which tooth 0 has material angle phi: ``phi_H = -(z1 / z2) phi``."""
    return -(z1 / z2) * np.asarray(phi, dtype=float)


def tooth_to_cs(frame: CurveFrame, phi_h: FloatArray, points: FloatArray) -> FloatArray:
    """Map tooth-frame points to the CS frame.

    Parameters
    ----------
    frame : CurveFrame of ``n`` material angles.
    phi_h : (n,) WG angles.
    points : (m, 2) points in S1, or (n, 2) to map point i with frame i.

    Returns
    -------
    (n, m, 2) array, or (n, 2) when ``points`` has one row per frame and ``pairwise`` use.
    """
    px, py = frame.point[:, 0], frame.point[:, 1]
    bx, by = rotate(px, py, phi_h)  # (n,)
    ang = phi_h + frame.normal_angle
    c, s = np.cos(ang)[:, None], np.sin(ang)[:, None]
    x, y = points[None, :, 0], points[None, :, 1]
    return np.stack([bx[:, None] + x * c + y * s, by[:, None] - x * s + y * c], axis=-1)


def tooth_to_cs_xy(
    frame: CurveFrame, phi_h: FloatArray, points: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """:func:`tooth_to_cs` as two contiguous ``(n, m)`` coordinate arrays (x, y), the same
    numbers bit for bit without the interleaved copy (the backlash maps' hot path)."""
    px, py = frame.point[:, 0], frame.point[:, 1]
    bx, by = rotate(px, py, phi_h)
    ang = phi_h + frame.normal_angle
    c, s = np.cos(ang)[:, None], np.sin(ang)[:, None]
    x, y = points[None, :, 0], points[None, :, 1]
    return bx[:, None] + x * c + y * s, by[:, None] - x * s + y * c


def tooth_to_cs_pairwise(frame: CurveFrame, phi_h: FloatArray, points: FloatArray) -> FloatArray:
    """Map point i with frame i: ``(n, 2)`` points -> ``(n, 2)``."""
    px, py = frame.point[:, 0], frame.point[:, 1]
    bx, by = rotate(px, py, phi_h)
    ang = phi_h + frame.normal_angle
    c, s = np.cos(ang), np.sin(ang)
    x, y = points[:, 0], points[:, 1]
    return np.stack([bx + x * c + y * s, by - x * s + y * c], axis=-1)


def _q_terms(frame: CurveFrame, k: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    px, py = frame.point[..., 0], frame.point[..., 1]
    dpx, dpy = frame.d_point[..., 0], frame.d_point[..., 1]
    # P' - k D P with D(x, y) = (y, -x)
    gx, gy = dpx - k * py, dpy + k * px
    qx, qy = rotate(gx, gy, -frame.normal_angle)
    return qx, qy, frame.d_normal_angle - k


def meshing_function(
    frame: CurveFrame, k: float, p: FloatArray, p_t: FloatArray, outer: bool = True
) -> FloatArray:
    """The equation of meshing f(t, phi) (see the module docstring).

    ``outer=True``: ``p, p_t`` are (m, 2) and the frame has n angles -> (m, n).
    ``outer=False``: one point per frame -> (n,).
    """
    qx, qy, c = _q_terms(frame, k)
    a, b = p_t[:, 0], p_t[:, 1]
    d = a * p[:, 0] + b * p[:, 1]
    if outer:
        return a[:, None] * qy[None, :] - b[:, None] * qx[None, :] - d[:, None] * c[None, :]
    return a * qy - b * qx - d * c
