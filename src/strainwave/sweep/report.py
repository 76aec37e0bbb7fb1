"""The sweep report: ``report.html`` (same style as the design report) and ``plots/``.

Figures (matplotlib, the ``plot`` extra; built without pyplot, saved deterministically):

* ``response-<key>``: every collected figure against each swept parameter (per-section
  figures one colour per section); feasible designs filled, the others hollow;
* ``heatmap``: for a two-parameter grid, the spatial meshing zone and the minimum backlash
  over the grid, infeasible cells crossed out;
* ``parallel``: for three or more swept parameters, parallel coordinates of the parameters
  and the headline figures, feasible designs in colour, the others grey.

*Feasible* (the column ``feasible``): designed, no interference in any section on either
flank, and no coded check in error.
"""

from __future__ import annotations

import base64
import html
import math
import re
from pathlib import Path
from typing import Any

from .spec import SweepSpec

__all__ = ["write_report", "HEADLINE"]

#: The figures every response plot shows first (when present).
HEADLINE = (
    "meshing_zone_deg.spatial",
    "meshing_zone_ratio",
    "min_backlash_um",
    "narrowest_mesh_interval_deg",
    "max_fit_deviation_um",
    "min_radial_clearance_mm",
)
_SECTION = re.compile(r"^sections\.(\d+)\.(.+)$")
_MAX_TABLE_ROWS = 300
_MAX_PANELS = 24


def _e(x: object) -> str:
    return html.escape(str(x), quote=True)


def _num(v: Any) -> float | None:
    if isinstance(v, bool) or not isinstance(v, int | float):
        return None
    return float(v) if math.isfinite(v) else None


def _quantities(columns: list[str], rows: list[dict[str, Any]]) -> list[tuple[str, list[str]]]:
    """``(label, columns)`` of the numeric figures: headline first, per-section groups."""
    numeric = [
        c
        for c in columns
        if any(_num(r.get(c)) is not None for r in rows)
        and not c.startswith("checks")
        and c not in ("design_hash",)
    ]
    out: list[tuple[str, list[str]]] = [(c, [c]) for c in HEADLINE if c in numeric]
    groups: dict[str, list[str]] = {}
    for c in numeric:
        m = _SECTION.match(c)
        if m:
            groups.setdefault(f"sections.*.{m.group(2)}", []).append(c)
        elif c not in HEADLINE and "." in c and not c.startswith(("cup.", "gear.", "wave_", "an")):
            out.append((c, [c]))
    out += list(groups.items())
    return out[:_MAX_PANELS]


def _feasible(rows: list[dict[str, Any]]) -> list[bool]:
    return [bool(r.get("feasible")) for r in rows]


def _response(key: str, qs: list[tuple[str, list[str]]], rows: list[dict[str, Any]]) -> Any:
    from matplotlib.figure import Figure

    ncol = 4
    nrow = max(1, math.ceil(len(qs) / ncol))
    fig = Figure(figsize=(11.0, 2.4 * nrow), layout="constrained")
    feas = _feasible(rows)
    x = [_num(r.get(key)) for r in rows]
    for i, (label, cols) in enumerate(qs):
        ax = fig.add_subplot(nrow, ncol, i + 1)
        for j, c in enumerate(cols):
            color = f"C{j % 10}"
            pts: list[tuple[float, float, bool]] = []
            for xv, r, f in zip(x, rows, feas, strict=True):
                yv = _num(r.get(c))
                if xv is not None and yv is not None:
                    pts.append((xv, yv, f))
            if not pts:
                continue
            xs = [p[0] for p in pts]
            ys = [p[1] for p in pts]
            face = [color if p[2] else "none" for p in pts]
            name = _SECTION.match(c)
            ax.scatter(
                xs, ys, s=16, facecolors=face, edgecolors=color, linewidths=0.8,
                label=f"S{name.group(1)}" if name and len(cols) > 1 else None,
            )  # fmt: skip
        ax.set_title(label, fontsize=8)
        ax.set_xlabel(key, fontsize=7)
        if len(cols) > 1 and len(cols) <= 12:
            ax.legend(fontsize=5.5, ncols=2, frameon=False)
    fig.suptitle(f"response to {key} (filled: feasible, hollow: not)", fontsize=9)
    return fig


