"""The metrics node takes the wheels its messages name (a WrenchStamped per wheel, by frame), any
number of them, and leaves out a message it cannot use without stopping."""

from __future__ import annotations

import math

import pytest
import rclpy
from geometry_msgs.msg import WrenchStamped
from rclpy.serialization import serialize_message
from sensor_msgs.msg import Imu

from xt28_common.topics import load_frame
from xt28_metrics.ros.metrics_node import MetricsNode

pytestmark = pytest.mark.live

WHEELS = ("a1", "a2", "b1", "b2", "c1", "c2", "d1", "d2")  # a machine of eight wheels
FS_HZ = 500


@pytest.fixture
def node():
    context = rclpy.Context()
    rclpy.init(context=context)
    made = MetricsNode(context=context)
    yield made
    made.destroy_node()
    rclpy.shutdown(context=context)


def _stamped(m, t_s: float):
    m.header.stamp.sec, m.header.stamp.nanosec = int(t_s), round((t_s % 1) * 1e9)
    return m


def _load(frame, load, t_s=0.0):
    m = _stamped(WrenchStamped(), t_s)
    m.header.frame_id, m.wrench.force.z = frame, float(load)
    return m


def _loads(corners, loads, t_s=0.0):
    """One instant's messages: a wheel each, in its load frame."""
    return [_load(load_frame(c), v, t_s) for c, v in zip(corners, loads, strict=True)]


def _send(handler, messages):
    """As the graph delivers them: serialised (read in place)."""
    for m in messages:
        handler(m if isinstance(m, bytes) else serialize_message(m))


def _seat(t_s):
    m = _stamped(Imu(), t_s)
    m.linear_acceleration.z = 9.81 + math.sin(2 * math.pi * 4.0 * t_s)
    m.orientation_covariance[0] = -1.0  # no orientation (REP 145)
    return m


def test_the_wheels_are_those_the_messages_name(node):
    static = [40e3 + 1e3 * j for j in range(len(WHEELS))]
    _send(node._on_static, _loads(WHEELS[::-1], static[::-1]))  # in any order: by frame
    for i in range(2 * FS_HZ):
        t = i / FS_HZ
        _send(node._on_seat, [_seat(t)])
        _send(node._on_loads, _loads(WHEELS, [s + 500.0 * math.sin(t) for s in static], t))
    node.feed.flush()
    report = node.feed.report()
    assert tuple(report["wheels"]) == WHEELS
    assert report["nt_reference"] == "static wheel loads"
    assert report["wheels"]["d2"]["mean_n"] == pytest.approx(static[-1], abs=500.0)


@pytest.mark.parametrize(
    "messages",
    [
        _loads(WHEELS[:6], [40e3] * 6, 0.001),  # an instant of other wheels than the first's
        [*_loads(WHEELS, [40e3] * 8, 0.001), _load(load_frame("a1"), 4e4, 0.001)],  # one twice
        [_load("a1", 4e4, 0.001)],  # a frame that is not wheel_<corner>_load
        [b"\x00\x01\x00\x00" + bytes(9)],  # bytes that are no WrenchStamped
    ],
)
def test_a_message_it_cannot_use_is_left_out_with_an_error(node, messages, capfd):
    _send(node._on_loads, _loads(WHEELS, [40e3] * 8, 0.0))
    _send(node._on_loads, messages)
    _send(node._on_loads, _loads(WHEELS, [40e3] * 8, 0.002))
    assert node.feed.live.wheel_samples == 2 + (len(messages) == 9)  # of the bad, the repeat alone
    assert node.feed.live.wheel_names == WHEELS
    assert "truth/wheel_loads: message left out" in capfd.readouterr().err
