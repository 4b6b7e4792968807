"""Metrics of a run streamed from its samples as they arrive, one by one: live (the metrics node) or
from a bag (`xt28 metrics BAG`).

Samples are buffered and streamed into the accumulators in chunks, which is what keeps the
per-sample cost low (see bench/metrics_throughput.py); `report()` flushes and reports.

The seat signal is one of `SEAT_SIGNALS`, made from what the seat IMU reports (its specific
force, +1 g on z at rest, and its orientation). Its rate is given, or taken from the stamps of
its first samples (`RATE_SAMPLES` of them, the median interval). The metrics may start at a
stamp (`window_from_s`: a run's stationary part), samples before it are counted but not
weighted. Nt is taken about the run's static wheel loads where they are known (given, or set
later by `set_static_wheel_loads`), else about each wheel's mean over the run: `nt_reference`
says which. With `keep_weighted`, the weighted seat samples the metrics are made of can be taken
as they are streamed (`take_weighted`: a live view plots them).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from xt28_common.gravity import G_M_S2
from xt28_metrics.errors import SignalError
from xt28_metrics.report import metrics_report
from xt28_metrics.terrain_friendliness import WheelLoads
from xt28_metrics.whole_body import WholeBodyVibration, seat_axes

SEAT_AXES = ("seat_x", "seat_y", "seat_z")
"""The seat signals of a run: seat IMU x, y, z (the simulator's report keys)."""
CHUNK = 200
RATE_SAMPLES = 101
"""Seat samples whose stamps give the rate when none is given."""
GRAVITY_ON_Z = np.array([0.0, 0.0, G_M_S2])


def specific_force_signal(specific_force_m_s2, orientation_xyzw=None) -> np.ndarray:
    """What a seat-pad accelerometer gives (specific force, m/s², x, y, z in seat axes, z up)
    less 9.81 m/s² on z: the part of gravity a tilted seat sees on x and y stays, as it does in a
    measured signal."""
    return np.asarray(specific_force_m_s2, dtype=float) - GRAVITY_ON_Z


def translational_signal(specific_force_m_s2, orientation_xyzw) -> np.ndarray:
    """The seat's translational acceleration in seat axes (what a multibody tool such as the seed
    paper's reports): the specific force with gravity, as the seat's orientation sees it, added
    back. Needs the orientation (x, y, z, w, seat in world, z up)."""
    if orientation_xyzw is None:
        raise SignalError("the translational seat signal needs the seat IMU's orientation")
    q = np.asarray(orientation_xyzw, dtype=float)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    up = np.stack([2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)], -1)
    return np.asarray(specific_force_m_s2, dtype=float) - G_M_S2 * up  # world z in seat axes


SEAT_SIGNALS = {"specific_force": specific_force_signal, "translational": translational_signal}
"""The seat signals the metrics can weight, by name: (specific force, orientation) -> m/s²."""
DEFAULT_SEAT_SIGNAL = "specific_force"


def check_seat_signal(name: str) -> str:
    if name not in SEAT_SIGNALS:
        raise SignalError(f"seat signal must be one of {', '.join(SEAT_SIGNALS)}, got {name!r}")
    return name


def stamp_ns(t_s: float) -> int:
    """A time in s as a message stamp in ns (what the metrics window compares)."""
    return round(t_s * 1e9)


def rate_from_stamps(stamps_ns: Sequence[int]) -> float:
    """Sampling rate (Hz) from sample stamps: the median interval of the first `RATE_SAMPLES`."""
    intervals = np.diff(np.asarray(stamps_ns[:RATE_SAMPLES], dtype=np.int64))
    if intervals.size == 0 or np.median(intervals) <= 0:
        raise SignalError("the seat samples' stamps do not increase: no sampling rate")
    return 1e9 / float(np.median(intervals))


