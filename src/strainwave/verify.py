"""Built-in verification cases: each compares a computed figure with an answer known
independently of the solver (closed form, rigid-gear special case, brute force, the paper).

``strainwave verify`` prints them; the tests assert them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .conjugate.envelope import solve_envelope
from .conventions import FloatArray
from .design import design, fs_flanks, section_curve
from .fitting.involute_fit import fit_involute_flank
from .geometry.gear import GearGeometry
from .geometry.involute import cs_space_half_angle
from .io.config import load_preset
from .kinematics.motion import wg_angle
from .kinematics.neutral_curve import NeutralCurve, RigidCircle
from .kinematics.shapes import FourRollerShape, four_roller_series
from .params import DesignParams

__all__ = ["CaseResult", "CASES", "run_all", "rigid_pair_case", "swept_boundary"]


@dataclass(frozen=True)
class CaseResult:
    """One verification: ``value`` must be ``<= tolerance`` (both in ``unit``)."""

    name: str
    value: float
    tolerance: float
    unit: str
    detail: str = ""

    @property
    def passed(self) -> bool:
        return bool(abs(self.value) <= self.tolerance)


def rigid_pair_case(params: DesignParams) -> tuple[float, float, GearGeometry]:
    """Circle translated by e = m (z2 - z1)/2: returns (|x2 - x1|, max point distance mm, geom).

    The FS becomes a rigid pinion of an internal pair at standard centre distance, whose
    conjugate is the internal involute with x2 = x1 (space width = FS tooth thickness).
    """
    g = params.gear.geometry
    curve = RigidCircle(g.neutral_radius, g.module * (g.z2 - g.z1) / 2.0)
    fl = fs_flanks(g, g.form_radius)[1]
    env = solve_envelope(
        curve, fl, fl.samples(201), g.z1, g.z2, binding_base_radius=g.rb2, waves=g.wave_count
    )
    fit = fit_involute_flank(env.radius, env.angle, g.pressure_angle, g.rb2)
    x2 = g.x2_from_space_width(2 * g.r2 * fit.theta2)
    exact = g.s1 / (2 * g.r2)
    eta = cs_space_half_angle(env.radius, exact, g.pressure_angle, g.rb2)
    dist = float(np.max(np.abs(g.rb2 * (eta - env.angle))))
    return abs(x2 - g.x1), dist, g


def swept_boundary(
    curve: NeutralCurve,
    g: GearGeometry,
    radii: FloatArray,
    t_guess: FloatArray,
    phi: FloatArray,
    side: int = 1,
) -> FloatArray:
    """Brute force: the largest angle (towards ``side``) that the FS flank reaches at each
    radius over the sampled tooth positions ``phi`` -- the boundary of the swept region.

    For every position and radius the flank point at that radius is found by Newton's method
    on the flank parameter (started from ``t_guess``); returns (k,) angles, rad.
    """
    fl = fs_flanks(g, g.rf1 + 1e-6)[side]
    frame = curve.frame(phi)
    phi_h = wg_angle(phi, g.z1, g.z2)
    ang = phi_h + frame.normal_angle
    c, s = np.cos(ang)[:, None], np.sin(ang)[:, None]
    bx = (frame.point[:, 0] * np.cos(phi_h) + frame.point[:, 1] * np.sin(phi_h))[:, None]
    by = (-frame.point[:, 0] * np.sin(phi_h) + frame.point[:, 1] * np.cos(phi_h))[:, None]
    t = np.broadcast_to(np.asarray(t_guess, dtype=float), (phi.size, len(radii))).copy()
    r2 = np.asarray(radii)[None, :] ** 2
    for _ in range(8):
        p = fl.points(t.ravel()).reshape(*t.shape, 2)
        dp = fl.tangents(t.ravel()).reshape(*t.shape, 2)
        x = bx + p[..., 0] * c + p[..., 1] * s
        y = by - p[..., 0] * s + p[..., 1] * c
        dx = dp[..., 0] * c + dp[..., 1] * s
        dy = -dp[..., 0] * s + dp[..., 1] * c
        g_ = x * x + y * y - r2
        t = t - g_ / (2 * (x * dx + y * dy))
    p = fl.points(t.ravel()).reshape(*t.shape, 2)
    x = bx + p[..., 0] * c + p[..., 1] * s
    y = by - p[..., 0] * s + p[..., 1] * c
    zeta = np.arctan2(x, y) * side
    return zeta.max(axis=0)


def _case_rigid() -> list[CaseResult]:
    dx2, dist, _ = rigid_pair_case(load_preset("seed-L80"))
    return [
        CaseResult("rigid pair: |x2 - x1|", dx2, 1e-9, "1"),
        CaseResult("rigid pair: envelope to involute x2 = x1", dist * 1e3, 1e-4, "um"),
    ]


def envelope_vs_brute_force(
    preset: str = "seed-L80", section: int = 5, positions: int = 20000
) -> tuple[float, int]:
    """Max |envelope - swept boundary| (mm) on the active CS flank, and the point count."""
    p = load_preset(preset)
    r = design(p)
    s = r.section(section)
    g = r.geometry
    env = s.envelope[1]
    band = (env.radius >= s.profile.tip_radius) & (env.radius <= s.profile.root_radius)
    lo, hi = float(env.phi[band].min()), float(env.phi[band].max())
    pad = math.radians(1.0)
    phi = np.linspace(lo - pad, hi + pad, positions)
    curve = section_curve(p, s.w0)
    zmax = swept_boundary(curve, g, env.radius[band], env.t[band], phi)
    dev = env.radius[band] * (zmax - env.angle[band])
    return float(np.max(np.abs(dev))), int(band.sum())


def _case_brute() -> list[CaseResult]:
    dev, n = envelope_vs_brute_force()
    return [
        CaseResult(
            "envelope vs swept boundary (20000 positions), seed-L80 section 5",
            dev * 1e3,
            0.01,
            "um",
            f"{n} points on the active CS flank",
        )
    ]


def _case_four_roller() -> list[CaseResult]:
    phi = np.linspace(0, math.pi, 721)
    beta = math.radians(30)
    closed = FourRollerShape(beta).value(phi)
    series = four_roller_series(phi, beta)
    ref = {0: 1.0, 30: 0.5691, 45: 0.0390, 90: -1.0879}
    worst = max(abs(float(FourRollerShape(beta).value(np.radians(a))) - v) for a, v in ref.items())
    return [
        CaseResult(
            "four-roller closed form vs Fourier series",
            float(np.max(np.abs(closed - series))),
            1e-6,
            "1",
            "series truncated at n = 8000 (error ~ n^-3)",
        ),
        CaseResult("four-roller beta = 30 deg vs THEORY table (0/30/45/90 deg)", worst, 5e-5, "1"),
    ]


_PAPER = {
    ("seed-L80", 1): (1.0786, 1.9013),
    ("seed-L80", 5): (1.0659, 1.8790),
    ("seed-L80", 9): (1.0551, 1.8600),
    ("seed-L50", 1): (1.0873, 1.9167),
}


def _case_paper() -> list[CaseResult]:
    out = []
    cache = {}
    for (preset, sec), (th, e2) in _PAPER.items():
        if preset not in cache:
            cache[preset] = design(load_preset(preset))
        s = cache[preset].section(sec)
        out.append(
            CaseResult(
                f"{preset} section {sec}: theta2 vs paper {th} deg",
                math.degrees(s.theta2) - th,
                0.0007,
                "deg",
            )
        )
        out.append(
            CaseResult(
                f"{preset} section {sec}: space width vs paper {e2} mm",
                (s.space_width - e2) * 1e3,
                1.5,
                "um",
            )
        )
    return out


def _case_dcta() -> list[CaseResult]:
    dev_env, dev_fs, n = dcta_reciprocity()
    return [
        CaseResult(
            "DCTA envelope vs swept boundary (20000 positions), dcta-100-102 section 3",
            dev_env * 1e3,
            0.01,
            "um",
            f"{n} points",
        ),
        CaseResult(
            "DCTA reciprocity: FS regenerated from the CS by the inverse motion",
            dev_fs * 1e3,
            0.01,
            "um",
            f"{n} points on the active flank",
        ),
    ]


def _case_cams() -> list[CaseResult]:
    from .kinematics.cams import EllipticalCamCurve, TwoDiscShape

    g = load_preset("seed-L80").gear.geometry
    cam = EllipticalCamCurve(g.neutral_radius, 0.5, 3.0 + (g.rf1 - g.neutral_radius))
    wmin, wmax = cam.radial_displacement_range()
    disc = TwoDiscShape(0.5, g.neutral_radius, math.radians(30))
    gam = np.array([disc.gamma])
    jumps = max(
        abs(float(disc._disc(gam, k, disc._rc)[0] - disc._free(gam, k)[0]))  # noqa: SLF001
        for k in range(3)
    )
    return [
        CaseResult(
            "elliptical cam: neutral-line length vs 2 pi r_m (relative)",
            cam.length_excess,
            1e-9,
            "1",
        ),
        CaseResult(
            "elliptical cam: major-axis displacement vs w0 = 0.5 mm", (wmax - 0.5) * 1e3, 1e-6, "um"
        ),
        CaseResult("two-disc cam: jump of w, w', w'' at the wrap limit", jumps, 1e-9, "mm, rad"),
    ]


def _case_measured() -> list[CaseResult]:
    a = design(load_preset("seed-L80"))
    b = design(load_preset("seed-L80-measured"))
    d = max(
        abs(math.degrees(x.theta2 - y.theta2)) for x, y in zip(a.sections, b.sections, strict=True)
    )
    return [
        CaseResult(
            "measured data (cos 2phi samples, 2 deg) vs cos 2phi: theta2",
            d,
            1e-5,
            "deg",
            "cubic-spline interpolation error ~1e-7 mm",
        )
    ]


CASES: dict[str, Callable[[], list[CaseResult]]] = {
    "rigid": _case_rigid,
    "brute_force": _case_brute,
    "four_roller": _case_four_roller,
    "paper": _case_paper,
    "dcta": _case_dcta,
    "cams": _case_cams,
    "measured": _case_measured,
}


def run_all() -> list[CaseResult]:
    """Run every verification case."""
    out: list[CaseResult] = []
    for fn in CASES.values():
        out.extend(fn())
    return out


def regenerate_flexspline(
    curve: NeutralCurve,
    profile: Any,
    g: GearGeometry,
    radii: FloatArray,
    phi: FloatArray,
    side: int = 1,
    cs_samples: int = 4000,
) -> FloatArray:
    """Inverse motion: the FS flank generated back from the CS flank.

    The CS flank points ``R (sin eta, cos eta)`` are mapped into the tooth frame S1 at every
    position phi; the region the CS material sweeps there bounds the FS tooth, and its boundary
    at each FS radius (about the FS centre) is the smallest angle from the tooth axis the CS
    flank reaches.  Returns (k,) angles, rad, refined on finer local grids around the best
    position (as :func:`strainwave.conjugate.swept.swept_flank`).
    """
    rr = np.linspace(profile.tip_radius, profile.root_radius, cs_samples)
    eta = profile.half_angle(rr, side) * side
    q = np.stack([rr * np.sin(eta), rr * np.cos(eta)], axis=-1)  # (n, 2) CS frame, space 0

    def angles(ph: FloatArray, rad: FloatArray) -> FloatArray:
        fr = curve.frame(ph)
        phi_h = wg_angle(ph, g.z1, g.z2)
        c0, s0 = np.cos(phi_h), np.sin(phi_h)
        bx = fr.point[:, 0] * c0 + fr.point[:, 1] * s0
        by = -fr.point[:, 0] * s0 + fr.point[:, 1] * c0
        ang = phi_h + fr.normal_angle
        # p = R(-ang) (q - B): R(-a)(x, y) = (x cos a - y sin a, x sin a + y cos a)
        dx = q[None, :, 0] - bx[:, None]
        dy = q[None, :, 1] - by[:, None]
        ca, sa = np.cos(ang)[:, None], np.sin(ang)[:, None]
        px = dx * ca - dy * sa
        py = dx * sa + dy * ca + g.neutral_radius
        r = np.hypot(px, py)
        a = np.arctan2(px, py) * side
        out = np.full((ph.size, rad.size), np.inf)
        for i in range(ph.size):
            order = np.argsort(r[i])
            ri, ai = r[i][order], a[i][order]
            ok = (rad >= ri[0]) & (rad <= ri[-1])
            out[i, ok] = np.interp(rad[ok], ri, ai)
        return out

    radii = np.asarray(radii, dtype=float)
    z = angles(phi, radii)
    best = np.argmin(z, axis=0)
    res = z[best, np.arange(radii.size)]
    width = float(np.max(np.diff(phi)))
    phib = phi[best]
    for _ in range(4):
        offs = np.linspace(-width, width, 21)
        for k in range(radii.size):
            zz = angles(phib[k] + offs, radii[k : k + 1])[:, 0]
            j = int(np.argmin(zz))
            if zz[j] < res[k]:
                res[k], phib[k] = zz[j], phib[k] + offs[j]
        width /= 10
    return res


def dcta_reciprocity(preset: str = "dcta-100-102", section: int = 3) -> tuple[float, float, int]:
    """(max |envelope - brute-force sweep|, max |regenerated FS - original FS|, points), mm.

    Both over the envelope points of the main contact zone (|phi| < 20 deg) of ``section`` on
    the active flanks: without the last micrometre of arc at either end of the FS flank and of
    the CS flank (its tip and root circles), where a corner, not a flank, makes the contact and
    the boundary generated there is the corner's own path.
    """
    p = load_preset(preset)
    r = design(p)
    s = r.section(section)
    g = r.geometry
    env = s.envelope[1]
    fl = fs_flanks(g, g.rf1)[1]
    main = (
        (np.abs(env.phi) < math.radians(20))
        & (env.t > fl.t_min + 1e-3)
        & (env.t < fl.t_max - 1e-3)
        & (env.radius > s.profile.tip_radius + 1e-3)
        & (env.radius < s.profile.root_radius - 1e-3)
    )
    t, rad_cs, ang_cs = env.t[main], env.radius[main], env.angle[main]
    curve = section_curve(p, s.w0, position=s.axial_position)
    lo, hi = float(env.phi[main].min()), float(env.phi[main].max())
    phi = np.linspace(lo - 0.02, hi + 0.02, 20000)
    zmax = swept_boundary(curve, g, rad_cs, t, phi)
    dev_env = float(np.max(np.abs(rad_cs * (zmax - ang_cs))))
    every = max(1, t.size // 150)  # the inverse sweep is the slow part: every k-th point
    t = t[::every]
    r_fs, a_fs = fl.polar(t)
    phi2 = np.linspace(lo - 0.02, hi + 0.02, 2000)
    regen = regenerate_flexspline(curve, s.profile, g, r_fs, phi2, cs_samples=2500)
    dev_fs = float(np.max(np.abs(r_fs * (regen - a_fs))))
    return dev_env, dev_fs, int(main.sum())
