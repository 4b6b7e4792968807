"""SIGINT and SIGTERM for xt28's batch commands: both raise `Interrupted` in the main thread.

A batch command (`xt28 simulate`, `xt28 study`, the graph launcher of `xt28 run`, the optimiser
node) then unwinds as from Ctrl-C: every `finally` closes what it writes (a bag gets the status
`interrupted`, a study keeps its table and checkpoints), and the command exits with the shell's
128 + signal. Without this, SIGTERM would end the process at once, mid-write. A write that must
not be cut (a bag's record) runs `deferred()`: the signal lands when it is done. The first stop
signal stops the process; more while it closes up are ignored (SIGKILL still ends it at once).
"""

from __future__ import annotations

import signal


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
_stopping = False


def _raise(signum: int, frame) -> None:
    global _pending, _stopping
    if _stopping:
        return  # stopping already: a second signal must not cut the closing up short
    if _depth:
        _pending = signum  # raised when the write in progress is whole
        return
    _stopping = True
    raise Interrupted(signum)


class _Deferred:
    """A section a stop signal must not cut in two (a record written to a file): the signal is
    raised as `Interrupted` once the section is done. A class, not a generator: it guards every
    message a bag records, so it must cost little (a fraction of a microsecond)."""

    def __enter__(self) -> None:
        global _depth
        _depth += 1

    def __exit__(self, *exc) -> None:
        global _depth, _pending, _stopping
        _depth -= 1
        if not _depth and _pending is not None:
            signum, _pending, _stopping = _pending, None, True
            raise Interrupted(signum)


_DEFERRED = _Deferred()


def deferred() -> _Deferred:
    """`with deferred():` holds a stop signal until the section is done."""
    return _DEFERRED


def raise_on_stop_signals() -> None:
    """From now on SIGINT and SIGTERM raise `Interrupted` (main thread only)."""
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, _raise)


def exit_status(exc: KeyboardInterrupt) -> int:
    """128 + the signal of an interruption (Ctrl-C without our handler: SIGINT)."""
    return exc.exit_status if isinstance(exc, Interrupted) else 128 + signal.SIGINT
