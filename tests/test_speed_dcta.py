"""The DCTA fast paths (issue 11, "DCTA design <= 1 s") against the code they replaced.

Each reference below is the earlier implementation, kept verbatim (renamed), evaluated on the
inputs the DCTA pipeline really passes (recorded during a design); the presets' figures are
pinned separately in tests/test_golden.py.
"""

from __future__ import annotations

import dataclasses
import math
import pickle

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from strainwave import design, load_preset
from strainwave.conjugate import cs_profile
from strainwave.conjugate.swept import ConjugateProfile, SweptFlank
from strainwave.conventions import FloatArray, rotate
from strainwave.errors import GeometryError
from strainwave.kinematics.motion import wg_angle
from strainwave.kinematics.neutral_curve import NeutralCurve

try:  # np.interp's compiled kernel (as conjugate/swept.py)
    from numpy._core.multiarray import interp as _interp
except ImportError:  # pragma: no cover - another numpy layout
    _interp = np.interp


def _cheap_dcta():
    p = load_preset("dcta-100-102")
    return dataclasses.replace(
        p,
        analysis=dataclasses.replace(p.analysis, backlash_step=math.radians(0.2)),
        cup=dataclasses.replace(p.cup, section_count=2, reference_section=None),
    )


# --- the conjugate CS profile (conjugate/swept.py): one scipy evaluation per spline ----------


class ReferenceConjugateProfile:
    """``ConjugateProfile.half_angle`` / ``normal_factor`` before issue 11 (a PCHIP per flank
    and its derivative, each evaluated on its own)."""

    def __init__(self, prof: ConjugateProfile) -> None:
        right = PchipInterpolator(prof.radii, prof.eta_right, extrapolate=True)
        left = PchipInterpolator(prof.radii, prof.eta_left, extrapolate=True)
        self._splines = (right, left, right.derivative(), left.derivative())

    def _spline(self, side):
        return self._splines[0 if side > 0 else 1]

    def _derivative(self, side):
        return self._splines[2 if side > 0 else 3]

    def half_angle(self, radius, side):
        """eta(R) of the flank on ``side`` (rad)."""
        return np.asarray(self._spline(side)(np.asarray(radius, dtype=float)))

    def normal_factor(self, radius, side):
        """Normal distance per unit angle at R: ``R / sqrt(1 + (R eta'(R))^2)`` (mm/rad)."""
        r = np.asarray(radius, dtype=float)
        d = np.asarray(self._derivative(side)(r))
        return r / np.sqrt(1.0 + (r * d) ** 2)


@pytest.fixture(scope="module")
def profile_calls():
    """Every half_angle / normal_factor value of a DCTA design (a gap_terms call gives one of
    each): (profile, method, radius copy, side, result copy), in call order."""
    calls = []
    half, normal = ConjugateProfile.half_angle, ConjugateProfile.normal_factor

    def rec_half(self, radius, side):
        out = half(self, radius, side)
        calls.append((self, "half_angle", np.array(radius, dtype=float), side, np.array(out)))
        return out

    def rec_normal(self, radius, side):
        out = normal(self, radius, side)
        calls.append((self, "normal_factor", np.array(radius, dtype=float), side, np.array(out)))
        return out

    def rec_gap(self, radius, side):  # the backlash blocks: both from one evaluation
        eta, nf = gap(self, radius, side)
        r = np.array(radius, dtype=float)
        calls.append((self, "half_angle", r, side, np.array(eta)))
        calls.append((self, "normal_factor", r, side, np.array(nf)))
        return eta, nf

    gap = ConjugateProfile.gap_terms
    mp = pytest.MonkeyPatch()
    mp.setattr(ConjugateProfile, "half_angle", rec_half)
    mp.setattr(ConjugateProfile, "normal_factor", rec_normal)
    mp.setattr(ConjugateProfile, "gap_terms", rec_gap)
    try:
        design(_cheap_dcta())
    finally:
        mp.undo()
    return calls


