"""`metrics_node`: ISO 2631-1 and terrain-friendliness metrics of a running (or replayed) run.

Subscribes to `seat/imu` (sensor_msgs/Imu: specific force and orientation, weighted as the
`seat_signal` parameter says, from the stamp `window_from_s` on),
`truth/wheel_loads` (geometry_msgs/WrenchStamped, a message per wheel: force.z = its tyre load
in its frame `wheel_<corner>_load`) and `truth/static_wheel_loads` (the same, latched: the loads
Nt is taken about, as `xt28 metrics` takes them from a bag); joins a step's wheels into one
instant (`WheelLoadInstants`), streams them into `StreamingMetrics`, the wheels named by their
frames, and leaves out, with an error in its log, a message it cannot use (another frame, a
wheel twice).
Publishes live values on /diagnostics every `diagnostics_period_s` and, on the `~/summary`
service (std_srvs/Trigger), the end-of-run summary: the `xt28 metrics` JSON, in the response's
message and on `metrics/summary` (std_msgs/String, latched). `~/reset` (Trigger) starts over
for the next run.

Topics: subscribes seat/imu, truth/wheel_loads, truth/static_wheel_loads; publishes /diagnostics,
metrics/summary. Services: ~/summary, ~/reset. Contract: docs/interfaces.md.
"""

from __future__ import annotations

import sys

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from sensor_msgs.msg import Imu
from std_msgs.msg import String
from std_srvs.srv import Trigger

from xt28_common import json_file, topics
from xt28_common.errors import InputError
from xt28_common.ros.contract import publisher, subscription
from xt28_common.ros.node_main import run_node
from xt28_common.ros.parameters import accept_integers_for_doubles, declare
from xt28_metrics.exposure import check_exposure_hours
from xt28_metrics.report import live_values
from xt28_metrics.streaming import (
    DEFAULT_SEAT_SIGNAL,
    SEAT_SIGNALS,
    StreamingMetrics,
    check_seat_signal,
)
from xt28_metrics.wheel_load_instants import WheelLoadInstants


class MetricsNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("xt28_metrics", **kwargs)
        rate_doc = "seat IMU rate, Hz (0: from the stamps of its first samples)"
        declare(self, "seat_rate_hz", 0.0, rate_doc)
        static_doc = (
            "the static loads Nt is taken about, one per wheel in the order of "
            "truth/wheel_loads' frames ([0.0]: from truth/static_wheel_loads, else each wheel's "
            "mean)"
        )
        declare(self, "static_wheel_load_n", [0.0], static_doc)
        declare(self, "exposure_hours", 8.0, "daily exposure, h")
        signal_doc = f"what the metrics weight, one of {', '.join(SEAT_SIGNALS)}"
        declare(self, "seat_signal", DEFAULT_SEAT_SIGNAL, signal_doc)
        declare(self, "window_from_s", 0.0, "the stamp the metrics start at, s (the run's)")
        declare(self, "queue_depth", 10000, "subscription depth")
        declare(self, "diagnostics_period_s", 1.0, "live values")
        accept_integers_for_doubles(self)
        self.add_on_set_parameters_callback(self._check_parameters)
        self._reset()
        depth = int(self.get_parameter("queue_depth").value)
        subscription(self, topics.SEAT_IMU, self._on_seat, depth=depth)
        subscription(self, topics.WHEEL_LOADS, self._on_loads, depth=depth)
        subscription(self, topics.STATIC_WHEEL_LOADS, self._on_static)
        self.create_service(Trigger, "~/summary", self._on_summary)
        self.create_service(Trigger, "~/reset", self._on_reset)
        self.summary_pub = publisher(self, topics.METRICS_SUMMARY)
        self.diagnostics_pub = publisher(self, topics.DIAGNOSTICS)
        self.create_timer(self.get_parameter("diagnostics_period_s").value, self._diagnose)

    def _check_parameters(self, parameters) -> SetParametersResult:
        values = {p.name: p.value for p in parameters}
        try:
            if "exposure_hours" in values:
                check_exposure_hours(values["exposure_hours"])
            if values.get("seat_rate_hz", 0.0) < 0.0:
                raise InputError("seat_rate_hz must be 0 (from the stamps) or a rate in Hz")
            static = list(values.get("static_wheel_load_n", [0.0]))
            if static != [0.0] and min(static) <= 0.0:
                raise InputError("static_wheel_load_n must be positive loads, or [0.0]")
            if values.get("diagnostics_period_s", 1.0) <= 0.0:
                raise InputError("diagnostics_period_s must be positive")
            if "seat_signal" in values:
                check_seat_signal(values["seat_signal"])
            if not values.get("window_from_s", 0.0) >= 0.0:
                raise InputError("window_from_s must be a time >= 0 s")
        except InputError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _reset(self) -> None:
        static = list(self.get_parameter("static_wheel_load_n").value)
        self._static_given = static != [0.0]
        self._instants = WheelLoadInstants()
        self._static: dict[str, float] = {}
        rate = float(self.get_parameter("seat_rate_hz").value)
        self.live = StreamingMetrics(
            (),
            rate if rate > 0.0 else None,
            static if self._static_given else None,
            self.get_parameter("exposure_hours").value,
            self.get_parameter("seat_signal").value,
            self.get_parameter("window_from_s").value,
        )

    def _on_reset(self, request, response):
        self._reset()
        response.success, response.message = True, "metrics cleared for the next run"
        return response

    def _on_seat(self, m: Imu) -> None:
        a, q, stamp = m.linear_acceleration, m.orientation, m.header.stamp
        unknown = m.orientation_covariance[0] == -1.0  # REP 145: no orientation
        orientation = None if unknown else (q.x, q.y, q.z, q.w)
        self.live.add_seat((a.x, a.y, a.z), _ns(stamp), orientation)

    def _on_static(self, m: WrenchStamped) -> None:
        try:
            self._static[topics.corner_of_load_frame(m.header.frame_id)] = m.wrench.force.z
            self._take_static()
        except InputError as exc:
            self._refuse(topics.STATIC_WHEEL_LOADS.name, exc)

    def _take_static(self) -> None:
        """The static loads, once every wheel's is in (a parameter given by hand wins)."""
        wheels = self.live.wheel_names
        if not self._static_given and wheels and set(self._static) >= set(wheels):
            self.live.set_static_wheel_loads([self._static[w] for w in wheels])
            self._static_given = True

    def _on_loads(self, m: WrenchStamped) -> None:
        try:
            corner = topics.corner_of_load_frame(m.header.frame_id)
            self._stream(self._instants.add(corner, m.wrench.force.z, _ns(m.header.stamp)))
        except InputError as exc:
            self._refuse(topics.WHEEL_LOADS.name, exc)

    def _stream(self, instants) -> None:
        for loads, stamp in instants:
            self.live.name_wheels(self._instants.wheels)
            self._take_static()
            self.live.add_wheel_loads(loads, stamp)

    def _refuse(self, topic: str, exc: InputError) -> None:
        """A message the metrics cannot use: said, once a second at most, and left out."""
        self.get_logger().error(f"{topic}: message left out: {exc}", throttle_duration_sec=1.0)

    def _report(self) -> dict | None:
        try:
            return self.live.report()
        except InputError:
            return None  # less than a second of seat data yet

    def _on_summary(self, request, response):
        try:
            self._stream(self._instants.flush())  # the last instant: complete by now
        except InputError as exc:
            self._refuse(topics.WHEEL_LOADS.name, exc)
        report = self._report()
        response.success = report is not None
        response.message = json_file.dumps(report) if report else "less than 1 s of seat data"
        if report is not None:
            self.summary_pub.publish(String(data=response.message))
        return response

    def _diagnose(self) -> None:
        values = [KeyValue(key=k, value=v) for k, v in live_values(self._report())]
        status = DiagnosticStatus(level=DiagnosticStatus.OK, name="xt28 metrics",
                                  message="streaming" if values else "waiting for 1 s of data",
                                  values=values)  # fmt: skip
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self.diagnostics_pub.publish(array)


def _ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def main(args: list[str] | None = None) -> int:
    return run_node(MetricsNode, args)


if __name__ == "__main__":
    sys.exit(main())
