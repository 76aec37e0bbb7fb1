"""The compensation variants side by side: one backlash map per variant and a comparison.

``circular_spline`` (the spatial CS), ``flexspline_shift`` (the planar CS with the FS profile
shift varying along the axis) and ``none`` (the planar design), from ``DesignResult.variants``
(a non-involute tooth has no FS-side variant: its figure shows the other two).
"""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ._style import backlash_colorbar, backlash_norm, plain_log_labels, styled
from .backlash import core_phi_range, plot_backlash_map

__all__ = ["VARIANT_ORDER", "compensation_figure", "variant_view"]

#: report order and labels of the variants
VARIANT_ORDER = {
    "circular_spline": "circular_spline: spatial CS (x2 per section)",
    "flexspline_shift": "flexspline_shift: planar CS, FS shift x1 per section",
    "none": "none: planar CS, constant FS",
}
_MARKERS = {"circular_spline": "o", "flexspline_shift": "s", "none": "^"}


def _variants(result: Any) -> dict[str, tuple[list[dict[int, Any]], float]]:
    """Per variant: the flanks of every section and the right-flank meshing zone (rad).  A
    design without ``variants`` (a non-involute tooth) gives its spatial and planar CS."""
    if result.variants:
        return {
            n: ([v.flanks for v in result.variants[n].sections], result.variants[n].meshing_zone[1])
            for n in VARIANT_ORDER
            if n in result.variants
        }
    return {
        "circular_spline": ([s.flanks for s in result.sections], result.meshing_zone["spatial"]),
        "none": ([s.planar_flanks for s in result.sections], result.meshing_zone["planar"]),
    }


def variant_view(result: Any, flanks: list[dict[int, Any]]) -> Any:
    """A stand-in for ``result`` whose sections carry ``flanks`` (both the spatial and the
    planar slot), for the backlash-map functions."""
    sections = [
        SimpleNamespace(index=s.index, axial_position=s.axial_position, flanks=f, planar_flanks=f)
        for s, f in zip(result.sections, flanks, strict=True)
    ]
    return SimpleNamespace(sections=sections, phi=result.phi, params=result.params)


def _interval_deg(fl: Any) -> float:
    iv = fl.mesh_interval
    return 0.0 if iv is None else math.degrees(iv[1] - iv[0])


@styled
def compensation_figure(result: Any) -> Figure:
    """Backlash maps of the variants (right flank, one colour scale, the same φ window) and,
    below, per section: the longest meshing interval and the minimum backlash of each."""
    variants = _variants(result)
    names = list(variants)
    fig = Figure(figsize=(8.0, 2.3 * len(names) + 3.0), layout="constrained")
    grid = fig.add_gridspec(len(names) + 1, 2, height_ratios=[1.0] * len(names) + [1.1])
    norm = backlash_norm(result)
    lo, hi = core_phi_range(result, 1)
    pad = max(0.25 * (hi - lo), 1.0)
    xlim = (lo - pad, hi + pad)
    axes: list[Any] = []
    for row, name in enumerate(names):
        ax = fig.add_subplot(grid[row, :])
        view = variant_view(result, variants[name][0])
        plot_backlash_map(view, ax, design="spatial", norm=norm, xlim=xlim, legend=row == 0)
        zone = math.degrees(variants[name][1])
        ax.set_title(f"{VARIANT_ORDER[name]}; meshing zone {zone:.2f}°", fontsize=8)
        axes.append(ax)
    backlash_colorbar(fig, axes[0].backlash_mappable, axes, norm, "signed backlash j (μm)")
    a_iv = fig.add_subplot(grid[-1, 0])
    a_j = fig.add_subplot(grid[-1, 1])
    pos = np.array([s.axial_position for s in result.sections])
    for name in names:
        flanks = variants[name][0]
        iv = [_interval_deg(f[1]) for f in flanks]
        jmin = [f[1].min_backlash * 1e3 for f in flanks]
        kw: dict[str, Any] = {"marker": _MARKERS[name], "label": name, "linewidth": 1.0}
        a_iv.plot(pos, iv, markersize=4, **kw)
        a_j.plot(pos, jmin, markersize=4, **kw)
    thr = result.params.analysis.backlash_threshold * 1e3
    a_j.axhspan(-thr, thr, color="0.85", zorder=0, label=f"|j| ≤ {thr:g} μm")
    a_j.set_yscale("symlog", linthresh=max(thr, 1e-3))
    plain_log_labels(a_j.yaxis)
    a_iv.set_xlabel("axial position l (mm)")
    a_j.set_xlabel("axial position l (mm)")
    a_iv.set_ylabel("longest meshing interval (deg)")
    a_j.set_ylabel("minimum backlash (μm)")
    a_iv.legend(fontsize=7, loc="best")
    a_j.legend(fontsize=7, loc="best")
    fig.suptitle("The coning compensated three ways (right flank)", fontsize=9)
    return fig
