"""Long jobs of the web app: the report bundle (a thread) and the solids (the CAD worker).

A job has an unguessable id (:func:`secrets.token_urlsafe`), the only handle to it: a page
knows the ids it started, no request lists jobs, so two browser sessions never see each
other's work.  Every job reports ``done / total`` and a label, and can be cancelled: the bundle
cooperatively (its progress callback raises), the solids by terminating the worker process
(:mod:`strainwave.ui.cadworker`), which is then started afresh.  Each job owns a temporary
directory, removed when the job is evicted (the manager keeps the newest :data:`MAX_JOBS`) or
the server stops.
"""

from __future__ import annotations

import os
import queue
import re
import secrets
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import traceback
import zipfile
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

__all__ = ["Job", "JobManager", "Cancelled", "JOB_ID", "MAX_JOBS", "CAD_TIMEOUT"]

#: The form of a job id (checked before any lookup).
JOB_ID = re.compile(r"^[A-Za-z0-9_-]{16,64}$")
#: Jobs kept (finished ones beyond this are evicted with their files, oldest first).
MAX_JOBS = 16
#: Seconds a CAD job may run before it is stopped.
CAD_TIMEOUT = 600.0


class Cancelled(Exception):
    """Raised inside a cooperative job when its cancel was requested."""


@dataclass
class Job:
    """One long job: state ``queued`` / ``running`` / ``done`` / ``error`` / ``cancelled``."""

    kind: str
    dir: Path
    id: str = field(default_factory=lambda: secrets.token_urlsafe(18))
    state: str = "queued"
    done: int = 0
    total: int = 1
    label: str = "queued"
    message: str = ""
    created: float = field(default_factory=time.monotonic)
    started: float | None = None
    finished: float | None = None
    file: Path | None = None
    file_name: str = ""
    meshes: dict[str, tuple[bytes, bytes, tuple[float, float, float]]] = field(default_factory=dict)
    params: dict[str, Any] = field(default_factory=dict)
    #: the job's input (a CAD job: design dict, teeth, parts)
    payload: Any = field(default=None, repr=False)
    cancel_event: threading.Event = field(default_factory=threading.Event)

    @property
    def finished_state(self) -> bool:
        """True once the job is done, failed or cancelled."""
        return self.state in ("done", "error", "cancelled")

    def progress(self, done: int, total: int, label: str) -> None:
        """Progress callback; raises :class:`Cancelled` once a cancel is requested."""
        if self.cancel_event.is_set():
            raise Cancelled
        self.done, self.total, self.label = int(done), max(int(total), 1), str(label)

    def public(self) -> dict[str, Any]:
        """What the page sees of the job."""
        now = time.monotonic()
        start = self.started or now
        return {
            "id": self.id,
            "kind": self.kind,
            "state": self.state,
            "done": self.done,
            "total": self.total,
            "label": self.label,
            "message": self.message,
            "elapsed_s": round((self.finished or now) - start, 3) if self.started else 0.0,
            "file": self.file_name if self.file else None,
            "parts": {
                name: {
                    "vertices": len(v) // 12,
                    "triangles": len(t) // 12,
                    "colour": list(c),
                }
                for name, (v, t, c) in self.meshes.items()
            },
            **self.params,
        }


