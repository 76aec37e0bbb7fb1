"""Issue 14, "solids fit to be made": the FS cup as made, the CS body, part names in every STEP
file, the STL at the documented tolerance, and ``strainwave cad`` running its checks with
progress on stderr.  One full ``run_cad`` of seed-L80 (module fixture) feeds most tests."""

from __future__ import annotations

import io
import json
import math
import re

import numpy as np
import pytest

pytest.importorskip("build123d")
pytest.importorskip("manifold3d")
pytest.importorskip("trimesh")

import trimesh

from strainwave.cad import cup, export, occ, solids
from strainwave.cad.command import run_cad
from strainwave.cad.profiles import bore_points
from strainwave.cad.progress import StepProgress

pytestmark = [pytest.mark.cad, pytest.mark.slow]  # a full CAD run: CI runs them

PARTS = (
    "circular_spline",
    "circular_spline_ruled",
    "circular_spline_planar",
    "flexspline",
    "flexspline_cup",
    "wave_generator",
)


@pytest.fixture(scope="module")
def run(tmp_path_factory, preset_result):
    r = preset_result("seed-L80")
    p = r.params
    out = tmp_path_factory.mktemp("made") / "out"
    lines: list[str] = []
    files = run_cad(p, r, out, progress=lambda d, t, w: lines.append(f"{d}/{t} {w}"))
    report = json.loads((out / "cad_checks.json").read_text())
    return p, r, out, files, report, lines


def _stl(out, name):
    return trimesh.load(str(out / f"{name}.stl"), file_type="stl")


def test_every_step_file_names_its_part(run):
    """The STEP product of each part file is the part name (read back by the XCAF reader and
    in the file text), not "Open CASCADE STEP translator 8.0"; the assembly's components are
    named circular_spline, flexspline, wave_generator."""
    _, _, out, files, _, _ = run
    steps = sorted(f for f in files if f.suffix == ".step")
    assert {f.stem for f in steps} == {*PARTS, "assembly"}
    for f in steps:
        text = f.read_text(errors="replace")
        products = re.findall(r"PRODUCT\('([^']*)'", text)
        assert "Open CASCADE" not in " ".join(products)
        names = export.step_product_names(f)
        if f.stem == "assembly":
            assert names[0] == "strainwave_assembly"
            assert sorted(names[1:]) == sorted(["circular_spline", "flexspline", "wave_generator"])
            assert sorted(set(products)) == sorted(
                {"strainwave_assembly", "circular_spline", "flexspline", "wave_generator"}
            )
        else:
            assert names == [f.stem] and products == [f.stem]


def _cylinder_sags(mesh, radius: float, tol: float = 2e-5):
    """Vertex radius deviations and chord sags (mm) of the STL edges lying on the cylinder
    ``radius`` (both ends within ``tol`` of it)."""
    v = mesh.vertices
    r = np.hypot(v[:, 0], v[:, 1])
    on = np.abs(r - radius) < tol
    e = mesh.edges_unique
    both = on[e[:, 0]] & on[e[:, 1]]
    mid = 0.5 * (v[e[both, 0]] + v[e[both, 1]])
    return np.abs(r[on] - radius), radius - np.hypot(mid[:, 0], mid[:, 1]), int(on.sum())


def test_stl_at_the_documented_tolerance_on_cylinders(run):
    """Every vertex of a cylindrical face lies on it (float32 STL: < 0.01 um) and every chord
    between two of them sags by at most the 5 um STL tolerance (was 73 um on the CS outer
    cylinder, 32 um on the FS bore, with the relative deflection of the build123d exporter)."""
    _, r, out, _, report, _ = run
    tol = export.STL_TOLERANCE
    c = cup.cup_shape(r)
    cylinders = {
        "circular_spline": [report["parts"]["circular_spline"]["outer_radius_mm"]],
        "circular_spline_planar": [report["parts"]["circular_spline"]["outer_radius_mm"]],
        "flexspline_cup": [c.bore, c.wall_outer, c.hub, c.centre_bore],
    }
    for name, radii in cylinders.items():
        mesh = _stl(out, name)
        for radius in radii:
            dev, sag, n = _cylinder_sags(mesh, radius)
            assert n > 100, (name, radius)
            assert dev.max() < 1e-5, (name, radius)
            assert sag.max() <= tol * (1 + 1e-3), (name, radius, sag.max())
            assert sag.min() > -1e-5


