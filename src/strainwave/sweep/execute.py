"""Run rows: serially in-process, on an embedded Dask ``LocalCluster``, or on a scheduler.

:class:`Executor` is a context manager (it starts / connects the Dask client and always
closes it); :meth:`Executor.run` takes ``(design_hash, design dict)`` tasks and calls
``on_row(design_hash, row)`` in the calling process as each one finishes, in completion order.
Workers receive plain dicts and return plain dicts (:func:`strainwave.sweep.worker.evaluate`).

A worker that dies mid-task (killed, out of memory) is handled by Dask: the scheduler gives
its tasks to another worker.  A design that kills ``distributed.scheduler.allowed-failures``
workers in a row becomes a row with status ``KilledWorker``.
"""

from __future__ import annotations

import logging
import os
import re
import uuid
import warnings
from collections.abc import Callable, Sequence
from typing import Any

from ..errors import InputError, StrainwaveError

__all__ = ["Executor", "default_workers", "check_scheduler_address"]

Task = tuple[str, dict[str, Any] | None]
OnRow = Callable[[str, dict[str, Any]], None]

_ADDRESS = re.compile(r"^(tcp|tls|ws|wss|inproc|ucx)://[^\s/]+(:\d+)?/?$")


def default_workers() -> int:
    """The cores this process may use (the embedded cluster's default size)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def check_scheduler_address(address: str) -> str:
    """A Dask scheduler address such as ``tcp://10.0.0.5:8786`` (InputError otherwise)."""
    if not _ADDRESS.match(address):
        raise InputError(
            "--scheduler", f"got {address!r}; give a scheduler address such as tcp://HOST:8786"
        )
    return address


class Executor:
    """Where the designs of a sweep run.

    Parameters
    ----------
    workers : int or None
        ``1``: serially in this process (no Dask); ``N > 1``: an embedded ``LocalCluster`` of
        N single-threaded worker processes; ``None``: one worker per core.
    scheduler : str, optional
        Address of an existing Dask scheduler; its workers run the designs (``workers`` must
        then be None).
    """

    def __init__(self, workers: int | None = None, scheduler: str | None = None) -> None:
        if workers is not None and (isinstance(workers, bool) or workers < 1):
            raise InputError("--workers", f"got {workers}; must be a positive number of workers")
        if scheduler is not None:
            if workers is not None:
                raise InputError(
                    "--workers",
                    "sizes the embedded cluster; with --scheduler the cluster's own workers run "
                    "the sweep (leave --workers out)",
                )
            check_scheduler_address(scheduler)
        self.scheduler = scheduler
        self.workers = default_workers() if workers is None and scheduler is None else workers
        self.serial = scheduler is None and self.workers == 1
        self.client: Any = None
        self.cluster: Any = None

    def describe(self) -> str:
        """One line for the summary: where the sweep ran."""
        if self.serial:
            return "serially in-process"
        if self.scheduler is not None:
            n = len(self.client.scheduler_info().get("workers", {})) if self.client else 0
            return f"on the Dask scheduler {self.scheduler} ({n} workers)"
        return f"on an embedded Dask LocalCluster ({self.workers} worker processes)"

    def __enter__(self) -> Executor:
        if self.serial:
            return self
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError as exc:
            raise StrainwaveError(
                f"the sweep engine needs the sweep extra ({exc}); install strainwave[sweep], "
                "or run serially with --workers 1"
            ) from None
        logging.getLogger("distributed").setLevel(logging.ERROR)
        try:
            if self.scheduler is not None:
                try:
                    self.client = Client(self.scheduler, timeout="10s")
                except (OSError, TimeoutError) as exc:
                    why = (str(exc) or type(exc).__name__).splitlines()[0]
                    raise InputError(
                        "--scheduler", f"cannot connect to {self.scheduler}: {why}"
                    ) from None
            else:
                with warnings.catch_warnings():  # "Port 8787 is already in use": the
                    # scheduler's HTTP endpoint then takes another port; nothing to report
                    warnings.filterwarnings("ignore", message="Port .* already in use")
                    self.cluster = self._local_cluster(LocalCluster)
                self.client = Client(self.cluster)
        except BaseException:
            self.__exit__()
            raise
        return self

    def _local_cluster(self, cls: Any) -> Any:
        return cls(
            n_workers=self.workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
            host="127.0.0.1",
        )

    def __exit__(self, *exc: object) -> None:
        if self.client is not None:
            try:
                self.client.close(timeout=10)
            except Exception:  # noqa: BLE001 - closing must not mask the real error
                pass
            self.client = None
        if self.cluster is not None:
            try:
                self.cluster.close(timeout=20)
            except Exception:  # noqa: BLE001
                pass
            self.cluster = None

    def slots(self) -> int:
        """How many designs run at once."""
        if self.serial or self.client is None:
            return 1
        info = self.client.scheduler_info().get("workers", {})
        return max(1, sum(int(w.get("nthreads", 1)) for w in info.values()))

    def run(self, tasks: Sequence[Task], fields: tuple[str, ...], checks: bool, on_row: OnRow):
        """Evaluate every task; ``on_row(design_hash, row)`` as each one finishes."""
        from .worker import evaluate

        if self.serial:
            for h, d in tasks:
                on_row(h, evaluate(d, fields, checks))
            return
        self._run_dask(tasks, fields, checks, on_row)

    def _run_dask(
        self, tasks: Sequence[Task], fields: tuple[str, ...], checks: bool, on_row: OnRow
    ) -> None:
        from dask.distributed import as_completed
        from distributed.scheduler import KilledWorker

        from .worker import evaluate

        client = self.client
        tag = uuid.uuid4().hex[:8]
        window = 4 * self.slots() + 4  # a bounded number in flight: memory and Ctrl-C
        todo = list(tasks)
        pending: dict[Any, str] = {}
        ac = as_completed()

        def submit() -> None:
            while todo and len(pending) < window:
                h, d = todo.pop(0)
                fut = client.submit(
                    evaluate, d, fields, checks, key=f"strainwave-{tag}-{h}", pure=False
                )
                pending[fut] = h
                ac.add(fut)

        submit()
        try:
            for fut in ac:
                h = pending.pop(fut)
                try:
                    row = fut.result()
                except KilledWorker as exc:
                    row = {"status": "KilledWorker", "error": f"the design killed workers: {exc}"}
                except Exception as exc:  # noqa: BLE001 - any worker-side failure, one line
                    raise StrainwaveError(
                        f"a Dask worker could not run the design ({type(exc).__name__}: {exc}); "
                        "is strainwave installed on every worker?"
                    ) from None
                on_row(h, row)
                fut.release()
                submit()
        finally:
            for fut in list(pending):
                fut.cancel()
