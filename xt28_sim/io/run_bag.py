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
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING

from xt28_metrics.live import LiveMetrics
from xt28_sim.io import cdr
from xt28_sim.io.bag_reader import open_bag, read_messages
from xt28_sim.io.errors import BagError
from xt28_sim.io.messages import READERS, read_imu, read_joint_state
from xt28_sim.io.rosbag import BagWriter
from xt28_sim.model import topics
from xt28_sim.model.geometry import CORNERS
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


class RunBagRecorder:
    """Records a run in process, as it runs, to a bag folder (`Simulator.run`'s observer)."""

    def __init__(self, folder: Path, custom_data: dict[str, object]) -> None:
        self.folder, self.custom_data = Path(folder), custom_data
        self.writer: BagWriter | None = None

    def start(self, session, commanded: bool) -> None:
        self.suspension = session.config.suspension
        self.control_steps = session.control_steps
        custom = bag_custom_data(self.custom_data, session.plant.static.wheel_load_n)
        self.writer = BagWriter(self.folder, topics.run_topics(self.suspension, commanded), custom)
        self.writer.write(*static_loads_message(session.plant.static.wheel_load_n))

    def on_control(self, readings: SensorReadings, command) -> None:
        for message in reading_messages(readings):
            self.writer.write(*message)
        if command is not None:
            self.writer.write(*command_message(self.suspension, readings.t_s, command))

    def on_block(self, block: Block) -> None:
        for message in block_messages(block, self.control_steps):
            self.writer.write(*message)

    def close(self, status: str) -> None:
        if self.writer is not None:
            self.writer.close(status=status)


@dataclass
class BagMetrics:
    """The metrics of a bag's run, and what its reader should know."""

    report: dict
    notes: list[str]
    damage: str | None
    """The bag is damaged: the report covers what could be read (up to here)."""


def metrics_from_bag(
    folder: str | Path,
    exposure_hours: float = 8.0,
    static_wheel_load_n: list[float] | None = None,
) -> BagMetrics:
    """The run's metrics recomputed from its bag: the seat IMU (its rate from its stamps) and,
    where the bag has them, the tyre loads, Nt about `static_wheel_load_n` if given, else the
    static loads the bag records (as the metrics node takes them from the same topic), else each
    wheel's mean (noted). Any bag: xt28's, `ros2 bag record`'s, a converted one; up to any
    damage."""
    bag = open_bag(folder)
    notes = list(bag.notes)
    seat_topic = bag.resolve(topics.SEAT_IMU.name)
    if seat_topic is None:
        raise BagError(
            f"{bag.path}: no seat IMU topic (seat/imu) to compute metrics from; its topics: "
            f"{', '.join(bag.topics) or 'none'}"
        )
    loads_topic = bag.resolve(topics.WHEEL_LOADS.name)
    static_topic = bag.resolve(topics.STATIC_WHEEL_LOADS.name)
    recorded = bag.custom_data.get("static_wheel_load_n")
    static = json.loads(recorded) if recorded else None
    seat, loads = [], []
    for message in bag.messages({t for t in (seat_topic, loads_topic, static_topic) if t}):
        if message.topic == seat_topic:
            imu = read_imu(message.data)
            seat.append((imu.sec * 1_000_000_000 + imu.nanosec, imu.linear_acceleration))
        elif message.topic == static_topic:
            static = read_joint_state(message.data).effort
        else:
            loads.append(read_joint_state(message.data))
    if len(seat) < 2:
        where = f" ({bag.damage})" if bag.damage else ""
        raise BagError(f"{bag.path}: fewer than two {seat_topic} messages{where}")
    static = static_wheel_load_n or static
    if loads and static is None:
        notes.append(
            "no static wheel loads in the bag (truth/static_wheel_loads or its custom data) "
            "nor given (--static-loads): Nt is taken about each wheel's mean"
        )
    live = LiveMetrics(CORNERS, None, static, exposure_hours)
    for stamp, force in sorted(seat, key=lambda s: s[0]):  # a graph recorder writes in arrival
        live.add_seat(force, stamp)  # order
    for sample in sorted(loads, key=lambda m: (m.sec, m.nanosec)):
        live.add_wheel_loads(sample.effort)
    report = live.report() | {
        "bag": {"status": bag.status, "complete": bag.complete, "messages_read": bag.read,
                "damage": bag.damage},
    }  # fmt: skip
    if not bag.complete and not bag.damage:
        notes.append(f"the run is incomplete (bag status {bag.status}): the metrics cover "
                     f"{report['duration_s']:g} s")  # fmt: skip
    return BagMetrics(report, notes, bag.damage)


def decode_run_bag(folder: str | Path) -> dict[str, list]:
    """A run bag's messages decoded, per topic in stamp order: what two bags compare by."""
    topics: dict[str, list] = {}
    for message in read_messages(folder):
        decode = READERS.get(message.type)
        if decode is None:
            raise BagError(f"{folder}: {message.topic} has type {message.type}, not a run's")
        topics.setdefault(message.topic, []).append((message.log_time_ns, decode(message.data)))
    return {topic: sorted(values, key=lambda v: v[0]) for topic, values in topics.items()}
