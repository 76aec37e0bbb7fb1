"""Measured or FE wave-generator data: w (mm) per material angle per axial station.

Between stations the displacement is interpolated linearly in the axial position (outside the
stations it is extrapolated linearly from the two nearest, like a straight generatrix); in
angle it is a periodic cubic spline (:class:`~strainwave.kinematics.shapes.TableShape`).
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from ..errors import parameter_error
from ..params import WaveGeneratorParams
from .shapes import TableShape

__all__ = ["measured_w_at", "measured_shape", "measured_w0"]


def measured_w_at(wg: WaveGeneratorParams, position: float | None) -> np.ndarray:
    """w (mm) at every measured angle, interpolated to ``position`` (mm from the diaphragm)."""
    if position is None:
        raise parameter_error(
            "wave_generator", "measured_file", "measured data need a section position"
        )
    pos = np.asarray(wg.measured_positions, dtype=float)
    w = np.asarray(wg.measured_w, dtype=float)
    if pos.size == 1:
        return w[0]
    order = np.argsort(pos)
    pos, w = pos[order], w[order]
    i = int(np.clip(np.searchsorted(pos, position) - 1, 0, pos.size - 2))
    f = (position - pos[i]) / (pos[i + 1] - pos[i])
    return (1 - f) * w[i] + f * w[i + 1]


def measured_shape(wg: WaveGeneratorParams, waves: int, position: float | None) -> TableShape:
    """The normalised shape f = w / w(0) of the section at ``position``."""
    return TableShape(np.asarray(wg.measured_angles), measured_w_at(wg, position), waves)


def measured_w0(wg: WaveGeneratorParams, waves: int, position: float) -> float:
    """Major-axis displacement w(0) of the section at ``position`` (mm)."""
    w = measured_w_at(wg, position)
    ang = np.asarray(wg.measured_angles)
    period = 2 * np.pi / waves
    spline = CubicSpline(np.append(ang, ang[0] + period), np.append(w, w[0]), bc_type="periodic")
    w0 = float(spline(0.0))
    if w0 <= 0:
        raise parameter_error(
            "wave_generator",
            "measured_file",
            f"w(0) = {w0:.4f} mm at l = {position:.2f} mm: the major axis must bulge out",
        )
    return w0
