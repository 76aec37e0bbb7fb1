"""Backlash of the FS teeth in their CS spaces against the material angle phi.

**Definition.**  For the FS tooth at material angle phi (every tooth pair reaches the same
relative position at the same phi, see :mod:`strainwave.conventions`) and one flank side, the
backlash is the signed minimum normal clearance between the FS flank and the CS flank of the
space the tooth sits in, over the radii where both exist (``ra2 <= R <= rf2``)::

    j(phi) = min_R  r_b2 * (eta(R) - zeta_FS(R, phi))

with ``eta`` the CS space half angle and ``zeta_FS`` the FS flank's angle from the space axis at
radius R.  ``r_b2 * delta`` is the normal distance between two involutes of the CS base circle
turned by delta against each other, i.e. the exact normal distance from the FS point to the CS
involute.  Negative values are interference (overlap of material at that radius).  A tooth whose
flank never reaches the CS tip circle is **disengaged** (``j = +inf``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..conventions import FloatArray, radii_increase_by_bound, rotate
from ..geometry.involute import inv
from ..kinematics.motion import tooth_to_cs, tooth_to_cs_xy, wg_angle
from ..kinematics.neutral_curve import CurveFrame, NeutralCurve

__all__ = [
    "CSProfile",
    "CircularSplineProfile",
    "backlash_curves",
    "flank_in_space",
    "intervals_where",
    "engaged_pairs",
]


class CSProfile(Protocol):
    """What the analysis needs of a CS tooth space (involute or the conjugate itself)."""

    @property
    def tip_radius(self) -> float:
        """CS tip (inner) circle radius, mm."""
        ...

    @property
    def root_radius(self) -> float:
        """CS root (outer) circle radius, mm."""
        ...

    @property
    def base_radius(self) -> float:
        """Base circle radius of the CS involute, mm (nan for a non-involute flank)."""
        ...

    @property
    def pressure_angle(self) -> float:
        """Standard pressure angle alpha0, rad."""
        ...

    def half_angle(self, radius: FloatArray, side: int) -> FloatArray:
        """Half angle eta(R) of the space on flank ``side`` at ``radius`` (rad)."""
        ...

    def normal_factor(self, radius: FloatArray, side: int) -> FloatArray:
        """Normal distance per unit half angle at ``radius`` (mm/rad).

        A profile may also offer ``gap_terms(radius, side)``, returning both this and
        :meth:`half_angle` from one evaluation; the backlash kernel then uses it."""
        ...

    def theta2(self, side: int) -> float:
        """Half angle of the space on flank ``side`` (+1 right, -1 left), rad."""
        ...

    @property
    def theta2_right(self) -> float:
        """Half angle of the space on the right flank, rad."""
        ...

    @property
    def theta2_left(self) -> float:
        """Half angle of the space on the left flank, rad."""
        ...


@dataclass(frozen=True)
class CircularSplineProfile:
    """An involute CS tooth space of one section: half angles per flank, tip / root radii.

    Lengths in mm, angles in rad.
    """

    theta2_right: float
    theta2_left: float
    tip_radius: float
    root_radius: float
    base_radius: float
    pressure_angle: float
    tip_relief: float = 0.0
    tip_relief_length: float = 0.0

    def theta2(self, side: int) -> float:
        """Half angle of the space on flank ``side`` (+1 right, -1 left), rad."""
        return self.theta2_right if side > 0 else self.theta2_left

    def normal_factor(self, radius: FloatArray, side: int) -> FloatArray:
        """Normal distance per unit angle at R: the base radius (involutes are parallel)."""
        return np.full(np.shape(radius), self.base_radius)

    def half_angle(self, radius: FloatArray, side: int) -> FloatArray:
        """eta(R) of the flank on ``side`` (rad), for R >= base radius (tip relief included)."""
        t = np.sqrt(np.maximum((np.asarray(radius) / self.base_radius) ** 2 - 1.0, 0.0))
        eta = self.theta2(side) + float(inv(self.pressure_angle)) - (t - np.arctan(t))
        if self.tip_relief > 0.0:
            eta = eta + self.relief(radius) / self.base_radius
        return eta

    @property
    def relief_start_radius(self) -> float:
        """Radius where the tip relief begins (mm): roll length ``tip_relief_length`` beyond the
        tip circle's (the tip radius itself when there is no relief)."""
        if self.tip_relief <= 0.0:
            return self.tip_radius
        rb = self.base_radius
        roll = math.sqrt(max(self.tip_radius**2 - rb * rb, 0.0)) + self.tip_relief_length
        return math.sqrt(roll * roll + rb * rb)

    def relief(self, radius: FloatArray) -> FloatArray:
        """Tip relief at ``radius`` (mm, >= 0): the material removed normal to the involute,
        ``C_a (1 - (L(R) - L(r_a2)) / L_a)`` for ``L(R) - L(r_a2) < L_a`` and 0 beyond, with the
        roll length ``L(R) = sqrt(R^2 - r_b2^2)`` (a linear tip relief: a straight line in the
        profile chart, a chamfer of the involute).  The relieved flank lies at exactly this
        normal distance from the fitted involute at each of its radii."""
        r = np.asarray(radius, dtype=float)
        if self.tip_relief <= 0.0:
            return np.zeros(np.shape(r))
        rb = self.base_radius
        roll = np.sqrt(np.maximum(r * r - rb * rb, 0.0))
        roll_tip = math.sqrt(max(self.tip_radius**2 - rb * rb, 0.0))
        u = (roll - roll_tip) / self.tip_relief_length
        return np.asarray(self.tip_relief * np.clip(1.0 - u, 0.0, None))


