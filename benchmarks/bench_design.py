"""Benchmark: the seed-L80 design (9 sections: envelope, fit, backlash maps of both flanks
at 0.05 deg over a half-wave, planar comparison) and the whole CLI run.

Two design figures: the design issue 11 set its target for (``design(p, extras=False)``: the
sections, both flanks, the planar comparison) and the full default ``design(p)``, which adds
what later issues brought (the FS-shift compensation variant with its own backlash maps, and
the kinematics spread: every section's envelope again under the other kinematics model).

Prints the median of several runs and, beside it, a straightforward dense-sampling reference
computed in the same run: theta2 of every section from the boundary swept by the FS tooth over
20,000 sampled positions (no equation of meshing), with its agreement to the design.

    .venv/bin/python benchmarks/bench_design.py
"""

from __future__ import annotations

import math
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from strainwave import design, load_preset
from strainwave.design import section_curve
from strainwave.fitting import fit_involute_flank
from strainwave.verify import swept_boundary

TARGET_DESIGN_S = 0.15  # issue 11: <= 0.15 s, aim 0.1 s (0.29-0.32 s at its start)
TARGET_CLI_S = 0.7  # issue 11: design --no-bundle as a process (0.87-1.17 s at its start)


def median_time(fn, runs: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def dense_reference(params, result, positions: int = 20000) -> list[float]:
    """theta2 per section from a brute-force sweep of FS positions over [-2, 12] deg."""
    g = result.geometry
    phi = np.radians(np.linspace(-4.0, 14.0, positions))
    radii = np.linspace(g.form_radius + 0.45, g.ra1 + 0.45, 60)  # CS-frame radii of the flank
    out = []
    for s in result.sections:
        curve = section_curve(params, s.w0)
        r = radii[(radii >= s.profile.tip_radius) & (radii <= s.profile.root_radius)]
        t0 = np.interp(r, s.envelope[1].radius, s.envelope[1].t)
        zmax = swept_boundary(curve, g, r, t0, phi)
        out.append(fit_involute_flank(r, zmax, g.pressure_angle, g.rb2).theta2)
    return out


def main() -> int:
    p = load_preset("seed-L80")
    design(p)  # warm-up (imports, caches)
    t_design, _ = median_time(lambda: design(p, extras=False), 9)
    t_full, r = median_time(lambda: design(p), 7)
    t_ref, ref = median_time(lambda: dense_reference(p, r), 3)
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [
            sys.executable,
            "-m",
            "strainwave",
            "design",
            "--example",
            "seed-L80",
            "--out",
            tmp + "/o",
            "--no-bundle",
        ]
        t_cli, _ = median_time(lambda: subprocess.run(cmd, check=True, capture_output=True), 5)
    diff = max(abs(math.degrees(a - s.theta2)) for a, s in zip(ref, r.sections, strict=True))
    print("seed-L80 design (9 sections, both flanks, 0.05 deg, planar comparison)")
    print(
        f"  design(extras=False):       median {t_design:7.3f} s  (target <= {TARGET_DESIGN_S} s)"
    )
    print(
        f"  design() with its extras:   median {t_full:7.3f} s  (+ FS-shift variant, kinematics"
        " spread)"
    )
    print(
        f"  dense-sampling reference:   median {t_ref:7.3f} s  (theta2 only, 20,000 positions;"
        f" ratio {t_ref / t_design:5.1f}x the core design)"
    )
    print(
        f"  reference vs design theta2: max |diff| {diff:.2e} deg "
        "(the reference fits only 60 radii on the CS band)"
    )
    print(f"  CLI run, process start to exit: median {t_cli:6.3f} s  (target <= {TARGET_CLI_S} s)")
    ok = t_design <= TARGET_DESIGN_S and t_cli <= TARGET_CLI_S
    print("  PASS" if ok else "  OVER TARGET")
    return 0


if __name__ == "__main__":
    sys.exit(main())
