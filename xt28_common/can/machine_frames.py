"""The machine's sensors and commands as frames of its bus (xt28.dbc), both ways: what the topics
carry (arms/joint_states, chassis/imu, cylinders/joint_states, the command topics) packed into a
control step's frames with their counters, and the frames of a step put back together
(`FrameSet`) into the values the topics carry.

The messages follow the database's names: ARM_<CORNER> per arm sensor, IMU_ACCEL, IMU_GYRO,
IMU_ATTITUDE (roll, pitch, yaw: the orientation's quaternion goes over the bus as its ZYX
angles), CYL_PRESSURE_<AXLE>, DAMPER_CMD_<AXLE> and FORCE_CMD_<AXLE>, a pair of corners each.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from xt28_common.can.codec import COUNTER_MODULO, Codec, Frame
from xt28_common.errors import InputError

IMU_MESSAGES = {"IMU_ACCEL": ("ax", "ay", "az"), "IMU_GYRO": ("wx", "wy", "wz"),
                "IMU_ATTITUDE": ("roll", "pitch", "yaw")}  # fmt: skip
COMMAND_PREFIX = {"damping": "DAMPER_CMD_", "force": "FORCE_CMD_"}
"""The command messages of each commanded quantity, by name prefix."""
KIND_QUANTITY = {"semi_active": "damping", "active": "force"}
"""The quantity each commanded suspension kind's commands carry over the bus."""
PA_PER_MPA = 1e6


