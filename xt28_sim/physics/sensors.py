"""The XT28's sensors computed from the plant's state (`xt28_sim.model.signals` says what they are).

The IMU's acceleration is the change of the sensor point's velocity over the physics step, which
is exact for pybullet's semi-implicit Euler integrator. One compiled kernel computes the IMUs of
any run of rows: a whole block for publishing and the metrics, the latest row for a controller
in the loop, so both see the same values to the bit.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.spatial.transform import Rotation

from xt28_sim.model import quaternion, signals
from xt28_sim.model.compiled import compiled
from xt28_sim.model.geometry import G_M_S2
from xt28_sim.model.params import SensorParams
from xt28_sim.model.signals import GroundTruthBlock, ImuBlock, SensorBlock, SensorReadings
from xt28_sim.physics import plant_states as columns
from xt28_sim.physics.plant_states import PlantStates

_QUAT, _VELOCITY = columns.BASE_QUATERNION.start, columns.BASE_VELOCITY.start
_ANGULAR = columns.BASE_ANGULAR_VELOCITY.start
SEAT, CHASSIS = 0, 1
"""The IMUs, in the order of `imu_rows`' sensors."""


@compiled
def imu_rows(quat, velocity, angular, skip, principal_inverse, offsets, dt, specific, rate,
             chassis_quat, matrix):  # fmt: skip
    """IMUs of rows[skip:] (the row before them, if skip is 1, gives the first acceleration;
    without it that is zero): specific force (m, k, 3) of each sensor k at `offsets` from the
    centre of mass, the angular rate (m, 3), both in chassis axes, the chassis' quaternion and
    rotation (m, 3, 3) in the world. quat, velocity, angular: the rows' base state."""
    n, sensors = quat.shape[0], offsets.shape[0]
    points = np.empty((2, sensors, 3))
    orientation = np.empty(4)
    for j in range(n):
        quaternion.product(quat[j], principal_inverse, orientation)
        m = quaternion.rotation(orientation)
        now = j % 2
        wx, wy, wz = angular[j, 0], angular[j, 1], angular[j, 2]
        for k in range(sensors):
            ox, oy, oz = offsets[k, 0], offsets[k, 1], offsets[k, 2]
            lx = m[0, 0] * ox + m[0, 1] * oy + m[0, 2] * oz
            ly = m[1, 0] * ox + m[1, 1] * oy + m[1, 2] * oz
            lz = m[2, 0] * ox + m[2, 1] * oy + m[2, 2] * oz
            points[now, k, 0] = velocity[j, 0] + (wy * lz - wz * ly)
            points[now, k, 1] = velocity[j, 1] + (wz * lx - wx * lz)
            points[now, k, 2] = velocity[j, 2] + (wx * ly - wy * lx)
        if j < skip:
            continue
        out = j - skip
        chassis_quat[out] = orientation
        matrix[out] = m
        for i in range(3):
            rate[out, i] = m[0, i] * wx + m[1, i] * wy + m[2, i] * wz
        for k in range(sensors):
            ax = ay = az = 0.0
            if j > 0:
                ax = (points[now, k, 0] - points[1 - now, k, 0]) / dt
                ay = (points[now, k, 1] - points[1 - now, k, 1]) / dt
                az = (points[now, k, 2] - points[1 - now, k, 2]) / dt
            az += G_M_S2  # specific force: the acceleration less gravity's (0, 0, -g)
            for i in range(3):
                specific[out, k, i] = m[0, i] * ax + m[1, i] * ay + m[2, i] * az


class ImuData(NamedTuple):
    """The IMUs for compiled code: the inverse of the principal axes' rotation from chassis
    axes, the sensors' offsets from the centre of mass (SEAT, CHASSIS), the step (s)."""

    principal_inverse: np.ndarray
    offsets: np.ndarray
    dt_s: float


@compiled
def controller_values(imu, rows, values):
    """What a controller reads at the last of `rows` (one or two consecutive rows: the one
    before gives the IMU's acceleration), into values (`signals.machine_readings_layout`)."""
    specific, rate = np.empty((1, 2, 3)), np.empty((1, 3))
    quat, matrix = np.empty((1, 4)), np.empty((1, 3, 3))
    imu_rows(rows[:, _QUAT : _QUAT + 4], rows[:, _VELOCITY : _VELOCITY + 3],
             rows[:, _ANGULAR : _ANGULAR + 3], rows.shape[0] - 1, imu.principal_inverse,
             imu.offsets, imu.dt_s, specific, rate, quat, matrix)  # fmt: skip
    last = rows[rows.shape[0] - 1]
    n = signals.reading_corners(values.shape[0])
    angles = columns.corner_column(columns.ARM_ANGLE, n)
    rates = columns.corner_column(columns.ARM_RATE, n)
    signals.corner_readings(values, signals.ARM_ANGLES, n)[:] = last[angles : angles + n]
    signals.corner_readings(values, signals.ARM_RATES, n)[:] = last[rates : rates + n]
    values[signals.SPECIFIC_FORCE] = specific[0, CHASSIS]
    values[signals.ANGULAR_RATE] = rate[0]
    values[signals.ORIENTATION] = quat[0]


