"""Stopping a long run cleanly on Ctrl-C (SIGINT) or a batch system's SIGTERM.

A signal only sets a flag here; the run loop looks at it after every collection
interval, where the state is consistent, writes a checkpoint and raises
:class:`RunInterrupted`. The command line turns that into one line on stderr and the
exit status 128 + signal number, so rerunning the same command resumes exactly.
A second Ctrl-C while the checkpoint is being written is ignored until it is safe.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator

#: the signals that request a clean stop
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)

_requested: list[int] = []
_in_run_loop = [0]


class Stopped(Exception):
    """A stop signal arrived outside a run loop (set-up, analysis or writing)."""

    def __init__(self, signum: int) -> None:
        self.signum = int(signum)
        super().__init__(f"stopped by {signal.Signals(self.signum).name}")

    @property
    def exit_status(self) -> int:
        return 128 + self.signum


class RunInterrupted(Exception):
    """A run stopped on a signal after writing its checkpoint (or with none to write)."""

    def __init__(self, signum: int, orbits: float, checkpoint: str | None) -> None:
        self.signum = int(signum)
        self.orbits = float(orbits)
        self.checkpoint = checkpoint
        name = signal.Signals(self.signum).name
        if checkpoint:
            what = f"checkpoint written to {checkpoint}; rerun the same command to resume"
        else:
            what = "no checkpoint was requested, so the run cannot resume"
        super().__init__(f"stopped by {name} at t = {self.orbits:.2f} orbits; {what}")

    @property
    def exit_status(self) -> int:
        return 128 + self.signum


def stop_requested() -> int | None:
    """The signal number of a pending stop request, or None."""
    return _requested[0] if _requested else None


def clear() -> None:
    _requested.clear()


@contextlib.contextmanager
def run_loop() -> Iterator[None]:
    """Marks a run loop: within it a stop signal is deferred to the next interval end."""
    _in_run_loop[0] += 1
    try:
        yield
    finally:
        _in_run_loop[0] -= 1


@contextlib.contextmanager
def stop_on_signals() -> Iterator[None]:
    """Within the block, SIGINT and SIGTERM request a stop instead of killing the process.

    Inside :func:`run_loop` a signal is recorded and acted on at the next interval end;
    elsewhere it raises :class:`Stopped` at once. Outside the main thread (where handlers
    cannot be installed) this does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, _frame) -> None:
        if not _in_run_loop[0]:
            raise Stopped(signum)  # nothing to checkpoint: stop at once
        if not _requested:
            _requested.append(signum)

    clear()
    previous = {s: signal.signal(s, handler) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
        clear()
