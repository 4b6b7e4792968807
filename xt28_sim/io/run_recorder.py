"""Recording a run in process, as it runs, to a rosbag2 bag (the run loop's bag observer).

The messages are `run_messages`' (the same bytes the simulator node publishes and a graph's
recorder node writes); the bag is `rosbag.BagWriter`'s.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from xt28_common import topics
from xt28_sim.io.rosbag import BagWriter
from xt28_sim.io.run_messages import Batch, Message, RunMessages, bag_custom_data
from xt28_sim.model.signals import Block, SensorBlock

READINGS = ("chassis_imu.orientation_xyzw", "chassis_imu.angular_rate_rad_s",
            "chassis_imu.specific_force_m_s2", "arm_angle_rad", "arm_rate_rad_s",
            "cylinder_force_n")  # fmt: skip
"""What `RunMessages.reading_batches` records of a control step's readings, in its order."""


def _field(block: SensorBlock, path: str) -> np.ndarray:
    for name in path.split("."):
        block = getattr(block, name)
    return block


class ControlReads:
    """What the control steps of each block read, block after block: a sensor field (a path
    such as "chassis_imu.angular_rate_rad_s") at the physics step each read, the block's own or
    the last one before it. What the machine's control-rate topics carry."""

    def __init__(self) -> None:
        self._before: SensorBlock | None = None

    def of(self, block: Block) -> Callable[[str], np.ndarray]:
        """The reader of `block`'s control steps (blocks must come in order)."""
        s, joined = block.sensors, [self._before] if self._before is not None else []
        rows = block.controls.read_steps - block.first_step + len(joined)
        self._before = s

        def read(path: str) -> np.ndarray:
            return np.concatenate([_field(b, path)[-1:] for b in joined] + [_field(s, path)])[rows]

        return read


class RunStream:
    """A run's messages as the machine would publish them, block after block: what a bag
    records and a live view shows (the controller's reads and answers of each block, then the
    block's own and its /tf)."""

    def __init__(self, session, commanded: bool) -> None:
        kind = session.config.suspension
        self.command_topic = kind.command_topic if commanded else None
        self.topics = topics.run_topics(self.command_topic, kind.suspended)
        self.control_steps = session.control_steps
        self.messages = RunMessages.of(session.plant.geometry, kind.suspended)
        self.static_wheel_load_n = session.plant.static.wheel_load_n
        self._terrain = session.terrain_view()
        self._reads = ControlReads()

    def start(self) -> list[Message]:
        """What goes out at the run's start (latched)."""
        return self.messages.start_messages(self.static_wheel_load_n, *self._terrain)

    def batches(self, block: Block) -> list[Batch]:
        read = self._reads.of(block)
        t_s = read("t_s")
        m = self.messages
        batches = m.reading_batches(t_s, *(read(p) for p in READINGS))
        if block.controls.commands is not None and len(t_s):
            batches.append(m.command_batch(self.command_topic, t_s, block.controls.commands))
        batches += m.block_batches(block, self.control_steps)
        return [*batches, m.block_tf(block, self.control_steps)]


class RunBagRecorder:
    """Records a run in process, as it runs, to a bag folder (`Simulator.run`'s observer): each
    block's messages (`RunStream`) are encoded and written at once, in stamp order."""

    def __init__(self, folder: Path, custom_data: dict[str, object]) -> None:
        self.folder, self.custom_data = Path(folder), custom_data
        self.writer: BagWriter | None = None

    def start(self, session, commanded: bool) -> None:
        self.stream = RunStream(session, commanded)
        custom = bag_custom_data(self.custom_data, self.stream.static_wheel_load_n)
        self.writer = BagWriter(self.folder, self.stream.topics, custom)
        for message in self.stream.start():
            self.writer.write(*message)

    def on_block(self, block: Block) -> None:
        self.writer.write_many(self.stream.batches(block))

    def close(self, status: str) -> None:
        if self.writer is not None:
            self.writer.close(status=status)