def _heatmap(spec: SweepSpec, rows: list[dict[str, Any]]) -> Any:
    import numpy as np
    from matplotlib.figure import Figure

    kx, ky = spec.grid_keys
    xs = sorted({r[kx] for r in rows})
    ys = sorted({r[ky] for r in rows})
    fig = Figure(figsize=(11.0, 4.2), layout="constrained")
    panels = (
        ("meshing_zone_deg.spatial", "spatial meshing zone, deg"),
        ("min_backlash_um", "min j, um"),
    )
    for i, (col, title) in enumerate(panels):
        grid = np.full((len(ys), len(xs)), np.nan)
        bad = []
        for r in rows:
            ix, iy = xs.index(r[kx]), ys.index(r[ky])
            v = _num(r.get(col))
            if v is not None:
                grid[iy, ix] = v
            if not r.get("feasible"):
                bad.append((ix, iy))
        ax = fig.add_subplot(1, 2, i + 1)
        im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
        fig.colorbar(im, ax=ax, shrink=0.85)
        for ix, iy in bad:
            ax.plot(ix + 0.3, iy + 0.3, marker="x", color="#a40e26", markersize=8, mew=1.5)
        if len(xs) * len(ys) <= 120:
            for (iy, ix), v in np.ndenumerate(grid):
                if np.isfinite(v):
                    ax.text(ix, iy, f"{v:.3g}", ha="center", va="center", fontsize=6, color="w")
        ax.set_xticks(range(len(xs)), [f"{v:g}" for v in xs], fontsize=7, rotation=45)
        ax.set_yticks(range(len(ys)), [f"{v:g}" for v in ys], fontsize=7)
        ax.set_xlabel(kx)
        ax.set_ylabel(ky)
        ax.set_title(f"{title} (x: not feasible)")
        ax.grid(False)
    return fig


def _parallel(spec: SweepSpec, rows: list[dict[str, Any]]) -> Any:
    from matplotlib.figure import Figure

    axes = [*spec.keys, *[c for c in HEADLINE[:4] if any(c in r for r in rows)]]
    fig = Figure(figsize=(11.0, 4.4), layout="constrained")
    ax = fig.add_subplot()
    lims = []
    for a in axes:
        vals = [v for r in rows if (v := _num(r.get(a))) is not None]
        lo, hi = (min(vals), max(vals)) if vals else (0.0, 1.0)
        lims.append((lo, hi if hi > lo else lo + 1.0))
    order = sorted(range(len(rows)), key=lambda i: bool(rows[i].get("feasible")))
    for i in order:
        r = rows[i]
        ys = []
        for a, (lo, hi) in zip(axes, lims, strict=True):
            v = _num(r.get(a))
            ys.append(float("nan") if v is None else (v - lo) / (hi - lo))
        ok = bool(r.get("feasible"))
        ax.plot(
            range(len(axes)), ys, color="#116329" if ok else "#b8b8b8",
            lw=1.1 if ok else 0.6, alpha=0.9 if ok else 0.6,
        )  # fmt: skip
    ax.set_xticks(range(len(axes)), [a.replace(".", ".\n", 1) for a in axes], fontsize=6.5)
    for k, (lo, hi) in enumerate(lims):
        ax.text(k, -0.06, f"{lo:.4g}", ha="center", va="top", fontsize=6)
        ax.text(k, 1.04, f"{hi:.4g}", ha="center", va="bottom", fontsize=6)
    ax.set_ylim(-0.15, 1.15)
    ax.set_yticks([])
    ax.set_title("parallel coordinates (green: feasible, grey: not)")
    return fig


def _figure(path_png: Path, title: str, caption: str, base: Path) -> str:
    data = base64.b64encode(path_png.read_bytes()).decode("ascii")
    svg = path_png.with_suffix(".svg").relative_to(base).as_posix()
    return (
        f"<figure><h3>{_e(title)}</h3><img class='figure' alt='{_e(title)}' "
        f"src='data:image/png;base64,{data}'><figcaption>{_e(caption)} "
        f"<a href='{_e(svg)}'>SVG</a></figcaption></figure>"
    )


