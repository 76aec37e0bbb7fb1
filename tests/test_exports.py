"""The DXF / CSV profiles are as exact as they claim (issue 8): every vertex on the CS profile
and every chord within 0.05 um of it, for the DCTA conjugate and for an involute, checked on
the files re-read with ezdxf against ``profile.half_angle`` (not against the sampler)."""

import csv
import math

import numpy as np
import pytest

from strainwave.io import dxf

ezdxf = pytest.importorskip("ezdxf")

BOUND = 5e-5  # mm, 0.05 um


def _curve_distance(p, profile, side, r_lo, r_hi, n=801):
    """Distance (mm) of points ``p`` (k, 2) to the profile flank between radii r_lo..r_hi,
    against a dense polyline of the exact curve (its own chord error ~1e-12 mm)."""
    out = np.empty(len(p))
    for i, (pt, a, b) in enumerate(zip(p, r_lo, r_hi, strict=True)):
        pad = 0.5 * (b - a) + 1e-9
        r = np.linspace(max(a - pad, profile.tip_radius), min(b + pad, profile.root_radius), n)
        eta = profile.half_angle(r, side)
        q = np.stack([r * np.sin(side * eta), r * np.cos(side * eta)], axis=-1)
        ab = q[1:] - q[:-1]
        u = np.clip(np.einsum("ij,ij->i", pt - q[:-1], ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
        out[i] = np.min(np.hypot(*(pt - (q[:-1] + u[:, None] * ab)).T))
    return out


def _check_space(v, profile):
    """Flank vertices of a space-0 outline (x, y, bulge): on the profile and every chord's
    midpoint within BOUND of it.  Returns the worst vertex and chord-midpoint distances."""
    xy = v[:, :2]
    radius = np.hypot(xy[:, 0], xy[:, 1])
    assert np.all(radius >= profile.tip_radius - 1e-8)
    assert np.all(radius <= profile.root_radius + 1e-8)
    n_left = int(np.nonzero(v[:, 2] < 0)[0][0]) + 1  # the root arc starts at the last left vertex
    worst_v = worst_m = 0.0
    for side, pts in ((-1, xy[:n_left]), (1, xy[n_left:][::-1])):
        r = np.hypot(pts[:, 0], pts[:, 1])
        assert np.all(np.diff(r) > 0)  # tip -> root, radially monotone
        # vertices: the exact angle at their own radius (1e-9 mm CSV/DXF rounding)
        eta = profile.half_angle(r, side)
        d_v = np.abs(np.arctan2(pts[:, 0], pts[:, 1]) - side * eta) * r
        mid = 0.5 * (pts[1:] + pts[:-1])
        d_m = _curve_distance(mid, profile, side, r[:-1], r[1:])
        worst_v, worst_m = max(worst_v, d_v.max()), max(worst_m, d_m.max())
    return worst_v, worst_m, n_left


def _read_space(path):
    doc = ezdxf.readfile(path)
    assert doc.header["$INSUNITS"] == 4
    polys = [e for e in doc.modelspace().query("LWPOLYLINE") if e.dxf.layer == "CS_SPACE_FITTED"]
    assert len(polys) == 1 and polys[0].closed
    return np.array(polys[0].get_points("xyb"))


def _read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(r for r in fh if not r.startswith("#")))
    return np.array([[float(r["x_mm"]), float(r["y_mm"]), float(r["bulge"])] for r in rows])


def _section_files(result, k, tmp_path):
    s = result.section(k)
    d = dxf.write_section_dxf(s, tmp_path / f"s{k}.dxf", tooth_count=result.geometry.z2)
    c = dxf.write_section_profile_csv(s, tmp_path / f"s{k}.csv")
    return s, _read_space(d), _read_csv(c)


@pytest.mark.parametrize("k", [1, 3, 5])
def test_dcta_section_profile_files_follow_the_conjugate(dcta, tmp_path, k):
    """Before: 41 equal radial steps put the chords 2.4-3.2 um off the conjugate flank (2.6-5.1
    um from its envelope points).  Now every vertex and chord midpoint is within 0.05 um."""
    s, v, c = _section_files(dcta, k, tmp_path)
    assert v.shape == c.shape and np.max(np.abs(v - c)) < 1e-9  # the DXF holds the CSV values
    worst_v, worst_m, n_left = _check_space(v, s.profile)
    print(f"DCTA section {k}: {len(v)} vertices, vertex {worst_v * 1e3:.2g} um, chord "
          f"midpoint {worst_m * 1e3:.3f} um")  # fmt: skip
    assert worst_v <= 1e-8 and worst_m <= BOUND
    assert 2 * 41 <= len(v) <= 2000
    assert np.count_nonzero(v[:, 2]) == 2
    # the conjugate (envelope) points themselves lie on the exported outline to 0.05 um
    for side in (1, -1):
        e = s.envelope[side]
        pts = v[:n_left, :2] if side < 0 else v[n_left:, :2]
        ab = pts[1:] - pts[:-1]
        for p in e.points:
            u = np.clip(
                np.einsum("ij,ij->i", p - pts[:-1], ab) / np.einsum("ij,ij->i", ab, ab), 0, 1
            )
            assert np.min(np.hypot(*(p - (pts[:-1] + u[:, None] * ab)).T)) <= BOUND


@pytest.mark.parametrize("k", [1, 9])
def test_involute_section_profile_files_follow_the_involute(seed80, tmp_path, k):
    s, v, c = _section_files(seed80, k, tmp_path)
    assert v.shape == c.shape and np.max(np.abs(v - c)) < 1e-9
    worst_v, worst_m, n_left = _check_space(v, s.profile)
    assert worst_v <= 1e-8 and worst_m <= BOUND
    # the involute was already within the bound with 41 vertices per flank: unchanged
    assert n_left == 41 and len(v) == 82
    # the closed form of the involute, independent of the profile object
    prof = s.profile
    r = np.hypot(v[:, 0], v[:, 1])
    t = np.sqrt((r / prof.base_radius) ** 2 - 1)
    inv_a = math.tan(prof.pressure_angle) - prof.pressure_angle
    eta = prof.theta2_right + inv_a - (t - np.arctan(t))
    assert np.max(np.abs(np.abs(np.arctan2(v[:, 0], v[:, 1])) - eta) * r) < 1e-8


@pytest.mark.parametrize("which", ["dcta", "seed80"])
def test_ring_outline_is_every_space_rotated(which, request, tmp_path):
    r = request.getfixturevalue(which)
    prof, z2 = r.section(3).profile, r.geometry.z2
    dxf.write_ring_dxf(prof, z2, tmp_path / "ring.dxf")
    dxf.write_ring_csv(prof, z2, tmp_path / "ring.csv")
    doc = ezdxf.readfile(tmp_path / "ring.dxf")
    ring = [e for e in doc.modelspace().query("LWPOLYLINE") if e.dxf.layer == "CS_RING"]
    assert len(ring) == 1 and ring[0].closed
    v = np.array(ring[0].get_points("xyb"))
    assert np.max(np.abs(v - _read_csv(tmp_path / "ring.csv"))) < 1e-9
    m = len(dxf.space_vertices(prof)[0])
    assert v.shape[0] == z2 * m and 82 <= m <= 2000  # sane: no runaway refinement
    assert np.count_nonzero(v[:, 2]) == 2 * z2
    # space j is space 0 turned by 2 pi j / z2: its vertices at the same radii, on the profile
    radius = np.hypot(v[:, 0], v[:, 1])
    np.testing.assert_allclose(radius.reshape(z2, m), np.tile(radius[:m], (z2, 1)), atol=2e-9)
    j = z2 // 3
    block = v[j * m : (j + 1) * m]
    a = np.arctan2(block[:, 0], block[:, 1]) - 2 * math.pi * j / z2
    a = (a + math.pi) % (2 * math.pi) - math.pi
    rr = np.hypot(block[:, 0], block[:, 1])
    side = np.where(a > 0, 1, -1)
    eta = np.where(side > 0, prof.half_angle(rr, 1), prof.half_angle(rr, -1))
    assert np.max(np.abs(np.abs(a) - eta) * rr) < 1e-8


def test_chord_error_is_measured_within_the_stated_bound(dcta, seed80):
    for r in (dcta, seed80):
        for s in r.sections:
            assert dxf.flank_chord_error(s.profile) <= dxf.CHORD_ERROR_BOUND


def test_dxf_bytes_do_not_depend_on_the_python_hash_seed(tmp_path):
    """The section and ring DXF files of two fresh processes with different hash seeds are the
    same bytes (ezdxf keeps tables in dicts; nothing of ours iterates a set)."""
    import os
    import subprocess
    import sys

    script = (
        "import sys; from pathlib import Path\n"
        "from strainwave import design, load_preset\n"
        "from strainwave.io.dxf import write_ring_dxf, write_section_dxf\n"
        "r = design(load_preset('seed-L50'), extras=False)\n"
        "s = r.sections[-1]\n"
        "write_section_dxf(s, Path(sys.argv[1] + '_s.dxf'), tooth_count=r.geometry.z2)\n"
        "write_ring_dxf(s.profile, r.geometry.z2, Path(sys.argv[1] + '_ring.dxf'))\n"
    )
    for seed in ("1", "2"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        subprocess.run(
            [sys.executable, "-c", script, str(tmp_path / seed)], env=env, check=True, timeout=120
        )
    for kind in ("_s.dxf", "_ring.dxf"):
        a, b = ((tmp_path / f"{s}{kind}").read_bytes() for s in ("1", "2"))
        assert len(a) > 1000 and a == b, kind
