"""Zoomed meshing snapshot: FS teeth (deformed, in place) inside the CS tooth spaces.

At WG angle ``phi_H`` the FS tooth with material angle ``phi`` lies in the CS frame at
``R(phi_H) (P(phi) + R(nu) p1)`` (:func:`strainwave.kinematics.motion.tooth_to_cs`).  The window
is centred on the middle of the section's meshing zone and turned so that its centre points up
(+y'); x' is then tangential and y' radial, both in mm and at true scale.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.patches import Patch, Polygon

from ..conventions import rotate
from ..design import fs_flanks
from ..kinematics.motion import tooth_to_cs, wg_angle
from ._style import COLORS, new_axes, section_label, styled

__all__ = ["fs_tooth_outline", "cs_outline", "plot_meshing_snapshot", "snapshot_material_angles"]


INNER_RIM_POINTS = 8
"""The first points of :func:`fs_tooth_outline` lie on the inner rim face."""


def fs_tooth_outline(geometry, samples: int = 24) -> np.ndarray:
    """One FS tooth with its share of rim, closed outline ``(m, 2)`` in S1 (mm).

    Inner rim face (``r_m - (rf1 - r_m)``) -> root arc -> left flank root -> tip -> right flank
    tip -> root -> root arc -> inner rim face, spanning ``+-pi / z1`` about the tooth axis.
    """
    g = geometry
    rm = g.neutral_radius
    fl = fs_flanks(g, max(g.rf1, g.rb1 * (1 + 1e-12)))
    t = fl[1].samples(samples)
    right = fl[1].points(t)  # root -> tip
    left = fl[-1].points(t)
    half = math.pi / g.z1
    g_root = math.atan2(right[0, 0], right[0, 1] + rm)
    r_in = rm - (g.rf1 - rm)

    def arc(radius: float, a0: float, a1: float, n: int = 6) -> np.ndarray:
        a = np.linspace(a0, a1, n)
        return np.stack([radius * np.sin(a), radius * np.cos(a) - rm], axis=-1)

    return np.vstack(
        [
            arc(r_in, half, -half, INNER_RIM_POINTS),
            arc(g.rf1, -half, -g_root),
            left,
            right[::-1],
            arc(g.rf1, g_root, half),
        ]
    )


def cs_outline(
    profile, spaces: np.ndarray, z2: int, outer: float, arc_points: int = 8
) -> np.ndarray:
    """CS material around consecutive ``spaces`` as a closed polygon ``(m, 2)`` (CS frame)."""
    r = np.linspace(profile.tip_radius, profile.root_radius, 24)
    eta_l, eta_r = profile.half_angle(r, -1), profile.half_angle(r, 1)
    pitch = 2 * math.pi / z2
    radii, angles = [], []
    first = pitch * spaces[0] - pitch / 2
    last = pitch * spaces[-1] + pitch / 2
    radii.append(np.full(arc_points, profile.tip_radius))
    angles.append(np.linspace(first, pitch * spaces[0] - eta_l[0], arc_points))
    for k, j in enumerate(spaces):
        axis = pitch * j
        radii += [r, np.full(arc_points, profile.root_radius), r[::-1]]
        angles += [
            axis - eta_l,
            np.linspace(axis - eta_l[-1], axis + eta_r[-1], arc_points),
            axis + eta_r[::-1],
        ]
        nxt = pitch * spaces[k + 1] - eta_l[0] if k + 1 < len(spaces) else last
        radii.append(np.full(arc_points, profile.tip_radius))
        angles.append(np.linspace(axis + eta_r[0], nxt, arc_points))
    a_out = np.linspace(last, first, 4 * len(spaces) + 2)
    radii.append(np.full(a_out.size, outer))
    angles.append(a_out)
    rr, aa = np.concatenate(radii), np.concatenate(angles)
    return np.stack([rr * np.sin(aa), rr * np.cos(aa)], axis=-1)


def snapshot_material_angles(result, count: int = 3) -> list[float]:
    """Material angles of tooth 0 (rad) at ``count`` equally spaced phases of one FS pitch."""
    pitch = 2 * math.pi / result.geometry.z1
    return [pitch * k / count for k in range(count)]


@styled
def plot_meshing_snapshot(
    result,
    section_index: int,
    phi0: float,
    ax: Axes | None = None,
    *,
    half_width_pitches: float = 2.6,
    title: bool = True,
) -> Axes:
    """FS teeth in the CS spaces of one section with tooth 0 at material angle ``phi0`` (rad).

    The WG angle is ``phi_H = -(z1/z2) phi0``.  Drawn at true scale (no exaggeration).
    """
    ax = new_axes(ax, (5.0, 2.4))
    g = result.geometry
    s = result.section(section_index)
    curve = result.curves[section_index - 1]
    phi_h = float(wg_angle(np.array([phi0]), g.z1, g.z2)[0])
    mi = s.flanks[1].mesh_interval
    phi_c = 0.5 * (mi[0] + mi[1]) if mi else 0.0
    fr_c = curve.frame(np.array([phi_c]))
    centre = phi_h + float(fr_c.polar_angle[0])  # window centre angle in the CS frame
    span = half_width_pitches * 2 * math.pi / g.z1
    pitch1 = 2 * math.pi / g.z1
    # FS teeth whose material angle falls in the window (with a margin of one pitch)
    i0 = math.floor((phi_c - span - pitch1 - phi0) / pitch1)
    i1 = math.ceil((phi_c + span + pitch1 - phi0) / pitch1)
    phis = phi0 + pitch1 * np.arange(i0, i1 + 1)
    outline = fs_tooth_outline(g)
    fr = curve.frame(phis)
    pts = tooth_to_cs(fr, np.full(phis.size, phi_h), outline)  # (k, m, 2)
    pitch2 = 2 * math.pi / g.z2
    j0 = math.floor((centre - span) / pitch2) - 1
    j1 = math.ceil((centre + span) / pitch2) + 1
    cs = cs_outline(s.profile, np.arange(j0, j1 + 1), g.z2, s.profile.root_radius + 0.35)

    def local(p: np.ndarray) -> np.ndarray:
        x, y = rotate(p[..., 0], p[..., 1], -centre)
        return np.stack([x, y], axis=-1)

    # add_artist: the limits are set below, so the patches need not update the data limits
    # (a Python loop over every vertex in add_patch; the same drawing)
    ax.add_artist(
        Polygon(
            local(cs),
            closed=True,
            facecolor=COLORS["cs"],
            edgecolor="0.25",
            linewidth=0.6,
            label="CS",
        )
    )
    # one polygon for all teeth: the outer (toothed) parts in order, then the inner rim back
    n_in = INNER_RIM_POINTS
    outer = pts[:, n_in:, :].reshape(-1, 2)
    inner = pts[::-1, :n_in, :].reshape(-1, 2)
    ax.add_artist(
        Polygon(
            local(np.vstack([outer, inner])),
            closed=True,
            facecolor=COLORS["fs"],
            edgecolor=COLORS["fs_edge"],
            linewidth=0.6,
            alpha=0.85,
        )
    )
    # the WG major axis
    a = phi_h - centre
    ax.plot(
        [50 * math.sin(a), 54 * math.sin(a)],
        [50 * math.cos(a), 54 * math.cos(a)],
        color="black",
        linestyle="--",
        linewidth=0.8,
    )
    r_c = g.r2
    half_x = r_c * math.sin(span)
    ax.set_xlim(-half_x, half_x)
    ax.set_ylim(g.neutral_radius - (g.rf1 - g.neutral_radius) - 0.1, s.profile.root_radius + 0.25)
    ax.set_aspect("equal")
    ax.grid(False)
    if title:
        ax.set_title(
            f"{section_label(s)}, WG angle φH = {math.degrees(phi_h) + 0.0:+.3f}°", fontsize=8
        )
    ax.set_xlabel("x′ tangential (mm)")
    ax.set_ylabel("y′ radial (mm)")
    return ax


def snapshot_legend_handles() -> list[Artist]:
    """Legend entries shared by the snapshot panels."""
    from matplotlib.lines import Line2D

    return [
        Patch(facecolor=COLORS["cs"], edgecolor="0.25", label="circular spline (fitted)"),
        Patch(facecolor=COLORS["fs"], edgecolor=COLORS["fs_edge"], label="flexspline teeth"),
        Line2D([], [], color="black", linestyle="--", linewidth=0.8, label="WG major axis"),
    ]