class SensorModel:
    """Turns consecutive plant states into sensor readings and ground truth."""

    def __init__(
        self,
        params: SensorParams,
        sprung_com_m: np.ndarray,
        inertial_rotation: np.ndarray,
        dt_s: float,
    ) -> None:
        """Sensors at `params`' positions (chassis axes) on a body whose centre of mass is at
        sprung_com_m and whose state comes in its principal axes (`inertial_rotation`: their
        columns in chassis axes), sampled every physics step dt_s."""
        self.dt = dt_s
        com = np.asarray(sprung_com_m)
        self._offsets = np.ascontiguousarray(
            np.array([params.seat_position_m, params.chassis_imu_position_m]) - com
        )  # seat, chassis IMU from the sprung centre of mass
        self._origin = -com
        self._principal_inverse = quaternion.conjugate(
            Rotation.from_matrix(inertial_rotation).as_quat()
        )
        self.data = ImuData(self._principal_inverse, self._offsets, float(dt_s))

    def _imus(self, block: PlantStates, skip: int):
        m = len(block) - skip
        specific, rate = np.empty((m, 2, 3)), np.empty((m, 3))
        chassis_quat, matrix = np.empty((m, 4)), np.empty((m, 3, 3))
        imu_rows(block.base_inertial_quaternion, block.base_velocity_m_s,
                 block.base_angular_velocity_rad_s, skip, self._principal_inverse, self._offsets,
                 self.dt, specific, rate, chassis_quat, matrix)  # fmt: skip
        return specific, rate, chassis_quat, matrix

    def process(
        self,
        states: PlantStates,
        first_step: int,
        before: PlantStates | None = None,
        truth: bool = True,
    ) -> tuple[SensorBlock, GroundTruthBlock | None]:
        """Readings of consecutive states, the first being physics step `first_step`.

        `before` ends with the state preceding the first (for the IMUs' first acceleration); without
        it the first acceleration is zero. With truth=False only the sensors are computed.
        """
        block = states if before is None else before.tail().then(states)
        skip = 0 if before is None else 1
        specific, rate, quat, matrix = self._imus(block, skip)
        sensors = SensorBlock(
            t_s=(first_step + np.arange(len(states))) * self.dt,
            seat_imu=ImuBlock(specific[:, SEAT], rate, quat),
            chassis_imu=ImuBlock(specific[:, CHASSIS], rate, quat),
            arm_angle_rad=states.arm_q_rad,
            arm_rate_rad_s=states.arm_rate_rad_s,
            cylinder_force_n=states.cylinder_force_n,
            wheel_speed_rad_s=states.wheel_speed_rad_s,
            wheel_angle_rad=states.wheel_angle_rad,
        )
        if not truth:
            return sensors, None
        position = states.base_position_m
        lever = matrix @ self._origin  # centre of mass -> machine-frame origin, world axes
        velocity = states.base_velocity_m_s + np.cross(states.base_angular_velocity_rad_s, lever)
        return sensors, GroundTruthBlock(
            wheel_load_n=states.normal_load_n,
            chassis_position_m=position + lever,
            chassis_rpy_rad=quaternion.roll_pitch_yaw(matrix),
            chassis_velocity_m_s=states.base_velocity_m_s,
            chassis_orientation_xyzw=quat,
            base_link_velocity_m_s=np.einsum("nji,nj->ni", matrix, velocity),
            base_link_angular_velocity_rad_s=rate,
        )

    def latest(self, recent: PlantStates, step: int) -> SensorReadings:
        """What the sensors show at physics step `step`, the last of `recent` (one or two rows:
        the one before gives the IMUs' acceleration), as `process` gives it for that step."""
        skip = len(recent) - 1
        specific, rate, quat, _ = self._imus(recent, skip)
        states = PlantStates(recent.rows[-1:])
        return SensorReadings(
            t_s=step * self.dt,
            seat_specific_force_m_s2=specific[0, SEAT],
            seat_angular_rate_rad_s=rate[0],
            seat_orientation_xyzw=quat[0],
            chassis_specific_force_m_s2=specific[0, CHASSIS],
            chassis_angular_rate_rad_s=rate[0],
            chassis_orientation_xyzw=quat[0],
            arm_angle_rad=states.arm_q_rad[0],
            arm_rate_rad_s=states.arm_rate_rad_s[0],
            cylinder_force_n=states.cylinder_force_n[0],
            wheel_speed_rad_s=states.wheel_speed_rad_s[0],
        )
