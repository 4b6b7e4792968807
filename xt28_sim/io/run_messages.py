"""A run as ROS 2 messages: the one encoding the simulator node publishes and the bags record.

Messages are encoded with `cdr` (no rclpy; the bytes rclpy writes, padding aside) on the topics
of the contract (`xt28_common.topics`, described in docs/interfaces.md); the ground truth goes
on topics of its own (`truth/...`) that controllers do not use. The controller's inputs
(/clock, chassis/imu, arms/joint_states) are the last physics step before each control step,
published as the step comes; a command is stamped with the sample it answers. Seat and truth
topics come a block (1 s) at a time, after the block is checked, so their queues hold a block.
Log times are the messages' stamps (sim time). custom_data: `params` and `run` (JSON),
`controller_gains`, `status`, `version`, `static_wheel_load_n` (the loads Nt is taken about).
"""

from __future__ import annotations

import json
from importlib import metadata

import numpy as np

from xt28_common import topics
from xt28_sim.io import cdr
from xt28_sim.model.corners import Corners
from xt28_sim.model.signals import Block, SensorReadings

Message = tuple[str, bytes, int]
"""(topic, CDR bytes, stamp in ns)."""
Batch = tuple[str, np.ndarray, np.ndarray]
"""Messages of one topic: (topic, CDR bytes (n, size) uint8 a message per row, stamps (n,) ns)."""


def _stamps(t_s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Seconds, nanoseconds and ns of times in s (rounded to the ns)."""
    t_ns = np.round(np.asarray(t_s, dtype=float) * 1e9).astype(np.int64)
    sec, nanosec = np.divmod(t_ns, 1_000_000_000)
    return sec, nanosec, t_ns


class RunMessages:
    """The messages of a run of a machine with these corners (their joint names)."""

    def __init__(self, corners: Corners) -> None:
        self.arm_joints = tuple(corners.joints("arm"))
        self.wheel_joints = tuple(corners.joints("wheel"))
        self.cylinder_joints = tuple(corners.joints("cylinder"))

    def reading_batches(self, t_s, orientation_xyzw, angular_rate, specific_force, arm_angle,
                        arm_rate, cylinder_force) -> list[Batch]:  # fmt: skip
        """/clock, chassis/imu and arms/joint_states of control steps' readings (a row each)."""
        if len(t_s) == 0:
            return []
        sec, nanosec, t_ns = _stamps(t_s)
        imu = cdr.imu_layout("chassis_imu").many(sec, nanosec, orientation_xyzw, angular_rate,
                                                 specific_force)  # fmt: skip
        arms = cdr.joint_state_layout("base_link", self.arm_joints).many(
            sec, nanosec, arm_angle, arm_rate, cylinder_force)  # fmt: skip
        clock = cdr.clock_layout().many(sec, nanosec)
        return [(topics.CLOCK.name, clock, t_ns), (topics.CHASSIS_IMU.name, imu, t_ns),
                (topics.ARM_STATES.name, arms, t_ns)]  # fmt: skip

    def command_batch(self, topic: topics.Topic, t_s, commands: np.ndarray) -> Batch:
        """Controllers' commands, one per corner in a row, as the controller node publishes
        them (effort; position and velocity 0), each stamped with the sample it answers."""
        sec, nanosec, t_ns = _stamps(t_s)
        commands = np.asarray(commands, dtype=float).reshape(len(t_ns), len(self.cylinder_joints))
        zeros = np.zeros_like(commands)
        data = cdr.joint_state_layout("", self.cylinder_joints).many(
            sec, nanosec, zeros, zeros, commands)  # fmt: skip
        return topic.name, data, t_ns

    def static_loads_message(self, static_wheel_load_n) -> Message:
        """The run's static wheel loads (effort, N), stamped at the run's start."""
        loads = [float(v) for v in static_wheel_load_n]
        zeros = [0.0] * len(loads)
        return (
            topics.STATIC_WHEEL_LOADS.name,
            cdr.joint_state(0, 0, "base_link", list(self.wheel_joints), zeros, zeros, loads),
            0,
        )

    def block_batches(self, block: Block, control_steps: int) -> list[Batch]:
        """seat/imu of every step, truth/wheel_loads and truth/chassis_pose at the control
        rate."""
        s, truth = block.sensors, block.truth
        seat = s.seat_imu
        sec, nanosec, t_ns = _stamps(s.t_s)
        control = control_rate_steps(block, control_steps)
        loads = truth.wheel_load_n[control]
        zeros = np.zeros_like(loads)
        return [
            (topics.SEAT_IMU.name, cdr.imu_layout("seat_imu").many(
                sec, nanosec, seat.orientation_xyzw, seat.angular_rate_rad_s,
                seat.specific_force_m_s2), t_ns),
            (topics.WHEEL_LOADS.name, cdr.joint_state_layout("base_link", self.wheel_joints)
                .many(sec[control], nanosec[control], zeros, zeros, loads), t_ns[control]),
            (topics.CHASSIS_POSE.name, cdr.pose_stamped_layout("world").many(
                sec[control], nanosec[control],
                np.hstack([truth.chassis_position_m[control], seat.orientation_xyzw[control]])),
             t_ns[control]),
        ]  # fmt: skip

    def reading_messages(self, r: SensorReadings) -> list[Message]:
        """/clock, chassis/imu and arms/joint_states of one control step's readings."""
        fields = (r.chassis_orientation_xyzw, r.chassis_angular_rate_rad_s,
                  r.chassis_specific_force_m_s2, r.arm_angle_rad, r.arm_rate_rad_s,
                  r.cylinder_force_n)  # fmt: skip
        rows = (np.asarray(v)[None, :] for v in fields)
        return messages_of(self.reading_batches([r.t_s], *rows))

    def block_messages(self, block: Block, control_steps: int) -> list[Message]:
        """A block's seat, wheel-load and pose messages (`block_batches`), in stamp order."""
        return messages_of(self.block_batches(block, control_steps))


def control_rate_steps(block: Block, control_steps: int) -> np.ndarray:
    """Which of a block's physics steps the control-rate truth topics carry (a mask): every
    `control_steps`-th step of the run, its first included."""
    return (block.first_step + np.arange(len(block.sensors.t_s))) % control_steps == 0


def messages_of(batches: list[Batch]) -> list[Message]:
    """The batches' messages one by one, in stamp order (a batch's own order, then the
    batches', where stamps tie): what a node publishes."""
    out = [(topic, row.tobytes(), int(t)) for topic, rows, times in batches
           for row, t in zip(rows, times, strict=True)]  # fmt: skip
    order = np.argsort(np.array([m[2] for m in out], dtype=np.int64), kind="stable")
    return [out[i] for i in order]


def bag_custom_data(custom_data: dict[str, object], static_wheel_load_n) -> dict[str, str]:
    """A run's custom data as the bag keeps it (JSON for structures), with the version."""
    return {k: v if isinstance(v, str) else json.dumps(v) for k, v in custom_data.items()} | {
        "version": metadata.version("xt28"),
        "static_wheel_load_n": json.dumps([float(v) for v in static_wheel_load_n]),
    }
