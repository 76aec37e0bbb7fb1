"""Shared style, colour scale and deterministic saving of the strainwave figures.

Figures are built on :class:`matplotlib.figure.Figure` directly (never ``pyplot``), so no GUI
backend and no global figure state are involved; PNGs are rendered by Agg.  Saving goes through
:func:`save_figure`, which fixes everything that would otherwise change between runs (SVG ids,
dates, software tags), so the same design gives byte-identical SVG and PNG files.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TypeVar

import matplotlib as mpl
import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import Colormap, ListedColormap, SymLogNorm
from matplotlib.figure import Figure
from matplotlib.layout_engine import LayoutEngine
from matplotlib.ticker import FuncFormatter

__all__ = [
    "RC",
    "COLORS",
    "styled",
    "save_figure",
    "new_axes",
    "backlash_cmap",
    "backlash_norm",
    "backlash_colorbar",
    "plain_log_labels",
    "phi_deg",
    "section_label",
]

#: rcParams of every figure (keys typed loosely: matplotlib types them as a Literal union).
RC: dict[Any, Any] = {
    "svg.hashsalt": "strainwave",  # fixed ids in the SVG instead of random uuids
    "svg.fonttype": "path",  # text as paths: no font needed in the viewer, same bytes everywhere
    "font.size": 8.5,
    "axes.titlesize": 9,
    "axes.labelsize": 8.5,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 7.5,
    "ytick.labelsize": 7.5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.5,
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "path.simplify": True,
    "axes.formatter.useoffset": False,
}

COLORS = {
    "spatial": "#1f77b4",
    "planar": "#d62728",
    "mesh": "#f0a000",
    "interference": "#7f0000",
    "cs": "#b8b8b8",
    "fs": "#9ecae1",
    "fs_edge": "#08519c",
}

F = TypeVar("F", bound=Callable[..., Any])


def styled(func: F) -> F:
    """Run a plotting function inside ``rc_context(RC)`` (tick sizes etc. are read at creation)."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with mpl.rc_context(RC):
            return func(*args, **kwargs)

    return wrapper  # type: ignore[return-value]


_NO_AUTO_LAYOUT: dict[Any, Any] = {
    "figure.autolayout": False,
    "figure.constrained_layout.use": False,
}
SVG_METADATA = {"Date": None, "Creator": "strainwave"}
PNG_METADATA = {"Software": None}
#: zlib level 3 instead of PIL's 6: a quarter less encoding time for 5 % larger files (the 8
#: seed-L80 figures: 0.36 -> 0.26 s of CPU, 1.31 -> 1.38 MB)
PNG_PIL = {"compress_level": 3}


def save_figure(fig: Figure, base: Path, formats: Sequence[str] = ("svg", "png")) -> list[Path]:
    """Write ``base.svg`` and ``base.png`` (or only the ``formats`` named) deterministically;
    return the paths written, SVG first.

    The figure is laid out once, as for the PNG (constrained layout with the Agg text metrics
    at the PNG's resolution), and both files are drawn with that layout: matplotlib would
    otherwise lay the figure out anew on every ``savefig``, with an extra (unrendered) draw of
    the whole figure to do it.
    """
    fmts = [f for f in ("svg", "png") if f in formats]
    if set(formats) - {"svg", "png"} or not fmts:
        raise ValueError(f"formats: expected 'svg' and/or 'png', got {list(formats)!r}")
    base.parent.mkdir(parents=True, exist_ok=True)
    out = []
    engine = fig.get_layout_engine()
    pinned = _pin_empty_labels(fig)
    pinned_titles: list[tuple[Any, Any, list[Any]]] = []
    with mpl.rc_context(RC):
        try:
            if engine is not None:
                _lay_out(fig, engine)
                pinned_titles = _pin_titles(fig)
            for f in fmts:
                path = base.with_suffix("." + f)
                if f == "png":
                    fig.savefig(path, format=f, metadata=PNG_METADATA, pil_kwargs=PNG_PIL)
                else:
                    fig.savefig(path, format=f, metadata=SVG_METADATA)
                out.append(path)
        finally:
            if fig.get_layout_engine() is not engine:
                fig.set_layout_engine(engine)
            _unpin_labels(pinned)
            _unpin_titles(pinned_titles)
    return out


def _pin_empty_labels(fig: Figure) -> list[tuple[Any, Any, Any]]:
    """Give every axis whose label is empty a fixed label position for the saving.

    matplotlib places an axis label below the tick labels of the axis *and of every axis
    sharing it*, at each layout pass and each draw, even for an empty label: in a grid of
    shared axes (the backlash curves, the meshing snapshots) that is most of the tick work.
    An empty label draws nothing wherever it is, so the files are the same bytes (tested);
    :func:`_unpin_labels` gives the automatic placement back afterwards."""
    pinned = []
    for ax in fig.get_axes():
        for axis in (ax.xaxis, ax.yaxis):
            if not axis.label.get_text() and getattr(axis, "_autolabelpos", False):
                pinned.append((axis, axis.label.get_position(), axis.label.get_transform()))
                axis.set_label_coords(0.5, 0.5)
    return pinned


def _titles(ax: Any) -> tuple[Any, ...]:
    return (ax.title, ax._left_title, ax._right_title)


def _title_may_move(ax: Any) -> bool:
    """Whether matplotlib's automatic title placement could put ``ax``'s titles anywhere but
    ``y = 1`` (axes coordinates): an axes with child axes, or one of those it aligns its title
    with (twins, the figure's title group) with ticks or a label on top or a visible y offset
    text ("1e-6"), as matplotlib checks them."""
    if ax.child_axes:
        return True
    fig: Any = ax.get_figure(root=False)
    siblings = set(ax._twinned_axes.get_siblings(ax))
    siblings |= set(fig._align_label_groups["title"].get_siblings(ax))
    for a in siblings:
        if a.xaxis.get_ticks_position() in ("top", "unknown"):
            return True
        if a.xaxis.get_label_position() == "top":
            return True
        off = a.yaxis.offsetText
        if off.get_visible() and off.get_text():
            return True
    return False


