"""A run read back from its bag: its metrics recomputed, its messages decoded for comparison.

Any rosbag2 bag is read (`bag_reader`): xt28's, `ros2 bag record`'s, a converted one, up to any
damage; decoding is `messages`' (rosbags).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from xt28_common import topics
from xt28_common.errors import BagError
from xt28_common.topics import JOINT_STATE
from xt28_metrics.streaming import DEFAULT_SEAT_SIGNAL, StreamingMetrics
from xt28_metrics.wheel_load_instants import WheelLoadInstants
from xt28_sim.io.bag_reader import open_bag, read_messages
from xt28_sim.io.messages import READERS, read_imu, read_joint_state, read_wrench_stamped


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
    seat_signal: str | None = None,
    window_from_s: float | None = None,
) -> BagMetrics:
    """The run's metrics recomputed from its bag: the seat IMU (its rate from its stamps) and,
    where the bag has them, the tyre loads, Nt about `static_wheel_load_n` if given, else the
    static loads the bag records (as the metrics node takes them from the same topic), else each
    wheel's mean (noted). The seat signal and the window's start are given, else the recorded
    run's, else the metrics' defaults. Any bag: xt28's, `ros2 bag record`'s, a converted one; up
    to any damage."""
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
    seat, loads, static_by_wheel = [], [], {}
    for message in bag.messages({t for t in (seat_topic, loads_topic, static_topic) if t}):
        if message.topic == seat_topic:
            imu = read_imu(message.data)
            orientation = imu.orientation_xyzw if any(imu.orientation_xyzw) else None
            seat.append((imu.sec * 1_000_000_000 + imu.nanosec, imu.linear_acceleration,
                         orientation))  # fmt: skip
        elif message.type == JOINT_STATE:  # contract version 1: all wheels in one JointState
            sample = read_joint_state(message.data)
            corners = topics.corners_of("wheel", sample.names)
            if message.topic == static_topic:
                static_by_wheel = dict(zip(corners, sample.effort, strict=True))
            else:
                loads.extend(_per_wheel(corners, sample.effort, _ns(sample)))
        else:
            w = read_wrench_stamped(message.data)
            corner = topics.corner_of_load_frame(w.frame)
            if message.topic == static_topic:
                static_by_wheel[corner] = w.force[2]
            else:
                loads.append((corner, w.force[2], _ns(w)))
    if len(seat) < 2:
        where = f" ({bag.damage})" if bag.damage else ""
        raise BagError(f"{bag.path}: fewer than two {seat_topic} messages{where}")
    static = static_wheel_load_n or static
    if loads and not static:
        notes.append(
            "no static wheel loads in the bag (truth/static_wheel_loads or its custom data) "
            "nor given (--static-loads): Nt is taken about each wheel's mean"
        )
    run = run_record(bag)
    signal = seat_signal or run.get("seat_signal", DEFAULT_SEAT_SIGNAL)
    window = run.get("metrics_from_s", 0.0) if window_from_s is None else window_from_s
    instants = WheelLoadInstants()
    joined = [i for c, v, t in sorted(loads, key=lambda s: s[2]) for i in instants.add(c, v, t)]
    joined += instants.flush()
    if static_by_wheel and not static_wheel_load_n:
        if set(static_by_wheel) != set(instants.wheels or static_by_wheel):
            raise BagError(f"{bag.path}: static loads of wheels {sorted(static_by_wheel)}, loads "
                           f"of {sorted(instants.wheels)}")  # fmt: skip
        static = [static_by_wheel[w] for w in (instants.wheels or static_by_wheel)]
    live = StreamingMetrics(instants.wheels, None, static, exposure_hours, signal, window)
    for stamp, force, orientation in sorted(seat, key=lambda s: s[0]):  # a graph recorder
        live.add_seat(force, stamp, orientation)  # writes in arrival order
    for values, stamp in joined:
        live.add_wheel_loads(values, stamp)
    report = live.report() | {
        "bag": {"status": bag.status, "complete": bag.complete, "messages_read": bag.read,
                "damage": bag.damage},
    }  # fmt: skip
    if not bag.complete and not bag.damage:
        notes.append(f"the run is incomplete (bag status {bag.status}): the metrics cover "
                     f"{report['duration_s']:g} s")  # fmt: skip
    return BagMetrics(report, notes, bag.damage)


def _ns(sample) -> int:
    return sample.sec * 1_000_000_000 + sample.nanosec


def _per_wheel(corners, loads, stamp_ns: int) -> list[tuple[str, float, int]]:
    return [(c, v, stamp_ns) for c, v in zip(corners, loads, strict=True)]


def run_record(bag) -> dict:
    """The run description an xt28 bag records (custom data `run`), else nothing."""
    try:
        run = json.loads(bag.custom_data.get("run", "{}"))
    except json.JSONDecodeError:
        return {}
    return run if isinstance(run, dict) else {}


def decode_run_bag(folder: str | Path) -> dict[str, list]:
    """A run bag's messages decoded, per topic in stamp order: what two bags compare by."""
    topics: dict[str, list] = {}
    for message in read_messages(folder):
        decode = READERS.get(message.type)
        if decode is None:
            raise BagError(f"{folder}: {message.topic} has type {message.type}, not a run's")
        topics.setdefault(message.topic, []).append((message.log_time_ns, decode(message.data)))
    return {topic: sorted(values, key=_order) for topic, values in topics.items()}


def _order(value) -> tuple[int, str]:
    """Log time, then frame: the wheel loads of one instant in a fixed order however written."""
    return value[0], getattr(value[1], "frame", "")
