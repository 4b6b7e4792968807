"""A progress bar for long work on a terminal (one line per generation when not a terminal)."""

from __future__ import annotations

import sys
import time
from typing import TextIO

from xt28_opt.optimizer import Progress


class ProgressBar:
    def __init__(self, stream: TextIO | None = None, width: int = 24) -> None:
        self.stream = stream or sys.stderr
        self.width = width
        self.started = time.monotonic()
        self.tty = self.stream.isatty()

    def __call__(self, p: Progress) -> None:
        done = p.evaluations / max(p.pop_size, 1)
        filled = round(self.width * done)
        bar = "#" * filled + "." * (self.width - filled)
        elapsed = time.monotonic() - self.started
        text = (
            f"{p.problem:28s} generation {p.generation:3d}/{p.n_gen} [{bar}] "
            f"{p.evaluations:3d}/{p.pop_size} runs  {elapsed:6.0f} s"
        )
        if p.hypervolume is not None:
            text += f"  hypervolume {p.hypervolume:.4g}, front of {len(p.front)}"
            self.stream.write(("\r" if self.tty else "") + text + "\n")
        elif self.tty:
            self.stream.write("\r" + text)
        self.stream.flush()

    def note(self, text: str) -> None:
        self.stream.write(("\n" if self.tty else "") + text + "\n")
        self.stream.flush()
