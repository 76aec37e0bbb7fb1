"""Virtual balls on the STEP solid: the between-balls dimension of the CS, measured on a plane
section of the spatial CS read back from STEP, against :mod:`strainwave.inspection.balls`
(<= 0.5 um).  Uses the CAD adapter read-only; a 3-space sector keeps it short."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("build123d")

from strainwave.cad import occ, solids
from strainwave.inspection import balls

pytestmark = [pytest.mark.cad, pytest.mark.slow]


def _edge_polylines(edges, n: int = 4001) -> list[np.ndarray]:
    from OCP.BRepAdaptor import BRepAdaptor_Curve

    out = []
    for e in edges:
        c = BRepAdaptor_Curve(e)
        u = np.linspace(c.FirstParameter(), c.LastParameter(), n)
        out.append(np.array([[c.Value(x).X(), c.Value(x).Y()] for x in u]))
    return out


def _distance(c: np.ndarray, lines: list[np.ndarray]) -> float:
    """Distance from point c to the union of polylines (segments, not just vertices)."""
    best = math.inf
    for p in lines:
        a, b = p[:-1], p[1:]
        ab = b - a
        t = np.clip(np.einsum("ij,ij->i", c - a, ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
        best = min(best, float(np.hypot(*(a + t[:, None] * ab - c).T).min()))
    return best


def _virtual_ball(lines_r, lines_l, rho: float, lo: float, hi: float) -> tuple[float, float]:
    """Centre radius of a ball on the axis of space 0 touching the right-hand outline
    (bisection), and the left-hand distance minus rho there (the section's asymmetry)."""
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if _distance(np.array([0.0, mid]), lines_r) > rho:
            lo = mid  # still free: the space narrows outwards, move out
        else:
            hi = mid
    y = 0.5 * (lo + hi)
    return y, _distance(np.array([0.0, y]), lines_l) - rho


def test_virtual_balls_on_the_step_solid(seed80, tmp_path):
    r = seed80
    part = solids.build_circular_spline(r, "spatial", teeth=3)
    path = tmp_path / "cs.step"
    occ.write_step(part.shape, path)
    shape = occ.read_step(path)
    ms = balls.cs_ball_measurements(r)
    worst = 0.0
    for k in (1, 5, 9):
        s, m = r.section(k), ms[k - 1]
        rho = m.ball_diameter / 2
        edges = occ.section_edges(shape, s.axial_position)
        lines = _edge_polylines(edges)
        pitch = 2 * math.pi / r.geometry.z2
        near = []
        for p in lines:  # the outline of space 0 (and its tip corners)
            a = np.arctan2(p[:, 0], p[:, 1])
            keep = (np.abs(a) < pitch) & (np.hypot(*p.T) < s.profile.root_radius + 0.05)
            if keep.sum() > 1:
                near.append(p[keep])
        right = [p[p[:, 0] > -1e-9] for p in near if (p[:, 0] > -1e-9).sum() > 1]
        left = [p[p[:, 0] < 1e-9] for p in near if (p[:, 0] < 1e-9).sum() > 1]
        y, asym = _virtual_ball(right, left, rho, s.profile.tip_radius - rho, s.profile.root_radius)
        dim = 2 * y * balls.chord_factor(r.geometry.z2) - 2 * rho
        print(
            f"section {k}: solid {dim:.6f} mm, inspection {m.dimension:.6f} mm, "
            f"diff {(dim - m.dimension) * 1e3:+.3f} um, asymmetry {asym * 1e3:+.3f} um"
        )
        assert abs(asym) < 2.5e-4
        worst = max(worst, abs(dim - m.dimension))
    assert worst <= 5e-4  # 0.5 um, the acceptance