class StreamingMetrics:
    def __init__(
        self,
        wheel_names: Sequence[str] = (),
        seat_rate_hz: float | None = None,
        static_wheel_load_n: Sequence[float] | None = None,
        exposure_hours: float = 8.0,
        seat_signal: str = DEFAULT_SEAT_SIGNAL,
        window_from_s: float = 0.0,
        keep_weighted: bool = False,
    ) -> None:
        self.exposure_hours = exposure_hours
        self.signal = SEAT_SIGNALS[check_seat_signal(seat_signal)]
        if not (np.isfinite(window_from_s) and window_from_s >= 0.0):
            raise SignalError(
                f"the metrics window must start at a time >= 0 s, got {window_from_s}"
            )
        self.window_from_s = float(window_from_s)
        self._from_ns = stamp_ns(window_from_s)
        self.static_wheel_load_n: np.ndarray | None = None
        self.wheel_names: tuple[str, ...] = ()
        self.wheels: WheelLoads | None = None
        self.wheel_samples = 0
        """Received, counting those before the window."""
        self._loads_streamed = 0
        if static_wheel_load_n is not None:
            self.set_static_wheel_loads(static_wheel_load_n)
        if wheel_names:
            self.name_wheels(wheel_names)
        self.seat: WholeBodyVibration | None = None
        self.fs_hz = None if seat_rate_hz is None else float(seat_rate_hz)
        if self.fs_hz is not None:
            self.seat = WholeBodyVibration(seat_axes(SEAT_AXES), self.fs_hz)
        self._seat: list[Sequence[float]] = []
        self._orientation: list[Sequence[float] | None] = []
        self._stamps: list[int] = []
        self._seat_stamps: list[int | None] = []
        """The stamps of the samples in `_seat`, kept with `keep_weighted` only."""
        self._weighted: list[tuple[np.ndarray, np.ndarray]] | None = [] if keep_weighted else None
        self._loads: list[Sequence[float]] = []
        self.seat_samples = 0

    @property
    def nt_reference(self) -> str:
        return "static wheel loads" if self.static_wheel_load_n is not None else "wheel means"

    def name_wheels(self, names: Sequence[str]) -> None:
        """The wheels' names, in the order of their loads: given, or from the first message that
        carries them (a machine's wheels are its own; the metrics take what they are sent)."""
        names = tuple(names)
        if names == self.wheel_names:
            return
        if self.wheel_names:
            raise SignalError(f"the wheels are {list(self.wheel_names)}, not {list(names)}")
        self.wheels = WheelLoads(names, static_n=self.static_wheel_load_n)
        self.wheel_names = names

    def set_static_wheel_loads(self, loads_n: Sequence[float]) -> None:
        """The loads Nt is taken about (the machine at rest), whenever they become known."""
        loads = np.asarray(loads_n, dtype=float)
        count = len(self.wheel_names) or loads.size
        if loads.shape != (count,) or count == 0 or not np.all(np.isfinite(loads)):
            raise SignalError(f"static wheel loads must be {count or 'some'} finite values")
        self.static_wheel_load_n = loads
        if self.wheel_names and self._loads_streamed == 0:  # sums about the static loads: exact
            self.wheels = WheelLoads(self.wheel_names, static_n=loads)

    def add_seat(
        self,
        specific_force_m_s2: Sequence[float],
        stamp_ns: int | None = None,
        orientation_xyzw: Sequence[float] | None = None,
    ) -> None:
        """One seat IMU sample (x, y, z specific force, m/s², and the orientation, as the IMU
        reports them); the stamp is needed without a given rate or with a window."""
        self.seat_samples += 1
        if self.seat is None:
            if stamp_ns is None:
                raise SignalError("no seat rate given: the seat samples need their stamps")
            self._stamps.append(stamp_ns)
            if len(self._stamps) >= RATE_SAMPLES:
                self._start_seat()
        if self._before_window(stamp_ns):
            return
        self._seat.append(specific_force_m_s2)
        self._orientation.append(orientation_xyzw)
        if self._weighted is not None:  # kept only for whoever takes the weighted samples
            self._seat_stamps.append(stamp_ns)
        if self.seat is not None and len(self._seat) >= CHUNK:
            self._flush_seat()

    def _before_window(self, stamp_ns: int | None) -> bool:
        if not self._from_ns:
            return False
        if stamp_ns is None:
            raise SignalError("a metrics window needs the samples' stamps")
        return stamp_ns < self._from_ns

    def _start_seat(self) -> None:
        self.fs_hz = rate_from_stamps(self._stamps)
        self.seat = WholeBodyVibration(seat_axes(SEAT_AXES), self.fs_hz)

    def add_wheel_loads(self, loads_n: Sequence[float], stamp_ns: int | None = None) -> None:
        """The tyre loads of one instant (N), in the wheels' order; the stamp is needed with a
        window."""
        if not self.wheel_names:
            raise SignalError("wheel loads before the wheels are named")
        if len(loads_n) != len(self.wheel_names):
            raise SignalError(f"expected {len(self.wheel_names)} wheel loads, got {len(loads_n)}")
        self.wheel_samples += 1
        if self._before_window(stamp_ns):
            return
        self._loads.append(loads_n)
        self._loads_streamed += 1
        if len(self._loads) >= CHUNK:
            self._flush_loads()

    def _flush_seat(self) -> None:
        if self.seat is None and len(self._stamps) >= 2:
            self._start_seat()  # fewer samples than RATE_SAMPLES: rate from what there is
        if self._seat and self.seat is not None:
            given = all(o is not None for o in self._orientation)
            orientation = np.array(self._orientation, dtype=float) if given else None
            weighted = self.seat.update(self.signal(np.array(self._seat, dtype=float), orientation))
            if self._weighted is not None:
                if None in self._seat_stamps:
                    raise SignalError("the weighted seat samples are kept by their stamps")
                self._weighted.append((np.array(self._seat_stamps, dtype=np.int64), weighted))
            self._seat, self._orientation, self._seat_stamps = [], [], []

    def _flush_loads(self) -> None:
        if self._loads:
            self.wheels.update(np.array(self._loads, dtype=float))
            self._loads = []

    def take_weighted(self, flush: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """The weighted seat samples streamed since the last call: their stamps (ns) and (n, 3)
        values (m/s², unfactored: x, y by Wd, z by Wk), from the window on. They come `CHUNK` at
        a time, the rest with `flush` (or at `report`); none before the rate is known."""
        if self._weighted is None:
            raise SignalError("the weighted seat samples are kept only with keep_weighted")
        if flush:
            self._flush_seat()
        taken, self._weighted = self._weighted, []
        if not taken:
            return np.empty(0, dtype=np.int64), np.empty((0, len(SEAT_AXES)))
        return np.concatenate([t for t, _ in taken]), np.concatenate([w for _, w in taken])

    def report(self) -> dict:
        """The xt28_metrics report of everything so far (raises before 1 s of seat data)."""
        self._flush_seat()
        self._flush_loads()
        if self.seat is None:
            raise SignalError("no seat samples yet")
        terrain = self.wheels.result(self.static_wheel_load_n) if self._loads_streamed else None
        report = metrics_report(
            self.seat.result(), self.fs_hz, self.exposure_hours, terrain, self.window_from_s
        )
        if terrain is not None:
            report["nt_reference"] = self.nt_reference
        return report
