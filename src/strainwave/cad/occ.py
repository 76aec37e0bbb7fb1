"""Thin raw-OCP helpers: edges from point rows, loft shells, sewing, volumes, I/O.

Points are ``(n, 2)`` rows in the CS frame (mm) placed in the plane ``z`` (mm); see
:mod:`strainwave.cad`.  Every B-spline is interpolated with the *same* parameter array in every
section (``numpy.linspace(0, 1, n)``), so the sections of one face share one knot vector and the
loft keeps exactly one face per edge (CAD-NOTES).
"""

from __future__ import annotations

import contextlib
import functools
import os
import pathlib
import sys
import tempfile
from collections.abc import Sequence

import numpy as np
from OCP.Bnd import Bnd_Box
from OCP.BRep import BRep_Builder
from OCP.BRepAlgoAPI import BRepAlgoAPI_Common, BRepAlgoAPI_Section
from OCP.BRepBndLib import BRepBndLib
from OCP.BRepBuilderAPI import (
    BRepBuilderAPI_MakeEdge,
    BRepBuilderAPI_MakeFace,
    BRepBuilderAPI_MakeSolid,
    BRepBuilderAPI_MakeWire,
    BRepBuilderAPI_Sewing,
    BRepBuilderAPI_Transform,
)
from OCP.BRepCheck import BRepCheck_Analyzer
from OCP.BRepGProp import BRepGProp
from OCP.BRepLib import BRepLib
from OCP.BRepMesh import BRepMesh_IncrementalMesh
from OCP.BRepOffsetAPI import BRepOffsetAPI_ThruSections
from OCP.BRepPrimAPI import BRepPrimAPI_MakeCylinder
from OCP.collections import HArray1_double, HArray1_gp_Pnt
from OCP.GC import GC_MakeArcOfCircle
from OCP.GeomAPI import GeomAPI_Interpolate
from OCP.gp import gp_Ax1, gp_Ax2, gp_Dir, gp_Pln, gp_Pnt, gp_Trsf
from OCP.GProp import GProp_GProps
from OCP.IFSelect import IFSelect_RetDone
from OCP.ShapeFix import ShapeFix_Face
from OCP.STEPControl import STEPControl_AsIs, STEPControl_Reader, STEPControl_Writer
from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE, TopAbs_SHELL, TopAbs_SOLID
from OCP.TopExp import TopExp_Explorer
from OCP.TopLoc import TopLoc_Location
from OCP.TopoDS import TopoDS, TopoDS_Compound, TopoDS_Shape, TopoDS_Wire

from . import CadError
from .profiles import EdgeSpec

__all__ = [
    "VOLUME_TOLERANCE",
    "edge",
    "wire",
    "loft_shell",
    "planar_face",
    "sew_solid",
    "orient_by_volume",
    "volume",
    "bbox",
    "is_valid",
    "count",
    "solids",
    "rotate_z",
    "write_step",
    "read_step",
    "mesh",
    "common",
    "section_edges",
    "compound",
    "cylinder",
    "quiet_stdout",
    "atomic_path",
]

#: Relative error bound passed to the adaptive volume integration.  The default (non-adaptive)
#: integration was 33 % off on many-knot lofts (CAD-NOTES); 1e-6 keeps the integration error
#: 1000x below the 0.1 % acceptance band.
VOLUME_TOLERANCE = 1e-6

#: Interpolation tolerance of GeomAPI_Interpolate (mm): coincident-point guard only.
_INTERP_TOL = 1e-9


def _pnt(p: Sequence[float], z: float) -> gp_Pnt:
    return gp_Pnt(float(p[0]), float(p[1]), float(z))


@functools.lru_cache(maxsize=64)
def _parameters(n: int) -> HArray1_double:
    """The shared parameter array ``linspace(0, 1, n)`` (one knot vector per edge family)."""
    par = HArray1_double(1, n)
    for i, u in enumerate(np.linspace(0.0, 1.0, n).tolist()):
        par.SetValue(i + 1, u)
    return par


def _spline(points: np.ndarray, z: float, periodic: bool = False):
    n = points.shape[0]
    arr = HArray1_gp_Pnt(1, n)
    zf = float(z)
    for i, (x, y) in enumerate(np.asarray(points, dtype=float).tolist()):
        arr.SetValue(i + 1, gp_Pnt(x, y, zf))
    if periodic:
        interp = GeomAPI_Interpolate(arr, periodic, _INTERP_TOL)
    else:
        interp = GeomAPI_Interpolate(arr, _parameters(n), periodic, _INTERP_TOL)
    interp.Perform()
    if not interp.IsDone():
        raise CadError(f"B-spline interpolation through {n} points failed at z = {z:.4f} mm")
    return interp.Curve()


