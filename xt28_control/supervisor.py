"""Safety around a controller core: sensor watchdog, input checks, e-stop latch, safe state.

Pure Python, so the ROS node and the tests share it. Each control tick asks `command(now)`:
- with no sensor data yet, or data older than `watchdog_s`, the answer is the safe command
  (status WARN, "watchdog");
- input the controller cannot use (NaN, inf, wrong sizes) is refused the same way: the safe
  command (status WARN), until usable data arrives;
- while the e-stop is latched, or after `fault()` (a lifecycle error), the safe command (status
  ERROR) until `reset()`, which only clears when the e-stop is released;
- otherwise the controller's command for the latest readings (status OK): the controller steps
  once per new reading; a tick without a new one holds the last command, so its estimator
  integrates each sample once, however the timer and the sensors beat.
The safe command: semi-active a fixed mid damping, active zero actuator force.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from xt28_control.controller import SuspensionController
from xt28_sim.model.signals import SensorReadings

OK, WARN, ERROR = 0, 1, 2


@dataclass(frozen=True)
class Decision:
    command: np.ndarray
    level: int
    message: str
    stamp_s: float | None
    """Stamp of the sensor data the command answers (None for a safe command without data)."""


class Supervisor:
    def __init__(self, controller: SuspensionController, watchdog_s: float) -> None:
        self.controller = controller
        self.watchdog_s = watchdog_s
        self.readings: SensorReadings | None = None
        self._held: np.ndarray | None = None  # the command for `readings`, once computed
        self.estop_asserted = False
        self.latched: str | None = None

    def sensors(self, readings: SensorReadings) -> None:
        self.readings, self._held = readings, None

    def estop(self, asserted: bool) -> None:
        self.estop_asserted = asserted
        if asserted:
            self.latched = "e-stop latched"

    def fault(self, reason: str) -> None:
        self.latched = f"fault: {reason}"

    def reset(self) -> tuple[bool, str]:
        """Clear a latched e-stop or fault; refused while the e-stop is still asserted."""
        if self.estop_asserted:
            return False, "e-stop still asserted"
        cleared = self.latched
        self.latched = None
        return True, f"cleared: {cleared}" if cleared else "nothing latched"

    def command(self, now_s: float) -> Decision:
        safe = self.controller.safe_command()
        stamp = None if self.readings is None else self.readings.t_s
        if self.latched:
            return Decision(safe, ERROR, self.latched, stamp)
        if self.readings is None:
            return Decision(safe, WARN, "watchdog: no sensor data yet", None)
        age = now_s - self.readings.t_s
        if age > self.watchdog_s:
            return Decision(safe, WARN, f"watchdog: sensor data {age:.3f} s old", stamp)
        if self._held is None:
            answer = self.controller.step(self.readings)
            self._held, self._refused = np.asarray(answer.values, dtype=float), answer.safe
        if self._refused:
            return Decision(safe, WARN, "refused: sensor data with NaN, inf or wrong sizes", stamp)
        return Decision(self._held, OK, "commanding", stamp)
