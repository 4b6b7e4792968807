"""The metrics node takes the wheels its messages name, any number of them, and leaves out a
message it cannot use without stopping."""

from __future__ import annotations

import math

import pytest
import rclpy
from sensor_msgs.msg import Imu, JointState

from xt28_common.topics import joint_names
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


def _loads(names, loads, t_s=0.0):
    return _stamped(JointState(name=list(names), effort=[float(v) for v in loads]), t_s)


def _seat(t_s):
    m = _stamped(Imu(), t_s)
    m.linear_acceleration.z = 9.81 + math.sin(2 * math.pi * 4.0 * t_s)
    m.orientation_covariance[0] = -1.0  # no orientation (REP 145)
    return m


def test_the_wheels_are_those_the_messages_name(node):
    names = joint_names("wheel", WHEELS)
    static = [40e3 + 1e3 * j for j in range(len(WHEELS))]
    node._on_static(_loads(names, static))
    for i in range(2 * FS_HZ):
        t = i / FS_HZ
        node._on_seat(_seat(t))
        node._on_loads(_loads(names, [s + 500.0 * math.sin(t) for s in static], t))
    report = node._report()
    assert tuple(report["wheels"]) == WHEELS
    assert report["nt_reference"] == "static wheel loads"
    assert report["wheels"]["d2"]["mean_n"] == pytest.approx(static[-1], abs=500.0)


@pytest.mark.parametrize(
    "message",
    [
        _loads(joint_names("wheel", WHEELS[:6]), [40e3] * 6),  # other wheels than the first
        _loads(joint_names("wheel", WHEELS), [40e3] * 7),  # a load short
        _loads(["a1", "a2", "b1", "b2", "c1", "c2", "d1", "d2"], [40e3] * 8),  # not wheel_<corner>
    ],
)
def test_a_message_it_cannot_use_is_left_out_with_an_error(node, message, capfd):
    names = joint_names("wheel", WHEELS)
    node._on_loads(_loads(names, [40e3] * 8, 0.0))
    node._on_loads(message)
    node._on_loads(_loads(names, [40e3] * 8, 0.002))
    assert node.live.wheel_samples == 2
    assert node.live.wheel_names == WHEELS
    assert "truth/wheel_loads: message left out" in capfd.readouterr().err
