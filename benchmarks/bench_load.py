"""Benchmark of strainwave load on seed-L80: the FE step (both teeth, cold) and one torque
(spatial and planar, every mesh phase) after the FE is cached; prints medians of 5 runs.

Run: .venv/bin/python benchmarks/bench_load.py
"""

from __future__ import annotations

import statistics
import time

import strainwave
from strainwave.io.config import load_preset
from strainwave.load import fe_tooth
from strainwave.load.compliance import design_compliance
from strainwave.load.pairs import pair_model
from strainwave.load.params import load_params_from_dict, resolve
from strainwave.load.rating import _context, solve_case


def main() -> None:
    r = strainwave.design(load_preset("seed-L80"))
    lp = load_params_from_dict({"torque_Nm": 100})
    rl = resolve(lp, r)
    fe, one = [], []
    for _ in range(5):
        fe_tooth.tooth_compliance.cache_clear()
        t = time.perf_counter()
        dc = design_compliance(
            r, rl.rim_thickness, rl.cs_outer_radius, lp.flexspline, lp.circular_spline
        )
        fe.append(time.perf_counter() - t)
    ctx = _context(r, rl)
    models = [
        pair_model(r, dc, rl.face_widths, planar, rl.root_fillet_radius) for planar in (False, True)
    ]
    for _ in range(5):
        t = time.perf_counter()
        for m in models:
            solve_case(m, ctx, 100e3, r)
        one.append(time.perf_counter() - t)
    print(f"FE compliance (FS + CS teeth, refinement 1): median {statistics.median(fe):.3f} s")
    print(
        f"one torque, spatial + planar, {lp.phases} phases x 9 sections x 100 teeth x 2 flanks:"
        f" median {statistics.median(one):.3f} s"
    )


if __name__ == "__main__":
    main()
