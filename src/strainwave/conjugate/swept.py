"""The CS flank as the conjugate itself (for non-involute FS teeth such as DCTA).

The zero-backlash CS flank at radius R is the boundary of the region swept by the FS flank:
``eta(R) = max over tooth positions of zeta_FS(R, phi)``.  Where the envelope exists this *is*
the envelope; beyond it the boundary is the path of the FS tip corner, which completes the
flank towards the CS root exactly as a generating cutter would.  Above the highest radius the
FS reaches, the flank continues radially to the root circle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.interpolate import PchipInterpolator, PPoly

from ..conventions import FloatArray, radii_increase_by_bound, rotate
from ..errors import GeometryError
from ..kinematics.motion import wg_angle
from ..kinematics.neutral_curve import NeutralCurve

__all__ = ["ConjugateProfile", "SweptFlank", "swept_flank"]


def swept_flank(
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
    of the radii the flank reaches at all.  :class:`SweptFlank` does the same and keeps the
    placed flanks for further radii.
    """
    return SweptFlank(curve, flank, z1, z2, phi, flank_samples).boundary(radii)


try:  # np.interp's compiled kernel (np.interp is this call after its checks of dtype and shape)
    from numpy._core.multiarray import interp as _interp
except ImportError:  # pragma: no cover - another numpy layout
    _interp = np.interp

_BLOCK = 32768
"""Placed flank samples per block of rows (a few arrays of this size stay in cache)."""

_STEPS = 3
"""Moves of one sample from the guessed bracket before a pair is bisected (see
:meth:`SweptFlank._at_pairs`)."""

_PAD = 8
"""Sample columns placed beyond those a block needs, each side (see :meth:`SweptFlank._block`)."""


