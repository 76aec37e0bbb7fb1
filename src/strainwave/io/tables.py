"""CSV tables of a design: the per-section table, the backlash map, engaged tooth pairs.

Every table is plain CSV (comma separated, ``\\n`` line ends, one header row, UTF-8, no index
column).  Units are in the column names (``_mm``, ``_deg``, ``_um``).  Backlash cells of a
disengaged tooth are written as ``inf`` (parsed as infinity by Python, numpy and pandas).  Floats
are written with a fixed number of decimals so that the same design gives byte-identical files.
Column meanings: ``docs/formats.md``.  Frames and signs: :mod:`strainwave.conventions`.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from ..analysis.backlash import engaged_pairs, pitch_offsets
from ..analysis.meshing import meshing_mask
from ..design import DesignResult
from ..kinematics.motion import wg_angle
from ..kinematics.section import wg_angle_grid

__all__ = [
    "SECTION_COLUMNS",
    "section_rows",
    "write_section_table",
    "write_backlash_map",
    "engaged_pairs_table",
    "write_engaged_pairs",
    "write_csv",
    "fmt",
    "fmt_column",
]

SECTION_COLUMNS = (
    "section",
    "axial_position_mm",
    "w0_mm",
    "theta2_right_deg",
    "theta2_left_deg",
    "space_width_mm",
    "x2",
    "tip_radius_mm",
    "root_radius_mm",
    "fit_max_deviation_right_um",
    "fit_max_deviation_left_um",
    "min_backlash_spatial_right_um",
    "min_backlash_spatial_left_um",
    "min_backlash_planar_right_um",
    "min_backlash_planar_left_um",
    "mesh_start_spatial_right_deg",
    "mesh_end_spatial_right_deg",
    "mesh_start_planar_right_deg",
    "mesh_end_planar_right_deg",
    "interference_intervals_spatial",
    "interference_intervals_planar",
    "conjugate_start_right_deg",
    "conjugate_end_right_deg",
    "clearance_tip_to_root_major_mm",
    "clearance_root_to_tip_major_mm",
    "clearance_tip_to_tip_minor_mm",
    "engaged_pairs_min",
    "engaged_pairs_max",
    "engaged_pairs_mean",
)


def fmt(value: float, decimals: int = 6) -> str:
    """A float as fixed-point text; ``inf``/``-inf``/``nan`` spelled out, ``-0`` written as 0."""
    v = float(value)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    s = f"{v:.{decimals}f}"
    if s.lstrip("-").strip("0.") == "":
        s = s.lstrip("-")
    return s


def fmt_column(values: Iterable[float] | np.ndarray, decimals: int = 6) -> list[str]:
    """:func:`fmt` of every value, the same strings, for a whole column at once.

    ``format`` of a float already spells ``nan`` / ``inf`` / ``-inf`` as :func:`fmt` does; only a
    negative value that rounds to zero (``-0.0000``) needs mending, and only a value smaller than
    two units of the last place can, so only those are looked at.
    """
    a = np.asarray(values, dtype=float).ravel()
    spec = f".{decimals}f"
    out = [format(v, spec) for v in a.tolist()]
    with np.errstate(invalid="ignore"):
        small = np.signbit(a) & (np.abs(a) < 2.0 * 10.0**-decimals)
    for i in np.flatnonzero(small | np.isnan(a)).tolist():
        out[i] = fmt(a[i], decimals)
    return out


def _deg(a: float | None, decimals: int = 4) -> str:
    return "" if a is None else fmt(math.degrees(a), decimals)


def _intervals_deg(ivs: Sequence[tuple[float, float]]) -> str:
    """Intervals as ``lo:hi`` in degrees, separated by ``;`` (empty when there are none)."""
    return ";".join(f"{fmt(math.degrees(lo), 3)}:{fmt(math.degrees(hi), 3)}" for lo, hi in ivs)


def _both(flanks: dict) -> list[tuple[float, float]]:
    return sorted(flanks[1].interference_intervals + flanks[-1].interference_intervals)


def section_rows(result: DesignResult) -> list[list[str]]:
    """Rows of the per-section table (strings, in :data:`SECTION_COLUMNS` order)."""
    rows = []
    for s in result.sections:
        mi = s.flanks[1].mesh_interval
        pi_ = s.planar_flanks[1].mesh_interval
        ci = s.conjugate_interval[1]
        rc = s.radial_clearance
        ep = s.engaged_pairs
        rows.append(
            [
                str(s.index),
                fmt(s.axial_position, 4),
                fmt(s.w0, 6),
                fmt(math.degrees(s.profile.theta2_right), 6),
                fmt(math.degrees(s.profile.theta2_left), 6),
                fmt(s.space_width, 6),
                fmt(s.x2, 6),
                fmt(s.profile.tip_radius, 6),
                fmt(s.profile.root_radius, 6),
                fmt(s.fit[1].max_deviation * 1e3, 4),
                fmt(s.fit[-1].max_deviation * 1e3, 4),
                fmt(s.flanks[1].min_backlash * 1e3, 4),
                fmt(s.flanks[-1].min_backlash * 1e3, 4),
                fmt(s.planar_flanks[1].min_backlash * 1e3, 4),
                fmt(s.planar_flanks[-1].min_backlash * 1e3, 4),
                _deg(mi[0] if mi else None),
                _deg(mi[1] if mi else None),
                _deg(pi_[0] if pi_ else None),
                _deg(pi_[1] if pi_ else None),
                _intervals_deg(_both(s.flanks)),
                _intervals_deg(_both(s.planar_flanks)),
                _deg(ci[0] if ci else None),
                _deg(ci[1] if ci else None),
                fmt(rc["tip_to_root_major_mm"], 6),
                fmt(rc["root_to_tip_major_mm"], 6),
                fmt(rc["tip_to_tip_minor_mm"], 6),
                str(int(ep["min"])),
                str(int(ep["max"])),
                fmt(ep["mean"], 4),
            ]
        )
    return rows


def write_csv(path: Path, header: Sequence[str], rows: Iterable[Sequence[str]]) -> Path:
    """Write one CSV file deterministically (``\\n`` line ends, minimal quoting)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)
    return path


