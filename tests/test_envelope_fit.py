"""The envelope solver and the fit against answers known independently of them."""

import math

import numpy as np
import pytest

from strainwave import load_preset
from strainwave.analysis import CircularSplineProfile, backlash_curves
from strainwave.conjugate import solve_envelope
from strainwave.design import fs_flanks, section_curve
from strainwave.errors import DesignError
from strainwave.fitting import fit_involute_flank
from strainwave.geometry import cs_space_half_angle
from strainwave.kinematics import Cos2Shape, FirstOrderCurve, RigidCircle
from strainwave.params import FitMethod
from strainwave.verify import envelope_vs_brute_force, rigid_pair_case, swept_boundary

P = load_preset("seed-L80")
G = P.gear.geometry


@pytest.mark.parametrize("x1", [0.0, 1.0, 3.0])
def test_rigid_pair_is_internal_involute_with_x2_equal_x1(x1):
    from dataclasses import replace

    gear = replace(
        P.gear,
        profile_shift_flexspline=x1,
        flexspline_tip_radius=None,
        tip_reduction_coefficient=0.0,
        flexspline_form_radius=None,
        neutral_radius=None,
        circular_spline_tip_radius=None,
        circular_spline_root_radius=None,
    )
    dx2, dist, g = rigid_pair_case(replace(P, gear=gear))
    assert dx2 < 1e-9
    assert dist < 1e-4 * 1e-3  # 1e-4 um


def test_rigid_pair_backlash_is_the_closed_form():
    # an internal involute pair at standard centre distance whose space is widened by d theta
    # has the normal backlash r_b2 * d theta while the contact point on the line of action lies
    # inside the radial overlap; elsewhere the flanks are further apart, never closer
    curve = RigidCircle(G.neutral_radius, G.module * (G.z2 - G.z1) / 2)
    exact = G.s1 / (2 * G.r2)
    d = 2e-5
    prof = CircularSplineProfile(
        exact + d, exact + d, G.r2 + 1.1, G.r2 + 1.9, G.rb2, G.pressure_angle
    )
    phi = np.radians(np.linspace(-3, 3, 601))
    for side, fl in fs_flanks(G, G.rf1).items():
        j = backlash_curves(curve, fl, phi, G.z1, G.z2, [prof], 81)[0]
        live = np.isfinite(j)
        assert live.sum() > 30
        assert np.min(j[live]) == pytest.approx(G.rb2 * d, abs=1e-9)
        assert np.sum(np.abs(j[live] - G.rb2 * d) < 1e-9) >= 20, side


def test_envelope_agrees_with_brute_force_sweep():
    dev, n = envelope_vs_brute_force(positions=20000)
    assert n >= 20
    assert dev < 1e-5  # 0.01 um


def test_brute_force_check_can_fail():
    # the same comparison detects an envelope computed with slightly wrong kinematics
    r_curve = section_curve(P, 0.5)
    fl = fs_flanks(G, G.form_radius)[1]
    bad = solve_envelope(r_curve, fl, fl.samples(41), G.z1, G.z2 + 0.02, binding_base_radius=G.rb2)
    phi = np.linspace(bad.phi.min() - 0.02, bad.phi.max() + 0.02, 4000)
    zmax = swept_boundary(r_curve, G, bad.radius, bad.t, phi)
    assert np.max(np.abs(bad.radius * (zmax - bad.angle))) > 1e-4


def test_seed_conjugate_branch_location():
    # independent recomputation: the conjugate branch of section 5 runs phi ~ 0.8 -> 3.6 deg
    # over rf1+0.1 .. ra1
    curve = section_curve(P, 0.5)
    fl = fs_flanks(G, G.rf1 + 0.1)[1]
    env = solve_envelope(curve, fl, fl.samples(81), G.z1, G.z2, binding_base_radius=G.rb2)
    assert math.degrees(env.phi.min()) == pytest.approx(0.7, abs=0.2)
    assert math.degrees(env.phi.max()) == pytest.approx(3.6, abs=0.2)
    assert env.success and env.residual < 1e-10
    # the second branch near 37-40 deg exists but does not bind
    others = env.all_roots[:, 1]
    assert np.any(np.abs(np.degrees(others) - 38.5) < 2)


def test_left_flank_is_mirror_of_right():
    curve = section_curve(P, 0.5)
    fl = fs_flanks(G, G.form_radius)
    t = fl[1].samples(31)
    r = solve_envelope(curve, fl[1], t, G.z1, G.z2, binding_base_radius=G.rb2)
    lft = solve_envelope(curve, fl[-1], t, G.z1, G.z2, binding_base_radius=G.rb2)
    assert np.max(np.abs(r.phi + lft.phi)) < 1e-12
    assert np.max(np.abs(r.points[:, 0] + lft.points[:, 0])) < 1e-10


def test_no_deformation_no_envelope_in_reach():
    curve = FirstOrderCurve(Cos2Shape(), 1e-9, G.neutral_radius)
    fl = fs_flanks(G, G.form_radius)[1]
    with pytest.raises(DesignError, match="no conjugate contact"):
        solve_envelope(curve, fl, fl.samples(11), G.z1, G.z2, binding_base_radius=G.rb2)


@pytest.mark.parametrize("method", [FitMethod.UNILATERAL, FitMethod.LEAST_SQUARES])
def test_fit_recovers_exact_involute(method):
    r = np.linspace(51.7, 52.5, 40)
    theta2 = math.radians(1.0661)
    ang = cs_space_half_angle(r, theta2, G.pressure_angle, G.rb2)
    fit = fit_involute_flank(r, ang, G.pressure_angle, G.rb2, method)
    assert fit.theta2 == pytest.approx(theta2, abs=1e-15)
    assert fit.max_deviation < 1e-12


def test_unilateral_fit_is_clear_and_touches():
    rng = np.random.default_rng(1)
    r = np.sort(rng.uniform(51.7, 52.5, 60))
    ang = cs_space_half_angle(r, 0.0186, G.pressure_angle, G.rb2) + rng.normal(0, 2e-5, r.size)
    uni = fit_involute_flank(r, ang, G.pressure_angle, G.rb2)
    lsq = fit_involute_flank(r, ang, G.pressure_angle, G.rb2, FitMethod.LEAST_SQUARES)
    assert uni.deviation.min() == pytest.approx(0.0, abs=1e-15)
    assert np.all(uni.deviation >= 0)
    assert lsq.theta2 < uni.theta2
    assert lsq.deviation.min() < 0 < lsq.deviation.max()


def test_fit_needs_points():
    with pytest.raises(DesignError, match="conjugate"):
        fit_involute_flank(np.array([52.0]), np.array([0.01]), G.pressure_angle, G.rb2)
