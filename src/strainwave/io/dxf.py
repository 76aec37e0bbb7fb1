"""Circular-spline profiles for manufacturing and inspection: CSV point lists and DXF drawings.

All coordinates are in **mm in the CS frame** (:mod:`strainwave.conventions`): origin on the gear
axis, +y along the symmetry line of CS space 0; a point at angle ``a`` and radius ``R`` is
``(R sin a, R cos a)``.  The profile of a section is its CS tooth space
``[-eta_left(R), +eta_right(R)]`` for ``R`` in ``[tip_radius, root_radius]`` (an internal gear:
the tip circle is the smaller one), whatever its kind: a fitted involute
(:class:`~strainwave.analysis.backlash.CircularSplineProfile`) or the conjugate itself
(:class:`~strainwave.conjugate.swept.ConjugateProfile`); the writers use only the
:class:`~strainwave.analysis.backlash.CSProfile` protocol (``half_angle``, tip / root radii).

Outlines are lists of vertices ``(x, y, bulge)``.  Flanks are sampled **adaptively**: chords are
halved until no chord is farther than :data:`CHORD_TOLERANCE` (0.025 um) from the profile
curve at any of :data:`CHORD_PROBES` points along it, so that the polyline lies within
**0.05 um** of the profile everywhere (:func:`flank_chord_error` measures it; far below
wire-EDM and CMM accuracy).  Vertices lie on the profile (to the 1e-9 mm of the CSV decimals).
The tip and root arcs are exact circular arcs given by the DXF *bulge* of their start vertex
(``bulge = tan(included / 4)``, positive counter-clockwise in the usual x-right / y-up view).
The DXF files hold exactly the vertices of the CSV files.

Layers
------
``CS_SPACE_FITTED``   closed LWPOLYLINE: one tooth space closed across by its tip arc
``CS_RING``           closed LWPOLYLINE: the whole toothed inner outline of the CS ring
``CS_CONJUGATE_RIGHT`` / ``CS_CONJUGATE_LEFT``  POINTs (theoretical conjugate points) and one
                      open LWPOLYLINE through them, per flank
``CS_REFERENCE``      tip and root circle arcs over the drawn spaces and the space axis (LINE)

``ezdxf`` (the ``plot`` extra) is imported only when a DXF is written.
"""

from __future__ import annotations

import contextlib
import functools
import math
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis.backlash import CSProfile
from ..conventions import FloatArray
from ..results import SectionResult
from .tables import fmt_column, write_csv

if TYPE_CHECKING:
    from ezdxf.document import Drawing

__all__ = [
    "CHORD_TOLERANCE",
    "CHORD_ERROR_BOUND",
    "CHORD_PROBES",
    "LAYERS",
    "flank_radii",
    "space_vertices",
    "ring_vertices",
    "flank_chord_error",
    "write_section_profile_csv",
    "write_conjugate_csv",
    "write_ring_csv",
    "write_section_dxf",
    "write_ring_dxf",
]

CHORD_TOLERANCE = 2.5e-5
"""mm: the adaptive sampling halves every chord farther than this from the profile (0.025 um)."""
CHORD_ERROR_BOUND = 5e-5
"""mm: the stated bound of the distance polyline -> profile (0.05 um), twice the tolerance."""
CHORD_PROBES = 15
"""Points per chord at which the adaptive sampling measures the distance to the profile."""
_START_CHORDS = 40
"""Equal radial steps the adaptive sampling starts from (41 vertices per flank, as before)."""
_MAX_LEVELS = 48

LAYERS = {
    "CS_SPACE_FITTED": 5,  # ACI colours: blue
    "CS_RING": 7,  # white/black
    "CS_CONJUGATE_RIGHT": 1,  # red
    "CS_CONJUGATE_LEFT": 3,  # green
    "CS_REFERENCE": 8,  # grey
}
DECIMALS = 9
"""Decimals of mm in the CSV files (1 nm): the DXF/CSV agreement is far better than 1e-6 mm."""


def _point(radius: FloatArray, angle: FloatArray) -> FloatArray:
    return np.stack([radius * np.sin(angle), radius * np.cos(angle)], axis=-1)


def _flank_points(profile: CSProfile, side: int, r: FloatArray) -> FloatArray:
    """Points of the ``side`` flank of space 0 at radii ``r`` (any shape), ``(..., 2)``."""
    r = np.asarray(r, dtype=float)
    return _point(r, side * np.asarray(profile.half_angle(r, side), dtype=float))


