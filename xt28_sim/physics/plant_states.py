"""The plant's record of its physics steps: one row of floats per step, its columns named here.

The compiled per-step kernels write a step's row as they compute it (the state pybullet gave
before the step, world axes, SI, and what the tyres and cylinders did); `sensors` turns rows
into readings and ground truth, a block at a time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

BASE_POSITION = slice(0, 3)
"""Centre of mass of the sprung body."""
BASE_QUATERNION = slice(3, 7)
"""Principal axes of the sprung body, [x, y, z, w]; `SensorModel` gives the chassis'."""
BASE_VELOCITY = slice(7, 10)
BASE_ANGULAR_VELOCITY = slice(10, 13)
ARM_ANGLE = slice(13, 19)
ARM_RATE = slice(19, 25)
WHEEL_SPEED = slice(25, 31)
"""Hub speed relative to the arm, as the motor's encoder sees it."""
CYLINDER_FORCE = slice(31, 37)
"""Applied cylinder force, push > 0 (NaN: no cylinders)."""
NORMAL_LOAD = slice(37, 43)
"""Tyre normal load: the ground-truth wheel load of the metrics."""
COMMAND = slice(43, 49)
"""The controller's command held during the step (NaN: none)."""
WIDTH = 49


@dataclass(frozen=True)
class PlantStates:
    """Consecutive steps' rows (n, WIDTH), oldest first, with a named view of each column."""

    rows: np.ndarray

    def __len__(self) -> int:
        return self.rows.shape[0]

    def then(self, later: PlantStates) -> PlantStates:
        """These steps followed by `later`'s."""
        return PlantStates(np.concatenate([self.rows, later.rows]))

    def tail(self, n: int = 1) -> PlantStates:
        return PlantStates(self.rows[-n:].copy())

    base_position_m = property(lambda self: self.rows[:, BASE_POSITION])
    base_inertial_quaternion = property(lambda self: self.rows[:, BASE_QUATERNION])
    base_velocity_m_s = property(lambda self: self.rows[:, BASE_VELOCITY])
    base_angular_velocity_rad_s = property(lambda self: self.rows[:, BASE_ANGULAR_VELOCITY])
    arm_q_rad = property(lambda self: self.rows[:, ARM_ANGLE])
    arm_rate_rad_s = property(lambda self: self.rows[:, ARM_RATE])
    wheel_speed_rad_s = property(lambda self: self.rows[:, WHEEL_SPEED])
    cylinder_force_n = property(lambda self: self.rows[:, CYLINDER_FORCE])
    normal_load_n = property(lambda self: self.rows[:, NORMAL_LOAD])
    command = property(lambda self: self.rows[:, COMMAND])


class StateLog:
    """The rows being written, step by step, until the run loop takes them as a block."""

    KEEP = 2
    """Rows kept after a take for `latest`: the IMUs' acceleration needs the step before."""

    def __init__(self, capacity: int = 256) -> None:
        self.rows = np.full((capacity, WIDTH), np.nan)
        self.n = 0
        """Rows written since the last `take`: the next step writes row n."""
        self._taken = np.empty((0, WIDTH))  # the last rows taken, for `latest`

    def next_rows(self, n: int) -> tuple[np.ndarray, int]:
        """The buffer and the first of the n rows the next n steps write (growing the log when
        it is short of them)."""
        while self.n + n > self.rows.shape[0]:
            self.rows = np.concatenate([self.rows, np.full_like(self.rows, np.nan)])
        self.n += n
        return self.rows, self.n - n

    def take(self) -> PlantStates:
        """The rows written since the last call (they are then forgotten)."""
        taken = PlantStates(self.rows[: self.n].copy())
        self._taken = np.concatenate([self._taken, taken.rows])[-self.KEEP :]
        self.n = 0
        return taken

    def latest(self, n: int) -> PlantStates | None:
        """The last n steps' rows, across takes (fewer at the run's start; None before the
        first step); n at most KEEP."""
        recent = self.rows[max(0, self.n - n) : self.n]
        if recent.shape[0] < n:
            recent = np.concatenate([self._taken, recent])[-n:]
        return PlantStates(recent.copy()) if recent.shape[0] else None
