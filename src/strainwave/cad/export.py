"""STEP and STL writers on raw OCP: named parts (XCAF), absolute STL chordal tolerance.

* :func:`write_step` writes one part through an XCAF document (``STEPCAFControl_Writer`` with
  the name mode on), so the STEP ``PRODUCT`` of the part carries the part name
  (``circular_spline``), not the translator's default ("Open CASCADE STEP translator 8.0");
  :func:`write_assembly` writes the named, coloured parts as components of one assembly.
* :func:`write_stl` meshes with an **absolute** linear deflection (``isRelative=False``; the
  build123d exporter passes ``True``, which scales the deflection by the edge size and left the
  CS outer cylinder 73 um off a 5 um request) and writes binary STL.
* :func:`write_assembly_from_steps` writes the same assembly from part files already
  written by :func:`write_step` (their entities renumbered, the assembly structure and colours
  added as the XCAF writer adds them): no second transfer of the parts (1.4 s of a seed run).
* :func:`step_product_names` reads the names back (XCAF reader), for the tests and checks.

Nothing here imports build123d (its import costs ~2 s of a CAD run).
"""

from __future__ import annotations

import os
import pathlib
import re
import time
from collections.abc import Mapping, Sequence

import numpy as np
from OCP.BRepMesh import BRepMesh_IncrementalMesh
from OCP.collections import Sequence_TDF_Label
from OCP.IFSelect import IFSelect_RetDone
from OCP.Interface import Interface_Static
from OCP.Quantity import Quantity_Color, Quantity_TOC_RGB, Quantity_TOC_sRGB
from OCP.STEPCAFControl import (
    STEPCAFControl_Controller,
    STEPCAFControl_Reader,
    STEPCAFControl_Writer,
)
from OCP.STEPControl import STEPControl_AsIs
from OCP.StlAPI import StlAPI_Writer
from OCP.TCollection import TCollection_ExtendedString
from OCP.TDataStd import TDataStd_Name
from OCP.TDF import TDF_Label
from OCP.TDocStd import TDocStd_Document
from OCP.TopLoc import TopLoc_Location
from OCP.TopoDS import TopoDS_Shape
from OCP.XCAFApp import XCAFApp_Application
from OCP.XCAFDoc import XCAFDoc_ColorGen, XCAFDoc_DocumentTool, XCAFDoc_ShapeTool

from . import CadError
from .occ import atomic_path, quiet_stdout

__all__ = [
    "STL_TOLERANCE",
    "STL_ANGULAR_TOLERANCE",
    "write_step",
    "write_assembly",
    "write_assembly_from_steps",
    "shape_tolerances",
    "write_stl",
    "mesh_shape",
    "step_product_names",
]

#: STL chordal deflection (mm), absolute: 5 um, far below a tooth's 0.5 mm module.
STL_TOLERANCE = 0.005
#: STL angular deflection (rad).  The linear bound is the one that binds on every face of
#: the seed parts (a 5 um sagitta on a 54 mm radius is a 0.027 rad step).
STL_ANGULAR_TOLERANCE = 0.2


#: ``write.surfacecurve.mode`` of the STEP writer: 0, no p-curves (see :func:`_write_doc`).
SURFACE_CURVE_MODE = 0


def _new_doc() -> tuple[TDocStd_Document, XCAFDoc_ShapeTool]:
    doc = TDocStd_Document(TCollection_ExtendedString("XmlOcaf"))
    app = XCAFApp_Application.GetApplication_s()
    app.NewDocument(TCollection_ExtendedString("MDTV-XCAF"), doc)
    app.InitDocument(doc)
    XCAFDoc_DocumentTool.SetLengthUnit_s(doc, 0.001)  # document unit mm
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    tool.SetAutoNaming_s(False)
    return doc, tool


def _name(label: TDF_Label, name: str) -> None:
    TDataStd_Name.Set_s(label, TCollection_ExtendedString(name))


def _write_doc(doc: TDocStd_Document, path: pathlib.Path) -> None:
    tmp = atomic_path(path)
    try:
        with quiet_stdout():
            STEPCAFControl_Controller.Init_s()
            Interface_Static.SetCVal_s("write.step.unit", "MM")
            # no p-curves (2-D curves of the edges on their faces): the reader computes them;
            # the file is half the size and written in 60 % of the time (seed CS: 7.5 -> 3.8 MB)
            Interface_Static.SetIVal_s("write.surfacecurve.mode", SURFACE_CURVE_MODE)
            w = STEPCAFControl_Writer()
            w.SetNameMode(True)
            w.SetColorMode(True)
            ok = w.Transfer(doc, STEPControl_AsIs)
            status = w.Write(str(tmp)) if ok else None
        if status != IFSelect_RetDone:
            raise CadError(f"STEP writer failed for {path.name}")
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_step(shape: TopoDS_Shape, path: pathlib.Path, name: str) -> None:
    """Write one part to STEP (mm) atomically; its STEP product is named ``name``."""
    doc, tool = _new_doc()
    _name(tool.AddShape(shape, False), name)
    _write_doc(doc, path)


