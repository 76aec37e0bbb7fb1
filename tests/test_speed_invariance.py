"""Speed-ups leave the numbers unchanged: each fast path against the version it replaced.

The reference functions here are the earlier implementations, kept verbatim (renamed), so that
the fast ones are compared bit for bit on real inputs of the design pipeline; the presets'
figures are pinned separately in tests/test_golden.py (1e-12 relative).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from strainwave import design, load_preset
from strainwave.conventions import FloatArray
from strainwave.errors import GeometryError
from strainwave.kinematics.motion import tooth_to_cs, wg_angle
from strainwave.kinematics.neutral_curve import NeutralCurve
from strainwave.tolerances import DEFAULT_TOLERANCES as _TOL

# --- the swept CS flank (conjugate/swept.py): every candidate flank placed whole -------------


def reference_swept_flank(
    curve: NeutralCurve,
    flank: object,
    z1: int,
    z2: int,
    radii: FloatArray,
    phi: FloatArray,
    flank_samples: int = 600,
) -> tuple[FloatArray, FloatArray]:
    """Boundary of the region swept by one FS flank at ``radii`` (CS frame, space 0).

    Returns ``(eta, reached)``: the largest angle towards the flank side reached at each radius
    (rad; refined by a parabola through the best sample and its neighbours in phi) and a mask
    of the radii the flank reaches at all.
    """
    radii = np.asarray(radii, dtype=float)
    z = _zeta_rows(curve, flank, z1, z2, phi, radii, flank_samples)
    best = np.argmax(z, axis=0)
    cols = np.arange(radii.size)
    eta = z[best, cols]
    reached = np.isfinite(eta)
    # refine each radius on finer local phi grids around its best sample (the maximum can sit
    # between samples, e.g. where only a narrow range of positions reaches that radius)
    phi_best = phi[best]
    width = float(np.max(np.diff(phi))) if phi.size > 1 else 1e-3
    for _ in range(3):
        offs = np.linspace(-width, width, 21)
        cand = phi_best[reached][:, None] + offs[None, :]  # (k, 21)
        zz = np.full(cand.shape, -np.inf)
        rr = radii[reached]
        for j in range(cand.shape[1]):
            zz[:, j] = _zeta_at(curve, flank, z1, z2, cand[:, j], rr, flank_samples)
        k = np.argmax(zz, axis=1)
        better = zz[np.arange(k.size), k]
        upd = better > eta[reached]
        idx = np.nonzero(reached)[0]
        eta[idx[upd]] = better[upd]
        phi_best[idx[upd]] = cand[np.arange(k.size), k][upd]
        width /= 10.0
    return eta, reached


def _transform(
    curve: NeutralCurve, flank: object, z1: int, z2: int, phi: FloatArray, flank_samples: int
) -> tuple[FloatArray, FloatArray]:
    side = flank.side  # type: ignore[attr-defined]
    t = flank.samples(flank_samples)  # type: ignore[attr-defined]
    frame = curve.frame(phi)
    phi_h = wg_angle(phi, z1, z2)
    x = tooth_to_cs(frame, phi_h, flank.points(t))  # type: ignore[attr-defined]
    r = np.hypot(x[..., 0], x[..., 1])
    centre = phi_h + frame.polar_angle
    space = np.round(centre * z2 / (2 * math.pi))
    zeta = (np.arctan2(x[..., 0], x[..., 1]) - (2 * math.pi / z2) * space[:, None]) * side
    if np.any(np.diff(r, axis=1) <= 0):
        raise GeometryError("the FS flank is not radially monotone in the CS frame")
    return r, zeta


def _zeta_rows(
    curve: NeutralCurve,
    flank: object,
    z1: int,
    z2: int,
    phi: FloatArray,
    radii: FloatArray,
    flank_samples: int,
) -> FloatArray:
    """(n_phi, n_radii) angle of the flank at each radius for each position (-inf: not reached)."""
    r, zeta = _transform(curve, flank, z1, z2, phi, flank_samples)
    return np.stack([_at_radii(r[i], zeta[i], radii) for i in range(phi.size)])


def _zeta_at(
    curve: NeutralCurve,
    flank: object,
    z1: int,
    z2: int,
    phi: FloatArray,
    radii: FloatArray,
    flank_samples: int,
) -> FloatArray:
    """Angle of the flank at ``radii[i]`` for position ``phi[i]`` (pairwise; -inf: not reached)."""
    r, zeta = _transform(curve, flank, z1, z2, phi, flank_samples)
    return np.array([_at_radii(r[i], zeta[i], radii[i : i + 1])[0] for i in range(phi.size)])


def _at_radii(r: FloatArray, zeta: FloatArray, radii: FloatArray) -> FloatArray:
    """The angle of one placed flank (radially increasing samples) at ``radii``; -inf where the
    flank does not reach."""
    out = np.full(radii.size, -np.inf)
    ok = (radii >= r[0]) & (radii <= r[-1])
    if ok.any():
        out[ok] = np.interp(radii[ok], r, zeta)
    return out


def _cheap_dcta():
    p = load_preset("dcta-100-102")
    return dataclasses.replace(
        p,
        analysis=dataclasses.replace(p.analysis, backlash_step=math.radians(0.2)),
        cup=dataclasses.replace(p.cup, section_count=2, reference_section=None),
    )


def test_swept_flank_bit_for_bit_against_placing_every_candidate_whole(monkeypatch):
    """Every boundary the DCTA pipeline asks for (node radii and graded extra radii, both
    flanks, both sections) equals the earlier per-candidate computation exactly."""
    import strainwave.conjugate.cs_profile as cs_profile
    from strainwave.conjugate.swept import SweptFlank

    calls = []

    class Recording(SweptFlank):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.args = args

        def boundary(self, radii):
            out = super().boundary(radii)
            calls.append((self.args, np.array(radii), (out[0].copy(), out[1].copy())))
            return out

    monkeypatch.setattr(cs_profile, "SweptFlank", Recording)
    design(_cheap_dcta())
    assert len(calls) >= 8
    for (curve, flank, z1, z2, phi), radii, (eta, reached) in calls:
        ref_eta, ref_reached = reference_swept_flank(curve, flank, z1, z2, radii, phi)
        assert np.array_equal(reached, ref_reached)
        assert np.array_equal(eta, ref_eta)  # bit for bit, -inf where not reached


def test_swept_flank_unsorted_radii_and_the_public_function():
    """swept_flank (the one-call form) and unsorted radii give the same numbers."""
    from strainwave.conjugate.section import flank_sampling
    from strainwave.conjugate.swept import SweptFlank, swept_flank
    from strainwave.design import section_curve

    p = _cheap_dcta()
    g = p.gear.geometry
    curve = section_curve(p, design(p).sections[0].w0)
    full = flank_sampling(p).full[1]
    phi = np.radians(np.linspace(-30.0, 30.0, 301))
    rng = np.random.default_rng(1)
    radii = rng.uniform(g.rf1, g.ra1 + 1.0, 40)
    ref = reference_swept_flank(curve, full, g.z1, g.z2, radii, phi)
    got = swept_flank(curve, full, g.z1, g.z2, radii, phi)
    assert np.array_equal(got[1], ref[1]) and np.array_equal(got[0], ref[0])
    sw = SweptFlank(curve, full, g.z1, g.z2, phi)
    order = np.argsort(radii)
    got2 = sw.boundary(radii[order])
    assert np.array_equal(got2[0], ref[0][order])


def test_swept_flank_refuses_a_flank_that_is_not_radially_monotone():
    from strainwave.conjugate.swept import SweptFlank

    class Folded:
        side = 1

        def samples(self, n):
            return np.linspace(0.0, 1.0, n)

        def points(self, t):
            return np.stack([0.1 * t, 50.0 + np.sin(6.0 * t)], axis=-1)

    from strainwave.design import section_curve

    p = _cheap_dcta()
    curve = section_curve(p, 1.0)
    with pytest.raises(GeometryError):
        SweptFlank(curve, Folded(), 100, 102, np.radians(np.linspace(-5, 5, 11)))


# --- the backlash maps (analysis/backlash.py): the CS-frame evaluation it replaced ------------


def reference_backlash_curves(curve, flank, phi, z1, z2, profiles, samples):
    """The backlash kernel before issue 11's second pass, verbatim: every flank sample placed
    in the CS frame (:func:`flank_in_space`), radii by ``hypot``, circle crossings found one by
    one, the tip-relieved profile by ``_relieved_min``."""
    from strainwave.analysis.backlash import (
        CircularSplineProfile,
        _refined_min,
        _relieved_min,
        flank_in_space,
    )
    from strainwave.geometry.involute import inv

    phi = np.asarray(phi, dtype=float)
    out = np.full((len(profiles), phi.size), np.inf)
    side = flank.side
    t = flank.samples(samples)
    placed = flank_in_space(curve, flank, phi, z1, z2, t, min(p.tip_radius for p in profiles))
    if placed is None:
        return out
    idx, r, zeta = placed
    for k, prof in enumerate(profiles):
        if isinstance(prof, CircularSplineProfile):
            rb = prof.base_radius
            tt = np.sqrt(np.maximum((r / rb) ** 2 - 1.0, 0.0))
            delta = (
                prof.theta2(side) + float(inv(prof.pressure_angle)) - (tt - np.arctan(tt)) - zeta
            ) * rb
            if prof.tip_relief > 0.0:
                out[k, idx] = _relieved_min(prof, r, delta, t)
                continue
        else:
            delta = (prof.half_angle(r, side) - zeta) * prof.normal_factor(r, side)
        inside = (r >= prof.tip_radius) & (r <= prof.root_radius)
        best = _refined_min(np.where(inside, delta, np.inf), t)
        for bound in (prof.tip_radius, prof.root_radius):
            below = r < bound
            rows, cols = np.nonzero(below[:, :-1] != below[:, 1:])
            if rows.size:
                r0, r1 = r[rows, cols], r[rows, cols + 1]
                w = (bound - r0) / (r1 - r0)
                d = delta[rows, cols] * (1 - w) + delta[rows, cols + 1] * w
                np.minimum.at(best, rows, d)
        out[k, idx] = best
    return out


@pytest.mark.parametrize(
    "name, tol_mm",
    [
        ("seed-L80", 1e-12),
        ("seed-L50", 1e-12),
        ("seed-L80-four-roller", 1e-12),
        ("s-tooth-100-102", 1e-9),
    ],
)
def test_backlash_kernel_equals_the_cs_frame_evaluation(name, tol_mm, preset_result, monkeypatch):
    """Every section, both flanks, spatial and planar CS (and a tip-relieved CS on seed-L80):
    the same disengaged positions and backlash to 1e-12 mm (the coordinates are ~50 mm, their
    rounding 7e-15 mm; the kernel works in the tooth's axis frame, so it rounds differently).
    The S tooth's conjugate CS gets 1e-9 mm: its half angle eta(R) is steep where the flank
    turns into the root fillet, which multiplies a one-ulp change of a radius (its largest
    difference, 1.9e-10 mm, is at a gap of 0.09 mm, far from contact).  The reference is the
    tangent-line gap, so the distance to a conjugate CS's corner (added later, tested against
    brute force in tests/test_backlash_corner.py) is left out here."""
    from strainwave.analysis import backlash as bl
    from strainwave.analysis.backlash import backlash_curves

    monkeypatch.setattr(bl, "_corner_gap", lambda *a: None)
    from strainwave.conjugate.section import flank_sampling
    from strainwave.kinematics.section import wg_angle_grid

    r = preset_result(name)
    p, g = r.params, r.geometry
    phi, _ = wg_angle_grid(g.wave_count, p.analysis.backlash_step)
    samp = flank_sampling(p)
    worst, compared = 0.0, 0
    for s, curve in zip(r.sections, r.curves, strict=True):
        profs = [s.profile, r.planar.profile]
        if name == "seed-L80":
            profs.append(dataclasses.replace(s.profile, tip_relief=0.005, tip_relief_length=0.06))
        for side in (1, -1):
            fl = samp.full[side]
            want = reference_backlash_curves(curve, fl, phi, g.z1, g.z2, profs, samp.n_backlash)
            got = backlash_curves(curve, fl, phi, g.z1, g.z2, profs, samp.n_backlash)
            assert np.array_equal(np.isfinite(got), np.isfinite(want))
            f = np.isfinite(want)
            compared += int(f.sum())
            worst = max(worst, float(np.max(np.abs(got[f] - want[f]), initial=0.0)))
    assert compared > 1000
    assert worst < tol_mm, f"{name}: max |diff| {worst:.3e} mm"


# --- the envelopes of all sections in one root-finder call (conjugate/envelope.py) -----------


@pytest.mark.parametrize("name", ["seed-L80", "seed-L80-four-roller", "s-tooth-100-102"])
def test_section_envelopes_equal_one_solve_per_section(name):
    """One root-finder call for every section gives the roots, points, residuals and iteration
    counts of one call per section, bit for bit (Chandrupatla's iterations are per element)."""
    from strainwave.conjugate.section import both_envelopes, flank_sampling, section_envelopes
    from strainwave.kinematics.section import section_curve, section_deformations
    from strainwave.tolerances import DEFAULT_TOLERANCES as tol

    p = load_preset(name)
    g = p.gear.geometry
    pos, w0s = section_deformations(p)
    samp = flank_sampling(p)
    curves = [section_curve(p, w, tol, pos[k]) for k, w in enumerate(w0s)]
    many = section_envelopes(curves, samp, g, tol, [f"s{k}" for k in range(len(curves))])
    for env, curve in zip(many, curves, strict=True):
        one = both_envelopes(curve, samp.active, samp.t_active, g, tol)
        for side in (1, -1):
            a, b = env[side], one[side]
            for f in ("t", "phi", "points", "all_roots"):
                assert np.array_equal(getattr(a, f), getattr(b, f)), f
            assert (a.residual, a.iterations, a.success) == (b.residual, b.iterations, b.success)


def test_section_envelopes_name_the_section_without_contact():
    from strainwave.conjugate.section import flank_sampling, section_envelopes
    from strainwave.errors import DesignError
    from strainwave.kinematics.neutral_curve import RigidCircle
    from strainwave.kinematics.section import section_curve, section_deformations
    from strainwave.tolerances import DEFAULT_TOLERANCES as tol

    p = load_preset("seed-L80")
    g = p.gear.geometry
    pos, w0s = section_deformations(p)
    good = section_curve(p, w0s[0], tol, pos[0])
    rigid = RigidCircle(good.neutral_radius, 0.0)  # an undeformed FS never meets the CS
    with pytest.raises(DesignError, match="^second: no conjugate contact"):
        section_envelopes([good, rigid], flank_sampling(p), g, tol, ["first", "second"])


def test_batched_fs_shift_and_kinematics_spread_equal_one_section_at_a_time():
    """The FS-shift secants run side by side and the other-model envelopes of all sections in
    one call give each section what it gets alone (x1, iterations, theta2; spread), bit for bit."""
    from strainwave.conjugate.compensation import (
        flexspline_shift_section,
        flexspline_shift_sections,
    )
    from strainwave.conjugate.section import flank_sampling, kinematics_spread, kinematics_spreads

    r = design(load_preset("seed-L80"), extras=False)
    p = r.params
    samp = flank_sampling(p)
    curves = r.curves[::4]  # sections 1, 5, 9
    names = [f"section {k}" for k in (1, 5, 9)]
    many = flexspline_shift_sections(p, curves, r.planar.profile, _TOL, names)
    for c, name, got in zip(curves, names, many, strict=True):
        alone = flexspline_shift_section(p, c, r.planar.profile, _TOL, name)
        assert (got["x1"], got["iterations"]) == (alone["x1"], alone["iterations"])
        assert got["fit"][1].theta2 == alone["fit"][1].theta2
    assert [d["iterations"] > 0 for d in many] == [True, False, True]  # S5 is the reference
    secs = r.sections[::4]
    w0s, pos, profs = (
        [s.w0 for s in secs],
        [s.axial_position for s in secs],
        [s.profile for s in secs],
    )
    spreads = kinematics_spreads(p, w0s, pos, samp, profs, _TOL)
    for k, s in enumerate(secs):
        assert spreads[k] == kinematics_spread(p, s.w0, s.axial_position, samp, s.profile, _TOL)


@pytest.mark.parametrize("name", ["seed-L80", "seed-L80-four-roller", "seed-L80-measured"])
def test_length_integral_speed_equals_the_frame_derivative(name):
    """The first-order curve's dP/dphi computed alone (for the inextensibility integral) is the
    frame's d_point bit for bit, so the reported error is unchanged."""
    from strainwave.kinematics.neutral_curve import FirstOrderCurve
    from strainwave.kinematics.section import section_curve, section_deformations

    p = load_preset(name)
    pos, w0s = section_deformations(p)
    curve = section_curve(p, w0s[0], _TOL, pos[0])
    if not isinstance(curve, FirstOrderCurve):
        pytest.skip(f"{name}: {type(curve).__name__}")
    phi = np.linspace(-math.pi, math.pi, 20001)
    assert np.array_equal(curve._d_point(phi), curve.frame(phi).d_point)
    dp = curve.frame(phi).d_point
    speed = np.hypot(dp[:, 0], dp[:, 1])
    length = float(np.sum((speed[1:] + speed[:-1]) / 2.0 * np.diff(phi)))
    assert curve.length_error() == length / (2 * math.pi * curve.neutral_radius) - 1.0
