"""Wave-generator solids by configured shape (issue 3): four rollers, two discs, the cam.

Contact and clearance are measured against the exact bore curve (the deformed neutral curve
offset inward by rf1 - r_m, evaluated from the kinematics, not from OCC) and, for the rollers,
also by OCC against the lofted bore B-spline edges of the FS sections."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("build123d")

from strainwave import design
from strainwave.cad import checks, occ, solids
from strainwave.cad.command import run_cad
from strainwave.cad.profiles import bore_distance, bore_loop, bore_points
from strainwave.conventions import rotate
from strainwave.io.config import load_preset

pytestmark = [pytest.mark.cad, pytest.mark.slow]  # minutes: CI runs them


def _design(name: str):
    p = load_preset(name)
    return p, design(p)


@pytest.fixture(scope="module")
def roller():
    p, r = _design("seed-L80-four-roller")
    return p, r, solids.build_wave_generator(r)


@pytest.fixture(scope="module")
def disc():
    p, r = _design("seed-L80-two-disc")
    return p, r, solids.build_wave_generator(r)


def _axis_distance(centre, z: float, bore_edge) -> float:
    """Exact OCC distance from the roller axis point in the plane ``z`` to a bore edge."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeVertex
    from OCP.BRepExtrema import BRepExtrema_DistShapeShape
    from OCP.gp import gp_Pnt

    v = BRepBuilderAPI_MakeVertex(gp_Pnt(float(centre[0]), float(centre[1]), z)).Vertex()
    d = BRepExtrema_DistShapeShape(v, bore_edge)
    assert d.IsDone()
    return float(d.Value())


def test_four_roller_solids_valid_closed_volume(roller):
    _, r, wg = roller
    rho = wg.meta["roller_radius"]
    assert rho == pytest.approx(0.2 * r.geometry.neutral_radius)  # 10.075 mm
    chk = checks.check_solid(wg)
    assert chk.ok and chk.solids == 4 and chk.expected_solids == 4
    for s in occ.solids(wg.shape):
        assert occ.is_valid(s) and checks._closed(s)
    b = r.params.cup.face_width
    exact = 4 * math.pi * rho**2 * b
    assert chk.estimate == pytest.approx(exact, rel=1e-6)
    assert abs(chk.relative_error) < 1e-6  # acceptance 1e-3; measured 5e-8
    box = occ.bbox(wg.shape)
    assert box[0, 2] == pytest.approx(r.sections[-1].axial_position, abs=1e-6)
    assert box[1, 2] == pytest.approx(r.sections[0].axial_position, abs=1e-6)


def test_four_roller_touches_bore_and_clears_fs(roller):
    """Each roller: minimum distance axis -> bore = roller radius (1e-6 mm) in its contact
    section and >= the radius in every section, on the exact curve and on the OCC bore edges.
    With coning and w(beta) > 0 the bore at the roller is innermost at the diaphragm end
    (section N): a straight roller touching section 1 would cut sections 2..N by up to 31 um."""
    _, r, wg = roller
    g = r.geometry
    rho = wg.meta["roller_radius"]
    beta = r.params.wave_generator.installation_angle
    n = len(r.sections)
    assert wg.meta["contact_section"] == [n] * 4
    for j, (c, a) in enumerate(
        zip(wg.meta["centres"], [beta, -beta, math.pi - beta, math.pi + beta], strict=True)
    ):
        d = np.array([bore_distance(g, cv, c, 0.0)[0] for cv in r.curves])
        assert d.min() == pytest.approx(rho, abs=1e-6)
        assert d[n - 1] == pytest.approx(rho, abs=1e-6)
        assert np.all(d >= rho - 1e-9)
        phi_c = bore_distance(g, r.curves[n - 1], c, 0.0)[1]
        assert (phi_c - a + math.pi) % (2 * math.pi) - math.pi == pytest.approx(0.0, abs=1e-4)
        # section-1 gap: the coning, w0 (1 - (L - b) / L) f(beta) = 30.7 um
        assert 0.025 < d[0] - rho < 0.035
        np.testing.assert_allclose(d - rho, wg.meta["clearance"][j], atol=1e-9)
        # OCC: the lofted bore edges of the FS sections (B-splines through 401 points)
        for k in (0, n - 1):
            z = r.sections[k].axial_position
            e = occ.edge(bore_loop(g, r.curves[k], 0.0)[0], z)
            assert _axis_distance(c, z, e) == pytest.approx(d[k], abs=1e-6)


