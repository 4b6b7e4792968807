"""The simulator's end of the CAN bus (can_plant_node): it puts a step's sensors on the bus as
frames the bridge decodes, passes whole, valid command frames to the simulator, refuses bad
ones, and as the machine's valve controller commands the safe command itself when the bus goes
quiet."""

import time
import uuid

import can
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64MultiArray

from xt28_common import topics
from xt28_common.can.machine_frames import FrameSet, MachineFrames
from xt28_sim.ros.can_plant_node import CanPlantNode

pytestmark = pytest.mark.live
CORNERS = ("fl", "fr", "ml", "mr", "rl", "rr")
SAFE = 152500.0


@pytest.fixture
def plant():
    channel = f"test-{uuid.uuid4().hex[:8]}"
    context = rclpy.Context()
    rclpy.init(context=context, args=[])
    overrides = [Parameter("channel", value=channel), Parameter("valve_timeout_s", value=0.012)]
    node = CanPlantNode(context=context, parameter_overrides=overrides)
    peer = rclpy.create_node("peer", context=context)
    got: list[list[float]] = []
    peer.create_subscription(Float64MultiArray, topics.DAMPING_COMMAND.name,
                             lambda m: got.append(list(m.data)), 100)  # fmt: skip
    imu = peer.create_publisher(Imu, topics.CHASSIS_IMU.name, 10)
    arms = peer.create_publisher(JointState, topics.ARM_STATES.name, 10)
    executor = SingleThreadedExecutor(context=context)
    for n in (node, peer):
        executor.add_node(n)
    bus = can.Bus(interface="virtual", channel=channel)

    def spin(seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.001)

    spin(0.3)  # discovery
    yield {"node": node, "got": got, "imu": imu, "arms": arms, "bus": bus, "spin": spin}
    bus.shutdown()
    executor.shutdown()
    node.destroy_node()
    peer.destroy_node()
    rclpy.try_shutdown(context=context)


def _send(bus, frames):
    for frame_id, data in frames:
        bus.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=False))


def test_a_step_s_sensors_go_onto_the_bus_as_frames(plant):
    imu = Imu()
    imu.header.stamp.sec = 7
    imu.orientation.w, imu.linear_acceleration.z = 1.0, 9.81
    arms = JointState(name=[f"arm_{c}" for c in CORNERS], position=[0.01 * k for k in range(6)],
                      velocity=[0.0] * 6)  # fmt: skip
    arms.header.stamp.sec = 7
    plant["imu"].publish(imu)
    plant["arms"].publish(arms)
    plant["spin"](0.2)
    frames = MachineFrames(CORNERS)
    step, sensors = None, FrameSet(frames.sensor_messages)
    while (m := plant["bus"].recv(timeout=0)) is not None:
        step = sensors.add(frames.codec.decode(m.arbitration_id, bytes(m.data))) or step
    assert step is not None, "no whole step of sensor frames on the bus"
    back = frames.sensor_step(step)
    np.testing.assert_allclose(back.arm_angle_rad, arms.position, atol=0.5e-4)
    assert back.specific_force_m_s2[2] == pytest.approx(9.81, abs=5e-4)


def test_commands_pass_a_bad_frame_does_not_and_silence_ends_in_the_safe_command(plant):
    controller = MachineFrames(CORNERS)
    for _ in range(5):
        _send(plant["bus"], controller.command_frames("damping", [1e4, 2e4, 3e4, 4e4, 5e4, 6e4]))
        plant["spin"](0.004)
    assert [1e4, 2e4, 3e4, 4e4, 5e4, 6e4] in plant["got"]
    plant["got"].clear()
    frames = controller.command_frames("damping", [9e4] * 6)
    frame_id, data = frames[1]
    frames[1] = (frame_id, bytes([data[0] ^ 0x04, *data[1:]]))  # corrupted on the way
    _send(plant["bus"], frames)
    stopped = time.monotonic()
    plant["spin"](0.05)
    assert [9e4] * 6 not in plant["got"], "a command with a bad frame must not pass"
    assert [SAFE] * 6 in plant["got"], "the valve controller's own watchdog: the safe command"
    assert plant["node"].monitor.counts["checksum"] == 1
    assert time.monotonic() - stopped < 1.0
