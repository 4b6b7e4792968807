"""Unit quaternions [x, y, z, w] (pybullet's and REP 145's order): compiled per-sample kernels
for the sensors, the plant and the controllers, and vectorised helpers for whole blocks."""

from __future__ import annotations

import numpy as np

from xt28_sim.model.compiled import compiled


@compiled
def rotation(q):
    """Rotation matrix (3, 3) of a unit quaternion."""
    x, y, z, w = q[0], q[1], q[2], q[3]
    return np.array(
        [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
            [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
            [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)],
        ]
    )


@compiled
def product(a, b, out):
    """Hamilton product a * b (the rotation b, then a) into out (4)."""
    ax, ay, az, aw = a[0], a[1], a[2], a[3]
    bx, by, bz, bw = b[0], b[1], b[2], b[3]
    out[0] = aw * bx + ax * bw + ay * bz - az * by
    out[1] = aw * by - ax * bz + ay * bw + az * bx
    out[2] = aw * bz + ax * by - ay * bx + az * bw
    out[3] = aw * bw - ax * bx - ay * by - az * bz


def conjugate(q: np.ndarray) -> np.ndarray:
    q = np.array(q, dtype=float)
    q[..., :3] *= -1.0
    return q


def roll_pitch_yaw(m: np.ndarray) -> np.ndarray:
    """Extrinsic x-y-z angles (roll, pitch, yaw) of rotation matrices (..., 3, 3)."""
    roll = np.arctan2(m[..., 2, 1], m[..., 2, 2])
    pitch = -np.arcsin(np.clip(m[..., 2, 0], -1.0, 1.0))
    yaw = np.arctan2(m[..., 1, 0], m[..., 0, 0])
    return np.stack([roll, pitch, yaw], axis=-1)