def _chord_distances(
    profile: CSProfile, side: int, r: FloatArray, probes: int
) -> tuple[FloatArray, FloatArray]:
    """Largest distance of the profile from each chord between consecutive radii ``r``,
    measured at ``probes`` evenly spaced interior radii of each chord; and the chords' lengths."""
    p = _flank_points(profile, side, r)
    a, b = p[:-1], p[1:]
    frac = np.arange(1, probes + 1) / (probes + 1)
    rm = r[:-1, None] + (r[1:] - r[:-1])[:, None] * frac[None, :]
    q = _flank_points(profile, side, rm)  # (k, probes, 2)
    ab = b - a
    length2 = np.einsum("ij,ij->i", ab, ab)
    u = (
        np.einsum("ipj,ij->ip", q - a[:, None, :], ab)
        / np.where(length2 > 0, length2, 1.0)[:, None]
    )
    u = np.clip(u, 0.0, 1.0)
    foot = a[:, None, :] + u[..., None] * ab[:, None, :]
    d = np.hypot(*(q - foot).transpose(2, 0, 1))
    return d.max(axis=1), np.sqrt(length2)


def flank_radii(
    profile: CSProfile, side: int, tol: float = CHORD_TOLERANCE, probes: int = CHORD_PROBES
) -> FloatArray:
    """Radii of the vertices of one flank, tip -> root, adaptive to chord error ``tol`` (mm).

    Starts from equal radial steps and halves (in radius) every chord farther than ``tol`` from
    the profile at any of ``probes`` points along it, until none is (at most
    ``_MAX_LEVELS`` halvings of a chord).
    """
    ra, rf = float(profile.tip_radius), float(profile.root_radius)
    r = np.linspace(ra, rf, _START_CHORDS + 1)
    for _ in range(_MAX_LEVELS):
        dist, _len = _chord_distances(profile, side, r, probes)
        bad = np.nonzero(dist > tol)[0]
        if bad.size == 0:
            break
        r = np.sort(np.concatenate([r, 0.5 * (r[bad] + r[bad + 1])]))
    return r


def _space_rows(profile: CSProfile, axis: float, tol: float) -> tuple[FloatArray, int]:
    """Vertices (x, y) of one space: left flank tip -> root, right flank root -> tip."""
    r_l = flank_radii(profile, -1, tol)
    r_r = flank_radii(profile, 1, tol)
    left = _point(r_l, axis - np.asarray(profile.half_angle(r_l, -1), dtype=float))
    right = _point(r_r[::-1], axis + np.asarray(profile.half_angle(r_r[::-1], 1), dtype=float))
    return np.vstack([left, right]), r_l.size


def _arcs(profile: CSProfile) -> tuple[float, float]:
    """Included angles (rad) of the space's root arc and tip arc."""
    ra, rf = float(profile.tip_radius), float(profile.root_radius)
    rr = np.array([ra, rf])
    total = np.asarray(profile.half_angle(rr, 1), dtype=float) + np.asarray(
        profile.half_angle(rr, -1), dtype=float
    )
    return float(total[1]), float(total[0])


def space_vertices(
    profile: CSProfile, axis: float = 0.0, tol: float = CHORD_TOLERANCE
) -> tuple[FloatArray, list[str]]:
    """One closed tooth-space outline: ``(m, 3)`` rows (x, y, bulge) in mm and segment names.

    Order: left flank tip -> root, root arc (clockwise), right flank root -> tip, tip arc back to
    the start (counter-clockwise, closing the polyline).  ``axis`` is the space's symmetry line
    (rad); ``segment[i]`` names the segment that *starts* at vertex i.  Flank vertices are
    placed adaptively (:func:`flank_radii`) so that every chord lies within ``2 tol`` of the
    profile.
    """
    xy, n_left = _space_rows(profile, axis, tol)
    root_arc, tip_arc = _arcs(profile)
    m = xy.shape[0]
    bulge = np.zeros(m)
    bulge[n_left - 1] = -math.tan(root_arc / 4.0)
    bulge[-1] = math.tan(tip_arc / 4.0)
    seg = (
        ["left_flank"] * (n_left - 1)
        + ["root_arc"]
        + ["right_flank"] * (m - n_left - 1)
        + ["tip_arc"]
    )
    return np.column_stack([xy, bulge]), seg