def backlash_curves(
    curve: NeutralCurve,
    flank: Any,
    phi: FloatArray,
    z1: int,
    z2: int,
    profiles: list[CSProfile],
    samples: int,
    frame: CurveFrame | None = None,
) -> FloatArray:
    """Backlash j(phi) of one flank against several CS profiles.

    Parameters
    ----------
    curve : neutral curve of the section.
    flank : the FS flank in S1 over its whole involute (root to tip), ``side`` +-1.
    phi : (n,) rad, material angles.
    profiles : CS profiles to test (e.g. the spatial section profile and the planar one).
    samples : points on the flank.
    frame : ``curve.frame(phi)`` when the caller has it already (both flanks of a section
        share it).

    Returns
    -------
    (len(profiles), n) mm; ``+inf`` where the tooth is disengaged.

    Notes
    -----
    The same gap as :func:`flank_in_space` gives, evaluated in the tooth's axis frame: a flank
    point ``p`` lies at ``R(a) (p + B')`` with ``B'`` the tooth's base point turned back by the
    axis angle ``a``, so its radius is ``|p + B'|`` and its polar angle ``a + angle(p + B')``
    (two passes over the samples instead of eight).  Radii are compared squared.  Positions go
    in blocks of :data:`BLOCK_ROWS`; where every row of a block is radially monotone (the FS
    flank always is in practice) the block is evaluated only over the columns of its rows' CS
    bands (one more each side) and the tip / root circle crossings follow from each row's first
    sample beyond the circle; other blocks take every column and find crossings one by one.
    The result equals the CS-frame evaluation to rounding (1e-12 mm; the old kernel is kept
    verbatim in tests/test_speed_invariance.py).  Against a conjugate CS a row minimum up to
    :data:`CORNER_CAP` is also compared with the distance to the CS flank's top corner
    (:func:`_corner_gap`), where the tangent-line gap overstates the clearance.
    """
    phi = np.asarray(phi, dtype=float)
    out = np.full((len(profiles), phi.size), np.inf)
    side = flank.side
    t = flank.samples(samples)
    frame = curve.frame(phi) if frame is None else frame
    tip = min(p.tip_radius for p in profiles)
    root = max(p.root_radius for p in profiles)
    pts = flank.points(t)
    placed = _placed_base(frame, wg_angle(phi, z1, z2), pts[-1], z2, tip)
    if placed is None:
        return out
    idx, ux, uy, offset = placed
    px, py = pts[:, 0], pts[:, 1]
    m = t.size
    for a in range(0, idx.size, BLOCK_ROWS):
        b = min(a + BLOCK_ROWS, idx.size)
        bux, buy = ux[a:b], uy[a:b]
        # every row's radii increase (the general rule): by a bound on the block's tooth
        # offsets when it proves it, else sample by sample over every column
        monotone = radii_increase_by_bound(px, py, bux, buy)
        s0, s1 = _band_columns(px, py, bux, buy, tip, root) if monotone else (0, m)
        u = px[None, s0:s1] + bux[:, None]
        v = py[None, s0:s1] + buy[:, None]
        r2 = u * u + v * v
        monotone = monotone or bool(np.all(r2[:, 1:] > r2[:, :-1]))
        lo, hi = 0, m  # the columns of the block's CS band, one more each side
        if monotone:  # each row's samples below a circle are a prefix: count columns
            # (the columns before s0 lie below the tip circle in every row, those from s1 on
            # beyond the root circle: the same counts as over every column)
            reach = (r2 >= tip * tip).any(axis=0)  # columns some row has beyond the tip
            lo = max(s0 + (int(np.argmax(reach)) if reach.any() else m - s0) - 1, 0)
            hi = min(s0 + int(np.count_nonzero((r2 <= root * root).any(axis=0))) + 1, m)
            u, v, r2 = u[:, lo - s0 : hi - s0], v[:, lo - s0 : hi - s0], r2[:, lo - s0 : hi - s0]
        zeta = np.arctan2(u, v)
        zeta += offset[a:b, None]
        if side < 0:
            np.negative(zeta, out=zeta)
        out[:, idx[a:b]] = _window_min(profiles, side, r2, zeta, t[lo:hi], monotone)
    return out


