"""The flexspline as it is made: the undeformed cup with diaphragm, hub and the toothed rim.

The design has no parameters for the cup body below the teeth, so the body follows from the
rim and the neutral radius ``r_m`` by the documented defaults of :class:`CupShape` (docs/cad.md);
the cup length ``L`` and the face width ``b`` are the design's (``cup.cup_length_mm``,
``cup.face_width_mm``).  Axial coordinate ``z = l`` (distance from the diaphragm's inner face):

* toothed rim, ``L - b <= z <= L``: the undeformed FS tooth ring of every section (the tooth
  frame placed on the circle ``r_m``, :class:`~strainwave.kinematics.neutral_curve.RigidCircle`)
  lofted through the sections (ruled between the end sections when every section has the same
  tooth, i.e. an extrusion; smooth through all N sections when the FS profile shift varies per
  section, ``cup.compensation = "flexspline_shift"``); the bore is the circle ``r_m - h``
  (``h = rf1 - r_m``, the neutral circle in the middle of the rim);
* cup wall, ``0 <= z <= L - b``: the same bore, outer radius ``r_m - h + t_w``;
* diaphragm, ``-t_d <= z <= 0``, from the wall down to the hub;
* hub, ``-t_h <= z <= 0``, radius ``r_hub``, with a centre bore ``r_bore`` (no bolt holes).

Construction without booleans: the axisymmetric body is one revolved profile (exact planes and
cylinders), the tooth ring is lofted, the top cap and the step at ``z = L - b`` are planar faces;
all sewn into one solid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakePolygon
from OCP.BRepPrimAPI import BRepPrimAPI_MakeRevol
from OCP.gp import gp_Ax1, gp_Ax2, gp_Circ, gp_Dir, gp_Pnt

from ..design import DesignResult
from ..errors import InputError
from ..geometry.gear import GearGeometry
from ..kinematics.neutral_curve import RigidCircle
from . import CadError, occ
from .profiles import DEFAULT_SAMPLING, SamplingParams, fs_loop, loop_area, loop_is_ccw
from .solids import Part, _for_profile, fs_geometries

__all__ = ["CupShape", "cup_shape", "build_flexspline_cup", "cup_volume"]

#: Cup wall thickness below the teeth as a fraction of the rim thickness ``2 h`` under the roots.
WALL_FRACTION = 0.8
#: Diaphragm thickness as a fraction of the rim thickness ``2 h``.
DIAPHRAGM_FRACTION = 1.0
#: Hub radius, hub axial thickness and centre-bore radius as fractions of ``r_m``.
HUB_RADIUS_FRACTION = 0.35
HUB_THICKNESS_FRACTION = 0.1
BORE_RADIUS_FRACTION = 0.15


@dataclass(frozen=True)
class CupShape:
    """Radii and lengths of the undeformed cup (mm), see the module docstring.

    bore : bore radius ``r_m - h``.  wall_outer : outer radius of the wall below the teeth.
    root : FS root radius ``rf1`` (the tooth ring's root circle).  hub : hub radius.
    centre_bore : radius of the hole through the hub.  length : ``L``.  face_width : ``b``.
    diaphragm : diaphragm thickness.  hub_thickness : axial thickness of the hub.
    """

    bore: float
    wall_outer: float
    root: float
    hub: float
    centre_bore: float
    length: float
    face_width: float
    diaphragm: float
    hub_thickness: float


def cup_shape(result: DesignResult) -> CupShape:
    """The cup of ``result`` by the defaults of this module (mm).

    Raises
    ------
    InputError
        If the teeth are longer than the cup (``cup.face_width_mm`` >= ``cup.cup_length_mm``),
        which leaves no wall between the diaphragm and the rim.
    """
    g = result.geometry
    cup = result.params.cup
    if not cup.face_width < cup.cup_length:
        raise InputError(
            "cup.face_width_mm",
            f"got {cup.face_width:g} mm; the solid cup needs teeth shorter than the cup "
            f"(cup.cup_length_mm = {cup.cup_length:g} mm)",
        )
    h = g.rf1 - g.neutral_radius
    rim = 2.0 * h
    rm = g.neutral_radius
    return CupShape(
        bore=rm - h,
        wall_outer=rm - h + WALL_FRACTION * rim,
        root=g.rf1,
        hub=HUB_RADIUS_FRACTION * rm,
        centre_bore=BORE_RADIUS_FRACTION * rm,
        length=cup.cup_length,
        face_width=cup.face_width,
        diaphragm=DIAPHRAGM_FRACTION * rim,
        hub_thickness=max(HUB_THICKNESS_FRACTION * rm, DIAPHRAGM_FRACTION * rim),
    )


def cup_volume(c: CupShape, ring_area: float | np.ndarray, zs: np.ndarray | None = None) -> float:
    """Volume of the cup (mm^3) in closed form from its radii and the area enclosed by the
    tooth ring (``ring_area`` mm^2, one value, or one per section at ``zs`` integrated by
    Simpson's rule / the trapezoid rule)."""
    a = np.atleast_1d(np.asarray(ring_area, dtype=float))
    if a.size == 1:
        rim = c.face_width * (a[0] - math.pi * c.bore**2)
    else:
        assert zs is not None
        h = np.diff(zs)
        if a.size % 2 == 1 and np.allclose(h, h[0]):
            s = h[0] / 3 * (a[0] + a[-1] + 4 * a[1:-1:2].sum() + 2 * a[2:-1:2].sum())
        else:
            s = float(np.trapezoid(a, zs))
        rim = s - c.face_width * math.pi * c.bore**2
    wall = (c.length - c.face_width) * math.pi * (c.wall_outer**2 - c.bore**2)
    diaphragm = c.diaphragm * math.pi * (c.wall_outer**2 - c.hub**2)
    hub = c.hub_thickness * math.pi * (c.hub**2 - c.centre_bore**2)
    return float(rim + wall + diaphragm + hub)


def _circle_wire(radius: float, z: float):
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeWire

    circ = gp_Circ(gp_Ax2(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1), gp_Dir(1, 0, 0)), radius)
    return BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(circ).Edge()).Wire()