def rpy_from_quaternion(xyzw: Sequence[float]) -> tuple[float, float, float]:
    """Roll, pitch, yaw (ZYX, rad) of a unit quaternion [x, y, z, w]."""
    x, y, z, w = xyzw
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def quaternion_from_rpy(roll: float, pitch: float, yaw: float) -> tuple[float, ...]:
    """The unit quaternion [x, y, z, w] of ZYX angles (rad)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)  # fmt: skip


@dataclass(frozen=True)
class SensorStep:
    """One control step's sensors as the topics carry them, in the machine's corner order."""

    arm_angle_rad: np.ndarray
    arm_rate_rad_s: np.ndarray
    specific_force_m_s2: np.ndarray
    angular_rate_rad_s: np.ndarray
    orientation_xyzw: np.ndarray


class MachineFrames:
    """The frames of a machine with these corners (names as the topics give them, fl ... rr),
    each message's alive counter kept."""

    def __init__(self, corners: Sequence[str], codec: Codec | None = None) -> None:
        self.codec = codec or Codec()
        self.corners = tuple(corners)
        names = {m.name for m in self.codec.db.messages}
        self.arm_messages = tuple(f"ARM_{c.upper()}" for c in self.corners)
        self.axles = {m.name.removeprefix("CYL_PRESSURE_"): self._pair(m)
                      for m in self.codec.db.messages
                      if m.name.startswith("CYL_PRESSURE_")}  # fmt: skip
        missing = {*self.arm_messages, *IMU_MESSAGES} - names
        if missing or sorted(c for pair in self.axles.values() for c in pair) != sorted(corners):
            raise InputError(f"the bus database does not fit the corners {list(corners)} "
                             f"(missing {sorted(missing)}; axles {self.axles})")  # fmt: skip
        self.sensor_messages = (*self.arm_messages, *IMU_MESSAGES)
        self.pressure_messages = tuple(f"CYL_PRESSURE_{a}" for a in self.axles)
        self._counters: dict[str, int] = {}

    @staticmethod
    def _pair(message) -> tuple[str, ...]:
        return tuple(s.name.removeprefix("net_pressure_") for s in message.signals
                     if s.name.startswith("net_pressure_"))  # fmt: skip

    def command_messages(self, quantity: str) -> tuple[str, ...]:
        """The messages that carry `quantity` (damping or force), an axle each."""
        return tuple(COMMAND_PREFIX[quantity] + axle for axle in self.axles)

    def _encode(self, name: str, values: dict[str, float]) -> tuple[int, bytes]:
        counter = self._counters.get(name, -1) + 1
        self._counters[name] = counter % COUNTER_MODULO
        return self.codec.encode(name, values, counter)

    def sensor_frames(self, step: SensorStep) -> list[tuple[int, bytes]]:
        """A control step's sensor frames: each arm sensor, then the IMU's three (their
        counters step together: `FrameSet` puts a step together by them)."""
        frames = [
            self._encode(name, {"angle": q, "rate": r})
            for name, q, r in zip(
                self.arm_messages, step.arm_angle_rad, step.arm_rate_rad_s, strict=True
            )
        ]
        imu = (step.specific_force_m_s2, step.angular_rate_rad_s,
               rpy_from_quaternion(step.orientation_xyzw))  # fmt: skip
        for (name, signals), values in zip(IMU_MESSAGES.items(), imu, strict=True):
            frames.append(self._encode(name, dict(zip(signals, values, strict=True))))
        return frames

    def pressure_frames(self, force_n: Sequence[float], piston_area_m2: float) -> list:
        """The cylinders' net pressures (force over piston area), an axle a frame."""
        by_corner = dict(zip(self.corners, force_n, strict=True))
        return [self._encode(f"CYL_PRESSURE_{axle}",
                             {f"net_pressure_{c}": by_corner[c] / piston_area_m2 / PA_PER_MPA
                              for c in pair}) for axle, pair in self.axles.items()]  # fmt: skip

    def command_frames(self, quantity: str, values: Sequence[float]) -> list[tuple[int, bytes]]:
        """A command (`values` in corner order, N s/m or N), an axle a frame."""
        by_corner = dict(zip(self.corners, values, strict=True))
        return [self._encode(COMMAND_PREFIX[quantity] + axle,
                             {f"{quantity}_{c}": by_corner[c] for c in pair})
                for axle, pair in self.axles.items()]  # fmt: skip

    def sensor_step(self, frames: dict[str, Frame]) -> SensorStep:
        """A control step's readings from its sensor frames (`FrameSet` of `sensor_messages`)."""
        arms = [frames[name].values for name in self.arm_messages]
        imu = [[frames[name].values[s] for s in signals] for name, signals in
               IMU_MESSAGES.items()]  # fmt: skip
        return SensorStep(np.array([a["angle"] for a in arms]), np.array([a["rate"] for a in arms]),
                          np.array(imu[0]), np.array(imu[1]),
                          np.array(quaternion_from_rpy(*imu[2])))  # fmt: skip

    def forces(self, frames: dict[str, Frame], piston_area_m2: float) -> np.ndarray:
        """The cylinders' forces (N, corner order) from their pressure frames."""
        by_corner = {c: frames[f"CYL_PRESSURE_{axle}"].values[f"net_pressure_{c}"]
                     for axle, pair in self.axles.items() for c in pair}  # fmt: skip
        return np.array([by_corner[c] * PA_PER_MPA * piston_area_m2 for c in self.corners])

    def command(self, quantity: str, frames: dict[str, Frame]) -> np.ndarray:
        """A command's values (corner order) from its frames (`FrameSet` of its messages)."""
        by_corner = {c: frames[COMMAND_PREFIX[quantity] + axle].values[f"{quantity}_{c}"]
                     for axle, pair in self.axles.items() for c in pair}  # fmt: skip
        return np.array([by_corner[c] for c in self.corners])


class FrameSet:
    """The frames of one step of a group of messages, put together as they arrive: complete
    when each has come once with the same alive counter (a sender steps every message's counter
    once a step, so a step's frames share it). A frame of another counter, or one that comes
    again, starts a new set: the old one is `dropped` (a frame of it was lost)."""

    def __init__(self, names: Sequence[str]) -> None:
        self.names = frozenset(names)
        self.dropped = 0
        self._frames: dict[str, Frame] = {}

    def add(self, frame: Frame) -> dict[str, Frame] | None:
        """The complete set this frame closes, if it does (frames of other groups: None)."""
        if frame.name not in self.names:
            return None
        if self._frames and (
            frame.name in self._frames or frame.counter != next(iter(self._frames.values())).counter
        ):
            self.dropped += 1
            self._frames = {}
        self._frames[frame.name] = frame
        if len(self._frames) < len(self.names):
            return None
        done, self._frames = self._frames, {}
        return done
