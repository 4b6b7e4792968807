"""Corner states from the machine's own sensors: the chassis IMU and the arm angle sensors.

Per corner i (fl, fr, ml, mr, rl, rr) it estimates the vertical velocity and a drift-free
vertical displacement of the body (at the arm pivot) and of the wheel centre, in the world frame:

- The chassis IMU's specific force, rotated to the world by its orientation, plus gravity, is the
  IMU point's vertical acceleration. Two leaky integrators (each a first-order high-pass with
  corner `highpass_hz` in series with an integrator) turn it into a velocity and a displacement
  without drift; their phase lead is small above a few times the corner (0.1 Hz by default,
  against body modes near 1 Hz).
- Rotation is measured, not integrated: the pivot's offset from the IMU, rotated by the measured
  orientation and crossed with the measured angular rate, adds each corner's share of pitch and
  roll to the IMU point's motion, exactly.
- The wheel centre moves with its pivot, with the chassis's rotation and with its arm: the arm
  kinematics (angle and rate sensors) give its offset from the pivot and that offset's rate.

Inputs it cannot use (NaN, inf, wrong sizes) raise; the controller turns that into a safe command.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from xt28_metrics.errors import InputError
from xt28_sim import quaternion
from xt28_sim.geometry import G_M_S2, Geometry
from xt28_sim.sensors import SensorReadings


@dataclass(frozen=True)
class CornerStates:
    """Vertical motion of each corner, world frame (arrays of 6)."""

    body_velocity_m_s: np.ndarray
    body_displacement_m: np.ndarray
    wheel_velocity_m_s: np.ndarray
    wheel_displacement_m: np.ndarray
    pitch_rad: float
    roll_rad: float
    pitch_rate_rad_s: float
    roll_rate_rad_s: float
    ride_height_m: float
    """Mean rise of the body over the wheels from the static arm angles (from the arm sensors)."""
    ride_height_rate_m_s: float
    lever_m: np.ndarray
    """dL/dq of each cylinder at its measured angle."""
    wheel_offset_x_m: np.ndarray
    """Wheel centre x from its pivot at the measured angle (negative: the arms trail)."""


class CornerEstimator:
    def __init__(self, geometry: Geometry, static_arm_q_rad: np.ndarray, dt_s: float,
                 highpass_hz: float) -> None:  # fmt: skip
        p = geometry.params
        self.geometry = geometry
        self.dt = dt_s
        self.static_q = np.asarray(static_arm_q_rad, dtype=float)
        imu = np.array(p.sensors.chassis_imu_position_m)
        pivots = np.column_stack([geometry.pivot_x_m, geometry.corner_y_m,
                                  np.full(6, p.geometry.pivot_height_m)])  # fmt: skip
        self.pivot_from_imu = pivots - imu  # chassis axes
        _, self.static_wheel_z = geometry.wheel_offset(self.static_q)
        self.leak = 2.0 * math.pi * highpass_hz
        self.velocity = 0.0
        self.displacement = 0.0

    def update(self, r: SensorReadings) -> CornerStates:
        q, q_rate = _six(r.arm_angle_rad, "arm angles"), _six(r.arm_rate_rad_s, "arm rates")
        f = _vector(r.chassis_specific_force_m_s2, 3, "chassis specific force")
        w = _vector(r.chassis_angular_rate_rad_s, 3, "chassis angular rate")
        quat = _vector(r.chassis_orientation_xyzw, 4, "chassis orientation")
        matrix = quaternion.to_matrix(quat / np.linalg.norm(quat))
        vertical_acceleration = (matrix @ f)[2] - G_M_S2
        # Leaky (high-passed) integration of the IMU point's vertical motion.
        self.velocity += (vertical_acceleration - self.leak * self.velocity) * self.dt
        self.displacement += (self.velocity - self.leak * self.displacement) * self.dt
        omega = matrix @ w
        pivot = self.pivot_from_imu @ matrix.T  # world offsets IMU -> pivots
        body_v = self.velocity + quaternion.cross(omega, pivot)[:, 2]
        body_z = self.displacement + pivot[:, 2] - self.pivot_from_imu[:, 2]
        wx, wz = self.geometry.wheel_offset(q)
        arm = np.column_stack([wx, np.zeros(6), wz]) @ matrix.T  # pivot -> wheel, world
        # d(wheel offset)/dq: the offset turned by a quarter about +y.
        arm_rate = np.column_stack([wz, np.zeros(6), -wx]) * q_rate[:, None] @ matrix.T
        wheel_v = body_v + quaternion.cross(omega, arm)[:, 2] + arm_rate[:, 2]
        wheel_z = body_z + arm[:, 2] - self.static_wheel_z
        _, lever = self.geometry.cylinder(q)
        roll, pitch, _ = quaternion.roll_pitch_yaw(matrix)
        rise = -(wz - self.static_wheel_z)
        return CornerStates(
            body_velocity_m_s=body_v,
            body_displacement_m=body_z,
            wheel_velocity_m_s=wheel_v,
            wheel_displacement_m=wheel_z,
            pitch_rad=float(pitch),
            roll_rad=float(roll),
            pitch_rate_rad_s=float(omega[1]),
            roll_rate_rad_s=float(omega[0]),
            ride_height_m=float(rise.mean()),
            ride_height_rate_m_s=float(np.mean(wx * q_rate)),
            lever_m=lever,
            wheel_offset_x_m=wx,
        )


def _vector(value, size: int, name: str) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.shape != (size,):
        raise InputError(f"{name}: expected {size} values, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InputError(f"{name}: contains NaN or infinite values")
    return a


def _six(value, name: str) -> np.ndarray:
    return _vector(value, 6, name)
