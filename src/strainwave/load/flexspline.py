"""Flexspline stresses from its deformation and the torque, and the Goodman safety factor.

* Ring bending: the neutral curve's curvature change ``kappa(phi) - 1/r_m`` (from the curve
  frames, kappa = (dnu/dphi) / |dP/dphi|) times E and the distance ``y = rf1 - r_m`` from the
  neutral line to the tooth-root fibre: ``sigma_b(phi) = E y (kappa - 1/r_m)``, largest in
  tension at the major axis and in compression at the minor axis (for w = w0 cos 2phi,
  ``3 E y w0 / r_m^2`` both; tested).  Every section; the largest is reported.
* Tooth-root bending under load (``root_stress`` of the loaded pairs, MPa), pulsating,
  added to the major-axis ring stress (the loaded teeth sit near it; conservative).
* Torsional shear of the cup wall: ``tau = T / (2 pi r_w^2 t_w)``, steady.
* Goodman with a von Mises mean: ``sigma_a = (s_max - s_min)/2``,
  ``sigma_m = sqrt(max((s_max + s_min)/2, 0)^2 + 3 tau^2)``,
  ``n = 1 / (sigma_a / S_e + sigma_m / S_u)``; static ``n_y = S_y / sqrt(s_max^2 + 3 tau^2)``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["ring_bending", "flexspline_stresses"]


def ring_bending(
    curve: Any, youngs_modulus: float, fibre: float, waves: int
) -> tuple[float, float]:
    """(max, min) ring-bending stress (MPa) at distance ``fibre`` outside the neutral line."""
    phi = np.linspace(-math.pi / waves, math.pi / waves, 2001)
    fr = curve.frame(phi)
    speed = np.hypot(fr.d_point[:, 0], fr.d_point[:, 1])
    kappa = fr.d_normal_angle / speed
    s = youngs_modulus * fibre * (kappa - 1.0 / curve.neutral_radius)
    return float(s.max()), float(s.min())


def flexspline_stresses(
    result: Any,
    material: Any,
    torque: float,
    root_stress: float,
    wall_mid_radius: float,
    wall_thickness: float,
) -> dict[str, float]:
    """FS stresses (MPa) and safety factors at output torque ``torque`` (N*mm)."""
    g = result.geometry
    fibre = g.rf1 - g.neutral_radius
    pairs = [ring_bending(c, material.youngs_modulus, fibre, g.wave_count) for c in result.curves]
    s_major = max(p[0] for p in pairs)
    s_minor = min(p[1] for p in pairs)
    tau = torque / (2 * math.pi * wall_mid_radius**2 * wall_thickness)
    s_max = s_major + root_stress
    s_min = s_minor
    s_a = (s_max - s_min) / 2
    s_m = math.sqrt(max((s_max + s_min) / 2, 0.0) ** 2 + 3 * tau**2)
    n_f = 1.0 / (s_a / material.fatigue_strength + s_m / material.tensile_strength)
    n_y = material.yield_strength / math.sqrt(s_max**2 + 3 * tau**2)
    return {
        "bending_major_axis_MPa": s_major,
        "bending_minor_axis_MPa": s_minor,
        "root_bending_MPa": root_stress,
        "torsional_shear_MPa": tau,
        "max_stress_MPa": s_max,
        "alternating_MPa": s_a,
        "mean_equivalent_MPa": s_m,
        "fatigue_safety_factor": n_f,
        "yield_safety_factor": n_y,
    }
