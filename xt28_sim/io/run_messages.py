"""A run as ROS 2 messages: the one encoding the simulator node publishes and the bags record.

Messages are encoded with `cdr` (no rclpy; the bytes rclpy writes, padding aside) on the topics
of the contract (`xt28_sim.model.topics`, described in docs/interfaces.md); the ground truth goes
on topics of its own (`truth/...`) that controllers do not use. The controller's inputs
(/clock, chassis/imu, arms/joint_states) are the last physics step before each control step,
published as the step comes; a command is stamped with the sample it answers. Seat and truth
topics come a block (0.2 s) at a time, after the block is checked, so their queues hold a block.
Log times are the messages' stamps (sim time). custom_data: `params` and `run` (JSON),
`controller_gains`, `status`, `version`, `static_wheel_load_n` (the loads Nt is taken about).
"""

from __future__ import annotations

import json
from importlib import metadata
from typing import TYPE_CHECKING

from xt28_sim.io import cdr
from xt28_sim.model import topics
from xt28_sim.model.signals import SensorReadings

if TYPE_CHECKING:  # the runner (and pybullet) for type hints only: recorders do not simulate
    from xt28_sim.run.runner import Block

ZEROS = [0.0] * 6
Message = tuple[str, bytes, int]
"""(topic, CDR bytes, stamp in ns)."""


def _stamp(t_s: float) -> tuple[int, int, int]:
    t_ns = round(t_s * 1e9)
    sec, nanosec = divmod(t_ns, 1_000_000_000)
    return sec, nanosec, t_ns


def reading_messages(r: SensorReadings) -> list[Message]:
    """/clock, chassis/imu and arms/joint_states of one control step's readings."""
    sec, nanosec, t_ns = _stamp(r.t_s)
    imu = cdr.imu(
        sec,
        nanosec,
        "chassis_imu",
        r.chassis_orientation_xyzw.tolist(),
        r.chassis_angular_rate_rad_s.tolist(),
        r.chassis_specific_force_m_s2.tolist(),
    )
    arms = cdr.joint_state(sec, nanosec, "base_link", topics.ARM_JOINTS, r.arm_angle_rad.tolist(),
                           r.arm_rate_rad_s.tolist(), r.cylinder_force_n.tolist())  # fmt: skip
    return [
        (topics.CLOCK.name, cdr.clock(sec, nanosec), t_ns),
        (topics.CHASSIS_IMU.name, imu, t_ns),
        (topics.ARM_STATES.name, arms, t_ns),
    ]


def command_message(suspension: str, t_s: float, command) -> Message:
    """A controller's six commands as the controller node publishes them (position, velocity 0)."""
    sec, nanosec, t_ns = _stamp(t_s)
    data = cdr.joint_state(
        sec, nanosec, "", topics.CYLINDER_JOINTS, ZEROS, ZEROS, [float(v) for v in command]
    )
    return topics.COMMANDS[suspension].name, data, t_ns


def static_loads_message(static_wheel_load_n) -> Message:
    """The run's static wheel loads (effort, N), stamped at the run's start."""
    loads = [float(v) for v in static_wheel_load_n]
    return (
        topics.STATIC_WHEEL_LOADS.name,
        cdr.joint_state(0, 0, "base_link", topics.WHEEL_JOINTS, ZEROS, ZEROS, loads),
        0,
    )


def block_messages(block: Block, control_steps: int) -> list[Message]:
    """seat/imu of every step, truth/wheel_loads and truth/chassis_pose at the control rate."""
    s, truth = block.sensors, block.truth
    seat = s.seat_imu
    quat, rate, force = (
        a.tolist()
        for a in (seat.orientation_xyzw, seat.angular_rate_rad_s, seat.specific_force_m_s2)
    )
    loads, position = truth.wheel_load_n.tolist(), truth.chassis_position_m.tolist()
    seat_topic, loads_topic, pose_topic, wheels = (
        topics.SEAT_IMU.name,
        topics.WHEEL_LOADS.name,
        topics.CHASSIS_POSE.name,
        topics.WHEEL_JOINTS,
    )
    out = []
    for j, t_s in enumerate(s.t_s.tolist()):
        sec, nanosec, t_ns = _stamp(t_s)
        seat_imu = cdr.imu(sec, nanosec, "seat_imu", quat[j], rate[j], force[j])
        out.append((seat_topic, seat_imu, t_ns))
        if (block.first_step + j) % control_steps == 0:
            out.append(
                (
                    loads_topic,
                    cdr.joint_state(sec, nanosec, "base_link", wheels, ZEROS, ZEROS, loads[j]),
                    t_ns,
                )
            )
            out.append(
                (pose_topic, cdr.pose_stamped(sec, nanosec, "world", position[j], quat[j]), t_ns)
            )
    return out  # fmt: skip


def bag_custom_data(custom_data: dict[str, object], static_wheel_load_n) -> dict[str, str]:
    """A run's custom data as the bag keeps it (JSON for structures), with the version."""
    return {k: v if isinstance(v, str) else json.dumps(v) for k, v in custom_data.items()} | {
        "version": metadata.version("xt28"),
        "static_wheel_load_n": json.dumps([float(v) for v in static_wheel_load_n]),
    }
