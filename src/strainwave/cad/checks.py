"""Checks on the solids: validity, volume against an independent estimate, STEP round trip,
FreeCAD import, FS-CS interference and clearance in transverse sections.

All lengths in mm, volumes in mm^3, clearances in mm (reported in um by the callers).
"""

from __future__ import annotations

import json
import math
import os
import pathlib
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..analysis.backlash import backlash_curves
from ..conventions import FloatArray
from ..design import DesignResult, fs_flanks
from . import CadError, occ
from .profiles import polar, ruled_profile_points, tooth_material_angles
from .solids import Part, fs_geometries

__all__ = [
    "SolidCheck",
    "volume_estimate",
    "check_solid",
    "step_roundtrip",
    "freecad_volume",
    "mesh_interference",
    "exact_interference",
    "SectionClearance",
    "section_clearance",
    "core_backlash",
    "design_distance",
    "DESIGN_DISTANCE_SAMPLES",
    "ruled_backlash_difference",
    "PolylineFlankProfile",
    "MESH_DEFLECTION",
    "SCREEN_DEFLECTION",
]

#: Linear deflection of the interference meshes (mm).  Chords of a concave face can bulge
#: into the gap by at most this much, which bounds a spurious overlap (see docs/cad.md).
MESH_DEFLECTION = 2e-4
#: Coarser deflection (mm) for screening the full 200/202-tooth models within the 5 s budget
#: (meshing the full FS at 1 um takes 3.3 s alone); the exact or fine checks then run on the
#: meshing sectors.
SCREEN_DEFLECTION = 2e-3


@dataclass(frozen=True)
class SolidCheck:
    """Result of :func:`check_solid`: ``valid`` (BRepCheck), ``closed`` (every shell closed),
    ``solids`` (count), ``volume`` (OCC, tolerance ``occ.VOLUME_TOLERANCE``), ``estimate``
    (polygon areas integrated along z), ``relative_error`` = volume / estimate - 1.
    ``expected_solids``: the part's solid count (several for the rollers or discs of a wave
    generator; each solid is then checked valid and closed)."""

    name: str
    valid: bool
    closed: bool
    solids: int
    faces: int
    volume: float
    estimate: float
    expected_solids: int = 1

    @property
    def relative_error(self) -> float:
        """Volume of the solid over the independent estimate, minus 1."""
        return self.volume / self.estimate - 1.0

    @property
    def ok(self) -> bool:
        """True when the part is valid, closed, has its solids and the expected volume."""
        return (
            self.valid
            and self.closed
            and self.solids == self.expected_solids
            and abs(self.relative_error) < 1e-3
        )


def volume_estimate(part: Part) -> float:
    """Independent volume estimate (mm^3): the polygon areas of the section loops (sampled in
    numpy, not by OCC) integrated along z.  Ruled parts: the area is quadratic in z (points move
    linearly), so Simpson's rule on the end and mid areas is exact.  Lofted parts: composite
    Simpson over the sections (trapezoid for an odd number of intervals)."""
    if part.estimate is not None:
        return float(part.estimate)
    z, a = part.z, part.areas
    if part.ruled:
        mid = part.mid_area if part.mid_area is not None else 0.5 * (a[0] + a[-1])
        return float((z[-1] - z[0]) * (a[0] + 4 * mid + a[-1]) / 6)
    if len(z) % 2 == 1 and len(z) >= 3:
        h = np.diff(z)
        if np.allclose(h, h[0]):
            return float(h[0] / 3 * (a[0] + a[-1] + 4 * a[1:-1:2].sum() + 2 * a[2:-1:2].sum()))
    return float(np.trapezoid(a, z))


def _closed(shape) -> bool:
    from OCP.BRep import BRep_Tool
    from OCP.TopAbs import TopAbs_SHELL
    from OCP.TopExp import TopExp_Explorer

    exp = TopExp_Explorer(shape, TopAbs_SHELL)
    ok = False
    while exp.More():
        ok = True
        if not BRep_Tool.IsClosed_s(exp.Current()):
            return False
        exp.Next()
    return ok