def _fmt(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def write_report(
    out: Path, spec: SweepSpec, columns: list[str], rows: list[dict[str, Any]]
) -> list[Path]:
    """Write ``out/report.html`` and ``out/plots/*.svg|png``; return the paths."""
    import matplotlib as mpl

    from ..plot._style import RC, save_figure
    from ..report.html import CSS

    written: list[Path] = []
    figs: list[str] = []
    qs = _quantities(columns, rows)
    with mpl.rc_context(RC):
        plots = out / "plots"
        for key in spec.keys:
            if not any(_num(r.get(key)) is not None for r in rows):
                continue
            stem = "response-" + re.sub(r"[^A-Za-z0-9]+", "-", key).strip("-")
            fig = _response(key, qs, rows)
            paths = save_figure(fig, plots / stem)
            written += paths
            figs.append(_figure(paths[1], f"Response to {key}", "Each panel: one figure.", out))
        numeric_grid = all(all(_num(r.get(k)) is not None for r in rows) for k in spec.grid_keys)
        if len(spec.grid_keys) == 2 and not spec.sample_keys and numeric_grid and rows:
            paths = save_figure(_heatmap(spec, rows), plots / "heatmap")
            written += paths
            figs.append(_figure(paths[1], "Heat map of the grid", "x: not feasible.", out))
        if len(spec.keys) >= 3 and rows:
            paths = save_figure(_parallel(spec, rows), plots / "parallel")
            written += paths
            figs.append(_figure(paths[1], "Parallel coordinates", "Scaled per axis.", out))
    ok = sum(r["status"] == "ok" for r in rows)
    feas = sum(bool(r.get("feasible")) for r in rows)
    show = [*spec.keys, "status", "feasible", *[c for c in HEADLINE if c in columns]]
    ranked = sorted(
        rows,
        key=lambda r: (not r.get("feasible"), -(_num(r.get("meshing_zone_deg.spatial")) or 0.0)),
    )
    head = "".join(f"<th>{_e(c)}</th>" for c in show)
    body = "".join(
        "<tr>" + "".join(f"<td>{_e(_fmt(r.get(c)))}</td>" for c in show) + "</tr>"
        for r in ranked[:_MAX_TABLE_ROWS]
    )
    errors = [r for r in rows if r["status"] != "ok"]
    err_html = "".join(
        f"<li><code>{_e(r['design_hash'][:12])}</code> {_e(r['status'])}: {_e(r['error'])}</li>"
        for r in errors[:50]
    )
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>strainwave sweep: {_e(spec.base_label)}</title>",
        f"<style>{CSS}</style></head><body><main>",
        f"<h1>Sweep of {_e(spec.base_label)}</h1>",
        f"<p class='summary'><span>{len(rows)} designs</span><span class='status pass'>{ok} ok"
        f"</span><span class='status error'>{len(rows) - ok} failed</span>"
        f"<span class='status pass'>{feas} feasible</span></p>",
        "<p>Feasible: designed, no interference in any section on either flank, no coded "
        "check in error. All columns: <code>results.csv</code> / "
        "<code>results.parquet</code>.</p>",
        "<h2>Designs</h2>",
        f"<p>Feasible first, widest spatial meshing zone first"
        f"{f' (first {_MAX_TABLE_ROWS})' if len(rows) > _MAX_TABLE_ROWS else ''}.</p>",
        f"<div class='scroll'><table><thead><tr>{head}</tr></thead><tbody>{body}</tbody>"
        "</table></div>",
    ]
    if errors:
        parts += ["<h2>Failed designs</h2>", f"<ul>{err_html}</ul>"]
    parts += ["<h2>Figures</h2>", *figs, "<h2>SPEC</h2>", f"<pre>{_e(spec.text)}</pre>"]
    parts += ["</main></body></html>"]
    path = out / "report.html"
    path.write_text("\n".join(parts) + "\n", encoding="utf-8")
    return [*written, path]
