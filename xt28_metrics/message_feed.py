"""A run's metrics fed as its topics carry it, a message at a time: a seat sample, one wheel's load
(a message per wheel: joined into instants by `WheelLoadInstants`), one wheel's static load. The
metrics node and a live view (`--foxglove`) take the same messages the same way through this:
serialised, read in place (`seat_message`, `load_message`), or as their values."""

from __future__ import annotations

from collections.abc import Sequence

from xt28_common import cdr, topics
from xt28_common.errors import InputError
from xt28_metrics.errors import SignalError
from xt28_metrics.streaming import StreamingMetrics
from xt28_metrics.wheel_load_instants import WheelLoadInstants


class MessageFeed:
    """Feeds `live`, the wheels named by their loads' frames. The static loads Nt is taken about
    are the ones `live` was given, else those of the static-load messages once every wheel's is
    in (as `xt28 metrics` takes them from a bag)."""

    def __init__(self, live: StreamingMetrics) -> None:
        self.live = live
        self._static_given = live.static_wheel_load_n is not None
        self._instants = WheelLoadInstants()
        self._static: dict[str, float] = {}

    def seat(self, specific_force_m_s2: Sequence[float], stamp_ns: int,
             orientation_xyzw: Sequence[float] | None) -> None:  # fmt: skip
        """One seat IMU sample (orientation None where the IMU gives none)."""
        self.live.add_seat(specific_force_m_s2, stamp_ns, orientation_xyzw)

    def seat_message(self, data: bytes) -> int:
        """A serialised seat sample (sensor_msgs/Imu), read in place; its stamp (ns). No
        orientation where REP 145 says so (covariance -1) or the quaternion is all zeros.
        InputError for bytes that are no such message."""
        stamp, _, values = _stamped_values(data, cdr.IMU_VALUES)
        orientation = values[cdr.IMU_ORIENTATION]
        unknown = values[cdr.IMU_ORIENTATION_COVARIANCE_0] == -1.0 or not any(orientation)
        self.seat(values[cdr.IMU_LINEAR_ACCELERATION], stamp, None if unknown else orientation)
        return stamp

    def load_message(self, data: bytes, static: bool = False) -> None:
        """A serialised wheel load (geometry_msgs/WrenchStamped in its wheel's load frame), or
        with `static` a static one, read in place. InputError for bytes that are no such
        message, or another frame."""
        stamp, frame, force = _stamped_values(data, cdr.WRENCH_FORCE_VALUES)
        corner = topics.corner_of_load_frame(frame)
        if static:
            self.static_load(corner, force[2])
        else:
            self.wheel_load(corner, force[2], stamp)

    def wheel_load(self, wheel: str, load_n: float, stamp_ns: int) -> None:
        """One wheel's load (N); refused (SignalError) and left out: a wheel twice at a stamp,
        an instant of other wheels."""
        self._stream(self._instants.add(wheel, load_n, stamp_ns))

    def static_load(self, wheel: str, load_n: float) -> None:
        self._static[wheel] = float(load_n)
        self._take_static()

    def flush(self) -> None:
        """The last instant of loads, as complete (a run's end)."""
        self._stream(self._instants.flush())

    def report(self) -> dict | None:
        """The metrics report so far; None before 1 s of seat data."""
        try:
            return self.live.report()
        except SignalError:
            return None

    def _stream(self, instants) -> None:
        for loads, stamp in instants:
            self.live.name_wheels(self._instants.wheels)
            self._take_static()
            self.live.add_wheel_loads(loads, stamp)

    def _take_static(self) -> None:
        wheels = self.live.wheel_names
        if not self._static_given and wheels and set(self._static) >= set(wheels):
            self.live.set_static_wheel_loads([self._static[w] for w in wheels])
            self._static_given = True


def _stamped_values(data: bytes, n: int) -> tuple[int, str, tuple[float, ...]]:
    try:
        return cdr.stamped_values(data, n)
    except ValueError as exc:
        raise InputError(f"cannot be decoded: {exc}") from None
