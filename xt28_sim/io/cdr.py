"""CDR (little endian, XCDR1 as ROS 2 Jazzy's rmw writes it) for the few messages a run records.

Hand-written for speed and to need no rclpy: rosgraph_msgs/Clock, sensor_msgs/Imu,
sensor_msgs/JointState and geometry_msgs/PoseStamped. Layout as Fast-CDR 2 writes it: a 4-byte
encapsulation header, then the fields with each primitive aligned to its size from the start of
the payload, and sequences of float64 aligned to 8 before their elements. Padding bytes are zero
(rclpy leaves them uninitialised, so compare decoded values, not bytes). The test suite checks
every encoder against rclpy's deserializer and every decoder against rclpy's serializer.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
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


@dataclass(frozen=True)
class PoseSample:
    sec: int
    nanosec: int
    frame: str
    position: tuple[float, ...]
    orientation_xyzw: tuple[float, ...]


@dataclass(frozen=True)
class ImuSample:
    sec: int
    nanosec: int
    frame: str
    orientation_xyzw: tuple[float, ...]
    angular_velocity: tuple[float, ...]
    linear_acceleration: tuple[float, ...]


@dataclass(frozen=True)
class JointStateSample:
    sec: int
    nanosec: int
    frame: str
    names: tuple[str, ...]
    position: tuple[float, ...]
    velocity: tuple[float, ...]
    effort: tuple[float, ...]


class _Reader:
    def __init__(self, data: bytes) -> None:
        if data[:2] != b"\x00\x01":
            raise ValueError("not little-endian CDR")
        self.data, self.pos = data, 4

    def align(self, alignment: int) -> None:
        self.pos += _pad(self.pos - 4, alignment)

    def unpack(self, fmt: struct.Struct) -> tuple:
        values = fmt.unpack_from(self.data, self.pos)
        self.pos += fmt.size
        return values

    def string(self) -> str:
        self.align(4)
        (length,) = self.unpack(_U32)
        text = self.data[self.pos : self.pos + length - 1].decode()
        self.pos += length
        return text

    def doubles(self) -> tuple[float, ...]:
        self.align(4)
        (count,) = self.unpack(_U32)
        self.align(8)
        return self.unpack(struct.Struct(f"<{count}d"))


def read_imu(data: bytes) -> ImuSample:
    r = _Reader(data)
    sec, nanosec = r.unpack(_TIME)
    frame = r.string()
    r.align(8)
    v = r.unpack(_IMU_BODY)
    return ImuSample(sec, nanosec, frame, v[0:4], v[13:16], v[25:28])


def read_joint_state(data: bytes) -> JointStateSample:
    r = _Reader(data)
    sec, nanosec = r.unpack(_TIME)
    frame = r.string()
    r.align(4)
    (count,) = r.unpack(_U32)
    names = tuple(r.string() for _ in range(count))
    position, velocity, effort = r.doubles(), r.doubles(), r.doubles()
    return JointStateSample(sec, nanosec, frame, names, position, velocity, effort)


def read_pose_stamped(data: bytes) -> PoseSample:
    r = _Reader(data)
    sec, nanosec = r.unpack(_TIME)
    frame = r.string()
    r.align(8)
    v = r.unpack(_POSE)
    return PoseSample(sec, nanosec, frame, v[0:3], v[3:7])