def check_solid(part: Part) -> SolidCheck:
    """Validity, closedness, solid count and volume against :func:`volume_estimate`.  A
    multi-solid part (``part.solid_count > 1``) is valid and closed only if every solid is.
    The volume is ``part.volume`` when the builder computed it (``with_volume``: the same
    :func:`occ.volume`), else computed here."""
    s = part.shape
    parts = occ.solids(s) if part.solid_count > 1 else [s]
    return SolidCheck(
        part.name,
        # one analysis of a single solid (the shape itself); a compound and each of its solids
        occ.is_valid(s) and (part.solid_count == 1 or all(occ.is_valid(x) for x in parts)),
        all(_closed(x) for x in parts),
        occ.count(s, "solid"),
        occ.count(s, "face"),
        part.volume if part.volume is not None else occ.volume(s),
        volume_estimate(part),
        part.solid_count,
    )


def step_roundtrip(shape, path: pathlib.Path) -> dict[str, float]:
    """Re-import a written STEP file; volume and bounding-box differences to ``shape``."""
    back = occ.read_step(path)
    v0, v1 = occ.volume(shape), occ.volume(back)
    return {
        "volume": v1,
        "volume_relative_error": v1 / v0 - 1.0,
        "bbox_max_error": float(np.max(np.abs(occ.bbox(back) - occ.bbox(shape)))),
        "solids": occ.count(back, "solid"),
    }


_FREECAD_SCRIPT = """
import json, os
import Part
s = Part.Shape()
s.read(os.environ["SW_STEP"])
b = s.BoundBox
json.dump({"volume": s.Volume, "valid": s.isValid(), "solids": len(s.Solids),
           "bbox": [b.XMin, b.YMin, b.ZMin, b.XMax, b.YMax, b.ZMax]},
          open(os.environ["SW_OUT"], "w"))
"""


def freecad_volume(path: pathlib.Path, timeout: float = 300.0) -> dict:
    """Open a STEP file in headless FreeCAD (``freecadcmd``) and return its volume (mm^3),
    validity, solid count and bounding box.  Raises CadError if freecadcmd is missing."""
    exe = shutil.which("freecadcmd") or shutil.which("FreeCADCmd")
    if exe is None:
        raise CadError("freecadcmd not found: apt-get install freecad")
    with tempfile.TemporaryDirectory() as d:
        script = pathlib.Path(d) / "sw_check.py"
        out = pathlib.Path(d) / "out.json"
        script.write_text(_FREECAD_SCRIPT)
        env = dict(os.environ, SW_STEP=str(path), SW_OUT=str(out), QT_QPA_PLATFORM="offscreen")
        subprocess.run(
            [exe, str(script)], env=env, capture_output=True, timeout=timeout, check=False
        )
        if not out.exists():
            raise CadError(f"FreeCAD could not read {path.name}")
        return json.loads(out.read_text())


def _manifold(shape, deflection: float, shift: np.ndarray):
    import manifold3d
    import trimesh

    v, t = occ.mesh(shape, deflection)
    tm = trimesh.Trimesh(v - shift, t, process=True)
    tm.merge_vertices()
    m = manifold3d.Manifold(
        manifold3d.Mesh64(
            np.ascontiguousarray(tm.vertices, dtype=np.float64),
            np.ascontiguousarray(tm.faces, dtype=np.uint32),
        )
    )
    if m.status() != manifold3d.Error.NoError:
        raise CadError(f"mesh of the solid is not a closed manifold ({m.status()})")
    return m


def mesh_interference(a, b, deflection: float = MESH_DEFLECTION) -> dict[str, float]:
    """Interference volume a ∩ b (mm^3) by the mesh route (OCC mesh -> manifold3d).

    Returns the intersection volume and the mesh volumes of both parts (their difference to the
    exact volumes shows the tessellation error)."""
    box = occ.bbox(a, optimal=False)
    shift = 0.5 * (box[0] + box[1])  # centre the coordinates: float rounding ~ 1e-15 * size
    ma, mb = _manifold(a, deflection, shift), _manifold(b, deflection, shift)
    inter = ma ^ mb
    return {
        "volume": float(inter.volume()),
        "volume_a": float(ma.volume()),
        "volume_b": float(mb.volume()),
    }


def exact_interference(a, b) -> float:
    """Exact OCC common() volume a ∩ b (mm^3); use it on meshing-sector solids only."""
    c = occ.common(a, b)
    return occ.volume(c) if occ.count(c, "solid") else 0.0


