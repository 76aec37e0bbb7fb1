"""Issue 5: DCTA teeth, elliptical and two-disc cams, measured data, coning pivot."""

import math
from dataclasses import replace

import numpy as np
import pytest

from strainwave import DesignError, InputError, design, load_preset, loads_config
from strainwave.design import fs_flanks, section_curve
from strainwave.io.config import preset_text
from strainwave.kinematics import Cos2Shape, FirstOrderCurve
from strainwave.kinematics.cams import EllipticalCamCurve, TwoDiscShape, ellipse_perimeter
from strainwave.kinematics.coning import section_displacements
from strainwave.verify import dcta_reciprocity

DCTA = load_preset("dcta-100-102")
G = DCTA.gear.geometry
SEED = load_preset("seed-L80")


@pytest.fixture(scope="module")
def dcta_result():
    return design(DCTA)


# -- the DCTA flank -----------------------------------------------------------------------------
def test_dcta_flank_is_smooth_and_tangent_at_the_joints():
    fl = fs_flanks(G, G.rf1)[1]
    for j in fl.joints():
        a, b = np.array([j - 1e-9]), np.array([j + 1e-9])
        assert np.max(np.abs(fl.points(a) - fl.points(b))) < 1e-8  # continuous
        assert np.max(np.abs(fl.tangents(a) - fl.tangents(b))) < 1e-7  # tangent
    t = np.linspace(fl.t_min, fl.t_max, 2001)
    tan = fl.tangents(t)
    assert np.allclose(np.hypot(tan[:, 0], tan[:, 1]), 1.0)  # arc-length parameter
    # tangents are the derivative of the points
    h = 1e-7
    mid = t[1:-1]
    fd = (fl.points(mid + h) - fl.points(mid - h)) / (2 * h)
    assert np.max(np.abs(fd - fl.tangents(mid))) < 1e-5


def test_dcta_arcs_are_tangent_to_the_segment():
    fl = fs_flanks(G, G.rf1)[1]
    s1, s2 = fl.joints()
    b, c = fl.points(np.array([s2]))[0], fl.points(np.array([s1]))[0]
    d = (b - c) / np.linalg.norm(b - c)
    assert np.linalg.norm(b - c) == pytest.approx(fl.tangent_length, abs=1e-12)
    for centre, rho, p in ((fl.centre_a, fl.rho_a, b), (fl.centre_f, fl.rho_f, c)):
        v = np.asarray(centre) - p
        assert np.linalg.norm(v) == pytest.approx(rho, abs=1e-12)  # the joint is on the arc
        assert abs(float(v @ d)) < 1e-12  # radius perpendicular to the segment: tangency
    assert math.degrees(math.atan2(-d[0], d[1])) == pytest.approx(15.0, abs=1e-9)


def test_dcta_flank_is_simple_and_within_its_radii():
    fl = fs_flanks(G, G.rf1)[1]
    t = np.linspace(fl.t_min, fl.t_max, 4001)
    r, a = fl.polar(t)
    assert r[0] == pytest.approx(G.rf1, abs=1e-9) and r[-1] == pytest.approx(G.ra1, abs=1e-9)
    assert np.all(np.diff(r) > 0)  # radially monotone: no loop, no self-intersection
    assert np.all(a > 0) and np.all(a < math.pi / G.z1)  # inside the tooth's half pitch


@pytest.mark.parametrize(
    "key,value,message",
    [
        ("addendum_arc_radius_coefficient", 0.3, "does not reach the tip circle|pointed"),
        ("dedendum_arc_radius_coefficient", 0.3, "does not reach the root circle"),
        ("tangent_length_coefficient", 1.9, "tangent ends at radius"),
        ("thickness_ratio", 0.69, "flanks of neighbouring teeth cross|pointed"),
        ("pressure_angle_deg", 50, r"pressure_angle_deg: got 50"),
        ("rho_a", 1.0, r"gear\.dcta\.rho_a: unknown key"),
    ],
)
def test_dcta_bad_input(key, value, message):
    text = preset_text("dcta-100-102")
    lines = [ln for ln in text.splitlines() if not ln.startswith(key + " ")]
    i = lines.index("[gear.dcta]")
    lines.insert(i + 1, f"{key} = {value}")
    with pytest.raises(InputError, match=message):
        p = loads_config("\n".join(lines))
        fs_flanks(p.gear.geometry, p.gear.geometry.rf1)


