"""The figures of the deliverables bundle, each a function ``DesignResult -> Figure``.

:data:`FIGURES` lists them in report order with a file stem, a title and a caption.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ._style import COLORS, backlash_colorbar, backlash_norm, styled
from .backlash import (
    core_phi_range,
    flanks_mirror_symmetric,
    plot_backlash_curve,
    plot_backlash_map,
    plot_meshing_intervals,
)
from .sections import (
    QUANTITIES,
    plot_fit_deviation,
    plot_neutral_curves,
    plot_radial_displacement,
    plot_section_quantity,
)
from .snapshot import plot_meshing_snapshot, snapshot_legend_handles, snapshot_material_angles
from .variants import compensation_figure

__all__ = [
    "FigureSpec",
    "FIGURES",
    "backlash_map_figure",
    "backlash_curves_figure",
    "meshing_intervals_figure",
    "section_parameters_figure",
    "fit_deviation_figure",
    "neutral_curves_figure",
    "meshing_snapshot_figure",
]


def _mirror_note(result) -> str:
    if flanks_mirror_symmetric(result):
        return "right flank shown; the left flank's values are its mirror image φ → −φ"
    return "right flank shown; the left flank differs (not mirror-symmetric): see the CSV tables"


@styled
def backlash_map_figure(result) -> Figure:
    """Spatial (top) and planar (bottom) backlash maps on one colour scale."""
    fig = Figure(figsize=(8.0, 6.4), layout="constrained")
    axs = fig.subplots(2, 1, sharex=True)
    norm = backlash_norm(result)
    for ax, design in zip(axs, ("spatial", "planar"), strict=True):
        plot_backlash_map(result, ax, design=design, norm=norm, legend=design == "spatial")
    axs[0].set_xlabel("")
    backlash_colorbar(
        fig,
        axs[0].backlash_mappable,
        list(axs),
        norm,
        "signed backlash j (μm), log scale beyond ±threshold;  < 0: interference",
    )
    fig.suptitle(f"Backlash map ({_mirror_note(result)})", fontsize=9)
    return fig


@styled
def backlash_curves_figure(result) -> Figure:
    """Backlash against phi per section, spatial vs planar, meshing intervals shaded."""
    n = len(result.sections)
    cols = 3 if n > 4 else n
    rows = math.ceil(n / cols)
    fig = Figure(figsize=(3.0 * cols + 0.6, 2.2 * rows + 0.8), layout="constrained")
    axs = np.atleast_1d(fig.subplots(rows, cols, sharex=True, sharey=True, squeeze=False)).ravel()
    lo, hi = core_phi_range(result)
    pad = 0.15 * (hi - lo)
    jmin = 0.0
    for s in result.sections:
        for fl in (s.flanks, s.planar_flanks):
            jmin = min(jmin, fl[1].min_backlash * 1e3)
    ylim = (min(-2.0, 1.15 * jmin), max(10.0, -2.5 * jmin))
    for ax, s in zip(axs, result.sections, strict=False):
        plot_backlash_curve(result, s.index, ax, xlim=(lo - pad, hi + pad), ylim=ylim, legend=False)
        ax.set_xlabel("")
        ax.set_ylabel("")
    for ax in axs[n:]:
        ax.set_visible(False)
    thr = result.params.analysis.backlash_threshold * 1e3
    handles = [
        Line2D([], [], color=COLORS["spatial"], label="spatial design"),
        Line2D([], [], color=COLORS["planar"], linestyle="--", label="planar design"),
        Patch(facecolor=COLORS["spatial"], alpha=0.15, label="spatial meshing"),
        Patch(facecolor=COLORS["planar"], alpha=0.15, label="planar meshing"),
        Patch(facecolor="0.6", alpha=0.25, label=f"±{thr:g} μm (meshing band)"),
    ]
    fig.legend(
        handles=handles,
        loc="outside upper center",
        ncol=5,
        frameon=False,
        title=f"Backlash per section: {_mirror_note(result)}",
        title_fontsize=9,
    )
    fig.supxlabel("FS tooth position φ from the WG major axis (deg)", fontsize=8.5)
    fig.supylabel("backlash j (μm)", fontsize=8.5)
    return fig


@styled
def meshing_intervals_figure(result) -> Figure:
    """Meshing intervals of every section, spatial against planar."""
    fig = Figure(figsize=(7.0, 0.45 * len(result.sections) + 1.6), layout="constrained")
    plot_meshing_intervals(result, fig.add_subplot())
    return fig


@styled
def section_parameters_figure(result) -> Figure:
    """The fitted CS per section (theta2, space width, x2 ...) along the axis."""
    fig = Figure(figsize=(6.0, 6.6), layout="constrained")
    axs = fig.subplots(len(QUANTITIES), 1, sharex=True)
    for ax, q in zip(axs, QUANTITIES, strict=True):
        plot_section_quantity(result, q, ax)
        if ax is not axs[-1]:
            ax.set_xlabel("")
        if ax is not axs[0]:
            ax.get_legend().remove()
    secax = axs[0].secondary_xaxis("top")
    secax.set_xticks([s.axial_position for s in result.sections])
    secax.set_xticklabels([f"S{s.index}" for s in result.sections])
    secax.tick_params(labelsize=7)
    fig.suptitle("Fitted CS involute per section (open end S1 at the right)", fontsize=9)
    return fig


@styled
def fit_deviation_figure(result) -> Figure:
    """Deviation of the CS flank from the conjugate points per section."""
    fig = Figure(figsize=(8.0, 3.8), layout="constrained")
    plot_fit_deviation(result, fig.add_subplot())
    return fig


@styled
def neutral_curves_figure(result) -> Figure:
    """The deformed neutral curves of the sections and their radial displacement."""
    fig = Figure(figsize=(10.0, 4.4), layout="constrained")
    a, b = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.0, 1.45]})
    plot_neutral_curves(result, a)
    plot_radial_displacement(result, b)
    return fig


@styled
def meshing_snapshot_figure(result, sections: list[int] | None = None) -> Figure:
    """Rows: sections (open end, middle, diaphragm end); columns: three WG angles."""
    n = len(result.sections)
    sections = sections or sorted({1, (n + 1) // 2, n})
    phases = snapshot_material_angles(result)
    fig = Figure(figsize=(11.0, 1.45 * len(sections) + 0.9), layout="constrained")
    axs = fig.subplots(len(sections), len(phases), sharex=True, sharey=True, squeeze=False)
    for r, k in enumerate(sections):
        for c, phi0 in enumerate(phases):
            ax = axs[r][c]
            plot_meshing_snapshot(result, k, phi0, ax)
            if r != len(sections) - 1:
                ax.set_xlabel("")
            if c != 0:
                ax.set_ylabel("")
    fig.legend(
        handles=snapshot_legend_handles(),
        loc="outside upper center",
        ncol=3,
        frameon=False,
        title_fontsize=9,
        title="Meshing snapshot at true scale; each window is centred on the section's "
        "meshing zone and turned so that its centre points up",
    )
    return fig


@dataclass(frozen=True)
class FigureSpec:
    """A bundle figure: file stem under ``plots/``, title and caption for the report."""

    stem: str
    title: str
    caption: str
    build: Callable[..., Figure]


FIGURES: list[FigureSpec] = [
    FigureSpec(
        "backlash_map",
        "Backlash map",
        "Signed backlash over the FS tooth position φ and the axial position, spatial "
        "design on top and planar below, on one colour scale (μm). Amber: meshing; "
        "hatched: interference; blank: the tooth is out of the space (disengaged).",
        backlash_map_figure,
    ),
    FigureSpec(
        "backlash_curves",
        "Backlash per section",
        "Backlash against φ per section, spatial (solid) against planar (dashed), with "
        "each design's meshing intervals shaded.",
        backlash_curves_figure,
    ),
    FigureSpec(
        "meshing_intervals",
        "Meshing intervals",
        "The φ intervals in which each section meshes (|j| ≤ threshold), spatial against "
        "planar; hatched: interference.",
        meshing_intervals_figure,
    ),
    FigureSpec(
        "compensation",
        "The coning compensated three ways",
        "One backlash map per compensation of the coning (cup.compensation): the spatial CS "
        "(circular_spline), the planar CS with the FS profile shift varying along the axis "
        "(flexspline_shift) and the planar design (none), on one colour scale and one φ "
        "window; below, per section, the longest meshing interval and the minimum backlash of "
        "each. A non-involute tooth has no FS-side variant: its spatial and planar CS.",
        compensation_figure,
    ),
    FigureSpec(
        "section_parameters",
        "θ2, space width and x2 along the axis",
        "The fitted CS involute of every section against the axial position; dashed: "
        "the planar design's single profile.",
        section_parameters_figure,
    ),
    FigureSpec(
        "fit_deviation",
        "Fit deviation along the flank",
        "Normal distance from the theoretical conjugate points to the fitted CS flank (μm) "
        "against the radius, per section. The maximum (legend, tables) is taken over the "
        "active CS flank between the tip circle ra2 and the root circle rf2 (dashed lines); "
        "envelope points below the tip circle (dotted) have no CS flank to deviate from.",
        fit_deviation_figure,
    ),
    FigureSpec(
        "neutral_curves",
        "Neutral curves",
        "Left: the deformed neutral curves with the radial deviation from the circle "
        "exaggerated (factor in the title). Right: the radial displacement at true scale.",
        neutral_curves_figure,
    ),
    FigureSpec(
        "meshing_snapshot",
        "Meshing snapshot",
        "FS teeth in the CS spaces at three WG angles (one FS pitch apart by thirds), "
        "true scale, for the open end, the middle and the diaphragm end.",
        meshing_snapshot_figure,
    ),
]