def edge(spec: EdgeSpec, z: float):
    """One OCC edge from an :class:`EdgeSpec` in the plane ``z``."""
    p = spec.points
    if spec.kind == "spline":
        return BRepBuilderAPI_MakeEdge(_spline(p, z)).Edge()
    if spec.kind == "periodic":
        return BRepBuilderAPI_MakeEdge(_spline(p, z, periodic=True)).Edge()
    if spec.kind == "arc":
        arc = GC_MakeArcOfCircle(_pnt(p[0], z), _pnt(p[1], z), _pnt(p[2], z)).Value()
        return BRepBuilderAPI_MakeEdge(arc).Edge()
    if spec.kind == "line":
        return BRepBuilderAPI_MakeEdge(_pnt(p[0], z), _pnt(p[1], z)).Edge()
    raise CadError(f"unknown edge kind {spec.kind!r}")


def wire(specs: Sequence[EdgeSpec], z: float) -> TopoDS_Wire:
    """A closed wire of consecutive edges (the specs must join end to start)."""
    mk = BRepBuilderAPI_MakeWire()
    for s in specs:
        mk.Add(edge(s, z))
        if not mk.IsDone():
            raise CadError(f"wire construction failed at z = {z:.4f} mm (edges do not join)")
    w = mk.Wire()
    if not w.Closed():
        raise CadError(f"section wire at z = {z:.4f} mm is not closed")
    return w


def loft_shell(wires: Sequence[TopoDS_Wire], ruled: bool) -> TopoDS_Shape:
    """Shell through section wires (ThruSections, not solid; one face per edge)."""
    ts = BRepOffsetAPI_ThruSections(False, ruled, 1e-6)
    ts.CheckCompatibility(False)
    for w in wires:
        ts.AddWire(w)
    ts.Build()
    if not ts.IsDone():
        raise CadError("loft through the section wires failed")
    return ts.Shape()


def planar_face(
    outer: TopoDS_Wire,
    inner: TopoDS_Wire | None = None,
    *,
    z: float | None = None,
    outer_ccw: bool | None = None,
    inner_ccw: bool | None = None,
) -> TopoDS_Shape:
    """Planar face bounded by ``outer`` with an optional hole ``inner``.

    Given the plane ``z`` and the sense of the wires (``outer_ccw`` / ``inner_ccw``: counter-
    clockwise seen from +z, e.g. by :func:`strainwave.cad.profiles.loop_is_ccw`), the face is
    made on that plane with the outer wire counter-clockwise and the hole clockwise (no shape
    healing).  Without them the orientation is repaired by ``ShapeFix_Face`` (slower: ~0.1 s
    per 800-edge cap)."""
    if z is not None and outer_ccw is not None:
        pln = gp_Pln(gp_Pnt(0.0, 0.0, float(z)), gp_Dir(0, 0, 1))
        o = outer if outer_ccw else TopoDS.Wire(outer.Reversed())
        mk = BRepBuilderAPI_MakeFace(pln, o, True)
        if inner is not None:
            if inner_ccw is None:
                raise CadError("planar_face: the sense of the hole is needed with the outer's")
            mk.Add(TopoDS.Wire(inner.Reversed()) if inner_ccw else inner)
        if not mk.IsDone():
            raise CadError(f"planar cap face at z = {z:.4f} mm failed")
        return mk.Face()
    mk = BRepBuilderAPI_MakeFace(outer, True)
    if inner is not None:
        mk.Add(TopoDS.Wire(inner.Reversed()))
    if not mk.IsDone():
        raise CadError("planar cap face failed")
    fix = ShapeFix_Face(mk.Face())
    fix.FixOrientation()
    fix.Perform()
    return fix.Face()


