"""Record full-precision figures of every preset (run on the tree before a refactor)."""

import json
import math
import sys

import numpy as np

from strainwave import design, load_preset
from strainwave.io.config import preset_names


def fl(fa):
    b = np.where(np.isfinite(fa.backlash), fa.backlash, 0.0)
    return {
        "min_backlash": fa.min_backlash if math.isfinite(fa.min_backlash) else None,
        "min_backlash_phi": fa.min_backlash_phi if math.isfinite(fa.min_backlash_phi) else None,
        "mesh_intervals": [list(i) for i in fa.mesh_intervals],
        "interference_intervals": [list(i) for i in fa.interference_intervals],
        "backlash_finite_sum": float(b.sum()),
        "backlash_finite_count": int(np.isfinite(fa.backlash).sum()),
    }


def raw(r):
    out = {
        "meshing_zone": r.meshing_zone,
        "meshing_zone_left": r.meshing_zone_left,
        "engaged_pairs_spatial": r.engaged_pairs_spatial,
        "engaged_pairs_planar": r.engaged_pairs_planar,
        "planar": {
            "reference_section": r.planar.reference_section,
            "x2": r.planar.x2,
            "space_width": r.planar.space_width,
        },
        "sections": [],
    }
    for s in r.sections:
        out["sections"].append(
            {
                "index": s.index,
                "axial_position": s.axial_position,
                "w0": s.w0,
                "theta2_right": s.profile.theta2_right,
                "theta2_left": s.profile.theta2_left,
                "tip_radius": s.profile.tip_radius,
                "root_radius": s.profile.root_radius,
                "space_width": s.space_width,
                "x2": s.x2,
                "fit_max": {str(k): v.max_deviation for k, v in s.fit.items()},
                "fit_rms": {str(k): v.rms_deviation for k, v in s.fit.items()},
                "conjugate_interval": {
                    str(k): (list(v) if v else None) for k, v in s.conjugate_interval.items()
                },
                "flanks": {str(k): fl(v) for k, v in s.flanks.items()},
                "planar_flanks": {str(k): fl(v) for k, v in s.planar_flanks.items()},
                "radial_clearance": s.radial_clearance,
                "engaged_pairs": s.engaged_pairs,
                "envelope_points": {str(k): int(v.t.size) for k, v in s.envelope.items()},
            }
        )
    return out


names = sys.argv[1:] or preset_names()
data = {n: raw(design(load_preset(n))) for n in names}
json.dump(data, sys.stdout, indent=1, sort_keys=True)
