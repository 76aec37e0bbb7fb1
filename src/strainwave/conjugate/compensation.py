"""Coning compensated on the flexspline side: a planar CS, the FS profile shift per section.

The dual of the per-section CS fit: the CS keeps the reference section's fitted involute
everywhere (the planar CS), and in every section the FS tooth thickness is changed (its profile
shift x1_k; the FS tip and root circles stay those of the blank) until the section is in
unilateral contact with that CS again: the unilateral fit of the section's envelope gives the
planar CS's theta2.  theta2 of the fit is smooth and nearly linear in x1, so a secant iteration
converges in a few envelope solves (tolerance 1e-9 rad of theta2, 5e-5 um of flank position).
"""

from __future__ import annotations

import math
from collections.abc import Generator, Sequence
from dataclasses import replace
from typing import Any

from ..analysis.backlash import CSProfile
from ..errors import ConvergenceError, parameter_error
from ..fitting.involute_fit import fit_involute_flank
from ..geometry.flanks import fs_flanks
from ..geometry.gear import GearGeometry
from ..geometry.involute import inv
from ..kinematics.neutral_curve import NeutralCurve
from ..params import DesignParams
from ..tolerances import Tolerances
from .envelope import solve_section_envelopes

__all__ = [
    "shifted_geometry",
    "flexspline_shift_section",
    "flexspline_shift_sections",
    "THETA2_XTOL",
]

#: rad: the secant stops when the fitted theta2 is this close to the planar CS's
#: (rb2 x 1e-9 rad = 5e-5 um of flank position at rb2 = 47 mm).
THETA2_XTOL = 1e-9


def shifted_geometry(geom: GearGeometry, x1: float) -> GearGeometry:
    """The gear pair with the FS profile shift ``x1`` (tooth thickness
    ``s1 = m (pi/2 + 2 x1 tan a0)``); the FS tip, root and form circles stay those of ``geom``."""
    s1 = geom.module * (math.pi / 2.0 + 2.0 * x1 * math.tan(geom.pressure_angle))
    return replace(geom, x1=x1, s1=s1, theta1=s1 / (2.0 * geom.r1))


def _tip_half_angle(g: GearGeometry) -> float:
    """Half angle of the FS tooth at its tip circle (rad; <= 0: pointed)."""
    a_tip = math.acos(min(1.0, g.rb1 / g.ra1))
    return g.theta1 + float(inv(g.pressure_angle)) - float(inv(a_tip))


