"""The design pipeline: DesignParams -> DesignResult (pure numerics, no I/O).

For every transverse section: the deformed neutral curve (shape x coning), the envelope of both
FS flanks, the CS profile (fitted involute or the conjugate itself), then the backlash of both
flanks over the half-wave for the spatial profile and for the planar one (the reference
section's profile used everywhere), meshing intervals, engaged tooth pairs and the radial
clearance checks (docs/method.md).  Each step is a function in the room its name says;
:func:`design` only sequences them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from .analysis.backlash import pitch_offsets
from .analysis.budget import check_budget
from .analysis.invariants import check_invariants
from .analysis.meshing import (
    meshing_mask,
    pairs_stats,
    require_blank_outside_roots,
    require_working,
)
from .analysis.section import SectionMeshing, analyse_section, meshing_zones, radial_clearance
from .analysis.variants import chosen_sections, compensation_variants
from .conjugate.compensation import flexspline_shift_sections
from .conjugate.s_tooth_ideal import rack_ideal_report
from .conjugate.section import (
    attach_involute_profiles,
    flank_sampling,
    kinematics_spreads,
    section_conjugate,
    section_envelopes,
)
from .enums import Compensation
from .geometry.flanks import fs_flanks
from .kinematics.section import (
    neutral_curve_report,
    section_curve,
    section_deformations,
    wg_angle_grid,
)
from .params import DesignParams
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
    extras: bool = True,
    variants: bool | None = None,
) -> DesignResult:
    """Compute the spatial CS design of ``params``.

    ``extras=False`` (the web app's quick views) skips the kinematics spread of each section
    (``SectionResult.kinematics_spread`` stays empty) and the FS-shift compensation variant
    unless it is the chosen compensation; everything else is the same, bit for bit.
    ``variants`` (default: ``extras``) asks for the FS-shift variant on its own (a sweep that
    collects no ``variants.*`` field keeps the spread and its check but skips the variant).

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
    geom, an = params.gear.geometry, params.analysis
    positions, w0s = section_deformations(params)
    phi, step = wg_angle_grid(geom.wave_count, an.backlash_step)
    sampling = flank_sampling(params)
    n = len(w0s)

    # 1. per section: the deformed neutral curve, the envelope and the CS flank
    if progress:
        progress(0, 2 * n, "neutral curves and envelopes")
    curves = [section_curve(params, w0, tolerances, positions[k]) for k, w0 in enumerate(w0s)]
    labels = [f"section {k + 1} (w0 = {w0:.4f} mm)" for k, w0 in enumerate(w0s)]
    envs = section_envelopes(curves, sampling, geom, tolerances, labels)  # one solve for all
    partial: list[dict[str, Any]] = []
    for k in range(n):
        if progress:
            progress(k, 2 * n, f"section {k + 1}: envelope and fit")
        args = (params, curves[k], sampling, phi, tolerances, labels[k], envs[k])
        partial.append(section_conjugate(*args))
    attach_involute_profiles(params, partial)
    ref = (an.planar_reference_section or (params.cup.reference_index + 1)) - 1
    planar = PlanarResult(ref + 1, partial[ref]["profile"], partial[ref]["e2"], partial[ref]["x2"])
    # the FS-side compensation: the FS profile shift per section that meets the planar CS
    shift = None
    want_variant = extras if variants is None else variants
    needs_shift = want_variant or params.cup.compensation is Compensation.FLEXSPLINE_SHIFT
    if geom.is_involute and needs_shift:
        names = [f"section {k + 1}" for k in range(n)]
        shift = flexspline_shift_sections(
            params, curves, planar.profile, tolerances, names, partial
        )

    # 2. per section: backlash maps against the spatial and the planar CS, and the checks
    offsets = pitch_offsets(geom.z1, step)
    meshing: list[SectionMeshing] = []
    shift_meshing: list[SectionMeshing] = []
    sections: list[SectionResult] = []
    for k, data in enumerate(partial):
        if progress:
            progress(n + k, 2 * n, f"section {k + 1}: backlash")
        prof = data["profile"]
        grid = (geom, phi, offsets, sampling.n_backlash, an.backlash_threshold)
        m = analyse_section(curves[k], sampling.full, data["env"], prof, planar.profile, *grid)
        if shift is not None:  # the FS-shift variant: its own FS flanks against the planar CS
            fs = shift[k]
            pp = planar.profile
            shift_meshing.append(analyse_section(curves[k], fs["full"], fs["env"], pp, pp, *grid))
        wmin, wmax = curves[k].radial_displacement_range()
        rc = radial_clearance(prof, geom, wmin, wmax)
        require_working(k + 1, w0s[k], rc, m.conjugate_interval)
        meshing.append(m)
        sections.append(
            SectionResult(
                neutral_curve=neutral_curve_report(curves[k], wmin, wmax, geom.wave_count),
                index=k + 1,
                axial_position=positions[k],
                w0=w0s[k],
                envelope=data["env"],
                fit=data["fit"],
                profile=prof,
                space_width=data["e2"],
                x2=data["x2"],
                conjugate_interval=m.conjugate_interval,
                flanks=m.flanks,
                planar_flanks=m.planar_flanks,
                radial_clearance=rc,
                engaged_pairs=pairs_stats(m.pairs_spatial),
                kinematics_spread={},  # below, once every section is known to work
            )
        )
    require_blank_outside_roots(
        params.cup.circular_spline_outer_radius, [s.profile.root_radius for s in sections]
    )
    if extras:  # the other kinematics model's envelopes of every section, in one solve
        profiles = [s.profile for s in sections]
        spreads = kinematics_spreads(params, w0s, positions, sampling, profiles, tolerances)
        sections = [replace(s, kinematics_spread=k) for s, k in zip(sections, spreads, strict=True)]

    # 3. the three compensations side by side; the chosen one is the result
    sm = shift_meshing if shift is not None else None
    by_name = compensation_variants(sections, meshing, shift, sm, planar, geom.x1, step)
    choice = params.cup.compensation
    sections, meshing = chosen_sections(choice, sections, meshing, shift, sm, planar)
    if choice is not Compensation.CIRCULAR_SPLINE:  # the planar CS's radii
        for k, s in enumerate(sections):
            rc = radial_clearance(s.profile, geom, *curves[k].radial_displacement_range())
            require_working(k + 1, s.w0, rc, s.conjugate_interval)
            sections[k] = replace(s, radial_clearance=rc)

    # 4. over all sections: meshing zones and engaged pairs
    if progress:
        progress(2 * n, 2 * n, "done")
    result = DesignResult(
        params=params,
        geometry=geom,
        phi=phi,
        sections=sections,
        planar=planar,
        meshing_zone=meshing_zones(meshing, step, 1),
        meshing_zone_left=meshing_zones(meshing, step, -1),
        engaged_pairs_spatial=pairs_stats(np.max([m.pairs_spatial for m in meshing], axis=0)),
        engaged_pairs_planar=pairs_stats(np.max([m.pairs_planar for m in meshing], axis=0)),
        curves=curves,
        variants=by_name,
        s_tooth=rack_ideal_report(geom, [s.profile for s in sections]),
    )
    check_invariants(result)  # DesignError naming the section and the quantity
    return result
