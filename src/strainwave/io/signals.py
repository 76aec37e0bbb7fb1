"""Signals of a run: SIGINT, SIGTERM and SIGHUP become :class:`Interrupted`.

:func:`handle_signals` installs the handlers for the duration of a run; inside
:func:`critical` (the switch of the output directory, its clean-up) a signal is held back
until the block has finished, so that an interrupted run leaves the complete old or the
complete new bundle, never a mix.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType

__all__ = ["Interrupted", "handle_signals", "critical"]


class Interrupted(KeyboardInterrupt):
    """SIGINT, SIGTERM or SIGHUP arrived; :attr:`signum` says which.

    A :class:`KeyboardInterrupt`, so that code which handles Ctrl-C handles all three.
    """

    def __init__(self, signum: int) -> None:
        self.signum = signum
        try:
            name = signal.Signals(signum).name
        except ValueError:  # pragma: no cover - not a known signal
            name = f"signal {signum}"
        self.name = name
        super().__init__(name)


# --- signals --------------------------------------------------------------------------------

_HANDLED = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n))
_state = {"depth": 0, "pending": 0}


def _on_signal(signum: int, frame: FrameType | None) -> None:
    if _state["depth"] > 0:
        _state["pending"] = _state["pending"] or signum
        return
    raise Interrupted(signum)


@contextlib.contextmanager
def handle_signals() -> Iterator[None]:
    """Raise :class:`Interrupted` on SIGINT, SIGTERM and SIGHUP while the block runs.

    A signal that is ignored when the block starts stays ignored (``nohup`` keeps working).
    Outside the main thread (where Python cannot install handlers) this does nothing.  The
    previous handlers are restored on exit.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.getsignal(s) for s in _HANDLED}
    old = {s: h for s, h in old.items() if h is not signal.SIG_IGN}
    _state["depth"], _state["pending"] = 0, 0
    try:
        for s in old:
            signal.signal(s, _on_signal)
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        _state["depth"], _state["pending"] = 0, 0


@contextlib.contextmanager
def critical() -> Iterator[None]:
    """Hold back the signals of :func:`handle_signals` until the block has finished.

    A signal that arrived meanwhile is raised as :class:`Interrupted` when the outermost
    ``critical`` block ends (chained to the block's own exception, if it raised one).
    """
    _state["depth"] += 1
    try:
        yield
    finally:
        _state["depth"] -= 1
        if _state["depth"] == 0 and _state["pending"]:
            signum, _state["pending"] = _state["pending"], 0
            raise Interrupted(signum)
