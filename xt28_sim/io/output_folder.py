"""The folder a run (or a study) writes: its own, whole, and one writer at a time.

A folder that already holds something is refused unless `overwrite` is given, which removes the
earlier outputs first (the run's own names only: nothing else in the folder is touched), so a
folder never mixes two runs' files. While a run writes, it holds an advisory lock on
`.xt28.lock` in the folder (`fcntl.flock`, released by the kernel however the run ends): a
second run into the same folder is refused, naming the first.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import shutil
from collections.abc import Iterator, Sequence
from pathlib import Path

from xt28_common.errors import InputError

LOCK = ".xt28.lock"
RUN_OUTPUTS = ("metrics.json", "timeseries.npz", "bag", "metrics_node.json", "graph_params.yaml")


@contextlib.contextmanager
def output_folder(
    folder: Path, outputs: Sequence[str] = RUN_OUTPUTS, overwrite: bool = False
) -> Iterator[Path]:
    """Create and hold `folder` for a run's `outputs` (see the module docstring)."""
    with folder_lock(folder):
        _clear(folder, outputs, overwrite)
        yield folder


@contextlib.contextmanager
def folder_lock(folder: Path) -> Iterator[Path]:
    """Create `folder` and hold it for one writer: a second is refused, naming the first."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        handle = (folder / LOCK).open("a+")
    except OSError as exc:
        raise InputError(f"cannot create {folder}: {exc.strerror or exc}") from None
    with handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.seek(0)
            owner = handle.read().strip() or "another process"
            raise InputError(f"{folder} is being written by another xt28 run ({owner})") from None
        handle.truncate(0)
        handle.write(f"pid {os.getpid()}\n")
        handle.flush()
        try:
            yield folder
        finally:
            with contextlib.suppress(OSError):
                (folder / LOCK).unlink()


def _clear(folder: Path, outputs: Sequence[str], overwrite: bool) -> None:
    present = sorted(p.name for p in folder.iterdir() if p.name != LOCK)
    if not present:
        return
    if not overwrite:
        shown = ", ".join(present[:4]) + (", ..." if len(present) > 4 else "")
        raise InputError(
            f"{folder} is not empty ({shown}): choose another --out, or give --overwrite to "
            f"replace the earlier run's outputs"
        )
    for name in outputs:
        path = folder / name
        if path.is_dir():
            shutil.rmtree(path)
        elif path.exists():
            path.unlink()