# ---------------------------------------------------------------- clearance in sections
@dataclass(frozen=True)
class SectionClearance:
    """Minimum FS-CS distance per tooth and flank side in one transverse section.

    teeth : (k,) FS tooth indices (tooth i in space i).  phi : (k,) material angles (rad).
    clearance : {+1: (k,), -1: (k,)} mm, the exact minimum distance between the section edges
    of the FS tooth and of the CS space on that side (0 if the sections overlap).
    """

    section: int
    z: float
    teeth: np.ndarray
    phi: np.ndarray
    clearance: dict[int, np.ndarray]


def _edge_samples(edges, n: int = 200) -> tuple[np.ndarray, np.ndarray]:
    from OCP.BRepAdaptor import BRepAdaptor_Curve

    pts, owner = [], []
    for k, e in enumerate(edges):
        c = BRepAdaptor_Curve(e)
        u = np.linspace(c.FirstParameter(), c.LastParameter(), n)
        p = np.array([[c.Value(x).X(), c.Value(x).Y()] for x in u])
        pts.append(p)
        owner.append(np.full(n, k))
    return np.vstack(pts), np.concatenate(owner)


#: mm: the edge pairs whose sampled distance is within this of the smallest one get the exact
#: distance in :func:`section_clearance` (the samples are < 10 um apart on a flank edge).
_PAIR_MARGIN = 0.02
#: mm: a further pair replaces the closest samples' pair only when closer by more than this.
_PAIR_ROUNDING = 1e-9


def _exact_distance(e1, e2) -> float:
    from OCP.BRepExtrema import BRepExtrema_DistShapeShape

    d = BRepExtrema_DistShapeShape(e1, e2)
    if not d.IsDone():
        raise CadError("exact edge distance failed")
    return float(d.Value())


def section_clearance(
    result: DesignResult, fs, cs, section: int, teeth: Sequence[int], wg_angle_rad: float = 0.0
) -> SectionClearance:
    """Slice the FS and CS solids in the plane of ``section`` (1-based) and measure, for each FS
    tooth in ``teeth`` and each flank side, the minimum distance to its CS space.

    Fast route (CAD-NOTES): slice (sector solids keep it cheap), sample the section edges,
    KD-tree nearest pairs restricted to one side of the space axis and to the radial band of
    the flanks, then the exact edge-edge distance of the closest pair and of every other edge
    pair whose samples come within ``_PAIR_MARGIN`` of it (the smallest of those distances).
    """
    from scipy.spatial import cKDTree

    geom = result.geometry
    s = result.sections[section - 1]
    z = s.axial_position
    fe, ce = occ.section_edges(fs, z), occ.section_edges(cs, z)
    if not fe or not ce:
        raise CadError(f"section {section}: the plane z = {z:.4f} mm misses a solid")
    fp, fo = _edge_samples(fe)
    cp, co = _edge_samples(ce)
    fr, cr = np.hypot(*fp.T), np.hypot(*cp.T)
    fa, ca = np.arctan2(fp[:, 0], fp[:, 1]), np.arctan2(cp[:, 0], cp[:, 1])
    lo = s.profile.tip_radius - 0.3 * geom.module
    hi = s.profile.root_radius + 0.1 * geom.module
    pitch = 2 * math.pi / geom.z2
    idx = np.asarray(list(teeth), dtype=int)
    out = {1: np.empty(idx.size), -1: np.empty(idx.size)}
    for n, i in enumerate(idx):
        axis = i * pitch
        for side in (1, -1):
            rel_f = (fa - axis + math.pi) % (2 * math.pi) - math.pi
            rel_c = (ca - axis + math.pi) % (2 * math.pi) - math.pi
            mf = (side * rel_f > 0) & (side * rel_f < pitch / 2) & (fr > lo)
            mc = (side * rel_c > 0) & (side * rel_c < pitch / 2) & (cr < hi)
            if not mf.any() or not mc.any():
                raise CadError(f"section {section}: no edges near tooth {i} side {side}")
            tree = cKDTree(cp[mc])
            d, j = tree.query(fp[mf])
            # every edge pair with a sample pair within _PAIR_MARGIN of the closest one: the
            # closest samples may lie on a neighbour of the edge that holds the minimum (the
            # FS tip arc next to its flank, both near a CS corner: 6.22 instead of 5.85 um)
            k = int(np.argmin(d))
            first = (int(fo[mf][k]), int(co[mc][j[k]]))
            best = _exact_distance(fe[first[0]], ce[first[1]])
            near = d <= d[k] + _PAIR_MARGIN
            pairs = set(zip(fo[mf][near].tolist(), co[mc][j[near]].tolist(), strict=True))
            for a, b in sorted(pairs - {first}):
                # closer beyond rounding: two edges of one contact both at ~1e-14 mm keep
                # the closest samples' pair (the value the check had before)
                x = _exact_distance(fe[a], ce[b])
                if x < best - _PAIR_ROUNDING:
                    best = x
            out[side][n] = best
    phis = tooth_material_angles(geom.z1, geom.z2, wg_angle_rad, idx.tolist())
    return SectionClearance(section, z, idx, phis, out)


