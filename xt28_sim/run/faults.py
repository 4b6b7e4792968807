"""Sensor faults for hardware-in-the-loop rehearsal: noise, transport delay, dropouts, stuck.

Applied by the simulator node to what the controller reads (chassis IMU, arm sensors), never to
the seat IMU or the ground truth, so the metrics see the machine as it moved. Seeded: the same
faults and seed give the same corrupted readings.
"""

from __future__ import annotations

import dataclasses
from collections import deque
from dataclasses import dataclass

import numpy as np

from xt28_common.errors import InputError
from xt28_common.ranges import check_fields, ranged
from xt28_sim.model.signals import SensorReadings

IMU_CHANNEL, ARM_CHANNEL = "chassis_imu", "arm_"
"""The channels that can stick: the chassis IMU, or one corner's arm sensors (arm_<corner>)."""


@dataclass(frozen=True)
class SensorFaults:
    """What goes wrong with the controller's sensors (all off by default)."""

    accel_noise_m_s2: float = ranged(
        0.0, 100.0, "white noise on the chassis IMU's specific force, std, m/s^2", default=0.0
    )
    rate_noise_rad_s: float = ranged(
        0.0, 10.0, "white noise on the chassis IMU's angular rate, std, rad/s", default=0.0
    )
    arm_angle_noise_rad: float = ranged(
        0.0, 1.0, "white noise on the arm angles, std, rad", default=0.0
    )
    delay_steps: int = ranged(
        0, 1000, "transport delay, control steps: the controller reads samples this old",
        default=0, integer=True,
    )  # fmt: skip
    dropout_probability: float = ranged(
        0.0, 0.999, "chance that a control step's readings never arrive", default=0.0
    )
    stuck_channel: str = ""
    """A sensor that freezes: chassis_imu or arm_<corner> ('' for none)."""
    stuck_after_s: float = ranged(
        0.0, 1e6, "sim time from which stuck_channel holds its last value, s", default=0.0
    )
    seed: int = ranged(0, 2**63 - 1, "seed of the noise and dropouts", default=0, integer=True)

    def validated(self) -> SensorFaults:
        check_fields(self, "faults.")
        channel = self.stuck_channel
        if channel not in ("", IMU_CHANNEL) and not (
            channel.startswith(ARM_CHANNEL) and len(channel) > len(ARM_CHANNEL)
        ):
            raise InputError(f"faults.stuck_channel must be {IMU_CHANNEL}, {ARM_CHANNEL}<corner> "
                             f"or '', got {channel!r}")  # fmt: skip
        return self

    @property
    def any(self) -> bool:
        return self != SensorFaults(seed=self.seed)


class FaultInjector:
    """Turns each control step's true readings into what the controller receives (or None)."""

    def __init__(self, faults: SensorFaults, corners: tuple[str, ...]) -> None:
        """Faults on the sensors of a machine with these corners (`Corners.names`)."""
        self.faults = faults.validated()
        arm = faults.stuck_channel.removeprefix(ARM_CHANNEL)
        self._stuck_arm = None
        if faults.stuck_channel.startswith(ARM_CHANNEL):
            if arm not in corners:
                raise InputError(f"faults.stuck_channel {faults.stuck_channel!r}: no corner "
                                 f"{arm!r} on this machine ({', '.join(corners)})")  # fmt: skip
            self._stuck_arm = corners.index(arm)
        self._noise_size = 6 + len(corners)  # the IMU's specific force and rate, each arm
        self._rng = np.random.default_rng(faults.seed)
        self._queue: deque[SensorReadings] = deque()
        self._stuck: SensorReadings | None = None

    def apply(self, readings: SensorReadings) -> SensorReadings | None:
        f = self.faults
        if not f.any:
            return readings
        noise = self._rng.standard_normal(self._noise_size)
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
        if f.stuck_channel == IMU_CHANNEL:
            return dataclasses.replace(
                r,
                chassis_specific_force_m_s2=held.chassis_specific_force_m_s2,
                chassis_angular_rate_rad_s=held.chassis_angular_rate_rad_s,
                chassis_orientation_xyzw=held.chassis_orientation_xyzw,
            )
        i = self._stuck_arm
        angle, rate = r.arm_angle_rad.copy(), r.arm_rate_rad_s.copy()
        angle[i], rate[i] = held.arm_angle_rad[i], held.arm_rate_rad_s[i]
        return dataclasses.replace(r, arm_angle_rad=angle, arm_rate_rad_s=rate)