def _band_columns(
    px: FloatArray, py: FloatArray, ux: FloatArray, uy: FloatArray, tip: float, root: float
) -> tuple[int, int]:
    """Columns ``s0:s1`` of the flank samples ``(px, py)`` that hold the CS band of every row of
    a block whose rows' radii increase (rows: the samples offset by ``(ux[i], uy[i])``).

    A bound over the box of the offsets: before ``s0`` no row reaches ``0.999999999 tip``, from
    ``s1`` on every row lies beyond ``1.000000001 root`` (rounding is ~1e-16 of a squared radius),
    and column ``s0`` is the one before the first that may reach the tip (the window of
    :func:`backlash_curves` starts there).  Each row's last sample lies beyond the tip (the
    positions are chosen so), so some column of ``s0:s1`` reaches it."""
    m = px.size
    xs = (px + float(ux.min()), px + float(ux.max()))
    ys = (py + float(uy.min()), py + float(uy.max()))
    big = np.maximum(xs[0] ** 2, xs[1] ** 2) + np.maximum(ys[0] ** 2, ys[1] ** 2)
    small_x = np.where((xs[0] <= 0.0) & (xs[1] >= 0.0), 0.0, np.minimum(xs[0] ** 2, xs[1] ** 2))
    small_y = np.where((ys[0] <= 0.0) & (ys[1] >= 0.0), 0.0, np.minimum(ys[0] ** 2, ys[1] ** 2))
    may_reach = big >= tip * tip * (1.0 - 1e-9)
    may_be_below = small_x + small_y <= root * root * (1.0 + 1e-9)
    c_lo = int(np.argmax(may_reach)) if may_reach.any() else m - 1
    c_hi = int(m - 1 - np.argmax(may_be_below[::-1])) if may_be_below.any() else -1
    return max(c_lo - 1, 0), min(c_hi + 2, m)


# rows per block of the backlash evaluation: a block's arrays stay in the core's cache and its
# column window is the union of its rows' CS bands (47 % of the samples for seed-L80)
BLOCK_ROWS = 512


