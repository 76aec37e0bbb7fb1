"""Tests of the CAD adapter (``strainwave[cad]``): solids, checks, export, interference and
clearance against the design engine.  Every test is marked ``cad``; FreeCAD ones also
``freecad``.  Sector models (``teeth=K``) keep the run short; one full 202-tooth CS is built."""

from __future__ import annotations

import math
import shutil
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("build123d")
pytest.importorskip("manifold3d")
pytest.importorskip("trimesh")

from strainwave.cad import CadError, checks, cup, export, occ, profiles, solids
from strainwave.cad.command import run_cad
from strainwave.cad.profiles import (
    SamplingParams,
    cs_loop,
    tooth_material_angles,
)
from strainwave.design import design
from strainwave.io.config import load_preset

pytestmark = [pytest.mark.cad, pytest.mark.slow]  # minutes: CI runs them

K = 11  # teeth of the meshing-sector models
TEETH = np.arange(-(K // 2), K // 2 + 1)


@pytest.fixture(scope="module")
def l80():
    p = load_preset("seed-L80")
    return p, design(p)


@pytest.fixture(scope="module")
def l50():
    p = load_preset("seed-L50")
    return p, design(p)


@pytest.fixture(scope="module")
def sector80(l80):
    r = l80[1]
    return {
        "cs": solids.build_circular_spline(r, "spatial", teeth=K),
        "ruled": solids.build_circular_spline(r, "ruled", teeth=K),
        "planar": solids.build_circular_spline(r, "planar", teeth=K),
        "fs": solids.build_flexspline(r, teeth=K),
    }


@pytest.fixture(scope="module")
def full_cs(l80, tmp_path_factory):
    part = solids.build_circular_spline(l80[1], "spatial")
    path = tmp_path_factory.mktemp("full") / "circular_spline.step"
    occ.write_step(part.shape, path)
    return part, path


def test_import_strainwave_does_not_load_cad_stack():
    code = (
        "import sys, strainwave, strainwave.design, strainwave.io.config;"
        "bad=[m for m in ('OCP','build123d','trimesh','manifold3d') if m in sys.modules];"
        "print(bad); raise SystemExit(1 if bad else 0)"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout


def test_tooth_placement_wg_zero_centres_tooth0_in_space0(l80, sector80):
    r = l80[1]
    g = r.geometry
    # phi_H = -(z1/z2) phi for tooth 0, and tooth i advances by one FS pitch
    phi = tooth_material_angles(g.z1, g.z2, 0.3, [0, 3])
    assert phi[0] == pytest.approx(-(g.z2 / g.z1) * 0.3)
    assert phi[1] - phi[0] == pytest.approx(3 * 2 * math.pi / g.z1)
    # at WG angle 0 tooth 0 sits symmetrically in space 0: equal clearance both sides
    sc = checks.section_clearance(r, sector80["fs"].shape, sector80["cs"].shape, 5, [0])
    assert sc.clearance[1][0] == pytest.approx(sc.clearance[-1][0], abs=2e-6)
    assert sc.clearance[1][0] > 0


def test_flank_bspline_matches_involute(l80):
    """17 interpolation points: the CS flank edge deviates < 0.05 um from the involute."""
    from OCP.BRepAdaptor import BRepAdaptor_Curve

    prof = l80[1].sections[4].profile
    spec = cs_loop(prof, 202, [0], prof.root_radius + 1.5, SamplingParams())[1]
    e = occ.edge(spec, 0.0)
    from OCP.TopoDS import TopoDS

    c = BRepAdaptor_Curve(TopoDS.Edge(e))
    u = np.linspace(c.FirstParameter(), c.LastParameter(), 1001)
    p = np.array([[c.Value(x).X(), c.Value(x).Y()] for x in u])
    R = np.hypot(*p.T)
    ang = np.arctan2(p[:, 0], p[:, 1])
    dev = prof.base_radius * np.abs(-prof.half_angle(R, -1) - ang)
    assert dev.max() < 5e-5


@pytest.mark.parametrize("name", ["cs", "ruled", "planar", "fs"])
def test_sector_solids_valid_closed_volume(sector80, name):
    chk = checks.check_solid(sector80[name])
    assert chk.valid and chk.closed and chk.solids == 1
    assert abs(chk.relative_error) < 1e-5  # acceptance 1e-3; measured ~1e-7
    # one face per flank, root and tip: 4 per tooth + closure and caps
    assert chk.faces == 4 * K + 6


def test_full_cs_and_step_roundtrip(full_cs):
    part, path = full_cs
    chk = checks.check_solid(part)
    assert chk.valid and chk.closed and chk.solids == 1
    assert chk.faces == 4 * 202 + 3 + 1  # ring faces + cylinder + 2 caps (+ seam-split cylinder)
    assert abs(chk.relative_error) < 1e-5  # acceptance 1e-3; measured ~1e-7
    rt = checks.step_roundtrip(part.shape, path)
    assert rt["solids"] == 1
    assert abs(rt["volume_relative_error"]) < 1e-6
    assert rt["bbox_max_error"] < 1e-4


@pytest.mark.freecad
def test_freecad_opens_step_with_same_volume(full_cs):
    if shutil.which("freecadcmd") is None:
        pytest.skip("freecadcmd not installed (apt-get install freecad)")
    part, path = full_cs
    fc = checks.freecad_volume(path)
    assert fc["solids"] == 1 and fc["valid"]
    assert fc["volume"] == pytest.approx(occ.volume(part.shape), rel=1e-4)


def test_flexspline_and_wave_generator_full(l80):
    r = l80[1]
    wg = solids.build_wave_generator(r)
    chk = checks.check_solid(wg)
    assert chk.ok
    fs = solids.build_flexspline(r, teeth=3, wg_angle=math.radians(10.0))
    assert checks.check_solid(fs).ok


def test_interference_spatial_zero_and_turned_positive(l80, sector80):
    cs, fs = sector80["cs"].shape, sector80["fs"].shape
    mesh0 = checks.mesh_interference(fs, cs)["volume"]
    assert mesh0 < 1e-4  # mm^3: resolution bound of the 0.2 um mesh, see docs/cad.md
    turned = solids.build_flexspline(l80[1], teeth=K, extra_rotation=math.radians(0.02)).shape
    mesh1 = checks.mesh_interference(turned, cs)["volume"]
    exact1 = checks.exact_interference(turned, cs)
    assert exact1 > 0.1
    assert mesh1 == pytest.approx(exact1, rel=0.02)


def test_interference_planar_l50_positive(l50):
    r = l50[1]
    fs = solids.build_flexspline(r, teeth=K).shape
    planar = solids.build_circular_spline(r, "planar", teeth=K).shape
    spatial = solids.build_circular_spline(r, "spatial", teeth=K).shape
    v_pl = checks.mesh_interference(fs, planar)["volume"]
    v_sp = checks.mesh_interference(fs, spatial)["volume"]
    assert v_pl > 0.1
    assert v_sp < 1e-3 * v_pl


@pytest.mark.parametrize("section", [3, 5, 7])
def test_section_clearance_matches_core_backlash(l80, sector80, section):
    r = l80[1]
    """The exact OCC distance between the FS and CS section edges of the solids against the
    design's own backlash (results, not a recomputation).  At WG angle 0 tooth i has the
    material angle 2 pi i / z1 = i * 0.9 deg, a multiple of the 0.05 deg backlash step, so the
    teeth sit exactly on the result's phi grid."""
    r = l80[1]
    sc = checks.section_clearance(r, sector80["fs"].shape, sector80["cs"].shape, section, TEETH)
    idx = np.rint((sc.phi - r.phi[0]) / (r.phi[1] - r.phi[0])).astype(int)
    np.testing.assert_allclose(r.phi[idx], sc.phi, atol=1e-12)
    for side in (1, -1):
        grid = r.sections[section - 1].flanks[side].backlash[idx]
        assert np.all(np.isfinite(grid))  # the 11 teeth around the major axis are engaged
        # 0.5 um: the B-spline flanks and the sampled section edges (docs/cad.md)
        np.testing.assert_allclose(sc.clearance[side], np.maximum(grid, 0.0), atol=5e-4)


def _ruled_theta_offset(r, section: int, side: int) -> float:
    """r_b2 (theta2 on the straight line between the end sections - the section's own theta2),
    mm: the backlash the ruled CS adds to the spatial one in ``section`` when every section
    profile is an involute of the same base circle with the same tip and root radii (then the
    ruled flank at a radius is the spatial one turned by that angle)."""
    s1, sn, s = r.sections[0], r.sections[-1], r.sections[section - 1]
    f = (s1.axial_position - s.axial_position) / (s1.axial_position - sn.axial_position)
    line = (1 - f) * s1.profile.theta2(side) + f * sn.profile.theta2(side)
    return s.profile.base_radius * (line - s.profile.theta2(side))


@pytest.mark.parametrize("section", [3, 5, 7])
def test_ruled_vs_spatial_profiles_and_solids_agree(l80, sector80, section):
    r = l80[1]
    # the premise of the closed form: one base circle, equal tip / root radii in all sections
    assert len({s.profile.base_radius for s in r.sections}) == 1
    assert len({(s.profile.tip_radius, s.profile.root_radius) for s in r.sections}) == 1
    a = checks.section_clearance(r, sector80["fs"].shape, sector80["cs"].shape, section, TEETH)
    b = checks.section_clearance(r, sector80["fs"].shape, sector80["ruled"].shape, section, TEETH)
    for side in (1, -1):
        d = checks.ruled_backlash_difference(r, section, a.phi, side)
        assert np.abs(d["spatial_check"]).max() < 1e-6  # the same kernel: polyline error only
        on_solids = b.clearance[side] - a.clearance[side]
        np.testing.assert_allclose(on_solids, d["difference"], atol=1e-4)
        # independent value from the section theta2 values alone (section 5: about 0.5 um, not
        # the paper's 2.7 um); 0.01 um: the polyline interpolation of both flanks
        expected = _ruled_theta_offset(r, section, side)
        fin = np.isfinite(d["difference"])
        assert fin.sum() >= K - 2
        np.testing.assert_allclose(d["difference"][fin], expected, atol=1e-5)
        assert expected > 0  # theta2(l) is concave: the chord lies above it


def test_run_cad_writes_files_and_is_atomic(l80, tmp_path, monkeypatch):
    p, r = l80
    seen = []
    files = run_cad(p, r, tmp_path / "out", teeth=3, progress=lambda d, t, s: seen.append(d))
    names = {f.name for f in files}
    for n in (
        "circular_spline",
        "circular_spline_ruled",
        "circular_spline_planar",
        "flexspline",
        "wave_generator",
    ):
        assert f"{n}.step" in names and f"{n}.stl" in names
    assert "assembly.step" in names
    assert all(f.exists() and f.stat().st_size > 0 for f in files)
    assert seen[-1] == max(seen) > 0
    assert sorted(x.name for x in (tmp_path / "out").iterdir()) == sorted(names)
    asm = occ.read_step(tmp_path / "out" / "assembly.step")
    assert occ.count(asm, "solid") == 3

    def boom(*a, **k):
        raise RuntimeError("Standard_Failure")

    monkeypatch.setattr("strainwave.cad.command.build_flexspline", boom)
    with pytest.raises(CadError, match="building deformed FS failed"):
        run_cad(p, r, tmp_path / "fail", teeth=3)
    assert list((tmp_path / "fail").iterdir()) == []


def test_run_cad_rejects_bad_options(l80, tmp_path):
    """Bad CAD inputs are InputErrors naming the parameter (not a CLI option), before any
    file is written; the CLI maps them to exit 2."""
    from dataclasses import replace

    from strainwave.cad.entry import run_cad_checked
    from strainwave.errors import InputError

    p, r = l80
    for bad in (0, -1, r.geometry.z1):
        with pytest.raises(InputError, match=r"^teeth: ") as exc:
            run_cad(p, r, tmp_path / "a", teeth=bad)
        assert exc.value.parameter == "teeth" and "--" not in str(exc.value)
    for bad in (math.nan, math.inf):
        with pytest.raises(InputError, match=r"^wg_angle_deg: must be finite"):
            run_cad_checked(p, r, tmp_path / "b", wg_angle_deg=bad)
    with pytest.raises(InputError, match=r"^teeth: "):
        run_cad_checked(p, r, tmp_path / "c", teeth=2.5)
    low = replace(p, cup=replace(p.cup, circular_spline_outer_radius=52.0))
    with pytest.raises(InputError, match=r"^cup\.circular_spline_outer_radius_mm: got 52 mm"):
        run_cad_checked(low, r, tmp_path / "d", teeth=3)
    with pytest.raises(InputError, match="outer radius"):
        solids.build_circular_spline(r, "spatial", teeth=3, outer_radius=52.0)
    assert not any((tmp_path / d).exists() for d in "abcd")


@pytest.mark.parametrize(
    ("args", "parameter"),
    [(["--wg-angle", "nan"], "wg_angle_deg"), (["--teeth", "200"], "teeth")],
)
def test_cli_cad_input_errors_exit_2_before_any_file(tmp_path, capsys, args, parameter):
    from strainwave.cli import main

    out = tmp_path / "out"
    assert main(["cad", "--example", "seed-L80", "--out", str(out), *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "internal error" not in err[0]
    assert parameter in err[0] or ("--" + parameter.split("_")[0]) in err[0]
    assert not out.exists()


def test_interference_verdict_falls_back_on_the_exact_sector_common():
    """The full-mesh screen above its resolution is interference unless the exact OCC common
    of 11-tooth sector solids (computed only then) is nil (a design in contact over a large area:
    the S tooth overlaps its 5 um meshes by 3 mm^3 with an exact sector common of 4e-6)."""
    from strainwave.cad.entry import summary_lines

    def report(volume, exact):
        inter = {
            "resolution_mm3": 2e-2,
            "deflection_mm": 5e-3,
            "volume_mm3": {"circular_spline": volume},
        }
        if exact is not None:
            inter["sector_teeth"] = 11
            inter["sector_common_mm3"] = exact
        return {"parts": {}, "checks": {"interference": inter}}

    line = summary_lines(report(9e-4, None))[0]
    assert line.endswith("none (below the mesh resolution)")
    assert summary_lines(report(3.04, 3.8e-6))[0].endswith("11-tooth sectors 3.8e-06 mm^3)")
    assert summary_lines(report(3.04, 0.35))[0].endswith("INTERFERENCE")
    assert summary_lines(report(3.04, None))[0].endswith("INTERFERENCE")


def _loops(r):
    geom = r.geometry
    samp = solids._for_profile(geom, profiles.DEFAULT_SAMPLING)
    curves, _ = solids._section_curves(r)
    geoms = solids.fs_geometries(r)[::-1]
    out = [profiles.fs_loop(geoms[0], curves[0], 0.0, None, samp)]
    out.append(profiles.bore_loop(geom, curves[-1], 0.0, samp))
    out.append(profiles.cs_loop(r.sections[0].profile, geom.z2, None, 66.0, samp))
    out.append(profiles.cs_loop(r.sections[4].profile, geom.z2, list(range(-5, 6)), 66.0, samp))
    out.append(profiles.cs_outer_loop(66.0))
    out.append(profiles.circle_loop(np.array([1.0, -2.0]), 7.5))
    return out


# issue 11 (strainwave cad <= 12 s): the fast paths against the straightforward results


def test_sample_counts_equal_the_per_edge_counts(l80):
    """The sample counts computed for the edges of one kind and point count at once are those
    of :func:`profiles._sample_count` edge by edge (so the polygons are the same points)."""
    for lp in _loops(l80[1]):
        assert profiles._sample_counts(lp, 64) == [profiles._sample_count(e, 64) for e in lp]


def test_loop_area_is_the_exact_shoelace_of_its_polygon(l80):
    """The pairwise sum of cross products equals the long-double shoelace of the same polygon
    to 1e-13 (the two BLAS dot products it replaces were 3e-11 off on these rings); the
    polygon's area of a circle is the circle's to the chord deficit."""
    for lp in _loops(l80[1]):
        p = profiles.loop_points(lp)
        x, y = p[:, 0].astype(np.longdouble), p[:, 1].astype(np.longdouble)
        exact = abs(np.sum(x * np.roll(y, -1) - y * np.roll(x, -1))) / 2
        assert abs(profiles.loop_area(lp) - float(exact)) <= 1e-13 * float(exact)
    # ~5 um chords on r = 7.5 mm: the polygon lacks ~2 pi c^2 / 12 = 1.3e-5 mm^2 (7e-8)
    assert profiles.loop_area(profiles.circle_loop(np.zeros(2), 7.5)) == pytest.approx(
        np.pi * 7.5**2, rel=1.5e-7
    )
    for lp in _loops(l80[1]):  # the sense: the vertex polygon's signed area
        q = np.vstack([e.points for e in lp])
        signed = np.sum(q[:, 0] * np.roll(q[:, 1], -1) - q[:, 1] * np.roll(q[:, 0], -1))
        assert profiles.loop_is_ccw(lp) == (signed > 0)


@pytest.mark.parametrize("name", ["planar", "fs", "cup", "wg"])
def test_orient_by_volume_is_the_classified_orientation(l80, name):
    """``with_volume``: the solid oriented by the sign of its volume is the solid that
    ``BRepLib::OrientClosedSolid`` gives (same orientation, same volume to the last bit), and
    the volume kept in the part is :func:`occ.volume` of it."""
    build = {
        "planar": lambda **k: solids.build_circular_spline(l80[1], "planar", **k),
        "fs": lambda **k: solids.build_flexspline(l80[1], **k),
        "cup": lambda **k: cup.build_flexspline_cup(l80[1], **k),
        "wg": lambda **k: solids.build_wave_generator(l80[1], **k),
    }[name]
    a, b = build(), build(with_volume=True)
    assert a.volume is None and b.volume is not None and b.volume > 0
    assert a.shape.Orientation() == b.shape.Orientation()
    assert occ.volume(a.shape) == b.volume == occ.volume(b.shape)
    assert occ.is_valid(b.shape)


def test_orient_by_volume_reverses_an_inside_out_solid(l80):
    part = solids.build_circular_spline(l80[1], "planar", teeth=3)
    vol = occ.volume(part.shape)
    part.shape.Reverse()
    assert occ.volume(part.shape) == -vol
    assert occ.orient_by_volume(part.shape) == vol
    assert occ.volume(part.shape) == vol


def _step_graph(path):
    """The entities of a STEP file as a multiset of structural hashes (an entity's text with
    each reference replaced by the hash of the entity it names): equal for two files that
    differ only in the numbering and the order of their entities."""
    import collections
    import hashlib
    import re

    text = path.read_bytes()
    body = text[text.index(b"DATA;") + 5 : text.rindex(b"ENDSEC;")]
    # the writer numbers the usage occurrences on from its previous assembly in the process
    body = re.sub(
        rb"NEXT_ASSEMBLY_USAGE_OCCURRENCE\('\d+'", b"NEXT_ASSEMBLY_USAGE_OCCURRENCE('n'", body
    )
    ents = {int(m[1]): export._squeeze(m[2]) for m in export._ENTITY.finditer(body)}
    memo: dict[int, bytes] = {}

    def h(i):
        if i not in memo:
            t = export._REF.sub(
                lambda m: m[0] if m[1] is None else b"<" + h(int(m[1])) + b">", ents[i]
            )
            memo[i] = hashlib.sha1(t).hexdigest().encode()
        return memo[i]

    for i in sorted(ents, reverse=True):  # references point forward: shallow recursion
        h(i)
    return collections.Counter(memo.values())


@pytest.mark.parametrize("preset", ["seed-L80", "seed-L80-four-roller"])
def test_assembly_from_part_files_is_the_xcaf_assembly(preset, tmp_path):
    """The assembly made from the part files (renumbered, structure and colours added) is the
    entity graph the XCAF writer makes from the shapes (a single solid and a compound of four
    rollers), and reads back with its names, its solids and their volumes."""
    from strainwave.cad.command import ASSEMBLY, PART_COLOURS

    r = design(load_preset(preset))
    shapes = {
        "circular_spline": solids.build_circular_spline(r, "spatial", teeth=3).shape,
        "flexspline": solids.build_flexspline(r, teeth=3).shape,
        "wave_generator": solids.build_wave_generator(r).shape,
    }
    for n, s in shapes.items():
        export.write_step(s, tmp_path / f"{n}.step", n)
    export.write_assembly(shapes, tmp_path / "xcaf.step", PART_COLOURS)
    parts = {n: tmp_path / f"{n}.step" for n in ASSEMBLY}
    tols = {n: export.shape_tolerances(s) for n, s in shapes.items()}
    export.write_assembly_from_steps(parts, tmp_path / "merged.step", tols, PART_COLOURS)
    assert _step_graph(tmp_path / "merged.step") == _step_graph(tmp_path / "xcaf.step")
    text = (tmp_path / "merged.step").read_text()
    for k, n in enumerate(ASSEMBLY):  # as the writer numbers them in a new process
        assert f"NEXT_ASSEMBLY_USAGE_OCCURRENCE('{k + 1}','{n}','',#5," in text
    names = export.step_product_names(tmp_path / "merged.step")
    assert names == ["strainwave_assembly", *ASSEMBLY]
    back = occ.read_step(tmp_path / "merged.step")
    assert occ.count(back, "solid") == sum(occ.count(s, "solid") for s in shapes.values())
    vol = sum(occ.volume(s) for s in shapes.values())
    assert occ.volume(back) == pytest.approx(vol, rel=1e-9)
    with pytest.raises(CadError, match="predefined STEP colour"):
        export.write_assembly_from_steps(
            parts, tmp_path / "red.step", tols, {"flexspline": (1.0, 0.0, 0.0)}
        )
    with pytest.raises(CadError, match="not the part file of 'flexspline'"):
        export.write_assembly_from_steps(
            {"flexspline": parts["circular_spline"]}, tmp_path / "x", tols
        )


def test_shift_refs_is_the_plain_substitution(tmp_path):
    """The reference renumbering (empty strings set aside) is the plain substitution: on a part
    file, and on strings that hold ``#`` and escaped quotes."""
    text = b"#5 = X('a #3 b','',#12,(#7,#999));\n#6 = Y('it''s #5','''',#10,'');\n"
    assert export._shift_refs(text, 5, 1000, 95) == export._shift_refs_plain(text, 5, 1000, 95)
    assert b"'a #3 b'" in export._shift_refs(text, 5, 1000, 95)
    assert b"#1094" in export._shift_refs(text, 5, 1000, 95)
    with pytest.raises(CadError, match="outside"):
        export._shift_refs(text, 8, 1000, 1)
    r = design(load_preset("seed-L80"))
    export.write_step(solids.build_flexspline(r, teeth=3).shape, tmp_path / "f.step", "flexspline")
    f = export._PartFile(tmp_path / "f.step", "flexspline")
    assert export._shift_refs(f.geometry, 15, f.count, 4321) == export._shift_refs_plain(
        f.geometry, 15, f.count, 4321
    )


def test_run_cad_in_workers_is_the_run_in_one_process(l80, tmp_path):
    """Tasks in 3 worker processes write what one process writes: the same files, STEP files
    equal but for their time stamp, STL files and cad_checks.json (but its timings) equal."""
    import json
    import re

    p, r = l80
    one = run_cad(p, r, tmp_path / "one", teeth=3, jobs=1)
    three = run_cad(p, r, tmp_path / "three", teeth=3, jobs=3)
    assert [f.name for f in one] == [f.name for f in three]
    for a, b in zip(one, three, strict=True):
        x, y = a.read_bytes(), b.read_bytes()
        if a.suffix == ".step":
            x, y = (re.sub(rb"FILE_NAME\([^;]*;", b"", t, count=1) for t in (x, y))
        if a.name == "cad_checks.json":
            x, y = (json.loads(t) for t in (x, y))
            for d in (x, y):
                d["checks"]["interference"].pop("seconds")
        assert x == y, a.name


def test_run_cad_reports_a_dead_worker_and_leaves_nothing(l80, tmp_path, monkeypatch):
    """A worker process that dies (here: exits in the middle of the WG) is a CadError of the
    run, the other workers are ended and the output directory stays empty."""
    import os

    from strainwave.cad import command

    make = command._make_part

    def dying(name, *a, **k):
        if name == "wave_generator":
            os._exit(3)
        return make(name, *a, **k)

    monkeypatch.setattr(command, "_make_part", dying)
    p, r = l80
    with pytest.raises(CadError, match="worker process died"):
        run_cad(p, r, tmp_path / "out", teeth=3, jobs=2)
    assert list((tmp_path / "out").iterdir()) == []
