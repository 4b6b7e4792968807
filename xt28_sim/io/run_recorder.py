"""Recording a run in process, as it runs, to a rosbag2 bag (the run loop's bag observer).

The messages are `run_messages`' (the same bytes the simulator node publishes and a graph's
recorder node writes); the bag is `rosbag.BagWriter`'s.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from xt28_sim.io.rosbag import BagWriter
from xt28_sim.io.run_messages import (
    bag_custom_data,
    block_messages,
    command_message,
    reading_messages,
    static_loads_message,
)
from xt28_sim.model import topics
from xt28_sim.model.signals import SensorReadings

if TYPE_CHECKING:  # the runner (and pybullet) for type hints only: recorders do not simulate
    from xt28_sim.run.runner import Block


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
