"""strainwave sweep on Dask: serial = embedded LocalCluster = a separate scheduler and workers
started as processes on 127.0.0.1; a worker killed mid-sweep loses no row.

The scheduler and workers are real ``dask scheduler`` / ``dask worker`` processes on random
free ports; their lifetime is bounded (``--idle-timeout`` of the scheduler, ``--death-timeout``
of the workers) and they are always killed in a ``finally``.
"""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed")
pytest.importorskip("pyarrow")

import pyarrow.parquet as pq

from strainwave.cli import main
from strainwave.sweep.spec import parse_spec
from strainwave.sweep.store import JOURNAL_DIR, read_table
from strainwave.sweep.worker import evaluate

DASK = Path(sys.executable).parent / "dask"
SMALL = """base = "seed-L80"
[set]
"analysis.backlash_step_deg" = 0.2
"analysis.flank_samples" = 24
"cup.section_count" = 3
"cup.reference_section" = 2
[vary]
"wave_generator.deformation_coefficient" = [0.98, 1.0, 1.05]
"cup.cup_length_mm" = [60.0, 80.0]
"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@contextlib.contextmanager
def dask_cluster(workers: int = 2):
    """A ``dask scheduler`` and ``workers`` ``dask worker`` processes (no nanny: a killed
    worker stays dead); yields ``(address, [worker Popen, ...])``."""
    if not DASK.exists():
        pytest.skip("the dask command is not installed")
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "DASK_DISTRIBUTED__LOGGING__DISTRIBUTED": "error"}
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "env": env}
    procs: list[subprocess.Popen] = []
    try:
        procs.append(
            subprocess.Popen(
                [
                    str(DASK),
                    "scheduler",
                    "--host",
                    "127.0.0.1",
                    "--port",
                    str(port),
                    "--no-dashboard",
                    "--idle-timeout",
                    "300s",
                ],
                **quiet,
            )  # fmt: skip
        )
        wprocs = [
            subprocess.Popen(
                [
                    str(DASK),
                    "worker",
                    address,
                    "--nthreads",
                    "1",
                    "--no-nanny",
                    "--no-dashboard",
                    "--host",
                    "127.0.0.1",
                    "--death-timeout",
                    "60s",
                ],
                **quiet,
            )  # fmt: skip
            for _ in range(workers)
        ]
        procs += wprocs
        from distributed import Client

        with Client(address, timeout="60s") as c:
            c.wait_for_workers(workers, timeout=90)
        yield address, wprocs
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=10)


@pytest.mark.slow  # starts a LocalCluster and a scheduler with two workers (~15 s)
def test_serial_equals_local_cluster_equals_separate_scheduler(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text(SMALL, encoding="utf-8")
    outs = {k: tmp_path / k for k in ("serial", "local", "remote")}
    assert main(["sweep", str(spec), "--out", str(outs["serial"]), "--workers", "1",
                 "--no-report"]) == 0  # fmt: skip
    assert main(["sweep", str(spec), "--out", str(outs["local"]), "--workers", "2",
                 "--no-report"]) == 0  # fmt: skip
    assert "embedded Dask LocalCluster (2 worker processes)" in capsys.readouterr().out
    with dask_cluster(2) as (address, _):
        assert main(["sweep", str(spec), "--out", str(outs["remote"]), "--scheduler", address,
                     "--no-report"]) == 0  # fmt: skip
    assert f"on the Dask scheduler {address} (2 workers)" in capsys.readouterr().out
    tables = {k: pq.read_table(p / "results.parquet") for k, p in outs.items()}
    assert tables["serial"].num_rows == 6
    assert tables["serial"].equals(tables["local"])
    assert tables["serial"].equals(tables["remote"])
    csv = {k: (p / "results.csv").read_bytes() for k, p in outs.items()}
    assert csv["serial"] == csv["local"] == csv["remote"]
    assert all(r["status"] == "ok" for r in tables["serial"].to_pylist())


@pytest.mark.slow  # eight full designs on a two-worker cluster (~25 s)
def test_killed_worker_loses_no_row(tmp_path):
    """SIGKILL one of two workers while the sweep runs: the scheduler reschedules its task on
    the other worker, and every row arrives (full-resolution designs, ~0.6 s each)."""
    spec = tmp_path / "spec.toml"
    spec.write_text(
        'base = "seed-L80"\n[vary]\n"wave_generator.deformation_coefficient" = '
        "[0.96, 0.97, 0.98, 0.99, 1.0, 1.01, 1.02, 1.03]\n",
        encoding="utf-8",
    )
    out = tmp_path / "out"
    journal = out / JOURNAL_DIR / "journal.jsonl"
    with dask_cluster(2) as (address, workers):
        proc = subprocess.Popen(
            [sys.executable, "-m", "strainwave", "sweep", str(spec), "--out", str(out),
             "--scheduler", address, "--no-report"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        )  # fmt: skip
        try:
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline and proc.poll() is None:
                if journal.exists() and journal.read_text().count("\n") >= 1:
                    break
                time.sleep(0.02)
            done_at_kill = journal.read_text().count("\n") if journal.exists() else 0
            workers[0].send_signal(signal.SIGKILL)
            workers[0].wait(timeout=10)
            stdout, stderr = proc.communicate(timeout=240)
        finally:
            if proc.poll() is None:
                proc.kill()
    assert proc.returncode == 0, stderr
    assert 1 <= done_at_kill < 8, "the worker was not killed mid-sweep"
    assert workers[0].returncode == -signal.SIGKILL
    rows = read_table(out / "results.parquet")
    assert len(rows) == 8 and all(r["status"] == "ok" for r in rows), rows
    assert len(journal.read_text().splitlines()) == 8  # each row once
    # the rows are the designs' own: two checked against an in-process evaluation
    parsed = parse_spec(spec.read_text(), str(spec), tmp_path)
    for i in (0, 7):
        pt = parsed.points[i]
        ref = evaluate(pt.design, parsed.collect.fields, parsed.collect.checks)
        got = {k: v for k, v in rows[i].items() if k in ref}
        assert got == ref


@pytest.mark.slow  # waits for the 10 s connection timeout
def test_unreachable_scheduler_is_exit_2(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text(SMALL, encoding="utf-8")
    address = f"tcp://127.0.0.1:{_free_port()}"
    t0 = time.monotonic()
    assert main(["sweep", str(spec), "--out", str(tmp_path / "o"), "--scheduler", address]) == 2
    err = capsys.readouterr().err
    assert f"--scheduler: cannot connect to {address}" in err and err.count("\n") == 1
    assert time.monotonic() - t0 < 30
    assert not (tmp_path / "o").exists()  # nothing written before the connection
