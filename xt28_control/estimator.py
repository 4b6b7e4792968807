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
from xt28_sim.model import quaternion
from xt28_sim.model.geometry import G_M_S2, Geometry
from xt28_sim.model.signals import SensorReadings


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
        values = _checked(r)
        q, q_rate, f, w, quat = values[:6], values[6:12], values[12:15], values[15:18], values[18:]
        m = quaternion.to_matrix(quat / math.sqrt(quat @ quat))
        vertical_acceleration = m[2] @ f - G_M_S2
        # Leaky (high-passed) integration of the IMU point's vertical motion.
        self.velocity += (vertical_acceleration - self.leak * self.velocity) * self.dt
        self.displacement += (self.velocity - self.leak * self.displacement) * self.dt
        wx_, wy_, _ = m @ w  # angular velocity, world
        pivot = self.pivot_from_imu @ m.T  # world offsets IMU -> pivots
        # Only vertical components are needed: (omega x r)_z = omega_x r_y - omega_y r_x.
        body_v = self.velocity + wx_ * pivot[:, 1] - wy_ * pivot[:, 0]
        body_z = self.displacement + pivot[:, 2] - self.pivot_from_imu[:, 2]
        ax, az = self.geometry.wheel_offset(q)  # pivot -> wheel centre, chassis x and z
        arm_x, arm_y, arm_z = (
            m[0, 0] * ax + m[0, 2] * az,
            m[1, 0] * ax + m[1, 2] * az,
            (m[2, 0] * ax + m[2, 2] * az),
        )
        # d(wheel offset)/dq is the offset turned a quarter about +y: (az, -ax).
        arm_rate_z = (m[2, 0] * az - m[2, 2] * ax) * q_rate
        wheel_v = body_v + wx_ * arm_y - wy_ * arm_x + arm_rate_z
        wheel_z = body_z + arm_z - self.static_wheel_z
        _, lever = self.geometry.cylinder_tabled(q)
        rise = self.static_wheel_z - az
        return CornerStates(
            body_velocity_m_s=body_v,
            body_displacement_m=body_z,
            wheel_velocity_m_s=wheel_v,
            wheel_displacement_m=wheel_z,
            pitch_rad=-math.asin(max(-1.0, min(1.0, m[2, 0]))),
            roll_rad=math.atan2(m[2, 1], m[2, 2]),
            pitch_rate_rad_s=float(wy_),
            roll_rate_rad_s=float(wx_),
            ride_height_m=float(rise.sum()) / 6.0,
            ride_height_rate_m_s=float((ax * q_rate).sum()) / 6.0,
            lever_m=lever,
            wheel_offset_x_m=ax,
        )


def _checked(r: SensorReadings) -> np.ndarray:
    """The readings the estimator uses, in one array; wrong sizes or non-finite values raise."""
    parts = (("arm angles", r.arm_angle_rad, 6), ("arm rates", r.arm_rate_rad_s, 6),
             ("chassis specific force", r.chassis_specific_force_m_s2, 3),
             ("chassis angular rate", r.chassis_angular_rate_rad_s, 3),
             ("chassis orientation", r.chassis_orientation_xyzw, 4))  # fmt: skip
    for name, value, size in parts:
        if np.shape(value) != (size,):
            raise InputError(f"{name}: expected {size} values, got shape {np.shape(value)}")
    values = np.concatenate([np.asarray(v, dtype=float) for _, v, _ in parts])
    if not np.isfinite(values).all():
        raise InputError("sensor readings contain NaN or infinite values")
    return values
