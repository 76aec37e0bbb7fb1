"""results.json: the design result as plain JSON (degrees, mm, um; ``null`` for "none").

The layout is fixed by ``schema/results.schema.json`` (JSON Schema draft 2020-12), which the
tests check every output against.  Angles are the material angle phi of THEORY 1.7 in degrees.
"""

from __future__ import annotations

import json
import math
from importlib import resources
from typing import Any

from .. import __version__
from ..design import DesignResult, FlankAnalysis, SectionResult

__all__ = ["result_to_dict", "dumps_result", "results_schema", "SCHEMA_VERSION"]

SCHEMA_VERSION = 1


def _deg(x: float) -> float:
    return round(math.degrees(x), 6)


def _um(x: float) -> float | None:
    return round(x * 1e3, 4) + 0.0 if math.isfinite(x) else None


def _iv(iv: tuple[float, float] | None) -> list[float] | None:
    return None if iv is None else [_deg(iv[0]), _deg(iv[1])]


def _flank(fa: FlankAnalysis) -> dict[str, Any]:
    return {
        "mesh_interval_deg": _iv(fa.mesh_interval),
        "mesh_intervals_deg": [_iv(i) for i in fa.mesh_intervals],
        "interference_intervals_deg": [_iv(i) for i in fa.interference_intervals],
        "min_backlash_um": _um(fa.min_backlash),
        "min_backlash_phi_deg": _deg(fa.min_backlash_phi)
        if math.isfinite(fa.min_backlash_phi)
        else None,
    }


def _neutral(nc: dict[str, Any]) -> dict[str, Any]:
    if not nc:
        return {}
    return {
        "max_displacement_mm": round(nc["max_displacement"], 9),
        "min_displacement_mm": round(nc["min_displacement"], 9),
        "inextensibility_error": float(f"{nc['inextensibility_error']:.3e}"),
        "mu_max_deg": _deg(nc["mu_max"]),
        "mu_deg": [[_deg(a), _deg(b)] for a, b in zip(nc["mu_phi"], nc["mu"], strict=True)],
    }


def _section(s: SectionResult) -> dict[str, Any]:
    right = _flank(s.flanks[1])
    return {
        "index": s.index,
        "axial_position_mm": round(s.axial_position, 6),
        "w0_mm": round(s.w0, 6),
        "theta2_deg": _deg(s.profile.theta2_right),
        "theta2_left_deg": _deg(s.profile.theta2_left),
        "space_width_mm": round(s.space_width, 6),
        "x2": round(s.x2, 6),
        "tip_radius_mm": round(s.profile.tip_radius, 6),
        "root_radius_mm": round(s.profile.root_radius, 6),
        "fit_max_deviation_um": _um(s.fit_max_deviation),
        "fit_rms_deviation_um": _um(max(f.rms_deviation for f in s.fit.values())),
        "conjugate_interval_deg": _iv(s.conjugate_interval[1]),
        "conjugate_interval_left_deg": _iv(s.conjugate_interval[-1]),
        **right,
        "left_flank": _flank(s.flanks[-1]),
        "engaged_pairs": s.engaged_pairs,
        "radial_clearance_mm": {k: round(v, 6) for k, v in s.radial_clearance.items()},
        "neutral_curve": _neutral(s.neutral_curve),
        "envelope": {
            "points": int(s.envelope[1].t.size),
            "residual": s.envelope[1].residual,
            "iterations": s.envelope[1].iterations,
            "success": s.envelope[1].success and s.envelope[-1].success,
        },
    }


def result_to_dict(r: DesignResult) -> dict[str, Any]:
    """The JSON-ready dictionary of a design result."""
    p, g = r.params, r.geometry
    return {
        "schema_version": SCHEMA_VERSION,
        "strainwave_version": __version__,
        "name": p.name,
        "notes": list(p.notes),
        "conventions": {
            "angles": "phi: material angle of the FS tooth from the WG major axis, deg",
            "backlash": "signed normal clearance FS flank -> CS flank, um; < 0 is interference",
            "flank": "section fields are the right flank (x > 0 side); left_flank mirrors",
            "x2": "standard convention e2 = m (pi/2 + 2 x2 tan a0)",
        },
        "inputs": {
            "kinematics": p.analysis.kinematics.value,
            "fit_method": p.analysis.fit_method.value,
            "wave_generator": p.wave_generator.shape.value,
            "deformation_coefficient": p.wave_generator.deformation_coefficient,
            "coning": p.cup.coning.value,
            "cup_length_mm": p.cup.cup_length,
            "face_width_mm": p.cup.face_width,
            "section_count": p.cup.section_count,
            "backlash_threshold_um": round(p.analysis.backlash_threshold * 1e3, 6),
            "backlash_step_deg": _deg(p.analysis.backlash_step),
        },
        "flexspline": {
            "tooth_count": g.z1,
            "module_mm": g.module,
            "pressure_angle_deg": _deg(g.pressure_angle),
            "profile_shift": g.x1,
            "pitch_radius_mm": g.r1,
            "base_radius_mm": round(g.rb1, 6),
            "tip_radius_mm": g.ra1,
            "root_radius_mm": round(g.rf1, 6),
            "neutral_radius_mm": g.neutral_radius,
            "form_radius_mm": round(g.form_radius, 6),
            "tooth_thickness_mm": round(g.s1, 6),
            "theta1_deg": _deg(g.theta1),
        },
        "circular_spline": {
            "tooth_count": g.z2,
            "pitch_radius_mm": g.r2,
            "base_radius_mm": round(g.rb2, 6),
        },
        "sections": [_section(s) for s in r.sections],
        "planar": {
            "reference_section": r.planar.reference_section,
            "theta2_deg": _deg(r.planar.profile.theta2_right),
            "space_width_mm": round(r.planar.space_width, 6),
            "x2": round(r.planar.x2, 6),
            "tip_radius_mm": round(r.planar.profile.tip_radius, 6),
            "root_radius_mm": round(r.planar.profile.root_radius, 6),
            "sections": [
                {
                    "index": s.index,
                    **_flank(s.planar_flanks[1]),
                    "left_flank": _flank(s.planar_flanks[-1]),
                }
                for s in r.sections
            ],
        },
        "meshing_zone_deg": {k: _deg(v) for k, v in r.meshing_zone.items()},
        "meshing_zone_left_deg": {k: _deg(v) for k, v in r.meshing_zone_left.items()},
        "engaged_pairs": {"spatial": r.engaged_pairs_spatial, "planar": r.engaged_pairs_planar},
    }


def dumps_result(r: DesignResult) -> str:
    """results.json text (sorted keys are not used: the order above is the reading order)."""
    return json.dumps(result_to_dict(r), indent=2, allow_nan=False) + "\n"


def results_schema() -> dict[str, Any]:
    """The JSON Schema of results.json."""
    text = (resources.files("strainwave") / "schema" / "results.schema.json").read_text("utf-8")
    return json.loads(text)
