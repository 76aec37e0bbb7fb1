"""Benchmark: ``strainwave design --example seed-L80 --no-bundle`` as a process, and what its
start costs, beside references run in the same session.

Prints medians of several runs of: the bare interpreter (``python -c pass``), the imports every
design needs (``import numpy, scipy.interpolate, scipy.optimize``: the core calls
``CubicSpline`` / ``PchipInterpolator`` and ``scipy.optimize.elementwise.find_root``),
the same imports after ``src/strainwave/_startup.py`` (which ``import strainwave`` runs first:
numpy's ``f2py`` and ``testing``, which scipy's array-API layer would otherwise run, deferred),
``import strainwave.cli``, ``strainwave --help`` and the design command itself.

    .venv/bin/python benchmarks/bench_cli.py [runs]

At the start of issue 11 (idle machine): the design command 0.87-1.17 s, of which
``import strainwave.cli`` 0.52 s; target <= 0.7 s.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TARGET_S = 0.7
#: strainwave/_startup.py, run on its own: what ``import strainwave`` does before scipy loads
STARTUP = Path(__file__).resolve().parents[1] / "src" / "strainwave" / "_startup.py"


def median_run(cmd: list[str], runs: int) -> float:
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main() -> int:
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    py = sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        rows = [
            ("python -c pass", [py, "-c", "pass"]),
            (
                "import numpy, scipy.interpolate, scipy.optimize",
                [py, "-c", "import numpy, scipy.interpolate, scipy.optimize"],
            ),
            (
                "the same, numpy.f2py / numpy.testing deferred",
                [
                    py,
                    "-c",
                    f"import runpy; runpy.run_path({str(STARTUP)!r}); "
                    "import numpy, scipy.interpolate, scipy.optimize",
                ],
            ),
            ("import strainwave.cli", [py, "-c", "import strainwave.cli"]),
            ("strainwave --help", [py, "-m", "strainwave", "--help"]),
            (
                "strainwave design --example seed-L80 --no-bundle",
                [
                    py,
                    "-m",
                    "strainwave",
                    "design",
                    "--example",
                    "seed-L80",
                    "--out",
                    tmp + "/o",
                    "--no-bundle",
                ],
            ),
        ]
        res = {name: median_run(cmd, runs) for name, cmd in rows}
    base = res["import numpy, scipy.interpolate, scipy.optimize"]
    print(f"process times, median of {runs} runs (ratio to the numpy + scipy imports)")
    for name, t in res.items():
        print(f"  {name:<50s} {t:6.3f} s  ({t / base:4.2f}x)")
    d = res["strainwave design --example seed-L80 --no-bundle"]
    print(f"  target for the design command <= {TARGET_S} s; before issue 11: 0.87-1.17 s (idle)")
    return 0 if d <= TARGET_S else 1


if __name__ == "__main__":
    raise SystemExit(main())
