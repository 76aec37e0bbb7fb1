"""A sweep, start to end: check ``--out``, evaluate what the journal lacks, write the tables.

Order (every check before any design is computed): the SPEC (by the caller), ``--out``
(:class:`strainwave.io.outdir.OutputDir` rules; a directory that holds nothing but a journal
of ours counts as ours), the executor options, the Parquet engine.  Then the journal is opened
in ``DIR`` (created if needed) and every finished row is written to it as it arrives; finally
``results.parquet``, ``results.csv``, ``spec.toml``, the report and ``manifest.json`` are
switched in at once.
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import StrainwaveError
from ..io.outdir import OutputDir, prepare_output
from .execute import Executor
from .spec import Collect, Point, SweepSpec
from .store import JOURNAL_DIR, Journal, table_columns, write_tables

__all__ = ["run_sweep", "SweepSummary", "Progress", "evaluate_points", "output_dir", "rows_of"]


class Progress:
    """``sweep [#####.....] 12/200  3.4 designs/s  ETA 0:55  (1 failed)`` on stderr, only
    when stderr is a terminal (``force=True`` shows it anyway)."""

    def __init__(self, total: int, label: str = "sweep", *, force: bool = False) -> None:
        self.total, self.label = total, label
        self.on = force or sys.stderr.isatty()
        self.done = self.failed = 0
        self.t0 = time.monotonic()
        self._last = 0.0

    def step(self, ok: bool) -> None:
        """One more row finished."""
        self.done += 1
        self.failed += not ok
        now = time.monotonic()
        if self.on and (now - self._last > 0.1 or self.done >= self.total):
            self._last = now
            self.draw(now)

    def draw(self, now: float) -> None:
        """Redraw the bar."""
        width = 30
        fill = int(width * self.done / self.total) if self.total else width
        rate = self.done / (now - self.t0) if now > self.t0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else float("nan")
        eta = "--:--" if left != left else f"{int(left // 60)}:{int(left % 60):02d}"
        bad = f"  ({self.failed} failed)" if self.failed else ""
        sys.stderr.write(
            f"\r{self.label} [{'#' * fill}{'.' * (width - fill)}] {self.done}/{self.total}  "
            f"{rate:.2f} designs/s  ETA {eta}{bad}   "
        )
        if self.done >= self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


@dataclass
class SweepSummary:
    """What a sweep did (the command prints it)."""

    total: int
    computed: int
    skipped: int
    ok: int
    failed: int
    feasible: int
    duplicates: int
    where: str
    seconds: float
    files: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def _only_journal(path: Path) -> bool:
    try:
        names = os.listdir(path)
    except OSError:
        return False
    return bool(names) and set(names) <= {JOURNAL_DIR}


def output_dir(path: str | os.PathLike[str], force: bool) -> OutputDir:
    """The checked ``--out`` (a directory holding only a journal of ours needs no --force)."""
    p = Path(path)
    return prepare_output(p, force=force or (p.is_dir() and _only_journal(p)))


def _need_pyarrow() -> None:
    try:
        import pyarrow
        import pyarrow.parquet  # noqa: F401
    except ImportError as exc:
        raise StrainwaveError(
            f"the sweep tables need pyarrow ({exc}); install strainwave[sweep]"
        ) from None


def evaluate_points(
    points: Sequence[Point],
    collect: Collect,
    executor: Executor,
    journal: Journal,
    progress: Progress | None = None,
    on_row: Callable[[str, dict[str, Any]], None] | None = None,
) -> tuple[dict[str, dict[str, Any]], int]:
    """Rows of ``points`` by design hash: from the journal, or computed (and journaled).

    Returns ``(rows, computed)``.
    """
    sig = collect.signature()
    rows: dict[str, dict[str, Any]] = {}
    tasks = []
    for pt in points:
        if pt.design_hash in rows:
            continue
        old = journal.get(pt.design_hash, sig)
        if old is not None:
            rows[pt.design_hash] = old
        elif pt.error is not None:  # not a valid design: a row at once, nothing to compute
            rows[pt.design_hash] = {"status": pt.error[0], "error": pt.error[1]}
        else:
            tasks.append((pt.design_hash, pt.design))
            rows[pt.design_hash] = {}
    if progress is not None:
        progress.total = len(tasks)

    def done(h: str, row: dict[str, Any]) -> None:
        journal.add(h, sig, row)
        rows[h] = row
        if progress is not None:
            progress.step(row.get("status") == "ok")
        if on_row is not None:
            on_row(h, row)

    if tasks:
        executor.run(tasks, collect.fields, collect.checks, done)
    return rows, len(tasks)


def rows_of(
    keys: list[str], points: Sequence[Point], by_hash: dict[str, dict[str, Any]]
) -> list[dict[str, Any]]:
    """The table rows in SPEC order: varied values, identity, then the collected figures."""
    out = []
    for pt in points:
        r = by_hash[pt.design_hash]
        row: dict[str, Any] = {k: pt.values.get(k) for k in keys}
        row["design_hash"] = pt.design_hash
        row["status"] = r.get("status")
        row["error"] = r.get("error")
        row.update({k: v for k, v in r.items() if k not in ("status", "error")})
        if row["status"] != "ok":
            row["feasible"] = False
        out.append(row)
    return out


def run_sweep(
    spec: SweepSpec,
    out_dir: str | os.PathLike[str],
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    force: bool = False,
    report: bool = True,
    progress: bool | None = None,
) -> SweepSummary:
    """Run ``spec`` into ``out_dir`` (see the module docstring); return the summary."""
    t0 = time.monotonic()
    output_dir(out_dir, force)  # refuses a bad --out before any work
    executor = Executor(workers, scheduler)
    _need_pyarrow()
    out_path = Path(out_dir)
    bar = Progress(0, force=bool(progress)) if progress is not False else None
    with contextlib.ExitStack() as stack:
        stack.enter_context(executor)  # connects / starts the cluster before anything is written
        out_path.mkdir(exist_ok=True)
        journal = stack.enter_context(Journal(out_path))  # locked until the tables are in
        sig = spec.collect.signature()
        before = sum(journal.get(p.design_hash, sig) is not None for p in spec.points)
        by_hash, computed = evaluate_points(spec.points, spec.collect, executor, journal, bar)
        where = executor.describe()
        executor.__exit__()  # free the workers before the report is drawn
        rows = rows_of(spec.keys, spec.points, by_hash)
        columns = table_columns(spec.keys, rows)
        notes: list[str] = []
        out = output_dir(out_path, force)
        with out:
            assert out.tmp is not None
            tmp = out.tmp
            write_tables(tmp, columns, rows)
            (tmp / "spec.toml").write_text(spec.text, encoding="utf-8")
            if report:
                try:
                    from .report import write_report
                except ImportError as exc:
                    notes.append(f"report skipped ({exc}); install strainwave[plot]")
                else:
                    write_report(tmp, spec, columns, rows)
            from ..io.manifest import write_manifest

            write_manifest(
                tmp,
                input_text=spec.text,
                input_name=f"sweep of {spec.base_label}",
                extra={"sweep": {"designs": len(rows), "keys": spec.keys}},
            )
            files = out.commit()
    ok = sum(r["status"] == "ok" for r in rows)
    return SweepSummary(
        total=len(rows),
        computed=computed,
        skipped=before,
        ok=ok,
        failed=len(rows) - ok,
        feasible=sum(bool(r.get("feasible")) for r in rows),
        duplicates=spec.duplicates,
        where=where,
        seconds=time.monotonic() - t0,
        files=files,
        notes=notes,
    )
