"""`recorder_node`: records a run in the node graph to a rosbag2 MCAP bag, as `xt28 simulate`.

Subscribes to the run's topics serialised (the bytes as published, never decoded) and writes
them with `BagWriter`, log time = the message's stamp (sim time), in arrival order. /tf and
/tf_static are computed from robot_description, joint_states and truth/odometry
(`TfFromStates`), as in process, whether or not the simulator publishes them. A command has no
stamp: it is logged at the stamp of the readings it answers. With `lockstep` (the simulator's
mode) every arms/joint_states sample is answered once, in order, so the n-th command answers the
n-th sample, whichever of the two comes in first (between processes either may); in real time a
command answers the latest sample in, as rosbag2 would log it on arrival. When
`sim/result` arrives, it waits until it holds every message the simulator says it published (and
the commands the simulator accepted), then closes the bag with the run's custom data and status
and announces the folder on `recorder/done` (latched). Messages still missing after
`drain_timeout_s` are named in the log and the bag is closed with status `incomplete`. Setting
`bag` (and `suspension`, `commanded`, `custom_data` with it) after that opens the next run's bag.
With `foxglove_port`, what it records is served live to Foxglove too, with the seat's weighted
accelerations and the running metrics made by the metrics node's settings (`seat_signal`,
`window_from_s`, `exposure_hours`; `xt28 run` gives both nodes the same).
"""

from __future__ import annotations

import json
import sys
import time
from collections import deque
from pathlib import Path

from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from std_msgs.msg import String
from std_srvs.srv import Trigger

from xt28_common import cdr, topics
from xt28_common.errors import InputError
from xt28_common.ros.contract import publisher, subscription
from xt28_common.ros.node_main import run_node
from xt28_common.ros.parameters import accept_integers_for_doubles, declare
from xt28_common.topics import absolute
from xt28_metrics.ros.metrics_settings import (
    check_metrics_settings,
    declare_metrics_settings,
    metrics_settings,
)
from xt28_sim.io.rosbag import BagWriter
from xt28_sim.io.run_messages import bag_custom_data
from xt28_sim.io.tf_from_states import TfFromStates
from xt28_sim.io.view_metrics import ViewMetrics
from xt28_sim.model.suspension_kinds import KINDS, PASSIVE, suspension_kind


def default_bag_folder(suspension: str) -> str:
    """bags/<run-id> as `xt28 simulate` names its runs, for a recorder given no folder."""
    return str(
        Path("bags") / f"{time.strftime('%Y%m%d-%H%M%S', time.gmtime())}-{suspension}-recorded"
    )


COMMANDS = {t.name for t in topics.COMMAND_TOPICS}
RECORDER_DEPTH = 2000
"""Subscription queue, messages: a recorder that falls behind catches up instead of dropping."""


class RecorderNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("xt28_recorder", **kwargs)
        declare(self, "bag", "", "bag folder to write ('': bags/<UTC time>-<suspension>-recorded)")
        declare(
            self, "suspension", PASSIVE.name, f"the run's suspension, one of {', '.join(KINDS)}"
        )
        declare(self, "commanded", False, "a controller commands")
        declare(self, "custom_data", "{}", "JSON added to custom_data")
        declare(self, "compression", "zstd", "zstd, lz4 or none")
        declare(self, "drain_timeout_s", 10.0, "wait for stragglers")
        declare(
            self,
            "foxglove_port",
            -1,
            "serve what is recorded to Foxglove too, a WebSocket "
            "server on 127.0.0.1:PORT (0: any free port; -1: none)",
        )
        declare(
            self,
            "lockstep",
            True,
            "the simulator's mode is lockstep (commands answer each sample in turn)",
        )
        declare_metrics_settings(self)  # the view's running metrics are the metrics node's
        accept_integers_for_doubles(self)
        self.add_on_set_parameters_callback(self._check_parameters)
        self._inputs = {
            topic.name: subscription(
                self, topic,
                lambda data, name=topic.name: self._on_message(name, data),
                raw=True, depth=max(topic.qos.depth, RECORDER_DEPTH))
            for topic in (*topics.PUBLISHED, *topics.COMMAND_TOPICS)
        }  # fmt: skip
        subscription(self, topics.SIM_RESULT, self._on_result)
        self.create_service(Trigger, "~/ready", self._on_ready)
        self.done_pub = publisher(self, topics.RECORDER_DONE)
        self.closed = True
        self.view = self._view(self.get_parameter("foxglove_port").value)
        self._open()
        self.add_post_set_parameters_callback(self._on_parameters)
        self.create_timer(0.1, self._check)

    def _view(self, port: int):
        """The live view of every run this node records (None without a port)."""
        if port < 0:
            return None
        from xt28_sim.io.foxglove_view import FoxgloveView, contract_topics  # the SDK if asked

        served = contract_topics([*topics.RECORDED, *topics.COMMAND_TOPICS])
        view = FoxgloveView.serving(port, served, ViewMetrics(*metrics_settings(self)))
        self.get_logger().info(f"Foxglove server on {view.url}: the run as it is recorded")
        return view

    def _open(self) -> None:
        """Ready for the next run's bag, from the current parameters (written once data comes)."""
        value = self.get_parameter
        kind = suspension_kind(value("suspension").value)
        self.topics = topics.run_topics(kind.command_topic if value("commanded").value else None,
                                        kind.suspended)  # fmt: skip
        self.names = {t.name for t in self.topics}
        self.tf = TfFromStates()
        self.latest_reading_ns: int | None = None
        """The stamp of the latest arms/joint_states in: what a command answers in real time."""
        self.unanswered: deque[int] = deque()
        """Lockstep: the stamps of the samples not answered yet, oldest first."""
        self.unpaired: deque[tuple[str, bytes]] = deque()
        """Lockstep: commands in before their samples, oldest first."""
        self.extra = json.loads(value("custom_data").value)
        self.folder = value("bag").value or default_bag_folder(value("suspension").value)
        if self.view is not None:  # the next run's metrics start afresh
            self.view.metrics = ViewMetrics(*metrics_settings(self))
        self.writer: BagWriter | None = None
        self.result: dict | None = None
        self.closed = False

    def _bag(self) -> BagWriter:
        if self.writer is None:
            compression = self.get_parameter("compression").value
            self.writer = BagWriter(self.folder, self.topics, {}, compression)
        return self.writer

    def _on_ready(self, request, response):
        """Success once every topic of the run has a publisher, as this node sees the graph."""
        missing = [
            t.name
            for t in self.topics
            if t.name in self._inputs and self._inputs[t.name].get_publisher_count() == 0
        ]
        response.success = not missing
        response.message = (
            f"{topics.NOT_CONNECTED}: no publisher on {', '.join(missing)}" if missing else "ready"
        )
        return response

    def _check_parameters(self, parameters) -> SetParametersResult:
        try:
            for p in parameters:
                if p.name == "suspension":
                    suspension_kind(p.value)
            check_metrics_settings({p.name: p.value for p in parameters})
        except InputError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _on_parameters(self, parameters) -> None:
        """New settings before a run's first message, or a new `bag` once the last is closed:
        the recorder takes the next run with them."""
        if self.writer is None or (self.closed and any(p.name == "bag" for p in parameters)):
            self._open()

    def _on_message(self, topic: str, data: bytes) -> None:
        if self.closed or topic not in self.names:
            return
        if topic in COMMANDS and self.get_parameter("lockstep").value:
            self.unpaired.append((topic, data))
            self._pair()
        elif topic in COMMANDS:
            if self.latest_reading_ns is None:
                self.get_logger().warning(f"{topic}: a command before any readings left out")
            else:
                self._write(topic, data, self.latest_reading_ns)
        else:
            stamp = cdr.stamp_ns(data) if topic in topics.STAMPED else 0
            self._write(topic, data, stamp)
            if topic == topics.ARM_STATES.name:
                self.latest_reading_ns = stamp
                if self.get_parameter("lockstep").value:  # in real time the latest answers
                    self.unanswered.append(stamp)
                    self._pair()
            if topic in TfFromStates.INPUTS:
                for message in self.tf.add(topic, data):
                    self._write(*message)
        if self.result is not None:
            self._check()

    def _write(self, topic: str, data: bytes, log_time_ns: int) -> None:
        self._bag().write(topic, data, log_time_ns)
        if self.view is not None:
            self.view.log(absolute(topic), data, log_time_ns)

    def _pair(self) -> None:
        """Lockstep: each command logged at the stamp of the sample it answers."""
        while self.unpaired and self.unanswered:
            topic, data = self.unpaired.popleft()
            self._write(topic, data, self.unanswered.popleft())

    def _held_out(self) -> None:
        """At the end, what is still held: the last steps' /tf, and commands no sample came for
        (none in a clean run) logged at the latest."""
        for message in self.tf.flush():
            self._write(*message)
        while self.unpaired:
            topic, data = self.unpaired.popleft()
            self._write(topic, data, self.latest_reading_ns or 0)

    def _on_result(self, message: String) -> None:
        self.result = json.loads(message.data)
        self.result_wall = time.monotonic()
        self._check()

    def missing(self) -> dict[str, int]:
        expected = (self.result or {}).get("published", {})
        have = self._bag().counts
        return {t: n - have[absolute(t)] for t, n in expected.items() if have[absolute(t)] < n}

    def _check(self) -> None:
        if self.result is None or self.closed:
            return
        missing = self.missing()
        late = time.monotonic() - self.result_wall > self.get_parameter("drain_timeout_s").value
        if missing and not late:
            return
        status = self.result["status"]
        if missing:
            self.get_logger().error(f"closing without {missing} messages")
            status = "incomplete"
        self._held_out()
        custom = self.result.get("custom_data", {}) | self.extra
        static = custom.pop("static_wheel_load_n", [])
        self._bag().custom_data |= bag_custom_data(custom, static)
        self._bag().close(status=status)
        if self.view is not None:
            self.view.end_run()
        self.closed = True
        self.done_pub.publish(String(data=json.dumps({"bag": self.folder, "status": status})))

    def destroy_node(self) -> None:
        if not self.closed and self.writer is not None:  # interrupted: keep what was recorded
            self._held_out()
            self.writer.close(status="interrupted")
            self.closed = True
        if self.view is not None:
            self.view.close()
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    return run_node(RecorderNode, args)


if __name__ == "__main__":
    sys.exit(main())
