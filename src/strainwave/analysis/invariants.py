"""Physics invariants every design result must satisfy before anything is reported or written.

:func:`check_invariants` is called at the end of :func:`strainwave.design.design`; a violation
is a :class:`~strainwave.errors.DesignError` (CLI exit 3) naming the section and the quantity,
never a wrong number printed with exit 0.  Checked, for every section and for the planar
comparison:

* no NaN / inf in theta2 (both flanks), the space width, x2, the tip / root radii, the fit
  deviations, and the minimum backlash (with its angle) of a flank that engages at all;
  no NaN anywhere in a backlash curve (``+inf`` means disengaged and is allowed);
* ``0 < theta2 < pi / z2`` on both flanks where theta2 is read inside the flank (a half angle
  between a closed space and a vanished CS tooth); space width ``> 0``;
* the CS flank exists between its tip and root circles: ``tip < root``, and at every radius of
  ``[tip, root]`` each flank's half angle lies in ``(0, pi / z2)`` (an open space and CS tooth
  material; this is the theta2 bound where the pitch circle lies outside the flank, as for
  an involute CS with a large profile shift, whose theta2 on the pitch circle is the
  involute's position and may exceed pi / z2); an involute CS flank starts on or above its
  base circle, and the conjugate points the fit reports lie inside ``[tip, root]``;
* every meshing, interference and conjugate interval, and the phi of each minimum backlash,
  lies inside the half-wave ``[-pi / waves, pi / waves]``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np

from ..errors import DesignError
from .backlash import CircularSplineProfile, CSProfile

if TYPE_CHECKING:
    from ..results import DesignResult, FlankAnalysis

__all__ = ["check_invariants", "FLANK_CHECK_RADII"]

FLANK_CHECK_RADII = 257
"""Radii between the tip and root circles at which the open space / CS tooth material is checked."""

_SIDE = {1: "right", -1: "left"}
_SLACK = 1e-12  # relative slack of the interval checks (rounding of the phi grid)


def _deg(x: float) -> str:
    return f"{math.degrees(x):.6g}"


def _fail(where: str, what: str) -> DesignError:
    return DesignError(
        f"{where}: {what} (a physics invariant of the result is violated: the design lies "
        "outside the valid region of its inputs; no result is written)"
    )


def _finite(where: str, name: str, value: float, unit: str = "") -> None:
    if not math.isfinite(value):
        raise _fail(where, f"{name} = {value}{unit} is not a finite number")


def _profile(where: str, prof: CSProfile, z2: int, pitch_radius: float) -> None:
    half_pitch = math.pi / z2
    for name in ("tip_radius", "root_radius"):
        _finite(where, f"CS {name.replace('_', ' ')}", float(getattr(prof, name)), " mm")
    ra, rf = float(prof.tip_radius), float(prof.root_radius)
    if not ra < rf:
        raise _fail(where, f"CS tip radius {ra:.6g} mm is not below the root radius {rf:.6g} mm")
    # theta2 is read on the pitch circle (an involute CS, or a conjugate one whose pitch circle
    # lies inside its flank) or on the conjugate's reference circle; where that circle lies
    # inside the flank, theta2 itself must be a half angle of an open space
    r_ref = float(getattr(prof, "reference_radius", pitch_radius))
    inside = ra <= r_ref <= rf
    for side in (1, -1):
        th = float(prof.theta2(side))
        name = f"theta2 of the {_SIDE[side]} flank"
        _finite(where, name, th, " rad")
        if inside and not 0.0 < th < half_pitch:
            raise _fail(
                where,
                f"{name} = {_deg(th)} deg is outside (0, {_deg(half_pitch)}) deg "
                "(0: the CS space closes; pi/z2: the CS tooth vanishes)",
            )
    if isinstance(prof, CircularSplineProfile) and ra < prof.base_radius * (1 - 1e-12):
        raise _fail(
            where,
            f"CS tip radius {ra:.6g} mm lies below the base circle {prof.base_radius:.6g} mm "
            "(the involute CS flank does not reach the tip circle)",
        )
    # on the whole flank, tip to root: each flank's half angle in (0, pi/z2), i.e. an open
    # space and CS tooth material on both sides of it
    r = np.linspace(ra, rf, FLANK_CHECK_RADII)
    for side in (1, -1):
        eta = np.asarray(prof.half_angle(r, side), dtype=float)
        bad = ~(np.isfinite(eta) & (eta > 0.0) & (eta < half_pitch))
        if bad.any():
            i = int(np.nonzero(bad)[0][0])
            raise _fail(
                where,
                f"the half angle of the {_SIDE[side]} flank at radius {r[i]:.6g} mm = "
                f"{_deg(eta[i])} deg is outside (0, {_deg(half_pitch)}) deg (the CS flank "
                f"between its tip and root circles [{ra:.6g}, {rf:.6g}] mm must leave an open "
                "space and CS tooth material)",
            )


def _interval(where: str, name: str, iv: Iterable[float], half: float) -> None:
    a, b = (float(v) for v in iv)
    tol = half * _SLACK
    if not (math.isfinite(a) and math.isfinite(b)) or not (-half - tol <= a <= b <= half + tol):
        raise _fail(
            where,
            f"{name} [{_deg(a)}, {_deg(b)}] deg is outside the half-wave "
            f"[{_deg(-half)}, {_deg(half)}] deg",
        )


def _flank(where: str, label: str, fa: FlankAnalysis, half: float) -> None:
    name = f"{label}{_SIDE[fa.side]} flank"
    j = np.asarray(fa.backlash, dtype=float)
    if np.isnan(j).any():
        raise _fail(where, f"the backlash of the {name} has NaN values")
    if np.isneginf(j).any():
        raise _fail(where, f"the backlash of the {name} has -inf values")
    if np.isfinite(j).any():
        _finite(where, f"min backlash of the {name}", fa.min_backlash * 1e3, " um")
        _finite(where, f"phi of the min backlash of the {name}", fa.min_backlash_phi)
        if abs(fa.min_backlash_phi) > half * (1 + _SLACK):
            raise _fail(
                where,
                f"phi of the min backlash of the {name} = {_deg(fa.min_backlash_phi)} deg is "
                f"outside the half-wave [{_deg(-half)}, {_deg(half)}] deg",
            )
    for iv in fa.mesh_intervals:
        _interval(where, f"mesh interval of the {name}", iv, half)
    for iv in fa.interference_intervals:
        _interval(where, f"interference interval of the {name}", iv, half)


def check_invariants(result: DesignResult) -> None:
    """Raise :class:`~strainwave.errors.DesignError` if any result violates an invariant.

    The message names the section (or ``planar design``), the quantity, its value and the
    valid range, e.g. ``section 3: theta2 of the left flank = -741713 deg is outside
    (0, 0.882353) deg ...``.
    """
    g = result.geometry
    z2 = int(g.z2)
    half = math.pi / int(g.wave_count)
    for s in result.sections:
        where = f"section {s.index}"
        _profile(where, s.profile, z2, float(g.r2))
        _finite(where, "space width", s.space_width, " mm")
        if not s.space_width > 0.0:
            raise _fail(where, f"space width = {s.space_width:.6g} mm is not > 0")
        _finite(where, "x2", s.x2)
        ra, rf = float(s.profile.tip_radius), float(s.profile.root_radius)
        for side, fit in s.fit.items():
            _finite(where, f"fit max deviation of the {_SIDE[side]} flank", fit.max_deviation)
            _finite(where, f"fit rms deviation of the {_SIDE[side]} flank", fit.rms_deviation)
            if not g.is_involute and fit.radius.size:
                # the conjugate CS flank is reported only between its tip and root circles
                lo, hi = float(np.min(fit.radius)), float(np.max(fit.radius))
                tol = 1e-9 * rf
                if lo < ra - tol or hi > rf + tol:
                    raise _fail(
                        where,
                        f"conjugate points of the {_SIDE[side]} flank span [{lo:.6g}, "
                        f"{hi:.6g}] mm, outside the CS flank [{ra:.6g}, {rf:.6g}] mm",
                    )
        for side, iv in s.conjugate_interval.items():
            if iv is not None:
                _interval(where, f"conjugate interval of the {_SIDE[side]} flank", iv, half)
        for fa in s.flanks.values():
            _flank(where, "", fa, half)
        for fa in s.planar_flanks.values():
            _flank(where, "planar ", fa, half)
    pl = result.planar
    where = f"planar design (section {pl.reference_section} profile)"
    _profile(where, pl.profile, z2, float(g.r2))
    _finite(where, "space width", pl.space_width, " mm")
    if not pl.space_width > 0.0:
        raise _fail(where, f"space width = {pl.space_width:.6g} mm is not > 0")
    _finite(where, "x2", pl.x2)
    for key, zone in (
        ("meshing zone", result.meshing_zone),
        ("meshing zone (left flank)", result.meshing_zone_left),
    ):
        for kind, v in zone.items():
            if not (math.isfinite(v) and 0.0 <= v <= 2 * half * (1 + _SLACK)):
                raise _fail("design", f"{key} {kind} = {_deg(v)} deg is outside [0, 2 pi/waves]")
