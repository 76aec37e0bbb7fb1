"""Load sharing (strainwave.load.sharing) against closed forms, and the seed-L80 rating."""

from __future__ import annotations

import math

import numpy as np
import pytest

from strainwave.load.sharing import Pairs, solve_linear, solve_sharing, torque_at

E, NU = 206_000.0, 0.3


def _pairs(n: int, gap, width, c_teeth, side=None) -> Pairs:
    one = np.ones(n)
    return Pairs(
        gap=np.asarray(gap, float) * one,
        side=one if side is None else side,
        lever=47.45 * one,
        width=np.asarray(width, float) * one,
        c_teeth=np.asarray(c_teeth, float) * one,
        section=np.arange(n) % 9 + 1,
        tooth=np.arange(n),
        phi=np.zeros(n),
        sin_alpha=0.34 * one,
        hertz_radius=20.0 * one,
        hertz_depth_fs=0.5 * one,
        hertz_depth_cs=0.6 * one,
        max_half_width=0.6 * one,
        root_factor=one,
    )


def test_equal_gaps_and_compliances_share_equally() -> None:
    p = _pairs(12, 0.002, 1.0, 5e-5)
    sol = solve_sharing(1e5, p, 2, E, NU, E, NU)
    assert np.ptp(sol.force) <= 1e-12 * sol.force.max()
    assert sol.force[0] == pytest.approx(1e5 / (2 * 12 * 47.45), rel=1e-12)


def test_rigid_teeth_zero_gap_closed_form() -> None:
    """Rigid teeth (c_teeth = 0), zero gaps, Hertz only, face widths w_k: every pair has the
    same line load, so F_k = T w_k / (waves L sum w) (the model's closed form), to 1 %."""
    w = np.array([0.5, 1.0, 1.0, 2.0, 1.5, 0.25])
    p = _pairs(6, 0.0, w, 0.0)
    T = 2e5
    sol = solve_sharing(T, p, 2, E, NU, E, NU)
    ref = T * w / (2 * 47.45 * w.sum())
    assert np.max(np.abs(sol.force / ref - 1)) < 0.01


def test_linear_gaps_closed_form_and_equilibrium() -> None:
    """Gaps g_i = i * g0 with one compliance c: the loaded pairs are the first n with
    F_i = (L theta - g_i)/c; theta from T = L sum F (closed form), checked by bisection."""
    g0, c, L = 1e-3, 2e-5, 47.45
    gap = g0 * np.arange(10)
    for T in (1e3, 3e4, 4e5):
        th, f = solve_linear(T, gap, np.ones(10), np.full(10, L), np.full(10, c), 1)
        lo, hi = 0.0, 1.0
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (
                (mid, hi)
                if torque_at(mid, gap, np.ones(10), np.full(10, L), np.full(10, c)) < T
                else (lo, mid)
            )
        assert th == pytest.approx(lo, rel=1e-9)
        n = int(np.count_nonzero(f > 0))
        th_cf = (T * c / L + np.sum(gap[:n])) / (n * L)
        assert th == pytest.approx(th_cf, rel=1e-12)
        assert abs(L * f.sum() - T) / T < 1e-12


def test_interference_preload_cancels_at_zero_torque() -> None:
    """Symmetric interference on both flanks: no net torque at theta = 0, and a small torque
    gives a small wind-up (the preloaded pairs unload on one flank, load on the other)."""
    p = _pairs(4, -0.002, 1.0, 5e-5, side=np.array([1.0, 1.0, -1.0, -1.0]))
    assert torque_at(0.0, p.gap, p.side, p.lever, p.c_teeth) == 0.0
    th, f = solve_linear(10.0, p.gap, p.side, p.lever, p.c_teeth / p.width, 1)
    assert abs(np.sum(p.side * p.lever * f) - 10.0) < 1e-9
    assert abs(th) < 1e-6


# --- the seed-L80 rating (one shared computation) ------------------------------------------


@pytest.fixture(scope="module")
def seed_rating():
    pytest.importorskip("skfem")
    import strainwave
    from strainwave.io.config import load_preset
    from strainwave.load.params import load_params_from_dict
    from strainwave.load.rating import rate

    r = strainwave.design(load_preset("seed-L80"))
    lp = load_params_from_dict({"torque_Nm": [10, 25, 50, 100, 200], "phases": 2})
    return r, rate(r, lp)


def test_equilibrium_at_every_torque(seed_rating) -> None:
    _, R = seed_rating
    for v in (R.spatial, R.planar):
        for c in v.cases:
            for sol in c.solutions:
                assert sol.equilibrium_error < 1e-6


def test_loaded_teeth_monotone_and_stiffening(seed_rating) -> None:
    """Loaded teeth non-decreasing in torque; K1 < K2 < K3 (spatial seed-L80)."""
    _, R = seed_rating
    teeth = [c.summary["loaded_teeth"] for c in R.spatial.cases]
    assert teeth == sorted(teeth) and teeth[-1] > teeth[0]
    s = R.spatial.stiffness
    assert s["K1"] < s["K2"] < s["K3"]
    assert 0 < s["T1"] < s["T2"]


def test_spatial_carries_200Nm_with_lower_peak_line_load_than_planar(seed_rating) -> None:
    """At 200 N*m the spatial design's peak line load and contact pressure are below the
    planar one's (seed-L80: about 98 vs 305 N/mm, 121 vs 377 MPa)."""
    _, R = seed_rating
    sp, pl = R.spatial.cases[-1].summary, R.planar.cases[-1].summary
    assert sp["torque_Nm"] == 200.0
    assert sp["max_line_load_N_per_mm"] < pl["max_line_load_N_per_mm"]
    assert sp["max_contact_pressure_MPa"] < pl["max_contact_pressure_MPa"]
    assert sp["root_stress_MPa"] < pl["root_stress_MPa"]


def test_ring_bending_cos2_closed_form(seed_rating) -> None:
    """w = w0 cos 2phi: ring bending at the root fibre y = rf1 - r_m is +-3 E y w0 / r_m^2."""
    from strainwave.load.flexspline import ring_bending

    r, _ = seed_rating
    g = r.geometry
    y = g.rf1 - g.neutral_radius
    s = r.sections[0]
    smax, smin = ring_bending(r.curves[0], E, y, 2)
    ref = 3 * E * y * s.w0 / g.neutral_radius**2
    assert smax == pytest.approx(ref, rel=0.02)
    assert -smin == pytest.approx(ref, rel=0.02)


def test_three_slope_fit_recovers_its_model() -> None:
    from strainwave.load.stiffness import fit_three_slope, three_slope

    t = np.linspace(1, 100, 30)
    th = three_slope(t, 20.0, 60.0, 1e3, 2e3, 3e3)
    f = fit_three_slope(t, th)
    assert f["K1"] == pytest.approx(1e3, rel=0.05) and f["K3"] == pytest.approx(3e3, rel=0.05)
    assert math.isfinite(f["rms"])