def write_section_table(result: DesignResult, path: Path) -> Path:
    """``sections.csv``: one row per section (see :data:`SECTION_COLUMNS`)."""
    return write_csv(path, SECTION_COLUMNS, section_rows(result))


def _um(values: np.ndarray) -> list[str]:
    return fmt_column(np.asarray(values, dtype=float) * 1e3, 4)


def write_backlash_map(result: DesignResult, path: Path) -> Path:
    """``backlash_map.csv``: signed backlash (um) over phi, a column per section, design, flank.

    Rows: the material angles ``result.phi`` (deg) and the WG angle of tooth 0 (deg).  Columns
    ``s{k:02d}_{spatial|planar}_{right|left}_um``; ``inf`` where the tooth is disengaged.
    """
    g = result.geometry
    cols: list[list[str]] = [
        fmt_column([math.degrees(p) for p in result.phi], 4),
        fmt_column([math.degrees(p) for p in wg_angle(result.phi, g.z1, g.z2)], 6),
    ]
    header = ["phi_deg", "wg_angle_deg"]
    for s in result.sections:
        for name, flanks in (("spatial", s.flanks), ("planar", s.planar_flanks)):
            for side, sname in ((1, "right"), (-1, "left")):
                header.append(f"s{s.index:02d}_{name}_{sname}_um")
                cols.append(_um(flanks[side].backlash))
    return write_csv(path, header, zip(*cols, strict=True))


def engaged_pairs_table(result: DesignResult) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Engaged tooth pairs against the reference tooth's material angle over one FS pitch.

    Returns ``offsets`` (rad, material angle of tooth 0, step = the backlash step) and a dict of
    integer count arrays: ``s{k:02d}_spatial``, ``s{k:02d}_planar`` per section and
    ``all_spatial`` / ``all_planar`` = the maximum over the sections at each position (as
    ``DesignResult.engaged_pairs_spatial`` is computed).  A pair is engaged when either flank
    meshes: the counts are those of the analysis layer
    (:func:`strainwave.analysis.meshing.meshing_mask` of the result's backlash curves, counted
    by :func:`strainwave.analysis.backlash.engaged_pairs` on the design's offset grid), so their
    min / max / mean are the result's ``engaged_pairs`` figures.
    """
    g = result.geometry
    phi = result.phi
    # the design's own grid (the same step and offsets as design())
    _, step = wg_angle_grid(g.wave_count, result.params.analysis.backlash_step)
    thr = result.params.analysis.backlash_threshold
    offsets = pitch_offsets(g.z1, step)
    counts: dict[str, np.ndarray] = {}
    for design_name, attr in (("spatial", "flanks"), ("planar", "planar_flanks")):
        per = []
        for s in result.sections:
            fl = getattr(s, attr)
            mesh = meshing_mask(fl[1].backlash, thr) | meshing_mask(fl[-1].backlash, thr)
            c = engaged_pairs(mesh, phi, g.z1, g.wave_count, offsets)
            counts[f"s{s.index:02d}_{design_name}"] = c
            per.append(c)
        counts[f"all_{design_name}"] = np.max(per, axis=0)
    return offsets, counts


def write_engaged_pairs(result: DesignResult, path: Path) -> Path:
    """``engaged_pairs.csv``: engaged tooth pairs (whole gear, all waves) against WG angle."""
    offsets, counts = engaged_pairs_table(result)
    g = result.geometry
    wg = wg_angle(offsets, g.z1, g.z2)
    keys = ["all_spatial", "all_planar"] + [k for k in counts if not k.startswith("all_")]
    header = ["wg_angle_deg", "tooth0_phi_deg"] + [f"{k}_pairs" for k in keys]
    rows = (
        [fmt(math.degrees(w), 6), fmt(math.degrees(o), 4)] + [str(int(counts[k][i])) for k in keys]
        for i, (w, o) in enumerate(zip(wg, offsets, strict=True))
    )
    return write_csv(path, header, rows)
