"""Measurement between balls (pins) of the internal CS and over balls of the FS (mm, rad).

A ball of radius ``rho`` sits in a tooth space and touches both flanks; two balls in opposite
spaces (even tooth count) or in the nearest-opposite spaces (odd count, ``(z -+ 1)/2`` pitches
apart, centres ``pi - pi/z`` apart) are measured across: **between** the balls for the internal
CS ``M = 2 R_c c - 2 rho``, **over** the balls for the external FS ``M = 2 R_c c + 2 rho``, with
``R_c`` the radius of the ball centre and ``c = 1`` (even) or ``cos(pi / 2z)`` (odd).

**Closed form** (involute).  Two involutes of one base circle turned by ``delta`` against each
other are ``r_b delta`` apart along their common normals, so a ball centre at radius ``R_c`` on
the space axis is ``r_b eta(R_c)`` from each flank of a CS space whose half angle is
``eta(R) = theta2 + inv a0 - inv a_R``: the centre lies where
``inv a_C = (theta2_R + theta2_L) / 2 + inv a0 - rho / r_b2``, ``R_c = r_b2 / cos a_C``, and
the ball touches the flank at roll angle ``tan a_C + rho / r_b2`` (internal: the flank is
concave towards the ball).  The FS space between two teeth of half thickness angle theta1 gives
``inv a_C = theta1 + inv a0 + rho / r_b1 - pi / z1``, contact at roll angle
``tan a_C - rho / r_b1``.  Sensitivity: ``dM / de = c cos a0 / sin a_C`` (mm of dimension per
mm of CS space width ``e`` on the pitch circle, or of FS tooth thickness).

**Numerical** (any profile of the :class:`~strainwave.analysis.backlash.CSProfile` protocol,
e.g. the conjugate CS of a DCTA design, and the FS flank curves of
:func:`strainwave.geometry.flanks.fs_flanks`): the ball centre is found where its distances to
the two flank curves (each minimised over the flank) both equal ``rho``; tests compare it with
the closed form and with an offset-curve intersection on the sampled outline (<= 0.1 um).

**Ball diameter.**  The usual rule, ``1.65 m`` for internal and ``1.75 m`` for external gears
(20 deg pressure angle), unless one is given; if the rule's ball does not touch the active
flank in every section (a strongly shifted tooth), the ball whose contact lies in the middle of
the active flank of the reference section is used instead, and the rule says so.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ..analysis.backlash import CircularSplineProfile, CSProfile
from ..conventions import FloatArray
from ..errors import GeometryError, InputError
from ..geometry.flanks import fs_flanks
from ..geometry.gear import GearGeometry
from ..geometry.involute import inv

__all__ = [
    "RULE_INTERNAL",
    "RULE_EXTERNAL",
    "BallMeasurement",
    "chord_factor",
    "cs_ball_closed_form",
    "cs_ball_numerical",
    "fs_ball_closed_form",
    "fs_ball_numerical",
    "cs_ball_measurements",
    "fs_ball_measurements",
]

RULE_INTERNAL = 1.65
"""Ball diameter of the usual rule for internal 20 deg gears, in modules."""
RULE_EXTERNAL = 1.75
"""Ball diameter of the usual rule for external 20 deg gears, in modules."""

Curve = Callable[[FloatArray], FloatArray]


@dataclass(frozen=True)
class BallMeasurement:
    """One ball measurement (mm, rad; ``sensitivity`` in mm per mm = um per um).

    gear : ``"circular_spline"`` (between balls) or ``"flexspline"`` (over balls).
    centre_angle : angle of the ball centre from the space axis (towards +x), 0 when symmetric.
    contact_radius : radius of the contact point per flank side (+1 right, -1 left).
    on_flank : True if both contacts lie on the active flank and the ball clears the root.
    """

    gear: str
    section: int
    axial_position: float
    tooth_count: int
    ball_diameter: float
    rule: str
    centre_radius: float
    centre_angle: float
    contact_radius: dict[int, float]
    dimension: float
    sensitivity: float
    method: str
    on_flank: bool

    def as_dict(self) -> dict[str, Any]:
        """JSON form (mm, um per um, deg)."""
        return {
            "gear": self.gear,
            "section": self.section,
            "axial_position_mm": self.axial_position,
            "tooth_count": self.tooth_count,
            "ball_diameter_mm": self.ball_diameter,
            "ball_rule": self.rule,
            "ball_centre_radius_mm": self.centre_radius,
            "ball_centre_angle_deg": math.degrees(self.centre_angle),
            "contact_radius_right_mm": self.contact_radius[1],
            "contact_radius_left_mm": self.contact_radius[-1],
            "dimension_mm": self.dimension,
            "dimension_kind": "between balls" if self.gear == "circular_spline" else "over balls",
            "sensitivity_um_per_um": self.sensitivity,
            "method": self.method,
            "contact_on_active_flank": self.on_flank,
        }


def chord_factor(z: int) -> float:
    """``c`` of ``M = 2 R_c c -+ 2 rho``: 1 for an even tooth count, ``cos(pi / 2z)`` odd."""
    return 1.0 if z % 2 == 0 else math.cos(math.pi / (2 * z))


def _inv_inverse(value: float) -> float:
    """The pressure angle a with ``inv a = value`` (0 < a < pi/2)."""
    if value <= 0:
        raise GeometryError(f"no involute point with inv a = {value:.3e} <= 0")
    return float(brentq(lambda a: float(inv(a)) - value, 1e-9, math.pi / 2 - 1e-9, xtol=1e-16))


def cs_ball_closed_form(
    profile: CircularSplineProfile, z2: int, diameter: float
) -> tuple[float, float, dict[int, float], float, float]:
    """Ball in an involute CS space: ``(R_c, centre angle, contact radii, M, dM/de)``."""
    rho, rb = diameter / 2.0, profile.base_radius
    mean = 0.5 * (profile.theta2_right + profile.theta2_left)
    a_c = _inv_inverse(mean + float(inv(profile.pressure_angle)) - rho / rb)
    r_c = rb / math.cos(a_c)
    t_f = math.tan(a_c) + rho / rb
    r_f = rb * math.hypot(1.0, t_f)
    c = chord_factor(z2)
    sens = c * math.cos(profile.pressure_angle) / math.sin(a_c)
    psi = 0.5 * (profile.theta2_right - profile.theta2_left)
    return r_c, psi, {1: r_f, -1: r_f}, 2 * r_c * c - 2 * rho, sens


def fs_ball_closed_form(
    geom: GearGeometry, diameter: float
) -> tuple[float, dict[int, float], float, float]:
    """Ball in a space of the undeformed involute FS: ``(R_c, contact radii, M, dM/ds)``."""
    rho, rb = diameter / 2.0, geom.rb1
    a_c = _inv_inverse(geom.theta1 + float(inv(geom.pressure_angle)) + rho / rb - math.pi / geom.z1)
    r_c = rb / math.cos(a_c)
    t_f = math.tan(a_c) - rho / rb
    r_f = rb * math.hypot(1.0, t_f) if t_f > 0 else math.nan
    c = chord_factor(geom.z1)
    sens = c * math.cos(geom.pressure_angle) / math.sin(a_c)
    return r_c, {1: r_f, -1: r_f}, 2 * r_c * c + 2 * rho, sens


# -- numerical solution -------------------------------------------------------------------------
def _distance(curve: Curve, lo: float, hi: float, c: FloatArray) -> tuple[float, float]:
    """Smallest distance from point ``c`` to ``curve(u)``, u in [lo, hi]; and the u there."""
    u = np.linspace(lo, hi, 65)
    d = np.hypot(*(curve(u) - c).T)
    i = int(np.argmin(d))
    a, b = u[max(i - 1, 0)], u[min(i + 1, u.size - 1)]

    def f(x: float) -> float:
        p = curve(np.array([x]))[0]
        return float(math.hypot(p[0] - c[0], p[1] - c[1]))

    res = minimize_scalar(f, bounds=(a, b), method="bounded", options={"xatol": 1e-13})
    best = min((float(res.fun), float(res.x)), (float(d[i]), float(u[i])))
    return best


def wedged_ball(
    right: Curve,
    left: Curve,
    span: tuple[float, float],
    rho: float,
    r_bracket: tuple[float, float],
    psi_max: float,
    symmetric: bool,
) -> tuple[float, float, dict[int, float]]:
    """Centre (radius, angle from +y) of a ball of radius ``rho`` touching both flank curves.

    ``right`` / ``left`` map the flank parameter (over ``span``) to points; the centre is
    searched at radii ``r_bracket`` and angles ``|psi| <= psi_max``.  Returns the centre radius,
    its angle and the flank parameter of each contact.
    """
    lo, hi = span

    def centre(r: float, psi: float) -> FloatArray:
        return np.array([r * math.sin(psi), r * math.cos(psi)])

    def psi_of(r: float) -> float:
        if symmetric:
            return 0.0

        def g(psi: float) -> float:
            c = centre(r, psi)
            return _distance(right, lo, hi, c)[0] - _distance(left, lo, hi, c)[0]

        return float(brentq(g, -psi_max, psi_max, xtol=1e-15))

    def h(r: float) -> float:
        return _distance(right, lo, hi, centre(r, psi_of(r)))[0] - rho

    a, b = r_bracket
    ha, hb = h(a), h(b)
    if ha * hb > 0:
        raise GeometryError(
            f"a ball of diameter {2 * rho:.4f} mm does not touch both flanks between radii "
            f"{a:.4f} and {b:.4f} mm"
        )
    r_c = float(brentq(h, a, b, xtol=1e-13, rtol=1e-15))
    psi = psi_of(r_c)
    c = centre(r_c, psi)
    return r_c, psi, {1: _distance(right, lo, hi, c)[1], -1: _distance(left, lo, hi, c)[1]}


def _cs_curves(profile: CSProfile) -> tuple[Curve, Curve]:
    def right(r: FloatArray) -> FloatArray:
        a = np.asarray(profile.half_angle(r, 1), dtype=float)
        return np.stack([r * np.sin(a), r * np.cos(a)], axis=-1)

    def left(r: FloatArray) -> FloatArray:
        a = np.asarray(profile.half_angle(r, -1), dtype=float)
        return np.stack([-r * np.sin(a), r * np.cos(a)], axis=-1)

    return right, left


def _symmetric(profile: CSProfile) -> bool:
    r = np.linspace(profile.tip_radius, profile.root_radius, 7)
    d = np.asarray(profile.half_angle(r, 1)) - np.asarray(profile.half_angle(r, -1))
    return bool(np.max(np.abs(d)) * profile.root_radius < 1e-12)


def cs_ball_numerical(
    profile: CSProfile, z2: int, diameter: float
) -> tuple[float, float, dict[int, float], float]:
    """Ball in any CS space, solved on the profile curves: ``(R_c, angle, contacts, M)``."""
    rho = diameter / 2.0
    right, left = _cs_curves(profile)
    ra, rf = profile.tip_radius, profile.root_radius
    r_c, psi, contact = wedged_ball(
        right, left, (ra, rf), rho, (ra - 2 * rho, rf), math.pi / z2, _symmetric(profile)
    )
    return r_c, psi, contact, 2 * r_c * chord_factor(z2) - 2 * rho


class _Turned:
    """A CS profile with both flanks turned by ``delta`` (space wider by ``2 r delta``)."""

    def __init__(self, base: CSProfile, delta: float) -> None:
        self.base, self.delta = base, delta
        self.tip_radius, self.root_radius = base.tip_radius, base.root_radius

    def half_angle(self, radius: FloatArray, side: int) -> FloatArray:
        return np.asarray(self.base.half_angle(radius, side), dtype=float) + self.delta


def _fs_curves(geom: GearGeometry, turn: float = 0.0) -> tuple[Curve, Curve, tuple[float, float]]:
    """The two flanks of the FS space between tooth 0 and tooth 1, turned so that the space
    axis is +y, as functions of the flank's own parameter over the active flank; ``turn``
    (rad) turns each flank into the space (the tooth thicker by ``2 r turn``)."""
    fl = fs_flanks(geom, geom.form_radius)[1]
    half = math.pi / geom.z1 - turn
    ca, sa = math.cos(half), math.sin(half)

    def left(t: FloatArray) -> FloatArray:  # tooth 0's right flank, turned by -pi/z1
        p = np.asarray(fl.points(np.asarray(t, dtype=float)), dtype=float)
        x, y = p[..., 0], p[..., 1] + geom.neutral_radius
        return np.stack([x * ca - y * sa, x * sa + y * ca], axis=-1)

    def right(t: FloatArray) -> FloatArray:  # its mirror: tooth 1's left flank
        q = left(t)
        return np.stack([-q[..., 0], q[..., 1]], axis=-1)

    return right, left, (float(fl.t_min), float(fl.t_max))


def fs_ball_numerical(
    geom: GearGeometry, diameter: float, turn: float = 0.0
) -> tuple[float, dict[int, float], float]:
    """Ball in a space of the undeformed FS, on its flank curves: ``(R_c, contacts, M)``."""
    rho = diameter / 2.0
    right, left, span = _fs_curves(geom, turn)
    r_c, _psi, contact_t = wedged_ball(
        right, left, span, rho, (geom.rf1, geom.ra1 + 2 * rho), math.pi / geom.z1, True
    )
    contact = {k: float(np.hypot(*left(np.array([t]))[0])) for k, t in contact_t.items()}
    return r_c, contact, 2 * r_c * chord_factor(geom.z1) + 2 * rho


# -- per design ---------------------------------------------------------------------------------
def _cs_one(profile: CSProfile, z2: int, d: float) -> tuple[float, float, dict[int, float], float]:
    if isinstance(profile, CircularSplineProfile):
        r_c, psi, contact, m, _ = cs_ball_closed_form(profile, z2, d)
        return r_c, psi, contact, m
    r_c, psi, c_r, m = cs_ball_numerical(profile, z2, d)
    return r_c, psi, c_r, m


def _cs_on_flank(profile: CSProfile, r_c: float, contact: dict[int, float], d: float) -> bool:
    ra, rf = profile.tip_radius, profile.root_radius
    eps = 1e-9
    return all(ra + eps < r < rf - eps for r in contact.values()) and r_c + d / 2 < rf


def _cs_fits(profile: CSProfile, z2: int, d: float) -> bool:
    """True if a ball of diameter ``d`` touches both active flanks of ``profile``."""
    try:
        r_c, _p, contact, _m = _cs_one(profile, z2, d)
    except GeometryError:
        return False
    return _cs_on_flank(profile, r_c, contact, d)


def _ideal_cs_diameter(profile: CSProfile, z2: int) -> float:
    """The ball diameter whose contact lies at mid-flank of ``profile``."""
    mid = 0.5 * (profile.tip_radius + profile.root_radius)
    h = profile.root_radius - profile.tip_radius

    def f(d: float) -> float:
        try:
            _r, _p, contact, _m = _cs_one(profile, z2, d)
        except GeometryError:  # too large a ball: it has no centre on this profile
            return -h
        return contact[1] - mid

    hi = 5.0 * h
    if isinstance(profile, CircularSplineProfile):  # largest ball with a centre (inv a_C > 0)
        mean = 0.5 * (profile.theta2_right + profile.theta2_left)
        hi = min(hi, 2 * profile.base_radius * (mean + float(inv(profile.pressure_angle))))
    return float(brentq(f, 0.02 * h, 0.999 * hi, xtol=1e-12))


def cs_ball_measurements(result: Any, diameter: float | None = None) -> list[BallMeasurement]:
    """Between-balls measurement of the CS in every section, one ball size for all."""
    geom = result.geometry
    z2 = geom.z2
    secs = result.sections
    if diameter is not None:
        if not diameter > 0:
            raise InputError("ball_diameter", f"must be > 0 mm, got {diameter}")
        d, rule = float(diameter), "given"
    else:
        d, rule = RULE_INTERNAL * geom.module, f"{RULE_INTERNAL} m (internal 20 deg)"
        for s in secs:
            if not _cs_fits(s.profile, z2, d):
                ideal = _ideal_cs_diameter(result.planar.profile, z2)
                d, rule = round(ideal, 2), "contact near mid-flank (reference section), 0.01 mm"
                if not all(_cs_fits(t.profile, z2, d) for t in secs):
                    d, rule = ideal, "contact at mid-flank (reference section)"
                break
    out = []
    for s in secs:
        p = s.profile
        try:
            r_c, psi, contact, m = _cs_one(p, z2, d)
        except GeometryError as exc:
            raise InputError("ball_diameter", f"section {s.index}: {exc}") from None
        on = _cs_on_flank(p, r_c, contact, d)
        if rule == "given" and not on:
            raise InputError(
                "ball_diameter",
                f"a {d:.4f} mm ball does not touch the active CS flank of section {s.index} "
                f"(contact at {contact[1]:.4f} mm, flank {p.tip_radius:.4f}-{p.root_radius:.4f}"
                " mm); choose another ball",
            )
        if isinstance(p, CircularSplineProfile):
            sens, method = cs_ball_closed_form(p, z2, d)[4], "closed form (involute)"
        else:
            delta = 1e-6
            r_ref = float(getattr(p, "reference_radius", geom.r2))
            hi = cs_ball_numerical(_Turned(p, delta), z2, d)[3]  # type: ignore[arg-type]
            lo = cs_ball_numerical(_Turned(p, -delta), z2, d)[3]  # type: ignore[arg-type]
            sens, method = (hi - lo) / (4 * r_ref * delta), "numerical (profile curves)"
        out.append(
            BallMeasurement(
                "circular_spline", s.index, s.axial_position, z2, d, rule, r_c, psi,
                contact, m, sens, method, on,
            )
        )  # fmt: skip
    return out


def _fs_geometries(result: Any) -> list[GearGeometry]:
    """The FS as made in each section: the design's, or with the per-section profile shift of
    the ``flexspline_shift`` compensation when that is the chosen one."""
    geom = result.geometry
    comp = str(getattr(result.params.cup.compensation, "value", ""))
    var = result.variants.get(comp) if comp == "flexspline_shift" else None
    if var is None:
        return [geom for _ in result.sections]
    from ..conjugate.compensation import shifted_geometry

    return [shifted_geometry(geom, vs.x1) for vs in var.sections]


def fs_ball_measurements(result: Any, diameter: float | None = None) -> list[BallMeasurement]:
    """Over-balls measurement of the undeformed FS per section (one ball size for all)."""
    geoms = _fs_geometries(result)
    m = result.geometry.module
    d = float(diameter) if diameter is not None else RULE_EXTERNAL * m
    rule = "given" if diameter is not None else f"{RULE_EXTERNAL} m (external 20 deg)"
    out = []
    for s, g in zip(result.sections, geoms, strict=True):
        if g.is_involute:
            r_c, contact, dim, sens = fs_ball_closed_form(g, d)
            method = "closed form (involute)"
        else:
            r_c, contact, dim = fs_ball_numerical(g, d)
            delta = 1e-6  # central difference in the tooth thickness 2 r1 delta per flank
            hi, lo = fs_ball_numerical(g, d, delta)[2], fs_ball_numerical(g, d, -delta)[2]
            sens, method = (hi - lo) / (4 * g.r1 * delta), "numerical (flank curves)"
        on = all(g.form_radius < r < g.ra1 for r in contact.values()) and r_c - d / 2 > g.rf1
        if rule == "given" and not on:
            raise InputError(
                "flexspline_ball_diameter",
                f"a {d:.4f} mm ball does not touch the active FS flank "
                f"({g.form_radius:.4f}-{g.ra1:.4f} mm); choose another ball",
            )
        out.append(
            BallMeasurement(
                "flexspline", s.index, s.axial_position, g.z1, d, rule, r_c, 0.0, contact,
                dim, sens, method, on,
            )
        )  # fmt: skip
    return out
