"""The journal that makes a sweep resumable, and the Parquet / CSV tables.

Journal: ``DIR/.strainwave-sweep/journal.jsonl``, one JSON line per finished design
(``{"hash", "collect", "row"}``), appended, flushed and fsync'ed as each row arrives, so an
interrupted or crashed sweep loses no finished row.  A rerun reads it and computes only the
designs whose ``(design_hash, collect signature)`` it does not hold: nothing is computed twice.
A torn last line (a crash in the middle of a write) is ignored and the design recomputed.  An
exclusive lock (``flock``) keeps two sweeps from writing one journal at the same time.

Tables: one row per design in SPEC order; the columns are the varied keys (named as in the
SPEC), ``design_hash``, ``status``, ``error``, then the collected figures in the order they
first appear.  ``results.parquet`` (pyarrow) and ``results.csv`` hold the same values (floats in
the CSV by ``repr``, so they read back bit for bit; empty cells are null).
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Iterable
from pathlib import Path
from typing import IO, Any

from ..io.outdir import OutDirError

__all__ = ["Journal", "JOURNAL_DIR", "table_columns", "write_tables", "read_table"]

#: The directory (inside ``--out``) that holds the journal; kept after the sweep (the cache
#: that makes a rerun instant); removing it only makes a rerun compute everything again.
JOURNAL_DIR = ".strainwave-sweep"
JOURNAL_NAME = "journal.jsonl"


class Journal:
    """Append-only record of finished rows; use as a context manager (takes the lock)."""

    def __init__(self, out_dir: Path) -> None:
        self.dir = Path(out_dir) / JOURNAL_DIR
        self.path = self.dir / JOURNAL_NAME
        self.rows: dict[tuple[str, str], dict[str, Any]] = {}
        self._f: IO[str] | None = None

    def __enter__(self) -> Journal:
        import fcntl

        self.dir.mkdir(parents=True, exist_ok=True)
        f = open(self.path, "a+", encoding="utf-8")
        try:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.close()
            raise OutDirError(
                f"another sweep is writing into {str(self.dir.parent)!r} (its journal is locked)"
            ) from None
        self._f = f
        f.seek(0)
        text = f.read()
        for line in text.splitlines():
            try:
                rec = json.loads(line)
                self.rows[(rec["hash"], rec["collect"])] = rec["row"]
            except (ValueError, KeyError, TypeError):
                continue  # a torn line: that design is computed again
        if text and not text.endswith("\n"):
            f.write("\n")
            f.flush()
        return self

    def __exit__(self, *exc: object) -> None:
        if self._f is not None:
            self._f.close()
            self._f = None

    def get(self, design_hash: str, collect: str) -> dict[str, Any] | None:
        """The stored row of a design, or None."""
        return self.rows.get((design_hash, collect))

    def add(self, design_hash: str, collect: str, row: dict[str, Any]) -> None:
        """Append one finished row durably (flush + fsync) before returning."""
        assert self._f is not None, "Journal.add outside 'with'"
        line = json.dumps(
            {"hash": design_hash, "collect": collect, "row": row},
            separators=(",", ":"),
            allow_nan=False,
        )
        self._f.write(line + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())
        self.rows[(design_hash, collect)] = row


def table_columns(keys: list[str], rows: Iterable[dict[str, Any]]) -> list[str]:
    """Column order: the varied keys, the identity columns, then figures as first seen."""
    cols = [*keys, "design_hash", "status", "error"]
    seen = set(cols)
    for r in rows:
        for k in r:
            if k not in seen:
                seen.add(k)
                cols.append(k)
    return cols


def _csv_cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _arrow_table(columns: list[str], rows: list[dict[str, Any]]) -> Any:
    import pyarrow as pa

    arrays = {}
    for c in columns:
        values = [r.get(c) for r in rows]
        kinds = {type(v) for v in values if v is not None}
        if kinds <= {int, float} and float in kinds:
            values = [None if v is None else float(v) for v in values]
        elif len(kinds) > 1:  # mixed types in one column: text
            values = [None if v is None else _csv_cell(v) for v in values]
        arrays[c] = pa.array(values)
    return pa.table(arrays)


def write_tables(out: Path, columns: list[str], rows: list[dict[str, Any]]) -> list[Path]:
    """Write ``results.parquet`` and ``results.csv`` into ``out``; return both paths."""
    import pyarrow.parquet as pq

    table = _arrow_table(columns, rows)
    pq_path = out / "results.parquet"
    # no statistics / no created_by timestamp differences: the same rows give the same bytes
    pq.write_table(table, pq_path, compression="zstd")
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        w.writerow([_csv_cell(r.get(c)) for c in columns])
    csv_path = out / "results.csv"
    csv_path.write_text(buf.getvalue(), encoding="utf-8")
    return [pq_path, csv_path]


def read_table(path: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """The rows of a ``results.parquet`` as dicts (for tests and the optimiser)."""
    import pyarrow.parquet as pq

    return pq.read_table(path).to_pylist()