def _pin_titles(fig: Figure) -> list[tuple[Any, Any, list[Any]]]:
    """After the layout: fix at ``y = 1`` the titles that matplotlib would place there anyway.

    Its automatic placement measures the y tick labels of the axes and of every axes it aligns
    with, for every title, at every draw (a twentieth of the figures' time).  Where nothing
    can move a title (:func:`_title_may_move`, decided on the laid-out figure, whose ticks and
    offset texts are those of the draws) it stays at ``y = 1``: the files are the same bytes
    (tested); :func:`_unpin_titles` gives the automatic placement back."""
    pinned = []
    ax: Any
    for ax in fig.get_axes():
        titles = _titles(ax)
        auto = ax._autotitlepos
        if auto is False or not any(t.get_text() for t in titles) or _title_may_move(ax):
            continue
        pinned.append((ax, auto, [t.get_position() for t in titles]))
        for t in titles:
            t.set_y(1.0)
        ax._autotitlepos = False
    return pinned


def _unpin_titles(pinned: list[tuple[Any, Any, list[Any]]]) -> None:
    for ax, auto, positions in pinned:
        for t, position in zip(_titles(ax), positions, strict=True):
            t.set_position(position)
        ax._autotitlepos = auto


def _unpin_labels(pinned: list[tuple[Any, Any, Any]]) -> None:
    for axis, position, transform in pinned:
        axis.label.set_transform(transform)
        axis.label.set_position(position)
        axis._autolabelpos = True  # what set_label_coords turned off


def _lay_out(fig: Figure, engine: LayoutEngine) -> None:
    """Run ``engine`` on ``fig`` as ``savefig`` would for the PNG (at the savefig dpi, Agg
    text metrics), then leave the figure without an engine so that saving keeps the layout."""
    dpi = fig.dpi
    fig.dpi = mpl.rcParams["savefig.dpi"]
    try:
        engine.execute(fig)
    finally:
        fig.dpi = dpi
    with mpl.rc_context(_NO_AUTO_LAYOUT):
        fig.set_layout_engine(None)


def new_axes(ax: Axes | None, figsize: tuple[float, float] = (6.4, 4.0)) -> Axes:
    """``ax`` itself, or the single axes of a new (pyplot-free) figure."""
    if ax is not None:
        return ax
    with mpl.rc_context(RC):
        fig = Figure(figsize=figsize, layout="constrained")
        return fig.add_subplot()


def backlash_cmap() -> Colormap:
    """Diverging map for the signed backlash: reds (interference, j < 0) | blues (gap, j > 0).

    Neither end is white, so a blank (white) cell always means *disengaged*.
    """
    reds = mpl.colormaps["Reds"](np.linspace(0.95, 0.3, 128))
    blues = mpl.colormaps["Blues"](np.linspace(0.3, 0.95, 128))
    cmap = ListedColormap(np.vstack([reds, blues]), name="strainwave_backlash")
    return cmap.with_extremes(bad=(1.0, 1.0, 1.0, 0.0))


def backlash_norm(result) -> SymLogNorm:
    """One symmetric log scale (um) for every backlash colour plot of a design.

    Linear inside +-threshold, logarithmic outside, limits the next power of ten above the
    largest finite |j| of both designs, so all sections and both designs share one scale.
    """
    thr_um = result.params.analysis.backlash_threshold * 1e3
    big = thr_um * 10
    for s in result.sections:
        for fl in (s.flanks, s.planar_flanks):
            for side in (1, -1):
                j = fl[side].backlash
                f = np.isfinite(j)
                if f.any():
                    big = max(big, float(np.max(np.abs(j[f]))) * 1e3)
    vmax = 10 ** math.ceil(math.log10(big))
    return SymLogNorm(linthresh=thr_um, linscale=0.5, vmin=-vmax, vmax=vmax, base=10)


def _plain(v: float, _pos: Any = None) -> str:
    """``100``, ``0.1``, ``−10``: a tick value as a plain number (no mathtext ``10^n``)."""
    return f"{v:g}".replace("-", "\N{MINUS SIGN}")


def plain_log_labels(axis: Any) -> None:
    """Label a log / symlog ``axis`` with plain numbers (``0.1, 1, 10``) instead of
    ``10^n``: the values an engineer reads off in um, and no mathtext to typeset (parsing
    it was an eighth of a figure's drawing time)."""
    axis.set_major_formatter(FuncFormatter(_plain))


def backlash_colorbar(fig: Figure, mappable: Any, axes: Any, norm: SymLogNorm, label: str) -> Any:
    """The colour bar of a backlash map: ticks at 0, +-threshold and each decade beyond, as
    plain numbers (um)."""
    cb = fig.colorbar(mappable, ax=axes, shrink=0.9, extend="neither", pad=0.02)
    vmax = norm.vmax
    assert vmax is not None  # backlash_norm always sets both limits
    ticks = [0.0]
    v = norm.linthresh
    while v <= vmax * 1.0001:
        ticks += [v, -v]
        v *= 10
    ticks.sort()
    cb.set_ticks(ticks)
    cb.set_ticklabels([_plain(t) for t in ticks])
    cb.set_label(label)
    return cb


def phi_deg(result) -> np.ndarray:
    """The material angles of a design in degrees."""
    return np.degrees(result.phi)


def section_label(section) -> str:
    """``S3  l = 77.92 mm``."""
    return f"S{section.index}  l = {section.axial_position:.2f} mm"
