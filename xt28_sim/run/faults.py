"""Sensor faults for hardware-in-the-loop rehearsal: noise, transport delay, dropouts, stuck.

Applied by the simulator node to what the controller reads (chassis IMU, arm sensors), never to
the seat IMU or the ground truth, so the metrics see the machine as it moved. Seeded: the same
faults and seed give the same corrupted readings.
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from xt28_metrics.errors import InputError
from xt28_sim.model.geometry import CORNERS
from xt28_sim.model.signals import SensorReadings

STUCK_CHANNELS = ("", "chassis_imu", *(f"arm_{c}" for c in CORNERS))


@dataclass(frozen=True)
class SensorFaults:
    """What goes wrong with the controller's sensors (all off by default)."""

    accel_noise_m_s2: float = 0.0
    """Standard deviation of white noise on the chassis IMU's specific force."""
    rate_noise_rad_s: float = 0.0
    """Standard deviation of white noise on the chassis IMU's angular rate."""
    arm_angle_noise_rad: float = 0.0
    """Standard deviation of white noise on the arm angles."""
    delay_steps: int = 0
    """Transport delay, control steps: the controller reads samples this old."""
    dropout_probability: float = 0.0
    """Chance that a control step's readings never arrive."""
    stuck_channel: str = ""
    """A sensor that freezes: chassis_imu or arm_<corner> ('' for none)."""
    stuck_after_s: float = 0.0
    """Sim time from which `stuck_channel` holds its last value."""
    seed: int = 0

    def validated(self) -> SensorFaults:
        for name in ("accel_noise_m_s2", "rate_noise_rad_s", "arm_angle_noise_rad"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise InputError(f"faults.{name} must be >= 0, got {value}")
        if not 0 <= self.delay_steps <= 1000:
            raise InputError(f"faults.delay_steps must be in [0, 1000], got {self.delay_steps}")
        if not 0.0 <= self.dropout_probability < 1.0:
            raise InputError(
                f"faults.dropout_probability must be in [0, 1), got {self.dropout_probability}"
            )
        if self.stuck_channel not in STUCK_CHANNELS:
            raise InputError(f"faults.stuck_channel must be one of {STUCK_CHANNELS[1:]} or ''")
        return self

    @property
    def any(self) -> bool:
        return self != SensorFaults(seed=self.seed)


class FaultInjector:
    """Turns each control step's true readings into what the controller receives (or None)."""

    def __init__(self, faults: SensorFaults) -> None:
        self.faults = faults.validated()
        self._rng = np.random.default_rng(faults.seed)
        self._queue: deque[SensorReadings] = deque()
        self._stuck: SensorReadings | None = None

    def apply(self, readings: SensorReadings) -> SensorReadings | None:
        f = self.faults
        if not f.any:
            return readings
        noise = self._rng.standard_normal(12)
        noisy = dataclasses.replace(
            readings,
            chassis_specific_force_m_s2=readings.chassis_specific_force_m_s2
            + f.accel_noise_m_s2 * noise[:3],
            chassis_angular_rate_rad_s=readings.chassis_angular_rate_rad_s
            + f.rate_noise_rad_s * noise[3:6],
            arm_angle_rad=readings.arm_angle_rad + f.arm_angle_noise_rad * noise[6:],
        )
        noisy = self._freeze(noisy)
        self._queue.append(noisy)
        if len(self._queue) <= f.delay_steps:
            return None  # nothing has arrived yet
        delivered = self._queue.popleft()
        if self._rng.random() < f.dropout_probability:
            return None
        return delivered

    def _freeze(self, r: SensorReadings) -> SensorReadings:
        f = self.faults
        if not f.stuck_channel or r.t_s < f.stuck_after_s:
            self._stuck = r
            return r
        if self._stuck is None:  # stuck from the first sample
            self._stuck = r
        held = self._stuck
        if f.stuck_channel == "chassis_imu":
            return dataclasses.replace(
                r,
                chassis_specific_force_m_s2=held.chassis_specific_force_m_s2,
                chassis_angular_rate_rad_s=held.chassis_angular_rate_rad_s,
                chassis_orientation_xyzw=held.chassis_orientation_xyzw,
            )
        i = CORNERS.index(f.stuck_channel.removeprefix("arm_"))
        angle, rate = r.arm_angle_rad.copy(), r.arm_rate_rad_s.copy()
        angle[i], rate[i] = held.arm_angle_rad[i], held.arm_rate_rad_s[i]
        return dataclasses.replace(r, arm_angle_rad=angle, arm_rate_rad_s=rate)
