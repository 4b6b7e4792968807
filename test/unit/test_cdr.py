"""Hand-written CDR encoders against rclpy and rosbags (decoded by rclpy, equal to rosbags'
bytes), and the rosbags-based readers and type hashes of `messages` against rclpy and Jazzy."""

import math

import pytest
from builtin_interfaces.msg import Time
from geometry_msgs.msg import WrenchStamped
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState

from xt28_common import cdr
from xt28_common.errors import BagError
from xt28_sim.io import messages
from xt28_sim.model.corners import Corners
from xt28_sim.model.params import load_params

pytestmark = pytest.mark.ros

XT28 = Corners.of(load_params().geometry)
ARM_JOINTS, WHEEL_JOINTS = XT28.joints("arm"), XT28.joints("wheel")


@pytest.mark.parametrize("frame", ["", "seat_imu", "a", "chassis_imu_long"])
def test_imu_both_ways(frame):
    raw = cdr.imu(
        12, 345_000_000, frame, (0.1, -0.2, 0.3, 0.9), (1.5, -2.5, 3.5), (0.01, 0.02, 9.81)
    )
    m = deserialize_message(raw, Imu)
    assert (m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id) == (
        12,
        345_000_000,
        frame,
    )
    assert (m.orientation.x, m.orientation.w) == (0.1, 0.9)
    assert (m.angular_velocity.y, m.linear_acceleration.z) == (-2.5, 9.81)
    assert list(m.orientation_covariance) == [0.0] * 9
    assert len(raw) == len(serialize_message(m))
    back = messages.read_imu(serialize_message(m))
    assert back == messages.ImuSample(12, 345_000_000, frame, (0.1, -0.2, 0.3, 0.9),
                                      (1.5, -2.5, 3.5), (0.01, 0.02, 9.81))  # fmt: skip


@pytest.mark.parametrize(
    "names",
    [["arm_fl"], [f"arm_{c}" for c in ("fl", "fr", "ml", "mr", "rl", "rr")], ["a", "bcde", "fg"]],
)
def test_joint_state_both_ways(names):
    n = len(names)
    position, velocity, effort = [0.1 * i for i in range(n)], [-1.0] * n, [math.nan] * n
    raw = cdr.joint_state(7, 8, "base_link", names, position, velocity, effort)
    m = deserialize_message(raw, JointState)
    assert list(m.name) == names and list(m.position) == position and list(m.velocity) == velocity
    assert all(math.isnan(v) for v in m.effort)
    assert len(raw) == len(serialize_message(m))
    back = messages.read_joint_state(serialize_message(m))
    assert back.names == tuple(names) and back.position == tuple(position)
    assert back.frame == "base_link" and (back.sec, back.nanosec) == (7, 8)


def test_clock():
    m = deserialize_message(cdr.clock(5, 6), Clock)
    assert (m.clock.sec, m.clock.nanosec) == (5, 6)
    assert cdr.clock(5, 6) == serialize_message(Clock(clock=Time(sec=5, nanosec=6)))


@pytest.mark.parametrize("frame", ["", "map", "odom_xyz"])
def test_contract_1_s_pose_stamped_reads(frame):
    from geometry_msgs.msg import PoseStamped

    m = PoseStamped()
    m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id = 3, 4, frame
    m.pose.position.x, m.pose.position.y, m.pose.position.z = 1.0, -2.0, 0.5
    m.pose.orientation.y, m.pose.orientation.w = 0.1, 0.995
    back = messages.read_pose_stamped(serialize_message(m))
    assert back == messages.PoseSample(3, 4, frame, (1.0, -2.0, 0.5), (0.0, 0.1, 0.0, 0.995))


def test_stamp_of_any_stamped_message():
    assert cdr.stamp_ns(cdr.clock(5, 6)) == 5_000_000_006
    assert cdr.stamp_ns(cdr.imu(1, 2, "x", (0, 0, 0, 1), (0, 0, 0), (0, 0, 0))) == 1_000_000_002
    assert cdr.stamp_ns(cdr.joint_state(0, 9, "", ["a"], [0.0], [0.0], [0.0])) == 9


