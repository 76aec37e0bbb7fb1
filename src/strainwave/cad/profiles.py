"""Section loops of the solids as pure-numpy edge lists (no OCP).

Every solid is built from transverse *section loops*: ordered lists of :class:`EdgeSpec`
(a B-spline through ``(n, 2)`` points, a three-point arc or a line) in the CS frame of
:mod:`strainwave.conventions` (a direction at angle ``a`` is ``(sin a, cos a)``).  Going along a
loop the angle increases.  The same point counts are used in every section so the lofted faces
share one parameterisation.

Tooth placement with the CS fixed and the WG at angle ``phi_H``: the FS body has turned by
``-(z2 - z1)/z1 phi_H``, so FS tooth ``i`` has the material angle
``phi_i = -(z2/z1) phi_H + 2 pi i / z1`` and sits in CS space ``i`` (tooth 0 in space 0 at
``phi_H = 0``); it is placed with :func:`strainwave.kinematics.motion.tooth_to_cs`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..analysis.backlash import CircularSplineProfile, CSProfile
from ..conventions import FloatArray, rotate
from ..design import fs_flanks
from ..geometry.gear import GearGeometry
from ..kinematics.motion import tooth_to_cs
from ..kinematics.neutral_curve import NeutralCurve

__all__ = [
    "EdgeSpec",
    "SamplingParams",
    "polar",
    "tooth_material_angles",
    "cs_loop",
    "cs_outer_loop",
    "fs_loop",
    "bore_loop",
    "bore_points",
    "bore_distance",
    "circle_loop",
    "loop_points",
    "loop_area",
    "loop_is_ccw",
    "ruled_profile_points",
    "arc_length_radii",
    "flank_corner",
    "corner_counts",
    "cs_corners",
    "nearest_teeth",
]


@dataclass(frozen=True)
class EdgeSpec:
    """One edge of a section loop.

    kind : 'spline' (B-spline through ``points``), 'periodic' (closed B-spline), 'arc'
        (through the three rows start, middle, end) or 'line' (two rows).
    points : (n, 2) float, mm, CS frame.
    """

    kind: str
    points: FloatArray

    @property
    def start(self) -> FloatArray:
        """First point of the edge, (2,) mm."""
        return self.points[0]

    @property
    def end(self) -> FloatArray:
        """Last point of the edge (the first for a periodic one), (2,) mm."""
        return self.points[0] if self.kind == "periodic" else self.points[-1]


@dataclass(frozen=True)
class SamplingParams:
    """Point counts of the section edges.

    flank_points : int
        Interpolation points per involute flank.  A cubic interpolant through 17 points of an
        involute spanning 0.8 mm deviates < 1e-6 mm from it (checked in tests/test_cad.py).
    root_points : int
        Points of an FS root between two teeth (the deformed root is not a circle).
    bore_points : int
        Points of the closed FS bore B-spline.
    """

    flank_points: int = 17
    root_points: int = 9
    bore_points: int = 401


DEFAULT_SAMPLING = SamplingParams()


def polar(radius: ArrayLike, angle: ArrayLike) -> FloatArray:
    """Points ``(n, 2)`` at ``radius`` (mm) and angle (rad, from +y towards +x); scalars and
    sequences broadcast against each other."""
    r, a = np.broadcast_arrays(np.asarray(radius, float), np.asarray(angle, float))
    return np.stack([r * np.sin(a), r * np.cos(a)], axis=-1)


def tooth_material_angles(z1: int, z2: int, phi_h: float, teeth: Sequence[int]) -> FloatArray:
    """Material angles ``phi_i = -(z2/z1) phi_H + 2 pi i / z1`` (rad) of FS teeth ``i``."""
    return -(z2 / z1) * phi_h + 2 * math.pi * np.asarray(teeth, dtype=float) / z1


def nearest_teeth(count: int, centre_angle: float, pitch_count: int) -> list[int]:
    """``count`` consecutive tooth / space indices centred on the CS angle ``centre_angle``."""
    c = int(round(centre_angle * pitch_count / (2 * math.pi)))
    lo = c - (count - 1) // 2
    return list(range(lo, lo + count))


def _flank_radii(profile: CSProfile, n: int) -> FloatArray:
    return np.linspace(profile.tip_radius, profile.root_radius, n)


#: A non-involute CS flank has a corner where its turning angle over a stretch of at most
#: ``_CORNER_GAP`` (mm) of arc length adds up to more than this (rad): the top of the swept
#: boundary, where the path of the FS tip corner (tangent to the circle there) meets the
#: radial continuation to the root circle (0.4-0.9 rad over the stretch for the S tooth and
#: DCTA presets; the rest of the right angle is the curvature of the path just below it).
_CORNER_TURN = 0.1
_CORNER_GAP = 2e-3
#: The two edges of a flank split at its corner take points graded towards it, arc length
#: from the corner ~ (parameter distance)^(_GRADE + 1): the kink where the envelope ends a few
#: um before the corner (the boundary turns into the path of the FS tip corner) lies among
#: points ~1 um apart (equally spaced points, 18 um apart, left 1.1 um there)
_GRADE = 2


def _dense_flank(profile: CSProfile, side: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(R, points, s)``: a dense polyline of a non-involute CS flank (4001 equally spaced
    radii and every node of the profile, so its corners are vertices) and its arc length."""
    ra, rf = profile.tip_radius, profile.root_radius
    nodes = np.asarray(getattr(profile, "radii", np.empty(0)), dtype=float)
    R = np.unique(np.concatenate([np.linspace(ra, rf, 4001), nodes[(nodes > ra) & (nodes < rf)]]))
    pts = polar(R, side * profile.half_angle(R, side))
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    return R, pts, s


