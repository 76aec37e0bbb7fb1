"""Backlash against a conjugate CS at the corner of its flank.

The kernel's gap ``(eta - zeta) nf`` is the distance to the CS flank's tangent at the flank
sample's own radius.  At the top of the swept boundary the CS flank turns by about a right angle
(the path of the FS tip corner meets the radial continuation to the root circle); the FS tip of
the tooth beside the major axis passes just below that corner, closer to the corner point than
to the flank at its own radius.  The kernel now takes the smaller of the two.  Checked against a
brute-force distance that knows nothing of the kernel: 4001 + 401 points on the FS flank against
the CS flank ``eta(R)`` at 0.5 um, then 1 nm radius steps.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from brute_distance import flank_distance
from strainwave.analysis import backlash as bl
from strainwave.conjugate.section import flank_sampling
from strainwave.conjugate.swept import ConjugateProfile
from strainwave.io.results import _profile_back, _profile_nodes
from strainwave.kinematics.motion import tooth_to_cs


def _brute_distance(result, section: int, tooth: int, side: int) -> float:
    """mm: the smallest distance of the FS flank (root to tip) of ``tooth`` at WG angle 0 to
    the CS flank of its space, FS points within the CS radii only (the flank clearance)."""
    geom = result.geometry
    prof = result.sections[section - 1].profile
    curve = result.curves[section - 1]
    fl = flank_sampling(result.params).full[side]
    phi = 2 * math.pi * tooth / geom.z1  # WG at 0: tooth i sits in CS space i
    space = 2 * math.pi * tooth / geom.z2
    frame = curve.frame(np.array([phi]))

    def fs_points(t):
        p = tooth_to_cs(frame, np.zeros(1), fl.points(t))[0]
        return np.hypot(p[:, 0], p[:, 1]), np.arctan2(p[:, 0], p[:, 1]) - space

    return flank_distance(fs_points, fl.t_min, fl.t_max, prof, side, within_cs_radii=True)


def _kernel(result, section: int, tooth: int, side: int) -> float:
    geom = result.geometry
    samp = flank_sampling(result.params)
    phi = np.array([2 * math.pi * tooth / geom.z1])
    prof = result.sections[section - 1].profile
    curve = result.curves[section - 1]
    j = bl.backlash_curves(curve, samp.full[side], phi, geom.z1, geom.z2, [prof], samp.n_backlash)
    return float(j[0, 0])


@pytest.mark.parametrize(
    "name, tooth, side, lo, hi",
    [
        ("s-tooth-100-102", -1, 1, 5.8e-3, 5.9e-3),
        ("s-tooth-100-102", 1, -1, 5.8e-3, 5.9e-3),
        ("dcta-100-102", -1, 1, 6.3e-3, 6.4e-3),
    ],
)
def test_the_tooth_beside_the_major_axis_gets_the_distance_to_the_corner(
    name, tooth, side, lo, hi, preset_result, monkeypatch
):
    r = preset_result(name)
    want = _brute_distance(r, 5, tooth, side)
    got = _kernel(r, 5, tooth, side)
    assert lo < want < hi  # mm: the figure the solids give as well (docs/cad.md)
    assert abs(got - want) < 1e-5, f"kernel {got * 1e3:.4f} um, brute force {want * 1e3:.4f} um"
    # the tangent-line gap alone: 1.8 um more (what the kernel gave before)
    monkeypatch.setattr(bl, "_corner_gap", lambda *a: None)
    assert _kernel(r, 5, tooth, side) - want > 1.5e-3


@pytest.mark.parametrize("name", ["s-tooth-100-102", "dcta-100-102"])
def test_the_corner_is_the_start_of_the_flat_tail_and_survives_results_json(name, preset_result):
    from strainwave.conjugate.swept import CORNER_TOL

    r = preset_result(name)
    for s in r.sections:
        prof = s.profile
        for side, eta in ((1, prof.eta_right), (-1, prof.eta_left)):
            rc, ec = prof.corner(side)
            k = int(np.searchsorted(prof.radii, rc))
            assert prof.radii[k] == rc and eta[k] == ec
            off = np.abs(eta - eta[-1]) * prof.radii
            assert np.all(off[k:] <= CORNER_TOL) and off[k - 1] > CORNER_TOL
            assert prof.tip_radius < rc < prof.root_radius
        back = _profile_back(
            {
                **_profile_nodes(prof),
                "tip_radius_mm": prof.tip_radius,
                "root_radius_mm": prof.root_radius,
            },
            r.geometry,
        )
        assert back.corner(1)[0] == pytest.approx(prof.corner(1)[0], abs=1e-12)  # 15 digits
        assert back.corner(1)[1] == pytest.approx(prof.corner(1)[1], abs=1e-15)


def test_no_flat_tail_no_corner():
    radii = np.linspace(10.0, 11.0, 11)
    eta = 0.1 + 0.01 * (radii - 10.0)
    p = ConjugateProfile(radii, eta, eta, 10.0, 11.0, 10.5, math.radians(20))
    assert p.corner(1) is None and p.corner(-1) is None
    flat = eta.copy()
    flat[7:] = flat[7]
    p = ConjugateProfile(radii, flat, eta, 10.0, 11.0, 10.5, math.radians(20))
    assert p.corner(1) == (radii[7], flat[7]) and p.corner(-1) is None


def test_a_far_row_is_left_alone():
    """The corner distance replaces a row minimum only where it is smaller; a row whose samples
    lie radially further from the corner than its minimum is not even evaluated."""
    r = np.array([[10.0, 10.2, 10.4], [10.97, 10.98, 10.99], [10.97, 10.98, 10.99]])
    zeta = np.zeros_like(r)
    inside = np.ones_like(r, dtype=bool)
    t = np.array([0.0, 0.5, 1.0])
    best = np.array([0.04, 0.04, 0.005])
    bl._corner_gap(best, r, zeta, inside, t, (11.0, 0.0), True)
    # row 0: 0.6 mm below the corner: untouched; row 1: 0.01 mm from the corner, lowered to it;
    # row 2: its minimum is already smaller
    assert best[0] == 0.04 and best[1] == pytest.approx(0.01, abs=1e-12) and best[2] == 0.005
    big = np.array([0.04, bl.CORNER_CAP * 1.01, 0.005])
    bl._corner_gap(big, r, zeta, inside, t, (11.0, 0.0), True)
    assert big[1] == bl.CORNER_CAP * 1.01  # far out of mesh: the tangent-line gap stays
