"""One section's conjugate step: the envelope of both FS flanks and the CS profile it gives.

The CS profile choice lives here: an involute FS tooth gets a fitted involute CS flank
(:func:`~strainwave.fitting.involute_fit.fit_involute_flank`, radii from
:func:`~strainwave.conjugate.cs_profile.involute_cs_profile` once the reference section's shift
is known); any other tooth gets the conjugate itself
(:func:`~strainwave.conjugate.cs_profile.conjugate_section`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..conventions import FloatArray
from ..errors import DesignError
from ..fitting.involute_fit import FlankFit, fit_involute_flank
from ..geometry.gear import GearGeometry
from ..kinematics.neutral_curve import NeutralCurve
from ..params import DesignParams
from ..tolerances import Tolerances
from .cs_profile import conjugate_section, involute_cs_profile
from .envelope import EnvelopeResult, solve_envelopes, solve_section_envelopes

__all__ = [
    "FlankSampling",
    "flank_sampling",
    "section_conjugate",
    "attach_involute_profiles",
    "kinematics_spread",
    "both_envelopes",
    "section_envelopes",
    "kinematics_spreads",
]


@dataclass(frozen=True)
class FlankSampling:
    """The FS flanks and how densely each step samples them.

    active : {side: flank} from the form radius to the tip (the envelope's flank).
    full : {side: flank} from the root (or base) circle to the tip (the backlash's flank).
    t_active : flank parameters of the envelope samples.
    n_backlash : points per flank of the backlash maps.
    """

    active: dict[int, Any]
    full: dict[int, Any]
    t_active: FloatArray
    n_backlash: int


def flank_sampling(params: DesignParams) -> FlankSampling:
    """The sampling of ``params.analysis`` applied to the FS flanks of ``params.gear``."""
    from ..geometry.flanks import fs_flanks

    geom, an = params.gear.geometry, params.analysis
    active = fs_flanks(geom, geom.form_radius)
    full = fs_flanks(geom, max(geom.rf1, geom.rb1 * (1 + 1e-12)))
    # the conjugate CS of a non-involute tooth is built on a 10x denser envelope
    t_active = active[1].samples(an.flank_samples * (1 if geom.is_involute else 10))
    # a DCTA flank changes curvature at its joints: sample it 4x denser for the backlash
    n_backlash = an.flank_samples if geom.is_involute else 4 * an.flank_samples
    return FlankSampling(active, full, t_active, n_backlash)


def both_envelopes(
    curve: NeutralCurve,
    active: dict[int, Any],
    t: FloatArray,
    geom: GearGeometry,
    tolerances: Tolerances,
) -> dict[int, EnvelopeResult]:
    """The envelopes of the right (+1) and left (-1) flanks ``active`` sampled at ``t``."""
    envs = solve_envelopes(
        curve,
        [active[1], active[-1]],
        t,
        geom.z1,
        geom.z2,
        binding_base_radius=geom.rb2,
        waves=geom.wave_count,
        tolerances=tolerances,
    )
    return dict(zip((1, -1), envs, strict=True))


def section_envelopes(
    curves: list[NeutralCurve],
    sampling: FlankSampling,
    geom: GearGeometry,
    tolerances: Tolerances,
    labels: list[str],
) -> list[dict[int, EnvelopeResult]]:
    """:func:`both_envelopes` of every section's curve in one root-finder call (the same roots
    bit for bit); a section without conjugate contact is named by its label."""
    envs = solve_section_envelopes(
        curves,
        [[sampling.active[1], sampling.active[-1]]] * len(curves),
        [sampling.t_active] * len(curves),
        geom.z1,
        geom.z2,
        binding_base_radius=geom.rb2,
        waves=geom.wave_count,
        tolerances=tolerances,
        labels=labels,
    )
    return [dict(zip((1, -1), e, strict=True)) for e in envs]


def section_conjugate(
    params: DesignParams,
    curve: NeutralCurve,
    sampling: FlankSampling,
    phi: FloatArray,
    tolerances: Tolerances,
    label: str,
    env: dict[int, EnvelopeResult] | None = None,
) -> dict[str, Any]:
    """Envelope and CS flank of one section (``env``: its envelopes, when solved already, see
    :func:`section_envelopes`).

    Returns a dict with ``env`` ({side: EnvelopeResult}), ``fit`` ({side: FlankFit}), ``e2``
    (space width, mm), ``x2`` and, for a conjugate CS, ``profile``; an involute CS gets its
    profile from :func:`attach_involute_profiles` once every section is fitted.
    ``label`` names the section in errors.
    """
    geom, an = params.gear.geometry, params.analysis
    if env is None:
        try:
            env = both_envelopes(curve, sampling.active, sampling.t_active, geom, tolerances)
        except DesignError as exc:
            raise DesignError(f"{label}: {exc}") from None
    if not geom.is_involute:
        return conjugate_section(params, curve, sampling.full, env, phi)
    fits: dict[int, FlankFit] = {
        side: fit_involute_flank(
            e.radius, e.angle * side, geom.pressure_angle, geom.rb2, an.fit_method
        )
        for side, e in env.items()
    }
    e2 = geom.r2 * (fits[1].theta2 + fits[-1].theta2)
    return {"env": env, "fit": fits, "e2": e2, "x2": geom.x2_from_space_width(e2)}


def attach_involute_profiles(params: DesignParams, partial: list[dict[str, Any]]) -> None:
    """Give every fitted involute section its CS profile (the radii follow the reference
    section's shift, :func:`~strainwave.conjugate.cs_profile.involute_cs_profile`)."""
    if not params.gear.geometry.is_involute:
        return
    x2_ref = partial[params.cup.reference_index]["x2"]
    for data in partial:
        data["profile"] = p = involute_cs_profile(params, data, x2_ref)
        # the reported deviation covers the CS flank only (the fit itself is unchanged)
        data["fit"] = {k: f.on_flank(p.tip_radius, p.root_radius) for k, f in data["fit"].items()}


def kinematics_spread(
    params: DesignParams,
    w0: float,
    position: float,
    sampling: FlankSampling,
    profile: Any,
    tolerances: Tolerances,
) -> dict[str, Any]:
    """How much the other kinematics model would move this section's CS flank.

    The envelope of both FS flanks is solved again with the other model (first order <->
    exact; no backlash map) and compared with the designed CS profile:

    * involute CS: the other model's fitted half angle ``theta2_other`` per flank and the flank
      shift ``rb2 (theta2_other - theta2)`` (mm, the normal distance between the two involutes);
    * any CS: ``min_gap``, the smallest normal gap (mm, < 0 interference) between the other
      model's envelope and the designed flank between the CS tip and root circles; for a
      conjugate (non-involute) CS the flank shift is that gap.

    Returns ``{"model", "theta2_other": {side: rad} (involute only), "shift": {side: mm},
    "min_gap": {side: mm}, "spread": mm}`` with ``spread = max |shift|``.
    """
    return kinematics_spreads(params, [w0], [position], sampling, [profile], tolerances)[0]


def kinematics_spreads(
    params: DesignParams,
    w0s: list[float],
    positions: list[float],
    sampling: FlankSampling,
    profiles: list[Any],
    tolerances: Tolerances,
) -> list[dict[str, Any]]:
    """:func:`kinematics_spread` of every section, the other model's envelopes of all sections
    solved in one root-finder call (the same numbers bit for bit)."""
    from dataclasses import replace

    from ..enums import Kinematics
    from ..kinematics.section import section_curve

    geom, an = params.gear.geometry, params.analysis
    other = Kinematics.EXACT if an.kinematics is Kinematics.FIRST_ORDER else Kinematics.FIRST_ORDER
    p2 = replace(params, analysis=replace(an, kinematics=other))
    curves = [section_curve(p2, w0, tolerances, x) for w0, x in zip(w0s, positions, strict=True)]
    labels = [
        f"section at {x:.2f} mm from the diaphragm, {other.value} kinematics" for x in positions
    ]
    envs = section_envelopes(curves, sampling, geom, tolerances, labels)
    return [
        _spread(params, other.value, env, profile)
        for env, profile in zip(envs, profiles, strict=True)
    ]


def _spread(
    params: DesignParams, model: str, env: dict[int, EnvelopeResult], profile: Any
) -> dict[str, Any]:
    geom, an = params.gear.geometry, params.analysis
    out: dict[str, Any] = {"model": model, "theta2_other": {}, "shift": {}, "min_gap": {}}
    for side, e in env.items():
        band = (e.radius >= profile.tip_radius) & (e.radius <= profile.root_radius)
        r, a = e.radius[band], e.angle[band] * side
        gap = (profile.half_angle(r, side) - a) * profile.normal_factor(r, side)
        out["min_gap"][side] = float(gap.min()) if gap.size else float("inf")
        if geom.is_involute:
            fit = fit_involute_flank(
                e.radius, e.angle * side, geom.pressure_angle, geom.rb2, an.fit_method
            )
            out["theta2_other"][side] = fit.theta2
            out["shift"][side] = geom.rb2 * (fit.theta2 - profile.theta2(side))
        else:
            out["shift"][side] = out["min_gap"][side] if gap.size else 0.0
    out["spread"] = max(abs(v) for v in out["shift"].values())
    return out
