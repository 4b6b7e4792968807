"""The topic contract of xt28's node graph: each topic's name, message type and QoS, and the joint
names its messages carry. Nodes, bags and the launcher take them from here; docs/interfaces.md
describes them and a test holds its tables to this module.

Names are relative (they resolve in the graph's namespace) except `/clock` and `/diagnostics`,
which ROS tools expect at the root; the namespace of an `xt28 run` remaps `/clock` into it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from xt28_common.errors import InputError


@dataclass(frozen=True)
class Qos:
    """The QoS a topic is offered with (rosbag2's policy names)."""

    reliability: str = "reliable"
    durability: str = "volatile"
    history: str = "keep_last"
    depth: int = 10


@dataclass(frozen=True)
class Topic:
    name: str
    type: str
    """ROS type, `pkg/msg/Type`."""
    qos: Qos = field(default_factory=Qos)

    @property
    def absolute(self) -> str:
        """The name as a bag records it: absolute (`seat/imu` is `/seat/imu`)."""
        return absolute(self.name)


def absolute(name: str) -> str:
    return "/" + name.lstrip("/")


CONTROL_QOS = Qos(depth=10)
"""Sensor readings and commands at the control rate."""
BLOCK_QOS = Qos(depth=1000)
"""Deep enough for the seat IMU's block (500 samples: a second at the 2 ms step) with room to
spare."""
LATCHED_QOS = Qos(depth=1, durability="transient_local")
"""Once-only messages: a late subscriber still gets them."""

IMU = "sensor_msgs/msg/Imu"
JOINT_STATE = "sensor_msgs/msg/JointState"
STRING = "std_msgs/msg/String"

CLOCK = Topic("/clock", "rosgraph_msgs/msg/Clock", CONTROL_QOS)
CHASSIS_IMU = Topic("chassis/imu", IMU, CONTROL_QOS)
ARM_STATES = Topic("arms/joint_states", JOINT_STATE, CONTROL_QOS)
SEAT_IMU = Topic("seat/imu", IMU, BLOCK_QOS)
WHEEL_LOADS = Topic("truth/wheel_loads", JOINT_STATE, BLOCK_QOS)
CHASSIS_POSE = Topic("truth/chassis_pose", "geometry_msgs/msg/PoseStamped", BLOCK_QOS)
STATIC_WHEEL_LOADS = Topic("truth/static_wheel_loads", JOINT_STATE, LATCHED_QOS)
"""The design static loads (effort, N), what Nt is taken about: read live and from bags alike."""
DAMPING_COMMAND = Topic("cylinders/damping_command", JOINT_STATE, CONTROL_QOS)
FORCE_COMMAND = Topic("cylinders/force_command", JOINT_STATE, CONTROL_QOS)
COMMAND_TOPICS = (DAMPING_COMMAND, FORCE_COMMAND)
"""The command topics (each suspension kind that takes commands names its own)."""
ESTOP = Topic("estop", "std_msgs/msg/Bool", LATCHED_QOS)
SIM_RESULT = Topic("sim/result", STRING, LATCHED_QOS)
RECORDER_DONE = Topic("recorder/done", STRING, LATCHED_QOS)
METRICS_SUMMARY = Topic("metrics/summary", STRING, LATCHED_QOS)
OPTIMIZER_FRONT = Topic("optimizer/front", "std_msgs/msg/Float64MultiArray", Qos(depth=10))
OPTIMIZER_DONE = Topic("optimizer/done", STRING, LATCHED_QOS)
DIAGNOSTICS = Topic("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", Qos(depth=10))

RECORDED = (CLOCK, CHASSIS_IMU, ARM_STATES, SEAT_IMU, WHEEL_LOADS, CHASSIS_POSE, STATIC_WHEEL_LOADS)
"""What every run's bag holds, besides the command topic of a commanded run."""
CONTRACT = (*RECORDED, *COMMAND_TOPICS, ESTOP, SIM_RESULT, RECORDER_DONE, METRICS_SUMMARY,
            OPTIMIZER_FRONT, OPTIMIZER_DONE, DIAGNOSTICS)  # fmt: skip

NOT_CONNECTED = "not connected yet"
"""How the simulator's `~/start` refuses while the subscribers or the controller it expects are not
matched, as it sees them: a launcher tries again (discovery takes a moment between processes)."""


def joint_names(part: str, corners: Sequence[str]) -> list[str]:
    """The names that per-corner messages of `part` (arm, wheel, cylinder) carry, in order."""
    return [f"{part}_{c}" for c in corners]


def corners_of(part: str, names: Sequence[str]) -> tuple[str, ...]:
    """The corners that joint names of `part` name: the inverse of `joint_names`."""
    prefix = f"{part}_"
    if not names or not all(n.startswith(prefix) and len(n) > len(prefix) for n in names):
        raise InputError(f"{part} joint names must be {prefix}<corner>, got {list(names)}")
    return tuple(n[len(prefix) :] for n in names)


def run_topics(command: Topic | None) -> list[Topic]:
    """The topics of a run's bag: the command topic too if a controller commands the suspension."""
    return [*RECORDED, *([command] if command else [])]
