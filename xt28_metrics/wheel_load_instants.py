"""Wheel loads that come a wheel at a time (a message per wheel, as truth/wheel_loads carries
them) joined into instants: every wheel's load at one stamp, in the order the first instant
named them, as `StreamingMetrics.add_wheel_loads` takes them."""

from __future__ import annotations

from xt28_metrics.errors import SignalError

Instant = tuple[list[float], int]
"""The loads of every wheel (in the wheels' order, N) and their stamp (ns)."""


class WheelLoadInstants:
    """Collects (wheel, load, stamp) samples; an instant is complete when it has every wheel of
    the first instant, when a later stamp begins (samples of a topic come in stamp order) or at
    `flush`. A wheel twice in one instant, or an
    instant of other wheels than the first's, is refused (SignalError) and left out."""

    def __init__(self) -> None:
        self.wheels: tuple[str, ...] = ()
        """The wheels' order: the first instant's."""
        self._stamp: int | None = None
        self._loads: dict[str, float] = {}

    def add(self, wheel: str, load_n: float, stamp_ns: int) -> list[Instant]:
        """One wheel's load; the instant it completes, if any."""
        if stamp_ns == self._stamp and wheel in self._loads:
            raise SignalError(f"two loads of wheel {wheel!r} at {stamp_ns} ns")
        done = self._take() if self._stamp is not None and stamp_ns != self._stamp else None
        self._stamp = stamp_ns
        self._loads[wheel] = float(load_n)
        done_now = self._checked(done)
        if (
            self.wheels
            and len(self._loads) == len(self.wheels)
            and set(self._loads) == set(self.wheels)
        ):
            done_now += self._checked(self._take())
        return done_now

    def flush(self) -> list[Instant]:
        """The instant being collected, if any, as complete."""
        return self._checked(self._take() if self._stamp is not None else None)

    def _take(self) -> tuple[dict[str, float], int]:
        taken = (self._loads, self._stamp)
        self._loads, self._stamp = {}, None
        return taken

    def _checked(self, taken: tuple[dict[str, float], int] | None) -> list[Instant]:
        if taken is None:
            return []
        loads, stamp = taken
        if not self.wheels:
            self.wheels = tuple(loads)
        if set(loads) != set(self.wheels):
            raise SignalError(f"the loads at {stamp} ns are of wheels {sorted(loads)}, not of "
                              f"{sorted(self.wheels)}: left out")  # fmt: skip
        return [([loads[w] for w in self.wheels], stamp)]
