"""CDR encoders (little endian, XCDR1 as ROS 2 Jazzy's rmw writes it) for what a run records.

Hand-written for speed (`bench/recording.py`: the rosbags typestore takes 12-17 us to encode one
Imu or JointState, against the goal of 10 us a message for recording it): rosgraph_msgs/Clock,
sensor_msgs/Imu, sensor_msgs/JointState and geometry_msgs/PoseStamped, and `stamp_ns`, which a
recorder reads from each serialised message it gets. Layout as Fast-CDR 2 writes it: a 4-byte
encapsulation header, then the fields with each primitive aligned to its size from the start of
the payload, and sequences of float64 aligned to 8 before their elements. Padding bytes are zero
(rclpy leaves them uninitialised, so compare decoded values, not bytes). The test suite checks
every encoder against rclpy's deserializer and against rosbags' serializer, byte for byte.
Decoding is `messages`' (rosbags).
"""

from __future__ import annotations

import struct
from functools import cache

ENCAPSULATION = b"\x00\x01\x00\x00"
_TIME = struct.Struct("<iI")
_U32 = struct.Struct("<I")
_IMU_BODY = struct.Struct("<37d")
_ZERO_COVARIANCE = (0.0,) * 9
_POSE = struct.Struct("<7d")


def _pad(length: int, alignment: int) -> int:
    return (-length) % alignment


def _string(out: bytearray, text: str) -> None:
    data = text.encode() + b"\x00"
    out += b"\x00" * _pad(len(out) - 4, 4)
    out += _U32.pack(len(data)) + data


def _header(out: bytearray, sec: int, nanosec: int, frame: str) -> None:
    out += _TIME.pack(sec, nanosec)
    _string(out, frame)


def clock(sec: int, nanosec: int) -> bytes:
    return ENCAPSULATION + _TIME.pack(sec, nanosec)


@cache
def _after_stamp(frame: str, names: tuple[str, ...] | None, n: int) -> tuple[bytes, struct.Struct]:
    """What follows a header's stamp for a frame (and joint names), and the float64 layout.

    Both only depend on the frame, the names and the sequence length, so they are built once.
    """
    out = bytearray(ENCAPSULATION + _TIME.pack(0, 0))
    _string(out, frame)
    if names is None:  # Imu: 37 float64 aligned to 8
        out += b"\x00" * _pad(len(out) - 4, 8)
        return bytes(out[12:]), _IMU_BODY
    out += b"\x00" * _pad(len(out) - 4, 4)
    out += _U32.pack(len(names))
    for name in names:
        _string(out, name)
    fmt, length = "<", len(out) - 4
    for _ in range(3):  # position, velocity, effort: count, padding to 8, values
        pad = _pad(length, 4)
        length += pad + 4
        fmt += f"{pad}xI{_pad(length, 8)}x{n}d"
        length += _pad(length, 8) + 8 * n
    return bytes(out[12:]), struct.Struct(fmt)


def imu(sec: int, nanosec: int, frame: str, orientation_xyzw, angular_velocity,
        linear_acceleration) -> bytes:  # fmt: skip
    """sensor_msgs/Imu with zero (unknown) covariances, as REP 145 allows."""
    middle, body = _after_stamp(frame, None, 0)
    values = body.pack(*orientation_xyzw, *_ZERO_COVARIANCE, *angular_velocity,
                       *_ZERO_COVARIANCE, *linear_acceleration, *_ZERO_COVARIANCE)  # fmt: skip
    return b"".join((ENCAPSULATION, _TIME.pack(sec, nanosec), middle, values))


def joint_state(sec: int, nanosec: int, frame: str, names, position, velocity, effort) -> bytes:
    n = len(names)
    if not len(position) == len(velocity) == len(effort) == n:
        raise ValueError("position, velocity and effort must each have one value per name")
    middle, body = _after_stamp(frame, tuple(names), n)
    return b"".join((ENCAPSULATION, _TIME.pack(sec, nanosec), middle,
                     body.pack(n, *position, n, *velocity, n, *effort)))  # fmt: skip


def pose_stamped(sec: int, nanosec: int, frame: str, position, orientation_xyzw) -> bytes:
    out = bytearray(ENCAPSULATION)
    _header(out, sec, nanosec, frame)
    out += b"\x00" * _pad(len(out) - 4, 8)
    out += _POSE.pack(*position, *orientation_xyzw)
    return bytes(out)


def stamp_ns(data: bytes) -> int:
    """The stamp of a message that starts with a header or a time (Clock), in ns."""
    sec, nanosec = _TIME.unpack_from(data, 4)
    return sec * 1_000_000_000 + nanosec
