"""`metrics_node`: ISO 2631-1 and terrain-friendliness metrics of a running (or replayed) run.

Subscribes to `seat/imu` (sensor_msgs/Imu: specific force and orientation, weighted as the
`seat_signal` parameter says, from the stamp `window_from_s` on),
`truth/wheel_loads` (geometry_msgs/WrenchStamped, a message per wheel: force.z = its tyre load
in its frame `wheel_<corner>_load`) and `truth/static_wheel_loads` (the same, latched: the loads
Nt is taken about, as `xt28 metrics` takes them from a bag); joins a step's wheels into one
instant and streams them into `StreamingMetrics` (`MessageFeed`), the wheels named by their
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
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from std_msgs.msg import String
from std_srvs.srv import Trigger

from xt28_common import json_file, topics
from xt28_common.errors import InputError
from xt28_common.ros.contract import publisher, subscription
from xt28_common.ros.node_main import run_node
from xt28_common.ros.parameters import accept_integers_for_doubles, declare
from xt28_metrics.message_feed import MessageFeed
from xt28_metrics.report import live_values
from xt28_metrics.ros.metrics_settings import (
    check_metrics_settings,
    declare_metrics_settings,
    metrics_settings,
)
from xt28_metrics.streaming import StreamingMetrics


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
        declare_metrics_settings(self)
        declare(self, "queue_depth", 10000, "subscription depth")
        declare(self, "diagnostics_period_s", 1.0, "live values")
        accept_integers_for_doubles(self)
        self.add_on_set_parameters_callback(self._check_parameters)
        self._reset()
        depth = int(self.get_parameter("queue_depth").value)
        # serialised, read in place (`MessageFeed`): two of the topics come at the physics rate
        subscription(self, topics.SEAT_IMU, self._on_seat, depth=depth, raw=True)
        subscription(self, topics.WHEEL_LOADS, self._on_loads, depth=depth, raw=True)
        subscription(self, topics.STATIC_WHEEL_LOADS, self._on_static, raw=True)
        self.create_service(Trigger, "~/summary", self._on_summary)
        self.create_service(Trigger, "~/reset", self._on_reset)
        self.summary_pub = publisher(self, topics.METRICS_SUMMARY)
        self.diagnostics_pub = publisher(self, topics.DIAGNOSTICS)
        self.create_timer(self.get_parameter("diagnostics_period_s").value, self._diagnose)

    def _check_parameters(self, parameters) -> SetParametersResult:
        values = {p.name: p.value for p in parameters}
        try:
            check_metrics_settings(values)
            if values.get("seat_rate_hz", 0.0) < 0.0:
                raise InputError("seat_rate_hz must be 0 (from the stamps) or a rate in Hz")
            static = list(values.get("static_wheel_load_n", [0.0]))
            if static != [0.0] and min(static) <= 0.0:
                raise InputError("static_wheel_load_n must be positive loads, or [0.0]")
            if values.get("diagnostics_period_s", 1.0) <= 0.0:
                raise InputError("diagnostics_period_s must be positive")
        except InputError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _reset(self) -> None:
        static = list(self.get_parameter("static_wheel_load_n").value)
        rate = float(self.get_parameter("seat_rate_hz").value)
        seat_signal, window_from_s, exposure_hours = metrics_settings(self)
        live = StreamingMetrics((), rate if rate > 0.0 else None,
                                static if static != [0.0] else None,
                                exposure_hours, seat_signal, window_from_s)  # fmt: skip
        self.feed = MessageFeed(live)

    def _on_reset(self, request, response):
        self._reset()
        response.success, response.message = True, "metrics cleared for the next run"
        return response

    def _on_seat(self, data: bytes) -> None:
        try:
            self.feed.seat_message(data)
        except InputError as exc:
            self._refuse(topics.SEAT_IMU.name, exc)

    def _on_static(self, data: bytes) -> None:
        try:
            self.feed.load_message(data, static=True)
        except InputError as exc:
            self._refuse(topics.STATIC_WHEEL_LOADS.name, exc)

    def _on_loads(self, data: bytes) -> None:
        try:
            self.feed.load_message(data)
        except InputError as exc:
            self._refuse(topics.WHEEL_LOADS.name, exc)

    def _refuse(self, topic: str, exc: InputError) -> None:
        """A message the metrics cannot use: said, once a second at most, and left out."""
        self.get_logger().error(f"{topic}: message left out: {exc}", throttle_duration_sec=1.0)

    def _on_summary(self, request, response):
        try:
            self.feed.flush()  # the last instant: complete by now
        except InputError as exc:
            self._refuse(topics.WHEEL_LOADS.name, exc)
        report = self.feed.report()
        response.success = report is not None
        response.message = json_file.dumps(report) if report else "less than 1 s of seat data"
        if report is not None:
            self.summary_pub.publish(String(data=response.message))
        return response

    def _diagnose(self) -> None:
        values = [KeyValue(key=k, value=v) for k, v in live_values(self.feed.report())]
        status = DiagnosticStatus(level=DiagnosticStatus.OK, name="xt28 metrics",
                                  message="streaming" if values else "waiting for 1 s of data",
                                  values=values)  # fmt: skip
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self.diagnostics_pub.publish(array)


def main(args: list[str] | None = None) -> int:
    return run_node(MetricsNode, args)


if __name__ == "__main__":
    sys.exit(main())
