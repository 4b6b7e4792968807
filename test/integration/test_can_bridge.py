"""The CAN bridge (can_bridge_node) against a machine played on python-can's virtual bus: it
forwards a healthy bus's sensor steps and the controller's commands, and each fault a bus can
have (a sensor gone quiet, a counter jump, a bad checksum, a bus that refuses a send) ends in the
safe command on the bus, counted in /diagnostics, and forwarding again once the bus is well."""

import time
import uuid

import can
import numpy as np
import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import SingleThreadedExecutor
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64MultiArray

from xt28_common import topics
from xt28_common.can.codec import Codec
from xt28_common.can.machine_frames import MachineFrames, SensorStep
from xt28_control.ros.can_bridge_node import CanBridgeNode

pytestmark = pytest.mark.live
CORNERS = ("fl", "fr", "ml", "mr", "rl", "rr")
SAFE = 152500.0  # the semi-active safe command: mid damping, N s/m
PERIOD_S = 0.004
STEP = SensorStep(np.full(6, 0.01), np.zeros(6), np.array([0.0, 0.0, 9.81]), np.zeros(3),
                  np.array([0.0, 0.0, 0.0, 1.0]))  # fmt: skip


class Rig:
    """The bridge in this process, a machine on the same virtual channel, a controller's ends."""

    def __init__(self) -> None:
        self.channel = f"test-{uuid.uuid4().hex[:8]}"
        self.context = rclpy.Context()
        rclpy.init(context=self.context, args=[])
        self.bridge = CanBridgeNode(context=self.context, parameter_overrides=[
            Parameter("channel", value=self.channel)])  # fmt: skip
        self.peer = rclpy.create_node("peer", context=self.context)
        self.imu, self.diagnostics = [], []
        self.peer.create_subscription(Imu, topics.CHASSIS_IMU.name, self.imu.append, 100)
        self.peer.create_subscription(DiagnosticArray, "/diagnostics", self.diagnostics.append, 10)
        self.command = self.peer.create_publisher(Float64MultiArray,
                                                  topics.DAMPING_COMMAND.name, 10)  # fmt: skip
        self.executor = SingleThreadedExecutor(context=self.context)
        for node in (self.bridge, self.peer):
            self.executor.add_node(node)
        self.machine = can.Bus(interface="virtual", channel=self.channel)
        self.frames = MachineFrames(CORNERS)
        self.codec = Codec()
        self._received: list[tuple[float, list[float]]] = []
        assert self.bridge.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert self.bridge.trigger_activate() == TransitionCallbackReturn.SUCCESS

    def spin(self, seconds: float) -> None:
        """Spin the nodes; what the machine receives is read as it comes (a machine that stops
        to read would fall silent on the bus)."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.001)
            while (m := self.machine.recv(timeout=0)) is not None:
                frame = self.codec.decode(m.arbitration_id, bytes(m.data))
                if frame.name.startswith("DAMPER_CMD_"):
                    self._received.append((m.timestamp, list(frame.values.values())))

    def send(self, frames) -> None:
        for frame_id, data in frames:
            self.machine.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=False))

    def steps(self, n: int, frames=None) -> None:
        for _ in range(n):
            self.send(frames or self.frames.sensor_frames(STEP))
            self.spin(PERIOD_S)

    def commands_on_bus(self) -> list[tuple[float, list[float]]]:
        """(arrival, damping values of one frame) of the command frames the machine received
        since the last call."""
        out, self._received = self._received, []
        return out

    def faults(self) -> dict[str, int]:
        self.spin(1.1)  # a /diagnostics period
        values = {v.key: v.value for v in self.diagnostics[-1].status[0].values}
        return {k.removeprefix("faults."): int(v) for k, v in values.items()
                if k.startswith("faults.")}  # fmt: skip

    def close(self) -> None:
        self.bridge.trigger_deactivate()
        self.machine.shutdown()
        self.executor.shutdown()
        self.bridge.destroy_node()
        self.peer.destroy_node()
        rclpy.try_shutdown(context=self.context)


@pytest.fixture
def rig():
    rig = Rig()
    yield rig
    rig.close()


def _healthy_then(rig: Rig) -> None:
    rig.steps(25)
    rig.commands_on_bus()  # clear
    assert len(rig.imu) >= 20


def test_a_healthy_bus_is_forwarded_both_ways(rig):
    rig.steps(50)
    assert len(rig.imu) >= 45  # a sensor step's messages per complete step
    assert rig.imu[-1].linear_acceleration.z == pytest.approx(9.81, abs=5e-4)
    rig.commands_on_bus()
    rig.command.publish(Float64MultiArray(data=[1e4, 2e4, 3e4, 4e4, 5e4, 6e4]))
    rig.steps(3)
    got = rig.commands_on_bus()
    assert [v for _, v in got[:3]] == [[1e4, 2e4], [3e4, 4e4], [5e4, 6e4]]
    assert not any(v == [SAFE, SAFE] for _, v in got)
    faults = rig.faults()
    assert faults["counter_jump"] == faults["checksum"] == faults["bus_off"] == 0


def test_a_silent_sensor_ends_in_the_safe_command_on_the_bus(rig):
    _healthy_then(rig)
    stopped = time.time()  # python-can stamps a received frame by the wall clock
    rig.spin(0.1)
    safe = [t for t, v in rig.commands_on_bus() if v == [SAFE, SAFE]]
    assert safe, "no safe command on the bus after the sensors stopped"
    reaction = min(safe) - stopped
    assert reaction < 0.012 + 0.004 + 0.010  # the bridge's timeout, a tick, 10 ms
    assert rig.faults()["timeout"] >= 1


@pytest.mark.parametrize("fault", ["counter_jump", "checksum"])
def test_a_bad_frame_ends_in_the_safe_command_and_is_counted(rig, fault):
    _healthy_then(rig)
    frames = rig.frames.sensor_frames(STEP)
    if fault == "counter_jump":
        rig.frames.sensor_frames(STEP)  # a step the bridge never sees: every counter jumps
        frames = rig.frames.sensor_frames(STEP)
    else:
        frame_id, data = frames[0]
        frames[0] = (frame_id, bytes([data[0] ^ 0x10, *data[1:]]))
    forwarded = len(rig.imu)
    rig.command.publish(Float64MultiArray(data=[1e4] * 6))
    rig.send(frames)
    rig.spin(0.006)
    assert len(rig.imu) == forwarded, "a faulty step must not be forwarded"
    values = [v for _, v in rig.commands_on_bus()]
    assert [SAFE, SAFE] in values
    assert rig.faults()[fault] >= 1
    rig.steps(20)  # the bus is well again: forwarding resumes
    assert len(rig.imu) > forwarded + 10


def test_a_bus_that_refuses_a_send_is_reported_and_reopened(rig, monkeypatch):
    _healthy_then(rig)
    bus = rig.bridge.port.bus

    def refuse(*args, **kwargs):
        raise can.CanOperationError("bus-off (injected)")

    monkeypatch.setattr(bus, "send", refuse)
    rig.command.publish(Float64MultiArray(data=[1e4] * 6))
    rig.steps(2)
    assert rig.bridge.port.failures == 1 and rig.bridge.port.bus is not bus  # opened again
    assert rig.faults()["bus_off"] == 1
    rig.steps(20)
    rig.commands_on_bus()
    rig.command.publish(Float64MultiArray(data=[2e4] * 6))
    rig.steps(2)
    assert [2e4, 2e4] in [v for _, v in rig.commands_on_bus()]  # commanding again
