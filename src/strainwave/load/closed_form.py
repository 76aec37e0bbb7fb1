"""Closed forms beside the FE model: beams, ISO 6336 mesh stiffness, Hertz line contact.

Units: mm, N, MPa (N/mm^2); compliances per unit face width in mm^2/N (1 / (N/(mm*um)) =
1e-3 mm^2/N).

References (textbook formulas, restated in docs/load.md):

* Timoshenko beam: tip deflection of a cantilever, ``F L^3/(3 E I) + F L/(kappa G A)``,
  kappa = 5/6 for a rectangle (Timoshenko & Gere, *Mechanics of Materials*).
* ISO 6336-1:2019, 9.3 (method B): ``q' = 0.04723 + 0.15551/z_n1 + 0.25791/z_n2
  - 0.00635 x1 - 0.11654 x1/z_n1 - 0.00193 x2 - 0.24188 x2/z_n2 + 0.00529 x1^2
  + 0.00182 x2^2`` (mm*um/N), ``c'_th = 1/q'``, ``c' = c'_th C_M C_R C_B cos(beta)`` with
  C_M = 0.8, C_R = 1 (solid blanks), ``C_B = (1 + 0.5 (1.2 - h_fP/m))(1 - 0.02 (20 deg -
  alpha))``; for internal gears z_n2 = infinity.  Valid for steel pairs, x1 >= x2,
  -0.5 <= x1 + x2 <= 2.
* Weber / Banaschek tooth deflection (a variable-section Timoshenko beam on a rigid base:
  bending, shear with kappa = 5/6, axial compression) integrated over the real tooth
  thickness s(y).
* Hertz line contact (Johnson, *Contact Mechanics*, 4.2): half width
  ``a = sqrt(4 F' R / (pi E*))``, peak pressure ``p0 = 2 F' / (pi a)``, and Weber's approach
  of the two reference points at depths h1, h2 (the tooth centre lines):
  ``delta = sum_i 2 F' (1 - nu_i^2) / (pi E_i) (ln(2 h_i / a) - nu_i / (2 (1 - nu_i)))``.
"""

from __future__ import annotations

import math

import numpy as np

from ..conventions import FloatArray

__all__ = [
    "cantilever_compliance",
    "iso6336_single_stiffness",
    "weber_tooth_compliance",
    "hertz_half_width",
    "hertz_peak_pressure",
    "hertz_compliance",
    "effective_modulus",
]


def cantilever_compliance(
    length: float,
    height: float,
    youngs_modulus: float,
    poissons_ratio: float,
    plane_strain: bool = False,
    kappa: float = 5.0 / 6.0,
) -> float:
    """Tip deflection per unit tip force of a rectangular cantilever, unit width (mm^2/N).

    ``F L^3/(3 E I) + F L/(kappa G A)``, I = h^3/12, A = h; plane strain uses
    E' = E/(1 - nu^2) in bending.

    >>> round(cantilever_compliance(8.0, 1.0, 206000.0, 0.3) * 1e3, 4)
    10.0629
    """
    e = youngs_modulus / (1 - poissons_ratio**2) if plane_strain else youngs_modulus
    g = youngs_modulus / (2 * (1 + poissons_ratio))
    return length**3 / (3 * e * height**3 / 12) + length / (kappa * g * height)


def iso6336_single_stiffness(
    z1: float,
    z2: float,
    x1: float = 0.0,
    x2: float = 0.0,
    pressure_angle_deg: float = 20.0,
    dedendum_coefficient: float = 1.25,
    theoretical_correction: float = 0.8,
) -> dict[str, float]:
    """ISO 6336-1 single-pair mesh stiffness (N/(mm*um)) of a spur pair.

    ``z2 = inf`` (or negative: an internal gear) sets the 1/z_n2 terms to 0.

    Returns
    -------
    dict with ``q_prime`` (mm*um/N), ``c_th`` (= 1/q'), ``c_prime`` (c_th C_M C_R C_B).

    >>> round(iso6336_single_stiffness(1e9, 1e9)["c_prime"], 2)
    16.51
    """
    inv2 = 0.0 if (not math.isfinite(z2) or z2 <= 0) else 1.0 / z2
    inv1 = 1.0 / z1
    q = (
        0.04723
        + 0.15551 * inv1
        + 0.25791 * inv2
        - 0.00635 * x1
        - 0.11654 * x1 * inv1
        - 0.00193 * x2
        - 0.24188 * x2 * inv2
        + 0.00529 * x1**2
        + 0.00182 * x2**2
    )
    c_th = 1.0 / q
    cb = (1 + 0.5 * (1.2 - dedendum_coefficient)) * (1 - 0.02 * (20.0 - pressure_angle_deg))
    return {"q_prime": q, "c_th": c_th, "c_prime": c_th * theoretical_correction * cb}


