"""What a calibration compares: the signals of one run, from a bag or from a simulation.

A `Measurement` holds, each at its own rate and from the start of the metrics window on, the
channels the machine's topics carry: the seat acceleration the metrics weight (`seat/imu`), the
chassis angular rates (`chassis/imu`), the arm angles (`arms/joint_states`) and, where the
machine has load cells, the wheel loads (`truth/wheel_loads`). A bag gives them through its
messages (`measurement_of_bag`); a simulated run through `MeasurementObserver`, which takes the
same samples the run's bag would hold (the same physics steps, the same seat signal), so a run
and its own bag give the same measurement to the bit.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from xt28_common import topics
from xt28_common.errors import InputError
from xt28_common.topics import Topic, joint_names
from xt28_metrics.streaming import RATE_SAMPLES, SEAT_SIGNALS, rate_from_stamps, stamp_ns
from xt28_sim.io.bag_reader import Bag
from xt28_sim.io.messages import read_imu, read_joint_state, read_wrench_stamped
from xt28_sim.io.run_messages import control_rate_steps
from xt28_sim.io.run_recorder import ControlReads
from xt28_sim.model.corners import corner_names

if TYPE_CHECKING:
    from xt28_sim.model.signals import Block
    from xt28_sim.run.runner import RunSession


@dataclass(frozen=True)
class Channel:
    """Samples of one signal: (n, k) values at t_s (s, from the measurement's first sample)."""

    t_s: np.ndarray
    values: np.ndarray

    @property
    def rate_hz(self) -> float:
        """From the stamps, as the metrics take it (`rate_from_stamps`)."""
        return rate_from_stamps([stamp_ns(t) for t in self.t_s[: RATE_SAMPLES + 1]])

    def window(self, from_s: float) -> Channel:
        keep = self.t_s >= from_s - 1e-9
        return Channel(self.t_s[keep], self.values[keep])


class Signal(NamedTuple):
    """A signal a calibration may fit: the topic it comes from, its columns (a joint state's by
    joint name, in any order in the message), what it is and its unit (plots, reports)."""

    topic: Topic
    columns: tuple[str, ...]
    quantity: str
    unit: str


XT28_CORNERS = corner_names(3)
"""The corners whose channels a calibration fits: the XT28's three axles (its bags' joints)."""

SIGNALS = {
    "seat": Signal(topics.SEAT_IMU, ("x", "y", "z"),
                   "seat acceleration, ISO 2631-1 weighted", "m/s²"),  # the metrics' signal
    "chassis_rate": Signal(topics.CHASSIS_IMU, ("roll", "pitch", "yaw"),
                           "chassis angular rate", "rad/s"),
    "arm_angle": Signal(topics.ARM_STATES, tuple(joint_names("arm", XT28_CORNERS)), "arm angle",
                        "rad"),
    "wheel_load": Signal(topics.WHEEL_LOADS, tuple(joint_names("wheel", XT28_CORNERS)),
                         "wheel load", "N"),
}  # fmt: skip


MACHINE_NOISE = {"seat": 0.016, "chassis_rate": 0.003, "arm_angle": 0.0005}
"""The machine's sensor noise per signal (one standard deviation per sample: m/s², rad/s, rad),
as docs/interfaces.md gives it ("Sensor noise"); the wheel loads have no load cells to go by."""


@dataclass
class Measurement:
    """The channels of one run (any subset of `SIGNALS`)."""

    channels: dict[str, Channel] = field(default_factory=dict)

    def window(self, from_s: float) -> Measurement:
        return Measurement({k: c.window(from_s) for k, c in self.channels.items()})


def measurement_of_bag(
    bag: Bag, seat_signal: str, signals: tuple[str, ...]
) -> tuple[Measurement, list[str]]:
    """The channels of `signals` a bag holds (any rosbag2 bag: its topics found by name, as
    `xt28 metrics` finds them), and notes on what it lacks. Times are the stamps', from the
    first sample of any channel. `bag`: opened (`bag_reader.open_bag`)."""
    notes = list(bag.notes)
    wanted = {name: bag.resolve(SIGNALS[name].topic.name) for name in signals}
    missing = [name for name, topic in wanted.items() if topic is None]
    for name in missing:
        notes.append(f"{bag.path}: no {SIGNALS[name].topic.name} topic: {name} is not fitted")
    by_topic = {topic: name for name, topic in wanted.items() if topic is not None}
    if not by_topic:
        raise InputError(
            f"{bag.path}: none of the topics a calibration fits "
            f"({', '.join(SIGNALS[n].topic.name for n in signals)}); its topics: "
            f"{', '.join(bag.topics) or 'none'}"
        )
    samples: dict[str, list] = {name: [] for name in by_topic.values()}
    wheel_loads: dict[int, dict[str, float]] = {}
    for message in bag.messages(set(by_topic)):
        name = by_topic[message.topic]
        if name in ("seat", "chassis_rate"):
            imu = read_imu(message.data)
            value = (
                (imu.linear_acceleration, imu.orientation_xyzw)
                if name == "seat"
                else (imu.angular_velocity)
            )
            samples[name].append((imu.sec * 1_000_000_000 + imu.nanosec, value))
        elif message.type == topics.WRENCH_STAMPED:  # a wheel's load: joined by stamp below
            w = read_wrench_stamped(message.data)
            corner = topics.corner_of_load_frame(w.frame)
            wheel_loads.setdefault(w.sec * 1_000_000_000 + w.nanosec, {})[corner] = w.force[2]
        else:  # the arm angles, or contract 1's wheel loads (a JointState's effort)
            joints = read_joint_state(message.data)
            value = joints.position if name == "arm_angle" else joints.effort
            order = _joint_order(bag.path, message.topic, joints.names, SIGNALS[name].columns)
            samples[name].append((joints.sec * 1_000_000_000 + joints.nanosec,
                                  [value[i] for i in order]))  # fmt: skip
    for stamp, loads in sorted(wheel_loads.items()):
        if set(loads) != set(XT28_CORNERS):
            notes.append(f"{bag.path}: wheel loads at {stamp * 1e-9:.3f} s of {sorted(loads)} "
                         f"only: left out")  # fmt: skip
            continue
        samples["wheel_load"].append((stamp, [loads[c] for c in XT28_CORNERS]))
    if bag.damage:
        notes.append(f"{bag.path}: {bag.damage}")
    starts = [min(s[0] for s in v) for v in samples.values() if v]
    if not starts:
        raise InputError(f"{bag.path}: no messages on {', '.join(by_topic)}")
    origin = min(starts)
    channels = {}
    for name, rows in samples.items():
        if len(rows) < 2:
            raise InputError(f"{bag.path}: fewer than two {SIGNALS[name].topic.name} messages")
        rows.sort(key=lambda r: r[0])
        t_s = (np.array([r[0] for r in rows]) - origin) * 1e-9
        if name == "seat":
            force = np.array([r[1][0] for r in rows])
            orientation = np.array([r[1][1] for r in rows])
            values = SEAT_SIGNALS[seat_signal](force, orientation)
        else:
            values = np.array([r[1] for r in rows], dtype=float)
        width = len(SIGNALS[name].columns)
        if values.ndim != 2 or values.shape[1] != width:
            raise InputError(
                f"{bag.path}: {SIGNALS[name].topic.name} has {values.shape[-1]} values a sample, "
                f"a calibration needs {width} ({', '.join(SIGNALS[name].columns)})"
            )
        channels[name] = Channel(t_s, values)
    return Measurement(channels), notes


def _joint_order(path: Path, topic: str, names: tuple[str, ...], wanted: tuple[str, ...]):
    """Where each wanted joint is in a message's names (a driver may order them its own way)."""
    index = {n: i for i, n in enumerate(names)}
    lacking = [n for n in wanted if n not in index]
    if lacking:
        raise InputError(f"{path}: {topic} has no joint {lacking[0]} (it has {', '.join(names)})")
    return [index[n] for n in wanted]


class MeasurementObserver:
    """A simulated run's measurement, taken as it runs (`Simulator.run`'s observer): the seat
    every physics step, the wheel loads at the control rate, the chassis rates and arm angles at
    the physics step each control step read (as `RunBagRecorder` writes them)."""

    def __init__(self, seat_signal: str, signals: tuple[str, ...]) -> None:
        self.seat_signal, self.signals = seat_signal, signals
        self._parts: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {n: [] for n in signals}
        self._reads = ControlReads()
        self._control_steps = 1

    def start(self, session: RunSession, commanded: bool) -> None:
        self._control_steps = session.control_steps

    def on_block(self, block: Block) -> None:
        s = block.sensors
        read = self._reads.of(block)
        loads = control_rate_steps(block, self._control_steps)
        columns = {
            "seat": lambda: (s.t_s, SEAT_SIGNALS[self.seat_signal](
                s.seat_imu.specific_force_m_s2, s.seat_imu.orientation_xyzw)),
            "chassis_rate": lambda: (read("t_s"), read("chassis_imu.angular_rate_rad_s")),
            "arm_angle": lambda: (read("t_s"), read("arm_angle_rad")),
            "wheel_load": lambda: (s.t_s[loads], block.truth.wheel_load_n[loads]),
        }  # fmt: skip
        for name in self.signals:
            self._parts[name].append(columns[name]())

    def close(self, status: str) -> None:
        pass

    def measurement(self) -> Measurement:
        """The channels, times from the first sample (as a bag's)."""
        joined = {name: (np.concatenate([p[0] for p in parts]),
                         np.concatenate([p[1] for p in parts]))
                  for name, parts in self._parts.items() if parts}  # fmt: skip
        origin = min(t[0] for t, _ in joined.values())
        return Measurement({name: Channel(t - origin, v) for name, (t, v) in joined.items()})
