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
from strainwave.conjugate.swept import ConjugateProfile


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
    """Every half_angle / normal_factor call of a DCTA design: (profile, method, radius copy,
    side, result copy), in call order."""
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

    mp = pytest.MonkeyPatch()
    mp.setattr(ConjugateProfile, "half_angle", rec_half)
    mp.setattr(ConjugateProfile, "normal_factor", rec_normal)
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


def test_profile_shared_derivative_is_keyed_on_the_array_and_side(profile_calls):
    """The derivative kept by half_angle serves only the same array object and side, once."""
    prof = next(p for p, m, r, *_ in profile_calls if m == "normal_factor" and r.ndim == 2)
    ref = ReferenceConjugateProfile(prof)
    rng = np.random.default_rng(3)
    r = rng.uniform(prof.tip_radius - 0.1, prof.root_radius + 0.1, (7, 50))
    other = r[::-1].copy()
    for side in (1, -1):
        prof.half_angle(r, side)
        # another array (equal or not), another side: not the kept derivative
        assert np.array_equal(prof.normal_factor(other, side), ref.normal_factor(other, side))
        prof.half_angle(r, side)
        assert np.array_equal(prof.normal_factor(r, -side), ref.normal_factor(r, -side))
        prof.half_angle(r, side)
        assert np.array_equal(prof.normal_factor(r, side), ref.normal_factor(r, side))
        assert prof._last.entry is None  # used once
        assert np.array_equal(prof.normal_factor(r, side), ref.normal_factor(r, side))
    # a scalar radius and a list
    assert np.array_equal(prof.half_angle(25.5, 1), ref.half_angle(25.5, 1))
    assert np.array_equal(prof.normal_factor([25.5, 25.6], -1), ref.normal_factor([25.5, 25.6], -1))
    # a profile that has evaluated pickles without its kept arrays and evaluates the same
    prof.half_angle(r, 1)
    back = pickle.loads(pickle.dumps(prof))
    assert back._last.entry is None
    assert np.array_equal(back.normal_factor(r, 1), ref.normal_factor(r, 1))
