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

from ..conventions import FloatArray, rotate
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


class SweptFlank:
    """One FS flank placed at every position ``phi`` (CS frame, space 0), for
    :meth:`boundary` at any radii.

    The flank is placed whole (``flank_samples`` points, radius and angle) once per position,
    at construction, and checked to be radially monotone.  The local refinement of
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
        self.r, self.zeta = self._rows(pts)

    def _rows(self, pts: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(n_phi, n_samples) radius and angle of every placed flank sample (in blocks of rows
        that stay in cache; the same numbers as the whole array at once)."""
        bx, by, c, s, shift = self._placement(self.phi)
        n, m = self.phi.size, pts.shape[0]
        x, y = pts[None, :, 0], pts[None, :, 1]
        r = np.empty((n, m))
        zeta = np.empty((n, m))
        step = max(1, _BLOCK // max(m, 1))
        for a in range(0, n, step):
            b = min(n, a + step)
            cc, ss = c[a:b, None], s[a:b, None]
            cx = bx[a:b, None] + x * cc + y * ss
            cy = by[a:b, None] - x * ss + y * cc
            rb = np.hypot(cx, cy, out=r[a:b])
            if np.any(rb[:, 1:] <= rb[:, :-1]):
                raise GeometryError("the FS flank is not radially monotone in the CS frame")
            zb = np.arctan2(cx, cy, out=zeta[a:b])
            zb -= shift[a:b, None]
            zb *= self.side
        return r, zeta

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
        for _ in range(3):
            offs = np.linspace(-width, width, 21)
            cand = phi_best[reached][:, None] + offs[None, :]  # (k, 21)
            zz = self._at_pairs(cand.ravel(), np.repeat(rr, offs.size)).reshape(cand.shape)
            k = np.argmax(zz, axis=1)
            better = zz[np.arange(k.size), k]
            upd = better > eta[reached]
            eta[idx[upd]] = better[upd]
            phi_best[idx[upd]] = cand[np.arange(k.size), k][upd]
            width /= 10.0
        return eta, reached

    def _at_rows(self, radii: FloatArray) -> FloatArray:
        """(n_radii, n_phi) angle of the flank at each radius for each position (-inf: not
        reached)."""
        r, zeta = self.r, self.zeta
        out = np.full((radii.size, r.shape[0]), -np.inf)
        # radii are reached by a placed flank between its first and last sample
        first = np.searchsorted(radii, r[:, 0], side="left")
        last = np.searchsorted(radii, r[:, -1], side="right")
        if np.all(np.diff(radii) > 0):
            for i in np.nonzero(last > first)[0]:
                lo, hi = first[i], last[i]
                out[lo:hi, i] = _interp(radii[lo:hi], r[i], zeta[i], None, None)
        else:  # unsorted radii: a mask per position
            for j in range(r.shape[0]):
                ok = (radii >= r[j, 0]) & (radii <= r[j, -1])
                if ok.any():
                    out[ok, j] = np.interp(radii[ok], r[j], zeta[j])
        return out

    def _at_pairs(self, phi: FloatArray, radii: FloatArray) -> FloatArray:
        """Angle of the flank at ``radii[i]`` for position ``phi[i]`` (-inf: not reached).

        Only the flank samples a pair needs are placed: its first and last (is the radius
        reached?), those a bisection on the sample index visits, and the bracketing pair,
        interpolated with the formula of ``np.interp`` (numpy's ``arr_interp``) on the same
        numbers.  The positions lie within one grid step of the checked ones.
        """
        bx, by, c, s, shift = self._placement(phi)
        px, py = self._px, self._py
        m = px.size

        def place(j: np.ndarray, rows: np.ndarray) -> tuple[FloatArray, FloatArray]:
            x, y, cc, ss = px[j], py[j], c[rows], s[rows]
            return bx[rows] + x * cc + y * ss, by[rows] - x * ss + y * cc

        pair = np.arange(phi.size)
        last = np.full(phi.size, m - 1, dtype=np.intp)
        r_lo = np.hypot(*place(np.zeros(phi.size, dtype=np.intp), pair))
        r_hi = np.hypot(*place(last, pair))
        out = np.full(phi.size, -np.inf)
        ok = (radii >= r_lo) & (radii <= r_hi)
        rows, rad = pair[ok], radii[ok]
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
        val = np.where(rad == r0, e0, val)
        end = rad == r_hi[ok]
        if end.any():
            xe, ye = place(hi[end], rows[end])
            val[end] = (np.arctan2(xe, ye) - shift[rows[end]]) * self.side
        out[ok] = val
        return out


class _LastEvaluation:
    """The derivative column of a profile's last :meth:`ConjugateProfile.half_angle` call, for a
    :meth:`ConjugateProfile.normal_factor` call on the same radius array (see there).

    Holds ``(radius, side, derivative)`` as one tuple (replaced and read in one step, so that
    two threads sharing a profile at worst miss the entry); pickles as an empty entry."""

    __slots__ = ("entry",)

    def __init__(self) -> None:
        self.entry: tuple[FloatArray, int, FloatArray] | None = None

    def __reduce__(self) -> tuple[type[_LastEvaluation], tuple[()]]:
        return (_LastEvaluation, ())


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

    @cached_property
    def _last(self) -> _LastEvaluation:
        return _LastEvaluation()

    def half_angle(self, radius: FloatArray, side: int) -> FloatArray:
        """eta(R) of the flank on ``side`` (rad).

        The flank's derivative at the same radii comes out of the same evaluation; it is kept
        for a following :meth:`normal_factor` call on the same array (see there)."""
        r = np.asarray(radius, dtype=float)
        both = np.asarray(self._joint[0 if side > 0 else 1](r))
        self._last.entry = (r, side, both[..., 1])
        return both[..., 0]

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
        """Normal distance per unit angle at R: ``R / sqrt(1 + (R eta'(R))^2)`` (mm/rad).

        When ``radius`` is the very array object (float64) of the last :meth:`half_angle` call
        on this profile, for the same ``side``, ``eta'`` is the derivative that call evaluated
        (the backlash kernel asks for both on each block of radii); the entry is used once.  An
        array changed in place between the two calls would get the derivative of its old
        values: pass a new array (as the backlash kernel does), or call :meth:`normal_factor`
        first.
        """
        r = np.asarray(radius, dtype=float)
        last, entry = self._last, self._last.entry
        if entry is not None and entry[0] is r and entry[1] == side:
            d = entry[2]
            last.entry = None
        else:
            d = np.asarray(self._derivative(side)(r))
        return r / np.sqrt(1.0 + (r * d) ** 2)