def flexspline_shift_section(
    params: DesignParams,
    curve: NeutralCurve,
    planar: CSProfile,
    tolerances: Tolerances,
    label: str,
    own: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The FS profile shift of one section that puts it in unilateral contact with ``planar``.

    ``own`` (optional): the section's envelope and fit at the design's x1 (``env``, ``fit``;
    the same sampling), so that the first secant point costs no envelope solve.

    Returns ``{"x1", "geometry", "env": {side: EnvelopeResult}, "fit": {side: FlankFit},
    "full": {side: flank}, "iterations"}``.

    Raises
    ------
    InputError
        (``cup.compensation``) if the shift needed makes the FS tooth pointed.
    ConvergenceError
        If the secant does not reach :data:`THETA2_XTOL` in 12 steps.
    """
    return flexspline_shift_sections(params, [curve], planar, tolerances, [label], [own])[0]


def flexspline_shift_sections(
    params: DesignParams,
    curves: list[NeutralCurve],
    planar: CSProfile,
    tolerances: Tolerances,
    labels: list[str],
    owns: Sequence[dict[str, Any] | None] | None = None,
) -> list[dict[str, Any]]:
    """:func:`flexspline_shift_section` of every section, the secants run side by side: each
    round solves the envelopes of every section still iterating in one root-finder call
    (:func:`~strainwave.conjugate.envelope.solve_section_envelopes`).  Each section takes the
    same secant steps as alone, so the result is the same bit for bit."""
    geom, an = params.gear.geometry, params.analysis
    target = planar.theta2(1)

    def solve(items: list[tuple[int, float]]) -> list[tuple[float, dict[str, Any]]]:
        gs, flanks, ts = [], [], []
        for k, x1 in items:
            g = shifted_geometry(geom, x1)
            if _tip_half_angle(g) <= 0:
                raise parameter_error(
                    "cup",
                    "compensation",
                    f"{labels[k]}: flexspline_shift needs x1 = {x1:.4f}, which makes the FS "
                    "tooth pointed at its tip circle; compensate on the circular spline or "
                    "reduce the coning",
                )
            active = fs_flanks(g, g.form_radius)
            gs.append(g)
            flanks.append([active[1], active[-1]])
            ts.append(active[1].samples(an.flank_samples))
        envs = solve_section_envelopes(
            [curves[k] for k, _ in items],
            flanks,
            ts,
            geom.z1,
            geom.z2,
            binding_base_radius=geom.rb2,  # the CS's: a profile shift leaves it alone
            waves=geom.wave_count,
            tolerances=tolerances,
            labels=[labels[k] for k, _ in items],
        )
        out = []
        for (_, x1), g, pair in zip(items, gs, envs, strict=True):
            env = dict(zip((1, -1), pair, strict=True))
            fit = {
                side: fit_involute_flank(
                    e.radius, e.angle * side, g.pressure_angle, g.rb2, an.fit_method
                )
                for side, e in env.items()
            }
            out.append((fit[1].theta2 - target, {"x1": x1, "geometry": g, "env": env, "fit": fit}))
        return out

    owns = list(owns) if owns else [None] * len(curves)
    secants = [_secant(geom, target, own, labels[k]) for k, own in enumerate(owns)]
    results: list[dict[str, Any] | None] = [None] * len(curves)
    pending: dict[int, float] = {}
    for k, sec in enumerate(secants):
        try:
            pending[k] = next(sec)
        except StopIteration as done:
            results[k] = done.value
    while pending:
        items = list(pending.items())
        pending = {}
        for (k, _), answer in zip(items, solve(items), strict=True):
            try:
                pending[k] = secants[k].send(answer)
            except StopIteration as done:
                results[k] = done.value
    return [r for r in results if r is not None]


def _secant(
    geom: GearGeometry, target: float, own: dict[str, Any] | None, label: str
) -> Generator[float, tuple[float, dict[str, Any]], dict[str, Any]]:
    """One section's secant on x1: yields the x1 to solve at, receives ``(theta2 - target,
    data)`` there, returns the converged section (see :func:`flexspline_shift_section`)."""
    x_a = geom.x1
    if own is not None:  # the section's own envelope and fit at the design's x1
        f_a = own["fit"][1].theta2 - target
        data = {"x1": x_a, "geometry": geom, "env": own["env"], "fit": own["fit"]}
    else:
        f_a, data = yield x_a
    if abs(f_a) <= THETA2_XTOL:
        return _finish(data, 0)
    # first step from the rigid-pair slope: a tooth thicker by ds1 needs a CS space wider by
    # ds1 on the pitch circle, d theta2 / d x1 = m tan(a0) / r2
    x_b = x_a - f_a / (geom.module * math.tan(geom.pressure_angle) / geom.r2)
    f_b, data = yield x_b
    for k in range(1, 13):
        if abs(f_b) <= THETA2_XTOL:
            return _finish(data, k)
        if f_b == f_a:
            break
        x_a, f_a, x_b = x_b, f_b, x_b - f_b * (x_b - x_a) / (f_b - f_a)
        f_b, data = yield x_b
    raise ConvergenceError(
        f"{label}: the flexspline shift did not converge (theta2 off by {f_b:.3e} rad at "
        f"x1 = {x_b:.6f})"
    )


def _finish(data: dict[str, Any], iterations: int) -> dict[str, Any]:
    g = data["geometry"]
    data["full"] = fs_flanks(g, max(g.rf1, g.rb1 * (1 + 1e-12)))
    data["iterations"] = iterations
    return data
