"""Circular-spline profiles for manufacturing and inspection: CSV point lists and DXF drawings.

All coordinates are in **mm in the CS frame** (:mod:`strainwave.conventions`): origin on the gear
axis, +y along the symmetry line of CS space 0; a point at angle ``a`` and radius ``R`` is
``(R sin a, R cos a)``.  The fitted profile of a section is the involute CS tooth space
``[-eta_left(R), +eta_right(R)]`` for ``R`` in ``[tip_radius, root_radius]`` (an internal gear:
the tip circle is the smaller one).

Outlines are lists of vertices ``(x, y, bulge)``: involute flanks are sampled (straight chords
between vertices; :func:`flank_chord_error` bounds the error), the tip and root arcs are exact
circular arcs given by the DXF *bulge* of their start vertex (``bulge = tan(included / 4)``,
positive counter-clockwise in the usual x-right / y-up view).  The DXF files hold exactly the
vertices of the CSV files.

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
import math
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from ..analysis.backlash import CircularSplineProfile
from ..design import SectionResult
from .tables import fmt, write_csv

__all__ = [
    "FLANK_SAMPLES",
    "LAYERS",
    "space_vertices",
    "ring_vertices",
    "flank_chord_error",
    "write_section_profile_csv",
    "write_conjugate_csv",
    "write_ring_csv",
    "write_section_dxf",
    "write_ring_dxf",
]

FLANK_SAMPLES = 41
"""Vertices per involute flank.  The chord error of the seed design is < 1e-5 mm (see
:func:`flank_chord_error`), far below wire-EDM and CMM accuracy."""

LAYERS = {
    "CS_SPACE_FITTED": 5,  # ACI colours: blue
    "CS_RING": 7,  # white/black
    "CS_CONJUGATE_RIGHT": 1,  # red
    "CS_CONJUGATE_LEFT": 3,  # green
    "CS_REFERENCE": 8,  # grey
}
DECIMALS = 9
"""Decimals of mm in the CSV files (1 nm): the DXF/CSV agreement is far better than 1e-6 mm."""


def _point(radius: np.ndarray, angle: np.ndarray) -> np.ndarray:
    return np.stack([radius * np.sin(angle), radius * np.cos(angle)], axis=-1)


def _flank_radii(profile: CircularSplineProfile, samples: int) -> np.ndarray:
    return np.linspace(profile.tip_radius, profile.root_radius, samples)


def space_vertices(
    profile: CircularSplineProfile, axis: float = 0.0, samples: int = FLANK_SAMPLES
) -> tuple[np.ndarray, list[str]]:
    """One closed tooth-space outline: ``(m, 3)`` rows (x, y, bulge) in mm and segment names.

    Order: left flank tip -> root, root arc (clockwise), right flank root -> tip, tip arc back to
    the start (counter-clockwise, closing the polyline).  ``axis`` is the space's symmetry line
    (rad); ``segment[i]`` names the segment that *starts* at vertex i.
    """
    r = _flank_radii(profile, samples)
    a_left = axis - profile.half_angle(r, -1)
    a_right = axis + profile.half_angle(r, 1)
    left = _point(r, a_left)
    right = _point(r[::-1], a_right[::-1])
    root_arc = a_right[-1] - a_left[-1]
    tip_arc = a_right[0] - a_left[0]
    bulge = np.zeros(2 * samples)
    bulge[samples - 1] = -math.tan(root_arc / 4.0)
    bulge[-1] = math.tan(tip_arc / 4.0)
    seg = (
        ["left_flank"] * (samples - 1)
        + ["root_arc"]
        + ["right_flank"] * (samples - 1)
        + ["tip_arc"]
    )
    return np.column_stack([np.vstack([left, right]), bulge]), seg


def ring_vertices(
    profile: CircularSplineProfile, tooth_count: int, samples: int = FLANK_SAMPLES
) -> tuple[np.ndarray, list[str]]:
    """The whole inner (toothed) outline of the CS ring, clockwise from space 0's left flank.

    Per space ``j`` (axis ``2 pi j / z2``): left flank tip -> root, root arc, right flank root ->
    tip, then the CS tooth's tip arc to the next space (both arcs clockwise, negative bulge).
    Returns ``(z2 * 2 * samples, 3)`` rows (x, y, bulge) and segment names.
    """
    r = _flank_radii(profile, samples)
    eta_l = profile.half_angle(r, -1)
    eta_r = profile.half_angle(r, 1)
    pitch = 2 * math.pi / tooth_count
    root_b = -math.tan((eta_r[-1] + eta_l[-1]) / 4.0)
    tip_b = -math.tan((pitch - eta_r[0] - eta_l[0]) / 4.0)
    rows, seg = [], []
    for j in range(tooth_count):
        axis = pitch * j
        left = _point(r, axis - eta_l)
        right = _point(r[::-1], axis + eta_r[::-1])
        b = np.zeros(2 * samples)
        b[samples - 1] = root_b
        b[-1] = tip_b
        rows.append(np.column_stack([np.vstack([left, right]), b]))
        seg += (
            ["left_flank"] * (samples - 1)
            + ["root_arc"]
            + ["right_flank"] * (samples - 1)
            + ["tip_arc"]
        )
    return np.vstack(rows), seg


def flank_chord_error(profile: CircularSplineProfile, samples: int = FLANK_SAMPLES) -> float:
    """Largest distance (mm) between the sampled flank polyline and the exact involute.

    Measured at the chord midpoints against the involute point at the mid radius (an upper
    bound of the sagitta to within second order).
    """
    worst = 0.0
    for side in (1, -1):
        r = _flank_radii(profile, samples)
        p = _point(r, side * profile.half_angle(r, side))
        mid = 0.5 * (p[1:] + p[:-1])
        rm = np.hypot(mid[:, 0], mid[:, 1])
        exact = _point(rm, side * profile.half_angle(rm, side))
        worst = max(worst, float(np.max(np.hypot(*(exact - mid).T))))
    return worst


def _vertex_rows(v: np.ndarray, seg: list[str]) -> Iterator[list[str]]:
    for i, ((x, y, b), s) in enumerate(zip(v, seg, strict=True)):
        yield [
            str(i),
            fmt(x, DECIMALS),
            fmt(y, DECIMALS),
            fmt(math.hypot(x, y), DECIMALS),
            fmt(b, 12),
            s,
        ]


VERTEX_COLUMNS = ("vertex", "x_mm", "y_mm", "radius_mm", "bulge", "segment")


def write_section_profile_csv(section: SectionResult, path: Path) -> Path:
    """Fitted tooth-space outline of a section (the DXF polyline's vertices), space 0."""
    v, seg = space_vertices(section.profile)
    return write_csv(path, VERTEX_COLUMNS, _vertex_rows(v, seg))


def write_conjugate_csv(section: SectionResult, path: Path) -> Path:
    """Theoretical conjugate points of both flanks, space 0, with their fit deviation (um)."""
    rows = []
    for side, name in ((1, "right"), (-1, "left")):
        e = section.envelope[side]
        dev = section.fit[side].deviation
        order = np.argsort(e.radius)
        for i in order:
            x, y = e.points[i]
            rows.append(
                [
                    name,
                    fmt(e.t[i], 9),
                    fmt(math.degrees(e.phi[i]), 6),
                    fmt(x, DECIMALS),
                    fmt(y, DECIMALS),
                    fmt(math.hypot(x, y), DECIMALS),
                    fmt(dev[i] * 1e3, 6),
                ]
            )
    return write_csv(
        path, ("flank", "t", "phi_deg", "x_mm", "y_mm", "radius_mm", "deviation_um"), rows
    )


def write_ring_csv(profile: CircularSplineProfile, tooth_count: int, path: Path) -> Path:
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


def _new_doc():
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


def _rounded(v: np.ndarray) -> list[tuple[float, float, float]]:
    """Vertices rounded to the CSV's decimals, so the DXF holds exactly the CSV values."""
    return [
        (round(float(x), DECIMALS), round(float(y), DECIMALS), round(float(b), 12)) for x, y, b in v
    ]


def _save(doc, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    with _fixed_metadata():
        doc.saveas(path)
    return path


def write_section_dxf(section: SectionResult, path: Path, *, tooth_count: int) -> Path:
    """DXF of one section: the fitted space (closed), conjugate points, reference arcs."""
    doc = _new_doc()
    msp = doc.modelspace()
    v, _ = space_vertices(section.profile)
    msp.add_lwpolyline(
        _rounded(v), format="xyb", close=True, dxfattribs={"layer": "CS_SPACE_FITTED"}
    )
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


def write_ring_dxf(profile: CircularSplineProfile, tooth_count: int, path: Path) -> Path:
    """DXF of the whole CS ring's toothed outline (one closed LWPOLYLINE) and its circles."""
    doc = _new_doc()
    msp = doc.modelspace()
    v, _ = ring_vertices(profile, tooth_count)
    msp.add_lwpolyline(_rounded(v), format="xyb", close=True, dxfattribs={"layer": "CS_RING"})
    for radius in (profile.tip_radius, profile.root_radius):
        msp.add_circle((0.0, 0.0), radius, dxfattribs={"layer": "CS_REFERENCE"})
    return _save(doc, path)
