"""What the XT28's sensors would show, computed from the plant's state; ground truth kept apart.

Sensors (what a controller may read), all sampled every physics step:
- seat and chassis IMUs (REP 145, in the chassis frame, x forward, y left, z up): specific force
  (acceleration minus gravity, so +9.81 m/s² on z at rest), angular rate, orientation in the
  world frame (x along the track, z up) as a quaternion [x, y, z, w];
- arm angles q (0 at the nominal static angle, positive raises the wheel) and their rates;
- cylinder forces, as the pressures would give them;
- wheel speeds (hub relative to arm).

Ground truth (for metrics and plots only): tyre normal loads, chassis position, roll-pitch-yaw
and velocity.

The IMU's acceleration is the change of the sensor point's velocity over the physics step, which
is exact for pybullet's semi-implicit Euler integrator.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial.transform import Rotation

from xt28_sim import quaternion
from xt28_sim.geometry import G_M_S2

if TYPE_CHECKING:  # the plant (and pybullet) only for type hints: controllers on the machine
    from xt28_sim.plant import PlantState, XT28Plant  # do not load the simulator

GRAVITY = np.array([0.0, 0.0, -G_M_S2])


@dataclass(frozen=True)
class ImuBlock:
    specific_force_m_s2: np.ndarray
    """(n, 3), sensor (chassis) axes."""
    angular_rate_rad_s: np.ndarray
    """(n, 3), sensor (chassis) axes."""
    orientation_xyzw: np.ndarray
    """(n, 4), chassis in world."""


@dataclass(frozen=True)
class SensorBlock:
    """Sensor readings of consecutive physics steps: everything a controller may use."""

    t_s: np.ndarray
    seat_imu: ImuBlock
    chassis_imu: ImuBlock
    arm_angle_rad: np.ndarray
    arm_rate_rad_s: np.ndarray
    cylinder_force_n: np.ndarray
    wheel_speed_rad_s: np.ndarray

    def latest(self) -> SensorReadings:
        """The last sample, as a controller receives it."""
        return self.row(-1)

    def row(self, j: int) -> SensorReadings:
        """Sample `j` of the block, as a controller would receive it."""
        return SensorReadings(
            t_s=float(self.t_s[j]),
            seat_specific_force_m_s2=self.seat_imu.specific_force_m_s2[j],
            seat_angular_rate_rad_s=self.seat_imu.angular_rate_rad_s[j],
            seat_orientation_xyzw=self.seat_imu.orientation_xyzw[j],
            chassis_specific_force_m_s2=self.chassis_imu.specific_force_m_s2[j],
            chassis_angular_rate_rad_s=self.chassis_imu.angular_rate_rad_s[j],
            chassis_orientation_xyzw=self.chassis_imu.orientation_xyzw[j],
            arm_angle_rad=self.arm_angle_rad[j],
            arm_rate_rad_s=self.arm_rate_rad_s[j],
            cylinder_force_n=self.cylinder_force_n[j],
            wheel_speed_rad_s=self.wheel_speed_rad_s[j],
        )


@dataclass(frozen=True)
class SensorReadings:
    """One sample of every sensor; the controller seam's input (arrays of 3, 4 or 6)."""

    t_s: float
    seat_specific_force_m_s2: np.ndarray
    seat_angular_rate_rad_s: np.ndarray
    seat_orientation_xyzw: np.ndarray
    chassis_specific_force_m_s2: np.ndarray
    chassis_angular_rate_rad_s: np.ndarray
    chassis_orientation_xyzw: np.ndarray
    arm_angle_rad: np.ndarray
    arm_rate_rad_s: np.ndarray
    cylinder_force_n: np.ndarray
    wheel_speed_rad_s: np.ndarray


@dataclass(frozen=True)
class GroundTruthBlock:
    """Simulator truth of the same steps: never for controllers."""

    wheel_load_n: np.ndarray
    chassis_position_m: np.ndarray
    """Machine-frame origin (on the ground under the middle axle at static ride height)."""
    chassis_rpy_rad: np.ndarray
    chassis_velocity_m_s: np.ndarray


class SensorModel:
    """Turns consecutive plant states into sensor readings and ground truth, vectorised."""

    def __init__(self, plant: XT28Plant) -> None:
        self.dt = plant.dt
        com = plant.geometry.sprung.com_m
        self._offsets = (
            np.array(  # seat, chassis IMU from the sprung centre of mass
                [plant.params.sensors.seat_position_m, plant.params.sensors.chassis_imu_position_m]
            )
            - com
        )
        self._origin = -com
        self._principal_inverse = quaternion.conjugate(
            Rotation.from_matrix(plant.inertial_rotation).as_quat()
        )

    def process(
        self,
        states: list[PlantState],
        first_step: int,
        before: PlantState | None = None,
        truth: bool = True,
    ) -> tuple[SensorBlock, GroundTruthBlock | None]:
        """Readings of consecutive states, the first being physics step `first_step`.

        `before` is the state preceding the first (for the IMUs' first acceleration); without
        it the first acceleration is zero. With truth=False only the sensors are computed.
        """
        block = states if before is None else [before, *states]
        skip = 0 if before is None else 1
        quat = quaternion.multiply(
            np.array([s.base_inertial_quaternion for s in block]), self._principal_inverse
        )  # chassis in world
        matrix = quaternion.to_matrix(quat)
        velocity = np.array([s.base_velocity_m_s for s in block])
        angular = np.array([s.base_angular_velocity_rad_s for s in block])
        # Both IMUs at once: velocity of each sensor point, its change over a step, in body axes.
        levers = np.einsum("nij,kj->nki", matrix, self._offsets)
        points = velocity[:, None, :] + quaternion.cross(angular[:, None, :], levers)
        acceleration = np.diff(points, axis=0, prepend=points[:1]) / self.dt
        body = matrix[skip:]
        specific = np.einsum("nji,nkj->nki", body, acceleration[skip:] - GRAVITY)
        rate = np.einsum("nji,nj->ni", body, angular[skip:])  # one rigid chassis: one rate
        quat = quat[skip:]
        sensors = SensorBlock(
            t_s=(first_step + np.arange(len(states))) * self.dt,
            seat_imu=ImuBlock(specific[:, 0], rate, quat),
            chassis_imu=ImuBlock(specific[:, 1], rate, quat),
            arm_angle_rad=np.array([s.arm_q_rad for s in states]),
            arm_rate_rad_s=np.array([s.arm_rate_rad_s for s in states]),
            cylinder_force_n=np.array([s.cylinder_force_n for s in states]),
            wheel_speed_rad_s=np.array([s.wheel_speed_rad_s for s in states]),
        )
        if not truth:
            return sensors, None
        position = np.array([s.base_position_m for s in states])
        return sensors, GroundTruthBlock(
            wheel_load_n=np.array([s.tire.normal_n for s in states]),
            chassis_position_m=position + body @ self._origin,
            chassis_rpy_rad=quaternion.roll_pitch_yaw(body),
            chassis_velocity_m_s=velocity[skip:],
        )
