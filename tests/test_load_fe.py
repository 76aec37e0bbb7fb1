"""FE tooth compliance (strainwave.load.fe_tooth) against textbook answers, and convergence."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("skfem")

from strainwave.geometry.involute import inv
from strainwave.load.closed_form import (
    cantilever_compliance,
    effective_modulus,
    hertz_compliance,
    hertz_half_width,
    iso6336_single_stiffness,
)
from strainwave.load.fe_tooth import rectangle_mesh, solve_compliance, tooth_compliance

E, NU = 206_000.0, 0.3


@pytest.mark.parametrize("length", [4.0, 8.0])
def test_rectangular_tooth_matches_timoshenko_cantilever(length: float) -> None:
    """Tip load on a clamped rectangular tooth (h = 1 mm, plane stress) vs Timoshenko
    F L^3/(3EI) + F L/(kappa G A), kappa = 5/6: within 5 % (measured 0.6 % at L/h = 4,
    0.25 % at L/h = 8; the FE is stiffer by the clamped root's restrained warping)."""
    h = 1.0
    mesh = rectangle_mesh(length, h, 0.0625)
    c = solve_compliance(
        mesh,
        E,
        NU,
        np.array([[h / 2 - 1e-9, length - 1e-9]]),
        np.array([[-1.0, 0.0]]),
        np.array([[0.0, length - 1e-9]]),
        support="clamped",
        plane_strain=False,
    )[0]
    ref = cantilever_compliance(length, h, E, NU)
    assert abs(c / ref - 1) <= 0.05
    assert abs(c / ref - 1) <= (0.01 if length == 4.0 else 0.004)


def test_cantilever_converges_under_refinement() -> None:
    """Halving the element size three times: the change shrinks each time (observed order
    about 1.5 in h, limited by the corner singularities of the clamped root)."""
    vals = []
    for size in (0.25, 0.125, 0.0625):
        mesh = rectangle_mesh(8.0, 1.0, size)
        vals.append(
            solve_compliance(
                mesh,
                E,
                NU,
                np.array([[0.5 - 1e-9, 8.0 - 1e-9]]),
                np.array([[-1.0, 0.0]]),
                np.array([[0.0, 8.0 - 1e-9]]),
                support="clamped",
                plane_strain=False,
            )[0]
        )
    d1, d2 = abs(vals[1] - vals[0]), abs(vals[2] - vals[1])
    order = math.log2(d1 / d2)
    assert order > 1.0


def _standard_tooth(z: int, m: float = 1.0) -> tuple[float, float, float, np.ndarray, np.ndarray]:
    a = math.radians(20.0)
    r = z * m / 2
    rb, ra, rf = r * math.cos(a), r + m, r - 1.25 * m
    radii = np.linspace(rf, ra, 241)
    t = np.sqrt(np.maximum((np.maximum(radii, rb) / rb) ** 2 - 1, 0))
    half = math.pi / (2 * z) + float(inv(a)) - (t - np.arctan(t))  # radial below the base circle
    return r, ra, rf, radii, half


def test_standard_tooth_pair_lands_on_iso6336() -> None:
    """Two standard 20-degree teeth (z = 30, x = 0, solid bodies 3.5 m deep) loaded at the pitch
    point: FE bending/shear/foundation of both teeth + Weber's Hertz approach at 300 N/mm gives
    16.4 N/(mm*um) against ISO 6336's c'_th = 16.39; ISO's c' = 0.8 c'_th = 12.8 (about 14 for
    usual pairs) carries the empirical correction C_M = 0.8 for real gears (profile errors,
    the blank), which a model of the ideal tooth does not see."""
    z = 30
    r, ra, rf, radii, half = _standard_tooth(z)
    tc = tooth_compliance(
        rf,
        ra,
        rf - 3.5,
        (tuple(radii), tuple(half)),
        math.pi / z,
        E,
        NU,
        "clamped",
        1 / 6,
        True,
        41,
        (0.0, 1.0),
    )
    c1 = float(np.interp(r, tc.radius, tc.compliance))
    depth = float(np.interp(r, tc.radius, tc.half_thickness))
    rho = r * math.sin(math.radians(20)) / 2
    a = hertz_half_width(300.0, rho, effective_modulus(E, NU, E, NU))
    c_pair = 2 * c1 + float(hertz_compliance(a, depth, depth, E, NU, E, NU))
    k_pair = 1e-3 / c_pair
    iso = iso6336_single_stiffness(z, z)
    assert abs(k_pair / iso["c_th"] - 1) < 0.05
    assert 12.0 < iso["c_prime"] < 14.0


@pytest.mark.slow
def test_seed_flexspline_tooth_converges() -> None:
    """FS tooth of seed-L80 on its 0.9 mm rim, refinement 0, 1, 2 (m/3, m/6, m/12): from level 1
    (the default) to 2 the stiffness at every load point changes by < 1 % (measured <= 0.4 %;
    level 0 to 1 up to 3 %).  The change is not monotone at every point: the load point sits on
    the flank's chords, which move with the mesh."""
    import strainwave
    from strainwave.io.config import load_preset
    from strainwave.load.compliance import design_compliance
    from strainwave.load.params import CIRCULAR_SPLINE_STEEL, FLEXSPLINE_STEEL

    r = strainwave.design(load_preset("seed-L80"))
    k = []
    for ref in (0, 1, 2):
        dc = design_compliance(
            r, 0.9, 68.0, FLEXSPLINE_STEEL, CIRCULAR_SPLINE_STEEL, refinement=ref
        )
        k.append(1e-3 / dc.flexspline.compliance)
    tip = [x[-1] for x in k]
    assert np.max(np.abs(k[2] / k[1] - 1)) < 0.01
    assert np.max(np.abs(k[2] / k[1] - 1)) < np.max(np.abs(k[1] / k[0] - 1))
    # a thin rim softens the tooth: the tip stiffness per unit width is well below a solid
    # tooth's (about 2 x 14 N/(mm*um)) and positive
    assert 5.0 < tip[1] < 60.0
