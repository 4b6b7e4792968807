"""The controller seam: sensor readings in, six cylinder commands out, at the control rate.

A controller sees only `SensorReadings` (what the real machine measures) and the design facts in
`ControllerContext`; never the simulator's ground truth. Its command means what the suspension
element takes: a damping coefficient (N s/m) for `semi_active`, an actuator force (N) for
`active`; NaN keeps an element's last command. Commands are held (zero-order hold) until the next
control step. A controller that cannot use its readings (NaN, inf, wrong sizes) answers with its
safe command and says so (`Command.safe`), which is what a supervisor acts on. The same seam
carries the controllers of `xt28_control` and, over ROS, the nodes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from xt28_sim.model.geometry import Geometry, StaticState
from xt28_sim.model.params import MachineParams
from xt28_sim.model.signals import SensorReadings


@dataclass(frozen=True)
class ControllerContext:
    """What a controller may know besides its sensors: the design, not the state."""

    suspension: str
    control_period_s: float
    params: MachineParams
    geometry: Geometry
    static: StaticState
    """Design static loads, arm angles and cylinder forces (known from the machine's design)."""


@dataclass(frozen=True)
class Command:
    """A controller's answer: six cylinder commands for the next control period."""

    values: np.ndarray
    safe: bool = False
    """The safe command, given because the readings could not be used."""


class Controller(Protocol):
    def reset(self, context: ControllerContext) -> None:
        """Prepare for a new run."""
        ...

    def step(self, readings: SensorReadings) -> Command:
        """The commands for the next control period."""
        ...


class NoOpController:
    """No commands: drives `unsuspended` and `passive`, and leaves other elements at rest."""

    def reset(self, context: ControllerContext) -> None:
        self._command = np.full(6, np.nan)

    def step(self, readings: SensorReadings) -> Command:
        return Command(self._command)