class JobManager:
    """Holds the jobs of one server; one CAD worker process, one CAD job at a time."""

    def __init__(self, max_jobs: int = MAX_JOBS) -> None:
        self._jobs: OrderedDict[str, Job] = OrderedDict()
        self._lock = threading.Lock()
        self._max = max_jobs
        self._root = Path(tempfile.mkdtemp(prefix="strainwave-ui-"))
        self._cad_queue: queue.Queue[Job | None] = queue.Queue()
        self._cad_thread: threading.Thread | None = None
        self._proc: Any = None
        self._conn: Any = None
        self._send: Any = None
        self._ready = False
        self._closing = False

    # -- bookkeeping -------------------------------------------------------------------------
    def _new(self, kind: str, **params: Any) -> Job:
        with self._lock:
            if self._closing:
                raise RuntimeError("the server is stopping")
            d = Path(tempfile.mkdtemp(prefix=f"{kind}-", dir=self._root))
            job = Job(kind=kind, dir=d, params=params)
            self._jobs[job.id] = job
            old = [j for j in self._jobs.values() if j.finished_state]
            while len(self._jobs) > self._max and old:
                gone = old.pop(0)
                self._jobs.pop(gone.id, None)
                shutil.rmtree(gone.dir, ignore_errors=True)
            return job

    def get(self, job_id: str) -> Job | None:
        """The job with this id, or None (also for a malformed id)."""
        if not JOB_ID.match(job_id):
            return None
        with self._lock:
            return self._jobs.get(job_id)

    def cancel(self, job_id: str) -> Job | None:
        """Request the job's cancel; a queued job is cancelled at once."""
        job = self.get(job_id)
        if job is None:
            return None
        job.cancel_event.set()
        if job.state == "queued":
            job.state, job.label, job.finished = "cancelled", "cancelled", time.monotonic()
        return job

    # -- thread jobs (the bundle) ------------------------------------------------------------
    def submit_thread(
        self, kind: str, work: Callable[[Job], tuple[Path, str]], **params: Any
    ) -> Job:
        """Run ``work(job) -> (file, download name)`` in a thread; it reports through
        ``job.progress`` (which raises :class:`Cancelled` after a cancel)."""
        job = self._new(kind, **params)

        def run() -> None:
            job.state, job.started, job.label = "running", time.monotonic(), "starting"
            try:
                path, name = work(job)
            except Cancelled:
                job.state, job.label = "cancelled", "cancelled"
            except Exception as exc:  # noqa: BLE001 - reported to the page, one line
                job.state, job.label = "error", "failed"
                last = traceback.extract_tb(exc.__traceback__)[-1]
                job.message = f"{type(exc).__name__}: {exc} ({Path(last.filename).name})"
            else:
                job.file, job.file_name = path, name
                job.state, job.label, job.done = "done", "done", job.total
            job.finished = time.monotonic()

        threading.Thread(target=run, name=f"strainwave-{kind}-{job.id[:6]}", daemon=True).start()
        return job

    # -- CAD jobs (the worker process) -------------------------------------------------------
    def prewarm(self) -> None:
        """Start the CAD worker now (it imports the kernel while the user looks around)."""
        with self._lock:
            self._ensure_worker()

    def _ensure_worker(self) -> None:
        if self._proc is not None and self._proc.poll() is None:
            return
        # a fresh interpreter (``python -m strainwave.ui.cadworker``), not multiprocessing's
        # spawn: that re-imports the parent's __main__ (a script, pytest), this imports nothing
        # of the parent; the two pipes are multiprocessing Connections on their own fds
        p2c_r, p2c_w = os.pipe()
        c2p_r, c2p_w = os.pipe()
        try:
            proc = subprocess.Popen(
                [sys.executable, "-m", "strainwave.ui.cadworker", str(p2c_r), str(c2p_w)],
                pass_fds=(p2c_r, c2p_w),
                stdin=subprocess.DEVNULL,
                close_fds=True,
            )
        finally:
            os.close(p2c_r)
            os.close(c2p_w)
        self._proc = proc
        self._send = Connection(p2c_w, readable=False)
        self._conn = Connection(c2p_r, writable=False)
        self._ready = False

    def _kill_worker(self) -> None:
        proc, conn, send = self._proc, self._conn, self._send
        self._proc = self._conn = self._send = None
        self._ready = False
        for c in (send, conn):
            if c is not None:
                c.close()
        if proc is not None:
            proc.terminate()
            try:
                proc.wait(5)
            except subprocess.TimeoutExpired:  # pragma: no cover - terminate is enough
                proc.kill()
                proc.wait(5)

    def submit_cad(self, result: Any, teeth: int | None, parts: list[str]) -> Job:
        """Queue a CAD job: the parts of ``result`` (a DesignResult)."""
        job = self._new("cad", teeth=teeth, parts_requested=list(parts))
        job.total = 3 * len(parts)
        job.payload = (result, teeth, list(parts))
        with self._lock:
            if self._cad_thread is None:
                self._cad_thread = threading.Thread(
                    target=self._cad_loop, name="strainwave-cad-jobs", daemon=True
                )
                self._cad_thread.start()
        self._cad_queue.put(job)
        return job

    def _cad_loop(self) -> None:
        while not self._closing:
            try:
                job = self._cad_queue.get(timeout=0.5)
            except queue.Empty:
                continue
            if job is None:
                return
            if job.state != "queued":
                continue
            try:
                self._run_cad(job)
            except Exception as exc:  # noqa: BLE001 - a broken pipe etc.: fail the job
                self._kill_worker()
                job.state, job.label = "error", "failed"
                job.message = f"{type(exc).__name__}: {exc}"
                job.finished = time.monotonic()

    def _run_cad(self, job: Job) -> None:
        result, teeth, parts = job.payload
        job.state, job.started = "running", time.monotonic()
        with self._lock:
            self._ensure_worker()
        if not self._ready:
            job.label = "starting the CAD kernel"
        self._send.send(("job", job.id, result, teeth, parts, str(job.dir)))
        deadline = time.monotonic() + CAD_TIMEOUT
        while True:
            stop = job.cancel_event.is_set() or self._closing
            if stop or time.monotonic() > deadline:
                self._kill_worker()
                job.state = "cancelled" if stop else "error"
                job.label = "cancelled" if stop else "timed out"
                if not stop:
                    job.message = f"stopped after {CAD_TIMEOUT:.0f} s"
                job.finished = time.monotonic()
                return
            if self._proc.poll() is not None:
                self._kill_worker()
                job.state, job.label, job.message = "error", "failed", "the CAD worker died"
                job.finished = time.monotonic()
                return
            if not self._conn.poll(0.05):
                continue
            msg = self._conn.recv()
            if msg[0] == "ready":
                self._ready = True
                continue
            if msg[1] != job.id:  # pragma: no cover - one job at a time
                continue
            if msg[0] == "progress":
                _, _, done, total, label = msg
                job.done, job.total, job.label = done, total, label
            elif msg[0] == "error":
                job.state, job.label, job.message = "error", "failed", msg[2]
                job.finished = time.monotonic()
                return
            elif msg[0] == "done":
                _, _, meshes, files = msg
                job.meshes = meshes
                job.file, job.file_name = self._step_download(job, files)
                job.state, job.label, job.done = "done", "done", job.total
                job.finished = time.monotonic()
                return

    @staticmethod
    def _step_download(job: Job, files: list[str]) -> tuple[Path, str]:
        if len(files) == 1:
            return job.dir / files[0], files[0]
        path = job.dir / "solids.zip"
        with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
            for name in files:
                z.write(job.dir / name, name)
        return path, "solids.zip"

    # -- shutdown ----------------------------------------------------------------------------
    def close(self) -> None:
        """Cancel every job, stop the worker, remove every job's files."""
        with self._lock:
            self._closing = True
            jobs = list(self._jobs.values())
        for job in jobs:
            job.cancel_event.set()
        self._cad_queue.put(None)
        if self._cad_thread is not None:
            self._cad_thread.join(10)
        if self._send is not None:
            try:
                self._send.send(("stop",))
            except OSError:  # pragma: no cover - the worker is gone already
                pass
        self._kill_worker()
        shutil.rmtree(self._root, ignore_errors=True)
