"""Figures of a strainwave design (the optional ``plot`` extra: matplotlib).

Never imported by ``import strainwave``.  Axes-level functions take ``ax=None`` and return the
:class:`~matplotlib.axes.Axes` they drew on; :data:`FIGURES` builds the bundle's figures and
:func:`save_figure` writes them as byte-reproducible SVG and PNG.
"""

from __future__ import annotations

from ._style import backlash_cmap, backlash_norm, save_figure
from .backlash import plot_backlash_curve, plot_backlash_map, plot_meshing_intervals
from .figures import FIGURES, FigureSpec
from .sections import (
    plot_fit_deviation,
    plot_neutral_curves,
    plot_radial_displacement,
    plot_section_quantity,
)
from .snapshot import plot_meshing_snapshot

__all__ = [
    "FIGURES",
    "FigureSpec",
    "save_figure",
    "backlash_cmap",
    "backlash_norm",
    "plot_backlash_map",
    "plot_backlash_curve",
    "plot_meshing_intervals",
    "plot_section_quantity",
    "plot_fit_deviation",
    "plot_neutral_curves",
    "plot_radial_displacement",
    "plot_meshing_snapshot",
]