def ring_vertices(
    profile: CSProfile, tooth_count: int, tol: float = CHORD_TOLERANCE
) -> tuple[FloatArray, list[str]]:
    """The whole inner (toothed) outline of the CS ring, clockwise from space 0's left flank.

    Per space ``j`` (axis ``2 pi j / z2``): left flank tip -> root, root arc, right flank root ->
    tip, then the CS tooth's tip arc to the next space (both arcs clockwise, negative bulge).
    Returns ``(z2 * m, 3)`` rows (x, y, bulge), ``m`` the vertices of one space
    (:func:`space_vertices`), and segment names.
    """
    xy0, n_left = _space_rows(profile, 0.0, tol)
    root_arc, tip_arc = _arcs(profile)
    pitch = 2 * math.pi / tooth_count
    m = xy0.shape[0]
    b = np.zeros(m)
    b[n_left - 1] = -math.tan(root_arc / 4.0)
    b[-1] = -math.tan((pitch - tip_arc) / 4.0)
    seg1 = ["left_flank"] * (n_left - 1) + ["root_arc"] + ["right_flank"] * (m - n_left - 1)
    rows, seg = [], []
    for j in range(tooth_count):
        # rotate space 0 by the pitch: angle a -> a + 2 pi j / z2 (towards +x)
        c, s_ = math.cos(pitch * j), math.sin(pitch * j)
        x, y = xy0[:, 0], xy0[:, 1]
        rows.append(np.column_stack([x * c + y * s_, -x * s_ + y * c, b]))
        seg += seg1 + ["tip_arc"]
    return np.vstack(rows), seg


def flank_chord_error(profile: CSProfile, tol: float = CHORD_TOLERANCE, probes: int = 64) -> float:
    """Largest distance (mm) between the sampled flank polylines and the profile curve.

    Measured at ``probes`` points along every chord of both flanks (independently of, and
    denser than, the probes of the adaptive sampling).
    """
    worst = 0.0
    for side in (1, -1):
        d, _ = _chord_distances(profile, side, flank_radii(profile, side, tol), probes)
        worst = max(worst, float(d.max(initial=0.0)))
    return worst


def _vertex_rows(v: FloatArray, seg: list[str]) -> Iterator[list[str]]:
    v = np.asarray(v, dtype=float)
    xy = v[:, :2].tolist()
    columns = (
        fmt_column(v[:, 0], DECIMALS),
        fmt_column(v[:, 1], DECIMALS),
        fmt_column([math.hypot(x, y) for x, y in xy], DECIMALS),
        fmt_column(v[:, 2], 12),
    )
    for i, (x, y, r, b, s) in enumerate(zip(*columns, seg, strict=True)):
        yield [str(i), x, y, r, b, s]


VERTEX_COLUMNS = ("vertex", "x_mm", "y_mm", "radius_mm", "bulge", "segment")


def write_section_profile_csv(section: SectionResult, path: Path) -> Path:
    """CS tooth-space outline of a section (the DXF polyline's vertices), space 0."""
    v, seg = space_vertices(section.profile)
    return write_csv(path, VERTEX_COLUMNS, _vertex_rows(v, seg))


def write_conjugate_csv(section: SectionResult, path: Path) -> Path:
    """Theoretical conjugate points of both flanks, space 0, with their fit deviation (um)."""
    rows: list[list[str]] = []
    for side, name in ((1, "right"), (-1, "left")):
        e = section.envelope[side]
        order = np.argsort(e.radius)
        pts = e.points[order]
        columns = (
            fmt_column(e.t[order], 9),
            fmt_column([math.degrees(p) for p in e.phi[order].tolist()], 6),
            fmt_column(pts[:, 0], DECIMALS),
            fmt_column(pts[:, 1], DECIMALS),
            fmt_column([math.hypot(x, y) for x, y in pts.tolist()], DECIMALS),
            fmt_column(section.fit[side].deviation[order] * 1e3, 6),
        )
        rows += ([name, *cells] for cells in zip(*columns, strict=True))
    return write_csv(
        path, ("flank", "t", "phi_deg", "x_mm", "y_mm", "radius_mm", "deviation_um"), rows
    )


def write_ring_csv(profile: CSProfile, tooth_count: int, path: Path) -> Path:
    """The CS ring outline's vertices (see :func:`ring_vertices`)."""
    v, seg = ring_vertices(profile, tooth_count)
    return write_csv(path, VERTEX_COLUMNS, _vertex_rows(v, seg))


@contextlib.contextmanager
def _fixed_metadata() -> Iterator[None]:
    """ezdxf writes creation/update dates and random GUIDs; fix them for reproducible files."""
    import ezdxf

    old = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True
    try:
        yield
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = old


def _new_doc() -> Drawing:
    import ezdxf
    from ezdxf import units

    with _fixed_metadata():  # the ezdxf marker string is stamped when the document is made
        doc = ezdxf.new("R2010", setup=False)
    doc.units = units.MM
    doc.header["$MEASUREMENT"] = 1  # metric
    doc.header["$INSUNITS"] = units.MM
    for name, color in LAYERS.items():
        doc.layers.add(name, color=color)
    return doc