def test_unknown_tooth_profile():
    with pytest.raises(InputError, match=r"gear\.tooth_profile: got 'cycloid'; valid options"):
        loads_config(preset_text("dcta-100-102").replace('"dcta"', '"cycloid"', 1))


# -- DCTA conjugate ---------------------------------------------------------------------------
def test_dcta_envelope_brute_force_and_reciprocity():
    dev_env, dev_fs, n = dcta_reciprocity()
    assert n > 100
    assert dev_env < 1e-5  # envelope vs 20,000-position sweep: 0.01 um
    assert dev_fs < 1e-5  # FS regenerated from the CS by the inverse motion: 0.01 um


def test_dcta_design_is_conjugate_and_interference_free(dcta_result):
    for s in dcta_result.sections:
        # the CS is the conjugate itself: it touches the FS and never cuts it
        for side in (1, -1):
            # sampled-conjugate representation error: < 0.1 um in the contact zone, up to
            # 0.27 um at the grazing tip-corner exit (phi ~ 56 deg, section 4)
            assert s.flanks[side].min_backlash > -0.3e-3
            assert s.flanks[side].mesh_interval is not None
        assert s.fit_max_deviation < 0.01e-3
    z = dcta_result.meshing_zone
    assert z["spatial"] > 1.5 * z["planar"]
    # the planar profile interferes at the open end
    assert dcta_result.section(1).planar_flanks[1].min_backlash < -10e-3


# -- elliptical cam -----------------------------------------------------------------------------
def test_ellipse_perimeter_closed_forms():
    assert ellipse_perimeter(3.0, 3.0) == pytest.approx(2 * math.pi * 3.0, rel=1e-15)
    # Ramanujan II is accurate to ~1e-10 relative at this eccentricity
    a, b = 5.0, 4.0
    h = ((a - b) / (a + b)) ** 2
    ram = math.pi * (a + b) * (1 + 3 * h / (10 + math.sqrt(4 - 3 * h)))
    assert ellipse_perimeter(a, b) == pytest.approx(ram, rel=1e-9)


def test_elliptical_cam_is_inextensible_and_has_w0():
    g = SEED.gear.geometry
    cam = EllipticalCamCurve(g.neutral_radius, 0.5, 3.225)
    assert abs(cam.length_excess) < 1e-9
    assert abs(cam.length_error()) < 1e-8  # trapezoid check of |dP/dphi|
    wmin, wmax = cam.radial_displacement_range()
    assert wmax == pytest.approx(0.5, abs=1e-12)
    phi = np.linspace(-1.5, 1.5, 301)
    speed = np.hypot(*cam.frame(phi).d_point.T)
    assert np.max(np.abs(speed / g.neutral_radius - 1)) < 1e-9  # phi = arc length / r_m
    # frame derivative consistency
    h = 1e-6
    f0, f1 = cam.frame(phi - h), cam.frame(phi + h)
    assert np.max(np.abs((f1.point - f0.point) / (2 * h) - cam.frame(phi).d_point)) < 1e-6
    assert (
        np.max(
            np.abs((f1.normal_angle - f0.normal_angle) / (2 * h) - cam.frame(phi).d_normal_angle)
        )
        < 1e-6
    )


