"""Section clearance of the non-involute solids (S tooth, DCTA) against an independent answer.

In section N (5 of 5) of ``s-tooth-100-102`` and ``dcta-100-102`` the FS tip touches the CS
flank at the top of its swept boundary at the major axis (tooth 0), a corner of the CS flank
(the path of the FS tip corner, tangent to the circle there, meets the radial continuation to
the root circle), and the neighbouring teeth 1 and -1 pass it a few um away.  The independent
answer is a brute-force dense evaluation of the exact FS flank placed at the tooth's material
angle and of the design's CS profile, a direct distance minimisation that uses neither the
backlash kernel, nor the CAD splines, nor :func:`strainwave.cad.checks.design_distance`.

Before the fix the solids' CS flank was interpolated through points at equally spaced radii,
which cannot turn at that corner: the solids left 0.99 um (S tooth) / 0.89 um (DCTA) at the
major axis where the design touches, 7.41 instead of 5.85 um next to it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("build123d")
pytest.importorskip("manifold3d")
pytest.importorskip("trimesh")

from brute_distance import flank_distance
from strainwave.cad import checks, solids
from strainwave.cad.run_checks import CLEARANCE_AGREEMENT, clearance_check
from strainwave.design import fs_flanks
from strainwave.kinematics.motion import tooth_to_cs

pytestmark = [pytest.mark.cad, pytest.mark.slow]  # CAD solids: CI runs them

PRESETS = ["s-tooth-100-102", "dcta-100-102"]
TEETH = [-1, 0, 1]
#: um: solids' section distance vs the independent answer (B-spline flanks through 65 points
#: and the OCC section curves; measured <= 0.05 um at these teeth, before the fix 0.99-1.56)
SOLID_TOL_UM = 0.2
#: um: the check's reference (dense polylines) vs the independent answer (measured 0.0005)
REFERENCE_TOL_UM = 0.01


def _independent_distance(result, section: int, tooth: int, side: int) -> float:
    """mm: min over FS flank points of the distance to the CS flank ``eta(R)`` of space
    ``tooth``, by brute force: 4001 FS points (uniform in the flank parameter, the tip corner
    included) against CS points at 0.5 um radius steps within 20 um of each FS point's radius,
    then 401 FS points and CS points at 1 nm steps around the best pair."""
    geom = result.geometry
    g = solids.fs_geometries(result)[section - 1]
    prof = result.sections[section - 1].profile
    curve = result.curves[section - 1]
    fl = fs_flanks(g, g.rf1)[side]
    phi = 2 * math.pi * tooth / geom.z1  # WG at 0: tooth i sits in CS space i
    space = 2 * math.pi * tooth / geom.z2
    frame = curve.frame(np.array([phi]))

    def fs_points(t):
        p = tooth_to_cs(frame, np.zeros(1), fl.points(t))[0]
        r = np.hypot(p[:, 0], p[:, 1])
        a = np.arctan2(p[:, 0], p[:, 1]) - space
        return r, a

    return flank_distance(fs_points, fl.t_min, fl.t_max, prof, side)


@pytest.fixture(scope="module", params=PRESETS)
def model(request, preset_result):
    r = preset_result(request.param)
    cs = solids.build_circular_spline(r, "spatial", teeth=11).shape
    fs = solids.build_flexspline(r, teeth=11).shape
    return request.param, r, fs, cs


def test_last_section_distance_matches_the_independent_answer(model):
    """Teeth -1, 0, 1 of section N, both flanks: the solids' exact section distance and
    the check's reference within the stated tolerances of the brute-force answer, which is 0 at
    the major axis (the design touches) and 5.85 um (S tooth) / 6.38 um (DCTA) next to it."""
    name, r, fs, cs = model
    k = len(r.sections)  # section N (5 of 5), the diaphragm's far end
    sc = checks.section_clearance(r, fs, cs, k, TEETH)
    for side in (1, -1):
        exact = [_independent_distance(r, k, tooth, side) for tooth in TEETH]
        for n, tooth in enumerate(TEETH):
            solid = sc.clearance[side][n]
            assert abs(solid - exact[n]) * 1e3 <= SOLID_TOL_UM, (name, tooth, side, solid, exact)
        ref = checks.design_distance(r, k, TEETH, side)
        for n, tooth in enumerate(TEETH):
            assert abs(ref[n] - exact[n]) * 1e3 <= REFERENCE_TOL_UM, (name, tooth, side)
        # the contact at the major axis; the tooth on the side's entry (tooth -side) passes the
        # CS corner a few um away
        assert sc.clearance[side][1] * 1e3 <= SOLID_TOL_UM
        assert 5.0 < sc.clearance[side][TEETH.index(-side)] * 1e3 < 7.0


def test_clearance_check_passes_with_the_half_micron_bound(model):
    """The check itself (sections 1, middle, N; 11 teeth; both flanks) within its 0.5 um
    bound, against the exact distance of the design's curves."""
    name, r, _, _ = model
    c = clearance_check(r)
    # measured 0.187 um (S tooth: the 0.1 rad kink of the section-1 flank at 25.516 mm, where
    # the radial straight FS flank's conjugate begins) and 0.073 um (DCTA); before: 0.99 / 0.89
    assert c["ok"] and c["max_difference_mm"] <= CLEARANCE_AGREEMENT, (name, c)
    assert c["compared"] == 66
    assert c["reference"] == "design_distance"