def write_assembly(
    parts: Mapping[str, TopoDS_Shape],
    path: pathlib.Path,
    colours: Mapping[str, tuple[float, float, float]] | None = None,
    name: str = "strainwave_assembly",
) -> None:
    """Write an assembly ``name`` whose components are the named (and coloured) parts."""
    doc, tool = _new_doc()
    colour_tool = XCAFDoc_DocumentTool.ColorTool_s(doc.Main())
    asm = tool.NewShape()
    _name(asm, name)
    for part_name, shape in parts.items():
        label = tool.AddShape(shape, False)
        _name(label, part_name)
        comp = tool.AddComponent(asm, label, TopLoc_Location())
        _name(comp, part_name)
        if colours and part_name in colours:
            r, g, b = colours[part_name]
            colour_tool.SetColor(label, Quantity_Color(r, g, b, Quantity_TOC_RGB), XCAFDoc_ColorGen)
    tool.UpdateAssemblies()
    _write_doc(doc, path)


_REF = re.compile(rb"#(\d+)|'[^']*'")  # an entity reference, or a string (skipped)
_ENTITY = re.compile(rb"#(\d+)\s*=\s*(.*?);\s*(?=#\d+\s*=|$)", re.S)
_PART_REP = re.compile(
    rb"^((?:ADVANCED_BREP_)?SHAPE_REPRESENTATION)\('',\(#11((?:,#\d+)+)\),#(\d+)\)$"
)


def _step_real(v: float) -> str:
    """A real as the OCC STEP writer formats it (12 decimals in [0.1, 1000), else 12 mantissa
    decimals and an exponent; trailing zeros dropped, the point kept)."""
    if v == 0:
        return "0."
    if 0.1 <= abs(v) < 1000:
        return f"{v:.12f}".rstrip("0")
    mant, exp = f"{v:.12E}".split("E")
    return f"{mant.rstrip('0')}E{exp}"


def _shift_refs(text: bytes, lo: int, hi: int, offset: int) -> bytes:
    """``text`` with every entity reference ``#i`` outside its strings, all ``lo <= i < hi``,
    replaced by ``#(i + offset)`` (a :class:`CadError` for any other reference).

    The empty strings (one in nearly every entity) are set aside first, so the expression
    calls back once per reference, not once per string too (tested equal to the plain
    substitution :func:`_shift_refs_plain`)."""
    if b"\x01" in text:
        return _shift_refs_plain(text, lo, hi, offset)
    table = [b"#%d" % (i + offset) for i in range(hi)]

    def sub(m: re.Match[bytes]) -> bytes:
        if m[1] is None:
            return m[0]
        i = int(m[1])
        if i < lo or i >= hi:
            raise CadError(f"a reference outside #{lo}..#{hi - 1} in a part file")
        return table[i]

    return _REF.sub(sub, text.replace(b"''", b"\x01")).replace(b"\x01", b"''")


def _shift_refs_plain(text: bytes, lo: int, hi: int, offset: int) -> bytes:
    """:func:`_shift_refs` by the plain substitution (strings matched and kept as they are)."""

    def sub(m: re.Match[bytes]) -> bytes:
        if m[1] is None:
            return m[0]
        i = int(m[1])
        if not lo <= i < hi:
            raise CadError(f"a reference outside #{lo}..#{hi - 1} in a part file")
        return b"#%d" % (i + offset)

    return _REF.sub(sub, text)


def _squeeze(entity: bytes) -> bytes:
    """An entity's text without the white space outside its strings."""
    parts = entity.split(b"'")
    parts[::2] = [re.sub(rb"\s+", b"", x) for x in parts[::2]]
    return b"'".join(parts)


