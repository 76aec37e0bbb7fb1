"""Wire-EDM contours: the CS ring of the first and last sections with matched vertices (mm).

For 4-axis taper cutting of the ruled CS the upper and lower wire guides follow two contours
whose vertex i corresponds: the wire joins vertex i of section 1 (the open end, ``z = l_1``) to
vertex i of section N (``z = l_N``).  Both contours have the same vertices in the same order:
per space ``j`` (axis ``2 pi j / z2``, turning towards +x, clockwise in an x-right / y-up view,
as ``profiles/cs_ring_section_MM``) the left flank tip -> root, the root arc, the right flank
root -> tip, the CS tooth's tip arc to the next space.  Corresponding flank vertices sit at the
same **flank fraction** ``s = (R - r_tip) / (r_root - r_tip)`` of their own section (the same
radius when the sections share tip and root circles), so they match along the flank.

The tip and root are exact arcs (DXF bulge ``tan(included / 4)`` of the segment's start vertex,
negative: clockwise).  Flanks are polylines whose chords lie within :data:`CHORD_TOLERANCE` of
the profile curve in *both* sections: the fractions are chosen jointly, halving every interval
whose chord is too far from either section's flank at :data:`CHORD_PROBES` points along it.
:func:`chord_error` measures the result independently (denser probes).

``ezdxf`` is imported only when the DXF is written.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ..analysis.backlash import CSProfile
from ..conventions import FloatArray
from ..io.tables import fmt_column, write_csv

__all__ = [
    "CHORD_TOLERANCE",
    "CHORD_PROBES",
    "LAYERS",
    "flank_fractions",
    "ring_contour",
    "chord_error",
    "edm_contours",
    "write_edm_csv",
    "write_edm_dxf",
]

CHORD_TOLERANCE = 1e-4
"""mm: largest distance of a flank chord from the profile curve (0.1 um), both sections."""
CHORD_PROBES = 33
"""Points per chord at which the sampling measures the distance to the profile."""
_START = 16
_LEVELS = 40
DECIMALS = 9
LAYERS = {"EDM_FIRST": 1, "EDM_LAST": 5, "EDM_SYNC": 8}


def _radius(profile: CSProfile, s: FloatArray) -> FloatArray:
    return profile.tip_radius + (profile.root_radius - profile.tip_radius) * np.asarray(s)


def _points(profile: CSProfile, side: int, s: FloatArray, axis: float = 0.0) -> FloatArray:
    r = _radius(profile, s)
    a = axis + side * np.asarray(profile.half_angle(r, side), dtype=float)
    return np.stack([r * np.sin(a), r * np.cos(a)], axis=-1)


def _chord_distance(profile: CSProfile, side: int, s: FloatArray, probes: int) -> FloatArray:
    """Largest distance of the flank curve from each chord between consecutive fractions."""
    p = _points(profile, side, s)
    a, b = p[:-1], p[1:]
    frac = np.arange(1, probes + 1) / (probes + 1)
    sm = s[:-1, None] + (s[1:] - s[:-1])[:, None] * frac[None, :]
    q = _points(profile, side, sm)
    ab = b - a
    l2 = np.einsum("ij,ij->i", ab, ab)
    u = np.einsum("ipj,ij->ip", q - a[:, None, :], ab) / np.where(l2 > 0, l2, 1.0)[:, None]
    foot = a[:, None, :] + np.clip(u, 0.0, 1.0)[..., None] * ab[:, None, :]
    return np.asarray(np.hypot(*(q - foot).transpose(2, 0, 1)).max(axis=1))


def flank_fractions(
    profiles: list[CSProfile], side: int, tol: float = CHORD_TOLERANCE
) -> FloatArray:
    """Flank fractions (0 tip .. 1 root) whose chords are within ``tol`` in every profile."""
    s = np.linspace(0.0, 1.0, _START + 1)
    for _ in range(_LEVELS):
        worst = np.max([_chord_distance(p, side, s, CHORD_PROBES) for p in profiles], axis=0)
        bad = np.nonzero(worst > tol)[0]
        if bad.size == 0:
            break
        s = np.sort(np.concatenate([s, 0.5 * (s[bad] + s[bad + 1])]))
    return s


def chord_error(profile: CSProfile, fractions: dict[int, FloatArray], probes: int = 200) -> float:
    """Largest distance (mm) of the flank polylines from the profile, at ``probes`` per chord."""
    return max(
        float(_chord_distance(profile, side, fractions[side], probes).max()) for side in (1, -1)
    )


def ring_contour(
    profile: CSProfile, z2: int, fractions: dict[int, FloatArray]
) -> tuple[FloatArray, list[str], list[int], FloatArray]:
    """The ring outline: rows (x, y, bulge), segment names, space index, flank fraction."""
    s_l, s_r = fractions[-1], fractions[1][::-1]
    left = _points(profile, -1, s_l)
    right = _points(profile, 1, s_r)
    xy0 = np.vstack([left, right])
    r2 = np.array([profile.tip_radius, profile.root_radius])
    total = np.asarray(profile.half_angle(r2, 1)) + np.asarray(profile.half_angle(r2, -1))
    tip_arc, root_arc = float(total[0]), float(total[1])
    pitch = 2 * math.pi / z2
    n_l, m = left.shape[0], xy0.shape[0]
    b = np.zeros(m)
    b[n_l - 1] = -math.tan(root_arc / 4.0)
    b[-1] = -math.tan((pitch - tip_arc) / 4.0)
    seg1 = ["left_flank"] * (n_l - 1) + ["root_arc"] + ["right_flank"] * (m - n_l - 1)
    seg1.append("tip_arc")
    frac1 = np.concatenate([s_l, s_r])
    rows, seg, space, frac = [], [], [], []
    for j in range(z2):
        c, s_ = math.cos(pitch * j), math.sin(pitch * j)
        x, y = xy0[:, 0], xy0[:, 1]
        rows.append(np.column_stack([x * c + y * s_, -x * s_ + y * c, b]))
        seg += seg1
        space += [j] * m
        frac.append(frac1)
    return np.vstack(rows), seg, space, np.concatenate(frac)


def edm_contours(result: Any, tol: float = CHORD_TOLERANCE) -> dict[str, Any]:
    """Matched ring contours of the first and last sections and their data."""
    first, last = result.sections[0], result.sections[-1]
    profs = [first.profile, last.profile]
    fr = {side: flank_fractions(profs, side, tol) for side in (1, -1)}
    z2 = result.geometry.z2
    v1, seg, space, frac = ring_contour(first.profile, z2, fr)
    v2, _seg, _sp, _fr = ring_contour(last.profile, z2, fr)
    return {
        "first": v1,
        "last": v2,
        "segment": seg,
        "space": space,
        "fraction": frac,
        "fractions": fr,
        "sections": (first.index, last.index),
        "z": (first.axial_position, last.axial_position),
        "chord_tolerance_mm": tol,
        "chord_error_mm": max(chord_error(p, fr) for p in profs),
        "vertices_per_space": int(fr[1].size + fr[-1].size),
    }


CSV_COLUMNS = (
    "vertex",
    "space",
    "segment",
    "flank_fraction",
    "first_x_mm",
    "first_y_mm",
    "first_bulge",
    "last_x_mm",
    "last_y_mm",
    "last_bulge",
)


def write_edm_csv(data: dict[str, Any], path: Path) -> Path:
    """Both contours side by side, one row per corresponding vertex pair."""
    v1, v2 = np.asarray(data["first"], dtype=float), np.asarray(data["last"], dtype=float)
    columns = (
        fmt_column(data["fraction"], 12),
        fmt_column(v1[:, 0], DECIMALS),
        fmt_column(v1[:, 1], DECIMALS),
        fmt_column(v1[:, 2], 12),
        fmt_column(v2[:, 0], DECIMALS),
        fmt_column(v2[:, 1], DECIMALS),
        fmt_column(v2[:, 2], 12),
    )
    rows = (
        [str(i), str(space), segment, *cells]
        for i, (space, segment, *cells) in enumerate(
            zip(data["space"], data["segment"], *columns, strict=True)
        )
    )
    return write_csv(path, CSV_COLUMNS, rows)


def write_edm_dxf(data: dict[str, Any], path: Path) -> Path:
    """DXF R2010 (mm): the two contours as closed LWPOLYLINEs at their section's elevation
    (layers ``EDM_FIRST``, ``EDM_LAST``) and 3D sync LINEs joining corresponding vertices at
    every flank / arc junction (layer ``EDM_SYNC``)."""
    import ezdxf
    from ezdxf import units

    from ..io.dxf import add_polyline

    old = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True  # reproducible dates and GUIDs
    try:
        doc = ezdxf.new("R2010", setup=False)
        doc.units = units.MM
        doc.header["$MEASUREMENT"] = 1
        doc.header["$INSUNITS"] = units.MM
        for name, colour in LAYERS.items():
            doc.layers.add(name, color=colour)
        msp = doc.modelspace()
        z1, z2 = data["z"]
        for key, layer, z in (("first", "EDM_FIRST", z1), ("last", "EDM_LAST", z2)):
            add_polyline(
                msp, data[key], close=True, dxfattribs={"layer": layer, "elevation": float(z)}
            )
        seg = data["segment"]
        for i in range(len(seg)):
            if seg[i] != seg[i - 1]:  # a junction: the vertex starts a new kind of segment
                a, b = data["first"][i], data["last"][i]
                msp.add_line(
                    (round(float(a[0]), DECIMALS), round(float(a[1]), DECIMALS), float(z1)),
                    (round(float(b[0]), DECIMALS), round(float(b[1]), DECIMALS), float(z2)),
                    dxfattribs={"layer": "EDM_SYNC"},
                )
        path.parent.mkdir(parents=True, exist_ok=True)
        doc.saveas(path)
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = old
    return path
