"""Safety around a controller core: sensor watchdog, input checks, e-stop latch, safe state.

Pure Python, so the ROS node and the tests share it. Sensor data come in by `sensors(readings,
now, arrived)` and each control tick asks `command(now, steady)`, where `now` is the node's
clock (the wall clock, or /clock in simulation: what stamps are read against) and `arrived` and
`steady` its own monotonic clock, which no clock step, /clock or sensor clock can move:
- with no sensor data yet, data whose stamp is older than `watchdog_s` on the node's clock, or
  data that arrived longer than `arrival_timeout_s` ago on the monotonic clock, the answer is
  the safe command (status WARN, "watchdog"); the two guards together cover a stamp from
  another clock, a stopped /clock and a clock that steps;
- a sample stamped ahead of the node's clock by more than `stamp_lead_tolerance_s` is refused on
  arrival (counted in `ahead`): the controller holds the last good data, and when such stamps
  persist that data ages out and the answer is the safe command (status WARN, "stamp"), as it
  is for held data the node's clock has since stepped back behind;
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

import math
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
    def __init__(self, controller: SuspensionController, watchdog_s: float,
                 arrival_timeout_s: float, stamp_lead_tolerance_s: float) -> None:  # fmt: skip
        self.controller = controller
        self.watchdog_s = watchdog_s
        self.arrival_timeout_s = arrival_timeout_s
        self.stamp_lead_tolerance_s = stamp_lead_tolerance_s
        self.readings: SensorReadings | None = None
        self._arrived_s = -math.inf  # when `readings` came, on the monotonic clock
        self._held: np.ndarray | None = None  # the command for `readings`, once computed
        self._lead_s: float | None = None  # the lead of the last sample refused, since good data
        self.ahead = 0
        """Samples refused for a stamp ahead of the node's clock (the node resets the count)."""
        self.heard = False
        """Whether any sample came, taken or refused."""
        self.estop_asserted = False
        self.latched: str | None = None

    def sensors(self, readings: SensorReadings, now_s: float, arrived_s: float) -> bool:
        """Take a sample that arrived at `arrived_s` (monotonic) when the node's clock read
        `now_s`; False if refused for a stamp ahead of that clock."""
        self.heard = True
        lead = readings.t_s - now_s
        if lead > self.stamp_lead_tolerance_s:
            self.ahead += 1
            self._lead_s = lead
            return False
        self.readings, self._arrived_s, self._held, self._lead_s = readings, arrived_s, None, None
        return True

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

    def _ahead(self, lead_s: float, why: str) -> str:
        return (f"stamp: sensor data {lead_s:.3f} s ahead of the node's clock ({why}tolerance "
                f"{self.stamp_lead_tolerance_s:g} s)")  # fmt: skip

    def command(self, now_s: float, steady_s: float) -> Decision:
        """The command for this tick at `now_s` on the node's clock, `steady_s` on its
        monotonic one."""
        safe = self.controller.safe_command()
        stamp = None if self.readings is None else self.readings.t_s
        if self.latched:
            return Decision(safe, ERROR, self.latched, stamp)
        age = math.inf if self.readings is None else now_s - self.readings.t_s
        silence = steady_s - self._arrived_s
        if self._lead_s is not None and (age > self.watchdog_s or silence > self.arrival_timeout_s):
            return Decision(safe, WARN, self._ahead(self._lead_s, ""), stamp)
        if self.readings is None:
            return Decision(safe, WARN, "watchdog: no sensor data yet", None)
        if -age > self.stamp_lead_tolerance_s:
            return Decision(safe, WARN, self._ahead(-age, "it stepped back; "), stamp)
        if age > self.watchdog_s:
            return Decision(safe, WARN, f"watchdog: sensor data {age:.3f} s old", stamp)
        if silence > self.arrival_timeout_s:
            return Decision(safe, WARN, f"watchdog: no sensor data for {silence:.3f} s", stamp)
        if self._held is None:
            answer = self.controller.step(self.readings)
            self._held, self._refused = np.asarray(answer.values, dtype=float), answer.safe
        if self._refused:
            return Decision(safe, WARN, "refused: sensor data with NaN, inf or wrong sizes", stamp)
        return Decision(self._held, OK, "commanding", stamp)