def _revolved_body(c: CupShape):
    """The axisymmetric faces: the profile from the wall top (outer) round the diaphragm and
    hub to the bore top, revolved about z (an open shell of planes and cylinders)."""
    top = c.length - c.face_width
    pts = [
        (c.wall_outer, top),
        (c.wall_outer, -c.diaphragm),
        (c.hub, -c.diaphragm),
        (c.hub, -c.hub_thickness),
        (c.centre_bore, -c.hub_thickness),
        (c.centre_bore, 0.0),
        (c.bore, 0.0),
        (c.bore, c.length),
    ]
    poly = BRepBuilderAPI_MakePolygon()
    for x, z in pts:
        poly.Add(gp_Pnt(float(x), 0.0, float(z)))
    if not poly.IsDone():
        raise CadError("cup profile polygon failed")
    rev = BRepPrimAPI_MakeRevol(poly.Wire(), gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), 2 * math.pi)
    rev.Build()
    if not rev.IsDone():
        raise CadError("revolving the cup profile failed")
    return rev.Shape()


def build_flexspline_cup(
    result: DesignResult, sampling: SamplingParams = DEFAULT_SAMPLING, with_volume: bool = False
) -> Part:
    """The undeformed flexspline cup (see the module docstring) as one solid ``flexspline_cup``.

    The tooth of section k is the design's FS tooth of that section (its profile shift x1_k
    for ``cup.compensation = "flexspline_shift"``), tooth 0 centred on +y.  The volume estimate
    is :func:`cup_volume` on the numpy polygon areas of the tooth rings.  ``with_volume``: also
    the OCC volume (``Part.volume``), the solid oriented by its sign (the same solid)."""
    c = cup_shape(result)
    geoms = fs_geometries(result)[::-1]  # increasing z: section N first
    zs = np.array([s.axial_position for s in result.sections[::-1]])
    same = all(_same_tooth(geoms[0], g) for g in geoms)
    if same:
        geoms, zs = [geoms[0], geoms[0]], np.array([zs[0], zs[-1]])
    base = result.geometry
    samp = _for_profile(base, sampling)
    circle = RigidCircle(base.neutral_radius, 0.0)
    loops = [fs_loop(g, circle, 0.0, None, samp) for g in geoms]
    if not c.wall_outer < min(min(np.hypot(*e.points.T).min() for e in lp) for lp in loops):
        raise CadError("the cup wall reaches the tooth roots")
    wires = [occ.wire(lp, float(z)) for lp, z in zip(loops, zs, strict=True)]
    shapes = [
        occ.loft_shell(wires, same),
        _revolved_body(c),
        # the tooth ring outside (its sense from the loop), the circle (counter-clockwise) inside
        occ.planar_face(
            wires[-1],
            _circle_wire(c.bore, float(zs[-1])),
            z=float(zs[-1]),
            outer_ccw=loop_is_ccw(loops[-1]),
            inner_ccw=True,
        ),
        occ.planar_face(
            wires[0],
            _circle_wire(c.wall_outer, float(zs[0])),
            z=float(zs[0]),
            outer_ccw=loop_is_ccw(loops[0]),
            inner_ccw=True,
        ),
    ]
    shape = occ.sew_solid(shapes, orient=not with_volume)
    vol = occ.orient_by_volume(shape) if with_volume else None
    areas = np.array([loop_area(lp) for lp in loops])
    estimate = cup_volume(c, areas[0] if same else areas, None if same else zs)
    return Part(
        "flexspline_cup",
        shape,
        zs,
        areas,
        same,
        None,
        {"cup": c, "x1": [g.x1 for g in geoms]},
        estimate=estimate,
        volume=vol,
    )


def _same_tooth(a: GearGeometry, b: GearGeometry) -> bool:
    return a.x1 == b.x1 and a.s1 == b.s1