def test_stl_deformed_bore_within_tolerance(run):
    """The deformed FS bore is no cylinder: the STL edges on it in the open-end cap plane
    (z = L) sag from the exact bore curve (the kinematics, not OCC) by at most 5 um."""
    from scipy.spatial import cKDTree

    _, r, out, _, _, _ = run
    g = r.geometry
    mesh = _stl(out, "flexspline")
    v = mesh.vertices
    z = r.sections[0].axial_position
    exact = bore_points(g, r.curves[0], np.linspace(0, 2 * math.pi, 2_000_001), 0.0)
    tree = cKDTree(exact)
    top = np.abs(v[:, 2] - z) < 1e-4
    d_v, _ = tree.query(v[:, :2])
    on = top & (d_v < 1e-4)
    assert on.sum() > 300
    e = mesh.edges_unique
    both = on[e[:, 0]] & on[e[:, 1]]
    mid = 0.5 * (v[e[both, 0], :2] + v[e[both, 1], :2])
    d_m, _ = tree.query(mid)
    # the dense exact polyline (chord 0.16 um) overstates a distance by < 0.1 um
    assert d_m.max() <= export.STL_TOLERANCE + 1e-4, d_m.max()
    assert d_v[on].max() < 1e-4  # vertices on the B-spline bore: its interpolation error only


def test_stl_volume_close_to_step_volume(run):
    """STL volume within 0.1 % of the solid's (OCC) volume for every part (measured <= 5e-4:
    FS +4.9e-4, CS -1.2e-4; was -2.2 % / +1.1 %)."""
    _, _, out, _, report, _ = run
    for name in PARTS:
        v_stl = _stl(out, name).volume
        v = report["parts"][name]["volume_mm3"]
        assert abs(v_stl / v - 1) < 1e-3, (name, v_stl, v)


def test_flexspline_cup_as_made(run):
    """The undeformed cup: one valid solid whose OCC volume matches the closed form from its
    radii and the tooth-ring polygon area; it spans the hub bottom to the open end (z = L);
    the toothed rim is the undeformed FS (ra1 the largest radius); the diaphragm and hub
    defaults of docs/cad.md."""
    p, r, out, _, report, _ = run
    g = r.geometry
    c = cup.cup_shape(r)
    h = g.rf1 - g.neutral_radius
    assert c.bore == pytest.approx(g.neutral_radius - h)
    assert c.wall_outer == pytest.approx(c.bore + 0.8 * 2 * h)
    assert c.diaphragm == pytest.approx(2 * h)
    assert c.hub == pytest.approx(0.35 * g.neutral_radius)
    assert c.length == p.cup.cup_length and c.face_width == p.cup.face_width
    e = report["parts"]["flexspline_cup"]
    assert abs(e["relative_error"]) < 1e-6  # measured 1.4e-8
    # independent of the cup's own helpers: annuli + tooth ring (one tooth: the polygon of
    # the undeformed tooth, z1 times) in closed form
    shape = occ.read_step(out / "flexspline_cup.step")
    assert occ.count(shape, "solid") == 1 and occ.is_valid(shape)
    box = occ.bbox(shape)
    np.testing.assert_allclose(box[0, 2], -c.hub_thickness, atol=1e-6)
    np.testing.assert_allclose(box[1, 2], p.cup.cup_length, atol=1e-6)
    np.testing.assert_allclose(box[1, :2], [g.ra1, g.ra1], atol=1e-5)
    # the rim ring: 4 faces per tooth (two flanks, tip, root) + the 7 revolved + 2 caps
    assert e["faces"] == 4 * g.z1 + 7 + 2
    # the body without the teeth by a second, boolean route: OCC common with a cylinder just
    # below the roots equals the closed form with that circle as the ring
    rc = g.rf1 - 1e-3
    body = occ.common(shape, occ.cylinder((0.0, 0.0), rc, -50.0, 200.0))
    assert occ.volume(body) == pytest.approx(cup.cup_volume(c, math.pi * rc**2), rel=1e-7)


def test_cs_has_a_body(run):
    """The CS blank: outer radius 1.25 x the largest root radius rounded up to a whole mm
    (66 mm for seed-L80, a 13.5 mm wall instead of 1.5 mm), over the face width."""
    _, r, out, _, report, _ = run
    rf = max(s.profile.root_radius for s in r.sections)
    ro = report["parts"]["circular_spline"]["outer_radius_mm"]
    assert ro == math.ceil(1.25 * rf) == 66.0
    assert solids.default_outer_radius(r) == ro
    box = np.array(report["parts"]["circular_spline"]["bbox_mm"])
    np.testing.assert_allclose(box[1, :2], [ro, ro], atol=1e-6)
    b = r.params.cup.face_width
    np.testing.assert_allclose(box[1, 2] - box[0, 2], b, atol=1e-6)