ENCODED = {
    "sensor_msgs/msg/Imu": cdr.imu(12, 3, "seat_imu", (0.1, -0.2, 0.3, 0.9), (1.5, -2.5, 3.5),
                                   (0.01, 0.02, 9.81)),
    "sensor_msgs/msg/JointState": cdr.joint_state(7, 8, "base_link", ARM_JOINTS,
                                                  [0.1] * 6, [-1.0] * 6, [math.nan] * 6),
    "rosgraph_msgs/msg/Clock": cdr.clock(5, 6),
    "geometry_msgs/msg/WrenchStamped": cdr.wrench_stamped_layout("wheel_fl_load").one(
        3, 4, (0.0, 0.0, 4e4, 0.0, 0.0, 0.0)),
    "geometry_msgs/msg/Vector3Stamped": cdr.vector3_stamped_layout("seat_imu").one(
        3, 4, (0.25, -0.5, 1.75)),
    "nav_msgs/msg/Odometry": cdr.odometry_layout("world", "base_link").one(
        3, 4, (1.0, -2.0, 0.5, 0.0, 0.1, 0.0, 0.995), (1.0, 0.0, 0.0, 0.0, 0.1, 0.0)),
    "std_msgs/msg/Float64MultiArray": cdr.float64_array_layout("cylinders", 6).one(
        0, 0, [1e4] * 6),
}  # fmt: skip


@pytest.mark.parametrize("frame", ["", "seat_imu", "abc", "wheel_front_left_load"])
def test_a_header_and_its_values_are_read_in_place_as_rclpy_wrote_them(frame):
    """Every frame length (padding 0-7 before the values) and the REP 145 'no orientation'."""
    imu = Imu()
    imu.header.stamp, imu.header.frame_id = Time(sec=7, nanosec=250_000_000), frame
    imu.orientation.x, imu.orientation.w = 0.5, 0.75
    imu.orientation_covariance[0] = -1.0
    imu.linear_acceleration.x, imu.linear_acceleration.z = 0.25, 9.80665
    stamp, read_frame, values = cdr.stamped_values(serialize_message(imu), cdr.IMU_VALUES)
    assert (stamp, read_frame) == (7_250_000_000, frame)
    assert values[cdr.IMU_ORIENTATION] == (0.5, 0.0, 0.0, 0.75)
    assert values[cdr.IMU_ORIENTATION_COVARIANCE_0] == -1.0
    assert values[cdr.IMU_LINEAR_ACCELERATION] == (0.25, 0.0, 9.80665)
    wrench = WrenchStamped()
    wrench.header.stamp, wrench.header.frame_id = Time(sec=3, nanosec=4), frame
    wrench.wrench.force.z, wrench.wrench.torque.x = 41_000.5, 2.0
    data = serialize_message(wrench)
    assert cdr.stamped_values(data, cdr.WRENCH_FORCE_VALUES) == (3_000_000_004, frame,
                                                                 (0.0, 0.0, 41_000.5))  # fmt: skip
    assert cdr.stamped_values(data, 6)[2][3] == 2.0
    assert cdr.stamped_values(cdr.wrench_stamped_layout(frame).one(3, 4, (1, 2, 3, 4, 5, 6)),
                              6) == (3_000_000_004, frame, (1, 2, 3, 4, 5, 6))  # fmt: skip


def test_bytes_that_are_no_stamped_values_name_the_problem():
    data = serialize_message(WrenchStamped())
    with pytest.raises(ValueError, match="bytes are not a header and 6 float64"):
        cdr.stamped_values(data[:-8], 6)
    with pytest.raises(ValueError, match="not little-endian CDR"):
        cdr.stamped_values(b"\x00\x00" + data[2:], 6)
    with pytest.raises(ValueError, match="bytes are not a header"):
        cdr.stamped_values(data[:10], 3)


@pytest.mark.parametrize("type_name", sorted(ENCODED))
def test_encoders_give_rosbags_bytes(type_name):
    raw = ENCODED[type_name]
    message = messages.TYPESTORE.deserialize_cdr(raw, type_name)
    assert messages.TYPESTORE.serialize_cdr(message, type_name) == raw


@pytest.mark.parametrize("type_name", sorted(ENCODED))
def test_type_hashes_are_jazzy_s(type_name):
    import json
    import sys
    from pathlib import Path

    package, _, name = type_name.split("/")
    generated = Path(sys.prefix) / "share" / package / "msg" / f"{name}.json"
    hashes = {e["type_name"]: e["hash_string"]
              for e in json.loads(generated.read_text())["type_hashes"]}  # fmt: skip
    assert messages.type_hash(type_name) == hashes[type_name]
    assert messages.type_hash(type_name).startswith("RIHS01_")


def test_messages_that_cannot_be_read_name_the_problem():
    with pytest.raises(BagError, match="cannot be decoded"):
        messages.read_imu(ENCODED["sensor_msgs/msg/Imu"][:40])
    with pytest.raises(BagError, match="unknown message type 'my_msgs/msg/Odd'"):
        messages.decode(b"\x00\x01\x00\x00", "my_msgs/msg/Odd")
    with pytest.raises(BagError, match="unknown message type"):
        messages.type_hash("my_msgs/msg/Odd")


