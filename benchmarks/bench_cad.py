"""Timings of the CAD adapter on this machine (issue 3 targets in brackets).

    .venv/bin/python benchmarks/bench_cad.py [--repeat N] [--command]

Prints median wall times of: the full 202-tooth 9-section spatial CS built and written as STEP
(<= 15 s), the deformed 200-tooth FS (<= 30 s), the interference screen of the full FS and CS by
the mesh route (<= 5 s), one section clearance on the meshing-sector solids (<= 2 s), the peak
resident memory (<= 2 GB), and a fixed reference workload (numpy) to compare machines; then
(issue 11, <= 12 s) the whole command ``strainwave cad --example seed-L80`` as a process, with
its default checks and with ``--no-check``, median of N runs (at least 3), beside the same
reference measured in the same run, and the steps of its last checked run.  ``--command``: only
the command.
"""

from __future__ import annotations

import argparse
import math
import pathlib
import resource
import statistics
import sys
import tempfile
import time

import numpy as np


def _median(fn, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def _command(repeat: int, t_ref: float | None = None) -> int:
    """Time ``strainwave cad --example seed-L80`` as a process: with its default checks and with
    ``--no-check``, median of ``repeat`` runs each, beside the numpy reference run in this
    process (the ratio is steadier than the seconds on a shared machine)."""
    import json
    import os
    import re
    import subprocess

    repeat = max(repeat, 3)
    if t_ref is None:  # the full benchmark passes the one it measured first (after its OCC
        # work the same eigvalsh took 2.7 s instead of 0.024 s in the same process)
        t_ref, _ = _median(
            lambda: np.linalg.eigvalsh(np.random.default_rng(0).random((600, 600)) + np.eye(600)),
            repeat,
        )
    base = [sys.executable, "-m", "strainwave", "cad", "--example", "seed-L80"]
    rows = []
    steps = ""
    load0 = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        for label, extra in (("with checks (default)", []), ("--no-check", ["--no-check"])):
            times, cpus = [], []
            for i in range(repeat):
                out = f"{tmp}/{len(rows)}-{i}"
                r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                t = time.perf_counter()
                run = subprocess.run(
                    [*base, *extra, "--out", out], check=True, capture_output=True, text=True
                )
                times.append(time.perf_counter() - t)
                r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                # CPU of the process and its forked workers (all waited for): less sensitive to
                # the other users of a shared machine than the wall time
                cpus.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
                if not extra:
                    steps = run.stderr
            rep = json.loads(pathlib.Path(out, "cad_checks.json").read_text())
            rows.append((label, times, cpus, rep))
    load = os.getloadavg()[0]
    print(
        f"strainwave cad --example seed-L80 (median of {repeat} runs, {os.cpu_count()} CPUs, "
        f"load average {load0:.1f} before, {load:.1f} after)"
    )
    for label, times, cpus, rep in rows:
        med = statistics.median(times)
        spread = f"{min(times):.1f}-{max(times):.1f}"
        print(
            f"  {label:<24} median {med:6.2f} s (runs {spread} s; {med / t_ref:5.0f}x reference), "
            f"CPU {statistics.median(cpus):.1f} s (all processes; target <= 12 s wall)"
        )
        if "checks" in rep:
            ch = rep["checks"]
            v = ch["interference"]["volume_mm3"]["circular_spline"]
            sc = ch["section_clearance"]
            print(
                f"  {'':<24} interference {v:.2e} mm^3, clearance vs core max "
                f"{sc['max_difference_mm'] * 1e3:.3f} um over {sc['compared']} flanks"
            )
    print(f"  reference numpy eigvalsh 600x600: {t_ref:.3f} s (in this run)")
    print(
        "  target <= 12 s; before issue 11: 26-35 s wall, 24.8 s CPU (no checks, no cup, one "
        "process); before the task pool (00e5c0c): 20.4 s wall, 25.6 s CPU checked, 15.7 s / "
        "23.8 s --no-check"
    )
    # the steps of the last checked run: "cad [k/n] what (t s)" on stderr
    marks = re.findall(r"cad \[(\d+)/(\d+)\] (.*) \(([\d.]+) s\)", steps)
    if marks:
        print("  steps of the last checked run (time since the CAD stage began):")
        for k, n, what, t in marks:
            print(f"    {float(t):5.1f} s  [{k}/{n}] {what}")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument(
        "--command",
        action="store_true",
        help="only time `strainwave cad --example seed-L80` as a process (issue 11: <= 12 s; "
        "26-35 s before), beside the numpy reference (the full benchmark ends with it too)",
    )
    args = ap.parse_args()
    if args.command:
        return _command(args.repeat)
    from strainwave.design import design
    from strainwave.io.config import load_preset

    t_ref, _ = _median(
        lambda: np.linalg.eigvalsh(np.random.default_rng(0).random((600, 600)) + np.eye(600)),
        args.repeat,
    )
    t0 = time.perf_counter()
    from strainwave.cad import checks, occ, solids

    t_import = time.perf_counter() - t0
    p = load_preset("seed-L80")
    t_design, r = _median(lambda: design(p), args.repeat)
    tmp = pathlib.Path(tempfile.mkdtemp())

    def cs_step():
        part = solids.build_circular_spline(r, "spatial")
        occ.write_step(part.shape, tmp / "cs.step")
        return part

    t_cs, cs = _median(cs_step, args.repeat)
    t_fs, fs = _median(lambda: solids.build_flexspline(r), args.repeat)
    t_screen, inter = _median(
        lambda: checks.mesh_interference(fs.shape, cs.shape, checks.SCREEN_DEFLECTION), args.repeat
    )
    k = 11
    cs_k = solids.build_circular_spline(r, "spatial", teeth=k)
    fs_k = solids.build_flexspline(r, teeth=k)
    teeth = range(-(k // 2), k // 2 + 1)
    t_clear, sc = _median(
        lambda: checks.section_clearance(r, fs_k.shape, cs_k.shape, 5, teeth), args.repeat
    )
    core = checks.core_backlash(r, 5, sc.phi, 1)
    agree = float(np.max(np.abs(sc.clearance[1] - np.maximum(core, 0))))
    t_exact, v_exact = _median(
        lambda: checks.exact_interference(
            solids.build_flexspline(r, teeth=k, extra_rotation=math.radians(0.02)).shape, cs_k.shape
        ),
        1,
    )
    fine = checks.mesh_interference(fs_k.shape, cs_k.shape)["volume"]
    t_exact0, v_exact0 = _median(lambda: checks.exact_interference(fs_k.shape, cs_k.shape), 1)
    r50 = design(load_preset("seed-L50"))
    f50 = solids.build_flexspline(r50, teeth=k).shape
    v50 = {
        m: checks.mesh_interference(f50, solids.build_circular_spline(r50, m, teeth=k).shape)[
            "volume"
        ]
        for m in ("planar", "spatial")
    }
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # kB -> MB (Linux)
    rows = [
        ("reference: numpy eigvalsh 600x600", t_ref, None),
        ("import strainwave.cad (first)", t_import, None),
        ("design seed-L80", t_design, None),
        ("full spatial CS (202 teeth, 9 sections) + STEP", t_cs, 15.0),
        ("deformed FS (200 teeth, 9 sections)", t_fs, 30.0),
        ("interference screen full FS x CS (mesh, 2 um)", t_screen, 5.0),
        (f"section-5 clearance, {k} teeth, both flanks", t_clear, 2.0),
        (f"exact OCC common, {k}-tooth sectors, FS +0.02 deg", t_exact, None),
    ]
    print(f"strainwave CAD benchmark (median of {args.repeat}, python {sys.version.split()[0]})")
    for name, t, target in rows:
        tgt = f"(target <= {target:g} s)" if target else ""
        print(f"  {name:<52s} {t:8.3f} s {tgt}")
    print(f"  {'peak resident memory':<52s} {peak:8.0f} MB (target <= 2048 MB)")
    print(f"  full-model mesh interference, spatial design: {inter['volume']:.3e} mm^3")
    print(
        f"  {k}-tooth sector mesh (0.2 um) interference, spatial: {fine:.3e} mm^3; exact "
        f"{v_exact0:.3e} mm^3 ({t_exact0:.1f} s)"
    )
    print(f"  exact sector interference, FS turned 0.02 deg: {v_exact:.4f} mm^3")
    print(
        f"  seed-L50 {k}-tooth sectors, mesh: planar CS {v50['planar']:.4f} mm^3, spatial CS "
        f"{v50['spatial']:.3e} mm^3"
    )
    print(f"  section-5 clearance vs core backlash, right flank: max |diff| = {agree * 1e3:.3f} um")
    print(f"  CS volume {occ.volume(cs.shape):.3f} mm^3, FS volume {occ.volume(fs.shape):.3f} mm^3")
    print()
    return _command(args.repeat, t_ref)


if __name__ == "__main__":
    raise SystemExit(main())