def test_run_cad_checks_recorded(run):
    """The interference and section-clearance checks ran and agree with the design: no
    interference beyond the mesh resolution, the solids' clearance = the exact distance of the
    design's curves (the engine's backlash beside it, reported)."""
    _, _, _, _, report, lines = run
    ch = report["checks"]
    assert ch["interference"]["volume_mm3"]["circular_spline"] < 5e-3  # measured 9e-4
    sc = ch["section_clearance"]
    assert sc["ok"] and sc["compared"] >= 60 and sc["max_difference_mm"] < 5e-4
    assert sc["sections"] == [1, 5, 9]
    assert lines[-1].endswith("done") and lines[-1].startswith(lines[-1].split(" ")[0])


def test_cli_prints_checks_and_progress_lines(tmp_path, capsys):
    """``strainwave cad`` prints the check results on stdout and plain step lines on stderr
    (not a terminal); ``--no-check`` skips the checks."""
    from strainwave.cli import main

    args = ["cad", "--example", "seed-L80", "--teeth", "11"]
    assert main([*args, "--out", str(tmp_path / "a")]) == 0
    cap = capsys.readouterr()
    assert "interference flexspline x circular_spline" in cap.out
    assert "section clearance, sections 1, 5, 9" in cap.out and ": ok" in cap.out
    err = cap.err.strip().splitlines()
    assert len(err) > 10 and all(re.match(r"cad \[\d+/\d+\] ", ln) for ln in err)
    assert "\r" not in cap.err and err[-1].startswith("cad [") and " done " in err[-1]
    assert main([*args, "--out", str(tmp_path / "b"), "--no-check"]) == 0
    cap = capsys.readouterr()
    assert "interference" not in cap.out and "section clearance" not in cap.out
    assert "checks" not in json.loads((tmp_path / "b" / "cad_checks.json").read_text())


def test_progress_bar_on_a_terminal():
    class Tty(io.StringIO):
        def isatty(self):
            return True

    s = Tty()
    pr = StepProgress("cad", s)
    pr(1, 4, "building spatial CS")
    pr(4, 4, "done")
    text = s.getvalue()
    assert text.startswith("\rcad [") and text.endswith("\n") and text.count("\n") == 1
    plain = io.StringIO()
    StepProgress("cad", plain)(2, 5, "wrote x.step")
    assert re.fullmatch(r"cad \[2/5\] wrote x\.step \(\d+\.\d s\)\n", plain.getvalue())


#: Volumes and estimates (mm^3) of the seed-L80 run recorded before the issue-11 speed-ups
#: (cap faces without shape healing, sewing without cutting, vectorised arc sampling, the WG in
#: the second process): the solids and the independent estimates must not move.
RECORDED = {
    "circular_spline": (43169.110281257825, 43169.111128402605),
    "circular_spline_ruled": (43168.16146754672, 43168.161805863936),
    "circular_spline_planar": (43169.583450418555, 43169.583789997756),
    "flexspline": (3800.0746982869996, 3800.074391426371),
    "flexspline_cup": (30495.212798737055, 30495.212369864486),
    "wave_generator": (65145.90988489981, 65145.909763459735),
}


def test_speed_ups_leave_the_solids_unchanged(run):
    """OCC volume to 1e-9 (the adaptive integration's order of operations), the numpy estimate
    to 5e-11 (recorded with the shoelace as two BLAS dot products, whose cancellation left the
    section areas up to 3e-11 off and dependent on the BLAS thread count; the pairwise sum is
    within 5e-15 of the long-double shoelace: measured moves 6e-13 to 1.4e-11), the clearance
    check to 1e-9 mm of its recorded 0.00066 um (the solids against the exact distance of the
    design's curves; 0.0724 um against the engine's in-band backlash before that reference)."""
    _, _, _, _, report, _ = run
    for name, (vol, est) in RECORDED.items():
        e = report["parts"][name]
        assert e["volume_mm3"] == pytest.approx(vol, rel=1e-9), name
        assert e["estimate_mm3"] == pytest.approx(est, rel=5e-11), name
    diff = report["checks"]["section_clearance"]["max_difference_mm"]
    assert diff == pytest.approx(6.584624382020496e-07, abs=1e-9)