def _window_min(
    profiles: list[CSProfile],
    side: int,
    r2: FloatArray,
    zeta: FloatArray,
    t: FloatArray,
    monotone: bool,
) -> FloatArray:
    """Backlash of one block of positions against each profile from the squared radii ``r2``
    and the angles ``zeta`` of the flank samples ``t``: a window of the flank's samples whose
    first column lies below every profile's tip circle (or is the flank's first sample) and
    whose last above every root circle (or is its last), so that each row's band and its circle
    crossings lie inside it.  ``monotone``: every row's radii increase along the flank."""
    out = np.empty((len(profiles), r2.shape[0]))
    r: FloatArray | None = None  # radii, only where a profile needs them
    inv_r: dict[float, FloatArray] = {}  # involute function of every radius, per base circle
    for k, prof in enumerate(profiles):
        same = [i for i in range(k) if profiles[i] is prof]
        if same:  # one profile given twice (a variant against the planar CS on both counts)
            out[k] = out[same[0]]
            continue
        if isinstance(prof, CircularSplineProfile):
            rb = prof.base_radius
            if rb not in inv_r:
                tt = np.sqrt(np.maximum(r2 * (1.0 / (rb * rb)) - 1.0, 0.0))
                inv_r[rb] = tt - np.arctan(tt)
            delta = np.subtract(prof.theta2(side) + float(inv(prof.pressure_angle)), inv_r[rb])
            delta -= zeta
            delta *= rb  # (theta2 + inv(alpha) - inv(R) - zeta) rb, in place
        else:
            r = np.sqrt(r2) if r is None else r
            terms = getattr(prof, "gap_terms", None)  # both from one evaluation, if offered
            eta, nf = (
                terms(r, side)
                if terms is not None
                else (prof.half_angle(r, side), prof.normal_factor(r, side))
            )
            delta = np.subtract(eta, zeta)
            delta *= nf  # (eta - zeta) * nf, one temporary fewer
        if isinstance(prof, CircularSplineProfile) and prof.tip_relief > 0.0:
            r = np.sqrt(r2) if r is None else r
            out[k] = _relieved_min(prof, r, delta, t)
            continue
        inside = (r2 >= prof.tip_radius**2) & (r2 <= prof.root_radius**2)
        best = _refined_min(np.where(inside, delta, np.inf), t)
        # add the exact crossings of the tip and root circles (linear interpolation)
        for bound in (prof.tip_radius, prof.root_radius):
            if monotone:  # one crossing per row at most, after the row's last sample below
                above = r2 >= bound * bound
                n_below = np.argmax(above, axis=1)
                n_below[~above[:, -1]] = r2.shape[1]
                rows = np.nonzero((n_below > 0) & (n_below < r2.shape[1]))[0]
                cols = n_below[rows] - 1
            else:
                below = r2 < bound * bound
                rows, cols = np.nonzero(below[:, :-1] != below[:, 1:])
            if rows.size:
                r0, r1 = np.sqrt(r2[rows, cols]), np.sqrt(r2[rows, cols + 1])
                w = (bound - r0) / (r1 - r0)
                d = delta[rows, cols] * (1 - w) + delta[rows, cols + 1] * w
                np.minimum.at(best, rows, d)
        corner = getattr(prof, "corner", None)  # a conjugate CS: its flank's top corner
        top = corner(side) if corner is not None else None
        if top is not None:
            r = np.sqrt(r2) if r is None else r
            _corner_gap(best, r, zeta, inside, t, top, monotone)
        out[k] = best
    return out


CORNER_CAP = 0.05
"""mm: row minima up to this are compared with the distance to a conjugate CS flank's corner
(:func:`_corner_gap`); larger ones (teeth far out of mesh) keep the tangent-line gap."""


def _corner_gap(
    best: FloatArray,
    r: FloatArray,
    zeta: FloatArray,
    inside: np.ndarray,
    t: FloatArray,
    corner: tuple[float, float],
    monotone: bool,
) -> None:
    """In place: each positive row minimum ``best`` lowered to the distance of the row's flank
    samples within the CS radii to the CS flank's corner ``(radius, half angle)``, where that
    is smaller (refined by the parabola through the closest sample and its neighbours).

    The gap ``(eta - zeta) nf`` is the distance to the CS flank's tangent at the sample's own
    radius.  Where the swept boundary (the path of the FS tip corner) meets the radial
    continuation to the root circle, the CS flank turns by about a right angle, and an FS tip
    passing just below that corner is closer to the corner point than to the flank at its own
    radius: 5.85 instead of 7.67 um for the tooth beside the major axis of s-tooth-100-102
    (section 5), the distance a brute-force minimisation and the solids give.  A row whose
    samples all lie further from the corner's radius than its minimum is left alone (the
    distance to the corner is at least that radial distance), and so is a row whose minimum
    exceeds :data:`CORNER_CAP` (a tooth far out of mesh)."""
    rc, ec = corner
    hi = r[:, -1] if monotone else r.max(axis=1)
    lo = r[:, 0] if monotone else r.min(axis=1)
    lower = np.maximum(np.maximum(rc - hi, lo - rc), 0.0)
    rows = np.nonzero((best > 0.0) & (best <= CORNER_CAP) & (lower < best))[0]
    if rows.size == 0:
        return
    rr = r[rows]
    c0 = 0  # samples further than CORNER_CAP below the corner cannot come closer than `best`
    if monotone:  # ... and on increasing rows they are a prefix of every row
        reach = (rr >= rc - CORNER_CAP).any(axis=0)
        c0 = max(int(np.argmax(reach)) - 1, 0) if reach.any() else rr.shape[1]
    if c0 >= rr.shape[1]:
        return
    rr, zz = rr[:, c0:], zeta[rows, c0:]
    d2 = rr * rr + rc * rc - 2.0 * rc * rr * np.cos(zz - ec)
    d = np.sqrt(np.maximum(d2, 0.0))
    d[~inside[rows, c0:]] = np.inf  # the flank clearance counts the FS points within the CS radii
    best[rows] = np.minimum(best[rows], _refined_min(d, t[c0:]))