def sew_solid(
    shapes: Sequence[TopoDS_Shape], tolerance: float = 1e-5, orient: bool = True
) -> TopoDS_Shape:
    """Sew faces/shells into one closed shell and make a solid, outward-oriented unless
    ``orient`` is False (then :func:`orient_by_volume` must orient it).

    The loft and its caps share the section wires' edges, so neither the analysis of
    degenerated shapes nor the cutting of edges is needed (both off: half the time of a
    200-tooth part; the result is checked valid and closed by the callers)."""
    sew = BRepBuilderAPI_Sewing(tolerance, True, False, False, False)
    for s in shapes:
        sew.Add(s)
    sew.Perform()
    sewn = sew.SewedShape()
    shells = []
    exp = TopExp_Explorer(sewn, TopAbs_SHELL)
    while exp.More():
        shells.append(TopoDS.Shell(exp.Current()))
        exp.Next()
    if len(shells) != 1:
        raise CadError(f"sewing gave {len(shells)} shells, expected 1 closed shell")
    if sew.NbFreeEdges() != 0:
        raise CadError(f"sewn shell has {sew.NbFreeEdges()} free edges: not closed")
    mk = BRepBuilderAPI_MakeSolid(shells[0])
    solid = mk.Solid()
    if orient:
        BRepLib.OrientClosedSolid_s(solid)
    return solid


def orient_by_volume(solid: TopoDS_Shape) -> float:
    """Orient a closed ``solid`` outward in place by the sign of its :func:`volume` and return
    the volume (mm^3, > 0 when the shell is closed).

    The same orientation as ``BRepLib::OrientClosedSolid`` (which classifies a point at
    infinity: 0.1-0.26 s on a 200-tooth part) for the price of the volume a checked part needs
    anyway: the volume of the reversed solid is exactly the negated one (same integration)."""
    v = volume(solid)
    if v < 0:
        solid.Reverse()
        v = -v
    return v


def volume(shape: TopoDS_Shape, tolerance: float = VOLUME_TOLERANCE) -> float:
    """Volume (mm^3) by adaptive Gauss integration with relative error ``tolerance``."""
    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(shape, props, tolerance)
    return float(props.Mass())


def bbox(shape: TopoDS_Shape, optimal: bool = True) -> np.ndarray:
    """Bounding box ``(2, 3)`` (min row, max row), mm: tight (``optimal``, exact geometry) or
    the fast enlarged box."""
    box = Bnd_Box()
    if optimal:
        BRepBndLib.AddOptimal_s(shape, box, False, False)
    else:
        BRepBndLib.Add_s(shape, box, True)
    lo, hi = box.CornerMin(), box.CornerMax()
    return np.array([[lo.X(), lo.Y(), lo.Z()], [hi.X(), hi.Y(), hi.Z()]])


def is_valid(shape: TopoDS_Shape) -> bool:
    """OCC shape check (BRepCheck_Analyzer)."""
    return bool(BRepCheck_Analyzer(shape).IsValid())


def count(shape: TopoDS_Shape, kind: str) -> int:
    """Number of sub-shapes of ``kind`` in {'solid', 'face', 'edge'}."""
    t = {"solid": TopAbs_SOLID, "face": TopAbs_FACE, "edge": TopAbs_EDGE}[kind]
    n = 0
    exp = TopExp_Explorer(shape, t)
    while exp.More():
        n += 1
        exp.Next()
    return n


def solids(shape: TopoDS_Shape) -> list[TopoDS_Shape]:
    """The solids of a shape."""
    out = []
    exp = TopExp_Explorer(shape, TopAbs_SOLID)
    while exp.More():
        out.append(exp.Current())
        exp.Next()
    return out


def rotate_z(shape: TopoDS_Shape, angle: float) -> TopoDS_Shape:
    """Turn a shape about the gear axis by ``angle`` (rad) in the library's sense (from +y
    towards +x, i.e. clockwise seen from +z, see :mod:`strainwave.conventions`)."""
    tr = gp_Trsf()
    tr.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), -angle)
    return BRepBuilderAPI_Transform(shape, tr, True).Shape()


def compound(shapes: Sequence[TopoDS_Shape]) -> TopoDS_Compound:
    """A compound of shapes."""
    comp = TopoDS_Compound()
    b = BRep_Builder()
    b.MakeCompound(comp)
    for s in shapes:
        b.Add(comp, s)
    return comp


