"""The solids: spatial / ruled / planar circular spline, deformed flexspline, wave generator.

Construction (CAD-NOTES): per section one closed loop of 4 edges per tooth (6 for a conjugate CS
flank split at its corner, :func:`strainwave.cad.profiles.cs_loop`) with the same point counts
in every section; ThruSections of the loops as a *shell*; the blank's outer cylinder (CS)
or the bore loft (FS) and two planar end caps are added and everything is sewn into one solid.
No boolean is used.  Axial coordinate ``z = l`` (distance from the diaphragm, mm): section k
lies in ``z = l_k``; the teeth occupy ``L - b <= z <= L``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from ..analysis.backlash import CSProfile
from ..conventions import rotate
from ..design import DesignResult
from ..enums import Compensation
from ..errors import InputError
from ..geometry.gear import GearGeometry
from ..kinematics.cams import TwoDiscShape
from ..kinematics.neutral_curve import NeutralCurve
from ..params import WaveGeneratorShape
from . import CadError, occ
from .profiles import (
    DEFAULT_SAMPLING,
    EdgeSpec,
    SamplingParams,
    bore_distance,
    bore_loop,
    bore_points,
    circle_loop,
    cs_corners,
    cs_loop,
    cs_outer_loop,
    fs_loop,
    loop_area,
    loop_is_ccw,
    nearest_teeth,
)

__all__ = [
    "CircularSplineModel",
    "Part",
    "default_outer_radius",
    "build_circular_spline",
    "build_flexspline",
    "build_wave_generator",
    "default_roller_radius",
    "meshing_teeth",
    "Progress",
]

Progress = Callable[[int, int, str], None]

#: Default CS body: outer radius = this factor x the largest CS root radius, rounded up to
#: a whole millimetre (seed: 1.25 x 52.5088 = 65.64 -> 66 mm, a 13.5 mm wall, OD 132 mm).
BODY_RADIUS_FACTOR = 1.25
#: Default four-roller roller radius as a fraction of the neutral radius r_m.
ROLLER_RADIUS_FRACTION = 0.2


class CircularSplineModel(StrEnum):
    """Which CS tooth surface to build."""

    SPATIAL = "spatial"  # the fitted profiles of all N sections, smooth loft
    RULED = "ruled"  # the section-1 and section-N profiles joined by straight lines
    PLANAR = "planar"  # the planar reference profile along the whole face width


@dataclass
class Part:
    """A built solid with the data of its independent volume estimate.

    shape : the OCC solid.  name : part name.  z : (k,) section planes (mm), increasing.
    areas : (k,) polygon areas of the sections (mm^2), for :func:`checks.volume_estimate`.
    ruled : True if the faces are straight between the sections (area linear in z is not
    implied, the estimate then uses the mid-plane area too).  ``areas`` are the summed areas of
    all solids of a multi-solid part (the rollers or discs of a wave generator).
    solid_count : number of disjoint solids the part is made of (a compound if > 1).
    estimate : an independent closed-form volume (mm^3) used instead of the section areas.
    """

    name: str
    shape: object
    z: np.ndarray
    areas: np.ndarray
    ruled: bool
    mid_area: float | None = None
    meta: dict = field(default_factory=dict)
    solid_count: int = 1
    #: a closed-form volume estimate (mm^3) that replaces the section integration (the cup)
    estimate: float | None = None
    #: the OCC volume (mm^3, :func:`occ.volume`) when the builder computed it to orient the
    #: solid (``with_volume=True``); :func:`checks.check_solid` then uses it
    volume: float | None = None


def _for_profile(geom, sampling: SamplingParams) -> SamplingParams:
    """Non-involute flanks (DCTA and its conjugate) change curvature along the flank (arc
    joints, the corner path): interpolate them through 4x as many points."""
    if geom.is_involute or sampling.flank_points >= 65:
        return sampling
    from dataclasses import replace

    return replace(sampling, flank_points=4 * sampling.flank_points - 3)


def default_outer_radius(result: DesignResult) -> float:
    """Default CS body outer radius (mm): :data:`BODY_RADIUS_FACTOR` x the largest CS root
    radius, rounded up to a whole millimetre."""
    rf = max(s.profile.root_radius for s in result.sections)
    return float(math.ceil(BODY_RADIUS_FACTOR * rf - 1e-9))


def fs_geometries(result: DesignResult) -> list[GearGeometry]:
    """The FS tooth geometry of every section (section 1 first): the design's gear pair, or,
    for ``cup.compensation = "flexspline_shift"``, the pair with that section's FS profile
    shift x1_k (:func:`strainwave.conjugate.compensation.shifted_geometry`)."""
    geom = result.geometry
    n = len(result.sections)
    if result.params.cup.compensation is not Compensation.FLEXSPLINE_SHIFT:
        return [geom] * n
    from ..conjugate.compensation import shifted_geometry

    var = result.variants.get(Compensation.FLEXSPLINE_SHIFT.value)
    if var is None or len(var.sections) != n:
        raise CadError("a flexspline-shift design without its per-section FS profile shifts")
    return [shifted_geometry(geom, v.x1) for v in var.sections]


def meshing_teeth(result: DesignResult, count: int, phi_h: float, z: int) -> list[int]:
    """``count`` consecutive tooth (or space) indices centred on the meshing zone: the WG major
    axis at ``phi_h`` (the meshing zones of both flanks are symmetric about it)."""
    if not 1 <= count <= z:
        raise InputError("teeth", f"must be in [1, {z}], got {count}")
    return nearest_teeth(count, phi_h, z)


def _faces_from_loops(
    loops: Sequence[list[EdgeSpec]],
    zs: Sequence[float],
    ruled: bool,
    inner: Sequence[list[EdgeSpec]] | None,
    inner_ruled: bool,
    inner_is_hole_of: str,
) -> object:
    """Loft ``loops`` (and the optional second loop family), add caps, sew."""
    return _solid_and_volume(loops, zs, ruled, inner, inner_ruled, inner_is_hole_of)[0]


def _solid_and_volume(
    loops: Sequence[list[EdgeSpec]],
    zs: Sequence[float],
    ruled: bool,
    inner: Sequence[list[EdgeSpec]] | None,
    inner_ruled: bool,
    inner_is_hole_of: str,
    with_volume: bool = False,
) -> tuple[object, float | None]:
    """:func:`_faces_from_loops`; the solid and, with ``with_volume``, its OCC volume (the
    solid then oriented by its sign, :func:`occ.orient_by_volume`)."""
    wires = [occ.wire(lp, z) for lp, z in zip(loops, zs, strict=True)]
    shapes = [occ.loft_shell(wires, ruled)]
    ccw = [loop_is_ccw(loops[k]) for k in (0, -1)]
    if inner is not None:
        iw = [occ.wire(lp, z) for lp, z in zip(inner, zs, strict=True)]
        iccw = [loop_is_ccw(inner[k]) for k in (0, -1)]
        if inner_ruled:
            iw = [iw[0], iw[-1]]
        for n, k in enumerate((0, -1)):
            z = zs[k]
            if inner_is_hole_of == "inner":  # CS: outer circle is the outer wire
                face = occ.planar_face(iw[k], wires[k], z=z, outer_ccw=iccw[n], inner_ccw=ccw[n])
            else:  # FS: tooth ring outside, bore is the hole
                face = occ.planar_face(wires[k], iw[k], z=z, outer_ccw=ccw[n], inner_ccw=iccw[n])
            shapes.append(face)
        shapes.insert(1, occ.loft_shell(iw, inner_ruled))
    else:
        for n, k in enumerate((0, -1)):
            shapes.append(occ.planar_face(wires[k], z=zs[k], outer_ccw=ccw[n]))
    if not with_volume:
        return occ.sew_solid(shapes), None
    solid = occ.sew_solid(shapes, orient=False)
    return solid, occ.orient_by_volume(solid)


def _cs_profiles(
    result: DesignResult, model: CircularSplineModel
) -> tuple[list[CSProfile], list[float], bool]:
    secs = result.sections[::-1]  # increasing z: section N first
    if model is CircularSplineModel.SPATIAL:
        return [s.profile for s in secs], [s.axial_position for s in secs], False
    if model is CircularSplineModel.RULED:
        return (
            [secs[0].profile, secs[-1].profile],
            [secs[0].axial_position, secs[-1].axial_position],
            True,
        )
    p: CSProfile = result.planar.profile
    return [p, p], [secs[0].axial_position, secs[-1].axial_position], True


def build_circular_spline(
    result: DesignResult,
    model: CircularSplineModel | str = "spatial",
    *,
    teeth: int | None = None,
    outer_radius: float | None = None,
    wg_angle: float = 0.0,
    sampling: SamplingParams = DEFAULT_SAMPLING,
    with_volume: bool = False,
) -> Part:
    """The circular spline solid.

    Parameters
    ----------
    result : the design.
    model : :class:`CircularSplineModel` (spatial, ruled or planar).
    teeth : None for all z2 spaces, or K spaces centred on the WG major axis at ``wg_angle``.
    outer_radius : blank outer radius (mm); default :func:`default_outer_radius`.
    wg_angle : rad, only used to place the ``teeth`` sector.
    with_volume : also compute the OCC volume (``Part.volume``) and orient the solid by its
        sign instead of classifying a point (the same solid; cheaper when the volume is needed).
    """
    model = CircularSplineModel(model)
    geom = result.geometry
    ro = outer_radius if outer_radius is not None else default_outer_radius(result)
    if ro <= max(s.profile.root_radius for s in result.sections):
        raise InputError("outer_radius", f"CS outer radius {ro:.4f} mm must exceed the root radius")
    profiles, zs, ruled = _cs_profiles(result, model)
    spaces = None if teeth is None else meshing_teeth(result, teeth, wg_angle, geom.z2)
    sampling = _for_profile(geom, sampling)
    corners = cs_corners(profiles)  # non-involute flanks split at their corners
    loops = [
        cs_loop(p, geom.z2, spaces, ro, sampling, c) for p, c in zip(profiles, corners, strict=True)
    ]
    if spaces is None:
        outer = [cs_outer_loop(ro) for _ in zs]
        shape, vol = _solid_and_volume(loops, zs, ruled, outer, True, "inner", with_volume)
        areas = np.array([math.pi * ro**2 - loop_area(lp) for lp in loops])
    else:
        shape, vol = _solid_and_volume(loops, zs, ruled, None, True, "", with_volume)
        areas = np.array([loop_area(lp) for lp in loops])
    mid = None
    if ruled:
        # the ruled section at mid-face is the mean of the end loops (point by point)
        mid_loops = [
            EdgeSpec(a.kind, 0.5 * (a.points + b.points))
            for a, b in zip(loops[0], loops[-1], strict=True)
        ]
        mid = (math.pi * ro**2 - loop_area(mid_loops)) if spaces is None else loop_area(mid_loops)
    return Part(
        f"circular_spline_{model.value}",
        shape,
        np.asarray(zs),
        areas,
        ruled,
        mid,
        {"outer_radius": ro, "spaces": spaces},
        volume=vol,
    )


def _section_curves(result: DesignResult) -> tuple[list[NeutralCurve], list[float]]:
    idx = range(len(result.sections) - 1, -1, -1)
    return ([result.curves[k] for k in idx], [result.sections[k].axial_position for k in idx])


def build_flexspline(
    result: DesignResult,
    *,
    wg_angle: float = 0.0,
    teeth: int | None = None,
    extra_rotation: float = 0.0,
    sampling: SamplingParams = DEFAULT_SAMPLING,
    with_volume: bool = False,
) -> Part:
    """The deformed flexspline tooth ring at WG angle ``wg_angle`` (rad).

    The tooth of section k is that of :func:`fs_geometries` (the FS profile shift x1_k of the
    flexspline-shift compensation), lofted through all N sections.

    Every tooth is placed in every section by the kinematics of its section's neutral curve
    (:func:`strainwave.kinematics.motion.tooth_to_cs`); the rim runs down to the bore, which is
    the deformed neutral curve offset inward by ``rf1 - r_m`` (the neutral curve is the middle of
    the rim).  ``extra_rotation`` (rad) turns the finished FS about the axis (interference
    tests).  ``teeth``: K teeth centred on the major axis instead of all z1.  ``with_volume``:
    as for :func:`build_circular_spline`.
    """
    geom = result.geometry
    curves, zs = _section_curves(result)
    tooth_idx = None
    if teeth is not None:
        # tooth i sits in space i: centre the FS teeth on the same indices as the CS spaces
        tooth_idx = meshing_teeth(result, teeth, wg_angle, geom.z2)
    sampling = _for_profile(geom, sampling)
    geoms = fs_geometries(result)[::-1]  # increasing z, like curves
    loops = [
        fs_loop(g, c, wg_angle, tooth_idx, sampling) for g, c in zip(geoms, curves, strict=True)
    ]
    if tooth_idx is None:
        bores = [bore_loop(geom, c, wg_angle, sampling) for c in curves]
        shape, vol = _solid_and_volume(loops, zs, False, bores, False, "outer", with_volume)
        areas = np.array([loop_area(lp) - loop_area(b) for lp, b in zip(loops, bores, strict=True)])
    else:
        shape, vol = _solid_and_volume(loops, zs, False, None, False, "", with_volume)
        areas = np.array([loop_area(lp) for lp in loops])
    if extra_rotation:
        shape = occ.rotate_z(shape, extra_rotation)
        vol = None  # the check computes the volume of the turned solid
    return Part(
        "flexspline",
        shape,
        np.asarray(zs),
        areas,
        False,
        None,
        {"teeth": tooth_idx, "wg_angle": wg_angle, "extra_rotation": extra_rotation},
        volume=vol,
    )


def default_roller_radius(result: DesignResult) -> float:
    """Default roller radius of a four-roller wave generator: 0.2 r_m (mm)."""
    return ROLLER_RADIUS_FRACTION * result.geometry.neutral_radius


def _roller_centres(
    result: DesignResult, radius: float, wg_angle: float
) -> tuple[np.ndarray, list[int], np.ndarray]:
    """Centres ``(4, 2)`` (CS frame) of the four rollers, the 1-based section each touches and
    the clearance matrix ``(4, N)`` (mm, distance centre -> bore minus ``radius``).

    Roller j sits at the material angle ``a_j`` in (beta, -beta, pi - beta, pi + beta).  For
    every section k the candidate centre lies on the bore normal at the bore point of ``a_j``,
    inward by ``radius`` (so it touches that section's bore there); the straight roller is the
    candidate that clears the bores of all sections, i.e. the one with the largest minimum
    clearance (it touches its own section, 0 mm, and clears the others)."""
    geom = result.geometry
    beta = result.params.wave_generator.installation_angle
    angles = np.array([beta, -beta, math.pi - beta, math.pi + beta])
    curves = result.curves
    centres: list[np.ndarray] = []
    touch: list[int] = []
    clear: list[np.ndarray] = []

    def gaps_of(centre: np.ndarray) -> np.ndarray:
        return np.array([bore_distance(geom, cj, centre, wg_angle)[0] - radius for cj in curves])

    for a in angles:
        cands = [bore_points(geom, c, np.array([a]), wg_angle, inset=radius)[0] for c in curves]
        all_gaps = [gaps_of(c) for c in cands]
        # the first candidate with the largest minimum clearance (ties keep the earlier one)
        k = max(range(len(cands)), key=lambda i: (all_gaps[i].min(), -i))
        cand, k1, gaps = cands[k], k + 1, all_gaps[k]
        if gaps.min() < 0:
            # first-order kinematics: the frame normal is not exactly the curve normal, the bore
            # comes up to ~0.05 um closer beside the contact point; step inward by that much
            b = bore_points(geom, curves[k1 - 1], np.array([a]), wg_angle)[0]
            u = (cand - b) / np.hypot(*(cand - b))
            cand = cand - gaps.min() * u
            gaps = gaps_of(cand)
        centres.append(cand)
        touch.append(k1)
        clear.append(gaps)
    return np.array(centres), touch, np.array(clear)


def build_wave_generator(
    result: DesignResult,
    *,
    wg_angle: float = 0.0,
    sampling: SamplingParams = DEFAULT_SAMPLING,
    roller_radius: float | None = None,
    with_volume: bool = False,
) -> Part:
    """The wave generator at WG angle ``wg_angle`` (rad), following ``wave_generator.shape``.

    * ``four_roller``: four straight rollers (cylinders of radius ``roller_radius``, default
      :func:`default_roller_radius` = 0.2 r_m, over ``L - b <= z <= L``) at the material angles
      +-beta and pi +- beta from the major axis.  Each roller centre lies on the bore normal at
      its contact point, inward by the roller radius, in the section where the bore at that
      angle is innermost (for a coned cup with w(beta) > 0 that is section N, the diaphragm
      end): the roller touches that bore and clears all the others (see :func:`_roller_centres`;
      the clearances are in ``meta``).  A compound of 4 solids, no hub.
    * ``two_disc``: two discs (straight cylinders) for section 1 (open end): the neutral-line
      disc of :class:`~strainwave.kinematics.cams.TwoDiscShape` offset inward by the half wall,
      radius ``disc_radius - (rf1 - r_m)``, centres at +-``eccentricity`` on the major axis, so
      the wrapped arc matches the section-1 bore.  A coned cup would need the discs tilted;
      straight discs cut into the bores of the other sections (less deformed).  2 solids.
    * every other shape: a cam whose surface is the deformed FS bore in every section (the
      bearing between cam and FS is not modelled); ``elliptical_cam``: the cam itself, the bore
      offset inward by ``wave_generator.bearing_thickness``.

    ``with_volume``: as for :func:`build_circular_spline` (the cam; the cylinders are not sewn).
    """
    geom = result.geometry
    wg = result.params.wave_generator
    curves, zs = _section_curves(result)
    z0, z1 = zs[0], zs[-1]
    if wg.shape is WaveGeneratorShape.FOUR_ROLLER:
        rho = roller_radius if roller_radius is not None else default_roller_radius(result)
        if not 0 < rho < geom.neutral_radius:
            raise CadError(f"roller radius must be in (0, r_m), got {rho!r} mm")
        centres, touch, clear = _roller_centres(result, rho, wg_angle)
        return _cylinders_part(
            "wave_generator",
            centres,
            [rho] * 4,
            z0,
            z1,
            {
                "kind": "four_roller",
                "wg_angle": wg_angle,
                "roller_radius": rho,
                "centres": centres,
                "contact_section": touch,
                "clearance": clear,
            },
        )
    if wg.shape is WaveGeneratorShape.TWO_DISC:
        disc = getattr(result.curves[0], "shape", None)  # section 1, the open end
        if not isinstance(disc, TwoDiscShape):
            raise CadError("a two-disc wave generator needs the two-disc neutral curve")
        rc = disc.disc_radius - (geom.rf1 - geom.neutral_radius)
        e = disc.eccentricity
        x, y = rotate(np.zeros(2), np.array([e, -e]), wg_angle)
        centres = np.stack([x, y], axis=-1)
        return _cylinders_part(
            "wave_generator",
            centres,
            [rc, rc],
            z0,
            z1,
            {
                "kind": "two_disc",
                "wg_angle": wg_angle,
                "disc_radius": rc,
                "eccentricity": e,
                "centres": centres,
            },
        )
    inset = wg.bearing_thickness if wg.shape is WaveGeneratorShape.ELLIPTICAL_CAM else 0.0
    loops = [bore_loop(geom, c, wg_angle, sampling, inset) for c in curves]
    shape, vol = _solid_and_volume(loops, zs, False, None, False, "", with_volume)
    areas = np.array([loop_area(lp) for lp in loops])
    return Part(
        "wave_generator",
        shape,
        np.asarray(zs),
        areas,
        False,
        None,
        {"kind": "cam", "wg_angle": wg_angle, "inset": inset},
        volume=vol,
    )


def _cylinders_part(
    name: str,
    centres: np.ndarray,
    radii: Sequence[float],
    z0: float,
    z1: float,
    meta: dict,
) -> Part:
    """A compound of straight cylinders; the volume estimate uses the numpy polygon areas of
    the circles (not OCC)."""
    shapes = [occ.cylinder(c, r, z0, z1) for c, r in zip(centres, radii, strict=True)]
    area = sum(loop_area(circle_loop(c, r)) for c, r in zip(centres, radii, strict=True))
    return Part(
        name,
        occ.compound(shapes),
        np.array([z0, z1]),
        np.array([area, area]),
        True,
        area,
        meta,
        len(shapes),
    )
