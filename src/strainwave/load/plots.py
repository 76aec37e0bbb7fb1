"""Figures of a load rating (matplotlib, imported when called): force per tooth against the
material angle per section, the load along the face width, the wind-up curve, spatial vs
planar.  Each function takes the rating and returns a Figure; :func:`write_figures` saves
them as PNG files."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "force_per_tooth",
    "face_width_load",
    "wind_up_curve",
    "spatial_vs_planar",
    "write_figures",
]


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def force_per_tooth(rating: Any, case: int = -1, variant: str = "spatial") -> Any:
    """Drive-flank force of every tooth pair against phi, one line per section (phase 0)."""
    plt = _plt()
    v = getattr(rating, variant)
    c = v.cases[case]
    sol, p = c.solutions[0], c.pairs[0]
    fig, ax = plt.subplots(figsize=(7, 4))
    for k in sorted(set(p.section.tolist())):
        m = (p.section == k) & (p.side > 0) & np.isfinite(p.gap)
        o = np.argsort(p.phi[m])
        ax.plot(np.degrees(p.phi[m][o]), (sol.force[m] / p.width[m])[o], ".-", label=f"sec {k}")
    ax.set_xlim(-30, 60)
    ax.set_xlabel("material angle phi (deg)")
    ax.set_ylabel("line load (N/mm)")
    ax.set_title(f"{variant}: line load per tooth pair at {c.torque / 1e3:g} N*m")
    ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    return fig


def face_width_load(rating: Any, case: int = -1) -> Any:
    """Largest line load per section (along the face width), spatial and planar."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    for v in (rating.spatial, rating.planar):
        s = v.cases[case].summary["sections"]
        ax.plot(
            [x["index"] for x in s], [x["max_line_load_N_per_mm"] for x in s], "o-", label=v.name
        )
    ax.set_xlabel("section (1 = open end)")
    ax.set_ylabel("largest line load (N/mm)")
    ax.set_title(f"load along the face width at {rating.spatial.cases[case].torque / 1e3:g} N*m")
    ax.legend()
    fig.tight_layout()
    return fig


def wind_up_curve(rating: Any) -> Any:
    """Torque against wind-up (arcmin) with the fitted three-slope model."""
    from .stiffness import three_slope

    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    for v in (rating.spatial, rating.planar):
        st = v.stiffness
        ax.plot(np.degrees(v.curve_wind_up) * 60, v.curve_torque / 1e3, "o", label=v.name)
        t = np.linspace(0, v.curve_torque[-1], 100)
        th = three_slope(t, st["T1"], st["T2"], st["K1"], st["K2"], st["K3"])
        ax.plot(np.degrees(th) * 60, t / 1e3, "-", lw=1)
    ax.set_xlabel("wind-up (arcmin)")
    ax.set_ylabel("output torque (N*m)")
    ax.legend()
    fig.tight_layout()
    return fig


def spatial_vs_planar(rating: Any) -> Any:
    """Peak line load, loaded teeth and peak contact pressure per case, spatial vs planar."""
    plt = _plt()
    fig, axs = plt.subplots(1, 3, figsize=(11, 3.5))
    for v in (rating.spatial, rating.planar):
        t = [c.torque / 1e3 for c in v.cases]
        for ax, key in zip(
            axs, ("max_line_load_N_per_mm", "loaded_teeth", "max_contact_pressure_MPa"), strict=True
        ):
            ax.plot(t, [c.summary[key] for c in v.cases], "o-", label=v.name)
            ax.set_xlabel("torque (N*m)")
            ax.set_title(key, fontsize=9)
    axs[0].legend()
    fig.tight_layout()
    return fig


def write_figures(rating: Any, out: Path) -> list[str]:
    """Write the four figures as PNG files into ``out``; their names."""
    plt = _plt()
    names = []
    for name, fig in (
        ("load_force_per_tooth.png", force_per_tooth(rating)),
        ("load_face_width.png", face_width_load(rating)),
        ("load_wind_up.png", wind_up_curve(rating)),
        ("load_spatial_vs_planar.png", spatial_vs_planar(rating)),
    ):
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        names.append(name)
    return names
