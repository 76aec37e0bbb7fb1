"""Independent references of the verification cases, computed without the envelope solver's
own machinery: a rigid gear pair (closed form), the brute-force swept boundary of many sampled
FS positions, the FS regenerated from the CS, and DCTA reciprocity."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..conjugate.envelope import solve_envelope
from ..conventions import FloatArray
from ..design import design, fs_flanks, section_curve
from ..fitting.involute_fit import fit_involute_flank
from ..geometry.gear import GearGeometry
from ..geometry.involute import cs_space_half_angle
from ..io.config import load_preset
from ..kinematics.motion import wg_angle
from ..kinematics.neutral_curve import NeutralCurve, RigidCircle
from ..params import DesignParams

__all__ = [
    "rigid_pair_case",
    "swept_boundary",
    "envelope_vs_brute_force",
    "regenerate_flexspline",
    "dcta_reciprocity",
]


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
