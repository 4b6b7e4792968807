"""What a bus node watches in the frames it takes: each message's alive counter (it steps by one,
mod 16, frame to frame), its checksum and identifier (the codec refuses a bad one) and its
silence (a watched message not heard for `timeout_s`). Each fault is counted by kind and is a
reason for the safe command; the bus is healthy again once `hold_s` has passed without one and
every watched message is heard."""

from __future__ import annotations

from collections.abc import Sequence, Set

from xt28_common.can.codec import COUNTER_MODULO, Codec, Frame, FrameError

FAULTS = ("timeout", "counter_jump", "checksum", "unknown_frame", "bus_off")


class BusMonitor:
    def __init__(self, watched: Sequence[str], timeout_s: float, hold_s: float | None = None,
                 started_s: float = 0.0) -> None:  # fmt: skip
        if not timeout_s > 0.0:
            raise ValueError(f"a bus timeout must be positive, got {timeout_s}")
        self.watched = tuple(watched)
        self.timeout_s = float(timeout_s)
        self.hold_s = self.timeout_s if hold_s is None else float(hold_s)
        self.counts = dict.fromkeys(FAULTS, 0)
        self.last_fault = ""
        self._heard: dict[str, float] = {}
        self._counters: dict[str, int] = {}
        self._started_s = started_s
        self._fault_s: float | None = None
        self._silent: set[str] = set()

    def fault(self, kind: str, text: str, t_s: float) -> None:
        """A fault of `kind` (one of FAULTS) at `t_s`."""
        self.counts[kind] += 1
        self.last_fault, self._fault_s = text, t_s

    @property
    def heard(self) -> bool:
        """Whether any watched message has been heard yet."""
        return bool(self._heard)

    def frame(self, frame: Frame, t_s: float) -> bool:
        """A decoded frame arrived at `t_s`: False (and a fault) if its counter jumped."""
        self._heard[frame.name] = t_s
        self._silent.discard(frame.name)
        last = self._counters.get(frame.name)
        self._counters[frame.name] = frame.counter
        if last is not None and frame.counter != (last + 1) % COUNTER_MODULO:
            self.fault("counter_jump", f"{frame.name}: alive counter {last} -> {frame.counter}",
                       t_s)  # fmt: skip
            return False
        return True

    def received(self, codec: Codec, frame_id: int, data: bytes, t_s: float,
                 wanted: Set[str]) -> tuple[Frame | None, bool]:  # fmt: skip
        """A frame off the bus at `t_s`, decoded: None if refused (counted) or not one of the
        `wanted` messages (another node's); whether its counter stepped as it should."""
        try:
            frame = codec.decode(frame_id, data)
        except FrameError as exc:
            self.refused(exc, t_s)
            return None, False
        if frame.name not in wanted:
            return None, False
        return frame, self.frame(frame, t_s)

    def refused(self, error: FrameError, t_s: float) -> None:
        kind = "checksum" if "checksum" in str(error) else "unknown_frame"
        self.fault(kind, str(error), t_s)

    def check(self, t_s: float) -> None:
        """Count a timeout for each watched message that fell silent since the last check."""
        for name in self.watched:
            since = self._heard.get(name, self._started_s)
            if t_s - since > self.timeout_s and name not in self._silent:
                self._silent.add(name)
                self.fault("timeout", f"{name}: not heard for {t_s - since:.3f} s", t_s)

    def healthy(self, t_s: float) -> bool:
        """No watched message silent, and no fault for `hold_s`."""
        self.check(t_s)
        recent = self._fault_s is not None and t_s - self._fault_s < self.hold_s
        return not self._silent and not recent