class _PartFile:
    """One part file of :func:`write_step`: its head entities (#1-#14: protocol, product,
    representation, placement), its geometry (#15 .. the last but one, as text) and the item
    and context ids of its representation."""

    def __init__(self, path: pathlib.Path, name: str) -> None:
        text = path.read_bytes()
        start, end = text.find(b"DATA;"), text.rfind(b"ENDSEC;")
        geo = text.find(b"\n#15 =", start)
        last = text.rfind(b"\n#", start, end)
        if min(start, end, geo, last) < 0 or not geo < last:
            raise CadError(f"{path.name} is not a part file of write_step")
        self.header = text[:start]
        head = {int(m[1]): _squeeze(m[2]) for m in _ENTITY.finditer(text[start + 5 : geo + 1])}
        tail = _ENTITY.match(text[last + 1 : end].strip())
        self.count = int(tail[1]) if tail else 0  # the id of the category: #15 .. count - 1
        rep = _PART_REP.match(head.get(10, b""))
        if (
            tail is None
            or tail[2] != b"PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#7))"
            or rep is None
            or head.get(7) != f"PRODUCT('{name}','{name}','',(#8))".encode()
            or sorted(head) != list(range(1, 15))
        ):
            raise CadError(f"{path.name} is not the part file of {name!r} written by write_step")
        self.head = head
        self.rep_type = rep[1].decode()
        self.items = [int(x) for x in rep[2][2:].split(b",#")]
        self.context = int(rep[3])
        self.geometry = text[geo + 1 : last + 1]

    def renumbered(self, base: int) -> tuple[list[bytes], bytes]:
        """The product entities #3-#9 and the geometry, numbered for a component whose first
        entity is ``base`` (#2 and the placement #11 are the assembly's)."""
        off_head, off_geo, count = base - 3, base - 7, self.count

        def sub(m: re.Match[bytes]) -> bytes:
            if m[1] is None:
                return m[0]
            i = int(m[1])
            if 15 <= i < count:
                return b"#%d" % (i + off_geo)
            if 3 <= i <= 10:
                return b"#%d" % (i + off_head)
            if i in (2, 11):
                return m[0]
            raise CadError(f"unexpected reference #{i} in a part file")

        head = [_REF.sub(sub, self.head[i]) for i in range(3, 10)]
        return head, _shift_refs(self.geometry, 15, count, off_geo)


