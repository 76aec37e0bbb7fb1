"""``strainwave sweep`` and ``strainwave optimize``: parse, call :mod:`strainwave.sweep`, print.

Imports only the standard library at module level: the CLI builds its parser on every run.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["register", "cmd_sweep", "cmd_optimize"]


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {n}")
    return n


def _common(sp: argparse.ArgumentParser, what: str) -> None:
    sp.add_argument("spec", nargs="?", metavar="SPEC", help=f"{what} SPEC file (TOML)")
    sp.add_argument("--example", metavar="NAME", help="use a built-in SPEC instead")
    sp.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="output directory (created if missing; a rerun into it resumes: finished designs "
        "are not computed again)",
    )
    sp.add_argument(
        "--workers",
        type=_positive_int,
        default=None,
        metavar="N",
        help="embedded Dask LocalCluster of N worker processes (default: one per core); "
        "1 runs serially in-process",
    )
    sp.add_argument(
        "--scheduler",
        metavar="tcp://HOST:PORT",
        help="run on an existing Dask scheduler (its workers need strainwave installed)",
    )
    sp.add_argument(
        "--force",
        action="store_true",
        help="write into a non-empty DIR that holds no strainwave manifest.json",
    )
    sp.add_argument("--no-report", action="store_true", help="write the tables only")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``sweep`` and ``optimize`` to the ``strainwave`` command."""
    s = subparsers.add_parser(
        "sweep", help="design many variants of a design (Dask); tables and a report"
    )
    _common(s, "sweep")
    s.set_defaults(func=cmd_sweep)
    o = subparsers.add_parser(
        "optimize", help="search design parameters (pymoo NSGA-II / GA); Pareto set, best.toml"
    )
    _common(o, "optimisation")
    o.set_defaults(func=cmd_optimize)


def cmd_sweep(args: argparse.Namespace) -> int:
    """Run ``strainwave sweep``; the exit status."""
    from .run import run_sweep
    from .spec import load_spec

    spec = load_spec(args.spec, args.example)
    s = run_sweep(
        spec,
        args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        force=args.force,
        report=not args.no_report,
    )
    dup = f", {s.duplicates} duplicate points dropped" if s.duplicates else ""
    out = sys.stdout
    out.write(
        f"sweep of {spec.base_label}: {s.total} designs ({s.computed} computed, "
        f"{s.skipped} from the journal{dup}) {s.where} in {s.seconds:.1f} s\n"
        f"{s.ok} ok, {s.failed} failed, {s.feasible} feasible (no interference, no check in "
        "error)\n"
    )
    for n in s.notes:
        out.write(f"note: {n}\n")
    out.write(f"wrote {Path(args.out) / 'results.parquet'} and results.csv\n")
    return 0


def cmd_optimize(args: argparse.Namespace) -> int:
    """Run ``strainwave optimize``; the exit status."""
    from .optimize import load_study, run_study

    study = load_study(args.spec, args.example)
    s = run_study(
        study,
        args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        force=args.force,
        report=not args.no_report,
    )
    out = sys.stdout
    for line in s.lines:
        out.write(line + "\n")
    if s.best is None:
        sys.stderr.write(
            "strainwave: design error: no feasible design found (see DIR/evaluations.csv)\n"
        )
        return 3
    out.write(f"wrote {Path(args.out) / 'best.toml'} and the Pareto set\n")
    return 0
