"""A run as ROS 2 messages in a rosbag2 MCAP bag, and the metrics back from such a bag.

The messages are encoded with `cdr` (no rclpy; the bytes rclpy writes, padding aside), in the
bag format of `rosbag`. Topics, types and frames follow docs/interfaces.md; the ground truth goes
on topics of its own (`truth/...`) that controllers do not use:

| topic | type | rate |
|---|---|---|
| /clock | rosgraph_msgs/Clock | control |
| seat/imu | sensor_msgs/Imu (frame seat_imu) | physics |
| chassis/imu | sensor_msgs/Imu (frame chassis_imu) | control |
| arms/joint_states | sensor_msgs/JointState (q, q rate, cylinder force) | control |
| cylinders/damping_command or force_command | sensor_msgs/JointState (effort) | control |
| truth/wheel_loads | sensor_msgs/JointState (effort: tyre normal loads, N) | control |

Log times are sim time. custom_data: `params` and `run` (JSON), `status`, `version`,
`static_wheel_load_n` (the loads Nt is taken about).
"""

from __future__ import annotations

import json
from importlib import metadata
from pathlib import Path

import numpy as np

from xt28_metrics.live import LiveMetrics
from xt28_sim import cdr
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


COMMAND_TOPICS = {"semi_active": "cylinders/damping_command", "active": "cylinders/force_command"}
CYLINDERS = [f"cylinder_{c}" for c in CORNERS]


def write_run_bag(
    folder: Path,
    timeseries: dict[str, np.ndarray],
    control_steps: int,
    static_wheel_load_n: np.ndarray,
    custom_data: dict[str, object],
    status: str,
    suspension: str,
) -> Path:
    """Write the bag of a recorded run (`RunResult.timeseries`) into `folder`.

    The controller's inputs (chassis/imu, arms/joint_states) are the samples it read: the last
    physics step before each control step; each command is stamped with the sample it answers.
    """
    command_topic = COMMAND_TOPICS.get(suspension)
    topics = TOPICS + (
        [Topic(command_topic, "sensor_msgs/msg/JointState")] if command_topic else []
    )
    writer = BagWriter(
        folder,
        topics,
        {
            **{k: json.dumps(v) if not isinstance(v, str) else v for k, v in custom_data.items()},
            "version": metadata.version("xt28"),
            "static_wheel_load_n": json.dumps([float(v) for v in static_wheel_load_n]),
        },
    )
    ts = {key: value.tolist() for key, value in timeseries.items()}  # floats, not numpy scalars
    zeros = [0.0] * 6
    last = len(ts["t_s"]) - 1
    try:
        for k, t_s in enumerate(ts["t_s"]):
            t_ns = round(t_s * 1e9)
            sec, nanosec = divmod(t_ns, 1_000_000_000)
            quat = ts["chassis_orientation_xyzw"][k]
            seat = cdr.imu(sec, nanosec, "seat_imu", quat, ts["seat_angular_rate_rad_s"][k],
                           ts["seat_specific_force_m_s2"][k])  # fmt: skip
            writer.write("seat/imu", seat, t_ns)
            phase = k % control_steps
            if phase == 0:
                loads = cdr.joint_state(sec, nanosec, "base_link", WHEELS, zeros, zeros,
                                        ts["truth_wheel_load_n"][k])  # fmt: skip
                writer.write("/clock", cdr.clock(sec, nanosec), t_ns)
                writer.write("truth/wheel_loads", loads, t_ns)
            if phase != control_steps - 1:
                continue
            chassis = cdr.imu(sec, nanosec, "chassis_imu", quat,
                              ts["chassis_angular_rate_rad_s"][k],
                              ts["chassis_specific_force_m_s2"][k])  # fmt: skip
            arms = cdr.joint_state(sec, nanosec, "base_link", ARMS, ts["arm_angle_rad"][k],
                                   ts["arm_rate_rad_s"][k], ts["cylinder_force_n"][k])  # fmt: skip
            writer.write("chassis/imu", chassis, t_ns)
            writer.write("arms/joint_states", arms, t_ns)
            if command_topic and k < last:  # the command computed from this sample
                command = cdr.joint_state(sec, nanosec, "", CYLINDERS, zeros, zeros,
                                          ts["command"][k + 1])  # fmt: skip
                writer.write(command_topic, command, t_ns)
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
            ax, ay, az = cdr.read_imu(message.data).linear_acceleration
            seat.append((ax, ay, az - G_M_S2))
            stamps.append(message.log_time_ns)
        else:
            loads.append(cdr.read_joint_state(message.data).effort)
    if len(stamps) < 2:
        raise BagError(f"{folder}: no seat/imu messages to compute metrics from")
    live = LiveMetrics(1e9 * (len(stamps) - 1) / (stamps[-1] - stamps[0]), static, exposure_hours)
    for sample in seat:
        live.add_seat(sample)
    for sample in loads:
        live.add_wheel_loads(sample)
    return live.report()