class SweptFlank:
    """One FS flank placed at every position ``phi`` (CS frame, space 0), for
    :meth:`boundary` at any radii.

    At construction each position's placement (tooth origin, rotation, space) is computed, the
    radius of the flank's first and last sample at each position, and the flank is checked to
    be radially monotone at every position (:meth:`_check_monotone`).  The placed samples
    themselves (radius and angle) are computed when :meth:`boundary` needs them, per block of
    positions and only over the columns of samples the asked radii lie between (about half of
    them for the DCTA preset; a later call needing more extends the block), with the same
    arithmetic as placing every sample: the same numbers.  The local refinement of
    :meth:`boundary` evaluates each (position, radius) pair it needs on its own: the bracketing
    flank samples are found by bisection on the sample index (about a dozen placed points per
    pair instead of ``flank_samples``) and interpolated exactly as ``np.interp`` does, so the
    result is bit for bit that of placing every candidate flank whole (the way it was once
    computed; tests/test_speed_invariance.py keeps that version as the reference).
    """

    def __init__(
        self,
        curve: NeutralCurve,
        flank: object,
        z1: int,
        z2: int,
        phi: FloatArray,
        flank_samples: int = 600,
    ) -> None:
        self.curve, self.z1, self.z2 = curve, z1, z2
        self.phi = np.asarray(phi, dtype=float)
        self.side = int(flank.side)  # type: ignore[attr-defined]
        t = flank.samples(flank_samples)  # type: ignore[attr-defined]
        pts: FloatArray = np.asarray(flank.points(t), dtype=np.float64)  # type: ignore[attr-defined]
        self._px = np.ascontiguousarray(pts[:, 0])
        self._py = np.ascontiguousarray(pts[:, 1])
        self._placed = self._placement(self.phi)
        n, m = self.phi.size, self._px.size
        rows = np.arange(n)
        self._r_first = np.hypot(*self._place_at(np.zeros(n, dtype=np.intp), rows))
        self._r_last = np.hypot(*self._place_at(np.full(n, m - 1, dtype=np.intp), rows))
        self._step = max(1, _BLOCK // max(m, 1))  # positions per block
        # per block: (first column, the block's radii, its angles) over the columns computed
        self._blocks: dict[int, tuple[int, FloatArray, FloatArray]] = {}
        self._check_monotone()

    def _place_at(self, j: np.ndarray, rows: np.ndarray) -> tuple[FloatArray, FloatArray]:
        """CS-frame (x, y) of flank sample ``j[i]`` placed at position ``rows[i]`` (the same
        arithmetic as a whole row: the same numbers)."""
        bx, by, c, s, _ = self._placed
        x, y, cc, ss = self._px[j], self._py[j], c[rows], s[rows]
        return bx[rows] + x * cc + y * ss, by[rows] - x * ss + y * cc

    def _check_monotone(self) -> None:
        """Raise :class:`GeometryError` unless every placed flank's sample radii increase:
        :meth:`_monotone_by_bound`, else every placed sample's radius computed and compared
        (the exact test)."""
        if self._monotone_by_bound():
            return
        bx, by, c, s, _ = self._placed
        x, y = self._px, self._py
        n, m = self.phi.size, x.size
        for a in range(0, n, self._step):
            b = min(n, a + self._step)
            cc, ss = c[a:b, None], s[a:b, None]
            rb = np.hypot(bx[a:b, None] + x * cc + y * ss, by[a:b, None] - x * ss + y * cc)
            if m > 1 and np.any(rb[:, 1:] <= rb[:, :-1]):
                raise GeometryError("the FS flank is not radially monotone in the CS frame")

    def _monotone_by_bound(self) -> bool:
        """Whether a bound proves every placed flank radially monotone
        (:func:`~strainwave.conventions.radii_increase_by_bound` on the tooth origins turned back
        by the tooth rotation: a sample ``p`` placed at a position lies at ``|p + u|`` from the
        CS centre)."""
        bx, by, c, s, _ = self._placed
        if self.phi.size == 0:
            return True
        return radii_increase_by_bound(self._px, self._py, c * bx - s * by, s * bx + c * by)

    def _block(self, q: int, lo: int, hi: int) -> tuple[int, FloatArray, FloatArray]:
        """Block ``q`` of positions placed over (at least) the sample columns ``lo:hi``:
        ``(first column, radii, angles)`` of shape (positions of the block, columns)."""
        got = self._blocks.get(q)
        if got is not None and got[0] <= lo and got[0] + got[1].shape[1] >= hi:
            return got
        m = self._px.size
        # a few columns more each side: a later call's radii near the ends of the band need
        # one or two more, which then need no second placement of the block
        lo, hi = max(lo - _PAD, 0), min(hi + _PAD, m)
        if got is not None:
            lo, hi = min(lo, got[0]), max(hi, got[0] + got[1].shape[1])
        bx, by, c, s, shift = self._placed
        a, b = q * self._step, min(self.phi.size, (q + 1) * self._step)
        x, y = self._px[None, lo:hi], self._py[None, lo:hi]
        cc, ss = c[a:b, None], s[a:b, None]
        cx = bx[a:b, None] + x * cc + y * ss
        cy = by[a:b, None] - x * ss + y * cc
        r = np.hypot(cx, cy)
        zeta = np.arctan2(cx, cy)
        zeta -= shift[a:b, None]
        zeta *= self.side
        self._blocks[q] = out = (lo, r, zeta)
        return out

    def _placement(
        self, phi: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """Per position: the tooth origin (bx, by), cos / sin of the tooth rotation and the angle
        of the CS space the tooth faces (the terms of
        :func:`~strainwave.kinematics.motion.tooth_to_cs`)."""
        frame = self.curve.frame(phi)
        phi_h = wg_angle(phi, self.z1, self.z2)
        bx, by = rotate(frame.point[:, 0], frame.point[:, 1], phi_h)
        ang = phi_h + frame.normal_angle
        centre = phi_h + frame.polar_angle
        space = np.round(centre * self.z2 / (2 * math.pi))
        return bx, by, np.cos(ang), np.sin(ang), (2 * math.pi / self.z2) * space

    def boundary(self, radii: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``(eta, reached)`` at ``radii`` (see :func:`swept_flank`)."""
        radii = np.asarray(radii, dtype=float)
        if np.isnan(radii).any():  # a NaN radius is reached by no flank
            eta, reached = np.full(radii.shape, -np.inf), np.zeros(radii.shape, dtype=bool)
            ok = ~np.isnan(radii)
            eta[ok], reached[ok] = self.boundary(radii[ok])
            return eta, reached
        if radii.size > 1 and not np.all(radii[1:] >= radii[:-1]):
            # each radius's value depends on that radius alone: sort, and put back in order
            order = np.argsort(radii, kind="stable")
            eta_s, reached_s = self.boundary(radii[order])
            eta, reached = np.empty_like(eta_s), np.empty_like(reached_s)
            eta[order], reached[order] = eta_s, reached_s
            return eta, reached
        phi = self.phi
        z = self._at_rows(radii)  # (n_radii, n_phi): each radius's row contiguous for argmax
        best = np.argmax(z, axis=1)
        eta = z[np.arange(radii.size), best]
        reached = np.isfinite(eta)
        # refine each radius on finer local phi grids around its best sample (the maximum can
        # sit between samples, e.g. where only a narrow range of positions reaches that radius)
        phi_best = phi[best]
        width = float(np.max(np.diff(phi))) if phi.size > 1 else 1e-3
        idx = np.nonzero(reached)[0]
        rr = radii[reached]
        # the bracketing sample of the best position at each radius: where to start looking
        # on the nearby positions
        k_best = self._bracket(best[reached], rr)
        for _ in range(3):
            offs = np.linspace(-width, width, 21)
            cand = phi_best[reached][:, None] + offs[None, :]  # (k, 21)
            # radii sharing their best position share its candidates: place each once
            centre, at = np.unique(phi_best[reached], return_inverse=True)
            zz, kz = self._at_pairs(
                cand.ravel(),
                np.repeat(rr, offs.size),
                np.repeat(k_best, offs.size),
                (centre[:, None] + offs[None, :], (at[:, None] * offs.size + np.arange(offs.size))),
            )
            zz, kz = zz.reshape(cand.shape), kz.reshape(cand.shape)
            k = np.argmax(zz, axis=1)
            better = zz[np.arange(k.size), k]
            upd = better > eta[reached]
            eta[idx[upd]] = better[upd]
            phi_best[idx[upd]] = cand[np.arange(k.size), k][upd]
            k_best[upd] = kz[np.arange(k.size), k][upd]
            width /= 10.0
        return eta, reached

    def _bracket(self, rows: np.ndarray, rad: FloatArray) -> np.ndarray:
        """Per pair the flank sample ``k`` with ``r[k] <= rad < r[k + 1]`` of the flank placed at
        position ``rows[i]`` (``m - 2`` for ``rad`` equal to the last sample's radius; ``rad``
        within the row's radii), by bisection on exactly placed samples."""
        lo = np.zeros(rows.size, dtype=np.intp)
        hi = np.full(rows.size, self._px.size - 1, dtype=np.intp)
        sel = np.nonzero(hi - lo > 1)[0]
        while sel.size:
            mid = (lo[sel] + hi[sel]) // 2
            right = np.hypot(*self._place_at(mid, rows[sel])) <= rad[sel]
            lo[sel[right]] = mid[right]
            hi[sel[~right]] = mid[~right]
            sel = sel[hi[sel] - lo[sel] > 1]
        return lo

    def _at_rows(self, radii: FloatArray) -> FloatArray:
        """(n_radii, n_phi) angle of the flank at each (non-decreasing) radius for each position
        (-inf: not reached): ``np.interp`` on the placed samples of each position, over the
        columns of its block that hold the radii it reaches (a slice of the row: the same
        bracketing samples, the same numbers)."""
        n, m = self.phi.size, self._px.size
        out = np.full((radii.size, n), -np.inf)
        # radii are reached by a placed flank between its first and last sample
        first = np.searchsorted(radii, self._r_first, side="left")
        last = np.searchsorted(radii, self._r_last, side="right")
        live = np.nonzero(last > first)[0]
        if live.size == 0:
            return out
        # the columns each position needs: from the bracket of its lowest radius to the sample
        # above its highest (one bisection for both ends)
        k = self._bracket(
            np.concatenate([live, live]),
            np.concatenate([radii[first[live]], radii[last[live] - 1]]),
        )
        k_lo, k_hi = k[: live.size], np.minimum(k[live.size :] + 2, m)
        blocks = live // self._step
        starts = np.nonzero(np.diff(blocks, prepend=-1))[0].tolist()
        ends = [*starts[1:], live.size]
        rows, lows, highs = live.tolist(), first[live].tolist(), last[live].tolist()
        for u, v in zip(starts, ends, strict=True):
            q = rows[u] // self._step
            _, r, zeta = self._block(q, int(k_lo[u:v].min()), int(k_hi[u:v].max()))
            a = q * self._step
            for i, lo, hi in zip(rows[u:v], lows[u:v], highs[u:v], strict=True):
                out[lo:hi, i] = _interp(radii[lo:hi], r[i - a], zeta[i - a], None, None)
        return out

    def _at_pairs(
        self,
        phi: FloatArray,
        radii: FloatArray,
        guess: np.ndarray | None = None,
        distinct: tuple[FloatArray, np.ndarray] | None = None,
    ) -> tuple[FloatArray, np.ndarray]:
        """Angle of the flank at ``radii[i]`` for position ``phi[i]`` (-inf: not reached), and
        the bracketing flank sample of each pair (-1: not reached).

        Only the flank samples a pair needs are placed.  With ``guess`` (a sample index per
        pair, e.g. the bracket of a nearby position at the same radius) the samples ``guess``
        and ``guess + 1`` are placed first and the pair moved by one sample at a time (up to
        :data:`_STEPS` times) while the radius lies outside them; a pair so bracketed
        (``r[k] <= R < r[k + 1]``, which also means reached) has found the only such ``k`` of
        its monotone flank.  Every other pair is bracketed the general way: its first and last
        sample (is the radius reached?), a bisection on the sample index, and np.interp's end
        case ``R == r[-1]``.  Both interpolate with the formula of ``np.interp`` (numpy's
        ``arr_interp``) on the same numbers as placing the flank whole.  The positions lie
        within one grid step of the checked ones.  ``distinct``: ``(positions, index)`` with
        ``positions.ravel()[index.ravel()]`` equal to ``phi`` (bit for bit), to place each
        distinct position once.
        """
        if distinct is None:
            bx, by, c, s, shift = self._placement(phi)
        else:
            at = distinct[1].ravel()
            bx, by, c, s, shift = (v[at] for v in self._placement(distinct[0].ravel()))
        px, py = self._px, self._py
        m = px.size

        def place(j: np.ndarray, rows: np.ndarray) -> tuple[FloatArray, FloatArray]:
            x, y, cc, ss = px[j], py[j], c[rows], s[rows]
            return bx[rows] + x * cc + y * ss, by[rows] - x * ss + y * cc

        def interpolate(
            x0: FloatArray, y0: FloatArray, x1: FloatArray, y1: FloatArray, rows: np.ndarray
        ) -> tuple[FloatArray, FloatArray]:
            """np.interp's value between the placed samples (x0, y0) and (x1, y1), and r0."""
            rad = radii[rows]
            r0, r1 = np.hypot(x0, y0), np.hypot(x1, y1)
            e0 = (np.arctan2(x0, y0) - shift[rows]) * self.side
            e1 = (np.arctan2(x1, y1) - shift[rows]) * self.side
            with np.errstate(invalid="ignore", divide="ignore"):
                slope = (e1 - e0) / (r1 - r0)
                val = slope * (rad - r0) + e0
                bad = np.isnan(val)
                if bad.any():  # np.interp: try the other end, then the flat segment
                    val[bad] = (slope * (rad - r1) + e1)[bad]
                    flat = bad & np.isnan(val) & (e0 == e1)
                    val[flat] = e0[flat]
            return np.where(rad == r0, e0, val), r0

        out = np.full(phi.size, -np.inf)
        bracket = np.full(phi.size, -1, dtype=np.intp)
        pair = np.arange(phi.size)
        if guess is not None and m > 1:
            g = np.clip(guess, 0, m - 2)
            x0, y0 = place(g, pair)
            x1, y1 = place(g + 1, pair)
            r0, r1 = np.hypot(x0, y0), np.hypot(x1, y1)
            rows = pair
            for step in range(_STEPS + 1):
                rad = radii[rows]
                found = (r0 <= rad) & (rad < r1)
                if found.any():
                    hit = rows[found]
                    out[hit] = interpolate(x0[found], y0[found], x1[found], y1[found], hit)[0]
                    bracket[hit] = g[found]
                down = (r0 > rad) & (g > 0)
                up = (r1 <= rad) & (g < m - 2)
                move = down | up
                if step == _STEPS or not move.any():
                    break
                rows, g, down = rows[move], g[move], down[move]
                x0, y0, x1, y1 = x0[move], y0[move], x1[move], y1[move]
                r0, r1 = r0[move], r1[move]
                # one sample down (the lower sample becomes the upper) or up
                g = np.where(down, g - 1, g + 1)
                xn, yn = place(np.where(down, g, g + 1), rows)
                rn = np.hypot(xn, yn)
                x0, y0, r0, x1, y1, r1 = (
                    np.where(down, xn, x1),
                    np.where(down, yn, y1),
                    np.where(down, rn, r1),
                    np.where(down, x0, xn),
                    np.where(down, y0, yn),
                    np.where(down, r0, rn),
                )
            rest = np.nonzero(bracket < 0)[0]
        else:
            rest = pair
        if rest.size == 0:
            return out, bracket
        last = np.full(rest.size, m - 1, dtype=np.intp)
        r_lo = np.hypot(*place(np.zeros(rest.size, dtype=np.intp), rest))
        r_hi = np.hypot(*place(last, rest))
        ok = (radii[rest] >= r_lo) & (radii[rest] <= r_hi)
        rows, rad = rest[ok], radii[rest[ok]]
        lo = np.zeros(rows.size, dtype=np.intp)
        hi = last[ok]
        # invariant r[lo] <= R < r[hi] (R == r[-1] is np.interp's end case, below)
        sel = np.nonzero(hi - lo > 1)[0]
        while sel.size:
            mid = (lo[sel] + hi[sel]) // 2
            right = np.hypot(*place(mid, rows[sel])) <= rad[sel]
            lo[sel[right]] = mid[right]
            hi[sel[~right]] = mid[~right]
            sel = sel[hi[sel] - lo[sel] > 1]
        x0, y0 = place(lo, rows)
        x1, y1 = place(lo + 1, rows)
        val, _ = interpolate(x0, y0, x1, y1, rows)
        end = rad == r_hi[ok]
        if end.any():
            xe, ye = place(hi[end], rows[end])
            val[end] = (np.arctan2(xe, ye) - shift[rows[end]]) * self.side
        out[rows] = val
        bracket[rows] = lo
        return out, bracket


CORNER_TOL = 1e-9
"""mm of arc: flank nodes within this of the radial continuation's angle belong to it
(:meth:`ConjugateProfile.corner`; rounding is ~1e-14 mm)."""


@dataclass(frozen=True)
class ConjugateProfile:
    """A CS tooth space whose flanks are smooth curves ``eta_side(R)`` (PCHIP through samples).

    Same interface as :class:`~strainwave.analysis.backlash.CircularSplineProfile`.
    """

    radii: FloatArray = field(repr=False)
    eta_right: FloatArray = field(repr=False)
    eta_left: FloatArray = field(repr=False)
    tip_radius: float
    root_radius: float
    pitch_radius: float
    pressure_angle: float
    base_radius: float = math.nan

    def _spline(self, side: int) -> PchipInterpolator:
        return self._splines[0 if side > 0 else 1]

    def _derivative(self, side: int) -> PPoly:
        return self._splines[2 if side > 0 else 3]

    @cached_property
    def _splines(self) -> tuple[PchipInterpolator, PchipInterpolator, PPoly, PPoly]:
        """The PCHIP flanks (right, left) and their derivatives, built once per profile (the
        profile is frozen; the same splines as building them on every call)."""
        right = PchipInterpolator(self.radii, self.eta_right, extrapolate=True)
        left = PchipInterpolator(self.radii, self.eta_left, extrapolate=True)
        return right, left, right.derivative(), left.derivative()

    @cached_property
    def _joint(self) -> tuple[PPoly, PPoly]:
        """Per flank (right, left) one piecewise cubic with two columns, ``eta`` and ``eta'``:
        the PCHIP coefficients and, below a zero cubic term, those of its derivative, on the
        same breakpoints.  One evaluation finds each radius's interval once for both; scipy
        evaluates each column exactly as the single-column polynomial (the same sum of terms;
        the zero term adds +-0), so the columns equal :meth:`_spline` and :meth:`_derivative`
        bit for bit (tests/test_speed_dcta.py)."""
        out = []
        for side in (1, -1):
            sp, d = self._spline(side), self._derivative(side)
            c = np.zeros((4, sp.c.shape[1], 2))
            c[:, :, 0] = sp.c
            c[1:, :, 1] = d.c
            out.append(PPoly.construct_fast(c, sp.x, extrapolate=True))
        return out[0], out[1]

    def _values(self, r: FloatArray, side: int) -> FloatArray:
        """``(..., 2)``: ``eta`` and ``eta'`` at the radii ``r`` from one evaluation."""
        spline = self._joint[0 if side > 0 else 1]
        if r.ndim == 2:
            # column by column: neighbouring rows of a backlash block (neighbouring positions)
            # hold nearly the same radii, so scipy's interval search mostly finds the previous
            # point's interval again (the same values, 10 % sooner)
            return np.asarray(spline(r.T)).transpose(1, 0, 2)
        return np.asarray(spline(r))

    def corner(self, side: int) -> tuple[float, float] | None:
        """``(radius mm, half angle rad)`` of the flank's top corner on ``side``: the node from
        which ``eta`` stays constant (to :data:`CORNER_TOL` of arc) up to the root circle, the
        radial continuation above the highest radius the FS reaches, where the path of the FS
        tip corner ends; None when the flank has no such continuation.  The backlash kernel
        measures the distance to it (see
        :func:`~strainwave.analysis.backlash.backlash_curves`).  Nodes graded towards the top
        of the swept boundary reach the continuation's angle to rounding, not bit for bit
        (dcta-100-102: 3.7 um below the first node of the exact tail)."""
        return self._corners[0 if side > 0 else 1]

    @cached_property
    def _corners(self) -> tuple[tuple[float, float] | None, tuple[float, float] | None]:
        out: list[tuple[float, float] | None] = []
        for eta in (self.eta_right, self.eta_left):
            e = np.asarray(eta)
            off = np.abs(e - e[-1]) * self.radii > CORNER_TOL if e.size else np.empty(0, bool)
            moved = np.nonzero(off)[0]
            k = int(moved[-1]) + 1 if moved.size else 0
            ok = e.size >= 2 and k < e.size - 1 and moved.size > 0
            out.append((float(self.radii[k]), float(e[k])) if ok else None)
        return out[0], out[1]

    def half_angle(self, radius: FloatArray, side: int) -> FloatArray:
        """eta(R) of the flank on ``side`` (rad)."""
        return self._values(np.asarray(radius, dtype=float), side)[..., 0]

    def gap_terms(self, radius: FloatArray, side: int) -> tuple[FloatArray, FloatArray]:
        """``(half_angle(radius, side), normal_factor(radius, side))`` from one evaluation of
        the flank and its slope (the backlash kernel's blocks; the same numbers bit for bit)."""
        r = np.asarray(radius, dtype=float)
        both = self._values(r, side)
        return both[..., 0], _normal_factor(r, both[..., 1])

    @property
    def reference_radius(self) -> float:
        """Radius (mm) of the circle on which theta2 and the space width are read.

        The pitch circle r2 when it lies in the middle half of the flank's radial extent
        ``[tip + h/4, root - h/4]`` (``h = root - tip``), otherwise the nearest end of that
        middle half: always a circle where the CS flank exists, away from the tip corner and
        the radial continuation at the root, and continuous in the inputs (docs/conventions.md,
        "Space width of a non-involute CS").  Reading the PCHIP flank on the pitch circle when
        that lies outside ``[tip, root]`` is an extrapolation (theta2 = -741713 deg for the
        DCTA preset with x1 = 3).
        """
        h = self.root_radius - self.tip_radius
        lo, hi = self.tip_radius + 0.25 * h, self.root_radius - 0.25 * h
        return float(min(max(self.pitch_radius, lo), hi))

    def theta2(self, side: int) -> float:
        """Half angle of the space on the reference circle (:attr:`reference_radius`)."""
        return float(self.half_angle(np.array(self.reference_radius), side))

    @property
    def theta2_right(self) -> float:
        """Half angle of the space on the right flank, rad."""
        return self.theta2(1)

    @property
    def theta2_left(self) -> float:
        """Half angle of the space on the left flank, rad."""
        return self.theta2(-1)

    def normal_factor(self, radius: FloatArray, side: int) -> FloatArray:
        """Normal distance per unit angle at R: ``R / sqrt(1 + (R eta'(R))^2)`` (mm/rad)."""
        r = np.asarray(radius, dtype=float)
        return _normal_factor(r, np.asarray(self._derivative(side)(r)))


def _normal_factor(r: FloatArray, d: FloatArray) -> FloatArray:
    """``r / sqrt(1 + (r d)^2)`` (mm/rad) for the radii ``r`` and the flank slopes ``d``, the
    operations in place for an array."""
    if r.ndim == 0:
        return r / np.sqrt(1.0 + (r * d) ** 2)
    out = np.multiply(r, d)
    np.square(out, out=out)
    out += 1.0
    np.sqrt(out, out=out)
    return np.divide(r, out, out=out)