def cylinder(centre: Sequence[float], radius: float, z0: float, z1: float) -> TopoDS_Shape:
    """Solid circular cylinder along z (axis through ``centre`` (x, y) mm, ``z0 <= z <= z1``)."""
    if radius <= 0 or z1 <= z0:
        raise CadError(f"cylinder needs radius > 0 and z1 > z0, got {radius}, [{z0}, {z1}]")
    ax = gp_Ax2(_pnt(centre, z0), gp_Dir(0, 0, 1))
    mk = BRepPrimAPI_MakeCylinder(ax, float(radius), float(z1 - z0))
    mk.Build()
    if not mk.IsDone():
        raise CadError("cylinder construction failed")
    return mk.Solid()


def atomic_path(path: pathlib.Path) -> pathlib.Path:
    """A temporary path in the directory of ``path`` (same filesystem, so os.replace is atomic),
    with the permissions of an ordinary new file (umask applied, not mkstemp's 0600)."""
    fd, tmp = tempfile.mkstemp(prefix="." + path.name + ".", suffix=".tmp", dir=path.parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    return pathlib.Path(tmp)


@contextlib.contextmanager
def quiet_stdout():
    """Silence the OCCT writers, which print statistics straight to file descriptor 1."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def write_step(shape: TopoDS_Shape, path: pathlib.Path) -> None:
    """Write one shape to STEP (mm) atomically.  The OCCT writer prints statistics to stdout;
    nothing here parses stdout."""
    tmp = atomic_path(path)
    try:
        with quiet_stdout():
            w = STEPControl_Writer()
            w.Transfer(shape, STEPControl_AsIs)
            status = w.Write(str(tmp))
        if status != IFSelect_RetDone:
            raise CadError(f"STEP writer failed for {path.name}")
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def read_step(path: pathlib.Path) -> TopoDS_Shape:
    """Read a STEP file into one shape."""
    with quiet_stdout():
        r = STEPControl_Reader()
        status = r.ReadFile(str(path))
        if status == IFSelect_RetDone:
            r.TransferRoots()
    if status != IFSelect_RetDone:
        raise CadError(f"cannot read STEP file {path}")
    return r.OneShape()


def mesh(
    shape: TopoDS_Shape, deflection: float, angular: float = 0.2
) -> tuple[np.ndarray, np.ndarray]:
    """Triangulate: vertices ``(n, 3)`` mm and triangles ``(m, 3)`` int, outward oriented."""
    BRepMesh_IncrementalMesh(shape, deflection, False, angular, False)  # fork-safe (no pool)
    from OCP.BRep import BRep_Tool
    from OCP.TopAbs import TopAbs_REVERSED

    verts, tris, off = [], [], 0
    exp = TopExp_Explorer(shape, TopAbs_FACE)
    while exp.More():
        face = TopoDS.Face(exp.Current())
        loc = TopLoc_Location()
        tri = BRep_Tool.Triangulation_s(face, loc)
        if tri is None:
            raise CadError("face without triangulation")
        tr = loc.Transformation()
        nv = tri.NbNodes()
        v = np.empty((nv, 3))
        for i in range(nv):
            p = tri.Node(i + 1).Transformed(tr)
            v[i] = (p.X(), p.Y(), p.Z())
        nt = tri.NbTriangles()
        t = np.empty((nt, 3), dtype=np.int64)
        for i in range(nt):
            t[i] = tri.Triangle(i + 1).Get()
        t -= 1
        if face.Orientation() == TopAbs_REVERSED:
            t = t[:, ::-1]
        verts.append(v)
        tris.append(t + off)
        off += nv
        exp.Next()
    return np.concatenate(verts), np.concatenate(tris)


def common(a: TopoDS_Shape, b: TopoDS_Shape) -> TopoDS_Shape:
    """Exact boolean intersection (check the result by its volume, CAD-NOTES)."""
    op = BRepAlgoAPI_Common(a, b)
    op.Build()
    if not op.IsDone():
        raise CadError("OCC common() failed")
    return op.Shape()


def section_edges(shape: TopoDS_Shape, z: float) -> list[TopoDS_Shape]:
    """Edges of the intersection of ``shape`` with the plane ``z`` (mm)."""
    sec = BRepAlgoAPI_Section(shape, gp_Pln(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1)), False)
    sec.ComputePCurveOn1(True)
    sec.Approximation(True)
    sec.Build()
    if not sec.IsDone():
        raise CadError(f"plane section at z = {z:.4f} mm failed")
    out = []
    exp = TopExp_Explorer(sec.Shape(), TopAbs_EDGE)
    while exp.More():
        out.append(TopoDS.Edge(exp.Current()))
        exp.Next()
    return out