def test_a_block_of_messages_has_each_message_s_bytes():
    """`Layout.many` (a block at once) gives, row by row, what `one` gives each message."""
    import numpy as np

    rng = np.random.default_rng(4)
    n = 7
    sec, nanosec = rng.integers(0, 2**31 - 1, n), rng.integers(0, 10**9, n)
    layouts = ((cdr.imu_layout("seat_imu"), (4, 3, 3)),
               (cdr.odometry_layout("world", "base_link"), (7, 6)),
               (cdr.wrench_stamped_layout("wheel_fl_load"), (6,)),
               (cdr.vector3_stamped_layout("seat_imu"), (3,)),
               (cdr.float64_array_layout("cylinders", 6), (6,)),
               (cdr.tf_layout((("world", "base_link"), ("base_link", "a"))), (7, 7)),
               (cdr.joint_state_layout("base_link", tuple(WHEEL_JOINTS)), (6, 6, 6)),
               (cdr.joint_state_layout("", tuple(WHEEL_JOINTS), ("effort",)), (6,)),
               (cdr.clock_layout(), ()))  # fmt: skip
    for layout, sizes in layouts:
        values = [rng.normal(size=(n, k)) for k in sizes]
        block = layout.many(sec, nanosec, *values)
        for i in range(n):
            one = layout.one(int(sec[i]), int(nanosec[i]), *(v[i].tolist() for v in values))
            assert block[i].tobytes() == one


def test_the_contract_s_new_layouts_are_what_rclpy_reads_and_rosbags_writes():
    """WrenchStamped, Vector3Stamped, Odometry, Float64MultiArray and a JointState of chosen
    fields against rclpy; TFMessage (not in the PyPI wheels) byte for byte against rosbags."""
    import numpy as np
    from geometry_msgs.msg import Vector3Stamped, WrenchStamped
    from nav_msgs.msg import Odometry
    from std_msgs.msg import Float64MultiArray

    wrench = cdr.wrench_stamped_layout("wheel_m1l_load").one(3, 4, (0.0, 0.0, 4e4, 0, 0, 0))
    m = deserialize_message(wrench, WrenchStamped)
    assert (m.header.frame_id, m.wrench.force.z, m.header.stamp.nanosec) == (
        "wheel_m1l_load",
        4e4,
        4,
    )
    m = deserialize_message(cdr.vector3_stamped_layout("seat_imu").one(1, 2, (0.5, -1, 2)),
                            Vector3Stamped)  # fmt: skip
    assert (m.header.frame_id, m.header.stamp.sec, m.vector.y, m.vector.z) == (
        "seat_imu", 1, -1.0, 2.0)  # fmt: skip
    odometry = cdr.odometry_layout("world", "base_link").one(5, 6, range(7), (1, 2, 3, 4, 5, 6))
    m = deserialize_message(odometry, Odometry)
    assert (m.child_frame_id, m.pose.pose.orientation.w, m.twist.twist.angular.z) == (
        "base_link", 6.0, 6.0)  # fmt: skip
    assert list(m.pose.covariance) == [0.0] * 36
    command = cdr.float64_array_layout("cylinders", 3).one(0, 0, (1.5, -2.0, 3.0))
    m = deserialize_message(command, Float64MultiArray)
    assert list(m.data) == [1.5, -2.0, 3.0] and m.layout.dim[0].label == "cylinders"
    assert (m.layout.dim[0].size, m.layout.dim[0].stride) == (3, 3)
    assert messages.read_float64_array(command) == (("cylinders",), (1.5, -2.0, 3.0))
    for fields in (("position", "velocity"), ("effort",)):
        raw = cdr.joint_state_layout("", ("a", "bcd"), fields).one(
            1, 2, *([(1.0, 2.0)] * len(fields))
        )
        m = deserialize_message(raw, JointState)
        for name in cdr.JOINT_FIELDS:
            assert list(getattr(m, name)) == ([1.0, 2.0] if name in fields else []), name
    frames = (("world", "base_link"), ("base_link", "arm_fl_link"))
    layout = cdr.tf_layout(frames)
    raw = layout.one(7, 8, range(7), range(10, 17))
    store = messages.TYPESTORE
    decoded = store.deserialize_cdr(raw, "tf2_msgs/msg/TFMessage")
    assert bytes(store.serialize_cdr(decoded, "tf2_msgs/msg/TFMessage")) == raw
    read = messages.read_tf(raw)
    assert [(t.frame, t.child_frame, t.sec, t.nanosec) for t in read] == [
        ("world", "base_link", 7, 8), ("base_link", "arm_fl_link", 7, 8)]  # fmt: skip
    block = layout.many(np.array([7, 9]), np.array([8, 0]), np.tile(np.arange(7.0), (2, 1)),
                        np.tile(np.arange(10.0, 17.0), (2, 1)))  # fmt: skip
    assert block[0].tobytes() == raw and messages.read_tf(block[1].tobytes())[1].sec == 9