def test_four_roller_no_interference_with_fs_bore_solid(roller):
    """Rollers inside the FS: rollers ∩ (cylinder minus bore loft) is empty, by the mesh route
    on the bore-bounded solid (the FS teeth are 30 deg from the rollers: the rim bore is what
    they could cut).  roller ∩ cam-bounded-by-the-bore must be the whole roller volume."""
    _, r, wg = roller
    cam = solids._faces_from_loops(
        [bore_loop(r.geometry, c, 0.0) for c in solids._section_curves(r)[0]],
        solids._section_curves(r)[1],
        False,
        None,
        False,
        "",
    )
    for s in occ.solids(wg.shape):
        inside = checks.exact_interference(s, cam)
        assert inside == pytest.approx(occ.volume(s), rel=1e-7)
    # negative control: the same roller touching the section-1 bore instead sticks out of the
    # bores of sections 2..N (0.121 mm^3 of 2653 mm^3, 4.6e-5: the check resolves it)
    g, rho = r.geometry, wg.meta["roller_radius"]
    beta = r.params.wave_generator.installation_angle
    c1 = bore_points(g, r.curves[0], np.array([beta]), 0.0, inset=rho)[0]
    bad = occ.cylinder(c1, rho, r.sections[-1].axial_position, r.sections[0].axial_position)
    outside = occ.volume(bad) - checks.exact_interference(bad, cam)
    assert 0.05 < outside < 0.2


def test_four_roller_turns_with_wg_angle(roller):
    _, r, wg = roller
    a = math.radians(10.0)
    turned = solids.build_wave_generator(r, wg_angle=a)
    x, y = rotate(wg.meta["centres"][:, 0], wg.meta["centres"][:, 1], a)
    np.testing.assert_allclose(turned.meta["centres"], np.stack([x, y], axis=-1), atol=1e-9)
    # the first roller (at +beta) is on the +x side of the +y major axis at WG 0
    c0 = wg.meta["centres"][0]
    assert c0[0] > 0 and c0[1] > 0
    assert math.atan2(c0[0], c0[1]) == pytest.approx(
        r.params.wave_generator.installation_angle, abs=0.01
    )


def test_two_disc_touches_section1_bore(disc):
    _, r, wg = disc
    g = r.geometry
    chk = checks.check_solid(wg)
    assert chk.ok and chk.solids == 2
    for s in occ.solids(wg.shape):
        assert occ.is_valid(s) and checks._closed(s)
    shape = r.curves[0].shape
    rc = wg.meta["disc_radius"]
    assert rc == pytest.approx(shape.disc_radius - (g.rf1 - g.neutral_radius))
    b = r.params.cup.face_width
    assert chk.estimate == pytest.approx(2 * math.pi * rc**2 * b, rel=1e-6)
    assert abs(chk.relative_error) < 1e-6
    gamma = r.params.wave_generator.wrap_angle
    for c, phi0 in zip(wg.meta["centres"], (0.0, math.pi), strict=True):
        # the major-axis bore point of section 1 lies on the disc
        p0 = bore_points(g, r.curves[0], np.array([phi0]), 0.0)[0]
        assert abs(np.hypot(*(p0 - c)) - rc) <= 1e-4
        # over the wrap arc: first-order kinematics place the material points slightly off the
        # disc circle (psi != phi); measured max deviation below
        phi = phi0 + np.linspace(-gamma, gamma, 121)
        dev = np.hypot(*(bore_points(g, r.curves[0], phi, 0.0) - c).T) - rc
        assert np.abs(dev).max() < 5e-3


