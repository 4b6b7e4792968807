"""The XT28's sensors computed from the plant's state (`xt28_sim.model.signals` says what they are).

The IMU's acceleration is the change of the sensor point's velocity over the physics step, which
is exact for pybullet's semi-implicit Euler integrator.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from xt28_sim.model import quaternion
from xt28_sim.model.geometry import G_M_S2
from xt28_sim.model.params import SensorParams
from xt28_sim.model.signals import GroundTruthBlock, ImuBlock, SensorBlock
from xt28_sim.physics.plant_states import PlantStates

GRAVITY = np.array([0.0, 0.0, -G_M_S2])


class SensorModel:
    """Turns consecutive plant states into sensor readings and ground truth, vectorised."""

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
        self._offsets = (
            np.array([params.seat_position_m, params.chassis_imu_position_m]) - com
        )  # seat, chassis IMU from the sprung centre of mass
        self._origin = -com
        self._principal_inverse = quaternion.conjugate(
            Rotation.from_matrix(inertial_rotation).as_quat()
        )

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
        quat = quaternion.multiply(block.base_inertial_quaternion, self._principal_inverse)
        matrix = quaternion.to_matrix(quat)  # chassis in world
        velocity = block.base_velocity_m_s
        angular = block.base_angular_velocity_rad_s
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
            arm_angle_rad=states.arm_q_rad,
            arm_rate_rad_s=states.arm_rate_rad_s,
            cylinder_force_n=states.cylinder_force_n,
            wheel_speed_rad_s=states.wheel_speed_rad_s,
        )
        if not truth:
            return sensors, None
        position = states.base_position_m
        return sensors, GroundTruthBlock(
            wheel_load_n=states.normal_load_n,
            chassis_position_m=position + body @ self._origin,
            chassis_rpy_rad=quaternion.roll_pitch_yaw(body),
            chassis_velocity_m_s=velocity[skip:],
        )