def test_profile_bit_for_bit_against_separate_spline_evaluations(profile_calls):
    """Every profile value a DCTA design used (the backlash blocks' normal factors from the
    shared evaluation included) equals the separate scipy evaluations exactly."""
    refs: dict[int, ReferenceConjugateProfile] = {}
    blocks = 0
    for prof, method, radius, side, got in profile_calls:
        ref = refs.setdefault(id(prof), ReferenceConjugateProfile(prof))
        want = getattr(ref, method)(radius, side)
        assert got.shape == want.shape
        assert np.array_equal(got, want), (method, side, radius.shape)
        blocks += method == "normal_factor" and radius.ndim == 2
    assert blocks >= 8  # the backlash kernel's blocks were among them
    assert {m for _, m, *_ in profile_calls} == {"half_angle", "normal_factor"}


def test_profile_gap_terms_and_separate_calls_on_any_shape(profile_calls):
    """gap_terms, half_angle and normal_factor equal the separate spline evaluations on any
    array shape (2-D blocks are evaluated column by column), a scalar and a list, and after a
    pickle round trip."""
    prof = next(p for p, m, r, *_ in profile_calls if m == "normal_factor" and r.ndim == 2)
    ref = ReferenceConjugateProfile(prof)
    rng = np.random.default_rng(3)
    r = rng.uniform(prof.tip_radius - 0.1, prof.root_radius + 0.1, (7, 50))
    for arr in (r, r[::-1], r[:, ::3], r.T, r[2:5], r.reshape(7, 5, 10), r[0]):
        for side in (1, -1):
            eta, nf = prof.gap_terms(arr, side)
            assert np.array_equal(eta, ref.half_angle(arr, side))
            assert np.array_equal(nf, ref.normal_factor(arr, side))
            assert np.array_equal(prof.half_angle(arr, side), eta)
            assert np.array_equal(prof.normal_factor(arr, side), nf)
    assert np.array_equal(prof.half_angle(25.5, 1), ref.half_angle(25.5, 1))
    for side in (1, -1):
        got, want = prof.normal_factor(25.5, side), ref.normal_factor(25.5, side)
        assert got == want and type(got) is type(want)
        got = prof.gap_terms(np.array(25.5), side)[1]
        assert got == want and type(got) is type(want)
    assert np.array_equal(prof.normal_factor([25.5, 25.6], -1), ref.normal_factor([25.5, 25.6], -1))
    back = pickle.loads(pickle.dumps(prof))
    assert np.array_equal(back.gap_terms(r, 1)[1], ref.normal_factor(r, 1))


# --- the swept CS flank (conjugate/swept.py): every sample placed at construction ------------

_BLOCK = 32768
"""Placed flank samples per block of rows (a few arrays of this size stay in cache)."""


class ReferenceSweptFlank:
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


@pytest.fixture(scope="module")
def swept_calls():
    """Every SweptFlank of a DCTA design with the radii of each of its boundary calls and the
    results: [(constructor args, [(radii, (eta, reached)), ...])]."""
    made = []

    class Recording(SweptFlank):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.calls = []
            made.append((args, self.calls))

        def boundary(self, radii):
            out = super().boundary(radii)
            self.calls.append((np.array(radii), (out[0].copy(), out[1].copy())))
            return out

    mp = pytest.MonkeyPatch()
    mp.setattr(cs_profile, "SweptFlank", Recording)
    try:
        design(_cheap_dcta())
    finally:
        mp.undo()
    return made


def test_swept_boundary_bit_for_bit_against_placing_every_sample(swept_calls):
    """The lazily placed column windows and the guessed brackets of the refinement give the
    boundaries of the earlier SweptFlank (every sample placed at construction, every pair
    bisected) exactly, call after call on the same object (windows reused or extended)."""
    assert len(swept_calls) >= 4
    for args, calls in swept_calls:
        ref = ReferenceSweptFlank(*args)
        assert len(calls) >= 1
        for radii, (eta, reached) in calls:
            want = ref.boundary(radii)
            assert np.array_equal(reached, want[1])
            assert np.array_equal(eta, want[0])  # bit for bit, -inf where not reached
        # radii beyond both ends of the band, unsorted, with repeats, on a fresh object: the
        # windows grow from the first call's to every column
        fresh = SweptFlank(*args)
        band = calls[0][0]
        wide = np.concatenate(
            [band[::7], [band[3], band[3], np.nan, np.inf], np.linspace(24.0, 26.5, 31)]
        )
        np.random.default_rng(5).shuffle(wide)
        for radii in (band[40:60], wide):
            got, want = fresh.boundary(radii), ref.boundary(radii)
            assert np.array_equal(got[1], want[1]) and np.array_equal(got[0], want[0])


