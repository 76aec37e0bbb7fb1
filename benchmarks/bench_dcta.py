"""Benchmark: the DCTA design (dcta-100-102: 5 sections, conjugate CS from the swept flanks) and
fuzzed DCTA variants, beside a reference computed in the same process.

The reference is the swept boundary of *one* flank of the middle section computed the way it was
before issue 11 (every refinement candidate's flank placed whole, one ``np.interp`` per
(position, radius) pair): the ratio design / reference is stable on a loaded machine, and the
new boundary is checked bit for bit against it.  Wall and process CPU times are both printed
(CPU time is the steadier figure on a shared machine).

    .venv/bin/python benchmarks/bench_dcta.py [runs]

Measured on the 2-core development machine (shared, load average 3-9) at the start of issue 11:
design 11-26 s wall; 2 sections with analysis.flank_samples = 24: 23 s, = 40: 31 s.  Before the
"DCTA design <= 1 s" work the design took a median 1.69 s on the idle machine (cProfile: the
PCHIP profile evaluated twice per backlash block, every flank sample placed for the swept
boundary, every refinement pair bisected); see :data:`BEFORE_1S` for the figures beside it.
After it (shared machine, load 1.5-2.5): design 1.14-1.21 s where the files before it took
1.52-1.66 s in the same conditions, design / reference 14.7-16.3 (before 19-21): the 1 s target
is not met; what is left is the spline evaluation in the backlash blocks (scipy, ~0.2 s), the
placed samples and per-position np.interp of the swept boundary (~0.35 s) and the envelopes.
"""

from __future__ import annotations

import dataclasses
import math
import statistics
import sys
import time

import numpy as np

from strainwave import design, load_preset
from strainwave.conjugate import cs_profile
from strainwave.conjugate.swept import SweptFlank

TARGET_S = 1.0
BEFORE = "11-26 s (fuzzed: 2 sections, flank_samples 24 -> 23 s, 40 -> 31 s)"
BEFORE_1S = (
    "1.69 s median on the idle machine; on the shared machine (load 2.5-3) 2.05 s wall, "
    "design / reference 24.4, dcta / seed 5.9-6.6"
)


def reference_swept_flank(curve, flank, z1, z2, radii, phi, flank_samples=600):
    """The swept boundary as computed before issue 11 (see tests/test_speed_invariance.py)."""
    from strainwave.kinematics.motion import tooth_to_cs, wg_angle

    def transform(ph):
        t = flank.samples(flank_samples)
        frame = curve.frame(ph)
        phi_h = wg_angle(ph, z1, z2)
        x = tooth_to_cs(frame, phi_h, flank.points(t))
        r = np.hypot(x[..., 0], x[..., 1])
        space = np.round((phi_h + frame.polar_angle) * z2 / (2 * math.pi))
        zeta = (np.arctan2(x[..., 0], x[..., 1]) - (2 * math.pi / z2) * space[:, None]) * flank.side
        return r, zeta

    def at(r, zeta, rad):
        out = np.full(rad.size, -np.inf)
        ok = (rad >= r[0]) & (rad <= r[-1])
        if ok.any():
            out[ok] = np.interp(rad[ok], r, zeta)
        return out

    r, zeta = transform(phi)
    z = np.stack([at(r[i], zeta[i], radii) for i in range(phi.size)])
    best = np.argmax(z, axis=0)
    eta = z[best, np.arange(radii.size)]
    reached = np.isfinite(eta)
    phi_best = phi[best]
    width = float(np.max(np.diff(phi)))
    idx = np.nonzero(reached)[0]
    for _ in range(3):
        offs = np.linspace(-width, width, 21)
        cand = phi_best[reached][:, None] + offs[None, :]
        rr = radii[reached]
        zz = np.full(cand.shape, -np.inf)
        for j in range(cand.shape[1]):
            rj, zj = transform(cand[:, j])
            zz[:, j] = [at(rj[i], zj[i], rr[i : i + 1])[0] for i in range(rr.size)]
        k = np.argmax(zz, axis=1)
        better = zz[np.arange(k.size), k]
        upd = better > eta[reached]
        eta[idx[upd]] = better[upd]
        phi_best[idx[upd]] = cand[np.arange(k.size), k][upd]
        width /= 10.0
    return eta, reached


def timed(fn, runs: int):
    wall, cpu, out = [], [], None
    for _ in range(runs):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return statistics.median(wall), statistics.median(cpu), out


def variant(samples: int, sections: int):
    p = load_preset("dcta-100-102")
    return dataclasses.replace(
        p,
        analysis=dataclasses.replace(p.analysis, flank_samples=samples),
        cup=dataclasses.replace(p.cup, section_count=sections, reference_section=None),
    )


def main() -> int:
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    p = load_preset("dcta-100-102")
    # capture the swept-flank inputs of the middle section while warming up
    seen = []
    orig = cs_profile.SweptFlank

    class Capture(orig):  # type: ignore[misc, valid-type]
        def __init__(self, *a, **k):
            super().__init__(*a, **k)
            seen.append(a)

    cs_profile.SweptFlank = Capture
    try:
        design(p)
    finally:
        cs_profile.SweptFlank = orig
    curve, flank, z1, z2, live = seen[4]  # section 3, right flank
    radii = np.linspace(50.2, 51.4, 60)
    w, c, r = timed(lambda: design(p), runs)
    # the design as issue 11 timed it: no kinematics spread (issue 16 added it later)
    qw, qc, _ = timed(lambda: design(p, extras=False), runs)
    seed = load_preset("seed-L80")
    design(seed)
    sw_, sc_, _ = timed(lambda: design(seed), runs)
    rw, rc, ref = timed(
        lambda: reference_swept_flank(curve, flank, z1, z2, radii, live), max(3, runs)
    )
    new = SweptFlank(curve, flank, z1, z2, live).boundary(radii)
    same = np.array_equal(new[0], ref[0]) and np.array_equal(new[1], ref[1])
    print("dcta-100-102 design (5 sections, conjugate CS, both flanks, planar comparison)")
    print(
        f"  design():  median wall {w:6.3f} s, CPU {c:6.3f} s over {runs} runs "
        f"(target <= {TARGET_S:g} s on the idle machine: {'met' if w <= TARGET_S else 'NOT met'})"
    )
    print(
        f"  design(extras=False), as issue 11 timed it (no kinematics spread): median wall "
        f"{qw:6.3f} s, CPU {qc:6.3f} s ({'met' if qw <= TARGET_S else 'NOT met'})"
    )
    print(
        f"  reference (one flank, 60 radii, pre-issue-11 swept boundary): wall {rw:6.3f} s, "
        f"CPU {rc:6.3f} s; design / reference = {w / rw:4.2f} (wall), {c / rc:4.2f} (CPU)"
    )
    print(
        f"  seed-L80 design in the same process: wall {sw_:6.3f} s, CPU {sc_:6.3f} s "
        f"(0.29-0.32 s on the idle machine at the start of issue 11): dcta / seed = "
        f"{w / sw_:4.2f} (wall), {c / sc_:4.2f} (CPU)"
    )
    print(f"  new boundary bit for bit equal to the reference: {same}")
    for samples in (24, 40):
        vw, vc, _ = timed(lambda s=samples: design(variant(s, 2)), 3)
        print(
            f"  fuzzed variant: 2 sections, flank_samples = {samples}: wall {vw:6.3f} s, "
            f"CPU {vc:6.3f} s"
        )
    print(f"  before issue 11: {BEFORE}")
    print(f"  before the <= 1 s work: {BEFORE_1S}")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