def _placed_base(
    frame: CurveFrame, phi_h: FloatArray, tip: FloatArray, z2: int, r_min_tip: float
) -> tuple[np.ndarray, FloatArray, FloatArray, FloatArray] | None:
    """Each position's tooth base point in the tooth's axis frame (see
    :func:`backlash_curves`): ``(idx, ux, uy, offset)`` for the positions ``idx`` whose flank
    tip point ``tip`` lies beyond ``r_min_tip``, a flank point ``p`` then sitting at radius
    ``|p + (ux, uy)|`` (mm) and at the angle ``offset + atan2(p_x + ux, p_y + uy)`` from the
    axis of the CS space the tooth sits in (rad).  None when no position reaches ``r_min_tip``."""
    ang = phi_h + frame.normal_angle
    c, s = np.cos(ang), np.sin(ang)
    bx, by = rotate(frame.point[:, 0], frame.point[:, 1], phi_h)  # the tooth's base point
    ux, uy = bx * c - by * s, bx * s + by * c  # ... turned back by the tooth axis angle
    tx, ty = tip[0] + ux, tip[1] + uy
    idx = np.nonzero(tx * tx + ty * ty > r_min_tip * r_min_tip)[0]
    if idx.size == 0:
        return None
    # which space the tooth sits in: nearest to the tooth's neutral point
    centre = phi_h[idx] + frame.polar_angle[idx]
    space = np.round(centre * z2 / (2 * math.pi))
    return idx, ux[idx], uy[idx], ang[idx] - (2 * math.pi / z2) * space


def flank_in_space(
    curve: NeutralCurve,
    flank: Any,
    phi: FloatArray,
    z1: int,
    z2: int,
    t: FloatArray,
    r_min_tip: float,
) -> tuple[np.ndarray, FloatArray, FloatArray] | None:
    """The FS flank samples ``t`` of the tooth at each ``phi`` in the CS frame, in polar form
    about the axis of the CS space the tooth sits in (the one nearest its neutral point).

    Returns ``(idx, r, zeta)``: the indices into ``phi`` of the positions whose flank tip lies
    beyond ``r_min_tip`` (the others are disengaged), and the radius (mm) and the angle from
    the space axis towards the flank's side (rad) of every sample, each ``(len(idx), t.size)``;
    None when no position reaches ``r_min_tip``.  ``r_b2 * (eta(R) - zeta)`` is the gap of an
    involute CS flank at each sample (:func:`backlash_curves` takes its minimum).
    """
    side = flank.side
    frame = curve.frame(phi)
    phi_h = wg_angle(phi, z1, z2)
    tip = tooth_to_cs(frame, phi_h, flank.points(t[-1:]))[:, 0]
    live = np.hypot(tip[:, 0], tip[:, 1]) > r_min_tip
    if not np.any(live):
        return None
    idx = np.nonzero(live)[0]
    fr = type(frame)(
        frame.point[idx], frame.d_point[idx], frame.normal_angle[idx], frame.d_normal_angle[idx]
    )
    xx, yy = tooth_to_cs_xy(fr, phi_h[idx], flank.points(t))  # (k, m) each
    r = np.hypot(xx, yy)
    zeta = np.arctan2(xx, yy)
    # which space the tooth sits in: nearest to the tooth's neutral point
    centre = phi_h[idx] + frame.polar_angle[idx]
    space = np.round(centre * z2 / (2 * math.pi))
    zeta = (zeta - (2 * math.pi / z2) * space[:, None]) * side
    return idx, r, zeta


