"""The design pipeline: DesignParams -> DesignResult (pure numerics, no I/O).

For every transverse section: the deformed neutral curve (shape x coning), the envelope of both
FS flanks, the per-flank involute fit (theta2, space width, x2), the CS tip and root radii, the
conjugate interval, the backlash of both flanks over the half-wave for the spatial profile and
for the planar one (the reference section's profile used everywhere), meshing intervals,
engaged tooth pairs and the radial clearance checks (THEORY section 4).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .analysis.backlash import (
    CircularSplineProfile,
    CSProfile,
    backlash_curves,
    engaged_pairs,
    intervals_where,
)
from .analysis.conjugate_profile import ConjugateProfile, swept_flank
from .conjugate.envelope import EnvelopeResult, solve_envelopes
from .conventions import FloatArray
from .errors import DesignError
from .fitting.involute_fit import FlankFit, fit_involute_flank
from .geometry.dcta import DctaFlank
from .geometry.involute import InvoluteFlank
from .kinematics.cams import EllipticalCamCurve, TwoDiscShape
from .kinematics.coning import section_displacements
from .kinematics.measured import measured_shape, measured_w0
from .kinematics.motion import tooth_to_cs, tooth_to_cs_pairwise, wg_angle
from .kinematics.neutral_curve import ExactCurve, FirstOrderCurve, NeutralCurve
from .kinematics.shapes import ShapeFunction, make_shape
from .params import DesignParams, GearGeometry, Kinematics, WaveGeneratorShape
from .tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = [
    "FlankAnalysis",
    "SectionResult",
    "PlanarResult",
    "DesignResult",
    "design",
    "section_curve",
    "fs_flanks",
]

Progress = Callable[[int, int, str], None]


@dataclass(frozen=True)
class FlankAnalysis:
    """Backlash of one flank side in one section.

    backlash : (n,) mm over ``DesignResult.phi``; +inf where disengaged.
    mesh_intervals : list of (lo, hi) rad where |j| <= threshold.
    interference_intervals : list of (lo, hi) rad where j < -threshold.
    min_backlash : mm, the minimum over the engaged positions.
    """

    side: int
    backlash: FloatArray = field(repr=False)
    mesh_intervals: list[tuple[float, float]]
    interference_intervals: list[tuple[float, float]]
    min_backlash: float
    min_backlash_phi: float

    @property
    def mesh_interval(self) -> tuple[float, float] | None:
        """The longest meshing run (rad), or None."""
        if not self.mesh_intervals:
            return None
        return max(self.mesh_intervals, key=lambda iv: iv[1] - iv[0])


@dataclass(frozen=True)
class SectionResult:
    """Everything computed in one transverse section (mm, rad)."""

    index: int
    axial_position: float
    w0: float
    envelope: dict[int, EnvelopeResult] = field(repr=False)
    fit: dict[int, FlankFit] = field(repr=False)
    profile: CSProfile
    space_width: float
    x2: float
    conjugate_interval: dict[int, tuple[float, float] | None]
    flanks: dict[int, FlankAnalysis] = field(repr=False)
    planar_flanks: dict[int, FlankAnalysis] = field(repr=False)
    radial_clearance: dict[str, float]
    engaged_pairs: dict[str, float]
    neutral_curve: dict[str, Any] = field(default_factory=dict)

    @property
    def theta2(self) -> float:
        return self.profile.theta2_right

    @property
    def fit_max_deviation(self) -> float:
        return max(f.max_deviation for f in self.fit.values())


@dataclass(frozen=True)
class PlanarResult:
    """The planar comparison: one CS profile (that of ``reference_section``) everywhere."""

    reference_section: int
    profile: CSProfile
    space_width: float
    x2: float


@dataclass(frozen=True)
class DesignResult:
    """The full spatial design and its planar comparison."""

    params: DesignParams
    geometry: GearGeometry
    phi: FloatArray = field(repr=False)
    sections: list[SectionResult]
    planar: PlanarResult
    meshing_zone: dict[str, float]
    meshing_zone_left: dict[str, float]
    engaged_pairs_spatial: dict[str, float]
    engaged_pairs_planar: dict[str, float]
    curves: list[NeutralCurve] = field(repr=False)

    def section(self, index: int) -> SectionResult:
        """Section by its 1-based index."""
        return self.sections[index - 1]


def fs_flanks(geom: GearGeometry, r_lo: float) -> dict[int, Any]:
    """Right (+1) and left (-1) FS flanks (involute or DCTA) from radius ``r_lo`` to the tip."""
    if geom.dcta is not None:
        full = _dcta_flank(geom)
        right_d = full.restricted(r_lo) if r_lo > geom.rf1 else full
        return {1: right_d, -1: right_d.mirrored()}
    right = InvoluteFlank.between_radii(
        geom.rb1, geom.theta1, geom.pressure_angle, geom.neutral_radius, r_lo, geom.ra1, 1
    )
    return {1: right, -1: right.mirrored()}


@functools.lru_cache(maxsize=32)
def _dcta_flank(geom: GearGeometry) -> DctaFlank:
    return DctaFlank.build(
        module=geom.module,
        pitch_radius=geom.r1,
        profile_shift=geom.x1,
        neutral_radius=geom.neutral_radius,
        root_radius=geom.rf1,
        tip_radius=geom.ra1,
        z1=geom.z1,
        dcta=geom.dcta,
    )


def section_curve(
    params: DesignParams,
    w0: float,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
    position: float | None = None,
) -> NeutralCurve:
    """The deformed neutral curve of a section with major-axis displacement ``w0``.

    ``position`` (mm from the diaphragm) is needed only for measured wave-generator data.
    """
    geom = params.gear.geometry
    wg = params.wave_generator
    shape: ShapeFunction
    if wg.shape is WaveGeneratorShape.ELLIPTICAL_CAM:
        delta = wg.bearing_thickness + (geom.rf1 - geom.neutral_radius)
        return EllipticalCamCurve(
            geom.neutral_radius, w0, delta, tolerances.exact_kinematics_samples
        )
    if wg.shape is WaveGeneratorShape.TWO_DISC:
        shape = TwoDiscShape(w0, geom.neutral_radius, wg.wrap_angle)
    elif wg.shape is WaveGeneratorShape.MEASURED:
        shape = measured_shape(wg, geom.wave_count, position)
    else:
        shape = make_shape(wg, geom.wave_count)
    if params.analysis.kinematics is Kinematics.EXACT:
        return ExactCurve(
            shape,
            w0,
            geom.neutral_radius,
            tolerances.exact_kinematics_samples,
            tolerances.newton_polish_steps,
        )
    return FirstOrderCurve(shape, w0, geom.neutral_radius)


def _cs_profile(params: DesignParams, data: dict, x2_ref: float) -> CircularSplineProfile:
    geom, gp = params.gear.geometry, params.gear
    x2 = data["x2"]
    shift = (x2 - x2_ref) * geom.module if gp.circular_spline_radii_follow_shift else 0.0
    ra2 = (
        gp.circular_spline_tip_radius + shift
        if gp.circular_spline_tip_radius is not None
        else geom.cs_tip_radius(x2)
    )
    rf2 = (
        gp.circular_spline_root_radius + shift
        if gp.circular_spline_root_radius is not None
        else geom.cs_root_radius(x2)
    )
    return CircularSplineProfile(
        data["fit"][1].theta2, data["fit"][-1].theta2, ra2, rf2, geom.rb2, geom.pressure_angle
    )


def _conjugate_section(
    params: DesignParams,
    curve: NeutralCurve,
    full: dict[int, Any],
    env: dict[int, EnvelopeResult],
    phi: FloatArray,
) -> dict[str, Any]:
    """CS space = the conjugate itself (swept boundary of each FS flank), for non-involute teeth."""
    geom, gp = params.gear.geometry, params.gear
    wmin, wmax = curve.radial_displacement_range()
    clear = geom.dedendum_clearance_coefficient * geom.module
    ra2 = gp.circular_spline_tip_radius or geom.rf1 + wmax + clear
    rf2 = gp.circular_spline_root_radius or geom.ra1 + wmax + clear
    frame = curve.frame(phi)
    tip = tooth_to_cs(
        frame, wg_angle(phi, geom.z1, geom.z2), full[1].points(np.array([full[1].t_max]))
    )
    tip_r = np.hypot(tip[:, 0, 0], tip[:, 0, 1])
    live = phi[tip_r > ra2]
    if live.size < 3:
        raise DesignError("no conjugate contact: the FS tip never reaches the CS tip circle")
    # radii: cosine-spaced, plus a geometric grading towards the highest radius the FS tip
    # reaches, where the swept boundary turns with a vertical tangent (eta ~ sqrt(R_top - R))
    i = int(np.argmax(tip_r))
    r_top = float(tip_r[i])
    if 0 < i < tip_r.size - 1:
        y0, y1, y2 = tip_r[i - 1], tip_r[i], tip_r[i + 1]
        den = y0 - 2 * y1 + y2
        if den < 0:
            r_top = float(y1 - (y2 - y0) ** 2 / (8 * den))
    s = 0.5 - 0.5 * np.cos(np.linspace(0.0, math.pi, 241))
    graded = r_top - 0.05 * 0.6 ** np.arange(40)
    radii = np.unique(np.concatenate([ra2 + (rf2 - ra2) * s, graded[graded > ra2], [r_top]]))
    radii = radii[(radii >= ra2) & (radii <= rf2)]
    etas: dict[int, FloatArray] = {}
    fits: dict[int, FlankFit] = {}
    for side in (1, -1):
        eta, reached = swept_flank(curve, full[side], geom.z1, geom.z2, radii, live)
        if not reached.any():
            raise DesignError("no conjugate contact: the FS flank never reaches the CS flank")
        last = int(np.nonzero(reached)[0].max())
        eta[last + 1 :] = eta[last]  # radial continuation to the root circle
        first = int(np.nonzero(reached)[0].min())
        eta[:first] = eta[first]
        etas[side] = eta
    prof = ConjugateProfile(radii, etas[1], etas[-1], ra2, rf2, geom.r2, geom.pressure_angle)
    # where the envelope lies on the swept boundary it *is* the CS flank: use its (dense, exact)
    # points as the nodes there, and the swept boundary elsewhere
    coarse = {
        s: _on_boundary(curve, full[s], env[s], prof, geom, tol=2e-5, outside_tol=1e-3)
        for s in (1, -1)
    }
    nodes_r, nodes_e = {}, {}
    for side in (1, -1):
        e = coarse[side]
        er, ea = e.radius, e.angle * side
        inside = (er > ra2) & (er < rf2)
        er, ea = er[inside], ea[inside]
        if er.size >= 4:
            # keep the swept-grid nodes that are not surrounded by envelope nodes (the contact
            # may cover several separate radius ranges)
            srt = np.sort(er)
            pos = np.clip(np.searchsorted(srt, radii), 1, srt.size - 1)
            near = np.minimum(np.abs(radii - srt[pos - 1]), np.abs(radii - srt[pos]))
            out = near > 3e-3
            out[0] = out[-1] = True  # always keep the tip and root circles
            # where an envelope range ends, the boundary turns into the path of the FS corner
            # with a kink: grade extra swept nodes towards each end so that no interpolant cuts
            # the corner (error ~ slope jump x spacing)
            gaps = np.nonzero(np.diff(srt) > 3e-3)[0]
            edges = np.concatenate([[srt[0]], srt[gaps], srt[gaps + 1], [srt[-1]]])
            grade = 0.02 * 0.5 ** np.arange(16)
            extra = np.concatenate([edges[:, None] - grade, edges[:, None] + grade]).ravel()
            pos = np.clip(np.searchsorted(srt, extra), 1, srt.size - 1)
            gap_e = np.minimum(np.abs(extra - srt[pos - 1]), np.abs(extra - srt[pos]))
            extra = extra[(gap_e > 1e-6) & (extra > ra2) & (extra < rf2)]
            inside_env = np.zeros(extra.size, dtype=bool)
            for a_, b_ in zip(
                np.concatenate([[srt[0]], srt[gaps + 1]]),
                np.concatenate([srt[gaps], [srt[-1]]]),
                strict=True,
            ):
                inside_env |= (extra > a_) & (extra < b_)
            extra = np.unique(extra[~inside_env])
            ex_eta, ex_ok = swept_flank(curve, full[side], geom.z1, geom.z2, extra, live)
            rr = np.concatenate([radii[out], er, extra[ex_ok]])
            ee = np.concatenate([etas[side][out], ea, ex_eta[ex_ok]])
            order = np.argsort(rr)
            rr, ee = rr[order], ee[order]
            keep = np.concatenate([[True], np.diff(rr) > 1e-9])
            nodes_r[side], nodes_e[side] = rr[keep], ee[keep]
        else:
            nodes_r[side], nodes_e[side] = radii, etas[side]
    common = np.unique(np.concatenate([nodes_r[1], nodes_r[-1]]))
    prof = ConjugateProfile(
        common,
        _pchip(nodes_r[1], nodes_e[1], common),
        _pchip(nodes_r[-1], nodes_e[-1], common),
        ra2,
        rf2,
        geom.r2,
        geom.pressure_angle,
    )
    env = {side: _on_boundary(curve, full[side], env[side], prof, geom) for side in (1, -1)}
    for side in (1, -1):
        e = env[side]
        band = (e.radius >= ra2) & (e.radius <= rf2)
        dev = (prof.half_angle(e.radius[band], side) - e.angle[band] * side) * e.radius[band]
        if dev.size == 0:
            dev = np.zeros(1)
        fits[side] = FlankFit(
            prof.theta2(side),
            e.radius[band],
            dev,
            float(np.max(np.abs(dev))),
            float(np.sqrt(np.mean(dev * dev))),
            float(e.radius[band][np.argmin(np.abs(dev))]) if band.any() else math.nan,
        )
    e2 = geom.r2 * (prof.theta2(1) + prof.theta2(-1))
    return {"env": env, "fit": fits, "e2": e2, "x2": geom.x2_from_space_width(e2), "profile": prof}


def _pchip(x: FloatArray, y: FloatArray, at: FloatArray) -> FloatArray:
    from scipy.interpolate import PchipInterpolator

    return np.asarray(PchipInterpolator(x, y, extrapolate=True)(at))


def _on_boundary(
    curve: NeutralCurve,
    flank: Any,
    env: EnvelopeResult,
    prof: ConjugateProfile,
    geom: GearGeometry,
    tol: float = 1e-5,
    outside_tol: float | None = None,
) -> EnvelopeResult:
    """Re-select the envelope roots: per flank parameter, the root lying on the swept boundary
    (the CS flank); parameters whose roots all lie inside the swept region are dropped (that
    part of the FS flank never touches the CS).  Tolerance 1e-5 mm (0.01 um)."""
    roots = env.all_roots
    t, phi = roots[:, 0], roots[:, 1]
    fr = curve.frame(phi)
    x = tooth_to_cs_pairwise(fr, wg_angle(phi, geom.z1, geom.z2), flank.points(t))
    r = np.hypot(x[:, 0], x[:, 1])
    zeta = np.arctan2(x[:, 0], x[:, 1]) * flank.side
    inside = (r >= prof.tip_radius) & (r <= prof.root_radius)
    gap = np.where(inside, (prof.half_angle(r, flank.side) - zeta) * r, np.inf)
    keep = (gap <= tol) & (gap >= -(tol if outside_tol is None else outside_tol))
    order = np.lexsort((np.abs(gap), t))
    first = np.ones(order.size, dtype=bool)
    first[1:] = t[order][1:] != t[order][:-1]
    pick = order[first & keep[order]]
    return EnvelopeResult(
        t=t[pick],
        phi=phi[pick],
        points=x[pick],
        residual=env.residual,
        iterations=env.iterations,
        all_roots=roots,
        success=env.success and pick.size > 0,
        message=env.message if pick.size else "no envelope point on the swept boundary",
    )


def _flank_analysis(side: int, j: FloatArray, phi: FloatArray, thr: float) -> FlankAnalysis:
    engaged = np.isfinite(j)
    if engaged.any():
        jj = np.where(engaged, j, np.inf)
        i = int(np.argmin(jj))
        jmin, jphi = float(jj[i]), float(phi[i])
    else:
        jmin, jphi = math.inf, math.nan
    return FlankAnalysis(
        side,
        j,
        intervals_where(meshing_mask(j, thr), phi),
        intervals_where(j < -thr, phi),
        jmin,
        jphi,
    )


def meshing_mask(j: FloatArray, thr: float) -> np.ndarray:
    """Positions of conjugate meshing: ``|j| <= thr`` in runs that do not border on
    interference (``j < -thr``).  A near-zero run at the edge of an interference run is the
    entry into or exit from interference, and is reported as part of it, not as meshing."""
    near = np.abs(j) <= thr
    bad = j < -thr
    if not bad.any():
        return near
    d = np.diff(np.concatenate([[0], near.astype(np.int8), [0]]))
    starts, ends = np.nonzero(d == 1)[0], np.nonzero(d == -1)[0]
    out = near.copy()
    for a, b in zip(starts, ends, strict=True):
        if (a > 0 and bad[a - 1]) or (b < j.size and bad[b]):
            out[a:b] = False
    return out


def neutral_curve_report(
    curve: NeutralCurve, wmin: float, wmax: float, waves: int
) -> dict[str, Any]:
    """What a wave-generator model reports of a section (mm, rad): the extreme radial
    displacements, the inextensibility error (relative length excess of the deformed neutral
    line over 2 pi r_m) and the tooth-axis rotation mu(phi) = nu - psi on a 5 deg grid."""
    phi = np.radians(np.arange(-180.0 / waves, 180.0 / waves + 1e-9, 5.0))
    fr = curve.frame(phi)
    mu = fr.normal_angle - fr.polar_angle
    dense = curve.frame(np.linspace(-math.pi / waves, math.pi / waves, 3601))
    mu_d = dense.normal_angle - dense.polar_angle
    return {
        "max_displacement": wmax,
        "min_displacement": wmin,
        "inextensibility_error": curve.length_error(),
        "mu_max": float(np.max(np.abs(mu_d))),
        "mu_phi": phi,
        "mu": mu,
    }


def _require_working(
    index: int, w0: float, rc: dict[str, float], conj: dict[int, tuple[float, float] | None]
) -> None:
    """Raise DesignError for a section that cannot work."""
    what = {
        "tip_to_tip_minor_mm": "the FS tip does not clear the CS tip on the minor axis (the teeth "
        "cannot disengage: interference all round); increase "
        "wave_generator.deformation_coefficient or the CS tip radius",
        "tip_to_root_major_mm": "the FS tip hits the CS root on the major axis; reduce the "
        "deformation or increase the CS root radius",
        "root_to_tip_major_mm": "the CS tip hits the FS root on the major axis; reduce the "
        "deformation or increase the CS tip radius",
    }
    for key, msg in what.items():
        if rc[key] <= 0:
            raise DesignError(
                f"section {index} (w0 = {w0:.4f} mm): radial clearance {key[:-3]} "
                f"= {rc[key] * 1e3:.1f} um <= 0: {msg}"
            )
    if conj[1] is None or conj[-1] is None:
        raise DesignError(
            f"section {index} (w0 = {w0:.4f} mm): no conjugate contact on the active "
            "CS flank (the envelope never reaches between the CS tip and root "
            "circles); increase wave_generator.deformation_coefficient"
        )


def _measure(masks: list[np.ndarray], step: float) -> float:
    union = np.zeros_like(masks[0], dtype=bool)
    for m in masks:
        union |= m
    return float(union.sum() * step)


def _pairs_stats(counts: np.ndarray) -> dict[str, float]:
    return {"min": int(counts.min()), "max": int(counts.max()), "mean": float(counts.mean())}


def design(
    params: DesignParams,
    *,
    progress: Progress | None = None,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> DesignResult:
    """Compute the spatial CS design of ``params``.

    Raises
    ------
    DesignError
        If a section has no conjugate contact, or the teeth cannot disengage / clear radially.
    """
    geom = params.gear.geometry
    an, cup = params.analysis, params.cup
    waves = geom.wave_count
    w0_ref = params.wave_generator.deformation_coefficient * geom.module
    positions = cup.axial_positions()
    if params.wave_generator.shape is WaveGeneratorShape.MEASURED:
        w0s = [measured_w0(params.wave_generator, geom.wave_count, p) for p in positions]
    else:
        w0s = section_displacements(cup, w0_ref)
    half = math.pi / waves
    n_phi = int(round(2 * half / an.backlash_step))
    phi: FloatArray = np.asarray(-half + np.arange(n_phi) * (2 * half / n_phi), dtype=np.float64)
    step = 2 * half / n_phi
    active = fs_flanks(geom, geom.form_radius)
    full = fs_flanks(geom, max(geom.rf1, geom.rb1 * (1 + 1e-12)))
    # the conjugate CS of a non-involute tooth is built on a 10x denser envelope
    t_active = active[1].samples(an.flank_samples * (1 if geom.is_involute else 10))
    # a DCTA flank changes curvature at its joints: sample it 4x denser for the backlash
    n_backlash = an.flank_samples if geom.is_involute else 4 * an.flank_samples
    n = len(w0s)
    total_steps = 2 * n

    curves: list[NeutralCurve] = []
    partial: list[dict[str, Any]] = []
    for k, w0 in enumerate(w0s):
        if progress:
            progress(k, total_steps, f"section {k + 1}: envelope and fit")
        curve = section_curve(params, w0, tolerances, positions[k])
        curves.append(curve)
        env: dict[int, EnvelopeResult] = {}
        fits: dict[int, FlankFit] = {}
        try:
            envs = solve_envelopes(
                curve,
                [active[1], active[-1]],
                t_active,
                geom.z1,
                geom.z2,
                binding_base_radius=geom.rb2,
                waves=waves,
                tolerances=tolerances,
            )
        except DesignError as exc:
            raise DesignError(f"section {k + 1} (w0 = {w0:.4f} mm): {exc}") from None
        for side, e in zip((1, -1), envs, strict=True):
            env[side] = e
            if geom.is_involute:
                fits[side] = fit_involute_flank(
                    e.radius, e.angle * side, geom.pressure_angle, geom.rb2, an.fit_method
                )
        data: dict[str, Any]
        if geom.is_involute:
            e2 = geom.r2 * (fits[1].theta2 + fits[-1].theta2)
            data = {"env": env, "fit": fits, "e2": e2, "x2": geom.x2_from_space_width(e2)}
        else:
            data = _conjugate_section(params, curve, full, env, phi)
        partial.append(data)
    ref_cup = cup.reference_index
    if geom.is_involute:
        for data in partial:
            data["profile"] = _cs_profile(params, data, partial[ref_cup]["x2"])

    ref = (an.planar_reference_section or (cup.reference_index + 1)) - 1
    planar = PlanarResult(ref + 1, partial[ref]["profile"], partial[ref]["e2"], partial[ref]["x2"])
    thr = an.backlash_threshold
    offsets = np.arange(0.0, 2 * math.pi / geom.z1, step)
    sections: list[SectionResult] = []
    masks: dict[str, dict[int, list[np.ndarray]]] = {
        "spatial": {1: [], -1: []},
        "planar": {1: [], -1: []},
    }
    any_sp = np.zeros(offsets.size)
    pairs_sp_all: list[np.ndarray] = []
    pairs_pl_all: list[np.ndarray] = []
    for k, data in enumerate(partial):
        if progress:
            progress(n + k, total_steps, f"section {k + 1}: backlash")
        curve = curves[k]
        prof = data["profile"]
        flanks: dict[int, FlankAnalysis] = {}
        pflanks: dict[int, FlankAnalysis] = {}
        conj: dict[int, tuple[float, float] | None] = {}
        for side in (1, -1):
            j = backlash_curves(
                curve, full[side], phi, geom.z1, geom.z2, [prof, planar.profile], n_backlash
            )
            flanks[side] = _flank_analysis(side, j[0], phi, thr)
            pflanks[side] = _flank_analysis(side, j[1], phi, thr)
            masks["spatial"][side].append(meshing_mask(j[0], thr))
            masks["planar"][side].append(meshing_mask(j[1], thr))
            e = data["env"][side]
            band = (e.radius >= prof.tip_radius) & (e.radius <= prof.root_radius)
            conj[side] = (
                (float(e.phi[band].min()), float(e.phi[band].max())) if band.any() else None
            )
        mesh_sp = masks["spatial"][1][-1] | masks["spatial"][-1][-1]
        mesh_pl = masks["planar"][1][-1] | masks["planar"][-1][-1]
        c_sp = engaged_pairs(mesh_sp, phi, geom.z1, waves, offsets)
        c_pl = engaged_pairs(mesh_pl, phi, geom.z1, waves, offsets)
        pairs_sp_all.append(c_sp)
        pairs_pl_all.append(c_pl)
        wmin, wmax = curve.radial_displacement_range()
        rc = {
            "tip_to_root_major_mm": prof.root_radius - (geom.ra1 + wmax),
            "root_to_tip_major_mm": prof.tip_radius - (geom.rf1 + wmax),
            "tip_to_tip_minor_mm": prof.tip_radius - (geom.ra1 + wmin),
        }
        _require_working(k + 1, w0s[k], rc, conj)
        sections.append(
            SectionResult(
                neutral_curve=neutral_curve_report(curve, wmin, wmax, waves),
                index=k + 1,
                axial_position=positions[k],
                w0=w0s[k],
                envelope=data["env"],
                fit=data["fit"],
                profile=prof,
                space_width=data["e2"],
                x2=data["x2"],
                conjugate_interval=conj,
                flanks=flanks,
                planar_flanks=pflanks,
                radial_clearance=rc,
                engaged_pairs=_pairs_stats(c_sp),
            )
        )
        any_sp = np.maximum(any_sp, c_sp)
    zone = {
        "spatial": _measure(masks["spatial"][1], step),
        "planar": _measure(masks["planar"][1], step),
    }
    zone_l = {
        "spatial": _measure(masks["spatial"][-1], step),
        "planar": _measure(masks["planar"][-1], step),
    }
    if progress:
        progress(total_steps, total_steps, "done")
    return DesignResult(
        params=params,
        geometry=geom,
        phi=phi,
        sections=sections,
        planar=planar,
        meshing_zone=zone,
        meshing_zone_left=zone_l,
        engaged_pairs_spatial=_pairs_stats(np.max(pairs_sp_all, axis=0)),
        engaged_pairs_planar=_pairs_stats(np.max(pairs_pl_all, axis=0)),
        curves=curves,
    )
