"""Section clearance of the involute ``robot-ratio50`` solids against an independent answer.

In section N (9 of 9) the teeth leaving mesh stand far off their CS flank (133 um at tooth -5,
right flank).  The FS flank of such a tooth crosses the CS tip circle and continues below it,
towards the CS tip corner; the design engine's backlash ``j`` (the normal distance to the CS
involute of the FS flank points within the CS radii, ``ra2 <= R <= rf2``) leaves that part out
and says 135.190 um, while the FS flank below the tip circle comes 133.079 um from the CS tip
corner.  The independent answer is a brute-force evaluation of the exact FS flank and tip land
placed at the tooth's material angle and of the exact CS involute, tip arc and root arc (dense
points, then a bounded two-parameter minimisation from the closest pair of every piece pair):
it uses neither the backlash kernel, nor the CAD splines, nor
:func:`strainwave.cad.checks.design_distance`.

Before the fix the check compared the solids of an involute CS with ``max(j, 0)``: 2.111 um
off at that tooth (bound 0.5 um, FAIL), where the solids were right.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("build123d")
pytest.importorskip("manifold3d")
pytest.importorskip("trimesh")

from scipy.optimize import minimize
from scipy.spatial import cKDTree

from strainwave.cad import checks, solids
from strainwave.cad.run_checks import CLEARANCE_AGREEMENT, clearance_check
from strainwave.design import fs_flanks
from strainwave.kinematics.motion import tooth_to_cs

pytestmark = [pytest.mark.cad, pytest.mark.slow]  # CAD solids: CI runs them

PRESET = "robot-ratio50"
SECTION = 9
#: (tooth, side): the worst flank before the fix (and its mirror image), the tooth at the major
#: axis and the touching one (3, right flank)
FLANKS = [(-5, 1), (5, -1), (0, 1), (3, 1)]
#: um: solids' section distance vs the independent answer (measured <= 0.001 um here)
SOLID_TOL_UM = 0.05
#: um: the check's reference (dense polylines) vs the independent answer (measured < 1e-4)
REFERENCE_TOL_UM = 0.01


def _independent_distance(result, section: int, tooth: int, side: int) -> float:
    """mm: the smallest distance between the FS tooth boundary on ``side`` (flank from the
    root radius to the tip, then the tip land to the tooth axis) and the CS space boundary of
    space ``tooth`` on that side (tip arc from the middle of the CS tooth, involute flank from
    the tip to the root circle, root arc to the space axis), WG at 0 (tooth i in space i).
    Each piece is sampled densely (20001 points on the flanks, 2001 on the arcs); for every
    pair of pieces the closest sample pair starts a bounded minimisation of the squared
    distance over both curve parameters."""
    geom = result.geometry
    g = solids.fs_geometries(result)[section - 1]
    prof = result.sections[section - 1].profile
    fl = fs_flanks(g, g.rf1)[side]
    frame = result.curves[section - 1].frame(np.array([2 * math.pi * tooth / geom.z1]))
    space = 2 * math.pi * tooth / geom.z2
    c, s = math.cos(space), math.sin(space)

    def in_space(local):  # CS frame, turned back so that the axis of space ``tooth`` is +y
        p = tooth_to_cs(frame, np.zeros(1), local)[0]
        return np.stack([p[:, 0] * c - p[:, 1] * s, p[:, 0] * s + p[:, 1] * c], -1)

    def polar(radius, angle):  # angle from the +y axis, positive towards +x
        return np.stack([radius * np.sin(angle), radius * np.cos(angle)], -1)

    def fs_flank(t):
        return in_space(fl.points(t))

    def fs_land(u):
        return in_space(
            np.stack([side * g.ra1 * np.sin(u), g.ra1 * np.cos(u) - g.neutral_radius], -1)
        )

    ra, rf = prof.tip_radius, prof.root_radius

    def cs_flank(radius):
        return polar(radius, side * prof.half_angle(radius, side))

    def cs_tip(u):
        return polar(np.full(u.shape, ra), side * u)

    def cs_root(u):
        return polar(np.full(u.shape, rf), side * u)

    tip_end = float(fl.polar(np.array(fl.t_max))[1])
    eta_a = float(prof.half_angle(np.array([ra]), side)[0])
    eta_f = float(prof.half_angle(np.array([rf]), side)[0])
    fs_pieces = [(fs_flank, fl.t_min, fl.t_max, 20001), (fs_land, 0.0, tip_end, 2001)]
    cs_pieces = [
        (cs_tip, eta_a, math.pi / geom.z2, 2001),
        (cs_flank, ra, rf, 20001),
        (cs_root, 0.0, eta_f, 2001),
    ]
    best = math.inf
    for f, f0, f1, nf in fs_pieces:
        u = np.linspace(f0, f1, nf)
        p = f(u)
        for q_of, q0, q1, nq in cs_pieces:
            w = np.linspace(q0, q1, nq)
            d, j = cKDTree(q_of(w)).query(p)
            k = int(np.argmin(d))
            best = min(best, float(d[k]))

            def sq(x, f=f, f0=f0, f1=f1, q_of=q_of, q0=q0, q1=q1):
                a = f(np.array([f0 + x[0] * (f1 - f0)]))[0]
                b = q_of(np.array([q0 + x[1] * (q1 - q0)]))[0]
                return float(np.sum((a - b) ** 2))

            x0 = [(u[k] - f0) / (f1 - f0), (w[j[k]] - q0) / (q1 - q0)]
            res = minimize(
                sq, x0, method="L-BFGS-B", bounds=[(0.0, 1.0)] * 2, options={"ftol": 1e-30}
            )
            best = min(best, math.sqrt(max(float(res.fun), 0.0)))
    return best


@pytest.fixture(scope="module")
def robot(preset_result):
    r = preset_result(PRESET)
    cs = solids.build_circular_spline(r, "spatial", teeth=11).shape
    fs = solids.build_flexspline(r, teeth=11).shape
    return r, fs, cs


def test_leaving_tooth_distance_matches_the_independent_answer(robot):
    """Section 9, the flanks of :data:`FLANKS`: the solids' exact section distance and the
    check's reference within the stated tolerances of the brute-force answer (133.079 um at
    tooth -5, right flank, and its mirror image), while the engine's backlash there is 2.1 um
    larger (the FS flank below the CS tip circle, which it leaves out, is the closest)."""
    r, fs, cs = robot
    for tooth, side in FLANKS:
        exact = _independent_distance(r, SECTION, tooth, side)
        sc = checks.section_clearance(r, fs, cs, SECTION, [tooth])
        solid = float(sc.clearance[side][0])
        assert abs(solid - exact) * 1e3 <= SOLID_TOL_UM, (tooth, side, solid, exact)
        ref = float(checks.design_distance(r, SECTION, [tooth], side, samples=2001)[0])
        assert abs(ref - exact) * 1e3 <= REFERENCE_TOL_UM, (tooth, side, ref, exact)
        if abs(tooth) == 5:
            assert 133.0 < exact * 1e3 < 133.2
            core = float(checks.core_backlash(r, SECTION, sc.phi, side)[0])
            assert 2.0 < (core - exact) * 1e3 < 2.2, (tooth, side, core, exact)
        if tooth == 3:  # the touching tooth
            assert exact * 1e3 <= SOLID_TOL_UM


def test_clearance_check_passes_against_the_exact_distance(robot):
    """The check itself (sections 1, 5, 9; 11 teeth; both flanks) within its 0.5 um bound
    against the exact distance of the design's curves, whose value at the worst flank before
    the fix is the independent answer; the engine's 2.11 um is reported beside it."""
    r, _, _ = robot
    c = clearance_check(r)
    # measured 0.000 um (before: 2.111 um against max(j, 0), FAIL)
    assert c["ok"] and c["max_difference_mm"] <= CLEARANCE_AGREEMENT, c["max_difference_mm"]
    assert c["compared"] == 66
    assert c["reference"] == "design_distance"
    assert 2.0 < c["core_backlash_vs_design_distance_mm"] * 1e3 < 2.2
    row = c["per_section"][str(SECTION)]["1"]
    n = c["teeth"].index(-5)
    exact = _independent_distance(r, SECTION, -5, 1)
    assert abs(row["design_distance_mm"][n] - exact) * 1e3 <= REFERENCE_TOL_UM
    assert abs(row["clearance_mm"][n] - exact) * 1e3 <= SOLID_TOL_UM
