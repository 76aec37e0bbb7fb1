"""The seed paper's worked example (recomputed independently) and the planar comparison."""

import math

import numpy as np
import pytest

from strainwave import design, load_preset

DEG = math.degrees
PAPER_L80 = {1: (1.0786, 1.9013), 5: (1.0659, 1.8790), 9: (1.0551, 1.8600)}


@pytest.mark.parametrize("sec", [1, 5, 9])
def test_seed_l80_theta2_and_space_width(seed80, sec):
    th, e2 = PAPER_L80[sec]
    s = seed80.section(sec)
    assert DEG(s.theta2) == pytest.approx(th, abs=0.0007)
    assert s.space_width == pytest.approx(e2, abs=1.5e-3)


def test_seed_l80_matches_independent_recomputation(seed80):
    # the paper's worked example recomputed independently: 1.0786 / 1.0660 / 1.0546 deg
    for sec, th in ((1, 1.0786), (5, 1.0660), (9, 1.0546)):
        assert DEG(seed80.section(sec).theta2) == pytest.approx(th, abs=0.0001)


def test_seed_l50_section1(seed50):
    s = seed50.section(1)
    assert DEG(s.theta2) == pytest.approx(1.0873, abs=0.0007)
    assert s.space_width == pytest.approx(1.9167, abs=1.5e-3)


@pytest.mark.parametrize("name", ["seed80", "seed50"])
def test_theta2_decreases_towards_diaphragm(name, request):
    r = request.getfixturevalue(name)
    th = [s.theta2 for s in r.sections]
    assert all(b < a for a, b in zip(th, th[1:], strict=False))
    assert r.sections[0].axial_position == r.params.cup.cup_length


@pytest.mark.parametrize("sec", [1, 5, 9])
def test_x2_standard_convention(seed80, sec):
    """x2 in the standard convention e2 = m (pi/2 + 2 x2 tan alpha), evaluated on the paper's
    own space width (m = 0.5 mm, alpha = 20 deg): section 5 gives 3.0047, not the paper's
    garbled 2.6676.  The tolerance carries the 0.0007 deg theta2 agreement: 2 r2 * 0.0007 deg
    / (2 m tan alpha) = 0.0034."""
    e2 = PAPER_L80[sec][1]
    x2_paper = (e2 / 0.5 - math.pi / 2) / (2 * math.tan(math.radians(20.0)))
    assert seed80.section(sec).x2 == pytest.approx(x2_paper, abs=0.0035)


def test_radial_clearances_section5(seed80):
    rc = seed80.section(5).radial_clearance
    assert rc["tip_to_root_major_mm"] == pytest.approx(0.135, abs=0.001)
    assert rc["root_to_tip_major_mm"] == pytest.approx(0.383, abs=0.001)
    assert rc["tip_to_tip_minor_mm"] == pytest.approx(0.333, abs=0.001)


def test_fit_residual_is_about_one_micrometre(seed80):
    for s in seed80.sections:
        assert 0.3e-3 < s.fit_max_deviation < 1.5e-3


def test_planar_interferes_at_open_end_and_clears_at_diaphragm_end(seed80):
    p1 = seed80.section(1).planar_flanks[1]
    p9 = seed80.section(9).planar_flanks[1]
    assert -15e-3 < p1.min_backlash < -7e-3  # ~ -10 um: interference
    assert p1.interference_intervals
    assert p9.min_backlash > 5e-3  # clearance
    # in the conjugate zone itself section 9 has ~ +10 um (docs/method.md)
    near = np.abs(seed80.phi - math.radians(6)) < math.radians(4)
    assert 8e-3 < np.min(p9.backlash[near]) < 12e-3


def test_spatial_meshes_in_every_section_and_zone_ratio(seed80):
    for s in seed80.sections:
        assert s.flanks[1].mesh_interval is not None
        assert s.flanks[-1].mesh_interval is not None
        assert s.conjugate_interval[1] is not None
    z = seed80.meshing_zone
    assert z["spatial"] >= 1.5 * z["planar"]
    # the planar design meshes only around the reference section
    planar_meshing = [s.index for s in seed80.sections if s.planar_flanks[1].mesh_interval]
    assert 5 in planar_meshing and 1 not in planar_meshing and 9 not in planar_meshing


def test_mesh_intervals_near_theory_recomputation(seed80):
    # independent recomputation (circumferential measure): [-1.0, 4.5], [0.7, 6.5], [2.7, 9.1] deg;
    # ours is the normal measure with exact tip-circle crossings: within 0.6 deg
    for sec, (lo, hi) in {1: (-1.0, 4.5), 5: (0.7, 6.5), 9: (2.7, 9.1)}.items():
        iv = seed80.section(sec).flanks[1].mesh_interval
        assert DEG(iv[0]) == pytest.approx(lo, abs=0.6)
        assert DEG(iv[1]) == pytest.approx(hi, abs=0.6)


def test_spatial_flanks_never_interfere_in_the_conjugate_zone(seed80):
    for s in seed80.sections:
        zone = np.abs(seed80.phi) < math.radians(20)
        assert np.min(s.flanks[1].backlash[zone]) > -1e-6


def test_symmetry_of_flanks(seed80):
    s = seed80.section(3)
    assert s.profile.theta2_left == pytest.approx(s.profile.theta2_right, abs=1e-13)
    j_r, j_l = s.flanks[1].backlash, s.flanks[-1].backlash
    # j_left(phi) = j_right(-phi); phi grid is symmetric except for its last point
    fin = np.isfinite(j_r[1:]) & np.isfinite(j_l[1:][::-1])
    assert np.max(np.abs(j_r[1:][fin] - j_l[1:][::-1][fin])) < 1e-9


def test_engaged_pairs(seed80):
    s5 = seed80.section(5).engaged_pairs
    # ~ zone width / pitch per flank per wave: (6.4 deg / 1.8 deg) * 2 flanks * 2 waves ~ 14
    assert 10 <= s5["min"] <= s5["max"] <= 18
    assert seed80.engaged_pairs_spatial["mean"] > seed80.engaged_pairs_planar["mean"]


def test_four_roller_section5(preset_result):
    r = preset_result("seed-L80-four-roller")
    assert DEG(r.section(5).theta2) == pytest.approx(1.0656, abs=0.0005)


def test_exact_kinematics_agrees_with_first_order():
    from dataclasses import replace

    p = load_preset("seed-L80")
    pe = replace(p, analysis=replace(p.analysis, kinematics="exact"))
    a, b = design(p), design(pe)
    for sa, sb in zip(a.sections, b.sections, strict=True):
        # the independent recomputation says "about +-0.0005 deg"; measured here:
        # <= 0.00055 deg (section 9)
        assert DEG(sa.theta2) == pytest.approx(DEG(sb.theta2), abs=0.0007)