def test_elliptical_cam_close_to_cos2():
    # an elliptical neutral line of the same w0 equals r_m + w0 cos 2phi to first order in
    # w0 / r_m; the second-order difference (w at 10 deg: -0.4 um) moves theta2 by < 0.001 deg
    a = design(SEED)
    b = design(load_preset("seed-L80-elliptical-cam"))
    for sa, sb in zip(a.sections, b.sections, strict=True):
        assert math.degrees(abs(sa.theta2 - sb.theta2)) < 0.001
    assert b.meshing_zone["spatial"] > 1.5 * b.meshing_zone["planar"]


# -- two-disc cam ---------------------------------------------------------------------------------
@pytest.mark.parametrize("wrap", [15.0, 30.0, 45.0])
def test_two_disc_continuous_at_wrap_limits(wrap):
    sh = TwoDiscShape(0.5, 50.375, math.radians(wrap))
    g = math.radians(wrap)
    for k in range(3):  # position, tangent and bending moment (curvature) continuous
        left = sh.value(np.array([g - 1e-10]), k)[0]
        right = sh.value(np.array([g + 1e-10]), k)[0]
        assert left == pytest.approx(right, abs=1e-7)
    assert float(sh.value(np.array(0.0))) == pytest.approx(1.0, abs=1e-12)
    assert float(sh.integral(np.array(math.pi / 2))) == pytest.approx(0.0, abs=1e-10)
    curve = FirstOrderCurve(sh, 0.5, 50.375)
    fa, fb = curve.frame(np.array([g - 1e-9])), curve.frame(np.array([g + 1e-9]))
    # the neutral line moves 2e-9 * |dP/dphi| ~ 1e-7 mm between the two; no jump beyond that
    assert np.max(np.abs(fa.point - fb.point)) < 2e-9 * 51
    assert np.max(np.abs(fa.d_point - fb.d_point)) < 1e-6  # tangent continuous
    assert abs(fa.normal_angle[0] - fb.normal_angle[0]) < 1e-8


def test_two_disc_design_and_bad_wrap(preset_result):
    r = preset_result("seed-L80-two-disc")
    assert all(s.flanks[1].mesh_interval for s in r.sections)
    assert r.meshing_zone["spatial"] > 1.5 * r.meshing_zone["planar"]
    text = preset_text("seed-L80-two-disc").replace("wrap_angle_deg = 30.0", "wrap_angle_deg = 2")
    with pytest.raises(InputError, match=r"wrap_angle_deg: got 2"):
        loads_config(text)


# -- measured data, coning --------------------------------------------------------------------
def test_measured_data_reproduces_cos2():
    a = design(SEED)
    b = design(load_preset("seed-L80-measured"))
    for sa, sb in zip(a.sections, b.sections, strict=True):
        assert sb.w0 == pytest.approx(sa.w0, abs=1e-9)
        assert math.degrees(abs(sa.theta2 - sb.theta2)) < 1e-5
    assert b.meshing_zone["spatial"] == pytest.approx(a.meshing_zone["spatial"], abs=1e-9)


def test_measured_data_bad_files(tmp_path):
    base = preset_text("seed-L80-measured")
    cfg = tmp_path / "m.toml"
    cfg.write_text(base.replace("seed-L80-measured.csv", "missing.csv"))
    from strainwave import load_config

    with pytest.raises(InputError, match=r"measured_file: cannot read"):
        load_config(cfg)
    (tmp_path / "bad.csv").write_text("position_mm,phi_deg\n1,2\n")
    cfg.write_text(base.replace("seed-L80-measured.csv", "bad.csv"))
    with pytest.raises(InputError, match=r"needs the columns"):
        load_config(cfg)
    (tmp_path / "nan.csv").write_text("position_mm,phi_deg,w_mm\n1,2,x\n")
    cfg.write_text(base.replace("seed-L80-measured.csv", "nan.csv"))
    with pytest.raises(InputError, match=r"line 2: not a number"):
        load_config(cfg)


