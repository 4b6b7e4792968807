"""A run as ROS 2 messages in a rosbag2 MCAP bag, and the metrics back from such a bag.

ROS-side (it builds sensor_msgs messages and serialises them with rclpy, exactly as a node would
publish them); the bag format itself is `rosbag`. Topics, types and frames follow
docs/interfaces.md; the ground truth goes on topics of its own (`truth/...`) that controllers do
not use:

| topic | type | rate |
|---|---|---|
| /clock | rosgraph_msgs/Clock | control |
| seat/imu | sensor_msgs/Imu (frame seat_imu) | physics |
| chassis/imu | sensor_msgs/Imu (frame chassis_imu) | control |
| arms/joint_states | sensor_msgs/JointState (q, q rate, cylinder force) | control |
| truth/wheel_loads | sensor_msgs/JointState (effort: tyre normal loads, N) | control |

Log times are sim time. custom_data: `params` and `run` (JSON), `status`, `version`,
`static_wheel_load_n` (the loads Nt is taken about).
"""

from __future__ import annotations

import json
from importlib import metadata
from pathlib import Path

import numpy as np
from builtin_interfaces.msg import Time
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState

from xt28_metrics import WheelLoads, WholeBodyVibration, metrics_report, seat_axes
from xt28_sim.geometry import CORNERS, G_M_S2
from xt28_sim.rosbag import BagError, BagWriter, Qos, Topic, read_messages, read_metadata

TOPICS = [
    Topic("/clock", "rosgraph_msgs/msg/Clock", Qos(depth=1)),
    Topic("seat/imu", "sensor_msgs/msg/Imu"),
    Topic("chassis/imu", "sensor_msgs/msg/Imu"),
    Topic("arms/joint_states", "sensor_msgs/msg/JointState"),
    Topic("truth/wheel_loads", "sensor_msgs/msg/JointState"),
]
ARMS = [f"arm_{c}" for c in CORNERS]
WHEELS = [f"wheel_{c}" for c in CORNERS]
SEAT_AXES = ("seat_x", "seat_y", "seat_z")


class _Messages:
    """One message object per topic, refilled and serialised for each sample (cheaper than new)."""

    def __init__(self) -> None:
        self.clock = Clock()
        self.seat, self.chassis = Imu(), Imu()
        self.seat.header.frame_id, self.chassis.header.frame_id = "seat_imu", "chassis_imu"
        self.arms = JointState(name=ARMS)
        self.loads = JointState(name=WHEELS, position=[0.0] * 6, velocity=[0.0] * 6)
        self.arms.header.frame_id = self.loads.header.frame_id = "base_link"

    @staticmethod
    def stamp(t_ns: int) -> Time:
        return Time(sec=t_ns // 1_000_000_000, nanosec=t_ns % 1_000_000_000)

    @staticmethod
    def imu(m: Imu, stamp: Time, quat, rate, force) -> bytes:
        m.header.stamp = stamp
        o, w, a = m.orientation, m.angular_velocity, m.linear_acceleration
        o.x, o.y, o.z, o.w = quat
        w.x, w.y, w.z = rate
        a.x, a.y, a.z = force
        return serialize_message(m)

    @staticmethod
    def joints(m: JointState, stamp: Time, **arrays) -> bytes:
        m.header.stamp = stamp
        for key, values in arrays.items():
            setattr(m, key, values)
        return serialize_message(m)


def write_run_bag(
    folder: Path,
    timeseries: dict[str, np.ndarray],
    control_steps: int,
    static_wheel_load_n: np.ndarray,
    custom_data: dict[str, object],
    status: str,
) -> Path:
    """Write the bag of a recorded run (`RunResult.timeseries`) into `folder`."""
    writer = BagWriter(
        folder,
        TOPICS,
        {
            **{k: json.dumps(v) if not isinstance(v, str) else v for k, v in custom_data.items()},
            "version": metadata.version("xt28"),
            "static_wheel_load_n": json.dumps([float(v) for v in static_wheel_load_n]),
        },
    )
    ts = {key: value.tolist() for key, value in timeseries.items()}  # floats, not numpy scalars
    out = _Messages()
    try:
        for k, t_s in enumerate(ts["t_s"]):
            t_ns = round(t_s * 1e9)
            stamp = out.stamp(t_ns)
            quat = ts["chassis_orientation_xyzw"][k]
            seat = out.imu(out.seat, stamp, quat, ts["seat_angular_rate_rad_s"][k],
                           ts["seat_specific_force_m_s2"][k])  # fmt: skip
            writer.write("seat/imu", seat, t_ns)
            if k % control_steps:
                continue
            out.clock.clock = stamp
            chassis = out.imu(out.chassis, stamp, quat, ts["chassis_angular_rate_rad_s"][k],
                              ts["chassis_specific_force_m_s2"][k])  # fmt: skip
            arms = out.joints(
                out.arms,
                stamp,
                position=ts["arm_angle_rad"][k],
                velocity=ts["arm_rate_rad_s"][k],
                effort=ts["cylinder_force_n"][k],
            )
            loads = out.joints(out.loads, stamp, effort=ts["truth_wheel_load_n"][k])
            writer.write("/clock", serialize_message(out.clock), t_ns)
            writer.write("chassis/imu", chassis, t_ns)
            writer.write("arms/joint_states", arms, t_ns)
            writer.write("truth/wheel_loads", loads, t_ns)
    finally:
        writer.close(status=status)
    return folder


def metrics_from_bag(folder: str | Path, exposure_hours: float = 8.0) -> dict:
    """The run's metrics report recomputed from its bag (seat IMU and the tyre loads)."""
    info = read_metadata(folder)
    static = json.loads(info.get("custom_data", {}).get("static_wheel_load_n", "null"))
    seat, loads, stamps = [], [], []
    for message in read_messages(folder, {"seat/imu", "truth/wheel_loads"}):
        if message.topic == "seat/imu":
            imu = deserialize_message(message.data, Imu)
            a = imu.linear_acceleration
            seat.append((a.x, a.y, a.z - G_M_S2))
            stamps.append(message.log_time_ns)
        else:
            loads.append(deserialize_message(message.data, JointState).effort)
    if len(stamps) < 2:
        raise BagError(f"{folder}: no seat/imu messages to compute metrics from")
    fs_hz = 1e9 * (len(stamps) - 1) / (stamps[-1] - stamps[0])
    vibration = WholeBodyVibration(seat_axes(SEAT_AXES), fs_hz)
    vibration.update(np.array(seat))
    wheels = None
    if loads:
        tracker = WheelLoads(CORNERS, static_n=static)
        tracker.update(np.array(loads))
        wheels = tracker.result()
    return metrics_report(vibration.result(), fs_hz, exposure_hours, wheels)
