"""Backlash figures: the map over (phi, axial position), curves per section, meshing intervals.

Backlash ``j`` is defined in :mod:`strainwave.analysis.backlash` (signed normal clearance, mm;
plotted in um; ``+inf`` = disengaged, drawn blank).  The x-axis of every plot is the material
angle phi of the FS tooth from the WG major axis (:mod:`strainwave.conventions`).
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Patch, Rectangle

from ._style import COLORS, backlash_cmap, backlash_norm, new_axes, phi_deg, section_label, styled

__all__ = [
    "plot_backlash_map",
    "plot_backlash_curve",
    "plot_meshing_intervals",
    "engaged_phi_range",
    "flanks_mirror_symmetric",
    "mesh_phi_range",
    "core_phi_range",
    "INTERFERENCE_HATCH",
]


def _flanks(section, design: str) -> dict:
    if design not in ("spatial", "planar"):
        raise ValueError(f"design must be 'spatial' or 'planar', got {design!r}")
    return section.flanks if design == "spatial" else section.planar_flanks


def engaged_phi_range(result) -> tuple[float, float]:
    """(lo, hi) deg of phi where any section engages on either design and flank."""
    phi = phi_deg(result)
    lo, hi = math.inf, -math.inf
    for s in result.sections:
        for fl in (s.flanks, s.planar_flanks):
            for side in (1, -1):
                f = np.isfinite(fl[side].backlash)
                if f.any():
                    lo, hi = min(lo, phi[f].min()), max(hi, phi[f].max())
    if not math.isfinite(lo):
        return float(phi[0]), float(phi[-1])
    return float(lo), float(hi)


def mesh_phi_range(result, side: int = 1) -> tuple[float, float]:
    """(lo, hi) deg covering every meshing and interference interval of ``side`` (both designs)."""
    ivs = []
    for s in result.sections:
        for fl in (s.flanks, s.planar_flanks):
            ivs += fl[side].mesh_intervals + fl[side].interference_intervals
    if not ivs:
        return engaged_phi_range(result)
    return (math.degrees(min(a for a, _ in ivs)), math.degrees(max(b for _, b in ivs)))


def core_phi_range(result, side: int = 1) -> tuple[float, float]:
    """(lo, hi) deg of the main contact zone: the meshing intervals of both designs and the
    interference intervals that overlap them widened by their own length (an interference run
    far from the zone, e.g. at disengagement, is left out)."""
    mesh = [
        iv
        for s in result.sections
        for fl in (s.flanks, s.planar_flanks)
        for iv in fl[side].mesh_intervals
    ]
    if not mesh:
        return mesh_phi_range(result, side)
    lo, hi = min(a for a, _ in mesh), max(b for _, b in mesh)
    w = hi - lo
    for s in result.sections:
        for fl in (s.flanks, s.planar_flanks):
            for a, b in fl[side].interference_intervals:
                if b >= lo - w and a <= hi + w:
                    lo, hi = min(lo, a), max(hi, b)
    return math.degrees(lo), math.degrees(hi)


def flanks_mirror_symmetric(result, tol: float = 1e-6) -> bool:
    """True when the left flank's backlash is the right flank's mirrored in phi (to ``tol`` mm).

    ``phi`` runs over ``[-pi/waves, pi/waves)``, so ``phi[i] -> -phi[i]`` maps index i >= 1 to
    ``n - i``.
    """
    for s in result.sections:
        for fl in (s.flanks, s.planar_flanks):
            a = fl[1].backlash[1:]
            b = fl[-1].backlash[1:][::-1]
            fa, fb = np.isfinite(a), np.isfinite(b)
            if not np.array_equal(fa, fb) or not np.allclose(a[fa], b[fb], atol=tol, rtol=0):
                return False
    return True


def _section_edges(result) -> tuple[np.ndarray, np.ndarray]:
    """Axial positions (mm) of the sections and the band edges between them."""
    pos = np.array([s.axial_position for s in result.sections])
    order = np.argsort(pos)
    p = pos[order]
    mids = 0.5 * (p[1:] + p[:-1])
    half = 0.5 * (p[1] - p[0]) if p.size > 1 else 0.5
    edges = np.concatenate([[p[0] - half], mids, [p[-1] + half]])
    return pos, edges


@styled
def plot_backlash_map(
    result,
    ax: Axes | None = None,
    *,
    design: str = "spatial",
    side: int = 1,
    norm=None,
    xlim: tuple[float, float] | None = None,
    legend: bool = True,
) -> Axes:
    """Signed backlash (um) of one flank over phi (x) and the axial position (y).

    Colour: :func:`~strainwave.plot._style.backlash_norm` (shared by every section and both
    designs).  Amber bands: meshing intervals (``|j| <= threshold``); hatched: interference
    (``j < -threshold``); blank: disengaged.  The returned axes carry the mesh as
    ``ax.backlash_mappable`` for a colour bar.
    """
    ax = new_axes(ax, (7.0, 3.2))
    norm = norm or backlash_norm(result)
    phi = phi_deg(result)
    step = phi[1] - phi[0]
    if xlim is None:
        lo, hi = engaged_phi_range(result)
        pad = 0.04 * (hi - lo)
        xlim = (max(lo - pad, float(phi[0])), min(hi + pad, float(phi[-1])))
    # only the cells in view (the rest is clipped anyway; a third of the cells for seed-L80)
    cols = np.nonzero((phi >= xlim[0] - 2 * step) & (phi <= xlim[1] + 2 * step))[0]
    cols = np.arange(phi.size) if cols.size == 0 else np.arange(cols[0], cols[-1] + 1)
    x_edges = np.concatenate([phi[cols] - step / 2, [phi[cols[-1]] + step / 2]])
    pos, y_edges = _section_edges(result)
    order = np.argsort(pos)
    z = np.array([_flanks(result.sections[k], design)[side].backlash[cols] for k in order]) * 1e3
    z = np.ma.masked_invalid(z)
    mesh = ax.pcolormesh(
        x_edges, y_edges, z, cmap=backlash_cmap(), norm=norm, shading="flat", rasterized=True
    )
    for rank, k in enumerate(order):
        fl = _flanks(result.sections[k], design)[side]
        y0, h = y_edges[rank], y_edges[rank + 1] - y_edges[rank]
        for lo, hi in fl.mesh_intervals:
            ax.add_patch(
                Rectangle(
                    (math.degrees(lo) - step / 2, y0),
                    math.degrees(hi - lo) + step,
                    h,
                    facecolor=COLORS["mesh"],
                    edgecolor="none",
                )
            )
        for lo, hi in fl.interference_intervals:
            ax.add_patch(
                Rectangle(
                    (math.degrees(lo) - step / 2, y0),
                    math.degrees(hi - lo) + step,
                    h,
                    facecolor="none",
                    edgecolor="black",
                    hatch="////",
                    linewidth=0.6,
                )
            )
    ax.set_ylim(y_edges[0], y_edges[-1])
    ax.set_xlim(*xlim)
    # the section name beside its position (one tick label: a secondary axis for the names
    # cost a fifth of the figure's drawing)
    ax.set_yticks(pos)
    ax.set_yticklabels([f"S{s.index}  {p:.2f}" for s, p in zip(result.sections, pos, strict=True)])
    ax.grid(False)
    ax.set_xlabel("FS tooth position φ from the WG major axis (deg)")
    ax.set_ylabel("section, axial position l (mm)")
    flank = "right" if side > 0 else "left"
    ax.set_title(f"{design} design, {flank} flank")
    if legend:
        thr = result.params.analysis.backlash_threshold * 1e3
        ax.legend(
            handles=[
                Patch(facecolor=COLORS["mesh"], label=f"meshing |j| ≤ {thr:g} μm"),
                Patch(
                    facecolor="none",
                    edgecolor="black",
                    hatch="////",
                    label=f"interference j < −{thr:g} μm",
                ),
                Patch(facecolor="white", edgecolor="0.5", label="disengaged (blank)"),
            ],
            loc="upper right",
            framealpha=0.9,
        )
    ax.backlash_mappable = mesh  # type: ignore[attr-defined]
    return ax


@styled
def plot_backlash_curve(
    result,
    section_index: int,
    ax: Axes | None = None,
    *,
    side: int = 1,
    xlim: tuple[float, float] | None = None,
    ylim: tuple[float, float] | None = None,
    legend: bool = True,
) -> Axes:
    """Backlash (um) against phi of one section, spatial and planar, meshing intervals shaded."""
    ax = new_axes(ax, (5.0, 3.2))
    s = result.section(section_index)
    phi = phi_deg(result)
    thr = result.params.analysis.backlash_threshold * 1e3
    xlim = xlim or core_phi_range(result, side)
    step = phi[1] - phi[0]
    view = (phi >= xlim[0] - step) & (phi <= xlim[1] + step)  # draw only what is seen
    for design, style in (("planar", "--"), ("spatial", "-")):
        fl = _flanks(s, design)[side]
        color = COLORS[design]
        j = np.where(np.isfinite(fl.backlash), fl.backlash * 1e3, np.nan)
        ax.plot(phi[view], j[view], style, color=color, linewidth=1.1, label=f"{design} design")
        for n, (lo, hi) in enumerate(fl.mesh_intervals):
            ax.axvspan(
                math.degrees(lo),
                math.degrees(hi),
                color=color,
                alpha=0.15,
                linewidth=0,
                label=f"{design} meshing" if n == 0 else None,
            )
    ax.axhline(0.0, color="black", linewidth=0.6)
    ax.axhspan(-thr, thr, color="0.6", alpha=0.25, linewidth=0)
    ax.set_xlim(*xlim)
    if ylim:
        ax.set_ylim(*ylim)
    ax.set_title(section_label(s))
    ax.set_xlabel("φ (deg)")
    ax.set_ylabel("backlash j (μm)")
    if legend:
        ax.legend(loc="upper left")
    return ax


#: Hatch of the interference bars per design in the meshing-interval plot (different, so the
#: two designs' interference can be told apart where their bars sit side by side).
INTERFERENCE_HATCH = {"spatial": "////", "planar": "\\\\\\\\"}


@styled
def plot_meshing_intervals(result, ax: Axes | None = None, *, side: int = 1) -> Axes:
    """Meshing intervals per section as horizontal bars, spatial against planar.

    Per section two bars: spatial (upper) and planar (lower); hatched bars are interference
    intervals, ``////`` spatial and ``\\\\`` planar.  The legend sits outside the axes, to
    the right, so it never covers a bar.
    """
    ax = new_axes(ax, (6.4, 3.8))
    h = 0.36
    for s in result.sections:
        for design, dy in (("spatial", 0.2), ("planar", -0.2)):
            fl = _flanks(s, design)[side]
            y = s.index + dy - h / 2
            bars = [(math.degrees(lo), math.degrees(hi - lo)) for lo, hi in fl.mesh_intervals]
            ax.broken_barh(bars, (y, h), facecolor=COLORS[design], edgecolor="none")
            bad = [
                (math.degrees(lo), math.degrees(hi - lo)) for lo, hi in fl.interference_intervals
            ]
            if bad:
                bars_bad = ax.broken_barh(
                    bad,
                    (y, h),
                    facecolor="none",
                    edgecolor=COLORS["interference"],
                    hatch=INTERFERENCE_HATCH[design],
                    linewidth=0.6,
                )
                bars_bad.set_gid(f"interference-{design}")
    ax.set_yticks([s.index for s in result.sections])
    ax.set_yticklabels([section_label(s) for s in result.sections])
    ax.set_ylim(len(result.sections) + 0.7, 0.3)
    lo, hi = mesh_phi_range(result, side)
    pad = 0.05 * (hi - lo)
    ax.set_xlim(lo - pad, hi + pad)
    ax.set_xlabel("FS tooth position φ from the WG major axis (deg)")
    thr = result.params.analysis.backlash_threshold * 1e3
    ax.legend(
        handles=[
            Patch(facecolor=COLORS["spatial"], label="spatial meshing"),
            Patch(facecolor=COLORS["planar"], label="planar meshing"),
            *(
                Patch(
                    facecolor="none",
                    edgecolor=COLORS["interference"],
                    hatch=INTERFERENCE_HATCH[d],
                    label=f"{d} interference\n(j < −{thr:g} μm)",
                )
                for d in ("spatial", "planar")
            ),
        ],
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        borderaxespad=0.0,
        handleheight=1.6,
    )
    ax.set_title(f"meshing intervals, {'right' if side > 0 else 'left'} flank (|j| ≤ {thr:g} μm)")
    return ax
