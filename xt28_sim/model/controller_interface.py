"""The controller seam: sensor readings in, a cylinder command per corner out, at the control rate.

A controller sees only `SensorReadings` (what the real machine measures) and the design facts in
`ControllerContext`; never the simulator's ground truth. Its command means what the suspension
element takes: a damping coefficient (N s/m) for `semi_active`, an actuator force (N) for
`active`; NaN keeps an element's last command. Commands are held (zero-order hold) until the next
control step. A controller that cannot use its readings (NaN, inf, wrong sizes) answers with its
safe command and says so (`Command.safe`), which is what a supervisor acts on. The same seam
carries the controllers of `xt28_control` and, over ROS, the nodes.

A controller may also offer its step compiled (`data`, a NamedTuple whose class it registers
with its kernel in `CONTROLLERS`): compiled code calls `controller_step(data, values,
command)` (values: `signals.machine_readings_layout`; False and the safe command when they cannot be
used), so the simulator's compiled loop can run it between physics steps, as `step` would.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np

from xt28_sim.model.compiled import seam
from xt28_sim.model.geometry import Geometry, StaticState
from xt28_sim.model.params import MachineParams
from xt28_sim.model.signals import SensorReadings
from xt28_sim.model.suspension_kinds import SuspensionKind


@dataclass(frozen=True)
class ControllerContext:
    """What a controller may know besides its sensors: the design, not the state."""

    suspension: SuspensionKind
    control_period_s: float
    params: MachineParams
    geometry: Geometry
    static: StaticState
    """Design static loads, arm angles and cylinder forces (known from the machine's design)."""


@dataclass(frozen=True)
class Command:
    """A controller's answer: a cylinder command per corner for the next control period."""

    values: np.ndarray
    safe: bool = False
    """The safe command, given because the readings could not be used."""


def controller_step(data, values, command):
    """Compiled code only: the step of the controller whose data this is."""


CONTROLLERS = seam(controller_step, "controller step")


class Controller(Protocol):
    data: NamedTuple | None
    """Its compiled step's arrays after `reset` (registered in CONTROLLERS); None: no compiled
    step (it is called from Python)."""

    def reset(self, context: ControllerContext) -> None:
        """Prepare for a new run."""
        ...

    def step(self, readings: SensorReadings) -> Command:
        """The commands for the next control period."""
        ...


class NoOpController:
    """No commands: drives `unsuspended` and `passive`, and leaves other elements at rest."""

    data = None

    def reset(self, context: ControllerContext) -> None:
        self._command = np.full(context.geometry.corners.count, np.nan)

    def step(self, readings: SensorReadings) -> Command:
        return Command(self._command)
