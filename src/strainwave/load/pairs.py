"""The tooth pairs of a design at a mesh position: gaps, levers, compliances, contact data.

Built from what the engine already computed: the no-load backlash j(phi) of every section and
flank (``sections[k].flanks`` for the spatial design, ``planar_flanks`` for the planar one),
the envelope (contact radius against phi), the neutral curves (radial displacement) and the
CS profiles (lever = normal factor).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..conventions import FloatArray
from .compliance import DesignCompliance, fs_outline
from .sharing import Pairs

__all__ = ["PairModel", "pair_model"]


@dataclass(frozen=True)
class _Flank:
    section: int
    side: int
    gap: FloatArray  # over the phi grid, mm (+inf disengaged)
    env_phi: FloatArray
    env_radius: FloatArray
    profile: Any
    curve: Any
    width: float


@dataclass(frozen=True)
class PairModel:
    """Everything needed to build :class:`Pairs` at any mesh phase for one design variant."""

    phi0: float
    step: float
    waves: int
    z1: int
    flanks: list[_Flank]
    dc: DesignCompliance
    geometry: Any
    root_table: tuple[FloatArray, FloatArray]
    max_half_width: float

    @property
    def teeth_per_wave(self) -> int:
        """FS teeth in one wave period."""
        return self.z1 // self.waves

    def pairs(self, phase: float) -> Pairs:
        """The pairs of one wave with tooth 0 at material angle ``phase`` (rad)."""
        g = self.geometry
        nw = self.teeth_per_wave
        pitch = 2 * math.pi / self.z1
        period = 2 * math.pi / self.waves
        i = np.arange(nw)
        phi = np.mod(phase + i * pitch + period / 2, period) - period / 2
        cols: dict[str, list[np.ndarray]] = {
            k: []
            for k in (
                "gap",
                "side",
                "lever",
                "width",
                "c",
                "section",
                "tooth",
                "phi",
                "sin",
                "rho",
                "hfs",
                "hcs",
                "root",
            )
        }
        for f in self.flanks:
            gap = _interp_gap(f.gap, self.phi0, self.step, phi)
            r_cs = _contact_radius(f, phi, g)
            w = f.curve.frame(phi).radius - f.curve.neutral_radius
            r_fs = r_cs - w
            lever = np.asarray(f.profile.normal_factor(r_cs, f.side), dtype=float)
            sin_a = np.sqrt(np.clip(1.0 - (lever / r_cs) ** 2, 0.0, 1.0))
            cols["gap"].append(gap)
            cols["side"].append(np.full(nw, f.side))
            cols["lever"].append(lever)
            cols["width"].append(np.full(nw, f.width))
            cols["c"].append(self.dc.flexspline.at(r_fs) + self.dc.circular_spline.at(r_cs))
            cols["section"].append(np.full(nw, f.section))
            cols["tooth"].append(i)
            cols["phi"].append(phi)
            cols["sin"].append(sin_a)
            cols["rho"].append(_relative_radius(g, f.profile, r_fs, r_cs))
            cols["hfs"].append(self.dc.flexspline.half_thickness_at(r_fs))
            cols["hcs"].append(self.dc.circular_spline.half_thickness_at(r_cs))
            cols["root"].append(np.interp(r_fs, *self.root_table))
        cat = {k: np.concatenate(v) for k, v in cols.items()}
        return Pairs(
            gap=cat["gap"],
            side=cat["side"].astype(float),
            lever=cat["lever"],
            width=cat["width"],
            c_teeth=cat["c"],
            section=cat["section"].astype(int),
            tooth=cat["tooth"].astype(int),
            phi=cat["phi"],
            sin_alpha=cat["sin"],
            hertz_radius=cat["rho"],
            hertz_depth_fs=cat["hfs"],
            hertz_depth_cs=cat["hcs"],
            max_half_width=np.full(cat["gap"].shape, self.max_half_width),
            root_factor=cat["root"],
        )


def _interp_gap(j: FloatArray, phi0: float, step: float, phi: FloatArray) -> FloatArray:
    x = (phi - phi0) / step
    i0 = np.clip(np.floor(x).astype(int), 0, j.size - 2)
    w = x - i0
    a, b = j[i0], j[i0 + 1]
    ok = np.isfinite(a) & np.isfinite(b)
    return np.where(ok, a * (1 - w) + np.where(ok, b, 0.0) * w, np.inf)


def _contact_radius(f: _Flank, phi: FloatArray, g: Any) -> FloatArray:
    if f.env_phi.size >= 2:
        return np.interp(phi, f.env_phi, f.env_radius)
    return np.full(phi.shape, 0.5 * (f.profile.tip_radius + g.ra1))


def _relative_radius(g: Any, profile: Any, r_fs: FloatArray, r_cs: FloatArray) -> FloatArray:
    """Relative radius of curvature of the two flanks (convex FS in the concave CS), mm,
    capped at 1e4 mm (conformal contact; the width is then capped by the flank)."""
    if not g.is_involute or type(profile).__name__ != "CircularSplineProfile":
        return np.full(np.shape(r_fs), 1e4)
    rho1 = np.sqrt(np.maximum(r_fs**2 - g.rb1**2, 1e-12))
    rho2 = np.sqrt(np.maximum(r_cs**2 - profile.base_radius**2, 1e-12))
    k = np.abs(1.0 / rho1 - 1.0 / rho2)
    return np.minimum(1.0 / np.maximum(k, 1e-12), 1e4)


def root_stress_table(g: Any, fillet_radius: float) -> tuple[FloatArray, FloatArray]:
    """FS tooth-root stress per unit line load (MPa per N/mm = 1/mm) against the load radius.

    Lewis bending at the root chord with the ISO 6336-3 stress-correction factor::

        sigma_F = F' * 6 h_F cos(alpha_F) / s_F^2 * Y_S,
        Y_S = (1.2 + 0.13 L) q_s^(1 / (1.21 + 2.3 / L)),  L = s_F / h_F,  q_s = s_F / (2 rho_F)

    h_F: height of the load point above the root circle; alpha_F: angle of the load to the
    tooth's transverse direction; s_F: the root chord; rho_F: the root fillet radius.
    """
    r, half = fs_outline(g)
    s_f = 2 * g.rf1 * math.sin(float(half[0]))
    y = r * np.cos(half) - g.rf1
    if g.is_involute:
        alpha_f = np.arccos(np.clip(g.rb1 / r, -1, 1)) - half
    else:
        alpha_f = np.full(r.shape, g.pressure_angle)
    h = np.maximum(y, 1e-6)
    L = s_f / h
    q_s = s_f / (2 * fillet_radius)
    y_s = (1.2 + 0.13 * L) * q_s ** (1.0 / (1.21 + 2.3 / L))
    return r, 6 * h * np.cos(alpha_f) / s_f**2 * y_s


def pair_model(
    result: Any,
    dc: DesignCompliance,
    widths: tuple[float, ...],
    planar: bool,
    fillet_radius: float,
) -> PairModel:
    """The pair model of the spatial (``planar=False``) or planar design of ``result``."""
    g = result.geometry
    phi = result.phi
    flanks: list[_Flank] = []
    for k, s in enumerate(result.sections):
        for side in (1, -1):
            fa = (s.planar_flanks if planar else s.flanks)[side]
            prof = result.planar.profile if planar else s.profile
            env = s.envelope.get(side) if s.envelope else None
            if env is not None and env.phi.size >= 2:
                o = np.argsort(env.phi)
                ep, er = np.asarray(env.phi)[o], np.asarray(env.radius)[o]
            else:
                ep = er = np.zeros(0)
            flanks.append(
                _Flank(
                    s.index,
                    side,
                    np.asarray(fa.backlash, dtype=float),
                    ep,
                    er,
                    prof,
                    result.curves[k],
                    widths[k],
                )
            )
    r, half = fs_outline(g)
    pts = np.stack([r * np.sin(half), r * np.cos(half)], axis=1)
    active = r >= g.form_radius
    seg = np.diff(pts[active], axis=0)
    flank_len = float(np.sum(np.hypot(seg[:, 0], seg[:, 1])))
    return PairModel(
        phi0=float(phi[0]),
        step=float(phi[1] - phi[0]),
        waves=g.wave_count,
        z1=g.z1,
        flanks=flanks,
        dc=dc,
        geometry=g,
        root_table=root_stress_table(g, fillet_radius),
        max_half_width=flank_len / 2,
    )