def flank_corner(profile: CSProfile, side: int) -> float | None:
    """Radius (mm) of the corner of a non-involute CS flank on ``side``, or None.

    Groups of vertices of the dense polyline (:func:`_dense_flank`) turning > 0.01 rad each,
    closer than ``_CORNER_GAP`` along it, whose *signed* total turning exceeds
    ``_CORNER_TURN`` (a zigzag of nearly coincident nodes turns forth and back and cancels);
    of the group turning most, the vertex turning most that way (a node of the profile)."""
    R, pts, s = _dense_flank(profile, side)
    d = np.diff(pts, axis=0)
    turn = np.diff(np.unwrap(np.arctan2(d[:, 1], d[:, 0])))  # at vertices 1 .. n-2
    big = np.nonzero(np.abs(turn) > 0.01)[0]
    best: tuple[float, float] | None = None
    if big.size == 0:
        return None
    for g in np.split(big, np.nonzero(np.diff(s[big + 1]) > _CORNER_GAP)[0] + 1):
        total = float(turn[g].sum())
        if abs(total) > _CORNER_TURN and (best is None or abs(total) > best[0]):
            best = (abs(total), float(R[g[int(np.argmax(turn[g] * np.sign(total)))] + 1]))
    return None if best is None else best[1]


def corner_counts(n: int) -> tuple[int, int]:
    """Points of the two B-splines of a CS flank split at its corner, for ``n`` points of the
    whole flank: tip -> corner and corner -> root (the radial continuation to the root circle),
    sharing the corner point (65 -> 57 + 9)."""
    n2 = max(5, (n - 1) // 8 + 1)
    return n - n2 + 1, n2


def arc_length_radii(
    profile: CSProfile, side: int, r0: float, r1: float, n: int, grade: int = 0
) -> FloatArray:
    """``n`` radii (mm) from ``r0`` to ``r1`` of points equally spaced along a non-involute
    CS flank (the B-spline edges are interpolated at equally spaced parameters: points equally
    spaced along the curve make the parameter its arc length).  ``grade`` > 0: graded towards
    ``r1`` instead, arc length to it ~ (1 - u)^(grade + 1) for the parameter u; < 0: towards
    ``r0``, ~ u^(1 - grade).  Every point lies on the profile; the ends are ``r0`` and ``r1``
    exactly."""
    R, _, s = _dense_flank(profile, side)
    s0, s1 = np.interp([r0, r1], R, s)
    u = np.linspace(0.0, 1.0, n)
    if grade > 0:  # dense towards r1: s - s1 ~ (1 - u)^(grade + 1)
        u = 1.0 - (1.0 - u) ** (grade + 1)
    elif grade < 0:  # dense towards r0
        u = u ** (1 - grade)
    out = np.interp(s0 + (s1 - s0) * u, s, R)
    out[0], out[-1] = r0, r1
    if np.any(np.diff(out) <= 0.0):
        raise ValueError("the CS flank points do not run from the tip to the root radius")
    return out


def _conjugate_flank(
    profile: CSProfile, side: int, n: int, corner: float | None
) -> list[FloatArray]:
    """Radii (tip -> root) of the B-spline edges of a non-involute CS flank: one edge of ``n``
    points equally spaced along it, or two split at ``corner`` (:func:`corner_counts`), their
    points graded towards the corner (``_GRADE``)."""
    ra, rf = profile.tip_radius, profile.root_radius
    if corner is None:
        return [arc_length_radii(profile, side, ra, rf, n)]
    n1, n2 = corner_counts(n)
    return [
        arc_length_radii(profile, side, ra, corner, n1, _GRADE),
        arc_length_radii(profile, side, corner, rf, n2, -_GRADE),
    ]


def cs_corners(profiles: Sequence[CSProfile]) -> list[tuple[float, float] | None]:
    """Per profile ``(right, left)`` corner radii for :func:`cs_loop`, or None for all when a
    profile is an involute or any flank has no corner: the loops lofted into one solid must
    have the same edges."""
    out: list[tuple[float, float] | None] = []
    for p in profiles:
        if isinstance(p, CircularSplineProfile):
            return [None] * len(profiles)
        right, left = flank_corner(p, 1), flank_corner(p, -1)
        if right is None or left is None:
            return [None] * len(profiles)
        out.append((right, left))
    return out


def cs_loop(
    profile: CSProfile,
    z2: int,
    spaces: Sequence[int] | None = None,
    outer_radius: float | None = None,
    sampling: SamplingParams = DEFAULT_SAMPLING,
    corners: tuple[float, float] | None = None,
) -> list[EdgeSpec]:
    """The CS tooth-ring loop of one section.

    Per space j (axis at ``a_j = 2 pi j / z2``): left flank tip -> root, root arc, right flank
    root -> tip, tip arc to the next space: 4 edges per tooth (CAD-NOTES).  ``spaces=None``: all
    z2 spaces (a closed ring; the blank's outer circle is a separate loop).  A list of
    consecutive spaces gives a closed *sector* loop: the tip arcs are cut at the middle of the
    CS teeth around it and closed by radial lines and an arc at ``outer_radius``.

    An involute flank is one B-spline through ``sampling.flank_points`` equally spaced radii.
    A non-involute flank (the conjugate) takes points equally spaced along it
    (:func:`arc_length_radii`), and with ``corners`` (the right and left corner radii,
    :func:`cs_corners`) it is two B-splines split at its corner, their points graded towards
    it, 6 edges per tooth: no cubic through the points of one edge can turn that corner (65
    equally spaced radii left the S-tooth flank 2.8 um outside its profile there, where the FS
    tip touches it at the major axis; now <= 0.23 um anywhere, most of it at a 0.1 rad kink
    of section 1 and at 2.8 um gaps between the profile's nodes).
    """
    full = spaces is None
    idx = list(range(z2)) if spaces is None else list(spaces)
    if isinstance(profile, CircularSplineProfile):  # involute: equally spaced radii
        R_r = [_flank_radii(profile, sampling.flank_points)]
        R_l = R_r
    else:  # the conjugate: along the curve, split at its corners
        n = sampling.flank_points
        R_r = _conjugate_flank(profile, 1, n, None if corners is None else corners[0])
        R_l = _conjugate_flank(profile, -1, n, None if corners is None else corners[1])
    eta_rs = [profile.half_angle(x, 1) for x in R_r]
    eta_ls = [profile.half_angle(x, -1) for x in R_l]
    eta_r = np.concatenate(eta_rs)  # [0]: the tip, [-1]: the root
    eta_l = np.concatenate(eta_ls)
    ra, rf = profile.tip_radius, profile.root_radius
    pitch = 2 * math.pi / z2
    edges: list[EdgeSpec] = []
    if not full:
        a0 = idx[0] * pitch - pitch / 2
        edges.append(
            EdgeSpec(
                "arc",
                polar(ra, [a0, (a0 + idx[0] * pitch - eta_l[0]) / 2, idx[0] * pitch - eta_l[0]]),
            )
        )
    for n, j in enumerate(idx):
        a = j * pitch
        for x, e in zip(R_l, eta_ls, strict=True):  # left flank, tip -> root
            edges.append(EdgeSpec("spline", polar(x, a - e)))
        edges.append(
            EdgeSpec(
                "arc", polar(rf, [a - eta_l[-1], a + (eta_r[-1] - eta_l[-1]) / 2, a + eta_r[-1]])
            )
        )
        for x, e in zip(R_r[::-1], eta_rs[::-1], strict=True):  # right flank, root -> tip
            edges.append(EdgeSpec("spline", polar(x[::-1], a + e[::-1])))
        t0 = a + eta_r[0]
        if full or n < len(idx) - 1:
            t1 = a + pitch - eta_l[0]
        else:
            t1 = a + pitch / 2
        edges.append(EdgeSpec("arc", polar(ra, [t0, (t0 + t1) / 2, t1])))
    if not full:
        if outer_radius is None:
            raise ValueError("a sector loop needs outer_radius")
        a0 = idx[0] * pitch - pitch / 2
        a1 = idx[-1] * pitch + pitch / 2
        edges.append(EdgeSpec("line", polar([ra, outer_radius], [a1, a1])))
        edges.append(EdgeSpec("arc", polar(outer_radius, [a1, (a0 + a1) / 2, a0])))
        edges.append(EdgeSpec("line", polar([outer_radius, ra], [a0, a0])))
    return edges


def cs_outer_loop(outer_radius: float) -> list[EdgeSpec]:
    """The blank's outer circle as two arcs (mm)."""
    return [
        EdgeSpec("arc", polar(outer_radius, [0.0, math.pi / 2, math.pi])),
        EdgeSpec("arc", polar(outer_radius, [math.pi, 1.5 * math.pi, 2 * math.pi])),
    ]


def _wg_to_cs(points: FloatArray, phi_h: float) -> FloatArray:
    x, y = rotate(points[..., 0], points[..., 1], phi_h)
    return np.stack([x, y], axis=-1)


def _offset_curve(curve: NeutralCurve, phi: ArrayLike, offset: float, phi_h: float) -> FloatArray:
    """Points ``P(phi) + offset N(phi)`` of the deformed neutral curve, in the CS frame."""
    fr = curve.frame(np.asarray(phi, dtype=float))
    nu = fr.normal_angle
    pts = fr.point + offset * np.stack([np.sin(nu), np.cos(nu)], axis=-1)
    return _wg_to_cs(pts, phi_h)


def fs_loop(
    geom: GearGeometry,
    curve: NeutralCurve,
    phi_h: float,
    teeth: Sequence[int] | None = None,
    sampling: SamplingParams = DEFAULT_SAMPLING,
) -> list[EdgeSpec]:
    """The deformed FS tooth-ring loop of one section (CS frame, WG at ``phi_h`` rad).

    Per tooth: left flank root -> tip, tip arc (radius ra1 about the FS centre of the tooth
    frame), right flank tip -> root, root to the next tooth.  The root follows the neutral curve
    offset outward by ``rf1 - r_m``, blended linearly so that it meets the flank feet exactly.
    ``teeth=None``: all z1 teeth (a closed ring; the bore is :func:`bore_loop`).  A list of
    consecutive teeth gives a closed sector loop: half roots at both ends, lines along the
    normal down to the bore and the bore between them.
    """
    full = teeth is None
    idx = list(range(geom.z1)) if teeth is None else list(teeth)
    fl = fs_flanks(geom, geom.rf1)
    t = np.linspace(fl[1].t_min, fl[1].t_max, sampling.flank_points)
    phis = tooth_material_angles(geom.z1, geom.z2, phi_h, idx)
    frame = curve.frame(phis)
    phi_arr = np.full(len(idx), phi_h)
    left_s1 = fl[-1].points(t)  # root -> tip
    right_s1 = fl[1].points(t[::-1])  # tip -> root
    tip_s1 = np.array([left_s1[-1], [0.0, geom.ra1 - geom.neutral_radius], right_s1[0]])
    left = tooth_to_cs(frame, phi_arr, left_s1)
    right = tooth_to_cs(frame, phi_arr, right_s1)
    tip = tooth_to_cs(frame, phi_arr, tip_s1)
    a_root = float(fl[1].polar(fl[1].t_min)[1])  # foot angle from the tooth axis
    h_root = geom.rf1 - geom.neutral_radius
    pitch = 2 * math.pi / geom.z1
    s = np.linspace(0.0, 1.0, sampling.root_points)

    def root(p_start: FloatArray, p_end: FloatArray, f0: float, f1: float) -> EdgeSpec:
        pts = _offset_curve(curve, f0 + s * (f1 - f0), h_root, phi_h)
        pts = pts + (1 - s)[:, None] * (p_start - pts[0]) + s[:, None] * (p_end - pts[-1])
        return EdgeSpec("spline", pts)

    edges: list[EdgeSpec] = []
    if not full:
        f0 = phis[0] - pitch / 2
        p0 = _offset_curve(curve, [f0], h_root, phi_h)[0]
        edges.append(root(p0, left[0, 0], f0, phis[0] - a_root))
    for n in range(len(idx)):
        edges.append(EdgeSpec("spline", left[n]))
        edges.append(EdgeSpec("arc", tip[n]))
        edges.append(EdgeSpec("spline", right[n]))
        if full or n < len(idx) - 1:
            nxt = (n + 1) % len(idx)
            if full and nxt == 0:
                start_next = left[0, 0]
            else:
                start_next = left[nxt, 0]
            edges.append(root(right[n, -1], start_next, phis[n] + a_root, phis[n] + pitch - a_root))
        else:
            f1 = phis[n] + pitch / 2
            p1 = _offset_curve(curve, [f1], h_root, phi_h)[0]
            edges.append(root(right[n, -1], p1, phis[n] + a_root, f1))
    if not full:
        f0, f1 = phis[0] - pitch / 2, phis[-1] + pitch / 2
        top1 = _offset_curve(curve, [f1], h_root, phi_h)[0]
        bot1 = _offset_curve(curve, [f1], -h_root, phi_h)[0]
        top0 = _offset_curve(curve, [f0], h_root, phi_h)[0]
        bot0 = _offset_curve(curve, [f0], -h_root, phi_h)[0]
        edges.append(EdgeSpec("line", np.array([top1, bot1])))
        nb = max(5, int(sampling.bore_points * (f1 - f0) / (2 * math.pi)) | 1)
        edges.append(
            EdgeSpec("spline", _offset_curve(curve, np.linspace(f1, f0, nb), -h_root, phi_h))
        )
        edges.append(EdgeSpec("line", np.array([bot0, top0])))
    return edges


def bore_loop(
    geom: GearGeometry,
    curve: NeutralCurve,
    phi_h: float,
    sampling: SamplingParams = DEFAULT_SAMPLING,
    inset: float = 0.0,
) -> list[EdgeSpec]:
    """The FS bore (inner rim wall) of one section: the deformed neutral curve offset inward by
    ``rf1 - r_m``, so the neutral curve is the middle of the rim (a closed periodic B-spline).
    ``inset`` (mm) moves the loop further inward along the normal (the elliptical cam below
    its flexible bearing)."""
    n = sampling.bore_points
    phi = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    return [EdgeSpec("periodic", bore_points(geom, curve, phi, phi_h, inset))]


def bore_points(
    geom: GearGeometry, curve: NeutralCurve, phi: FloatArray, phi_h: float, inset: float = 0.0
) -> FloatArray:
    """Points ``(n, 2)`` of the exact FS bore at material angles ``phi`` (rad), CS frame, WG at
    ``phi_h``; ``inset`` (mm) further inward along the bore normal."""
    return _offset_curve(curve, phi, -(geom.rf1 - geom.neutral_radius) - inset, phi_h)


def bore_distance(
    geom: GearGeometry,
    curve: NeutralCurve,
    point: FloatArray,
    phi_h: float,
    samples: int = 3601,
) -> tuple[float, float]:
    """Minimum distance (mm) from ``point`` (CS frame) to the exact bore curve of ``curve`` and
    the material angle (rad) where it occurs: a dense scan of the closed curve, then a bounded
    scalar minimisation around the best sample (about 1e-10 mm, independent of OCC)."""
    from scipy.optimize import minimize_scalar

    point = np.asarray(point, dtype=float)
    phi = np.linspace(-math.pi, math.pi, samples)
    d = np.hypot(*(bore_points(geom, curve, phi, phi_h) - point).T)
    k = int(np.argmin(d))
    step = phi[1] - phi[0]

    def f(x: float) -> float:
        return float(np.hypot(*(bore_points(geom, curve, np.array([x]), phi_h)[0] - point)))

    res = minimize_scalar(
        f, bounds=(phi[k] - step, phi[k] + step), method="bounded", options={"xatol": 1e-12}
    )
    return (float(res.fun), float(res.x)) if res.fun < d[k] else (float(d[k]), float(phi[k]))


def circle_loop(centre: FloatArray, radius: float) -> list[EdgeSpec]:
    """A circle (centre ``(2,)`` mm, radius mm) as two arcs, for the area estimates."""
    c = np.asarray(centre, dtype=float)
    return [
        EdgeSpec("arc", c + polar(radius, [0.0, math.pi / 2, math.pi])),
        EdgeSpec("arc", c + polar(radius, [math.pi, 1.5 * math.pi, 2 * math.pi])),
    ]


#: Longest chord (mm) of the polygons used for the independent area estimate: the area deficit
#: of a chord c on radius r is ~ c^3 / (12 r) per chord, < 1e-9 of a section at 5 um.
_MAX_CHORD = 0.005


def _sample_edge(e: EdgeSpec, per_edge: int) -> FloatArray:
    p = e.points
    length = float(np.sum(np.hypot(*np.diff(p, axis=0).T)))
    per_edge = max(per_edge, int(length / _MAX_CHORD) + 2)
    if e.kind == "line":
        s = np.linspace(0.0, 1.0, per_edge)[:, None]
        return p[0] + s * (p[1] - p[0])
    if e.kind == "arc":
        centre, r = _circle(p)
        a0 = np.arctan2(*(p[0] - centre))
        am = np.arctan2(*(p[1] - centre))
        a1 = np.arctan2(*(p[2] - centre))
        d1 = (am - a0 + math.pi) % (2 * math.pi) - math.pi
        d2 = (a1 - am + math.pi) % (2 * math.pi) - math.pi
        a = a0 + np.linspace(0.0, d1 + d2, per_edge)
        return centre + polar(r, a)
    if e.kind == "periodic":
        from scipy.interpolate import CubicSpline

        pts = np.vstack([p, p[:1]])
        u = np.linspace(0.0, 1.0, len(pts))
        cs = CubicSpline(u, pts, bc_type="periodic")
        return cs(np.linspace(0.0, 1.0, per_edge))
    from scipy.interpolate import CubicSpline

    u = np.linspace(0.0, 1.0, len(p))
    return CubicSpline(u, p, bc_type="not-a-knot")(np.linspace(0.0, 1.0, per_edge))


def _circle(p: FloatArray) -> tuple[FloatArray, float]:
    (x1, y1), (x2, y2), (x3, y3) = p
    d = 2 * (x1 * (y2 - y3) + x2 * (y3 - y1) + x3 * (y1 - y2))
    ux = (
        (x1**2 + y1**2) * (y2 - y3) + (x2**2 + y2**2) * (y3 - y1) + (x3**2 + y3**2) * (y1 - y2)
    ) / d
    uy = (
        (x1**2 + y1**2) * (x3 - x2) + (x2**2 + y2**2) * (x1 - x3) + (x3**2 + y3**2) * (x2 - x1)
    ) / d
    c = np.array([ux, uy])
    return c, float(np.hypot(*(p[0] - c)))


def _circles(p: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Centres ``(k, 2)`` and radii ``(k,)`` of the circles through the point triples
    ``p`` ``(k, 3, 2)`` (the formula of :func:`_circle`, vectorised)."""
    x1, y1 = p[:, 0, 0], p[:, 0, 1]
    x2, y2 = p[:, 1, 0], p[:, 1, 1]
    x3, y3 = p[:, 2, 0], p[:, 2, 1]
    d = 2 * (x1 * (y2 - y3) + x2 * (y3 - y1) + x3 * (y1 - y2))
    s1, s2, s3 = x1**2 + y1**2, x2**2 + y2**2, x3**2 + y3**2
    ux = (s1 * (y2 - y3) + s2 * (y3 - y1) + s3 * (y1 - y2)) / d
    uy = (s1 * (x3 - x2) + s2 * (x1 - x3) + s3 * (x2 - x1)) / d
    c = np.stack([ux, uy], axis=-1)
    return c, np.hypot(x1 - ux, y1 - uy)


def _sample_count(e: EdgeSpec, per_edge: int) -> int:
    p = e.points
    length = float(np.sum(np.hypot(*np.diff(p, axis=0).T)))
    return max(per_edge, int(length / _MAX_CHORD) + 2)


def _sample_counts(edges: Sequence[EdgeSpec], per_edge: int) -> list[int]:
    """:func:`_sample_count` of every edge, the edges of one kind and point count at once
    (the same float operations row by row: equal counts, tested)."""
    counts = [0] * len(edges)
    same: dict[tuple[str, int], list[int]] = {}
    for i, e in enumerate(edges):
        same.setdefault((e.kind, len(e.points)), []).append(i)
    for idx in same.values():
        pts = np.stack([np.asarray(edges[i].points, dtype=float) for i in idx])  # (k, n, 2)
        d = np.diff(pts, axis=1)
        length = np.sum(np.hypot(d[..., 0], d[..., 1]), axis=-1)
        m = np.maximum(per_edge, (length / _MAX_CHORD).astype(int) + 2)
        for i, c in zip(idx, m.tolist(), strict=True):
            counts[i] = c
    return counts


def loop_points(edges: Sequence[EdgeSpec], per_edge: int = 64) -> FloatArray:
    """Dense polygon ``(n, 2)`` of a loop (each edge sampled independently of OCC).

    The (not-a-knot) spline edges with the same number of points and samples are fitted as one
    multi-column :class:`~scipy.interpolate.CubicSpline` (the same spline per edge, one banded
    solve for all of them instead of one spline object per edge); the sample counts of the
    edges of one kind and point count are computed at once (:func:`_sample_counts`)."""
    parts: list[FloatArray | None] = [None] * len(edges)
    groups: dict[tuple[int, int], list[int]] = {}
    arcs: dict[int, list[int]] = {}
    counts = _sample_counts(edges, per_edge)
    for i, e in enumerate(edges):
        if e.kind == "spline":
            groups.setdefault((len(e.points), counts[i]), []).append(i)
        elif e.kind == "arc":
            arcs.setdefault(counts[i], []).append(i)
        else:
            parts[i] = _sample_edge(e, per_edge)
    for m, idx in arcs.items():  # the arcs with m samples at once (as _sample_edge does each)
        pts = np.stack([np.asarray(edges[i].points, dtype=float) for i in idx])  # (k, 3, 2)
        centre, radius = _circles(pts)
        ang = np.arctan2(pts[..., 0] - centre[:, None, 0], pts[..., 1] - centre[:, None, 1])
        d1 = (ang[:, 1] - ang[:, 0] + math.pi) % (2 * math.pi) - math.pi
        d2 = (ang[:, 2] - ang[:, 1] + math.pi) % (2 * math.pi) - math.pi
        a = ang[:, :1] + (d1 + d2)[:, None] * np.linspace(0.0, 1.0, m)[None, :]
        vals = centre[:, None, :] + polar(radius[:, None], a)
        for j, i in enumerate(idx):
            parts[i] = vals[j]
    if groups:
        from scipy.interpolate import CubicSpline

        for (n, m), idx in groups.items():
            u = np.linspace(0.0, 1.0, n)
            y = np.stack([np.asarray(edges[i].points, dtype=float) for i in idx], axis=1)
            vals = CubicSpline(u, y, bc_type="not-a-knot", axis=0)(np.linspace(0.0, 1.0, m))
            for j, i in enumerate(idx):
                parts[i] = vals[:, j, :]
    done = [pt for pt in parts if pt is not None]
    return np.vstack(
        [pt[:-1] if e.kind != "periodic" else pt for pt, e in zip(done, edges, strict=True)]
    )


def _shoelace2(p: FloatArray) -> float:
    """Twice the signed area (mm^2) of the closed polygon ``p`` ``(n, 2)``: the pairwise sum
    of the cross products of consecutive points.  Not two BLAS dot products: their difference
    cancels (each is ~ n r^2 / 4pi), which left the area of a 120 000-point ring 3e-11 off
    (and dependent on the BLAS thread count), this sum 5e-15; and OpenBLAS's threads, woken
    for every long dot product, spin against the other CAD process on a busy machine."""
    x, y = p[:, 0], p[:, 1]
    return float(np.sum(x * np.roll(y, -1) - y * np.roll(x, -1)))


def loop_area(edges: Sequence[EdgeSpec], per_edge: int = 64) -> float:
    """Unsigned shoelace area (mm^2) of the polygon of a loop."""
    return abs(_shoelace2(loop_points(edges, per_edge))) / 2


def loop_is_ccw(edges: Sequence[EdgeSpec]) -> bool:
    """True if the loop runs counter-clockwise seen from +z (positive shoelace area of the
    polygon through all its edge points; the arcs' three points keep the sense of a simple
    loop)."""
    return _shoelace2(np.vstack([e.points for e in edges])) > 0


def ruled_profile_points(
    first: CSProfile,
    last: CSProfile,
    fraction: float,
    side: int,
    n: int = 401,
) -> FloatArray:
    """The ruled CS flank of space 0 at ``fraction`` of the way from the first to the last
    section (0 = section 1, 1 = section N): the linear interpolation of the points of equal
    parameter (equal share of the tip -> root span; for a non-involute flank of its arc length,
    per piece when both are split at their corners, as :func:`cs_loop` places the loft's
    points) of the two end-section flanks, ``(n, 2)``.  This is exactly the transverse section
    of the ruled loft of two B-splines with one knot vector."""
    out = []
    for prof in (first, last):
        if isinstance(prof, CircularSplineProfile):
            R = np.linspace(prof.tip_radius, prof.root_radius, n)
        else:
            c = cs_corners([first, last])[0 if prof is first else 1]
            pieces = _conjugate_flank(prof, side, n, None if c is None else c[side < 0])
            R = np.concatenate([pieces[0], *(x[1:] for x in pieces[1:])])
        out.append(polar(R, side * prof.half_angle(R, side)))
    return (1 - fraction) * out[0] + fraction * out[1]