def shape_tolerances(shape: TopoDS_Shape) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The tolerances (mm) of the faces, edges and vertices of ``shape`` in the order the
    STEP writer's ``ShapeAnalysis_ShapeTolerance`` visits them (one explorer per kind, every
    occurrence): what :func:`write_assembly_from_steps` needs of a part for the uncertainty of
    the assembly (the writer's average over all parts' sub-shapes)."""
    from OCP.BRep import BRep_Tool
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE, TopAbs_VERTEX
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    out = []
    for kind, cast in ((TopAbs_FACE, TopoDS.Face), (TopAbs_EDGE, TopoDS.Edge)):
        exp, vals = TopExp_Explorer(shape, kind), []
        while exp.More():
            vals.append(BRep_Tool.Tolerance_s(cast(exp.Current())))
            exp.Next()
        out.append(np.array(vals, dtype=float))
    exp, vals = TopExp_Explorer(shape, TopAbs_VERTEX), []
    while exp.More():
        vals.append(BRep_Tool.Tolerance_s(TopoDS.Vertex(exp.Current())))
        exp.Next()
    return out[0], out[1], np.array(vals, dtype=float)


def _assembly_uncertainty(tolerances: Sequence[Sequence[np.ndarray]]) -> float:
    """The writer's uncertainty of a representation: the average tolerance of the sub-shapes
    (summed in its order: the faces of every part, then the edges, then the vertices) times
    1.5, rounded to 1, 2 or 5 times a power of ten (``Interface_MSG::Intervalled``), 1e-7 if 0."""
    from OCP.Interface import Interface_MSG

    total, count = 0.0, 0
    for kind in range(3):
        for tol in tolerances:
            for v in tol[kind].tolist():  # the writer's sequential sum, not a pairwise one
                total += v
            count += len(tol[kind])
    unc = Interface_MSG.Intervalled_s(total / count * 1.5) if count else 0.0
    return unc if unc != 0 else 1e-7


def write_assembly_from_steps(
    parts: Mapping[str, pathlib.Path],
    path: pathlib.Path,
    tolerances: Mapping[str, Sequence[np.ndarray]],
    colours: Mapping[str, tuple[float, float, float]] | None = None,
    name: str = "strainwave_assembly",
) -> None:
    """:func:`write_assembly` of the parts in the STEP files ``parts`` (name -> file written by
    :func:`write_step` with that name), without transferring the shapes again; ``tolerances``:
    :func:`shape_tolerances` of each part (for the assembly's uncertainty).

    The part files' entities are renumbered into the assembly and the entities the XCAF writer
    adds around them are added the same way (the assembly product and its placements, per part
    the placement relation, the usage occurrence and, with ``colours``, the styled items of its
    solids): the same entity graph as :func:`write_assembly` of the same shapes (tested), the
    geometry entities the part files' own.  Colours must not be pure primaries (the writer would
    name them as predefined colours)."""
    names = list(parts)
    files = [_PartFile(parts[n], n) for n in names]
    unc = _step_real(_assembly_uncertainty([tolerances[n] for n in names]))
    n = len(names)
    ctx = 11 + 4 * (n + 1)
    out: list[bytes] = [files[0].head[1], files[0].head[2]] if files else []
    ents: list[str] = [
        "SHAPE_DEFINITION_REPRESENTATION(#4,#10)",
        "PRODUCT_DEFINITION_SHAPE('','',#5)",
        "PRODUCT_DEFINITION('design','',#6,#9)",
        "PRODUCT_DEFINITION_FORMATION('','',#7)",
        f"PRODUCT('{name}','{name}','',(#8))",
        "PRODUCT_CONTEXT('',#2,'mechanical')",
        "PRODUCT_DEFINITION_CONTEXT('part definition',#2,'design')",
        f"SHAPE_REPRESENTATION('',({','.join(f'#{11 + 4 * k}' for k in range(n + 1))}),#{ctx})",
    ]
    for k in range(n + 1):
        a = 11 + 4 * k
        ents += [
            f"AXIS2_PLACEMENT_3D('',#{a + 1},#{a + 2},#{a + 3})",
            "CARTESIAN_POINT('',(0.,0.,0.))",
            "DIRECTION('',(0.,0.,1.))",
            "DIRECTION('',(1.,0.,-0.))",
        ]
    ents += [
        f"( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{ctx + 4})) "
        f"GLOBAL_UNIT_ASSIGNED_CONTEXT((#{ctx + 1},#{ctx + 2},#{ctx + 3})) "
        "REPRESENTATION_CONTEXT('Context #1','3D Context with UNIT and UNCERTAINTY') )",
        "( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) )",
        "( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) )",
        "( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() )",
        f"UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE({unc}),#{ctx + 1},"
        "'distance_accuracy_value','confusion accuracy')",
        "PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#7))",
    ]
    out += [e.encode() for e in ents]
    nid = ctx + 6
    chunks: list[bytes] = []
    styled: list[tuple[str, list[int], int]] = []  # part, its items, its context (renumbered)
    for k, (part_name, f) in enumerate(zip(names, files, strict=True)):
        base = nid
        head, geometry = f.renumbered(base)
        off = base - 7
        listed = ",".join(f"#{i + off}" for i in f.items)
        head.append(f"{f.rep_type}('',(#11,{listed}),#{f.context + off})".encode())
        nid = base + 8 + f.count - 15
        tail = [
            f"CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(#{nid + 1},#{nid + 3})",
            f"( REPRESENTATION_RELATIONSHIP('','',#{base + 7},#10) "
            f"REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#{nid + 2}) "
            "SHAPE_REPRESENTATION_RELATIONSHIP() )",
            f"ITEM_DEFINED_TRANSFORMATION('','',#11,#{15 + 4 * k})",
            f"PRODUCT_DEFINITION_SHAPE('Placement','Placement of an item',#{nid + 4})",
            f"NEXT_ASSEMBLY_USAGE_OCCURRENCE('{k + 1}','{part_name}','',#5,#{base + 2},$)",
            f"PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#{base + 4}))",
        ]
        chunks.append(
            b"".join(b"#%d = %s;\n" % (base + j, e) for j, e in enumerate(head))
            + geometry
            + "".join(f"#{nid + j} = {e};\n" for j, e in enumerate(tail)).encode()
        )
        nid += len(tail)
        if colours and part_name in colours:
            styled.append((part_name, [i + off for i in f.items], f.context + off))
    # the presentation: per part one representation of the styled solids, one colour entity
    # per colour (shared by the solids of a compound)
    pres: list[str] = []
    pres_start = nid
    colour_ids: dict[tuple[float, float, float], int] = {}
    for part_name, items, context in styled:
        assert colours is not None
        rgb = colours[part_name]
        srgb = Quantity_Color(*map(float, rgb), Quantity_TOC_RGB).Values(Quantity_TOC_sRGB)
        if all(min(abs(c), abs(c - 1)) < 1e-4 for c in rgb):  # the writer's colour equality
            raise CadError(f"colour {rgb} of {part_name} is a predefined STEP colour")
        nid += 1  # the representation, then its styled items
        refs = []
        body: list[str] = []
        for item in items:
            si = nid
            refs.append(si)
            first = rgb not in colour_ids
            col = si + 7 if first else colour_ids[rgb]
            cs = si + 8 if first else si + 7
            body += [
                f"STYLED_ITEM('color',(#{si + 1}),#{item})",
                f"PRESENTATION_STYLE_ASSIGNMENT((#{si + 2},#{cs}))",
                f"SURFACE_STYLE_USAGE(.BOTH.,#{si + 3})",
                f"SURFACE_SIDE_STYLE('',(#{si + 4}))",
                f"SURFACE_STYLE_FILL_AREA(#{si + 5})",
                f"FILL_AREA_STYLE('',(#{si + 6}))",
                f"FILL_AREA_STYLE_COLOUR('',#{col})",
            ]
            if first:
                colour_ids[rgb] = col
                body.append(f"COLOUR_RGB('',{','.join(_step_real(c) for c in srgb)})")
            body += [
                f"CURVE_STYLE('',#{cs + 1},POSITIVE_LENGTH_MEASURE(0.1),#{col})",
                "DRAUGHTING_PRE_DEFINED_CURVE_FONT('continuous')",
            ]
            nid = cs + 2
        pres.append(
            f"MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION('',"
            f"({','.join(f'#{r}' for r in refs)}),#{context})"
        )
        pres += body
    assert len(pres) == nid - pres_start
    header = files[0].header if files else b""
    stamp = time.strftime("%Y-%m-%dT%H:%M:%S").encode()
    header = re.sub(rb"(FILE_NAME\('[^']*',)'[^']*'", lambda m: m[1] + b"'" + stamp + b"'", header)
    tmp = atomic_path(path)
    try:
        with open(tmp, "wb") as fh:
            fh.write(header)
            fh.write(b"DATA;\n")
            fh.write(b"".join(b"#%d = %s;\n" % (j + 1, e) for j, e in enumerate(out)))
            fh.writelines(chunks)
            fh.write("".join(f"#{pres_start + j} = {e};\n" for j, e in enumerate(pres)).encode())
            fh.write(b"ENDSEC;\nEND-ISO-10303-21;\n")
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def mesh_shape(
    shape: TopoDS_Shape,
    deflection: float = STL_TOLERANCE,
    angular: float = STL_ANGULAR_TOLERANCE,
) -> None:
    """Triangulate ``shape`` in place with an absolute chordal ``deflection`` (mm)."""
    # not in parallel: OCC's thread pool does not survive the fork of the worker processes.
    # This constructor meshes (a second Perform() meshed again: 0.1 s a part, the same STL)
    mk = BRepMesh_IncrementalMesh(shape, float(deflection), False, float(angular), False)
    if not mk.IsDone():
        raise CadError("meshing failed")


def write_stl(shape: TopoDS_Shape, path: pathlib.Path, deflection: float = STL_TOLERANCE) -> None:
    """Binary STL of ``shape`` at the absolute chordal ``deflection`` (mm), atomically."""
    mesh_shape(shape, deflection)
    tmp = atomic_path(path)
    try:
        w = StlAPI_Writer()
        w.ASCIIMode = False
        with quiet_stdout():
            ok = w.Write(shape, str(tmp))
        if not ok:
            raise CadError(f"STL export failed for {path.name}")
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def step_product_names(path: pathlib.Path) -> list[str]:
    """The names of the free (top-level) shapes of a STEP file and of their components, read
    through the XCAF reader (the STEP ``PRODUCT`` names)."""
    doc, tool = _new_doc()
    with quiet_stdout():
        r = STEPCAFControl_Reader()
        r.SetNameMode(True)
        status = r.ReadFile(str(path))
        ok = status == IFSelect_RetDone and r.Transfer(doc)
    if not ok:
        raise CadError(f"cannot read STEP file {path}")
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    free = Sequence_TDF_Label()
    tool.GetFreeShapes(free)
    names: list[str] = []

    def name_of(label: TDF_Label) -> str:
        attr = TDataStd_Name()
        if label.FindAttribute(TDataStd_Name.GetID_s(), attr):
            return attr.Get().ToExtString()
        return ""

    def walk(labels: Sequence[TDF_Label]) -> None:
        for lab in labels:
            names.append(name_of(lab))
            if XCAFDoc_ShapeTool.IsAssembly_s(lab):
                comps = Sequence_TDF_Label()
                XCAFDoc_ShapeTool.GetComponents_s(lab, comps, False)
                walk([comps.Value(i) for i in range(1, comps.Length() + 1)])

    walk([free.Value(i) for i in range(1, free.Length() + 1)])
    return names
