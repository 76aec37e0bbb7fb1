"""Convergence under refinement (issue 8): halve every step of seed-L80 and the figures stay.

Refinement k: ``analysis.backlash_step_deg / k``, ``analysis.flank_samples * k`` and the
solver tolerances ``bracket_step / k``, ``meshing_root_xtol / k``,
``exact_kinematics_samples * k``.

Bounds, and why (measured on seed-L80, k = 1 -> 2 and 2 -> 4):

* theta2 < 1e-5 udeg (2e-13 rad) in every section, both flanks.  theta2 comes from the
  envelope solved by root finding to 1e-14 rad and from the fit; neither depends on the phi or
  the flank grid, so it moves by rounding only (measured <= 9e-9 udeg).
* minimum backlash < 1e-3 um where the minimum lies in the meshing zone (|phi| < 20 deg;
  measured <= 6.5e-5 um): the parabolic refinement of the minimum over the flank samples is
  third order and the backlash there is flat in phi.
* minimum backlash < 0.25 um everywhere else (measured 0.107 um, then 0.054 um): section 9 has
  its minimum (-3.5 um) at phi ~ 55 deg, where the tooth enters the space at the CS tip corner;
  j(phi) has a kink there, so the grid minimum converges to first order in the step (the slow
  test checks that the change halves with the step).
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from strainwave import design, load_preset
from strainwave.tolerances import DEFAULT_TOLERANCES

THETA2_BOUND_UDEG = 1e-5
ZONE_BOUND_UM = 1e-3
FAR_BOUND_UM = 0.25
ZONE = math.radians(20.0)


def _refined(k: int):
    p = load_preset("seed-L80")
    an = p.analysis
    pa = replace(
        p,
        analysis=replace(
            an, backlash_step=an.backlash_step / k, flank_samples=an.flank_samples * k
        ),
    )
    t = DEFAULT_TOLERANCES
    tol = replace(
        t,
        bracket_step=t.bracket_step / k,
        meshing_root_xtol=t.meshing_root_xtol / k,
        exact_kinematics_samples=t.exact_kinematics_samples * k,
    )
    return design(pa, tolerances=tol)


@pytest.fixture(scope="module")
def refined2():
    return _refined(2)


def _changes(a, b):
    """Per section: (theta2 change in udeg, [(min backlash change in um, phi of the min)])."""
    out = []
    for sa, sb in zip(a.sections, b.sections, strict=True):
        dth = max(
            abs(math.degrees(sa.profile.theta2(side) - sb.profile.theta2(side))) * 1e6
            for side in (1, -1)
        )
        dj = []
        for flanks_a, flanks_b in ((sa.flanks, sb.flanks), (sa.planar_flanks, sb.planar_flanks)):
            for side in (1, -1):
                fa, fb = flanks_a[side], flanks_b[side]
                dj.append((abs(fa.min_backlash - fb.min_backlash) * 1e3, fa.min_backlash_phi))
        out.append((sa.index, dth, dj))
    return out


def test_halving_every_step_moves_theta2_and_min_backlash_within_the_bounds(seed80, refined2):
    assert refined2.phi.size == 2 * seed80.phi.size
    assert refined2.params.analysis.flank_samples == 2 * seed80.params.analysis.flank_samples
    for index, dth, dj in _changes(seed80, refined2):
        assert dth < THETA2_BOUND_UDEG, f"section {index}: theta2 moved {dth:.3g} udeg"
        for d_um, phi in dj:
            bound = ZONE_BOUND_UM if abs(phi) < ZONE else FAR_BOUND_UM
            assert d_um < bound, f"section {index}: min backlash moved {d_um:.3g} um"


@pytest.mark.slow
def test_the_far_minimum_converges_to_first_order(seed80, refined2):
    """k = 2 -> 4: changes in the zone stay below its bound, and the change of a minimum at a
    kink (outside the zone) halves with the step (0.5 +- 0.2 of the previous change)."""
    refined4 = _refined(4)
    first = {i: dj for i, _, dj in _changes(seed80, refined2)}
    for index, dth, dj in _changes(refined2, refined4):
        assert dth < THETA2_BOUND_UDEG
        for (d_um, phi), (d_prev, _) in zip(dj, first[index], strict=True):
            if abs(phi) < ZONE:
                assert d_um < ZONE_BOUND_UM
            elif d_prev > 0.01:
                assert 0.3 < d_um / d_prev < 0.7, f"section {index}: {d_prev} -> {d_um} um"
