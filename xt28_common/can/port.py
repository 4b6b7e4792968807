"""A node's connection to the bus (python-can): frames in through a callback on python-can's
notifier thread, frames out, and a bus that failed (bus-off, an interface gone) reported and
opened again.

`interface` and `channel` are python-can's: `virtual` (its in-process bus: the nodes of one
process share a channel), `udp_multicast` (a virtual bus between processes of one host),
`socketcan` (`can0`, `vcan0`: the machine's bus on Linux), and the rest python-can knows.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterable

import can

from xt28_common.errors import InputError

Received = Callable[[int, bytes, float], None]
"""(identifier, data, arrival time on the monotonic clock in s)."""


class BusPort:
    def __init__(self, interface: str, channel: str, received: Received,
                 clock: Callable[[], float]) -> None:  # fmt: skip
        self.interface, self.channel = interface, channel
        self.received, self.clock = received, clock
        self.bus: can.BusABC | None = None
        self._notifier: can.Notifier | None = None
        self._lock = threading.Lock()
        self.failures = 0
        """Sends the bus refused (bus-off, the interface gone): each one closes and reopens it."""
        self.open()

    def open(self) -> None:
        try:
            self.bus = can.Bus(interface=self.interface, channel=self.channel,
                               receive_own_messages=False)  # fmt: skip
        except (can.CanError, OSError, ValueError, ImportError) as exc:
            raise InputError(
                f"CAN bus {self.interface}:{self.channel} cannot be opened: {exc}"
            ) from None
        self._notifier = can.Notifier(self.bus, [self._on_message], timeout=0.05)

    def _on_message(self, message: can.Message) -> None:
        if message.is_error_frame or message.is_remote_frame:
            return
        self.received(message.arbitration_id, bytes(message.data), self.clock())

    def send(self, frames: Iterable[tuple[int, bytes]]) -> bool:
        """Put frames on the bus; False, and the bus reopened, if it refused one."""
        with self._lock:
            if self.bus is None:
                self._reopen()
            if self.bus is None:
                self.failures += 1
                return False
            try:
                for frame_id, data in frames:
                    self.bus.send(can.Message(arbitration_id=frame_id, data=data,
                                              is_extended_id=False), timeout=0.01)  # fmt: skip
                return True
            except can.CanError:
                self.failures += 1
                self._reopen()
                return False

    def _reopen(self) -> None:
        self.close()
        try:
            self.open()
        except InputError:
            self.bus = None  # the next send fails again and retries

    def close(self) -> None:
        if self._notifier is not None:
            self._notifier.stop()
            self._notifier = None
        if self.bus is not None:
            self.bus.shutdown()
            self.bus = None