def add_polyline(msp: Any, v: FloatArray, *, close: bool, dxfattribs: dict[str, Any]) -> Any:
    """Add a LWPOLYLINE of the vertices ``v`` ((n, 2) x, y or (n, 3) x, y, bulge), rounded as
    the CSV files (:data:`DECIMALS`, bulges to 12), the vertex array set at once: ezdxf's own
    ``append_points`` grows its array one vertex at a time (a copy each: quadratic, 0.3-0.5 s
    for a 16.5 k-vertex ring).  Same DXF text as ``add_lwpolyline(points)``."""
    a = np.asarray(v, dtype=np.float64)
    out = np.zeros((a.shape[0], 5))
    out[:, 0] = [round(x, DECIMALS) for x in a[:, 0].tolist()]
    out[:, 1] = [round(y, DECIMALS) for y in a[:, 1].tolist()]
    if a.shape[1] > 2:
        out[:, 4] = [round(b, 12) for b in a[:, 2].tolist()]
    pl = msp.add_lwpolyline([], close=close, dxfattribs=dxfattribs)
    pts = _packed_points_class()()
    pts.values = out
    pl.lwpoints = pts
    return pl


@functools.cache
def _packed_points_class() -> type:
    from ezdxf.entities.lwpolyline import LWPolylinePoints
    from ezdxf.lldxf.types import DXFTag

    class _Text(DXFTag):
        """Tags written as one piece of text (the vertices of a LWPOLYLINE)."""

        def dxfstr(self) -> str:
            return str(self._value)

    class PackedPoints(LWPolylinePoints):
        """LWPOLYLINE vertices exported as one text block: the same text ezdxf writes one
        tag object at a time (``%3d\\n%s\\n`` per group code; widths only when set, the
        bulge only when non-zero)."""

        def dxftags(self):
            v = self.values
            if v[:, 2:4].any():  # widths: ezdxf's own export
                yield from super().dxftags()
                return
            parts = []
            for x, y, b in zip(v[:, 0].tolist(), v[:, 1].tolist(), v[:, 4].tolist(), strict=True):
                parts.append(f" 10\n{x}\n 20\n{y}\n" + (f" 42\n{b}\n" if b else ""))
            yield _Text(0, "".join(parts))

    return PackedPoints


def _save(doc: Drawing, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    with _fixed_metadata():
        doc.saveas(path)
    return path


def write_section_dxf(section: SectionResult, path: Path, *, tooth_count: int) -> Path:
    """DXF of one section: the CS space (closed), conjugate points, reference arcs."""
    doc = _new_doc()
    msp = doc.modelspace()
    v, _ = space_vertices(section.profile)
    add_polyline(msp, v, close=True, dxfattribs={"layer": "CS_SPACE_FITTED"})
    for side, layer in ((1, "CS_CONJUGATE_RIGHT"), (-1, "CS_CONJUGATE_LEFT")):
        e = section.envelope[side]
        pts = e.points[np.argsort(e.radius)]
        pts_r = [(round(float(x), DECIMALS), round(float(y), DECIMALS)) for x, y in pts]
        for p in pts_r:
            msp.add_point(p, dxfattribs={"layer": layer})
        msp.add_lwpolyline(pts_r, format="xy", close=False, dxfattribs={"layer": layer})
    prof = section.profile
    pitch_deg = 360.0 / tooth_count
    for radius in (prof.tip_radius, prof.root_radius):
        # ezdxf arcs run counter-clockwise from the +x axis; our angle a is 90 deg - that angle
        msp.add_arc(
            (0.0, 0.0),
            radius,
            90.0 - pitch_deg,
            90.0 + pitch_deg,
            dxfattribs={"layer": "CS_REFERENCE"},
        )
    msp.add_line(
        (0.0, prof.tip_radius - 0.2),
        (0.0, prof.root_radius + 0.2),
        dxfattribs={"layer": "CS_REFERENCE"},
    )
    return _save(doc, path)


def write_ring_dxf(profile: CSProfile, tooth_count: int, path: Path) -> Path:
    """DXF of the whole CS ring's toothed outline (one closed LWPOLYLINE) and its circles."""
    doc = _new_doc()
    msp = doc.modelspace()
    v, _ = ring_vertices(profile, tooth_count)
    add_polyline(msp, v, close=True, dxfattribs={"layer": "CS_RING"})
    for radius in (profile.tip_radius, profile.root_radius):
        msp.add_circle((0.0, 0.0), radius, dxfattribs={"layer": "CS_REFERENCE"})
    return _save(doc, path)