def _relieved_min(
    prof: CircularSplineProfile, r: FloatArray, delta: FloatArray, t: FloatArray
) -> FloatArray:
    """Row minima of the gap to a tip-relieved involute, ``delta`` being the gap to the plain
    involute at the samples.  The relief has a kink where it starts (``relief_start_radius``),
    often within one flank sample of the tip circle: the minimum is refined separately on the
    plain part and on the relieved band (each smooth), and the crossings of the tip circle, the
    relief start and the root circle are added with the plain gap interpolated and the exact
    relief at that radius added."""
    rs = prof.relief_start_radius
    plain = np.where((r >= rs) & (r <= prof.root_radius), delta, np.inf)
    band = np.where((r >= prof.tip_radius) & (r < rs), delta + prof.relief(r), np.inf)
    best = np.minimum(_refined_min(plain, t), _refined_min(band, t))
    for bound, extra in ((prof.tip_radius, prof.tip_relief), (rs, 0.0), (prof.root_radius, 0.0)):
        below = r < bound
        rows, cols = np.nonzero(below[:, :-1] != below[:, 1:])
        if rows.size:
            r0, r1 = r[rows, cols], r[rows, cols + 1]
            w = (bound - r0) / (r1 - r0)
            d = delta[rows, cols] * (1 - w) + delta[rows, cols + 1] * w + extra
            np.minimum.at(best, rows, d)
    return best


def _refined_min(vals: FloatArray, t: FloatArray) -> FloatArray:
    """Row minima of ``vals`` sampled at ``t``, refined by the parabola through the smallest
    sample and its two neighbours (an interior minimum of a smooth gap is then found to third
    order in the sample spacing instead of second)."""
    i = np.argmin(vals, axis=1)
    rows = np.arange(vals.shape[0])
    best = vals[rows, i]
    ok = (i > 0) & (i < vals.shape[1] - 1)
    r, c = rows[ok], i[ok]
    y0, y1, y2 = vals[r, c - 1], vals[r, c], vals[r, c + 1]
    fin = np.isfinite(y0) & np.isfinite(y2)
    r, c, y0, y1, y2 = r[fin], c[fin], y0[fin], y1[fin], y2[fin]
    x0, x1, x2 = t[c - 1], t[c], t[c + 1]
    s01 = (y1 - y0) / (x1 - x0)
    s12 = (y2 - y1) / (x2 - x1)
    a = (s12 - s01) / (x2 - x0)
    good = a > 0
    xs = np.where(good, 0.5 * (x0 + x1) - s01 / np.where(good, 2 * a, 1.0), x1)
    xs = np.clip(xs, x0, x2)
    ys = y0 + s01 * (xs - x0) + a * (xs - x0) * (xs - x1)
    best[r] = np.where(good, np.minimum(ys, y1), y1)
    return best


def intervals_where(mask: np.ndarray, phi: FloatArray) -> list[tuple[float, float]]:
    """Contiguous runs of ``mask`` as (phi_lo, phi_hi) pairs (rad), in order."""
    m = np.asarray(mask, dtype=bool)
    if not m.any():
        return []
    d = np.diff(np.concatenate([[0], m.astype(np.int8), [0]]))
    starts = np.nonzero(d == 1)[0]
    ends = np.nonzero(d == -1)[0] - 1
    return [(float(phi[a]), float(phi[b])) for a, b in zip(starts, ends, strict=True)]


def pitch_offsets(z1: int, step: float) -> FloatArray:
    """Material angles of tooth 0 over one FS pitch ``2 pi / z1`` in steps of ``step`` (rad),
    the pitch itself excluded (it repeats offset 0): ``round(pitch / step)`` offsets.

    ``np.arange(0, pitch, step)`` would add a repeat when ``pitch / step`` rounds just above an
    integer (36.00000000000001 for a triple-wave seed drive)."""
    n = max(1, int(round(2 * math.pi / z1 / step)))
    return np.asarray(np.arange(n) * step, dtype=np.float64)


def engaged_pairs(
    meshing: np.ndarray, phi: FloatArray, z1: int, waves: int, offsets: FloatArray
) -> np.ndarray:
    """Number of tooth pairs meshing at each reference offset, over all waves.

    ``meshing`` is a boolean (n,) array over ``phi`` (one wave period, uniform step); the teeth
    at ``offset + 2 pi i / z1`` that fall in the period are counted and the count is multiplied
    by the number of waves (every wave repeats the same picture).
    """
    phi = np.asarray(phi, dtype=float)
    step = phi[1] - phi[0]
    pitch = 2 * math.pi / z1
    period = 2 * math.pi / waves
    per_wave = int(round(z1 / waves))
    i = np.arange(per_wave)
    pos = phi[0] + np.mod(np.asarray(offsets)[:, None] + i[None, :] * pitch - phi[0], period)
    j = np.clip(np.rint((pos - phi[0]) / step).astype(int), 0, phi.size - 1)
    return waves * np.asarray(meshing)[j].sum(axis=1)
