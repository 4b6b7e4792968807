"""SIGINT and SIGTERM for xt28's batch commands: both raise `Interrupted` in the main thread.

A batch command (`xt28 simulate`, `xt28 study`, the graph launcher of `xt28 run`, the optimiser
node) then unwinds as from Ctrl-C: every `finally` closes what it writes (a bag gets the status
`interrupted`, a study keeps its table and checkpoints), and the command exits with the shell's
128 + signal. Without this, SIGTERM would end the process at once, mid-write. A write that must
not be cut (a bag's record) runs `deferred()`: the signal lands when it is done.
"""

from __future__ import annotations

import signal
from collections.abc import Iterator
from contextlib import contextmanager


class Interrupted(KeyboardInterrupt):
    """The process was asked to stop (SIGINT or SIGTERM)."""

    def __init__(self, signum: int = signal.SIGINT) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum

    @property
    def exit_status(self) -> int:
        return 128 + self.signum


_depth = 0
_pending: int | None = None


def _raise(signum: int, frame) -> None:
    global _pending
    if _depth:
        _pending = signum  # raised when the write in progress is whole
        return
    raise Interrupted(signum)


@contextmanager
def deferred() -> Iterator[None]:
    """A section a stop signal must not cut in two (a record written to a file): the signal is
    raised as `Interrupted` once the section is done."""
    global _depth, _pending
    _depth += 1
    try:
        yield
    finally:
        _depth -= 1
        if not _depth and _pending is not None:
            signum, _pending = _pending, None
            raise Interrupted(signum)


def raise_on_stop_signals() -> None:
    """From now on SIGINT and SIGTERM raise `Interrupted` (main thread only)."""
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, _raise)


def exit_status(exc: KeyboardInterrupt) -> int:
    """128 + the signal of an interruption (Ctrl-C without our handler: SIGINT)."""
    return exc.exit_status if isinstance(exc, Interrupted) else 128 + signal.SIGINT