def _cos2_cam_volume(p, r) -> float:
    """Closed-form volume (mm^3) of the seed cam = the FS bore of first-order cos 2phi
    kinematics, from the inputs alone.

    Neutral curve: rho = r_m + w, psi = phi + v / r_m, w = w0 cos 2phi, v = -(w0/2) sin 2phi.
    Its area 1/2 int rho^2 dpsi = pi r_m^2 - pi w0^2 / 2 exactly (the cos^3 term integrates to
    0).  The bore is that curve moved inward by h = rf1 - r_m along the tooth-axis normal nu:
    area = A - h int (n x dP) + pi h^2 with int (n x dP) = int (rho^2 psi' + w'^2) /
    sqrt(rho^2 + w'^2) dphi = 2 pi r_m + pi w0^2 / r_m + O(w0^4 / r_m^3) (odd orders vanish).
    So A_bore = pi (r_m - h)^2 - pi w0^2 (1/2 + h / r_m).  Straight coning: w0 = kappa m l /
    l_ref, linear in z, so the volume over the face width b is b pi (r_m - h)^2 - pi (1/2 + h /
    r_m) b (w_a^2 + w_a w_b + w_b^2) / 3 with w_a, w_b the end-section values.  The inputs are
    read from the preset's TOML text, not from the design's objects."""
    import tomllib

    from strainwave.io.config import preset_text

    t = tomllib.loads(preset_text(p.name))
    gear, cup = t["gear"], t["cup"]
    assert t["wave_generator"]["shape"] == "cos2" and cup["coning"] == "straight"
    m, rm = gear["module_mm"], gear["neutral_radius_mm"]
    z1 = gear["tooth_count_flexspline"]
    x1, ha = gear["profile_shift_flexspline"], gear["addendum_coefficient"]
    rf1 = m * (z1 / 2 + x1 - ha - gear["dedendum_clearance_coefficient"])
    h = rf1 - rm
    b, length = cup["face_width_mm"], cup["cup_length_mm"]
    l_ref = length - b * (cup["reference_section"] - 1) / (cup["section_count"] - 1)
    w0 = t["wave_generator"]["deformation_coefficient"] * m
    wa, wb = w0 * (length - b) / l_ref, w0 * length / l_ref
    # the premises, checked on the result: the per-section w0 and rf1 are these
    assert r.sections[0].w0 == pytest.approx(wb, rel=1e-12)
    assert r.sections[-1].w0 == pytest.approx(wa, rel=1e-12)
    assert r.geometry.rf1 == pytest.approx(rf1, abs=1e-12)
    mean_w2 = (wa**2 + wa * wb + wb**2) / 3  # of w0^2 over the face width, w0 linear in z
    return b * math.pi * (rm - h) ** 2 - math.pi * (0.5 + h / rm) * b * mean_w2


def test_cos2_keeps_cam_equal_to_bore():
    p, r = _design("seed-L80")
    wg = solids.build_wave_generator(r)
    assert wg.meta["kind"] == "cam" and wg.meta["inset"] == 0.0
    chk = checks.check_solid(wg)
    assert chk.ok and chk.solids == 1
    # measured 2e-9 (the neglected O(w0^4) term is ~1e-10 relative); the B-spline loft, 1e-7
    assert chk.volume == pytest.approx(_cos2_cam_volume(p, r), rel=1e-7)


def test_elliptical_cam_inset_by_bearing():
    _, r = _design("seed-L80-elliptical-cam")
    wg = solids.build_wave_generator(r)
    t = r.params.wave_generator.bearing_thickness
    assert wg.meta["inset"] == t
    assert checks.check_solid(wg).ok
    box = occ.bbox(wg.shape)
    top = bore_points(r.geometry, r.curves[0], np.array([0.0]), 0.0)[0, 1]
    assert box[1, 1] == pytest.approx(top - t, abs=1e-4)


def test_run_cad_four_roller(roller, tmp_path):
    p, r, _ = roller
    files = run_cad(p, r, tmp_path, teeth=3)
    assert tmp_path / "wave_generator.stl" in files
    rep = __import__("json").loads((tmp_path / "cad_checks.json").read_text())
    assert abs(rep["parts"]["wave_generator"]["relative_error"]) < 1e-3
    assert occ.count(occ.read_step(tmp_path / "wave_generator.step"), "solid") == 4
    assert occ.count(occ.read_step(tmp_path / "assembly.step"), "solid") == 6
