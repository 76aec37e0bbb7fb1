"""Closed forms and invariants of the primitives (mm, rad)."""

import math

import numpy as np
import pytest

from strainwave import load_preset
from strainwave.design import fs_flanks
from strainwave.geometry import InvoluteFlank, cs_space_half_angle, inv, seed_involute
from strainwave.kinematics import (
    Cos2Shape,
    ExactCurve,
    FirstOrderCurve,
    FourRollerShape,
    RigidCircle,
    TableShape,
    four_roller_series,
    gear_ratio,
    tooth_to_cs,
    wg_angle,
)

G = load_preset("seed-L80").gear.geometry


def test_flank_matches_seed_equations():
    # the seed's parameter u is the roll angle shifted by tan(a0)
    fl = fs_flanks(G, G.rf1)[1]
    t = np.linspace(fl.t_min, fl.t_max, 50)
    mine = fl.points(t)
    seed = seed_involute(
        t - math.tan(G.pressure_angle), G.r1, G.theta1, G.pressure_angle, G.neutral_radius
    )
    assert np.max(np.abs(mine - seed)) < 1e-12


def test_flank_tangent_is_derivative():
    fl = fs_flanks(G, G.rf1)[-1]
    t = np.linspace(fl.t_min + 1e-3, fl.t_max - 1e-3, 20)
    h = 1e-6
    fd = (fl.points(t + h) - fl.points(t - h)) / (2 * h)
    assert np.max(np.abs(fd - fl.tangents(t))) < 1e-7


def test_pitch_point_thickness():
    fl = InvoluteFlank.between_radii(
        G.rb1, G.theta1, G.pressure_angle, G.neutral_radius, G.rf1, G.ra1
    )
    t_pitch = math.tan(G.pressure_angle)
    r, a = fl.polar(np.array([t_pitch]))
    assert r[0] == pytest.approx(G.r1, abs=1e-12)
    assert a[0] == pytest.approx(G.theta1, abs=1e-15)
    assert 2 * G.r1 * G.theta1 == pytest.approx(
        0.5 * (math.pi / 2 + 6 * math.tan(G.pressure_angle))
    )


def test_cs_half_angle_at_pitch_circle():
    assert cs_space_half_angle(np.array(G.r2), 0.0187, G.pressure_angle, G.rb2) == pytest.approx(
        0.0187
    )
    assert float(inv(math.radians(20))) == pytest.approx(0.014904383867336446, abs=1e-15)


def test_gear_ratio_and_rigid_rotation():
    assert gear_ratio(200, 202) == -100
    curve = FirstOrderCurve(Cos2Shape(), 0.0, G.neutral_radius)  # w = 0
    phi = np.radians(np.linspace(-80, 80, 9))
    fr = curve.frame(phi)
    x = tooth_to_cs(fr, wg_angle(phi, 200, 202), np.array([[0.0, 0.0]]))[:, 0]
    polar = np.arctan2(x[:, 0], x[:, 1])
    assert np.max(np.abs(polar - phi * 2 / 202)) < 1e-14


@pytest.mark.parametrize(
    "deg,expected",
    [
        (0, 1.0),
        (10, 0.9535),
        (20, 0.8118),
        (30, 0.5691),
        (45, 0.0390),
        (60, -0.5221),
        (90, -1.0879),
    ],
)
def test_four_roller_theory_table(deg, expected):
    assert float(FourRollerShape(math.radians(30)).value(np.radians(deg))) == pytest.approx(
        expected, abs=5e-5
    )


@pytest.mark.parametrize("beta", [15.0, 30.0, 40.0])
def test_four_roller_closed_form_vs_series(beta):
    phi = np.linspace(-math.pi, math.pi, 361)
    b = math.radians(beta)
    assert np.max(np.abs(FourRollerShape(b).value(phi) - four_roller_series(phi, b))) < 1e-9


SHAPES = [
    Cos2Shape(),
    FourRollerShape(math.radians(30)),
    TableShape(np.radians(np.arange(0, 180, 5.0)), np.cos(2 * np.radians(np.arange(0, 180, 5.0)))),
]


@pytest.mark.parametrize("shape", SHAPES, ids=["cos2", "four_roller", "table"])
def test_shape_derivatives_and_integral(shape):
    phi = np.linspace(-3.0, 3.0, 301) + 0.0123
    h = 1e-5
    d1 = (shape.value(phi + h) - shape.value(phi - h)) / (2 * h)
    d2 = (shape.value(phi + h, 1) - shape.value(phi - h, 1)) / (2 * h)
    assert np.max(np.abs(d1 - shape.value(phi, 1))) < 1e-6
    assert np.max(np.abs(d2 - shape.value(phi, 2))) < 1e-4
    # integral against trapezoid quadrature from 0
    x = np.linspace(0, 2.5, 200001)
    quad = np.sum((shape.value(x[1:]) + shape.value(x[:-1])) / 2 * np.diff(x))
    assert float(shape.integral(np.array(2.5))) == pytest.approx(quad, abs=1e-8)
    assert float(shape.integral(np.array(math.pi))) == pytest.approx(0.0, abs=1e-9)  # zero mean


def test_table_shape_reproduces_cos2_within_interpolation_error():
    ang = np.radians(np.arange(0, 180, 2.0))
    tab = TableShape(ang, np.cos(2 * ang))
    phi = np.linspace(-1.5, 1.5, 1001)
    # cubic spline error bound h^4 max|f''''| * 5/384 with f'''' = 16 cos 2phi
    h = math.radians(2.0)
    assert np.max(np.abs(tab.value(phi) - np.cos(2 * phi))) < 5 / 384 * h**4 * 16


CURVES = [
    FirstOrderCurve(Cos2Shape(), 0.5, 50.375),
    FirstOrderCurve(FourRollerShape(math.radians(30)), 0.5, 50.375),
    ExactCurve(Cos2Shape(), 0.5, 50.375),
    RigidCircle(50.375, 0.5),
]


@pytest.mark.parametrize("curve", CURVES, ids=["first_cos2", "first_4roller", "exact", "rigid"])
def test_frame_derivatives(curve):
    phi = np.linspace(-1.5, 1.5, 77)
    h = 1e-6
    a, b = curve.frame(phi + h), curve.frame(phi - h)
    f = curve.frame(phi)
    assert np.max(np.abs((a.point - b.point) / (2 * h) - f.d_point)) < 1e-6
    assert np.max(np.abs((a.normal_angle - b.normal_angle) / (2 * h) - f.d_normal_angle)) < 1e-6


def test_first_order_tangential_displacement_closed_form():
    c = FirstOrderCurve(Cos2Shape(), 0.5, 50.375)
    phi = np.linspace(-1.5, 1.5, 31)
    psi = c.frame(phi).polar_angle
    v = -(0.5 / 2) * np.sin(2 * phi)
    assert np.max(np.abs(psi - (phi + v / 50.375))) < 1e-13
    # first-order inextensibility: the length excess is second order, ~ (w0/r_m)^2
    assert abs(c.length_error()) < 3 * (0.5 / 50.375) ** 2


def test_exact_kinematics_is_inextensible():
    c = ExactCurve(Cos2Shape(), 0.5, 50.375)
    phi = np.linspace(-math.pi, math.pi, 2001)
    speed = np.hypot(*c.frame(phi).d_point.T)
    # arc length = r_m * material angle: constant speed r_m
    assert np.max(np.abs(speed / 50.375 - 1)) < 1e-9
    assert 0 < c.stretch < 2 * (0.5 / 50.375) ** 2