def test_swept_pairs_with_wrong_guesses_equal_the_bisection(swept_calls):
    """_at_pairs gives the same values with any guess (right, off by a few samples, far off,
    out of range) as without one, and as the earlier bisection of every pair."""
    args, calls = swept_calls[0]
    sw, ref = SweptFlank(*args), ReferenceSweptFlank(*args)
    radii = calls[0][0]
    rng = np.random.default_rng(7)
    k = 4000
    phi = rng.uniform(sw.phi[0], sw.phi[-1], k)
    rad = np.concatenate([rng.choice(radii, k - 2), [radii[0], radii[-1]]])
    want = ref._at_pairs(phi, rad)
    plain, bracket = sw._at_pairs(phi, rad)
    assert np.array_equal(plain, want)
    assert np.isfinite(want).sum() > k // 4 and (~np.isfinite(want)).sum() > 0  # both kinds
    m = sw._px.size
    assert np.array_equal(bracket < 0, ~np.isfinite(want))
    for guess in (
        bracket,
        bracket + rng.integers(-3, 4, k),
        bracket + rng.integers(-40, 41, k),
        rng.integers(-5, m + 5, k),
    ):
        got, kk = sw._at_pairs(phi, rad, guess)
        assert np.array_equal(got, want)
        assert np.array_equal(kk, bracket)


def test_swept_monotone_check_exact_fallback_and_refusal(swept_calls):
    """The box bound of the monotone check clears the design's flanks; a monotone flank it
    cannot clear is checked sample by sample and accepted, a folded one refused, as by the
    earlier construction."""
    from strainwave.design import section_curve

    for args, _ in swept_calls:
        assert SweptFlank(*args)._monotone_by_bound()
    curve = section_curve(_cheap_dcta(), 0.3)
    phi = np.radians(np.linspace(-40, 40, 81))

    class Radial:
        side = 1

        def __init__(self, y):
            self.y = y

        def samples(self, n):
            return np.linspace(0.0, 1.0, n)

        def points(self, t):
            return np.stack([np.zeros_like(t), self.y(t)], axis=-1)

    def verdicts(flank):
        out = []
        for cls in (ReferenceSweptFlank, SweptFlank):
            try:
                cls(curve, flank, 100, 102, phi)
                out.append("ok")
            except GeometryError:
                out.append("refused")
        return out

    straight = Radial(lambda t: 24.0 + t)
    # radii still increasing, by ~2e-12 mm per sample over half the flank: below the bound
    slow = Radial(lambda t: 24.0 + np.where(t < 0.5, t, 0.5 + 1e-9 * (t - 0.5)))
    folded = Radial(lambda t: 24.0 + np.sin(6.0 * t))
    flat = Radial(lambda t: 24.0 + np.minimum(t, 0.5))  # equal radii: not monotone
    assert SweptFlank(curve, straight, 100, 102, phi)._monotone_by_bound()
    sw = SweptFlank(curve, slow, 100, 102, phi)
    assert not sw._monotone_by_bound()
    assert verdicts(straight) == verdicts(slow) == ["ok", "ok"]
    assert verdicts(folded) == verdicts(flat) == ["refused", "refused"]
    # and the slow flank's boundary is the earlier one
    ref = ReferenceSweptFlank(curve, slow, 100, 102, phi)
    radii = np.linspace(ref.r.min(), ref.r.max(), 50)
    got, want = sw.boundary(radii), ref.boundary(radii)
    assert np.array_equal(got[1], want[1]) and np.array_equal(got[0], want[0])