def test_coning_pivot_closed_form():
    cup = replace(SEED.cup, coning_pivot=20.0)
    w0s = section_displacements(cup, 0.5)
    l_ref = cup.reference_position()
    for lk, w in zip(cup.axial_positions(), w0s, strict=True):
        assert w == pytest.approx(0.5 * (lk - 20.0) / (l_ref - 20.0), rel=1e-14)
    with pytest.raises(InputError, match=r"coning_pivot_mm: got 75"):
        replace(SEED.cup, coning_pivot=75.0)


@pytest.mark.parametrize(
    "line,message",
    [
        ("bearing_thickness_mm = -1", r"bearing_thickness_mm: got -1"),
        (
            "measured_file = 3",
            r"measured_file: is used only with wave_generator\.shape = \"measured\"",
        ),
        ("bearing_thickness_m = 3", r"did you mean 'bearing_thickness_mm'"),
    ],
)
def test_new_wave_generator_bad_input(line, message):
    text = preset_text("seed-L80-elliptical-cam").replace("bearing_thickness_mm = 3.0", line)
    with pytest.raises(InputError, match=message):
        loads_config(text)


def test_cam_too_thick_is_an_error():
    text = preset_text("seed-L80-elliptical-cam").replace(
        "bearing_thickness_mm = 3.0", "bearing_thickness_mm = 49.9"
    )
    with pytest.raises(InputError, match="leaves no cam|no elliptical cam"):
        design(loads_config(text))


def test_section_curve_for_every_generator():
    for name in (
        "seed-L80",
        "seed-L80-four-roller",
        "seed-L80-elliptical-cam",
        "seed-L80-two-disc",
        "seed-L80-measured",
    ):
        p = load_preset(name)
        c = section_curve(p, 0.5, position=p.cup.reference_position())
        lo, hi = c.radial_displacement_range()
        assert hi == pytest.approx(0.5, abs=2e-3), name
        assert abs(c.length_error()) < 2e-4, name


def test_too_small_dcta_deformation():
    p = replace(DCTA, wave_generator=replace(DCTA.wave_generator, deformation_coefficient=0.05))
    with pytest.raises(DesignError):
        design(p)


def test_first_order_curve_unchanged_by_refactor():
    c = FirstOrderCurve(Cos2Shape(), 0.5, 50.375)
    assert float(c.frame(np.array([0.0])).radius[0]) == pytest.approx(50.875)


def test_each_generator_reports_displacement_inextensibility_and_mu(preset_result):
    from strainwave.io.results import result_to_dict

    out = {}
    for name in (
        "seed-L80",
        "seed-L80-four-roller",
        "seed-L80-elliptical-cam",
        "seed-L80-two-disc",
        "seed-L80-measured",
    ):
        nc = result_to_dict(preset_result(name))["sections"][4]["neutral_curve"]
        assert nc["max_displacement_mm"] == pytest.approx(0.5, abs=1e-6), name
        assert len(nc["mu_deg"]) == 37 and nc["mu_deg"][18] == [0.0, 0.0], name
        out[name] = nc
    # cos 2phi, first order: mu = -atan(w' / (r_m + w)), closed form on a fine grid (its peak
    # lies just past 45 deg, near atan(2 w0 / r_m) = 1.13724 deg)
    ph = np.linspace(0, math.pi / 2, 200001)
    ref = np.max(np.arctan(2 * 0.5 * np.sin(2 * ph) / (50.375 + 0.5 * np.cos(2 * ph))))
    assert out["seed-L80"]["mu_max_deg"] == pytest.approx(math.degrees(ref), abs=2e-6)
    # the elliptical cam keeps the neutral line's length exactly; first-order cos 2phi stretches
    # it at second order, ~ (w0 / r_m)^2 / 2
    assert abs(out["seed-L80-elliptical-cam"]["inextensibility_error"]) < 1e-9
    assert out["seed-L80"]["inextensibility_error"] == pytest.approx(
        (0.5 / 50.375) ** 2 / 2, rel=0.01
    )