def core_backlash(
    result: DesignResult, section: int, phi: np.ndarray, side: int, profile=None
) -> np.ndarray:
    """The design engine's backlash (mm) of ``side`` in ``section`` at material angles ``phi``
    (rad, any values: wrapped into the half-wave), against the section's CS profile or
    ``profile`` — the quantity of :mod:`strainwave.analysis.backlash`.  The FS tooth is the
    section's own (:func:`strainwave.cad.solids.fs_geometries`)."""
    geom = result.geometry
    half = math.pi / geom.wave_count
    ph = (np.asarray(phi, dtype=float) + half) % (2 * half) - half
    prof = profile if profile is not None else result.sections[section - 1].profile
    g = fs_geometries(result)[section - 1]  # the section's FS (its own x1 for the FS shift)
    full = fs_flanks(g, max(g.rf1, g.rb1 * (1 + 1e-12)))
    return backlash_curves(
        result.curves[section - 1],
        full[side],
        ph,
        geom.z1,
        geom.z2,
        [prof],
        result.params.analysis.flank_samples,
    )[0]


#: Points of the dense polylines of :func:`design_distance` per flank (FS and CS).
DESIGN_DISTANCE_SAMPLES = 8001


def _point_segments(p: np.ndarray, q: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Distance (mm) of the points ``p`` ``(k, 2)`` to the polyline ``q`` over the two
    segments at its vertices ``j`` (the points' nearest vertices)."""
    best = np.full(len(p), np.inf)
    for off in (-1, 0):
        a = np.clip(j + off, 0, len(q) - 2)
        s0, ab = q[a], q[a + 1] - q[a]
        w = np.einsum("ij,ij->i", p - s0, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
        foot = s0 + np.clip(w, 0.0, 1.0)[:, None] * ab
        best = np.minimum(best, np.hypot(*(p - foot).T))
    return best


def _polyline_distance(p: np.ndarray, q: np.ndarray) -> float:
    """Smallest distance (mm) between the dense polylines ``p`` and ``q`` (every vertex of
    each against the segments of the other).  Every 1/400th vertex of each gives a coarse
    minimum, an upper bound; only the stretches around the coarse vertex pairs within that
    bound plus the coarse spacings (where any closer fine pair must lie) are then compared
    vertex to segment."""
    from scipy.spatial import cKDTree

    step = max(1, len(p) // 400), max(1, len(q) // 400)
    pc, qc = p[:: step[0]], q[:: step[1]]
    dc = np.hypot(*(pc[:, None, :] - qc[None, :, :]).transpose(2, 0, 1))
    upper = float(dc.min())
    # per coarse vertex: how far the fine vertices of its window (+-1 coarse step) lie from it
    reach, windows = [], []
    for x, k in zip((p, q), step, strict=True):
        win = np.arange(0, len(x), k)[:, None] + np.arange(-k, k + 1)[None, :]
        win = np.clip(win, 0, len(x) - 1)
        reach.append(np.hypot(*(x[win] - x[win[:, k]][:, None, :]).transpose(2, 0, 1)).max(axis=1))
        windows.append(win)
    ic, jc = np.nonzero(dc <= upper + reach[0][:, None] + reach[1][None, :])
    sets = [np.unique(windows[0][np.unique(ic)]), np.unique(windows[1][np.unique(jc)])]
    out = upper
    for (a, ia), (b, ib) in (((p, sets[0]), (q, sets[1])), ((q, sets[1]), (p, sets[0]))):
        _, j = cKDTree(b[ib]).query(a[ia])
        out = min(out, float(_point_segments(a[ia], b, ib[j]).min()))
    return out


def design_distance(
    result: DesignResult,
    section: int,
    teeth: Sequence[int],
    side: int,
    wg_angle_rad: float = 0.0,
    samples: int = DESIGN_DISTANCE_SAMPLES,
) -> np.ndarray:
    """The exact FS-CS distance (mm) of the design's own curves in ``section`` for the FS teeth
    ``teeth`` (tooth i in CS space i, WG at ``wg_angle_rad``) on ``side``: the section's FS
    flank (:func:`strainwave.cad.solids.fs_geometries`) and its half tip land placed by the
    kinematics at the tooth's material angle, against the section's CS profile of that space
    (flank from its tip to its root circle, the tip arc to the middle of the CS tooth and the
    root arc to the space axis), both as dense polylines of ``samples`` points per flank
    (``_polyline_distance``); 0 where the FS flank lies beyond the CS flank at some radius (the
    sections overlap).  No backlash kernel and no B-spline: the reference of the solids'
    section distance (:func:`strainwave.cad.run_checks.clearance_check`), for an involute CS
    too, where the engine's backlash leaves out the FS flank below the CS tip circle.
    """
    from ..kinematics.motion import tooth_to_cs

    geom = result.geometry
    prof = result.sections[section - 1].profile
    g = fs_geometries(result)[section - 1]
    curve = result.curves[section - 1]
    fl = fs_flanks(g, g.rf1)[side]
    t = np.linspace(fl.t_min, fl.t_max, samples)
    joints = getattr(fl, "joints", None)
    if joints is not None:
        inner = [x for x in joints() if fl.t_min < x < fl.t_max]
        t = np.unique(np.concatenate([t, inner]))
    tip_end = float(fl.polar(np.array(fl.t_max))[1])  # tip corner's angle from the tooth axis
    land = np.linspace(tip_end, 0.0, 401)
    ra1 = g.ra1
    local = np.vstack(
        [
            fl.points(t),
            np.stack([side * ra1 * np.sin(land), ra1 * np.cos(land) - g.neutral_radius], -1),
        ]
    )
    ra, rf = prof.tip_radius, prof.root_radius
    nodes = np.asarray(getattr(prof, "radii", np.empty(0)), dtype=float)
    at_nodes = nodes[(nodes > ra) & (nodes < rf)]  # the profile's own nodes (its corners)
    R = np.unique(np.concatenate([np.linspace(ra, rf, samples), at_nodes]))
    eta = prof.half_angle(R, side)
    pitch2 = 2 * math.pi / geom.z2
    cs = np.vstack(
        [
            polar(ra, side * np.linspace(pitch2 / 2, eta[0], 401)),  # tip arc -> flank tip
            polar(R, side * eta),
            polar(rf, side * np.linspace(eta[-1], 0.0, 401)),  # root arc -> space axis
        ]
    )
    idx = np.asarray(list(teeth), dtype=int)
    phis = tooth_material_angles(geom.z1, geom.z2, wg_angle_rad, idx.tolist())
    placed = tooth_to_cs(curve.frame(phis), np.full(idx.size, wg_angle_rad), local)
    out = np.empty(idx.size)
    nf = len(t)
    for n, i in enumerate(idx):
        x, y = placed[n, :, 0], placed[n, :, 1]
        r = np.hypot(x, y)
        a = np.arctan2(x, y) - i * pitch2  # from the axis of space i
        fs = polar(r, a)
        rr, zz = r[:nf], side * a[:nf]
        band = (rr >= ra) & (rr <= rf)
        if band.any() and np.min(prof.half_angle(rr[band], side) - zz[band]) < 0.0:
            out[n] = 0.0
            continue
        out[n] = _polyline_distance(fs, cs)
    return out


class PolylineFlankProfile:
    """A CS tooth space of space 0 whose flank on one side is given by points ``(n, 2)`` (tip ->
    root, radius increasing): the :class:`~strainwave.analysis.backlash.CSProfile` that lets
    the analysis kernel measure the backlash of a flank that exists only as points (the ruled CS
    section).  ``eta(R)`` is linear in R between the points; the normal distance per unit angle
    is the base radius ``base_radius`` (exact for an involute of that base circle, and for the
    ruled section of two such involutes up to their angle difference squared).  Beyond its
    ends the flank is continued along its end segments."""

    def __init__(
        self, points: FloatArray, side: int, base_radius: float, pressure_angle: float
    ) -> None:
        pts = np.asarray(points, dtype=float)
        self.radius = np.hypot(pts[:, 0], pts[:, 1])
        if np.any(np.diff(self.radius) <= 0):
            raise CadError("a polyline CS flank must run from the tip to the root radius")
        self.angle = np.arctan2(pts[:, 0], pts[:, 1]) * side
        self.side = side
        self.tip_radius = float(self.radius[0])
        self.root_radius = float(self.radius[-1])
        self.base_radius = base_radius
        self.pressure_angle = pressure_angle

    def half_angle(self, radius: FloatArray, side: int) -> FloatArray:
        """eta(R): linear between the points and continued along the end segments beyond the
        tip and root radii (the kernel interpolates across those circles)."""
        if side != self.side:
            raise CadError(f"this polyline flank is on side {self.side}, not {side}")
        R, a = self.radius, self.angle
        x = np.asarray(radius, dtype=float)
        out = np.interp(x, R, a)
        lo, hi = x < R[0], x > R[-1]
        out[lo] = a[0] + (x[lo] - R[0]) * (a[1] - a[0]) / (R[1] - R[0])
        out[hi] = a[-1] + (x[hi] - R[-1]) * (a[-1] - a[-2]) / (R[-1] - R[-2])
        return out

    def normal_factor(self, radius: FloatArray, side: int) -> FloatArray:
        """Normal distance per unit half angle: the base radius (involute-like measure)."""
        return np.full(np.shape(radius), self.base_radius)

    def theta2(self, side: int) -> float:
        """The half angle on the pitch circle ``r_b / cos(alpha)``."""
        r = np.array([self.base_radius / math.cos(self.pressure_angle)])
        return float(self.half_angle(r, side)[0])

    @property
    def theta2_right(self) -> float:
        """Half angle of the right flank on the pitch circle, rad."""
        return self.theta2(1)

    @property
    def theta2_left(self) -> float:
        """Half angle of the left flank on the pitch circle, rad."""
        return self.theta2(-1)


def _profile_backlash(
    result: DesignResult,
    section: int,
    phi: np.ndarray,
    side: int,
    cs_flank: np.ndarray,
    samples: int = 4001,
) -> np.ndarray:
    """Backlash (mm) at material angles ``phi`` of the FS flank on ``side`` in ``section``
    against the CS flank of space 0 given by points ``(n, 2)`` (tip -> root), by the analysis
    kernel (:func:`strainwave.analysis.backlash.backlash_curves`) with ``samples`` flank
    points."""
    geom = result.geometry
    half = math.pi / geom.wave_count
    ph = (np.asarray(phi, dtype=float) + half) % (2 * half) - half
    full = fs_flanks(geom, max(geom.rf1, geom.rb1 * (1 + 1e-12)))
    prof = PolylineFlankProfile(cs_flank, side, geom.rb2, geom.pressure_angle)
    return backlash_curves(
        result.curves[section - 1], full[side], ph, geom.z1, geom.z2, [prof], samples
    )[0]


def ruled_backlash_difference(
    result: DesignResult, section: int, phi: np.ndarray, side: int
) -> dict[str, np.ndarray]:
    """Backlash of the ruled (two-section) CS minus that of the N-section CS, from the section
    profiles only (pure numpy): the ruled section is the point-by-point linear interpolation of
    the section-1 and section-N flanks (:func:`profiles.ruled_profile_points`); both backlashes
    use :func:`_profile_backlash`, so the difference is free of its discretisation.
    ``spatial_check`` = that backlash of the spatial profile minus the core's value."""
    n = len(result.sections)
    s = result.sections[section - 1]
    b = result.params.cup.face_width
    frac = (result.sections[0].axial_position - s.axial_position) / b
    ruled = ruled_profile_points(
        result.sections[0].profile, result.sections[n - 1].profile, frac, side
    )
    R = np.linspace(s.profile.tip_radius, s.profile.root_radius, ruled.shape[0])
    spatial = polar(R, side * s.profile.half_angle(R, side))
    j_r = _profile_backlash(result, section, phi, side, ruled)
    j_s = _profile_backlash(result, section, phi, side, spatial)
    return {
        "ruled": j_r,
        "spatial": j_s,
        "difference": j_r - j_s,
        "spatial_check": j_s - core_backlash(result, section, phi, side),
    }
