"""The deformed neutral curve of one transverse section, and what a section reports of it."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..conventions import FloatArray
from ..params import DesignParams, Kinematics, WaveGeneratorShape
from ..tolerances import DEFAULT_TOLERANCES, Tolerances
from .cams import EllipticalCamCurve, TwoDiscShape
from .coning import section_displacements
from .measured import measured_shape, measured_w0
from .neutral_curve import ExactCurve, FirstOrderCurve, NeutralCurve
from .shapes import ShapeFunction, make_shape

__all__ = ["section_curve", "neutral_curve_report", "section_deformations", "wg_angle_grid"]


def section_curve(
    params: DesignParams,
    w0: float,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
    position: float | None = None,
) -> NeutralCurve:
    """The deformed neutral curve of a section with major-axis displacement ``w0``.

    ``position`` (mm from the diaphragm) is needed only for measured wave-generator data.
    """
    geom = params.gear.geometry
    wg = params.wave_generator
    shape: ShapeFunction
    if wg.shape is WaveGeneratorShape.ELLIPTICAL_CAM:
        delta = wg.bearing_thickness + (geom.rf1 - geom.neutral_radius)
        return EllipticalCamCurve(
            geom.neutral_radius, w0, delta, tolerances.exact_kinematics_samples
        )
    if wg.shape is WaveGeneratorShape.TWO_DISC:
        shape = TwoDiscShape(w0, geom.neutral_radius, wg.wrap_angle)
    elif wg.shape is WaveGeneratorShape.MEASURED:
        shape = measured_shape(wg, geom.wave_count, position)
    else:
        shape = make_shape(wg, geom.wave_count)
    if params.analysis.kinematics is Kinematics.EXACT:
        return ExactCurve(
            shape,
            w0,
            geom.neutral_radius,
            tolerances.exact_kinematics_samples,
            tolerances.newton_polish_steps,
        )
    return FirstOrderCurve(shape, w0, geom.neutral_radius)


def neutral_curve_report(
    curve: NeutralCurve, wmin: float, wmax: float, waves: int
) -> dict[str, Any]:
    """What a wave-generator model reports of a section (mm, rad): the extreme radial
    displacements, the inextensibility error (relative length excess of the deformed neutral
    line over 2 pi r_m) and the tooth-axis rotation mu(phi) = nu - psi on a 5 deg grid."""
    phi = np.radians(np.arange(-180.0 / waves, 180.0 / waves + 1e-9, 5.0))
    fr = curve.frame(phi)
    mu = fr.normal_angle - fr.polar_angle
    dense = curve.frame(np.linspace(-math.pi / waves, math.pi / waves, 3601))
    mu_d = dense.normal_angle - dense.polar_angle
    return {
        "max_displacement": wmax,
        "min_displacement": wmin,
        "inextensibility_error": curve.length_error(),
        "mu_max": float(np.max(np.abs(mu_d))),
        "mu_phi": phi,
        "mu": mu,
    }


def section_deformations(params: DesignParams) -> tuple[list[float], list[float]]:
    """Axial positions l_k (mm from the diaphragm, open end first) and major-axis displacements
    w0_k (mm) of the sections: the coning law, or the measured stations."""
    cup, wg = params.cup, params.wave_generator
    positions = cup.axial_positions()
    if wg.shape is WaveGeneratorShape.MEASURED:
        return positions, [measured_w0(wg, params.gear.wave_count, p) for p in positions]
    w0_ref = wg.deformation_coefficient * params.gear.module
    return positions, section_displacements(cup, w0_ref)


def wg_angle_grid(waves: int, step: float) -> tuple[FloatArray, float]:
    """The material-angle grid of the backlash maps over one half-wave ``[-pi/waves, pi/waves)``
    with a step close to ``step`` that divides the half-wave exactly; returns (phi, step)."""
    half = math.pi / waves
    n_phi = int(round(2 * half / step))
    phi: FloatArray = np.asarray(-half + np.arange(n_phi) * (2 * half / n_phi), dtype=np.float64)
    return phi, 2 * half / n_phi
