"""The backlash kernel's column bounds leave every number unchanged.

``backlash_curves`` places the FS flank samples of a block of positions only over the columns a
bound on the block's tooth offsets says can hold the CS band (``_band_columns``), and proves the
rows radially monotone by a bound (``radii_increase_by_bound``) instead of comparing every
placed sample.  Forcing the bound to fail takes the general path (every column placed, every
sample compared): the two must agree bit for bit on real inputs of the design pipeline.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from strainwave.analysis import backlash as bl
from strainwave.conventions import radii_increase_by_bound


@pytest.mark.parametrize("name", ["seed-L80", "dcta-100-102", "s-tooth-100-102"])
def test_band_columns_leave_the_backlash_bit_for_bit(name, preset_result, monkeypatch):
    """Every section, both flanks, spatial and planar CS (and a tip-relieved CS on seed-L80)."""
    from strainwave.conjugate.section import flank_sampling
    from strainwave.kinematics.section import wg_angle_grid

    r = preset_result(name)
    p, g = r.params, r.geometry
    phi, _ = wg_angle_grid(g.wave_count, p.analysis.backlash_step)
    samp = flank_sampling(p)
    cases = []
    for s, curve in zip(r.sections, r.curves, strict=True):
        profs = [s.profile, r.planar.profile]
        if name == "seed-L80":
            profs.append(dataclasses.replace(s.profile, tip_relief=0.005, tip_relief_length=0.06))
        for side in (1, -1):
            cases.append((curve, samp.full[side], profs))
    got = [bl.backlash_curves(c, f, phi, g.z1, g.z2, pr, samp.n_backlash) for c, f, pr in cases]
    proved = []

    def never(*args):
        proved.append(radii_increase_by_bound(*args))
        return False

    monkeypatch.setattr(bl, "radii_increase_by_bound", never)
    want = [bl.backlash_curves(c, f, phi, g.z1, g.z2, pr, samp.n_backlash) for c, f, pr in cases]
    assert all(proved) and len(proved) > 2 * len(cases)  # the fast path was the one compared
    finite = 0
    for a, b in zip(got, want, strict=True):
        assert a.tobytes() == b.tobytes()
        finite += int(np.isfinite(a).sum())
    assert finite > 1000


def _brute_increasing(x, y, ux, uy):
    u = x[None, :] + ux[:, None]
    v = y[None, :] + uy[:, None]
    r2 = u * u + v * v
    return bool(np.all(r2[:, 1:] > r2[:, :-1]))


def test_radii_increase_by_bound_never_proves_a_false_claim():
    """Random flank-like polylines and offset boxes, some with a sample going back towards the
    centre: whenever the bound says True, every offset's radii increase (brute force)."""
    rng = np.random.default_rng(11)
    proved = refused_false = 0
    for trial in range(400):
        m = int(rng.integers(2, 40))
        y = 50.0 + np.cumsum(rng.uniform(0.0, 0.05, m))
        x = rng.normal(0.0, 0.5, m)
        if trial % 3 == 0:  # a step back towards the centre somewhere
            k = int(rng.integers(1, m))
            y[k:] -= rng.uniform(0.0, 0.1)
        n = int(rng.integers(1, 30))
        spread = rng.choice([1e-4, 1e-2, 1.0, 5.0])
        ux, uy = rng.normal(0.0, spread, n), rng.normal(0.0, spread, n)
        exact = _brute_increasing(x, y, ux, uy)
        if radii_increase_by_bound(x, y, ux, uy):
            assert exact, f"trial {trial}: bound proved a non-monotone flank"
            proved += 1
        elif not exact:
            refused_false += 1
    assert proved > 50 and refused_false > 50  # both outcomes exercised


def test_radii_increase_by_bound_on_a_closed_form():
    """Samples on a ray from the origin, offsets along the ray: radii increase exactly when the
    offsets keep the first sample beyond the origin; the bound must prove the clear case and
    refuse the one where an offset puts the samples on the other side."""
    t = np.linspace(1.0, 2.0, 11)
    x, y = 0.6 * t, 0.8 * t
    small = np.linspace(-0.5, 0.5, 7)
    assert radii_increase_by_bound(x, y, 0.6 * small, 0.8 * small)
    behind = np.array([0.0, -1.6])  # moves the first sample to -0.6 of the ray: radii fall first
    assert not _brute_increasing(x, y, 0.6 * behind, 0.8 * behind)
    assert not radii_increase_by_bound(x, y, 0.6 * behind, 0.8 * behind)


def test_band_columns_hold_the_exact_window():
    """Brute force on random blocks: every column before s0 lies below the tip circle in every
    row, every column from s1 on beyond the root circle, and column s0 below it in every row
    (the window starts one column before the first that reaches the tip)."""
    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(300):
        m = int(rng.integers(3, 80))
        y = 49.0 + np.cumsum(rng.uniform(0.001, 0.05, m))
        x = rng.normal(0.0, 0.3, m)
        n = int(rng.integers(1, 20))
        ux, uy = rng.normal(0.0, 0.2, n), rng.normal(0.0, 0.2, n)
        if not radii_increase_by_bound(x, y, ux, uy):
            continue
        r2 = (x[None, :] + ux[:, None]) ** 2 + (y[None, :] + uy[:, None]) ** 2
        r = np.sqrt(r2)
        tip = float(rng.uniform(r.min(), r[:, -1].min()))  # every row's last sample beyond
        root = float(rng.uniform(tip, r.max() + 0.2))
        s0, s1 = bl._band_columns(x, y, ux, uy, tip, root)
        assert 0 <= s0 < s1 <= m
        assert np.all(r2[:, :s0] < tip * tip)
        if s0 > 0:
            assert np.all(r2[:, s0] < tip * tip)
        assert np.all(r2[:, s1:] > root * root)
        checked += 1
    assert checked > 100
