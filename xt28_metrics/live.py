"""Metrics of a run as its samples arrive one by one (the metrics node's core).

Samples are buffered and streamed into the accumulators in chunks, which is what keeps the
per-sample cost low (see bench/metrics_throughput.py); `report()` flushes and reports.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from xt28_metrics.errors import SignalError
from xt28_metrics.report import metrics_report
from xt28_metrics.terrain_friendliness import WheelLoads
from xt28_metrics.whole_body import WholeBodyVibration, seat_axes

SEAT_AXES = ("seat_x", "seat_y", "seat_z")
"""The seat signals of a run: seat IMU x, y, z (the simulator's report keys)."""
WHEEL_NAMES = ("fl", "fr", "ml", "mr", "rl", "rr")
"""The six corners, front to rear, left before right (the simulator's order too)."""
CHUNK = 200


class LiveMetrics:
    def __init__(
        self,
        seat_rate_hz: float,
        static_wheel_load_n: Sequence[float] | None = None,
        exposure_hours: float = 8.0,
    ) -> None:
        self.fs_hz = float(seat_rate_hz)
        self.exposure_hours = exposure_hours
        self.seat = WholeBodyVibration(seat_axes(SEAT_AXES), self.fs_hz)
        self.wheels = WheelLoads(WHEEL_NAMES, static_n=static_wheel_load_n or None)
        self._seat: list[Sequence[float]] = []
        self._loads: list[Sequence[float]] = []
        self.seat_samples = 0
        self.wheel_samples = 0

    def add_seat(self, acceleration_m_s2: Sequence[float]) -> None:
        """One seat sample (x, y, z, m/s², gravity removed)."""
        self._seat.append(acceleration_m_s2)
        self.seat_samples += 1
        if len(self._seat) >= CHUNK:
            self._flush_seat()

    def add_wheel_loads(self, loads_n: Sequence[float]) -> None:
        """The six tyre loads of one instant (N)."""
        if len(loads_n) != len(WHEEL_NAMES):
            raise SignalError(f"expected {len(WHEEL_NAMES)} wheel loads, got {len(loads_n)}")
        self._loads.append(loads_n)
        self.wheel_samples += 1
        if len(self._loads) >= CHUNK:
            self._flush_loads()

    def _flush_seat(self) -> None:
        if self._seat:
            self.seat.update(np.array(self._seat, dtype=float))
            self._seat = []

    def _flush_loads(self) -> None:
        if self._loads:
            self.wheels.update(np.array(self._loads, dtype=float))
            self._loads = []

    def report(self) -> dict:
        """The xt28_metrics report of everything so far (raises before 1 s of seat data)."""
        self._flush_seat()
        self._flush_loads()
        terrain = self.wheels.result() if self.wheel_samples else None
        return metrics_report(self.seat.result(), self.fs_hz, self.exposure_hours, terrain)
