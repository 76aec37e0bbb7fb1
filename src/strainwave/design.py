"""The design pipeline: DesignParams -> DesignResult (pure numerics, no I/O).

For every transverse section: the deformed neutral curve (shape x coning), the envelope of both
FS flanks, the CS profile (fitted involute or the conjugate itself), then the backlash of both
flanks over the half-wave for the spatial profile and for the planar one (the reference
section's profile used everywhere), meshing intervals, engaged tooth pairs and the radial
clearance checks (docs/method.md).  Each step is a function in the room its name says;
:func:`design` only sequences them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from .analysis.backlash import backlash_curves, engaged_pairs
from .analysis.budget import check_budget
from .analysis.invariants import check_invariants
from .analysis.meshing import (
    flank_analysis,
    meshing_mask,
    meshing_measure,
    pairs_stats,
    require_blank_outside_roots,
    require_working,
)
from .conjugate.cs_profile import conjugate_section, involute_cs_profile
from .conjugate.envelope import EnvelopeResult, solve_envelopes
from .conventions import FloatArray
from .errors import DesignError
from .fitting.involute_fit import FlankFit, fit_involute_flank
from .geometry.flanks import fs_flanks
from .kinematics.coning import section_displacements
from .kinematics.measured import measured_w0
from .kinematics.neutral_curve import NeutralCurve
from .kinematics.section import neutral_curve_report, section_curve
from .params import DesignParams, WaveGeneratorShape
from .results import DesignResult, FlankAnalysis, PlanarResult, SectionResult
from .tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = [
    "FlankAnalysis",
    "SectionResult",
    "PlanarResult",
    "DesignResult",
    "design",
    "section_curve",
    "fs_flanks",
    "meshing_mask",
]

Progress = Callable[[int, int, str], None]


def design(
    params: DesignParams,
    *,
    progress: Progress | None = None,
    tolerances: Tolerances = DEFAULT_TOLERANCES,
    memory_limit_gb: float | None = None,
) -> DesignResult:
    """Compute the spatial CS design of ``params``.

    Raises
    ------
    DesignError
        If a section has no conjugate contact, or the teeth cannot disengage / clear radially,
        or a result violates a physics invariant (:mod:`strainwave.analysis.invariants`).
    InputError
        Before any work, if the estimated peak memory (:mod:`strainwave.analysis.budget`)
        exceeds ``memory_limit_gb`` (default: ``STRAINWAVE_MEMORY_LIMIT_GB``, else 2 GB).
    """
    check_budget(params, memory_limit_gb, tolerances)  # InputError before any work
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
            data = conjugate_section(params, curve, full, env, phi)
        partial.append(data)
    ref_cup = cup.reference_index
    if geom.is_involute:
        for data in partial:
            data["profile"] = involute_cs_profile(params, data, partial[ref_cup]["x2"])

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
            flanks[side] = flank_analysis(side, j[0], phi, thr)
            pflanks[side] = flank_analysis(side, j[1], phi, thr)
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
        require_working(k + 1, w0s[k], rc, conj)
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
                engaged_pairs=pairs_stats(c_sp),
            )
        )
        any_sp = np.maximum(any_sp, c_sp)
    require_blank_outside_roots(
        cup.circular_spline_outer_radius, [s.profile.root_radius for s in sections]
    )
    zone = {
        "spatial": meshing_measure(masks["spatial"][1], step),
        "planar": meshing_measure(masks["planar"][1], step),
    }
    zone_l = {
        "spatial": meshing_measure(masks["spatial"][-1], step),
        "planar": meshing_measure(masks["planar"][-1], step),
    }
    if progress:
        progress(total_steps, total_steps, "done")
    result = DesignResult(
        params=params,
        geometry=geom,
        phi=phi,
        sections=sections,
        planar=planar,
        meshing_zone=zone,
        meshing_zone_left=zone_l,
        engaged_pairs_spatial=pairs_stats(np.max(pairs_sp_all, axis=0)),
        engaged_pairs_planar=pairs_stats(np.max(pairs_pl_all, axis=0)),
        curves=curves,
    )
    check_invariants(result)  # DesignError naming the section and the quantity
    return result