def weber_tooth_compliance(
    heights: FloatArray,
    thickness: FloatArray,
    load_height: float,
    load_angle: float,
    load_offset: float,
    youngs_modulus: float,
    poissons_ratio: float,
    plane_strain: bool = True,
) -> float:
    """Deflection along the load per unit force and face width (mm^2/N) of a tooth as a
    variable-section Timoshenko beam on a rigid base (Weber / Banaschek without the
    foundation term).

    Parameters
    ----------
    heights : (n,) mm, positions along the tooth axis from the base, increasing.
    thickness : (n,) mm, the chordal thickness s(y) there.
    load_height : mm, height of the load's crossing with the tooth centre line.
    load_angle : rad, angle of the load to the tooth's transverse direction (0: a pure
        bending load, as at a flank whose normal is perpendicular to the axis).
    load_offset : mm, distance of the load point from the centre line (its axial component's
        moment arm), not used when the load passes through the centre line.
    """
    y = np.asarray(heights, dtype=float)
    s = np.asarray(thickness, dtype=float)
    keep = y <= load_height
    y, s = y[keep], s[keep]
    e = youngs_modulus / (1 - poissons_ratio**2) if plane_strain else youngs_modulus
    g = youngs_modulus / (2 * (1 + poissons_ratio))
    ct, sn = math.cos(load_angle), math.sin(load_angle)
    arm = load_height - y
    bend = ct**2 * 12.0 * arm**2 / (e * s**3)
    shear = ct**2 / ((5.0 / 6.0) * g * s)
    axial = sn**2 / (e * s)
    return float(np.trapezoid(bend + shear + axial, y))


def effective_modulus(e1: float, nu1: float, e2: float, nu2: float) -> float:
    """E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2), MPa."""
    return 1.0 / ((1 - nu1**2) / e1 + (1 - nu2**2) / e2)


def hertz_half_width(force_per_width: FloatArray, radius: FloatArray, e_star: float) -> FloatArray:
    """Half width a = sqrt(4 F' R / (pi E*)) of a line contact (mm)."""
    return np.sqrt(4.0 * np.asarray(force_per_width) * np.asarray(radius) / (math.pi * e_star))


def hertz_peak_pressure(force_per_width: FloatArray, half_width: FloatArray) -> FloatArray:
    """p0 = 2 F' / (pi a), MPa."""
    return 2.0 * np.asarray(force_per_width) / (math.pi * np.asarray(half_width))


def hertz_compliance(
    half_width: FloatArray,
    depth1: FloatArray,
    depth2: FloatArray,
    e1: float,
    nu1: float,
    e2: float,
    nu2: float,
) -> FloatArray:
    """Weber's approach of the two tooth centre lines per unit line load (mm^2/N), >= 0.

    ``sum_i 2 (1 - nu_i^2)/(pi E_i) (ln(2 h_i / a) - nu_i/(2 (1 - nu_i)))``
    """
    a = np.asarray(half_width, dtype=float)
    out = np.zeros(np.broadcast(a, depth1, depth2).shape)
    for h, e, nu in ((depth1, e1, nu1), (depth2, e2, nu2)):
        term = np.log(2.0 * np.asarray(h) / a) - nu / (2.0 * (1.0 - nu))
        out = out + 2.0 * (1 - nu**2) / (math.pi * e) * np.maximum(term, 0.0)
    return out
